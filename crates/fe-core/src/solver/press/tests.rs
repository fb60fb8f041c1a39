use super::*;
use crate::element::hex8::HEX_CORNERS;
use crate::fixtures::BallFixture;
use crate::material::{Material, Ogden, Prony};
use crate::model::{ModelInput, Part};

/// Shear modulus μ [Pa] and bulk modulus K [Pa] of the block.
const SHEAR: f64 = 1.0e6;
const BULK: f64 = 50.0e6;

/// One rubber cube of side `side` [m] centred at the origin (neo-Hookean: Ogden α = 2).
fn block(side: f64, shear: f64) -> Model {
    let node_x = HEX_CORNERS.iter().map(|c| Vec3::new(c[0], c[1], c[2]) * (0.5 * side)).collect();
    let material = Material::Rubber { ogden: Ogden { mu: vec![shear], alpha: vec![2.0], bulk: BULK * shear / SHEAR }, prony: Prony { g: vec![], beta: vec![] } };
    let part = Part { name: "block".into(), density: 1200.0, material, bulk_linear: 0.0, bulk_quadratic: 0.0 };
    let input = ModelInput { node_x, hex_nodes: vec![[0, 1, 2, 3, 4, 5, 6, 7]], hex_part: vec![0], parts: vec![part], ..Default::default() };
    Model::new(input).expect("the block compiles")
}

fn opts() -> RelaxOptions {
    RelaxOptions { tolerance: 1e-9, max_steps: 200_000, ..Default::default() }
}

/// Plates on every node of the cube, each node a quarter of a face, at a stiffness
/// per area that the relaxation's step allows on this stiff little block.
fn block_plates(model: &Model, friction: f64) -> Plates {
    let side = model.node_x0[6].x - model.node_x0[0].x;
    Plates { nodes: (0..model.node_count() as u32).collect(), centre: Vec3::zeros(), friction, stiffness: 1e9, node_area: vec![0.25 * side * side; model.node_count()] }
}

fn pressed(model: &Model, friction: f64, stations: &[Station]) -> Vec<PressPoint> {
    let plates = block_plates(model, friction);
    let mut state = State::start(model, model.node_x0.clone(), vec![Vec3::zeros(); model.node_count()], crate::state::FrameMotion::REST, opts().integration()).unwrap();
    press(model, &mut state, &opts(), &plates, stations).unwrap()
}

/// Frictionless plates squeeze the cube in uniaxial stress: F = E A ε in the linear
/// range, E = 9Kμ/(3K + μ), with ε the cube's own strain (the gap less the plates'
/// penalty penetration, which for one big element is of the order of its strain).
#[test]
fn a_frictionless_press_of_a_cube_gives_its_youngs_modulus() {
    let side = 0.01;
    let strain = 1e-3;
    let model = block(side, SHEAR);
    let p = pressed(&model, 0.0, &[Station { axis: Vec3::z(), gap: side * (1.0 - strain) }]);
    let youngs = 9.0 * BULK * SHEAR / (3.0 * BULK + SHEAR);
    let own = 1.0 - p[0].extent / side;
    assert!(own > 0.2 * strain && own < strain, "{p:?}");
    let expected = youngs * side * side * own;
    let f = p[0].force_lower;
    assert!(p[0].converged, "{p:?}");
    assert!((f - p[0].force_upper).abs() < 1e-6 * f, "plates out of balance: {p:?}");
    // the nominal stress of a neo-Hookean bar differs from E ε by O(ε) and the penalty takes ~1e-3 of ε
    assert!((f / expected - 1.0).abs() < 5e-3, "force {f} N, E A ε = {expected} N");
    // twice the modulus, twice the force: the press is linear in the stiffness
    let stiff = pressed(&block(side, 2.0 * SHEAR), 0.0, &[Station { axis: Vec3::z(), gap: side * (1.0 - strain) }]);
    let stiff_own = 1.0 - stiff[0].extent / side;
    assert!((stiff[0].force_lower / stiff_own / (f / own) - 2.0).abs() < 4e-3, "{stiff:?} vs {p:?}");
}

/// A plate gap beyond the body leaves it unloaded; plates on another axis press on it.
#[test]
fn plates_follow_the_station_axis_and_an_open_gap_is_free() {
    let side = 0.01;
    let model = block(side, SHEAR);
    let s = |axis, gap| Station { axis, gap };
    let p = pressed(&model, 0.5, &[s(Vec3::z(), 2.0 * side), s(Vec3::x(), 0.999 * side), s(Vec3::x(), 2.0 * side)]);
    assert_eq!((p[0].force_lower, p[2].force_lower), (0.0, 0.0), "{p:?}");
    assert!(p[1].force_lower > 0.0 && (p[1].force_lower - p[1].force_upper).abs() < 1e-6 * p[1].force_lower, "{p:?}");
}

#[test]
fn a_bad_station_is_named() {
    let model = block(0.01, SHEAR);
    let plates = Plates { nodes: vec![0], centre: Vec3::zeros(), friction: 0.0, stiffness: 1e9, node_area: vec![2.5e-5] };
    let mut state = State::new(&model);
    let e = press(&model, &mut state, &opts(), &plates, &[Station { axis: Vec3::zeros(), gap: 0.01 }]).unwrap_err();
    assert_eq!(e.to_string(), "press station: axis = [0.0, 0.0, 0.0], gap = 0.01 m: allowed a finite non-zero axis and a gap > 0 m");
    // a relaxation too short for the plates to reach their station is refused
    let short = RelaxOptions { max_steps: 2000, ..opts() };
    let e = press(&model, &mut state, &short, &plates, &[Station { axis: Vec3::z(), gap: 0.01 }]).unwrap_err();
    assert_eq!(e.to_string(), "press relaxation: max_steps = 2000: allowed more than press.ramp_steps = 2000 (steps)");
    let bad = Plates { friction: 3.0, ..plates.clone() };
    let e = press(&model, &mut state, &opts(), &bad, &[Station { axis: Vec3::z(), gap: 0.01 }]).unwrap_err();
    assert_eq!(e.to_string(), "press plates: friction = 3: allowed [0, 2] (dimensionless)");
    // a stiffness whose springs would outrun the relaxation's step is refused with the bound
    let stiff = Plates { stiffness: 1e11, ..plates };
    let e = press(&model, &mut state, &opts(), &stiff, &[Station { axis: Vec3::z(), gap: 0.01 }]).unwrap_err().to_string();
    assert!(e.starts_with("press plates: stiffness = 100000000000 N/m^3: allowed (0, ") && e.ends_with("] N/m^3 on this body at the relaxation's step"), "{e}");
}

/// The inflated fixture ball squeezed by 2 mm: both plates carry the same force, and
/// halving the load steps gives the same force (the path is quasi-static: the felt
/// keeps its largest compression, so a plate that overshoots would show).
#[test]
fn the_fixture_ball_is_pressed_in_equilibrium_independent_of_the_steps() {
    let fixture = BallFixture { cells: 4, ..Default::default() };
    let (input, shell) = fixture.input();
    let model = Model::new(input).expect("fixture ball compiles");
    let mut state = State::new(&model);
    crate::solver::relax(&model, &mut state, &RelaxOptions::default()).unwrap();
    let inflated = state.node_x.clone();
    let z = |x: &[Vec3]| x.iter().map(|p| p.z).fold(f64::NEG_INFINITY, f64::max) - x.iter().map(|p| p.z).fold(f64::INFINITY, f64::min);
    let diameter = z(&inflated);
    let centre = inflated.iter().sum::<Vec3>() / inflated.len() as f64;
    let run = |steps: usize| {
        let plates = Plates { nodes: shell.outer_nodes.clone(), centre, friction: 0.3, stiffness: crate::options::default_of("plane.stiffness"), node_area: crate::fixtures::outer_node_area(&shell) };
        let stations: Vec<Station> = (1..=steps).map(|k| Station { axis: Vec3::z(), gap: diameter - 0.002 * k as f64 / steps as f64 }).collect();
        let mut s = State::start(&model, inflated.clone(), vec![Vec3::zeros(); model.node_count()], crate::state::FrameMotion::REST, RelaxOptions::default().integration()).unwrap();
        *press(&model, &mut s, &RelaxOptions::default(), &plates, &stations).unwrap().last().unwrap()
    };
    let (coarse, fine) = (run(2), run(4));
    assert!(coarse.converged && fine.converged, "{coarse:?} {fine:?}");
    assert!(coarse.force_lower > 3.0, "{coarse:?}");
    assert!((coarse.force_lower - coarse.force_upper).abs() < 1e-3 * coarse.force_lower, "{coarse:?}");
    // 0.26 % apart with the plates moved over 2000 steps, 1.64 % with jumping plates
    assert!((coarse.force_lower / fine.force_lower - 1.0).abs() < 0.005, "{coarse:?} {fine:?}");
}
