//! Every case of the published verification table
//! (`shared/reference/verification-cases.md`), against the crate: within
//! 2e-6 relative, or 1e-9 absolute where the value is below 1e-3.

mod common;
use common::assert_close;
use formfactor::{Vec3, point_to_disk, point_to_point, point_to_polygon};

const REL: f64 = 2e-6;
const ABS: f64 = 1e-9;

fn v(x: f32, y: f32, z: f32) -> Vec3 {
    Vec3::new(x, y, z)
}

fn check(poly: &[Vec3], want: f64) {
    let got = point_to_polygon(Vec3::ZERO, Vec3::Z, poly).expect("valid polygon");
    let abs = if want < 1e-3 { ABS } else { 0.0 };
    assert_close(got, want, REL, abs, &poly);
}

/// A value of exactly zero: the sign must come from the geometry.
fn check_zero(poly: &[Vec3]) {
    let got = point_to_polygon(Vec3::ZERO, Vec3::Z, poly).expect("valid polygon");
    assert_eq!(got, 0.0, "expected exactly 0 for {poly:?}");
}

fn unit_square_at(h: f32, side: f32) -> [Vec3; 4] {
    let s = side / 2.0;
    [v(-s, -s, h), v(-s, s, h), v(s, s, h), v(s, -s, h)]
}

#[test]
fn kernel_facing() {
    let k = point_to_point(Vec3::ZERO, Vec3::Z, v(0.0, 0.0, 1.0), -Vec3::Z).unwrap();
    assert_close(k, core::f64::consts::FRAC_1_PI, REL, 0.0, &"facing kernel");
}

#[test]
fn kernel_back_to_back_is_zero() {
    let k = point_to_point(Vec3::ZERO, Vec3::Z, v(0.0, 0.0, 1.0), Vec3::Z).unwrap();
    assert_eq!(k, 0.0);
}

#[test]
fn coaxial_disks() {
    for &(r, h, want) in &[
        (1.0_f32, 1.0_f32, 0.5),
        (0.1, 1.0, 0.00990099009901),
        (3.0, 1.0, 0.9),
    ] {
        let area = core::f32::consts::PI * r * r;
        let got = point_to_disk(Vec3::ZERO, Vec3::Z, v(0.0, 0.0, h), -Vec3::Z, area).unwrap();
        assert_close(got, want, REL, ABS, &(r, h));
    }
}

#[test]
fn off_axis_disks_follow_the_approximation_not_the_exact_value() {
    // The published approximation values, with the exact ones to show the
    // model error: 0.1666667 (exact 0.2763932), 1.478721e-5 (exact 1.480363e-5).
    for &(r, h, a, approx, exact) in &[
        (1.0_f32, 1.0_f32, 1.0_f32, 1.0 / 6.0, 0.2763932023),
        (0.1, 1.0, 5.0, 1.478721e-5, 1.480362766e-5),
    ] {
        let area = core::f32::consts::PI * r * r;
        let got = point_to_disk(Vec3::ZERO, Vec3::Z, v(a, 0.0, h), -Vec3::Z, area).unwrap();
        // The published approximation values carry 7 digits.
        assert_close(got, approx, 1e-6, 0.0, &(r, h, a));
        assert!(
            (got as f64 - exact).abs() > 1e-3 * exact,
            "approximation should differ from exact"
        );
    }
}

#[test]
fn corner_rectangles() {
    for &(a, b, c, want) in &[
        (1.0_f32, 1.0_f32, 1.0_f32, 0.1385316060),
        (2.0, 1.0, 1.0, 0.1673750099),
        (0.5, 0.5, 1.0, 0.0598641176),
    ] {
        check(
            &[v(0.0, 0.0, c), v(0.0, b, c), v(a, b, c), v(a, 0.0, c)],
            want,
        );
    }
}

#[test]
fn centred_unit_square() {
    check(&unit_square_at(1.0, 1.0), 0.2394564705);
}

#[test]
fn perpendicular_rectangle_with_edge_in_receiver_plane() {
    check(
        &[
            v(0.0, 1.0, 0.0),
            v(1.0, 1.0, 0.0),
            v(1.0, 1.0, 1.0),
            v(0.0, 1.0, 1.0),
        ],
        0.0557341970,
    );
}

#[test]
fn square_half_below_the_receiver_plane_is_clipped() {
    // An unclipped contour gives 0 here.
    check(
        &[
            v(-0.5, 1.0, -0.5),
            v(0.5, 1.0, -0.5),
            v(0.5, 1.0, 0.5),
            v(-0.5, 1.0, 0.5),
        ],
        0.0278553824,
    );
}

#[test]
fn square_wholly_below_the_receiver_plane_is_zero() {
    // An unclipped contour gives −0.0719582 here.
    check_zero(&[
        v(-0.5, 1.0, -1.5),
        v(0.5, 1.0, -1.5),
        v(0.5, 1.0, -0.5),
        v(-0.5, 1.0, -0.5),
    ]);
}

#[test]
fn square_behind_facing_up_is_zero() {
    // abs() of the contour would give 0.2394565.
    check_zero(&[
        v(-0.5, -0.5, -1.0),
        v(0.5, -0.5, -1.0),
        v(0.5, 0.5, -1.0),
        v(-0.5, 0.5, -1.0),
    ]);
}

#[test]
fn tiny_square() {
    check(&unit_square_at(1.0, 1e-3), 3.183097801e-7);
}

#[test]
fn huge_close_square() {
    check(&unit_square_at(1e-3, 1.0), 0.9999967268);
}

#[test]
fn reversed_square_is_zero() {
    let mut s = unit_square_at(1.0, 1.0);
    s.reverse();
    check_zero(&s);
}
