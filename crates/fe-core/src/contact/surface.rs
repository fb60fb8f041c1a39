//! The ball's outer surface as a closed mesh of triangles: each quad face split into
//! four about its centroid. It gives the closest point of a face to a point and
//! the side of the surface the point lies on, from the angle-weighted pseudo-normal
//! of the closest point's vertex, edge or triangle (Bærentzen & Aanæs, "Signed
//! distance computation using the angle weighted pseudonormal", IEEE TVCG 11, 2005).
//! That test is exact for any closed, oriented, non-intersecting mesh, however
//! sharply it is folded; the normal of the closest triangle alone calls a point
//! outside a fold "inside" once the fold is sharper than a right angle, which the
//! felt is when it wraps round a string.

use crate::contact::closest::point_triangle;
use crate::error::ModelError;
use crate::Vec3;

/// The closest point of one quad face to a point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Closest {
    /// Distance [m].
    pub distance: f64,
    /// Unit outward normal of the triangle holding the closest point.
    pub normal: Vec3,
    /// Weights of the quad's four nodes at the closest point [-].
    pub weights: [f64; 4],
    /// Triangle k (centroid, node k, node k+1), 0..4.
    pub triangle: usize,
    /// Barycentric weights in that triangle (centroid, node k, node k+1) [-]; a
    /// zero marks the edge or vertex the closest point lies on.
    pub triangle_weights: [f64; 3],
}

/// Closest point of a quad face (nodes `q`, centroid `c`) to `p`, from the first
/// triangle at the least distance.
pub fn closest_on_face(p: Vec3, q: [Vec3; 4], c: Vec3) -> Closest {
    let weights: [[f64; 3]; 4] = std::array::from_fn(|k| point_triangle(p, c, q[k], q[(k + 1) % 4]));
    let squared: [f64; 4] = std::array::from_fn(|k| {
        let w = weights[k];
        (p - (c * w[0] + q[k] * w[1] + q[(k + 1) % 4] * w[2])).norm_squared()
    });
    let least = squared.iter().copied().fold(f64::INFINITY, |m, d| if d < m { d } else { m });
    // the root is monotone, so only a triangle within rounding of the least squared
    // distance can share the least distance; the first of those wins, as in a scan
    // of the roots of all four
    let mut best: Option<(f64, usize)> = None;
    for k in 0..4 {
        if squared[k] <= least * (1.0 + 1e-12) {
            let d = squared[k].sqrt();
            if best.map_or(true, |(bd, _)| d < bd) {
                best = Some((d, k));
            }
        }
    }
    let Some((distance, k)) = best else {
        return Closest { distance: f64::INFINITY, normal: Vec3::z(), weights: [0.25; 4], triangle: 0, triangle_weights: [1.0, 0.0, 0.0] };
    };
    let w = weights[k];
    Closest { distance, normal: triangle_normal(q, c, k).normalize(), weights: face_weights(k, w), triangle: k, triangle_weights: w }
}

/// The weights of a face's four nodes [-] at the point of its triangle k (centroid,
/// node k, node k+1) with barycentric weights `w` there: the centroid's share spread
/// evenly over the four.
#[inline]
pub fn face_weights(k: usize, w: [f64; 3]) -> [f64; 4] {
    let mut weights = [0.25 * w[0]; 4];
    weights[k] += w[1];
    weights[(k + 1) % 4] += w[2];
    weights
}

/// Distance [m] from `p` to each of the four triangles of a quad face (nodes `q`,
/// centroid `c`), with the weights of the quad's nodes at each closest point [-].
pub fn face_triangles(p: Vec3, q: [Vec3; 4], c: Vec3) -> [(f64, [f64; 4]); 4] {
    std::array::from_fn(|k| {
        let w = point_triangle(p, c, q[k], q[(k + 1) % 4]);
        ((p - (c * w[0] + q[k] * w[1] + q[(k + 1) % 4] * w[2])).norm(), face_weights(k, w))
    })
}

/// Area [m²] of the quad `p` (corners in order), ½|d₁ × d₂| of its diagonals: exact
/// for a plane quad, the mean of its projections for a warped one.
#[inline]
pub fn quad_area(p: [Vec3; 4]) -> f64 {
    0.5 * (p[2] - p[0]).cross(&(p[3] - p[1])).norm()
}

/// Outward normal of triangle k of a face, of length twice its area [m²].
#[inline]
fn triangle_normal(q: [Vec3; 4], c: Vec3, k: usize) -> Vec3 {
    (q[k] - c).cross(&(q[(k + 1) % 4] - c))
}

/// Angle [rad] between `u` and `v`.
#[inline]
fn angle(u: Vec3, v: Vec3) -> f64 {
    u.cross(&v).norm().atan2(u.dot(&v))
}

/// Unit normal of triangle k of a face times its angle at `corner` [rad]: the
/// centroid (`None`) or node j of the quad.
fn weighted(q: [Vec3; 4], c: Vec3, k: usize, corner: Option<usize>) -> Vec3 {
    let n = triangle_normal(q, c, k);
    let length = n.norm();
    if !(length > 0.0) {
        return Vec3::zeros();
    }
    let (a, b) = (q[k], q[(k + 1) % 4]);
    let alpha = match corner {
        None => angle(a - c, b - c),
        Some(j) if j == k => angle(b - a, c - a),
        Some(_) => angle(c - b, a - b),
    };
    n * (alpha / length)
}

/// A closed surface of quad faces, oriented outwards, with what the side test needs:
/// the face across each edge and the faces round each node.
#[derive(Debug, Clone)]
pub struct Surface {
    /// Quads [node indices], oriented outwards.
    pub faces: Vec<[u32; 4]>,
    /// The face across edge k (node k → node k+1) of each face and that edge's index
    /// in it.
    across: Vec<[(u32, u8); 4]>,
    /// Faces round each node, with the node's corner in them: `fan[fan_start[i]..fan_start[i + 1]]`.
    fan_start: Vec<u32>,
    fan: Vec<(u32, u8)>,
}

impl Surface {
    /// The surface of `faces` (each oriented outwards) on `node_count` nodes; every
    /// edge must be shared by exactly two faces, running opposite ways.
    pub fn new(faces: Vec<[u32; 4]>, node_count: usize) -> Result<Self, ModelError> {
        let mut edges: Vec<(u32, u32, u32, u8)> = Vec::with_capacity(4 * faces.len());
        for (f, q) in faces.iter().enumerate() {
            for k in 0..4 {
                edges.push((q[k], q[(k + 1) % 4], f as u32, k as u8));
            }
        }
        edges.sort_unstable();
        let mut across = vec![[(u32::MAX, 0u8); 4]; faces.len()];
        for &(a, b, f, k) in &edges {
            let twin = edges.binary_search_by(|e| (e.0, e.1).cmp(&(b, a))).ok().map(|i| edges[i]);
            let same = edges.partition_point(|e| (e.0, e.1) < (a, b));
            let repeated = edges.get(same + 1).is_some_and(|e| (e.0, e.1) == (a, b));
            match twin {
                Some((_, _, g, j)) if !repeated => across[f as usize][k as usize] = (g, j),
                _ => {
                    return Err(ModelError(format!(
                        "ball surface edge {a}→{b} of face {f} is not shared with exactly one face running {b}→{a}: the outer surface must be closed and oriented"
                    )))
                }
            }
        }
        let mut fan_start = vec![0u32; node_count + 1];
        for q in &faces {
            for &i in q {
                fan_start[i as usize + 1] += 1;
            }
        }
        for i in 0..node_count {
            fan_start[i + 1] += fan_start[i];
        }
        let mut fill = fan_start.clone();
        let mut fan = vec![(0u32, 0u8); 4 * faces.len()];
        for (f, q) in faces.iter().enumerate() {
            for (j, &i) in q.iter().enumerate() {
                fan[fill[i as usize] as usize] = (f as u32, j as u8);
                fill[i as usize] += 1;
            }
        }
        Ok(Self { faces, across, fan_start, fan })
    }

    /// Each node's share of the surface [m²] at positions `x` [m] times `per_area`
    /// (a stiffness per unit area [N/m³] gives each node's spring [N/m]), by node
    /// index (0 off the surface): a quarter of every face it is a corner of, each
    /// quarter scaled before it is summed.
    pub fn node_areas(&self, x: &[Vec3], per_area: f64) -> Vec<f64> {
        let mut area = vec![0.0; self.fan_start.len() - 1];
        for q in &self.faces {
            let quarter = per_area * (0.25 * quad_area(q.map(|i| x[i as usize])));
            q.iter().for_each(|&i| area[i as usize] += quarter);
        }
        area
    }

    fn quad(&self, x: &[Vec3], f: usize) -> ([Vec3; 4], Vec3) {
        let q = self.faces[f].map(|i| x[i as usize]);
        (q, (q[0] + q[1] + q[2] + q[3]) * 0.25)
    }

    /// Angle-weighted pseudo-normal (not unit) at the closest point `at` of face `f`
    /// at positions `x` [m]: the outward direction whose sign against the vector from
    /// the closest point tells inside from outside.
    pub fn pseudo_normal(&self, x: &[Vec3], f: usize, at: &Closest) -> Vec3 {
        let (q, c) = self.quad(x, f);
        let k = at.triangle;
        let (next, prev) = ((k + 1) % 4, (k + 3) % 4);
        let unit = |q: [Vec3; 4], c: Vec3, k: usize| triangle_normal(q, c, k).try_normalize(0.0).unwrap_or_else(Vec3::zeros);
        match at.triangle_weights.map(|w| w == 0.0) {
            // the centroid: the face's four triangles
            [false, true, true] => (0..4).map(|j| weighted(q, c, j, None)).sum(),
            // node k or node k+1: every triangle round it
            [true, false, true] => self.node_normal(x, self.faces[f][k]),
            [true, true, false] => self.node_normal(x, self.faces[f][next]),
            // the quad's edge k, shared with the face across it
            [true, false, false] => {
                let (g, j) = self.across[f][k];
                let (qg, cg) = self.quad(x, g as usize);
                unit(q, c, k) + unit(qg, cg, j as usize)
            }
            // an edge from the centroid: to node k+1 (triangles k, k+1) or node k (k−1, k)
            [false, true, false] => unit(q, c, k) + unit(q, c, next),
            [false, false, true] => unit(q, c, k) + unit(q, c, prev),
            _ => at.normal,
        }
    }

    fn node_normal(&self, x: &[Vec3], node: u32) -> Vec3 {
        let (start, end) = (self.fan_start[node as usize] as usize, self.fan_start[node as usize + 1] as usize);
        self.fan[start..end]
            .iter()
            .map(|&(g, j)| {
                let (q, c) = self.quad(x, g as usize);
                let j = j as usize;
                weighted(q, c, j, Some(j)) + weighted(q, c, (j + 3) % 4, Some(j))
            })
            .sum()
    }

    /// Distance [m] from `p` to its closest point `at` on face `f`, and the unit
    /// direction from that point to `p` (the triangle's normal where they meet).
    pub fn unsigned(&self, x: &[Vec3], p: Vec3, f: usize, at: &Closest) -> (f64, Vec3) {
        let cp: Vec3 = (0..4).map(|k| x[self.faces[f][k] as usize] * at.weights[k]).sum();
        let d = p - cp;
        let distance = d.norm();
        (distance, if distance > 0.0 { d / distance } else { at.normal })
    }

    /// Whether a point at `distance` [m] from its closest point `at` on face `f`, in
    /// the unit `direction` from there (both from `unsigned`), lies outside; on the
    /// surface counts as outside.
    pub fn outside(&self, x: &[Vec3], f: usize, at: &Closest, distance: f64, direction: Vec3) -> bool {
        !(distance > 0.0 && direction.dot(&self.pseudo_normal(x, f, at)) < 0.0)
    }

    /// Signed distance [m] (negative inside) from `p` to the surface through its
    /// closest point `at` on face `f`, and the unit outward direction that is its
    /// gradient.
    pub fn signed(&self, x: &[Vec3], p: Vec3, f: usize, at: &Closest) -> (f64, Vec3) {
        let (distance, direction) = self.unsigned(x, p, f, at);
        if self.outside(x, f, at, distance, direction) {
            (distance, direction)
        } else {
            (-distance, -direction)
        }
    }
}

#[cfg(test)]
pub(crate) mod tests;
