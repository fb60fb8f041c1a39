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
        let w = |e: f64| self.modulus * ed * ed * (-(1.0 - e / ed).ln() - e / ed);
        if e < lim {
            w(e)
        } else {
            let (s, t) = self.loading(lim);
            let de = e - lim;
            w(lim) + s * de + 0.5 * t * de * de
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn felt() -> Foam {
        Foam { modulus: 1.0e6, densification: 0.8, hysteresis: 0.3, shape: 2.0, viscosity: 5.0, viscosity_quadratic: 0.0 }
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
