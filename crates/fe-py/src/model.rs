//! The compiled model as a Python class: arguments in through `inputs`, a run or a
//! relaxation in Rust with the GIL released, results out through `outputs`.

use std::collections::HashMap;
use std::sync::{Arc, Mutex, OnceLock};

use numpy::ndarray::Array1;
use numpy::{IntoPyArray, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use fe_core::model::{Model as CoreModel, ModelInput};
use fe_core::solver::{
    relax, relax_with_progress, run, run_with_progress, settle_strings, settle_strings_with_progress, Progress, RelaxOptions, RelaxProgress, RunOptions,
    SettleError, SettleOptions,
};
use fe_core::state::FrameMotion;
use fe_core::{State, Vec3};

use crate::hooks::PyHook;
use crate::inputs::{frame_state_from, model_input, vec3s, ModelArgs};
use crate::outputs::{evaluate_dict, relax_dict, run_dict, to_array2};
use crate::SimulationError;

/// The compiled model (immutable).
#[pyclass(frozen, module = "tennis._core")]
pub(crate) struct Model {
    inner: CoreModel,
    /// What `inner` was compiled from, for models re-derived from it (`settle_strings`).
    input: ModelInput,
}

/// The process's rayon pool of `threads` threads (0: one per core), built on first use.
fn thread_pool(threads: usize) -> PyResult<Arc<rayon::ThreadPool>> {
    static POOLS: OnceLock<Mutex<HashMap<usize, Arc<rayon::ThreadPool>>>> = OnceLock::new();
    let mut pools = POOLS.get_or_init(Default::default).lock().map_err(|_| PyRuntimeError::new_err("thread pool cache poisoned"))?;
    if let Some(p) = pools.get(&threads) {
        return Ok(p.clone());
    }
    let mut b = rayon::ThreadPoolBuilder::new();
    if threads > 0 {
        b = b.num_threads(threads);
    }
    let pool = Arc::new(b.build().map_err(|e| PyRuntimeError::new_err(format!("thread pool: {e}")))?);
    pools.insert(threads, pool.clone());
    Ok(pool)
}

pub(crate) fn simulation_error(e: fe_core::SimulationError) -> PyErr {
    SimulationError::new_err((e.to_string(), e.time, e.step, e.part.clone(), e.element, e.node))
}

#[pymethods]
impl Model {
    /// Compile a model.
    ///
    /// node_x: reference positions [m], shape (n, 3); hex_nodes: (e, 8) uint32
    /// (may be (0, 8) for strings only); hex_part: (e,) uint32; parts: list of dicts;
    /// gas, plane: dicts or None (plane: nodes, node_area (s,) [m^2] each node's share of the
    /// touching surface, friction [-], origin, normal, stiffness [N/m^3] per unit area, and
    /// optionally layer = dict(stiffness [N/m^3], damping [N s/m^3]), a compliant court layer). Strings (all optional): cables = dict(cable_nodes (m, 2)
    /// uint32, cable_string (m,) uint32, cable_rest_length (m,) [m], strings = list of
    /// dict(name, family "main"|"cross", diameter [m], density [kg/m^3], modulus [Pa]));
    /// fixed_nodes: (k,) uint32 nodes held in place; node_load: dict(nodes (k,) uint32,
    /// forces (k, 3) [N]); string_contact: dict(friction [-], stiffness [N/m] per crossing);
    /// ball_string: dict(ball_nodes (s,), ball_faces (f, 4), friction [-], stiffness [N/m^2] per
    /// unit length of string, surface_stiffness [N/m^3] per unit area of the ball, points_per_element); frame: dict(mount "free"|"clamped"|"hand", mass [kg], com (3,) [m],
    /// inertia (3, 3) [kg m^2] about the com, frame_nodes (k,) uint32 driven string ends,
    /// node_shape (modes, k, 3) mass-normalised translations [kg^-1/2], mode_frequency (modes,) [Hz],
    /// mode_damping (modes,) [-], grip: None or dict(grip_x (g, 3) [m], grip_shape (modes, g, 3)
    /// [kg^-1/2], grip_stiffness [N/m], grip_damping [N s/m], grip_torque [N m])).
    #[new]
    #[pyo3(signature = (*, node_x, hex_nodes, hex_part, parts, gas=None, plane=None, cables=None, fixed_nodes=None,
                        node_load=None, string_contact=None, ball_string=None, frame=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        node_x: PyReadonlyArray2<f64>,
        hex_nodes: PyReadonlyArray2<u32>,
        hex_part: PyReadonlyArray1<u32>,
        parts: &Bound<'_, PyList>,
        gas: Option<&Bound<'_, PyDict>>,
        plane: Option<&Bound<'_, PyDict>>,
        cables: Option<&Bound<'_, PyDict>>,
        fixed_nodes: Option<PyReadonlyArray1<u32>>,
        node_load: Option<&Bound<'_, PyDict>>,
        string_contact: Option<&Bound<'_, PyDict>>,
        ball_string: Option<&Bound<'_, PyDict>>,
        frame: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let input = model_input(ModelArgs { node_x, hex_nodes, hex_part, parts, gas, plane, cables, fixed_nodes, node_load, string_contact, ball_string, frame })?;
        CoreModel::new(input.clone()).map(|inner| Self { inner, input }).map_err(|e| PyValueError::new_err(e.0))
    }

    /// Lumped nodal masses [kg], shape (n,).
    #[getter]
    fn node_mass<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        Array1::from(self.inner.node_mass.clone()).into_pyarray(py)
    }

    /// Reference element volumes [m³], shape (e,).
    #[getter]
    fn hex_volume<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        Array1::from_iter(self.inner.hex_ref.iter().map(|r| r.volume)).into_pyarray(py)
    }

    /// Axial force of every cable element at positions `node_x` [m] (n, 3):
    /// (element tension [N] (m,), mean tension of each string [N] (strings,)).
    fn string_tensions<'py>(&self, py: Python<'py>, node_x: PyReadonlyArray2<f64>) -> PyResult<(Bound<'py, numpy::PyArray1<f64>>, Bound<'py, numpy::PyArray1<f64>>)> {
        let x = vec3s(&node_x, "node_x")?;
        if x.len() != self.inner.node_count() {
            return Err(PyValueError::new_err(format!("node_x needs {} rows", self.inner.node_count())));
        }
        let (tension, per_string) = fe_core::solver::forces::string_tensions_at(&self.inner, &x).ok_or_else(|| PyValueError::new_err("the model has no strings"))?;
        Ok((Array1::from(tension).into_pyarray(py), Array1::from(per_string).into_pyarray(py)))
    }

    /// Every force pass once at positions `node_x` [m] (n, 3), at rest: a dict of
    /// nodal force arrays [N] (n, 3) per pass (solid, cable, gas, load, plane_normal,
    /// plane_friction, string_contact, ball_string) and the pass totals
    /// (stable step dt_element [s], string_contacts, ball_string_contacts, cable_energy [J]).
    fn evaluate<'py>(&self, py: Python<'py>, node_x: PyReadonlyArray2<f64>) -> PyResult<Bound<'py, PyDict>> {
        let model = &self.inner;
        let x = vec3s(&node_x, "node_x")?;
        if x.len() != model.node_count() {
            return Err(PyValueError::new_err(format!("node_x needs {} rows", model.node_count())));
        }
        let (forces, t) = fe_core::solver::forces::evaluate_at(model, x).map_err(|e| PyValueError::new_err(e.to_string()))?;
        evaluate_dict(py, &forces, &t)
    }

    /// Memory of one recorded state of `run(record_interval=...)` [bytes].
    #[getter]
    fn record_frame_bytes(&self) -> usize {
        fe_core::states::frame_bytes(&self.inner)
    }

    /// Stable step of the unstretched strings [s], within their crossings' penalty's
    /// (infinite without strings).
    #[getter]
    fn string_step(&self) -> f64 {
        let penalty = self.inner.string_contact.as_ref().map_or(f64::INFINITY, |c| c.dt_penalty);
        self.inner.cables.as_ref().map_or(f64::INFINITY, |c| c.rest_step().min(penalty))
    }

    /// Enclosed gas volume of the stress-free mesh [m³] (0 without gas).
    #[getter]
    fn gas_volume_unloaded(&self) -> f64 {
        self.inner.gas.as_ref().map_or(0.0, |g| g.volume_unloaded)
    }

    /// Relax to static equilibrium (ball inflation, string-bed settling, a quasi-static
    /// push) from the reference shape, or from `node_x` [m] (n, 3) when given.
    /// Returns (node_x [m] (n, 3), report dict).
    /// damping: viscous damping rate [1/s] instead of kinetic damping when > 0.
    /// tolerance, max_steps, dt_scale: see `tennis._core.ranges()` ("relax.*") for their
    /// defaults and ranges.
    /// progress: None or a callable (fraction, steps) called every `RELAX_PROGRESS_STEPS`
    /// steps and once at the end (fraction 1), as `run`'s progress is: fraction [0, 1] an
    /// estimate that never decreases; a true return value ends the relaxation there,
    /// unconverged; an exception ends it and is raised.
    #[pyo3(signature = (*, node_x=None, tolerance=None, max_steps=None, dt_scale=None, damping=None, threads=0, progress=None))]
    #[allow(clippy::too_many_arguments)]
    fn relax<'py>(
        &self,
        py: Python<'py>,
        node_x: Option<PyReadonlyArray2<f64>>,
        tolerance: Option<f64>,
        max_steps: Option<usize>,
        dt_scale: Option<f64>,
        damping: Option<f64>,
        threads: usize,
        progress: Option<Py<PyAny>>,
    ) -> PyResult<(Bound<'py, numpy::PyArray2<f64>>, Bound<'py, PyDict>)> {
        let pool = thread_pool(threads)?;
        let model = &self.inner;
        let start = match node_x {
            Some(a) => {
                let x = vec3s(&a, "node_x")?;
                if x.len() != model.node_count() {
                    return Err(PyValueError::new_err(format!("node_x needs {} rows", model.node_count())));
                }
                Some(x)
            }
            None => None,
        };
        let d = RelaxOptions::default();
        let opts = RelaxOptions {
            tolerance: tolerance.unwrap_or(d.tolerance),
            max_steps: max_steps.unwrap_or(d.max_steps),
            dt_scale: dt_scale.unwrap_or(d.dt_scale),
            damping: damping.unwrap_or(d.damping),
        };
        opts.validate().map_err(|e| PyValueError::new_err(e.0))?;
        let hook = PyHook::new(progress);
        let (state, report) = py
            .detach(|| {
                pool.install(|| {
                    let x = start.unwrap_or_else(|| model.node_x0.clone());
                    let mut s = State::start(model, x, vec![Vec3::zeros(); model.node_count()], FrameMotion::REST, opts.integration())?;
                    match hook.is_some() {
                        false => relax(model, &mut s, &opts),
                        true => relax_with_progress(model, &mut s, &opts, &mut |p: RelaxProgress| hook.call((p.fraction, p.steps))),
                    }
                    .map(|r| (s, r))
                })
            })
            .map_err(simulation_error)?;
        hook.finish()?;
        Ok((to_array2(&state.node_x).into_pyarray(py), relax_dict(py, &report)?))
    }

    /// Quasi-static press between two rigid parallel plates (`fe_core::solver::press`):
    /// from `node_x` [m] (n, 3), relax at each station in turn, plates normal to the
    /// station's axis and `gap` [m] apart, symmetric about `centre` [m] (3,).
    /// stations: (k, 4) rows (axis x, y, z, gap [m]); nodes: the nodes that touch the
    /// plates, node_area [m^2] (len(nodes),) each one's share of the touching surface;
    /// friction [-] and stiffness [N/m^3] per unit area of both plates; tolerance, max_steps,
    /// dt_scale as for `relax` (max_steps above press.ramp_steps: the plates move from one
    /// station to the next over that many relaxation steps, and a station converges only
    /// once they are there). Returns (node_x [m] at the last station, a dict of arrays
    /// one per station: gap [m], force_lower, force_upper [N], extent [m] (the nodes'
    /// extent along the axis), steps, residual, converged).
    #[pyo3(signature = (*, node_x, stations, nodes, node_area, centre, friction, stiffness, tolerance=None, max_steps=None, dt_scale=None, threads=0))]
    #[allow(clippy::too_many_arguments)]
    fn press<'py>(
        &self,
        py: Python<'py>,
        node_x: PyReadonlyArray2<f64>,
        stations: PyReadonlyArray2<f64>,
        nodes: PyReadonlyArray1<u32>,
        node_area: PyReadonlyArray1<f64>,
        centre: [f64; 3],
        friction: f64,
        stiffness: f64,
        tolerance: Option<f64>,
        max_steps: Option<usize>,
        dt_scale: Option<f64>,
        threads: usize,
    ) -> PyResult<(Bound<'py, numpy::PyArray2<f64>>, Bound<'py, PyDict>)> {
        let pool = thread_pool(threads)?;
        let opts = crate::press::relax_options(tolerance, max_steps, dt_scale);
        crate::press::press_model(py, &self.inner, &pool, node_x, stations, (nodes, node_area), centre, (friction, stiffness), opts)
    }

    /// Settle the strings as a stringing machine tensions them, from positions `node_x`
    /// [m] (n, 3) and the compiled rest lengths: relax (`relax` with tolerance, max_steps,
    /// damping, dt_scale), then while some string's |T / target_tension - 1| > aim and fewer
    /// than max_corrections corrections are made, scale each string's rest lengths by
    /// (1 + T/EA) / (1 + target_tension/EA) (EA: axial_stiffness [N]), re-derive the model
    /// with them and relax again. Returns (node_x [m] (n, 3), rest lengths [m] (m,), mean
    /// tension of each string [N] (strings,), report dict(steps, corrections, residual,
    /// converged)). progress: None or a callable (fraction, steps) as `relax`'s, over every
    /// pass (steps counted over them all); a true return value ends the settle after that
    /// relaxation, as it stands.
    #[pyo3(signature = (node_x, *, target_tension, axial_stiffness, aim, max_corrections, tolerance, max_steps, damping,
                        dt_scale, threads=0, progress=None))]
    #[allow(clippy::too_many_arguments)]
    #[allow(clippy::type_complexity)]
    fn settle_strings<'py>(
        &self,
        py: Python<'py>,
        node_x: PyReadonlyArray2<f64>,
        target_tension: f64,
        axial_stiffness: f64,
        aim: f64,
        max_corrections: usize,
        tolerance: f64,
        max_steps: usize,
        damping: f64,
        dt_scale: f64,
        threads: usize,
        progress: Option<Py<PyAny>>,
    ) -> PyResult<(Bound<'py, numpy::PyArray2<f64>>, Bound<'py, numpy::PyArray1<f64>>, Bound<'py, numpy::PyArray1<f64>>, Bound<'py, PyDict>)> {
        let model = &self.inner;
        let x = vec3s(&node_x, "node_x")?;
        if x.len() != model.node_count() {
            return Err(PyValueError::new_err(format!("node_x needs {} rows", model.node_count())));
        }
        let relax = RelaxOptions { tolerance, max_steps, dt_scale, damping };
        let opts = SettleOptions { target_tension, axial_stiffness, aim, max_corrections, relax };
        opts.validate().map_err(|e| PyValueError::new_err(e.0))?;
        let pool = thread_pool(threads)?;
        let input = &self.input;
        let hook = PyHook::new(progress);
        let settled = py
            .detach(|| {
                pool.install(|| match hook.is_some() {
                    false => settle_strings(model, input, x, &opts),
                    true => settle_strings_with_progress(model, input, x, &opts, &mut |p: RelaxProgress| hook.call((p.fraction, p.steps))),
                })
            })
            .map_err(|e| match e {
                SettleError::Model(e) => PyValueError::new_err(e.0),
                SettleError::Simulation(e) => simulation_error(e),
            })?;
        hook.finish()?;
        let r = settled.report;
        let report = PyDict::new(py);
        report.set_item("steps", r.steps)?;
        report.set_item("corrections", r.corrections)?;
        report.set_item("residual", r.residual)?;
        report.set_item("converged", r.converged)?;
        Ok((
            to_array2(&settled.node_x).into_pyarray(py),
            Array1::from(settled.rest_length).into_pyarray(py),
            Array1::from(settled.tension).into_pyarray(py),
            report,
        ))
    }

    /// Run an impact from relaxed positions `node_x` [m] (n, 3) with velocities
    /// `node_v` [m/s] (n, 3). Returns a dict of histories and run figures. frame_v [m/s] and
    /// frame_omega [rad/s], shape (3,): the frame's starting rigid motion (at rest by default);
    /// the frame nodes' velocities follow from it. frame_state: the ``frame_state`` dict of an
    /// earlier run, to go on from it (node_x must then hold the frame nodes at their positions at
    /// the start of that run: their body offsets are taken from them). contact_step_ratio: the
    /// longest step while the ball is near the strings, as a fraction (0, 1] of the
    /// ball-string penalty's own step. record_interval [s]: record the deformed state every
    /// interval into the dict's ``states`` (see `outputs::states_dict`); refused (ValueError)
    /// below the first time step or when the frames would take more than the budget
    /// (``run.record_budget``).
    /// end_time, output_interval, dt_scale, energy_growth_limit, separation_time,
    /// contact_step_ratio: see `tennis._core.ranges()` ("run.*") for their defaults and ranges.
    /// progress: None or a callable (time_s, end_time_s, steps) called at every recorded
    /// sample, the GIL held only inside it; a true return value ends the run there, an
    /// exception ends it and is raised.
    #[pyo3(signature = (node_x, node_v, *, end_time=None, output_interval=None, dt_scale=None, viscoelastic=None,
                        energy_growth_limit=None, separation_time=None, threads=0, frame_v=None, frame_omega=None,
                        frame_state=None, contact_step_ratio=None, record_interval=None, progress=None))]
    #[allow(clippy::too_many_arguments)]
    fn run<'py>(
        &self,
        py: Python<'py>,
        node_x: PyReadonlyArray2<f64>,
        node_v: PyReadonlyArray2<f64>,
        end_time: Option<f64>,
        output_interval: Option<f64>,
        dt_scale: Option<f64>,
        viscoelastic: Option<bool>,
        energy_growth_limit: Option<f64>,
        separation_time: Option<f64>,
        threads: usize,
        frame_v: Option<[f64; 3]>,
        frame_omega: Option<[f64; 3]>,
        frame_state: Option<&Bound<'py, PyDict>>,
        contact_step_ratio: Option<f64>,
        record_interval: Option<f64>,
        progress: Option<Py<PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let model = &self.inner;
        let x = vec3s(&node_x, "node_x")?;
        let v = vec3s(&node_v, "node_v")?;
        if x.len() != model.node_count() || v.len() != model.node_count() {
            return Err(PyValueError::new_err(format!("node_x and node_v need {} rows", model.node_count())));
        }
        let d = RunOptions::default();
        let opts = RunOptions {
            end_time: end_time.unwrap_or(d.end_time),
            output_interval: output_interval.unwrap_or(d.output_interval),
            dt_scale: dt_scale.unwrap_or(d.dt_scale),
            viscoelastic: viscoelastic.unwrap_or(d.viscoelastic),
            energy_growth_limit: energy_growth_limit.unwrap_or(d.energy_growth_limit),
            separation_time: separation_time.unwrap_or(d.separation_time),
            contact_step_ratio: contact_step_ratio.unwrap_or(d.contact_step_ratio),
            record_interval,
            ..d
        };
        opts.validate().map_err(|e| PyValueError::new_err(e.0))?;
        if record_interval.is_some() {
            // refused before the run: an interval below the first step, or over the budget
            let (_, t) = fe_core::solver::forces::evaluate_at(model, x.clone()).map_err(simulation_error)?;
            fe_core::states::check(model, &opts, 0.0, opts.dt_scale * t.dt_element).map_err(|e| PyValueError::new_err(e.0))?;
        }
        let frame_motion = match (frame_state, &model.frame) {
            (Some(d), Some(f)) => FrameMotion::Continue(Box::new(frame_state_from(d, f, &x)?)),
            (Some(_), None) => return Err(PyValueError::new_err("frame_state given but the model has no frame")),
            (None, _) => FrameMotion::Rigid { com_v: Vec3::from(frame_v.unwrap_or_default()), omega: Vec3::from(frame_omega.unwrap_or_default()) },
        };
        let pool = thread_pool(threads)?;
        let hook = PyHook::new(progress);
        let started = std::time::Instant::now();
        let (state, out) = py
            .detach(|| {
                pool.install(|| {
                    let mut s = State::start(model, x, v, frame_motion, opts.integration())?;
                    match hook.is_some() {
                        false => run(model, &mut s, &opts),
                        // the GIL is taken only inside the hook, once per recorded sample
                        true => run_with_progress(model, &mut s, &opts, &mut |p: Progress| hook.call((p.time, p.end_time, p.steps))),
                    }
                    .map(|o| (s, o))
                })
            })
            .map_err(simulation_error)?;
        hook.finish()?;
        let wall = started.elapsed().as_secs_f64();
        run_dict(py, model, &state, &out, wall, pool.current_num_threads())
    }
}
