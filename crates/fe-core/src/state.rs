//! The mutable state of a run: kinematics, history variables, contact history,
//! energy accounts and time. [`State::start`] is the one place a state is made:
//! complete, with its contact and frame state, before any pass runs.

use crate::contact::ball_string::BallStringState;
use crate::contact::plane::PlaneState;
use crate::contact::string_string::StringContactState;
use crate::element::hex8::HourglassHistory;
use crate::frame::FrameState;
use crate::material::PRONY_MAX_TERMS;
use crate::model::Model;
use crate::options::Integration;
use crate::solver::watchdog;
use crate::error::SimulationError;
use crate::{Mat3, Vec3};

/// History variables of one hexahedron.
#[derive(Debug, Clone, Copy)]
pub struct HexHistory {
    /// Green–Lagrange strain at the last step [-].
    pub strain: Mat3,
    /// Prony term stresses (2nd Piola–Kirchhoff) [Pa].
    pub prony: [Mat3; PRONY_MAX_TERMS],
    /// Largest nominal compressive strain reached by a foam element [-].
    pub foam_max: f64,
    /// Cauchy stress of a foam's viscous (Maxwell) branch [Pa] (`Foam::viscous_branch`).
    pub foam_viscous: Mat3,
    /// Hourglass forces and their work.
    pub hourglass: HourglassHistory,
}

impl Default for HexHistory {
    fn default() -> Self {
        Self {
            strain: Mat3::zeros(),
            prony: [Mat3::zeros(); PRONY_MAX_TERMS],
            foam_max: 0.0,
            foam_viscous: Mat3::zeros(),
            hourglass: HourglassHistory::default(),
        }
    }
}

/// Energy accounts [J]. Work-based accounts are integrated by the trapezoid rule
/// over each step; the others are evaluated from their potentials.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Energy {
    /// Kinetic energy of the nodes at the full step, vⁿ = vⁿ⁻½ + aⁿΔtⁿ⁻½/2 (the
    /// half-step velocity's energy runs ahead of the potentials by half a step).
    pub kinetic: f64,
    /// Work of the element stresses on the nodes, stored + dissipated (excl. hourglass).
    pub internal: f64,
    /// Hyperelastic energy stored in the elements (Ogden; the felt's is what it gives
    /// back unloading along its current unloading curve, `Foam::stored_energy`, so
    /// its hysteresis loss shows in `dissipated_material`).
    pub strain: f64,
    /// Energy dissipated by bulk viscosity.
    pub viscous: f64,
    /// Work done on the hourglass modes [J]: their elastic energy, and for a foam,
    /// whose hourglass modulus follows its compression, not a stored potential.
    pub hourglass: f64,
    /// Gas energy relative to the start of the run.
    pub gas: f64,
    /// Penalty energy ½k·g² stored in the active contacts (plane, string–string,
    /// ball–string), relative to the start.
    pub contact: f64,
    /// Friction: energy dissipated + elastic energy ½k·|s|² in the stick springs,
    /// relative to the start.
    pub friction: f64,
    /// Work done by the bodies against every contact force (normal and friction,
    /// trapezoid rule over each step), −W_contact. Not part of [`Energy::total`]: a
    /// conservative contact stores or dissipates what it is given, so this equals
    /// `contact + friction`, and [`Energy::contact_created`] is what it did not.
    pub contact_work: f64,
    /// Work done on the model by external loads.
    pub external: f64,
    /// Kinetic energy of the racket frame: rigid body + modes.
    pub frame_kinetic: f64,
    /// Elastic energy of the frame: modal strain + grip springs.
    pub frame_elastic: f64,
    /// Energy dissipated by the frame: modal damping, grip dampers, grip torque.
    pub frame_dissipated: f64,
}

impl Energy {
    /// Everything the model holds or has lost, minus what was put in from outside.
    pub fn total(&self) -> f64 {
        self.kinetic + self.internal + self.hourglass + self.gas + self.contact + self.friction - self.external
            + self.frame_kinetic
            + self.frame_elastic
            + self.frame_dissipated
    }

    /// Energy the contacts created [J]: what they store and have dissipated less
    /// the work the bodies did on them (`contact + friction − contact_work`; < 0:
    /// energy they destroyed). It is part of `total()`, so the energy error sees it.
    pub fn contact_created(&self) -> f64 {
        self.contact + self.friction - self.contact_work
    }

    /// Internal energy dissipated by viscoelasticity and foam hysteresis
    /// (internal − stored − bulk viscosity).
    pub fn dissipated_material(&self) -> f64 {
        self.internal - self.strain - self.viscous
    }
}

/// How the racket frame starts a run (ignored by a model without a frame).
#[derive(Debug, Clone)]
pub enum FrameMotion {
    /// Rigid motion of the frame: centre-of-mass velocity [m/s] and angular velocity
    /// [rad/s], shape (3,) each; zeros: at rest. The frame nodes' velocities follow from it.
    Rigid { com_v: Vec3, omega: Vec3 },
    /// Go on from the frame state an earlier run ended with.
    Continue(Box<FrameState>),
}

impl FrameMotion {
    /// The frame at rest.
    pub const REST: FrameMotion = FrameMotion::Rigid { com_v: Vec3::new(0.0, 0.0, 0.0), omega: Vec3::new(0.0, 0.0, 0.0) };
}

/// Everything that evolves during a run.
#[derive(Debug, Clone)]
pub struct State {
    /// Simulated time [s].
    pub time: f64,
    /// Steps taken.
    pub step: usize,
    /// Node positions [m], one per node.
    pub node_x: Vec<Vec3>,
    /// Node velocities [m/s] at the last half step, one per node.
    pub node_v: Vec<Vec3>,
    /// History variables, one per hexahedron.
    pub hex_history: Vec<HexHistory>,
    /// Plane-contact history, when the model has a plane and the integration uses it.
    pub plane: Option<PlaneState>,
    /// String–string contact candidates and history, when the model has strings in contact.
    pub string_contact: Option<StringContactState>,
    /// Ball–string contact candidates and history, when the model has that contact.
    pub ball_string: Option<BallStringState>,
    /// Racket frame motion, when the model has a frame.
    pub frame: Option<FrameState>,
    /// Energy accounts [J].
    pub energy: Energy,
}

impl State {
    /// The state a run or a relaxation starts from: positions `node_x` [m] (a
    /// prestressed shape, e.g. an inflated ball; fully relaxed: Prony stresses zero,
    /// strain history taken from `node_x`) and velocities `node_v` [m/s], one per
    /// node; held nodes at rest, the frame's nodes placed by `frame`. The contacts'
    /// stiffnesses are per unit area (plane; ball nodes on the strings), per unit
    /// length of string (string points on the ball) and per crossing (string–string),
    /// compiled with the model: no step enters them.
    /// A relaxation's state has no plane contact (`Integration::plane_contact`).
    pub fn start(model: &Model, node_x: Vec<Vec3>, node_v: Vec<Vec3>, frame: FrameMotion, integration: Integration) -> Result<Self, SimulationError> {
        let mut s = Self {
            time: 0.0,
            step: 0,
            node_x,
            node_v,
            hex_history: vec![HexHistory::default(); model.hex_count()],
            plane: None,
            string_contact: model.string_contact.as_ref().map(StringContactState::new),
            ball_string: None,
            frame: None,
            energy: Energy::default(),
        };
        for (e, h) in s.hex_history.iter_mut().enumerate() {
            let nodes = &model.hex_nodes[e];
            let xe: [Vec3; 8] = std::array::from_fn(|a| s.node_x[nodes[a] as usize]);
            let f = model.hex_ref[e].deformation_gradient(&xe);
            h.strain = (f.transpose() * f - Mat3::identity()) * 0.5;
        }
        for &i in &model.fixed_nodes {
            s.node_v[i as usize] = Vec3::zeros();
        }
        if let Some(f) = &model.frame {
            let fs = match frame {
                FrameMotion::Rigid { com_v, omega } => FrameState::new(f, &s.node_x, com_v, omega),
                FrameMotion::Continue(fs) => *fs,
            };
            fs.place_nodes(f, &mut s.node_x, &mut s.node_v);
            s.frame = Some(fs);
        }
        let plane = model.plane.as_ref().filter(|_| integration.plane_contact);
        if plane.is_some() || model.ball_string.is_some() {
            watchdog::check_finite(model, &s, |_| Vec3::zeros())?;
        }
        s.ball_string = model.ball_string.as_ref().map(BallStringState::new);
        s.plane = plane.map(PlaneState::new);
        Ok(s)
    }

    /// [`State::start`] at rest in the reference configuration, for a relaxation
    /// with `RelaxOptions::default()`.
    pub fn new(model: &Model) -> Self {
        let rest = vec![Vec3::zeros(); model.node_count()];
        Self::start(model, model.node_x0.clone(), rest, FrameMotion::REST, crate::options::RelaxOptions::default().integration())
            .expect("the reference shape of a compiled model evaluates")
    }

    /// [`State::start`] at rest at positions `x` [m], for a run with `RunOptions::default()`.
    pub fn relaxed_at(model: &Model, x: Vec<Vec3>) -> Self {
        let rest = vec![Vec3::zeros(); model.node_count()];
        Self::start(model, x, rest, FrameMotion::REST, crate::options::RunOptions::default().integration()).expect("a finite shape evaluates")
    }

    /// Centre-of-mass position [m] and velocity [m/s] of the body (the ball).
    pub fn centre_of_mass(&self, model: &Model) -> (Vec3, Vec3) {
        let mut m = 0.0;
        let mut cx = Vec3::zeros();
        let mut cv = Vec3::zeros();
        for &i in &model.body_nodes {
            let (i, mi) = (i as usize, model.node_mass[i as usize]);
            cx += self.node_x[i] * mi;
            cv += self.node_v[i] * mi;
            m += mi;
        }
        (cx / m, cv / m)
    }

    /// Rigid-body angular velocity [rad/s] of the body from angular momentum about the centre
    /// of mass and the current inertia tensor: ω = I⁻¹L, free of vibration.
    pub fn angular_velocity(&self, model: &Model) -> Vec3 {
        let (cx, cv) = self.centre_of_mass(model);
        let mut l = Vec3::zeros();
        let mut inertia = Mat3::zeros();
        for &i in &model.body_nodes {
            let (x, v, mi) = (self.node_x[i as usize], self.node_v[i as usize], model.node_mass[i as usize]);
            let r = x - cx;
            l += r.cross(&(v - cv)) * mi;
            inertia += (Mat3::identity() * r.norm_squared() - r * r.transpose()) * mi;
        }
        inertia.try_inverse().map(|i| i * l).unwrap_or_else(Vec3::zeros)
    }
}
