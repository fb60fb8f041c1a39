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
//! stiffness is k = s·min(m_ball, m_string)/Δt₀² with m the mean nodal masses and
//! Δt₀ the first step of the run; pass 2 divides it among the points of an element.

use rayon::prelude::*;

use crate::contact::broad_phase::{aabb_of, Candidates, Verlet};
use crate::contact::closest::{point_segment, point_triangle};
use crate::contact::friction::coulomb;
use crate::contact::history::{carried_spring, key, ContactTotals, Remembered, TangentialHistory};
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
    pub ball_faces: Vec<[u32; 4]>,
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
            ball_faces,
            friction: input.friction,
            penalty_scale: input.penalty_scale,
            points_per_element: input.points_per_element,
            ball_node_mass,
            string_mass: cables.string_node_mass(node_mass),
            skin: 2e-3_f64.max(2.0 * diameter),
            depth_limit: 4e-3,
        })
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
}

impl BallStringState {
    pub fn new(bs: &BallStringContact, dt_ref: f64) -> Self {
        Self {
            dt_ref,
            node_candidates: Candidates::with_capacity(4 * bs.ball_nodes.len()),
            point_candidates: Candidates::with_capacity(4 * bs.ball_faces.len()),
            verlet: Verlet::default(),
            node_history: TangentialHistory::default(),
            point_history: TangentialHistory::default(),
            dissipated: 0.0,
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
    let faces: Vec<_> = bs.ball_faces.iter().map(|q| aabb_of(&q.map(|i| x[i as usize]), half)).collect();
    st.node_candidates.search(&segments, &nodes, |_, _| true);
    st.point_candidates.search(&faces, &segments, |_, _| true);
    st.verlet.built(x, watched(cables, bs));
}

/// Closest point of a quad face (four triangles about its centroid) to `p`:
/// (distance, outward triangle normal, weights of the quad's four nodes).
fn closest_on_face(p: Vec3, q: [Vec3; 4]) -> (f64, Vec3, [f64; 4]) {
    let c = (q[0] + q[1] + q[2] + q[3]) * 0.25;
    let mut best = (f64::INFINITY, Vec3::z(), [0.25; 4]);
    for k in 0..4 {
        let (a, b) = (q[k], q[(k + 1) % 4]);
        let w = point_triangle(p, c, a, b);
        let cp = c * w[0] + a * w[1] + b * w[2];
        let d = (p - cp).norm();
        if d < best.0 {
            let n = (a - c).cross(&(b - c));
            let mut weights = [0.25 * w[0]; 4];
            weights[k] += w[1];
            weights[(k + 1) % 4] += w[2];
            best = (d, n.normalize(), weights);
        }
    }
    best
}

/// A contact point of pass 2: (key, distance [m], element, position along it [-],
/// face, outward face normal, weights of the face's four nodes).
type Point = (u64, f64, usize, f64, usize, Vec3, [f64; 4]);

/// The closest face (within `reach` [m]) of each contact point of one element, from
/// its candidate pairs `run` (element, face), in point order.
fn closest_faces(cables: &Cables, bs: &BallStringContact, x: &[Vec3], run: &[[u32; 2]], reach: f64) -> Vec<Point> {
    let per = bs.points_per_element;
    let e = run[0][0] as usize;
    let [a, b] = cables.cable_nodes[e].map(|n| x[n as usize]);
    // (face, its nodes' positions, centroid, largest centroid-node distance [m])
    let faces: Vec<(usize, [Vec3; 4], Vec3, f64)> = run
        .iter()
        .map(|&[_, f]| {
            let quad = bs.ball_faces[f as usize].map(|n| x[n as usize]);
            let c = (quad[0] + quad[1] + quad[2] + quad[3]) * 0.25;
            let rho = quad.iter().map(|q| (q - c).norm()).fold(0.0, f64::max);
            (f as usize, quad, c, rho)
        })
        .collect();
    let mut order: Vec<(f64, usize)> = Vec::with_capacity(faces.len());
    let mut points = Vec::with_capacity(per);
    for j in 0..per {
        let s = j as f64 / per as f64;
        let p = a + (b - a) * s;
        order.clear();
        order.extend(faces.iter().enumerate().map(|(k, &(_, _, c, rho))| ((p - c).norm() - rho, k)));
        // bounds ascending, ties by face (the run is in face order)
        order.sort_unstable_by(|u, v| u.0.total_cmp(&v.0).then(u.1.cmp(&v.1)));
        let mut best: Option<(f64, usize, Vec3, [f64; 4])> = None;
        for &(bound, k) in &order {
            if bound > reach || best.is_some_and(|(d, ..)| bound > d) {
                break;
            }
            let (f, quad, ..) = faces[k];
            let (d, n, w) = closest_on_face(p, quad);
            if d <= reach && best.map_or(true, |(bd, bf, ..)| d < bd || (d == bd && f < bf)) {
                best = Some((d, f, n, w));
            }
        }
        if let Some((d, f, n, w)) = best {
            points.push(((e * per + j) as u64, d, e, s, f, n, w));
        }
    }
    points
}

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
    let mut near: Vec<(u64, f64, usize, usize, f64)> = Vec::new();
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
        // string into the ball; a node pushed past the string's axis keeps being
        // pushed back out
        let tangent = cables.tangent(x, e, s);
        let d = x[i] - q;
        let radial = d - tangent * tangent.dot(&d);
        let dist = radial.norm();
        if dist >= r {
            continue;
        }
        let mut n = if dist > 0.0 { radial / dist } else { -outward };
        let mut gap = dist - r;
        if n.dot(&outward) > 0.0 {
            n = -n;
            gap = -dist - r;
        }
        let string = cables.cable_string[e] as usize;
        let m = node_mass[i].min(bs.string_mass[string]);
        let k = bs.penalty_scale * m / dt2;
        let fn_mag = -k * gap;
        let rel = dx[i] - dx[a] * (1.0 - s) - dx[b] * s;
        let slip = rel - n * rel.dot(&n);
        let old = st.node_history.get(k_id);
        let mut spring = carried_spring(old, n);
        let (ft, dissipated) = coulomb(&mut spring, slip, fn_mag, k, bs.friction);
        let f = n * fn_mag + ft;
        force[i] += f;
        force[a] -= f * (1.0 - s);
        force[b] -= f * s;
        st.node_history.put(Remembered { key: k_id, spring, normal: n });
        st.dissipated += dissipated;
        t.dissipated += dissipated;
        t.penalty_energy += 0.5 * k * gap * gap;
        t.stick_energy += 0.5 * k * spring.norm_squared();
        t.ball_normal += n * fn_mag;
        t.ball_friction += ft;
        t.active += 1;
    }
    st.node_history.commit();

    // pass 2: points along the strings against the ball's faces, the closest face of
    // each point. The pairs are sorted by (element, face), so an element's faces are
    // one run; each of its points keeps its closest face (ties: the lower face), and
    // the points come out in key order. Every point of a face lies within `rho` of its
    // centroid c, so |p - c| - rho bounds the distance from below: the faces are tried
    // nearest bound first and the search stops at a bound past the best distance, or
    // past `reach`, beyond which no face can touch the point (|depth| < depth_limit and
    // lateral < r below). The chosen face and its distance are those of a full search.
    let per = bs.points_per_element;
    let reach = bs.depth_limit + 2.0 * cables.strings.iter().map(|s| s.diameter).fold(0.0, f64::max);
    let pairs = &st.point_candidates.pairs;
    let mut runs: Vec<(usize, usize)> = Vec::new();
    let mut start = 0;
    while start < pairs.len() {
        let e = pairs[start][0];
        let end = start + pairs[start..].iter().take_while(|p| p[0] == e).count();
        runs.push((start, end));
        start = end;
    }
    // the runs are independent; collected in run order, so the list (and every
    // force sum below) is the same for any thread count
    let points: Vec<_> = runs
        .par_iter()
        .map(|&(start, end)| closest_faces(cables, bs, x, &pairs[start..end], reach))
        .collect::<Vec<_>>()
        .concat();
    for &(k_id, _, e, s, f, n, w) in &points {
        let [a, b] = cables.cable_nodes[e].map(|i| i as usize);
        let p = x[a] * (1.0 - s) + x[b] * s;
        let face = bs.ball_faces[f].map(|i| i as usize);
        let cp: Vec3 = (0..4).map(|k| x[face[k]] * w[k]).sum();
        let r = cables.radius(e);
        let d = p - cp;
        let depth = d.dot(&n);
        let gap = depth - r;
        // a point whose closest point is on the face's rim, off to the side, is not
        // under this face even when it lies behind the face's plane
        let lateral = (d - n * depth).norm();
        if gap >= 0.0 || gap < -bs.depth_limit || lateral > r {
            continue;
        }
        let string = cables.cable_string[e] as usize;
        let k = bs.penalty_scale * bs.ball_node_mass.min(bs.string_mass[string]) / dt2 / per as f64;
        let fn_mag = -k * gap;
        let face_dx: Vec3 = (0..4).map(|k| dx[face[k]] * w[k]).sum();
        let rel = dx[a] * (1.0 - s) + dx[b] * s - face_dx;
        let slip = rel - n * rel.dot(&n);
        let old = st.point_history.get(k_id);
        let mut spring = carried_spring(old, n);
        let (ft, dissipated) = coulomb(&mut spring, slip, fn_mag, k, bs.friction);
        let fs = n * fn_mag + ft;
        force[a] += fs * (1.0 - s);
        force[b] += fs * s;
        for k in 0..4 {
            force[face[k]] -= fs * w[k];
        }
        st.point_history.put(Remembered { key: k_id, spring, normal: n });
        st.dissipated += dissipated;
        t.dissipated += dissipated;
        t.penalty_energy += 0.5 * k * gap * gap;
        t.stick_energy += 0.5 * k * spring.norm_squared();
        t.ball_normal -= n * fn_mag;
        t.ball_friction -= ft;
        t.active += 1;
    }
    st.point_history.commit();
    t
}
