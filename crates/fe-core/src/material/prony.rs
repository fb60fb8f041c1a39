//! Prony-series shear relaxation on top of the hyperelastic response.
//!
//! G(t) = Σᵢ Gᵢ exp(−βᵢ t). The viscous 2nd Piola–Kirchhoff stress is the hereditary
//! integral S_v = ∫ 2G(t − s) dev(Ė(s)) ds over the Green–Lagrange strain E, as in
//! LS-DYNA's viscoelastic rubber (Hallquist, LS-DYNA Theory Manual, *MAT_077). Each
//! term is advanced exactly for a strain rate constant over the step:
//! Sᵢ ← e^(−βᵢΔt) Sᵢ + 2Gᵢ (1 − e^(−βᵢΔt))/(βᵢΔt) dev(ΔE).

use crate::Mat3;

/// Most Prony terms a part can have.
pub const PRONY_MAX_TERMS: usize = 6;

/// Prony series. `g` [Pa] and `beta` [1/s] have the same length (0..=6).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Prony {
    /// Shear relaxation moduli Gᵢ [Pa].
    pub g: Vec<f64>,
    /// Decay constants βᵢ [1/s].
    pub beta: Vec<f64>,
}

impl Prony {
    /// Instantaneous added shear modulus Σ Gᵢ [Pa].
    pub fn instantaneous_shear(&self) -> f64 {
        self.g.iter().sum()
    }

    /// Decay e^(−βᵢΔt) and gain (1 − e^(−βᵢΔt))/(βᵢΔt) [-] of each term over a step
    /// `dt` [s]. They depend on the step only, so the solid pass evaluates them once
    /// per part and step rather than once per element.
    pub fn step_factors(&self, dt: f64) -> [(f64, f64); PRONY_MAX_TERMS] {
        let mut factors = [(1.0, 1.0); PRONY_MAX_TERMS];
        for (i, &beta) in self.beta.iter().enumerate() {
            let x = beta * dt;
            let decay = (-x).exp();
            // (1 − e^−x)/x → 1 for small x; the series keeps it accurate there.
            let gain = if x > 1e-6 { (1.0 - decay) / x } else { 1.0 - 0.5 * x };
            factors[i] = (decay, gain);
        }
        factors
    }

    /// Advance the term stresses `terms` (2nd Piola–Kirchhoff [Pa]) by the Green
    /// strain increment `de` over `dt` [s]; returns their sum.
    pub fn advance(&self, terms: &mut [Mat3; PRONY_MAX_TERMS], de: &Mat3, dt: f64) -> Mat3 {
        self.advance_with(terms, de, &self.step_factors(dt))
    }

    /// [`Prony::advance`] with the step's factors from [`Prony::step_factors`].
    #[inline(always)]
    pub fn advance_with(&self, terms: &mut [Mat3; PRONY_MAX_TERMS], de: &Mat3, factors: &[(f64, f64); PRONY_MAX_TERMS]) -> Mat3 {
        let dev = de - Mat3::identity() * (de.trace() / 3.0);
        let mut total = Mat3::zeros();
        for (i, &g) in self.g.iter().enumerate() {
            let (decay, gain) = factors[i];
            terms[i] = terms[i] * decay + dev * (2.0 * g * gain);
            total += terms[i];
        }
        total
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A step in shear strain γ held constant relaxes as σ₁₂(t) = Σ Gᵢ γ e^(−βᵢ t).
    #[test]
    fn step_strain_relaxes_as_the_analytic_series() {
        let p = Prony { g: vec![1.0e6, 0.5e6], beta: vec![100.0, 1000.0] };
        let mut terms = [Mat3::zeros(); PRONY_MAX_TERMS];
        let gamma = 0.01;
        let mut de = Mat3::zeros();
        de[(0, 1)] = 0.5 * gamma;
        de[(1, 0)] = 0.5 * gamma;
        // apply the step over one tiny increment
        let dt0 = 1e-9;
        p.advance(&mut terms, &de, dt0);
        let mut t = dt0;
        let dt = 1e-5;
        let mut s = Mat3::zeros();
        for _ in 0..200 {
            s = p.advance(&mut terms, &Mat3::zeros(), dt);
            t += dt;
        }
        let exact = 1.0e6 * gamma * (-100.0 * t).exp() + 0.5e6 * gamma * (-1000.0 * t).exp();
        assert!((s[(0, 1)] - exact).abs() < 1e-6 * 1e6 * gamma, "{} vs {exact}", s[(0, 1)]);
    }

    /// Under a constant strain rate the stress approaches Σ 2Gᵢ ε̇ (1 − e^(−βᵢt))/βᵢ.
    #[test]
    fn constant_rate_matches_the_analytic_integral() {
        let p = Prony { g: vec![2.0e6], beta: vec![500.0] };
        let mut terms = [Mat3::zeros(); PRONY_MAX_TERMS];
        let rate = 10.0; // 1/s, deviatoric shear E12 rate
        let dt = 1e-5;
        let mut de = Mat3::zeros();
        de[(0, 1)] = rate * dt;
        de[(1, 0)] = rate * dt;
        let mut s = Mat3::zeros();
        for _ in 0..400 {
            s = p.advance(&mut terms, &de, dt);
        }
        let t = 400.0 * dt;
        let exact = 2.0 * 2.0e6 * rate * (1.0 - (-500.0f64 * t).exp()) / 500.0;
        assert!((s[(0, 1)] - exact).abs() < 1e-9 * exact.abs().max(1.0) + 1e-6 * exact, "{} vs {exact}", s[(0, 1)]);
    }
}
