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
    let (load, _, secant) = f.kirchhoff([0.6, 1.0, 1.0], &mut e_max);
    assert!((e_max - 0.4).abs() < 1e-12);
    assert_eq!(secant, f.loading(0.4).0 / 0.4);
    assert_eq!(f.kirchhoff([1.01, 1.0, 1.0], &mut 0.0).2, f.modulus);
    let (unload, _, _) = f.kirchhoff([0.8, 1.0, 1.0], &mut e_max);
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
    let (tau, _, _) = f.kirchhoff([0.8, 1.0, 1.0], &mut e_max);
    let (s, _) = f.loading(0.2);
    assert!((tau[0] + 0.8 * s).abs() < 1e-9 * s);
}
