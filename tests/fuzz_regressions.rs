//! Inputs found by the fuzz targets in `fuzz/`, one named test each, with
//! the cause. Findings in the crate that are not fixed yet are `#[ignore]`d
//! with the reason; the fuzz targets tolerate them (narrowly, see
//! `fuzz/src/lib.rs`, "Findings") until `FUZZ_STRICT=1` is set. Run the
//! ignored ones with `cargo test --test fuzz_regressions -- --ignored`.
//!
//! The literals are the shortest decimal forms of the fuzzed bit patterns,
//! so they reproduce the inputs exactly.

mod common;
use common::oracle;
use common::{poly64, v64};
use formfactor::{Error, Vec3, clip_polygon, point_to_disk, point_to_point, point_to_polygon};

// Finding 1. Above 1e38 the point functions multiply both points by 2^-2
// before subtracting them (so the difference cannot overflow), which rounds
// every coordinate below 2^-124 (subnormal after the scaling). A separation
// made of such components then vanishes or changes direction.

/// Target `point_to_point`. The points differ only in z, by 1e-45, next to
/// a y of -1.7e38; scaled by 2^-2 both z become 0, so the crate reports
/// `CoincidentPoints` for distinct points. The receiver's normal is
/// perpendicular to the separation (edge-on): the kernel is exactly 0.
#[test]
fn prescale_makes_distinct_points_coincident_in_point_to_point() {
    let r = Vec3::new(-9.393_898_6e-26, -1.701_411_8e38, 0.0);
    let s = Vec3::new(-9.393_898_6e-26, -1.701_411_8e38, 1e-45);
    assert_ne!(r, s);
    let nr = Vec3::new(3.946e-42, 0.0, 0.0);
    let ns = Vec3::new(9.1826e-41, 1.136_903_1e-13, 1.067_421_86e-14);
    assert_eq!(point_to_point(r, nr, s, ns), Ok(0.0));
}

/// Target `point_to_disk` (the same cause, constructed from the finding):
/// a unit-area disk 1e-45 above the receiver, both facing each other, next
/// to coordinates of 2e38. The form factor is 1 to f32 precision; the crate
/// reports `CoincidentPoints`.
#[test]
fn prescale_makes_distinct_points_coincident_in_point_to_disk() {
    let r = Vec3::new(0.0, 2e38, 0.0);
    let c = Vec3::new(0.0, 2e38, 1e-45);
    assert_eq!(point_to_disk(r, Vec3::Z, c, -Vec3::Z, 1.0), Ok(1.0));
}

/// Target `point_to_point`. The separation is (0, -1e-45, 3.67e-40) next to
/// an x of -1.7e38; scaled by 2^-2 its y component rounded to 0, which
/// turned the source's cosine (about 2.7e-6 in truth) negative, so the
/// crate returned 0 where the kernel is 4.89e68. Fixed by prescaling only
/// when the difference overflows: the kernel is now seen to exceed
/// `f32::MAX`, which is the documented `Overflow`.
#[test]
fn prescale_rounds_a_subnormal_separation_in_point_to_point() {
    let r = Vec3::new(-1.713_613_5e38, 1e-45, 0.0);
    let nr = Vec3::new(0.0, 1.504_633e-36, 8.7531e-41);
    let s = Vec3::new(-1.713_613_5e38, 0.0, 3.673_42e-40);
    let ns = Vec3::new(1.368_348_9e-38, 2_706_048.0, 2.294_509e-39);
    let want = oracle::kernel(v64(r), v64(nr), v64(s), v64(ns));
    assert!(want > 4.8e68 && want < 5.0e68, "{want:e}");
    assert_eq!(point_to_point(r, nr, s, ns), Err(Error::Overflow));
}

// Finding 2.

/// Target `point_to_disk`. The disk approximation forms `area / d²` on the
/// separation scaled to [1, 2) and scales the ratio back afterwards; with
/// an area of 1e-45 (the smallest subnormal) that quotient rounds to 0,
/// although the true ratio `A / d²` is about 3e15 and the form factor 0.598.
#[test]
fn disk_ratio_underflows_for_a_subnormal_area() {
    let r = Vec3::new(-8.723_873e-31, -8.723_873e-31, -8.721_947e-31);
    let nr = Vec3::new(-8.725_317e-31, 4.802_157e30, 1.007_968_6e31);
    let c = Vec3::new(-3.975_118_5e-31, -8.723_873e-31, -3.961_31e-31);
    let nd = Vec3::new(-8.723_873e-31, 1.299_958_4e-38, -3.944_304_5e-31);
    let area = 1e-45;
    let want = oracle::disk_approx(v64(r), v64(nr), v64(c), v64(nd), f64::from(area));
    assert!((want - 0.597_729_749_376_695).abs() < 1e-12, "{want}");
    let got = f64::from(point_to_disk(r, nr, c, nd, area).unwrap());
    assert!(
        (got - want).abs() <= 1e-5 * want,
        "got {got:e}, want {want:e}"
    );
}

/// The same cause on a coaxial disk: area 2^-149 at height 1.5 · 2^-80, so
/// `A / d² ≈ 910` and `F = ρ / (ρ + π) ≈ 0.99656`.
#[test]
fn disk_ratio_underflows_on_a_tiny_coaxial_disk() {
    let h = 1.5 * 2.0_f32.powi(-80);
    let area = f32::from_bits(1);
    let c = Vec3::new(0.0, 0.0, h);
    let want = oracle::disk_approx(
        v64(Vec3::ZERO),
        v64(Vec3::Z),
        v64(c),
        v64(-Vec3::Z),
        f64::from(area),
    );
    assert!(want > 0.99 && want < 1.0, "{want}");
    let got = f64::from(point_to_disk(Vec3::ZERO, Vec3::Z, c, -Vec3::Z, area).unwrap());
    assert!(
        (got - want).abs() <= 1e-5 * want,
        "got {got:e}, want {want:e}"
    );
}

// Finding 3 (fixed).

/// Target `point_to_polygon`, against the contour sum of 2361104. A
/// triangle seen 1.8° from edge-on (the receiver 0.0125 in front of its
/// plane, 0.4 away): the terms of the sum do not cancel (mass 7.3 F ≤ 8 F),
/// so the docs then called the pose well-conditioned and promised 1e-5
/// relative, but the input sensitivity is 290 F and rounding `v − p` to f32
/// moved F by 1.58e-5 F. The regrouped sum of b9e9ea4 / bc948ab
/// (anchor-relative differences) brings it to 9e-7. Since finding 9 the
/// docs call such a pose ill-conditioned (sensitivity above 64 F); the
/// test keeps the 1e-5 the crate reaches here.
#[test]
fn well_conditioned_by_mass_but_nearly_edge_on() {
    let p = Vec3::new(0.885_299_7, 0.283_016_2, 0.723_918_9);
    let n = Vec3::new(-0.821_833_1, 0.402_858_23, 0.402_859_3);
    let poly = [
        Vec3::new(0.623_527_5, 0.570_495_6, 0.676_563_26),
        Vec3::new(0.676_563_26, 0.623_527_5, 0.570_495_6),
        Vec3::new(0.564_067_84, 0.640_579_2, 0.665_943_15),
    ];
    let (p64, n64, q) = (v64(p), v64(n), poly64(&poly));
    let want = oracle::polygon_contour(p64, n64, &q);
    let mass = oracle::polygon_contour_mass(p64, n64, &q);
    assert!(mass <= 8.0 * want, "not well-conditioned by the mass alone");
    let got = f64::from(point_to_polygon(p, n, &poly).unwrap());
    let tol = (1e-5 * want).max(1e-9);
    assert!(
        (got - want).abs() <= tol,
        "got {got:e}, want {want:e}, rel {:e}",
        (got - want).abs() / want
    );
}

/// Not a finding, kept as a guard: the error the crate does give for the
/// input of finding 1 is one of its documented variants, never a panic.
#[test]
fn prescale_findings_still_return_documented_results() {
    let r = Vec3::new(-9.393_898_6e-26, -1.701_411_8e38, 0.0);
    let s = Vec3::new(-9.393_898_6e-26, -1.701_411_8e38, 1e-45);
    let got = point_to_point(r, Vec3::X, s, Vec3::X);
    assert!(matches!(
        got,
        Ok(_) | Err(Error::CoincidentPoints) | Err(Error::Overflow)
    ));
}

// Finding 4.

/// Target `clip_polygon`. Prescaling only when a coordinate difference
/// overflows (the fix of finding 1) left out the heights: here every
/// difference is finite, but `n · (v − p)` for the vertex at
/// (1.8e-43, 3.39e38, 3.40e38) overflows (the components add up), so the
/// crossing's fraction was `∞ / ∞` and a NaN vertex came out. The prescale
/// is now also taken when a height overflows.
#[test]
fn clip_height_overflow_gave_a_nan_vertex() {
    let poly = [
        Vec3::new(-0.5, -0.5, 1.0),
        Vec3::new(-0.5, 0.5, 1.175_494_4e-38),
        Vec3::new(1.8e-43, 1.8e-43, 1.8e-43),
        Vec3::new(1.8e-43, 3.389_557_4e38, 3.396_151_4e38),
    ];
    let p = Vec3::new(4.5918e-41, 4.5918e-41, 4.5918e-41);
    let out = formfactor::clip_polygon::<8>(&poly, p, p).unwrap();
    assert!(out.iter().all(|v| v.is_finite()), "{out:?}");
    // Every vertex kept or made lies on the kept side, n · (v − p) ≥ 0, to
    // within the documented rounding of the cut edge's coordinates (here an
    // edge reaching 3.4e38).
    let n = common::V3::new(1.0, 1.0, 1.0).unit();
    for v in &out {
        let h = n.dot(v64(*v).sub(v64(p)));
        assert!(h >= -1e-5 * 3.4e38, "{v:?} behind: {h:e}");
    }
}

// Finding 5.

/// Target `clip_polygon`. The heights were finite, but their difference
/// `h_a − h_b` (the crossing's denominator) overflowed: an edge from
/// 3.4e38 to the origin across a plane near 3.4e38 has heights of about
/// ±1.96e38, the fraction became `h_a / ∞ = 0`, and the crossing collapsed
/// onto the kept vertex instead of lying halfway. The clip now prescales by
/// 2⁻³ whenever a height exceeds 1e38.
#[test]
fn clip_height_difference_overflow_collapsed_a_crossing() {
    let poly = [
        Vec3::new(3.396_125_6e38, 3.396_151_4e38, 1.375_72e-40),
        Vec3::new(-0.0, -0.0, -0.0),
        Vec3::new(-0.0, 0.0, 0.0),
        Vec3::new(0.0, 0.0, 0.0),
    ];
    let p = Vec3::new(3.389_531_4e38, 4.9e-44, 0.0);
    let n = Vec3::new(3.396_151_4e38, 3.396_151_4e38, -3.396_151_4e38);
    let out = formfactor::clip_polygon::<8>(&poly, p, n).unwrap();
    let want = common::oracle::clip(&poly64(&poly), v64(p), v64(n).unit());
    assert_eq!(out.len(), want.len(), "{out:?} vs {want:?}");
    for (g, w) in out.iter().zip(&want) {
        let d = v64(*g).sub(*w).norm();
        assert!(d <= 1e-5 * w.norm().max(1.0), "{g:?} vs {w:?}");
    }
}

// Finding 6.

/// Target `disk_sampling`. The visibility hook was asked about the point
/// `w0 + a (w1 − w0) + b (w2 − w0)`, whose edge vectors overflow for
/// corners near ±3.4e38: the hook got an infinite coordinate (and, asked
/// with it, returned NaN). The sample point is now a convex combination of
/// halved corners, always finite and inside the triangle's bounding box.
#[test]
fn disk_sampling_asked_about_an_infinite_point() {
    let poly = [
        Vec3::new(-0.5, -3.376_239_1e38, -3.402_823_5e38),
        Vec3::new(-0.503_906_2, 1.175_494_4e-38, 1.701_450_6e38),
        Vec3::new(0.500_015_2, -2.21e-43, 8.8e-44),
        Vec3::new(8.8e-44, 6.8606e-41, 6.8518e-41),
    ];
    let mut asked = Vec::new();
    let mut hook = |_: Vec3, s: Vec3| {
        asked.push(s);
        if s.is_finite() { 1.0 } else { f32::NAN }
    };
    let n = Vec3::new(0.0, 1.1e-44, 1.0);
    let got = formfactor::point_to_polygon_disks(Vec3::ZERO, n, &poly, 3, &mut hook);
    assert!(asked.iter().all(|s| s.is_finite()), "{asked:?}");
    assert!(got.is_ok(), "{got:?}");
}

// Finding 9 (finding 3 again, on the regrouped sum).

/// Target `point_to_polygon`, on 596e6a3. A triangle wholly in front of the
/// tangent plane, seen 1.3° from edge-on (the receiver 0.056 in front of
/// its plane, 2.3–3.6 away): mass 4.6 F, so the docs' "well-conditioned
/// poses" bullet, whose criterion was then the mass alone, promised 1e-5
/// relative; the crate was off by 1.026e-5 F. The cause was the claim: the
/// input sensitivity is 424 F, so rounding the inputs alone moves `F` by
/// about `ε/2 · 424 F = 2.5e-5 F`, and no f32 formulation can promise 1e-5.
/// The docs' class now also requires a sensitivity of at most 64 F; this
/// pose is ill-conditioned and held to that bound, and to the 256-bit
/// report's `8 × floor` (`4 ε · sensitivity`).
#[test]
fn well_conditioned_by_mass_but_nearly_edge_on_again() {
    let p = Vec3::new(-5.501_129, -6.252_578_7, -3.432_754_5);
    let n = Vec3::new(0.0, 0.707_560_06, -0.706_653_24);
    let poly = [
        Vec3::new(-3.905_883_8, -3.293_914_8, -4.708_13),
        Vec3::new(-3.772_415_2, -4.525_436_4, -3.339_569),
        Vec3::new(-4.118_118_3, -4.459_152, -3.751_739_5),
    ];
    let (p64, n64, q) = (v64(p), v64(n), poly64(&poly));
    let want = oracle::polygon_contour(p64, n64, &q);
    let mass = oracle::polygon_contour_mass(p64, n64, &q);
    let sensitivity = oracle::polygon_sensitivity(p64, n64, &q);
    assert!(
        mass <= 8.0 * want,
        "the mass alone calls it well-conditioned"
    );
    assert!(
        !oracle::is_well_conditioned(p64, n64, &q, want, mass),
        "sensitivity {:.0} F",
        sensitivity / want
    );
    let (regime, _) = common::check_polygon(p, n, &poly);
    assert_eq!(regime, common::Regime::IllConditioned);
    let got = f64::from(point_to_polygon(p, n, &poly).unwrap());
    let floor8 = 4.0 * f64::from(f32::EPSILON) * sensitivity;
    assert!(
        (got - want).abs() <= floor8,
        "got {got:e}, want {want:e}, 8 x floor {floor8:e}"
    );
}

// Finding 10.

/// Target `point_to_polygon` (split additivity), on b60749d. One half of a
/// split octagon has a vertex whose height above the tangent plane rounds
/// to exactly 0, after a vertex 7.8e-8 below it: the entry point on that
/// edge, nearly parallel to the plane (`n · e = 7.8e-8`), was taken from
/// the moment formula `n × c / (n · e)`, whose rounding (`ε |c| / |n · e|`,
/// here 0.04) moved it off the edge's line; F came out 6e-5 too high on a
/// well-conditioned pose. The formula is now used only where its rounding
/// is below that of the anchor-relative point.
#[test]
fn entry_on_an_edge_nearly_parallel_to_the_tangent_plane() {
    let p = Vec3::new(-3.965_911_9, -3.968_75, -4.031_25);
    let n = Vec3::new(3.384_971_3e-7, -0.707_106_95, -0.707_106_6);
    let poly = [
        Vec3::new(-4.0, -4.0, -4.0),
        Vec3::new(-4.0, -3.795_99, -3.795_99),
        Vec3::new(-3.890_655_5, -3.908_325_2, -3.798_980_7),
        Vec3::new(-3.847_046, -4.078_613_3, -3.925_659_2),
        Vec3::new(-3.952_377_3, -4.218_399, -4.170_761),
        Vec3::new(-4.069_107, -4.148_102, -4.217_209),
        Vec3::new(-4.108_291_6, -4.090_454, -4.198_745_7),
        Vec3::new(-4.152_42, -3.923_797_6, -4.076_202_4),
    ];
    let (regime, err) = common::check_polygon(p, n, &poly);
    assert_eq!(regime, common::Regime::WellConditioned, "{err:e}");
}

// Crashes that were the targets' own (a property stated too strongly), kept
// as tests of the behaviour the targets now check.

/// Target `point_to_point`: cosines of 2e-17, below what the plain `f64`
/// formula resolves (the separation's x component, -9.25e-28 - 4.8e-44,
/// rounds in `f64`, so the oracle's `kernel` returns 0); the crate forms
/// the separation exactly and gets the kernel, `(34 · 2⁻¹⁴⁹)² / (3π |d|⁴)`
/// with `|d| = √2 · 9.250028e-28`, about 8.2e19. The target now sums the
/// dot products exactly.
#[test]
fn kernel_at_cosines_below_f64_resolution() {
    let a = 9.250_028e-28_f32;
    let r = Vec3::new(f32::from_bits(34), 0.0, 0.0);
    let s = Vec3::new(-a, 0.0, a);
    let nr = Vec3::new(-a, -a, -a);
    let ns = Vec3::new(4.609_175e-28, 4.609_175e-28, 4.609_175e-28);
    let tiny = f64::from(f32::from_bits(34));
    let d2 = 2.0 * f64::from(a) * f64::from(a);
    let want = tiny * tiny / (3.0 * core::f64::consts::PI * d2 * d2);
    let got = f64::from(point_to_point(r, nr, s, ns).unwrap());
    assert!(
        (got - want).abs() <= 16.0 * f64::from(f32::EPSILON) * want,
        "got {got:e}, want {want:e}"
    );
}

/// Target `clip_polygon`: a cut point in the subnormal range lies on the
/// plane only to within a subnormal ulp (2⁻¹⁴⁹), not to a relative bound.
#[test]
fn subnormal_cut_point_is_within_a_subnormal_ulp_of_the_plane() {
    let poly = [
        Vec3::new(3.35e-43, 0.0, 0.0),
        Vec3::ZERO,
        Vec3::ZERO,
        Vec3::ZERO,
        Vec3::ZERO,
    ];
    let p = Vec3::new(0.0, 0.0, 1.86e-43);
    let n = Vec3::new(-1.479_338_3e29, -1.485_139_6e29, -1.485_139_6e29);
    let out = clip_polygon::<8>(&poly, p, n).unwrap();
    let nn = v64(n).unit();
    for x in out.iter().filter(|x| !poly.contains(x)) {
        let h = nn.dot(v64(*x).sub(v64(p)));
        assert!(
            h.abs() <= 2.0 * f64::from(f32::from_bits(1)),
            "{x:?} at {h:e}"
        );
    }
}

/// Target `clip_polygon`: a polygon lying in the clip plane is kept whole
/// by both sides (vertices on the plane are kept), so the two sides' areas
/// do not add up to the whole; the target's additivity check now needs a
/// clean cut.
#[test]
fn polygon_in_the_clip_plane_is_kept_by_both_sides() {
    let square = [
        Vec3::new(0.0, 0.0, 0.0),
        Vec3::new(1.0, 0.0, 0.0),
        Vec3::new(1.0, 1.0, 0.0),
        Vec3::new(0.0, 1.0, 0.0),
    ];
    for n in [Vec3::Z, -Vec3::Z] {
        let out = clip_polygon::<8>(&square, Vec3::ZERO, n).unwrap();
        assert_eq!(out.as_slice(), &square[..]);
    }
}

// Finding 7.

/// Target `point_to_point`. The receiver's normal (524288, 2.6e-41, 0) was
/// scaled to a largest component of 1, which flushed its tiny y component,
/// the only one that meets the separation: the cosine became 0 and the
/// kernel 0, where the exact value is 1.74e21 (a cosine of 1e-50, below the
/// f32 range, over a separation of 1.5e-36). Normals now keep 2¹⁰⁰ of
/// headroom, and the kernel's factors are combined by their exponents
/// before the one final scaling.
#[test]
fn kernel_with_a_cosine_below_the_f32_range() {
    let p = Vec3::new(0.0, 3.59e-43, 1.504_678_5e-36);
    let np = Vec3::new(524_288.0, 2.6187e-41, 0.0);
    let q = Vec3::new(0.0, 3.673_42e-40, 6.703_991e-39);
    let nq = Vec3::new(0.0, -0.0, 1.000_007_5);
    let want = oracle::kernel(v64(p), v64(np), v64(q), v64(nq));
    assert!(want > 1.7e21 && want < 1.8e21, "{want:e}");
    let got = f64::from(point_to_point(p, np, q, nq).unwrap());
    assert!(
        (got - want).abs() <= 1e-5 * want,
        "got {got:e}, want {want:e}"
    );
}

/// Target `point_to_point`, after the first fix of finding 7: a source
/// normal whose components span 2²⁰⁹ (6.2e32 beside 1.6e-30, the small one
/// alone meeting the separation) still lost its small component to the
/// subnormal range with 2⁶⁰ of headroom (41 ulp); 2¹⁰⁰ keeps it exact.
#[test]
fn kernel_with_a_normal_spanning_two_hundred_binades() {
    let p = Vec3::new(1.7937e-41, 1.136_872_7e-13, -1.454_326_1e-7);
    let np = Vec3::new(1.18e-43, -3.020_084_2e-13, 6.1223e-41);
    let q = Vec3::new(1.7937e-41, 0.0, -1.454_326_1e-7);
    let nq = Vec3::new(3.580_361_7e17, 1.577_721_8e-30, -6.235_846_3e32);
    let want = oracle::kernel(v64(p), v64(np), v64(q), v64(nq));
    let got = f64::from(point_to_point(p, np, q, nq).unwrap());
    assert!(
        (got - want).abs() <= 16.0 * common::ulp32(want),
        "got {got:e}, want {want:e}"
    );
}

/// Target `point_to_point`. The separation's large components cancel in the
/// receiver's cosine, leaving the 1e-24 parts: the compensated dot product
/// (error `ε² Σ |aᵢ bᵢ|`) was off by 3.5e-5 relative on a condition number
/// of 1e16. Cancellation beyond 2³⁰ now takes an exact distillation of the
/// partial products.
#[test]
fn kernel_cosine_cancelling_by_1e16() {
    let p = Vec3::new(-3.944_456e-24, -7.534_539e-14, -7.534_539e-14);
    let np = Vec3::new(-7.534_539e-14, -7.534_539e-14, -7.534_539e-14);
    let q = Vec3::new(-7.534_539e-14, -7.534_539e-14, -3.944_522_6e-24);
    let nq = Vec3::new(-3.238_878_3e-24, -3.943_708e-24, -3.944_516e-24);
    // Plain f64 is not enough here (the cosine cancels by 1e16): this value
    // is the fuzz target's reference, `separation_geometry` in
    // fuzz/src/lib.rs, which sums the dot products' exact f64 products
    // exactly. The plain f64 oracle gives 6.4e8, which shows the trap.
    let want = 7.833_201_482_670_608e8;
    let plain = oracle::kernel(v64(p), v64(np), v64(q), v64(nq));
    assert!((plain - want).abs() > 1e7, "the plain f64 formula loses it");
    let got = f64::from(point_to_point(p, np, q, nq).unwrap());
    assert!(
        (got - want).abs() <= 16.0 * common::ulp32(want),
        "got {got:e}, want {want:e}"
    );
}

/// `view_factor_matrix` target (seed 1798081802, CI's fuzz run at
/// 806712a): a square beside a polygon of subnormal area gave `NaN` for
/// `F(1 → 0)`: the matrix took it by reciprocity, `F(0 → 1) · A₀ / A₁`,
/// and the area ratio overflowed (`0 · ∞`). The entry is now computed
/// directly wherever the reciprocal is not finite.
#[test]
fn reciprocal_of_a_subnormal_area_was_nan() {
    use formfactor::{Tolerance, view_factor_rows};
    let v = Vec3::new;
    let s = 1.399_965_6_f32;
    let square = vec![
        v(0.0, 0.0, 0.0),
        v(s, 0.0, 0.0),
        v(s, s, 0.0),
        v(0.0, s, 0.0),
    ];
    let tiny = vec![
        v(2.137_262e-39, 4.511_997e-39, 3.728_335_6e-38),
        v(2.138_478e-39, 4.511_992e-39, 3.728_335_6e-38),
        v(1.796e-42, 2.26e-41, 0.0),
        v(0.0, 0.0, 0.0),
    ];
    let polys = [square, tiny];
    let mut m = [0.0_f32; 4];
    match view_factor_rows(
        &polys,
        0..2,
        &mut m,
        &Tolerance::new(1e-3, 50_000),
        |_, _| 1.0,
    ) {
        Ok(_) => assert!(m.iter().all(|f| (0.0..=1.0).contains(f)), "{m:?}"),
        Err(e) => assert!(
            [Error::NonFinite, Error::ZeroArea, Error::NonPlanar].contains(&e.error),
            "{e:?}"
        ),
    }
}

/// `disk_sampling` target (seed 1798083049, CI's fuzz run at bf4ccc7):
/// the target asked a constant hook `v` to give `v · F₁` within
/// `2 q ε F₁`, but this non-convex hexagon, seen nearly edge-on, sums
/// fan terms of both signs (`F₁ = 1.7e-8` from terms near `2e-6`), so the
/// rounding is relative to their mass: `4.4e-6 F₁` here, the same at
/// 12b3542. The target now checks that budget on convex sources only;
/// here the results must still be form factors, and a hook of ones must
/// give `Unoccluded`'s bits.
#[test]
fn non_convex_fan_terms_cancel_under_a_constant_hook() {
    use formfactor::{Unoccluded, point_to_polygon_disks};
    let v = Vec3::new;
    let p = v(-2.693_634, -6.287_948_6, -7.392_410_3);
    let n = v(-0.659_035_86, 0.659_901_74, -0.360_834_36);
    let poly = [
        v(-2.187_118_5, -3.861_572_3, -4.274_719),
        v(-2.119_308_5, -4.029_800_4, -4.075_454_7),
        v(-2.119_308_5, -4.078_369, -3.979_065),
        v(-2.218_979, -4.018_966_7, -3.899_139_4),
        v(-2.261_688_2, -3.925_674_4, -3.999_527),
        v(-2.203_415, -3.939_499, -4.087_738),
    ];
    let f1 = point_to_polygon_disks(p, n, &poly, 1, &mut Unoccluded).unwrap();
    let mut ones = |_: Vec3, _: Vec3| 1.0_f32;
    let f_ones = point_to_polygon_disks(p, n, &poly, 1, &mut ones).unwrap();
    assert_eq!(f1.to_bits(), f_ones.to_bits());
    let mut hook = |_: Vec3, _: Vec3| 0.601_565_36_f32;
    let fv = point_to_polygon_disks(p, n, &poly, 1, &mut hook).unwrap();
    assert!(
        (0.0..=1.0).contains(&f1) && (0.0..=1.0).contains(&fv),
        "{f1} {fv}"
    );
    assert!(fv <= f1, "{fv} > {f1}");
}
