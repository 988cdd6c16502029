//! Polygons with many vertices (tessellated disks, CAD outlines): the
//! documented bound of `point_to_polygon` and `point_to_polygon_many`,
//! `64 (ulp + 2⁻²⁴)`, holds for regular n-gons up to 10⁵ vertices
//! (release; 4 096 in debug), against two `f64` oracles:
//!
//! - the exact form factor of a regular n-gon seen from a point on its
//!   axis, in closed form (below), on the exact vertices, with an
//!   allowance for rounding them to `f32`;
//! - the `f64` contour sum of `common::oracle` on the same `f32` vertices
//!   (exactly clipped), for poses that have no closed form.
//!
//! The receiver is at the origin, so the receiver-relative coordinates are
//! exact and the bound's rounding floor is zero. `cargo test --release
//! --test many_vertices -- --nocapture` prints the errors.

mod common;

use common::oracle::polygon_contour;
use common::{V3, poly64, ulp32, v32, v64};
use formfactor::{Vec3, point_to_polygon, point_to_polygon_many};
use std::f64::consts::PI;

/// The vertex counts checked: to 10⁵ in release, to 4 096 in debug.
fn counts() -> &'static [usize] {
    if cfg!(debug_assertions) {
        &[3, 4, 7, 64, 256, 1000, 4096]
    } else {
        &[3, 4, 7, 64, 256, 1000, 4096, 10_000, 33_333, 100_000]
    }
}

/// The vertices `c + R (cos φₖ, sin φₖ, 0)`, `φₖ = −2π k / n` (and every
/// other one at radius `inner · R` when `inner` is given: a star),
/// counter-clockwise seen from below: the front faces −z.
fn ngon(n: usize, c: V3, r: f64, inner: Option<f64>) -> Vec<Vec3> {
    (0..n)
        .map(|k| {
            let t = -2.0 * PI * k as f64 / n as f64;
            let rk = match inner {
                Some(f) if k % 2 == 1 => r * f,
                _ => r,
            };
            v32(V3::new(c.x + rk * t.cos(), c.y + rk * t.sin(), c.z))
        })
        .collect()
}

/// The exact form factor from the origin, normal `(sin β, 0, cos β)`, to
/// the regular n-gon of circumradius `r` centred on the z axis at height
/// `h`, facing the origin, wholly above the receiver's tangent plane
/// (`tan β < h / r`).
///
/// Derivation (Lambert's contour sum, every edge alike): with
/// `L² = r² + h²` and `α = 2π/n`, the edge from `vₖ` to `vₖ₊₁` subtends
/// `θ = 2 asin(r sin(α/2) / L)` at the origin (its chord is
/// `2 r sin(α/2)`, both ends at distance `L`); its moment
/// `cₖ = vₖ × vₖ₊₁` has length `L² sin θ` and components
/// `(2 r h sin(α/2) cos mₖ, 2 r h sin(α/2) sin mₖ, −r² sin α)`, `mₖ` the
/// edge's mid-angle. The horizontal parts sum to zero over the `n` edges
/// (the `mₖ` are evenly spaced), so for any tilt that does not clip,
///
/// ```text
/// F = cos β · n θ r² sin α / (2π L² sin θ)
/// ```
///
/// (`→ cos β · r² / L²`, the coaxial disk, as `n → ∞`).
fn regular_ngon(n: usize, r: f64, h: f64, tilt: f64) -> f64 {
    let l2 = r * r + h * h;
    let alpha = 2.0 * PI / n as f64;
    let theta = 2.0 * (r * (alpha / 2.0).sin() / l2.sqrt()).asin();
    tilt.cos() * n as f64 * theta * r * r * alpha.sin() / (2.0 * PI * l2 * theta.sin())
}

/// The documented bound of both functions for a receiver at the origin:
/// `64 (ulp + 2⁻²⁴)`.
fn bound(f: f64) -> f64 {
    64.0 * (ulp32(f) + 2f64.powi(-24))
}

/// `point_to_polygon` and `point_to_polygon_many` (one receiver, and the
/// same receiver among others) at the origin with normal `n`.
fn both(n: Vec3, poly: &[Vec3]) -> (f64, f64) {
    let single = point_to_polygon(Vec3::ZERO, n, poly).expect("valid polygon");
    let receivers = [Vec3::ZERO, Vec3::new(0.01, 0.0, 0.0), Vec3::ZERO];
    let mut out = [0.0_f32; 3];
    point_to_polygon_many(&receivers, &[n], poly, &mut out).expect("valid polygon");
    assert_eq!(out[0], out[2], "one receiver twice in a batch");
    (single as f64, out[0] as f64)
}

/// One pose family, checked at every count: the errors of both functions
/// against `oracle(n, vertices)`, within `tolerance(F)`; prints them.
fn check(
    name: &str,
    normal: V3,
    poly: impl Fn(usize) -> Vec<Vec3>,
    oracle: impl Fn(usize, &[Vec3]) -> f64,
    tolerance: impl Fn(f64) -> f64,
) {
    let nr = v32(normal);
    let (mut worst, mut worst_ratio) = (0.0_f64, 0.0_f64);
    for &n in counts() {
        let vs = poly(n);
        let want = oracle(n, &vs);
        let (single, many) = both(nr, &vs);
        let tol = tolerance(want);
        println!(
            "{name:<22} n {n:>6}: F {want:.9}  point_to_polygon {:+.2e}  point_to_polygon_many {:+.2e}  (bound {:.1e})",
            (single - want) / want,
            (many - want) / want,
            tol / want,
        );
        for (what, got) in [
            ("point_to_polygon", single),
            ("point_to_polygon_many", many),
        ] {
            worst = worst.max((got - want).abs() / want);
            worst_ratio = worst_ratio.max((got - want).abs() / tol);
            assert!(
                (got - want).abs() <= tol,
                "{name}, {n} vertices, {what}: {got:e} vs {want:e}, error {:e} > {tol:e}",
                got - want
            );
        }
    }
    println!("{name:<22} worst relative error {worst:.2e}, {worst_ratio:.3} of the tolerance");
}

/// The `f64` contour sum on the same `f32` vertices.
fn contour(normal: V3) -> impl Fn(usize, &[Vec3]) -> f64 {
    move |_, vs: &[Vec3]| polygon_contour(V3::new(0.0, 0.0, 0.0), v64(v32(normal)), &poly64(vs))
}

/// The rounding of the vertices to `f32` (each coordinate within 2⁻²⁴
/// relative) moves a regular n-gon's form factor by a few 2⁻²⁴ of itself;
/// `oracles_agree` checks that 8 · 2⁻²⁴ covers it.
fn rounding(f: f64) -> f64 {
    8.0 * 2f64.powi(-24) * f
}

#[test]
fn oracles_agree_on_regular_ngons() {
    // The closed form against the f64 contour sum on the rounded vertices:
    // their difference is the effect of rounding the vertices, within the
    // allowance the closed-form checks add.
    for &(r, h, tilt) in &[
        (0.5, 1.0, 0.0),
        (5.0, 1.0, 0.0),
        (0.5, 1.0, 0.9),
        (0.1, 3.0, 1.2),
    ] {
        for &n in counts() {
            let vs = ngon(n, V3::new(0.0, 0.0, h), r, None);
            let normal = v64(v32(V3::new(f64::sin(tilt), 0.0, f64::cos(tilt))));
            let exact = regular_ngon(n, r, h, tilt);
            let summed = polygon_contour(V3::new(0.0, 0.0, 0.0), normal, &poly64(&vs));
            // The normal is rounded to f32 as well: its tilt moves F by
            // sin β · δβ with δβ within 2⁻²⁴.
            let tol = rounding(exact) + tilt.sin() * 2f64.powi(-23) * exact;
            assert!(
                (exact - summed).abs() <= tol,
                "r {r} h {h} tilt {tilt} n {n}: closed form {exact:e}, contour {summed:e}"
            );
        }
    }
    // The closed form's limit: the coaxial disk.
    let disk = 0.25 / 1.25;
    assert!((regular_ngon(1 << 20, 0.5, 1.0, 0.0) - disk).abs() < 1e-11);
}

#[test]
fn coaxial_ngon_radius_half_at_height_one() {
    // The held-out finding: radius 0.5 at height 1, receiver facing +z.
    check(
        "coaxial r 0.5 h 1",
        V3::new(0.0, 0.0, 1.0),
        |n| ngon(n, V3::new(0.0, 0.0, 1.0), 0.5, None),
        |n, _| regular_ngon(n, 0.5, 1.0, 0.0),
        |f| bound(f) + rounding(f),
    );
    check(
        "coaxial r 0.5 h 1 (f64)",
        V3::new(0.0, 0.0, 1.0),
        |n| ngon(n, V3::new(0.0, 0.0, 1.0), 0.5, None),
        contour(V3::new(0.0, 0.0, 1.0)),
        bound,
    );
}

#[test]
fn wide_and_tilted_ngons() {
    // F near 1: a wide n-gon close above the receiver.
    check(
        "coaxial r 5 h 1",
        V3::new(0.0, 0.0, 1.0),
        |n| ngon(n, V3::new(0.0, 0.0, 1.0), 5.0, None),
        |n, _| regular_ngon(n, 5.0, 1.0, 0.0),
        |f| bound(f) + rounding(f),
    );
    // A tilted receiver that does not clip: F = cos β · F_coaxial.
    let tilt = 1.0_f64;
    let normal = V3::new(tilt.sin(), 0.0, tilt.cos());
    let rounded = v64(v32(normal));
    let tilt32 = rounded.x.atan2(rounded.z);
    check(
        "tilted 1 rad r 0.5 h 1",
        normal,
        |n| ngon(n, V3::new(0.0, 0.0, 1.0), 0.5, None),
        |n, _| regular_ngon(n, 0.5, 1.0, tilt32),
        |f| bound(f) + rounding(f),
    );
    // Small and far: each edge subtends about 1e-7 rad at 10⁵ vertices.
    check(
        "coaxial r 0.01 h 10",
        V3::new(0.0, 0.0, 1.0),
        |n| ngon(n, V3::new(0.0, 0.0, 10.0), 0.01, None),
        |n, _| regular_ngon(n, 0.01, 10.0, 0.0),
        // F = 1e-6, far below 2⁻²⁴: 64 ulp of F alone (the docs' figure
        // for tiny far sources is at most 71 ulp).
        |f| 64.0 * ulp32(f) + rounding(f),
    );
}

#[test]
fn ngons_across_the_horizon() {
    // The regrouped sum: a steep receiver whose tangent plane cuts the
    // n-gon, the highest vertex at 47° elevation.
    let steep = V3::new(0.94, 0.0, 0.342);
    check(
        "steep clip",
        steep,
        |n| ngon(n, V3::new(0.0, 0.0, 1.0), 0.5, None),
        contour(steep),
        bound,
    );
    // The crescent sum: the boundary below 30° elevation.
    let side = V3::new(1.0, 0.0, 0.0);
    check(
        "crescent",
        side,
        |n| ngon(n, V3::new(0.2, 0.0, 2.0), 0.5, None),
        contour(side),
        bound,
    );
    // A low clip of a tilted pose.
    let low = V3::new(1.0, 0.0, -1.0);
    check(
        "low clip",
        low,
        |n| ngon(n, V3::new(1.0, 0.0, 1.0), 0.5, None),
        contour(low),
        bound,
    );
    // A wide n-gon cut near its middle: F about 0.45.
    let wide = V3::new(0.6, 0.0, 0.8);
    check(
        "wide clip r 5",
        wide,
        |n| ngon(n, V3::new(0.0, 0.0, 1.0), 5.0, None),
        contour(wide),
        bound,
    );
}

#[test]
fn non_convex_stars() {
    // Every other vertex at 0.6 of the radius: non-convex, the same
    // number of turns as vertices; above the plane and across it.
    let up = V3::new(0.0, 0.0, 1.0);
    check(
        "star",
        up,
        |n| ngon((n + 1) & !1, V3::new(0.3, -0.2, 1.0), 0.8, Some(0.6)),
        contour(up),
        bound,
    );
    let steep = V3::new(0.94, 0.0, 0.342);
    check(
        "star clipped",
        steep,
        |n| ngon((n + 1) & !1, V3::new(0.0, 0.0, 1.0), 0.8, Some(0.6)),
        contour(steep),
        bound,
    );
}

#[test]
fn disk_sampling_sums_every_disk() {
    // point_to_polygon_disks over a tessellated disk: (n − 2) · s² disks
    // (2.6e7 at 10⁵ vertices and 16 subdivisions, where a plain f32 sum
    // lost 2.5 %). The method's own error at 16 subdivisions is about
    // 2e-4 here; within 1e-3 of the closed form at every count.
    let (counts, s): (&[usize], u16) = if cfg!(debug_assertions) {
        (&[4, 64, 1000], 8)
    } else {
        (&[4, 64, 1000, 10_000, 100_000], 16)
    };
    for &n in counts {
        let vs = ngon(n, V3::new(0.0, 0.0, 1.0), 0.5, None);
        let want = regular_ngon(n, 0.5, 1.0, 0.0);
        let got = formfactor::point_to_polygon_disks(
            Vec3::ZERO,
            Vec3::Z,
            &vs,
            s,
            &mut formfactor::Unoccluded,
        )
        .expect("valid polygon") as f64;
        println!(
            "point_to_polygon_disks, {n} vertices, {s} subdivisions: {:+.2e}",
            (got - want) / want
        );
        assert!(
            (got - want).abs() <= 1e-3 * want,
            "{n} vertices: {got} vs {want}"
        );
    }
}
