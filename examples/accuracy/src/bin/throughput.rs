//! Throughput of `formfactor::point_to_polygon_many` against a fixed plain
//! scalar yardstick and against a loop of the crate's scalar
//! `point_to_polygon`, on two workloads of one process:
//!
//! ```text
//! A  a 65 536-point illuminance map (256 × 256 work-plane points, shared
//!    normal) under 4 ceiling quads: 262 144 receiver-quads
//! B  form-factor rows: 4 quads, 16 384 receivers each with its own normal,
//!    about 15 % of the pairs clipped and 8 % exact zeros: 65 536 pairs
//!
//! throughput                      wall-clock, best of 7 rounds, one thread
//! throughput count W IMPL REPS    W (a | b) REPS times, for callgrind
//!                                 (IMPL: batch | scalar | yardstick)
//! ```
//!
//! The yardstick is the plain formulation with fast maths: `r = v − p`,
//! `c = rₐ × e`, `θ = atan2(|c|, rₐ · r_b)`, the Sutherland–Hodgman clip
//! to the tangent plane streamed into a small buffer, the source's side from
//! its Newell normal, the hardware square root (`f32::sqrt`) and the
//! platform's `atan2f` (`f32::atan2`). `scripts/throughput.sh` runs the
//! counts under callgrind and the wall-clock mode.

// `!(x > 0.0)` is written on purpose: it is true for NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use std::hint::black_box;
use std::process::ExitCode;
use std::time::Instant;

use formfactor::{Vec3, point_to_polygon, point_to_polygon_many};
use formfactor_accuracy::rng::Rng;

/// The yardstick: the plain scalar formulation with hardware square root
/// and the platform's `atan2f`, the source validated per call like the
/// crate's contract asks (finite input, non-zero normal, non-zero area).
fn yardstick(p: Vec3, n: Vec3, v: &[Vec3]) -> f32 {
    if v.len() < 3 || !(p.is_finite() && n.is_finite() && v.iter().all(|x| x.is_finite())) {
        return f32::NAN;
    }
    let nl = n.dot(n).sqrt();
    if !(nl > 0.0) {
        return f32::NAN;
    }
    let n = n * (1.0 / nl);
    // Newell normal: the source's side.
    let o = v[0];
    let mut area2 = Vec3::ZERO;
    for w in v.windows(2) {
        area2 += (w[0] - o).cross(w[1] - o);
    }
    if !(area2.dot(p - o) > 0.0) {
        return 0.0;
    }
    // Clip to the tangent plane into a small buffer.
    let mut buf = [Vec3::ZERO; 16];
    let mut k = 0;
    let last = v[v.len() - 1] - p;
    let (mut a, mut ha) = (last, n.dot(last));
    for &x in v {
        let b = x - p;
        let hb = n.dot(b);
        if ha >= 0.0 && k < 16 {
            buf[k] = a;
            k += 1;
        }
        if (ha >= 0.0) != (hb >= 0.0) && k < 16 {
            let t = ha / (ha - hb);
            buf[k] = a + (b - a) * t;
            k += 1;
        }
        (a, ha) = (b, hb);
    }
    if k < 3 {
        return 0.0;
    }
    let mut sum = 0.0_f32;
    for i in 0..k {
        let ra = buf[i];
        let rb = buf[(i + 1) % k];
        let c = ra.cross(rb - ra);
        let cl = c.dot(c).sqrt();
        if cl > 0.0 {
            sum -= n.dot(c) / cl * cl.atan2(ra.dot(rb));
        }
    }
    (sum * (0.5 / core::f32::consts::PI)).clamp(0.0, 1.0)
}

/// One workload: sources, each with its receivers and normals.
struct Workload {
    name: &'static str,
    rows: Vec<Row>,
}

struct Row {
    quad: [Vec3; 4],
    receivers: Vec<Vec3>,
    /// One shared normal, or one per receiver.
    normals: Vec<Vec3>,
}

impl Workload {
    fn pairs(&self) -> usize {
        self.rows.iter().map(|r| r.receivers.len()).sum()
    }
}

/// A quad of side `size` centred at `c` with unit normal `m` (its front,
/// counter-clockwise seen from the front).
fn quad(c: Vec3, m: Vec3, size: f32, spin: f32) -> [Vec3; 4] {
    let a = if m.x.abs() < 0.6 { Vec3::X } else { Vec3::Y };
    let u0 = a.cross(m).normalize().unwrap_or(Vec3::X);
    let w0 = m.cross(u0);
    let (s, co) = spin.sin_cos();
    let u = u0 * co + w0 * s;
    let w = m.cross(u);
    let h = 0.5 * size;
    [
        c + (u + w) * -h,
        c + (u - w) * h,
        c + (u + w) * h,
        c + (w - u) * h,
    ]
}

/// A: the work plane of a 6 m × 4 m room at 0.75 m under four 0.6 m
/// ceiling panels at 2.8 m facing down.
fn workload_a() -> Workload {
    let receivers: Vec<Vec3> = (0..256 * 256)
        .map(|i| {
            let (x, y) = ((i % 256) as f32, (i / 256) as f32);
            Vec3::new(6.0 * (x + 0.5) / 256.0, 4.0 * (y + 0.5) / 256.0, 0.75)
        })
        .collect();
    let rows = [(1.5, 1.0), (4.5, 1.0), (1.5, 3.0), (4.5, 3.0)]
        .iter()
        .map(|&(x, y)| Row {
            quad: quad(Vec3::new(x, y, 2.8), -Vec3::Z, 0.6, 0.0),
            receivers: receivers.clone(),
            normals: vec![Vec3::Z],
        })
        .collect();
    Workload { name: "A map", rows }
}

fn direction(rng: &mut Rng) -> Vec3 {
    loop {
        let v = Vec3::new(
            rng.range(-1.0, 1.0) as f32,
            rng.range(-1.0, 1.0) as f32,
            rng.range(-1.0, 1.0) as f32,
        );
        let l = v.length_squared();
        if l > 1e-3 && l <= 1.0 {
            return v * (1.0 / l.sqrt());
        }
    }
}

/// B: four 0.5 m quads in random poses, each seen by 16 384 receivers at
/// 0.8–4 m: 8 % behind the source's plane, the others in front with
/// normals turned from the source by up to about 100° (the source then
/// straddles some receivers' tangent planes).
fn workload_b() -> Workload {
    let mut rng = Rng::for_case(2026_1215, 0, 0);
    let rows = (0..4)
        .map(|_| {
            let c = Vec3::new(
                rng.range(-1.0, 1.0) as f32,
                rng.range(-1.0, 1.0) as f32,
                rng.range(-1.0, 1.0) as f32,
            );
            let m = direction(&mut rng);
            let quad = quad(c, m, 0.5, rng.range(0.0, 6.0) as f32);
            let mut receivers = Vec::new();
            let mut normals = Vec::new();
            for _ in 0..16_384 {
                let mut d = direction(&mut rng);
                let behind = rng.unit() < 0.08;
                if (d.dot(m) > 0.0) == behind {
                    d = -d;
                }
                let p = c + d * rng.range(0.8, 4.0) as f32;
                let to = (c - p).normalize().unwrap_or(Vec3::Z);
                let tilt = rng.range(0.0, 1.75) as f32;
                let side = direction(&mut rng);
                let side = (side - to * side.dot(to)).normalize().unwrap_or(Vec3::X);
                let n = to * tilt.cos() + side * tilt.sin();
                receivers.push(p);
                normals.push(n);
            }
            Row {
                quad,
                receivers,
                normals,
            }
        })
        .collect();
    Workload { name: "B rows", rows }
}

#[derive(Clone, Copy)]
enum Impl {
    Batch,
    Scalar,
    Yardstick,
}

impl Impl {
    fn parse(s: &str) -> Option<Impl> {
        match s {
            "batch" => Some(Impl::Batch),
            "scalar" => Some(Impl::Scalar),
            "yardstick" => Some(Impl::Yardstick),
            _ => None,
        }
    }
}

#[inline(never)]
fn run(w: &Workload, which: Impl, out: &mut [Vec<f32>]) {
    for (row, out) in w.rows.iter().zip(out.iter_mut()) {
        let normal = |i: usize| row.normals[if row.normals.len() == 1 { 0 } else { i }];
        match which {
            Impl::Batch => {
                point_to_polygon_many(
                    black_box(&row.receivers),
                    black_box(&row.normals),
                    black_box(&row.quad),
                    out,
                )
                .expect("valid workload");
            }
            Impl::Scalar => {
                for (i, (o, &p)) in out.iter_mut().zip(&row.receivers).enumerate() {
                    *o = point_to_polygon(black_box(p), normal(i), black_box(&row.quad))
                        .unwrap_or(f32::NAN);
                }
            }
            Impl::Yardstick => {
                for (i, (o, &p)) in out.iter_mut().zip(&row.receivers).enumerate() {
                    *o = yardstick(black_box(p), normal(i), black_box(&row.quad));
                }
            }
        }
    }
}

fn buffers(w: &Workload) -> Vec<Vec<f32>> {
    w.rows.iter().map(|r| vec![0.0; r.receivers.len()]).collect()
}

/// The shares of clipped pairs and of exact zeros.
fn classes(w: &Workload, out: &[Vec<f32>]) -> (f64, f64) {
    let (mut clipped, mut zeros) = (0, 0);
    for (row, out) in w.rows.iter().zip(out) {
        for (i, (&p, &f)) in row.receivers.iter().zip(out).enumerate() {
            let n = row.normals[if row.normals.len() == 1 { 0 } else { i }];
            if f == 0.0 {
                zeros += 1;
            } else if row.quad.iter().any(|&v| n.dot(v - p) < 0.0) {
                clipped += 1;
            }
        }
    }
    let total = w.pairs() as f64;
    (clipped as f64 / total, zeros as f64 / total)
}

fn usage() -> ExitCode {
    eprintln!("usage: throughput | throughput count (a|b) (batch|scalar|yardstick) REPS");
    ExitCode::from(2)
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if let [mode, w, which, reps] = args.as_slice() {
        let (Some(which), Ok(reps), true) = (Impl::parse(which), reps.parse::<u32>(), mode == "count")
        else {
            return usage();
        };
        let w = match w.as_str() {
            "a" => workload_a(),
            "b" => workload_b(),
            _ => return usage(),
        };
        let mut out = buffers(&w);
        for _ in 0..reps {
            run(&w, which, &mut out);
        }
        black_box(&out);
        return ExitCode::SUCCESS;
    }
    if !args.is_empty() {
        return usage();
    }
    // Each row (one source) is timed on its own, the three implementations
    // interleaved, and the best of ROUNDS kept per row and implementation:
    // on a shared machine the minimum over short intervals is the least
    // disturbed figure.
    const ROUNDS: usize = 25;
    println!(
        "wall-clock, one thread, per source the best of {ROUNDS} interleaved rounds; M/s = million \
         receiver-quads per second"
    );
    println!(
        "{:<7} {:>7} {:>7} {:>6} {:>10} {:>10} {:>10} {:>9} {:>9} {:>11}",
        "work", "pairs", "clipped", "zeros", "batch M/s", "scalar M/s", "yard M/s", "vs yard", "vs scalar",
        "max |b−s|"
    );
    for w in [workload_a(), workload_b()] {
        let pairs = w.pairs() as f64;
        let mut outs = [buffers(&w), buffers(&w), buffers(&w)];
        let impls = [Impl::Batch, Impl::Scalar, Impl::Yardstick];
        let mut best = [0.0_f64; 3];
        for (r, row) in w.rows.iter().enumerate() {
            let one = Workload {
                name: w.name,
                rows: vec![Row {
                    quad: row.quad,
                    receivers: row.receivers.clone(),
                    normals: row.normals.clone(),
                }],
            };
            let mut row_best = [f64::INFINITY; 3];
            for _ in 0..ROUNDS {
                for (k, &which) in impls.iter().enumerate() {
                    let out = std::slice::from_mut(&mut outs[k][r]);
                    let t = Instant::now();
                    run(&one, which, out);
                    row_best[k] = row_best[k].min(t.elapsed().as_secs_f64());
                }
            }
            for k in 0..3 {
                best[k] += row_best[k];
            }
        }
        let (clipped, zeros) = classes(&w, &outs[1]);
        let diff = outs[0]
            .iter()
            .flatten()
            .zip(outs[1].iter().flatten())
            .map(|(a, b)| (a - b).abs())
            .fold(0.0_f32, f32::max);
        let rate = |t: f64| pairs / t / 1e6;
        println!(
            "{:<7} {:>7} {:>6.1}% {:>5.1}% {:>10.1} {:>10.1} {:>10.1} {:>8.2}x {:>8.2}x {:>11.2e}",
            w.name,
            w.pairs(),
            100.0 * clipped,
            100.0 * zeros,
            rate(best[0]),
            rate(best[1]),
            rate(best[2]),
            best[2] / best[0],
            best[1] / best[0],
            diff
        );
    }
    ExitCode::SUCCESS
}
