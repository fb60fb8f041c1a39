use super::*;
use crate::element::hex8::{HexReference, HEX_CORNERS};
use crate::fixtures;

fn part(material: crate::material::Material) -> Part {
    Part { name: "p".into(), density: 1200.0, material, bulk_linear: 0.0, bulk_quadratic: 0.0 }
}

fn cube(h: f64) -> [Vec3; 8] {
    std::array::from_fn(|a| Vec3::new(HEX_CORNERS[a][0], HEX_CORNERS[a][1], HEX_CORNERS[a][2]) * (0.5 * h))
}

fn energy(p: &Part, r: &HexReference, x: &[Vec3; 8]) -> f64 {
    let mut h = HexHistory::default();
    let mut f = [Vec3::zeros(); 8];
    let o = hex_kernel(p, r, x, &[Vec3::zeros(); 8], &mut h, SolidOptions { dt: 0.0, viscoelastic: false, energies: true }, &mut f).unwrap();
    o.strain_energy + o.hourglass_energy
}

/// The AVX2 build of the kernel rounds as the baseline one does: the pass is
/// bit-identical whichever the CPU picks.
#[cfg(target_arch = "x86_64")]
#[test]
fn avx2_kernel_is_bit_identical_to_the_baseline() {
    if !std::is_x86_feature_detected!("avx2") {
        return;
    }
    let model = fixtures::BallFixture { cells: 4, prony_scale: 4.0, ..Default::default() }.model();
    let mut seed = 42_u64;
    let mut rnd = move || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((seed >> 11) as f64) / ((1u64 << 53) as f64) - 0.5
    };
    let x: Vec<Vec3> = model.node_x0.iter().map(|p| p * 1.02 + Vec3::new(rnd(), rnd(), rnd()) * 2e-4).collect();
    let v: Vec<Vec3> = x.iter().map(|_| Vec3::new(rnd(), rnd(), rnd() - 30.0)).collect();
    let opts = SolidOptions { dt: 1e-6, viscoelastic: true, energies: true };
    let part_step: Vec<PartStep> = model.parts.iter().map(|p| PartStep::new(p, opts.dt)).collect();
    let mut runs = Vec::new();
    for avx2 in [false, true] {
        let mut history = vec![HexHistory::default(); model.hex_count()];
        let mut buffers = SolidBuffers::new(&model);
        for _ in 0..3 {
            let failure = if avx2 {
                element_pass(&model, &x, &v, &mut history, &mut buffers, opts, &part_step, |p, r, xe, ve, h, o, s, f| {
                    // SAFETY: AVX2 was detected above.
                    unsafe { hex_kernel_avx2(p, r, xe, ve, h, o, s, f) }
                })
            } else {
                element_pass(&model, &x, &v, &mut history, &mut buffers, opts, &part_step, hex_kernel_with as Kernel)
            };
            assert!(failure.is_none());
        }
        let bits: Vec<u64> = buffers.hex_force.iter().flatten().flat_map(|f| f.iter().map(|c| c.to_bits()).collect::<Vec<_>>()).chain(buffers.hex_out.iter().flat_map(|o| [o.dt, o.strain_energy, o.hourglass_energy, o.viscous_power, o.volume_ratio].map(f64::to_bits))).collect();
        runs.push(bits);
    }
    assert!(runs[0] == runs[1]);
}

/// The fast kernel's forces equal minus the numerical derivative of its energy:
/// exactly for the stress part; to first order in the hourglass amplitude for
/// the hourglass part, whose stiffness follows the element axes (the axes'
/// own derivative is left out, as in every co-rotational stabilisation).
#[test]
fn forces_are_minus_the_energy_gradient() {
    let x0 = cube(2e-3);
    let p = part(fixtures::rubber(0.0));
    let r = HexReference::new(&x0, p.material.hourglass_poisson()).unwrap();
    let affine = Mat3::new(1.05, 0.03, -0.02, 0.01, 0.97, 0.04, -0.03, 0.02, 1.02);
    // an affine motion has no hourglass part, so its forces are exact
    for (hourglassed, tol) in [(false, 1e-6), (true, 1e-3)] {
        let mut x = x0.map(|xa| affine * xa);
        for (a, xa) in x.iter_mut().enumerate().filter(|_| hourglassed) {
            *xa += Vec3::new(0.05 * (a as f64 - 3.0), 0.03 * ((a * 7 % 5) as f64 - 2.0), -0.02 * (a % 3) as f64) * 1e-3;
        }
        let mut h = HexHistory::default();
        let mut f = [Vec3::zeros(); 8];
        hex_kernel(&p, &r, &x, &[Vec3::zeros(); 8], &mut h, SolidOptions { dt: 0.0, viscoelastic: false, energies: true }, &mut f).unwrap();
        let step = 1e-9;
        for a in 0..8 {
            for k in 0..3 {
                let mut xp = x;
                xp[a][k] += step;
                let mut xm = x;
                xm[a][k] -= step;
                let g = (energy(&p, &r, &xp) - energy(&p, &r, &xm)) / (2.0 * step);
                assert!((f[a][k] + g).abs() < tol * f[a].norm().max(1.0), "hourglassed {hourglassed} node {a} dir {k}: f {} vs -dW {}", f[a][k], -g);
            }
        }
    }
}

/// A felt element compressed along one axis, partly unloaded, reloaded past its
/// old maximum and unloaded fully: the work done on it (trapezoid rule over the
/// nodal forces) is its reported strain energy plus a dissipation that never
/// decreases, stays put while it unloads and reloads below the largest
/// compression, and ends as the area between the loading and unloading curves.
#[test]
fn felt_cycle_books_its_hysteresis_as_dissipation() {
    let p = part(fixtures::felt());
    let crate::material::Material::Foam(foam) = &p.material else { unreachable!() };
    let h = 2e-3;
    let x0 = cube(h);
    let r = HexReference::new(&x0, 0.0).unwrap();
    let at = |e: f64| -> [Vec3; 8] { std::array::from_fn(|a| Vec3::new(x0[a].x, x0[a].y, x0[a].z * (1.0 - e))) };
    let mut hist = HexHistory::default();
    let opts = SolidOptions { dt: 0.0, viscoelastic: false, energies: true };
    let mut f_prev = [Vec3::zeros(); 8];
    let mut x_prev = at(0.0);
    let (mut work, mut e_prev, mut dissipated_prev) = (0.0, 0.0, 0.0);
    // (strain at the end of the leg, whether the leg dissipates)
    for (end, loads) in [(0.5, true), (0.2, false), (0.5, false), (0.6, true), (0.0, false)] {
        let n = 4000;
        for i in 1..=n {
            let e = e_prev + (end - e_prev) * i as f64 / n as f64;
            let x = at(e);
            let mut f = [Vec3::zeros(); 8];
            let out = hex_kernel(&p, &r, &x, &[Vec3::zeros(); 8], &mut hist, opts, &mut f).unwrap();
            // the kernel's forces are the element's on its nodes: the work done on
            // the element is minus theirs
            work -= (0..8).map(|a| 0.5 * (f[a] + f_prev[a]).dot(&(x[a] - x_prev[a]))).sum::<f64>();
            let dissipated = work - out.strain_energy - out.hourglass_energy;
            let scale = 1e-6 * foam.loading_energy(0.6) * r.volume;
            assert!(dissipated > dissipated_prev - scale, "leg to {end}, e {e}: dissipation fell {dissipated_prev} -> {dissipated}");
            if !loads {
                assert!((dissipated - dissipated_prev).abs() < scale, "leg to {end}, e {e}: dissipated {} while unloading", dissipated - dissipated_prev);
            }
            (f_prev, x_prev, dissipated_prev) = (f, x, dissipated);
        }
        e_prev = end;
    }
    let loop_area = (foam.loading_energy(0.6) - foam.stored_energy(0.6, 0.6)) * r.volume;
    assert!(loop_area > 0.1 * foam.loading_energy(0.6) * r.volume);
    assert!((work - loop_area).abs() < 1e-6 * loop_area, "{work} vs {loop_area}");
}

/// A felt element crushed to 70 %, bent in an hourglass mode while its modulus
/// is 15 times the initial one, released and unbent: back at its reference
/// shape it carries no force. An update μK̂Δq at the varying modulus would keep
/// (μ_crushed − μ₀)K̂q of the bending as a locked-in force (22.4 N of a 27.5 N
/// peak, measured with that update).
#[test]
fn felt_returned_to_its_shape_carries_no_hourglass_force() {
    let p = part(fixtures::felt());
    let h = 2e-3;
    let x0 = cube(h);
    let r = HexReference::new(&x0, 0.0).unwrap();
    // compression e along z and an ξη hourglass amplitude b [m] along x
    let at = |e: f64, b: f64| -> [Vec3; 8] {
        std::array::from_fn(|a| Vec3::new(x0[a].x + b * HEX_CORNERS[a][0] * HEX_CORNERS[a][1], x0[a].y, x0[a].z * (1.0 - e)))
    };
    let mut hist = HexHistory::default();
    let opts = SolidOptions { dt: 0.0, viscoelastic: false, energies: true };
    let (mut e, mut b, mut peak) = (0.0, 0.0, 0.0_f64);
    let mut f = [Vec3::zeros(); 8];
    for (e_end, b_end) in [(0.7, 0.0), (0.7, 0.1 * h), (0.0, 0.1 * h), (0.0, 0.0)] {
        let (e0, b0) = (e, b);
        for i in 1..=400 {
            let s = i as f64 / 400.0;
            (e, b) = (e0 + (e_end - e0) * s, b0 + (b_end - b0) * s);
            f = [Vec3::zeros(); 8];
            hex_kernel(&p, &r, &at(e, b), &[Vec3::zeros(); 8], &mut hist, opts, &mut f).unwrap();
            peak = peak.max(f.iter().map(|v| v.norm()).fold(0.0, f64::max));
        }
    }
    let left = f.iter().map(|v| v.norm()).fold(0.0, f64::max);
    assert!(peak > 0.0 && left < 1e-12 * peak, "force left {left} N against a peak of {peak} N");
}

/// LS-DYNA's characteristic length V/A_max on a sheared 1 × 2 × 3 mm brick
/// (x += ½ z): the volume stays 6 mm³, the y-z faces tilt to an area √45 mm²,
/// the largest, so l = 6/√45 mm; a cube of side h gives h (the former h/√3-type
/// length made Q1, Q2 0.58× and 0.33× as strong).
#[test]
fn bulk_viscosity_length_is_volume_over_the_largest_face() {
    let box_x: [Vec3; 8] = std::array::from_fn(|a| {
        let c = HEX_CORNERS[a];
        let p = Vec3::new(0.5 * (c[0] + 1.0), c[1] + 1.0, 1.5 * (c[2] + 1.0)) * 1e-3;
        p + Vec3::new(0.5 * p.z, 0.0, 0.0)
    });
    let r = HexReference::new(&box_x, 0.3).unwrap();
    assert!((r.volume - 6e-9).abs() < 1e-21);
    let l = bulk_viscosity_length(&box_x, r.volume);
    let expected = 6.0 / 45f64.sqrt() * 1e-3;
    assert!((l - expected).abs() < 1e-15, "{l} vs {expected}");
    let c = cube(2e-3);
    assert!((bulk_viscosity_length(&c, 8e-9) - 2e-3).abs() < 1e-15);
}
