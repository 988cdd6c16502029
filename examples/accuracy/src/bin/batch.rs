//! The accuracy of `formfactor::point_to_polygon_many` against the 256-bit
//! reference: the batch families (maps, rows, tiny far sources; one source,
//! many receivers) by class of receiver, then every polygon family of the
//! report fed through the batch function one case at a time, each with the
//! largest difference from the scalar `point_to_polygon`.
//!
//! ```text
//! batch [--seed N] [--groups N] [--cases N] [--threads N] [--check-goals]
//! ```
//!
//! `--groups`: groups per batch family (default 300: 19 200 map, 19 200
//! row and 9 600 tiny-far receivers); `--cases`: cases per report family
//! (default 50 000, the report's full count). `--check-goals` exits 1 when a goal is missed.

#![allow(clippy::neg_cmp_op_on_partial_ord)]

use std::process::ExitCode;
use std::sync::atomic::{AtomicUsize, Ordering};

use formfactor::Error;
use formfactor_accuracy::batch::{self, Class, Kind, Measured};
use formfactor_accuracy::cases::{Case, FAMILIES, Quality};
use formfactor_accuracy::eval::Outcome;
use formfactor_accuracy::rng::Rng;

struct Options {
    seed: u64,
    groups: usize,
    cases: usize,
    threads: usize,
    check_goals: bool,
}

fn usage() -> ! {
    eprintln!("usage: batch [--seed N] [--groups N] [--cases N] [--threads N] [--check-goals]");
    std::process::exit(2)
}

fn parse() -> Options {
    let mut o = Options {
        seed: 20_250_505,
        groups: 300,
        cases: 50_000,
        threads: std::thread::available_parallelism().map_or(2, |n| n.get()),
        check_goals: false,
    };
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = || args.next().unwrap_or_else(|| usage());
        match a.as_str() {
            "--seed" => o.seed = value().parse().unwrap_or_else(|_| usage()),
            "--groups" => o.groups = value().parse().unwrap_or_else(|_| usage()),
            "--cases" => o.cases = value().parse().unwrap_or_else(|_| usage()),
            "--threads" => o.threads = value().parse::<usize>().unwrap_or_else(|_| usage()).max(1),
            "--check-goals" => o.check_goals = true,
            _ => usage(),
        }
    }
    o
}

/// Runs `job(i)` for `i < count` on `threads` threads, in order.
fn parallel<T: Send>(count: usize, threads: usize, job: impl Fn(usize) -> T + Sync) -> Vec<T> {
    let next = AtomicUsize::new(0);
    let mut all: Vec<(usize, T)> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..threads)
            .map(|_| {
                s.spawn(|| {
                    let mut out = Vec::new();
                    loop {
                        let i = next.fetch_add(1, Ordering::Relaxed);
                        if i >= count {
                            break;
                        }
                        out.push((i, job(i)));
                    }
                    out
                })
            })
            .collect();
        handles.into_iter().flat_map(|h| h.join().expect("worker")).collect()
    });
    all.sort_by_key(|(i, _)| *i);
    all.into_iter().map(|(_, t)| t).collect()
}

fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let k = ((q * sorted.len() as f64).ceil() as usize).clamp(1, sorted.len());
    sorted[k - 1]
}

/// The statistics of a set of receivers or cases.
struct Stats {
    count: usize,
    errs: usize,
    bad: usize,
    zeros: usize,
    zero_violations: usize,
    ties: usize,
    median: f64,
    p999: f64,
    max_ulps: f64,
    max_ratio: f64,
    within_64: f64,
    within_16: f64,
    /// The largest |batch − scalar|, absolute and in ulps of the reference.
    diff_abs: f64,
    diff_ulps: f64,
    /// The scalar function's median on the same inputs.
    scalar_median: f64,
}

fn stats(items: &[(&Outcome, &Result<f32, Error>)]) -> Stats {
    let measured: Vec<&Outcome> = items
        .iter()
        .map(|(o, _)| *o)
        .filter(|o| o.err.is_finite() && !o.decided_by_rounding())
        .collect();
    let mut ulps: Vec<f64> = measured
        .iter()
        .filter(|o| !o.structural_zero)
        .map(|o| o.ulps())
        .collect();
    ulps.sort_by(f64::total_cmp);
    let (mut diff_abs, mut diff_ulps) = (0.0_f64, 0.0_f64);
    for (o, s) in items {
        if let (Ok(b), Ok(s)) = (o.result, s) {
            let d = (b as f64 - *s as f64).abs();
            diff_abs = diff_abs.max(d);
            diff_ulps = diff_ulps.max(d / o.ulp);
        }
    }
    let mut scalar_ulps: Vec<f64> = items
        .iter()
        .filter(|(o, _)| o.err.is_finite() && !o.decided_by_rounding() && !o.structural_zero)
        .filter_map(|(o, s)| s.ok().map(|s| (s as f64 - o.reference).abs() / o.ulp))
        .collect();
    scalar_ulps.sort_by(f64::total_cmp);
    let n = measured.len().max(1) as f64;
    Stats {
        scalar_median: quantile(&scalar_ulps, 0.5),
        count: items.len(),
        errs: items.iter().filter(|(o, _)| o.result.is_err()).count(),
        bad: items
            .iter()
            .filter(|(o, _)| o.non_finite() || o.out_of_range(true))
            .count(),
        zeros: items.iter().filter(|(o, _)| o.structural_zero).count(),
        zero_violations: items.iter().filter(|(o, _)| o.hard_zero_violation()).count(),
        ties: items.iter().filter(|(o, _)| o.decided_by_rounding()).count(),
        median: quantile(&ulps, 0.5),
        p999: quantile(&ulps, 0.999),
        max_ulps: ulps.last().copied().unwrap_or(f64::NAN),
        max_ratio: measured.iter().map(|o| o.ratio()).fold(0.0, f64::max),
        within_64: measured.iter().filter(|o| o.within_64()).count() as f64 / n,
        within_16: measured.iter().filter(|o| o.within_16()).count() as f64 / n,
        diff_abs,
        diff_ulps,
    }
}

fn header(first: &str) {
    println!(
        "{:<12} {:>6} {:>4} {:>6} {:>11} {:>7} {:>8} {:>9} {:>7} {:>8} {:>10} {:>9} {:>10}",
        first,
        "count",
        "Err",
        "NaN/01",
        "zero/≠0/tie",
        "median",
        "p99.9",
        "max ulp",
        "ratio",
        "<=64",
        "|b-s| abs",
        "|b-s| ulp",
        "scalar med"
    );
}

fn line(name: &str, s: &Stats) {
    println!(
        "{:<12} {:>6} {:>4} {:>6} {:>11} {:>7.2} {:>8.1} {:>9.1} {:>7.3} {:>7.3}% {:>10.2e} {:>9.1} {:>10.2}",
        name,
        s.count,
        s.errs,
        s.bad,
        format!("{}/{}/{}", s.zeros, s.zero_violations, s.ties),
        s.median,
        s.p999,
        s.max_ulps,
        s.max_ratio,
        100.0 * s.within_64,
        s.diff_abs,
        s.diff_ulps,
        s.scalar_median
    );
}

/// Robustness failures: any Err, NaN, out-of-range or wrong zero.
fn robust(s: &Stats) -> Option<String> {
    (s.errs + s.bad + s.zero_violations > 0).then(|| {
        format!(
            "{} Err, {} NaN or out of [0, 1], {} nonzero where the reference is 0",
            s.errs, s.bad, s.zero_violations
        )
    })
}

fn main() -> ExitCode {
    let o = parse();
    println!("command: {}", std::env::args().collect::<Vec<_>>().join(" "));
    println!("seed: {}; reference: MPFR, 256 bits, on the exact f32 inputs", o.seed);
    println!("crate source: {}", env!("FORMFACTOR_SOURCE"));
    println!(
        "ratio = max err / (8 floor + 64 (ulp + 2^-24)); |b-s| = the largest difference from \
         point_to_polygon, absolute and in ulps of the reference"
    );
    let mut missed: Vec<String> = Vec::new();

    // Part 1: the batch families, by class of receiver.
    let kinds = [Kind::Map, Kind::Row, Kind::TinyFar];
    let jobs: Vec<(Kind, usize)> = kinds
        .iter()
        .flat_map(|&k| (0..o.groups).map(move |i| (k, i)))
        .collect();
    let measured: Vec<Measured> = parallel(jobs.len(), o.threads, |j| {
        let (kind, i) = jobs[j];
        batch::group(o.seed, kind, i).map_or_else(Vec::new, |g| batch::measure(&g))
    })
    .into_iter()
    .flatten()
    .collect();
    println!();
    println!("batch families ({} groups each), by class of receiver:", o.groups);
    header("class");
    for class in Class::ALL {
        let items: Vec<(&Outcome, &Result<f32, Error>)> = measured
            .iter()
            .filter(|m| m.class == class)
            .map(|m| (&m.outcome, &m.scalar))
            .collect();
        let s = stats(&items);
        line(class.name(), &s);
        if let Some(why) = robust(&s) {
            missed.push(format!("{}: {why}", class.name()));
        }
        if !(s.median <= class.median_goal()) {
            missed.push(format!("{}: median {:.2} > {}", class.name(), s.median, class.median_goal()));
        }
        if !(s.max_ratio <= 1.0) {
            missed.push(format!("{}: ratio {:.3} > 1", class.name(), s.max_ratio));
        }
    }
    let all: Vec<(&Outcome, &Result<f32, Error>)> =
        measured.iter().map(|m| (&m.outcome, &m.scalar)).collect();
    line("all", &stats(&all));

    // Part 2: the report's polygon families through the batch function.
    println!();
    println!("the report's polygon families ({} cases each) through the batch function:", o.cases);
    header("family");
    for (f, family) in FAMILIES.iter().enumerate() {
        let outs: Vec<(Outcome, Result<f32, Error>)> = parallel(o.cases, o.threads, |i| {
            let case: Case = (family.make)(&mut Rng::for_case(o.seed, f, i));
            batch::single(&case)
        })
        .into_iter()
        .flatten()
        .collect();
        if outs.is_empty() {
            continue;
        }
        let items: Vec<(&Outcome, &Result<f32, Error>)> = outs.iter().map(|(a, b)| (a, b)).collect();
        let s = stats(&items);
        line(family.name, &s);
        if let Some(why) = robust(&s) {
            missed.push(format!("{}: {why}", family.name));
        }
        let why = family.goal.missed(&Quality {
            median: s.median,
            p999: s.p999,
            max_ulps: s.max_ulps,
            max_ratio: s.max_ratio,
            within_64: s.within_64,
            within_16: s.within_16,
        });
        if !why.is_empty() {
            missed.push(format!("{}: {}", family.name, why.join("; ")));
        }
    }
    println!();
    if missed.is_empty() {
        println!("goals: every goal met");
        ExitCode::SUCCESS
    } else {
        println!("goals missed:");
        for m in &missed {
            println!("  {m}");
        }
        if o.check_goals { ExitCode::FAILURE } else { ExitCode::SUCCESS }
    }
}
