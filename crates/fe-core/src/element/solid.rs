//! The solid force pass: every hexahedron's stresses, hourglass resistance,
//! bulk viscosity and stable step, in parallel, gathered into nodal forces in a
//! fixed order so the result does not depend on the thread count.
//!
//! Kirchhoff stress τ = τ_hyper (principal, on the eigenvectors of b = FFᵀ)
//! + F S_v Fᵀ (Prony) − J q I (bulk viscosity); P = τ F⁻ᵀ, fₐ = −V₀ P Bₐ.

use rayon::prelude::*;

use crate::element::hex8::HexReference;
use crate::material::prony::PRONY_MAX_TERMS;
use crate::material::Material;
use crate::model::{Model, Part};
use crate::state::HexHistory;
use crate::{Mat3, Vec3};

/// What the pass reports of one element.
#[derive(Debug, Clone, Copy, Default)]
pub struct HexOutput {
    /// Stable time step of the element [s].
    pub dt: f64,
    /// Stored hyperelastic energy [J].
    pub strain_energy: f64,
    /// Hourglass energy [J].
    pub hourglass_energy: f64,
    /// Power dissipated by bulk viscosity [W].
    pub viscous_power: f64,
    /// Volume ratio J [-].
    pub volume_ratio: f64,
}

/// Options of the solid pass.
#[derive(Debug, Clone, Copy)]
pub struct SolidOptions {
    /// Time step of the increment being taken [s] (history update; 0 = none).
    pub dt: f64,
    /// Advance Prony history (false: elastic response only, e.g. for relaxation).
    pub viscoelastic: bool,
}

/// Per-element scratch the pass writes into, allocated once per run.
#[derive(Debug, Clone)]
pub struct SolidBuffers {
    pub hex_force: Vec<[Vec3; 8]>,
    pub hex_out: Vec<HexOutput>,
}

impl SolidBuffers {
    pub fn new(model: &Model) -> Self {
        Self { hex_force: vec![[Vec3::zeros(); 8]; model.hex_count()], hex_out: vec![HexOutput::default(); model.hex_count()] }
    }
}

/// Length [m] that makes l/c the exact stability limit of the element's
/// uniform-dilatation mode, l = (2 Σₐ|bₐ|²)^(−½) with the current gradients
/// bₐ = F⁻ᵀBₐ. For a nearly incompressible material this mode is the stiffest of a
/// one-point hexahedron, and a step from volume / largest face area (the usual
/// solid-element length) is √3 too long for a cube: a rubber ball diverges with it.
fn dilatational_length(reference: &HexReference, f_inv: &Mat3) -> f64 {
    let g = f_inv.transpose();
    let sum: f64 = reference.grad.iter().map(|b| (g * b).norm_squared()).sum();
    (2.0 * sum).sqrt().recip()
}

/// Principal stretches and spatial principal directions of F.
fn principal(f: &Mat3) -> ([f64; 3], Mat3) {
    let (l2, vectors) = crate::sym3::sym_eigen(&(f * f.transpose()));
    ([l2[0].max(0.0).sqrt(), l2[1].max(0.0).sqrt(), l2[2].max(0.0).sqrt()], vectors)
}

/// Forces and report of one hexahedron. `x`, `v`: its node positions [m] and
/// velocities [m/s]. Returns `Err(J)` when the element has inverted.
pub fn hex_kernel(
    part: &Part,
    reference: &HexReference,
    x: &[Vec3; 8],
    v: &[Vec3; 8],
    history: &mut HexHistory,
    opts: SolidOptions,
    force: &mut [Vec3; 8],
) -> Result<HexOutput, f64> {
    hex_kernel_with(part, reference, x, v, history, opts, &prony_factors(part, opts.dt), force)
}

/// The Prony factors of a part's rubber over a step `dt` [s] (ones for a foam).
fn prony_factors(part: &Part, dt: f64) -> [(f64, f64); PRONY_MAX_TERMS] {
    match &part.material {
        Material::Rubber { prony, .. } => prony.step_factors(dt),
        Material::Foam(_) => [(1.0, 1.0); PRONY_MAX_TERMS],
    }
}

/// [`hex_kernel`] with the step's Prony factors of the element's part
/// (`Prony::step_factors`), which the pass evaluates once per part.
#[allow(clippy::too_many_arguments)]
pub fn hex_kernel_with(
    part: &Part,
    reference: &HexReference,
    x: &[Vec3; 8],
    v: &[Vec3; 8],
    history: &mut HexHistory,
    opts: SolidOptions,
    prony_step: &[(f64, f64); PRONY_MAX_TERMS],
    force: &mut [Vec3; 8],
) -> Result<HexOutput, f64> {
    let f = reference.deformation_gradient(x);
    let j = f.determinant();
    if !(j > 0.0) {
        return Err(j);
    }
    let (lambda, dirs) = principal(&f);
    let mut out = HexOutput { volume_ratio: j, ..Default::default() };
    let (tau_principal, modulus) = match &part.material {
        Material::Rubber { ogden, prony } => {
            let (tau, w) = ogden.kirchhoff(lambda);
            out.strain_energy = w * reference.volume;
            let shear = ogden.shear_modulus() + prony.instantaneous_shear();
            // P-wave modulus of the current state: the bulk tangent d(J K (J−1))/dJ
            // stiffens in compression-release, so take the larger of it and K.
            let bulk = ogden.bulk * (2.0 * j - 1.0).max(1.0);
            (tau, bulk + 4.0 / 3.0 * shear)
        }
        Material::Foam(foam) => {
            let (tau, tangent) = foam.kirchhoff(lambda, &mut history.foam_max);
            out.strain_energy = lambda.iter().map(|l| foam.loading_energy(1.0 - l)).sum::<f64>() * reference.volume;
            (tau, tangent)
        }
    };
    let mut tau = Mat3::zeros();
    for k in 0..3 {
        let n = dirs.column(k);
        tau += n * n.transpose() * tau_principal[k];
    }
    if let Material::Rubber { prony, .. } = &part.material {
        if opts.viscoelastic && !prony.g.is_empty() {
            let strain = (f.transpose() * f - Mat3::identity()) * 0.5;
            let de = strain - history.strain;
            history.strain = strain;
            let s_v = prony.advance_with(&mut history.prony, &de, prony_step);
            tau += f * s_v * f.transpose();
        }
    }
    // velocity gradient L = Ḟ F⁻¹: its trace drives the bulk viscosity, its
    // symmetric part D the foam's material viscosity
    let f_inv = f.try_inverse().ok_or(j)?;
    let mut f_dot = Mat3::zeros();
    for a in 0..8 {
        f_dot += v[a] * reference.grad[a].transpose();
    }
    let l_vel = f_dot * f_inv;
    let rate = l_vel.trace();
    let volume = j * reference.volume;
    let length = dilatational_length(reference, &f_inv);
    let c = (modulus / part.density).sqrt();
    let mut q_speed = 0.0;
    // The foam works in nominal stress: its stiffness is tangent · V₀Σ|Bₐ|² with the
    // reference gradients, so its step length is the reference one (a crushed felt
    // element is thin, but no stiffer per unit reference length than its tangent).
    let mut step_length = length;
    if let Material::Foam(foam) = &part.material {
        step_length = reference.reference_length;
        if foam.viscosity > 0.0 || foam.viscosity_quadratic > 0.0 {
            let d = (l_vel + l_vel.transpose()) * 0.5;
            let (sigma, power, eta) = foam.viscous_stress(&d);
            tau += sigma * j;
            out.viscous_power += power * volume;
            // a viscous stress η D damps the dilatational mode with ζ = q/c,
            // q = η J l₀/(ρ₀ l²) (l₀, l: reference and current lengths; = η/(ρ₀ l)
            // in uniaxial compression), and the step is l₀/(q + √(q² + c²))
            q_speed += eta * j * step_length / (part.density * length * length);
        }
    }
    if rate < 0.0 {
        let q = part.density * length * (part.bulk_quadratic * part.bulk_quadratic * length * rate * rate - part.bulk_linear * c * rate);
        tau -= Mat3::identity() * (j * q);
        out.viscous_power += -q * rate * volume;
        q_speed += part.bulk_linear * c + part.bulk_quadratic * part.bulk_quadratic * length * rate.abs();
    }
    out.dt = step_length / (q_speed + (q_speed * q_speed + c * c).sqrt());
    let p = tau * f_inv.transpose();
    *force = [Vec3::zeros(); 8];
    reference.stress_forces(&p, force);
    // Hourglass moduli: the rubber's instantaneous ones (E = 3G, nearly
    // incompressible); a crushed foam is far stiffer than its initial modulus, so
    // it uses its current loading tangent (ν ≈ 0: G = E/2).
    let (hg_young, hg_shear) = match &part.material {
        Material::Foam(_) => (modulus, 0.5 * modulus),
        Material::Rubber { .. } => (3.0 * part.shear_modulus(), part.shear_modulus()),
    };
    out.hourglass_energy = reference.hourglass_forces(x, hg_young, hg_shear, part.hourglass_coef, &mut history.hourglass, force);
    Ok(out)
}

/// An element that inverted during the pass.
#[derive(Debug, Clone, Copy)]
pub struct Inverted {
    pub element: usize,
    pub volume_ratio: f64,
}

/// Run every element (in parallel) and gather their forces into `node_force` [N].
pub fn solid_forces(
    model: &Model,
    x: &[Vec3],
    v: &[Vec3],
    history: &mut [HexHistory],
    buffers: &mut SolidBuffers,
    opts: SolidOptions,
    node_force: &mut [Vec3],
) -> Result<(), Inverted> {
    let part_prony: Vec<[(f64, f64); PRONY_MAX_TERMS]> = model.parts.iter().map(|p| prony_factors(p, opts.dt)).collect();
    // the lowest-numbered inverted element, whatever the thread count
    let failure = buffers
        .hex_force
        .par_iter_mut()
        .zip(buffers.hex_out.par_iter_mut())
        .zip(history.par_iter_mut())
        .enumerate()
        .filter_map(|(e, ((force, out), hist))| {
            let nodes = &model.hex_nodes[e];
            let xe: [Vec3; 8] = std::array::from_fn(|a| x[nodes[a] as usize]);
            let ve: [Vec3; 8] = std::array::from_fn(|a| v[nodes[a] as usize]);
            let part_index = model.hex_part[e] as usize;
            match hex_kernel_with(&model.parts[part_index], &model.hex_ref[e], &xe, &ve, hist, opts, &part_prony[part_index], force) {
                Ok(o) => {
                    *out = o;
                    None
                }
                Err(j) => Some(Inverted { element: e, volume_ratio: j }),
            }
        })
        .min_by_key(|bad| bad.element);
    if let Some(bad) = failure {
        return Err(bad);
    }
    let hex_force = &buffers.hex_force;
    node_force.par_iter_mut().enumerate().for_each(|(n, f)| {
        let mut sum = Vec3::zeros();
        for &entry in &model.node_hex[model.node_hex_start[n]..model.node_hex_start[n + 1]] {
            sum += hex_force[(entry / 8) as usize][(entry % 8) as usize];
        }
        *f = sum;
    });
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::element::hex8::{HexReference, HEX_CORNERS};
    use crate::fixtures;

    fn part(material: crate::material::Material) -> Part {
        Part { name: "p".into(), density: 1200.0, material, hourglass_coef: 1.0, bulk_linear: 0.0, bulk_quadratic: 0.0 }
    }

    fn cube(h: f64) -> [Vec3; 8] {
        std::array::from_fn(|a| Vec3::new(HEX_CORNERS[a][0], HEX_CORNERS[a][1], HEX_CORNERS[a][2]) * (0.5 * h))
    }

    fn energy(p: &Part, r: &HexReference, x: &[Vec3; 8]) -> f64 {
        let mut h = HexHistory::default();
        let mut f = [Vec3::zeros(); 8];
        let o = hex_kernel(p, r, x, &[Vec3::zeros(); 8], &mut h, SolidOptions { dt: 0.0, viscoelastic: false }, &mut f).unwrap();
        o.strain_energy + o.hourglass_energy
    }

    /// The fast kernel's forces equal minus the numerical derivative of its energy:
    /// exactly for the stress part; to first order in the hourglass amplitude for
    /// the hourglass part, whose stiffness follows the element axes (the axes'
    /// own derivative is left out, as in every co-rotational stabilisation).
    #[test]
    fn forces_are_minus_the_energy_gradient() {
        let x0 = cube(2e-3);
        let r = HexReference::new(&x0).unwrap();
        for (coef, tol) in [(0.0, 1e-6), (1.0, 1e-3)] {
            let mut p = part(fixtures::rubber(0.0));
            p.hourglass_coef = coef;
            let mut x = x0;
            for (a, xa) in x.iter_mut().enumerate() {
                *xa += Vec3::new(0.05 * (a as f64 - 3.0), 0.03 * ((a * 7 % 5) as f64 - 2.0), -0.02 * (a % 3) as f64) * 1e-3;
            }
            let mut h = HexHistory::default();
            let mut f = [Vec3::zeros(); 8];
            hex_kernel(&p, &r, &x, &[Vec3::zeros(); 8], &mut h, SolidOptions { dt: 0.0, viscoelastic: false }, &mut f).unwrap();
            let step = 1e-9;
            for a in 0..8 {
                for k in 0..3 {
                    let mut xp = x;
                    xp[a][k] += step;
                    let mut xm = x;
                    xm[a][k] -= step;
                    let g = (energy(&p, &r, &xp) - energy(&p, &r, &xm)) / (2.0 * step);
                    assert!((f[a][k] + g).abs() < tol * f[a].norm().max(1.0), "coef {coef} node {a} dir {k}: f {} vs -dW {}", f[a][k], -g);
                }
            }
        }
    }
}
