//! Ball on a woven string grid (fe_core::fixtures::StringGridFixture): the oblique
//! spinning impact runs with balanced energy, rebounds with topspin, and gives
//! bit-identical results for one and two threads (the contact passes sum their
//! forces in a fixed order).

use fe_core::fixtures::{BallFixture, StringGridFixture};
use fe_core::solver::{run, RunOptions, RunOutput};
use fe_core::{Model, State};

/// The grid model, its ball node count, and a launched state: 20 m/s at 40 deg
/// from the normal towards -x, 200 rad/s backspin.
fn launched() -> (Model, usize, State) {
    let ball = BallFixture { cells: 4, prony_scale: 4.0, ..Default::default() };
    StringGridFixture { ball, ..Default::default() }.launched(20.0, 40.0, 200.0)
}

fn impact(threads: usize, end_time: f64) -> (State, RunOutput) {
    impact_with(threads, &RunOptions { end_time, ..Default::default() })
}

fn impact_with(threads: usize, opts: &RunOptions) -> (State, RunOutput) {
    let (model, _, mut st) = launched();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    let out = pool.install(|| run(&model, &mut st, opts)).expect("impact runs");
    (st, out)
}

/// The ball's passes run once per window of string steps: on this grid about
/// half as often as the steps, with the rebound velocity and spin those of the
/// run that evaluates them at every step to within 0.5 % and 1 %, and the energy
/// balanced as well. The contact step is held at half the penalty's step, as it
/// was by default when the windows were built: at the default (the penalty's own
/// step) the strings' step is the ball's here, and every window is one step long.
#[test]
fn subcycled_ball_matches_the_ball_run_at_every_step() {
    let every = RunOptions { end_time: 0.012, ball_subcycling: false, contact_step_ratio: 0.5, ..Default::default() };
    let (_, plain) = impact_with(0, &every);
    let (_, sub) = impact_with(0, &RunOptions { ball_subcycling: true, ..every });
    assert!(!RunOptions::default().ball_subcycling, "off by default (see RunOptions::ball_subcycling)");
    assert_eq!(plain.ball_steps, plain.steps + 1);
    assert!((sub.ball_steps as f64) < 0.8 * sub.steps as f64, "ball steps {} of {}", sub.ball_steps, sub.steps);
    let (vp, vs) = (*plain.history.com_v.last().unwrap(), *sub.history.com_v.last().unwrap());
    let (wp, ws) = (plain.history.omega.last().unwrap().y, sub.history.omega.last().unwrap().y);
    println!("every step: v {vp:?} spin {wp:.2}, {} steps; subcycled: v {vs:?} spin {ws:.2}, {} of {} steps", plain.steps, sub.ball_steps, sub.steps);
    assert!((vs - vp).norm() < 0.005 * vp.norm(), "rebound {vs:?} against {vp:?}");
    assert!((ws - wp).abs() < 0.01 * wp.abs(), "spin {ws} against {wp}");
    assert!(
        sub.energy_error < 0.02 && sub.energy_error < 2.0 * plain.energy_error.max(1e-3),
        "energy error {} against {}",
        sub.energy_error,
        plain.energy_error
    );
}

#[test]
fn ball_string_impact_is_bit_identical_for_one_and_two_threads() {
    let (a, oa) = impact(1, 2e-3);
    let (b, ob) = impact(2, 2e-3);
    assert!(a.step > 100);
    assert!(oa.history.contact_nodes.iter().any(|&n| n > 0), "the ball reached the strings");
    assert_eq!(a.node_x, b.node_x);
    assert_eq!(a.node_v, b.node_v);
    assert_eq!(a.energy, b.energy);
    assert_eq!(oa.history.tangential_force, ob.history.tangential_force);
}

#[test]
fn oblique_impact_on_the_grid_rebounds_with_topspin_and_balanced_energy() {
    let (model, _, _) = launched();
    let (_, out) = impact(0, 0.012);
    let h = &out.history;
    let v = *h.com_v.last().unwrap();
    let w = *h.omega.last().unwrap();
    assert!(v.z > 5.0, "the ball leaves the strings: v = {v:?}");
    // topspin for travel towards -x is a negative rotation about +y
    assert!(w.y < 0.0, "the inbound backspin comes back as topspin: omega = {w:?}");
    assert!(out.energy_error < 0.02, "energy error {}", out.energy_error);
    assert!(model.cable_count() > 0);
}
