//! `point_to_polygon_disks` (the disk-sampling method) with a fuzzed
//! visibility hook, on raw bit patterns and on poses valid by
//! construction.
//!
//! Properties:
//! - errors as documented: `point_to_polygon`'s (the same error for the
//!   same polygon), `ZeroSubdivisions` for 0 (or the polygon's error: the
//!   docs give no order), and `InvalidVisibility` exactly when the hook
//!   returned a value outside `[0, 1]` or NaN, after which it is not asked
//!   again;
//! - `Ok` values are form factors; the hook is asked at most
//!   `(n − 2) · s²` times, always with the receiver itself and a finite
//!   disk centre;
//! - constructed poses: `Unoccluded` and a hook returning `1.0` give the
//!   same bits; a hook returning `0.0` gives exactly `0.0`; a constant
//!   hook `v` gives `v · F₁` within `2 q ε F₁` for convex sources (`q` the
//!   number of queries: the sum's rounding; a non-convex source's fan
//!   terms cancel, so its rounding is relative to their mass, which the
//!   target does not see: there, a form factor); the source reversed gives exactly `0.0`; a grid
//!   translation (the same geometry) changes nothing beyond `2 q ε F`;
//! - convergence: for a convex source wholly in front of the tangent plane
//!   (every vertex above it by `0.1` of its distance) and at least twice
//!   its extent away, 8 subdivisions are within 2 % of `point_to_polygon`
//!   (the docs: error about `1/s²`, 1 % at 8 on the unit square at
//!   height 1).
#![no_main]

use formfactor::{Error, Unoccluded, Vec3, point_to_polygon, point_to_polygon_disks};
use formfactor_fuzz::{
    EPS, bits, build_pose, f, grid_translation, heights, is_form_factor, polygon_input_error,
    pose_exponent, v64, vec,
};
use libfuzzer_sys::fuzz_target;

use formfactor_fuzz::inputs::DiskSamplingInput as Input;

/// One visibility query: receiver, disk centre, the answer given.
type Query = (Vec3, Vec3, f32);

/// Runs the disk sampling with a hook that answers from `answers` in turn,
/// and records what it was asked.
fn sample(
    p: Vec3,
    n: Vec3,
    poly: &[Vec3],
    s: u16,
    answers: &[f32],
) -> (Result<f32, Error>, Vec<Query>) {
    let mut asked = Vec::new();
    let mut hook = |r: Vec3, c: Vec3| {
        let v = answers[asked.len() % answers.len()];
        asked.push((r, c, v));
        v
    };
    let got = point_to_polygon_disks(p, n, poly, s, &mut hook);
    (got, asked)
}

fn check_queries(
    p: Vec3,
    poly: &[Vec3],
    s: u16,
    got: Result<f32, Error>,
    asked: &[Query],
    ctx: &str,
) {
    let max = poly.len().saturating_sub(2) * usize::from(s) * usize::from(s);
    assert!(asked.len() <= max, "{} queries > {max}: {ctx}", asked.len());
    for &(r, c, _) in asked {
        assert_eq!(bits(r), bits(p), "asked from {r:?}: {ctx}");
        assert!(c.is_finite(), "asked towards {c:?}: {ctx}");
    }
    let invalid = asked.iter().any(|&(_, _, v)| !(0.0..=1.0).contains(&v));
    match got {
        Err(Error::InvalidVisibility) => assert!(invalid, "no invalid answer: {ctx}"),
        _ => assert!(!invalid, "invalid answer not reported: {ctx}"),
    }
    if invalid {
        // Stops at the first invalid answer.
        let last = asked.last().map(|&(_, _, v)| v).unwrap_or(0.0);
        assert!(
            !(0.0..=1.0).contains(&last),
            "asked on after an invalid answer: {ctx}"
        );
    }
}

fn raw_checks(input: &Input) {
    let p = vec(input.receiver);
    let n = vec(input.normal);
    let (buf, len) = input.raw.vertices();
    let poly = &buf[..len];
    let s = u16::from(input.subdivisions % 9);
    let answers = input.visible.map(f);
    let (got, asked) = sample(p, n, poly, s, &answers);
    let ctx =
        format!("point_to_polygon_disks({p:?}, {n:?}, {poly:?}, {s}) = {got:?}, hook {answers:?}");
    // The polygon's own errors, as point_to_polygon reports them.
    let polygon_error = polygon_input_error(p, n, poly).or(point_to_polygon(p, n, poly).err());
    if s == 0 {
        // The docs give no order between ZeroSubdivisions and the polygon's.
        let e = got.expect_err(&ctx);
        assert!(
            e == Error::ZeroSubdivisions || Some(e) == polygon_error,
            "{e:?} not justified: {ctx}"
        );
        assert!(asked.is_empty(), "{ctx}");
        return;
    }
    if let Some(e) = polygon_error {
        assert_eq!(got, Err(e), "{ctx}");
        assert!(asked.is_empty(), "{ctx}");
        return;
    }
    check_queries(p, poly, s, got, &asked, &ctx);
    if let Ok(x) = got {
        assert!(is_form_factor(x), "{ctx}");
    }
}

fn pose_checks(input: &Input) {
    let pose = build_pose(&input.pose);
    let (p, n, poly) = (pose.p, pose.n, pose.vertices());
    let s = 1 + u16::from(input.subdivisions % 8);
    let ctx = format!("point_to_polygon_disks({p:?}, {n:?}, {poly:?}, {s})");
    let q_max = (poly.len() - 2) * usize::from(s) * usize::from(s);
    let budget = |x: f32| 2.0 * q_max as f64 * EPS * f64::from(x) + 1e-30;

    let f1 = point_to_polygon_disks(p, n, poly, s, &mut Unoccluded)
        .unwrap_or_else(|e| panic!("{e:?} for a valid pose: {ctx}"));
    assert!(is_form_factor(f1), "{ctx}");
    let (ones, asked) = sample(p, n, poly, s, &[1.0]);
    check_queries(p, poly, s, ones, &asked, &ctx);
    assert_eq!(ones, Ok(f1), "hook of ones vs Unoccluded: {ctx}");
    let (zeros, _) = sample(p, n, poly, s, &[0.0]);
    assert_eq!(zeros.map(f32::to_bits), Ok(0), "hook of zeros: {ctx}");
    let v = formfactor_fuzz::unit01(input.constant) as f32;
    let (fv, _) = sample(p, n, poly, s, &[v]);
    let fv = fv.unwrap_or_else(|e| panic!("{e:?} with visibility {v}: {ctx}"));
    let want = f64::from(v) * f64::from(f1);
    // The sum's rounding is relative to its terms' mass. A convex source's
    // fan has one orientation, so the mass is F; a non-convex one's terms
    // cancel (a hexagon seen nearly edge-on: F 1.7e-8 from terms near
    // 2e-6, seed 1798083049), and the target does not see their mass.
    if pose.convex {
        assert!(
            (f64::from(fv) - want).abs() <= budget(f1),
            "visibility {v}: {fv:e} vs {want:e}: {ctx}"
        );
    } else {
        assert!(is_form_factor(fv), "visibility {v}: {fv:e}: {ctx}");
    }

    let mut reversed = poly.to_vec();
    reversed.reverse();
    let back = point_to_polygon_disks(p, n, &reversed, s, &mut Unoccluded);
    assert_eq!(back.map(f32::to_bits), Ok(0), "reversed: {back:?}, {ctx}");

    let t = grid_translation(input.translate, pose_exponent(&input.pose));
    let moved: Vec<Vec3> = poly.iter().map(|&w| w + t).collect();
    let g = point_to_polygon_disks(p + t, n, &moved, s, &mut Unoccluded)
        .unwrap_or_else(|e| panic!("{e:?} translated by {t:?}: {ctx}"));
    assert!(
        (f64::from(g) - f64::from(f1)).abs() <= budget(f1.max(g)),
        "translated by {t:?}: {g:e} vs {f1:e}: {ctx}"
    );

    // Convergence on well-separated sources wholly in front.
    if pose.convex {
        let pp = v64(p);
        let dist = poly
            .iter()
            .map(|&w| v64(w).sub(pp).norm())
            .fold(f64::MAX, f64::min);
        let extent = formfactor_fuzz::reach(poly, poly[0]);
        let above = heights(poly, p, n)
            .iter()
            .zip(poly)
            .all(|(&h, &w)| h > 0.1 * v64(w).sub(pp).norm());
        if above && dist >= 2.0 * extent {
            let exact = point_to_polygon(p, n, poly).unwrap_or_else(|e| panic!("{e:?}: {ctx}"));
            let f8 = point_to_polygon_disks(p, n, poly, 8, &mut Unoccluded)
                .unwrap_or_else(|e| panic!("{e:?}: {ctx}"));
            let err = (f64::from(f8) - f64::from(exact)).abs();
            assert!(
                err <= 0.02 * f64::from(exact),
                "8 subdivisions: {f8:e} vs exact {exact:e} (rel {:e}): {ctx}",
                err / f64::from(exact)
            );
        }
    }
}

fuzz_target!(|input: Input| {
    raw_checks(&input);
    pose_checks(&input);
});
