//! The cost of `formfactor::point_to_disk_exact` against
//! `formfactor::point_to_disk` on the same inputs (the disk's area `π R²`
//! for the latter).
//!
//! ```text
//! disk_bench                      wall-clock time per call and the ratio
//! disk_bench count MIX IMPL N     N calls, for instruction counting
//!                                 (MIX: front | straddling,
//!                                 IMPL: exact | approx)
//! ```
//!
//! `front` cycles through the first 1002 cases of the accuracy report's
//! `xdisk-front` family, `straddling` through the first 334 of each of
//! `xdisk-near`, `xdisk-far` and `xdisk-tiny` (seed 20250505).
//! `scripts/disk_bench.sh` runs the `count` mode under callgrind at two
//! values of `N` (the difference, so start-up cancels), then the
//! wall-clock mode.

use std::hint::black_box;
use std::process::ExitCode;
use std::time::Instant;

use formfactor::{Error, Vec3};
use formfactor_accuracy::cases::{Case, FAMILIES};
use formfactor_accuracy::rng::Rng;

type Pose = (Vec3, Vec3, Vec3, Vec3, f32);
type Impl = fn(&Pose) -> Result<f32, Error>;

fn exact(p: &Pose) -> Result<f32, Error> {
    formfactor::point_to_disk_exact(p.0, p.1, p.2, p.3, p.4)
}

fn approx(p: &Pose) -> Result<f32, Error> {
    formfactor::point_to_disk(p.0, p.1, p.2, p.3, core::f32::consts::PI * p.4 * p.4)
}

const SEED: u64 = 20_250_505;

fn mix(families: &[&str], per: usize) -> Vec<Pose> {
    let v3 = |a: [f32; 3]| Vec3::new(a[0], a[1], a[2]);
    let mut out = Vec::new();
    for name in families {
        let Some(f) = FAMILIES.iter().position(|x| x.name == *name) else {
            continue;
        };
        for i in 0..per {
            if let Case::DiskExact { p, n, c, m, radius } =
                (FAMILIES[f].make)(&mut Rng::for_case(SEED, f, i))
            {
                out.push((v3(p), v3(n), v3(c), v3(m), radius));
            }
        }
    }
    out
}

fn mixes() -> Vec<(&'static str, Vec<Pose>)> {
    vec![
        ("front", mix(&["xdisk-front"], 1002)),
        (
            "straddling",
            mix(&["xdisk-near", "xdisk-far", "xdisk-tiny"], 334),
        ),
    ]
}

#[inline(never)]
fn calls(f: Impl, poses: &[Pose], count: u64) -> f32 {
    let mut acc = 0.0;
    let mut it = poses.iter().cycle();
    for _ in 0..count {
        let Some(p) = it.next() else { break };
        acc += f(black_box(p)).unwrap_or(f32::NAN);
    }
    acc
}

fn usage() -> ExitCode {
    eprintln!("usage: disk_bench | disk_bench count (front|straddling) (exact|approx) N");
    ExitCode::from(2)
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let all = mixes();
    if let [mode, which, imp, count] = args.as_slice() {
        let f: Impl = match imp.as_str() {
            "exact" => exact,
            "approx" => approx,
            _ => return usage(),
        };
        let (Some((_, poses)), Ok(count), true) = (
            all.iter().find(|(n, _)| n == which),
            count.parse::<u64>(),
            mode == "count",
        ) else {
            return usage();
        };
        black_box(calls(f, poses, count));
        return ExitCode::SUCCESS;
    }
    if !args.is_empty() {
        return usage();
    }
    const CALLS: u64 = 1_000_000;
    const ROUNDS: usize = 7;
    println!("wall-clock ns per call (best of {ROUNDS} rounds of about {CALLS} calls)");
    println!(
        "{:<11} {:>9} {:>9} {:>7}",
        "mix", "exact", "approx", "ratio"
    );
    for (name, poses) in &all {
        let per_round = CALLS - CALLS % poses.len() as u64;
        let mut best = [f64::INFINITY; 2];
        for _ in 0..ROUNDS {
            for (i, f) in [exact as Impl, approx as Impl].into_iter().enumerate() {
                let t = Instant::now();
                black_box(calls(f, poses, per_round));
                best[i] = best[i].min(t.elapsed().as_secs_f64() * 1e9 / per_round as f64);
            }
        }
        println!(
            "{:<11} {:>9.2} {:>9.2} {:>7.3}",
            name,
            best[0],
            best[1],
            best[0] / best[1]
        );
    }
    ExitCode::SUCCESS
}
