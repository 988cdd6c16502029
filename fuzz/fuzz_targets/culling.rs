//! `is_wholly_behind` and `pair_is_culled` on raw bit patterns and on pairs
//! of planar polygons valid by construction.
//!
//! Properties:
//! - errors only as documented, naming the argument: `TooFewVertices` /
//!   `NonFinite` for either polygon (`polygon` first), `ZeroArea` /
//!   `NonPlanar` for the reference only, and then the
//!   same plane error as `point_to_polygon` gives for that polygon;
//!   `pair_is_culled` errs exactly when either direction does (its docs:
//!   "those of `is_wholly_behind`, for both polygons as reference"), with
//!   the first direction's error and the polygon it names, and is
//!   otherwise the `or` of the two directions;
//! - constructed pairs (`build_pose` twice, same scale) are always `Ok`:
//!   `true` when every vertex of the polygon is behind the reference's
//!   plane by more than `1e-5` of its reach (the plane computed in `f64`
//!   from the same `f32` vertices), `false` when one is in front by that
//!   much;
//! - a culled pair has exactly zero form factor: with `A` clearly behind
//!   `B`'s plane, or `B` clearly behind `A`'s, `point_to_polygon` from
//!   `A`'s vertices and centre (normal `A`'s front) to `B` is exactly `0.0`
//!   (the margin then also covers `A`'s grid non-planarity).
#![no_main]

use formfactor::{
    Argument, LocatedError, Vec3, is_wholly_behind, pair_is_culled, point_to_polygon,
};
use formfactor_fuzz::{
    GRID, behind_by, build_pose, is_plane_error, newell_normal, pose_exponent, reach,
    some_in_front_by, vertex_list_error,
};
use libfuzzer_sys::fuzz_target;

use formfactor_fuzz::inputs::CullingInput as Input;

/// Checks `is_wholly_behind(polygon, reference)` against the docs, the
/// argument named included.
fn check_one(polygon: &[Vec3], reference: &[Vec3]) -> Result<bool, LocatedError> {
    let got = is_wholly_behind(polygon, reference);
    let ctx = format!("is_wholly_behind({polygon:?}, {reference:?}) = {got:?}");
    // `polygon`'s list is checked first, then `reference`'s.
    let list_error = vertex_list_error(polygon)
        .map(|e| (e, Argument::Polygon))
        .or_else(|| vertex_list_error(reference).map(|e| (e, Argument::Reference)));
    if let Some((error, argument)) = list_error {
        let e = got.expect_err(&ctx);
        assert_eq!(
            (e.error, e.argument, e.index),
            (error, argument, None),
            "{ctx}"
        );
        return got;
    }
    // The reference's plane, as point_to_polygon sees it.
    let plane = point_to_polygon(Vec3::ZERO, Vec3::Z, reference).map(|_| ());
    match got {
        Ok(_) => assert!(plane.is_ok(), "point_to_polygon says {plane:?}: {ctx}"),
        Err(e) => {
            assert!(is_plane_error(e.error), "{e:?} not justified: {ctx}");
            assert_eq!(e.argument, Argument::Reference, "{ctx}");
            assert_eq!(plane, Err(e.error), "point_to_polygon disagrees: {ctx}");
        }
    }
    got
}

fn check_pair(a: &[Vec3], b: &[Vec3]) -> Result<bool, LocatedError> {
    // The direction (a, b) names `a` as the polygon, (b, a) as the
    // reference; `pair_is_culled(receiver: a, source: b)` names them so.
    let named = |r: Result<bool, LocatedError>, polygon, reference| {
        r.map_err(|e| LocatedError {
            argument: if e.argument == Argument::Polygon {
                polygon
            } else {
                reference
            },
            ..e
        })
    };
    let ab = named(check_one(a, b), Argument::Receiver, Argument::Source);
    let ba = named(check_one(b, a), Argument::Source, Argument::Receiver);
    let pair = pair_is_culled(a, b);
    let ctx = format!("pair_is_culled({a:?}, {b:?}) = {pair:?}, directions {ab:?}, {ba:?}");
    match (ab, ba) {
        (Ok(x), Ok(y)) => assert_eq!(pair, Ok(x || y), "{ctx}"),
        (Err(e), Ok(_)) | (Ok(_), Err(e)) => assert_eq!(pair, Err(e), "{ctx}"),
        // The direction (a, b) is evaluated first.
        (Err(e1), Err(_)) => assert_eq!(pair, Err(e1), "{ctx}"),
    }
    pair
}

fuzz_target!(|input: Input| {
    let (a_buf, a_len) = input.a.vertices();
    let (b_buf, b_len) = input.b.vertices();
    let _ = check_pair(&a_buf[..a_len], &b_buf[..b_len]);

    // Constructed pair at one scale.
    let mut pb = input.pose_b.clone();
    pb.scale = input.pose_a.scale;
    let pose_a = build_pose(&input.pose_a);
    let pose_b = build_pose(&pb);
    let (a, b) = (pose_a.vertices(), pose_b.vertices());
    let e = pose_exponent(&input.pose_a);
    let grid = 8.0 * GRID * 2.0_f64.powi(e);
    let culled =
        check_pair(a, b).unwrap_or_else(|err| panic!("{err:?} for valid pair {a:?}, {b:?}"));

    for (poly, reference) in [(a, b), (b, a)] {
        let got = is_wholly_behind(poly, reference).unwrap_or(false);
        let (r0, nr) = (reference[0], newell_normal(reference));
        let margin = 1e-5 * reach(poly, r0);
        if behind_by(poly, r0, nr, margin) {
            assert!(
                got,
                "clearly behind, but not culled: {poly:?} vs {reference:?}"
            );
        }
        if some_in_front_by(poly, r0, nr, margin) {
            assert!(
                !got,
                "partly in front, but culled: {poly:?} vs {reference:?}"
            );
        }
    }

    // Culled pairs exchange nothing.
    let (na, nb) = (newell_normal(a), newell_normal(b));
    let a_behind_b = behind_by(a, b[0], nb, 1e-5 * reach(a, b[0]) + grid);
    let b_behind_a = behind_by(b, a[0], na, 1e-5 * reach(b, a[0]) + grid);
    if a_behind_b || b_behind_a {
        assert!(culled, "clearly culled pair not culled: {a:?}, {b:?}");
        for &p in a.iter().chain([&pose_a.centre]) {
            let f = point_to_polygon(p, na, b);
            assert_eq!(
                f.map(f32::to_bits),
                Ok(0),
                "culled pair, F = {f:?} from {p:?} (normal {na:?}) to {b:?}"
            );
        }
    }
});
