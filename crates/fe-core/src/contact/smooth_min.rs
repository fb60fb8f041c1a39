//! A smooth minimum of distances, so that a contact's gap has a continuous gradient.
//!
//! The distance to a faceted surface (the least distance to its triangles) has a
//! kink wherever two triangles are equally near with different directions: in the
//! concave creases that the felt forms round a string. There the penalty force
//! jumps from one flank to the other, and an explicit step that crosses the crease
//! works against a force it did not feel: the contact creates energy (2.5 % of the
//! impact on a spinning 30 m/s shot). The smooth minimum v of distances dⱼ over a
//! width w is the root of
//!
//!   Σⱼ K((dⱼ − v)/w) = 1,   K(a) = (1 − a)² for a < 1, 0 beyond,
//!
//! which is symmetric in the dⱼ, equal to d when only one lies within w of it,
//! continuously differentiable (K is C¹ and decreasing), and local: a distance
//! farther than v + w has no part in it, so one enters or leaves with no jump in v
//! or its gradient. Its gradient is the convex combination
//! ∂v/∂dⱼ = (1 − aⱼ)₊ / Σᵢ (1 − aᵢ)₊, and min dⱼ − w < v ≤ min dⱼ.

/// The smooth minimum of `d` [m] over the width `w` [m] (> 0), with the weight
/// ∂v/∂dⱼ of each distance written into `weights` (same length as `d`, zero for
/// the distances that take no part). `d` must not be empty.
pub fn smooth_min(d: &[f64], w: f64, weights: &mut [f64]) -> f64 {
    smooth_min_of(d.iter().copied(), w, weights)
}

/// `smooth_min` of the distances that `d` yields, read where they lie (each pass
/// clones the iterator): the same operations in the same order, so the same bits.
#[inline]
pub fn smooth_min_of(d: impl Iterator<Item = f64> + Clone, w: f64, weights: &mut [f64]) -> f64 {
    let least = d.clone().fold(f64::INFINITY, f64::min);
    // F(v) = Σ K((dⱼ − v)/w) − 1 is convex and increasing in v, and F(min d) ≥ 0
    // (the least distance gives K(0) = 1): Newton from there falls monotonically
    // onto the root, exactly once the active set settles (F is then quadratic).
    let mut v = least;
    for _ in 0..64 {
        let (mut f, mut slope) = (-1.0, 0.0);
        for dj in d.clone() {
            let b = 1.0 - (dj - v) / w;
            if b > 0.0 {
                f += b * b;
                slope += 2.0 * b / w;
            }
        }
        if f <= 1e-15 {
            break;
        }
        v -= f / slope;
    }
    let mut total = 0.0;
    for (wj, dj) in weights.iter_mut().zip(d) {
        *wj = (1.0 - (dj - v) / w).max(0.0);
        total += *wj;
    }
    for wj in weights.iter_mut() {
        *wj /= total;
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    fn of(d: &[f64], w: f64) -> (f64, Vec<f64>) {
        let mut weights = vec![0.0; d.len()];
        let v = smooth_min(d, w, &mut weights);
        (v, weights)
    }

    #[test]
    fn one_near_distance_is_the_minimum() {
        assert_eq!(of(&[2.0], 0.1), (2.0, vec![1.0]));
        // the others at or beyond the width take no part
        let (v, weights) = of(&[2.0, 2.1, 3.0], 0.1);
        assert!((v - 2.0).abs() < 1e-15 && weights == vec![1.0, 0.0, 0.0], "{v} {weights:?}");
    }

    #[test]
    fn equal_distances_share_the_weight_and_lie_within_the_width() {
        // two equal: 2(1 − a)² = 1, a = 1 − 1/√2
        let (v, weights) = of(&[1.0, 1.0], 0.2);
        assert!((v - (1.0 - 0.2 * (1.0 - 0.5f64.sqrt()))).abs() < 1e-14 && weights == vec![0.5, 0.5]);
        // eight equal (a vertex of the split quads): within w of the minimum
        let (v, weights) = of(&[1.0; 8], 0.2);
        assert!((v - (1.0 - 0.2 * (1.0 - 0.125f64.sqrt()))).abs() < 1e-14 && v > 0.8);
        assert!(weights.iter().all(|&w| (w - 0.125).abs() < 1e-15));
    }

    #[test]
    fn the_order_of_the_distances_does_not_matter() {
        let d = [1.03, 1.0, 1.07, 1.12, 1.01];
        let (v, weights) = of(&d, 0.1);
        let mut reversed = d;
        reversed.reverse();
        let (u, mut back) = of(&reversed, 0.1);
        back.reverse();
        assert!((u - v).abs() < 1e-15, "{u} {v}");
        assert!(weights.iter().zip(&back).all(|(a, b)| (a - b).abs() < 1e-15));
        // the root: Σ K = 1
        let sum: f64 = d.iter().map(|&dj| (1.0 - (dj - v) / 0.1).max(0.0).powi(2)).sum();
        assert!((sum - 1.0).abs() < 1e-12, "{sum}");
    }

    /// Read in place through an iterator, the distances give the slice's minimum
    /// and weights to the bit: random sets, with ties and with distances at the
    /// width's edge.
    #[test]
    fn reading_in_place_gives_the_slices_bits() {
        let mut unit = crate::contact::surface::tests::uniform(0x853c_49e6_748f_ea9b_u64);
        for n in 1..40_000 {
            let w = 1e-4 * (0.5 + unit());
            let pairs: Vec<(u32, f64)> = (0..1 + n % 9)
                .map(|j| {
                    let d = match j % 4 {
                        0 => 1e-3,
                        1 => 1e-3 + w,
                        _ => 1e-3 + 1.5 * w * unit(),
                    };
                    (j as u32, d)
                })
                .collect();
            let d: Vec<f64> = pairs.iter().map(|p| p.1).collect();
            let (mut a, mut b) = (vec![0.0; d.len()], vec![0.0; d.len()]);
            let u = smooth_min(&d, w, &mut a);
            let v = smooth_min_of(pairs.iter().map(|p| p.1), w, &mut b);
            assert_eq!(u.to_bits(), v.to_bits(), "{d:?}");
            assert_eq!(a.iter().map(|x| x.to_bits()).collect::<Vec<_>>(), b.iter().map(|x| x.to_bits()).collect::<Vec<_>>());
        }
    }

    /// Along a path on which one distance falls through the others and a third
    /// comes into the width, v is continuous and its derivative is Σ weightⱼ·dⱼ'
    /// (central differences), with no jump where the minimum changes hands or a
    /// distance enters.
    #[test]
    fn the_gradient_is_the_weights_and_is_continuous() {
        let w = 0.1;
        let path = |t: f64| [1.0 + 0.3 * t, 1.05 - 0.2 * t, 1.2 - 0.6 * t * t];
        let v = |t: f64| of(&path(t), w).0;
        let mut last: Option<f64> = None;
        let h = 1e-6;
        for k in 0..=400 {
            let t = -0.5 + k as f64 * 0.0025;
            let (_, weights) = of(&path(t), w);
            let rates = [0.3, -0.2, -1.2 * t];
            let slope: f64 = weights.iter().zip(rates).map(|(a, b)| a * b).sum();
            let numeric = (v(t + h) - v(t - h)) / (2.0 * h);
            assert!((slope - numeric).abs() < 1e-6, "t = {t}: {slope} against {numeric}");
            if let Some(s) = last {
                assert!((slope - s).abs() < 0.02, "t = {t}: the slope jumps from {s} to {slope}");
            }
            last = Some(slope);
        }
    }
}
