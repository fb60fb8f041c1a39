//! The core's outputs -> Python: numpy arrays for the histories and node fields,
//! plain dicts for the figures. Only conversion.

use numpy::ndarray::{Array1, Array2, Array3};
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use pythonize::pythonize;

use fe_core::frame::FrameState;
use fe_core::model::Model;
use fe_core::solver::forces::{Forces, PassTotals};
use fe_core::solver::{RelaxReport, RunOutput};
use fe_core::state::Energy;
use fe_core::states::States;
use fe_core::{State, Vec3};

pub(crate) fn to_array2(v: &[Vec3]) -> Array2<f64> {
    Array2::from_shape_fn((v.len(), 3), |(i, k)| v[i][k])
}

/// The frame's state as a dict of plain tuples and lists, for `Model.run(frame_state=...)` to go on
/// from: com_x [m], com_v [m/s], rotation (9,) column-major [-], omega [rad/s], angular_momentum
/// [kg m^2/s] (about the centre of mass, model frame; None: from omega), q [kg^1/2 m],
/// qd [kg^1/2 m/s], swing_v, swing_omega, swing_time [s], hand_work, dissipated,
/// prestress_work [J], prestress None or dict(force [N], torque [N m], modal).
fn frame_state_to<'py>(py: Python<'py>, fs: &FrameState) -> PyResult<Bound<'py, PyAny>> {
    Ok(pythonize(py, fs)?)
}

/// The dict `Model.relax` returns beside the positions: steps, residual, converged,
/// gas_pressure [Pa], gas_volume [m^3].
pub(crate) fn relax_dict<'py>(py: Python<'py>, report: &RelaxReport) -> PyResult<Bound<'py, PyDict>> {
    Ok(pythonize(py, report)?.cast_into::<PyDict>()?)
}

/// The dict `Model.evaluate` returns.
pub(crate) fn evaluate_dict<'py>(py: Python<'py>, forces: &Forces, t: &PassTotals) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (name, f) in [("solid", &forces.solid), ("cable", &forces.cable), ("gas", &forces.gas), ("load", &forces.load),
        ("plane_normal", &forces.contact), ("plane_friction", &forces.friction), ("string_contact", &forces.string_contact),
        ("ball_string", &forces.ball_string)] {
        d.set_item(name, to_array2(f).into_pyarray(py))?;
    }
    d.set_item("dt_element", t.dt_element)?;
    d.set_item("dt_limiter", format!("{:?}", t.dt_element_index))?;
    d.set_item("string_contacts", t.string_contact.active)?;
    d.set_item("ball_string_contacts", t.ball_string.active)?;
    d.set_item("cable_energy", t.cable_energy)?;
    d.set_item("contact_penalty_energy", t.penalty_energy())?;
    Ok(d)
}

/// The energy accounts [J], one history column each.
const ENERGY: [(&str, fn(&Energy) -> f64); 15] = [
    ("kinetic", |e| e.kinetic),
    ("internal", |e| e.internal),
    ("strain", |e| e.strain),
    ("viscous", |e| e.viscous),
    ("material_dissipation", Energy::dissipated_material),
    ("hourglass", |e| e.hourglass),
    ("gas", |e| e.gas),
    ("contact", |e| e.contact),
    ("friction", |e| e.friction),
    ("contact_work", |e| e.contact_work),
    ("external", |e| e.external),
    ("frame_kinetic", |e| e.frame_kinetic),
    ("frame_elastic", |e| e.frame_elastic),
    ("frame_dissipated", |e| e.frame_dissipated),
    ("total", Energy::total),
];

/// The dict `Model.run` returns: the run's figures (steps, snapshot_time, energy_error,
/// hourglass_ratio, broad_phase_builds, broad_phase_regrowths, ball_string_released,
/// ball_string_opened, ball_string_rules: a dict of counts, ball_felt_contacts), histories as numpy
/// arrays, one row per output time, the final state.
pub(crate) fn run_dict<'py>(py: Python<'py>, model: &Model, state: &State, out: &RunOutput, wall: f64, threads: usize) -> PyResult<Bound<'py, PyDict>> {
    let h = &out.history;
    let d = pythonize(py, out)?.cast_into::<PyDict>()?;
    let scalars = [
        ("time", &h.time),
        ("normal_force", &h.normal_force),
        ("extent_normal", &h.extent_normal),
        ("gas_pressure", &h.gas_pressure),
        ("gas_volume", &h.gas_volume),
        ("dt", &h.dt),
        ("bed_deflection", &h.bed_deflection),
        ("string_tension_change", &h.string_tension_change),
        ("string_tension_start", &out.string_tension_start),
        ("string_tension_peak_change", &out.string_tension_peak_change),
    ];
    for (name, c) in scalars {
        d.set_item(name, c.clone().into_pyarray(py))?;
    }
    d.set_item("contact_nodes", Array1::from_iter(h.contact_nodes.iter().map(|&n| n as f64)).into_pyarray(py))?;
    let vectors = [
        ("tangential_force", &h.tangential_force),
        ("com_x", &h.com_x),
        ("com_v", &h.com_v),
        ("omega", &h.omega),
        ("frame_force", &h.frame_force),
        ("frame_com_x", &h.frame_com_x),
        ("frame_com_v", &h.frame_com_v),
        ("frame_omega", &h.frame_omega),
        ("snapshot_x", &out.snapshot_max_deformation),
        ("final_x", &state.node_x),
        ("final_v", &state.node_v),
    ];
    for (name, c) in vectors {
        d.set_item(name, to_array2(c).into_pyarray(py))?;
    }
    let modes = model.frame.as_ref().map_or(0, |f| f.mode_count());
    d.set_item("frame_q", Array2::from_shape_fn((h.len(), modes), |(i, j)| h.frame_q[i][j]).into_pyarray(py))?;
    let energy = PyDict::new(py);
    for (name, account) in ENERGY {
        energy.set_item(name, Array1::from_iter(h.energy.iter().map(account)).into_pyarray(py))?;
    }
    d.set_item("energy", energy)?;
    d.set_item("ball_steps", out.solid_passes())?;
    d.set_item("wall_time", wall)?;
    let passes = PyDict::new(py);
    for (name, t) in ["solid", "strings", "gas_loads", "contact", "integrate"].iter().zip(out.pass_seconds) {
        passes.set_item(name, t)?;
    }
    d.set_item("pass_seconds", passes)?;
    if let Some(fs) = &state.frame {
        d.set_item("frame_state", frame_state_to(py, fs)?)?;
        d.set_item("frame_final_com_v", Array1::from(fs.com_v.as_slice().to_vec()).into_pyarray(py))?;
        d.set_item("frame_final_omega", Array1::from(fs.omega.as_slice().to_vec()).into_pyarray(py))?;
        d.set_item("frame_final_q", fs.mode_q.clone().into_pyarray(py))?;
        d.set_item("frame_final_qd", fs.mode_qd.clone().into_pyarray(py))?;
    }
    d.set_item("threads", threads)?;
    if !out.states.is_empty() {
        d.set_item("states", states_dict(py, model, &out.states)?)?;
    }
    Ok(d)
}

/// The recorded states (`fe_core::states`), one row per frame: time [s] (f,), node_x [m]
/// (f, n, 3), hex_pressure and hex_mises [Pa] (f, e), hex_energy_density [J/m^3] (f, e),
/// cable_force [N] (f, m), cable_slide [m] (f, m), frame_com_x [m] (f, 3), frame_rotation [-]
/// (f, 3, 3), frame_q [kg^1/2 m] (f, modes) (the frame's only with a frame); interval [s],
/// frame_bytes [bytes], capacity (frames the buffers held) and seconds (wall time spent recording [s]).
fn states_dict<'py>(py: Python<'py>, model: &Model, s: &States) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let f = s.len();
    let per = |v: &[f64]| v.len().checked_div(f).unwrap_or(0);
    d.set_item("time", s.time.clone().into_pyarray(py))?;
    d.set_item("node_x", Array3::from_shape_vec((f, model.node_count(), 3), s.node_x.clone()).map_err(shape)?.into_pyarray(py))?;
    for (name, v) in [("hex_pressure", &s.hex_pressure), ("hex_mises", &s.hex_mises), ("hex_energy_density", &s.hex_energy_density),
        ("cable_force", &s.cable_force), ("cable_slide", &s.cable_slide), ("frame_com_x", &s.frame_com_x), ("frame_q", &s.frame_q)] {
        d.set_item(name, Array2::from_shape_vec((f, per(v)), v.clone()).map_err(shape)?.into_pyarray(py))?;
    }
    // column-major 3 x 3 per frame: element (i, j) at 3 j + i
    let r = &s.frame_rotation;
    d.set_item("frame_rotation", Array3::from_shape_fn((if r.is_empty() { 0 } else { f }, 3, 3), |(k, i, j)| r[9 * k + 3 * j + i]).into_pyarray(py))?;
    d.set_item("interval", s.interval)?;
    d.set_item("frame_bytes", s.frame_bytes)?;
    d.set_item("capacity", s.capacity)?;
    d.set_item("seconds", s.seconds)?;
    Ok(d)
}

fn shape(e: numpy::ndarray::ShapeError) -> PyErr {
    pyo3::exceptions::PyValueError::new_err(format!("recorded states: {e}"))
}
