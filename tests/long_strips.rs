//! Long strips are valid polygons: [`Error::ZeroArea`] means no area within
//! the rounding of the crate's own vector-area sum, not an area that is
//! small against the extent squared.

use formfactor::{Error, Vec3, point_to_polygon};

/// The form factor from an element at the origin with normal +z to an
/// infinitely long strip along x whose cross-section runs from `a` to `b`
/// in the (y, z) plane, both in front of the element: the two-dimensional
/// closed form `F = ½ |sin φ_b − sin φ_a|`, `sin φ = y / √(y² + z²)`, `φ`
/// measured from the element's normal.
fn infinite_strip(a: (f64, f64), b: (f64, f64)) -> f64 {
    let s = |(y, z): (f64, f64)| y / (y * y + z * z).sqrt();
    0.5 * (s(b) - s(a)).abs()
}

/// The strip `x ∈ [−l, l]` over the cross-section `a → b`, listed so that
/// its front faces the origin (decided in `f64` from the cross-section).
fn strip(l: f32, a: (f32, f32), b: (f32, f32)) -> [Vec3; 4] {
    // Normal of (−l,a),(−l,b),(l,b),(l,a): (0, 2l dz, −2l dy); the
    // origin is in front when (0 − a) · normal > 0.
    let (dy, dz) = (f64::from(b.0 - a.0), f64::from(b.1 - a.1));
    let facing = -f64::from(a.0) * dz + f64::from(a.1) * dy > 0.0;
    let (a, b) = if facing { (a, b) } else { (b, a) };
    [
        Vec3::new(-l, a.0, a.1),
        Vec3::new(-l, b.0, b.1),
        Vec3::new(l, b.0, b.1),
        Vec3::new(l, a.0, a.1),
    ]
}

fn check(name: &str, a: (f32, f32), b: (f32, f32)) {
    // 2e7 × 1 (exactly representable); the ends, 1e7 away, take about
    // 1e-14 off the infinite strip's value.
    let poly = strip(1.0e7, a, b);
    let expected = infinite_strip(
        (f64::from(a.0), f64::from(a.1)),
        (f64::from(b.0), f64::from(b.1)),
    );
    match point_to_polygon(Vec3::ZERO, Vec3::Z, &poly) {
        Ok(f) => assert!(
            (f64::from(f) - expected).abs() <= 2e-6 * expected,
            "{name}: got {f}, expected {expected}, error {:e}",
            (f64::from(f) - expected) / expected
        ),
        Err(e) => panic!("{name}: {poly:?} refused with {e:?}, expected {expected}"),
    }
}

#[test]
fn long_parallel_strip_overhead_is_accepted() {
    check("parallel strip", (0.0, 1.0), (1.0, 1.0));
}

#[test]
fn long_perpendicular_strip_on_the_horizon_is_accepted() {
    check("perpendicular strip", (1.0, 0.0), (1.0, 1.0));
}

#[test]
fn long_strip_at_110_degrees_is_accepted() {
    // A unit cross-section from (0.2, 1) at 110° to the receiver's plane.
    let (c, s) = (110.0_f32.to_radians().cos(), 110.0_f32.to_radians().sin());
    check("strip at 110°", (0.2, 1.0), (0.2 + c, 1.0 + s));
}

#[test]
fn strip_of_the_most_extreme_aspect_is_still_accepted() {
    // 2^40 × 2^-20 (aspect 2^60), all coordinates exact.
    let l = 549_755_813_888.0_f32; // 2^39
    let w = 9.536_743e-7_f32; // 2^-20
    let poly = strip(l, (0.0, 1.0), (w, 1.0));
    let expected = infinite_strip((0.0, 1.0), (f64::from(w), 1.0));
    let f = point_to_polygon(Vec3::ZERO, Vec3::Z, &poly).expect("a valid strip");
    assert!(
        (f64::from(f) - expected).abs() <= 2e-6 * expected,
        "got {f}, expected {expected}"
    );
}

#[test]
fn collinear_vertices_are_still_zero_area() {
    // Truly degenerate input keeps its error: three points on one line.
    let line = [
        Vec3::new(-1.0e7, 0.0, 1.0),
        Vec3::new(0.0, 0.0, 1.0),
        Vec3::new(1.0e7, 0.0, 1.0),
    ];
    assert_eq!(
        point_to_polygon(Vec3::ZERO, Vec3::Z, &line),
        Err(Error::ZeroArea)
    );
}

#[test]
fn area_within_the_rounding_of_its_own_sum_is_zero_area() {
    // Points of the line y = x / 10, rounded to f32: their vector area is
    // a few ε of the products it is summed from, so it is rounding.
    let rounded_line = [
        Vec3::new(0.0, 0.0, 1.0),
        Vec3::new(1.0, 0.1, 1.0),
        Vec3::new(2.0, 0.2, 1.0),
        Vec3::new(3.0, 0.3, 1.0),
    ];
    assert_eq!(
        point_to_polygon(Vec3::ZERO, Vec3::Z, &rounded_line),
        Err(Error::ZeroArea)
    );
}

#[test]
fn area_below_two_to_the_minus_100_of_the_extent_squared_is_zero_area() {
    // Width 1e-30 over an extent of 2 (aspect 2e30): exactly computed, but
    // below the documented 2⁻¹⁰⁰ floor of the scaled frame.
    let near_line = [
        Vec3::new(-1.0, 0.0, 1.0),
        Vec3::new(0.0, 1.0e-30, 1.0),
        Vec3::new(1.0, 0.0, 1.0),
        Vec3::new(0.5, 0.0, 1.0),
    ];
    assert_eq!(
        point_to_polygon(Vec3::ZERO, Vec3::Z, &near_line),
        Err(Error::ZeroArea)
    );
}
