//! Pass 3 of the ball–string contact: the felt against itself. Where the felt folds
//! hard over a string its outer surface can meet itself and, with nothing between,
//! pass through itself, the more so the finer the ball
//! (docs/notes/2026-12-25-felt-self-contact.md). Each outer node is tested against
//! the outer faces it is not a corner of, on each of a face's four triangles about its
//! centroid. A node that was in front of a triangle at the last evaluation (its
//! projection inside it) and is now behind it, at most `depth_limit` deep, or one the
//! face pushed at the last evaluation and is now behind any of its triangles, is pushed
//! back out along that triangle's normal by a penalty on the depth, κ_A·Aᵢ (pass 1's spring: the plane's
//! stiffness per unit area times the node's share of the surface, so its compliance
//! follows neither mesh nor step); the face's nodes take the reaction at the
//! projection by their weights there, so the pass adds no force and no moment to the
//! ball. One push per node, from its shallowest such face; frictionless. A node that
//! lies behind a face without having come through it (in the same fold, inside the
//! felt), or in front of one triangle of a folded face and behind another, is left
//! alone, which is why a contact opens only from in front of its own triangle.

use super::{BallStringContact, BallStringState};
use crate::contact::history::{key, ContactTotals};
use crate::contact::surface::face_weights;
use crate::Vec3;

/// A face's plane for the pair's first test: centroid [m], unit normal of its
/// diagonals [-], the largest distance of its nodes from that plane [m] (its warp) and
/// from its centroid [m] (the face lies within it).
#[derive(Debug, Clone, Copy)]
pub(super) struct FacePlane {
    centre: Vec3,
    normal: Vec3,
    warp: f64,
    reach: f64,
}

fn face_plane(q: [Vec3; 4]) -> FacePlane {
    let centre = (q[0] + q[1] + q[2] + q[3]) * 0.25;
    let normal = (q[2] - q[0]).cross(&(q[3] - q[1])).normalize();
    let warp = q.iter().map(|p| (p - centre).dot(&normal).abs()).fold(0.0, f64::max);
    let reach = q.iter().map(|p| (p - centre).norm()).fold(0.0, f64::max);
    FacePlane { centre, normal, warp, reach }
}

/// Whether ball node `node` [node index] is a corner of face `f`: such pairs are not
/// searched (a node always lies on its own faces).
#[inline]
pub(super) fn is_corner(bs: &BallStringContact, f: usize, node: u32) -> bool {
    bs.surface.faces[f].contains(&node)
}

/// The triangles k of face `q` (centroid `c`) whose inside the projection of `p` falls
/// in: for each, k, the signed height of `p` above its plane [m], its unit outward normal
/// and the weights of the face's four nodes at the projection [-].
fn projections(p: Vec3, q: &[Vec3; 4], c: Vec3) -> impl Iterator<Item = (usize, f64, Vec3, [f64; 4])> + '_ {
    (0..4).filter_map(move |k| {
        let (a, b) = (q[k], q[(k + 1) % 4]);
        let (e1, e2) = (a - c, b - c);
        let n = e1.cross(&e2);
        let area2 = n.norm_squared();
        if !(area2 > 0.0) {
            return None;
        }
        let d = p - c;
        // barycentric weights of the projection on (a, b), the centroid taking the rest
        let (wa, wb) = (d.cross(&e2).dot(&n) / area2, e1.cross(&d).dot(&n) / area2);
        if !(wa > 0.0 && wb > 0.0 && wa + wb < 1.0) {
            return None;
        }
        let unit = n / area2.sqrt();
        Some((k, d.dot(&unit), unit, face_weights(k, [1.0 - wa - wb, wa, wb])))
    })
}

/// The felt's self-contact forces [N] into `force` at positions `x` [m], added to the
/// totals `t` (their penalty energy only: they are no contact of the ball with the
/// strings, and the force on the ball as a whole is nil).
pub(super) fn felt_forces(bs: &BallStringContact, st: &mut BallStringState, x: &[Vec3], force: &mut [Vec3], mut t: ContactTotals) -> ContactTotals {
    let mut planes = std::mem::take(&mut st.felt_planes);
    planes.clear();
    planes.extend(st.felt_faces.iter().map(|&f| face_plane(bs.surface.faces[f as usize].map(|i| x[i as usize]))));
    // the (node, triangle) pairs in front now and the (node, face) pairs pushed now: the
    // next evaluation's history
    let mut in_front = Vec::with_capacity(st.felt_front.len());
    let mut pressed = Vec::with_capacity(st.felt_pressed.len());
    let pairs = &st.felt_candidates.pairs;
    let mut start = 0;
    while start < pairs.len() {
        let q = pairs[start][0];
        let end = start + pairs[start..].iter().take_while(|p| p[0] == q).count();
        let node = bs.ball_nodes[q as usize];
        let i = node as usize;
        // (gap, face, triangle normal, weights of the face's nodes) of the shallowest contact
        let mut best: Option<(f64, u32, Vec3, [f64; 4])> = None;
        for (&[_, f], &slot) in pairs[start..end].iter().zip(&st.felt_slots[start..end]) {
            let pl = &planes[slot as usize];
            let d = x[i] - pl.centre;
            let height = d.dot(&pl.normal);
            // each triangle lies within the warp of the face's plane and its reach of the
            // centroid: a node farther above, deeper than the limit, or farther aside
            // than the reach and its own height meets none of them
            if height > pl.reach || height < -(bs.depth_limit + pl.warp) || (d - pl.normal * height).norm() > pl.reach + height.abs() {
                continue;
            }
            let corners = bs.surface.faces[f as usize].map(|n| x[n as usize]);
            // a node pushed by the face keeps it from triangle to triangle; else it must
            // have been in front of the very triangle it is now behind
            let was_pressed = st.felt_pressed.binary_search(&key(node, f)).is_ok();
            for (k, gap, n, w) in projections(x[i], &corners, pl.centre) {
                let triangle = key(node, 4 * f + k as u32);
                if gap >= 0.0 {
                    in_front.push(triangle);
                } else if gap >= -bs.depth_limit
                    && (was_pressed || st.felt_front.binary_search(&triangle).is_ok())
                    && best.map_or(true, |b| gap > b.0)
                {
                    best = Some((gap, f, n, w));
                }
            }
        }
        if let Some((gap, f, n, w)) = best {
            let k = bs.node_stiffness[i];
            let push = n * (-k * gap);
            force[i] += push;
            for (a, &corner) in bs.surface.faces[f as usize].iter().enumerate() {
                force[corner as usize] -= push * w[a];
            }
            t.penalty_energy += 0.5 * k * gap * gap;
            pressed.push(key(node, f));
            st.felt_contacts += 1;
        }
        start = end;
    }
    in_front.sort_unstable();
    pressed.sort_unstable();
    st.felt_front = in_front;
    st.felt_pressed = pressed;
    st.felt_planes = planes;
    t
}

#[cfg(test)]
mod tests;
