//! Criterion benchmarks of the string-bed passes, taken 1 ms into a 30 m/s,
//! 40 deg, 200 rad/s backspin impact of the default-size fixture ball (8 cells per
//! cube edge, 1152 hexahedra) on a flat woven 12 x 12 grid of reference nylon at
//! 250 N (fe_core::fixtures::StringGridFixture): the cable (string) pass, the
//! string–string contact pass, and the ball–string contact pass with its Verlet
//! list valid and with a broad-phase rebuild forced. Thread count: rayon's default
//! (all cores) unless RAYON_NUM_THREADS is set.

use criterion::{criterion_group, criterion_main, Criterion};
use fe_core::contact::ball_string::ball_string_forces;
use fe_core::contact::string_string::string_string_forces;
use fe_core::element::cable::cable_forces;
use fe_core::fixtures::{BallFixture, StringGridFixture};
use fe_core::solver::forces::{Buffers, Forces};
use fe_core::solver::{run, RunOptions};
use fe_core::{Model, State, Vec3};

/// The grid model and a state 1 ms into a 30 m/s, 40 deg, 200 rad/s backspin impact.
fn mid_impact() -> (Model, State) {
    let ball = BallFixture { cells: 8, prony_scale: 4.0, ..Default::default() };
    let (model, _, mut st) = StringGridFixture { ball, ..Default::default() }.launched(30.0, 40.0, 200.0);
    run(&model, &mut st, &RunOptions { end_time: 1e-3, ..Default::default() }).expect("impact runs");
    (model, st)
}

fn bench_string_passes(c: &mut Criterion) {
    let (model, mut st) = mid_impact();
    let cables = model.cables.as_ref().expect("strings");
    let mut buffers = Buffers::new(&model);
    let mut forces = Forces::new(model.node_count());
    let dx = vec![Vec3::zeros(); model.node_count()];
    let mut g = c.benchmark_group("string_passes");
    g.bench_function(format!("cable_pass_{}_elements", cables.element_count()), |b| {
        b.iter(|| cable_forces(cables, &st.node_x, &mut buffers.cable, &mut forces.cable))
    });
    let sc = model.string_contact.as_ref().expect("string contact");
    g.bench_function("string_string_pass", |b| {
        b.iter(|| {
            let s = st.string_contact.as_mut().expect("string contact state");
            string_string_forces(cables, sc, s, &st.node_x, &dx, &mut forces.string_contact).active
        })
    });
    let bs = model.ball_string.as_ref().expect("ball-string contact");
    g.bench_function("ball_string_pass", |b| {
        b.iter(|| {
            let s = st.ball_string.as_mut().expect("ball-string state");
            ball_string_forces(cables, bs, s, &st.node_x, &dx, &mut forces.ball_string).active
        })
    });
    g.bench_function("ball_string_pass_with_broad_phase", |b| {
        b.iter(|| {
            let s = st.ball_string.as_mut().expect("ball-string state");
            s.verlet.x_built.clear();
            ball_string_forces(cables, bs, s, &st.node_x, &dx, &mut forces.ball_string).active
        })
    });
    g.finish();
}

criterion_group!(benches, bench_string_passes);
criterion_main!(benches);
