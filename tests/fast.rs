//! The `fast` module (feature `micromath`) against the accurate functions:
//! the documented bounds (1 % of the contour mass, 2 % relative for the
//! point functions), identical dark
//! results and errors. `cargo test --features micromath --test fast -- --nocapture`
//! prints the measured worst case.
#![cfg(feature = "micromath")]

mod common;
use common::{Rng, generic_pose, to_f32};
use formfactor::{Error, Vec3, fast};

/// The documented bound of `fast::point_to_disk` and `fast::point_to_point`
/// relative to the accurate functions.
const FAST_POINT_REL: f32 = 0.02;

#[test]
fn within_the_documented_bound_of_the_accurate_functions() {
    let mut rng = Rng(0xFA57_0001);
    let (mut worst, mut worst_disk, mut worst_kernel) = (0.0_f32, 0.0_f32, 0.0_f32);
    for _ in 0..3000 {
        let pose = generic_pose(&mut rng, 0.2);
        let (p, n, poly) = to_f32(&pose);
        let exact = formfactor::point_to_polygon(p, n, &poly).unwrap();
        let approx = fast::point_to_polygon(p, n, &poly).unwrap();
        assert!((0.0..=1.0).contains(&approx));
        if exact == 0.0 {
            assert_eq!(approx, 0.0, "dark stays exactly dark");
            continue;
        }
        // micromath's atan2 error (≈2.8e-3 rad) and sqrt error apply to
        // each term of the contour sum, so the bound is relative to the sum
        // of the terms' magnitudes (the oracle's contour mass), which is
        // about F for sources in front and larger where terms cancel.
        let mass = common::oracle::polygon_contour_mass(
            common::v64(p),
            common::v64(n),
            &common::poly64(&poly),
        );
        let err = (approx - exact).abs() as f64;
        assert!(
            err <= 0.01 * mass + 1e-6,
            "{approx} vs {exact}, mass {mass}"
        );
        worst = worst.max((err / mass) as f32);
        let c = poly[0];
        let (d_exact, d_fast) = (
            formfactor::point_to_disk(p, n, c, -c, 0.1).unwrap(),
            fast::point_to_disk(p, n, c, -c, 0.1).unwrap(),
        );
        worst_disk = worst_disk.max((d_fast - d_exact).abs() / d_exact.max(1e-30));
        assert!(
            (d_fast - d_exact).abs() <= FAST_POINT_REL * d_exact + 1e-7,
            "disk {d_fast} vs {d_exact}"
        );
        let (k_exact, k_fast) = (
            formfactor::point_to_point(p, n, c, -c).unwrap(),
            fast::point_to_point(p, n, c, -c).unwrap(),
        );
        worst_kernel = worst_kernel.max((k_fast - k_exact).abs() / k_exact.max(1e-30));
        assert!(
            (k_fast - k_exact).abs() <= FAST_POINT_REL * k_exact + 1e-7,
            "kernel {k_fast} vs {k_exact}"
        );
    }
    println!(
        "fast: point_to_polygon worst error / contour mass {worst:.3e}; \
         point_to_disk worst relative {worst_disk:.3e}; point_to_point worst relative {worst_kernel:.3e}"
    );
}

#[test]
fn same_errors() {
    assert_eq!(
        fast::point_to_polygon(Vec3::ZERO, Vec3::Z, &[Vec3::Z]),
        Err(Error::TooFewVertices)
    );
    assert_eq!(
        fast::point_to_point(Vec3::ZERO, Vec3::ZERO, Vec3::Z, Vec3::Z),
        Err(Error::ZeroNormal)
    );
    assert_eq!(
        fast::point_to_disk(Vec3::ZERO, Vec3::Z, Vec3::Z, -Vec3::Z, -1.0),
        Err(Error::NegativeArea)
    );
    // Collinear vertices: a zero vector area, whose square root must be 0
    // with micromath too (its estimate of sqrt(0) is not).
    let line = [
        Vec3::new(0.0, 0.0, 1.0),
        Vec3::new(1.0, 0.0, 1.0),
        Vec3::new(2.0, 0.0, 1.0),
    ];
    assert_eq!(
        fast::point_to_polygon(Vec3::ZERO, Vec3::Z, &line),
        Err(Error::ZeroArea)
    );
    let sq = [
        Vec3::new(0.0, 0.0, 1.0),
        Vec3::new(0.0, 1.0, 1.0),
        Vec3::new(1.0, 1.0, 1.0),
        Vec3::new(1.0, 0.0, 1.0),
    ];
    let f = fast::point_to_polygon_disks(Vec3::ZERO, Vec3::Z, &sq, 4, &mut formfactor::Unoccluded)
        .unwrap();
    let g = formfactor::point_to_polygon_disks(
        Vec3::ZERO,
        Vec3::Z,
        &sq,
        4,
        &mut formfactor::Unoccluded,
    )
    .unwrap();
    assert!((f - g).abs() < 0.01 * g);
}
