//! The reference kernel's hourglass resistance, written from the definition of
//! the assumed strain (`element::hex8::hourglass`) rather than its closed form:
//! the hourglass field's covariant strains are evaluated at the 2×2×2 Gauss
//! points of the element and projected onto each of the functions ξ, η, ζ, ηζ,
//! ξζ, ξη; each part keeps its components free of the function's own
//! coordinates (the rest are the stress-free enhanced strains), with the
//! stiffness of those components obtained by carrying unit natural stresses
//! through the Cartesian isotropic compliance and inverting the kept block;
//! the generalised forces are the central difference of the resulting quadratic
//! energy. The modes, axes and the hereditary update are written out over the
//! nodes again.

use crate::element::hex8::{HexReference, HourglassHistory, ModeAxes, HEX_CORNERS};
use crate::{Mat3, Vec3};

/// One branch of the hourglass resistance: (decay over the step [-], shear
/// modulus × gain [Pa]); the elastic part is the shear modulus times the
/// forces of the current amplitudes.
pub struct Resistance {
    pub shear: f64,
    pub poisson: f64,
    pub branches: Vec<(f64, f64)>,
}

/// Isotropic compliance [1/Pa] (engineering shear strains).
fn compliance(shear: f64, nu: f64) -> nalgebra::SMatrix<f64, 6, 6> {
    let e = 2.0 * shear * (1.0 + nu);
    let mut s = nalgebra::SMatrix::<f64, 6, 6>::zeros();
    for i in 0..3 {
        for j in 0..3 {
            s[(i, j)] = if i == j { 1.0 / e } else { -nu / e };
        }
        s[(i + 3, i + 3)] = 1.0 / shear;
    }
    s
}

/// Energy [J] per unit shear modulus of mode amplitudes `q` (in the element
/// axes) of an element of half-axis vectors `g` [m] (in the same axes) and
/// volume `volume` [m³].
fn unit_energy(q: &ModeAxes, g: &[Vec3; 3], volume: f64, nu: f64) -> f64 {
    let gauss = 1.0 / 3f64.sqrt();
    // ∂hₘ/∂ξₐ at natural point p
    let dh = |m: usize, p: [f64; 3]| -> [f64; 3] {
        match m {
            3 => [p[1] * p[2], p[0] * p[2], p[0] * p[1]],
            _ => {
                let (a, b) = ((m + 1) % 3, (m + 2) % 3);
                let mut d = [0.0; 3];
                d[a] = p[b];
                d[b] = p[a];
                d
            }
        }
    };
    let functions: [fn([f64; 3]) -> f64; 6] = [|p| p[0], |p| p[1], |p| p[2], |p| p[1] * p[2], |p| p[0] * p[2], |p| p[0] * p[1]];
    // the natural coordinates whose components each function's part leaves free
    let free: [&[usize]; 6] = [&[0], &[1], &[2], &[1, 2], &[0, 2], &[0, 1]];
    let points: Vec<[f64; 3]> = HEX_CORNERS.iter().map(|c| [c[0] * gauss, c[1] * gauss, c[2] * gauss]).collect();
    let pairs = [(0, 0), (1, 1), (2, 2), (1, 2), (0, 2), (0, 1)];
    // natural compliance: a unit contravariant stress Sᶜᵈ → σ = Sᶜᵈ g꜀ ⊗ gᵈ →
    // Cartesian strain by the isotropic compliance → covariant Eₐᵦ = gₐ·ε·gᵦ
    let s_cart = compliance(1.0, nu);
    let voigt = |m: &Mat3| nalgebra::SVector::<f64, 6>::from_column_slice(&[m[(0, 0)], m[(1, 1)], m[(2, 2)], m[(1, 2)], m[(0, 2)], m[(0, 1)]]);
    let mut d = nalgebra::SMatrix::<f64, 6, 6>::zeros();
    for (col, &(c, e)) in pairs.iter().enumerate() {
        let sigma = if c == e { g[c] * g[c].transpose() } else { g[c] * g[e].transpose() + g[e] * g[c].transpose() };
        let eps_v = s_cart * voigt(&sigma);
        let eps = Mat3::new(eps_v[0], 0.5 * eps_v[5], 0.5 * eps_v[4], 0.5 * eps_v[5], eps_v[1], 0.5 * eps_v[3], 0.5 * eps_v[4], 0.5 * eps_v[3], eps_v[2]);
        for (row, &(a, b)) in pairs.iter().enumerate() {
            // engineering strains: 2Eₐᵦ off the diagonal
            d[(row, col)] = g[a].dot(&(eps * g[b])) * if a == b { 1.0 } else { 2.0 };
        }
    }
    let mut energy = 0.0;
    for (phi, free) in functions.iter().zip(free) {
        // projection of the covariant strain (Voigt, engineering) onto φ
        let mut num = [0.0; 6];
        let mut den = 0.0;
        for &p in &points {
            let du: [Vec3; 3] = std::array::from_fn(|a| (0..4).map(|m| Vec3::new(q[m][0], q[m][1], q[m][2]) * dh(m, p)[a]).sum());
            let w = phi(p);
            for (c, &(a, b)) in pairs.iter().enumerate() {
                num[c] += (du[a].dot(&g[b]) + du[b].dot(&g[a])) * if a == b { 0.5 } else { 1.0 } * w;
            }
            den += w * w;
        }
        let kept: Vec<usize> = (0..6).filter(|&c| !free.iter().any(|&k| pairs[c].0 == k || pairs[c].1 == k)).collect();
        let n = kept.len();
        let block = nalgebra::DMatrix::from_fn(n, n, |a, b| d[(kept[a], kept[b])]);
        let stiffness = block.try_inverse().expect("the compliance block is invertible");
        let e = nalgebra::DVector::from_iterator(n, kept.iter().map(|&c| num[c] / den));
        // ∫φ² dV = V den/8 at the eight equal-weight points
        energy += 0.5 * (e.transpose() * stiffness * &e)[(0, 0)] * volume * den / 8.0;
    }
    energy
}

/// ∂(U/μ)/∂q at `dq` by central differences (exact for the quadratic energy).
fn unit_forces(dq: &ModeAxes, g: &[Vec3; 3], volume: f64, nu: f64) -> ModeAxes {
    let scale = dq.iter().flatten().fold(0.0_f64, |a, b| a.max(b.abs())).max(1e-30);
    let mut f = [[0.0; 3]; 4];
    for m in 0..4 {
        for i in 0..3 {
            let mut plus = *dq;
            let mut minus = *dq;
            plus[m][i] += scale;
            minus[m][i] -= scale;
            f[m][i] = (unit_energy(&plus, g, volume, nu) - unit_energy(&minus, g, volume, nu)) / (2.0 * scale);
        }
    }
    f
}

/// Hourglass forces added into `force` [N] and the hourglass work [J].
pub fn hourglass_forces(reference: &HexReference, x: &[Vec3; 8], r: &Resistance, hist: &mut HourglassHistory, force: &mut [Vec3; 8]) -> f64 {
    let half = |y: &[Vec3; 8]| -> [Vec3; 3] { std::array::from_fn(|i| (0..8).map(|a| y[a] * HEX_CORNERS[a][i]).sum::<Vec3>() * 0.125) };
    let h = half(x);
    let e0 = h[0] / h[0].norm();
    let e1 = h[1] - e0 * e0.dot(&h[1]);
    let e1 = e1 / e1.norm();
    let axes = [e0, e1, e0.cross(&e1)];
    let q: [Vec3; 4] = std::array::from_fn(|m| (0..8).map(|a| x[a] * reference.hourglass[m][a]).sum());
    let mut dq = [[0.0; 3]; 4];
    for m in 0..4 {
        for i in 0..3 {
            let qi = axes[i].dot(&q[m]);
            dq[m][i] = qi - hist.amplitude[m][i];
            hist.amplitude[m][i] = qi;
        }
    }
    let unit = unit_forces(&dq, &reference.hourglass_stiffness.basis, reference.volume, r.poisson);
    // the elastic part from the amplitudes themselves, at the current modulus
    let elastic = unit_forces(&hist.amplitude, &reference.hourglass_stiffness.basis, reference.volume, r.poisson);
    let mut total = [[0.0; 3]; 4];
    for m in 0..4 {
        for i in 0..3 {
            total[m][i] = r.shear * elastic[m][i];
            for (b, &(decay, gain)) in r.branches.iter().enumerate() {
                hist.branch_force[b][m][i] = decay * hist.branch_force[b][m][i] + gain * unit[m][i];
                total[m][i] += hist.branch_force[b][m][i];
            }
        }
    }
    for m in 0..4 {
        let fm: Vec3 = (0..3).map(|i| axes[i] * total[m][i]).sum();
        hist.energy += 0.5 * (hist.force_global[m] + fm).dot(&(q[m] - hist.amplitude_global[m]));
        hist.force_global[m] = fm;
        hist.amplitude_global[m] = q[m];
        for a in 0..8 {
            force[a] -= fm * reference.hourglass[m][a];
        }
    }
    hist.energy
}

