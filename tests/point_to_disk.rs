//! The point-to-disk approximation against its own formula in f64, and
//! its model error against the exact disk form factor.

mod common;
use common::oracle::{coaxial_disk, disk_approx};
use common::{Rng, assert_close, at_cosine, ulp32, v32, v64};
use formfactor::{Unoccluded, Vec3, point_to_disk, point_to_disk_visible};

#[test]
fn random_disks_match_the_f64_formula() {
    let mut rng = Rng(0x0D15_0001);
    for _ in 0..5000 {
        let p = v32(rng.direction().scale(rng.range(0.0, 2.0)));
        let c = v32(rng.direction().scale(rng.range(0.1, 3.0)));
        let (np, nc) = (v32(rng.direction()), v32(rng.direction()));
        let area = rng.range(0.0, 4.0) as f32;
        if p == c {
            continue;
        }
        let got = point_to_disk(p, np, c, nc, area).unwrap();
        let want = disk_approx(v64(p), v64(np), v64(c), v64(nc), area as f64);
        assert!((0.0..=1.0).contains(&got));
        if want == 0.0 {
            assert_eq!(got, 0.0);
        } else {
            // The documented bound: 16 ulp + 2⁻²⁴.
            assert_close(
                got,
                want,
                0.0,
                16.0 * ulp32(want) + 2f64.powi(-24),
                &(p, np, c, nc, area),
            );
        }
    }
}

#[test]
fn grazing_angles_keep_their_accuracy() {
    let mut rng = Rng(0x0D15_0003);
    let mut worst = 0.0_f64;
    for _ in 0..5000 {
        let p = v32(rng.direction().scale(rng.range(0.0, 2.0)));
        let d = rng.direction();
        let c = v32(v64(p).add(d.scale(rng.range(0.05, 3.0))));
        let (cr, cs) = (
            10f64.powf(rng.range(-6.0, -1.0)),
            10f64.powf(rng.range(-6.0, 0.0)),
        );
        let np = v32(at_cosine(&mut rng, d, cr));
        let nc = v32(at_cosine(&mut rng, d.scale(-1.0), cs).scale(rng.range(0.1, 10.0)));
        // Areas from tiny to far larger than the distance squared.
        let area = 10f64.powf(rng.range(-4.0, 3.0)) as f32;
        let got = point_to_disk(p, np, c, nc, area).unwrap();
        let want = disk_approx(v64(p), v64(np), v64(c), v64(nc), area as f64);
        if want == 0.0 {
            assert_eq!(got, 0.0);
            continue;
        }
        worst = worst.max((got as f64 - want).abs() / ulp32(want));
        assert_close(
            got,
            want,
            0.0,
            16.0 * ulp32(want) + 2f64.powi(-24),
            &(p, np, c, nc, area),
        );
    }
    println!("point_to_disk at grazing angles: worst {worst:.2} ulp");
}

#[test]
fn exact_on_the_axis_of_a_parallel_disk() {
    let mut rng = Rng(0x0D15_0002);
    for _ in 0..200 {
        let (r, h) = (rng.range(0.01, 10.0), rng.range(0.01, 10.0));
        let area = (core::f64::consts::PI * r * r) as f32;
        let got = point_to_disk(
            Vec3::ZERO,
            Vec3::Z,
            Vec3::new(0.0, 0.0, h as f32),
            -Vec3::Z,
            area,
        )
        .unwrap();
        assert_close(got, coaxial_disk(r, h), 2e-6, 0.0, &(r, h));
    }
}

#[test]
fn extreme_areas_and_distances() {
    // A huge disk close by tends to 1, a tiny far one to A/(π d²).
    let f = point_to_disk(
        Vec3::ZERO,
        Vec3::Z,
        Vec3::new(0.0, 0.0, 1e-20),
        -Vec3::Z,
        1e30,
    )
    .unwrap();
    assert_eq!(f, 1.0);
    let f = point_to_disk(
        Vec3::ZERO,
        Vec3::Z,
        Vec3::new(0.0, 0.0, 1e10),
        -Vec3::Z,
        1e-10,
    )
    .unwrap();
    assert_close(
        f,
        1e-10 / (core::f64::consts::PI * 1e20),
        1e-6,
        0.0,
        &"tiny far",
    );
    // Below the smallest f32 the true value rounds to 0, which is what comes back.
    let f = point_to_disk(
        Vec3::ZERO,
        Vec3::Z,
        Vec3::new(0.0, 0.0, 1e20),
        -Vec3::Z,
        1e-30,
    )
    .unwrap();
    assert_eq!(f, 0.0);
    let f = point_to_disk(
        Vec3::new(0.0, 0.0, -3e38),
        Vec3::Z,
        Vec3::new(0.0, 0.0, 3e38),
        -Vec3::Z,
        3e38,
    )
    .unwrap();
    assert!(f > 0.0 && f < 1e-38, "{f}");
}

#[test]
fn visibility_scales_and_is_asked_once_with_the_centre() {
    let c = Vec3::new(0.2, 0.1, 1.0);
    let mut asked = Vec::new();
    let mut hook = |r: Vec3, s: Vec3| {
        asked.push((r, s));
        0.25
    };
    let f = point_to_disk_visible(Vec3::ZERO, Vec3::Z, c, -Vec3::Z, 0.5, &mut hook).unwrap();
    let plain = point_to_disk(Vec3::ZERO, Vec3::Z, c, -Vec3::Z, 0.5).unwrap();
    assert_eq!(f, 0.25 * plain);
    assert_eq!(asked, vec![(Vec3::ZERO, c)]);
    assert_eq!(
        point_to_disk_visible(Vec3::ZERO, Vec3::Z, c, -Vec3::Z, 0.5, &mut Unoccluded).unwrap(),
        plain
    );
    // Facing away: not asked.
    let mut count = 0;
    let mut counting = |_: Vec3, _: Vec3| {
        count += 1;
        1.0
    };
    assert_eq!(
        point_to_disk_visible(Vec3::ZERO, Vec3::Z, c, Vec3::Z, 0.5, &mut counting).unwrap(),
        0.0
    );
    assert_eq!(count, 0);
}
