//! The point kernel against its own formula in f64, at every scale.

mod common;
use common::oracle::kernel;
use common::{Rng, assert_close, at_cosine, ulp32, v32, v64};
use formfactor::{Vec3, point_to_point};

#[test]
fn random_pairs_match_the_f64_formula() {
    let mut rng = Rng(0x0B0B_0001);
    let mut zeros = 0;
    for _ in 0..5000 {
        let p = v32(rng.direction().scale(rng.range(0.0, 3.0)));
        let q = v32(rng.direction().scale(rng.range(0.1, 3.0)));
        let (np, nq) = (
            v32(rng.direction().scale(rng.range(0.1, 10.0))),
            v32(rng.direction()),
        );
        if p == q {
            continue;
        }
        let got = point_to_point(p, np, q, nq).unwrap();
        let want = kernel(v64(p), v64(np), v64(q), v64(nq));
        if want == 0.0 {
            zeros += 1;
            assert_eq!(got, 0.0, "facing away must be exactly 0");
        } else {
            // The documented bound: 16 ulp of the exact value.
            assert_close(got, want, 0.0, 16.0 * ulp32(want), &(p, np, q, nq));
        }
    }
    // Both surfaces face each other in about a quarter of random pairs.
    assert!(zeros > 3000 && zeros < 4500, "{zeros}");
}

#[test]
fn grazing_angles_keep_their_accuracy() {
    // cos θr and cos θs from 1e-1 down to 1e-6: the compensated dot
    // products keep the 16-ulp bound where plain f32 ones lose 1/cos.
    let mut rng = Rng(0x0B0B_0002);
    let mut worst = 0.0_f64;
    for _ in 0..5000 {
        let p = v32(rng.direction().scale(rng.range(0.0, 2.0)));
        let d = rng.direction();
        let q = v32(v64(p).add(d.scale(rng.range(0.1, 3.0))));
        let (cr, cs) = (
            10f64.powf(rng.range(-6.0, -1.0)),
            10f64.powf(rng.range(-6.0, 0.0)),
        );
        let np = v32(at_cosine(&mut rng, d, cr).scale(rng.range(0.1, 10.0)));
        let nq = v32(at_cosine(&mut rng, d.scale(-1.0), cs));
        let got = point_to_point(p, np, q, nq).unwrap();
        let want = kernel(v64(p), v64(np), v64(q), v64(nq));
        if want == 0.0 {
            assert_eq!(got, 0.0);
            continue;
        }
        worst = worst.max((got as f64 - want).abs() / ulp32(want));
        assert_close(got, want, 0.0, 16.0 * ulp32(want), &(p, np, q, nq));
    }
    println!("point_to_point at grazing angles: worst {worst:.2} ulp");
}

#[test]
fn scale_invariance_of_the_density() {
    // K scales as 1/length²: exact under power-of-two scaling.
    let (p, np, q, nq) = (
        Vec3::ZERO,
        Vec3::new(0.3, 0.1, 1.0),
        Vec3::new(0.4, -0.2, 1.3),
        Vec3::new(-0.2, 0.1, -1.0),
    );
    let base = point_to_point(p, np, q, nq).unwrap();
    for k in [-40, -10, 10, 40] {
        let s = 2.0_f32.powi(k);
        let got = point_to_point(p * s, np, q * s, nq).unwrap();
        assert_eq!(got, base / (s * s), "scale 2^{k}");
    }
    // Huge separations: |d|² would overflow, the kernel does not.
    let far = point_to_point(
        Vec3::new(-1e18, 0.0, 0.0),
        Vec3::X,
        Vec3::new(1e18, 0.0, 0.0),
        -Vec3::X,
    )
    .unwrap();
    assert_close(
        far,
        1.0 / (core::f64::consts::PI * 4e36),
        1e-6,
        0.0,
        &"2e18 apart",
    );
    // Beyond the f32 range the value rounds to 0, never NaN.
    let gone = point_to_point(
        Vec3::new(-1e38, 0.0, 0.0),
        Vec3::X,
        Vec3::new(1e38, 0.0, 0.0),
        -Vec3::X,
    )
    .unwrap();
    assert_eq!(gone, 0.0);
}

#[test]
fn edge_on_is_zero() {
    // The source lies in the receiver's plane: cos θr = 0 exactly.
    assert_eq!(
        point_to_point(Vec3::ZERO, Vec3::Z, Vec3::X, -Vec3::X).unwrap(),
        0.0
    );
    assert_eq!(
        point_to_point(Vec3::ZERO, Vec3::X, Vec3::X, Vec3::Z).unwrap(),
        0.0
    );
}
