//! An independent statement of the solid kernel, which the fast kernel is tested
//! against. It shares with the fast kernel only the element's geometry
//! (`HexReference`: shape-function gradients, hourglass shape vectors and
//! half-lengths, the nodal distribution of a stress) and the materials' parameters; every constitutive
//! formula is written here again from the model definitions (the doc comments of
//! `material::ogden`, `material::foam` and `material::prony`), in the plainest
//! form rather than the fastest, and none of `crate::material`'s functions is
//! called:
//!
//! - Ogden: the strain energy W(F) from the eigenvalues of C = FᵀF (nalgebra's
//!   iterative solver), the Kirchhoff stress τ = (∂W/∂F) Fᵀ by a fourth-order
//!   central difference in the nine components of F;
//! - Prony: each term's 2nd Piola–Kirchhoff stress advanced by the exact
//!   hereditary integral for a strain rate constant over the step;
//! - felt: the loading curve, unloading factor and viscosity from their
//!   equations, the stored energy by composite Simpson quadrature of the curve
//!   it unloads on, and the Maxwell branch's dissipation from the
//!   work the rate does on it less what its spring stores.

use crate::element::hex8::HexReference;
use crate::element::solid::reference_hourglass::{hourglass_forces, Resistance};
use crate::element::solid::{HexOutput, SolidOptions};
use crate::material::{Foam, Material, Ogden, Prony};
use crate::model::Part;
use crate::state::HexHistory;
use crate::{Mat3, Vec3};

/// Fraction of the densification strain beyond which the felt's loading curve
/// goes on along its tangent (`material::foam`, "Largest strain used in the
/// loading curve").
const FELT_DENSE_LIMIT: f64 = 0.95;

/// Stretches of the principal directions and their spatial directions: the
/// eigen-decomposition of the left Cauchy–Green tensor b = FFᵀ.
fn principal(f: &Mat3) -> ([f64; 3], Mat3) {
    let eigen = nalgebra::SymmetricEigen::new(f * f.transpose());
    let l = eigen.eigenvalues.map(|l2| l2.max(0.0).sqrt());
    ([l[0], l[1], l[2]], eigen.eigenvectors)
}

/// Ogden strain energy per reference volume [J/m³] of the deformation gradient
/// `f`: W = Σᵢ μᵢ/αᵢ (Σₖ λ̄ₖ^αᵢ − 3) + K/2 (J − 1)², λ̄ₖ = J^(−1/3) λₖ.
pub fn ogden_energy(o: &Ogden, f: &Mat3) -> f64 {
    let j = f.determinant();
    let eigen = nalgebra::SymmetricEigen::new(f.transpose() * f);
    let bar: Vec<f64> = eigen.eigenvalues.iter().map(|c| c.sqrt() / j.cbrt()).collect();
    let mut w = 0.5 * o.bulk * (j - 1.0) * (j - 1.0);
    for (mu, alpha) in o.mu.iter().zip(&o.alpha) {
        let sum: f64 = bar.iter().map(|b| b.powf(*alpha)).sum();
        w += mu / alpha * (sum - 3.0);
    }
    w
}

/// Kirchhoff stress [Pa] τ = P Fᵀ, P = ∂W/∂F by a fourth-order central difference.
pub fn ogden_kirchhoff(o: &Ogden, f: &Mat3) -> Mat3 {
    let h = 1e-4;
    let mut p = Mat3::zeros();
    for r in 0..3 {
        for c in 0..3 {
            let w = |s: f64| {
                let mut g = *f;
                g[(r, c)] += s * h;
                ogden_energy(o, &g)
            };
            p[(r, c)] = (8.0 * (w(1.0) - w(-1.0)) - (w(2.0) - w(-2.0))) / (12.0 * h);
        }
    }
    p * f.transpose()
}

/// Initial shear modulus ½Σμᵢαᵢ of the Ogden terms plus the Prony terms' ΣGᵢ [Pa].
fn rubber_shear(o: &Ogden, p: &Prony) -> f64 {
    0.5 * o.mu.iter().zip(&o.alpha).map(|(m, a)| m * a).sum::<f64>() + p.g.iter().sum::<f64>()
}

/// The rubber's hourglass resistance: the Ogden shear modulus ½Σμᵢαᵢ, and with
/// the viscous history each Prony term with its decay e^(−βΔt) and mean kernel;
/// Poisson's ratio from K and the instantaneous shear modulus, always.
fn rubber_hourglass(o: &Ogden, p: &Prony, opts: SolidOptions) -> Resistance {
    let shear = 0.5 * o.mu.iter().zip(&o.alpha).map(|(m, a)| m * a).sum::<f64>();
    let viscous = opts.viscoelastic && !p.g.is_empty();
    let instantaneous = rubber_shear(o, p);
    let poisson = (3.0 * o.bulk - 2.0 * instantaneous) / (6.0 * o.bulk + 2.0 * instantaneous);
    let branches = if viscous {
        p.g.iter()
            .zip(&p.beta)
            .map(|(g, beta)| {
                let x = beta * opts.dt;
                let mean_kernel = if x > 0.0 { -(-x).exp_m1() / x } else { 1.0 };
                ((-x).exp(), g * mean_kernel)
            })
            .collect()
    } else {
        Vec::new()
    };
    Resistance { shear, poisson, branches }
}

/// Advance the Prony terms `terms` (2nd Piola–Kirchhoff [Pa]) over `dt` [s] for
/// the Green strain increment `de`: Sᵢ(t+Δt) = e^(−βᵢΔt) Sᵢ(t) + ∫ 2Gᵢ
/// e^(−βᵢ(t+Δt−s)) dev(ΔE)/Δt ds over the step. Returns their sum.
fn prony_advance(p: &Prony, terms: &mut [Mat3], de: &Mat3, dt: f64) -> Mat3 {
    let dev = de - Mat3::identity() * (de.trace() / 3.0);
    let mut sum = Mat3::zeros();
    for ((s, g), beta) in terms.iter_mut().zip(&p.g).zip(&p.beta) {
        let x = beta * dt;
        // (1/Δt)∫₀^Δt e^(−β(Δt−s)) ds
        let mean_kernel = if x > 0.0 { -(-x).exp_m1() / x } else { 1.0 };
        *s = *s * (-x).exp() + dev * (2.0 * g * mean_kernel);
        sum += *s;
    }
    sum
}

/// The felt's nominal compressive stress [Pa] at compressive strain `e`.
fn felt_stress(f: &Foam, e: f64) -> f64 {
    let lim = FELT_DENSE_LIMIT * f.densification;
    if e <= 0.0 {
        f.modulus * e
    } else if e < lim {
        f.modulus * e / (1.0 - e / f.densification)
    } else {
        felt_stress(f, lim) + felt_tangent(f, lim) * (e - lim)
    }
}

/// The loading curve's slope ds/de [Pa].
fn felt_tangent(f: &Foam, e: f64) -> f64 {
    let lim = FELT_DENSE_LIMIT * f.densification;
    let d = 1.0 - e.clamp(0.0, lim) / f.densification;
    f.modulus / (d * d)
}

/// Unloading factor φ = h + (1 − h)(e/e_max)^n below the largest compression.
fn felt_factor(f: &Foam, e: f64, e_max: f64) -> f64 {
    if e >= e_max || e_max <= 0.0 {
        1.0
    } else {
        f.hysteresis + (1.0 - f.hysteresis) * (e.max(0.0) / e_max).powf(f.shape)
    }
}

/// ∫₀ᵉ g by composite Simpson's rule, split at the end of the smooth curve.
fn simpson(g: impl Fn(f64) -> f64, a: f64, b: f64) -> f64 {
    let n = 2000;
    let h = (b - a) / n as f64;
    let inner: f64 = (1..n).map(|i| g(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 }).sum();
    (g(a) + g(b) + inner) * h / 3.0
}

/// Energy per reference volume [J/m³] stored in one principal direction at
/// compressive strain `e` after a largest compression `e_max`: the integral of
/// the curve it unloads on, s φ(·, e_max), up to e.
pub fn felt_energy(f: &Foam, e: f64, e_max: f64) -> f64 {
    if e <= 0.0 {
        return 0.5 * f.modulus * e * e;
    }
    let lim = FELT_DENSE_LIMIT * f.densification;
    let s = |x: f64| felt_stress(f, x) * felt_factor(f, x, e_max);
    if e <= lim {
        simpson(s, 0.0, e)
    } else {
        simpson(s, 0.0, lim) + simpson(s, lim, e)
    }
}

/// The felt's principal Kirchhoff stresses [Pa], the largest loading slope [Pa]
/// and the stored energy per reference volume [J/m³]; `e_max` is updated.
fn felt_response(f: &Foam, lambda: [f64; 3], e_max: &mut f64) -> ([f64; 3], f64, f64) {
    let strain = lambda.map(|l| 1.0 - l);
    let leading = strain[0].max(strain[1]).max(strain[2]);
    let phi = felt_factor(f, leading, *e_max);
    *e_max = e_max.max(leading);
    let mut tau = [0.0; 3];
    let mut slope = f.modulus;
    let mut energy = 0.0;
    for k in 0..3 {
        let e = strain[k];
        // Kirchhoff τ = λ P with P = −s (compression positive in s)
        tau[k] = -lambda[k] * felt_stress(f, e) * if e > 0.0 { phi } else { 1.0 };
        slope = slope.max(felt_tangent(f, e));
        energy += felt_energy(f, e, *e_max);
    }
    (tau, slope, energy)
}

/// Stable step l/(q + √(q² + c²)) [s] for length `l` [m], damping speed `q` and
/// wave speed `c` [m/s].
fn courant(l: f64, q: f64, c: f64) -> f64 {
    l / (q + (q * q + c * c).sqrt())
}

/// The felt's viscosity: adds its Kirchhoff stress into `tau`, its power into
/// `out.viscous_power`, a Maxwell spring's energy into `out.strain_energy`, and
/// returns the stable step. `q_bulk`: the bulk viscosity's damping speed [m/s].
#[allow(clippy::too_many_arguments)]
fn felt_rate_terms(f: &Foam, part: &Part, l0: f64, l_vel: &Mat3, j: f64, volume: f64, length: f64, c: f64, q_bulk: f64, branch: &mut Mat3, dt: f64, tau: &mut Mat3, out: &mut HexOutput) -> f64 {
    if f.viscosity <= 0.0 && f.viscosity_quadratic <= 0.0 {
        return courant(l0, q_bulk, c);
    }
    let d = (l_vel + l_vel.transpose()) * 0.5;
    let eta = f.viscosity + f.viscosity_quadratic * d.norm();
    let target = d * eta;
    if f.viscous_modulus > 0.0 {
        // σ(t) = σ∞ + (σ₀ − σ∞) e^(−t/τ), τ = η/κ; the dashpot dissipates the
        // work ∫σ:D dt less what the spring stores more, ‖σ‖²/(2κ)
        // the branch's stress turns with the material: half the step's Hughes–Winget
        // rotation before the relaxation, half after
        let half_turn = |s: &Mat3| {
            let a = (l_vel - l_vel.transpose()) * (0.125 * dt);
            let q = (Mat3::identity() - a).try_inverse().expect("I − a skew matrix is invertible") * (Mat3::identity() + a);
            q * s * q.transpose()
        };
        if dt > 0.0 {
            *branch = half_turn(branch);
            let start = *branch;
            let relax = eta / f.viscous_modulus;
            let decay = if eta > 0.0 { (-dt / relax).exp() } else { 0.0 };
            let end = target + (start - target) * decay;
            let work = target.dot(&d) * dt + (start - target).dot(&d) * relax * (1.0 - decay);
            let stored = |s: &Mat3| 0.5 * s.norm_squared() / f.viscous_modulus;
            out.viscous_power += (work - (stored(&end) - stored(&start))) / dt * volume;
            *branch = half_turn(&end);
        }
        *tau += *branch * j;
        out.strain_energy += 0.5 * branch.norm_squared() / f.viscous_modulus * volume;
    } else {
        *tau += target * j;
        out.viscous_power += target.dot(&d) * volume;
    }
    // the dashpot as a damping speed η J l₀/(ρ₀ l²), the spring as a modulus
    // κ J l₀²/l² added to ρ₀c²; either keeps the Maxwell branch stable
    let scale = j * l0 / (part.density * length * length);
    let dashpot = courant(l0, q_bulk + eta * scale, c);
    if f.viscous_modulus > 0.0 {
        dashpot.max(courant(l0, q_bulk, (c * c + f.viscous_modulus * scale * l0).sqrt()))
    } else {
        dashpot
    }
}

/// Forces and report of one hexahedron, as `solid::hex_kernel`.
pub fn hex_kernel(part: &Part, reference: &HexReference, x: &[Vec3; 8], v: &[Vec3; 8], history: &mut HexHistory, opts: SolidOptions, force: &mut [Vec3; 8]) -> Result<HexOutput, f64> {
    let f = reference.deformation_gradient(x);
    let j = f.determinant();
    if !(j > 0.0) {
        return Err(j);
    }
    let mut out = HexOutput { volume_ratio: j, ..Default::default() };
    let (mut tau, modulus, resistance) = match &part.material {
        Material::Rubber { ogden, prony } => {
            out.strain_energy = ogden_energy(ogden, &f) * reference.volume;
            let mut tau = ogden_kirchhoff(ogden, &f);
            if opts.viscoelastic && !prony.g.is_empty() {
                let green = (f.transpose() * f - Mat3::identity()) * 0.5;
                let de = green - history.strain;
                history.strain = green;
                tau += f * prony_advance(prony, &mut history.prony, &de, opts.dt) * f.transpose();
            }
            // P-wave modulus: the bulk tangent d(J K (J−1))/dJ = K(2J − 1), at
            // least K, with the instantaneous shear
            let shear = rubber_shear(ogden, prony);
            (tau, ogden.bulk * (2.0 * j - 1.0).max(1.0) + 4.0 / 3.0 * shear, rubber_hourglass(ogden, prony, opts))
        }
        Material::Foam(foam) => {
            let (lambda, dirs) = principal(&f);
            let (tau_k, slope, w) = felt_response(foam, lambda, &mut history.foam_max);
            out.strain_energy = w * reference.volume;
            let mut tau = Mat3::zeros();
            for k in 0..3 {
                let n = dirs.column(k);
                tau += n * n.transpose() * tau_k[k];
            }
            // ν = 0: the loading slope is the P-wave modulus; the hourglass force is
            // G q with G half the loading curve's secant at the largest compression
            let leading = lambda.iter().map(|l| 1.0 - l).fold(f64::MIN, f64::max);
            let secant = if leading > 0.0 { felt_stress(foam, leading) / leading } else { foam.modulus };
            (tau, slope, Resistance { shear: 0.5 * secant, poisson: 0.0, branches: Vec::new() })
        }
    };
    let f_inv = f.try_inverse().ok_or(j)?;
    let mut f_dot = Mat3::zeros();
    for a in 0..8 {
        f_dot += v[a] * reference.grad[a].transpose();
    }
    let l_vel = f_dot * f_inv;
    let rate = l_vel.trace();
    let volume = j * reference.volume;
    // the exact limit of the uniform-dilatation mode: l = (2 Σₐ|F⁻ᵀBₐ|²)^(−½)
    let length = (2.0 * reference.grad.iter().map(|b| (f_inv.transpose() * b).norm_squared()).sum::<f64>()).sqrt().recip();
    let c = (modulus / part.density).sqrt();
    // bulk viscosity (compression only): q = ρ l (Q₂² l ε̇² − Q₁ c ε̇) on LS-DYNA's
    // length, volume / largest face area (a face's area: half its diagonals' cross product)
    let mut q_bulk = 0.0;
    if rate < 0.0 {
        let faces = [[0, 1, 2, 3], [4, 5, 6, 7], [0, 1, 5, 4], [1, 2, 6, 5], [2, 3, 7, 6], [3, 0, 4, 7]];
        let area = faces.iter().map(|f: &[usize; 4]| 0.5 * (x[f[2]] - x[f[0]]).cross(&(x[f[3]] - x[f[1]])).norm()).fold(0.0, f64::max);
        let lq = volume / area;
        let q = part.density * lq * (part.bulk_quadratic.powi(2) * lq * rate * rate - part.bulk_linear * c * rate);
        tau -= Mat3::identity() * (j * q);
        out.viscous_power += -q * rate * volume;
        q_bulk = part.bulk_linear * c + part.bulk_quadratic.powi(2) * lq * rate.abs();
    }
    out.dt = match &part.material {
        Material::Rubber { .. } => courant(length, q_bulk, c),
        Material::Foam(foam) => felt_rate_terms(foam, part, reference.reference_length, &l_vel, j, volume, length, c, q_bulk, &mut history.foam_viscous, opts.dt, &mut tau, &mut out),
    };
    let p = tau * f_inv.transpose();
    *force = [Vec3::zeros(); 8];
    reference.stress_forces(&p, force);
    out.hourglass_energy = hourglass_forces(reference, x, &resistance, &mut history.hourglass, force);
    Ok(out)
}
