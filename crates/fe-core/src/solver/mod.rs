//! Explicit central-difference time integration with lumped mass.
//!
//! vⁿ⁺½ = vⁿ⁻½ + aⁿ (Δtⁿ⁻½ + Δtⁿ⁺½)/2,  xⁿ⁺¹ = xⁿ + vⁿ⁺½ Δtⁿ⁺½ (Belytschko, Liu & Moran,
//! "Nonlinear Finite Elements", §6.2). The step is recomputed every increment from
//! the current element shapes and wave speeds (× `dt_scale`), because a step fixed
//! from the undeformed mesh blows up when the ball wall buckles under the contact.
//!
//! A run reads as its stages: choose the step → record → check the stop tests →
//! integrate → the force passes, each a function below or in its own module
//! (`step_growth`, `crate::record`, `watchdog`, `forces`, `energy`).

pub mod energy;
pub mod forces;
pub mod press;
pub mod relax;
pub mod settle;
pub mod step_growth;
pub mod watchdog;

pub use crate::options::{RelaxOptions, RunOptions};
pub use press::{press, Plates, PressError, PressPoint, Station};
pub use relax::{relax, relax_with_progress, RelaxHook, RelaxProgress, RelaxReport, RELAX_PROGRESS_STEPS};
pub use settle::{settle_strings, settle_strings_with_progress, SettleError, SettleOptions, SettleReport, Settled};

use crate::element::solid::SolidOptions;
use crate::error::SimulationError;
use crate::model::Model;
use crate::record::{History, Recorder};
use crate::state::State;
use crate::states::States;
use crate::Vec3;
use energy::{node_kinetic, node_sweep, update_energy, Accounts, NODE_CHUNK, NODE_PARALLEL};
use forces::{evaluate, Buffers, Forces, PassTotals};
use rayon::prelude::*;

/// What a run returns besides the final state.
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct RunOutput {
    /// Samples at every output interval.
    #[cfg_attr(feature = "serde", serde(skip))]
    pub history: History,
    /// Node positions [m] at the largest deformation along the contact normal, one per node.
    #[cfg_attr(feature = "serde", serde(skip))]
    pub snapshot_max_deformation: Vec<Vec3>,
    /// Time [s] of that snapshot.
    pub snapshot_time: f64,
    /// Steps taken.
    pub steps: usize,
    /// Largest |E_total − E₀| / E₀ over the run [-].
    pub energy_error: f64,
    /// Largest hourglass / internal energy ratio over the run, taken where the
    /// internal energy is above 1 % of the run's initial energy [-] (a ball in
    /// flight holds next to none, and its ratio means nothing).
    pub hourglass_ratio: f64,
    /// Seconds spent in each pass: solid (ball), strings (cables), gas + loads,
    /// contact (plane, string–string, ball–string, broad phase), integration + bookkeeping.
    #[cfg_attr(feature = "serde", serde(skip))]
    pub pass_seconds: [f64; 5],
    /// Mean tension of each string at the start [N], one per string.
    #[cfg_attr(feature = "serde", serde(skip))]
    pub string_tension_start: Vec<f64>,
    /// Largest rise of each string's mean tension over the run [N], one per string.
    #[cfg_attr(feature = "serde", serde(skip))]
    pub string_tension_peak_change: Vec<f64>,
    /// Contact candidate searches (broad-phase rebuilds) [-].
    pub broad_phase_builds: usize,
    /// Contact candidate buffer regrowths [-].
    pub broad_phase_regrowths: usize,
    /// The recorded states (`RunOptions::record_interval`; empty without it).
    #[cfg_attr(feature = "serde", serde(skip))]
    pub states: States,
    /// Energy of the ball–string contacts a rule dropped pressed [J] (`BallStringState::released`).
    pub ball_string_released: f64,
    /// Penalty energy of the ball–string contacts opened pressed [J] (`BallStringState::opened`).
    pub ball_string_opened: f64,
    /// How often the ball–string contact's rules decided a contact (`RuleEvents`).
    pub ball_string_rules: crate::contact::ball_string::RuleEvents,
    /// The felt's self-contacts over the run, in node-steps (`BallStringState::felt_contacts`).
    pub ball_felt_contacts: u64,
}

impl RunOutput {
    /// Evaluations of the solid pass: one per step and the first [-].
    pub fn solid_passes(&self) -> usize {
        self.steps + 1
    }
}

/// Where a run stands, handed to its progress hook at every recorded sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// Simulated time [s] and the run's end time [s].
    pub time: f64,
    pub end_time: f64,
    /// Steps taken [-].
    pub steps: usize,
}

/// What a progress hook asks of the run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Flow {
    Continue,
    /// End the run now, as at its end time.
    Stop,
}

/// Advance `state` through an impact. The state comes from `State::start` with
/// `opts.integration()`: prestressed (inflated) and given its initial velocities.
pub fn run(model: &Model, state: &mut State, opts: &RunOptions) -> Result<RunOutput, SimulationError> {
    on_pool_thread(|| run_here(model, state, opts, None, Energies::AtOutput))
}

/// On which steps a run evaluates the report-only energies (`SolidOptions::energies`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Energies {
    /// Only where they are read: the passes before a recorded sample or before
    /// the run may end. The run's results are the same bits as with `EveryStep`.
    AtOutput,
    /// On every step, as the tests that check `AtOutput` against it ask.
    #[cfg_attr(not(test), allow(dead_code))]
    EveryStep,
}

/// [`run`] evaluating the report-only energies on every step.
#[cfg(test)]
fn run_energies_every_step(model: &Model, state: &mut State, opts: &RunOptions) -> Result<RunOutput, SimulationError> {
    on_pool_thread(|| run_here(model, state, opts, None, Energies::EveryStep))
}

/// [`run`], calling `progress` at every recorded sample (every output interval);
/// the run ends there when it returns [`Flow::Stop`].
pub fn run_with_progress(model: &Model, state: &mut State, opts: &RunOptions, progress: &mut (dyn FnMut(Progress) -> Flow + Send)) -> Result<RunOutput, SimulationError> {
    on_pool_thread(|| run_here(model, state, opts, Some(progress), Energies::AtOutput))
}

/// Run `op` on a thread of rayon's pool (the Python binding already runs inside
/// its own pool). Called from any other thread, every parallel pass of every step
/// hands its work to the pool's threads and sleeps until they finish, while the
/// serial parts of the step share the cores with those threads still spinning for
/// work; on a pool thread the loop takes part in its own passes.
pub fn on_pool_thread<R: Send>(op: impl FnOnce() -> R + Send) -> R {
    if rayon::current_thread_index().is_some() {
        op()
    } else {
        rayon::scope(|_| op())
    }
}

fn run_here(model: &Model, state: &mut State, opts: &RunOptions, mut progress: Option<&mut (dyn FnMut(Progress) -> Flow + Send)>, energies: Energies) -> Result<RunOutput, SimulationError> {
    let mut run = Stepper::start(model, state, opts)?;
    let mut separation = watchdog::Separation::default();
    loop {
        let dt = run.choose_step(state);
        watchdog::step_collapse(model, state, dt, run.dt_first, opts.dt_collapse_ratio, run.totals.dt_element_index)?;
        let mut stop = false;
        if run.recorder.due(state) {
            state.energy.kinetic = node_kinetic(model, state, &run.forces, run.dt_prev);
            let growth = run.recorder.record(model, state, &run.totals, &run.forces, &run.buffers, &run.acc, dt);
            watchdog::energy_growth(model, state, growth, run.recorder.total_start, opts.energy_growth_limit)?;
            if let Some(p) = progress.as_mut() {
                stop = p(Progress { time: state.time, end_time: opts.end_time, steps: state.step }) == Flow::Stop;
            }
        }
        if run.states.due(state) {
            run.states.record(model, state, &run.buffers, &run.acc);
        }
        let contacts = run.totals.ball_contacts();
        if contacts > 0 {
            let force = model.body_nodes.iter().fold(Vec3::zeros(), |f, &i| f + run.forces.contact_total(i as usize));
            separation.note(contacts, state.time, force, dt);
        }
        let left = separation.left(state.time, opts.separation_time, || state.centre_of_mass(model).1);
        if state.time >= opts.end_time || left || stop {
            state.energy.kinetic = node_kinetic(model, state, &run.forces, run.dt_prev);
            break;
        }
        watchdog::frame_mode_step(model, state, dt)?;
        run.integrate(state, dt);
        // the passes' energies are read at the next turn of the loop if it records
        // a sample or a state (its energy densities) or may end the run there (a progress hook stops a run only at
        // a sample; separation is judged before this pass's contacts, which can
        // only delay it)
        let read = energies == Energies::EveryStep
            || run.recorder.due(state)
            || run.states.due(state)
            || state.time >= opts.end_time
            || separation.may_leave(state.time, opts.separation_time);
        run.passes(state, read)?;
    }
    Ok(run.finish(state))
}

/// The working set of a run between its stages.
struct Stepper<'m> {
    model: &'m Model,
    opts: RunOptions,
    buffers: Buffers,
    forces: Forces,
    totals: PassTotals,
    acc: Accounts,
    recorder: Recorder,
    states: States,
    /// Displacement of the step just taken [m], one per node.
    dx: Vec<Vec3>,
    /// The contact forces [N], the ball's own forces (solid + gas) [N], the solid
    /// forces [N] and the positions [m] of the step before, one per node each.
    contact_prev: Vec<Vec3>,
    ball_prev: Vec<Vec3>,
    solid_prev: Vec<Vec3>,
    x_prev: Vec<Vec3>,
    /// First step [s], the step before [s] and the time the step before took on
    /// the clock (t − t_prev, 0 before the first) [s].
    dt_first: f64,
    /// Longest step the plane's penalty allows [s] (`PlaneContact::stable_step`).
    plane_step: f64,
    dt_prev: f64,
    elapsed_prev: f64,
    /// Wall time [s] of each pass (`RunOutput::pass_seconds`).
    clock: [f64; 5],
    /// The ball–string contact's `released`, `opened` [J], `rules`, `felt_contacts` at the start.
    ball_string_start: (f64, f64, crate::contact::ball_string::RuleEvents, u64),
}

impl<'m> Stepper<'m> {
    /// The first evaluation of the passes, the strings' prestress on the frame, and
    /// the accounts and recorder of a run starting at `state`.
    fn start(model: &'m Model, state: &mut State, opts: &RunOptions) -> Result<Self, SimulationError> {
        let n = model.node_count();
        let mut buffers = Buffers::new(model);
        let mut forces = Forces::new(n);
        let dx = vec![Vec3::zeros(); n];
        watchdog::check_finite(model, state, |_| Vec3::zeros())?;
        let solid0 = SolidOptions { dt: 0.0, viscoelastic: opts.viscoelastic, energies: true };
        let totals = evaluate(model, state, &mut buffers, &mut forces, &dx, solid0).map_err(|b| watchdog::inverted(model, state, b))?;
        if let (Some(frame), Some(fs)) = (&model.frame, state.frame.as_mut()) {
            // the ball has not touched yet: what the strings pull with now is their prestress
            if fs.prestress.is_none() {
                fs.hold_prestress(frame, |i| forces.total(i));
            }
        }
        let acc = Accounts::start(model, state, &totals);
        let contact_prev = (0..n).map(|i| forces.contact_total(i)).collect();
        update_energy(model, state, &totals, &acc, 0.0, true);
        state.energy.kinetic = node_kinetic(model, state, &forces, 0.0);
        let recorder = Recorder::start(model, state, &buffers, opts.output_interval);
        let plane_step = model.plane.as_ref().map_or(f64::INFINITY, |p| p.stable_step(&model.node_mass));
        let dt_first = (opts.dt_scale * totals.dt_element).min(plane_step);
        // the caller refuses an interval below the step or over the budget up front
        // (`states::check`); here the buffers are only kept within the budget
        let states = opts.record_interval.map_or_else(States::default, |interval| States::new(model, state.time, interval, crate::states::frames_within_budget(model, opts, state.time)));
        Ok(Self {
            model,
            opts: *opts,
            dt_first,
            plane_step,
            buffers,
            forces,
            totals,
            acc,
            recorder,
            states,
            dx,
            contact_prev,
            ball_prev: vec![Vec3::zeros(); n],
            solid_prev: vec![Vec3::zeros(); n],
            x_prev: state.node_x.clone(),
            dt_prev: 0.0,
            elapsed_prev: 0.0,
            clock: [0.0; 5],
            ball_string_start: state.ball_string.as_ref().map_or((0.0, 0.0, Default::default(), 0), |s| (s.released, s.opened, s.rules, s.felt_contacts)),
        })
    }

    /// The next step [s]: `dt_scale` × the least stable step of the elements, at
    /// most `contact_step_ratio` of the ball–string penalty's step while the ball is
    /// near the strings, within the plane penalty's (`PlaneContact::stable_step`), and risen by at most `dt_growth` (`step_growth`).
    fn choose_step(&self, state: &State) -> f64 {
        let (opts, totals) = (&self.opts, &self.totals);
        let mut strings = opts.dt_scale * totals.dt_cable;
        if let Some(bs) = state.ball_string.as_ref().filter(|b| b.near()) {
            strings = strings.min(opts.contact_step_ratio * bs.dt_ref);
        }
        let mut ball = opts.dt_scale * totals.dt_solid;
        if state.plane.is_some() {
            ball = ball.min(self.plane_step);
        }
        step_growth::next_step(strings.min(ball), self.dt_prev, opts.dt_growth)
    }

    /// Advance velocities and positions by `dt` [s], then the frame.
    fn integrate(&mut self, state: &mut State, dt: f64) {
        let t0 = std::time::Instant::now();
        let model = self.model;
        let n = model.node_count();
        let h = if state.step == 0 { 0.5 * dt } else { 0.5 * (self.dt_prev + dt) };
        // the ball's own forces are kicked over the steps as the clock measured them
        // (t − t_prev differs from the step in its last bits), the round-off of the
        // step before taken back, as the ball's subcycling did at one step per window
        let kick_new = 0.5 * (self.elapsed_prev + dt);
        let kick_old = 0.5 * (self.elapsed_prev - self.dt_prev);
        {
            let (forces, ball_prev) = (&self.forces, &self.ball_prev);
            let advance = |(i, ((v, x), d)): (usize, ((&mut Vec3, &mut Vec3), &mut Vec3))| {
                if model.node_fixed[i] {
                    return;
                }
                let mut impulse = forces.fast_total(i) * h;
                impulse += forces.slow_total(i) * kick_new + ball_prev[i] * kick_old;
                *v += impulse / model.node_mass[i];
                *d = *v * dt;
                *x += *d;
            };
            if n >= NODE_PARALLEL {
                state
                    .node_v
                    .par_iter_mut()
                    .zip(state.node_x.par_iter_mut())
                    .zip(self.dx.par_iter_mut())
                    .enumerate()
                    .with_min_len(NODE_CHUNK)
                    .for_each(advance);
            } else {
                state.node_v.iter_mut().zip(state.node_x.iter_mut()).zip(self.dx.iter_mut()).enumerate().for_each(advance);
            }
        }
        if let (Some(frame), Some(fs)) = (&model.frame, state.frame.as_mut()) {
            let loads = fs.loads(frame, |i| self.forces.total(i));
            fs.advance(frame, &loads, h, dt);
            for (k, &i) in frame.frame_nodes.iter().enumerate() {
                let (x, v) = fs.node(frame, k);
                self.dx[i as usize] = x - state.node_x[i as usize];
                state.node_x[i as usize] = x;
                state.node_v[i as usize] = v;
            }
        }
        let step_start = state.time;
        state.time += dt;
        state.step += 1;
        self.dt_prev = dt;
        self.elapsed_prev = state.time - step_start;
        for i in 0..n {
            self.ball_prev[i] = self.forces.slow_total(i);
            self.solid_prev[i] = self.forces.solid[i];
        }
        self.clock[4] += t0.elapsed().as_secs_f64();
    }

    /// Every force pass at the new positions, then the works and the energy
    /// accounts; `energies`: they are read after these passes, so evaluate the
    /// report-only energies (`SolidOptions::energies`) and the accounts
    /// (`update_energy`), which otherwise keep their last values.
    fn passes(&mut self, state: &mut State, energies: bool) -> Result<(), SimulationError> {
        let model = self.model;
        let solid_opts = SolidOptions { dt: self.elapsed_prev, viscoelastic: self.opts.viscoelastic, energies };
        self.totals = evaluate(model, state, &mut self.buffers, &mut self.forces, &self.dx, solid_opts).map_err(|b| watchdog::inverted(model, state, b))?;
        for (c, t) in self.clock.iter_mut().zip(self.totals.clock) {
            *c += t;
        }
        let t0 = std::time::Instant::now();
        let sweep = node_sweep(state, &self.forces, &self.dx, &mut self.contact_prev, &self.solid_prev, &self.x_prev);
        self.x_prev.copy_from_slice(&state.node_x);
        self.acc.work_contact += sweep.work_contact;
        self.acc.work_solid += sweep.work_solid;
        update_energy(model, state, &self.totals, &self.acc, self.elapsed_prev, energies);
        if !sweep.finite {
            watchdog::check_finite(model, state, |i| self.forces.total(i))?;
        }
        self.clock[4] += t0.elapsed().as_secs_f64();
        Ok(())
    }

    fn finish(self, state: &State) -> RunOutput {
        let r = self.recorder;
        RunOutput {
            history: r.history,
            snapshot_max_deformation: r.snapshot,
            snapshot_time: r.snapshot_time,
            steps: state.step,
            energy_error: r.energy_error,
            hourglass_ratio: r.hourglass_ratio,
            pass_seconds: self.clock,
            string_tension_start: r.string_tension_start,
            string_tension_peak_change: r.string_tension_peak_change,
            broad_phase_builds: state.string_contact.as_ref().map_or(0, |s| s.verlet.builds) + state.ball_string.as_ref().map_or(0, |s| s.verlet.builds),
            broad_phase_regrowths: state.string_contact.as_ref().map_or(0, |s| s.candidates.regrowths)
                + state.ball_string.as_ref().map_or(0, |s| s.node_candidates.regrowths + s.point_candidates.regrowths + s.felt_candidates.regrowths),
            states: self.states,
            ball_string_released: state.ball_string.as_ref().map_or(0.0, |s| s.released) - self.ball_string_start.0,
            ball_string_opened: state.ball_string.as_ref().map_or(0.0, |s| s.opened) - self.ball_string_start.1,
            ball_string_rules: state.ball_string.as_ref().map_or_else(Default::default, |s| s.rules.since(&self.ball_string_start.2)),
            ball_felt_contacts: state.ball_string.as_ref().map_or(0, |s| s.felt_contacts) - self.ball_string_start.3,
        }
    }
}

#[cfg(test)]
mod contact_energy_tests;
#[cfg(test)]
mod energies_tests;
