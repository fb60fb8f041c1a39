//! The ball–string and string–string contact passes evaluated many times on the
//! bench fixture's mid-impact state (as in benches/strings.rs), for profiling and
//! instruction counts: `contact_loop [iterations] [ball|string|both]`. Prints the
//! candidate counts and a checksum of the forces, so two builds can be compared.
//! Run it with 0 iterations to count the set-up alone. The passes run in their own
//! rayon pool (RAYON_NUM_THREADS threads) inside `iterate`, so with one thread an
//! instruction count can be taken on them alone:
//! `valgrind --tool=callgrind --toggle-collect='*contact_loop*iterate*' contact_loop 200`.

use fe_core::contact::ball_string::ball_string_forces;
use fe_core::contact::string_string::string_string_forces;
use fe_core::fixtures::{BallFixture, StringGridFixture};
use fe_core::solver::{run, RunOptions};
use fe_core::{Model, State, Vec3};

fn main() {
    let mut args = std::env::args().skip(1);
    let iterations: usize = args.next().map_or(1000, |a| a.parse().expect("iterations"));
    let which = args.next().unwrap_or_else(|| "ball".into());
    let ball = BallFixture { cells: 8, prony_scale: 4.0, ..Default::default() };
    let (model, _, mut st) = StringGridFixture { ball, ..Default::default() }.launched(30.0, 40.0, 200.0);
    run(&model, &mut st, &RunOptions { end_time: 1e-3, ..Default::default() }).expect("impact runs");
    let dx = vec![Vec3::zeros(); model.node_count()];
    let mut force = vec![Vec3::zeros(); model.node_count()];
    let pool = rayon::ThreadPoolBuilder::new().build().expect("thread pool");
    let clock = std::time::Instant::now();
    let active = pool.install(|| iterate(&model, &mut st, &dx, &mut force, iterations, &which));
    let per = clock.elapsed().as_secs_f64() / iterations.max(1) as f64;
    let s = st.ball_string.as_ref().expect("ball-string state");
    println!(
        "node pairs {} point pairs {} active {active} per iteration {:.1} us",
        s.node_candidates.pairs.len(),
        s.point_candidates.pairs.len(),
        per * 1e6
    );
    let sum: f64 = force.iter().map(|f| f.x.abs() + f.y.abs() + f.z.abs()).sum();
    println!("force checksum {sum:e}");
}

#[inline(never)]
fn iterate(model: &Model, st: &mut State, dx: &[Vec3], force: &mut [Vec3], iterations: usize, which: &str) -> usize {
    let cables = model.cables.as_ref().expect("strings");
    let bs = model.ball_string.as_ref().expect("ball-string contact");
    let sc = model.string_contact.as_ref().expect("string contact");
    let mut active = 0;
    for _ in 0..iterations {
        if which != "string" {
            let s = st.ball_string.as_mut().expect("ball-string state");
            active = ball_string_forces(cables, bs, s, &st.node_x, dx, force).active;
        }
        if which != "ball" {
            let s = st.string_contact.as_mut().expect("string contact state");
            string_string_forces(cables, sc, s, &st.node_x, dx, force);
        }
    }
    active
}
