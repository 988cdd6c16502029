//! `point_to_polygon_many` against the independent oracle and against the
//! scalar `point_to_polygon`: maps with a shared normal, rows with their
//! own normals (clipped ones included), exact zeros, the receivers that
//! take the scalar path, partial chunks and every error decision.
//!
//! `cargo test --release --test point_to_polygon_many -- --nocapture`
//! prints the measured figures.

mod common;
use common::{Rng, V3, assert_close, generic_pose, poly64, polygon_tolerance, v32, v64};
use formfactor::{Argument, Error, LocatedError, Vec3, point_to_polygon, point_to_polygon_many};

const SEED: u64 = 0x00F1_E1D5_2026_1215;

/// Checks every receiver of a batch against the oracle (the scalar
/// function's documented bound) and returns the largest difference from
/// the scalar function relative to that bound, and the number of clipped
/// receivers.
fn check_batch(ps: &[Vec3], ns: &[Vec3], poly: &[Vec3]) -> (f64, usize) {
    let mut out = vec![f32::NAN; ps.len()];
    point_to_polygon_many(ps, ns, poly, &mut out).expect("valid batch");
    let q = poly64(poly);
    let mut worst = 0.0_f64;
    let mut clipped = 0;
    for (i, (&p, &f)) in ps.iter().zip(&out).enumerate() {
        let n = if ns.len() == 1 { ns[0] } else { ns[i] };
        let (want, bound) = polygon_tolerance(v64(p), v64(n), &q);
        assert!(
            (0.0..=1.0).contains(&f),
            "receiver {i}: {f} for {p:?} {n:?} {poly:?}"
        );
        assert_close(f, want, 0.0, bound, &(i, p, n, poly));
        let scalar = point_to_polygon(p, n, poly).expect("valid");
        worst = worst.max((f as f64 - scalar as f64).abs() / bound);
        if poly.iter().any(|&v| n.dot(v - p) < 0.0) && f > 0.0 {
            clipped += 1;
        }
    }
    (worst, clipped)
}

/// Receivers scattered about the origin with their own normals.
fn scatter(rng: &mut Rng, count: usize, spread: f64) -> (Vec<Vec3>, Vec<Vec3>) {
    let ps = (0..count)
        .map(|_| {
            v32(V3::new(
                rng.range(-spread, spread),
                rng.range(-spread, spread),
                rng.range(-spread, spread),
            ))
        })
        .collect();
    let ns = (0..count).map(|_| v32(rng.direction())).collect();
    (ps, ns)
}

#[test]
fn rows_with_their_own_normals_match_the_oracle() {
    println!("seed {SEED:#x}");
    let mut rng = Rng(SEED);
    let (mut worst, mut clipped, mut total) = (0.0_f64, 0, 0);
    for _ in 0..120 {
        let pose = generic_pose(&mut rng, 0.0);
        let poly: Vec<Vec3> = pose.poly.iter().map(|&v| v32(v)).collect();
        let count = 1 + (rng.next_u64() % 40) as usize;
        let (ps, ns) = scatter(&mut rng, count, 0.3);
        let (w, c) = check_batch(&ps, &ns, &poly);
        worst = worst.max(w);
        clipped += c;
        total += count;
    }
    println!(
        "rows: {total} receivers, {clipped} clipped; largest difference from the scalar \
         function {worst:.3} of the documented bound"
    );
    assert!(
        clipped * 10 > total,
        "too few clipped receivers: {clipped} of {total}"
    );
}

#[test]
fn maps_with_a_shared_normal_match_the_oracle() {
    let mut rng = Rng(SEED ^ 2);
    let mut worst = 0.0_f64;
    for _ in 0..60 {
        let pose = generic_pose(&mut rng, 0.0);
        let poly: Vec<Vec3> = pose.poly.iter().map(|&v| v32(v)).collect();
        let n = v32(pose.n);
        // A grid in the receiver's tangent plane.
        let (u, w) = common::frame(pose.n);
        let ps: Vec<Vec3> = (0..37)
            .map(|i| {
                let (a, b) = ((i % 7) as f64 * 0.1 - 0.3, (i / 7) as f64 * 0.1 - 0.3);
                v32(u.scale(a).add(w.scale(b)))
            })
            .collect();
        worst = worst.max(check_batch(&ps, &[n], &poly).0);
    }
    println!("maps: largest difference from the scalar function {worst:.3} of the bound");
}

#[test]
fn tiny_far_sources_keep_their_relative_accuracy() {
    let mut rng = Rng(SEED ^ 3);
    let mut worst = 0.0_f64;
    for k in 0..40 {
        let size = 10f64.powf(-1.0 - 5.0 * (k as f64 / 40.0));
        let pose = generic_pose(&mut rng, 0.0);
        let centre = pose
            .poly
            .iter()
            .fold(V3::default(), |a, &v| a.add(v))
            .scale(1.0 / pose.poly.len() as f64);
        let poly: Vec<Vec3> = pose
            .poly
            .iter()
            .map(|&v| v32(centre.add(v.sub(centre).scale(size))))
            .collect();
        let (ps, _) = scatter(&mut rng, 24, 0.05);
        let towards = v32(centre);
        let mut out = vec![0.0; ps.len()];
        point_to_polygon_many(&ps, &[towards], &poly, &mut out).unwrap();
        for (&p, &f) in ps.iter().zip(&out) {
            let want = common::oracle::polygon_contour(v64(p), v64(towards), &poly64(&poly));
            if want > 0.0 {
                let rel = (f as f64 - want).abs() / want;
                worst = worst.max(rel);
                assert!(rel < 2e-6, "size {size:e}: {f:e} vs {want:e} ({rel:e})");
            }
        }
    }
    println!("tiny far sources: worst relative error {worst:.3e}");
}

#[test]
fn exact_zeros_are_exact() {
    let square = [
        Vec3::new(-0.5, -0.5, 1.0),
        Vec3::new(-0.5, 0.5, 1.0),
        Vec3::new(0.5, 0.5, 1.0),
        Vec3::new(0.5, -0.5, 1.0),
    ];
    // Behind the source (above z = 1), in its plane, and with the source
    // wholly behind the tangent plane.
    let ps = [
        Vec3::new(0.0, 0.0, 2.0),
        Vec3::new(0.3, 0.1, 1.5),
        Vec3::new(3.0, 0.0, 1.0),
        Vec3::new(0.0, 0.0, 0.0),
        Vec3::new(0.6, 0.0, 0.0),
        Vec3::new(0.2, 0.2, 0.5),
        Vec3::new(0.0, 0.0, 0.999),
        Vec3::new(5.0, 5.0, 0.0),
        Vec3::new(0.0, 0.0, 0.0),
    ];
    let ns = [
        Vec3::Z,
        Vec3::Z,
        Vec3::X,
        -Vec3::Z,
        Vec3::new(1.0, 0.0, -1e-3),
        -Vec3::Z,
        -Vec3::Z,
        Vec3::new(1.0, 1.0, 0.0),
        Vec3::Z,
    ];
    let mut out = [f32::NAN; 9];
    point_to_polygon_many(&ps, &ns, &square, &mut out).unwrap();
    for i in 0..8 {
        assert_eq!(out[i].to_bits(), 0, "receiver {i}: {}", out[i]);
        assert_eq!(point_to_polygon(ps[i], ns[i], &square).unwrap(), 0.0);
    }
    assert!((out[8] - 0.239_456_47).abs() < 1e-7, "{}", out[8]);
}

#[test]
fn receivers_the_lanes_leave_to_the_scalar_path_agree() {
    let square = [
        Vec3::new(-0.5, -0.5, 1.0),
        Vec3::new(-0.5, 0.5, 1.0),
        Vec3::new(0.5, 0.5, 1.0),
        Vec3::new(0.5, -0.5, 1.0),
    ];
    let ps = [
        // An edge's line passes through the receiver (compensated moment).
        Vec3::new(0.5, -3.0, 1.0 - 1e-7),
        Vec3::new(-0.5, 2.0, 1.0 - 1e-6),
        // A receiver almost on a vertex (tiny lengths).
        Vec3::new(0.5, 0.5, 1.0 - 1e-20),
        // Close under an edge: long arcs (halved).
        Vec3::new(0.49, 0.0, 0.99),
        Vec3::new(0.0, 0.0, 0.999),
        // Ordinary receivers in the same chunk.
        Vec3::new(0.0, 0.0, 0.0),
        Vec3::new(0.2, -0.1, 0.3),
        Vec3::new(0.7, 0.1, 0.9),
    ];
    let ns = [
        Vec3::Z,
        Vec3::new(0.0, 1.0, 1.0),
        Vec3::new(0.3, 0.2, 1.0),
        Vec3::new(1.0, 0.0, 1.0),
        Vec3::Z,
        Vec3::Z,
        Vec3::new(1.0e-40, 1.0e-40, 2.0e-40),
        Vec3::new(1.0, 0.0, 0.2),
    ];
    let mut out = [f32::NAN; 8];
    point_to_polygon_many(&ps, &ns, &square, &mut out).unwrap();
    let q = poly64(&square);
    for i in 0..ps.len() {
        let (want, bound) = polygon_tolerance(v64(ps[i]), v64(ns[i]), &q);
        assert_close(out[i], want, 0.0, bound, &(i, ps[i], ns[i]));
        let scalar = point_to_polygon(ps[i], ns[i], &square).unwrap();
        assert!(
            (out[i] - scalar).abs() as f64 <= bound,
            "{i}: {} vs {scalar}",
            out[i]
        );
    }
    // Scenes at the ends of the f32 range (prescaled and subnormal frames).
    for scale in [1.0e36_f32, 1.0e-38, 1.0e-42] {
        let sq: Vec<Vec3> = square.iter().map(|&v| v * scale).collect();
        let ps: Vec<Vec3> = ps.iter().skip(5).map(|&p| p * scale).collect();
        let mut out = [f32::NAN; 3];
        point_to_polygon_many(&ps, &ns[5..], &sq, &mut out).unwrap();
        for i in 0..3 {
            let scalar = point_to_polygon(ps[i], ns[5 + i], &sq).unwrap();
            assert!(
                out[i].is_finite() && (out[i] - scalar).abs() < 1e-6,
                "{scale:e} {i}: {} vs {scalar}",
                out[i]
            );
        }
    }
}

#[test]
fn every_partial_chunk_matches_the_scalar_function() {
    let tri = [
        Vec3::new(-1.0, -1.0, 2.0),
        Vec3::new(1.0, -1.0, 2.0),
        Vec3::new(0.0, 1.5, 2.0),
    ];
    let tri: Vec<Vec3> = tri.iter().rev().copied().collect();
    for count in 0..=35 {
        let ps: Vec<Vec3> = (0..count)
            .map(|i| Vec3::new(0.13 * i as f32 - 2.0, 0.05 * i as f32, 0.0))
            .collect();
        let mut out = vec![f32::NAN; count];
        point_to_polygon_many(&ps, &[Vec3::new(0.1, 0.0, 1.0)], &tri, &mut out).unwrap();
        for (i, &p) in ps.iter().enumerate() {
            let n = Vec3::new(0.1, 0.0, 1.0);
            let s = point_to_polygon(p, n, &tri).unwrap();
            let (want, bound) = polygon_tolerance(v64(p), v64(n), &poly64(&tri));
            assert_close(out[i], want, 0.0, bound, &(count, i));
            let (eb, es) = ((out[i] as f64 - want).abs(), (s as f64 - want).abs());
            assert!(
                eb <= 8.0 * es.max(common::ulp32(want)),
                "{count} {i}: {} vs {s}, oracle {want}",
                out[i]
            );
            assert!(s > 0.0);
        }
    }
}

#[test]
fn errors_are_the_scalar_functions_and_leave_zeros() {
    let square = [
        Vec3::new(-0.5, -0.5, 1.0),
        Vec3::new(-0.5, 0.5, 1.0),
        Vec3::new(0.5, 0.5, 1.0),
        Vec3::new(0.5, -0.5, 1.0),
    ];
    let ps = [
        Vec3::ZERO,
        Vec3::new(0.1, 0.0, 0.0),
        Vec3::new(0.2, 0.0, 0.0),
    ];
    let ns = [Vec3::Z, Vec3::Z, Vec3::Z];
    let run = |ps: &[Vec3], ns: &[Vec3], v: &[Vec3], len: usize| {
        let mut out = vec![f32::NAN; len];
        let r = point_to_polygon_many(ps, ns, v, &mut out);
        assert!(out.iter().all(|&f| !f.is_nan()), "{out:?}");
        if r.is_err() {
            assert!(out.iter().all(|&f| f == 0.0), "{out:?}");
        }
        r
    };
    let mismatch = |argument| LocatedError {
        error: Error::LengthMismatch,
        argument,
        index: None,
    };
    assert_eq!(run(&ps, &ns, &square, 2), Err(mismatch(Argument::Out)));
    assert_eq!(run(&ps, &ns[..1], &square, 2), Err(mismatch(Argument::Out)));
    assert_eq!(
        run(&ps, &ns[..2], &square, 3),
        Err(mismatch(Argument::ReceiverNormals))
    );
    assert_eq!(
        run(&ps, &[], &square, 3),
        Err(mismatch(Argument::ReceiverNormals))
    );
    assert_eq!(run(&ps, &ns, &square, 3), Ok(()));
    assert_eq!(run(&ps, &ns[..1], &square, 3), Ok(()));
    assert_eq!(run(&[], &[], &square, 0), Ok(()));
    // The first failing receiver's error, in the scalar function's order.
    let mut bad = ps;
    bad[1].y = f32::NAN;
    let mut zero_n = ns;
    zero_n[2] = Vec3::ZERO;
    assert_eq!(
        run(&bad, &zero_n, &square, 3),
        Err(at(Error::NonFinite, Argument::Receivers, 1))
    );
    assert_eq!(
        run(&ps, &zero_n, &square, 3),
        Err(at(Error::ZeroNormal, Argument::ReceiverNormals, 2))
    );
    let mut nan_n = ns;
    nan_n[1].z = f32::NAN;
    assert_eq!(
        run(&ps, &nan_n, &square, 3),
        Err(at(Error::NonFinite, Argument::ReceiverNormals, 1))
    );
    assert_eq!(
        run(&ps, &[Vec3::ZERO], &square, 3),
        Err(at(Error::ZeroNormal, Argument::ReceiverNormals, 0))
    );
    assert_eq!(
        run(&ps, &[Vec3::new(f32::INFINITY, 0.0, 0.0)], &square, 3),
        Err(at(Error::NonFinite, Argument::ReceiverNormals, 0))
    );
    // Source errors, as the scalar function reports them.
    let line = [Vec3::ZERO, Vec3::X, Vec3::X * 2.0];
    let bent = [
        Vec3::new(-0.5, -0.5, 1.0),
        Vec3::new(-0.5, 0.5, 1.0),
        Vec3::new(0.5, 0.5, 1.3),
        Vec3::new(0.5, -0.5, 1.0),
    ];
    for v in [&square[..2], &line[..], &bent[..]] {
        let want = point_to_polygon(ps[0], ns[0], v).unwrap_err();
        assert_eq!(run(&ps, &ns, v, 3), Err(source(want)));
        assert_eq!(run(&[], &[], v, 0), Err(source(want)));
        // A receiver error before the source's plane is looked at.
        assert!(point_to_polygon(bad[1], ns[1], v).is_err());
    }
    assert_eq!(
        run(&bad[1..], &ns[1..], &line, 2),
        Err(at(
            point_to_polygon(bad[1], ns[1], &line).unwrap_err(),
            Argument::Receivers,
            0
        ))
    );
    let mut nan_v = square;
    nan_v[2].z = f32::NAN;
    assert_eq!(run(&ps, &ns, &nan_v, 3), Err(source(Error::NonFinite)));
    // The place in the message, and `?` into a plain `Error`.
    let e = run(&bad, &ns, &square, 3).unwrap_err();
    assert_eq!(e.to_string(), "receivers[1]: input is NaN or infinite");
    assert_eq!(Error::from(e), Error::NonFinite);
    assert_eq!(
        mismatch(Argument::Out).to_string(),
        "out: slice lengths do not match"
    );
}

/// Fuzz finding (`point_to_polygon_many` target): with a valid first
/// receiver, a later invalid one and a non-planar source, the batch
/// reported the later receiver's `NonFinite`; the scalar function fails on
/// the first receiver already, with `NonPlanar`.
#[test]
fn a_source_error_comes_at_the_first_valid_receiver() {
    let bent = [
        Vec3::new(-0.5, -0.5, 1.0),
        Vec3::new(-0.5, 0.5, 1.0),
        Vec3::new(0.5, 0.5, 1.3),
        Vec3::new(0.5, -0.5, 1.0),
    ];
    let ps = [Vec3::ZERO, Vec3::new(f32::NAN, 0.0, 0.0)];
    let mut out = [f32::NAN; 2];
    let first = point_to_polygon(ps[0], Vec3::Z, &bent);
    assert_eq!(first, Err(Error::NonPlanar));
    assert_eq!(
        point_to_polygon_many(&ps, &[Vec3::Z], &bent, &mut out),
        Err(source(Error::NonPlanar))
    );
    assert_eq!(out, [0.0, 0.0]);
    // The invalid receiver first: its own error.
    let ps = [ps[1], ps[0]];
    assert_eq!(
        point_to_polygon_many(&ps, &[Vec3::Z], &bent, &mut out),
        Err(at(Error::NonFinite, Argument::Receivers, 0))
    );
    let zero_first = [Vec3::ZERO, Vec3::Z];
    assert_eq!(
        point_to_polygon_many(&[Vec3::ZERO, Vec3::X], &zero_first, &bent, &mut out),
        Err(at(Error::ZeroNormal, Argument::ReceiverNormals, 0))
    );
}

fn at(error: Error, argument: Argument, index: usize) -> LocatedError {
    LocatedError {
        error,
        argument,
        index: Some(index),
    }
}

/// An error of the source polygon (the batch's `vertices`).
fn source(error: Error) -> LocatedError {
    LocatedError {
        error,
        argument: Argument::Vertices,
        index: None,
    }
}

/// Issue 16, finding 4: in a batch of 100 receivers, a bad receiver or a
/// bad normal is named by its index and its argument; a length mismatch by
/// the slice whose length is wrong.
#[test]
fn errors_name_the_receiver_and_the_argument() {
    let square = [
        Vec3::new(-0.5, -0.5, 1.0),
        Vec3::new(-0.5, 0.5, 1.0),
        Vec3::new(0.5, 0.5, 1.0),
        Vec3::new(0.5, -0.5, 1.0),
    ];
    let ps: Vec<Vec3> = (0..100)
        .map(|i| Vec3::new(0.01 * i as f32, 0.0, 0.0))
        .collect();
    let ns = vec![Vec3::Z; 100];
    let mut out = vec![0.0_f32; 100];
    assert_eq!(point_to_polygon_many(&ps, &ns, &square, &mut out), Ok(()));
    for k in [0, 7, 8, 73, 99] {
        let mut bad = ps.clone();
        bad[k].z = f32::INFINITY;
        assert_eq!(
            point_to_polygon_many(&bad, &ns, &square, &mut out),
            Err(at(Error::NonFinite, Argument::Receivers, k))
        );
        assert_eq!(
            point_to_polygon_many(&bad, &ns[..1], &square, &mut out),
            Err(at(Error::NonFinite, Argument::Receivers, k))
        );
        let mut bad_n = ns.clone();
        bad_n[k] = Vec3::ZERO;
        assert_eq!(
            point_to_polygon_many(&ps, &bad_n, &square, &mut out),
            Err(at(Error::ZeroNormal, Argument::ReceiverNormals, k))
        );
        bad_n[k].x = f32::NAN;
        assert_eq!(
            point_to_polygon_many(&ps, &bad_n, &square, &mut out),
            Err(at(Error::NonFinite, Argument::ReceiverNormals, k))
        );
        // The receiver before its normal, as point_to_polygon checks them.
        assert_eq!(
            point_to_polygon_many(&bad, &bad_n, &square, &mut out),
            Err(at(Error::NonFinite, Argument::Receivers, k))
        );
    }
    let mismatch = |argument| {
        Err(LocatedError {
            error: Error::LengthMismatch,
            argument,
            index: None,
        })
    };
    assert_eq!(
        point_to_polygon_many(&ps, &ns, &square, &mut out[..99]),
        mismatch(Argument::Out)
    );
    assert_eq!(
        point_to_polygon_many(&ps, &ns[..99], &square, &mut out),
        mismatch(Argument::ReceiverNormals)
    );
    assert_eq!(
        point_to_polygon_many(&ps, &ns, &square[..2], &mut out),
        Err(source(Error::TooFewVertices))
    );
}
