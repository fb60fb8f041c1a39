//! What a run records at each output interval: the histories a Result is made of.

use crate::state::Energy;
use crate::Vec3;

/// Histories, one entry per output time.
#[derive(Debug, Clone, Default)]
pub struct History {
    /// Output times [s].
    pub time: Vec<f64>,
    /// Normal contact force on the surface (plane or string-bed) [N].
    pub normal_force: Vec<f64>,
    /// Tangential force the surface exerts on the ball [N], per output time.
    pub tangential_force: Vec<Vec3>,
    /// Largest string-node displacement against the contact normal [m] (0 without strings).
    pub bed_deflection: Vec<f64>,
    /// Largest rise of a string's mean tension over its start value [N].
    pub string_tension_change: Vec<f64>,
    /// Force the strings exert on the fixed nodes (the frame) [N].
    pub frame_force: Vec<Vec3>,
    /// Centre-of-mass position of the ball [m].
    pub com_x: Vec<Vec3>,
    /// Centre-of-mass velocity [m/s].
    pub com_v: Vec<Vec3>,
    /// Rigid-body angular velocity [rad/s].
    pub omega: Vec<Vec3>,
    /// Extent of the model along the contact normal [m].
    pub extent_normal: Vec<f64>,
    /// Nodes in contact [-].
    pub contact_nodes: Vec<usize>,
    /// Gas gauge pressure [Pa] and enclosed volume [m³] (0 without gas).
    pub gas_pressure: Vec<f64>,
    pub gas_volume: Vec<f64>,
    /// Energy accounts [J].
    pub energy: Vec<Energy>,
    /// Time step in use [s].
    pub dt: Vec<f64>,
    /// Racket frame centre of mass [m], its velocity [m/s] and angular velocity [rad/s]
    /// (zeros without a frame).
    pub frame_com_x: Vec<Vec3>,
    pub frame_com_v: Vec<Vec3>,
    pub frame_omega: Vec<Vec3>,
    /// Modal coordinates of the frame [kg^½ m], one vector of mode_count per output time.
    pub frame_q: Vec<Vec<f64>>,
}

/// What one output time records.
pub struct Sample {
    pub time: f64,
    pub normal_force: f64,
    pub tangential_force: Vec3,
    pub bed_deflection: f64,
    pub string_tension_change: f64,
    pub frame_force: Vec3,
    pub com_x: Vec3,
    pub com_v: Vec3,
    pub omega: Vec3,
    pub extent_normal: f64,
    pub contact_nodes: usize,
    pub gas_pressure: f64,
    pub gas_volume: f64,
    pub energy: Energy,
    pub dt: f64,
    pub frame_com_x: Vec3,
    pub frame_com_v: Vec3,
    pub frame_omega: Vec3,
    pub frame_q: Vec<f64>,
}

impl History {
    pub fn push(&mut self, s: Sample) {
        self.time.push(s.time);
        self.normal_force.push(s.normal_force);
        self.tangential_force.push(s.tangential_force);
        self.bed_deflection.push(s.bed_deflection);
        self.string_tension_change.push(s.string_tension_change);
        self.frame_force.push(s.frame_force);
        self.com_x.push(s.com_x);
        self.com_v.push(s.com_v);
        self.omega.push(s.omega);
        self.extent_normal.push(s.extent_normal);
        self.contact_nodes.push(s.contact_nodes);
        self.gas_pressure.push(s.gas_pressure);
        self.gas_volume.push(s.gas_volume);
        self.energy.push(s.energy);
        self.dt.push(s.dt);
        self.frame_com_x.push(s.frame_com_x);
        self.frame_com_v.push(s.frame_com_v);
        self.frame_omega.push(s.frame_omega);
        self.frame_q.push(s.frame_q);
    }

    pub fn len(&self) -> usize {
        self.time.len()
    }

    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }
}
