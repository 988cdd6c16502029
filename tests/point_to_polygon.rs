//! `point_to_polygon` against the independent oracle: seeded random poses,
//! non-convex polygons, clipping, culling, and scale behaviour.
//!
//! `cargo test --test point_to_polygon -- --nocapture` prints the measured
//! error figures that the docs quote.

mod common;
use common::oracle::{polygon_contour, polygon_quadrature};
use common::{
    POLY_ABS, POLY_REL, Regime, Rng, V3, assert_close, check_polygon, generic_pose, poly64, to_f32,
    v32, v64,
};
use formfactor::{Vec3, point_to_polygon};

const SEED: u64 = 0xF0F0_2026_1214;

#[test]
fn random_generic_poses_match_the_oracle() {
    println!("seed {SEED:#x}");
    let mut rng = Rng(SEED);
    let (mut well, mut ill, mut worst_rel, mut worst_cond) = (0, 0, 0.0_f64, 0.0_f64);
    for i in 0..3000 {
        let pose = generic_pose(&mut rng, 0.0);
        let (p, n, poly) = to_f32(&pose);
        // The quadrature oracle on every tenth case, against the contour one
        // (the quadrature converges slowly where the horizon passes close to
        // the receiver; 1e-8 still catches any sign or clip error).
        if i % 10 == 0 {
            let (p64, n64, q64) = (v64(p), v64(n), poly64(&poly));
            let q = polygon_quadrature(p64, n64, &q64);
            let c = polygon_contour(p64, n64, &q64);
            assert!((q - c).abs() < 1e-8, "oracles disagree: {q} vs {c}");
        }
        match check_polygon(p, n, &poly) {
            (Regime::WellConditioned, e) => {
                well += 1;
                worst_rel = worst_rel.max(e);
            }
            (Regime::IllConditioned, e) => {
                ill += 1;
                worst_cond = worst_cond.max(e);
            }
        }
    }
    println!(
        "generic poses: {well} well-conditioned, max rel error {worst_rel:.3e}; \
         {ill} ill-conditioned, max abs error {worst_cond:.3e}"
    );
    assert!(well > 1500 && ill > 50, "{well} {ill}");
}

#[test]
fn back_facing_sources_are_exactly_zero() {
    let mut rng = Rng(SEED ^ 1);
    for _ in 0..500 {
        let pose = generic_pose(&mut rng, 1.0);
        let (p, n, poly) = to_f32(&pose);
        assert_eq!(point_to_polygon(p, n, &poly).unwrap(), 0.0, "{poly:?}");
        // And the same polygon turned round is not, unless wholly behind.
        let mut rev = poly.clone();
        rev.reverse();
        check_polygon(p, n, &rev);
    }
}

/// An L-shaped hexagon (non-convex) in the plane z = h, counter-clockwise
/// seen from below.
fn l_shape(h: f32, dx: f32, dy: f32) -> Vec<Vec3> {
    let pts = [
        (0.0, 0.0),
        (0.0, 2.0),
        (1.0, 2.0),
        (1.0, 1.0),
        (2.0, 1.0),
        (2.0, 0.0),
    ];
    pts.iter()
        .map(|&(x, y)| Vec3::new(x + dx, y + dy, h))
        .collect()
}

#[test]
fn non_convex_polygons_match_quadrature() {
    let mut rng = Rng(SEED ^ 2);
    for _ in 0..60 {
        let (dx, dy, h) = (
            rng.range(-3.0, 1.0) as f32,
            rng.range(-3.0, 1.0) as f32,
            rng.range(0.2, 2.0) as f32,
        );
        let poly = l_shape(h, dx, dy);
        let n = v32(rng.direction());
        let want = polygon_quadrature(V3::default(), v64(n), &poly64(&poly));
        let c = polygon_contour(V3::default(), v64(n), &poly64(&poly));
        assert!(
            (want - c).abs() < 1e-9,
            "oracles disagree on non-convex: {want} vs {c}"
        );
        check_polygon(Vec3::ZERO, n, &poly);
    }
}

#[test]
fn star_polygon_crossing_the_tangent_plane_several_times() {
    // A 10-vertex star in the plane x = 1 (front faces −x), centred on the
    // receiver's horizon: its arms cross the tangent plane z = 0 four times.
    let mut star = Vec::new();
    for i in 0..10 {
        let t = core::f64::consts::PI * i as f64 / 5.0;
        let r = if i % 2 == 0 { 1.0 } else { 0.35 };
        star.push(Vec3::new(
            1.0,
            (r * t.cos()) as f32,
            (r * t.sin()) as f32 + 0.1,
        ));
    }
    // Counter-clockwise as seen from the receiver at the origin (from −x):
    // the (y, z) angle increases, which seen from −x is clockwise, so reverse.
    star.reverse();
    for &nz in &[1.0_f32, 0.5, -0.3] {
        let n = Vec3::new(0.2, 0.0, nz);
        let want = polygon_quadrature(V3::default(), v64(n), &poly64(&star));
        assert!(want > 1e-3, "the star must be partly visible: {want}");
        let got = point_to_polygon(Vec3::ZERO, n, &star).unwrap();
        assert_close(got, want, POLY_REL, POLY_ABS, &n);
    }
}

#[test]
fn many_vertices() {
    // A 256-gon approximating a disk of radius 1 at height 1.
    let k = 256;
    let poly: Vec<Vec3> = (0..k)
        .map(|i| {
            let t = -2.0 * core::f64::consts::PI * i as f64 / k as f64;
            Vec3::new(t.cos() as f32, t.sin() as f32, 1.0)
        })
        .collect();
    let want = polygon_contour(V3::default(), V3::new(0.0, 0.0, 1.0), &poly64(&poly));
    assert!((want - 0.5).abs() < 1e-3);
    assert_close(
        point_to_polygon(Vec3::ZERO, Vec3::Z, &poly).unwrap(),
        want,
        POLY_REL,
        0.0,
        &k,
    );
}

#[test]
fn power_of_two_scaling_is_exact_from_1e_minus_18_to_1e18() {
    let mut rng = Rng(SEED ^ 3);
    for _ in 0..200 {
        let pose = generic_pose(&mut rng, 0.0);
        let (p, n, poly) = to_f32(&pose);
        let base = point_to_polygon(p, n, &poly).unwrap();
        for k in [-60, -30, -1, 1, 30, 60] {
            let s = 2.0_f32.powi(k);
            let scaled: Vec<Vec3> = poly.iter().map(|&v| v * s).collect();
            let got = point_to_polygon(p * s, n, &scaled).unwrap();
            assert_eq!(
                got.to_bits(),
                base.to_bits(),
                "scale 2^{k} changed the result"
            );
        }
    }
}

#[test]
fn decimal_scaling_stays_accurate_from_1e_minus_18_to_1e18() {
    let mut rng = Rng(SEED ^ 4);
    for _ in 0..200 {
        let pose = generic_pose(&mut rng, 0.0);
        for e in [-18, -9, 9, 18] {
            let s = 10f64.powi(e);
            let poly: Vec<Vec3> = pose.poly.iter().map(|v| v32(v.scale(s))).collect();
            let n = v32(pose.n);
            check_polygon(Vec3::ZERO, n, &poly);
        }
    }
}

#[test]
fn extreme_coordinates_give_finite_results() {
    // Near f32::MAX the differences would overflow without the prescale.
    let s = 1.0e38_f32;
    let poly = [
        Vec3::new(-s, -s, s),
        Vec3::new(-s, s, s),
        Vec3::new(s, s, s),
        Vec3::new(s, -s, s),
    ];
    let got = point_to_polygon(Vec3::new(0.0, 0.0, -s), Vec3::Z, &poly).unwrap();
    // The square of side 2s at height 2s: 4 × corner rectangle (1, 1, 2).
    let want = 4.0 * common::oracle::howell_corner(1.0, 1.0, 2.0);
    assert_close(got, want, POLY_REL, 0.0, &"1e38");
    let t = 1.0e-38_f32;
    let tiny = [
        Vec3::new(-t, -t, t),
        Vec3::new(-t, t, t),
        Vec3::new(t, t, t),
        Vec3::new(t, -t, t),
    ];
    let got = point_to_polygon(Vec3::new(0.0, 0.0, -t), Vec3::Z, &tiny).unwrap();
    assert_close(got, want, POLY_REL, 0.0, &"1e-38");
}

#[test]
fn receiver_in_the_source_plane_is_zero() {
    let sq = [
        Vec3::new(1.0, 0.0, 0.0),
        Vec3::new(2.0, 0.0, 0.0),
        Vec3::new(2.0, 1.0, 0.0),
        Vec3::new(1.0, 1.0, 0.0),
    ];
    for n in [Vec3::X, Vec3::Y, Vec3::new(1.0, 1.0, 1.0), Vec3::Z] {
        assert_eq!(point_to_polygon(Vec3::ZERO, n, &sq).unwrap(), 0.0);
        let mut rev = sq;
        rev.reverse();
        assert_eq!(point_to_polygon(Vec3::ZERO, n, &rev).unwrap(), 0.0);
    }
}

#[test]
fn receiver_on_the_polygon_edge_line_just_in_front() {
    // The receiver lies just in front of the source, almost on the line of
    // one edge: finite, in range, and matching the oracle.
    for eps in [1e-2_f32, 1e-4, 1e-6] {
        let sq = [
            Vec3::new(-1.0, 0.0, 1.0),
            Vec3::new(-1.0, 0.0, -1.0),
            Vec3::new(1.0, 0.0, -1.0),
            Vec3::new(1.0, 0.0, 1.0),
        ];
        // Front faces −y; receiver at y = −eps, facing +y.
        let p = Vec3::new(0.0, -eps, 1.0);
        check_polygon(p, Vec3::Y, &sq);
        // The square fills the half of the view with z < 1 as eps → 0.
        let got = point_to_polygon(p, Vec3::Y, &sq).unwrap();
        assert!((got - 0.5).abs() < 10.0 * eps, "{got} for eps {eps}");
    }
}

#[test]
fn vertex_on_the_tangent_plane() {
    // A triangle with one vertex exactly in the tangent plane, the others
    // above and below: the clip passes through a vertex.
    let tri = [
        Vec3::new(1.0, 0.0, 0.0),
        Vec3::new(1.0, 1.0, 1.0),
        Vec3::new(1.0, 1.0, -1.0),
    ];
    let mut t = tri;
    // Front must face the receiver (−x).
    let n_src = (t[1] - t[0]).cross(t[2] - t[0]);
    if n_src.x > 0.0 {
        t.swap(1, 2);
    }
    let want = polygon_quadrature(V3::default(), V3::new(0.0, 0.0, 1.0), &poly64(&t));
    assert!(want > 1e-3);
    assert_close(
        point_to_polygon(Vec3::ZERO, Vec3::Z, &t).unwrap(),
        want,
        POLY_REL,
        POLY_ABS,
        &t,
    );
}

/// A unit square straight overhead, raised from 0.5 to 64: its angles
/// total about `2h` times `2π F`, so the crate's plain sum (taken while that
/// ratio is at most 16, up to h ≈ 8) hands over to the regrouped sum on
/// the way. Both sides of the switch match the closed form (Howell B-3,
/// four corner rectangles) within 2e-6 relative, and `F` falls strictly:
/// no step at the switch.
#[test]
fn plain_and_regrouped_sums_agree_across_the_switch() {
    let mut last = f32::INFINITY;
    for i in 0..=96 {
        // Heights in geometric steps of 2^(1/16), 0.5 ... 32 ... 64.
        let h = 0.5 * 2.0_f64.powf(f64::from(i) / 16.0) as f32;
        let square = [
            Vec3::new(-0.5, -0.5, h),
            Vec3::new(-0.5, 0.5, h),
            Vec3::new(0.5, 0.5, h),
            Vec3::new(0.5, -0.5, h),
        ];
        let got = point_to_polygon(Vec3::ZERO, Vec3::Z, &square).unwrap();
        let want = 4.0 * common::oracle::howell_corner(0.5, 0.5, f64::from(h));
        assert_close(got, want, 2e-6, 0.0, &h);
        assert!(got < last, "not falling at h = {h}: {got} after {last}");
        last = got;
    }
}
