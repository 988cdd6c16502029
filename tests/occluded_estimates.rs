//! `polygon_to_polygon_occluded_with`'s estimate against the `f64` nested
//! quadrature of `tests/common/surface.rs` on plates sharing an edge, where
//! the source's boundary touches the receiver at a point (a source corner
//! on the receiver's edge, a lateral source edge leaving the shared corner
//! at a small angle, a source leaning over the receiver): the point factor
//! is homogeneous of degree 0 about such a point, and a triangle's rule
//! and its children's can agree by chance. No occluder is in view, so the
//! occluded quadrature's own loop is what is checked (it does not hand the
//! pair to `polygon_to_polygon`). The estimate must bound the error at
//! every tolerance from `1e-2` to `1e-5`.
//!
//! `cargo test --release --test occluded_estimates -- --nocapture` prints
//! the worst error / estimate of the scan.

mod common;

use common::surface;
use common::{Rng, poly64};
use formfactor::{Estimate, Tolerance, Vec3, polygon_to_polygon_occluded_with};

fn v(x: f32, y: f32, z: f32) -> Vec3 {
    Vec3::new(x, y, z)
}

const NONE: [&[Vec3]; 0] = [];

/// The tolerances checked (the two loosest in debug builds).
const TOLERANCES: &[f32] = if cfg!(debug_assertions) {
    &[1e-2, 1e-3]
} else {
    &[1e-2, 1e-3, 1e-4, 1e-5]
};

/// A receiver `[0, w] × [0, l]` on `z = 0` (facing up) and a source that
/// shares (part of) its edge `y = 0`, tilted by an angle in `(0.03, 2.8)`
/// rad (half of them below 0.3; half of the receivers thin): the whole edge, a part of it from either
/// corner (a source corner on the receiver's edge) or from inside; the far
/// edge straight or skewed (lateral edges leaving the corners at an angle).
fn edge_sharing_pair(rng: &mut Rng) -> (Vec<Vec3>, Vec<Vec3>) {
    let r32 = |x: f64| x as f32;
    let w = r32(rng.range(0.1, 1.5));
    let l = r32(rng.range(0.1, 1.5) * if rng.unit() < 0.5 { 0.3 } else { 1.0 });
    let d = rng.range(0.05, 1.5);
    let th = if rng.unit() < 0.5 {
        rng.range(0.03, 0.3)
    } else {
        rng.range(0.05, 2.8)
    };
    let (c, s) = (r32(d * th.cos()), r32(d * th.sin()));
    let (a, b) = match rng.next_u64() % 4 {
        0 => (0.0, w),
        1 => (0.0, r32(w as f64 * rng.range(0.2, 0.9))),
        2 => (r32(w as f64 * rng.range(0.1, 0.5)), w),
        _ => (
            r32(w as f64 * rng.range(0.1, 0.4)),
            r32(w as f64 * rng.range(0.6, 0.9)),
        ),
    };
    let skew = if rng.unit() < 0.5 {
        0.0
    } else {
        r32(rng.range(-0.3, 0.3))
    };
    let skew2 = if rng.unit() < 0.5 {
        skew
    } else {
        r32(rng.range(-0.3, 0.3))
    };
    let r = vec![
        v(0.0, 0.0, 0.0),
        v(w, 0.0, 0.0),
        v(w, l, 0.0),
        v(0.0, l, 0.0),
    ];
    let s = vec![
        v(b, 0.0, 0.0),
        v(a, 0.0, 0.0),
        v(a + skew, c, s),
        v(b + skew2, c, s),
    ];
    (r, s)
}

/// The error over the estimate, asserting that the estimate bounds it.
fn honest(e: &Estimate, want: f64, what: &dyn core::fmt::Debug) -> f64 {
    let err = (e.value as f64 - want).abs();
    assert!(
        err <= e.error as f64,
        "estimate below the error {err:.3e}: {e:?} against {want} for {what:?}"
    );
    err / e.error as f64
}

#[test]
fn edge_sharing_pairs_are_honest() {
    let cases = if cfg!(debug_assertions) { 2 } else { 150 };
    let runs = cases * TOLERANCES.len();
    let mut rng = Rng(0x5CA1_0019);
    let (mut worst, mut unconverged, mut evaluations) = (0.0_f64, 0, 0_u64);
    for _ in 0..cases {
        let (r, s) = edge_sharing_pair(&mut rng);
        let want = surface::polygon_to_polygon(&poly64(&r), &poly64(&s), 1e-10);
        for &relative in TOLERANCES {
            let tolerance = Tolerance::new(relative, 1_000_000);
            let e = polygon_to_polygon_occluded_with(&r, &s, &NONE[..], &tolerance).unwrap();
            worst = worst.max(honest(&e, want, &(relative, &r, &s)));
            unconverged += usize::from(!e.converged);
            evaluations += u64::from(e.evaluations);
        }
    }
    println!(
        "{cases} edge-sharing pairs x {} tolerances: worst error / estimate {worst:.3}, {unconverged} not converged, mean evaluations {}",
        TOLERANCES.len(),
        evaluations / runs as u64
    );
}

/// Found by `edge_sharing_pairs_are_honest` before the occluded loop
/// bounded triangles that touch the source's boundary at a point
/// (`a · max(m, 1 − m)`, as `polygon_to_polygon` does): a thin receiver
/// under a source leaning over it at 3.3°, one lateral edge leaving the
/// shared corner outwards: at `1e-3` the value `0.9980406` with an
/// estimate `1.0e-3`, converged, against `0.99673513` (error `1.3e-3`);
/// a source corner on the receiver's edge, F = `0.00126`: error `1.41e-5`
/// over an estimate of `8.8e-6` at `1e-2`; a short source leaning over a
/// thin receiver: error `1.32e-4` over `8.3e-5` at `1e-4`. And the pair of
/// `polygon_to_polygon`'s finding (a source corner on the receiver's
/// edge, relative `1e-4`).
#[test]
fn sources_touching_the_receiver_at_a_point_were_under_estimated() {
    let pairs = [
        (
            [
                v(0.0, 0.0, 0.0),
                v(1.186_774_7, 0.0, 0.0),
                v(1.186_774_7, 0.163_998_68, 0.0),
                v(0.0, 0.163_998_68, 0.0),
            ],
            [
                v(1.186_774_7, 0.0, 0.0),
                v(0.0, 0.0, 0.0),
                v(0.0, 0.906_294, 0.052_697_662),
                v(1.427_430_6, 0.906_294, 0.052_697_662),
            ],
        ),
        (
            [
                v(0.0, 0.0, 0.0),
                v(1.062_503_1, 0.0, 0.0),
                v(1.062_503_1, 0.958_694_9, 0.0),
                v(0.0, 0.958_694_9, 0.0),
            ],
            [
                v(0.301_708_85, 0.0, 0.0),
                v(0.0, 0.0, 0.0),
                v(0.0, -0.212_712_06, 0.098_806_34),
                v(0.078_674_495, -0.212_712_06, 0.098_806_34),
            ],
        ),
        (
            [
                v(0.0, 0.0, 0.0),
                v(0.290_310_32, 0.0, 0.0),
                v(0.290_310_32, 0.119_162_58, 0.0),
                v(0.0, 0.119_162_58, 0.0),
            ],
            [
                v(0.290_310_32, 0.0, 0.0),
                v(0.046_085_94, 0.0, 0.0),
                v(0.046_085_94, 0.197_273_25, 0.035_490_736),
                v(0.553_996_9, 0.197_273_25, 0.035_490_736),
            ],
        ),
        (
            [
                v(0.0, 0.0, 0.0),
                v(0.3, 0.0, 0.0),
                v(0.3, 1.100_121_3, 0.0),
                v(0.0, 1.100_121_3, 0.0),
            ],
            [
                v(0.3, 0.0, 0.0),
                v(0.0, 0.0, 0.0),
                v(0.0, 0.127_725_6, 0.153_903_11),
                v(0.3, 0.127_725_6, 0.153_903_11),
            ],
        ),
    ];
    for (r, s) in &pairs {
        let want = surface::polygon_to_polygon(&poly64(r), &poly64(s), 1e-10);
        for &relative in TOLERANCES {
            let tolerance = Tolerance::new(relative, 1_000_000);
            let e = polygon_to_polygon_occluded_with(r, s, &NONE[..], &tolerance).unwrap();
            honest(&e, want, &(relative, r, s));
        }
    }
}
