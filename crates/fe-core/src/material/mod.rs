//! Constitutive models. Each returns principal Kirchhoff stresses (or a 2nd
//! Piola–Kirchhoff increment for the viscous history) from the deformation of one
//! element; the element kernel turns them into nodal forces.

pub mod check;
pub mod foam;
pub mod ogden;
pub mod prony;

pub use foam::Foam;
pub use ogden::Ogden;
pub use prony::{Prony, PRONY_MAX_TERMS};

use crate::element::hex8::hourglass::poisson_ratio;
use crate::element::hex8::HourglassModuli;
use crate::Mat3;

/// The material of a part.
#[derive(Debug, Clone, PartialEq)]
pub enum Material {
    /// Nearly incompressible rubber: Ogden hyperelastic + Prony shear relaxation.
    Rubber { ogden: Ogden, prony: Prony },
    /// Compressible low-density foam with hysteretic unloading (ball felt).
    Foam(Foam),
}

/// What a material gives an element for its principal stretches.
#[derive(Debug, Clone, Copy)]
pub struct PrincipalResponse {
    /// Principal Kirchhoff stresses [Pa].
    pub tau: [f64; 3],
    /// Stored energy per reference volume [J/m³].
    pub energy_density: f64,
    /// P-wave modulus of the current state [Pa], for the stable step.
    pub wave_modulus: f64,
    /// A foam's loading secant s(e)/e at its largest principal compression [Pa],
    /// for its hourglass resistance (0 for a rubber, whose moduli are fixed).
    pub secant_modulus: f64,
}

impl Material {
    /// The response to principal stretches `lambda` at volume ratio `j` [-]; `shear`
    /// is the rubber's instantaneous shear modulus [Pa] and `e_max` the foam's
    /// largest compression so far (updated as it loads past it). `energy`: evaluate
    /// the foam's stored energy (a quadrature per direction, read only for the
    /// report); without it `energy_density` is 0 for a foam. The rubber's comes
    /// with its stresses at next to no cost and is always given.
    #[inline(always)]
    pub fn principal_response(&self, lambda: [f64; 3], j: f64, shear: f64, e_max: &mut f64, energy: bool) -> PrincipalResponse {
        match self {
            Material::Rubber { ogden, .. } => {
                let (tau, w) = ogden.kirchhoff(lambda);
                PrincipalResponse { tau, energy_density: w, wave_modulus: ogden.wave_modulus(j, shear), secant_modulus: 0.0 }
            }
            Material::Foam(foam) => {
                let (tau, tangent, secant) = foam.kirchhoff(lambda, e_max);
                let w = if energy { lambda.iter().map(|l| foam.stored_energy(1.0 - l, *e_max)).sum::<f64>() } else { 0.0 };
                PrincipalResponse { tau, energy_density: w, wave_modulus: tangent, secant_modulus: secant }
            }
        }
    }

    /// Poisson's ratio [-] of the hourglass stiffness: a rubber's from its bulk and
    /// instantaneous shear modulus (an impact loads it at that rate); the felt's
    /// principal stresses are uncoupled, ν = 0.
    pub fn hourglass_poisson(&self) -> f64 {
        match self {
            Material::Rubber { ogden, prony } => poisson_ratio(ogden.bulk, ogden.shear_modulus() + prony.instantaneous_shear()),
            Material::Foam(_) => 0.0,
        }
    }

    /// The rubber's hourglass resistance over a step with Prony `factors`
    /// (`Prony::step_factors`): its equilibrium shear modulus, and each branch
    /// decaying as the branch's stress does; `viscoelastic` false: the elastic
    /// response alone (a relaxation), as the element's stress. None for a foam,
    /// whose resistance follows its current secant ([`Self::foam_hourglass_moduli`]).
    pub fn hourglass_moduli(&self, factors: &[(f64, f64); PRONY_MAX_TERMS], viscoelastic: bool) -> Option<HourglassModuli> {
        let Material::Rubber { ogden, prony } = self else {
            return None;
        };
        let mut moduli = HourglassModuli::elastic(ogden.shear_modulus());
        if viscoelastic {
            for (b, &g) in prony.g.iter().enumerate() {
                let (decay, gain) = factors[b];
                moduli.branch[b] = (decay, gain * g);
            }
            moduli.branches = prony.g.len();
        }
        Some(moduli)
    }

    /// A foam's hourglass resistance at its loading secant `secant` [Pa]: the
    /// felt's principal stresses are uncoupled (ν = 0), so its shear modulus is half
    /// the modulus. The force is that modulus times the amplitudes (a total form), so
    /// the secant s(e)/e, not the tangent, is the modulus that goes with it: a crushed
    /// felt resists as its loading curve does (not φ-scaled while it unloads), and a
    /// felt back at its shape carries nothing. μ(e)K̂q is no potential's gradient, so
    /// a cycle that bends the felt, crushes it and unbends it returns ½Δμ qK̂q more
    /// work than it took: the hourglass account books it, the balance still closes.
    #[inline(always)]
    pub fn foam_hourglass_moduli(secant: f64) -> HourglassModuli {
        HourglassModuli::elastic(0.5 * secant)
    }

    /// The Prony factors over a step `dt` [s] (`Prony::step_factors`; ones for a foam).
    pub fn prony_step_factors(&self, dt: f64) -> [(f64, f64); PRONY_MAX_TERMS] {
        match self {
            Material::Rubber { prony, .. } => prony.step_factors(dt),
            Material::Foam(_) => [(1.0, 1.0); PRONY_MAX_TERMS],
        }
    }

    /// The Prony branches' Kirchhoff stress F S_v Fᵀ [Pa] for the deformation
    /// gradient `f`, advancing the Green strain `strain` and the branch stresses
    /// `branches` with the step's `factors`; None for a foam or a rubber without
    /// branches.
    #[inline(always)]
    pub fn prony_kirchhoff(&self, f: &Mat3, strain: &mut Mat3, branches: &mut [Mat3; PRONY_MAX_TERMS], factors: &[(f64, f64); PRONY_MAX_TERMS]) -> Option<Mat3> {
        let Material::Rubber { prony, .. } = self else {
            return None;
        };
        if prony.g.is_empty() {
            return None;
        }
        let green = (f.transpose() * f - Mat3::identity()) * 0.5;
        let de = green - *strain;
        *strain = green;
        let s_v = prony.advance_with(branches, &de, factors);
        Some(f * s_v * f.transpose())
    }
}

/// Stable step [s] of an element of length `length` [m] for a wave speed² `c2`
/// [m²/s²] and a damping speed `q` [m/s] (the bulk viscosity's ζ·c): l/(q + √(q² + c²)).
#[inline(always)]
pub fn stable_step(length: f64, q: f64, c2: f64) -> f64 {
    length / (q + (q * q + c2).sqrt())
}
