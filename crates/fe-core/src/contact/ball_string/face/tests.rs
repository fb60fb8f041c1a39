use super::*;
use crate::contact::surface::tests::closest_on_face_by_scan;
use crate::contact::smooth_min::smooth_min;
use crate::contact::surface::{closest_on_face, face_triangles};
use crate::fixtures::{BallFixture, StringGridFixture};
use crate::solver::{run, RunOptions};

#[test]
fn a_contact_keeps_its_side_and_a_new_one_opens_only_from_just_outside() {
    let (r, limit) = (0.66e-3, 4e-3);
    // distance and last gap in radii, the direction from the closest point along
    // ±z; returns (gap in radii, the push's z), with the smooth minimum `blended`
    let blended_gap = |distance: f64, blended: f64, direction: f64, last: Option<f64>, outside: bool| {
        gap_on_kept_side(distance * r, blended * r, r, limit, last.map(|g| g * r), || outside, &mut RuleEvents::default()).map(|(g, side)| ((g / r * 1e9).round() / 1e9, direction * side))
    };
    let gap = |distance: f64, direction: f64, last: Option<f64>, outside: bool| blended_gap(distance, distance, direction, last, outside);
    // outside, the gap is the smooth minimum's, which may lie below the least
    // distance; inside, the closest point's
    assert_eq!(blended_gap(1.02, 0.97, 1.0, Some(-0.01), true), Some((-0.03, 1.0)));
    assert_eq!(blended_gap(1.02, 0.98, 1.0, None, true), Some((-0.02, 1.0)));
    assert_eq!(blended_gap(1.5, 1.45, -1.0, Some(-2.4), false), Some((-2.5, 1.0)));
    // the first touch, from outside, less than half a radius deep
    assert_eq!(gap(0.9, 1.0, None, true), Some((-0.1, 1.0)));
    // out of reach, too deep for a first touch, or inside: no contact
    assert_eq!(gap(1.1, 1.0, None, true), None);
    assert_eq!(gap(0.3, 1.0, None, true), None);
    assert_eq!(gap(0.9, 1.0, None, false), None);
    // approaching, then through the surface within a step: pushed back out
    assert_eq!(gap(0.05, 1.0, Some(-0.9), true), Some((-0.95, 1.0)));
    assert_eq!(gap(0.05, -1.0, Some(-0.95), false), Some((-1.05, 1.0)));
    // deep inside, whatever the surface's own test says, and back out
    assert_eq!(gap(2.6, -1.0, Some(-3.5), true), Some((-3.6, 1.0)));
    assert_eq!(gap(0.02, 1.0, Some(-1.03), true), Some((-0.98, 1.0)));
    // the closest point jumps to a sheet of felt on the point's other side
    assert_eq!(gap(0.6, -1.0, Some(-0.4), false), Some((-0.4, -1.0)));
    // the contact ends past the depth limit or once the gap opens
    assert_eq!(gap(6.0, -1.0, Some(-6.9), true), None);
    assert_eq!(gap(1.01, 1.0, Some(-0.01), true), None);
}

/// Each decision the side rule takes instead of the penalty is counted once, and
/// a plain contact or a plain miss is not.
#[test]
fn the_side_rules_decisions_are_counted() {
    let (r, limit) = (0.66e-3, 4e-3);
    let mut rules = RuleEvents::default();
    let mut count = |distance: f64, last: Option<f64>, outside: bool| {
        gap_on_kept_side(distance * r, distance * r, r, limit, last.map(|g| g * r), || outside, &mut rules);
    };
    // a first touch from just outside, a miss, a contact that keeps its outside side
    count(0.9, None, true);
    count(1.1, None, true);
    count(0.6, Some(-0.3), false);
    // refused: too deep for a first touch, and inside
    count(0.3, None, true);
    count(0.9, None, false);
    // past the depth limit
    count(6.0, Some(-6.9), true);
    // kept inside by its history, twice, and inside by the surface's own test near it
    count(0.6, Some(-1.4), true);
    count(0.7, Some(-1.6), true);
    count(0.1, Some(-0.5), false);
    assert_eq!(rules, RuleEvents { refused_open: 2, past_depth: 1, felt_folded: 3, ..Default::default() });
    assert_eq!(rules.total(), 6);
}

#[test]
fn pruned_face_search_finds_the_contacts_of_a_full_search() {
    let ball = BallFixture { cells: 4, prony_scale: 4.0, ..Default::default() };
    let (model, _, mut st) = StringGridFixture { ball, ..Default::default() }.launched(20.0, 40.0, 200.0);
    let (cables, bs) = (model.cables.as_ref().unwrap(), model.ball_string.as_ref().unwrap());
    let mut checked = 0;
    let mut pushed = 0;
    for end_time in [2e-4, 6e-4, 1e-3] {
        run(&model, &mut st, &RunOptions { end_time, ..Default::default() }).expect("impact runs");
        let bst = st.ball_string.as_ref().unwrap();
        let x = &st.node_x;
        let pairs = &bst.point_candidates.pairs;
        let shapes: Vec<FaceShape> = bst.point_faces.iter().map(|&f| FaceShape::of(bs, x, f)).collect();
        let search_reach = bs.depth_limit + 2.0 * cables.strings.iter().map(|s| s.diameter).fold(0.0, f64::max);
        let per = bs.points_per_element;
        for &(start, end) in &bst.point_runs {
            let (start, end) = (start as usize, end as usize);
            let run = &pairs[start..end];
            let e = run[0][0] as usize;
            let r = cables.radius(e);
            let (reach, width) = (contact_reach(bs.depth_limit, r).min(search_reach), blend_width(r));
            // what pass 2 pushes: the point, its smooth minimum and the triangles with a part in it
            let pushed_of = |points: Vec<Point>, near: Vec<Near>| -> Vec<(Point, f64, Vec<Near>)> {
                points
                    .into_iter()
                    .filter_map(|p| {
                        let near = &near[p.near.0 as usize..p.near.1 as usize];
                        let mut weights = vec![0.0; near.len()];
                        let v = smooth_min(&near.iter().map(|t| t.distance).collect::<Vec<_>>(), width, &mut weights);
                        pushed_gap(cables, bs, x, &p, v, bst.point_history.get(p.key), &mut RuleEvents::default())?;
                        let taking: Vec<Near> = near.iter().zip(&weights).filter(|(_, &w)| w > 0.0).map(|(t, _)| *t).collect();
                        Some((Point { near: (0, 0), ..p }, v, taking))
                    })
                    .collect()
            };
            let (mut fast, mut fast_near) = (Vec::new(), Vec::new());
            closest_faces(cables, bs, x, run, &bst.point_slots[start..end], &shapes, reach, width, &mut Scratch::default(), &mut fast, &mut fast_near);
            let fast = pushed_of(fast, fast_near);
            // every face of the run, every triangle, no bound: the least distance
            // within the search reach, ties to the lower face, and every triangle
            let [a, b] = cables.cable_nodes[e].map(|n| x[n as usize]);
            let mut full_near = Vec::new();
            let full: Vec<Point> = (0..per)
                .filter_map(|j| {
                    let s = j as f64 / per as f64;
                    let p = a + (b - a) * s;
                    let mut best: Option<(Closest, usize)> = None;
                    let start = full_near.len();
                    for &[_, f] in run {
                        let q = bs.surface.faces[f as usize].map(|n| x[n as usize]);
                        let at = closest_on_face_by_scan(p, q);
                        if at.distance <= search_reach && best.map_or(true, |(b, _)| at.distance < b.distance) {
                            best = Some((at, f as usize));
                        }
                        let c = (q[0] + q[1] + q[2] + q[3]) * 0.25;
                        for (distance, weights) in face_triangles(p, q, c) {
                            let cp: Vec3 = (0..4).map(|m| q[m] * weights[m]).sum();
                            full_near.push(Near { face: f, weights, distance, direction: (p - cp) / distance });
                        }
                    }
                    best.map(|(closest, face)| Point { key: (e * per + j) as u64, element: e, along: s, face, closest, near: (start as u32, full_near.len() as u32) })
                })
                .collect();
            let full = pushed_of(full, full_near);
            // the same points, faces, closest points and smooth minima, to the bit
            assert_eq!(fast, full, "element {e}");
            checked += per;
            pushed += full.len();
        }
    }
    assert!(checked > 100 && pushed > 10, "{checked} points checked, {pushed} pushed");
}

/// The search that `closest_faces` replaced, as it was: `closest_on_face` for the
/// closest face, then `face_triangles` again on every face within the blend width.
#[allow(clippy::too_many_arguments)]
fn closest_faces_reference(
    cables: &Cables,
    bs: &BallStringContact,
    x: &[Vec3],
    run: &[[u32; 2]],
    slots: &[u32],
    shapes: &[FaceShape],
    reach: f64,
    width: f64,
    scratch: &mut Scratch,
    points: &mut Vec<Point>,
    near: &mut Vec<Near>,
) {
    let per = bs.points_per_element;
    let order = &mut scratch.order;
    let e = run[0][0] as usize;
    let [a, b] = cables.cable_nodes[e].map(|n| x[n as usize]);
    for j in 0..per {
        let s = j as f64 / per as f64;
        let p = a + (b - a) * s;
        order.clear();
        for (k, &slot) in slots.iter().enumerate() {
            let face = &shapes[slot as usize];
            let v = p - face.centre;
            // a squared test, slack enough to keep every face whose bound below is
            // within reach, spares the root of the faces out of reach
            let limit = (reach + face.rho) * (1.0 + 1e-9);
            if v.norm_squared() <= limit * limit {
                let bound = face.bound(v);
                if bound <= reach {
                    order.push((bound, k));
                }
            }
        }
        // bounds ascending, ties by face (the run is in face order)
        order.sort_unstable_by(|u, v| u.0.total_cmp(&v.0).then(u.1.cmp(&v.1)));
        let mut best: Option<(Closest, usize)> = None;
        for &(bound, k) in order.iter() {
            if bound > reach || best.is_some_and(|(b, _)| bound > b.distance) {
                break;
            }
            let f = run[k][1] as usize;
            let face = &shapes[slots[k] as usize];
            let at = closest_on_face(p, face.quad, face.centre);
            if at.distance <= reach && best.map_or(true, |(b, bf)| at.distance < b.distance || (at.distance == b.distance && f < bf)) {
                best = Some((at, f));
            }
        }
        let Some((closest, face)) = best else {
            continue;
        };
        // the triangles within the width of the least distance (a face's bound is at
        // most its triangles' distances), in (face, triangle) order: the smooth
        // minimum does not depend on the order, the bits of its sums do
        let (least, start) = (closest.distance, near.len());
        for &(bound, k) in order.iter() {
            if bound >= least + width {
                break;
            }
            let shape = &shapes[slots[k] as usize];
            for (distance, weights) in face_triangles(p, shape.quad, shape.centre) {
                if distance < least + width {
                    let cp: Vec3 = (0..4).map(|m| shape.quad[m] * weights[m]).sum();
                    let direction = if distance > 0.0 { (p - cp) / distance } else { Vec3::zeros() };
                    near.push(Near { face: run[k][1], weights, distance, direction });
                }
            }
        }
        near[start..].sort_by_key(|t| t.face);
        points.push(Point { key: (e * per + j) as u64, element: e, along: s, face, closest, near: (start as u32, near.len() as u32) });
    }
}

fn v_bits(v: Vec3) -> [u64; 3] {
    [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()]
}

/// Every bit of the points and triangles a search found.
fn found_bits(points: &[Point], near: &[Near]) -> Vec<u64> {
    let mut bits = Vec::new();
    for p in points {
        let c = &p.closest;
        bits.extend([p.key, p.element as u64, p.along.to_bits(), p.face as u64, p.near.0 as u64, p.near.1 as u64]);
        bits.extend([c.distance.to_bits(), c.triangle as u64]);
        bits.extend(v_bits(c.normal));
        bits.extend(c.weights.map(f64::to_bits));
        bits.extend(c.triangle_weights.map(f64::to_bits));
    }
    for t in near {
        bits.extend([t.face as u64, t.distance.to_bits()]);
        bits.extend(t.weights.map(f64::to_bits));
        bits.extend(v_bits(t.direction));
    }
    bits
}

/// Both searches over `run` (faces `slots` of `shapes`) for element `e` at `x`: the
/// same points, closest points and near triangles, to the bit; returns the points.
#[allow(clippy::too_many_arguments)]
fn same_search(cables: &Cables, bs: &BallStringContact, x: &[Vec3], run: &[[u32; 2]], slots: &[u32], shapes: &[FaceShape], reach: f64, width: f64) -> Vec<Point> {
    let (mut fast, mut fast_near, mut old, mut old_near) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    closest_faces(cables, bs, x, run, slots, shapes, reach, width, &mut Scratch::default(), &mut fast, &mut fast_near);
    closest_faces_reference(cables, bs, x, run, slots, shapes, reach, width, &mut Scratch::default(), &mut old, &mut old_near);
    assert_eq!(found_bits(&fast, &fast_near), found_bits(&old, &old_near), "element {} at {:?}", run[0][0], cables.cable_nodes[run[0][0] as usize]);
    fast
}

/// The search that projects each face once finds what the search that projected
/// the closest face twice found, to the bit: on the runs of an oblique spinning
/// impact, and on a string laid along the ball's edges, through its nodes and its
/// faces' centroids, on the surface and off it, against every face (where the
/// closest point sits on a vertex or an edge and faces and triangles tie).
#[test]
fn the_single_projection_search_finds_the_old_searchs_points_bit_for_bit() {
    let ball = BallFixture { cells: 4, prony_scale: 4.0, ..Default::default() };
    let (model, _, mut st) = StringGridFixture { ball, ..Default::default() }.launched(20.0, 40.0, 200.0);
    let (cables, bs) = (model.cables.as_ref().unwrap(), model.ball_string.as_ref().unwrap());
    let search_reach = bs.depth_limit + 2.0 * cables.strings.iter().map(|s| s.diameter).fold(0.0, f64::max);
    let (mut found, mut ties, mut on_edges) = (0, 0, 0);
    for end_time in [1e-4, 4e-4, 8e-4] {
        run(&model, &mut st, &RunOptions { end_time, ..Default::default() }).expect("impact runs");
        let bst = st.ball_string.as_ref().unwrap();
        let x = &st.node_x;
        let shapes: Vec<FaceShape> = bst.point_faces.iter().map(|&f| FaceShape::of(bs, x, f)).collect();
        for &(start, end) in &bst.point_runs {
            let (start, end) = (start as usize, end as usize);
            let r = cables.radius(bst.point_candidates.pairs[start][0] as usize);
            let (reach, width) = (contact_reach(bs.depth_limit, r).min(search_reach), blend_width(r));
            found += same_search(cables, bs, x, &bst.point_candidates.pairs[start..end], &bst.point_slots[start..end], &shapes, reach, width).len();
        }
        // element 0 moved onto the ball, against all its faces
        let faces = &bs.surface.faces;
        let all: Vec<FaceShape> = (0..faces.len() as u32).map(|f| FaceShape::of(bs, x, f)).collect();
        let slots: Vec<u32> = (0..faces.len() as u32).collect();
        let run_all: Vec<[u32; 2]> = slots.iter().map(|&f| [0, f]).collect();
        let r = cables.radius(0);
        let (reach, width) = (contact_reach(bs.depth_limit, r).min(search_reach), blend_width(r));
        let [i, j] = cables.cable_nodes[0].map(|n| n as usize);
        for (f, q) in faces.iter().enumerate().step_by(7) {
            let centre = all[f].centre;
            let next = all[bs.surface.faces.iter().position(|g| g.contains(&q[1]) && g != q).unwrap()].centre;
            let (a, b) = (x[q[0] as usize], x[q[1] as usize]);
            let out = (centre - all.iter().map(|s| s.centre).sum::<Vec3>() / all.len() as f64).normalize();
            for (from, to) in [(a, b), (a, centre), (centre, next), (a, a + (b - a) * 2.0)] {
                for offset in [0.0, 0.25 * r, 0.9 * r, -0.5 * r] {
                    let mut moved = x.clone();
                    (moved[i], moved[j]) = (from + out * offset, to + out * offset);
                    for p in same_search(cables, bs, &moved, &run_all, &slots, &all, reach, width) {
                        let zeros = p.closest.triangle_weights.iter().filter(|&&w| w == 0.0).count();
                        on_edges += (zeros > 0) as usize;
                        let tied = run_all.iter().filter(|&&[_, g]| closest_on_face(moved[i] + (moved[j] - moved[i]) * p.along, all[g as usize].quad, all[g as usize].centre).distance == p.closest.distance).count();
                        ties += (tied > 1) as usize;
                        found += 1;
                    }
                }
            }
        }
    }
    assert!(found > 1000 && ties > 20 && on_edges > 100, "{found} points found, {ties} with faces tied, {on_edges} on edges or vertices");
}

/// The pass's forces, totals and contact histories are those of the old search, to
/// the bit, over an oblique spinning impact.
#[test]
fn face_forces_match_the_old_search_bit_for_bit() {
    let ball = BallFixture { cells: 4, prony_scale: 4.0, ..Default::default() };
    let (model, _, mut st) = StringGridFixture { ball, ..Default::default() }.launched(20.0, 40.0, 200.0);
    let (cables, bs) = (model.cables.as_ref().unwrap(), model.ball_string.as_ref().unwrap());
    let mut active = 0;
    for end_time in [2e-4, 5e-4, 8e-4, 1.1e-3] {
        run(&model, &mut st, &RunOptions { end_time, ..Default::default() }).expect("impact runs");
        let bst = st.ball_string.as_ref().unwrap();
        let x = &st.node_x;
        let dx: Vec<Vec3> = st.node_v.iter().map(|v| v * 2e-7).collect();
        let forces = |search: &dyn Fn(&mut BallStringState, &mut [Vec3]) -> ContactTotals| {
            let mut state = bst.clone();
            let mut force = vec![Vec3::zeros(); x.len()];
            let t = search(&mut state, &mut force);
            let totals = [t.penalty_energy, t.stick_energy, t.dissipated, t.ball_normal.x, t.ball_normal.y, t.ball_normal.z, t.ball_friction.x, t.ball_friction.y, t.ball_friction.z].map(f64::to_bits);
            let sums = [state.dissipated, state.released, state.opened].map(f64::to_bits);
            (force.iter().flat_map(|f| v_bits(*f)).collect::<Vec<_>>(), totals, t.active, sums, format!("{:?}", state.point_history))
        };
        let new = forces(&|s, f| face_forces(cables, bs, s, x, &dx, f, ContactTotals::default()));
        let old = forces(&|s, f| face_forces_by(closest_faces_reference, cables, bs, s, x, &dx, f, ContactTotals::default()));
        assert!(new == old, "the forces at {end_time} s differ");
        active += new.2;
    }
    assert!(active > 20, "{active} contacts");
}
