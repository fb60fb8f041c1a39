//! Contact between the ball's outer surface and the strings, in two passes so
//! that no string slips between the ball's nodes, and a third for the felt folded
//! over them:
//!
//! 1. [`capsule`]: ball surface nodes against string capsules (segment ± string
//!    radius), one contact per (ball node, string) at the closest segment;
//! 2. [`face`]: points along the strings (the nodes and `points_per_element − 1`
//!    points between them) against the ball's outer faces (each quad split into
//!    four triangles about its centroid), one contact per point at the closest face;
//! 3. [`felt`]: the ball's outer nodes against the outer faces they are not corners
//!    of, where the felt folds over a string far enough to meet itself (frictionless).
//!
//! The first two have a penalty normal force and Coulomb friction with tangential history
//! (stick and slip, keyed by the contact so it survives from step to step). Each
//! pass's stiffness is a property of what it samples, so neither the ball's mesh,
//! the strings' nor the step changes the contact's compliance (a stiffness from the
//! nodal mass and the step, s·m/Δt², grew as either was refined):
//!
//! - pass 1 samples the ball's surface: a node of share Aᵢ of it takes k = κ_A·Aᵢ,
//!   κ_A per unit area [N/m³] (`ball_string.surface_stiffness`, the plane's κ: the
//!   felt's thin compliant layer, whatever it touches), so the pressure on the ball
//!   for a given penetration does not follow the node density;
//! - pass 2 samples the strings: a point takes k = κ·ℓₑ/points, κ per unit length of
//!   string [N/m²] (`ball_string.stiffness`), ℓₑ its element's rest length;
//! - pass 3 takes pass 1's node springs.
//!
//! The step near the strings stays within the penalty's own,
//! [`BallStringContact::penalty_step`]. This module holds the
//! inputs, the candidate lists (one broad phase for the three passes) and the forces'
//! entry point; docs/notes/2026-12-19-ball-string-contact.md and
//! 2026-12-25-string-contact-penalties.md have the measurements behind these choices.

mod capsule;
mod face;
mod felt;

use crate::contact::broad_phase::{aabb_of, Candidates, Verlet};
use crate::contact::history::{ContactTotals, TangentialHistory};
use crate::contact::surface::Surface;
use crate::element::cable::Cables;
use crate::error::ModelError;
use crate::options::range_of;
use crate::Vec3;
use capsule::Nearest;
use face::{FaceShape, Near as NearTriangle, Point};

/// Ball–string contact as given by the builder.
#[derive(Debug, Clone)]
pub struct BallStringInput {
    /// Nodes of the ball's outer surface.
    pub ball_nodes: Vec<u32>,
    /// Quads of the ball's outer surface (oriented outwards on compile).
    pub ball_faces: Vec<[u32; 4]>,
    /// Coulomb friction coefficient ball–string [-].
    pub friction: f64,
    /// Penalty stiffness per unit length of string κ [N/m²] of pass 2 (range and
    /// default in `options::RANGES`, "ball_string.stiffness").
    pub stiffness: f64,
    /// Penalty stiffness per unit area of the ball's surface κ_A [N/m³] of pass 1
    /// ("ball_string.surface_stiffness").
    pub surface_stiffness: f64,
    /// Contact points per cable element in pass 2 (1 = the nodes only), range and
    /// default in `options::RANGES` ("ball_string.points_per_element").
    pub points_per_element: usize,
}

/// The compiled ball–string contact.
#[derive(Debug, Clone)]
pub struct BallStringContact {
    pub ball_nodes: Vec<u32>,
    /// The ball's outer surface: its quads, oriented outwards, and their neighbours.
    pub surface: Surface,
    pub friction: f64,
    /// Penalty stiffness per unit length of string κ [N/m²] (pass 2).
    pub stiffness_per_length: f64,
    /// Penalty stiffness of each ball node on a string, κ_A·Aᵢ [N/m] (pass 1), by
    /// node index (0 off the ball's surface): Aᵢ its share of the surface.
    pub node_stiffness: Vec<f64>,
    pub points_per_element: usize,
    /// Mean mass of a ball surface node [kg] and of each string's nodes [kg].
    pub ball_node_mass: f64,
    pub string_mass: Vec<f64>,
    /// Mean element rest length of each string [m].
    pub string_length: Vec<f64>,
    /// Candidate-list skin [m].
    pub skin: f64,
    /// Deepest penetration still treated as contact in passes 2 and 3 [m].
    pub depth_limit: f64,
    /// Depth [m] past which a contact that ends was dropped, not opened: a quarter
    /// of the thickest string's radius, more than a step's approach.
    pub dropped_depth: f64,
}

impl BallStringContact {
    pub fn new(input: BallStringInput, cables: &Cables, node_x: &[Vec3], node_mass: &[f64]) -> Result<Self, ModelError> {
        let n = node_x.len();
        crate::options::range_of("ball_string.friction").check_as("ball_string friction", input.friction)?;
        crate::options::range_of("ball_string.stiffness").check_as("ball_string stiffness", input.stiffness)?;
        crate::options::range_of("ball_string.surface_stiffness").check_as("ball_string surface_stiffness", input.surface_stiffness)?;
        range_of("ball_string.points_per_element").check_as("ball_string points_per_element", input.points_per_element as f64)?;
        if input.ball_nodes.is_empty() || input.ball_faces.is_empty() {
            return Err(ModelError("ball_string needs ball_nodes and ball_faces of the ball's outer surface".into()));
        }
        if let Some(&bad) = input.ball_nodes.iter().chain(input.ball_faces.iter().flatten()).find(|&&i| i as usize >= n) {
            return Err(ModelError(format!("ball_string names node {bad}, but there are {n} nodes")));
        }
        let centre = input.ball_nodes.iter().map(|&i| node_x[i as usize]).sum::<Vec3>() / input.ball_nodes.len() as f64;
        let ball_faces = input
            .ball_faces
            .iter()
            .map(|&q| {
                let p = q.map(|i| node_x[i as usize]);
                let outward = (p[2] - p[0]).cross(&(p[3] - p[1])).dot(&((p[0] + p[1] + p[2] + p[3]) * 0.25 - centre));
                if outward < 0.0 {
                    [q[0], q[3], q[2], q[1]]
                } else {
                    q
                }
            })
            .collect();
        let surface = Surface::new(ball_faces, n)?;
        let node_stiffness = surface.node_areas(node_x, input.surface_stiffness);
        if let Some(&bad) = input.ball_nodes.iter().find(|&&i| !(node_stiffness[i as usize] > 0.0)) {
            return Err(ModelError(format!("ball_string node {bad} is a corner of no ball face (its share of the surface sets its stiffness)")));
        }
        let ball_node_mass = input.ball_nodes.iter().map(|&i| node_mass[i as usize]).sum::<f64>() / input.ball_nodes.len() as f64;
        let diameter = cables.strings.iter().map(|s| s.diameter).fold(0.0, f64::max);
        Ok(Self {
            ball_nodes: input.ball_nodes,
            surface,
            friction: input.friction,
            stiffness_per_length: input.stiffness,
            node_stiffness,
            points_per_element: input.points_per_element,
            ball_node_mass,
            string_mass: cables.string_node_mass(node_mass),
            string_length: cables.string_element_length(),
            skin: 2e-3_f64.max(2.0 * diameter),
            depth_limit: 4e-3,
            dropped_depth: 0.125 * diameter,
        })
    }

    /// The penalty's own step [s]: the least over the strings of √(s₀·m/k), m the
    /// lighter of the string's and the mean ball surface node, k the stiffer of a
    /// string element's pass-2 springs together, κ·ℓ (ℓ the string's mean element
    /// length), and the stiffest ball node's, s₀ = 0.1: the step at which a spring
    /// has ω·Δt = √s₀, the margin the mass-based penalty k = s₀·m/Δt² had. The
    /// longest elements (up to about 1.25 ℓ, κ·ℓₑ in pass 2) then run at ω·Δt ≤ 0.36,
    /// still far inside the bound of 2. The step near the strings stays within
    /// `contact_step_ratio` of it.
    pub fn penalty_step(&self) -> f64 {
        const MARGIN: f64 = 0.1;
        let node = self.node_stiffness.iter().copied().fold(0.0, f64::max);
        (0..self.string_mass.len())
            .map(|s| (MARGIN * self.string_mass[s].min(self.ball_node_mass) / (self.stiffness_per_length * self.string_length[s]).max(node)).sqrt())
            .fold(f64::INFINITY, f64::min)
    }
}

/// How often each of the contact's rules decided a contact instead of the penalty
/// alone, in contact evaluations (a node or point, a step) [-]: the audit of what the
/// formulation leaves to rules (docs/stringbed.md, "The contact's rules").
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct RuleEvents {
    /// Pass 1: a push on a ball node dropped, more than half of it out of the ball
    /// (the node lies behind the string).
    pub behind_string: u64,
    /// Pass 1: a node past the string's axis pushed back the way it came (its side
    /// from its history).
    pub past_axis: u64,
    /// Pass 2: a string point pushed from inside the ball's surface, where the felt
    /// folds over the string (its side from its history, or near the surface from
    /// the surface's own test).
    pub felt_folded: u64,
    /// Pass 2: a new contact not opened, the point deeper than half the string's
    /// radius or inside the ball.
    pub refused_open: u64,
    /// Pass 2: a contact dropped, deeper than the depth limit.
    pub past_depth: u64,
}

impl RuleEvents {
    /// All the events [-].
    pub fn total(&self) -> u64 {
        self.behind_string + self.past_axis + self.felt_folded + self.refused_open + self.past_depth
    }

    /// The events since `start` [-].
    pub fn since(&self, start: &RuleEvents) -> RuleEvents {
        RuleEvents {
            behind_string: self.behind_string - start.behind_string,
            past_axis: self.past_axis - start.past_axis,
            felt_folded: self.felt_folded - start.felt_folded,
            refused_open: self.refused_open - start.refused_open,
            past_depth: self.past_depth - start.past_depth,
        }
    }
}

/// Candidates, histories and stiffness of the ball–string contact.
#[derive(Debug, Clone)]
pub struct BallStringState {
    /// The penalty's own step [s] (`BallStringContact::penalty_step`).
    pub dt_ref: f64,
    pub node_candidates: Candidates,
    pub point_candidates: Candidates,
    pub verlet: Verlet,
    pub node_history: TangentialHistory,
    pub point_history: TangentialHistory,
    /// Friction energy dissipated so far [J].
    pub dissipated: f64,
    /// Energy stored in the contacts that a rule dropped while pressed (not
    /// opened), so far [J] (`TangentialHistory::commit`): a measure of what the
    /// contact's rules release at once.
    pub released: f64,
    /// Penalty energy of the contacts that opened already pressed deeper than
    /// `BallStringContact::dropped_depth`, so far [J]: energy no work stored.
    pub opened: f64,
    /// The rules' decisions so far (`RuleEvents`).
    pub rules: RuleEvents,
    /// Felt self-contact (pass 3): (ball node, face) candidates; the keys (node,
    /// 4·face + triangle) in front of their triangle and (node, face) of the pushes, at
    /// the last evaluation (ascending); the pushes so far, in node evaluations (a node,
    /// a step) [-].
    pub felt_candidates: Candidates,
    pub felt_front: Vec<u64>,
    pub felt_pressed: Vec<u64>,
    pub felt_contacts: u64,
    /// Built with the candidates, as `point_faces` and `point_slots` are: the faces
    /// `felt_candidates` names and each pair's slot among them.
    pub felt_faces: Vec<u32>,
    pub felt_slots: Vec<u32>,
    felt_planes: Vec<felt::FacePlane>,
    /// Built with the candidates: the faces that `point_candidates` names (ascending),
    /// the slot in that list of each pair's face, and the bounds of each element's
    /// run of pairs; a step then shapes each face once, not once per pair.
    pub point_faces: Vec<u32>,
    pub point_slots: Vec<u32>,
    pub point_runs: Vec<(u32, u32)>,
    /// Per-step scratch, kept to spare the allocations.
    face_shapes: Vec<FaceShape>,
    near: Vec<Nearest>,
    points: Vec<Point>,
    triangles: Vec<NearTriangle>,
}

impl BallStringState {
    pub fn new(bs: &BallStringContact) -> Self {
        Self {
            dt_ref: bs.penalty_step(),
            node_candidates: Candidates::with_capacity(4 * bs.ball_nodes.len()),
            point_candidates: Candidates::with_capacity(4 * bs.surface.faces.len()),
            verlet: Verlet::default(),
            node_history: TangentialHistory::default(),
            point_history: TangentialHistory::default(),
            dissipated: 0.0,
            released: 0.0,
            opened: 0.0,
            rules: RuleEvents::default(),
            felt_candidates: Candidates::with_capacity(16 * bs.ball_nodes.len()),
            felt_front: Vec::new(),
            felt_pressed: Vec::new(),
            felt_contacts: 0,
            felt_faces: Vec::new(),
            felt_slots: Vec::new(),
            felt_planes: Vec::new(),
            point_faces: Vec::new(),
            point_slots: Vec::new(),
            point_runs: Vec::new(),
            face_shapes: Vec::new(),
            near: Vec::new(),
            points: Vec::new(),
            triangles: Vec::new(),
        }
    }
}

impl BallStringState {
    /// Whether any ball node or string point is within the candidate skin of the
    /// other side: contact is closed or can close within a few steps.
    pub fn near(&self) -> bool {
        !self.node_candidates.pairs.is_empty() || !self.point_candidates.pairs.is_empty() || !self.felt_pressed.is_empty()
    }
}

fn watched<'a>(cables: &'a Cables, bs: &'a BallStringContact) -> impl Iterator<Item = usize> + 'a {
    bs.ball_nodes.iter().map(|&i| i as usize).chain(cables.cable_nodes.iter().flat_map(|n| [n[0] as usize, n[1] as usize]))
}

pub(super) fn rebuild(cables: &Cables, bs: &BallStringContact, st: &mut BallStringState, x: &[Vec3]) {
    let half = 0.5 * bs.skin;
    let segments: Vec<_> = (0..cables.element_count())
        .map(|e| {
            let [i, j] = cables.cable_nodes[e];
            aabb_of(&[x[i as usize], x[j as usize]], cables.radius(e) + half)
        })
        .collect();
    let nodes: Vec<_> = bs.ball_nodes.iter().map(|&i| aabb_of(&[x[i as usize]], half)).collect();
    let faces: Vec<_> = bs.surface.faces.iter().map(|q| aabb_of(&q.map(|i| x[i as usize]), half)).collect();
    st.node_candidates.search(&segments, &nodes, |_, _| true);
    st.point_candidates.search(&faces, &segments, |_, _| true);
    st.felt_candidates.search(&faces, &nodes, |q, f| !felt::is_corner(bs, f as usize, bs.ball_nodes[q as usize]));
    st.verlet.built(x, watched(cables, bs));
    let mut slot = vec![u32::MAX; bs.surface.faces.len()];
    named_faces(&st.point_candidates.pairs, &mut slot, &mut st.point_faces, &mut st.point_slots);
    named_faces(&st.felt_candidates.pairs, &mut slot, &mut st.felt_faces, &mut st.felt_slots);
    let pairs = &st.point_candidates.pairs;
    st.point_runs.clear();
    let mut start = 0;
    while start < pairs.len() {
        let e = pairs[start][0];
        let end = start + pairs[start..].iter().take_while(|p| p[0] == e).count();
        st.point_runs.push((start as u32, end as u32));
        start = end;
    }
}

/// The faces that the (query, face) `pairs` name, ascending, into `faces`, and each
/// pair's slot in that list into `slots`; `slot` is scratch, one per face of the ball,
/// left as it was found (all `u32::MAX`). A step then shapes each face once, not once
/// per pair.
fn named_faces(pairs: &[[u32; 2]], slot: &mut [u32], faces: &mut Vec<u32>, slots: &mut Vec<u32>) {
    faces.clear();
    faces.extend(pairs.iter().map(|p| p[1]));
    faces.sort_unstable();
    faces.dedup();
    for (k, &f) in faces.iter().enumerate() {
        slot[f as usize] = k as u32;
    }
    slots.clear();
    slots.extend(pairs.iter().map(|p| slot[p[1] as usize]));
    faces.iter().for_each(|&f| slot[f as usize] = u32::MAX);
}

/// Ball–string contact forces [N] into `force` at positions `x` [m], with the
/// displacement of the last step `dx` [m] for friction.
pub fn ball_string_forces(
    cables: &Cables,
    bs: &BallStringContact,
    st: &mut BallStringState,
    x: &[Vec3],
    dx: &[Vec3],
    force: &mut [Vec3],
) -> ContactTotals {
    if st.verlet.stale(x, watched(cables, bs), bs.skin) {
        rebuild(cables, bs, st, x);
    }
    let t = capsule::capsule_forces(cables, bs, st, x, dx, force, ContactTotals::default());
    let t = face::face_forces(cables, bs, st, x, dx, force, t);
    felt::felt_forces(bs, st, x, force, t)
}
