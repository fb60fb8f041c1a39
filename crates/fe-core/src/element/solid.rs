//! The solid force pass: every hexahedron's stresses, hourglass resistance,
//! bulk viscosity and stable step, in parallel, gathered into nodal forces in a
//! fixed order so the result does not depend on the thread count.
//!
//! Kirchhoff stress τ = τ_hyper (principal, on the eigenvectors of b = FFᵀ)
//! + F S_v Fᵀ (Prony) − J q I (bulk viscosity); P = τ F⁻ᵀ, fₐ = −V₀ P Bₐ.

use rayon::prelude::*;

use crate::element::hex8::{corner_sums, HexReference, HourglassModuli};
use crate::material::prony::PRONY_MAX_TERMS;
use crate::material::{stable_step, Material};
use crate::model::{Model, Part};
use crate::state::HexHistory;
use crate::{Mat3, Vec3};

#[cfg(test)]
mod reference;
#[cfg(test)]
mod reference_hourglass;
#[cfg(test)]
mod compare;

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
    /// Evaluate the report-only energies (`HexOutput::strain_energy`: the
    /// hyperelastic and felt stored energy, the Maxwell branch's). They feed only
    /// the energy accounts, never a force or the history the next step reads, so
    /// a run asks for them only on the steps whose energies are read (a recorded
    /// sample, the end) and leaves them 0 elsewhere; the felt's stored energy is
    /// a quadrature per direction. The running integrals (hourglass work, viscous
    /// power) are evaluated on every step regardless, since each step adds to them.
    pub energies: bool,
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
/// Σₐ|F⁻ᵀBₐ|² = F⁻ᵀ : F⁻ᵀ(Σₐ Bₐ⊗Bₐ), one product instead of eight.
#[inline(always)]
fn dilatational_length(reference: &HexReference, f_inv_t: &Mat3) -> f64 {
    let sum = f_inv_t.dot(&(f_inv_t * reference.grad_gram));
    (2.0 * sum).sqrt().recip()
}

/// Principal stretches and spatial principal directions of F.
#[inline(always)]
fn principal(f: &Mat3) -> ([f64; 3], Mat3) {
    let (l2, vectors) = crate::sym3::sym_eigen(&(f * f.transpose()));
    ([l2[0].max(0.0).sqrt(), l2[1].max(0.0).sqrt(), l2[2].max(0.0).sqrt()], vectors)
}

/// Cofactor matrix of F, columns f₁×f₂, f₂×f₀, f₀×f₁: F⁻ᵀ = cof F / J, and
/// J = f₀·(f₁×f₂) from its first column.
#[inline(always)]
fn cofactor(f: &Mat3) -> Mat3 {
    let (c0, c1, c2) = (f.column(0), f.column(1), f.column(2));
    Mat3::from_columns(&[c1.cross(&c2), c2.cross(&c0), c0.cross(&c1)])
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
    hex_kernel_with(part, reference, x, v, history, opts, &PartStep::new(part, opts.dt), force)
}

/// What the pass evaluates once per part and step rather than once per element.
#[derive(Debug, Clone, Copy)]
pub struct PartStep {
    /// The Prony factors of the part's rubber over the step (`Prony::step_factors`;
    /// ones for a foam).
    pub prony: [(f64, f64); PRONY_MAX_TERMS],
    /// The part's shear modulus [Pa] (`Part::shear_modulus`).
    pub shear_modulus: f64,
    /// A rubber's hourglass resistance over the step, with its Prony branches and
    /// without (`SolidOptions::viscoelastic`); None for a foam.
    pub hourglass: Option<[HourglassModuli; 2]>,
}

impl PartStep {
    pub fn new(part: &Part, dt: f64) -> Self {
        let prony = part.material.prony_step_factors(dt);
        let hourglass = [true, false].map(|viscoelastic| part.material.hourglass_moduli(&prony, viscoelastic));
        let hourglass = match hourglass {
            [Some(with), Some(without)] => Some([with, without]),
            _ => None,
        };
        Self { prony, shear_modulus: part.shear_modulus(), hourglass }
    }

    /// The hourglass resistance of an element of this part; a foam's from its
    /// current loading secant `secant` [Pa].
    #[inline(always)]
    pub fn hourglass_moduli(&self, secant: f64, viscoelastic: bool) -> HourglassModuli {
        match &self.hourglass {
            Some(both) => both[usize::from(!viscoelastic)],
            None => Material::foam_hourglass_moduli(secant),
        }
    }
}

/// Faces of a hexahedron (Flanagan–Belytschko node order).
const HEX_FACES: [[usize; 4]; 6] = [[0, 1, 2, 3], [4, 5, 6, 7], [0, 1, 5, 4], [1, 2, 6, 5], [2, 3, 7, 6], [3, 0, 4, 7]];

/// LS-DYNA's characteristic length of a solid element [m], the current volume
/// `volume` [m³] over the largest face area (each face ½|d₁ × d₂| of its
/// diagonals): the length its bulk viscosity is defined on (LS-DYNA Theory
/// Manual, "Bulk viscosity"), so Q1 and Q2 have their published strength.
#[inline(always)]
pub fn bulk_viscosity_length(x: &[Vec3; 8], volume: f64) -> f64 {
    // a plain loop: inlined into the kernel, the iterator's per-face closure
    // cost more
    let mut largest = 0.0;
    for f in &HEX_FACES {
        largest = f64::max(largest, (x[f[2]] - x[f[0]]).cross(&(x[f[3]] - x[f[1]])).norm_squared());
    }
    volume / (0.5 * largest.sqrt())
}

/// The element's rate terms: the
/// bulk viscosity (a Kirchhoff stress added into `tau`, its power into
/// `out.viscous_power`, on the [`bulk_viscosity_length`] of the nodes `x` [m]),
/// the foam's material viscosity (`Foam::rate_terms`) and the
/// stable step into `out.dt`, for volume ratio `j`, volumetric rate `rate` [1/s],
/// current volume [m³], dilatational length [m] and wave speed `c` [m/s]. `l_vel`
/// gives the velocity gradient [1/s]; `viscous`: the foam's Maxwell branch stress
/// [Pa], advanced over `dt` [s]; `energies`: add the branch's stored energy into
/// `out.strain_energy` (`SolidOptions::energies`).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(crate) fn rate_terms(
    part: &Part,
    reference: &HexReference,
    l_vel: impl FnOnce() -> Mat3,
    x: &[Vec3; 8],
    j: f64,
    rate: f64,
    volume: f64,
    length: f64,
    c: f64,
    viscous: &mut Mat3,
    dt: f64,
    energies: bool,
    tau: &mut Mat3,
    out: &mut HexOutput,
) {
    let mut q_bulk = 0.0;
    if rate < 0.0 {
        // inline, not a closure: a closure was compiled as a call without AVX2
        let lq = bulk_viscosity_length(x, volume);
        let q = part.density * lq * (part.bulk_quadratic * part.bulk_quadratic * lq * rate * rate - part.bulk_linear * c * rate);
        *tau -= Mat3::identity() * (j * q);
        out.viscous_power += -q * rate * volume;
        // the damping speed of the stable step, (Q1 c + Q2² l|ε̇|) on the same length
        q_bulk = part.bulk_linear * c + part.bulk_quadratic * part.bulk_quadratic * lq * rate.abs();
    }
    out.dt = match &part.material {
        Material::Rubber { .. } => stable_step(length, q_bulk, c * c),
        Material::Foam(foam) => {
            let l0 = reference.reference_length;
            let stored = energies.then_some(&mut out.strain_energy);
            foam.rate_terms(l_vel, j, volume, length, l0, part.density, c, q_bulk, viscous, dt, tau, &mut out.viscous_power, stored)
        }
    };
}

/// [`hex_kernel`] with the part's constants of the step, which the pass evaluates
/// once per part.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub fn hex_kernel_with(
    part: &Part,
    reference: &HexReference,
    x: &[Vec3; 8],
    v: &[Vec3; 8],
    history: &mut HexHistory,
    opts: SolidOptions,
    step: &PartStep,
    force: &mut [Vec3; 8],
) -> Result<HexOutput, f64> {
    let (f, f_dot) = reference.gradients(x, v);
    let cof = cofactor(&f);
    let j = f.column(0).dot(&cof.column(0));
    if !(j > 0.0) {
        return Err(j);
    }
    let (lambda, dirs) = principal(&f);
    let mut out = HexOutput { volume_ratio: j, ..Default::default() };
    let response = part.material.principal_response(lambda, j, step.shear_modulus, &mut history.foam_max, opts.energies);
    if opts.energies {
        out.strain_energy = response.energy_density * reference.volume;
    }
    let (tau_principal, modulus) = (response.tau, response.wave_modulus);
    // Σₖ τₖ nₖ⊗nₖ = N diag(τ) Nᵀ
    let scaled = Mat3::from_columns(&[dirs.column(0) * tau_principal[0], dirs.column(1) * tau_principal[1], dirs.column(2) * tau_principal[2]]);
    let mut tau = scaled * dirs.transpose();
    if opts.viscoelastic {
        if let Some(viscous) = part.material.prony_kirchhoff(&f, &mut history.strain, &mut history.prony, &step.prony) {
            tau += viscous;
        }
    }
    let f_inv_t = cof * j.recip();
    // velocity gradient L = Ḟ F⁻¹: its trace (Ḟ : F⁻ᵀ) drives the bulk viscosity,
    // its symmetric part D the foam's material viscosity
    let rate = f_dot.dot(&f_inv_t);
    let volume = j * reference.volume;
    let length = dilatational_length(reference, &f_inv_t);
    let c = (modulus / part.density).sqrt();
    rate_terms(part, reference, || f_dot * f_inv_t.transpose(), x, j, rate, volume, length, c, &mut history.foam_viscous, opts.dt, opts.energies, &mut tau, &mut out);
    let p = tau * f_inv_t;
    let moduli = step.hourglass_moduli(response.secant_modulus, opts.viscoelastic);
    let sums = corner_sums(x);
    let (q_force, hourglass_energy) = reference.hourglass_update(&f, &sums, &moduli, &mut history.hourglass);
    out.hourglass_energy = hourglass_energy;
    reference.nodal_forces(&p, &q_force, force);
    Ok(out)
}

/// An element that inverted during the pass.
#[derive(Debug, Clone, Copy)]
pub struct Inverted {
    pub element: usize,
    pub volume_ratio: f64,
}

/// The signature of [`hex_kernel_with`].
type Kernel = fn(&Part, &HexReference, &[Vec3; 8], &[Vec3; 8], &mut HexHistory, SolidOptions, &PartStep, &mut [Vec3; 8]) -> Result<HexOutput, f64>;

/// Every element's `kernel` (in parallel), its forces into `buffers`; the
/// lowest-numbered inverted element, whatever the thread count.
#[allow(clippy::too_many_arguments)]
fn element_pass<K>(model: &Model, x: &[Vec3], v: &[Vec3], history: &mut [HexHistory], buffers: &mut SolidBuffers, opts: SolidOptions, part_step: &[PartStep], kernel: K) -> Option<Inverted>
where
    K: Fn(&Part, &HexReference, &[Vec3; 8], &[Vec3; 8], &mut HexHistory, SolidOptions, &PartStep, &mut [Vec3; 8]) -> Result<HexOutput, f64> + Sync,
{
    buffers
        .hex_force
        .par_iter_mut()
        .zip(buffers.hex_out.par_iter_mut())
        .zip(history.par_iter_mut())
        .enumerate()
        .filter_map(|(e, ((force, out), hist))| {
            let (xe, ve) = gather_nodes(&model.hex_nodes[e], x, v);
            let part_index = model.hex_part[e] as usize;
            match kernel(&model.parts[part_index], &model.hex_ref[e], &xe, &ve, hist, opts, &part_step[part_index], force) {
                Ok(o) => {
                    *out = o;
                    None
                }
                Err(j) => Some(Inverted { element: e, volume_ratio: j }),
            }
        })
        .min_by_key(|bad| bad.element)
}

/// The positions and velocities of an element's `nodes`, component by
/// component: copying whole `Vec3`s through `array::from_fn` compiled to a
/// `memcpy` call per node.
#[inline(always)]
fn gather_nodes(nodes: &[u32; 8], x: &[Vec3], v: &[Vec3]) -> ([Vec3; 8], [Vec3; 8]) {
    let mut xe = [Vec3::zeros(); 8];
    let mut ve = [Vec3::zeros(); 8];
    for a in 0..8 {
        let n = nodes[a] as usize;
        let (p, w) = (&x[n], &v[n]);
        xe[a] = Vec3::new(p.x, p.y, p.z);
        ve[a] = Vec3::new(w.x, w.y, w.z);
    }
    (xe, ve)
}

/// [`hex_kernel_with`] compiled for AVX2 (the kernel and what it calls are
/// inlined into it). The wider registers and three-operand forms save most of the
/// baseline's register copies; the arithmetic, and so every rounding, is the
/// baseline's, since Rust never fuses a multiply and an add on its own: the
/// results are bit-identical.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[allow(clippy::too_many_arguments)]
fn hex_kernel_avx2(
    part: &Part,
    reference: &HexReference,
    x: &[Vec3; 8],
    v: &[Vec3; 8],
    history: &mut HexHistory,
    opts: SolidOptions,
    step: &PartStep,
    force: &mut [Vec3; 8],
) -> Result<HexOutput, f64> {
    hex_kernel_with(part, reference, x, v, history, opts, step, force)
}

/// The element pass with the fastest kernel this CPU runs.
fn element_pass_dispatch(model: &Model, x: &[Vec3], v: &[Vec3], history: &mut [HexHistory], buffers: &mut SolidBuffers, opts: SolidOptions, part_step: &[PartStep]) -> Option<Inverted> {
    #[cfg(target_arch = "x86_64")]
    if std::is_x86_feature_detected!("avx2") {
        return element_pass(model, x, v, history, buffers, opts, part_step, |p, r, xe, ve, h, o, s, f| {
            // SAFETY: hex_kernel_avx2 differs from hex_kernel_with only in being
            // compiled for AVX2, so calling it is sound exactly when the CPU
            // running it has AVX2, which the runtime check above has established.
            unsafe { hex_kernel_avx2(p, r, xe, ve, h, o, s, f) }
        });
    }
    element_pass(model, x, v, history, buffers, opts, part_step, hex_kernel_with as Kernel)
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
    let part_step: Vec<PartStep> = model.parts.iter().map(|p| PartStep::new(p, opts.dt)).collect();
    let failure = element_pass_dispatch(model, x, v, history, buffers, opts, &part_step);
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
mod tests;
