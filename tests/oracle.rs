//! The oracle checked against published closed forms, and its two methods
//! (quadrature and contour sum) against each other. If these fail, no other
//! test can be trusted.

mod common;
use common::oracle::*;
use common::{Rng, generic_pose};

fn rect(a: f64, b: f64, c: f64) -> Vec<V3> {
    // Listed counter-clockwise as seen from below (front faces −z).
    vec![
        V3::new(0.0, 0.0, c),
        V3::new(0.0, b, c),
        V3::new(a, b, c),
        V3::new(a, 0.0, c),
    ]
}

#[test]
fn quadrature_matches_parallel_rectangle_closed_form() {
    let mut rng = Rng(0x5EED_0001);
    for _ in 0..40 {
        let (a, b, c) = (
            rng.range(0.1, 3.0),
            rng.range(0.1, 3.0),
            rng.range(0.2, 2.0),
        );
        let want = howell_corner(a, b, c);
        let p = V3::default();
        let n = V3::new(0.0, 0.0, 1.0);
        let q = polygon_quadrature(p, n, &rect(a, b, c));
        let s = polygon_contour(p, n, &rect(a, b, c));
        assert!(
            (q - want).abs() < 1e-10,
            "quadrature {q} vs closed form {want} for {a} {b} {c}"
        );
        assert!(
            (s - want).abs() < 1e-12,
            "contour {s} vs closed form {want} for {a} {b} {c}"
        );
    }
}

#[test]
fn quadrature_matches_perpendicular_rectangle_closed_form() {
    let mut rng = Rng(0x5EED_0002);
    for _ in 0..20 {
        let (a, b, c) = (
            rng.range(0.1, 3.0),
            rng.range(0.1, 3.0),
            rng.range(0.2, 2.0),
        );
        let want = howell_perpendicular_corner(a, b, c);
        // Rectangle in the plane y = c, x ∈ [0, a], z ∈ [0, b], front −y.
        let poly = [
            V3::new(0.0, c, 0.0),
            V3::new(a, c, 0.0),
            V3::new(a, c, b),
            V3::new(0.0, c, b),
        ];
        let q = polygon_quadrature(V3::default(), V3::new(0.0, 0.0, 1.0), &poly);
        assert!(
            (q - want).abs() < 1e-9,
            "quadrature {q} vs closed form {want}"
        );
    }
}

#[test]
fn quadrature_matches_disk_closed_forms() {
    // A 2000-gon inscribed in the disk, area-corrected: the polygon's form
    // factor converges to the disk's as O(1/k²).
    for &(r, h, a) in &[
        (1.0, 1.0, 0.0),
        (0.5, 1.0, 0.7),
        (1.0, 1.0, 1.0),
        (0.1, 1.0, 5.0),
    ] {
        let k = 2000;
        let scale = ((2.0 * core::f64::consts::PI / k as f64)
            / (2.0 * core::f64::consts::PI / k as f64).sin())
        .sqrt();
        let poly: Vec<V3> = (0..k)
            .map(|i| {
                let t = -2.0 * core::f64::consts::PI * i as f64 / k as f64;
                V3::new(a + r * scale * t.cos(), r * scale * t.sin(), h)
            })
            .collect();
        let want = if a == 0.0 {
            coaxial_disk(r, h)
        } else {
            offset_disk(r, h, a)
        };
        let s = polygon_contour(V3::default(), V3::new(0.0, 0.0, 1.0), &poly);
        assert!(
            (s - want).abs() < 1e-6 * want,
            "contour {s} vs disk closed form {want}"
        );
    }
}

#[test]
fn quadrature_and_contour_agree_on_random_clipped_poses() {
    let mut rng = Rng(0x5EED_0003);
    let mut clipped = 0;
    for _ in 0..150 {
        let pose = generic_pose(&mut rng, 0.2);
        let q = polygon_quadrature(pose.p, pose.n, &pose.poly);
        let s = polygon_contour(pose.p, pose.n, &pose.poly);
        assert!((q - s).abs() < 1e-9, "quadrature {q} vs contour {s}");
        if pose.poly.iter().any(|v| v.dot(pose.n) < 0.0)
            && pose.poly.iter().any(|v| v.dot(pose.n) > 0.0)
        {
            clipped += 1;
        }
    }
    assert!(
        clipped > 20,
        "too few straddling poses exercised: {clipped}"
    );
}

#[test]
fn oracle_published_cases() {
    let p = V3::default();
    let n = V3::new(0.0, 0.0, 1.0);
    assert!((howell_corner(1.0, 1.0, 1.0) - 0.1385316060).abs() < 1e-10);
    assert!((howell_corner(2.0, 1.0, 1.0) - 0.1673750099).abs() < 1e-10);
    assert!((howell_corner(0.5, 0.5, 1.0) - 0.0598641176).abs() < 1e-10);
    assert!((offset_disk(1.0, 1.0, 1.0) - 0.2763932023).abs() < 1e-10);
    assert!((offset_disk(0.1, 1.0, 5.0) - 1.480362766e-5).abs() < 1e-14);
    let half = [
        V3::new(-0.5, 1.0, -0.5),
        V3::new(0.5, 1.0, -0.5),
        V3::new(0.5, 1.0, 0.5),
        V3::new(-0.5, 1.0, 0.5),
    ];
    assert!((polygon_quadrature(p, n, &half) - 0.0278553824).abs() < 1e-9);
    assert!(
        (kernel(p, n, V3::new(0.0, 0.0, 1.0), V3::new(0.0, 0.0, -1.0))
            - 1.0 / core::f64::consts::PI)
            .abs()
            < 1e-15
    );
}
