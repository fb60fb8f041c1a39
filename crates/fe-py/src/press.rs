//! `Model.press`: the quasi-static press between two plates (`fe_core::solver::press`).

use std::sync::Arc;

use numpy::ndarray::Array1;
use numpy::{IntoPyArray, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use fe_core::model::Model as CoreModel;
use fe_core::solver::{press, Plates, PressError, PressPoint, RelaxOptions, Station};
use fe_core::state::FrameMotion;
use fe_core::{State, Vec3};

use crate::inputs::vec3s;
use crate::model::simulation_error;
use crate::outputs::to_array2;

/// The relaxation options of a press: the defaults where None, always kinetic damping.
pub(crate) fn relax_options(tolerance: Option<f64>, max_steps: Option<usize>, dt_scale: Option<f64>) -> RelaxOptions {
    let d = RelaxOptions::default();
    RelaxOptions { tolerance: tolerance.unwrap_or(d.tolerance), max_steps: max_steps.unwrap_or(d.max_steps), dt_scale: dt_scale.unwrap_or(d.dt_scale), damping: 0.0 }
}

/// The body of `Model.press` (its docstring): the plates' (nodes, node_area) and
/// (friction, stiffness per unit area).
#[allow(clippy::too_many_arguments)]
pub(crate) fn press_model<'py>(
    py: Python<'py>,
    model: &CoreModel,
    pool: &Arc<rayon::ThreadPool>,
    node_x: PyReadonlyArray2<f64>,
    stations: PyReadonlyArray2<f64>,
    (nodes, node_area): (PyReadonlyArray1<u32>, PyReadonlyArray1<f64>),
    centre: [f64; 3],
    (friction, stiffness): (f64, f64),
    opts: RelaxOptions,
) -> PyResult<(Bound<'py, numpy::PyArray2<f64>>, Bound<'py, PyDict>)> {
    let x = vec3s(&node_x, "node_x")?;
    if x.len() != model.node_count() {
        return Err(PyValueError::new_err(format!("node_x needs {} rows", model.node_count())));
    }
    let st = stations.as_array();
    if st.ncols() != 4 {
        return Err(PyValueError::new_err(format!("stations must have shape (k, 4), got {:?}", st.shape())));
    }
    let stations: Vec<Station> = st.rows().into_iter().map(|r| Station { axis: Vec3::new(r[0], r[1], r[2]), gap: r[3] }).collect();
    let plates = Plates { nodes: nodes.as_array().to_vec(), centre: Vec3::from(centre), friction, stiffness, node_area: node_area.as_array().to_vec() };
    let out = py.detach(|| {
        pool.install(|| {
            let mut s = State::start(model, x, vec![Vec3::zeros(); model.node_count()], FrameMotion::REST, opts.integration()).map_err(PressError::Simulation)?;
            press(model, &mut s, &opts, &plates, &stations).map(|p| (s, p))
        })
    });
    let (state, points) = match out {
        Ok(v) => v,
        Err(PressError::Model(e)) => return Err(PyValueError::new_err(e.0)),
        Err(PressError::Simulation(e)) => return Err(simulation_error(e)),
    };
    let d = PyDict::new(py);
    let column = |f: fn(&PressPoint) -> f64| Array1::from_iter(points.iter().map(f)).into_pyarray(py);
    d.set_item("gap", column(|p| p.gap))?;
    d.set_item("force_lower", column(|p| p.force_lower))?;
    d.set_item("force_upper", column(|p| p.force_upper))?;
    d.set_item("extent", column(|p| p.extent))?;
    d.set_item("residual", column(|p| p.residual))?;
    d.set_item("steps", Array1::from_iter(points.iter().map(|p| p.steps as u64)).into_pyarray(py))?;
    d.set_item("converged", points.iter().map(|p| p.converged).collect::<Vec<bool>>())?;
    Ok((to_array2(&state.node_x).into_pyarray(py), d))
}
