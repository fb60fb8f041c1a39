//! The search of pass 2 for each string point's closest face and the triangles
//! near it.

use super::projection::{closest_point, closest_triangle, project, Projection};
use super::{BallStringContact, FaceShape, Near, Point};
use crate::element::cable::Cables;
use crate::Vec3;

/// Scratch of `closest_faces`, kept across a thread's runs: the faces in reach
/// of a point with their bounds, and its projections onto the faces tried so
/// far, `projections[i]` onto the face of `order[i]`.
#[derive(Debug, Default)]
pub(super) struct Scratch {
    pub(super) order: Vec<(f64, usize)>,
    pub(super) projections: Vec<[Projection; 4]>,
}

/// The closest face (within `reach` [m]) of each contact point of one element, from
/// its candidate pairs `run` (element, face) with their faces' `slots` in `shapes`,
/// in point order, with the triangles (into `near`) whose distance lies within the
/// blend width `width` [m] of the least.
///
/// Each face tried is projected once: the search for the closest face and the
/// gathering of the near triangles both walk the faces in bound order, each a
/// prefix of it, so the second reads the projections the first made and makes
/// those past them.
#[allow(clippy::too_many_arguments)]
pub(super) fn closest_faces(
    cables: &Cables,
    bs: &BallStringContact,
    x: &[Vec3],
    run: &[[u32; 2]],
    slots: &[u32],
    shapes: &[FaceShape],
    reach: f64,
    width: f64,
    scratch: &mut Scratch,
    points: &mut Vec<Point>,
    near: &mut Vec<Near>,
) {
    let per = bs.points_per_element;
    let e = run[0][0] as usize;
    let [a, b] = cables.cable_nodes[e].map(|n| x[n as usize]);
    let Scratch { order, projections } = scratch;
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
        projections.clear();
        // (distance, face, its place in `order`, triangle)
        let mut best: Option<(f64, usize, usize, usize)> = None;
        for &(bound, k) in order.iter() {
            if bound > reach || best.is_some_and(|(d, ..)| bound > d) {
                break;
            }
            let f = run[k][1] as usize;
            let face = &shapes[slots[k] as usize];
            let at = project(p, face.quad, face.centre);
            projections.push(at);
            // no triangle at a comparable distance: `closest_on_face`'s infinite one
            let Some((distance, triangle)) = closest_triangle(&at) else {
                continue;
            };
            if distance <= reach && best.map_or(true, |(bd, bf, ..)| distance < bd || (distance == bd && f < bf)) {
                best = Some((distance, f, projections.len() - 1, triangle));
            }
        }
        let Some((least, face, i, triangle)) = best else {
            continue;
        };
        let shape = &shapes[slots[order[i].1] as usize];
        let closest = closest_point(&projections[i][triangle], triangle, shape.quad, shape.centre);
        // the triangles within the width of the least distance (a face's bound is at
        // most its triangles' distances), in (face, triangle) order: the smooth
        // minimum does not depend on the order, the bits of its sums do
        let start = near.len();
        for (i, &(bound, k)) in order.iter().enumerate() {
            if bound >= least + width {
                break;
            }
            let shape = &shapes[slots[k] as usize];
            if i == projections.len() {
                projections.push(project(p, shape.quad, shape.centre));
            }
            for t in &projections[i] {
                let (distance, weights) = (t.distance, t.weights);
                if distance < least + width {
                    let cp: Vec3 = (0..4).map(|m| shape.quad[m] * weights[m]).sum();
                    let direction = if distance > 0.0 { (p - cp) / distance } else { Vec3::zeros() };
                    near.push(Near { face: run[k][1], weights, distance, direction });
                }
            }
        }
        near[start..].sort_by_key(|t| t.face);
        points.push(Point { key: (e * per + j) as u64, element: e, along: s, face, closest, near: (start as u32, near.len() as u32) });
    }
}
