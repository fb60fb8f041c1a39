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
}

/// Largest strain used in the loading curve, as a fraction of e_d: beyond it the
/// curve continues linearly with the tangent there, so the stress stays finite
/// while the element's own inversion check reports a crushed element.
const DENSE_LIMIT: f64 = 0.95;

impl Foam {
    /// Loading-curve nominal stress [Pa] and tangent [Pa] at compressive strain `e`.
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

    /// Energy per reference volume [J/m³] stored on the loading curve at strain `e`
    /// (trapezoid-free closed form of ∫₀ᵉ s de inside the curve's smooth range).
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
        Foam { modulus: 1.0e6, densification: 0.8, hysteresis: 0.3, shape: 2.0 }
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
    fn no_hysteresis_means_elastic() {
        let mut f = felt();
        f.hysteresis = 1.0;
        let mut e_max = 0.5;
        let (tau, _) = f.kirchhoff([0.8, 1.0, 1.0], &mut e_max);
        let (s, _) = f.loading(0.2);
        assert!((tau[0] + 0.8 * s).abs() < 1e-9 * s);
    }
}
