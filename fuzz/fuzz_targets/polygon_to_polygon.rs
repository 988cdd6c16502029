//! `polygon_to_polygon_with` on raw bit patterns and on constructed pairs.
//!
//! Properties:
//! - raw input: `Ok` with a value in `[0, 1]`, a finite non-negative
//!   estimate and at most the budget (plus the first pass) of evaluations,
//!   or one of the documented errors of either polygon (`TooFewVertices`,
//!   `NonFinite`, `ZeroArea`, `NonPlanar`), never a panic;
//! - constructed pairs (two convex polygons in general position, or
//!   sharing an edge at a random angle): `Ok`; the estimate's claim holds
//!   against a coarse `f64` reference (`tests/common/surface.rs`, to 1e-7
//!   relative), `|F − F_ref| ≤ error + 1e-7 F_ref`, and a converged one is
//!   within the tolerance (plus the documented rounding allowance `2⁻¹⁹ F
//!   + 16 κ min(F, 1 − F)`, which the test of convergence leaves out); and
//!   reciprocity holds
//!   within the two estimates, `|A_r F_rs − A_s F_sr| ≤ A_r e_rs + A_s
//!   e_sr` (plus 1e-6 of the larger side for the areas' rounding). Both
//!   are skipped for polygons crossing each other, outside the crate's
//!   documented claims (the estimate can miss the singular line of
//!   intersection: a crossing pair gave a reciprocity gap of 5e-4 against
//!   estimates of 1e-4);
//! - close parallel rectangles (gaps `1e-6` to `1e-1` of the receiver's
//!   width, any offset): the same two claims, both ways, against the
//!   Ehlert–Smith closed form (issue 16: unit squares `1e-4` apart were
//!   converged with 70× the tolerance).
#![no_main]

use arbitrary::Arbitrary;
use formfactor::{Argument, Error, Tolerance, Vec3, polygon_to_polygon_with};
use formfactor_fuzz::{
    V3, direction, frame, range, vec, vertex_list_error,
};
use libfuzzer_sys::fuzz_target;

mod oracle {
    pub use formfactor_fuzz::oracle::*;
}
#[path = "../../tests/common/surface.rs"]
mod surface;

#[derive(Arbitrary, Debug)]
struct Input {
    /// 0: raw polygons; otherwise constructed (odd: sharing an edge).
    mode: u8,
    raw_r: [[u32; 3]; 6],
    raw_s: [[u32; 3]; 6],
    len_r: u8,
    len_s: u8,
    params: [u32; 16],
    /// The relative tolerance, `10^-(2 + tol % 5)`.
    tol: u8,
}

const BUDGET: u32 = 20_000;

fn check_raw(r: &[Vec3], s: &[Vec3], t: &Tolerance) {
    match polygon_to_polygon_with(r, s, t) {
        Ok(e) => {
            assert!((0.0..=1.0).contains(&e.value), "{e:?} for {r:?} {s:?}");
            assert!(e.error.is_finite() && e.error >= 0.0, "{e:?}");
            // The budget bounds the first pass too (one root triangle, 35
            // evaluations, always runs).
            assert!(e.evaluations <= BUDGET.max(35), "{e:?}");
            assert!(e.error <= e.value.max(1.0 - e.value), "{e:?}");
        }
        Err(located) => {
            let e = located.error;
            let allowed = [
                Error::TooFewVertices,
                Error::NonFinite,
                Error::ZeroArea,
                Error::NonPlanar,
            ];
            assert!(allowed.contains(&e), "{located:?} for {r:?} {s:?}");
            if let Some(list) = vertex_list_error(r) {
                assert_eq!(e, list, "receiver's list error first");
                assert_eq!(located.argument, Argument::Receiver);
            }
            // The polygon named is the invalid one: paired with itself
            // (culled when valid) the receiver fails alone exactly when
            // it was named.
            let receiver_alone = polygon_to_polygon_with(r, r, t);
            match located.argument {
                Argument::Receiver => assert_eq!(receiver_alone.err(), Some(located)),
                Argument::Source => assert!(receiver_alone.is_ok(), "{located:?} for {r:?}"),
                _ => panic!("{located:?} names neither polygon"),
            }
        }
    }
}

/// A convex polygon of `k` vertices on an ellipse, counter-clockwise
/// about `m`.
fn convex(c: V3, m: V3, size: f64, k: usize, phase: f64) -> Vec<V3> {
    let (u, w) = frame(m);
    (0..k)
        .map(|i| {
            let a = phase + core::f64::consts::TAU * i as f64 / k as f64;
            c.add(u.scale(size * a.cos()))
                .add(w.scale(0.7 * size * a.sin()))
        })
        .collect()
}

fn round(p: &[V3]) -> Vec<Vec3> {
    p.iter()
        .map(|v| Vec3::new(v.x as f32, v.y as f32, v.z as f32))
        .collect()
}

fn to64(p: &[Vec3]) -> Vec<V3> {
    p.iter()
        .map(|v| V3::new(v.x as f64, v.y as f64, v.z as f64))
        .collect()
}

/// Parallel axis-aligned rectangles at a small gap (mode 2 mod 4): the
/// receiver `[0, w₁] × [0, l₁]` in `z = 0` facing up, the source
/// `[x₀, x₀ + w₂] × [y₀, y₀ + l₂]` in `z = g` facing down, `g` from `1e-6`
/// to `1e-1` of the receiver's width; with their Ehlert–Smith value.
fn close_plates(p: &[u32; 16]) -> (Vec<Vec3>, Vec<Vec3>, f64) {
    let f = |b: u32, lo: f64, hi: f64| range(b, lo, hi) as f32;
    let (w1, l1) = (f(p[2], 0.2, 2.0), f(p[3], 0.2, 2.0));
    let (x0, y0) = (f(p[4], -1.0, 1.0), f(p[5], -1.0, 1.0));
    let (w2, l2) = (f(p[6], 0.2, 2.0), f(p[7], 0.2, 2.0));
    let g = w1 * 10f32.powf(-f(p[8], 1.0, 6.0));
    let v = |x: f32, y: f32, z: f32| Vec3::new(x, y, z);
    let r = vec![
        v(0.0, 0.0, 0.0),
        v(w1, 0.0, 0.0),
        v(w1, l1, 0.0),
        v(0.0, l1, 0.0),
    ];
    let (x1, y1) = (x0 + w2, y0 + l2);
    let s = vec![v(x0, y0, g), v(x0, y1, g), v(x1, y1, g), v(x1, y0, g)];
    let d = |a: f32| f64::from(a);
    let want = parallel_rectangles(
        [0.0, d(w1)],
        [0.0, d(l1)],
        [d(x0), d(x1)],
        [d(y0), d(y1)],
        d(g),
    );
    (r, s, want)
}

/// Ehlert & Smith's corner sum for parallel rectangles `xs × ys` (the
/// receiver) and `ξs × ηs` at the distance `z`:
/// `F = 1/(2π A) Σ (−1)^(i+j+k+l) G(xᵢ − ξₖ, yⱼ − ηₗ)`.
fn parallel_rectangles(xs: [f64; 2], ys: [f64; 2], xis: [f64; 2], etas: [f64; 2], z: f64) -> f64 {
    let g = |x: f64, y: f64| {
        let (a, b) = ((y * y + z * z).sqrt(), (x * x + z * z).sqrt());
        let mut t = 0.0;
        if a > 0.0 {
            t += x * a * (x / a).atan();
        }
        if b > 0.0 {
            t += y * b * (y / b).atan();
        }
        t - 0.5 * z * z * (x * x + y * y + z * z).ln()
    };
    let mut s = 0.0;
    for (i, x) in xs.iter().enumerate() {
        for (j, y) in ys.iter().enumerate() {
            for (k, xi) in xis.iter().enumerate() {
                for (l, eta) in etas.iter().enumerate() {
                    let sign = if (i + j + k + l) % 2 == 0 { 1.0 } else { -1.0 };
                    s += sign * g(x - xi, y - eta);
                }
            }
        }
    }
    let area = (xs[1] - xs[0]) * (ys[1] - ys[0]);
    (s / (2.0 * core::f64::consts::PI * area)).max(0.0)
}

/// The pair's conditioning as `Estimate::error` documents it:
/// `κ = 2⁻²⁴ (M / t_r + M / t_s + M² / (t_r t_s))`, at most 1.
fn kappa(r: &[Vec3], s: &[Vec3]) -> f64 {
    let (r, s) = (to64(r), to64(s));
    let m = r
        .iter()
        .chain(&s)
        .map(|p| p.x.abs().max(p.y.abs()).max(p.z.abs()))
        .fold(0.0, f64::max);
    let (nr, ns) = (oracle::area2(&r).unit(), oracle::area2(&s).unit());
    let tr = r.iter().map(|p| ns.dot(p.sub(s[0]))).fold(0.0, f64::max);
    let ts = s.iter().map(|p| nr.dot(p.sub(r[0]))).fold(0.0, f64::max);
    (2f64.powi(-24) * (m / tr + m / ts + (m / tr) * (m / ts))).min(1.0)
}

/// The estimate's claims against the truth `want` for the pair `(r, s)`:
/// the error bounds the true error, and `converged` means within the
/// tolerance, beyond it by at most the documented rounding allowance
/// (which the test of convergence leaves out), `2⁻¹⁹ F + 16 κ min(F,
/// 1 − F)`.
fn check_claims(e: &formfactor::Estimate, want: f64, rel: f32, r: &[Vec3], s: &[Vec3]) {
    let what = (r, s);
    let err = (f64::from(e.value) - want).abs();
    assert!(
        err <= f64::from(e.error) + 1e-7 * want + 1e-12,
        "estimate {:e} below the error {err:e} (F {want:e}): {e:?} {what:?}",
        e.error
    );
    let allowance = 2f64.powi(-19) * want + 16.0 * kappa(r, s) * want.min(1.0 - want);
    if e.converged {
        assert!(
            err <= f64::from(rel) * want + allowance + 1e-7 * want + 1e-12,
            "converged with the error {err:e} beyond {rel:e} F (F {want:e}): {e:?} {what:?}"
        );
    }
}

fn constructed(input: &Input) -> (Vec<Vec3>, Vec<Vec3>) {
    let p = &input.params;
    let k1 = 3 + (p[0] % 4) as usize;
    let k2 = 3 + (p[1] % 4) as usize;
    if input.mode % 2 == 1 {
        // Sharing the edge (0,0,0)-(l,0,0); the receiver in z = 0 (y > 0),
        // the source on the half-plane at the dihedral angle φ.
        let l = range(p[2], 0.3, 2.0);
        let phi = range(p[3], 0.2, 3.0);
        let (w, h) = (range(p[4], 0.2, 2.0), range(p[5], 0.2, 2.0));
        let d = V3::new(0.0, phi.cos(), phi.sin());
        let (a, b) = (V3::new(0.0, 0.0, 0.0), V3::new(l, 0.0, 0.0));
        let r = vec![a, b, V3::new(l, w, 0.0), V3::new(0.0, w, 0.0)];
        let s = vec![b, a, d.scale(h), d.scale(h).add(V3::new(l, 0.0, 0.0))];
        return (round(&r), round(&s));
    }
    let nr = direction([p[2], p[3], p[4]]);
    let dir = nr.add(direction([p[5], p[6], p[7]]).scale(0.7)).unit();
    let dist = range(p[8], 0.3, 5.0);
    let r = convex(
        V3::default(),
        nr,
        range(p[9], 0.2, 2.0),
        k1,
        range(p[10], 0.0, 6.3),
    );
    let ns = dir
        .scale(-1.0)
        .add(direction([p[11], p[12], p[13]]).scale(0.7))
        .unit();
    let s = convex(
        dir.scale(dist),
        ns,
        range(p[14], 0.1, 3.0),
        k2,
        range(p[15], 0.0, 6.3),
    );
    (round(&r), round(&s))
}

fuzz_target!(|input: Input| {
    let rel = 10f32.powi(-2 - i32::from(input.tol % 5));
    let t = Tolerance::new(rel, BUDGET);
    if input.mode == 0 {
        let lr = usize::from(input.len_r % 7);
        let ls = usize::from(input.len_s % 7);
        let r: Vec<Vec3> = input.raw_r.iter().take(lr).map(|&b| vec(b)).collect();
        let s: Vec<Vec3> = input.raw_s.iter().take(ls).map(|&b| vec(b)).collect();
        check_raw(&r, &s, &t);
        return;
    }
    if input.mode % 4 == 2 {
        let (r, s, want) = close_plates(&input.params);
        let ab = polygon_to_polygon_with(&r, &s, &t).expect("close receiver");
        check_claims(&ab, want, rel, &r, &s);
        let ar = f64::from(r[1].x) * f64::from(r[2].y);
        let as_ = f64::from(s[2].x - s[0].x) * f64::from(s[1].y - s[0].y);
        let ba = polygon_to_polygon_with(&s, &r, &t).expect("close source");
        check_claims(&ba, want * ar / as_, rel, &s, &r);
        return;
    }
    let (r, s) = constructed(&input);
    let ab = polygon_to_polygon_with(&r, &s, &t).expect("constructed receiver");
    let ba = polygon_to_polygon_with(&s, &r, &t).expect("constructed source");
    for e in [ab, ba] {
        assert!((0.0..=1.0).contains(&e.value) && e.error.is_finite() && e.error >= 0.0);
    }
    let (r64, s64) = (to64(&r), to64(&s));
    // Polygons crossing each other are outside the documented claims.
    if surface::crossing(&r64, &s64) {
        return;
    }
    let (ar, as_) = (surface::area(&r64), surface::area(&s64));
    let (x, y) = (ar * ab.value as f64, as_ * ba.value as f64);
    let allowed = ar * ab.error as f64 + as_ * ba.error as f64 + 1e-6 * x.max(y);
    assert!(
        (x - y).abs() <= allowed,
        "reciprocity {x:e} vs {y:e} beyond the estimates ({allowed:e}): {ab:?} {ba:?} r {r:?} s {s:?}"
    );
    let want = surface::polygon_to_polygon(&r64, &s64, 1e-7);
    check_claims(&ab, want, rel, &r, &s);
});
