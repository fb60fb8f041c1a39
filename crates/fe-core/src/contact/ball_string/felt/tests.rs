use super::*;
use crate::contact::ball_string::rebuild;
use crate::fixtures::{BallFixture, StringGridFixture};

/// The string grid's launched ball at rest and its contact.
fn ball() -> (crate::Model, Vec<Vec3>) {
    let ball = BallFixture { cells: 4, prony_scale: 4.0, ..Default::default() };
    let (model, _, st) = StringGridFixture { ball, ..Default::default() }.launched(20.0, 0.0, 0.0);
    (model, st.node_x)
}

/// Face `f`'s triangle 0 about its centroid: a point inside it (weights 0.5, 0.3, 0.2 on
/// the centroid and the face's nodes 0, 1) and its unit outward normal.
fn on_face(bs: &BallStringContact, x: &[Vec3], f: usize) -> (Vec3, Vec3) {
    let q = bs.surface.faces[f].map(|n| x[n as usize]);
    let c = (q[0] + q[1] + q[2] + q[3]) * 0.25;
    (c * 0.5 + q[0] * 0.3 + q[1] * 0.2, (q[0] - c).cross(&(q[1] - c)).normalize())
}

/// The outer node nearest face `f` that is a corner of no face sharing a node with it:
/// moved onto the face, only its own faces stretch.
fn neighbour(bs: &BallStringContact, x: &[Vec3], f: usize) -> usize {
    let near: Vec<u32> = bs.surface.faces.iter().filter(|q| q.iter().any(|n| bs.surface.faces[f].contains(n))).flatten().copied().collect();
    let c = bs.surface.faces[f].iter().map(|&n| x[n as usize]).sum::<Vec3>() * 0.25;
    bs.ball_nodes.iter().filter(|n| !near.contains(n)).map(|&n| n as usize).min_by(|&a, &b| (x[a] - c).norm().total_cmp(&(x[b] - c).norm())).unwrap()
}

fn evaluate(model: &crate::Model, st: &mut BallStringState, x: &[Vec3]) -> (Vec<Vec3>, ContactTotals) {
    let (cables, bs) = (model.cables.as_ref().unwrap(), model.ball_string.as_ref().unwrap());
    rebuild(cables, bs, st, x);
    let mut force = vec![Vec3::zeros(); x.len()];
    let t = felt_forces(bs, st, x, &mut force, ContactTotals::default());
    (force, t)
}

/// At rest, evaluated again and again, no node lies behind another face it came
/// through: the pass adds nothing.
#[test]
fn a_ball_at_rest_feels_no_felt_contact() {
    let (model, x) = ball();
    let mut st = BallStringState::new(model.ball_string.as_ref().unwrap());
    for _ in 0..3 {
        let (force, t) = evaluate(&model, &mut st, &x);
        assert!(force.iter().all(|f| *f == Vec3::zeros()));
        assert_eq!((t.penalty_energy, st.felt_contacts), (0.0, 0));
    }
}

/// A node that comes through a face from in front is pushed back out along the
/// triangle's normal with κ_A·Aᵢ·depth, the face's nodes take the reaction, and the
/// penalty energy is ½k·depth²: no net force, no net moment, and no contact of the
/// ball with the strings.
#[test]
fn a_node_through_a_face_from_in_front_is_pushed_back() {
    let (model, mut x) = ball();
    let bs = model.ball_string.as_ref().unwrap();
    let f = 0;
    let (inside, normal) = on_face(bs, &x, f);
    let i = neighbour(bs, &x, f);
    let mut st = BallStringState::new(bs);
    x[i] = inside + normal * 0.1e-3;
    let (force, _) = evaluate(&model, &mut st, &x);
    assert_eq!(force[i], Vec3::zeros(), "in front: no force");
    let depth = 0.2e-3;
    x[i] = inside - normal * depth;
    let (force, t) = evaluate(&model, &mut st, &x);
    let k = bs.node_stiffness[i];
    assert!((force[i] - normal * (k * depth)).norm() < 1e-9 * k * depth, "{} against {} N", force[i], k * depth);
    let net: Vec3 = force.iter().sum();
    assert!(net.norm() < 1e-12 * k * depth, "net force {net}");
    let moment: Vec3 = force.iter().zip(&x).map(|(f, p)| p.cross(f)).sum();
    assert!(moment.norm() < 1e-12 * k * depth, "net moment {moment}");
    assert!(bs.surface.faces[f].iter().all(|&n| force[n as usize].dot(&normal) < 0.0), "the face is pushed the other way");
    assert!((t.penalty_energy - 0.5 * k * depth * depth).abs() < 1e-12 * k * depth * depth);
    assert_eq!((t.active, st.felt_contacts, st.felt_pressed.as_slice()), (0, 1, [key(i as u32, f as u32)].as_slice()));
    // still behind at the next evaluation: still pushed
    evaluate(&model, &mut st, &x);
    assert_eq!(st.felt_contacts, 2);
    // back in front: released, nothing stored
    x[i] = inside + normal * 0.05e-3;
    let (force, t) = evaluate(&model, &mut st, &x);
    assert_eq!((t.penalty_energy, force[i]), (0.0, Vec3::zeros()));
}

/// A pressed node that slides across the edge between two of the face's triangles, or
/// onto the centroid's side of one, stays in contact with the face.
#[test]
fn a_pressed_node_keeps_its_face_from_triangle_to_triangle() {
    let (model, mut x) = ball();
    let bs = model.ball_string.as_ref().unwrap();
    let f = 0;
    let q = bs.surface.faces[f].map(|n| x[n as usize]);
    let c = (q[0] + q[1] + q[2] + q[3]) * 0.25;
    let i = neighbour(bs, &x, f);
    let mut st = BallStringState::new(bs);
    let normal = |k: usize| (q[k] - c).cross(&(q[(k + 1) % 4] - c)).normalize();
    // in front of triangle 0, then behind it, then behind triangle 1 (across their edge c–q1)
    x[i] = c * 0.5 + q[0] * 0.3 + q[1] * 0.2 + normal(0) * 0.1e-3;
    evaluate(&model, &mut st, &x);
    x[i] = c * 0.5 + q[0] * 0.3 + q[1] * 0.2 - normal(0) * 0.1e-3;
    evaluate(&model, &mut st, &x);
    x[i] = c * 0.5 + q[1] * 0.2 + q[2] * 0.3 - normal(1) * 0.1e-3;
    let (force, _) = evaluate(&model, &mut st, &x);
    assert_eq!(st.felt_contacts, 2, "pushed at both evaluations behind the face");
    let k = bs.node_stiffness[i];
    assert!((force[i] - normal(1) * (k * 0.1e-3)).norm() < 1e-9 * k * 0.1e-3);
}

/// A node that lies behind a face without having come through it (in the same fold,
/// inside the felt) is not pushed, however often it is evaluated there; nor is one past
/// the depth limit; nor one pushed from one face that then lies behind another it
/// never crossed.
#[test]
fn a_node_behind_a_face_it_never_crossed_is_left_alone() {
    let (model, mut x) = ball();
    let bs = model.ball_string.as_ref().unwrap();
    let (f, g) = (0, 1);
    let (inside, normal) = on_face(bs, &x, f);
    let i = neighbour(bs, &x, f);
    let mut st = BallStringState::new(bs);
    x[i] = inside - normal * 0.2e-3;
    for _ in 0..3 {
        let (force, _) = evaluate(&model, &mut st, &x);
        assert_eq!(force[i], Vec3::zeros());
    }
    // from in front, then deeper than the limit in one go
    x[i] = inside + normal * 0.1e-3;
    evaluate(&model, &mut st, &x);
    x[i] = inside - normal * (bs.depth_limit * 1.01);
    let (force, _) = evaluate(&model, &mut st, &x);
    assert_eq!(force[i], Vec3::zeros());
    // pushed by face f, then moved behind face g (another face it is not a corner of)
    assert!(!bs.surface.faces[g].contains(&(i as u32)));
    let mut st = BallStringState::new(bs);
    x[i] = inside + normal * 0.1e-3;
    evaluate(&model, &mut st, &x);
    x[i] = inside - normal * 0.1e-3;
    evaluate(&model, &mut st, &x);
    assert_eq!(st.felt_contacts, 1);
    let (inside_g, normal_g) = on_face(bs, &x, g);
    x[i] = inside_g - normal_g * 0.1e-3;
    let (force, _) = evaluate(&model, &mut st, &x);
    assert_eq!((force[i], st.felt_contacts), (Vec3::zeros(), 1));
}
