//! Contact between the ball's outer surface and the strings, in two passes so
//! that no string slips between the ball's nodes:
//!
//! 1. ball surface nodes against string capsules (segment ± string radius),
//!    one contact per (ball node, string) at the closest segment;
//! 2. points along the strings (the nodes and `points_per_element − 1` points
//!    between them) against the ball's outer faces (each quad split into four
//!    triangles about its centroid), one contact per point at the closest face.
//!
//! Both have a penalty normal force and Coulomb friction with tangential history
//! (stick and slip, keyed by the contact so it survives from step to step). The
//! stiffness is k = min(s·m_string, m_ball)/Δt₀² with m_string a string's nodal
//! mass, m_ball the ball node's (pass 1) or the mean of the ball's surface nodes
//! (pass 2) and Δt₀ the first step of the run; pass 2 divides it among the points
//! of an element. It is the string's stiffness, so that refining the ball does not
//! soften the contact: k = s·min(m_ball, m_string)/Δt₀² halved it on a ball of
//! 2.9 mm faces, whose nodes are a third of a string node's mass, and the strings
//! sank a radius into the felt. The cap keeps ω·Δt ≤ 1 on a ball node with one
//! contact, stable with the two or three a node has at a crossing.

use rayon::prelude::*;

use crate::contact::broad_phase::{aabb_of, Candidates, Verlet};
use crate::contact::closest::point_segment;
use crate::contact::friction::coulomb;
use crate::contact::history::{carried_spring, key, ContactTotals, Remembered, TangentialHistory};
use crate::contact::surface::{closest_on_face, Closest, Surface};
use crate::element::cable::Cables;
use crate::error::ModelError;
use crate::Vec3;

/// Ball–string contact as given by the builder.
#[derive(Debug, Clone)]
pub struct BallStringInput {
    /// Nodes of the ball's outer surface.
    pub ball_nodes: Vec<u32>,
    /// Quads of the ball's outer surface (oriented outwards on compile).
    pub ball_faces: Vec<[u32; 4]>,
    /// Coulomb friction coefficient ball–string [-].
    pub friction: f64,
    /// Penalty scale s [-], 0 < s ≤ 0.25.
    pub penalty_scale: f64,
    /// Contact points per cable element in pass 2 (1 = the nodes only), 1..8.
    pub points_per_element: usize,
}

/// The compiled ball–string contact.
#[derive(Debug, Clone)]
pub struct BallStringContact {
    pub ball_nodes: Vec<u32>,
    /// The ball's outer surface: its quads, oriented outwards, and their neighbours.
    pub surface: Surface,
    pub friction: f64,
    pub penalty_scale: f64,
    pub points_per_element: usize,
    /// Mean mass of a ball surface node [kg] and of each string's nodes [kg].
    pub ball_node_mass: f64,
    pub string_mass: Vec<f64>,
    /// Candidate-list skin [m].
    pub skin: f64,
    /// Deepest penetration still treated as contact in pass 2 [m].
    pub depth_limit: f64,
}

impl BallStringContact {
    pub fn new(input: BallStringInput, cables: &Cables, node_x: &[Vec3], node_mass: &[f64]) -> Result<Self, ModelError> {
        let n = node_x.len();
        if !(input.friction >= 0.0 && input.friction <= 2.0) {
            return Err(ModelError(format!("ball_string friction = {}: allowed 0..2 (dimensionless)", input.friction)));
        }
        if !(input.penalty_scale > 0.0 && input.penalty_scale <= 0.25) {
            return Err(ModelError(format!("ball_string penalty_scale = {}: allowed (0, 0.25] (dimensionless)", input.penalty_scale)));
        }
        if !(1..=8).contains(&input.points_per_element) {
            return Err(ModelError(format!("ball_string points_per_element = {}: allowed 1..8", input.points_per_element)));
        }
        if input.ball_nodes.is_empty() || input.ball_faces.is_empty() {
            return Err(ModelError("ball_string needs ball_nodes and ball_faces of the ball's outer surface".into()));
        }
        if let Some(&bad) = input.ball_nodes.iter().chain(input.ball_faces.iter().flatten()).find(|&&i| i as usize >= n) {
            return Err(ModelError(format!("ball_string names node {bad}, but there are {n} nodes")));
        }
        let centre = input.ball_nodes.iter().map(|&i| node_x[i as usize]).sum::<Vec3>() / input.ball_nodes.len() as f64;
        let ball_faces = input
            .ball_faces
            .iter()
            .map(|&q| {
                let p = q.map(|i| node_x[i as usize]);
                let outward = (p[2] - p[0]).cross(&(p[3] - p[1])).dot(&((p[0] + p[1] + p[2] + p[3]) * 0.25 - centre));
                if outward < 0.0 {
                    [q[0], q[3], q[2], q[1]]
                } else {
                    q
                }
            })
            .collect();
        let ball_node_mass = input.ball_nodes.iter().map(|&i| node_mass[i as usize]).sum::<f64>() / input.ball_nodes.len() as f64;
        let diameter = cables.strings.iter().map(|s| s.diameter).fold(0.0, f64::max);
        Ok(Self {
            ball_nodes: input.ball_nodes,
            surface: Surface::new(ball_faces, n)?,
            friction: input.friction,
            penalty_scale: input.penalty_scale,
            points_per_element: input.points_per_element,
            ball_node_mass,
            string_mass: cables.string_node_mass(node_mass),
            skin: 2e-3_f64.max(2.0 * diameter),
            depth_limit: 4e-3,
        })
    }

    /// The mass [kg] whose m/Δt₀² is the penalty stiffness of a contact of string
    /// `string` with a ball node of mass `ball_mass` [kg] (see the module note).
    #[inline]
    fn penalty_mass(&self, string: usize, ball_mass: f64) -> f64 {
        (self.penalty_scale * self.string_mass[string]).min(ball_mass)
    }
}

/// Candidates, histories and stiffness of the ball–string contact.
#[derive(Debug, Clone)]
pub struct BallStringState {
    /// Step the stiffness is tied to [s].
    pub dt_ref: f64,
    pub node_candidates: Candidates,
    pub point_candidates: Candidates,
    pub verlet: Verlet,
    pub node_history: TangentialHistory,
    pub point_history: TangentialHistory,
    /// Friction energy dissipated so far [J].
    pub dissipated: f64,
    /// Built with the candidates: the faces that `point_candidates` names (ascending),
    /// the slot in that list of each pair's face, and the bounds of each element's
    /// run of pairs; a step then shapes each face once, not once per pair.
    pub point_faces: Vec<u32>,
    pub point_slots: Vec<u32>,
    pub point_runs: Vec<(u32, u32)>,
    /// Per-step scratch, kept to spare the allocations.
    face_shapes: Vec<FaceShape>,
    near: Vec<Nearest>,
    points: Vec<Point>,
}

impl BallStringState {
    pub fn new(bs: &BallStringContact, dt_ref: f64) -> Self {
        Self {
            dt_ref,
            node_candidates: Candidates::with_capacity(4 * bs.ball_nodes.len()),
            point_candidates: Candidates::with_capacity(4 * bs.surface.faces.len()),
            verlet: Verlet::default(),
            node_history: TangentialHistory::default(),
            point_history: TangentialHistory::default(),
            dissipated: 0.0,
            point_faces: Vec::new(),
            point_slots: Vec::new(),
            point_runs: Vec::new(),
            face_shapes: Vec::new(),
            near: Vec::new(),
            points: Vec::new(),
        }
    }
}

impl BallStringState {
    /// Whether any ball node or string point is within the candidate skin of the
    /// other side: contact is closed or can close within a few steps.
    pub fn near(&self) -> bool {
        !self.node_candidates.pairs.is_empty() || !self.point_candidates.pairs.is_empty()
    }
}

fn watched<'a>(cables: &'a Cables, bs: &'a BallStringContact) -> impl Iterator<Item = usize> + 'a {
    bs.ball_nodes.iter().map(|&i| i as usize).chain(cables.cable_nodes.iter().flat_map(|n| [n[0] as usize, n[1] as usize]))
}

fn rebuild(cables: &Cables, bs: &BallStringContact, st: &mut BallStringState, x: &[Vec3]) {
    let half = 0.5 * bs.skin;
    let segments: Vec<_> = (0..cables.element_count())
        .map(|e| {
            let [i, j] = cables.cable_nodes[e];
            aabb_of(&[x[i as usize], x[j as usize]], cables.radius(e) + half)
        })
        .collect();
    let nodes: Vec<_> = bs.ball_nodes.iter().map(|&i| aabb_of(&[x[i as usize]], half)).collect();
    let faces: Vec<_> = bs.surface.faces.iter().map(|q| aabb_of(&q.map(|i| x[i as usize]), half)).collect();
    st.node_candidates.search(&segments, &nodes, |_, _| true);
    st.point_candidates.search(&faces, &segments, |_, _| true);
    st.verlet.built(x, watched(cables, bs));
    let pairs = &st.point_candidates.pairs;
    st.point_faces.clear();
    st.point_faces.extend(pairs.iter().map(|p| p[1]));
    st.point_faces.sort_unstable();
    st.point_faces.dedup();
    let mut slot = vec![u32::MAX; bs.surface.faces.len()];
    for (k, &f) in st.point_faces.iter().enumerate() {
        slot[f as usize] = k as u32;
    }
    st.point_slots.clear();
    st.point_slots.extend(pairs.iter().map(|p| slot[p[1] as usize]));
    st.point_runs.clear();
    let mut start = 0;
    while start < pairs.len() {
        let e = pairs[start][0];
        let end = start + pairs[start..].iter().take_while(|p| p[0] == e).count();
        st.point_runs.push((start as u32, end as u32));
        start = end;
    }
}

/// A ball face at the step's positions: its nodes, centroid, and what bounds it:
/// the largest centroid–node distance `rho` [m], and a unit normal `normal` (of the
/// diagonals) with the nodes' largest offsets from the centroid along it, `warp`
/// [m], and across it, `rho_lateral` [m]. The face's four triangles about the
/// centroid lie in the hull of the centroid and the nodes, so inside the ball of
/// radius `rho` and inside the disc-shaped cylinder of radius `rho_lateral` and
/// half-height `warp`: the distance to either set bounds the distance to the face
/// from below (`FaceShape::bound`).
#[derive(Debug, Clone, Copy)]
struct FaceShape {
    quad: [Vec3; 4],
    centre: Vec3,
    rho: f64,
    normal: Vec3,
    warp: f64,
    rho_lateral: f64,
}

impl FaceShape {
    fn of(bs: &BallStringContact, x: &[Vec3], f: u32) -> Self {
        let quad = bs.surface.faces[f as usize].map(|n| x[n as usize]);
        let centre = (quad[0] + quad[1] + quad[2] + quad[3]) * 0.25;
        let rho = quad.iter().map(|q| (q - centre).norm()).fold(0.0, f64::max);
        let diagonals = (quad[2] - quad[0]).cross(&(quad[3] - quad[1]));
        let length = diagonals.norm();
        if !(length > 0.0) {
            // no plane: the cylinder is the ball's own bound
            return Self { quad, centre, rho, normal: Vec3::zeros(), warp: rho, rho_lateral: rho };
        }
        let normal = diagonals / length;
        let (mut warp, mut lateral) = (0.0f64, 0.0f64);
        for q in &quad {
            let v = q - centre;
            let along = v.dot(&normal);
            warp = warp.max(along.abs());
            lateral = lateral.max((v - normal * along).norm());
        }
        Self { quad, centre, rho, normal, warp, rho_lateral: lateral }
    }

    /// A lower bound [m] of the distance from the point `p` to the face, with
    /// `v = p − centre`: the larger of the distances to the ball and to the
    /// cylinder that hold the face, less a margin far above their rounding. The
    /// cylinder's is the tighter one off the face's plane, where the ball's leaves
    /// every neighbouring face in reach.
    #[inline]
    fn bound(&self, v: Vec3) -> f64 {
        let squared = v.norm_squared();
        let distance = squared.sqrt();
        let along = v.dot(&self.normal);
        let lateral = (squared - along * along).max(0.0).sqrt();
        let (across, off) = ((lateral - self.rho_lateral).max(0.0), (along.abs() - self.warp).max(0.0));
        let cylinder = (across * across + off * off).sqrt();
        let bound = (distance - self.rho).max(cylinder);
        bound - 1e-9 * (distance + self.rho) - 1e-15
    }
}

/// Farthest [m] a point of a string of radius `r` [m] can be from its closest face
/// and still be pushed by it (pass 2: inside the ball at most `depth_limit − r`,
/// outside it less than `r`), with a margin far above the rounding of the distance
/// as each side computes it.
fn contact_reach(depth_limit: f64, r: f64) -> f64 {
    (depth_limit - r).max(r) * (1.0 + 1e-9) + 1e-9
}

/// A contact point of pass 2: `along` [-] of cable `element`, with its closest
/// point on ball `face`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Point {
    key: u64,
    element: usize,
    along: f64,
    face: usize,
    closest: Closest,
}

/// The closest segment of one string to a ball node in pass 1: (key, distance [m],
/// node, element, position along it [-]).
type Nearest = (u64, f64, usize, usize, f64);

/// The closest face (within `reach` [m]) of each contact point of one element, from
/// its candidate pairs `run` (element, face) with their faces' `slots` in `shapes`,
/// in point order. `order` is scratch.
#[allow(clippy::too_many_arguments)]
fn closest_faces(
    cables: &Cables,
    bs: &BallStringContact,
    x: &[Vec3],
    run: &[[u32; 2]],
    slots: &[u32],
    shapes: &[FaceShape],
    reach: f64,
    order: &mut Vec<(f64, usize)>,
    points: &mut Vec<Point>,
) {
    let per = bs.points_per_element;
    let e = run[0][0] as usize;
    let [a, b] = cables.cable_nodes[e].map(|n| x[n as usize]);
    for j in 0..per {
        let s = j as f64 / per as f64;
        let p = a + (b - a) * s;
        order.clear();
        for (k, &slot) in slots.iter().enumerate() {
            let face = &shapes[slot as usize];
            let v = p - face.centre;
            // a squared test, slack enough to keep every face whose bound below is
            // within reach, spares the root of the faces out of reach
            let limit = (reach + face.rho) * (1.0 + 1e-9);
            if v.norm_squared() <= limit * limit {
                let bound = face.bound(v);
                if bound <= reach {
                    order.push((bound, k));
                }
            }
        }
        // bounds ascending, ties by face (the run is in face order)
        order.sort_unstable_by(|u, v| u.0.total_cmp(&v.0).then(u.1.cmp(&v.1)));
        let mut best: Option<(Closest, usize)> = None;
        for &(bound, k) in order.iter() {
            if bound > reach || best.is_some_and(|(b, _)| bound > b.distance) {
                break;
            }
            let f = run[k][1] as usize;
            let face = &shapes[slots[k] as usize];
            let at = closest_on_face(p, face.quad, face.centre);
            if at.distance <= reach && best.map_or(true, |(b, bf)| at.distance < b.distance || (at.distance == b.distance && f < bf)) {
                best = Some((at, f));
            }
        }
        if let Some((closest, face)) = best {
            points.push(Point { key: (e * per + j) as u64, element: e, along: s, face, closest });
        }
    }
}

/// The gap [m] (negative: penetration) between the surface of the string at
/// `point` and the ball's surface, and the unit normal that pushes the string out,
/// when pass 2 pushes the point off its closest face; None when it does not. `old`
/// is the point's contact of the last step, if it had one.
///
/// The gap is the signed distance to the closest point less the string's radius,
/// and the normal is its gradient: conservative, since the distance is continuous as
/// the closest point moves from one triangle, edge or face to the next. A gap taken
/// along the closest triangle's normal instead jumps where a point in a crease of
/// the felt changes its closest face.
///
/// The sign is the hard part. The felt, with no contact of its own, folds through
/// itself where it wraps round a string, and there no test of the surface alone
/// tells a side that stays put: a point at 1.7 mm from a face was seen to change
/// sides between two steps. So a contact takes its side from its own history (see
/// `continued_gap`), and a new contact opens only from outside (`Surface::outside`), at
/// most half a radius deep: an approach at 60 m/s closes 0.13 mm in a step of
/// 2.2 µs, and a deeper first gap is penalty energy no work stored (contacts that
/// opened 1–4 mm deep gave the bodies 30 % of the ball's energy at 30 m/s, 40° on a
/// ball of 2.9 mm faces).
fn pushed_gap(cables: &Cables, bs: &BallStringContact, x: &[Vec3], point: &Point, old: Option<&Remembered>) -> Option<(f64, Vec3)> {
    let [a, b] = cables.cable_nodes[point.element].map(|i| i as usize);
    let p = x[a] * (1.0 - point.along) + x[b] * point.along;
    let (distance, direction) = bs.surface.unsigned(x, p, point.face, &point.closest);
    let outside = || bs.surface.outside(x, point.face, &point.closest, distance, direction);
    continued_gap(distance, direction, cables.radius(point.element), bs.depth_limit, old.map(|o| o.gap), outside)
}

/// The rule of `pushed_gap` for a point at `distance` [m] from its closest point
/// on the ball, `direction` the unit vector from there to the point, for a string
/// of radius `r` [m], with the gap [m] of the last step `last_gap`.
///
/// Near the surface (within `r`/4, more than a step's motion) the surface's own
/// test tells the side: there a point can pass through the surface in a step, and
/// there the folds of the felt are not. Farther out a contact keeps its side, so a
/// point that the test would move to the other side at a distance was not moved
/// there by its motion. Without a last step the point must lie `outside` and at
/// most `r`/2 deep.
fn continued_gap(distance: f64, direction: Vec3, r: f64, depth_limit: f64, last_gap: Option<f64>, outside: impl FnOnce() -> bool) -> Option<(f64, Vec3)> {
    let side = match last_gap {
        Some(gap) if distance >= 0.25 * r && gap + r != 0.0 => (gap + r).signum(),
        Some(_) => {
            if outside() {
                1.0
            } else {
                -1.0
            }
        }
        None if distance >= 0.5 * r && outside() => 1.0,
        None => return None,
    };
    let gap = side * distance - r;
    (gap < 0.0 && gap >= -depth_limit).then_some((gap, direction * side))
}

/// Largest outward part [-] of a capsule contact's push on a ball node (the unit
/// normal against the node's direction from the ball's centre) that pass 1 keeps.
const BEHIND_STRING: f64 = 0.5;

/// Ball–string contact forces [N] into `force` at positions `x` [m], with the
/// displacement of the last step `dx` [m] for friction.
pub fn ball_string_forces(
    cables: &Cables,
    bs: &BallStringContact,
    node_mass: &[f64],
    st: &mut BallStringState,
    x: &[Vec3],
    dx: &[Vec3],
    force: &mut [Vec3],
) -> ContactTotals {
    if st.verlet.stale(x, watched(cables, bs), bs.skin) {
        rebuild(cables, bs, st, x);
    }
    let mut t = ContactTotals::default();
    let dt2 = st.dt_ref * st.dt_ref;
    let centre = bs.ball_nodes.iter().map(|&i| x[i as usize]).sum::<Vec3>() / bs.ball_nodes.len() as f64;

    // pass 1: ball nodes against string capsules, the closest segment of each string.
    // The pairs are sorted by (node, element) and a string's elements are consecutive,
    // so the candidates of one (node, string) are one run: keep its closest segment
    // (ties: the lower element) without sorting every candidate.
    let mut near = std::mem::take(&mut st.near);
    near.clear();
    for &[q, e] in &st.node_candidates.pairs {
        let (i, e) = (bs.ball_nodes[q as usize] as usize, e as usize);
        let [a, b] = cables.cable_nodes[e].map(|n| x[n as usize]);
        let s = point_segment(x[i], a, b);
        let c = (key(i as u32, cables.cable_string[e]), (x[i] - a - (b - a) * s).norm(), i, e, s);
        match near.last_mut() {
            Some(last) if last.0 == c.0 => {
                if c.1 < last.1 {
                    *last = c;
                }
            }
            _ => near.push(c),
        }
    }
    // one entry per key: visit them in key order
    near.sort_unstable_by_key(|c| c.0);
    for &(k_id, _, i, e, s) in &near {
        let r = cables.radius(e);
        let [a, b] = cables.cable_nodes[e].map(|n| n as usize);
        let q = x[a] * (1.0 - s) + x[b] * s;
        let outward = (x[i] - centre).normalize();
        // the normal is perpendicular to the string's smoothed tangent, from the
        // string to the node. A node that crosses the string's axis while in contact
        // (its radial turns against the last step's normal) keeps being pushed back
        // to the side it came from. The side comes from the contact's own history,
        // not from where the node lies against the ball's centre: a string sinking
        // into the felt beside a node leaves the node outward of it, and a contact
        // that opened there already "past the axis" started with the penalty energy
        // of a gap of up to two radii that no work had stored, which the bodies
        // then received (up to a fifth of the ball's energy on the 150 N bed).
        let tangent = cables.tangent(x, e, s);
        let d = x[i] - q;
        let radial = d - tangent * tangent.dot(&d);
        let dist = radial.norm();
        if dist >= r {
            continue;
        }
        let old = st.node_history.get(k_id);
        let mut n = if dist > 0.0 { radial / dist } else { old.map_or(-outward, |o| o.normal) };
        let mut gap = dist - r;
        if old.is_some_and(|o| n.dot(&o.normal) < 0.0) {
            n = -n;
            gap = -dist - r;
        }
        // a node pushed out of the ball (the push's outward part over half) lies
        // behind the string: the felt gets there only when the string has slipped
        // into it between nodes, and a contact there only hooks the ball on the
        // string (the fine ball at 30 m/s, 37.7 deg, B 400 on the 150 N bed was
        // held by one for 6 ms after it left, its rebound 17.1 m/s against 20.8);
        // dropping it stores no energy
        if n.dot(&outward) > BEHIND_STRING {
            continue;
        }
        let string = cables.cable_string[e] as usize;
        let k = bs.penalty_mass(string, node_mass[i]) / dt2;
        let fn_mag = -k * gap;
        let rel = dx[i] - dx[a] * (1.0 - s) - dx[b] * s;
        let slip = rel - n * rel.dot(&n);
        let mut spring = carried_spring(old, n);
        let (ft, dissipated) = coulomb(&mut spring, slip, fn_mag, k, bs.friction);
        let f = n * fn_mag + ft;
        force[i] += f;
        force[a] -= f * (1.0 - s);
        force[b] -= f * s;
        st.node_history.put(Remembered { key: k_id, spring, normal: n, gap });
        st.dissipated += dissipated;
        t.dissipated += dissipated;
        t.penalty_energy += 0.5 * k * gap * gap;
        t.stick_energy += 0.5 * k * spring.norm_squared();
        t.ball_normal += n * fn_mag;
        t.ball_friction += ft;
        t.active += 1;
    }
    st.node_history.commit();
    st.near = near;

    // pass 2: points along the strings against the ball's faces, the closest face of
    // each point. The pairs are sorted by (element, face), so an element's faces are
    // one run; each of its points keeps its closest face (ties: the lower face), and
    // the points come out in key order. Every point of a face lies within `rho` of its
    // centroid c, so |p - c| - rho bounds the distance from below: the faces are tried
    // nearest bound first and the search stops at a bound past the best distance, or
    // past the element's reach, beyond which no face can push the point (see
    // `contact_reach`). A point whose closest face lies out of reach would be passed
    // over below anyway, so the contacts and their faces are those of a full search.
    let per = bs.points_per_element;
    let search_reach = bs.depth_limit + 2.0 * cables.strings.iter().map(|s| s.diameter).fold(0.0, f64::max);
    let mut shapes = std::mem::take(&mut st.face_shapes);
    shapes.clear();
    shapes.extend(st.point_faces.iter().map(|&f| FaceShape::of(bs, x, f)));
    let pairs = &st.point_candidates.pairs;
    let slots = &st.point_slots;
    let mut points = std::mem::take(&mut st.points);
    points.clear();
    // the runs are independent; gathered in run order, so the list (and every
    // force sum below) is the same for any thread count
    let found: Vec<Vec<Point>> = st
        .point_runs
        .par_iter()
        .with_min_len(8)
        .fold(
            || (Vec::new(), Vec::new()),
            |(mut order, mut found), &(start, end)| {
                let (start, end) = (start as usize, end as usize);
                let reach = contact_reach(bs.depth_limit, cables.radius(pairs[start][0] as usize)).min(search_reach);
                closest_faces(cables, bs, x, &pairs[start..end], &slots[start..end], &shapes, reach, &mut order, &mut found);
                (order, found)
            },
        )
        .map(|(_, found)| found)
        .collect();
    for f in found {
        points.extend(f);
    }
    st.face_shapes = shapes;
    for point in &points {
        let old = st.point_history.get(point.key);
        let Some((gap, n)) = pushed_gap(cables, bs, x, point, old) else {
            continue;
        };
        let (k_id, e, s, w) = (point.key, point.element, point.along, point.closest.weights);
        let [a, b] = cables.cable_nodes[e].map(|i| i as usize);
        let face = bs.surface.faces[point.face].map(|i| i as usize);
        let string = cables.cable_string[e] as usize;
        let k = bs.penalty_mass(string, bs.ball_node_mass) / dt2 / per as f64;
        let fn_mag = -k * gap;
        let face_dx: Vec3 = (0..4).map(|k| dx[face[k]] * w[k]).sum();
        let rel = dx[a] * (1.0 - s) + dx[b] * s - face_dx;
        let slip = rel - n * rel.dot(&n);
        let mut spring = carried_spring(old, n);
        let (ft, dissipated) = coulomb(&mut spring, slip, fn_mag, k, bs.friction);
        let fs = n * fn_mag + ft;
        force[a] += fs * (1.0 - s);
        force[b] += fs * s;
        for k in 0..4 {
            force[face[k]] -= fs * w[k];
        }
        st.point_history.put(Remembered { key: k_id, spring, normal: n, gap });
        st.dissipated += dissipated;
        t.dissipated += dissipated;
        t.penalty_energy += 0.5 * k * gap * gap;
        t.stick_energy += 0.5 * k * spring.norm_squared();
        t.ball_normal -= n * fn_mag;
        t.ball_friction -= ft;
        t.active += 1;
    }
    st.point_history.commit();
    st.points = points;
    t
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::surface::tests::closest_on_face_by_scan;
    use crate::fixtures::{BallFixture, StringGridFixture};
    use crate::solver::{run, RunOptions};

    #[test]
    fn a_contact_keeps_its_side_and_a_new_one_opens_only_from_just_outside() {
        let (r, limit, up) = (0.66e-3, 4e-3, Vec3::z());
        // distance and last gap in radii, directions along z; returns (gap in radii, normal's z)
        let gap = |distance: f64, direction: f64, last: Option<f64>, outside: bool| {
            continued_gap(distance * r, up * direction, r, limit, last.map(|g| g * r), || outside).map(|(g, n)| ((g / r * 1e9).round() / 1e9, n.z))
        };
        // the first touch, from outside, less than half a radius deep
        assert_eq!(gap(0.9, 1.0, None, true), Some((-0.1, 1.0)));
        // out of reach, too deep for a first touch, or inside: no contact
        assert_eq!(gap(1.1, 1.0, None, true), None);
        assert_eq!(gap(0.3, 1.0, None, true), None);
        assert_eq!(gap(0.9, 1.0, None, false), None);
        // approaching, then through the surface within a step: pushed back out
        assert_eq!(gap(0.05, 1.0, Some(-0.9), true), Some((-0.95, 1.0)));
        assert_eq!(gap(0.05, -1.0, Some(-0.95), false), Some((-1.05, 1.0)));
        // deep inside, whatever the surface's own test says, and back out
        assert_eq!(gap(2.6, -1.0, Some(-3.5), true), Some((-3.6, 1.0)));
        assert_eq!(gap(0.02, 1.0, Some(-1.03), true), Some((-0.98, 1.0)));
        // the closest point jumps to a sheet of felt on the point's other side
        assert_eq!(gap(0.6, -1.0, Some(-0.4), false), Some((-0.4, -1.0)));
        // the contact ends past the depth limit or once the gap opens
        assert_eq!(gap(6.0, -1.0, Some(-6.9), true), None);
        assert_eq!(gap(1.01, 1.0, Some(-0.01), true), None);
    }

    #[test]
    fn pruned_face_search_finds_the_contacts_of_a_full_search() {
        let ball = BallFixture { cells: 4, prony_scale: 4.0, ..Default::default() };
        let (model, _, mut st) = StringGridFixture { ball, ..Default::default() }.launched(20.0, 40.0, 200.0);
        let (cables, bs) = (model.cables.as_ref().unwrap(), model.ball_string.as_ref().unwrap());
        let mut checked = 0;
        let mut pushed = 0;
        for end_time in [2e-4, 6e-4, 1e-3] {
            run(&model, &mut st, &RunOptions { end_time, ..Default::default() }).expect("impact runs");
            let bst = st.ball_string.as_ref().unwrap();
            let x = &st.node_x;
            let pairs = &bst.point_candidates.pairs;
            let shapes: Vec<FaceShape> = bst.point_faces.iter().map(|&f| FaceShape::of(bs, x, f)).collect();
            let search_reach = bs.depth_limit + 2.0 * cables.strings.iter().map(|s| s.diameter).fold(0.0, f64::max);
            let per = bs.points_per_element;
            for &(start, end) in &bst.point_runs {
                let (start, end) = (start as usize, end as usize);
                let run = &pairs[start..end];
                let e = run[0][0] as usize;
                let reach = contact_reach(bs.depth_limit, cables.radius(e)).min(search_reach);
                let mut fast = Vec::new();
                closest_faces(cables, bs, x, run, &bst.point_slots[start..end], &shapes, reach, &mut Vec::new(), &mut fast);
                let fast: Vec<Point> = fast.into_iter().filter(|p| pushed_gap(cables, bs, x, p, bst.point_history.get(p.key)).is_some()).collect();
                // every face of the run, every triangle, no bound: the least distance
                // within the search reach, ties to the lower face
                let [a, b] = cables.cable_nodes[e].map(|n| x[n as usize]);
                let full: Vec<Point> = (0..per)
                    .filter_map(|j| {
                        let s = j as f64 / per as f64;
                        let p = a + (b - a) * s;
                        let mut best: Option<(Closest, usize)> = None;
                        for &[_, f] in run {
                            let at = closest_on_face_by_scan(p, bs.surface.faces[f as usize].map(|n| x[n as usize]));
                            if at.distance <= search_reach && best.map_or(true, |(b, _)| at.distance < b.distance) {
                                best = Some((at, f as usize));
                            }
                        }
                        best.map(|(closest, face)| Point { key: (e * per + j) as u64, element: e, along: s, face, closest })
                    })
                    .filter(|p| pushed_gap(cables, bs, x, p, bst.point_history.get(p.key)).is_some())
                    .collect();
                // the same points, faces and closest points, to the bit
                assert_eq!(fast, full, "element {e}");
                checked += per;
                pushed += full.len();
            }
        }
        assert!(checked > 100 && pushed > 10, "{checked} points checked, {pushed} pushed");
    }
}
