//! Static equilibrium by dynamic relaxation with kinetic damping (Cundall 1976;
//! Underwood 1983): integrate undamped, and whenever the kinetic energy passes a
//! peak, zero every velocity. It needs no damping coefficient and converges to
//! the static shape (e.g. the inflated ball) in a few oscillation periods.
//! Viscoelastic history is not advanced: the result is the fully relaxed shape of
//! a ball that has been pressurised for a long time.

use crate::element::solid::SolidOptions;
use crate::model::Model;
use crate::options::RelaxOptions;
use crate::state::State;
use crate::{SimulationError, Vec3};

use super::forces::{evaluate, Buffers, Forces};
use super::{watchdog, Flow};

/// Steps between two calls of a relaxation's progress hook: a default inflation
/// (~1200 steps) reports a dozen times and a step costs far more than a call.
pub const RELAX_PROGRESS_STEPS: usize = 100;

/// How far a relaxation (or a settle) has come, handed to its progress hook.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RelaxProgress {
    /// Estimated fraction done [-], never decreasing, 1 at the end: the larger of the
    /// steps over `max_steps` and the residual's fall from its start to the tolerance
    /// on a log scale (the residual of a relaxation falls about geometrically).
    pub fraction: f64,
    /// Steps taken so far [-] (over every pass of a settle).
    pub steps: usize,
}

/// A relaxation's progress hook: [`Flow::Stop`] ends the relaxation there, unconverged.
pub type RelaxHook<'a> = &'a mut (dyn FnMut(RelaxProgress) -> Flow + Send);

/// A force pass a caller adds to a relaxation (the plates of [`super::press`]): called
/// after every evaluation with the positions [m] and the last step's displacements [m];
/// it adds its forces [N] into `Forces::contact` and `Forces::friction`, which are
/// zeroed before the call (a relaxation has no plane contact of its own), and says
/// whether its loads have reached their final values (no convergence before).
pub(crate) type ExtraPass<'a> = &'a mut (dyn FnMut(&[Vec3], &[Vec3], &mut Forces) -> bool + Send);

#[derive(Debug, Clone, Copy)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct RelaxReport {
    pub steps: usize,
    /// Final residual ratio [-].
    pub residual: f64,
    pub converged: bool,
    /// Gas gauge pressure [Pa] and volume [m³] at the end (0 without gas).
    pub gas_pressure: f64,
    pub gas_volume: f64,
}

/// Relax `state` (from `State::start` with `opts.integration()`) to equilibrium in place.
pub fn relax(model: &Model, state: &mut State, opts: &RelaxOptions) -> Result<RelaxReport, SimulationError> {
    super::on_pool_thread(|| relax_here(model, state, opts, None, None))
}

/// [`relax`], calling `progress` every [`RELAX_PROGRESS_STEPS`] steps and once at the end.
pub fn relax_with_progress(model: &Model, state: &mut State, opts: &RelaxOptions, progress: RelaxHook<'_>) -> Result<RelaxReport, SimulationError> {
    super::on_pool_thread(|| relax_here(model, state, opts, Some(progress), None))
}

/// The fraction of a relaxation done at `step` with `residual` (first residual `start`).
fn fraction_done(step: usize, residual: f64, start: f64, opts: &RelaxOptions) -> f64 {
    let by_steps = step as f64 / opts.max_steps as f64;
    let span = (start / opts.tolerance).ln();
    let by_residual = if span > 0.0 && residual > 0.0 { (start / residual).ln() / span } else { 0.0 };
    by_steps.max(by_residual).clamp(0.0, 1.0)
}

pub(crate) fn relax_here(
    model: &Model,
    state: &mut State,
    opts: &RelaxOptions,
    mut progress: Option<RelaxHook<'_>>,
    mut extra: Option<ExtraPass<'_>>,
) -> Result<RelaxReport, SimulationError> {
    let n = model.node_count();
    let mut buffers = Buffers::new(model);
    let mut forces = Forces::new(n);
    let mut dx = vec![Vec3::zeros(); n];
    let elastic = SolidOptions { dt: 0.0, viscoelastic: false, energies: true };
    let inverted = |state: &State, b| watchdog::inverted(model, state, b);
    let mut passes = |state: &mut State, buffers: &mut Buffers, forces: &mut Forces, dx: &[Vec3]| {
        let totals = evaluate(model, state, buffers, forces, dx, elastic).map_err(|b| inverted(state, b))?;
        let mut settled = true;
        if let Some(extra) = extra.as_mut() {
            forces.contact.iter_mut().chain(forces.friction.iter_mut()).for_each(|f| *f = Vec3::zeros());
            settled = extra(&state.node_x, dx, forces);
            forces.sum_passes();
        }
        Ok::<_, SimulationError>((totals, settled))
    };
    let (mut totals, mut settled) = passes(state, &mut buffers, &mut forces, &dx)?;
    state.node_v.iter_mut().for_each(|v| *v = Vec3::zeros());
    let mut ke_prev = 0.0;
    let mut residual = f64::INFINITY;
    let (mut start, mut fraction) = (f64::NAN, 0.0_f64);
    // the last call says 1 whether the relaxation converged or ran out of steps
    let report = |progress: &mut Option<RelaxHook<'_>>, fraction: f64, steps: usize| match progress.as_mut() {
        Some(p) => p(RelaxProgress { fraction, steps }) == Flow::Stop,
        None => false,
    };
    for step in 0..opts.max_steps {
        let (mut r2, mut l2) = (0.0, 0.0);
        for i in 0..n {
            if model.node_fixed[i] {
                continue;
            }
            r2 += forces.total(i).norm_squared();
            l2 += forces.gas[i].norm_squared().max(forces.solid[i].norm_squared()).max(forces.cable[i].norm_squared()).max(forces.load[i].norm_squared());
        }
        // a floor of 1 µN per node keeps an unloaded model (a punctured ball) from
        // chasing round-off relative to a load that is itself round-off
        residual = (r2 / l2.max(n as f64 * 1e-12)).sqrt();
        // an extra pass still moving its loads (a press plate on its way) is not an equilibrium
        if residual < opts.tolerance && settled {
            report(&mut progress, 1.0, step);
            return Ok(RelaxReport { steps: step, residual, converged: true, gas_pressure: totals.gas_pressure, gas_volume: totals.gas_volume });
        }
        if step == 0 {
            start = residual;
        }
        if step > 0 && step % RELAX_PROGRESS_STEPS == 0 {
            fraction = fraction.max(fraction_done(step, residual, start, opts));
            if report(&mut progress, fraction, step) {
                state.node_v.iter_mut().for_each(|v| *v = Vec3::zeros());
                return Ok(RelaxReport { steps: step, residual, converged: false, gas_pressure: totals.gas_pressure, gas_volume: totals.gas_volume });
            }
        }
        let dt = opts.dt_scale * totals.dt_element;
        let keep = if opts.damping > 0.0 { (-opts.damping * dt).exp() } else { 1.0 };
        let mut ke = 0.0;
        for i in 0..n {
            if !model.node_fixed[i] {
                state.node_v[i] = state.node_v[i] * keep + forces.total(i) / model.node_mass[i] * dt;
                ke += model.node_mass[i] * state.node_v[i].norm_squared();
            }
        }
        if opts.damping <= 0.0 && ke < ke_prev {
            state.node_v.iter_mut().for_each(|v| *v = Vec3::zeros());
            ke = 0.0;
        }
        ke_prev = ke;
        for i in 0..n {
            dx[i] = state.node_v[i] * dt;
            state.node_x[i] += dx[i];
        }
        state.step += 1;
        (totals, settled) = passes(state, &mut buffers, &mut forces, &dx)?;
        watchdog::check_finite(model, state, |i| forces.total(i))?;
    }
    state.node_v.iter_mut().for_each(|v| *v = Vec3::zeros());
    report(&mut progress, 1.0, opts.max_steps);
    Ok(RelaxReport { steps: opts.max_steps, residual, converged: false, gas_pressure: totals.gas_pressure, gas_volume: totals.gas_volume })
}
