//! `point_to_disk_exact` on raw bit patterns, and on poses built from them.
//!
//! Properties:
//! - on the raw input: the documented error, in the documented order
//!   (`NonFinite` for any non-finite input, radius included, then
//!   `NegativeRadius`, then `ZeroNormal`), otherwise `Ok` with a form
//!   factor (finite, in `[0, 1]`), exactly `0.0` for radius 0;
//! - on a pose built from the same bits (receiver in `[-4, 4)³`, centre
//!   0.2–5 away, radius 0.05–2, any orientation, the receiver at least 5 %
//!   of the distance in front of the disk's plane): agreement with
//!   `point_to_polygon` on the inscribed regular 64-gon, which misses the
//!   area `A_miss = π R² − 32 R² sin(π/32)` of the disk; the kernel is at
//!   most `1 / (π δ²)` there (`δ` the receiver's height over the disk's
//!   plane), so `0 ≤ F_disk − F_polygon ≤ A_miss / (π δ²)`, each side with
//!   `1e-5 F + 1e-7` for the two functions' own errors and the rounding of
//!   the vertices;
//! - continuity across the tangent plane: a receiver at the origin with
//!   normal `+z`, the disk (same radius and normal, centre offset from the
//!   bits) moved along `z` in equal steps of `2η R s` (`η = 2⁻²⁰`) through
//!   the height `z_c = R s` where it starts straddling: the step across it
//!   changes F as the step above it does, within 10 % of it plus `4e-6 F +
//!   1e-7`; just beyond the lower tangency (`z_c = −R s (1 + η)`) exactly
//!   0, just inside it a form factor.
#![no_main]

use formfactor::{Error, Vec3, point_to_disk_exact, point_to_polygon};
use formfactor_fuzz::{V3, direction, f, frame, is_form_factor, is_zero, range, v64, vec};
use libfuzzer_sys::fuzz_target;

use formfactor_fuzz::inputs::DiskInput as Input;

fn expected_error(r: Vec3, nr: Vec3, c: Vec3, nd: Vec3, radius: f32) -> Option<Error> {
    if !(r.is_finite() && nr.is_finite() && c.is_finite() && nd.is_finite() && radius.is_finite()) {
        return Some(Error::NonFinite);
    }
    if radius < 0.0 {
        return Some(Error::NegativeRadius);
    }
    if is_zero(nr) || is_zero(nd) {
        return Some(Error::ZeroNormal);
    }
    None
}

fn v32(v: V3) -> Vec3 {
    Vec3::new(v.x as f32, v.y as f32, v.z as f32)
}

fuzz_target!(|input: Input| {
    // Raw.
    let (r, nr, c, nd) = (
        vec(input.receiver),
        vec(input.receiver_normal),
        vec(input.center),
        vec(input.disk_normal),
    );
    let radius = f(input.area);
    let got = point_to_disk_exact(r, nr, c, nd, radius);
    let ctx = format!("point_to_disk_exact({r:?}, {nr:?}, {c:?}, {nd:?}, {radius:e}) = {got:?}");
    match (got, expected_error(r, nr, c, nd, radius)) {
        (Err(e), Some(w)) => assert_eq!(e, w, "{ctx}"),
        (Err(e), None) => panic!("{e:?} for valid input: {ctx}"),
        (Ok(_), Some(w)) => panic!("Ok, want {w:?}: {ctx}"),
        (Ok(v), None) => {
            assert!(is_form_factor(v), "not a form factor: {ctx}");
            if radius == 0.0 {
                assert_eq!(v.to_bits(), 0.0_f32.to_bits(), "radius 0: {ctx}");
            }
        }
    }

    // A pose built from the bits.
    let p = V3::new(
        range(input.receiver[0], -4.0, 4.0),
        range(input.receiver[1], -4.0, 4.0),
        range(input.receiver[2], -4.0, 4.0),
    );
    let n = direction(input.receiver_normal);
    let dist = range(input.center[0], 0.2, 5.0);
    let dir = direction([input.center[1], input.center[2], input.visible]);
    let m = direction(input.disk_normal);
    let rad = range(input.area, 0.05, 2.0);
    let (p3, n3, m3) = (v32(p), v32(n), v32(m));
    let c3 = v32(p.add(dir.scale(dist)));
    let r3 = rad as f32;
    let (p, _, c, m, rad) = (
        v64(p3),
        v64(n3).unit(),
        v64(c3),
        v64(m3).unit(),
        f64::from(r3),
    );
    let delta = -c.sub(p).dot(m);
    if delta > 0.05 * dist {
        let disk = point_to_disk_exact(p3, n3, c3, m3, r3).expect("valid pose");
        let (u, w) = frame(m);
        const K: usize = 64;
        let verts: Vec<Vec3> = (0..K)
            .map(|k| {
                let a = k as f64 * core::f64::consts::TAU / K as f64;
                v32(c.add(u.scale(rad * a.cos())).add(w.scale(rad * a.sin())))
            })
            .collect();
        if let Ok(poly) = point_to_polygon(p3, n3, &verts) {
            let half = core::f64::consts::PI / K as f64;
            let miss = rad * rad * (core::f64::consts::PI - K as f64 * half.sin() * half.cos());
            let slack = 1e-5 * f64::from(disk) + 1e-7;
            let gap = f64::from(disk) - f64::from(poly);
            let most = miss / (core::f64::consts::PI * delta * delta);
            assert!(
                gap >= -slack && gap <= most + slack,
                "disk {disk:e}, 64-gon {poly:e}, gap {gap:e}, bound {most:e}: {p3:?} {n3:?} {c3:?} {m3:?} {r3:e}"
            );
        }
    }

    // Continuity across the tangent plane: the receiver at the origin with
    // normal +z, the disk moved along z only (one coordinate changes, so
    // the rounding of the moved centre does not blur the steps).
    let s = (m.x * m.x + m.y * m.y).sqrt();
    if s > 0.05 {
        let eta = 1.0 / 1_048_576.0;
        let (cx, cy) = ((dist * dir.x) as f32, (dist * dir.y) as f32);
        let at = |zc: f64| {
            let c3 = Vec3::new(cx, cy, zc as f32);
            // Only where the receiver is clearly in front of the disk.
            (-v64(c3).dot(m) > 0.01 * dist)
                .then(|| point_to_disk_exact(Vec3::ZERO, Vec3::Z, c3, m3, r3).expect("valid pose"))
        };
        let edge = rad * s;
        // Equal steps of 2η R s just above the upper tangency and across
        // it: F is smooth there (the clipped sliver's share grows as
        // h^(5/2)) and the steps are small, so the two differences agree
        // (within 10 % for the rounding of the heights to f32, and 32 ulp
        // for the results' own errors); a jump between the whole-disk and
        // the straddling formulas would not.
        let f3: Vec<Option<f32>> = [3.0, 1.0, -1.0]
            .iter()
            .map(|&k| at(edge * (1.0 + k * eta)))
            .collect();
        if let [Some(a), Some(b), Some(c)] = f3[..] {
            let (a, b, c) = (f64::from(a), f64::from(b), f64::from(c));
            let (above, across) = (a - b, b - c);
            assert!(
                (across - above).abs() <= 0.1 * above.abs() + 4e-6 * b + 1e-7,
                "upper tangency: {a:e}, {b:e}, {c:e}: ({cx:e}, {cy:e}) {m3:?} {r3:e}"
            );
        }
        if let Some(beyond) = at(-edge * (1.0 + eta)) {
            assert_eq!(
                beyond, 0.0,
                "beyond the lower tangency: ({cx:e}, {cy:e}) {m3:?} {r3:e}"
            );
        }
        if let Some(inside) = at(-edge * (1.0 - eta)) {
            assert!(is_form_factor(inside));
        }
    }
});
