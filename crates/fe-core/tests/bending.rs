//! Bending benchmarks of the one-point hexahedron with its assumed-strain
//! hourglass stiffness against analytic answers: MacNeal & Harder's (1985,
//! Finite Elem. Anal. Des. 1:3) straight cantilever, regular and distorted, with
//! one and two elements through the thickness; a clamped square plate under
//! uniform pressure. Static solutions by dynamic relaxation.

mod common;

use common::{linear, mean, static_displacements, Block};
use fe_core::Vec3;

const E: f64 = 1.0e7;
const NU: f64 = 0.3;
/// MacNeal–Harder's beam: length, width, thickness [m]; tip load [N].
const L: f64 = 6.0;
const W: f64 = 0.2;
const T: f64 = 0.1;
const P: f64 = 1.0;

/// Timoshenko's tip deflection [m] of the cantilever bent across its depth `d`
/// (width `b`): PL³/(3EI) + PL/(κGA), κ = 5/6.
fn timoshenko(b: f64, d: f64) -> f64 {
    let inertia = b * d.powi(3) / 12.0;
    let shear = E / (2.0 * (1.0 + NU));
    P * L.powi(3) / (3.0 * E * inertia) + P * L / (5.0 / 6.0 * shear * b * d)
}

/// Shapes of MacNeal & Harder's cantilever meshes.
#[derive(Debug, Clone, Copy)]
enum Shape {
    Regular,
    /// every section, the ends too, tilted by the angle whose tangent is given,
    /// all the same way
    Parallelogram(f64),
    /// interior sections tilted alternately ± that angle, the ends square
    Trapezoid(f64),
}

/// Tip deflection of the cantilever bent across its thickness, with `along` ×
/// `through` elements (one across the width), over Timoshenko's.
fn cantilever(shape: Shape, along: usize, through: usize) -> f64 {
    let dx = L / along as f64;
    let block = Block::new([along, 1, through], |i, j, k| {
        let z = T * k as f64 / through as f64;
        let tilt = match shape {
            Shape::Regular => 0.0,
            Shape::Parallelogram(t) => t,
            Shape::Trapezoid(_) if i == 0 || i == along => 0.0,
            Shape::Trapezoid(t) => if i % 2 == 0 { t } else { -t },
        };
        // MacNeal–Harder's out-of-plane case: the mesh distorted in its plane
        // (x-y), each 45° section shifted in x by its distance from the axis
        let y = W * j as f64;
        Vec3::new(dx * i as f64 + tilt * (y - 0.5 * W), y, z)
    });
    let fixed = block.nodes(|i, _, _| i == 0);
    let tip = block.nodes(|i, _, _| i == along);
    let load = tip.iter().map(|&n| (n, Vec3::new(0.0, 0.0, P / tip.len() as f64))).collect();
    let u = static_displacements(&block.model(linear(E, NU), fixed, load));
    mean(&u, &tip, 2) / timoshenko(W, T)
}

/// One element through the thickness, six along (MacNeal–Harder's mesh): within
/// 4 % of Timoshenko on the regular mesh (the 6-element discretisation of the
/// linear moment and the clamp's Poisson restraint; measured 0.966). The former
/// per-mode beam hourglass stiffness (hourglass_coef 1) gave 0.851 here.
#[test]
fn cantilever_one_element_through_the_thickness() {
    let regular = cantilever(Shape::Regular, 6, 1);
    println!("regular 6x1: {regular:.4}");
    assert!((regular - 1.0).abs() < 0.04, "regular: {regular}");
}

/// MacNeal–Harder's parallelogram mesh (every section at 45° in the plane of
/// the mesh): the stiffness in the element's natural basis keeps it from
/// locking, within 6 % (measured 0.945; 0.58 with a Cartesian brick stiffness,
/// 0.671 with the former stiffness). Their trapezoidal mesh still locks in
/// transverse shear under the moment gradient, as one-point elements without
/// assumed natural transverse shear do (measured 0.03 at 45°, 0.59 at 5.7°;
/// the former stiffness, which had no transverse twist shear, 0.79 at 5.7°):
/// not asserted, reported.
#[test]
fn cantilever_distorted_one_element_through_the_thickness() {
    let parallelogram = cantilever(Shape::Parallelogram(1.0), 6, 1);
    let trapezoid = cantilever(Shape::Trapezoid(0.1), 6, 1);
    println!("parallelogram 6x1: {parallelogram:.4}, trapezoid (5.7°) 6x1: {trapezoid:.4}");
    assert!((parallelogram - 1.0).abs() < 0.06, "parallelogram: {parallelogram}");
}

/// Two elements through the thickness, twelve along: within 3 % regular
/// (measured 0.977; former 0.928), and the parallelogram within 6 % (0.964;
/// former 0.659).
#[test]
fn cantilever_two_elements_through_the_thickness() {
    let regular = cantilever(Shape::Regular, 12, 2);
    let parallelogram = cantilever(Shape::Parallelogram(1.0), 12, 2);
    println!("regular 12x2: {regular:.4}, parallelogram 12x2: {parallelogram:.4}");
    assert!((regular - 1.0).abs() < 0.03, "regular: {regular}");
    assert!((parallelogram - 1.0).abs() < 0.06, "parallelogram: {parallelogram}");
}

/// Tip deflection over Timoshenko's of a cantilever of ν = 0.49 (length 6 m, width
/// 0.5 m, 12 elements along, `through` through the thickness) whose interior sections
/// tilt alternately by ±tan⁻¹(`tilt`) in the plane of bending, so that its elements
/// are keystones across the thickness: a straight proxy of the ball's cells, whose
/// radial side faces make each a keystone across the wall. `length_over_thickness`:
/// an element's length over the beam's thickness.
fn keystone_cantilever(length_over_thickness: f64, tilt: f64, through: usize) -> f64 {
    let (l, w, along, nu) = (6.0, 0.5, 12, 0.49);
    let dx = l / along as f64;
    let t = dx / length_over_thickness;
    let block = Block::new([along, 1, through], |i, j, k| {
        let z = t * k as f64 / through as f64;
        let s = if i == 0 || i == along { 0.0 } else if i % 2 == 0 { tilt } else { -tilt };
        Vec3::new(dx * i as f64 + s * (z - 0.5 * t), w * j as f64, z)
    });
    let fixed = block.nodes(|i, _, _| i == 0);
    let tip = block.nodes(|i, _, _| i == along);
    let load = tip.iter().map(|&n| (n, Vec3::new(0.0, 0.0, P / tip.len() as f64))).collect();
    let u = static_displacements(&block.model(linear(E, nu), fixed, load));
    let shear = E / (2.0 * (1.0 + nu));
    let exact = P * l.powi(3) / (3.0 * E * w * t.powi(3) / 12.0) + P * l / (5.0 / 6.0 * shear * w * t);
    mean(&u, &tip, 2) / exact
}

/// The ball's keystones (docs/notes/2026-12-25-plate-mesh-convergence.md), one
/// layer: the square sections bend within 4 % of Timoshenko (measured 0.980 and
/// 0.981); on the fine ball's proportions (16 cells per cube edge: 2.8° per side,
/// element length 0.82 of the 3.4 mm core wall) the taper changes the compliance
/// by under 1 % (0.978); on the default ball's (8 cells: 5.6°, 1.65) it locks, 0.915
/// against 0.981, about 7 % too stiff: the centre's thickness strain, which the
/// cell's edges along the thickness do not have (an edge-sampled thickness strain
/// gave 0.982, docs/notes/2026-12-25-plate-mesh-gap-is-dynamic.md). Asserted as
/// measured, so that an element that removes the locking also updates docs/ball.md's
/// known limits.
#[test]
fn keystone_cells_lock_on_the_default_ball_not_on_the_fine_one() {
    let fine = [keystone_cantilever(0.82, 0.049, 1), keystone_cantilever(0.82, 0.0, 1)];
    let default = [keystone_cantilever(1.65, 0.098, 1), keystone_cantilever(1.65, 0.0, 1)];
    println!("fine keystone / square: {:.4} / {:.4}; default: {:.4} / {:.4}", fine[0], fine[1], default[0], default[1]);
    for square in [fine[1], default[1]] {
        assert!((square - 1.0).abs() < 0.04, "square sections: {square}");
    }
    assert!((fine[0] / fine[1] - 1.0).abs() < 0.01, "fine: {fine:?}");
    let locked = default[0] / default[1];
    assert!(locked > 0.90 && locked < 0.95, "default keystones: {default:?} (no longer locked: update docs/ball.md)");
}

/// Centre deflection of a clamped square plate (side 1 m, a/t = 50) under
/// uniform pressure, `cells` × `cells` × `through` elements, over Kirchhoff's
/// 0.00126 q a⁴/D (Timoshenko & Woinowsky-Krieger, table 35).
fn clamped_plate(cells: usize, through: usize) -> f64 {
    let (a, t, q) = (1.0, 0.02, 1.0);
    let h = a / cells as f64;
    let block = Block::new([cells, cells, through], |i, j, k| Vec3::new(h * i as f64, h * j as f64, t * k as f64 / through as f64));
    let edge = |i: usize, j: usize| i == 0 || j == 0 || i == cells || j == cells;
    let fixed = block.nodes(|i, j, _| edge(i, j));
    let load = block
        .nodes(|i, j, k| k == through && !edge(i, j))
        .into_iter()
        .map(|n| (n, Vec3::new(0.0, 0.0, -q * h * h)))
        .collect();
    let u = static_displacements(&block.model(linear(E, NU), fixed, load));
    let centre = block.nodes(|i, j, _| i == cells / 2 && j == cells / 2);
    let d = E * t.powi(3) / (12.0 * (1.0 - NU * NU));
    -mean(&u, &centre, 2) / (0.00126 * q * a.powi(4) / d)
}

/// The plate bends in both directions and twists: within 6 % on an 8 × 8 mesh
/// with one element through the thickness and with two (measured 1.005 and
/// 0.972; the 8 × 8 discretisation of the clamped plate). The former stiffness
/// (beam value per mode, no Poisson coupling: 0.51× in equal biaxial bending)
/// gave 0.425 and 0.403.
#[test]
fn clamped_plate_under_pressure() {
    let one = clamped_plate(8, 1);
    let two = clamped_plate(8, 2);
    println!("clamped plate 8x8x1: {one:.4}, 8x8x2: {two:.4}");
    assert!((one - 1.0).abs() < 0.06, "one layer: {one}");
    assert!((two - 1.0).abs() < 0.06, "two layers: {two}");
}
