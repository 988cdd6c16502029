//! The simplicity test of `polygon_normal` against an exact oracle, and
//! its cost on polygons of 10⁵ vertices.
//!
//! The oracle tests every pair of edges in exact integer arithmetic on
//! small integer coordinates (where the crate's `f32` orientation tests are
//! exact too, so both must agree on every polygon, touching and collinear
//! contacts included). `cargo test --release --test simplicity --
//! --nocapture` prints the times.

mod common;

use common::Rng;
use formfactor::{Error, POLYGON_NORMAL_WORDS, Vec3, polygon_normal, polygon_normal_in};
use std::f64::consts::PI;
use std::time::Instant;

type P = (i64, i64);

fn orient(a: P, b: P, c: P) -> i64 {
    ((b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0)).signum()
}

/// `c` within the closed box of `a`, `b` (for collinear points: on the
/// segment).
fn on(a: P, b: P, c: P) -> bool {
    c.0 >= a.0.min(b.0) && c.0 <= a.0.max(b.0) && c.1 >= a.1.min(b.1) && c.1 <= a.1.max(b.1)
}

fn meet(a: P, b: P, c: P, d: P) -> bool {
    let (o1, o2, o3, o4) = (
        orient(a, b, c),
        orient(a, b, d),
        orient(c, d, a),
        orient(c, d, b),
    );
    (o1 * o2 < 0 && o3 * o4 < 0)
        || (o1 == 0 && on(a, b, c))
        || (o2 == 0 && on(a, b, d))
        || (o3 == 0 && on(c, d, a))
        || (o4 == 0 && on(c, d, b))
}

/// Exact: no two edges meet except neighbours at their shared vertex, and
/// no edge folds back over the next.
fn simple_exact(p: &[P]) -> bool {
    let n = p.len();
    let e = |i: usize| (p[i % n], p[(i + 1) % n]);
    for i in 0..n {
        let ((a, b), (_, c)) = (e(i), e(i + 1));
        // Collinear with c back over a → b.
        if orient(a, b, c) == 0 && (b.0 - a.0) * (c.0 - b.0) + (b.1 - a.1) * (c.1 - b.1) < 0 {
            return false;
        }
        for j in i + 2..n {
            if i == 0 && j == n - 1 {
                continue;
            }
            let ((a, b), (c, d)) = (e(i), e(j));
            if meet(a, b, c, d) {
                return false;
            }
        }
    }
    true
}

/// `polygon_normal`, checked against `polygon_normal_in` (the sweep) on
/// the same polygon: the same result, error or normal.
fn both(p: &[Vec3]) -> Result<Vec3, Error> {
    let got = polygon_normal(p);
    let mut scratch = vec![0_u32; POLYGON_NORMAL_WORDS * p.len()];
    let swept = polygon_normal_in(p, &mut scratch);
    assert_eq!(swept, got, "sweep disagrees on {p:?}");
    got
}

fn to_vec3(p: &[P]) -> Vec<Vec3> {
    p.iter()
        .map(|&(x, y)| Vec3::new(x as f32, y as f32, 3.0))
        .collect()
}

#[test]
fn agrees_with_the_exact_oracle_on_random_integer_polygons() {
    // Random vertices on a small grid: many crossings, touches, collinear
    // overlaps and repeated vertices; up to 40 vertices so that the
    // hierarchy of runs (8, 16, 32 edges) is exercised.
    let mut rng = Rng(0x5150_11c1);
    let (mut simple, mut refused) = (0, 0);
    let cases = if cfg!(debug_assertions) {
        10_000
    } else {
        200_000
    };
    for case in 0..cases {
        let n = 3 + (rng.next_u64() % 38) as usize;
        let grid = 2 + (rng.next_u64() % 12) as i64;
        let p: Vec<P> = (0..n)
            .map(|_| {
                (
                    (rng.next_u64() % grid as u64) as i64,
                    (rng.next_u64() % grid as u64) as i64,
                )
            })
            .collect();
        let got = both(&to_vec3(&p));
        match got {
            Ok(_) | Err(Error::SelfIntersecting) => {
                let want = simple_exact(&p);
                assert_eq!(got.is_ok(), want, "case {case}: {p:?}: {got:?}");
                if want {
                    simple += 1;
                } else {
                    refused += 1;
                }
            }
            Err(_) => {} // zero area: no simplicity decision
        }
    }
    // Both outcomes are exercised.
    assert!(
        simple > 100 && refused > 100,
        "simple {simple}, refused {refused}"
    );
}

#[test]
fn agrees_with_the_exact_oracle_on_perturbed_simple_polygons() {
    // Star-shaped simple polygons on a fine grid (simple by construction,
    // up to 200 vertices), then one vertex moved: sometimes a new crossing
    // far away in the vertex order, sometimes still simple.
    let mut rng = Rng(77);
    let (mut simple, mut refused) = (0, 0);
    let cases = if cfg!(debug_assertions) { 300 } else { 20_000 };
    for case in 0..cases {
        let n = 3 + (rng.next_u64() % 198) as usize;
        let mut p: Vec<P> = (0..n)
            .map(|k| {
                let t = 2.0 * PI * (k as f64 + 0.5 * rng.unit()) / n as f64;
                let r = rng.range(200.0, 1000.0);
                ((r * t.cos()).round() as i64, (r * t.sin()).round() as i64)
            })
            .collect();
        if case % 2 == 1 {
            let k = (rng.next_u64() % n as u64) as usize;
            p[k] = (
                (rng.range(-1000.0, 1000.0)) as i64,
                (rng.range(-1000.0, 1000.0)) as i64,
            );
        }
        let got = both(&to_vec3(&p));
        if matches!(got, Ok(_) | Err(Error::SelfIntersecting)) {
            let want = simple_exact(&p);
            assert_eq!(got.is_ok(), want, "case {case}: {p:?}: {got:?}");
            if want {
                simple += 1;
            } else {
                refused += 1;
            }
        }
    }
    assert!(
        simple > 100 && refused > 100,
        "simple {simple}, refused {refused}"
    );
}

/// A regular n-gon of radius 1 (every other vertex at `inner` when given:
/// a star with n / 2 spikes), counter-clockwise seen from +z.
fn ngon(n: usize, inner: Option<f64>) -> Vec<Vec3> {
    (0..n)
        .map(|k| {
            let t = 2.0 * PI * k as f64 / n as f64;
            let r = match inner {
                Some(f) if k % 2 == 1 => f,
                _ => 1.0,
            };
            Vec3::new((r * t.cos()) as f32, (r * t.sin()) as f32, 0.5)
        })
        .collect()
}

/// A star of `spikes` spikes (radius 0.4 to 1), each straight side cut
/// into `per` edges.
fn subdivided_star(spikes: usize, per: usize) -> Vec<Vec3> {
    let corner = |k: usize| {
        let t = PI * k as f64 / spikes as f64;
        let r = if k.is_multiple_of(2) { 1.0 } else { 0.4 };
        (r * t.cos(), r * t.sin())
    };
    let mut v = Vec::new();
    for k in 0..2 * spikes {
        let (a, b) = (corner(k), corner(k + 1));
        for j in 0..per {
            let s = j as f64 / per as f64;
            v.push(Vec3::new(
                (a.0 + s * (b.0 - a.0)) as f32,
                (a.1 + s * (b.1 - a.1)) as f32,
                0.5,
            ));
        }
    }
    v
}

/// A gear: `teeth` teeth of `per` vertices each (radius 0.9 to 1).
fn gear(teeth: usize, per: usize) -> Vec<Vec3> {
    let n = teeth * per;
    (0..n)
        .map(|k| {
            let t = 2.0 * PI * k as f64 / n as f64;
            let r = if (k % per) < per / 2 { 1.0 } else { 0.9 };
            Vec3::new((r * t.cos()) as f32, (r * t.sin()) as f32, 0.5)
        })
        .collect()
}

/// A spiral strip of `turns` turns, `n` vertices: out along one arm, back
/// along the other (simple; every stretch of edges lies beside others).
fn spiral(n: usize, turns: f64) -> Vec<Vec3> {
    let half = n / 2;
    let arm = |k: usize, offset: f64| {
        let s = k as f64 / half as f64;
        let t = 2.0 * PI * turns * s;
        let r = 0.1 + s + offset;
        Vec3::new((r * t.cos()) as f32, (r * t.sin()) as f32, 0.5)
    };
    let width = 0.5 / turns;
    let mut v: Vec<Vec3> = (0..half).map(|k| arm(k, 0.0)).collect();
    v.extend((0..half).rev().map(|k| arm(k, width)));
    v
}

fn timed(name: &str, poly: &[Vec3], want_simple: bool) -> f64 {
    let start = Instant::now();
    let got = polygon_normal(poly);
    let seconds = start.elapsed().as_secs_f64();
    println!(
        "polygon_normal on a {name} of {} vertices: {:.2} ms, {:?}",
        poly.len(),
        seconds * 1e3,
        got.map(|_| "simple")
    );
    assert_eq!(got.is_ok(), want_simple, "{name}: {got:?}");
    seconds
}

#[test]
fn many_vertices_are_decided_fast() {
    let n = if cfg!(debug_assertions) {
        2_000
    } else {
        100_000
    };
    let mut worst = 0.0_f64;
    worst = worst.max(timed("regular polygon", &ngon(n, None), true));
    worst = worst.max(timed(
        "star of 100 spikes",
        &subdivided_star(100, n / 200),
        true,
    ));
    worst = worst.max(timed("gear", &gear(n / 50, 50), true));
    // A crossing far apart in the vertex order: the last vertex pulled
    // across the first edges; and a bow-tie (two vertices swapped).
    let mut crossed = ngon(n, None);
    if let Some(last) = crossed.last_mut() {
        *last = Vec3::new(-1.5, 0.0, 0.5);
    }
    worst = worst.max(timed("regular polygon, one vertex across", &crossed, false));
    let mut swapped = gear(n / 50, 50);
    swapped.swap(n / 4, 3 * n / 4);
    worst = worst.max(timed("gear, two vertices swapped", &swapped, false));
    // The quadratic test took 34 s on a 10⁵-gon; allow a slow shared host.
    if !cfg!(debug_assertions) {
        assert!(worst < 1.0, "worst {worst} s");
    }
    // The hierarchy's hard cases, where stretches of consecutive edges lie
    // beside many others: a spiral strip (cost about turns · n), and a
    // zigzag star of n / 2 spikes 0.2 long, 6e-5 rad apart (every edge
    // within 0.2 of about 3 % of the others: cost about 0.03 n² / 2 pair
    // tests; 4 s against the quadratic test's 34 s). Below the quadratic
    // test's time, on a slow shared host.
    timed("spiral strip of 20 turns", &spiral(n, 20.0), true);
    let zigzag = timed("zigzag star", &ngon(n, Some(0.8)), true);
    if !cfg!(debug_assertions) {
        assert!(zigzag < 20.0, "zigzag {zigzag} s");
    }
}

#[test]
fn the_decision_does_not_depend_on_where_the_vertex_list_starts() {
    // Testing every pair decides the same whatever vertex comes first;
    // the hierarchy of runs groups the edges differently for each start,
    // so a pair its pruning skipped wrongly would show as a difference.
    // Near-contacts within rounding: vertices near a few lines, moved by
    // a few ulp, on coordinates that are not small integers.
    let mut rng = Rng(0x00de_c1de);
    let cases = if cfg!(debug_assertions) { 100 } else { 3_000 };
    let (mut simple, mut refused) = (0, 0);
    for case in 0..cases {
        let n = 10 + (rng.next_u64() % 60) as usize;
        let scale = 10f64.powf(rng.range(-3.0, 3.0));
        let star = rng.unit() < 0.5;
        let p: Vec<Vec3> = (0..n)
            .map(|k| {
                let (x, y) = if star {
                    // Star-shaped, with radii that repeat: contacts along rays.
                    let t = 2.0 * PI * k as f64 / n as f64;
                    let r = [1.0, 0.5, 0.75][(rng.next_u64() % 3) as usize];
                    (r * t.cos(), r * t.sin())
                } else {
                    // On a coarse lattice, scaled: collinear runs and touches.
                    (
                        (rng.next_u64() % 5) as f64 * 0.3,
                        (rng.next_u64() % 5) as f64 * 0.7,
                    )
                };
                let mut ulps = |v: f32| {
                    let k = (rng.next_u64() % 5) as f32 - 2.0;
                    v * (1.0 + k * f32::EPSILON)
                };
                let (x, y) = ((x * scale) as f32, (y * scale) as f32);
                Vec3::new(ulps(x), ulps(y), 0.25)
            })
            .collect();
        let first = both(&p);
        if !matches!(first, Ok(_) | Err(Error::SelfIntersecting)) {
            continue;
        }
        if first.is_ok() {
            simple += 1;
        } else {
            refused += 1;
        }
        for k in 1..n {
            let mut q = p.clone();
            q.rotate_left(k);
            let got = both(&q);
            assert_eq!(got.is_ok(), first.is_ok(), "case {case}, start {k}: {p:?}");
        }
    }
    assert!(
        simple > 20 && refused > 20,
        "simple {simple}, refused {refused}"
    );
}

#[test]
fn extreme_scales_are_decided_as_at_unit_scale() {
    // A 40-gon star (several levels of runs) and the same with two
    // vertices swapped (a crossing), at scales where chord differences
    // and projections overflow or underflow.
    let base = ngon(40, Some(0.5));
    let mut crossed = base.clone();
    crossed.swap(3, 25);
    for scale in [1.0_f32, 1e-30, 1e30, 1.7e38, 3.0e38] {
        let s = |p: &[Vec3]| -> Vec<Vec3> {
            p.iter()
                .map(|v| Vec3::new(v.x * scale, v.y * scale, 0.5))
                .collect()
        };
        assert!(both(&s(&base)).is_ok(), "scale {scale}");
        assert_eq!(
            both(&s(&crossed)),
            Err(Error::SelfIntersecting),
            "scale {scale}"
        );
    }
}

#[test]
fn the_sweep_needs_its_scratch() {
    let square = ngon(4, None);
    let mut short = vec![0_u32; POLYGON_NORMAL_WORDS * 4 - 1];
    assert_eq!(
        polygon_normal_in(&square, &mut short),
        Err(Error::LengthMismatch)
    );
    // The polygon's own error first.
    assert_eq!(
        polygon_normal_in(&square[..2], &mut short),
        Err(Error::TooFewVertices)
    );
    let mut enough = vec![7_u32; POLYGON_NORMAL_WORDS * 4];
    assert_eq!(polygon_normal_in(&square, &mut enough), Ok(Vec3::Z));
}

/// Both tests on one polygon: their times, and the decision checked.
fn timed_both(name: &str, poly: &[Vec3], want_simple: bool) -> (f64, f64) {
    let start = Instant::now();
    let runs = polygon_normal(poly);
    let t_runs = start.elapsed().as_secs_f64();
    let mut scratch = vec![0_u32; POLYGON_NORMAL_WORDS * poly.len()];
    let start = Instant::now();
    let swept = polygon_normal_in(poly, &mut scratch);
    let t_sweep = start.elapsed().as_secs_f64();
    println!(
        "{name:>34}, {:>6} vertices: polygon_normal {:>9.2} ms, polygon_normal_in {:>7.2} ms",
        poly.len(),
        t_runs * 1e3,
        t_sweep * 1e3,
    );
    assert_eq!(runs.is_ok(), want_simple, "{name}: {runs:?}");
    assert_eq!(swept, runs, "{name}");
    (t_runs, t_sweep)
}

#[test]
fn the_sweep_is_n_log_n_on_every_shape() {
    let n = if cfg!(debug_assertions) {
        2_000
    } else {
        100_000
    };
    // Debug builds: 2 000 vertices, fewer turns (at least 100 vertices a
    // turn).
    let turns = |t: u32| -> f64 {
        if cfg!(debug_assertions) {
            f64::from(t) / 50.0
        } else {
            f64::from(t)
        }
    };
    let mut worst_sweep = 0.0_f64;
    let mut crossed = ngon(n, None);
    if let Some(last) = crossed.last_mut() {
        *last = Vec3::new(-1.5, 0.0, 0.5);
    }
    let cases: Vec<(String, Vec<Vec3>, bool)> = vec![
        ("regular polygon".into(), ngon(n, None), true),
        (
            "star of 100 spikes".into(),
            subdivided_star(100, n / 200),
            true,
        ),
        ("gear".into(), gear(n / 50, 50), true),
        ("zigzag star".into(), ngon(n, Some(0.8)), true),
        (
            format!("spiral strip of {} turns", turns(20)),
            spiral(n, turns(20)),
            true,
        ),
        (
            format!("spiral strip of {} turns", turns(100)),
            spiral(n, turns(100)),
            true,
        ),
        (
            format!("spiral strip of {} turns", turns(500)),
            spiral(n, turns(500)),
            true,
        ),
        ("regular polygon, one vertex across".into(), crossed, false),
    ];
    for (name, poly, want) in &cases {
        let (_, sweep) = timed_both(name, poly, *want);
        worst_sweep = worst_sweep.max(sweep);
    }
    // The sweep's growth in n: one spiral of 100 turns (2 in debug) at n / 10 and n
    // vertices (n log n: about 12 times the time for 10 times the
    // vertices).
    for m in [n / 10, n] {
        let poly = spiral(m, turns(100));
        let mut scratch = vec![0_u32; POLYGON_NORMAL_WORDS * m];
        let start = Instant::now();
        let got = polygon_normal_in(&poly, &mut scratch);
        println!(
            "polygon_normal_in, spiral strip of {} turns, {m:>6} vertices: {:>7.2} ms",
            turns(100),
            start.elapsed().as_secs_f64() * 1e3
        );
        assert!(got.is_ok(), "{got:?}");
    }
    // Sorting and a balanced tree: no shape is slow (0.1–0.5 s each on
    // the shared 2-core host; 1 s allowed).
    if !cfg!(debug_assertions) {
        assert!(worst_sweep < 1.0, "worst sweep {worst_sweep} s");
    }
}

#[test]
fn a_near_contact_within_rounding_is_decided_as_by_polygon_normal() {
    // A notch from the top whose tip comes within 1e-38 of the bottom
    // edge: not touching for either test (the tip is outside the bottom
    // edge's closed box), but within the rounding of the orientation
    // test, where the sweep does not trust its order and hands over to
    // the pairwise test.
    let tip = 1e-38_f32;
    // The notch's two edges both start at the tip in the sweep's order,
    // so that each is compared with the bottom edge there.
    let notch = [
        Vec3::new(0.0, 0.0, 1.0),
        Vec3::new(1.0, 0.0, 1.0),
        Vec3::new(1.0, 2.0, 1.0),
        Vec3::new(0.8, 2.0, 1.0),
        Vec3::new(0.5, tip, 1.0),
        Vec3::new(0.6, 2.0, 1.0),
        Vec3::new(0.0, 2.0, 1.0),
    ];
    assert_eq!(both(&notch), Ok(Vec3::Z));
    // The tip on the edge: touching for both.
    let mut touching = notch;
    touching[4].y = 0.0;
    assert_eq!(both(&touching), Err(Error::SelfIntersecting));
}

#[test]
fn the_sweep_tests_a_pair_as_the_pairwise_test_does() {
    // Found by the simplicity fuzz target: an edge of 2 ulp continuing
    // the first, then back up. The touch test of two edges rounds
    // differently with their endpoints swapped; the sweep had called it
    // with each edge's endpoints in sweep order and found a contact the
    // pairwise test (vertex order) does not: SelfIntersecting against Ok.
    let p = [
        Vec3::new(0.0, 0.0, 0.5),
        Vec3::new(0.899_999_8, 0.0, 0.5),
        Vec3::new(0.900_000_04, 0.0, 0.5),
        Vec3::new(0.6, 1.4, 0.5),
        Vec3::new(0.0, 2.1, 0.5),
    ];
    assert_eq!(both(&p), Ok(Vec3::Z));
}

#[test]
fn a_crossing_the_touch_test_rounds_away_hands_over_to_the_pairwise_test() {
    // Found by the simplicity fuzz target: edge 3 (nearly vertical) crosses
    // edge 0 by less than the rounding of the orientation test, which
    // the touch test then calls "not meeting"; the sweep, which had taken
    // that pair for its first crossing, kept an order that hid edge 3's
    // clear crossing of edge 1 (Ok against SelfIntersecting). A pair not
    // meeting within rounding now hands the decision over.
    let p = [
        Vec3::new(0.0, 0.0, 1.577_721_8e-30),
        Vec3::new(2.839_899_7e-30, 6.626_43e-30, 1.577_721_8e-30),
        Vec3::new(9.466_329e-31, 6.626_43e-30, 1.577_721_8e-30),
        Vec3::new(2.839_899e-30, 6.626_430_6e-30, 1.577_721_8e-30),
        Vec3::new(2.839_898_6e-30, 0.0, 1.577_721_8e-30),
    ];
    assert_eq!(both(&p), Err(Error::SelfIntersecting));
}
