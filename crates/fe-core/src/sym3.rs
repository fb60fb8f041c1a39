//! Closed-form eigen-decomposition of a symmetric 3×3 matrix.
//!
//! Every solid element needs the principal stretches and directions of its left
//! Cauchy–Green tensor each step; an iterative QR solver spent most of the element
//! kernel's time there. This is the non-iterative algorithm of D. Eberly, "A Robust
//! Eigensolver for 3×3 Symmetric Matrices" (Geometric Tools, 2014): eigenvalues from
//! the characteristic cubic (its best-separated root by Newton's method, the
//! other two from the quadratic that remains), then the eigenvector of
//! the best-separated eigenvalue from the largest cross product of two rows of
//! A − λI, the second from the 2×2 problem on its orthogonal complement, and the
//! third as their cross product; the eigenvalues are then refined as Rayleigh
//! quotients. The directions are orthonormal by construction,
//! also for repeated eigenvalues, where any orthonormal basis of the eigenspace is
//! returned.

use crate::{Mat3, Vec3};

/// Eigenvalues (ascending, up to rounding where two coincide) and the matching
/// right-handed unit eigenvectors (columns) of the symmetric matrix `a` (only its
/// upper triangle is read).
#[inline(always)]
pub fn sym_eigen(a: &Mat3) -> ([f64; 3], Mat3) {
    let (a00, a01, a02, a11, a12, a22) = (a[(0, 0)], a[(0, 1)], a[(0, 2)], a[(1, 1)], a[(1, 2)], a[(2, 2)]);
    // scale to unit size so that no product below over- or underflows
    let scale = [a00, a01, a02, a11, a12, a22].iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    if scale == 0.0 {
        return ([0.0; 3], Mat3::identity());
    }
    let s = scale.recip();
    let (a00, a01, a02, a11, a12, a22) = (a00 * s, a01 * s, a02 * s, a11 * s, a12 * s, a22 * s);
    let off = a01 * a01 + a02 * a02 + a12 * a12;
    if off == 0.0 {
        return sorted_diagonal([a00, a11, a22], scale);
    }
    let q = (a00 + a11 + a22) / 3.0;
    let (b00, b11, b22) = (a00 - q, a11 - q, a22 - q);
    let p = ((b00 * b00 + b11 * b11 + b22 * b22 + 2.0 * off) / 6.0).sqrt();
    if p < 1e-300 {
        return sorted_diagonal([a00, a11, a22], scale);
    }
    let c00 = b11 * b22 - a12 * a12;
    let c01 = a01 * b22 - a12 * a02;
    let c02 = a01 * a12 - b11 * a02;
    let det = (b00 * c00 - a01 * c01 + a02 * c02) / (p * p * p);
    let half_det = (0.5 * det).clamp(-1.0, 1.0);
    let eval = cubic_roots(half_det).map(|beta| q + p * beta);
    let m = Mat3::new(a00, a01, a02, a01, a11, a12, a02, a12, a22);
    // start from the eigenvalue farthest from the other two: its eigenvector is
    // the best conditioned
    let (first, second) = if half_det >= 0.0 { (2, 1) } else { (0, 1) };
    let mut v = [Vec3::zeros(); 3];
    v[first] = isolated_vector(&m, eval[first]);
    v[second] = complement_vector(&m, &v[first], eval[second]);
    if first == 0 {
        // keep a right-handed basis v0 × v1 = v2
        v[2] = v[0].cross(&v[1]);
    } else {
        v[0] = v[1].cross(&v[2]);
    }
    let vectors = Mat3::from_columns(&v);
    // The cubic's roots lose about half the digits where two eigenvalues nearly
    // coincide; the Rayleigh quotients of the (orthonormal) vectors do not, since
    // their error is quadratic in the vectors' error.
    let rayleigh = |k: usize| v[k].dot(&(m * v[k])) * scale;
    ([rayleigh(0), rayleigh(1), rayleigh(2)], vectors)
}

/// The roots, ascending, of β³ − 3β = 2h for |h| ≤ 1 (the characteristic cubic
/// of (A − qI)/p). They are 2cos(acos(h)/3 + 2πk/3), but acos and sin_cos cost
/// more than the rest of the solver: the root farthest from the others, r ∈
/// [√3, 2] for h ≥ 0 (mirrored for h < 0), is a simple root where the cubic's
/// slope 3r² − 3 ≥ 6, so a cubic fit (error below 1e-4) and two Newton steps give
/// it to an ulp. The other two are the roots of the remaining quadratic; they lose
/// half their digits where they coincide, as the trigonometric ones do, which the
/// eigenvectors tolerate and the Rayleigh quotients then repair.
#[inline(always)]
fn cubic_roots(h: f64) -> [f64; 3] {
    let s = h.abs();
    let mut r = 1.7321326590663835 + s * (0.3306607004416917 + s * (-0.0813823948457791 + s * 0.018639367794966707));
    for _ in 0..2 {
        let r2 = r * r;
        r -= (r * (r2 - 3.0) - 2.0 * s) / (3.0 * r2 - 3.0);
    }
    // 12 − 3r² in factored form: no cancellation as r → 2
    let spread = 0.5 * (3.0 * (2.0 - r) * (2.0 + r)).max(0.0).sqrt();
    if h >= 0.0 {
        [-0.5 * r - spread, -0.5 * r + spread, r]
    } else {
        [-r, 0.5 * r - spread, 0.5 * r + spread]
    }
}

fn sorted_diagonal(d: [f64; 3], scale: f64) -> ([f64; 3], Mat3) {
    let mut order = [0usize, 1, 2];
    order.sort_by(|&i, &j| d[i].total_cmp(&d[j]));
    let mut vectors = Mat3::zeros();
    for (col, &i) in order.iter().enumerate() {
        vectors[(i, col)] = 1.0;
    }
    if vectors.determinant() < 0.0 {
        vectors.column_mut(0).neg_mut();
    }
    ([d[order[0]] * scale, d[order[1]] * scale, d[order[2]] * scale], vectors)
}

/// Unit eigenvector of a simple eigenvalue `lambda`: the largest cross product of
/// two rows of A − λI (they span the plane orthogonal to it).
#[inline(always)]
fn isolated_vector(a: &Mat3, lambda: f64) -> Vec3 {
    let r0 = Vec3::new(a[(0, 0)] - lambda, a[(0, 1)], a[(0, 2)]);
    let r1 = Vec3::new(a[(0, 1)], a[(1, 1)] - lambda, a[(1, 2)]);
    let r2 = Vec3::new(a[(0, 2)], a[(1, 2)], a[(2, 2)] - lambda);
    let c = [r0.cross(&r1), r0.cross(&r2), r1.cross(&r2)];
    let n = [c[0].norm_squared(), c[1].norm_squared(), c[2].norm_squared()];
    let best = if n[0] >= n[1] && n[0] >= n[2] { 0 } else if n[1] >= n[2] { 1 } else { 2 };
    if n[best] > 0.0 {
        c[best] / n[best].sqrt()
    } else {
        // A − λI vanishes: every direction is an eigenvector
        Vec3::x()
    }
}

/// Unit eigenvector for `lambda` orthogonal to the unit eigenvector `v0`: solve the
/// 2×2 eigenproblem of A − λI restricted to the plane orthogonal to `v0`.
#[inline(always)]
fn complement_vector(a: &Mat3, v0: &Vec3, lambda: f64) -> Vec3 {
    let (u, w) = orthonormal_complement(v0);
    let au = a * u;
    let aw = a * w;
    let m00 = u.dot(&au) - lambda;
    let m01 = u.dot(&aw);
    let m11 = w.dot(&aw) - lambda;
    // the null vector of [[m00, m01], [m01, m11]] from its larger row
    let (abs00, abs01, abs11) = (m00.abs(), m01.abs(), m11.abs());
    if abs00 >= abs11 {
        let max = abs00.max(abs01);
        if max == 0.0 {
            return u;
        }
        let (x, y) = if abs00 >= abs01 { (-m01 / m00, 1.0) } else { (1.0, -m00 / m01) };
        let len = (x * x + y * y).sqrt();
        (u * (x / len) + w * (y / len)).normalize()
    } else {
        let max = abs11.max(abs01);
        if max == 0.0 {
            return u;
        }
        let (x, y) = if abs11 >= abs01 { (1.0, -m01 / m11) } else { (-m11 / m01, 1.0) };
        let len = (x * x + y * y).sqrt();
        (u * (x / len) + w * (y / len)).normalize()
    }
}

/// Two unit vectors completing the unit vector `v` to an orthonormal basis.
#[inline(always)]
fn orthonormal_complement(v: &Vec3) -> (Vec3, Vec3) {
    let u = if v.x.abs() > v.y.abs() {
        Vec3::new(-v.z, 0.0, v.x) / (v.x * v.x + v.z * v.z).sqrt()
    } else {
        Vec3::new(0.0, v.z, -v.y) / (v.y * v.y + v.z * v.z).sqrt()
    };
    (u, v.cross(&u))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(a: &Mat3) {
        let (l, v) = sym_eigen(a);
        let scale = a.norm().max(1e-300);
        assert!(l[0] <= l[1] + 1e-13 * scale && l[1] <= l[2] + 1e-13 * scale, "not ascending: {l:?}");
        assert!((v.transpose() * v - Mat3::identity()).norm() < 1e-12, "not orthonormal: {v}");
        assert!(v.determinant() > 0.0);
        let rebuilt = v * Mat3::from_diagonal(&Vec3::new(l[0], l[1], l[2])) * v.transpose();
        assert!((rebuilt - a).norm() < 1e-12 * scale, "A = {a}, rebuilt {rebuilt}");
        let reference = nalgebra::SymmetricEigen::new(*a);
        let mut r: Vec<f64> = reference.eigenvalues.iter().copied().collect();
        r.sort_by(f64::total_cmp);
        for k in 0..3 {
            assert!((l[k] - r[k]).abs() < 1e-12 * scale, "eigenvalue {k}: {} vs {}", l[k], r[k]);
        }
    }

    #[test]
    fn cubic_roots_match_the_trigonometric_solution() {
        for i in 0..=20000 {
            let h = -1.0 + 2.0 * i as f64 / 20000.0;
            let theta = h.acos() / 3.0;
            let mut exact = [0, 1, 2].map(|k| 2.0 * (theta + 2.0 * std::f64::consts::PI * k as f64 / 3.0).cos());
            exact.sort_by(f64::total_cmp);
            let roots = cubic_roots(h);
            for k in 0..3 {
                // the coinciding pair near |h| = 1 is as sensitive as the cosines
                let tol = if (1.0 - h.abs()) < 1e-6 { 1e-7 } else { 1e-13 };
                assert!((roots[k] - exact[k]).abs() < tol, "h {h} root {k}: {} vs {}", roots[k], exact[k]);
            }
            let isolated = if h >= 0.0 { 2 } else { 0 };
            assert!((roots[isolated] - exact[isolated]).abs() < 1e-15, "h {h}");
        }
    }

    /// A deterministic spread of matrices: random rotations of chosen spectra,
    /// including repeated and nearly repeated eigenvalues as a barely deformed
    /// element gives.
    #[test]
    fn matches_the_iterative_solver_on_distinct_repeated_and_close_spectra() {
        let mut seed = 12345_u64;
        let mut rnd = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((seed >> 11) as f64) / ((1u64 << 53) as f64) - 0.5
        };
        let spectra = [
            [1.0, 2.0, 3.0],
            [1.0, 1.0, 1.0],
            [1.0, 1.0, 2.0],
            [0.5, 2.0, 2.0],
            [1.0, 1.0 + 1e-9, 1.0 + 2e-9],
            [1.0, 1.0 + 1e-14, 1.3],
            [0.04, 1.0, 25.0],
            [-3.0, 0.0, 3.0],
        ];
        for spectrum in spectra {
            for _ in 0..200 {
                let axis = Vec3::new(rnd(), rnd(), rnd()).normalize();
                let rot = nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), 6.0 * rnd()).into_inner();
                let a = rot * Mat3::from_diagonal(&Vec3::from(spectrum)) * rot.transpose();
                check(&(a + a.transpose()).scale(0.5));
            }
        }
        check(&Mat3::zeros());
        check(&Mat3::from_diagonal(&Vec3::new(3.0, 1.0, 2.0)));
        check(&Mat3::new(2.0, 1e-200, 0.0, 1e-200, 2.0, 0.0, 0.0, 0.0, 5.0));
    }
}
