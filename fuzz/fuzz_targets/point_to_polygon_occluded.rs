//! `point_to_polygon_occluded` on raw bit patterns and on scenes valid by
//! construction.
//!
//! Raw input (any bits, 0–8 vertices for the source and each of up to two
//! occluders):
//! - no panic; `Ok` values are finite and in `[0, 1]`;
//! - where `point_to_polygon` refuses the receiver or the source, the
//!   occluded function refuses them with the same error;
//! - with no occluders the result is `point_to_polygon`'s, bit for bit.
//!
//! Constructed scene (a unit square 2 above the receiving plane, emitting
//! down; a receiver under it with a tilted normal; two convex occluders on
//! a 2⁻¹⁶ grid anywhere in and around the view):
//! - `Ok` (or `ShadowCapacity`), in `[0, 1]`;
//! - adding an occluder never raises `F` (beyond `1e-6 + 4e-6 F`, the
//!   rounding of a different set of pieces);
//! - an occluder moved out of view (100 units aside, or mirrored below the
//!   receiving plane) changes nothing, bit for bit.
#![no_main]

use formfactor::{
    Argument, Error, LocatedError, Vec3, point_to_polygon, point_to_polygon_occluded,
};
use formfactor_fuzz::occlusion::OccludedInput as Input;
use formfactor_fuzz::{convex_occluder, is_form_factor, unit01, vec};
use libfuzzer_sys::fuzz_target;

fn raw_checks(input: &Input) {
    let p = vec(input.receiver);
    let n = vec(input.normal);
    let (sbuf, slen) = input.source.vertices();
    let source = &sbuf[..slen];
    let (a, alen) = input.occluders[0].vertices();
    let (b, blen) = input.occluders[1].vertices();
    let all: [&[Vec3]; 2] = [&a[..alen], &b[..blen]];
    let occ = &all[..usize::from(input.count) % 3];
    let open = point_to_polygon(p, n, source);
    let got = point_to_polygon_occluded(p, n, source, occ);
    let ctx = format!("{p:?} {n:?} {source:?} {occ:?}: {got:?} (open {open:?})");
    if let Ok(f) = got {
        assert!(is_form_factor(f), "{ctx}");
    }
    if let Err(e) = open {
        // The receiver's and the source's own errors come first, named
        // as one of the three inputs of the point factor.
        let located = got.err();
        assert_eq!(located.map(|l| l.error), Some(e), "{ctx}");
        let argument = located.map(|l| l.argument);
        assert!(
            matches!(
                argument,
                Some(Argument::Source | Argument::Receiver | Argument::ReceiverNormal)
            ),
            "{ctx}"
        );
    } else if let Err(l) = got {
        // With a valid receiver and source, an occluder or the visible
        // pieces of the source are at fault.
        assert!(
            matches!(l.argument, Argument::Occluders | Argument::Source),
            "{ctx}"
        );
        if l.argument == Argument::Occluders {
            assert!(l.index.is_some_and(|k| k < occ.len()), "{ctx}");
        }
    }
    if occ.is_empty() {
        assert_eq!(
            got.map(f32::to_bits).map_err(|l| l.error),
            open.map(f32::to_bits),
            "{ctx}"
        );
    }
}

fn scene_checks(input: &Input) {
    let s = &input.scene;
    let src = [
        Vec3::new(-0.5, -0.5, 2.0),
        Vec3::new(-0.5, 0.5, 2.0),
        Vec3::new(0.5, 0.5, 2.0),
        Vec3::new(0.5, -0.5, 2.0),
    ];
    let fr = |k: usize| unit01(s[k]) as f32;
    let p = Vec3::new(fr(0) - 0.5, fr(1) - 0.5, 0.0);
    let n = Vec3::new(fr(2) - 0.5, fr(3) - 0.5, 1.0);
    let o1 = convex_occluder(&s[4..12]);
    let o2 = convex_occluder(&s[12..20]);
    let ok = |r: Result<f32, LocatedError>| -> Option<f32> {
        match r {
            Ok(f) => {
                assert!(is_form_factor(f), "{r:?}");
                Some(f)
            }
            Err(e) if e.error == Error::ShadowCapacity => None,
            Err(e) => panic!("{e:?} for {p:?} {n:?} {o1:?} {o2:?}"),
        }
    };
    let open = point_to_polygon(p, n, &src).unwrap();
    let f1 = ok(point_to_polygon_occluded(p, n, &src, &[&o1[..]]));
    let f2 = ok(point_to_polygon_occluded(p, n, &src, &[&o1[..], &o2[..]]));
    let slack = |f: f32| 1e-6 + 4e-6 * f;
    if let Some(f1) = f1 {
        assert!(
            f1 <= open + slack(open),
            "{f1} > {open} for {p:?} {n:?} {o1:?}"
        );
        if let Some(f2) = f2 {
            assert!(
                f2 <= f1 + slack(f1),
                "{f2} > {f1} for {p:?} {n:?} {o1:?} {o2:?}"
            );
        }
    }
    // Out of view: aside, or below the receiving plane.
    let aside: Vec<Vec3> = o1.iter().map(|&v| v + Vec3::new(100.0, 0.0, 0.0)).collect();
    let below: Vec<Vec3> = o1
        .iter()
        .map(|&v| Vec3::new(v.x, v.y, -v.z.abs() - 0.25))
        .collect();
    for o in [aside, below] {
        let f = point_to_polygon_occluded(p, n, &src, &[&o[..]]).unwrap();
        assert_eq!(f.to_bits(), open.to_bits(), "{o:?} for {p:?} {n:?}");
    }
}

fuzz_target!(|input: Input| {
    raw_checks(&input);
    scene_checks(&input);
});
