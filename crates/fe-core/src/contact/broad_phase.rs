//! Broad phase of the string contacts: which (query, primitive) pairs are near
//! enough to be tested exactly.
//!
//! Primitives (string segments, ball faces) go into a parry BVH of their AABBs
//! grown by a skin; every query box (a ball node, a segment, a face) is looked up
//! in it. The pairs land in a fixed-capacity candidate buffer (JAX-MD's neighbour
//! lists): a search that fills it raises the overflow flag, and the buffer is
//! grown and the search repeated, so no contact is ever dropped. The list stays
//! valid until some node has moved half the skin since it was built (a Verlet
//! list), so the search runs every few steps, not every step.

use parry3d_f64::bounding_volume::{Aabb, BoundingVolume};
use parry3d_f64::math::Vector;
use parry3d_f64::partitioning::{Bvh, BvhBuildStrategy};

use crate::Vec3;

/// Axis-aligned box around points `p` [m], grown by `margin` [m] on every side.
pub fn aabb_of(points: &[Vec3], margin: f64) -> Aabb {
    let mut lo = Vec3::repeat(f64::INFINITY);
    let mut hi = Vec3::repeat(f64::NEG_INFINITY);
    for p in points {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    Aabb::new(Vector::new(lo.x - margin, lo.y - margin, lo.z - margin), Vector::new(hi.x + margin, hi.y + margin, hi.z + margin))
}

/// A fixed-capacity buffer of candidate pairs (query index, primitive index).
#[derive(Debug, Clone)]
pub struct Candidates {
    pub pairs: Vec<[u32; 2]>,
    capacity: usize,
    /// Set when a search found more pairs than the capacity.
    pub overflow: bool,
    /// Times the buffer had to grow.
    pub regrowths: usize,
}

impl Candidates {
    pub fn with_capacity(capacity: usize) -> Self {
        Self { pairs: Vec::with_capacity(capacity), capacity: capacity.max(1), overflow: false, regrowths: 0 }
    }

    pub fn capacity(&self) -> usize {
        self.capacity
    }

    #[inline]
    fn push(&mut self, pair: [u32; 2]) {
        if self.pairs.len() < self.capacity {
            self.pairs.push(pair);
        } else {
            self.overflow = true;
        }
    }

    /// Every pair (q, p) with `queries[q]` overlapping `primitives[p]` and `accept(q, p)`,
    /// sorted, so the contact passes visit them in the same order on every run.
    /// Only the primitives that overlap the box around every query go into the tree,
    /// and only the queries that overlap the box around those are looked up: a box
    /// that misses the other side's hull overlaps none of its boxes, and building
    /// the tree is the dearest part of a search (the ball covers a few of the
    /// strings, and the strings a slice of the ball).
    pub fn search(&mut self, primitives: &[Aabb], queries: &[Aabb], accept: impl Fn(u32, u32) -> bool) {
        let hull = |boxes: &mut dyn Iterator<Item = &Aabb>| boxes.fold(Aabb::new_invalid(), |h, b| h.merged(b));
        let query_hull = hull(&mut queries.iter());
        let kept: Vec<u32> = (0..primitives.len() as u32).filter(|&p| primitives[p as usize].intersects(&query_hull)).collect();
        let kept_boxes: Vec<Aabb> = kept.iter().map(|&p| primitives[p as usize]).collect();
        let kept_hull = hull(&mut kept_boxes.iter());
        let tree = Bvh::from_leaves(BvhBuildStrategy::Binned, &kept_boxes);
        loop {
            self.pairs.clear();
            self.overflow = false;
            if !kept.is_empty() {
                for (q, b) in queries.iter().enumerate() {
                    if !b.intersects(&kept_hull) {
                        continue;
                    }
                    for leaf in tree.intersect_aabb(b) {
                        let p = kept[leaf as usize];
                        if accept(q as u32, p) {
                            self.push([q as u32, p]);
                        }
                    }
                }
            }
            if !self.overflow {
                break;
            }
            self.capacity *= 2;
            self.pairs.reserve(self.capacity - self.pairs.len());
            self.regrowths += 1;
        }
        self.pairs.sort_unstable();
    }
}

/// When a candidate list built with skin `skin` [m] has to be rebuilt.
#[derive(Debug, Clone, Default)]
pub struct Verlet {
    /// Positions [m] of the watched nodes when the list was built.
    pub x_built: Vec<Vec3>,
    /// Number of rebuilds so far.
    pub builds: usize,
}

impl Verlet {
    /// True when some watched node of `nodes` moved more than `skin`/2 since the
    /// last build (or nothing was built yet); then the caller rebuilds and calls `built`.
    pub fn stale(&self, x: &[Vec3], nodes: impl Iterator<Item = usize>, skin: f64) -> bool {
        if self.x_built.is_empty() {
            return true;
        }
        let limit = 0.25 * skin * skin;
        nodes.zip(&self.x_built).any(|(i, x0)| (x[i] - x0).norm_squared() > limit)
    }

    pub fn built(&mut self, x: &[Vec3], nodes: impl Iterator<Item = usize>) {
        self.x_built.clear();
        self.x_built.extend(nodes.map(|i| x[i]));
        self.builds += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_every_overlap_even_past_the_capacity() {
        let prims: Vec<Aabb> = (0..50).map(|i| aabb_of(&[Vec3::new(i as f64 * 1e-3, 0.0, 0.0)], 1e-4)).collect();
        let queries: Vec<Aabb> = (0..50).map(|i| aabb_of(&[Vec3::new(i as f64 * 1e-3, 0.0, 0.0)], 1.5e-3)).collect();
        let mut c = Candidates::with_capacity(4);
        c.search(&prims, &queries, |_, _| true);
        // each query reaches its own box and one neighbour on each side (two at the ends)
        assert_eq!(c.pairs.len(), 50 * 3 - 2);
        assert!(c.regrowths > 0 && !c.overflow);
        assert!(c.pairs.windows(2).all(|w| w[0] < w[1]));
        let brute: usize = (0..50i32).map(|q| (0..50i32).filter(|p| (q - p).abs() <= 1).count()).sum();
        assert_eq!(c.pairs.len(), brute);
    }

    #[test]
    fn search_past_the_hulls_finds_the_pairs_of_a_brute_force_scan() {
        // a line of primitives and a cloud of queries that covers part of it and
        // strays off it, so some of each side miss the other side's hull
        let prims: Vec<Aabb> = (0..60).map(|i| aabb_of(&[Vec3::new(i as f64 * 1e-3, 0.0, 0.0), Vec3::new(i as f64 * 1e-3 + 5e-4, 2e-4, 0.0)], 1e-4)).collect();
        let queries: Vec<Aabb> = (0..80)
            .map(|i| {
                let t = i as f64;
                aabb_of(&[Vec3::new(2e-2 + 4e-4 * t, 1e-3 * (0.37 * t).sin(), 6e-4 * (0.23 * t).cos())], 3e-4)
            })
            .collect();
        let mut c = Candidates::with_capacity(8);
        c.search(&prims, &queries, |q, p| (q + p) % 3 != 0);
        let mut brute = Vec::new();
        for (q, b) in queries.iter().enumerate() {
            for (p, a) in prims.iter().enumerate() {
                if b.intersects(a) && (q + p) % 3 != 0 {
                    brute.push([q as u32, p as u32]);
                }
            }
        }
        assert!(!brute.is_empty() && brute.len() < queries.len() * 3);
        assert_eq!(c.pairs, brute);
    }

    #[test]
    fn verlet_list_goes_stale_after_half_the_skin() {
        let mut x = vec![Vec3::zeros(); 3];
        let mut v = Verlet::default();
        assert!(v.stale(&x, 0..3, 1e-3));
        v.built(&x, 0..3);
        x[1].x = 4e-4;
        assert!(!v.stale(&x, 0..3, 1e-3));
        x[1].x = 6e-4;
        assert!(v.stale(&x, 0..3, 1e-3));
    }
}
