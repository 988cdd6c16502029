//! The scalar cost of `formfactor::point_to_polygon` against a plain
//! edge-vector formulation of the same contract, written here.
//!
//! ```text
//! bench                          wall-clock time per call and the ratio
//! bench count CASE IMPL N        N calls, for instruction counting
//!                                (CASE: quad | clipped | generic,
//!                                IMPL: crate | baseline)
//! ```
//!
//! `quad` and `clipped` repeat one input; `generic` cycles through the
//! first 1000 cases of the accuracy report's `generic` family (seed
//! 20250505: convex 3–8 vertices, random poses, some straddling the
//! tangent plane), so it shows the cost over a mix of the crate's paths
//! (the plain sum where it is as accurate, the regrouped one elsewhere).
//!
//! `scripts/bench.sh` runs the `count` mode under callgrind at two values of
//! `N` and reports the instructions per call (the difference, so start-up
//! costs cancel) and the ratio, then the wall-clock mode.

// `!(x > 0.0)` is written on purpose: it is true for NaN, so a NaN takes the
// failing branch.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use std::hint::black_box;
use std::process::ExitCode;
use std::time::Instant;

use formfactor::{Error, Vec3};
use formfactor_accuracy::cases::{Case, FAMILIES};
use formfactor_accuracy::rng::Rng;

/// The plain edge-vector formulation: `r_i = v_i − p`, `c = r_a × e` with
/// `e = v_b − v_a`, `θ = atan2(|c|, r_a · r_b)` through libm, the
/// Sutherland–Hodgman clip to the tangent plane streamed into the sum with
/// its horizon edge, and the same validation as the crate's contract
/// (finite input, non-zero normal, non-zero area, planarity, one-sided
/// source). No prescaling, no far-field rearrangement.
fn baseline(p: Vec3, n: Vec3, v: &[Vec3]) -> Result<f32, Error> {
    if v.len() < 3 {
        return Err(Error::TooFewVertices);
    }
    if !(p.is_finite() && n.is_finite() && v.iter().all(|x| x.is_finite())) {
        return Err(Error::NonFinite);
    }
    let nl = libm::sqrtf(n.dot(n));
    if !(nl > 0.0) {
        return Err(Error::ZeroNormal);
    }
    let n = n * (1.0 / nl);
    // Newell normal about the first vertex, extent and planarity.
    let o = v[0];
    let mut area2 = Vec3::ZERO;
    let mut extent = 0.0_f32;
    for i in 1..v.len() {
        let q = v[i] - o;
        extent = extent.max(q.x.abs()).max(q.y.abs()).max(q.z.abs());
        if i + 1 < v.len() {
            area2 += q.cross(v[i + 1] - o);
        }
    }
    let al = libm::sqrtf(area2.dot(area2));
    if !(al > 0.0) {
        return Err(Error::ZeroArea);
    }
    let m = area2 * (1.0 / al);
    if !v.iter().all(|&x| m.dot(x - o).abs() <= 1e-3 * extent) {
        return Err(Error::NonPlanar);
    }
    if !(m.dot(p - o) > 0.0) {
        return Ok(0.0);
    }
    // Start the streamed clip at the highest vertex.
    let (mut start, mut top) = (0, f32::NEG_INFINITY);
    for (i, &x) in v.iter().enumerate() {
        let h = n.dot(x - p);
        if h > top {
            (start, top) = (i, h);
        }
    }
    if !(top > 0.0) {
        return Ok(0.0);
    }
    let k = v.len();
    let mut sum = 0.0_f32;
    let mut exit: Option<Vec3> = None;
    for j in 0..k {
        let a = v[(start + j) % k];
        let b = v[(start + j + 1) % k];
        let (ra, rb) = (a - p, b - p);
        let (ha, hb) = (n.dot(ra), n.dot(rb));
        let (a_in, b_in) = (ha >= 0.0, hb >= 0.0);
        if !a_in && !b_in {
            continue;
        }
        let e = b - a;
        let c = ra.cross(e);
        let cl = libm::sqrtf(c.dot(c));
        let w = if cl > 0.0 { -n.dot(c) / cl } else { 0.0 };
        if a_in && b_in {
            sum += libm::atan2f(cl, ra.dot(rb)) * w;
        } else if a_in {
            let t = ha / (ha - hb);
            let rx = ra + e * t;
            sum += libm::atan2f(t * cl, ra.dot(rx)) * w;
            exit = Some(rx);
        } else {
            let s = hb / (hb - ha);
            let ry = rb - e * s;
            sum += libm::atan2f(s * cl, ry.dot(rb)) * w;
            if let Some(rx) = exit.take() {
                sum -= libm::atan2f(n.dot(rx.cross(ry)), rx.dot(ry));
            }
        }
    }
    Ok((sum * (0.5 / core::f32::consts::PI)).clamp(0.0, 1.0))
}

struct Setup {
    name: &'static str,
    p: Vec3,
    n: Vec3,
    v: [Vec3; 4],
    expected: f32,
}

const CASES: [Setup; 2] = [
    // A unit square one unit above the receiver, wholly in front.
    Setup {
        name: "quad",
        p: Vec3::new(0.0, 0.0, 0.0),
        n: Vec3::new(0.0, 0.0, 1.0),
        v: [
            Vec3::new(-0.5, -0.5, 1.0),
            Vec3::new(-0.5, 0.5, 1.0),
            Vec3::new(0.5, 0.5, 1.0),
            Vec3::new(0.5, -0.5, 1.0),
        ],
        expected: 0.239_456_47,
    },
    // A unit square in the plane y = 1, half below the tangent plane.
    Setup {
        name: "clipped",
        p: Vec3::new(0.0, 0.0, 0.0),
        n: Vec3::new(0.0, 0.0, 1.0),
        v: [
            Vec3::new(-0.5, 1.0, -0.5),
            Vec3::new(0.5, 1.0, -0.5),
            Vec3::new(0.5, 1.0, 0.5),
            Vec3::new(-0.5, 1.0, 0.5),
        ],
        expected: 0.027_855_382,
    },
];

type Impl = fn(Vec3, Vec3, &[Vec3]) -> Result<f32, Error>;

/// The checked way in, `polygon_normal` (every validation and the
/// simplicity test), for its cost against one `point_to_polygon` call.
fn check(_p: Vec3, _n: Vec3, v: &[Vec3]) -> Result<f32, Error> {
    formfactor::polygon_normal(v).map(|m| m.x)
}

fn implementation(name: &str) -> Option<Impl> {
    match name {
        "crate" => Some(formfactor::point_to_polygon),
        "baseline" => Some(baseline),
        "check" => Some(check),
        _ => None,
    }
}

/// The inputs of a bench case: one or many `(p, n, vertices)`.
struct Inputs {
    name: &'static str,
    poses: Vec<(Vec3, Vec3, Vec<Vec3>)>,
    /// The published value, for the single-input cases.
    expected: Option<f32>,
}

/// The seed and size of the `generic` mix (the report's default seed).
const MIX_SEED: u64 = 20_250_505;
const MIX_CASES: usize = 1000;

fn inputs() -> Vec<Inputs> {
    let mut all: Vec<Inputs> = CASES
        .iter()
        .map(|s| Inputs {
            name: s.name,
            poses: vec![(s.p, s.n, s.v.to_vec())],
            expected: Some(s.expected),
        })
        .collect();
    let v3 = |a: [f32; 3]| Vec3::new(a[0], a[1], a[2]);
    let family = FAMILIES.iter().position(|f| f.name == "generic");
    let poses = (0..MIX_CASES)
        .filter_map(|i| {
            let f = family?;
            match (FAMILIES[f].make)(&mut Rng::for_case(MIX_SEED, f, i)) {
                Case::Polygon { p, n, v } => Some((v3(p), v3(n), v.into_iter().map(v3).collect())),
                _ => None,
            }
        })
        .collect();
    all.push(Inputs {
        name: "generic",
        poses,
        expected: None,
    });
    all
}

#[inline(never)]
fn calls(f: Impl, s: &Inputs, count: u64) -> f32 {
    let mut acc = 0.0;
    let mut poses = s.poses.iter().cycle();
    for _ in 0..count {
        let Some((p, n, v)) = poses.next() else {
            break;
        };
        acc += f(black_box(*p), black_box(*n), black_box(v)).unwrap_or(f32::NAN);
    }
    acc
}

fn usage() -> ExitCode {
    eprintln!("usage: bench | bench count (quad|clipped|generic) (crate|baseline|check) N");
    ExitCode::from(2)
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let all = inputs();
    if let [mode, case, which, count] = args.as_slice() {
        let (Some(s), Some(f), Ok(count)) = (
            all.iter().find(|s| s.name == case),
            implementation(which),
            count.parse::<u64>(),
        ) else {
            return usage();
        };
        if mode != "count" {
            return usage();
        }
        black_box(calls(f, s, count));
        return ExitCode::SUCCESS;
    }
    if !args.is_empty() {
        return usage();
    }
    // Wall clock: best of several rounds of many calls each, the two
    // implementations interleaved so drifts in clock speed hit both.
    const CALLS: u64 = 1_000_000;
    const ROUNDS: usize = 7;
    println!(
        "wall-clock time per call (best of {ROUNDS} rounds of {CALLS} calls; noisy, compare the ratio)"
    );
    println!(
        "{:<8} {:>11} {:>11} {:>8}   values (crate, baseline, expected)",
        "case", "crate ns", "baseline ns", "ratio"
    );
    for s in &all {
        let fc: Impl = formfactor::point_to_polygon;
        let fb: Impl = baseline;
        // One call's values (the first input's, for the mix), and calls in
        // whole cycles of the inputs.
        let (p, n, v) = &s.poses[0];
        let (vc, vb) = (fc(*p, *n, v), fb(*p, *n, v));
        let calls_per_round = CALLS - CALLS % s.poses.len() as u64;
        let mut best = [f64::INFINITY; 2];
        for _ in 0..ROUNDS {
            for (i, f) in [fc, fb].into_iter().enumerate() {
                let t = Instant::now();
                black_box(calls(f, s, calls_per_round));
                best[i] = best[i].min(t.elapsed().as_secs_f64() * 1e9 / calls_per_round as f64);
            }
        }
        let expected = s
            .expected
            .map_or_else(|| "-".to_string(), |e| e.to_string());
        println!(
            "{:<8} {:>11.2} {:>11.2} {:>8.3}   {:?}, {:?}, {}",
            s.name,
            best[0],
            best[1],
            best[0] / best[1],
            vc,
            vb,
            expected
        );
    }
    ExitCode::SUCCESS
}
