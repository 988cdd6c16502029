//! Regression tests for issue 16's findings 1, 3 and 6: the estimate of
//! `polygon_to_polygon_with` is honest on nearly touching pairs (close
//! parallel plates, plates meeting at a small angle, an edge almost
//! touching a face, a long thin box's matrix), `max_evaluations` bounds the
//! work on many-vertex polygons, and the contracts of tiny leaf arrays and
//! of outputs on an error are the documented ones.
//!
//! Oracles, all `f64` and independent of the crate: Howell's C-11 for
//! directly opposed rectangles, cross-checked against the Ehlert–Smith
//! corner sum (a different closed form); C-14 by superposition for the
//! edge near a face; the nested quadrature of `tests/common/surface.rs`
//! (itself checked against C-11, C-14 and C-41) for the angled plates.
//!
//! `cargo test --release --test honest_estimates -- --nocapture` prints the
//! figures that `docs/surfaces-estimates.md` quotes.

mod common;
use common::surface::{self, c11, c14};
use common::{poly64, v64};
use formfactor::{
    Error, Estimate, Tolerance, Vec3, matrix_report, point_to_polygon, point_to_polygon_many,
    polygon_to_polygon_in, polygon_to_polygon_with, view_factor_rows,
};

fn v(x: f32, y: f32, z: f32) -> Vec3 {
    Vec3::new(x, y, z)
}

/// A unit square in the plane `z = h`, facing up, or down (`down`).
fn square(h: f32, down: bool) -> Vec<Vec3> {
    let mut p = vec![
        v(0.0, 0.0, h),
        v(1.0, 0.0, h),
        v(1.0, 1.0, h),
        v(0.0, 1.0, h),
    ];
    if down {
        p.reverse();
    }
    p
}

/// The Ehlert–Smith corner sum for directly opposed unit squares at gap
/// `z` ([`parallel_rectangles`]).
fn ehlert_smith(z: f64) -> f64 {
    parallel_rectangles([0.0, 1.0], [0.0, 1.0], [0.0, 1.0], [0.0, 1.0], z)
}

/// The contract of an estimate against the true value `want`: the value
/// in `[0, 1]`, the error at most what that range allows and at least the
/// true error, and `converged` only where the true error is within the
/// tolerance.
fn assert_honest(e: &Estimate, want: f64, relative: f32, what: &str) -> f64 {
    let err = (f64::from(e.value) - want).abs();
    let most = f64::from(e.value.max(1.0 - e.value));
    assert!((0.0..=1.0).contains(&e.value), "{what}: {e:?}");
    assert!(
        e.error.is_finite() && f64::from(e.error) <= most,
        "{what}: error beyond the range: {e:?}"
    );
    assert!(
        err <= f64::from(e.error),
        "{what}: estimate {:e} below the error {err:e} (F {want}): {e:?}",
        e.error
    );
    if e.converged {
        assert!(
            err <= f64::from(relative) * want,
            "{what}: converged with the error {err:e} beyond {relative:e} F: {e:?}"
        );
    }
    err
}

/// Finding 1: unit squares facing each other at gaps `1e-4..1e-6` of their
/// size were `converged: true` after 140 evaluations with errors 70× the
/// tolerance (and an estimate of 1.9 at `1e-6`). Now the unresolved
/// triangles along the edges carry a bound, and the result says it did not
/// converge, with an estimate that bounds the error.
#[test]
fn close_parallel_plates_are_honest() {
    for &g in &[1e-4_f32, 1e-5, 1e-6] {
        let want = c11(1.0, 1.0, f64::from(g));
        let other = ehlert_smith(f64::from(g));
        assert!(
            (want - other).abs() < 1e-8,
            "oracles at {g}: {want} {other}"
        );
        let (r, s) = (square(0.0, false), square(g, true));
        for t in [Tolerance::DEFAULT, Tolerance::new(1e-3, 200_000)] {
            let e = polygon_to_polygon_with(&r, &s, &t).unwrap();
            let err = assert_honest(&e, want, t.relative, &format!("gap {g:e}"));
            println!(
                "gap {g:e} tol {:e}: F {} (Howell {want:.9}) error {err:.2e} estimate {:.2e} {} evaluations, converged {}",
                t.relative, e.value, e.error, e.evaluations, e.converged
            );
            assert!(!e.converged, "gap {g:e} cannot converge at {t:?}: {e:?}");
        }
    }
}

/// The capacity the docs state for close plates: at a gap of `1e-3` of the
/// plates' size, 1024 leaves and 200 000 evaluations reach `1e-3`; at
/// `1e-4`, 1024 leaves and 10⁶ evaluations reach `1e-2` (release only).
#[test]
fn close_parallel_plates_converge_with_capacity() {
    let mut cases = vec![(1e-3_f32, 1e-2_f32, 200_000_u32)];
    if !cfg!(debug_assertions) {
        cases.extend([(1e-3, 1e-3, 200_000), (1e-4, 1e-2, 1_000_000)]);
    }
    // 1024 leaves are 52 KiB: a thread with room for them.
    std::thread::Builder::new()
        .stack_size(8 << 20)
        .spawn(move || {
            for (g, rel, cap) in cases {
                let want = c11(1.0, 1.0, f64::from(g));
                let (r, s) = (square(0.0, false), square(g, true));
                let t = Tolerance::new(rel, cap);
                let e = polygon_to_polygon_in::<1024>(&r, &s, &t).unwrap();
                let err = assert_honest(&e, want, rel, &format!("gap {g:e}, 1024 leaves"));
                println!(
                    "gap {g:e}, 1024 leaves, {rel:e}, cap {cap}: error {err:.2e} estimate {:.2e} {} evaluations, converged {}",
                    e.error, e.evaluations, e.converged
                );
                assert!(e.converged, "gap {g:e} at {rel:e}, cap {cap}: {e:?}");
            }
        })
        .unwrap()
        .join()
        .unwrap();
}

/// Found by the `polygon_to_polygon` fuzz target: a 0.3 × 2 receiver and a
/// 0.3 × 0.55 source sharing an edge at about 11°; at `1e-2` the estimate
/// was 9.4e-4 against an error of 1.6e-3 (converged). The long root
/// triangle touching the source at a corner trusted its comparison while
/// the source's far edge was 18× closer than its length.
#[test]
fn plates_at_a_small_angle_are_honest() {
    let r = [
        v(0.0, 0.0, 0.0),
        v(0.302_567_96, 0.0, 0.0),
        v(0.302_567_96, 1.999_999_9, 0.0),
        v(0.0, 1.999_999_9, 0.0),
    ];
    let s = [
        v(0.302_567_96, 0.0, 0.0),
        v(0.0, 0.0, 0.0),
        v(0.0, 0.547_458_95, 0.110_975_42),
        v(0.302_567_96, 0.547_458_95, 0.110_975_42),
    ];
    let (r64, s64) = (poly64(&r), poly64(&s));
    let want = surface::polygon_to_polygon(&r64, &s64, 1e-10);
    let back = want * surface::area(&r64) / surface::area(&s64);
    let tolerances: &[f32] = if cfg!(debug_assertions) {
        &[1e-2, 1e-3]
    } else {
        &[1e-2, 1e-3, 1e-4, 1e-5, 1e-6]
    };
    for &rel in tolerances {
        let t = Tolerance::new(rel, 20_000);
        for (a, b, w, name) in [
            (&r[..], &s[..], want, "r -> s"),
            (&s[..], &r[..], back, "s -> r"),
        ] {
            let e = polygon_to_polygon_with(a, b, &t).unwrap();
            let err = assert_honest(&e, w, rel, &format!("{name} at {rel:e}"));
            println!(
                "angled {name} tol {rel:e}: F {} error {err:.2e} estimate {:.2e} {} evaluations, converged {}",
                e.value, e.error, e.evaluations, e.converged
            );
        }
    }
}

/// An edge almost touching a face: a unit square standing on the edge
/// `y = 1` of the floor at a height `ε` above it, facing the floor. By
/// superposition of Howell's C-14, `F = C14(1, 1 + ε) − C14(1, ε)`.
#[test]
fn edge_almost_touching_a_face_is_honest() {
    let floor = square(0.0, false);
    for &eps in &[1e-3_f32, 1e-5] {
        let wall = vec![
            v(0.0, 1.0, eps),
            v(1.0, 1.0, eps),
            v(1.0, 1.0, 1.0 + eps),
            v(0.0, 1.0, 1.0 + eps),
        ];
        // The wall's f32 corners: heights eps and 1 + eps as rounded.
        let (lo, hi) = (f64::from(wall[0].z), f64::from(wall[2].z));
        let want = c14(1.0, hi, 1.0) - c14(1.0, lo, 1.0);
        let aw = surface::area(&poly64(&wall));
        for t in [Tolerance::DEFAULT, Tolerance::new(1e-3, 200_000)] {
            let e = polygon_to_polygon_with(&floor, &wall, &t).unwrap();
            let err = assert_honest(&e, want, t.relative, &format!("floor -> wall at {eps:e}"));
            let b = polygon_to_polygon_with(&wall, &floor, &t).unwrap();
            let errb = assert_honest(&b, want / aw, t.relative, &format!("wall -> floor {eps:e}"));
            println!(
                "edge {eps:e} above the face, tol {:e}: floor->wall error {err:.2e} estimate {:.2e} converged {} ({} ev); wall->floor error {errb:.2e} estimate {:.2e} converged {} ({} ev)",
                t.relative,
                e.error,
                e.converged,
                e.evaluations,
                b.error,
                b.converged,
                b.evaluations
            );
        }
    }
}

/// Finding 1 through the matrix: the two squares `1e-4` apart were
/// counted converged by `view_factor_rows` with a wrong value; now the
/// summary's largest estimate covers both entries' errors, and they are
/// counted unconverged if the adaptive quadrature took them.
#[test]
fn matrix_counts_close_plates_unconverged() {
    let g = 1e-4_f32;
    let polys = [square(0.0, false), square(g, true)];
    let mut m = [0.0_f32; 4];
    let s = view_factor_rows(&polys, 0..2, &mut m, &Tolerance::DEFAULT, |_, _| 1.0).unwrap();
    let want = c11(1.0, 1.0, f64::from(g));
    println!("squares 1e-4 apart: {s:?} entries {} {}", m[1], m[2]);
    // The matrix takes this pair by the double contour sum (closed form
    // for parallel edges), which resolves it: then every entry must be
    // within the estimate the summary reports; a pair left to the
    // adaptive quadrature must be counted unconverged.
    if s.evaluations > 0 {
        assert_eq!(s.unconverged, 2, "{s:?}");
    }
    for f in [m[1], m[2]] {
        let err = (f64::from(f) - want).abs();
        assert!(
            err <= f64::from(s.max_relative_error) * f64::from(f),
            "{err:e} {s:?}"
        );
    }
}

/// The faces of an `a × b × c` box, inwards, each cut into 2 × 2 patches
/// (as the `view_factor_matrix` fuzz target builds them).
fn box_patches(a: f32, b: f32, c: f32) -> Vec<Vec<Vec3>> {
    let o = Vec3::ZERO;
    let (x, y, z) = (v(a, 0.0, 0.0), v(0.0, b, 0.0), v(0.0, 0.0, c));
    let quads = [
        (o, x, y),
        (z, y, x),
        (o, z, x),
        (y, x, z),
        (o, y, z),
        (x, z, y),
    ];
    let mut out = Vec::new();
    for (p, e1, e2) in quads {
        for i in 0..2 {
            for j in 0..2 {
                let (s0, s1) = (i as f32 / 2.0, (i + 1) as f32 / 2.0);
                let (t0, t1) = (j as f32 / 2.0, (j + 1) as f32 / 2.0);
                let at = |s: f32, t: f32| p + e1 * s + e2 * t;
                out.push(vec![at(s0, t0), at(s1, t0), at(s1, t1), at(s0, t1)]);
            }
        }
    }
    out
}

/// Found by the `view_factor_matrix` fuzz target: a 0.99 × 0.13125 × 9.12
/// box in 2 × 2 patches at `1e-3` had reciprocity off by 3.0 % while the
/// summary reported a largest estimate of 1.1e-3 and nothing unconverged.
/// The reciprocity gap must lie within the two entries' estimates.
#[test]
fn long_thin_box_matrix_is_honest() {
    let polys = box_patches(0.99, 0.131_25, 9.12);
    let n = polys.len();
    let rel = 1e-3_f32;
    let t = Tolerance::new(rel, 50_000);
    let mut m = vec![0.0_f32; n * n];
    let s = view_factor_rows(&polys, 0..n, &mut m, &t, |_, _| 1.0).unwrap();
    let report = matrix_report(&polys, &m).unwrap();
    println!("box 0.99 x 0.13125 x 9.12 at 1e-3: {s:?} {report:?}");
    let slack = 2.0 * f64::from(rel.max(s.max_relative_error)) + 1e-6;
    assert!(
        f64::from(report.max_reciprocity_error) <= slack,
        "reciprocity {} beyond the estimates ({slack:e}): {s:?}",
        report.max_reciprocity_error
    );
    for sum in [report.min_row_sum, report.max_row_sum] {
        assert!((f64::from(sum) - 1.0).abs() <= 2.0 * slack, "{report:?}");
    }
}

/// A regular `n`-gon of radius 1 at height `h`.
fn ngon(n: usize, h: f32, down: bool) -> Vec<Vec3> {
    let mut p: Vec<Vec3> = (0..n)
        .map(|i| {
            let a = 2.0 * core::f64::consts::PI * i as f64 / n as f64;
            v(a.cos() as f32, a.sin() as f32, h)
        })
        .collect();
    if down {
        p.reverse();
    }
    p
}

/// Finding 3: `max_evaluations` bounds the work. A pair of 1000-gons at
/// `Tolerance::new(1e-2, 1)` spent `35 (n − 2)` evaluations in the first
/// pass whatever the cap; now at most `max(max_evaluations, 35)`, not
/// converged, with an estimate that bounds the error.
#[test]
fn max_evaluations_bounds_the_work() {
    let n = if cfg!(debug_assertions) { 2000 } else { 4000 };
    let (r, s) = (ngon(n, 0.0, false), ngon(n, 1.0, true));
    // Coaxial unit disks 1 apart (C-41, (3 − √5)/2); the n-gons within
    // 1e-5 of it.
    let want = 0.5 * (3.0 - 5.0_f64.sqrt());
    for cap in [1_u32, 50, 1000] {
        let start = std::time::Instant::now();
        let e = polygon_to_polygon_with(&r, &s, &Tolerance::new(1e-2, cap)).unwrap();
        let took = start.elapsed();
        println!("{n}-gons, cap {cap}: {e:?} in {took:?}");
        assert!(e.evaluations <= cap.max(35), "cap {cap}: {e:?}");
        assert!(!e.converged, "cap {cap}: {e:?}");
        let err = (f64::from(e.value) - want).abs();
        assert!(err <= f64::from(e.error) + 1e-5, "cap {cap}: {err:e} {e:?}");
    }
}

/// Finding 6: any leaf count works, 0 and 1 included. Leaves that do not
/// fit are refined locally and frozen: a smooth pair (unit squares 1
/// apart) converges at `N = 0` and `N = 1`; a harder one (0.1 apart) does
/// not below 8 leaves, and says so with an estimate that bounds the error.
#[test]
fn small_leaf_arrays_are_honest() {
    for &(g, converges_small) in &[(1.0_f32, true), (0.1, false)] {
        let want = c11(1.0, 1.0, f64::from(g));
        let (r, s) = (square(0.0, false), square(g, true));
        let t = Tolerance::DEFAULT;
        let runs = [
            (0, polygon_to_polygon_in::<0>(&r, &s, &t).unwrap()),
            (1, polygon_to_polygon_in::<1>(&r, &s, &t).unwrap()),
            (48, polygon_to_polygon_with(&r, &s, &t).unwrap()),
        ];
        for (n, e) in runs {
            let err = assert_honest(&e, want, t.relative, &format!("{n} leaves, gap {g}"));
            println!("gap {g}, {n} leaves: {e:?} error {err:.2e}");
            if n == 48 || converges_small {
                assert!(e.converged, "gap {g}, {n} leaves: {e:?}");
            } else {
                assert!(!e.converged, "gap {g}, {n} leaves: {e:?}");
            }
        }
    }
}

/// Finding 6: the `point_to_polygon_many` doc example's check at the
/// documented bound (each result within `64 (ulp + 2⁻²⁴)` of the true
/// factor), on the 100 desk sensors of the report.
#[test]
fn batch_agrees_with_the_scalar_within_the_documented_bound() {
    let panel = [
        v(-0.3, -0.3, 2.0),
        v(-0.3, 0.3, 2.0),
        v(0.3, 0.3, 2.0),
        v(0.3, -0.3, 2.0),
    ];
    let points: Vec<Vec3> = (0..100)
        .map(|i| v(0.1 * (i % 10) as f32, 0.1 * (i / 10) as f32, 0.0))
        .collect();
    let mut f = vec![0.0; points.len()];
    point_to_polygon_many(&points, &[Vec3::Z], &panel, &mut f).unwrap();
    let bound = |x: f32| 64.0 * (x * f32::EPSILON + 1.0 / 16_777_216.0);
    let mut worst = 0.0_f64;
    for (p, &f) in points.iter().zip(&f) {
        let one = point_to_polygon(*p, Vec3::Z, &panel).unwrap();
        let truth = common::oracle::polygon_contour(v64(*p), v64(Vec3::Z), &poly64(&panel));
        for x in [f, one] {
            assert!(
                (f64::from(x) - truth).abs() <= f64::from(bound(x)),
                "{p:?}: {x} vs {truth}"
            );
        }
        assert!((f - one).abs() <= 2.0 * bound(one), "{p:?}: {f} vs {one}");
        worst = worst.max((f64::from(f) - f64::from(one)).abs() / f64::from(one));
    }
    println!("desk sensors: batch vs scalar at most {worst:.2e} relative");
}

/// Finding 6: one rule on an error for both batch functions: every output
/// they would fill is 0 (`view_factor_rows` used to leave its rows partly
/// filled).
#[test]
fn outputs_are_zero_on_an_error() {
    let floor = square(0.0, false);
    let ceiling = square(1.0, true);
    let bad = vec![v(0.0, 0.0, 2.0), v(f32::NAN, 0.0, 2.0), v(0.0, 1.0, 2.0)];
    let polys = [floor.clone(), ceiling.clone()];
    let t = Tolerance::DEFAULT;
    // A visibility hook that fails in row 1, after row 0 is filled.
    let mut m = vec![-1.0_f32; 4];
    let got = view_factor_rows(
        &polys,
        0..2,
        &mut m,
        &t,
        |i, _| if i == 1 { 2.0 } else { 1.0 },
    );
    assert_eq!(got.map_err(|e| e.error), Err(Error::InvalidVisibility));
    assert_eq!(m, vec![0.0; 4], "rows on an error");
    // Rows 1..2 only: row 0 untouched, row 1 zeroed.
    let mut m = vec![-1.0_f32; 4];
    let got = view_factor_rows(&polys, 1..2, &mut m, &t, |_, _| f32::NAN);
    assert_eq!(got.map_err(|e| e.error), Err(Error::InvalidVisibility));
    assert_eq!(m, vec![-1.0, -1.0, 0.0, 0.0]);
    // A wrong range or size: the whole buffer.
    let mut m = vec![-1.0_f32; 4];
    assert_eq!(
        view_factor_rows(&polys, 1..3, &mut m, &t, |_, _| 1.0).map_err(|e| e.error),
        Err(Error::RowRange)
    );
    assert_eq!(m, vec![0.0; 4]);
    let mut m = vec![-1.0_f32; 3];
    assert_eq!(
        view_factor_rows(&polys, 0..1, &mut m, &t, |_, _| 1.0).map_err(|e| e.error),
        Err(Error::MatrixSize)
    );
    assert_eq!(m, vec![0.0; 3]);
    // An invalid polygon.
    let polys = [floor.clone(), bad.clone()];
    let mut m = vec![-1.0_f32; 4];
    assert_eq!(
        view_factor_rows(&polys, 0..2, &mut m, &t, |_, _| 1.0).map_err(|e| e.error),
        Err(Error::NonFinite)
    );
    assert_eq!(m, vec![0.0; 4]);
    // The batch point function: the same rule.
    let mut out = vec![-1.0_f32; 3];
    let points = [v(0.5, 0.5, 0.0); 3];
    assert_eq!(
        point_to_polygon_many(&points, &[Vec3::Z], &bad, &mut out).map_err(|e| e.error),
        Err(Error::NonFinite)
    );
    assert_eq!(out, vec![0.0; 3]);
}

/// Fuzz finding 11 (`polygon_to_polygon` target, close-plates mode,
/// seeds 1766541001, 1766541002 within 120 s): parallel plates `3.5e-4`
/// apart, laterally offset by 0.8, each seen from the other nearly
/// edge-on: `F = 3.9e-10` (Ehlert–Smith), the crate `5.48e-10` with an
/// estimate of `7.0e-11`. The point factors are remainders `t_r t_s / M²`
/// of their contour terms and carry their rounding in that ratio; the
/// conditioning `κ` now has the term `M² / (t_r t_s)` (estimate 6.3e-9).
/// With it, the pair seeds 1766541012/13 found, 0.2-wide squares 0.02
/// above and 1 aside (`F = 1.3e-6`, error 2.8e-10 against an estimate of
/// 2.6e-10, converged).
#[test]
fn grazing_offset_plates() {
    let r = [
        v(0.0, 0.0, 0.0),
        v(1.1, 0.0, 0.0),
        v(1.1, 1.1, 0.0),
        v(0.0, 1.1, 0.0),
    ];
    let g = 0.000_347_850_55_f32;
    let s = [
        v(0.999_999_9, -1.0, g),
        v(0.999_999_9, -0.8, g),
        v(1.200_012_9, -0.8, g),
        v(1.200_012_9, -1.0, g),
    ];
    let want = parallel_rectangles(
        [0.0, 1.1_f32 as f64],
        [0.0, 1.1_f32 as f64],
        [0.999_999_9_f32 as f64, 1.200_012_9_f32 as f64],
        [-1.0, -0.8_f32 as f64],
        f64::from(g),
    );
    let e = polygon_to_polygon_with(&r, &s, &Tolerance::new(1e-4, 20_000)).unwrap();
    println!("grazing offset plates: F {want:e}, {e:?}");
    let err = (f64::from(e.value) - want).abs();
    assert!(err <= f64::from(e.error), "{err:e} {e:?}");
    // 0.2-wide squares 0.02 above and 1 aside.
    let r = [
        v(0.0, 0.0, 0.0),
        v(0.2, 0.0, 0.0),
        v(0.2, 0.2, 0.0),
        v(0.0, 0.2, 0.0),
    ];
    let (x0, x1, y0, y1, g) = (
        -1.0_f32,
        -0.8_f32,
        -1.0_f32,
        -0.799_972_53_f32,
        0.019_992_976_f32,
    );
    let s = [v(x0, y0, g), v(x0, y1, g), v(x1, y1, g), v(x1, y0, g)];
    let d = f64::from;
    let want = parallel_rectangles(
        [0.0, d(0.2)],
        [0.0, d(0.2)],
        [d(x0), d(x1)],
        [d(y0), d(y1)],
        d(g),
    );
    for rel in [1e-2_f32, 1e-4, 1e-6] {
        let e = polygon_to_polygon_with(&r, &s, &Tolerance::new(rel, 20_000)).unwrap();
        println!("grazing squares at {rel:e}: F {want:e}, {e:?}");
        let err = (f64::from(e.value) - want).abs();
        assert!(err <= f64::from(e.error), "{rel:e}: {err:e} {e:?}");
    }
}

/// Ehlert & Smith's corner sum for parallel rectangles `xs × ys` (the
/// receiver) and `ξs × ηs` at the distance `z`:
/// `F = 1/(2π A) Σ (−1)^(i+j+k+l) G(xᵢ − ξₖ, yⱼ − ηₗ)`,
/// `G = x √(y² + z²) atan(x / √(y² + z²)) + y √(x² + z²) atan(y / √(x² + z²))
/// − (z² / 2) ln(x² + y² + z²)`.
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
    s / (2.0 * core::f64::consts::PI * (xs[1] - xs[0]) * (ys[1] - ys[0]))
}

/// Fuzz finding 12 (`polygon_to_polygon` target, constructed mode, seed
/// 616161 within 100 s, at 28d8445): plates sharing an edge at a dihedral
/// angle of 11.5° (the target's smallest, 0.2 rad), at `relative: 1e-4`.
/// The receiver's factor was `0.39599034` with an estimate of `6.4e-5`,
/// converged, against the reference `0.3958623` (an error of `1.28e-4`,
/// twice the estimate and three times the tolerance). Cause: the two
/// leaves beside the shared corners, where the source's lateral edges
/// leave the receiver's corners at 11.5° above its side edges, had their
/// rule and children agree within `6e-7` while both were `6.2e-5` off
/// (the point factor is homogeneous of degree 0 about the corner, with a
/// narrow feature along the side edge that neither rule's nodes see).
/// Fixed by treating every triangle that the source's boundary touches
/// at a point as unresolved (its bound `a · max(m, 1 − m)`).
#[test]
fn edge_sharing_plates_at_a_small_angle() {
    let r = [
        v(0.0, 0.0, 0.0),
        v(0.3, 0.0, 0.0),
        v(0.3, 0.465_237_44, 0.0),
        v(0.0, 0.465_237_44, 0.0),
    ];
    let s = [
        v(0.3, 0.0, 0.0),
        v(0.0, 0.0, 0.0),
        v(0.0, 0.196_019_93, 0.039_735_21),
        v(0.3, 0.196_019_93, 0.039_735_21),
    ];
    honest_at_loose_tolerances(&r, &s, "11.5 degrees");
}

/// Fuzz finding 12, the same cause in CI's run (`polygon_to_polygon`
/// target, seed 1798085962, at e209776): a shared edge at 50°, at
/// `relative: 1e-4`, the value `0.107570834` with an estimate of
/// `1.22e-5`, converged, against `0.10758370` (error `1.29e-5`).
#[test]
fn lateral_edge_leaving_a_shared_corner() {
    let r = [
        v(0.0, 0.0, 0.0),
        v(0.3, 0.0, 0.0),
        v(0.3, 1.100_121_3, 0.0),
        v(0.0, 1.100_121_3, 0.0),
    ];
    let s = [
        v(0.3, 0.0, 0.0),
        v(0.0, 0.0, 0.0),
        v(0.0, 0.127_725_6, 0.153_903_11),
        v(0.3, 0.127_725_6, 0.153_903_11),
    ];
    honest_at_loose_tolerances(&r, &s, "50 degrees");
}

/// Finding 12's other form (found by the scan below): a source whose
/// shared edge ends inside the receiver's edge, its corner at
/// `(0.1634894, 0, 0)` on the receiver's edge from 0 to `0.2547`, at 95°.
/// At `relative: 1e-5` the value was `0.10262772` with an estimate of
/// `1.47e-6`, converged, against `0.10262524` (error `2.47e-6`): the leaf
/// holding the corner on its edge had its rule and children agree within
/// `3.8e-8` while both were `2.5e-6` off.
#[test]
fn source_corner_on_the_receivers_edge() {
    let (r, s) = edge_sharing(
        95.184_715,
        0.254_693_06,
        0.330_062_9,
        0.305_517_05,
        0.0,
        0.163_489_4,
    );
    honest_at_loose_tolerances(&r, &s, "95 degrees");
}

/// [`assert_honest`] on the pair `r → s` at `relative` 1e-2..1e-5, against
/// the `f64` nested quadrature.
fn honest_at_loose_tolerances(r: &[Vec3], s: &[Vec3], what: &str) {
    let want = surface::polygon_to_polygon(&poly64(r), &poly64(s), 1e-9);
    for relative in [1e-2_f32, 1e-3, 1e-4, 1e-5] {
        let e = polygon_to_polygon_with(r, s, &Tolerance::new(relative, 200_000)).unwrap();
        assert_honest(&e, want, relative, &format!("{what} at {relative:e}"));
    }
}

/// A receiver `[0, a] × [0, b]` in `z = 0` facing up, and a source on the
/// segment `[x0, x1]` of its edge `y = 0`, `w` wide, leaning at `degrees`
/// to the receiver (the dihedral angle between their faces).
fn edge_sharing(degrees: f32, a: f32, b: f32, w: f32, x0: f32, x1: f32) -> ([Vec3; 4], [Vec3; 4]) {
    let t = degrees.to_radians();
    let (cy, sz) = (w * t.cos(), w * t.sin());
    (
        [
            v(0.0, 0.0, 0.0),
            v(a, 0.0, 0.0),
            v(a, b, 0.0),
            v(0.0, b, 0.0),
        ],
        [
            v(x1, 0.0, 0.0),
            v(x0, 0.0, 0.0),
            v(x0, cy, sz),
            v(x1, cy, sz),
        ],
    )
}

/// Finding 12's class at large: seeded edge-sharing pairs (dihedral angle
/// 2°..175°, sizes over two decades, the source's edge on the receiver's,
/// beyond it, or ending inside it) at `relative` 1e-2..1e-5, every
/// estimate against the `f64` nested quadrature (`docs/surfaces-estimates.md`
/// has the figures before and after the fix). `cargo test --release --test honest_estimates edge_sharing_pairs
/// -- --nocapture` prints the worst error/estimate ratio and the
/// evaluations; `EDGE_SCAN=n` scans `n` pairs (default 60, 8 in debug).
#[test]
fn edge_sharing_pairs_are_honest() {
    let n: usize = std::env::var("EDGE_SCAN")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(if cfg!(debug_assertions) { 8 } else { 60 });
    let mut rng = common::Rng(1);
    let (mut worst, mut evaluations, mut results) = (0.0_f64, 0_u64, 0);
    let mut below = Vec::new();
    for _ in 0..n {
        let deg = rng.range(2.0, 175.0) as f32;
        let a = rng.range(-1.5, 0.5).exp() as f32;
        let b = rng.range(-2.5, 1.5).exp() as f32;
        let w = rng.range(-3.0, 1.0).exp() as f32;
        let x0 = if rng.unit() < 0.5 {
            0.0
        } else {
            rng.range(-0.5, 0.5) as f32 * a
        };
        let x1 = if rng.unit() < 0.5 {
            a
        } else {
            a + rng.range(-0.5, 0.5) as f32 * a
        };
        if x1 <= x0 + 0.01 {
            continue;
        }
        let (r, s) = edge_sharing(deg, a, b, w, x0, x1);
        let want = surface::polygon_to_polygon(&poly64(&r), &poly64(&s), 1e-10);
        for relative in [1e-2_f32, 1e-3, 1e-4, 1e-5] {
            let e = polygon_to_polygon_with(&r, &s, &Tolerance::new(relative, 1_000_000)).unwrap();
            let what = format!("{deg} degrees, {a} x {b}, w {w}, edge {x0}..{x1} at {relative:e}");
            let err = (f64::from(e.value) - want).abs();
            if err > f64::from(e.error) {
                below.push(format!(
                    "{what}: estimate {:e} below the error {err:e} (F {want}): {e:?}",
                    e.error
                ));
            }
            worst = worst.max(err / f64::from(e.error));
            evaluations += u64::from(e.evaluations);
            results += 1;
        }
    }
    println!(
        "edge-sharing scan: {results} results, {} estimates below the error, worst error/estimate {worst:.3}, {evaluations} evaluations",
        below.len()
    );
    assert!(below.is_empty(), "{}", below.join("\n"));
}
