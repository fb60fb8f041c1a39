use super::*;
use crate::contact::ball_string::rebuild;
use crate::fixtures::{BallFixture, StringGridFixture};

/// The string grid's launched ball, its contact, a face `f` and a point inside its
/// triangle 0 (about the centroid) with that triangle's unit normal, and an outer node
/// far from the face (across the ball: not one of its corners, nor of any face near it).
fn setup() -> (crate::Model, Vec<Vec3>, usize, Vec3, Vec3, usize) {
    let ball = BallFixture { cells: 4, prony_scale: 4.0, ..Default::default() };
    let (model, _, st) = StringGridFixture { ball, ..Default::default() }.launched(20.0, 0.0, 0.0);
    let x = st.node_x.clone();
    let bs = model.ball_string.as_ref().unwrap();
    let f = 0;
    let q = bs.surface.faces[f].map(|n| x[n as usize]);
    let c = (q[0] + q[1] + q[2] + q[3]) * 0.25;
    let inside = c * 0.5 + q[0] * 0.3 + q[1] * 0.2;
    let normal = (q[0] - c).cross(&(q[1] - c)).normalize();
    let far = bs.ball_nodes.iter().map(|&n| n as usize).max_by(|&a, &b| (x[a] - c).norm().total_cmp(&(x[b] - c).norm())).unwrap();
    (model, x, f, inside, normal, far)
}

fn evaluate(model: &crate::Model, st: &mut BallStringState, x: &[Vec3]) -> (Vec<Vec3>, ContactTotals) {
    let (cables, bs) = (model.cables.as_ref().unwrap(), model.ball_string.as_ref().unwrap());
    rebuild(cables, bs, st, x);
    let mut force = vec![Vec3::zeros(); x.len()];
    let t = felt_forces(bs, st, x, &mut force, ContactTotals::default());
    (force, t)
}

/// At rest no node lies in front of or behind another face's triangle near enough to
/// touch it: the pass adds nothing.
#[test]
fn a_ball_at_rest_feels_no_felt_contact() {
    let (model, x, ..) = setup();
    let bs = model.ball_string.as_ref().unwrap();
    let mut st = BallStringState::new(bs);
    let (force, t) = evaluate(&model, &mut st, &x);
    assert!(force.iter().all(|f| *f == Vec3::zeros()));
    assert_eq!((t.active, t.penalty_energy, st.felt_contacts), (0, 0.0, 0));
}

/// A node that comes through a face from in front is pushed back out along the
/// triangle's normal with κ_A·Aᵢ·depth, the face's nodes take the reaction, and the
/// penalty energy is ½k·depth²: no net force, no net moment.
#[test]
fn a_node_through_a_face_from_in_front_is_pushed_back() {
    let (model, mut x, f, inside, normal, i) = setup();
    let bs = model.ball_string.as_ref().unwrap();
    let mut st = BallStringState::new(bs);
    x[i] = inside + normal * 0.1e-3;
    let (force, t) = evaluate(&model, &mut st, &x);
    assert_eq!((t.active, force[i]), (0, Vec3::zeros()), "in front: no force");
    let depth = 0.2e-3;
    x[i] = inside - normal * depth;
    let (force, t) = evaluate(&model, &mut st, &x);
    let k = bs.node_stiffness[i];
    assert_eq!(t.active, 1);
    assert!((force[i] - normal * (k * depth)).norm() < 1e-9 * k * depth, "{} against {} N", force[i], k * depth);
    let net: Vec3 = force.iter().sum();
    assert!(net.norm() < 1e-12 * k * depth, "net force {net}");
    let moment: Vec3 = force.iter().zip(&x).map(|(f, p)| p.cross(f)).sum();
    assert!(moment.norm() < 1e-12 * k * depth, "net moment {moment}");
    assert!(bs.surface.faces[f].iter().all(|&n| force[n as usize].dot(&normal) <= 0.0), "the face is pushed the other way");
    assert!((t.penalty_energy - 0.5 * k * depth * depth).abs() < 1e-12 * k * depth * depth);
    assert_eq!(st.felt_contacts, 1);
    // still behind at the next evaluation: still in contact (it is touching)
    let (_, t) = evaluate(&model, &mut st, &x);
    assert_eq!(t.active, 1);
    // back in front: released, nothing stored
    x[i] = inside + normal * 0.05e-3;
    let (force, t) = evaluate(&model, &mut st, &x);
    assert_eq!((t.active, t.penalty_energy, force[i]), (0, 0.0, Vec3::zeros()));
}

/// A node that lies behind a face without having come through it from in front (in
/// the same fold, inside the felt) is not pushed; nor is one past the depth limit.
#[test]
fn a_node_behind_a_face_it_never_crossed_is_left_alone() {
    let (model, mut x, _, inside, normal, i) = setup();
    let bs = model.ball_string.as_ref().unwrap();
    let mut st = BallStringState::new(bs);
    x[i] = inside - normal * 0.2e-3;
    let (force, t) = evaluate(&model, &mut st, &x);
    assert_eq!((t.active, force[i]), (0, Vec3::zeros()));
    // from in front, then deeper than the limit in one go
    x[i] = inside + normal * 0.1e-3;
    evaluate(&model, &mut st, &x);
    x[i] = inside - normal * (bs.depth_limit * 1.01);
    let (force, t) = evaluate(&model, &mut st, &x);
    assert_eq!((t.active, force[i]), (0, Vec3::zeros()));
}
