//! `point_to_disk`, `point_to_disk_visible` and `with_visibility` on raw bit
//! patterns.
//!
//! Properties:
//! - `point_to_disk` errs exactly when the docs call the input invalid
//!   (`NonFinite` for any non-finite input, area included; `NegativeArea`
//!   for `area < 0`; `ZeroNormal`; `CoincidentPoints` for equal points; the
//!   docs give no order, so any applicable error is accepted) and is `Ok`
//!   otherwise;
//! - an `Ok` value is a form factor (finite, in `[0, 1]`), exactly `0.0`
//!   for `area == 0`, and matches the formula evaluated exactly (the
//!   cosines from `separation_geometry`, whose dot products are summed
//!   exactly in `f64`) within the documented `16 ulp + 2⁻²⁴`;
//! - `point_to_disk_visible` asks the hook at most once, with the receiver
//!   and the centre, and not at all when the geometry gives `0.0` or an
//!   error; it returns `InvalidVisibility` for a fraction outside `[0, 1]`
//!   or NaN, else `point_to_disk` times the fraction (within 4 ulp);
//! - `with_visibility` is `Ok(F · v)` (within 1 ulp) exactly when both are
//!   in `[0, 1]`, else `OutOfRange` / `InvalidVisibility`.
#![no_main]

use formfactor::{Error, Vec3, point_to_disk, point_to_disk_visible, with_visibility};
use formfactor_fuzz::{EPS, TINY, f, is_form_factor, is_zero, separation_geometry, ulp32, vec};
use libfuzzer_sys::fuzz_target;

use formfactor_fuzz::inputs::DiskInput as Input;

/// The errors the docs allow for this input (empty: it is valid).
fn allowed_errors(r: Vec3, nr: Vec3, c: Vec3, nd: Vec3, area: f32) -> Vec<Error> {
    let mut e = Vec::new();
    if !(r.is_finite() && nr.is_finite() && c.is_finite() && nd.is_finite() && area.is_finite()) {
        e.push(Error::NonFinite);
        // With a NaN around, the other conditions are not well defined.
        return e;
    }
    if area < 0.0 {
        e.push(Error::NegativeArea);
    }
    if is_zero(nr) || is_zero(nd) {
        e.push(Error::ZeroNormal);
    }
    if r == c {
        e.push(Error::CoincidentPoints);
    }
    e
}

fn check_disk(r: Vec3, nr: Vec3, c: Vec3, nd: Vec3, area: f32) -> Result<f32, Error> {
    let got = point_to_disk(r, nr, c, nd, area);
    let ctx = format!("point_to_disk({r:?}, {nr:?}, {c:?}, {nd:?}, {area:e}) = {got:?}");
    let allowed = allowed_errors(r, nr, c, nd, area);
    match got {
        Err(e) => assert!(
            allowed.contains(&e),
            "{e:?} not justified ({allowed:?}): {ctx}"
        ),
        Ok(v) => {
            assert!(
                allowed.is_empty(),
                "Ok for invalid input ({allowed:?}): {ctx}"
            );
            assert!(is_form_factor(v), "not a form factor: {ctx}");
            if area == 0.0 {
                assert_eq!(v.to_bits(), 0.0_f32.to_bits(), "area 0: {ctx}");
            }
            let (cr, cs, len) = separation_geometry(r, nr, c, nd);
            let a = f64::from(area);
            let want = if cr > 0.0 && cs > 0.0 {
                a * cr * cs / (core::f64::consts::PI * len * len + a)
            } else {
                0.0
            };
            let tol = 16.0 * ulp32(want) + 2.0_f64.powi(-24) + 1e-13 * want;
            let diff = (f64::from(v) - want).abs();
            assert!(
                diff <= tol,
                "want {want:e}, |diff| {diff:e} > {tol:e}: {ctx}"
            );
        }
    }
    got
}

fuzz_target!(|input: Input| {
    let r = vec(input.receiver);
    let nr = vec(input.receiver_normal);
    let mut c = vec(input.center);
    if input.share & 1 != 0 {
        c.x = r.x;
    }
    if input.share & 2 != 0 {
        c.y = r.y;
    }
    if input.share & 4 != 0 {
        c.z = r.z;
    }
    let nd = vec(input.disk_normal);
    let area = f(input.area);
    let vis = f(input.visible);

    let plain = check_disk(r, nr, c, nd, area);

    let mut calls = Vec::new();
    let mut hook = |a: Vec3, b: Vec3| {
        calls.push((a, b));
        vis
    };
    let seen = point_to_disk_visible(r, nr, c, nd, area, &mut hook);
    let ctx = format!("visible with {vis:e}: {seen:?}, plain {plain:?}, {input:?}");
    match plain {
        Err(e) => {
            assert_eq!(seen, Err(e), "{ctx}");
            assert!(calls.is_empty(), "hook asked on an error: {ctx}");
        }
        Ok(0.0) => {
            assert_eq!(seen, Ok(0.0), "{ctx}");
            assert!(calls.is_empty(), "hook asked for a dark disk: {ctx}");
        }
        Ok(x) => {
            assert_eq!(calls.len(), 1, "hook asked {} times: {ctx}", calls.len());
            let (a, b) = calls[0];
            assert!(
                formfactor_fuzz::bits(a) == formfactor_fuzz::bits(r)
                    && formfactor_fuzz::bits(b) == formfactor_fuzz::bits(c),
                "hook asked ({a:?}, {b:?}): {ctx}"
            );
            if (0.0..=1.0).contains(&vis) {
                let want = f64::from(x) * f64::from(vis);
                let got = seen.unwrap_or_else(|e| panic!("{e:?}: {ctx}"));
                assert!(is_form_factor(got), "{ctx}");
                assert!(
                    (f64::from(got) - want).abs() <= 4.0 * EPS * want + TINY,
                    "not F · v: {ctx}"
                );
            } else {
                assert_eq!(seen, Err(Error::InvalidVisibility), "{ctx}");
            }
        }
    }

    // with_visibility on a raw form factor and fraction.
    let ff = f(input.form_factor);
    let scaled = with_visibility(ff, vis);
    let ctx = format!("with_visibility({ff:e}, {vis:e}) = {scaled:?}");
    let ff_ok = (0.0..=1.0).contains(&ff);
    let vis_ok = (0.0..=1.0).contains(&vis);
    match scaled {
        Ok(v) => {
            assert!(ff_ok && vis_ok, "{ctx}");
            assert!(is_form_factor(v), "{ctx}");
            let want = f64::from(ff) * f64::from(vis);
            assert!((f64::from(v) - want).abs() <= EPS * want + TINY, "{ctx}");
        }
        Err(Error::OutOfRange) => assert!(!ff_ok, "{ctx}"),
        Err(Error::InvalidVisibility) => assert!(!vis_ok, "{ctx}"),
        Err(e) => panic!("{e:?}: {ctx}"),
    }
});
