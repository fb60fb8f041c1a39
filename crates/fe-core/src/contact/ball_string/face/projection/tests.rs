use super::*;
use crate::contact::surface::tests::uniform;
use crate::contact::surface::{closest_on_face, face_triangles};

fn vec_bits(v: Vec3) -> [u64; 3] {
    [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()]
}

/// Every bit of a closest point.
fn closest_bits(c: &Closest) -> Vec<u64> {
    let mut bits = vec![c.distance.to_bits(), c.triangle as u64];
    bits.extend(vec_bits(c.normal));
    bits.extend(c.weights.map(f64::to_bits));
    bits.extend(c.triangle_weights.map(f64::to_bits));
    bits
}

/// What a point tried: whether the least distance was shared by two triangles (to
/// the bit), whether the closest point lay on an edge or a vertex of its triangle.
#[derive(Default)]
struct Seen {
    points: usize,
    ties: usize,
    edges: usize,
    vertices: usize,
}

/// Asserts that the projections of `p` onto the face `q` give `closest_on_face`'s
/// closest point and `face_triangles`' distances and weights, to the bit.
fn check(p: Vec3, q: [Vec3; 4], seen: &mut Seen) {
    let c = (q[0] + q[1] + q[2] + q[3]) * 0.25;
    let t = project(p, q, c);
    let reference = closest_on_face(p, q, c);
    match closest_triangle(&t) {
        Some((distance, k)) => {
            assert_eq!(distance.to_bits(), t[k].distance.to_bits());
            assert_eq!(closest_bits(&closest_point(&t[k], k, q, c)), closest_bits(&reference), "closest point of {p:?} on {q:?}");
            let zeros = reference.triangle_weights.iter().filter(|&&w| w == 0.0).count();
            seen.edges += (zeros == 1) as usize;
            seen.vertices += (zeros == 2) as usize;
            seen.ties += (t.iter().filter(|u| u.distance.to_bits() == distance.to_bits()).count() > 1) as usize;
        }
        None => assert_eq!(reference.distance, f64::INFINITY, "no distance compares at {p:?}, yet {reference:?}"),
    }
    for (k, (u, (distance, weights))) in t.iter().zip(face_triangles(p, q, c)).enumerate() {
        assert_eq!(u.distance.to_bits(), distance.to_bits(), "distance to triangle {k} of {q:?} from {p:?}");
        assert_eq!(u.weights.map(f64::to_bits), weights.map(f64::to_bits), "weights of triangle {k} of {q:?} from {p:?}");
        assert_eq!(u.squared.sqrt().to_bits(), distance.to_bits());
    }
    seen.points += 1;
}

/// Faces: a square on a dyadic grid (exact centroid and distances, so the ties
/// are exact), a warped quad, a skew one, one with two nodes in one place (a
/// triangle of zero area) and one collapsed to a point.
fn faces() -> Vec<[Vec3; 4]> {
    let h = 1.0 / 128.0;
    let v = |x: f64, y: f64, z: f64| Vec3::new(x, y, z);
    vec![
        [v(0.0, 0.0, 0.0), v(h, 0.0, 0.0), v(h, h, 0.0), v(0.0, h, 0.0)],
        [v(0.0, 0.0, 0.0), v(1e-2, 0.0, 1e-3), v(1.1e-2, 0.9e-2, 0.0), v(-1e-3, 1e-2, -1e-3)],
        [v(0.0, 0.0, 0.0), v(8e-3, 1e-3, 0.0), v(1.2e-2, 7e-3, 2e-3), v(2e-3, 6e-3, -5e-4)],
        [v(0.0, 0.0, 0.0), v(h, 0.0, 0.0), v(h, 0.0, 0.0), v(0.0, h, 0.0)],
        [v(h, h, h); 4],
    ]
}

#[test]
fn projections_match_the_surface_functions_bit_for_bit() {
    let mut seen = Seen::default();
    let mut unit = uniform(0x9e37_79b9_7f4a_7c15);
    for q in faces() {
        let c = (q[0] + q[1] + q[2] + q[3]) * 0.25;
        let size = (0..4).map(|k| (q[k] - c).norm()).fold(1.0 / 128.0, f64::max);
        let normal = (q[2] - q[0]).cross(&(q[3] - q[1])).try_normalize(0.0).unwrap_or_else(Vec3::z);
        // the nodes, the centroid, the edges' and the diagonals' points at dyadic
        // fractions, on the face and at dyadic offsets off it on both sides
        let mut special = vec![c];
        for k in 0..4 {
            let (a, b) = (q[k], q[(k + 1) % 4]);
            for m in 0..=8 {
                let s = m as f64 / 8.0;
                special.push(a + (b - a) * s);
                special.push(c + (a - c) * s);
            }
            // beyond the node, along the diagonal and the edges: equidistant
            // from neighbouring triangles
            special.push(a + (a - c) * 0.5);
            special.push(a + (a - b) * 0.25);
        }
        for &s in &special {
            for offset in [0.0, 1.0 / 1024.0, -1.0 / 1024.0, 1.0 / 64.0, -3.0 / 256.0] {
                check(s + normal * offset, q, &mut seen);
                check(s + Vec3::z() * offset, q, &mut seen);
            }
        }
        // a dyadic lattice about the face (on the square, points equidistant from
        // two triangles to the bit), and points at random
        for i in -12..=28 {
            for j in -12..=28 {
                for k in [-4, 0, 1, 8] {
                    let d = 1.0 / 2048.0;
                    check(Vec3::new(i as f64 * 16.0 * d * 0.125, j as f64 * 16.0 * d * 0.125, k as f64 * d), q, &mut seen);
                }
            }
        }
        for _ in 0..4000 {
            let r = Vec3::new(unit() - 0.5, unit() - 0.5, unit() - 0.5) * (4.0 * size);
            check(c + r, q, &mut seen);
        }
    }
    // no distance compares: an infinite distance, as closest_on_face gives
    check(Vec3::new(f64::NAN, 0.0, 0.0), faces()[0], &mut seen);
    assert!(seen.points > 40_000 && seen.ties > 1000 && seen.edges > 1000 && seen.vertices > 1000, "{} points: {} ties, {} on edges, {} at vertices", seen.points, seen.ties, seen.edges, seen.vertices);
}
