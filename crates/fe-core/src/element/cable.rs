//! Tension-only cable (truss) elements: the strings of the string-bed.
//!
//! Each element joins two nodes and has a stress-free length L₀; its axial force
//! is N = EA·max(l/L₀ − 1, 0), so a string is pretensioned by giving it a rest
//! length shorter than its strung length, and it goes slack instead of pushing.
//! Lumped mass ρAL₀/2 per end. The stable step of a lumped two-node truss is
//! L₀/c with c = √(E/ρ) (Belytschko, Liu & Moran, §6.3): a taut element is never
//! shorter than L₀, and a slack one carries no stiffness until it is taut again.

use rayon::prelude::*;

use crate::error::ModelError;
use crate::mesh::incidence::node_incidence;
use crate::Vec3;

mod centre_line;
pub use centre_line::CurvePoint;

/// Whether a string runs along the racket's long axis (main) or across it (cross).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StringFamily {
    Main,
    Cross,
}

/// One string: a chain of cable elements with one material and gauge.
#[derive(Debug, Clone, PartialEq)]
pub struct StringInput {
    pub name: String,
    pub family: StringFamily,
    /// Diameter [m] (sets the area and the contact radius).
    pub diameter: f64,
    /// Mass density [kg/m³].
    pub density: f64,
    /// Young's modulus along the string [Pa].
    pub modulus: f64,
}

impl StringInput {
    /// Cross-section area [m²].
    pub fn area(&self) -> f64 {
        std::f64::consts::PI * 0.25 * self.diameter * self.diameter
    }

    /// Axial wave speed √(E/ρ) [m/s].
    pub fn wave_speed(&self) -> f64 {
        (self.modulus / self.density).sqrt()
    }
}

/// Cable elements as given by the builder.
#[derive(Debug, Clone, Default)]
pub struct CableInput {
    /// The two nodes of each element, ordered along its string.
    pub cable_nodes: Vec<[u32; 2]>,
    /// String index of each element; a string's elements are consecutive.
    pub cable_string: Vec<u32>,
    /// Stress-free length of each element [m].
    pub cable_rest_length: Vec<f64>,
    pub strings: Vec<StringInput>,
}

/// The compiled cables.
#[derive(Debug, Clone)]
pub struct Cables {
    pub cable_nodes: Vec<[u32; 2]>,
    pub cable_string: Vec<u32>,
    /// Stress-free length of each element [m].
    pub cable_rest_length: Vec<f64>,
    pub strings: Vec<StringInput>,
    /// First element of each string, and one past the last: `string_start[s]..string_start[s+1]`.
    pub string_start: Vec<usize>,
    /// For node n, `node_cable[node_cable_start[n]..node_cable_start[n+1]]` lists
    /// (element · 2 + end) of every cable touching it, ascending.
    pub node_cable_start: Vec<usize>,
    pub node_cable: Vec<u32>,
    /// Stable step [s] of each element on its own: L₀/c, or √2·L₀/c when one of its
    /// nodes is held (fixed, or driven by the frame). Set by `with_held_nodes`.
    pub cable_step: Vec<f64>,
}

/// What the pass reports of one element.
#[derive(Debug, Clone, Copy, Default)]
pub struct CableOutput {
    /// Axial force [N] (≥ 0).
    pub tension: f64,
    /// Stored elastic energy [J].
    pub strain_energy: f64,
    /// Stable step [s].
    pub dt: f64,
}

/// Axial force [N], strain energy [J] and end forces [N] of one element with
/// ends at `a`, `b` [m], stress-free length `rest` [m], stiffness `ea` = EA [N].
#[inline]
pub fn cable_kernel(a: Vec3, b: Vec3, rest: f64, ea: f64) -> (f64, f64, [Vec3; 2]) {
    let d = b - a;
    let l = d.norm();
    let strain = l / rest - 1.0;
    if strain <= 0.0 || l == 0.0 {
        return (0.0, 0.0, [Vec3::zeros(); 2]);
    }
    let tension = ea * strain;
    let e = d / l;
    (tension, 0.5 * ea * rest * strain * strain, [e * tension, -e * tension])
}

impl Cables {
    pub fn new(c: CableInput, node_count: usize) -> Result<Self, ModelError> {
        let m = c.cable_nodes.len();
        if c.cable_string.len() != m || c.cable_rest_length.len() != m {
            return Err(ModelError(format!(
                "cable_string has {} and cable_rest_length {} entries, but cable_nodes has {m}",
                c.cable_string.len(),
                c.cable_rest_length.len()
            )));
        }
        for (i, s) in c.strings.iter().enumerate() {
            let n = &s.name;
            for (field, v, unit) in [("diameter", s.diameter, "m"), ("density", s.density, "kg/m^3"), ("modulus", s.modulus, "Pa")] {
                if !(v.is_finite() && v > 0.0) {
                    return Err(ModelError(format!("string {i} '{n}' {field} = {v}: must be a finite number > 0 {unit}")));
                }
            }
        }
        let mut string_start = vec![0usize; c.strings.len() + 1];
        let mut previous = 0u32;
        for (e, (nodes, &s)) in c.cable_nodes.iter().zip(&c.cable_string).enumerate() {
            if let Some(&bad) = nodes.iter().find(|&&i| i as usize >= node_count) {
                return Err(ModelError(format!("cable_nodes[{e}] names node {bad}, but there are {node_count} nodes")));
            }
            if nodes[0] == nodes[1] {
                return Err(ModelError(format!("cable_nodes[{e}] joins node {} to itself", nodes[0])));
            }
            if s as usize >= c.strings.len() {
                return Err(ModelError(format!("cable_string[{e}] = {s}, but there are {} strings", c.strings.len())));
            }
            if s < previous {
                return Err(ModelError(format!(
                    "cable_string[{e}] = {s} after {previous}: a string's elements must be consecutive, strings ascending"
                )));
            }
            previous = s;
            string_start[s as usize + 1] = e + 1;
            let l0 = c.cable_rest_length[e];
            if !(l0.is_finite() && l0 > 0.0) {
                return Err(ModelError(format!("cable_rest_length[{e}] = {l0}: must be a finite number > 0 m")));
            }
        }
        for s in 0..c.strings.len() {
            string_start[s + 1] = string_start[s + 1].max(string_start[s]);
        }
        let (node_cable_start, node_cable) = node_incidence(&c.cable_nodes, node_count);
        Ok(Self {
            cable_nodes: c.cable_nodes,
            cable_string: c.cable_string,
            cable_rest_length: c.cable_rest_length,
            strings: c.strings,
            string_start,
            node_cable_start,
            node_cable,
            cable_step: Vec::new(),
        }
        .with_held_nodes(&[]))
    }

    /// The cables with each element's step set for the nodes `node_held` (indexed
    /// by node; missing = free) held. An element's lumped mass is half of ρAL₀ at
    /// each end, so alone it rings at ω = 2c/L₀ with both ends free and at √2·c/L₀
    /// with one end held, and no mode of the assembled strings rings faster than the
    /// fastest element (Irons and Treharne's bound, which holds with the held nodes
    /// taken out): a string's end piece at a frame hole need not set the step as if
    /// both its ends were free.
    pub fn with_held_nodes(mut self, node_held: &[bool]) -> Self {
        let held = |i: u32| node_held.get(i as usize).copied().unwrap_or(false);
        self.cable_step = (0..self.element_count())
            .map(|e| {
                let free = self.cable_rest_length[e] / self.strings[self.cable_string[e] as usize].wave_speed();
                match self.cable_nodes[e].map(held) {
                    [true, true] => f64::INFINITY,
                    [true, false] | [false, true] => std::f64::consts::SQRT_2 * free,
                    [false, false] => free,
                }
            })
            .collect();
        self
    }

    pub fn element_count(&self) -> usize {
        self.cable_nodes.len()
    }

    /// Lumped mass ρAL₀/2 of each element end, added into `node_mass` [kg].
    pub fn add_mass(&self, node_mass: &mut [f64]) {
        for (e, nodes) in self.cable_nodes.iter().enumerate() {
            let s = &self.strings[self.cable_string[e] as usize];
            for &i in nodes {
                node_mass[i as usize] += 0.5 * s.density * s.area() * self.cable_rest_length[e];
            }
        }
    }

    /// Mean element rest length of each string [m], one per string.
    pub fn string_element_length(&self) -> Vec<f64> {
        (0..self.strings.len())
            .map(|s| {
                let r = self.string_start[s]..self.string_start[s + 1];
                let n = r.len().max(1) as f64;
                self.cable_rest_length[r].iter().sum::<f64>() / n
            })
            .collect()
    }

    /// Mean nodal mass of each string [kg] (the contacts' penalty mass).
    pub fn string_node_mass(&self, node_mass: &[f64]) -> Vec<f64> {
        (0..self.strings.len())
            .map(|s| {
                let r = self.string_start[s]..self.string_start[s + 1];
                let n = r.len().max(1) as f64;
                r.map(|e| 0.5 * (node_mass[self.cable_nodes[e][0] as usize] + node_mass[self.cable_nodes[e][1] as usize])).sum::<f64>() / n
            })
            .collect()
    }

    /// Contact radius [m] of the string that element `e` belongs to.
    pub fn radius(&self, e: usize) -> f64 {
        0.5 * self.strings[self.cable_string[e] as usize].diameter
    }

    /// Smallest stable step of the unstretched elements [s].
    pub fn rest_step(&self) -> f64 {
        (0..self.element_count())
            .map(|e| self.cable_rest_length[e] / self.strings[self.cable_string[e] as usize].wave_speed())
            .fold(f64::INFINITY, f64::min)
    }
}

/// Per-element scratch, allocated once per run.
#[derive(Debug, Clone, Default)]
pub struct CableBuffers {
    pub cable_force: Vec<[Vec3; 2]>,
    pub cable_out: Vec<CableOutput>,
}

impl CableBuffers {
    pub fn new(cables: Option<&Cables>) -> Self {
        let m = cables.map_or(0, |c| c.element_count());
        Self { cable_force: vec![[Vec3::zeros(); 2]; m], cable_out: vec![CableOutput::default(); m] }
    }
}

/// Fewest elements (and nodes) per parallel task: a string-bed's thousand
/// elements split finer cost more in hand-offs between threads than they save.
const CABLE_CHUNK: usize = 512;

/// Every element (in parallel), gathered into `node_force` [N] per node in a fixed order.
pub fn cable_forces(cables: &Cables, x: &[Vec3], buffers: &mut CableBuffers, node_force: &mut [Vec3]) {
    buffers.cable_force.par_iter_mut().zip(buffers.cable_out.par_iter_mut()).enumerate().with_min_len(CABLE_CHUNK).for_each(|(e, (force, out))| {
        let [i, j] = cables.cable_nodes[e];
        let s = &cables.strings[cables.cable_string[e] as usize];
        let rest = cables.cable_rest_length[e];
        let (a, b) = (x[i as usize], x[j as usize]);
        let (tension, energy, f) = cable_kernel(a, b, rest, s.modulus * s.area());
        *force = f;
        *out = CableOutput { tension, strain_energy: energy, dt: cables.cable_step[e] };
    });
    let cable_force = &buffers.cable_force;
    node_force.par_iter_mut().enumerate().with_min_len(CABLE_CHUNK).for_each(|(n, f)| {
        let mut sum = Vec3::zeros();
        for &entry in &cables.node_cable[cables.node_cable_start[n]..cables.node_cable_start[n + 1]] {
            sum += cable_force[(entry / 2) as usize][(entry % 2) as usize];
        }
        *f = sum;
    });
}

/// Mean tension [N] of each string, from the last pass.
pub fn string_tensions(cables: &Cables, out: &[CableOutput]) -> Vec<f64> {
    (0..cables.strings.len())
        .map(|s| {
            let r = cables.string_start[s]..cables.string_start[s + 1];
            let n = r.len().max(1) as f64;
            out[r].iter().map(|o| o.tension).sum::<f64>() / n
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Mat3, Vec3};

    const EA: f64 = 7.2e9 * 1.3685e-6;

    #[test]
    fn rigid_motion_gives_zero_net_force_and_keeps_the_tension() {
        let (a, b, rest) = (Vec3::new(0.0, 0.0, 0.0), Vec3::new(0.01, 0.002, 0.0), 0.0099);
        let (t0, w0, f0) = cable_kernel(a, b, rest, EA);
        assert!(t0 > 0.0 && w0 > 0.0);
        assert!((f0[0] + f0[1]).norm() < 1e-12 * t0);
        let rot: Mat3 = nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(Vec3::new(0.3, -0.5, 0.8)), 1.1).into();
        let shift = Vec3::new(0.3, -2.0, 0.7);
        let (t1, w1, f1) = cable_kernel(rot * a + shift, rot * b + shift, rest, EA);
        assert!((t1 - t0).abs() < 1e-9 * t0 && (w1 - w0).abs() < 1e-9 * w0);
        assert!((f1[0] - rot * f0[0]).norm() < 1e-9 * t0);
        assert!((f1[0] + f1[1]).norm() < 1e-12 * t0);
    }

    #[test]
    fn slack_cable_carries_nothing_and_force_is_minus_the_energy_gradient() {
        let (t, w, f) = cable_kernel(Vec3::zeros(), Vec3::new(0.009, 0.0, 0.0), 0.01, EA);
        assert!(t == 0.0 && w == 0.0 && f[0].norm() == 0.0);
        let (a, b, rest) = (Vec3::new(0.001, 0.0, 0.0), Vec3::new(0.011, 0.001, -0.0005), 0.0098);
        let (_, _, f) = cable_kernel(a, b, rest, EA);
        let h = 1e-9;
        for k in 0..3 {
            let mut bp = b;
            bp[k] += h;
            let mut bm = b;
            bm[k] -= h;
            let g = (cable_kernel(a, bp, rest, EA).1 - cable_kernel(a, bm, rest, EA).1) / (2.0 * h);
            assert!((f[1][k] + g).abs() < 1e-5 * f[1].norm(), "dir {k}: {} vs {}", f[1][k], -g);
        }
    }

    /// A string of two elements held at both ends: each element's step is √2·L₀/c,
    /// and that is the exact stability limit of central differences on the free
    /// middle node (bounded just below, growing just above). Free, an element keeps L₀/c.
    #[test]
    fn held_end_elements_are_stable_up_to_their_step() {
        let string = StringInput { name: "s".into(), family: StringFamily::Main, diameter: 1.32e-3, density: 1100.0, modulus: 7.2e9 };
        let (length, rest) = (0.008, 0.0079);
        let input = || CableInput {
            cable_nodes: vec![[0, 1], [1, 2]],
            cable_string: vec![0, 0],
            cable_rest_length: vec![rest; 2],
            strings: vec![string.clone()],
        };
        let c = string.wave_speed();
        let free = Cables::new(input(), 3).unwrap();
        assert!(free.cable_step.iter().all(|&dt| (dt - rest / c).abs() < 1e-15));
        let held = Cables::new(input(), 3).unwrap().with_held_nodes(&[true, false, true]);
        let step = std::f64::consts::SQRT_2 * rest / c;
        assert!(held.cable_step.iter().all(|&dt| (dt - step).abs() < 1e-15));
        let mut mass = vec![0.0; 3];
        held.add_mass(&mut mass);
        let growth = |dt: f64| {
            let mut buffers = CableBuffers::new(Some(&held));
            let mut force = vec![Vec3::zeros(); 3];
            let mut x = [Vec3::zeros(), Vec3::new(length + 1e-7, 0.0, 0.0), Vec3::new(2.0 * length, 0.0, 0.0)];
            let (mut v, mut biggest) = (Vec3::zeros(), 0.0f64);
            for _ in 0..4000 {
                cable_forces(&held, &x, &mut buffers, &mut force);
                v += force[1] / mass[1] * dt;
                x[1] += v * dt;
                biggest = biggest.max((x[1].x - length).abs());
            }
            biggest / 1e-7
        };
        assert!(growth(0.99 * step) < 20.0);
        assert!(growth(1.01 * step) > 1e3);
    }
}
