//! The product rules of `polygon_to_polygon_occluded_with` (taken on the
//! receiver's pieces where the occluded point factor is analytic) against
//! an independent `f64` reference on tilted pairs, where the pieces are cut
//! by the events and the singular planes matter: a floor patch under a
//! floating plate or a wall patch below its plane (or touching it), the
//! source a wall patch or a ceiling patch of a unit cube (the View3D
//! comparison case), random sizes and places, partly shadowed pairs only. The reference integrates the `f64` occluded point
//! factor of `tests/occlusion/reference.rs` (its own booleans) over the
//! receiver by adaptive Gauss–Legendre (6 x 6 against the four children's)
//! on each of 12 x 12 cells. The estimate must bound the error at 1e-3
//! and at the default.
//!
//! `cargo test --release --test occluded_product_rules -- --nocapture`
//! prints the figures (30 pairs in release builds, one in debug).

mod common;
#[path = "occlusion/reference.rs"]
mod reference;

use common::oracle::gauss_legendre;
use common::{Rng, V3, poly64};
use formfactor::{Tolerance, Vec3, polygon_to_polygon_occluded_with};

fn v(x: f32, y: f32, z: f32) -> Vec3 {
    Vec3::new(x, y, z)
}

/// `∫∫ f` over `[x0, x1] × [y0, y1]` by the 6 x 6 Gauss–Legendre rule,
/// split into four where the children disagree by more than `tol`.
fn adaptive(
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
    f: &dyn Fn(f64, f64) -> f64,
    tol: f64,
    depth: u32,
) -> f64 {
    let gl = gauss_legendre(6);
    let rule = |a: f64, b: f64, c: f64, d: f64| {
        let mut s = 0.0;
        for &(u, wu) in &gl {
            for &(w, ww) in &gl {
                s += wu * ww * f(a + u * (b - a), c + w * (d - c));
            }
        }
        s * (b - a) * (d - c)
    };
    let (xm, ym) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
    let whole = rule(x0, x1, y0, y1);
    let quads = [
        (x0, xm, y0, ym),
        (xm, x1, y0, ym),
        (x0, xm, ym, y1),
        (xm, x1, ym, y1),
    ];
    let parts: f64 = quads.iter().map(|&(a, b, c, d)| rule(a, b, c, d)).sum();
    if depth == 0 || (parts - whole).abs() <= tol {
        return parts;
    }
    quads
        .iter()
        .map(|&(a, b, c, d)| adaptive(a, b, c, d, f, tol * 0.25, depth - 1))
        .sum()
}

/// `∫∫ f` over the square `[x0, x0 + q] × [y0, y0 + q]`: [`adaptive`] on
/// each of 12 x 12 cells (a rule and its children can agree by chance
/// where a kink crosses a large cell: the pair of the first failure of
/// this test was 1.2e-5 off with a single adaptive square, against a
/// fixed 200 x 200 grid).
fn reference(x0: f64, y0: f64, q: f64, f: &dyn Fn(f64, f64) -> f64) -> f64 {
    let m = 12;
    let h = q / m as f64;
    let mut total = 0.0;
    for i in 0..m {
        for j in 0..m {
            let (a, c) = (x0 + h * i as f64, y0 + h * j as f64);
            total += adaptive(a, a + h, c, c + h, f, 1e-12 * q * q, 8);
        }
    }
    total
}

#[test]
fn tilted_pairs_past_a_plate_are_honest() {
    let plate = vec![
        v(0.25, 0.25, 0.5),
        v(0.75, 0.25, 0.5),
        v(0.75, 0.75, 0.5),
        v(0.25, 0.75, 0.5),
    ];
    let occluders = vec![poly64(&plate)];
    let cases = if cfg!(debug_assertions) { 1 } else { 30 };
    let mut rng = Rng(0x0CC1_2026_0019);
    let r32 = |x: f64| x as f32;
    let (mut worst, mut shadowed, mut cheap) = (0.0_f64, 0, 0);
    let mut tried = 0;
    while shadowed < cases && tried < 20 * cases {
        tried += 1;
        // A floor patch, or a patch of the wall x = 0 (facing +x), below
        // the plate's plane or touching it (the cube's patches do), and a
        // patch of the wall x = 1 (facing -x) or of the ceiling.
        let on_wall = rng.unit() < 0.5;
        let (q, x0, y0) = (rng.range(0.1, 0.4), rng.unit(), rng.unit());
        let (x0, y0) = (r32(x0 * (1.0 - q)), r32(y0 * (1.0 - q)));
        let q32 = r32(q);
        let r = if on_wall {
            // (y, z) = (x0, y0), or the top edge on z = 0.5.
            let z0 = if rng.unit() < 0.5 {
                0.5 - q32
            } else {
                r32(rng.range(0.0, 0.5 - q))
            };
            vec![
                v(0.0, x0, z0),
                v(0.0, x0 + q32, z0),
                v(0.0, x0 + q32, z0 + q32),
                v(0.0, x0, z0 + q32),
            ]
        } else {
            vec![
                v(x0, y0, 0.0),
                v(x0 + q32, y0, 0.0),
                v(x0 + q32, y0 + q32, 0.0),
                v(x0, y0 + q32, 0.0),
            ]
        };
        let (p, a, b) = (r32(rng.range(0.1, 0.4)), rng.unit(), rng.unit());
        let (a, b) = (r32(a * (1.0 - p as f64)), r32(b * (1.0 - p as f64)));
        let s = if rng.unit() < 0.5 {
            vec![
                v(1.0, a, b),
                v(1.0, a, b + p),
                v(1.0, a + p, b + p),
                v(1.0, a + p, b),
            ]
        } else {
            vec![
                v(a, b, 1.0),
                v(a, b + p, 1.0),
                v(a + p, b + p, 1.0),
                v(a + p, b, 1.0),
            ]
        };
        let open = formfactor::polygon_to_polygon(&r, &s).unwrap() as f64;
        let s64 = poly64(&s);
        let (n, at): (V3, fn(f64, f64) -> V3) = if on_wall {
            (V3::new(1.0, 0.0, 0.0), |a, b| V3::new(0.0, a, b))
        } else {
            (V3::new(0.0, 0.0, 1.0), |a, b| V3::new(a, b, 0.0))
        };
        let f = |a: f64, b: f64| reference::occluded(at(a, b), n, &s64, &occluders);
        let area = q32 as f64 * q32 as f64;
        let (x0, y0, q) = if on_wall {
            (r[0].y as f64, r[0].z as f64, q32 as f64)
        } else {
            (x0 as f64, y0 as f64, q32 as f64)
        };
        let want = reference(x0, y0, q, &f) / area;
        // Partly shadowed only.
        if !(want > 1e-3 * open && want < open * (1.0 - 1e-4)) {
            continue;
        }
        shadowed += 1;
        for tolerance in [Tolerance::new(1e-3, 200_000), Tolerance::DEFAULT] {
            let e = polygon_to_polygon_occluded_with(&r, &s, &[&plate[..]], &tolerance).unwrap();
            let err = (e.value as f64 - want).abs();
            assert!(
                err <= e.error as f64,
                "estimate below the error {err:.3e}: {e:?} against {want} for {r:?} -> {s:?}"
            );
            worst = worst.max(err / e.error as f64);
            if e.evaluations <= 400 {
                cheap += 1;
            }
        }
    }
    assert_eq!(shadowed, cases, "too few partly shadowed pairs drawn");
    println!(
        "{shadowed} partly shadowed pairs x 2 tolerances: worst error / estimate {worst:.3}; {cheap} runs within 400 evaluations"
    );
}
