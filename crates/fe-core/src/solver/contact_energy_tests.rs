//! The contacts' energy is booked apart from the work done on them: the penalty
//! and stick springs' stored energy and the friction dissipated enter the total,
//! the work against the contact forces is booked beside them, and a contact that
//! gives back more than it was given shows in the energy error and stops the run.

use super::{run, RunOptions, RunOutput};
use crate::error::DivergenceKind;
use crate::fixtures::{launch, BallFixture};
use crate::material::Material;
use crate::model::Model;
use crate::solver::{relax, RelaxOptions};
use crate::{State, Vec3};

/// The coarse fixture ball, elastic (no bulk viscosity, an elastic felt), relaxed
/// and launched at `speed` [m/s] onto the plane with `friction`.
fn elastic_ball(friction: f64, speed: f64) -> (Model, State) {
    let mut model = BallFixture { cells: 4, friction, ..Default::default() }.model();
    for p in &mut model.parts {
        p.bulk_linear = 0.0;
        p.bulk_quadratic = 0.0;
        if let Material::Foam(f) = &mut p.material {
            f.hysteresis = 1.0;
        }
    }
    let mut s = State::new(&model);
    relax(&model, &mut s, &RelaxOptions::default()).expect("inflation converges");
    let st = launch(&model, s.node_x, Vec3::new(0.3 * speed, 0.0, -speed), Vec3::zeros());
    (model, st)
}

fn opts() -> RunOptions {
    RunOptions { viscoelastic: false, end_time: 6e-3, output_interval: 5e-6, ..Default::default() }
}

/// Largest |energy the contacts created| over the samples, over the initial kinetic energy.
fn created(out: &RunOutput) -> f64 {
    let e0 = out.history.energy[0].kinetic;
    out.history.energy.iter().map(|e| e.contact_created().abs()).fold(0.0, f64::max) / e0
}

/// Pressed on the plane and released, the ball gets back the penalty energy the
/// contact stored: the work done against the contact forces is the stored energy
/// at every sample, to 0.2 % of the impact energy (measured 0.127 %: the trapezoid
/// work of a node's step across the plane differs from ½k·g² by ½k·g₀g₁, which
/// grows as (ω·Δt)²; the plane's stiffness per area puts this coarse ball's nodes at
/// about 1.5 × the ω·Δt of the default ball's, where 0.066 % was measured), with
/// friction 0.6 what the friction dissipated too, to 0.4 % (measured 0.35 %, of a
/// dissipation of 9.2 %: force and slip are not quite in line; 0.27 % while the
/// felt's hourglass force kept its crushed stiffness), and nothing is left stored
/// once the ball has left.
#[test]
fn a_ball_pressed_on_the_plane_gets_back_what_the_contact_stored() {
    for friction in [0.0, 0.6] {
        let (model, mut st) = elastic_ball(friction, 10.0);
        let out = run(&model, &mut st, &opts()).expect("the impact runs");
        let e0 = out.history.energy[0].kinetic;
        let peak = out.history.energy.iter().map(|e| e.contact).fold(0.0, f64::max);
        assert!(peak > 1e-3 * e0, "friction {friction}: the contact stored {peak:.3e} J of {e0:.3e} J");
        let last = out.history.energy.last().unwrap();
        assert!(last.contact.abs() < 1e-12 * e0 && st.plane.as_ref().unwrap().history.iter().all(|h| *h == Vec3::zeros()), "the ball has left: {:?}", last);
        let tolerance = if friction > 0.0 { 4e-3 } else { 2e-3 };
        assert!(created(&out) < tolerance, "friction {friction}: the contacts created {:.3e} of the impact energy", created(&out));
        if friction > 0.0 {
            assert!(last.friction > 1e-3 * e0, "the sliding ball dissipates: {:?}", last);
        }
        assert!(out.energy_error < 0.01, "friction {friction}: energy error {}", out.energy_error);
    }
}

/// A plane that pushes 2 % harder on a node moving out than moving in creates
/// energy on every release: the energy error sees it (the accounts of the work
/// done on the contact alone would not), and with a tight limit the watchdog
/// stops the run with an energy-growth diagnosis.
#[test]
fn a_contact_that_creates_energy_is_caught_by_the_energy_error() {
    let (mut model, start) = elastic_ball(0.0, 10.0);
    let (mut st, mut broken) = (start.clone(), start.clone());
    let sound = run(&model, &mut st, &opts()).expect("the sound contact runs");
    model.plane.as_mut().unwrap().release_scale = 1.02;
    let out = run(&model, &mut broken, &opts()).expect("the broken contact runs");
    assert!(created(&out) > 5.0 * created(&sound), "created {:.3e} against {:.3e}", created(&out), created(&sound));
    assert!(out.energy_error > 3.0 * sound.energy_error && out.energy_error > 3e-3, "energy error {} against {}", out.energy_error, sound.energy_error);
    // the old account (−work − friction) hid it: the total less the contacts' own energies plus the work done on them
    let hidden = out.history.energy.iter().map(|e| (e.total() - e.contact_created() - out.history.energy[0].total()).abs()).fold(0.0, f64::max) / out.history.energy[0].kinetic;
    assert!(hidden < 0.5 * out.energy_error, "the work account alone shows {hidden}");
    let limit = 0.5 * out.energy_error;
    let e = run(&model, &mut start.clone(), &RunOptions { energy_growth_limit: limit, ..opts() }).expect_err("the watchdog stops it");
    assert_eq!(e.kind, DivergenceKind::EnergyGrowth, "{e:?}");
}
