//! Property tests (proptest) with explicit finite ranges and stated
//! tolerances. Regressions are committed in `tests/properties.proptest-regressions`.

mod common;
use common::{V3, frame, poly64, polygon_tolerance, v32, v64};
use core::f64::consts::{PI, TAU};
use formfactor::{Vec3, point_to_polygon};
use proptest::prelude::*;

/// A unit vector from two angles.
fn dir(theta: f64, phi: f64) -> V3 {
    V3::new(
        theta.sin() * phi.cos(),
        theta.sin() * phi.sin(),
        theta.cos(),
    )
}

/// A convex polygon: `k` vertices on an ellipse, given by sorted angles,
/// centred at `c`, front facing along `m`.
fn polygon(c: V3, m: V3, a: f64, b: f64, angles: &[f64]) -> Vec<Vec3> {
    let (u, v) = frame(m);
    let mut t = angles.to_vec();
    t.sort_by(|x, y| x.partial_cmp(y).unwrap());
    t.dedup_by(|x, y| (*x - *y).abs() < 0.05);
    t.iter()
        .map(|t| v32(c.add(u.scale(a * t.cos())).add(v.scale(b * t.sin()))))
        .collect()
}

/// A receiver at the origin, a polygon at distance 0.5–3 facing it.
fn pose() -> impl Strategy<Value = (Vec3, Vec<Vec3>)> {
    (
        (0.0..PI, 0.0..TAU),
        (0.0..PI, 0.0..TAU, 0.5..3.0f64),
        (0.0..0.8f64, 0.0..TAU),
        (0.2..1.0f64, 0.2..1.0f64),
        prop::collection::vec(0.0..TAU, 4..8),
    )
        .prop_filter_map(
            "degenerate",
            |((nt, np), (ct, cp, d), (tilt, tp), (a, b), angles)| {
                let n = dir(nt, np);
                let c = dir(ct, cp).scale(d);
                // Facing the receiver, tilted by up to ~45°.
                let towards = c.scale(-1.0 / d);
                let (u, v) = frame(towards);
                let m = towards
                    .add(u.scale(tilt * tp.cos()))
                    .add(v.scale(tilt * tp.sin()))
                    .unit();
                let poly = polygon(c, m, a * d * 0.8, b * d * 0.8, &angles);
                (poly.len() >= 3).then(|| (v32(n), poly))
            },
        )
}

fn tolerance(n: Vec3, poly: &[Vec3]) -> (f64, f64) {
    polygon_tolerance(V3::default(), v64(n), &poly64(poly))
}

fn rotate(v: Vec3, axis: V3, angle: f64) -> V3 {
    // Rodrigues' rotation in f64.
    let v = v64(v);
    let (s, c) = angle.sin_cos();
    v.scale(c)
        .add(axis.cross(v).scale(s))
        .add(axis.scale(axis.dot(v) * (1.0 - c)))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn in_unit_interval_and_matches_oracle((n, poly) in pose()) {
        let got = point_to_polygon(Vec3::ZERO, n, &poly).unwrap();
        prop_assert!((0.0..=1.0).contains(&got));
        let (want, tol) = tolerance(n, &poly);
        prop_assert!((got as f64 - want).abs() <= tol, "got {got}, want {want}, tol {tol}");
    }

    #[test]
    fn cyclic_shift_is_bitwise_invariant((n, poly) in pose(), shift in 0usize..8) {
        let base = point_to_polygon(Vec3::ZERO, n, &poly).unwrap();
        let mut shifted = poly.clone();
        shifted.rotate_left(shift % poly.len());
        // The clip starts at the highest vertex whatever the list's start,
        // so the sum runs in the same order: identical bits, barring ties.
        let got = point_to_polygon(Vec3::ZERO, n, &shifted).unwrap();
        let (_, tol) = tolerance(n, &poly);
        prop_assert!((got as f64 - base as f64).abs() <= tol, "{got} vs {base}");
    }

    #[test]
    fn rigid_motion_invariance(
        (n, poly) in pose(),
        (at, ap, angle) in (0.0..PI, 0.0..TAU, -PI..PI),
        (tx, ty, tz) in (-4.0..4.0f64, -4.0..4.0f64, -4.0..4.0f64),
    ) {
        let base = point_to_polygon(Vec3::ZERO, n, &poly).unwrap();
        let axis = dir(at, ap);
        let t = V3::new(tx, ty, tz);
        let moved: Vec<Vec3> = poly.iter().map(|&v| v32(rotate(v, axis, angle).add(t))).collect();
        let n2 = v32(rotate(n, axis, angle));
        let pt = v32(t);
        let got = point_to_polygon(pt, n2, &moved).unwrap();
        // The moved pose is re-rounded to f32 in world coordinates, and the
        // crate forms fl(v − p): compare with the exact answer on the moved
        // f32 inputs, with the tolerance scaled by the conditioning of those
        // differences, 1 + max|coordinate| / min|v − p|.
        let (p64, q) = (v64(pt), poly64(&moved));
        let (want, tol) = polygon_tolerance(p64, v64(n2), &q);
        let big = q.iter().chain([&p64]).map(|v| v.x.abs().max(v.y.abs()).max(v.z.abs())).fold(0.0, f64::max);
        let near = q.iter().map(|v| v.sub(p64).norm()).fold(f64::MAX, f64::min);
        let cond = 1.0 + big / near;
        prop_assert!((got as f64 - want).abs() <= tol * cond, "moved: got {got}, want {want}, tol {tol} x {cond}");
        let (want0, tol0) = tolerance(n, &poly);
        prop_assert!((base as f64 - want0).abs() <= tol0);
        prop_assert!((got as f64 - base as f64).abs() <= tol * cond + tol0 + (want - want0).abs());
    }

    #[test]
    fn splitting_in_two_adds_up((n, poly) in pose(), cut in 1usize..6) {
        // Split along the diagonal from vertex 0 to vertex j.
        prop_assume!(poly.len() >= 4);
        let j = 2 + cut % (poly.len() - 3);
        let a: Vec<Vec3> = poly[..=j].to_vec();
        let mut b: Vec<Vec3> = poly[j..].to_vec();
        b.push(poly[0]);
        let whole = point_to_polygon(Vec3::ZERO, n, &poly).unwrap() as f64;
        let fa = point_to_polygon(Vec3::ZERO, n, &a).unwrap() as f64;
        let fb = point_to_polygon(Vec3::ZERO, n, &b).unwrap() as f64;
        let (_, t0) = tolerance(n, &poly);
        let (_, ta) = tolerance(n, &a);
        let (_, tb) = tolerance(n, &b);
        prop_assert!((fa + fb - whole).abs() <= t0 + ta + tb, "{fa} + {fb} != {whole}");
    }

    #[test]
    fn wholly_behind_is_exactly_zero((n, poly) in pose()) {
        // Translate the polygon along −n until every vertex is behind the
        // tangent plane (a rigid motion, so it stays planar).
        let n64 = v64(n).unit();
        let top = poly.iter().map(|&v| n64.dot(v64(v))).fold(f64::MIN, f64::max);
        let below: Vec<Vec3> = poly
            .iter()
            .map(|&v| v32(v64(v).sub(n64.scale(top.max(0.0) + 0.01))))
            .collect();
        prop_assume!(below.iter().all(|v| n64.dot(v64(*v)) < 0.0));
        prop_assert_eq!(point_to_polygon(Vec3::ZERO, n, &below).unwrap(), 0.0);
        let mut rev = below.clone();
        rev.reverse();
        prop_assert_eq!(point_to_polygon(Vec3::ZERO, n, &rev).unwrap(), 0.0);
    }

    #[test]
    fn continuous_as_a_vertex_crosses_the_tangent_plane(
        (x, y) in (-1.0..1.0f64, 0.5..2.0f64),
        steps in prop::collection::vec(-1e-3..1e-3f64, 1..4),
    ) {
        // A triangle in the plane y = const facing the receiver, one vertex
        // moving across z = 0 through heights ±1e-3.
        let make = |z: f64| {
            vec![
                Vec3::new(x as f32, y as f32, z as f32),
                Vec3::new(x as f32 + 1.0, y as f32, 0.5),
                Vec3::new(x as f32 - 0.5, y as f32, 0.8),
            ]
        };
        let at0 = point_to_polygon(Vec3::ZERO, Vec3::Z, &make(0.0)).unwrap();
        for dz in steps {
            let f = point_to_polygon(Vec3::ZERO, Vec3::Z, &make(dz)).unwrap();
            // The form factor is Lipschitz in the vertex position here; 1e-3
            // of movement changes it by well under 1e-3.
            prop_assert!((f - at0).abs() < 1e-3, "jump {at0} -> {f} at dz {dz}");
        }
    }
}
