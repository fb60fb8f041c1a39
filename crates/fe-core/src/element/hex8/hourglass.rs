//! Physical hourglass stabilisation of the one-point hexahedron: the
//! assumed-strain stiffness of Belytschko & Bindeman (1993, CMAME 105:225,
//! "ASQBI": assumed strain, quintessential bending, incompressible), in the
//! element's co-rotational axes, with the hourglass forces relaxing as the
//! material does.
//!
//! In axes along the element's half-lengths lᵢ (i = ξ, η, ζ), mode m < 3 is the
//! field hₘ = the product of the two natural coordinates other than ξₘ, mode 3 is
//! ξηζ, and qₘᵢ is the amplitude of the displacement uᵢ = qₘᵢ hₘ. The strains of
//! these fields, linear in one natural coordinate ξₖ each, are
//!
//! - bending: εᵢᵢ = qⱼᵢ ξₖ/lᵢ for i ≠ j (mode j, k the third axis);
//! - twist: γᵢⱼ = (qᵢᵢ/lⱼ + qⱼⱼ/lᵢ) ξₖ;
//! - parasitic shear: γᵢⱼ = qⱼᵢ ξᵢ/lⱼ and the like, which a trilinear field makes
//!   where a bent continuum has none (it locks a thin element in bending).
//!
//! The assumed strain keeps the bending and twist strains and replaces, for each
//! ξₖ, the normal strain εₖₖ that no mode gives and the parasitic shears by
//! enhanced strains free of stress (their conjugate stresses vanish: the
//! assumed-strain orthogonality), so each ξₖ-part is a plane stress state in the
//! plane normal to axis k. Exactly integrated over a rectangular brick, per unit
//! shear modulus μ and with Poisson's ratio ν,
//!
//! U/μ = V/6 Σₖ [cₙ(εᵢ² + εⱼ²) + 2cₚ εᵢεⱼ + γᵢⱼ²] + V/18 cₑ Σᵢ (q₃ᵢ/lᵢ)²,
//!
//! cₙ = 2/(1−ν) (Ē/μ with Ē = E/(1−ν²)), cₚ = ν cₙ, cₑ = 2(1+ν) (E/μ). A
//! brick then bends as the continuum does, in a beam (E, its lateral strain
//! taken up by the partner mode), a plate (E/(1−ν²), E/(1−ν) biaxially) and in
//! twist (μ), with ν → ½ (cₙ → 4) and without a tuned constant; mode 3 has only
//! its normal strains, as in the ASQBI element. [`HourglassStiffness`] states the
//! same strains in the element's natural basis, so a parallelogram bends as a
//! rectangle does (the form above is its rectangular case). The generalised forces are
//! Q = ∂U/∂q in the co-rotational axes: the elastic part is the current shear
//! modulus times K̂q (a foam's modulus follows its compression, and an update
//! μK̂Δq at a varying μ would lock in force), and each of the
//! material's Prony branches carries its own part, which decays with the branch
//! (Qᵦ ← e^(−βΔt) Qᵦ + gain Gᵦ K̂Δq, the continuum's hereditary update), so the
//! hourglass resistance relaxes and dissipates as the element's stress does.

use super::{corner_sum, element_axes, CornerSums, HexReference, SUM_AXES, SUM_MODES};
use crate::material::PRONY_MAX_TERMS;
use crate::{Mat3, Vec3};

/// Generalised hourglass coordinates [m] or forces [N] in the element's axes,
/// `[mode][axis]`: modes ηζ, ξζ, ξη (the mode without natural coordinate m), ξηζ.
pub type ModeAxes = [[f64; 3]; 4];

/// The material's resistance to the hourglass modes over one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HourglassModuli {
    /// Shear modulus of the elastic (equilibrium) response [Pa].
    pub shear: f64,
    /// Per Prony branch: its decay e^(−βΔt) over the step [-] and gain × modulus
    /// [Pa] (`Prony::step_factors` × Gᵦ); the first `branches` are used.
    pub branch: [(f64, f64); PRONY_MAX_TERMS],
    pub branches: usize,
}

impl HourglassModuli {
    /// An elastic resistance of shear modulus `shear` [Pa].
    pub fn elastic(shear: f64) -> Self {
        Self { shear, branch: [(1.0, 0.0); PRONY_MAX_TERMS], branches: 0 }
    }
}

/// Poisson's ratio [-] of an isotropic material of bulk modulus `bulk` and shear
/// modulus `shear` [Pa].
pub fn poisson_ratio(bulk: f64, shear: f64) -> f64 {
    (3.0 * bulk - 2.0 * shear) / (2.0 * (3.0 * bulk + shear))
}

/// Hourglass history of one element, in its own axes.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct HourglassHistory {
    /// Mode amplitudes qₘᵢ at the last evaluation [m].
    pub amplitude: ModeAxes,
    /// K̂q: the elastic response's generalised forces per unit shear modulus
    /// [N/Pa] at the amplitudes, summed from the increments K̂Δq. The elastic
    /// force is the current modulus times it, so a foam whose modulus fell as it
    /// unloaded keeps no force its amplitudes no longer have.
    pub unit_force: ModeAxes,
    /// Generalised forces of each Prony branch [N].
    pub branch_force: [ModeAxes; PRONY_MAX_TERMS],
    /// The amplitudes and total forces as vectors [m], [N], one per mode, for the
    /// work of the step.
    pub amplitude_global: [Vec3; 4],
    pub force_global: [Vec3; 4],
    /// Work done by the hourglass forces [J] (stored and dissipated).
    pub energy: f64,
}

/// The three pairs (i, j), i < j, of element axes; k = 3 − i − j is the third.
const PAIRS: [(usize, usize); 3] = [(0, 1), (0, 2), (1, 2)];

/// The assumed-strain stiffness of one element per unit shear modulus, in its
/// natural (covariant) basis, so that a parallelogram element bends as a
/// rectangular one does: the strains of the hourglass field are the covariant
/// Eₐᵦ = ½(∂u/∂ξₐ·gᵦ + ∂u/∂ξᵦ·gₐ) on the element's half-axis vectors gₐ, and the
/// stress-free enhanced components are the contravariant stresses Sᵃᵇ that
/// involve the function's own coordinate. For a rectangular brick this is the
/// module's closed form.
#[derive(Debug, Clone, PartialEq)]
pub struct HourglassStiffness {
    /// The reference half-axis vectors gₐ [m] in the element's reference axes.
    pub basis: [Vec3; 3],
    /// Per pair (i, j) (k the third axis), the condensed stiffness on
    /// (Eᵢᵢ, Eⱼⱼ, 2Eᵢⱼ) of the part linear in ξₖ, times ∫ξₖ² dV = V/3 [m³/m⁴]:
    /// symmetric, entries 00, 01, 02, 11, 12, 22.
    pub plane: [[f64; 6]; 3],
    /// Per axis i, the uniaxial stiffness on Eᵢᵢ of mode ξηζ times V/9 [m³/m⁴].
    pub warp: [f64; 3],
}

/// Voigt order of the symmetric components (a, b) and their engineering factor.
const VOIGT: [(usize, usize); 6] = [(0, 0), (1, 1), (2, 2), (1, 2), (0, 2), (0, 1)];

impl HourglassStiffness {
    /// From the element's reference half-axis vectors `half_axes` [m], its volume
    /// [m³] and Poisson's ratio `nu` [-].
    pub fn new(half_axes: &[Vec3; 3], volume: f64, nu: f64) -> Self {
        let axes = element_axes(half_axes);
        let basis: [Vec3; 3] = std::array::from_fn(|a| Vec3::new(axes[0].dot(&half_axes[a]), axes[1].dot(&half_axes[a]), axes[2].dot(&half_axes[a])));
        let g = Mat3::from_fn(|a, b| basis[a].dot(&basis[b]));
        // covariant compliance per unit shear modulus, Eₐᵦ = Dₐᵦ꜀ₔ Sᶜᵈ:
        // ε = (σ − ν/(1+ν) tr σ I)/(2μ) written in the natural basis
        let factor = |i: usize| if i < 3 { 1.0 } else { 2.0 };
        let d = |row: usize, col: usize| {
            let ((a, b), (c, e)) = (VOIGT[row], VOIGT[col]);
            let tensor = 0.5 * (g[(a, c)] * g[(b, e)] + g[(a, e)] * g[(b, c)]) - nu / (1.0 + nu) * g[(a, b)] * g[(c, e)];
            0.5 * tensor * factor(row) * factor(col)
        };
        let plane = PAIRS.map(|(i, j)| {
            let kept = [i, j, 3 + (3 - i - j)];
            let block = Mat3::from_fn(|r, c| d(kept[r], kept[c]));
            let c = block.try_inverse().expect("an element's compliance is positive definite") * (volume / 3.0);
            [c[(0, 0)], c[(0, 1)], c[(0, 2)], c[(1, 1)], c[(1, 2)], c[(2, 2)]]
        });
        let warp = std::array::from_fn(|i| volume / 9.0 / d(i, i));
        Self { basis, plane, warp }
    }

    /// K̂ q: the generalised forces [N/Pa] per unit shear modulus of mode
    /// amplitudes `q` [m] in the element's axes, ∂(U/μ)/∂q.
    #[inline(always)]
    pub fn unit_forces(&self, q: &ModeAxes) -> ModeAxes {
        let g = &self.basis;
        let v = |m: usize| Vec3::new(q[m][0], q[m][1], q[m][2]);
        let mut f = [Vec3::zeros(); 4];
        for (p, &(i, j)) in PAIRS.iter().enumerate() {
            let (qi, qj) = (v(i), v(j));
            let e = [qj.dot(&g[i]), qi.dot(&g[j]), qj.dot(&g[j]) + qi.dot(&g[i])];
            let c = &self.plane[p];
            let s0 = c[0] * e[0] + c[1] * e[1] + c[2] * e[2];
            let s1 = c[1] * e[0] + c[3] * e[1] + c[4] * e[2];
            let s2 = c[2] * e[0] + c[4] * e[1] + c[5] * e[2];
            f[j] += g[i] * s0 + g[j] * s2;
            f[i] += g[j] * s1 + g[i] * s2;
        }
        let q3 = v(3);
        for i in 0..3 {
            f[3] += g[i] * (self.warp[i] * q3.dot(&g[i]));
        }
        f.map(|x| [x[0], x[1], x[2]])
    }
}

impl HexReference {
    /// Advance the hourglass history of the element with deformation gradient `f`
    /// and node [`super::corner_sums`] `sums` (qᵅ = (Σₐ xₐΓᵅₐ − F hᵅ)/8), in its
    /// current axes (so a rotated element resists its modes alike, and rigid
    /// motion gives no force), for the step's `moduli`. Returns the generalised
    /// forces Qᵅ [N] as global vectors, for [`Self::nodal_forces`], and the
    /// hourglass work [J]: the trapezoid-rule work of Qᵅ on Δqᵅ, so it closes the
    /// balance with the solid pass's work exactly.
    #[inline(always)]
    pub fn hourglass_update(&self, f: &Mat3, sums: &CornerSums, moduli: &HourglassModuli, hist: &mut HourglassHistory) -> ([Vec3; 4], f64) {
        // element_axes normalises, so the half axes' factor 1/8 drops out
        let axes = element_axes(&SUM_AXES.map(|s| corner_sum(sums, s)));
        // qᵅ = (Σₐ xₐΓᵅₐ − F hᵅ)/8 written out per component, with F hᵅ summed in
        // the order of nalgebra's product (so the bits are the same): through
        // array::from_fn it was left a call without AVX2, and in Vec3 form,
        // inlined, it made LLVM emit a vmovq that valgrind 3.19 cannot decode
        let mut q = [Vec3::zeros(); 4];
        for m in 0..4 {
            let (s, h) = (SUM_MODES[m], &self.hourglass_moment[m]);
            let fh = |i: usize| f[(i, 0)] * h.x + f[(i, 1)] * h.y + f[(i, 2)] * h.z;
            q[m] = Vec3::new((sums[0][s] - fh(0)) * 0.125, (sums[1][s] - fh(1)) * 0.125, (sums[2][s] - fh(2)) * 0.125);
        }
        let mut dq = [[0.0; 3]; 4];
        for m in 0..4 {
            for i in 0..3 {
                let qi = axes[i].dot(&q[m]);
                dq[m][i] = qi - hist.amplitude[m][i];
                hist.amplitude[m][i] = qi;
            }
        }
        let unit = self.hourglass_stiffness.unit_forces(&dq);
        let mut total = [[0.0; 3]; 4];
        for m in 0..4 {
            for i in 0..3 {
                hist.unit_force[m][i] += unit[m][i];
                total[m][i] = moduli.shear * hist.unit_force[m][i];
            }
        }
        for (b, &(decay, gain)) in moduli.branch[..moduli.branches].iter().enumerate() {
            let branch = &mut hist.branch_force[b];
            for m in 0..4 {
                for i in 0..3 {
                    branch[m][i] = decay * branch[m][i] + gain * unit[m][i];
                    total[m][i] += branch[m][i];
                }
            }
        }
        let mut force_modes = [Vec3::zeros(); 4];
        for m in 0..4 {
            let force_mode = axes[0] * total[m][0] + axes[1] * total[m][1] + axes[2] * total[m][2];
            hist.energy += 0.5 * (hist.force_global[m] + force_mode).dot(&(q[m] - hist.amplitude_global[m]));
            hist.force_global[m] = force_mode;
            hist.amplitude_global[m] = q[m];
            force_modes[m] = force_mode;
        }
        (force_modes, hist.energy)
    }
}
