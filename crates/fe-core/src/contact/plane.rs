//! A rigid plane against a set of nodes: penalty normal force, Coulomb friction
//! with tangential history.
//!
//! The penalty stiffness of node i is kᵢ = κ·Aᵢ: κ the contact's stiffness per unit
//! area [N/m³] and Aᵢ the node's share of the touching surface [m²], both from the
//! builder. A pressure p presses the surface in by p/κ whatever the mesh or the
//! step, so the contact's compliance is a property of the model, not of its
//! discretisation (a stiffness from the nodal mass and the step, s·m/Δt², grows as
//! the mesh is refined). The run's step stays within [`PlaneContact::stable_step`].
//! An optional compliant layer (contact::layer) takes over the normal force; the
//! friction keeps the penalty spring.

use crate::contact::friction::coulomb;
use crate::contact::layer::{Layer, LayerInput};
use crate::error::ModelError;
use crate::Vec3;

/// A plane contact as given by the builder.
#[derive(Debug, Clone)]
pub struct PlaneInput {
    /// Nodes that may touch the plane.
    pub nodes: Vec<u32>,
    /// A point of the plane [m].
    pub origin: Vec3,
    /// Plane normal, pointing to the side the nodes are on (normalised on compile).
    pub normal: Vec3,
    /// Coulomb friction coefficient [-].
    pub friction: f64,
    /// Penalty stiffness per unit area κ [N/m³] (range and default in
    /// `options::RANGES`, "plane.stiffness").
    pub stiffness: f64,
    /// Each node's share of the touching surface [m²], one per node, > 0.
    pub node_area: Vec<f64>,
    /// A compliant layer on the plane (None: rigid).
    pub layer: Option<LayerInput>,
}

impl PlaneInput {
    /// Origin where the builder gives none: the model origin [m].
    pub const DEFAULT_ORIGIN: [f64; 3] = [0.0, 0.0, 0.0];
    /// Normal where the builder gives none: +z, the plate below the ball.
    pub const DEFAULT_NORMAL: [f64; 3] = [0.0, 0.0, 1.0];
}

/// The compiled plane contact.
#[derive(Debug, Clone)]
pub struct PlaneContact {
    pub nodes: Vec<u32>,
    pub origin: Vec3,
    pub normal: Vec3,
    pub friction: f64,
    /// Penalty stiffness per unit area κ [N/m³].
    pub stiffness_per_area: f64,
    /// Each node's share of the touching surface [m²].
    pub node_area: Vec<f64>,
    /// Penalty stiffness κ·Aᵢ [N/m] of each node.
    pub stiffness: Vec<f64>,
    pub layer: Option<Layer>,
    /// Factor on the normal force of a node moving out of the plane: 1, a
    /// conservative contact; the tests set it to break the contact on purpose.
    #[cfg(test)]
    pub release_scale: f64,
}

impl PlaneContact {
    pub fn new(p: PlaneInput, node_count: usize) -> Result<Self, ModelError> {
        if let Some(&bad) = p.nodes.iter().find(|&&i| i as usize >= node_count) {
            return Err(ModelError(format!("plane contact names node {bad}, but there are {node_count} nodes")));
        }
        crate::options::range_of("plane.friction").check_as("friction", p.friction)?;
        crate::options::range_of("plane.stiffness").check_as("contact stiffness", p.stiffness)?;
        if p.node_area.len() != p.nodes.len() {
            return Err(ModelError(format!("plane contact node_area has {} entries, the plane {} nodes", p.node_area.len(), p.nodes.len())));
        }
        if let Some(a) = p.node_area.iter().find(|a| !(**a > 0.0 && a.is_finite())) {
            return Err(ModelError(format!("plane contact node_area {a}: allowed (0, inf) m^2")));
        }
        let len = p.normal.norm();
        if !(len > 0.0 && len.is_finite()) {
            return Err(ModelError("plane normal must be a finite non-zero vector".into()));
        }
        let layer = p.layer.map(Layer::new).transpose()?;
        let stiffness = p.node_area.iter().map(|a| p.stiffness * a).collect();
        Ok(Self {
            nodes: p.nodes,
            origin: p.origin,
            normal: p.normal / len,
            friction: p.friction,
            stiffness_per_area: p.stiffness,
            node_area: p.node_area,
            stiffness,
            layer,
            #[cfg(test)]
            release_scale: 1.0,
        })
    }

    /// Longest step [s] the penalty springs allow on nodes of mass `node_mass` [kg]:
    /// ½·min √(mᵢ/kᵢ): ω·Δt ≤ ½, a quarter of the central-difference limit 2, the
    /// margin a spring of a quarter of m/Δt² had.
    pub fn stable_step(&self, node_mass: &[f64]) -> f64 {
        self.nodes.iter().zip(&self.stiffness).map(|(&i, k)| 0.5 * (node_mass[i as usize] / k).sqrt()).fold(f64::INFINITY, f64::min)
    }
}

/// Per-node contact state of a plane contact.
#[derive(Debug, Clone, Default)]
pub struct PlaneState {
    /// Tangential spring extension [m] of each contact node.
    pub history: Vec<Vec3>,
    /// Friction energy dissipated so far [J].
    pub dissipated: f64,
}

/// Totals of one contact pass.
#[derive(Debug, Clone, Copy, Default)]
pub struct PlaneTotals {
    /// Normal force on the plane [N] (≥ 0).
    pub normal_force: f64,
    /// Friction force the plane exerts on the nodes [N].
    pub tangential_force: Vec3,
    /// Penalty energy ½kg² [J].
    pub penalty_energy: f64,
    /// Elastic energy in the tangential springs [J].
    pub stick_energy: f64,
    /// Number of nodes in contact.
    pub nodes_in_contact: usize,
}

impl PlaneState {
    pub fn new(plane: &PlaneContact) -> Self {
        Self { history: vec![Vec3::zeros(); plane.nodes.len()], dissipated: 0.0 }
    }
}

/// Contact forces [N] into `normal` and `friction`, for positions `x`, velocities `v`
/// [m/s] (the layer's dampers) and the displacement of the last step `dx` [m].
#[allow(clippy::too_many_arguments)]
pub fn plane_forces(
    plane: &PlaneContact,
    st: &mut PlaneState,
    x: &[Vec3],
    v: &[Vec3],
    dx: &[Vec3],
    normal: &mut [Vec3],
    friction: &mut [Vec3],
) -> PlaneTotals {
    let n = plane.normal;
    let mut t = PlaneTotals::default();
    for (c, &i) in plane.nodes.iter().enumerate() {
        let i = i as usize;
        let gap = (x[i] - plane.origin).dot(&n);
        if gap >= 0.0 {
            st.history[c] = Vec3::zeros();
            continue;
        }
        let k = plane.stiffness[c];
        let d = dx[i];
        #[allow(unused_mut)]
        let (mut fn_mag, stored) = match &plane.layer {
            None => (-k * gap, 0.5 * k * gap * gap),
            Some(layer) => {
                let f = layer.force(plane.node_area[c], k, -gap, -v[i].dot(&n));
                // the damper's work over the step is dissipated
                st.dissipated += f.damping * -d.dot(&n);
                (f.normal, f.elastic_energy)
            }
        };
        #[cfg(test)]
        if d.dot(&n) > 0.0 {
            fn_mag *= plane.release_scale;
        }
        normal[i] += n * fn_mag;
        let slip = d - n * d.dot(&n);
        // keep the history in the tangent plane as the node moves
        let h = st.history[c];
        st.history[c] = h - n * h.dot(&n);
        let (ft, dissipated) = coulomb(&mut st.history[c], slip, fn_mag, k, plane.friction);
        friction[i] += ft;
        st.dissipated += dissipated;
        t.normal_force += fn_mag;
        t.tangential_force += ft;
        t.penalty_energy += stored;
        t.stick_energy += 0.5 * k * st.history[c].norm_squared();
        t.nodes_in_contact += 1;
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    fn input(friction: f64, stiffness: f64, node_area: Vec<f64>) -> PlaneInput {
        PlaneInput { nodes: vec![0], origin: Vec3::zeros(), normal: Vec3::z(), friction, stiffness, node_area, layer: None }
    }

    #[test]
    fn checks_read_the_ranges_table() {
        assert!(PlaneContact::new(input(2.0, 1e12, vec![1e-5]), 1).is_ok());
        let e = PlaneContact::new(input(0.5, 2e12, vec![1e-5]), 1).err().expect("stiffness above the table's bound");
        assert_eq!(e.0, "contact stiffness = 2000000000000: allowed (0, 1000000000000] N/m^3");
        let e = PlaneContact::new(input(f64::NAN, 1e9, vec![1e-5]), 1).err().expect("NaN friction");
        assert_eq!(e.0, "friction = NaN: allowed [0, 2] (dimensionless)");
        let e = PlaneContact::new(input(0.5, 1e9, vec![1e-5, 1e-5]), 1).err().expect("one area per node");
        assert_eq!(e.0, "plane contact node_area has 2 entries, the plane 1 nodes");
        let e = PlaneContact::new(input(0.5, 1e9, vec![0.0]), 1).err().expect("a node that carries no area");
        assert_eq!(e.0, "plane contact node_area 0: allowed (0, inf) m^2");
        let r = crate::options::range_of("plane.stiffness");
        assert!(r.contains(r.default.unwrap()));
    }

    /// A node of area A pressed by a pressure p sinks p/κ, whatever its area: the
    /// compliance is the contact's, not the mesh's; and the step limit gives ω·Δt = ½.
    #[test]
    fn penetration_under_a_pressure_does_not_depend_on_the_node_area() {
        let kappa = crate::options::default_of("plane.stiffness");
        let pressure = 2e5;
        for area in [1e-6, 1e-5, 4e-5] {
            let plane = PlaneContact::new(input(0.0, kappa, vec![area]), 1).expect("plane");
            let mut st = PlaneState::new(&plane);
            let depth = pressure / kappa;
            let x = [Vec3::new(0.0, 0.0, -depth)];
            let (mut normal, mut friction) = ([Vec3::zeros()], [Vec3::zeros()]);
            let t = plane_forces(&plane, &mut st, &x, &[Vec3::zeros()], &[Vec3::zeros()], &mut normal, &mut friction);
            assert!((t.normal_force / area / pressure - 1.0).abs() < 1e-12, "area {area}: {} Pa", t.normal_force / area);
            let mass = 0.6 * area;
            let omega = (plane.stiffness[0] / mass).sqrt();
            assert!((plane.stable_step(&[mass]) * omega - 0.5).abs() < 1e-12);
        }
    }
}
