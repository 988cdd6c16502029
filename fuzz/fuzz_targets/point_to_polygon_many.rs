//! `point_to_polygon_many` against `point_to_polygon`, receiver by
//! receiver.
//!
//! Raw input (any bits: up to 8 vertices, up to 24 receivers, one shared or
//! one normal each):
//! - the same `Err` decision as the scalar function: the error it returns
//!   for the first receiver that fails, or `Ok` when none does;
//! - after an `Err`, every output is `0.0`; after `Ok`, every output is
//!   finite, in `[0, 1]`, and exactly `0.0` where the scalar function's is
//!   exactly `0.0` because the receiver is behind the source or the source
//!   wholly behind the tangent plane (decided identically);
//!
//! Constructed pose (`build_pose`, then up to 24 receivers moved from its
//! receiver on the grid, each with its own normal, or the pose's normal
//! shared):
//! - every output within the documented accuracy of the `f64` oracle
//!   (`contract_tolerance`), like the scalar function's;
//! - the source turned round gives exactly `0.0` everywhere.
#![no_main]

use arbitrary::Arbitrary;
use formfactor::{Argument, Error, Vec3, point_to_polygon, point_to_polygon_many};
use formfactor_fuzz::{
    PoseParams, RawPolygon, build_pose, contract_tolerance, grid_translation, pose_exponent, vec,
};
use libfuzzer_sys::fuzz_target;

/// The target's input.
#[derive(Arbitrary, Clone, Debug, PartialEq)]
pub struct Input {
    /// Raw receivers and normals.
    receivers: Vec<([u32; 3], [u32; 3])>,
    /// One shared normal (the first receiver's) instead of one each.
    shared: bool,
    /// The raw polygon.
    raw: RawPolygon,
    /// The pose valid by construction, and its receivers' offsets (grid
    /// translations scaled down by 2⁻⁴) and normals.
    pose: PoseParams,
    moves: Vec<([u32; 3], [u32; 3])>,
}

const MAX_RECEIVERS: usize = 24;

fn raw_checks(input: &Input) {
    let (buf, len) = input.raw.vertices();
    let poly = &buf[..len];
    let ps: Vec<Vec3> = input
        .receivers
        .iter()
        .take(MAX_RECEIVERS)
        .map(|r| vec(r.0))
        .collect();
    let all: Vec<Vec3> = input
        .receivers
        .iter()
        .take(MAX_RECEIVERS)
        .map(|r| vec(r.1))
        .collect();
    let ns: &[Vec3] = if input.shared {
        all.get(..1).unwrap_or(&[])
    } else {
        &all
    };
    let normal = |i: usize| if ns.len() == 1 { ns[0] } else { ns[i] };
    let mut out = vec![f32::NAN; ps.len()];
    let got = point_to_polygon_many(&ps, ns, poly, &mut out);
    let ctx = format!("point_to_polygon_many({ps:?}, {ns:?}, {poly:?}) = {got:?}, {out:?}");
    if ns.is_empty() && !ps.is_empty() {
        assert_eq!(
            got.map_err(|e| (e.error, e.argument)),
            Err((Error::LengthMismatch, Argument::ReceiverNormals)),
            "{ctx}"
        );
        return;
    }
    // The scalar decision: the first receiver's error, or the source's.
    let scalar: Vec<Result<f32, Error>> = (0..ps.len())
        .map(|i| point_to_polygon(ps[i], normal(i), poly))
        .collect();
    let want = match scalar.iter().find_map(|r| r.err()) {
        Some(e) => Err(e),
        None if ps.is_empty() => {
            // No receiver: the source's own error, as seen by a valid one.
            point_to_polygon(Vec3::ZERO, Vec3::Z, poly).map(|_| ())
        }
        None => Ok(()),
    };
    assert_eq!(got.map_err(|e| e.error), want, "{ctx}");
    // The place: a receiver's own error at its index (its normal's index,
    // 0 for a shared one), the source's at none.
    if let Err(e) = got {
        let first = scalar.iter().position(|r| r.is_err());
        match e.argument {
            Argument::Receivers => assert_eq!(e.index, first, "{ctx}"),
            Argument::ReceiverNormals => {
                let k = if ns.len() == 1 { Some(0) } else { first };
                assert_eq!(e.index, k, "{ctx}");
            }
            Argument::Vertices => assert_eq!(e.index, None, "{ctx}"),
            other => panic!("{other:?}: {ctx}"),
        }
    }
    match got {
        Err(_) => assert!(out.iter().all(|&f| f.to_bits() == 0), "{ctx}"),
        Ok(()) => {
            for (i, (&f, s)) in out.iter().zip(&scalar).enumerate() {
                assert!(
                    f.is_finite() && (0.0..=1.0).contains(&f),
                    "receiver {i}: {ctx}"
                );
                let s = s.expect("checked above");
                // A structural zero of the scalar function: both sides are
                // decided by the same arithmetic.
                if s == 0.0 && structural_zero(ps[i], normal(i), poly) {
                    assert_eq!(f.to_bits(), 0, "receiver {i}: {ctx}");
                }
            }
        }
    }
}

/// Whether the scalar function's zero is structural, judged in `f64` with
/// a margin (receiver clearly behind the source, or every vertex clearly
/// behind the tangent plane).
fn structural_zero(p: Vec3, n: Vec3, poly: &[Vec3]) -> bool {
    let q = formfactor_fuzz::poly64(poly);
    let p64 = formfactor_fuzz::v64(p);
    let n64 = formfactor_fuzz::v64(n).unit();
    let m = formfactor_fuzz::v64(formfactor_fuzz::newell_normal(poly));
    let reach = formfactor_fuzz::reach(poly, p).max(1e-30);
    let side: f64 = q.iter().map(|v| m.dot(v.sub(p64))).sum::<f64>() / (q.len() as f64 * reach);
    let top = q
        .iter()
        .map(|v| n64.dot(v.sub(p64)))
        .fold(f64::NEG_INFINITY, f64::max)
        / reach;
    side.is_finite() && top.is_finite() && (side > 1e-4 || top < -1e-4)
}

fn pose_checks(input: &Input) {
    let pose = build_pose(&input.pose);
    let poly = pose.vertices();
    let e = pose_exponent(&input.pose);
    let mut ps = vec![pose.p];
    let mut ns = vec![pose.n];
    for (t, nb) in input.moves.iter().take(MAX_RECEIVERS - 1) {
        // Moved by up to a quarter of the pose's size, on the grid.
        let d = grid_translation(*t, e.saturating_sub(6));
        let p = pose.p + d;
        let n = vec(*nb);
        if !(n.is_finite() && n.length_squared() > 1e-6 && n.length_squared() < 1e6) {
            continue;
        }
        // Still strictly in front of the source.
        let m = pose.m;
        if !(poly.iter().all(|&v| m.dot(p - v) > 0.01 * (p - v).length())) {
            continue;
        }
        ps.push(p);
        ns.push(n);
    }
    let shared = input.shared;
    let ns_used: &[Vec3] = if shared { &ns[..1] } else { &ns };
    let mut out = vec![f32::NAN; ps.len()];
    point_to_polygon_many(&ps, ns_used, poly, &mut out).expect("valid pose");
    for (i, (&p, &f)) in ps.iter().zip(&out).enumerate() {
        let n = if shared { ns[0] } else { ns[i] };
        let (want, tol, _) = contract_tolerance(p, n, poly);
        assert!(
            (f64::from(f) - want).abs() <= tol,
            "receiver {i}: {f:e} vs oracle {want:e} (tolerance {tol:e}) for p {p:?}, n {n:?}, \
             poly {poly:?}"
        );
    }
    // Turned round: the receivers are behind it.
    let rev: Vec<Vec3> = poly.iter().rev().copied().collect();
    point_to_polygon_many(&ps, ns_used, &rev, &mut out).expect("valid pose");
    assert!(out.iter().all(|&f| f.to_bits() == 0), "reversed: {out:?}");
}

fuzz_target!(|input: Input| {
    raw_checks(&input);
    pose_checks(&input);
});
