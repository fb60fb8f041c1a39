use super::*;

/// Uniform numbers in [0, 1) from a xorshift generator seeded with `seed` (the
/// contact tests' random points and distances).
pub(crate) fn uniform(mut seed: u64) -> impl FnMut() -> f64 {
    move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// The closest point of a face as a scan of all four triangles' distances finds it.
pub(crate) fn closest_on_face_by_scan(p: Vec3, q: [Vec3; 4]) -> Closest {
    let c = (q[0] + q[1] + q[2] + q[3]) * 0.25;
    let mut best = Closest { distance: f64::INFINITY, normal: Vec3::z(), weights: [0.25; 4], triangle: 0, triangle_weights: [1.0, 0.0, 0.0] };
    for k in 0..4 {
        let (a, b) = (q[k], q[(k + 1) % 4]);
        let w = point_triangle(p, c, a, b);
        let d = (p - (c * w[0] + a * w[1] + b * w[2])).norm();
        if d < best.distance {
            let mut weights = [0.25 * w[0]; 4];
            weights[k] += w[1];
            weights[(k + 1) % 4] += w[2];
            best = Closest { distance: d, normal: (a - c).cross(&(b - c)).normalize(), weights, triangle: k, triangle_weights: w };
        }
    }
    best
}

#[test]
fn face_distance_from_squares_matches_the_scan_of_roots_bit_for_bit() {
    // a warped quad, and points off its faces, edges, corners and on the
    // diagonals shared by two triangles (where the distances tie)
    let q = [Vec3::new(0.0, 0.0, 0.0), Vec3::new(1e-2, 0.0, 1e-3), Vec3::new(1.1e-2, 0.9e-2, 0.0), Vec3::new(-1e-3, 1e-2, -1e-3)];
    let c = (q[0] + q[1] + q[2] + q[3]) * 0.25;
    let mut unit = uniform(0x2545_f491_4f6c_dd1d_u64);
    for i in 0..20_000 {
        let p = if i % 2 == 0 {
            Vec3::new(unit() * 1.6e-2 - 3e-3, unit() * 1.6e-2 - 3e-3, unit() * 8e-3 - 4e-3)
        } else {
            let k = i / 2 % 4;
            c + (q[k] - c) * unit() + Vec3::z() * (unit() * 4e-3 - 2e-3)
        };
        let fast = closest_on_face(p, q, c);
        let scan = closest_on_face_by_scan(p, q);
        assert_eq!(fast.distance.to_bits(), scan.distance.to_bits(), "distance at {p:?}");
        assert_eq!(fast, scan, "closest point at {p:?}");
    }
}

/// A cube of side 2 about the origin, each side a 2×2 grid of quads, pushed in
/// or out at the middle of each side by `dent` [m] so its faces fold.
fn cube(dent: f64) -> (Vec<Vec3>, Vec<[u32; 4]>) {
    let mut x = Vec::new();
    let mut index = std::collections::HashMap::new();
    let mut id = |p: [i32; 3], x: &mut Vec<Vec3>| -> u32 {
        *index.entry(p).or_insert_with(|| {
            let mut v = Vec3::new(p[0] as f64, p[1] as f64, p[2] as f64);
            if p.iter().filter(|&&c| c == 0).count() == 2 {
                v *= 1.0 - dent;
            }
            x.push(v);
            (x.len() - 1) as u32
        })
    };
    let mut faces = Vec::new();
    for axis in 0..3 {
        for sign in [-1, 1] {
            let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
            for a in -1..1 {
                for b in -1..1 {
                    let corner = |du: i32, dv: i32| {
                        let mut p = [0; 3];
                        p[axis] = sign;
                        p[u] = a + du;
                        p[v] = b + dv;
                        p
                    };
                    let mut q = [corner(0, 0), corner(1, 0), corner(1, 1), corner(0, 1)].map(|p| id(p, &mut x));
                    if sign < 0 {
                        q = [q[0], q[3], q[2], q[1]];
                    }
                    faces.push(q);
                }
            }
        }
    }
    (x, faces)
}

/// Signed distance by the closest of every face.
fn signed_by_all(s: &Surface, x: &[Vec3], p: Vec3) -> f64 {
    let mut best: Option<(Closest, usize)> = None;
    for f in 0..s.faces.len() {
        let (q, c) = s.quad(x, f);
        let at = closest_on_face(p, q, c);
        if best.map_or(true, |(b, _)| at.distance < b.distance) {
            best = Some((at, f));
        }
    }
    let (at, f) = best.unwrap();
    s.signed(x, p, f, &at).0
}

/// Inside a body bounded by convex pieces: by the point's count of faces crossed
/// on a ray (odd: inside), a test that knows nothing of normals.
fn inside_by_ray(s: &Surface, x: &[Vec3], p: Vec3) -> bool {
    let dir = Vec3::new(0.5377, 0.3119, 0.7832).normalize();
    let mut crossings = 0;
    for f in 0..s.faces.len() {
        let (q, c) = s.quad(x, f);
        for k in 0..4 {
            let (a, b) = (q[k], q[(k + 1) % 4]);
            // Möller–Trumbore
            let (e1, e2) = (a - c, b - c);
            let h = dir.cross(&e2);
            let det = e1.dot(&h);
            if det.abs() < 1e-14 {
                continue;
            }
            let sv = p - c;
            let u = sv.dot(&h) / det;
            let qv = sv.cross(&e1);
            let v = dir.dot(&qv) / det;
            let t = e2.dot(&qv) / det;
            if u >= 0.0 && v >= 0.0 && u + v <= 1.0 && t > 0.0 {
                crossings += 1;
            }
        }
    }
    crossings % 2 == 1
}

#[test]
fn an_open_or_misoriented_surface_is_refused() {
    let (x, mut faces) = cube(0.0);
    assert!(Surface::new(faces.clone(), x.len()).is_ok());
    let f = faces[0];
    faces[0] = [f[0], f[3], f[2], f[1]];
    let e = Surface::new(faces.clone(), x.len()).unwrap_err();
    assert!(e.0.contains("closed and oriented"), "{e}");
    faces.remove(0);
    assert!(Surface::new(faces, x.len()).is_err());
}

#[test]
fn the_side_of_a_point_is_right_on_sharply_folded_surfaces() {
    // a deep pit (the middle of each side pushed 0.9 of the way in) and a
    // spike (pushed out to three times the half side) fold the sides into a
    // crease and a point whose normal cones are wider than a right angle
    let mut unit = uniform(0x9e37_79b9_7f4a_7c15_u64);
    for dent in [0.0, 0.9, -2.0] {
        let (x, faces) = cube(dent);
        let s = Surface::new(faces, x.len()).unwrap();
        let mut wrong_by_triangle = 0;
        for _ in 0..20_000 {
            let p = Vec3::new(unit() * 7.0 - 3.5, unit() * 7.0 - 3.5, unit() * 7.0 - 3.5);
            let inside = inside_by_ray(&s, &x, p);
            let d = signed_by_all(&s, &x, p);
            assert_eq!(d < 0.0, inside, "dent {dent}, point {p:?}, signed distance {d}");
            // the closest triangle's own normal, for comparison
            let mut best: Option<(Closest, usize)> = None;
            for f in 0..s.faces.len() {
                let (q, c) = s.quad(&x, f);
                let at = closest_on_face(p, q, c);
                if best.map_or(true, |(b, _)| at.distance < b.distance) {
                    best = Some((at, f));
                }
            }
            let (at, f) = best.unwrap();
            let cp: Vec3 = (0..4).map(|k| x[s.faces[f][k] as usize] * at.weights[k]).sum();
            if ((p - cp).dot(&at.normal) < 0.0) != inside {
                wrong_by_triangle += 1;
            }
        }
        // the folded cubes are where the triangle's normal goes wrong
        assert!(dent == 0.0 || wrong_by_triangle > 0, "dent {dent}: the triangle test never failed");
    }
}

#[test]
fn the_signed_distance_is_continuous_across_edges_and_corners() {
    // points along lines that pass close by the folded cube's edges and
    // corners, inside and out: the signed distance changes no faster than the
    // point moves (it is 1-Lipschitz)
    let (x, faces) = cube(0.9);
    let s = Surface::new(faces, x.len()).unwrap();
    let mut unit = uniform(0x2545_f491_4f6c_dd1d_u64);
    for _ in 0..200 {
        let a = Vec3::new(unit() * 3.0 - 1.5, unit() * 3.0 - 1.5, unit() * 3.0 - 1.5);
        let b = Vec3::new(unit() * 3.0 - 1.5, unit() * 3.0 - 1.5, unit() * 3.0 - 1.5);
        let steps = 400;
        let h = (b - a).norm() / steps as f64;
        let mut last = signed_by_all(&s, &x, a);
        for i in 1..=steps {
            let d = signed_by_all(&s, &x, a + (b - a) * (i as f64 / steps as f64));
            assert!((d - last).abs() <= h * (1.0 + 1e-9) + 1e-12, "jump {} over a step of {h}", d - last);
            last = d;
        }
    }
}
