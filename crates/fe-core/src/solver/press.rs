//! Quasi-static compression between two rigid parallel plates (the ITF ball
//! deformation test): the plates are placed symmetrically about a fixed centre,
//! `gap` apart along `axis`, and the body is relaxed to equilibrium at each
//! station of a path by dynamic relaxation with kinetic damping
//! (`solver::relax`). Each plate is a plane contact (`contact::plane`: penalty
//! normal force, Coulomb friction), so the plate force is the sum of the
//! penalty forces on it.
//!
//! The stations are relaxed one after another on the same state, each from the
//! shape of the one before: the path decides the branch a buckling shell is on,
//! and the felt's largest compression (its hysteresis) carries from station to
//! station. The viscoelastic history is not advanced (fully relaxed rubber).
//! A change of axis starts the plates' friction histories afresh. The plates
//! move from one station to the next over `press.ramp_steps` relaxation steps,
//! and a station is not converged before they arrive.

use crate::contact::plane::{plane_forces, PlaneContact, PlaneInput, PlaneState};
use crate::element::solid::SolidOptions;
use crate::error::ModelError;
use crate::model::Model;
use crate::options::{default_of, RelaxOptions};
use crate::state::State;
use crate::{SimulationError, Vec3};


use super::forces::{evaluate, Buffers, Forces};
use super::relax::relax_here;
use super::watchdog;

/// The two plates.
#[derive(Debug, Clone)]
pub struct Plates {
    /// Nodes that may touch either plate (the ball's outer nodes).
    pub nodes: Vec<u32>,
    /// The point midway between the plates [m].
    pub centre: Vec3,
    /// Coulomb friction coefficient of both plates [-].
    pub friction: f64,
    /// Penalty stiffness per unit area κ [N/m³] of both plates (`contact::plane`).
    pub stiffness: f64,
    /// Each node's share of the touching surface [m²], one per node.
    pub node_area: Vec<f64>,
}

/// One station of a press path: plates normal to `axis` (normalised here), `gap` [m] apart.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Station {
    pub axis: Vec3,
    pub gap: f64,
}

/// The equilibrium at one station.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct PressPoint {
    /// Plate gap [m].
    pub gap: f64,
    /// Normal force on the lower and on the upper plate [N] (equal in equilibrium).
    pub force_lower: f64,
    pub force_upper: f64,
    /// Extent [m] of the plate nodes along the axis: the gap plus the plates' penalty
    /// penetrations, so the body's own deformation is its free extent less this.
    pub extent: f64,
    /// Relaxation steps, final residual ratio [-], whether it converged.
    pub steps: usize,
    pub residual: f64,
    pub converged: bool,
}

/// Why a press stopped: plates or a station out of range, or a diverging relaxation.
#[derive(Debug, Clone, PartialEq)]
pub enum PressError {
    Model(ModelError),
    Simulation(SimulationError),
}

impl From<ModelError> for PressError {
    fn from(e: ModelError) -> Self {
        Self::Model(e)
    }
}

impl From<SimulationError> for PressError {
    fn from(e: SimulationError) -> Self {
        Self::Simulation(e)
    }
}

impl std::fmt::Display for PressError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Model(e) => write!(f, "{e}"),
            Self::Simulation(e) => write!(f, "{e}"),
        }
    }
}

/// Relax `state` (from `State::start` with `opts.integration()`) at every station in turn.
pub fn press(model: &Model, state: &mut State, opts: &RelaxOptions, plates: &Plates, stations: &[Station]) -> Result<Vec<PressPoint>, PressError> {
    super::on_pool_thread(|| press_here(model, state, opts, plates, stations))
}

/// Extent [m] of the plate nodes along `axis`.
fn extent_along(plates: &Plates, state: &State, axis: Vec3) -> f64 {
    let along = plates.nodes.iter().map(|&i| state.node_x[i as usize].dot(&axis));
    let (lo, hi) = along.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), z| (lo.min(z), hi.max(z)));
    hi - lo
}

fn plate(plates: &Plates, origin: Vec3, normal: Vec3, n: usize) -> Result<PlaneContact, ModelError> {
    let input = PlaneInput { nodes: plates.nodes.clone(), origin, normal, friction: plates.friction, stiffness: plates.stiffness, node_area: plates.node_area.clone(), layer: None };
    PlaneContact::new(input, n).map_err(|e| ModelError(format!("press plates: {}", e.0)))
}

fn press_here(model: &Model, state: &mut State, opts: &RelaxOptions, plates: &Plates, stations: &[Station]) -> Result<Vec<PressPoint>, PressError> {
    opts.validate()?;
    let n = model.node_count();
    // the relaxation's step follows the elements only: plates too stiff for its first step are refused
    let (mut buffers, mut forces, dx) = (Buffers::new(model), Forces::new(n), vec![Vec3::zeros(); n]);
    let elastic = SolidOptions { dt: 0.0, viscoelastic: false, energies: true };
    let totals = evaluate(model, state, &mut buffers, &mut forces, &dx, elastic).map_err(|b| watchdog::inverted(model, state, b))?;
    let dt0 = opts.dt_scale * totals.dt_element;
    let probe = plate(plates, plates.centre, Vec3::z(), n)?;
    let plate_step = probe.stable_step(&model.node_mass);
    if plate_step < dt0 {
        let most = plates.stiffness * (plate_step / dt0).powi(2);
        return Err(ModelError(format!("press plates: stiffness = {} N/m^3: allowed (0, {most:.4e}] N/m^3 on this body at the relaxation's step", plates.stiffness)).into());
    }
    let mut out = Vec::with_capacity(stations.len());
    // a plate that jumps to its station crushes the felt under it before the body
    // follows, and the felt keeps the largest compression: the plates move there over
    // `ramp` relaxation steps instead, from the last station's gap on the same axis
    // (or from the body's extent along the axis: a body off the centre starts a
    // little inside one plate)
    let ramp = default_of("press.ramp_steps");
    if opts.max_steps as f64 <= ramp {
        return Err(ModelError(format!("press relaxation: max_steps = {}: allowed more than press.ramp_steps = {ramp} (steps)", opts.max_steps)).into());
    }
    let mut held: Option<(Vec3, f64, PlaneState, PlaneState)> = None;
    for s in stations {
        let len = s.axis.norm();
        if !(len > 0.0 && len.is_finite() && s.gap.is_finite() && s.gap > 0.0) {
            return Err(ModelError(format!("press station: axis = {:?}, gap = {} m: allowed a finite non-zero axis and a gap > 0 m", s.axis.as_slice(), s.gap)).into());
        }
        let axis = s.axis / len;
        let mut lower = plate(plates, plates.centre - axis * (0.5 * s.gap), axis, n)?;
        let mut upper = plate(plates, plates.centre + axis * (0.5 * s.gap), -axis, n)?;
        let (from, mut sl, mut su) = match held.take() {
            Some((a, gap, sl, su)) if a == axis => (gap, sl, su),
            _ => (extent_along(plates, state, axis).max(s.gap), PlaneState::new(&lower), PlaneState::new(&upper)),
        };
        let (mut fl, mut fu, mut calls) = (0.0, 0.0, 0.0);
        // rigid plates without a layer: the plane contact does not read the velocities
        let still = vec![Vec3::zeros(); n];
        let mut pass = |x: &[Vec3], dx: &[Vec3], f: &mut Forces| {
            let along = (calls / ramp).min(1.0);
            let gap = from + (s.gap - from) * along;
            lower.origin = plates.centre - axis * (0.5 * gap);
            upper.origin = plates.centre + axis * (0.5 * gap);
            calls += 1.0;
            fl = plane_forces(&lower, &mut sl, x, &still, dx, &mut f.contact, &mut f.friction).normal_force;
            fu = plane_forces(&upper, &mut su, x, &still, dx, &mut f.contact, &mut f.friction).normal_force;
            along >= 1.0
        };
        let r = relax_here(model, state, opts, None, Some(&mut pass))?;
        let extent = extent_along(plates, state, axis);
        out.push(PressPoint { gap: s.gap, force_lower: fl, force_upper: fu, extent, steps: r.steps, residual: r.residual, converged: r.converged });
        held = Some((axis, s.gap, sl, su));
    }
    Ok(out)
}

#[cfg(test)]
mod tests;
