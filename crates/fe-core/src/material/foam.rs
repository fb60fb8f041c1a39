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

    /// Loading-curve secant modulus s(e)/e [Pa] at compressive strain `e` (E in
    /// tension and unstrained).
    #[inline(always)]
    pub fn secant(&self, e: f64) -> f64 {
        if e <= 0.0 {
            self.modulus
        } else {
            self.loading(e).0 / e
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

    /// Principal Kirchhoff stresses [Pa] and the largest loading tangent [Pa] for
    /// principal stretches `lambda`, given the history maximum compression `e_max`
    /// (updated in place when the foam loads past it).
    #[inline(always)]
    pub fn kirchhoff(&self, lambda: [f64; 3], e_max: &mut f64) -> ([f64; 3], f64) {
        let e_now = lambda.iter().map(|l| 1.0 - l).fold(f64::MIN, f64::max);
        let phi = self.unloading_factor(e_now, *e_max);
        if e_now > *e_max {
            *e_max = e_now;
        }
        let mut tau = [0.0; 3];
        let mut tangent: f64 = self.modulus;
        for k in 0..3 {
            let e = 1.0 - lambda[k];
            let (s, t) = self.loading(e);
            // nominal compressive stress s → Kirchhoff τ = λ P = −λ s
            tau[k] = -lambda[k] * s * if e > 0.0 { phi } else { 1.0 };
            tangent = tangent.max(t);
        }
        (tau, tangent)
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
mod tests {
    use super::*;

    /// The felt the foam tests (and those of `stored`) use.
    pub(super) fn felt() -> Foam {
        Foam { modulus: 1.0e6, densification: 0.8, hysteresis: 0.3, shape: 2.0, viscosity: 5.0, viscosity_quadratic: 0.0, viscous_modulus: 0.0 }
    }

    #[test]
    fn loading_curve_stiffens_and_energy_is_its_integral() {
        let f = felt();
        let (s1, t1) = f.loading(0.1);
        let (s2, t2) = f.loading(0.5);
        assert!(s2 / 0.5 > s1 / 0.1 && t2 > t1);
        // numeric integral
        let n = 20000;
        let e = 0.7;
        let de = e / n as f64;
        let num: f64 = (0..n).map(|i| f.loading((i as f64 + 0.5) * de).0 * de).sum();
        assert!((num - f.loading_energy(e)).abs() < 1e-6 * num);
    }

    #[test]
    fn unloading_runs_below_loading_and_rejoins_at_the_maximum() {
        let f = felt();
        let mut e_max = 0.0;
        let (load, _) = f.kirchhoff([0.6, 1.0, 1.0], &mut e_max);
        assert!((e_max - 0.4).abs() < 1e-12);
        let (unload, _) = f.kirchhoff([0.8, 1.0, 1.0], &mut e_max);
        let (s, _) = f.loading(0.2);
        assert!(unload[0] > -0.8 * s && unload[0] < 0.0);
        assert!(load[0] < 0.0);
        assert!((f.unloading_factor(0.4, 0.4) - 1.0).abs() < 1e-12);
        assert!((f.unloading_factor(0.0, 0.4) - 0.3).abs() < 1e-12);
    }

    #[test]
    fn viscous_stress_is_linear_in_the_rate_and_dissipates() {
        let f = felt();
        let d = crate::Mat3::new(-200.0, 10.0, 0.0, 10.0, 50.0, 0.0, 0.0, 0.0, 30.0);
        let (s, power, _) = f.viscous_stress(&d);
        assert!((s[(0, 0)] + 1000.0).abs() < 1e-9 && (s[(0, 1)] - 50.0).abs() < 1e-9);
        // power = σ:D = η D:D
        assert!((power - (s.component_mul(&d)).sum()).abs() < 1e-9 * power && power > 0.0);
        let (s2, _, _) = f.viscous_stress(&(d * 2.0));
        assert!((s2 - s * 2.0).norm() < 1e-9);
        // the quadratic term: stress ∝ ‖D‖ D, power ∝ ‖D‖³
        let q = Foam { viscosity: 0.0, viscosity_quadratic: 0.01, ..felt() };
        let (s1, p1, eta) = q.viscous_stress(&d);
        let (s3, p3, _) = q.viscous_stress(&(d * 3.0));
        assert!((eta - 0.01 * d.norm()).abs() < 1e-12 && (s3 - s1 * 9.0).norm() < 1e-9 * s3.norm());
        assert!((p3 - 27.0 * p1).abs() < 1e-9 * p3);
    }

    /// One mass m on a Maxwell branch (spring κ, dashpot η), the branch's stress
    /// from the velocity of the step just taken, as the solid pass does: it follows
    /// the exact exponential at a constant rate, and it is stable at the larger of
    /// the spring's limit 2/ω and the dashpot's 2m/η, and not beyond both.
    #[test]
    fn viscous_branch_relaxes_exactly_and_is_stable_at_the_larger_limit() {
        let kappa = 4.0e6;
        let f = Foam { viscosity: 1.0, viscous_modulus: kappa, ..felt() };
        let tau = f.viscosity / kappa;
        // a constant rate: σ(t) = η D (1 − e^(−t/τ)), whatever the steps
        let d = crate::Mat3::from_diagonal(&crate::Vec3::new(-300.0, 0.0, 0.0));
        let mut sigma = crate::Mat3::zeros();
        for _ in 0..7 {
            f.viscous_branch(&mut sigma, &d, tau / 7.0);
        }
        let exact = -300.0 * f.viscosity * (1.0 - (-1.0f64).exp());
        assert!((sigma[(0, 0)] - exact).abs() < 1e-12 * exact.abs(), "{} {exact}", sigma[(0, 0)]);
        let (dissipation, stored, _) = f.viscous_branch(&mut sigma, &d, 0.0);
        assert!(dissipation == 0.0 && (stored - exact * exact / (2.0 * kappa)).abs() < 1e-9 * stored);
        // over a step, the work the rate does on the branch (∫σ:D dt, by quadrature)
        // is what the spring stores more plus what the dashpot dissipates, whether
        // the step is short or long against τ, and where the viscosity vanishes
        for (eta, eta2, dt) in [(1.0, 0.0, 0.1 * tau), (1.0, 0.0, 30.0 * tau), (0.0, 1e-3, 2.0 * tau), (0.0, 1e-3, 0.0)] {
            let g = Foam { viscosity: eta, viscosity_quadratic: eta2, ..f.clone() };
            let d = crate::Mat3::new(-200.0, 40.0, 0.0, 40.0, 90.0, 0.0, 0.0, 0.0, 30.0) * if dt > 0.0 { 1.0 } else { 0.0 };
            let start = crate::Mat3::new(500.0, -80.0, 10.0, -80.0, -300.0, 0.0, 10.0, 0.0, 120.0);
            let (_, stored0, _) = g.viscous_branch(&mut start.clone(), &d, 0.0);
            let mut sigma = start;
            let (power, stored1, eta_d) = g.viscous_branch(&mut sigma, &d, 1e-12f64.max(dt));
            let (target, _, _) = g.viscous_stress(&d);
            let t_relax = eta_d / kappa;
            let n = 200_000;
            let h = 1e-12f64.max(dt) / n as f64;
            let work: f64 = (0..n)
                .map(|i| {
                    let t = (i as f64 + 0.5) * h;
                    let s_t = target + (start - target) * if t_relax > 0.0 { (-t / t_relax).exp() } else { 0.0 };
                    s_t.dot(&d) * h
                })
                .sum();
            let dissipated = power * 1e-12f64.max(dt);
            let scale = stored0 + dissipated.abs() + work.abs();
            assert!((work - (stored1 - stored0) - dissipated).abs() < 1e-6 * scale, "{eta} {eta2} {dt}: {work} {stored0} {stored1} {dissipated}");
            assert!(dissipated >= 0.0);
        }
        // u'' = −σ/m, D = u' (unit area and length)
        let growth = |m: f64, eta: f64, dt: f64| {
            let g = Foam { viscosity: eta, ..f.clone() };
            // the velocity's largest growth from a unit start (the mass creeps to
            // rest, or rings on the spring)
            let (mut v, mut sigma) = (1.0, crate::Mat3::zeros());
            let mut peak: f64 = 0.0;
            for _ in 0..20000 {
                g.viscous_branch(&mut sigma, &crate::Mat3::from_diagonal(&crate::Vec3::new(v, 0.0, 0.0)), dt);
                v += -sigma[(0, 0)] / m * dt;
                peak = peak.max(v.abs());
            }
            peak
        };
        let m = 1.0;
        let spring = 2.0 * (m / kappa).sqrt();
        for eta in [1e-2, 1e0, 1e1, 1e2, 1e3, 1e5] {
            let dashpot = 2.0 * m / eta;
            let limit = spring.max(dashpot);
            assert!(growth(m, eta, 0.99 * limit) < 10.0, "eta {eta}: unstable below the limit");
            // beyond both limits it diverges (where they are far apart: near their
            // crossing the branch is stable somewhat beyond either)
            if spring / dashpot > 3.0 || dashpot / spring > 3.0 {
                assert!(growth(m, eta, 1.2 * limit) > 1e6, "eta {eta}: stable beyond the limit");
            }
        }
    }

    #[test]
    fn no_hysteresis_means_elastic() {
        let mut f = felt();
        f.hysteresis = 1.0;
        let mut e_max = 0.5;
        let (tau, _) = f.kirchhoff([0.8, 1.0, 1.0], &mut e_max);
        let (s, _) = f.loading(0.2);
        assert!((tau[0] + 0.8 * s).abs() < 1e-9 * s);
    }
}
