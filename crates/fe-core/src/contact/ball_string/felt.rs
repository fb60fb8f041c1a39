//! Pass 3 of the ball–string contact: the felt against itself. Where the felt folds
//! hard over a string its outer surface can meet itself and, with nothing between,
//! pass through itself, the more so the finer the ball
//! (docs/notes/2026-12-25-felt-self-contact.md). Each outer node is tested against
//! the outer faces it is not a corner of. A node that came from in front of a face
//! (its projection inside one of the face's four triangles about its centroid) and is
//! now behind it, at most `depth_limit` deep, is pushed back out along the triangle's
//! normal by a penalty on the depth, κ_A·Aᵢ (pass 1's spring: the plane's stiffness per
//! unit area times the node's share of the surface, so its compliance follows neither
//! mesh nor step); the face's nodes take the reaction at the projection by their
//! weights there, so the pass adds no force and no moment to the ball. One contact per
//! node, at its shallowest face; frictionless. A node that lies behind a face without
//! having come through it (in the same fold, inside the felt) is left alone: that is
//! why a pair opens only from in front, or from a contact the node already had.

use super::{BallStringContact, BallStringState};
use crate::contact::history::{key, ContactTotals};
use crate::contact::surface::closest_on_face;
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

/// The felt's self-contact forces [N] into `force` at positions `x` [m], added to the
/// totals `t` (their penalty energy; the force on the ball as a whole is nil).
pub(super) fn felt_forces(bs: &BallStringContact, st: &mut BallStringState, x: &[Vec3], force: &mut [Vec3], mut t: ContactTotals) -> ContactTotals {
    let mut planes = std::mem::take(&mut st.felt_planes);
    planes.clear();
    planes.extend(bs.surface.faces.iter().map(|q| face_plane(q.map(|i| x[i as usize]))));
    // pairs in front of their face, or in contact, at this evaluation: the next one's history
    let mut tracked = Vec::with_capacity(st.felt_tracked.len());
    let mut touching = Vec::with_capacity(st.felt_touching.len());
    let pairs = &st.felt_candidates.pairs;
    let mut start = 0;
    while start < pairs.len() {
        let q = pairs[start][0];
        let end = start + pairs[start..].iter().take_while(|p| p[0] == q).count();
        let node = bs.ball_nodes[q as usize];
        let i = node as usize;
        let was_touching = st.felt_touching.binary_search(&node).is_ok();
        // (gap, face, triangle normal, weights of the face's nodes) of the shallowest contact
        let mut best: Option<(f64, usize, Vec3, [f64; 4])> = None;
        for &[_, f] in &pairs[start..end] {
            let pl = &planes[f as usize];
            let d = x[i] - pl.centre;
            let height = d.dot(&pl.normal);
            // the triangles lie within the warp of the face's plane and within its reach of
            // the centroid: a node farther above, deeper than the limit or off it meets none
            if height > pl.reach || height < -(bs.depth_limit + pl.warp) || (d - pl.normal * height).norm() > pl.reach {
                continue;
            }
            let corners = bs.surface.faces[f as usize].map(|n| x[n as usize]);
            let c = closest_on_face(x[i], corners, pl.centre);
            if c.triangle_weights.iter().any(|&w| !(w > 0.0)) {
                continue; // on a triangle's edge or corner: no projection inside one
            }
            let at = corners[0] * c.weights[0] + corners[1] * c.weights[1] + corners[2] * c.weights[2] + corners[3] * c.weights[3];
            let gap = (x[i] - at).dot(&c.normal);
            let k_id = key(node, f);
            if gap >= 0.0 {
                tracked.push(k_id);
            } else if gap >= -bs.depth_limit && (was_touching || st.felt_tracked.binary_search(&k_id).is_ok()) {
                tracked.push(k_id);
                if best.map_or(true, |b| gap > b.0) {
                    best = Some((gap, f as usize, c.normal, c.weights));
                }
            }
        }
        if let Some((gap, f, n, w)) = best {
            let k = bs.node_stiffness[i];
            let push = n * (-k * gap);
            force[i] += push;
            for (a, &corner) in bs.surface.faces[f].iter().enumerate() {
                force[corner as usize] -= push * w[a];
            }
            t.penalty_energy += 0.5 * k * gap * gap;
            t.active += 1;
            touching.push(node);
            st.felt_contacts += 1;
        }
        start = end;
    }
    tracked.sort_unstable();
    touching.sort_unstable();
    st.felt_tracked = tracked;
    st.felt_touching = touching;
    st.felt_planes = planes;
    t
}

#[cfg(test)]
mod tests;
