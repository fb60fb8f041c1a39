//! Errors: bad model input, and a diverging simulation with its diagnosis.

use std::fmt;

/// A model that cannot be compiled: names the field, its value and what is allowed.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelError(pub String);

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for ModelError {}

/// Why a run was stopped by the watchdog.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DivergenceKind {
    /// A position, velocity or force became NaN or infinite.
    NotFinite,
    /// An element's volume ratio J fell to zero or below.
    InvertedElement,
    /// The energy balance grew past the allowed fraction of the initial energy.
    EnergyGrowth,
    /// The stable time step collapsed below the allowed minimum.
    TimeStepCollapse,
    /// A frame mode is too fast for the step (ω_max Δt past the modal limit).
    FrameModeStep,
}

/// A diverging simulation: when, where and why.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulationError {
    pub kind: DivergenceKind,
    /// Simulated time [s] at which the watchdog fired.
    pub time: f64,
    /// Step number at which the watchdog fired.
    pub step: usize,
    /// Part name, where the fault belongs to one.
    pub part: Option<String>,
    /// Element index within the model, where the fault belongs to one.
    pub element: Option<usize>,
    /// Node index, where the fault belongs to one.
    pub node: Option<usize>,
    pub detail: String,
}

impl fmt::Display for SimulationError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let what = match self.kind {
            DivergenceKind::NotFinite => "non-finite value",
            DivergenceKind::InvertedElement => "inverted element",
            DivergenceKind::EnergyGrowth => "energy growth",
            DivergenceKind::TimeStepCollapse => "time-step collapse",
            DivergenceKind::FrameModeStep => "frame mode too fast for the step",
        };
        write!(f, "simulation diverged ({what}) at t = {:.4} ms, step {}", self.time * 1e3, self.step)?;
        if let Some(p) = &self.part {
            write!(f, ", part '{p}'")?;
        }
        if let Some(e) = self.element {
            write!(f, ", element {e}")?;
        }
        if let Some(n) = self.node {
            write!(f, ", node {n}")?;
        }
        write!(f, ": {}", self.detail)
    }
}

impl std::error::Error for SimulationError {}
