//! Run and relaxation options, and the one table of every user-facing range.
//!
//! Each default lives in a `Default` impl here and each allowed range in
//! [`RANGES`]; `RunOptions::validate`, `RelaxOptions::validate` and the material
//! input checks (`material::check`) read the table, and the Python binding
//! exports it (`tennis._core.ranges()`) so the spec layer words its messages
//! from the same bounds.

use crate::error::ModelError;

/// One allowed range: `min`..`max` in `unit`, each end open or closed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    /// User-facing field name, e.g. "run.dt_scale".
    pub name: &'static str,
    /// Lower and upper bound, in `unit` (±∞ where unbounded).
    pub min: f64,
    pub max: f64,
    /// Whether the bound itself is excluded.
    pub min_open: bool,
    pub max_open: bool,
    /// Unit, or "(dimensionless)"-style words where there is none.
    pub unit: &'static str,
    /// Default value where the core has one.
    pub default: Option<f64>,
    /// One-line meaning.
    pub help: &'static str,
}

impl Range {
    /// Whether `v` lies in the range (NaN never does).
    pub fn contains(&self, v: f64) -> bool {
        let above = if self.min_open { v > self.min } else { v >= self.min };
        let below = if self.max_open { v < self.max } else { v <= self.max };
        above && below
    }

    /// The range in interval notation: "(0, 1]", "[0, inf)".
    pub fn interval(&self) -> String {
        let num = |v: f64| if v.is_infinite() { if v > 0.0 { "inf".to_string() } else { "-inf".to_string() } } else { format!("{v}") };
        let (lo, hi) = (if self.min_open { '(' } else { '[' }, if self.max_open { ')' } else { ']' });
        format!("{lo}{}, {}{hi}", num(self.min), num(self.max))
    }

    /// `Ok` when `v` is allowed, else the message "`label` = v: allowed (0, 1] (unit)".
    pub fn check_as(&self, label: &str, v: f64) -> Result<(), ModelError> {
        if self.contains(v) {
            Ok(())
        } else {
            Err(ModelError(format!("{label} = {v}: allowed {} {}", self.interval(), self.unit)))
        }
    }

    /// [`Range::check_as`] under the field's own name (without its group prefix).
    pub fn check(&self, v: f64) -> Result<(), ModelError> {
        self.check_as(self.name.split_once('.').map_or(self.name, |(_, f)| f), v)
    }
}

const INF: f64 = f64::INFINITY;
/// The ball surface's penalty stiffness per unit area [N/m³], against a plane and
/// against the strings alike: the felt's thin compliant layer, whatever it touches.
const BALL_SURFACE_STIFFNESS: f64 = 4.0e9;

#[allow(clippy::too_many_arguments)]
const fn range(name: &'static str, min: f64, min_open: bool, max: f64, max_open: bool, unit: &'static str, default: Option<f64>, help: &'static str) -> Range {
    Range { name, min, max, min_open, max_open, unit, default, help }
}

/// Every user-facing range of the core, one entry per field.
pub static RANGES: &[Range] = &[
    range("run.end_time", 0.0, true, INF, true, "s", Some(0.02), "longest simulated time"),
    range("run.output_interval", 0.0, true, INF, true, "s", Some(1e-5), "interval between recorded samples"),
    range("run.record_interval", 0.0, true, INF, true, "s", None, "interval between recorded states (off when not given)"),
    range("run.record_budget", 0.0, true, INF, true, "bytes", Some(2e9), "most memory the recorded states may take"),
    range("run.dt_scale", 0.0, true, 1.0, false, "(fraction of the stable step)", Some(0.9), "fraction of the stable element step taken"),
    range("run.energy_growth_limit", 0.0, true, INF, true, "(fraction of the initial energy)", Some(0.05), "stop when the total energy grows past this fraction"),
    range("run.separation_time", -INF, true, INF, true, "s", Some(2e-4), "stop once contact has been lost for this long (<= 0: never)"),
    range("run.dt_collapse_ratio", 0.0, true, 1.0, true, "(fraction of the first step)", Some(1e-3), "stop when the step falls below this fraction of the first"),
    range("run.dt_growth", 0.0, false, INF, true, "(fraction of the previous step)", Some(0.01), "largest rise of the step from one increment to the next"),
    range("run.contact_step_ratio", 0.0, true, 1.0, false, "(fraction of the ball-string penalty's step)", Some(1.0), "longest step near the strings, as a fraction of the ball-string penalty's own step"),
    range("relax.tolerance", 0.0, true, INF, true, "(residual force / applied load)", Some(1e-5), "converged below this residual ratio"),
    range("relax.max_steps", 1.0, false, INF, true, "(steps)", Some(200_000.0), "most relaxation steps"),
    range("relax.dt_scale", 0.0, true, 1.0, false, "(fraction of the stable step)", Some(0.5), "fraction of the stable element step taken"),
    range("relax.damping", 0.0, false, INF, true, "1/s", Some(0.0), "viscous damping rate instead of kinetic damping when > 0"),
    range("press.ramp_steps", 0.0, false, INF, true, "(relaxation steps)", Some(2000.0), "steps over which the plates move from one station to the next"),
    range("part.density", 0.0, true, INF, true, "kg/m^3", None, "mass density"),
    range("part.bulk_linear", 0.0, false, 5.0, false, "(dimensionless)", Some(0.06), "linear bulk-viscosity coefficient"),
    range("part.bulk_quadratic", 0.0, false, 5.0, false, "(dimensionless)", Some(1.5), "quadratic bulk-viscosity coefficient"),
    range("rubber.bulk_modulus", 0.0, true, INF, true, "Pa", None, "bulk modulus of the Ogden rubber"),
    range("rubber.prony_g", 0.0, false, INF, true, "Pa", None, "Prony term shear modulus"),
    range("rubber.prony_beta", 0.0, true, INF, true, "1/s", None, "Prony term decay rate"),
    range("foam.modulus", 0.0, true, INF, true, "Pa", None, "initial compressive modulus of the felt"),
    range("foam.densification", 0.05, false, 1.0, false, "(nominal strain, dimensionless)", None, "densification strain"),
    range("foam.hysteresis", 0.0, true, 1.0, false, "(unloading stress ratio, dimensionless)", None, "unloading over loading stress"),
    range("foam.shape", 0.0, true, INF, true, "(dimensionless)", None, "unloading curve exponent"),
    range("foam.viscosity", 0.0, false, 1.0e3, false, "Pa s", Some(0.0), "linear viscosity"),
    range("foam.viscosity_quadratic", 0.0, false, 10.0, false, "Pa s^2", Some(0.0), "quadratic viscosity"),
    range("foam.viscous_modulus", 0.0, false, 1.0e11, false, "Pa (0: no spring)", Some(0.0), "spring of the viscous branch"),
    range("plane.stiffness", 0.0, true, 1e12, false, "N/m^3", Some(BALL_SURFACE_STIFFNESS), "plane penalty stiffness per unit area of the touching surface"),
    range("plane.friction", 0.0, false, 2.0, false, "(dimensionless)", None, "Coulomb friction coefficient of the plane"),
    range("string_contact.stiffness", 0.0, true, 1e9, false, "N/m", Some(4.5e5), "string-string penalty stiffness of one crossing"),
    range("string_contact.friction", 0.0, false, 2.0, false, "(dimensionless)", None, "Coulomb friction coefficient where strings cross"),
    range("ball_string.stiffness", 0.0, true, 1e10, false, "N/m^2", Some(3.0e7), "ball-string penalty stiffness per unit length of string (string points on the ball's faces)"),
    range("ball_string.surface_stiffness", 0.0, true, 1e12, false, "N/m^3", Some(BALL_SURFACE_STIFFNESS), "ball-string penalty stiffness per unit area of the ball's surface (ball nodes on the strings)"),
    range("ball_string.friction", 0.0, false, 2.0, false, "(dimensionless)", None, "Coulomb friction coefficient ball-string"),
    range("ball_string.points_per_element", 1.0, false, 8.0, false, "(points per cable element)", Some(4.0), "contact points per cable element in the ball-string search (1: the nodes only)"),
    range("frame.grip_torque", 0.0, false, 1e3, false, "N m", Some(0.0), "largest resistive torque of the wrist about any axis (0: none)"),
    range("sphere_shell.cells", 1.0, false, INF, true, "(cells per cube edge)", None, "cells along each cube edge of a cubed-sphere shell"),
    range("sphere_shell.radius", 0.0, true, INF, true, "m", None, "innermost radius of a cubed-sphere shell (the others ascend from it)"),
];

/// The table entry of `name`. Panics on a name not in [`RANGES`] (a bug, not an input).
pub fn range_of(name: &str) -> &'static Range {
    RANGES.iter().find(|r| r.name == name).unwrap_or_else(|| panic!("no range named '{name}'"))
}

/// The table's default of `name`.
pub fn default_of(name: &str) -> f64 {
    range_of(name).default.unwrap_or_else(|| panic!("range '{name}' has no default"))
}

/// What `State::start` takes of the options of the integration that follows it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Integration {
    /// Whether it advances the viscoelastic history.
    pub viscoelastic: bool,
    /// Whether the plane contact takes part (a ball inflates free of the plate it
    /// is then launched at).
    pub plane_contact: bool,
}

/// Options of an impact run.
#[derive(Debug, Clone, Copy)]
pub struct RunOptions {
    /// Longest simulated time [s].
    pub end_time: f64,
    /// Interval between recorded samples [s].
    pub output_interval: f64,
    /// Interval between recorded states [s] (`crate::states`; None: none recorded).
    pub record_interval: Option<f64>,
    /// Fraction of the stable element step used [-].
    pub dt_scale: f64,
    /// Advance viscoelastic history (false: elastic rubber, for tests).
    pub viscoelastic: bool,
    /// Stop when the total energy exceeds the initial energy by this fraction [-].
    pub energy_growth_limit: f64,
    /// Stop once contact has been made and then lost for this long [s] (≤ 0: never).
    pub separation_time: f64,
    /// Stop when the step falls below this fraction of the first step [-].
    pub dt_collapse_ratio: f64,
    /// Largest rise of the step from one increment to the next [-] (`solver::step_growth`).
    pub dt_growth: f64,
    /// Longest step while the ball is near the strings, as a fraction of the
    /// ball–string penalty's own step [-] (`BallStringContact::penalty_step`).
    pub contact_step_ratio: f64,
}

impl Default for RunOptions {
    fn default() -> Self {
        Self {
            end_time: default_of("run.end_time"),
            output_interval: default_of("run.output_interval"),
            record_interval: None,
            dt_scale: default_of("run.dt_scale"),
            viscoelastic: true,
            energy_growth_limit: default_of("run.energy_growth_limit"),
            separation_time: default_of("run.separation_time"),
            dt_collapse_ratio: default_of("run.dt_collapse_ratio"),
            dt_growth: default_of("run.dt_growth"),
            contact_step_ratio: default_of("run.contact_step_ratio"),
        }
    }
}

impl RunOptions {
    /// What `State::start` needs of these options.
    pub fn integration(&self) -> Integration {
        Integration { viscoelastic: self.viscoelastic, plane_contact: true }
    }

    /// Every field against its [`RANGES`] entry; the error names the first field out of range.
    pub fn validate(&self) -> Result<(), ModelError> {
        for (name, v) in [
            ("run.end_time", self.end_time),
            ("run.output_interval", self.output_interval),
            ("run.dt_scale", self.dt_scale),
            ("run.energy_growth_limit", self.energy_growth_limit),
            ("run.separation_time", self.separation_time),
            ("run.dt_collapse_ratio", self.dt_collapse_ratio),
            ("run.dt_growth", self.dt_growth),
            ("run.contact_step_ratio", self.contact_step_ratio),
        ] {
            range_of(name).check(v)?;
        }
        if let Some(v) = self.record_interval {
            range_of("run.record_interval").check(v)?;
        }
        Ok(())
    }
}

/// Options of a relaxation to static equilibrium.
#[derive(Debug, Clone, Copy)]
pub struct RelaxOptions {
    /// Converged when |residual force| / |applied load| falls below this [-].
    pub tolerance: f64,
    /// Most steps.
    pub max_steps: usize,
    /// Fraction of the stable step used [-]. Kinetic damping needs a margin below
    /// the stability limit: near it the stiffest modes flip sign every step, the
    /// kinetic-energy peaks are mis-detected and the iteration stalls (seen at 0.9).
    pub dt_scale: f64,
    /// Mass-proportional viscous damping rate [1/s] used instead of kinetic damping
    /// when > 0. A woven string-bed needs it: its many stiff crossing contacts make
    /// the kinetic energy peak nearly every step, and kinetic damping then stalls.
    pub damping: f64,
}

impl Default for RelaxOptions {
    fn default() -> Self {
        Self {
            tolerance: default_of("relax.tolerance"),
            max_steps: default_of("relax.max_steps") as usize,
            dt_scale: default_of("relax.dt_scale"),
            damping: default_of("relax.damping"),
        }
    }
}

impl RelaxOptions {
    /// What `State::start` needs of these options: a relaxation is elastic and
    /// leaves the plane out.
    pub fn integration(&self) -> Integration {
        Integration { viscoelastic: false, plane_contact: false }
    }

    /// Every field against its [`RANGES`] entry; the error names the first field out of range.
    pub fn validate(&self) -> Result<(), ModelError> {
        for (name, v) in [
            ("relax.tolerance", self.tolerance),
            ("relax.max_steps", self.max_steps as f64),
            ("relax.dt_scale", self.dt_scale),
            ("relax.damping", self.damping),
        ] {
            range_of(name).check(v)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_defaults_lie_in_their_ranges() {
        for (k, r) in RANGES.iter().enumerate() {
            assert!(RANGES[..k].iter().all(|o| o.name != r.name), "{} twice", r.name);
            if let Some(d) = r.default {
                assert!(r.contains(d), "{} default {d} outside {}", r.name, r.interval());
            }
        }
        RunOptions::default().validate().unwrap();
        RelaxOptions::default().validate().unwrap();
    }

    #[test]
    fn messages_name_field_value_range_and_unit() {
        let e = RunOptions { dt_scale: 1.5, ..Default::default() }.validate().unwrap_err();
        assert_eq!(e.0, "dt_scale = 1.5: allowed (0, 1] (fraction of the stable step)");
        let e = RunOptions { contact_step_ratio: 0.0, ..Default::default() }.validate().unwrap_err();
        assert_eq!(e.0, "contact_step_ratio = 0: allowed (0, 1] (fraction of the ball-string penalty's step)");
        let e = RelaxOptions { damping: -1.0, ..Default::default() }.validate().unwrap_err();
        assert_eq!(e.0, "damping = -1: allowed [0, inf) 1/s");
        assert!(RelaxOptions { damping: f64::NAN, ..Default::default() }.validate().is_err());
        assert!(RelaxOptions { damping: f64::INFINITY, ..Default::default() }.validate().is_err());
    }

    #[test]
    fn count_entries_hold_their_defaults() {
        let r = range_of("ball_string.points_per_element");
        assert_eq!(default_of("ball_string.points_per_element") as usize, 4);
        assert!(r.contains(1.0) && r.contains(8.0) && !r.contains(0.0) && !r.contains(9.0));
        assert_eq!(r.check_as("ball_string points_per_element", 9.0).unwrap_err().0, "ball_string points_per_element = 9: allowed [1, 8] (points per cable element)");
        assert_eq!(default_of("frame.grip_torque"), 0.0);
        assert!(range_of("frame.grip_torque").contains(1e3) && !range_of("frame.grip_torque").contains(-1e-9));
        assert_eq!(format!("{:e}", range_of("frame.grip_torque").max), "1e3");
        assert!(range_of("sphere_shell.cells").contains(1.0) && !range_of("sphere_shell.cells").contains(0.0));
        assert!(!range_of("sphere_shell.radius").contains(0.0));
    }

    #[test]
    fn open_and_closed_ends() {
        let r = range_of("foam.densification");
        assert!(r.contains(0.05) && r.contains(1.0) && !r.contains(0.049) && !r.contains(1.0001));
        let r = range_of("run.dt_scale");
        assert!(!r.contains(0.0) && r.contains(1.0));
    }
}
