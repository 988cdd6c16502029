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
//!   relative), `|F − F_ref| ≤ error + 1e-7 F_ref`; and reciprocity holds
//!   within the two estimates, `|A_r F_rs − A_s F_sr| ≤ A_r e_rs + A_s
//!   e_sr` (plus 1e-6 of the larger side for the areas' rounding). Both
//!   are skipped for polygons crossing each other, outside the crate's
//!   documented claims (the estimate can miss the singular line of
//!   intersection: a crossing pair gave a reciprocity gap of 5e-4 against
//!   estimates of 1e-4).
#![no_main]

use arbitrary::Arbitrary;
use formfactor::{Error, Tolerance, Vec3, polygon_to_polygon_with};
use formfactor_fuzz::{V3, direction, frame, range, vec, vertex_list_error};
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
            // The first pass: 35 evaluations per fan triangle, two per edge.
            let first = 70 * r.len() as u32;
            assert!(e.evaluations <= BUDGET.max(first) + first, "{e:?}");
        }
        Err(e) => {
            let allowed = [
                Error::TooFewVertices,
                Error::NonFinite,
                Error::ZeroArea,
                Error::NonPlanar,
            ];
            assert!(allowed.contains(&e), "{e:?} for {r:?} {s:?}");
            if let Some(list) = vertex_list_error(r) {
                assert_eq!(e, list, "receiver's list error first");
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
            c.add(u.scale(size * a.cos())).add(w.scale(0.7 * size * a.sin()))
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
    let r = convex(V3::default(), nr, range(p[9], 0.2, 2.0), k1, range(p[10], 0.0, 6.3));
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
    let err = (ab.value as f64 - want).abs();
    assert!(
        err <= ab.error as f64 + 1e-7 * want + 1e-12,
        "estimate {:e} below the error {err:e} (F {want:e}): {ab:?} r {r:?} s {s:?}",
        ab.error
    );
});
