//! The crate against its independent `f64` oracle (`tests/common/oracle.rs`,
//! included by the fuzz library with `#[path]`, not copied).
//!
//! Generic poses (as the docs' accuracy figures are measured): a receiver
//! anywhere in `[-4, 4)³` with any normal; a convex source of 3–8 vertices
//! at distance 0.5–3, extent 0.2–2 (at most 0.9 of the distance), its front
//! towards the receiver, tilted by at most `acos 0.2` (never nearly
//! edge-on); built in `f64`, rounded to `f32`, and the oracle fed the same
//! rounded inputs. Checked:
//! - `point_to_polygon` against the oracle's contour sum within the
//!   documented accuracy: `1e-5` relative (or `1e-9` absolute below
//!   `1e-3`) when well-conditioned (`mass ≤ 8 F`, sensitivity ≤ 64 F),
//!   the documented ill-conditioned bound otherwise; against the adaptive quadrature (tolerance `1e-12`) on one
//!   input in eight, to the same tolerance;
//! - the same source reversed: exactly `0.0`;
//! - `point_to_point` and `point_to_disk` between the receiver and the
//!   source's centre against their `f64` formulas within the documented
//!   16 ulp (`+ 2⁻²⁴` for the disk), see `kernel_tolerance`.
//!
//! Published cases (`verification-cases.md`), moved by an exact motion (one
//! of the 24 axis rotations, a power-of-two scale, a translation where it is
//! exact): the published value within the documented `2e-6` relative (or
//! `1e-9` absolute below `1e-3`), and the oracle within the documented
//! accuracy.
#![no_main]

use formfactor::{Vec3, point_to_disk, point_to_point, point_to_polygon};
use formfactor_fuzz::{
    DISK_CASES, POLYGON_CASES, V3, axis_rotation, contract_tolerance, direction, kernel_tolerance,
    oracle, poly64, pow2_scale, range, v64,
};
use libfuzzer_sys::fuzz_target;

use formfactor_fuzz::inputs::DifferentialInput as Input;

fn v32(v: V3) -> Vec3 {
    Vec3::new(v.x as f32, v.y as f32, v.z as f32)
}

fn generic(input: &Input) {
    let p = v32(V3::new(
        range(input.receiver[0], -4.0, 4.0),
        range(input.receiver[1], -4.0, 4.0),
        range(input.receiver[2], -4.0, 4.0),
    ));
    let n = v32(direction(input.normal));
    let dir = direction(input.direction);
    let dist = range(input.distance, 0.5, 3.0);
    let centre = v64(p).add(dir.scale(dist));
    let towards = dir.scale(-1.0);
    let mut m = towards.add(direction(input.tilt).scale(0.6)).unit();
    if m.dot(towards) < 0.2 {
        m = towards;
    }
    let extent = range(input.extent, 0.2, 2.0).min(0.9 * dist);
    let mut shape = input.shape.clone();
    shape.kind = 0; // convex
    let (outline, k) = shape.outline();
    let (u, v) = formfactor_fuzz::frame(m);
    let poly: Vec<Vec3> = outline[..k]
        .iter()
        .map(|&(x, y)| v32(centre.add(u.scale(extent * x)).add(v.scale(extent * y))))
        .collect();
    let ctx = format!("point_to_polygon({p:?}, {n:?}, {poly:?})");

    let got = point_to_polygon(p, n, &poly).unwrap_or_else(|e| panic!("{e:?}: {ctx}"));
    let (want, tol, _) = contract_tolerance(p, n, &poly);
    let diff = (f64::from(got) - want).abs();
    assert!(
        diff <= tol,
        "got {got:e}, oracle {want:e}, |diff| {diff:e} > {tol:e}: {ctx}"
    );
    if input.quadrature.is_multiple_of(8) {
        let q = oracle::polygon_quadrature(v64(p), v64(n), &poly64(&poly));
        let diff = (f64::from(got) - q).abs();
        assert!(
            diff <= tol,
            "got {got:e}, quadrature {q:e}, |diff| {diff:e} > {tol:e}: {ctx}"
        );
    }
    let mut reversed = poly.clone();
    reversed.reverse();
    assert_eq!(
        point_to_polygon(p, n, &reversed).map(f32::to_bits),
        Ok(0),
        "reversed: {ctx}"
    );

    // Point kernel and disk between the receiver and the source's centre.
    let c = v32(centre);
    let mv = v32(m);
    let d = v64(c).sub(v64(p));
    let len = d.norm();
    let cr = v64(n).unit().dot(d) / len;
    let cs = -v64(mv).unit().dot(d) / len;
    let k = point_to_point(p, n, c, mv).unwrap_or_else(|e| panic!("{e:?}: kernel {ctx}"));
    let want = oracle::kernel(v64(p), v64(n), v64(c), v64(mv));
    let tol = kernel_tolerance(want, cr, cs, 1.0 / (core::f64::consts::PI * len * len), 0.0);
    assert!(
        (f64::from(k) - want).abs() <= tol,
        "kernel {k:e} vs {want:e}: {ctx}"
    );
    let area = (extent * extent) as f32;
    let fd = point_to_disk(p, n, c, mv, area).unwrap_or_else(|e| panic!("{e:?}: disk {ctx}"));
    let a = f64::from(area);
    let want = oracle::disk_approx(v64(p), v64(n), v64(c), v64(mv), a);
    let g = a / (core::f64::consts::PI * len * len + a);
    let tol = kernel_tolerance(want, cr, cs, g, 2.0_f64.powi(-24));
    assert!(
        (f64::from(fd) - want).abs() <= tol,
        "disk {fd:e} vs {want:e}: {ctx}"
    );
}

fn published(input: &Input) {
    let rot = |v: Vec3| axis_rotation(input.rotation, v);
    let k = i32::from(input.scale) % 60;
    let t = formfactor_fuzz::grid_translation(input.translate, 0);
    let idx = usize::from(input.case);
    let cases = POLYGON_CASES.len() + DISK_CASES.len() + 2;
    let idx = idx % cases;

    // The motion: rotate, scale, then translate where that is exact.
    let mut points: Vec<Vec3> = Vec::new();
    let mut place = |v: Vec3| {
        let w = pow2_scale(rot(v), k);
        points.push(w);
        w
    };
    if let Some(case) = POLYGON_CASES.get(idx) {
        let poly: Vec<Vec3> = case.poly.iter().map(|&a| place(Vec3::from(a))).collect();
        let p = place(Vec3::ZERO);
        let n = rot(Vec3::Z);
        let exact = points.iter().all(|&w| (w + t) - t == w);
        let (p, poly) = if exact {
            (p + t, poly.iter().map(|&w| w + t).collect())
        } else {
            (p, poly)
        };
        let ctx = format!("{}: point_to_polygon({p:?}, {n:?}, {poly:?})", case.name);
        let got = point_to_polygon(p, n, &poly).unwrap_or_else(|e| panic!("{e:?}: {ctx}"));
        let want = case.value;
        let tol = if want < 1e-3 {
            (2e-6 * want).max(1e-9)
        } else {
            2e-6 * want
        };
        let diff = (f64::from(got) - want).abs();
        assert!(
            diff <= tol,
            "got {got:e}, published {want:e}, |diff| {diff:e}: {ctx}"
        );
        if want == 0.0 {
            assert_eq!(got.to_bits(), 0, "{ctx}");
        }
        let (oracle_value, tol, _) = contract_tolerance(p, n, &poly);
        let diff = (f64::from(got) - oracle_value).abs();
        assert!(diff <= tol, "got {got:e}, oracle {oracle_value:e}: {ctx}");
    } else if let Some(case) = DISK_CASES.get(idx - POLYGON_CASES.len()) {
        let c = place(Vec3::new(case.offset, 0.0, case.h));
        let p = place(Vec3::ZERO);
        let (n, nd) = (rot(Vec3::Z), rot(-Vec3::Z));
        let s = 2.0_f32.powi(k);
        let area = core::f32::consts::PI * case.r * case.r * s * s;
        let ctx = format!(
            "{}: point_to_disk({p:?}, {n:?}, {c:?}, {nd:?}, {area:e})",
            case.name
        );
        let got = point_to_disk(p, n, c, nd, area).unwrap_or_else(|e| panic!("{e:?}: {ctx}"));
        let diff = (f64::from(got) - case.value).abs();
        assert!(
            diff <= (case.digits + 1e-6) * case.value,
            "got {got:e}, published {:e}: {ctx}",
            case.value
        );
    } else {
        // The point kernel: facing (1/π per unit area), and back to back (0).
        let back = idx == cases - 1;
        let q = place(Vec3::Z);
        let p = place(Vec3::ZERO);
        let n = rot(Vec3::Z);
        let nq = if back { n } else { -n };
        let got = point_to_point(p, n, q, nq).unwrap_or_else(|e| panic!("{e:?}"));
        let s = 2.0_f64.powi(k);
        let want = if back {
            0.0
        } else {
            1.0 / (core::f64::consts::PI * s * s)
        };
        assert!(
            (f64::from(got) - want).abs() <= 1e-6 * want,
            "kernel {got:e} vs {want:e} (scale 2^{k}, {p:?} {n:?} {q:?} {nq:?})"
        );
    }
}

fuzz_target!(|input: Input| {
    generic(&input);
    published(&input);
});
