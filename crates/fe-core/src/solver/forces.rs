//! The ordered force passes of one step: solid elements → gas → contact.
//! Each pass writes its own nodal force array so its work is accounted apart.

use crate::contact::plane::{plane_forces, PlaneTotals};
use crate::element::solid::{solid_forces, Inverted, SolidBuffers, SolidOptions};
use crate::model::Model;
use crate::state::State;
use crate::Vec3;

/// Nodal forces [N] of each pass, one entry per node.
#[derive(Debug, Clone)]
pub struct Forces {
    pub solid: Vec<Vec3>,
    pub gas: Vec<Vec3>,
    pub contact: Vec<Vec3>,
    pub friction: Vec<Vec3>,
}

impl Forces {
    pub fn new(n: usize) -> Self {
        Self { solid: vec![Vec3::zeros(); n], gas: vec![Vec3::zeros(); n], contact: vec![Vec3::zeros(); n], friction: vec![Vec3::zeros(); n] }
    }

    /// Sum of every pass at node `i` [N].
    #[inline]
    pub fn total(&self, i: usize) -> Vec3 {
        self.solid[i] + self.gas[i] + self.contact[i] + self.friction[i]
    }
}

/// Totals of one evaluation of the passes.
#[derive(Debug, Clone, Copy, Default)]
pub struct PassTotals {
    /// Smallest element stable step [s] and the element that sets it.
    pub dt_element: f64,
    pub dt_element_index: usize,
    pub strain_energy: f64,
    pub hourglass_energy: f64,
    pub viscous_power: f64,
    /// Enclosed gas volume [m³] and gauge pressure [Pa] (0 without gas).
    pub gas_volume: f64,
    pub gas_pressure: f64,
    pub plane: PlaneTotals,
}

/// Evaluate every pass at the state's positions. `dx` is the displacement of
/// the step just taken [m] (friction slip), `opts.dt` its length.
pub fn evaluate(
    model: &Model,
    state: &mut State,
    buffers: &mut SolidBuffers,
    forces: &mut Forces,
    dx: &[Vec3],
    opts: SolidOptions,
) -> Result<PassTotals, Inverted> {
    solid_forces(model, &state.node_x, &state.node_v, &mut state.hex_history, buffers, opts, &mut forces.solid)?;
    let mut t = PassTotals { dt_element: f64::INFINITY, ..Default::default() };
    // fixed-order reductions keep the totals bit-identical for any thread count
    for (e, o) in buffers.hex_out.iter().enumerate() {
        if o.dt < t.dt_element {
            t.dt_element = o.dt;
            t.dt_element_index = e;
        }
        t.strain_energy += o.strain_energy;
        t.hourglass_energy += o.hourglass_energy;
        t.viscous_power += o.viscous_power;
    }
    forces.gas.iter_mut().for_each(|f| *f = Vec3::zeros());
    if let Some(gas) = &model.gas {
        let (v, p) = gas.forces(&state.node_x, &mut forces.gas);
        t.gas_volume = v;
        t.gas_pressure = p;
    }
    forces.contact.iter_mut().for_each(|f| *f = Vec3::zeros());
    forces.friction.iter_mut().for_each(|f| *f = Vec3::zeros());
    if let (Some(plane), Some(ps)) = (&model.plane, state.plane.as_mut()) {
        t.plane = plane_forces(plane, ps, &state.node_x, dx, &mut forces.contact, &mut forces.friction);
    }
    Ok(t)
}
