//! Pass 2 of the ball–string contact: points along the strings (the nodes and
//! `points_per_element − 1` points between them) against the ball's outer faces,
//! each quad split into four triangles about its centroid; one contact per point,
//! whose gap is the smooth minimum (`contact::smooth_min`) of the point's distances
//! to the triangles near it, pushing the string out along that gap's gradient.

use rayon::prelude::*;

use super::{BallStringContact, BallStringState, RuleEvents};
use crate::contact::history::{CarriedContact, ContactTotals};
use crate::contact::penalty::contact_force;
use crate::contact::smooth_min::smooth_min_of;
use crate::contact::surface::Closest;
use crate::element::cable::Cables;
use crate::Vec3;
use search::{closest_faces, Scratch};

mod projection;
mod search;

/// A ball face at the step's positions: its nodes, centroid, and what bounds it:
/// the largest centroid–node distance `rho` [m], and a unit normal `normal` (of the
/// diagonals) with the nodes' largest offsets from the centroid along it, `warp`
/// [m], and across it, `rho_lateral` [m]. The face's four triangles about the
/// centroid lie in the hull of the centroid and the nodes, so inside the ball of
/// radius `rho` and inside the disc-shaped cylinder of radius `rho_lateral` and
/// half-height `warp`: the distance to either set bounds the distance to the face
/// from below (`FaceShape::bound`).
#[derive(Debug, Clone, Copy)]
pub(super) struct FaceShape {
    quad: [Vec3; 4],
    centre: Vec3,
    rho: f64,
    normal: Vec3,
    warp: f64,
    rho_lateral: f64,
}

impl FaceShape {
    pub(super) fn of(bs: &BallStringContact, x: &[Vec3], f: u32) -> Self {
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

/// Width [m] of the smooth minimum for a string of radius `r` [m]: a tenth of the
/// radius. The creases' energy error is gone at that width, and the shots' rebound
/// does not change below it (docs/notes/2026-12-24-smooth-contact-gap.md).
pub(super) fn blend_width(r: f64) -> f64 {
    0.1 * r
}

/// Farthest [m] a point of a string of radius `r` [m] can be from its closest face
/// and still be pushed by it (pass 2: inside the ball at most `depth_limit − r`,
/// outside it less than `r` plus the blend width, within which the smooth minimum
/// can lie below the least distance), with a margin far above the rounding of the
/// distance as each side computes it.
fn contact_reach(depth_limit: f64, r: f64) -> f64 {
    (depth_limit - r).max(r + blend_width(r)) * (1.0 + 1e-9) + 1e-9
}

/// A triangle near a contact point: its face, the weights of the face's nodes at
/// its closest point [-], the distance [m] and the unit direction from there to
/// the point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Near {
    face: u32,
    weights: [f64; 4],
    distance: f64,
    direction: Vec3,
}

/// A contact point of pass 2: `along` [-] of cable `element`, with its closest
/// point on ball `face` and the triangles within the blend width of that distance,
/// `near[start..end]` of the pass's list.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Point {
    key: u64,
    element: usize,
    along: f64,
    face: usize,
    closest: Closest,
    near: (u32, u32),
}

/// The gap [m] (negative: penetration) between the surface of the string at
/// `point` and the ball's surface, and its side (+1 outside, −1 inside), when pass 2
/// pushes the point; None when it does not. `blended` is the smooth minimum of the
/// point's distances to the triangles near it [m]; `old` is the point's contact of
/// the last step, if it had one.
///
/// Outside, the gap is that smooth minimum less the string's radius, and the push
/// is its gradient: conservative, since it has no kink where the closest point
/// moves from one flank of a crease of the felt to the other (the least distance
/// has one there). Inside (the felt folded over the string), the gap is minus the
/// distance to the closest point less the radius, pushed along that direction.
///
/// The sign is the hard part: the felt, with no contact of its own, folds through
/// itself where it wraps round a string, and there no test of the surface alone
/// tells a side that stays put. So a contact takes its side from its own history
/// (see `gap_on_kept_side`), and a new contact opens only from outside
/// (`Surface::outside`), at most half a radius deep: deeper than a step's approach,
/// and a deeper first gap is penalty energy that no work stored.
fn pushed_gap(cables: &Cables, bs: &BallStringContact, x: &[Vec3], point: &Point, blended: f64, old: Option<&CarriedContact>, rules: &mut RuleEvents) -> Option<(f64, f64, Vec3)> {
    let [a, b] = cables.cable_nodes[point.element].map(|i| i as usize);
    let p = x[a] * (1.0 - point.along) + x[b] * point.along;
    let (distance, direction) = bs.surface.unsigned(x, p, point.face, &point.closest);
    let outside = || bs.surface.outside(x, point.face, &point.closest, distance, direction);
    let (gap, side) = gap_on_kept_side(distance, blended, cables.radius(point.element), bs.depth_limit, old.map(|o| o.gap), outside, rules)?;
    Some((gap, side, direction))
}

/// The side rule of `pushed_gap` for a point at `distance` [m] from its closest point
/// on the ball and at the smooth minimum `blended` [m] of its distances, for a
/// string of radius `r` [m], with the gap [m] of the last step `last_gap`; returns
/// the gap and the side.
///
/// Near the surface (within `r`/4, more than a step's motion) the surface's own
/// test tells the side: there a point can pass through the surface in a step, and
/// there the folds of the felt are not. Farther out a contact keeps its side, so a
/// point that the test would move to the other side at a distance was not moved
/// there by its motion. Without a last step the point must lie `outside` and at
/// most `r`/2 deep. `rules` counts the refused openings, the contacts dropped past
/// `depth_limit` and those kept inside.
fn gap_on_kept_side(distance: f64, blended: f64, r: f64, depth_limit: f64, last_gap: Option<f64>, outside: impl FnOnce() -> bool, rules: &mut RuleEvents) -> Option<(f64, f64)> {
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
        None => {
            // within half a radius of the surface, or inside the ball: penetrating either way
            rules.refused_open += 1;
            return None;
        }
    };
    let gap = if side > 0.0 { blended - r } else { -distance - r };
    if gap < -depth_limit {
        rules.past_depth += 1;
        return None;
    }
    if gap < 0.0 && side < 0.0 {
        rules.felt_folded += 1;
    }
    (gap < 0.0).then_some((gap, side))
}

/// Face contact forces [N] into `force`, added to the totals `t`.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(super) fn face_forces(
    cables: &Cables,
    bs: &BallStringContact,
    st: &mut BallStringState,
    x: &[Vec3],
    dx: &[Vec3],
    force: &mut [Vec3],
    t: ContactTotals,
) -> ContactTotals {
    face_forces_by(closest_faces, cables, bs, st, x, dx, force, t)
}

/// `face_forces` with the closest faces of each run found by `search`
/// (`closest_faces`, or in the tests the search it replaced).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn face_forces_by<S>(
    search: S,
    cables: &Cables,
    bs: &BallStringContact,
    st: &mut BallStringState,
    x: &[Vec3],
    dx: &[Vec3],
    force: &mut [Vec3],
    mut t: ContactTotals,
) -> ContactTotals
where
    S: Fn(&Cables, &BallStringContact, &[Vec3], &[[u32; 2]], &[u32], &[FaceShape], f64, f64, &mut Scratch, &mut Vec<Point>, &mut Vec<Near>) + Sync,
{
    // The pairs are sorted by (element, face), so an element's faces are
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
    let mut triangles = std::mem::take(&mut st.triangles);
    triangles.clear();
    let found: Vec<(Vec<Point>, Vec<Near>)> = st
        .point_runs
        .par_iter()
        .with_min_len(8)
        .fold(
            || (Scratch::default(), Vec::new(), Vec::new()),
            |(mut scratch, mut found, mut near), &(start, end)| {
                let (start, end) = (start as usize, end as usize);
                let r = cables.radius(pairs[start][0] as usize);
                let reach = contact_reach(bs.depth_limit, r).min(search_reach);
                search(cables, bs, x, &pairs[start..end], &slots[start..end], &shapes, reach, blend_width(r), &mut scratch, &mut found, &mut near);
                (scratch, found, near)
            },
        )
        .map(|(_, found, near)| (found, near))
        .collect();
    for (f, near) in found {
        let offset = triangles.len() as u32;
        points.extend(f.into_iter().map(|p| Point { near: (p.near.0 + offset, p.near.1 + offset), ..p }));
        triangles.extend(near);
    }
    st.face_shapes = shapes;
    let mut blend = Vec::new();
    for point in &points {
        let old = st.point_history.get(point.key);
        let (e, s) = (point.element, point.along);
        let r = cables.radius(e);
        let near = &triangles[point.near.0 as usize..point.near.1 as usize];
        blend.resize(near.len(), 0.0);
        let blended = smooth_min_of(near.iter().map(|t| t.distance), blend_width(r), &mut blend);
        let Some((gap, side, direction)) = pushed_gap(cables, bs, x, point, blended, old, &mut st.rules) else {
            continue;
        };
        // the push on the string is −k·gap along the gap's gradient: outside, the
        // weighted sum of the near triangles' directions, each triangle taking its
        // weight of the reaction; inside, the closest point's direction alone
        let inside = [Near { face: point.face as u32, weights: point.closest.weights, distance: 0.0, direction: -direction }];
        let (parts, shares): (&[Near], &[f64]) = if side > 0.0 { (near, &blend) } else { (&inside, &[1.0]) };
        let gradient: Vec3 = parts.iter().zip(shares).map(|(t, c)| t.direction * *c).sum();
        let length = gradient.norm();
        if !(length > 0.0) {
            continue;
        }
        let [a, b] = cables.cable_nodes[e].map(|i| i as usize);
        let k = bs.stiffness_per_length * cables.cable_rest_length[e] / per as f64;
        let mut face_dx = Vec3::zeros();
        for (t, c) in parts.iter().zip(shares) {
            let nodes = bs.surface.faces[t.face as usize];
            face_dx += (0..4).map(|m| dx[nodes[m] as usize] * (t.weights[m] * c)).sum::<Vec3>();
        }
        let rel = dx[a] * (1.0 - s) + dx[b] * s - face_dx;
        // the normal force −k·gap·∇gap as a unit normal and the gap scaled by |∇gap|;
        // the contact carries the gap itself, whose ½k·gap² is the stored energy
        let mut c = contact_force(point.key, old, gradient / length, gap * length, k, rel, bs.friction);
        c.carried.gap = gap;
        if old.is_none() && gap < -bs.dropped_depth {
            st.opened += 0.5 * k * gap * gap;
        }
        let fs = c.total();
        force[a] += fs * (1.0 - s);
        force[b] += fs * s;
        for (t, share) in parts.iter().zip(shares) {
            let f = t.direction * (-k * gap * share) + c.friction * *share;
            let nodes = bs.surface.faces[t.face as usize];
            for m in 0..4 {
                force[nodes[m] as usize] -= f * t.weights[m];
            }
        }
        st.point_history.put(c.carried);
        st.dissipated += c.dissipated;
        t.add(&c);
        t.ball_normal -= c.normal;
        t.ball_friction -= c.friction;
    }
    st.triangles = triangles;
    st.released += st.point_history.commit(bs.dropped_depth);
    st.points = points;
    t
}

#[cfg(test)]
mod tests;
