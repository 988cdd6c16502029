//! `point_to_polygon`: error predicates on raw bit patterns, and properties
//! on poses that are valid by construction.
//!
//! Raw input (any bits, 0–8 vertices):
//! - the documented errors in the documented order: `TooFewVertices`, then
//!   `NonFinite` (vertices, then receiver and normal), then `ZeroNormal`;
//!   past those, only `ZeroArea` or `NonPlanar` may be returned;
//! - `Ok` values are finite and in `[0, 1]`;
//! - the polygon's validity agrees with `point_to_polygon_disks` (same
//!   error, or both `Ok`) and with `is_wholly_behind` for it as reference;
//! - scaling the scene by `2^k` gives a bit-identical outcome (documented),
//!   checked where every scaled coordinate stays in `[2⁻¹⁰⁰, 2¹²⁶]` or 0.
//!
//! Constructed pose (`build_pose`: planar source on a 2⁻¹⁶ grid, receiver
//! strictly in front of it, any receiver normal, scaled by `2^k`):
//! - `Ok`, in `[0, 1]`, and within the documented accuracy of the oracle
//!   (`contract_tolerance`);
//! - a cyclic shift of the vertices changes `F` by at most the contour
//!   sum's reordering budget (`contour_budget`: `(edges + 8) ε Σ|θᵢ|/2π`);
//!   in practice the bits are identical;
//! - a translation on the grid (the same geometry, exactly) changes `F` by
//!   at most the same budget;
//! - scaling by a further `2^k` gives identical bits;
//! - the source reversed (its back towards the receiver) gives exactly 0;
//! - a source clearly behind the tangent plane gives exactly 0;
//! - split in two through its centre, the parts add up to the whole within
//!   the sum of the three documented tolerances.
#![no_main]

use formfactor::{Unoccluded, Vec3, is_wholly_behind, point_to_polygon, point_to_polygon_disks};
use formfactor_fuzz::{
    build_pose, clearly_behind, contour_budget, contract_tolerance, grid_translation,
    is_form_factor, is_plane_error, polygon_input_error, polygon_tolerance, pose_exponent,
    pow2_scale, vec,
};
use libfuzzer_sys::fuzz_target;

use formfactor_fuzz::inputs::PolygonInput as Input;

/// Whether `2^k · x` is exact and stays away from the subnormal range.
fn scales_cleanly(x: f32, k: i32) -> bool {
    let y = f64::from(x) * 2.0_f64.powi(k);
    let lo = 2.0_f64.powi(-100);
    let hi = 2.0_f64.powi(126);
    x == 0.0 || (lo..=hi).contains(&f64::from(x).abs()) && (lo..=hi).contains(&y.abs())
}

fn raw_checks(input: &Input) {
    let p = vec(input.receiver);
    let n = vec(input.normal);
    let (buf, len) = input.raw.vertices();
    let poly = &buf[..len];
    let got = point_to_polygon(p, n, poly);
    let ctx = format!("point_to_polygon({p:?}, {n:?}, {poly:?}) = {got:?}");
    match polygon_input_error(p, n, poly) {
        Some(e) => assert_eq!(got, Err(e), "{ctx}"),
        None => match got {
            Ok(x) => assert!(is_form_factor(x), "{ctx}"),
            Err(e) => assert!(is_plane_error(e), "{e:?} not justified: {ctx}"),
        },
    }

    // The polygon's validity, seen by the other functions that take one.
    let disks = point_to_polygon_disks(p, n, poly, 1, &mut Unoccluded);
    match got {
        Err(e) => assert_eq!(disks, Err(e), "disks disagree: {disks:?}, {ctx}"),
        Ok(_) => assert!(
            disks.is_ok_and(is_form_factor),
            "disks disagree: {disks:?}, {ctx}"
        ),
    }
    if let Err(e) = got {
        if is_plane_error(e) {
            // A plane error is the reference's (a polygon without a
            // plane can still be tested against another's).
            assert_eq!(
                is_wholly_behind(poly, poly).map_err(|l| (l.error, l.argument)),
                Err((e, formfactor::Argument::Reference)),
                "culling disagrees: {ctx}"
            );
        }
    } else {
        assert!(
            is_wholly_behind(poly, poly).is_ok(),
            "culling disagrees: {ctx}"
        );
    }

    // Power-of-two scaling: bit-identical outcome.
    let k = i32::from(input.scale) % 64;
    let all = poly.iter().chain([&p]);
    if k != 0
        && got.is_ok()
        && all
            .clone()
            .all(|v| [v.x, v.y, v.z].iter().all(|&x| scales_cleanly(x, k)))
    {
        let scaled: Vec<Vec3> = poly.iter().map(|&v| pow2_scale(v, k)).collect();
        let again = point_to_polygon(pow2_scale(p, k), n, &scaled);
        assert_eq!(
            again.map(f32::to_bits),
            got.map(f32::to_bits),
            "scaled by 2^{k}: {again:?}, {ctx}"
        );
    }
}

fn pose_checks(input: &Input) {
    let pose = build_pose(&input.pose);
    let (p, n, poly) = (pose.p, pose.n, pose.vertices());
    let f = point_to_polygon(p, n, poly);
    let ctx = format!("point_to_polygon({p:?}, {n:?}, {poly:?}) = {f:?}");
    let f = f.unwrap_or_else(|e| panic!("{e:?} for a valid pose: {ctx}"));
    assert!(is_form_factor(f), "{ctx}");
    let (want, tol, well) = contract_tolerance(p, n, poly);
    let diff = (f64::from(f) - want).abs();
    assert!(
        diff <= tol,
        "oracle {want:e}, |diff| {diff:e} > tol {tol:e} (well-conditioned: {well}): {ctx}"
    );
    let budget = contour_budget(p, n, poly);

    // Cyclic shift.
    let s = 1 + usize::from(input.shift) % (poly.len() - 1);
    let mut shifted = poly.to_vec();
    shifted.rotate_left(s);
    let g = point_to_polygon(p, n, &shifted).unwrap_or_else(|e| panic!("{e:?} shifted: {ctx}"));
    assert!(
        (f64::from(g) - f64::from(f)).abs() <= budget,
        "shift {s}: {g:e} vs {f:e}, budget {budget:e}: {ctx}"
    );

    // Translation on the grid: exactly the same geometry.
    let e = pose_exponent(&input.pose);
    let t = grid_translation(input.translate, e);
    let moved: Vec<Vec3> = poly.iter().map(|&v| v + t).collect();
    let g = point_to_polygon(p + t, n, &moved)
        .unwrap_or_else(|err| panic!("{err:?} translated by {t:?}: {ctx}"));
    assert!(
        (f64::from(g) - f64::from(f)).abs() <= budget,
        "translated by {t:?}: {g:e} vs {f:e}, budget {budget:e}: {ctx}"
    );

    // Power-of-two scaling: identical bits. The pose's coordinates are
    // multiples of 2^(e-16) below 2^(e+8) in magnitude, |e| ≤ 63.
    let k = i32::from(input.scale) % 48;
    let scaled: Vec<Vec3> = poly.iter().map(|&v| pow2_scale(v, k)).collect();
    let g = point_to_polygon(pow2_scale(p, k), n, &scaled);
    assert_eq!(g, Ok(f), "scaled by 2^{k}: {ctx}");

    // One-sided: reversed, the receiver is behind the source.
    let mut reversed = poly.to_vec();
    reversed.reverse();
    let g = point_to_polygon(p, n, &reversed);
    assert_eq!(g.map(f32::to_bits), Ok(0), "reversed: {g:?}, {ctx}");

    // Wholly behind the tangent plane.
    if clearly_behind(poly, p, n) {
        assert_eq!(f.to_bits(), 0, "wholly behind the tangent plane: {ctx}");
    }

    // Split through the centre into [c, v0..vj] and [c, vj..v(k-1), v0].
    let k = poly.len();
    let j = 1 + usize::from(input.split) % (k - 1);
    let c = pose.centre;
    let a: Vec<Vec3> = [c].iter().chain(&poly[..=j]).copied().collect();
    let b: Vec<Vec3> = [c]
        .iter()
        .chain(&poly[j..])
        .chain(&poly[..1])
        .copied()
        .collect();
    let fa = point_to_polygon(p, n, &a).unwrap_or_else(|err| panic!("{err:?} part {a:?}: {ctx}"));
    let fb = point_to_polygon(p, n, &b).unwrap_or_else(|err| panic!("{err:?} part {b:?}: {ctx}"));
    let tol = polygon_tolerance(p, n, poly);
    let ta = polygon_tolerance(p, n, &a);
    let tb = polygon_tolerance(p, n, &b);
    let sum = f64::from(fa) + f64::from(fb);
    assert!(
        (sum - f64::from(f)).abs() <= tol + ta + tb,
        "split at {j}: {fa:e} + {fb:e} = {sum:e} vs {f:e} (tol {:e}): {ctx}",
        tol + ta + tb
    );
}

fuzz_target!(|input: Input| {
    raw_checks(&input);
    pose_checks(&input);
});
