//! Pass 1 of the ball–string contact: ball surface nodes against string capsules
//! (segment ± string radius), one contact per (ball node, string), whose gap is the
//! smooth minimum (`contact::smooth_min`) of the node's distances to the string's
//! segments near it, less the radius: no kink where the closest point passes a
//! node of the string on the inside of its bend.

use super::face::blend_width;
use super::{BallStringContact, BallStringState};
use crate::contact::closest::point_segment;
use crate::contact::history::{key, ContactTotals};
use crate::contact::penalty::contact_force;
use crate::contact::smooth_min::smooth_min;
use crate::element::cable::Cables;
use crate::Vec3;

/// A segment of one string near a ball node: (key, distance [m], node, element,
/// position along it [-]).
pub(super) type Nearest = (u64, f64, usize, usize, f64);

/// Largest outward part [-] of a capsule contact's push on a ball node (the unit
/// normal against the node's direction from the ball's centre) that the pass keeps.
const BEHIND_STRING: f64 = 0.5;

/// Capsule contact forces [N] into `force`, added to the totals `t`.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(super) fn capsule_forces(
    cables: &Cables,
    bs: &BallStringContact,
    st: &mut BallStringState,
    x: &[Vec3],
    dx: &[Vec3],
    force: &mut [Vec3],
    mut t: ContactTotals,
) -> ContactTotals {
    let centre = bs.ball_nodes.iter().map(|&i| x[i as usize]).sum::<Vec3>() / bs.ball_nodes.len() as f64;
    // The pairs are sorted by (node, element) and a string's elements are consecutive,
    // so the candidates of one (node, string) are one run: keep its closest segment
    // (ties: the lower element) without sorting every candidate.
    let mut near = std::mem::take(&mut st.near);
    near.clear();
    // The pairs are sorted by (node, element) and a string's elements are consecutive,
    // so the candidates of one (node, string) are one run, in element order.
    for &[q, e] in &st.node_candidates.pairs {
        let (i, e) = (bs.ball_nodes[q as usize] as usize, e as usize);
        let [a, b] = cables.cable_nodes[e].map(|n| x[n as usize]);
        let s = point_segment(x[i], a, b);
        near.push((key(i as u32, cables.cable_string[e]), (x[i] - a - (b - a) * s).norm(), i, e, s));
    }
    // visit the runs in key order (stable: each keeps its element order)
    near.sort_by_key(|c| c.0);
    let (mut distances, mut shares, mut directions) = (Vec::new(), Vec::new(), Vec::new());
    let mut start = 0;
    while start < near.len() {
        let end = start + near[start..].iter().take_while(|c| c.0 == near[start].0).count();
        let run = &near[start..end];
        start = end;
        let (k_id, i) = (run[0].0, run[0].2);
        // the closest segment (ties: the lower element)
        let closest = run.iter().fold(run[0], |m, c| if c.1 < m.1 { *c } else { m });
        let r = cables.radius(closest.3);
        let width = blend_width(r);
        if closest.1 >= r + width {
            continue;
        }
        let outward = (x[i] - centre).normalize();
        let old = st.node_history.get(k_id);
        let point = |c: &Nearest| {
            let [a, b] = cables.cable_nodes[c.3].map(|n| x[n as usize]);
            a * (1.0 - c.4) + b * c.4
        };
        directions.clear();
        shares.clear();
        let (gap, n, past_axis) = {
            let d = x[i] - point(&closest);
            let towards = if closest.1 > 0.0 { d / closest.1 } else { old.map_or(-outward, |o| o.normal) };
            if old.is_some_and(|o| towards.dot(&o.normal) < 0.0) {
                // past the string's axis, pressed back the way it came: the closest segment alone
                directions.push((closest, -towards));
                shares.push(1.0);
                (-closest.1 - r, -towards, true)
            } else {
                let near = || run.iter().filter(|c| c.1 < closest.1 + width);
                distances.clear();
                distances.extend(near().map(|c| c.1));
                shares.resize(distances.len(), 0.0);
                let v = smooth_min(&distances, width, &mut shares);
                for c in near() {
                    let d = x[i] - point(c);
                    directions.push((*c, if c.1 > 0.0 { d / c.1 } else { towards }));
                }
                let gradient: Vec3 = directions.iter().zip(&shares).map(|((_, u), w)| u * *w).sum();
                (v - r, gradient, false)
            }
        };
        let length = n.norm();
        if gap >= 0.0 || !(length > 0.0) {
            continue;
        }
        // a push out of the ball by more than half means the node lies behind the
        // string, where a contact only hooks the ball on it; dropping it stores no energy
        if n.dot(&outward) > BEHIND_STRING * length {
            st.rules.behind_string += 1;
            continue;
        }
        st.rules.past_axis += past_axis as u64;
        let k = bs.node_stiffness[i];
        let mut string_dx = Vec3::zeros();
        for ((c, _), w) in directions.iter().zip(&shares) {
            let [a, b] = cables.cable_nodes[c.3].map(|n| n as usize);
            string_dx += (dx[a] * (1.0 - c.4) + dx[b] * c.4) * *w;
        }
        // the normal force −k·gap·∇gap as a unit normal and the gap scaled by |∇gap|;
        // the contact carries the gap itself, whose ½k·gap² is the stored energy
        let mut c = contact_force(k_id, old, n / length, gap * length, k, dx[i] - string_dx, bs.friction);
        c.carried.gap = gap;
        if old.is_none() && gap < -bs.dropped_depth {
            st.opened += 0.5 * k * gap * gap;
        }
        force[i] += c.total();
        for ((seg, u), w) in directions.iter().zip(&shares) {
            let f = u * (-k * gap * w) + c.friction * *w;
            let [a, b] = cables.cable_nodes[seg.3].map(|n| n as usize);
            force[a] -= f * (1.0 - seg.4);
            force[b] -= f * seg.4;
        }
        st.node_history.put(c.carried);
        st.dissipated += c.dissipated;
        t.add(&c);
        t.ball_normal += c.normal;
        t.ball_friction += c.friction;
    }
    st.released += st.node_history.commit(bs.dropped_depth);
    st.near = near;
    t
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::ball_string::rebuild;
    use crate::contact::surface::quad_area;
    use crate::fixtures::{BallFixture, StringGridFixture};

    /// A ball node inside a capsule but on the string's far side from the ball's
    /// centre (the string inside the ball) is not pushed, and the drop is counted.
    #[test]
    fn a_node_behind_its_string_is_not_pushed_and_is_counted() {
        let ball = BallFixture { cells: 4, prony_scale: 4.0, ..Default::default() };
        let (model, _, st) = StringGridFixture { ball, ..Default::default() }.launched(20.0, 0.0, 0.0);
        let (cables, bs) = (model.cables.as_ref().unwrap(), model.ball_string.as_ref().unwrap());
        let mut x = st.node_x.clone();
        let i = bs.ball_nodes.iter().map(|&n| n as usize).min_by(|&a, &b| x[a].z.total_cmp(&x[b].z)).unwrap();
        let distance = |e: usize, x: &[Vec3]| {
            let [a, b] = cables.cable_nodes[e].map(|n| x[n as usize]);
            (x[i] - (a + (b - a) * point_segment(x[i], a, b))).norm()
        };
        let e = (0..cables.element_count()).min_by(|&p, &q| distance(p, &x).total_cmp(&distance(q, &x))).unwrap();
        let [a, b] = cables.cable_nodes[e].map(|n| x[n as usize]);
        let up = ((b - a).cross(&Vec3::z())).cross(&(b - a)).normalize();
        // the lowest node, 0.2 mm inside the capsule below the axis: its push would point out of the ball
        x[i] = (a + b) * 0.5 - up * (cables.radius(e) - 0.2e-3);
        let mut state = crate::contact::ball_string::BallStringState::new(bs);
        rebuild(cables, bs, &mut state, &x);
        let mut force = vec![Vec3::zeros(); x.len()];
        capsule_forces(cables, bs, &mut state, &x, &vec![Vec3::zeros(); x.len()], &mut force, ContactTotals::default());
        assert_eq!(force[i], Vec3::zeros());
        assert_eq!(state.rules.behind_string, 1);
        assert_eq!(state.rules.total(), 1);
    }

    /// A ball node pressed into a string's capsule is pushed out along the line from
    /// the string's axis with κ_A·Aᵢ·(penetration), Aᵢ its quarter-quads' area, and the
    /// string's nodes take the reaction: on a coarse and on a finer ball, whose
    /// nodes' areas differ fourfold.
    #[test]
    fn a_node_in_a_capsule_is_pushed_with_its_share_of_the_surface() {
        for cells in [4, 8] {
            let ball = BallFixture { cells, prony_scale: 4.0, ..Default::default() };
            let (model, _, st) = StringGridFixture { ball, ..Default::default() }.launched(20.0, 0.0, 0.0);
            let (cables, bs) = (model.cables.as_ref().unwrap(), model.ball_string.as_ref().unwrap());
            let mut x = st.node_x.clone();
            // the lowest ball node, and the closest point of the closest string element below it
            let i = bs.ball_nodes.iter().map(|&n| n as usize).min_by(|&a, &b| x[a].z.total_cmp(&x[b].z)).unwrap();
            let distance = |e: usize| {
                let [a, b] = cables.cable_nodes[e].map(|n| x[n as usize]);
                (x[i] - (a + (b - a) * point_segment(x[i], a, b))).norm()
            };
            let e = (0..cables.element_count()).min_by(|&p, &q| distance(p).total_cmp(&distance(q))).unwrap();
            let [a, b] = cables.cable_nodes[e].map(|n| x[n as usize]);
            // the element's middle, half an element from the crossings
            let axis = (a + b) * 0.5;
            let (r, depth) = (cables.radius(e), 0.2e-3);
            // put the node right above the axis point, `depth` inside the capsule
            x[i] = axis + ((b - a).cross(&Vec3::z())).cross(&(b - a)).normalize() * (r - depth);
            let mut state = crate::contact::ball_string::BallStringState::new(bs);
            rebuild(cables, bs, &mut state, &x);
            let mut force = vec![Vec3::zeros(); x.len()];
            let dx = vec![Vec3::zeros(); x.len()];
            let t = capsule_forces(cables, bs, &mut state, &x, &dx, &mut force, ContactTotals::default());
            let area: f64 = bs.surface.faces.iter().filter(|q| q.contains(&(i as u32))).map(|q| 0.25 * quad_area(q.map(|n| model.node_x0[n as usize]))).sum();
            let k = crate::options::default_of("ball_string.surface_stiffness") * area;
            assert!(t.active >= 1, "{cells} cells: no contact");
            let up = ((b - a).cross(&Vec3::z())).cross(&(b - a)).normalize();
            assert!((force[i] - up * (k * depth)).norm() < 1e-6 * k * depth, "{cells} cells: {} against {} N", force[i], k * depth);
            let [na, nb] = cables.cable_nodes[e].map(|n| n as usize);
            assert!((force[na] + force[nb] + force[i]).norm() < 1e-9 * k * depth, "{cells} cells: the reaction");
        }
    }
}
