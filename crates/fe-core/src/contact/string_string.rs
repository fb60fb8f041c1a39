//! Contact where mains cross crosses: each (main, cross) pair of strings touches
//! at one crossing, found as the closest pair of their segments, with a penalty
//! normal force on the overlap of the two round sections and Coulomb friction
//! with tangential history (so mains slide on crosses and snap back).
//!
//! The penalty stiffness k = s·min(m_main, m_cross)/Δt_c², with m the mean nodal
//! mass of each string and Δt_c the strings' own stable step, belongs to the
//! strings and not to whatever else is in the model, so a bed settled alone
//! stays in equilibrium when a ball is added. The normal is kept on the side it
//! had last step, so a crossing pressed through never flips.

use crate::contact::broad_phase::{aabb_of, Candidates, Verlet};
use crate::contact::closest::segment_segment;
use crate::contact::friction::coulomb;
use crate::contact::history::{carried_spring, key, ContactTotals, Remembered, TangentialHistory};
use crate::element::cable::{Cables, StringFamily};
use crate::error::ModelError;
use crate::Vec3;
use rayon::prelude::*;

/// String–string contact as given by the builder.
#[derive(Debug, Clone, Copy)]
pub struct StringContactInput {
    /// Coulomb friction coefficient between strings [-].
    pub friction: f64,
    /// Penalty scale s [-], 0 < s ≤ 0.25.
    pub penalty_scale: f64,
}

/// The compiled string–string contact.
#[derive(Debug, Clone)]
pub struct StringContact {
    pub friction: f64,
    pub penalty_scale: f64,
    /// Elements of the mains and of the crosses.
    pub main_elements: Vec<u32>,
    pub cross_elements: Vec<u32>,
    /// Mean nodal mass of each string [kg].
    pub string_mass: Vec<f64>,
    /// Stable step of the unstretched strings [s].
    pub dt_strings: f64,
    /// Candidate-list skin [m].
    pub skin: f64,
}

impl StringContact {
    pub fn new(input: StringContactInput, cables: &Cables, node_mass: &[f64]) -> Result<Self, ModelError> {
        if !(input.friction >= 0.0 && input.friction <= 2.0) {
            return Err(ModelError(format!("string_string friction = {}: allowed 0..2 (dimensionless)", input.friction)));
        }
        if !(input.penalty_scale > 0.0 && input.penalty_scale <= 0.25) {
            return Err(ModelError(format!("string_string penalty_scale = {}: allowed (0, 0.25] (dimensionless)", input.penalty_scale)));
        }
        let of = |fam| {
            (0..cables.element_count() as u32).filter(|&e| cables.strings[cables.cable_string[e as usize] as usize].family == fam).collect::<Vec<_>>()
        };
        let string_mass = cables.string_node_mass(node_mass);
        let diameter = cables.strings.iter().map(|s| s.diameter).fold(0.0, f64::max);
        Ok(Self {
            friction: input.friction,
            penalty_scale: input.penalty_scale,
            main_elements: of(StringFamily::Main),
            cross_elements: of(StringFamily::Cross),
            string_mass,
            dt_strings: cables.rest_step(),
            skin: 2.0 * diameter,
        })
    }

    /// Penalty stiffness [N/m] between strings `a` and `b`.
    pub fn stiffness(&self, a: usize, b: usize) -> f64 {
        self.penalty_scale * self.string_mass[a].min(self.string_mass[b]) / (self.dt_strings * self.dt_strings)
    }
}

/// Candidates and histories of the string–string contact.
#[derive(Debug, Clone)]
pub struct StringContactState {
    pub candidates: Candidates,
    pub verlet: Verlet,
    pub history: TangentialHistory,
    /// Friction energy dissipated so far [J].
    pub dissipated: f64,
    /// Candidate indices grouped by (main, cross) pair of strings, in key order and
    /// by element within a group; `group_start` bounds each group. Built with the
    /// candidates, so a step picks each pair's closest segments without a sort.
    pub group_candidates: Vec<u32>,
    pub group_start: Vec<u32>,
}

impl StringContactState {
    pub fn new(sc: &StringContact) -> Self {
        Self {
            candidates: Candidates::with_capacity(8 * sc.main_elements.len().max(1)),
            verlet: Verlet::default(),
            history: TangentialHistory::default(),
            dissipated: 0.0,
            group_candidates: Vec::new(),
            group_start: Vec::new(),
        }
    }
}

fn rebuild(cables: &Cables, sc: &StringContact, st: &mut StringContactState, x: &[Vec3]) {
    let boxes = |elements: &[u32]| {
        elements
            .iter()
            .map(|&e| {
                let [i, j] = cables.cable_nodes[e as usize];
                aabb_of(&[x[i as usize], x[j as usize]], cables.radius(e as usize) + 0.5 * sc.skin)
            })
            .collect::<Vec<_>>()
    };
    st.candidates.search(&boxes(&sc.cross_elements), &boxes(&sc.main_elements), |_, _| true);
    st.verlet.built(x, cable_nodes(cables));
    let pairs = &st.candidates.pairs;
    let elements = |c: u32| {
        let [q, p] = pairs[c as usize];
        (sc.main_elements[q as usize] as usize, sc.cross_elements[p as usize] as usize)
    };
    let pair_key = |c: u32| {
        let (m, x) = elements(c);
        key(cables.cable_string[m], cables.cable_string[x])
    };
    let mut order: Vec<u32> = (0..pairs.len() as u32).collect();
    order.sort_unstable_by_key(|&c| (pair_key(c), elements(c)));
    st.group_start.clear();
    for (i, &c) in order.iter().enumerate() {
        if i == 0 || pair_key(c) != pair_key(order[i - 1]) {
            st.group_start.push(i as u32);
        }
    }
    st.group_start.push(order.len() as u32);
    st.group_candidates = order;
}

fn cable_nodes(cables: &Cables) -> impl Iterator<Item = usize> + '_ {
    cables.cable_nodes.iter().flat_map(|n| [n[0] as usize, n[1] as usize])
}

/// One crossing: the closest segments of a (main, cross) pair of strings.
#[derive(Clone, Copy)]
struct Crossing {
    key: u64,
    distance: f64,
    main: usize,
    cross: usize,
    s: f64,
    t: f64,
}

/// Fewest crossings evaluated in parallel: a string-bed has a few hundred, a
/// test fixture a handful.
const PARALLEL_CROSSINGS: usize = 64;

/// A closed crossing: its nodes (main i0, i1, cross j0, j1), the force on the
/// main [N] at (s, t) along the two elements, and what it adds to the totals.
struct Closed {
    nodes: [usize; 4],
    s: f64,
    t: f64,
    force: Vec3,
    remembered: Remembered,
    dissipated: f64,
    penalty_energy: f64,
    stick_energy: f64,
}

/// The contact at crossing `c`, or None when the two strings are apart.
fn closed(cables: &Cables, sc: &StringContact, x: &[Vec3], dx: &[Vec3], history: &TangentialHistory, c: Crossing) -> Option<Closed> {
    let [i0, i1] = cables.cable_nodes[c.main].map(|i| i as usize);
    let [j0, j1] = cables.cable_nodes[c.cross].map(|i| i as usize);
    let p = x[i0] * (1.0 - c.s) + x[i1] * c.s;
    let q = x[j0] * (1.0 - c.t) + x[j1] * c.t;
    let reach = cables.radius(c.main) + cables.radius(c.cross);
    let d = p - q;
    let old = history.get(c.key);
    // the normal of two round strings crossing is perpendicular to both their
    // (smoothed) tangents; it keeps the side it had last step
    let mut n = cables.tangent(x, c.main, c.s).cross(&cables.tangent(x, c.cross, c.t));
    let len = n.norm();
    n = if len > 1e-9 {
        n / len
    } else if d.norm() > 0.0 {
        d / d.norm()
    } else {
        old.map_or(Vec3::z(), |r| r.normal)
    };
    let reference = old.map_or(d, |r| r.normal);
    if n.dot(&reference) < 0.0 {
        n = -n;
    }
    let gap = d.dot(&n) - reach;
    if gap >= 0.0 {
        return None;
    }
    let k = sc.stiffness(cables.cable_string[c.main] as usize, cables.cable_string[c.cross] as usize);
    let fn_mag = -k * gap;
    let rel = dx[i0] * (1.0 - c.s) + dx[i1] * c.s - dx[j0] * (1.0 - c.t) - dx[j1] * c.t;
    let slip = rel - n * rel.dot(&n);
    let mut spring = carried_spring(old, n);
    let (ft, dissipated) = coulomb(&mut spring, slip, fn_mag, k, sc.friction);
    Some(Closed {
        nodes: [i0, i1, j0, j1],
        s: c.s,
        t: c.t,
        force: n * fn_mag + ft,
        remembered: Remembered { key: c.key, spring, normal: n },
        dissipated,
        penalty_energy: 0.5 * k * gap * gap,
        stick_energy: 0.5 * k * spring.norm_squared(),
    })
}

/// String–string contact forces [N] into `force` at positions `x` [m], with the
/// displacement of the last step `dx` [m] for friction.
pub fn string_string_forces(
    cables: &Cables,
    sc: &StringContact,
    st: &mut StringContactState,
    x: &[Vec3],
    dx: &[Vec3],
    force: &mut [Vec3],
) -> ContactTotals {
    if st.verlet.stale(x, cable_nodes(cables), sc.skin) {
        rebuild(cables, sc, st, x);
    }
    // the closest segments of each pair of strings: the least (distance, main,
    // cross) of its group, the pair that a sort of every candidate by (key,
    // distance, main, cross) and a dedup by key would keep, without the sort
    let candidate = |c: u32| {
        let [q, p] = st.candidates.pairs[c as usize];
        let (m, c) = (sc.main_elements[q as usize] as usize, sc.cross_elements[p as usize] as usize);
        let [a0, a1] = cables.cable_nodes[m].map(|i| x[i as usize]);
        let [b0, b1] = cables.cable_nodes[c].map(|i| x[i as usize]);
        let (s, t) = segment_segment(a0, a1, b0, b1);
        let d = (a0 + (a1 - a0) * s - b0 - (b1 - b0) * t).norm();
        Crossing { key: key(cables.cable_string[m], cables.cable_string[c]), distance: d, main: m, cross: c, s, t }
    };
    let (groups, members, history) = (&st.group_start, &st.group_candidates, &st.history);
    let closest = |g: &[u32]| {
        let members = &members[g[0] as usize..g[1] as usize];
        let mut best = candidate(members[0]);
        for &c in &members[1..] {
            let next = candidate(c);
            // members come by (main, cross), so a tie in distance keeps the first
            if next.distance.total_cmp(&best.distance).is_lt() {
                best = next;
            }
        }
        best
    };
    // Each crossing's force depends only on the positions and on its own history,
    // so the crossings are evaluated in parallel; the forces are added and the
    // histories and totals kept in crossing order afterwards, the same operations
    // in the same order whatever the thread count.
    let evaluate = |g: &[u32]| closed(cables, sc, x, dx, history, closest(g));
    let closed: Vec<Option<Closed>> =
        if groups.len() > PARALLEL_CROSSINGS { groups.par_windows(2).map(evaluate).collect() } else { groups.windows(2).map(evaluate).collect() };

    let mut t = ContactTotals::default();
    for c in closed.into_iter().flatten() {
        force[c.nodes[0]] += c.force * (1.0 - c.s);
        force[c.nodes[1]] += c.force * c.s;
        force[c.nodes[2]] -= c.force * (1.0 - c.t);
        force[c.nodes[3]] -= c.force * c.t;
        st.history.put(c.remembered);
        st.dissipated += c.dissipated;
        t.dissipated += c.dissipated;
        t.penalty_energy += c.penalty_energy;
        t.stick_energy += c.stick_energy;
        t.active += 1;
    }
    st.history.commit();
    t
}
