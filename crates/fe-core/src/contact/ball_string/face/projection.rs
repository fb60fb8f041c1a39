//! The projections of a string point onto a ball face's four triangles, computed
//! once and read twice: for the face's closest point (`closest`, the rule of
//! `surface::closest_on_face`) and for the triangles near the point (the
//! distances and weights of `surface::face_triangles`). Every value is the same
//! floating-point expression, in the same order, as in those two functions, so
//! the results are theirs to the bit (`tests::projections_match_the_surface_functions_bit_for_bit`).

use crate::contact::closest::point_triangle;
use crate::contact::surface::{face_weights, Closest};
use crate::Vec3;

/// The closest point of a point to triangle k (centroid, node k, node k+1) of a
/// face: its squared distance and distance [m], the weights of the face's four
/// nodes there [-] and its barycentric weights in the triangle [-].
#[derive(Debug, Clone, Copy)]
pub(super) struct Projection {
    pub squared: f64,
    pub distance: f64,
    pub weights: [f64; 4],
    pub triangle_weights: [f64; 3],
}

/// The projections of `p` onto the four triangles of the face with nodes `q` and
/// centroid `c`.
#[inline]
pub(super) fn project(p: Vec3, q: [Vec3; 4], c: Vec3) -> [Projection; 4] {
    std::array::from_fn(|k| {
        let w = point_triangle(p, c, q[k], q[(k + 1) % 4]);
        let squared = (p - (c * w[0] + q[k] * w[1] + q[(k + 1) % 4] * w[2])).norm_squared();
        let weights = face_weights(k, w);
        // `norm()` is `norm_squared().sqrt()`
        Projection { squared, distance: squared.sqrt(), weights, triangle_weights: w }
    })
}

/// The closest of the four projections, as (distance [m], triangle), by the rule
/// of `closest_on_face`: the least squared distance, then among the triangles
/// within rounding of it the first at the least distance; None when no distance
/// compares (all NaN), where `closest_on_face` gives an infinite distance.
#[inline]
pub(super) fn closest_triangle(t: &[Projection; 4]) -> Option<(f64, usize)> {
    let least = t.iter().map(|t| t.squared).fold(f64::INFINITY, |m, d| if d < m { d } else { m });
    let mut best: Option<(f64, usize)> = None;
    for (k, t) in t.iter().enumerate() {
        if t.squared <= least * (1.0 + 1e-12) && best.map_or(true, |(bd, _)| t.distance < bd) {
            best = Some((t.distance, k));
        }
    }
    best
}

/// The face's closest point, as `closest_on_face` gives it, from the projection
/// onto its closest triangle `k` (from `closest_triangle`) of the face with nodes `q` and
/// centroid `c`.
#[inline]
pub(super) fn closest_point(t: &Projection, k: usize, q: [Vec3; 4], c: Vec3) -> Closest {
    let normal = (q[k] - c).cross(&(q[(k + 1) % 4] - c)).normalize();
    Closest { distance: t.distance, normal, weights: t.weights, triangle: k, triangle_weights: t.triangle_weights }
}

#[cfg(test)]
mod tests;
