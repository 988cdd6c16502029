//! `point_to_point` on raw bit patterns.
//!
//! Properties:
//! - an error exactly when the docs call the input invalid: `NonFinite` for
//!   any non-finite component, else `ZeroNormal` for a zero normal, else
//!   `CoincidentPoints` for equal points, else `Overflow` only where the
//!   `f64` kernel (plus its tolerance) exceeds `f32::MAX`;
//! - an `Ok` value is finite and `≥ 0` (a density, not bounded by 1) and
//!   matches the formula evaluated exactly (`separation_geometry`: the dot
//!   products summed exactly in `f64`, so grazing cosines keep their
//!   digits) within the documented 16 ulp where both cosines are at least
//!   2^-100 in magnitude (the documented range of the bound; a pair facing
//!   away by more than that must give exactly 0);
//! - reciprocity: swapping receiver and source gives the same outcome;
//! - the same holds after scaling both points by `2^k` (exact).
#![no_main]

use formfactor::{Error, Vec3, point_to_point};
use formfactor_fuzz::{is_zero, separation_geometry, ulp32, vec};
use libfuzzer_sys::fuzz_target;

use formfactor_fuzz::inputs::PointInput as Input;

/// The kernel to `f64` precision ([`separation_geometry`]) and the
/// documented bound: 16 ulp, plus `1e-13` relative for the reference.
fn expected(r: Vec3, nr: Vec3, s: Vec3, ns: Vec3) -> (f64, f64) {
    let (cr, cs, len) = separation_geometry(r, nr, s, ns);
    let want = if cr > 0.0 && cs > 0.0 {
        cr * cs / (core::f64::consts::PI * len * len)
    } else {
        0.0
    };
    (want, 16.0 * ulp32(want) + 1e-13 * want)
}

fn check(r: Vec3, nr: Vec3, s: Vec3, ns: Vec3) -> Result<f32, Error> {
    let got = point_to_point(r, nr, s, ns);
    let ctx = format!("point_to_point({r:?}, {nr:?}, {s:?}, {ns:?}) = {got:?}");
    if !(r.is_finite() && nr.is_finite() && s.is_finite() && ns.is_finite()) {
        assert_eq!(got, Err(Error::NonFinite), "{ctx}");
        return got;
    }
    if is_zero(nr) || is_zero(ns) {
        assert_eq!(got, Err(Error::ZeroNormal), "{ctx}");
        return got;
    }
    if r == s {
        assert_eq!(got, Err(Error::CoincidentPoints), "{ctx}");
        return got;
    }
    let (want, tol) = expected(r, nr, s, ns);
    let max = f64::from(f32::MAX);
    match got {
        Ok(k) => {
            assert!(k.is_finite() && k >= 0.0, "not a density: {ctx}");
            let (cr, cs, _) = separation_geometry(r, nr, s, ns);
            if cr.abs() < 2.0_f64.powi(-100) || cs.abs() < 2.0_f64.powi(-100) {
                // Outside the documented range of the bound: a cosine below
                // 2^-100 in magnitude is formed from subnormal intermediates.
                // (A clearly negative cosine stays checked: the kernel must
                // then be exactly 0.)
                return got;
            }
            let diff = (f64::from(k) - want).abs();
            assert!(
                diff <= tol,
                "want {want:e}, |diff| {diff:e} > tol {tol:e}: {ctx}"
            );
        }
        Err(Error::Overflow) => {
            assert!(want + tol > max, "overflow but want {want:e}: {ctx}");
        }
        Err(e) => panic!("{e:?} for valid input, want {want:e}: {ctx}"),
    }
    got
}

fuzz_target!(|input: Input| {
    let r = vec(input.receiver);
    let nr = vec(input.receiver_normal);
    let mut s = vec(input.source);
    if input.share & 1 != 0 {
        s.x = r.x;
    }
    if input.share & 2 != 0 {
        s.y = r.y;
    }
    if input.share & 4 != 0 {
        s.z = r.z;
    }
    let ns = vec(input.source_normal);

    let forward = check(r, nr, s, ns);
    let backward = check(s, ns, r, nr);
    match (forward, backward) {
        // Both already match the symmetric f64 kernel within tolerance.
        (Ok(_), Ok(_)) => {}
        // Rounding may put one direction just over f32::MAX.
        (Ok(k), Err(Error::Overflow)) | (Err(Error::Overflow), Ok(k))
            if f64::from(k) > 0.5 * f64::from(f32::MAX) => {}
        (Err(a), Err(b)) => assert_eq!(a, b, "reciprocity of the error for {input:?}"),
        (a, b) => panic!("reciprocity: {a:?} one way, {b:?} the other, for {input:?}"),
    }

    // Power-of-two scaling of both points, where it stays exact.
    let k = i32::from(input.scale) % 64;
    let sc = |v: Vec3| formfactor_fuzz::pow2_scale(v, k);
    let exact = |v: Vec3, w: Vec3| {
        [v.x, v.y, v.z]
            .iter()
            .zip([w.x, w.y, w.z].iter())
            .all(|(&a, &b)| {
                b.is_finite()
                    && (a == 0.0 || b.abs() >= f32::MIN_POSITIVE)
                    && f64::from(b) == f64::from(a) * 2.0_f64.powi(k)
            })
    };
    if forward.is_ok() && exact(r, sc(r)) && exact(s, sc(s)) {
        let _ = check(sc(r), nr, sc(s), ns);
    }
});
