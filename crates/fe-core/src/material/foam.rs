//! Compressible low-density foam with hysteretic unloading (the ball's felt).
//!
//! The felt is a thin, highly porous layer: its lateral expansion under
//! compression is negligible, so each principal direction carries its own nominal
//! stress (Poisson ratio ≈ 0), the assumption of LS-DYNA's *MAT_LOW_DENSITY_FOAM
//! (*MAT_057). The loading curve of nominal compressive stress against nominal
//! compressive strain e = 1 − λ stiffens as the fibres pack:
//!
//!   s(e) = E e / (1 − e/e_d)    for 0 ≤ e < e_d (densification strain e_d),
//!   s(e) = E e                  in tension (e < 0).
//!
//! Unloading from the largest compression reached so far, e_max, follows the lower
//! curve s(e)·φ with φ = h + (1 − h)(e/e_max)^n, so a loading–unloading cycle
//! dissipates energy as felt does; h = 1 gives an elastic felt. Reloading runs up
//! the unloading curve and rejoins the loading curve at e_max. This is the
//! hysteretic-unloading idea of *MAT_057 (its HU and SHAPE parameters) written as a
//! closed-form curve so that it needs no tabulated data, which were not published
//! for this felt; E, h and n are calibrated against ball rebound.
//!
//! The felt's rate-dependent loss is a material viscosity, Cauchy stress
//! σᵥ = (η + η₂‖D‖) D with D the rate of deformation and ‖D‖ = √(D:D): the linear
//! (Darcy) and quadratic (Forchheimer) drag of the air forced through a porous
//! fibre mat, so the loss grows with impact speed as a felt's does. Unlike the
//! bulk-viscosity form q ∝ ρ l c ε̇, whose dissipation grows with element length l,
//! η [Pa·s] and η₂ [Pa·s²] are material constants, and the felt's loss does not
//! change when the mesh is refined.
//!
//! With a viscous modulus κ > 0 the viscosity sits in series with a spring (a
//! Maxwell branch): its stress relaxes towards (η + η₂‖D‖) D with the time
//! τ = (η + η₂‖D‖)/κ. For κ large enough that τ is microseconds, the loss over an
//! impact of milliseconds is the dashpot's, but the branch stiffens no element
//! beyond κ. That matters for the explicit step: a dashpot on its own limits it
//! to about ρ₀ l l₀/(2η) (lengths l and l₀ across the element, current and
//! reference), which shrinks as felt is crushed to a fraction of its thickness
//! under the strings, while the branch, integrated exactly over each step, is
//! stable at the step of its spring (the larger of the two; `viscous_branch`).
//! The branch's stress turns with the material (`spin`).

use crate::material::stable_step;
use crate::Mat3;

/// Felt foam parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct Foam {
    /// Initial compressive modulus E [Pa].
    pub modulus: f64,
    /// Densification strain e_d [-], 0 < e_d ≤ 1.
    pub densification: f64,
    /// Unloading stress ratio h at full unload [-], 0 < h ≤ 1 (1 = no hysteresis).
    pub hysteresis: f64,
    /// Unloading curve shape exponent n [-], > 0.
    pub shape: f64,
    /// Linear material viscosity η [Pa·s], ≥ 0.
    pub viscosity: f64,
    /// Quadratic material viscosity η₂ [Pa·s²], ≥ 0 (σᵥ = (η + η₂‖D‖) D).
    pub viscosity_quadratic: f64,
    /// Modulus κ [Pa] of the spring in series with the viscosity, ≥ 0; 0: none
    /// (the viscous stress follows the rate at once).
    pub viscous_modulus: f64,
}

/// Largest strain used in the loading curve, as a fraction of e_d: beyond it the
/// curve continues linearly with the tangent there, so the stress stays finite
/// while the element's own inversion check reports a crushed element.
const DENSE_LIMIT: f64 = 0.95;

impl Foam {
    /// Loading-curve nominal stress [Pa] and tangent [Pa] at compressive strain `e`.
    #[inline(always)]
    pub fn loading(&self, e: f64) -> (f64, f64) {
        if e <= 0.0 {
            return (self.modulus * e, self.modulus);
        }
        let ed = self.densification;
        let lim = DENSE_LIMIT * ed;
        let curve = |e: f64| {
            let d = 1.0 - e / ed;
            (self.modulus * e / d, self.modulus / (d * d))
        };
        if e < lim {
            curve(e)
        } else {
            let (s, t) = curve(lim);
            (s + t * (e - lim), t)
        }
    }

    /// Unloading factor φ for current compression `e` below the history maximum.
    #[inline(always)]
    pub fn unloading_factor(&self, e: f64, e_max: f64) -> f64 {
        if e >= e_max || e_max <= 0.0 {
            return 1.0;
        }
        let r = (e.max(0.0) / e_max).clamp(0.0, 1.0);
        self.hysteresis + (1.0 - self.hysteresis) * r.powf(self.shape)
    }

    /// Principal Kirchhoff stresses [Pa], the largest loading tangent [Pa] and the
    /// loading curve's secant s(e)/e at the largest compression [Pa] (E where
    /// none is compressed) for
    /// principal stretches `lambda`, given the history maximum compression `e_max`
    /// (updated in place when the foam loads past it).
    #[inline(always)]
    pub fn kirchhoff(&self, lambda: [f64; 3], e_max: &mut f64) -> ([f64; 3], f64, f64) {
        let e_now = lambda.iter().map(|l| 1.0 - l).fold(f64::MIN, f64::max);
        let phi = self.unloading_factor(e_now, *e_max);
        if e_now > *e_max {
            *e_max = e_now;
        }
        let mut tau = [0.0; 3];
        let mut tangent: f64 = self.modulus;
        let mut secant = self.modulus;
        for k in 0..3 {
            let e = 1.0 - lambda[k];
            let (s, t) = self.loading(e);
            // nominal compressive stress s → Kirchhoff τ = λ P = −λ s
            tau[k] = -lambda[k] * s * if e > 0.0 { phi } else { 1.0 };
            tangent = tangent.max(t);
            if e == e_now && e > 0.0 {
                secant = s / e;
            }
        }
        (tau, tangent, secant)
    }

    /// Viscous Cauchy stress [Pa] for the rate of deformation `d` [1/s], the power
    /// it dissipates per current volume [W/m³] (≥ 0), and the effective viscosity
    /// η + η₂‖D‖ [Pa·s] that bounds the stable step.
    #[inline(always)]
    pub fn viscous_stress(&self, d: &crate::Mat3) -> (crate::Mat3, f64, f64) {
        let rate2 = d.norm_squared();
        let eta = self.viscosity + self.viscosity_quadratic * rate2.sqrt();
        (d * eta, eta * rate2, eta)
    }

    /// Advance the Maxwell branch's Cauchy stress `sigma` [Pa] over a step `dt` [s]
    /// at the rate of deformation `d` [1/s], exactly for a rate constant over the
    /// step: σ ← a σ + (1 − a) σ∞, σ∞ = (η + η₂‖D‖) D, a = exp(−Δt κ/(η + η₂‖D‖))
    /// (`dt` = 0: no change). Returns the mean power the dashpot dissipated over the
    /// step per current volume [W/m³], the energy the spring stores ‖σ‖²/(2κ) [J/m³]
    /// and the viscosity η + η₂‖D‖ [Pa·s].
    ///
    /// The dissipation is the exact ∫‖σ(t)‖²/η dt over the step, σ(t) = σ∞ + (σ₀ − σ∞)e^(−t/τ):
    /// η‖D‖²Δt + 2σ∞:(σ₀ − σ∞)(1 − a)/κ + ‖σ₀ − σ∞‖²(1 − a²)/(2κ), which stays finite
    /// where η → 0 (the spring's energy is released at once) instead of the
    /// instantaneous ‖σ‖²/η, which a lagging stress over a vanishing viscosity blows up.
    ///
    /// Stability, for one mass m on the branch (spring κ, dashpot η, τ = η/κ, a =
    /// e^(−Δt/τ)): the stress at step n is a σⁿ⁻¹ + κτ(1 − a)/Δt (uⁿ − uⁿ⁻¹), and
    /// besides z = 1 the characteristic roots solve z² − (1 + a − w) z + a = 0 with
    /// w = Δt² κτ(1 − a)/(Δt m). Both lie in the unit circle when w ≤ 2(1 + a), that is
    /// ω²Δt² tanh(Δt/2τ)/(Δt/τ) ≤ 2 with ω² = κ/m. Since tanh(x/2)/x is below both
    /// 1/2 and 1/x, the step is stable if ωΔt ≤ 2 (the spring's limit) or if
    /// ηΔt/m ≤ 2 (the dashpot's): either limit will do, so the element takes the
    /// larger.
    #[inline(always)]
    pub fn viscous_branch(&self, sigma: &mut crate::Mat3, d: &crate::Mat3, dt: f64) -> (f64, f64, f64) {
        let (target, _, eta) = self.viscous_stress(d);
        let mut power = 0.0;
        if dt > 0.0 {
            let a = if eta > 0.0 { (-dt * self.viscous_modulus / eta).exp() } else { 0.0 };
            let excess = *sigma - target;
            let dissipated = eta * d.norm_squared() * dt
                + (2.0 * target.dot(&excess) * (1.0 - a) + 0.5 * excess.norm_squared() * (1.0 - a * a)) / self.viscous_modulus;
            power = dissipated / dt;
            *sigma = *sigma * a + target * (1.0 - a);
        }
        (power, 0.5 * sigma.norm_squared() / self.viscous_modulus, eta)
    }

    /// The felt's material viscosity in an element and its stable step [s]: adds the
    /// viscous Kirchhoff stress into `tau` [Pa], its power into `viscous_power` [W]
    /// and a Maxwell branch's stored energy into `strain_energy` [J] (None: not asked). `l_vel` gives
    /// the velocity gradient [1/s] (asked only when the felt is viscous); `j` [-],
    /// `volume` [m³] and `length` [m] are the element's volume ratio, current volume
    /// and dilatational length, `l0` [m] its reference length, `density` [kg/m³],
    /// `c` [m/s] the wave speed, `q_bulk` [m/s] the bulk viscosity's damping speed;
    /// `viscous` is the branch's Cauchy stress [Pa], advanced over `dt` [s].
    ///
    /// The felt works in nominal stress: its stiffness is tangent · V₀Σ|Bₐ|² with the
    /// reference gradients, so its step length is the reference one (a crushed felt
    /// element is thin, but no stiffer per unit reference length than its tangent).
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    pub fn rate_terms(
        &self,
        l_vel: impl FnOnce() -> Mat3,
        j: f64,
        volume: f64,
        length: f64,
        l0: f64,
        density: f64,
        c: f64,
        q_bulk: f64,
        viscous: &mut Mat3,
        dt: f64,
        tau: &mut Mat3,
        viscous_power: &mut f64,
        strain_energy: Option<&mut f64>,
    ) -> f64 {
        let step = |q: f64, c2: f64| stable_step(l0, q, c2);
        if !(self.viscosity > 0.0 || self.viscosity_quadratic > 0.0) {
            return step(q_bulk, c * c);
        }
        let l_vel = l_vel();
        let d = (l_vel + l_vel.transpose()) * 0.5;
        let eta = if self.viscous_modulus > 0.0 {
            // turned half the step's rotation, relaxed towards the rate of the
            // middle of the step, turned the other half: second order in ωΔt
            spin::turn_with_spin(viscous, &l_vel, 0.5 * dt);
            let (power, stored, eta) = self.viscous_branch(viscous, &d, dt);
            spin::turn_with_spin(viscous, &l_vel, 0.5 * dt);
            *tau += *viscous * j;
            *viscous_power += power * volume;
            if let Some(e) = strain_energy {
                *e += stored * volume;
            }
            eta
        } else {
            let (sigma, power, eta) = self.viscous_stress(&d);
            *tau += sigma * j;
            *viscous_power += power * volume;
            eta
        };
        // a Cauchy stress η D damps the dilatational mode with ζ = q/c, and a Cauchy
        // modulus κ adds κ J l₀²/(ρ₀ l²) to ρ₀c² (l₀, l: reference and current lengths;
        // η/(ρ₀ l) and κ l₀/(ρ₀ l) in uniaxial compression)
        let scale = j * l0 / (density * length * length);
        let mut dt_stable = step(q_bulk + eta * scale, c * c);
        if self.viscous_modulus > 0.0 {
            // either limit keeps the branch stable (`viscous_branch`)
            dt_stable = dt_stable.max(step(q_bulk, c * c + self.viscous_modulus * scale * l0));
        }
        dt_stable
    }

    /// Energy per reference volume [J/m³] stored on the loading curve at strain `e`
    /// (trapezoid-free closed form of ∫₀ᵉ s de inside the curve's smooth range).
    #[inline(always)]
    pub fn loading_energy(&self, e: f64) -> f64 {
        if e <= 0.0 {
            return 0.5 * self.modulus * e * e;
        }
        // ∫ E e/(1 − e/ed) de = E ed² [−ln(1 − e/ed) − e/ed]
        let ed = self.densification;
        let lim = DENSE_LIMIT * ed;
        // (ln_1p: ln(1 − e/e_d) + e/e_d ≈ −½(e/e_d)² is rounding for small e otherwise)
        let w = |e: f64| self.modulus * ed * ed * (-(-e / ed).ln_1p() - e / ed);
        if e < lim {
            w(e)
        } else {
            let (s, t) = self.loading(lim);
            let de = e - lim;
            w(lim) + s * de + 0.5 * t * de * de
        }
    }
}

mod spin;
mod stored;

#[cfg(test)]
mod tests;
