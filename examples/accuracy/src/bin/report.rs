//! The accuracy report: every family against the 256-bit reference.
//!
//! ```text
//! report [--seed N] [--short] [--check-goals] [--threads N]
//!        [--count N] [--family NAME] [--case I]
//! ```

// `!(x > 0.0)` is written on purpose: it is true for NaN, so a NaN takes the
// failing branch.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use std::process::ExitCode;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use formfactor_accuracy::cases::{Case, FAMILIES, Family, Goal, Quality};
use formfactor_accuracy::eval::{self, Outcome};
use formfactor_accuracy::rng::Rng;

const DEFAULT_SEED: u64 = 20_250_505;

struct Options {
    seed: u64,
    short: bool,
    check_goals: bool,
    threads: usize,
    count: Option<usize>,
    family: Option<String>,
    case: Option<usize>,
}

fn usage() -> ! {
    eprintln!(
        "usage: report [--seed N] [--short] [--check-goals] [--threads N] [--count N] \
         [--family NAME] [--case I]\nfamilies: {}",
        FAMILIES
            .iter()
            .map(|f| f.name)
            .collect::<Vec<_>>()
            .join(", ")
    );
    std::process::exit(2)
}

fn parse() -> Options {
    let mut o = Options {
        seed: DEFAULT_SEED,
        short: false,
        check_goals: false,
        threads: std::thread::available_parallelism().map_or(2, |n| n.get()),
        count: None,
        family: None,
        case: None,
    };
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = || args.next().unwrap_or_else(|| usage());
        match a.as_str() {
            "--seed" => o.seed = value().parse().unwrap_or_else(|_| usage()),
            "--short" => o.short = true,
            "--check-goals" => o.check_goals = true,
            "--threads" => o.threads = value().parse().unwrap_or_else(|_| usage()),
            "--count" => o.count = Some(value().parse().unwrap_or_else(|_| usage())),
            "--family" => o.family = Some(value()),
            "--case" => o.case = Some(value().parse().unwrap_or_else(|_| usage())),
            _ => usage(),
        }
    }
    if let Some(f) = &o.family {
        if !FAMILIES.iter().any(|x| x.name == f) {
            usage();
        }
    }
    if o.case.is_some() && o.family.is_none() {
        usage();
    }
    o.threads = o.threads.max(1);
    o
}

fn make(seed: u64, family: usize, index: usize) -> Case {
    (FAMILIES[family].make)(&mut Rng::for_case(seed, family, index))
}

/// Runs `jobs` (family, count) over the threads; outcomes by family.
fn run(seed: u64, jobs: &[(usize, usize)], threads: usize) -> Vec<Vec<Outcome>> {
    const CHUNK: usize = 64;
    let tasks: Vec<(usize, usize, usize)> = jobs
        .iter()
        .flat_map(|&(f, count)| {
            (0..count.div_ceil(CHUNK)).map(move |c| (f, c * CHUNK, ((c + 1) * CHUNK).min(count)))
        })
        .collect();
    let next = AtomicUsize::new(0);
    let mut all: Vec<Outcome> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..threads)
            .map(|_| {
                s.spawn(|| {
                    let mut out = Vec::new();
                    loop {
                        let t = next.fetch_add(1, Ordering::Relaxed);
                        let Some(&(f, lo, hi)) = tasks.get(t) else {
                            break;
                        };
                        for i in lo..hi {
                            out.push(eval::evaluate(f, i, &make(seed, f, i)));
                        }
                    }
                    out
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().expect("worker"))
            .collect()
    });
    all.sort_by_key(|o| (o.family, o.index));
    let mut by = vec![Vec::new(); FAMILIES.len()];
    for o in all {
        let f = o.family;
        by[f].push(o);
    }
    by
}

/// Nearest-rank quantile of sorted data.
fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let k = ((q * sorted.len() as f64).ceil() as usize).clamp(1, sorted.len());
    sorted[k - 1]
}

struct Summary {
    count: usize,
    errs: usize,
    non_finite: usize,
    out_of_range: usize,
    ref_zeros: usize,
    zero_violations: usize,
    zero_ties: usize,
    median: f64,
    /// The median of the floor, in ulps: what exact maths on the rounded
    /// differences would reach.
    floor_median: f64,
    /// The median reference value.
    value_median: f64,
    p99: f64,
    p999: f64,
    max_ulps: f64,
    max_abs: f64,
    max_ratio: f64,
    within_64: f64,
    within_16: f64,
    worst_ulps: Option<usize>,
    worst_ratio: Option<usize>,
}

fn summarise(family: &Family, out: &[Outcome]) -> Summary {
    let bounded = family.name != "kernel";
    // Ties (the zero-or-not decision within the margin of going the other
    // way, in either direction) are counted, not measured.
    let measured: Vec<&Outcome> = out
        .iter()
        .filter(|o| o.err.is_finite() && !o.decided_by_rounding())
        .collect();
    // Ulp statistics leave out the references that are zero by
    // construction: those have their own columns.
    let valued: Vec<&Outcome> = measured
        .iter()
        .copied()
        .filter(|o| !o.structural_zero)
        .collect();
    let mut ulps: Vec<f64> = valued.iter().map(|o| o.ulps()).collect();
    ulps.sort_by(f64::total_cmp);
    let mut floors: Vec<f64> = valued.iter().map(|o| o.floor / o.ulp).collect();
    floors.sort_by(f64::total_cmp);
    let mut values: Vec<f64> = valued.iter().map(|o| o.reference).collect();
    values.sort_by(f64::total_cmp);
    let arg_max = |set: &[&Outcome], key: &dyn Fn(&Outcome) -> f64| {
        set.iter()
            .max_by(|a, b| key(a).total_cmp(&key(b)))
            .map(|o| o.index)
    };
    let n = measured.len().max(1) as f64;
    Summary {
        count: out.len(),
        errs: out.iter().filter(|o| o.result.is_err()).count(),
        non_finite: out.iter().filter(|o| o.non_finite()).count(),
        out_of_range: out.iter().filter(|o| o.out_of_range(bounded)).count(),
        ref_zeros: out.iter().filter(|o| o.structural_zero).count(),
        zero_violations: out.iter().filter(|o| o.hard_zero_violation()).count(),
        zero_ties: out.iter().filter(|o| o.decided_by_rounding()).count(),
        median: quantile(&ulps, 0.5),
        floor_median: quantile(&floors, 0.5),
        value_median: quantile(&values, 0.5),
        p99: quantile(&ulps, 0.99),
        p999: quantile(&ulps, 0.999),
        max_ulps: ulps.last().copied().unwrap_or(f64::NAN),
        max_abs: measured.iter().map(|o| o.err).fold(0.0, f64::max),
        max_ratio: measured.iter().map(|o| o.ratio()).fold(0.0, f64::max),
        within_64: measured.iter().filter(|o| o.within_64()).count() as f64 / n,
        within_16: measured.iter().filter(|o| o.within_16()).count() as f64 / n,
        worst_ulps: arg_max(&valued, &|o| o.ulps()),
        worst_ratio: arg_max(&measured, &|o| o.ratio()),
    }
}

/// The goal check of a family: `None` when met, else why not.
fn goal_missed(family: &Family, s: &Summary) -> Option<String> {
    let mut why = Vec::new();
    if s.errs + s.non_finite + s.out_of_range + s.zero_violations > 0 {
        why.push(format!(
            "{} Err, {} NaN/Inf, {} out of range, {} nonzero where the reference is 0",
            s.errs, s.non_finite, s.out_of_range, s.zero_violations
        ));
    }
    why.extend(family.goal.missed(&Quality {
        median: s.median,
        p999: s.p999,
        max_ulps: s.max_ulps,
        max_ratio: s.max_ratio,
        within_64: s.within_64,
        within_16: s.within_16,
    }));
    (!why.is_empty()).then(|| why.join("; "))
}

/// A statistic: two decimals, or three significant digits in exponent form
/// from 10⁵ up.
fn num(x: f64) -> String {
    if x.abs() >= 1e5 {
        format!("{x:.2e}")
    } else {
        format!("{x:.2}")
    }
}

fn hex3(a: [f32; 3]) -> String {
    format!(
        "[{:#010x}, {:#010x}, {:#010x}]",
        a[0].to_bits(),
        a[1].to_bits(),
        a[2].to_bits()
    )
}

fn dec3(a: [f32; 3]) -> String {
    format!("[{:e}, {:e}, {:e}]", a[0], a[1], a[2])
}

fn print_inputs(case: &Case) {
    let line = |name: &str, a: [f32; 3]| println!("      {name:<3}= {}  bits {}", dec3(a), hex3(a));
    match case {
        Case::Polygon { p, n, v } => {
            line("p", *p);
            line("n", *n);
            for (i, x) in v.iter().enumerate() {
                line(&format!("v{i}"), *x);
            }
        }
        Case::Disk { p, n, c, m, area } => {
            line("p", *p);
            line("n", *n);
            line("c", *c);
            line("m", *m);
            println!("      A  = {area:e}  bits {:#010x}", area.to_bits());
        }
        Case::DiskExact { p, n, c, m, radius } => {
            line("p", *p);
            line("n", *n);
            line("c", *c);
            line("m", *m);
            println!("      R  = {radius:e}  bits {:#010x}", radius.to_bits());
        }
        Case::Kernel { p, n, q, m } => {
            line("p", *p);
            line("n", *n);
            line("q", *q);
            line("m", *m);
        }
    }
}

fn print_outcome(o: &Outcome) {
    let got = match o.result {
        Ok(f) => format!("{f:e} (bits {:#010x})", f.to_bits()),
        Err(e) => format!("Err({e:?})"),
    };
    println!(
        "      crate {got}, reference {:.17e}{}, |err| {:.3e} = {:.2} ulp, floor {:.3e}, \
         allowance ratio {:.3}",
        o.reference,
        if o.structural_zero {
            " (zero by construction)"
        } else {
            ""
        },
        o.err,
        o.ulps(),
        o.floor,
        o.ratio()
    );
}

fn print_case(seed: u64, f: usize, o: &Outcome, what: &str) {
    println!(
        "  {} {what}: case {} (report --seed {seed} --family {} --case {})",
        FAMILIES[f].name, o.index, FAMILIES[f].name, o.index
    );
    print_inputs(&make(seed, f, o.index));
    print_outcome(o);
}

fn main() -> ExitCode {
    let o = parse();
    let command: Vec<String> = std::env::args().collect();
    println!("command: {}", command.join(" "));
    println!("seed: {}", o.seed);
    println!("crate source: {}", env!("FORMFACTOR_SOURCE"));

    if let (Some(name), Some(i)) = (&o.family, o.case) {
        let f = FAMILIES
            .iter()
            .position(|x| x.name == name)
            .expect("checked");
        let case = make(o.seed, f, i);
        let out = eval::evaluate(f, i, &case);
        print_case(o.seed, f, &out, "single case");
        return ExitCode::SUCCESS;
    }

    let jobs: Vec<(usize, usize)> = FAMILIES
        .iter()
        .enumerate()
        .filter(|(_, f)| o.family.as_deref().is_none_or(|n| n == f.name))
        .map(|(i, f)| (i, o.count.unwrap_or(if o.short { f.short } else { f.full })))
        .collect();
    println!(
        "mode: {}; threads: {}; reference: MPFR, {} bits, on the exact f32 inputs",
        if o.short { "short" } else { "full" },
        o.threads,
        formfactor_accuracy::reference::PREC
    );
    let start = Instant::now();
    let by = run(o.seed, &jobs, o.threads);
    let elapsed = start.elapsed();

    println!();
    println!(
        "ulp(F) = 2^(e-23) for the reference rounded to f32 with exponent e; 2^-149 when it \
         is below 2^-126 (a zero reference counts any nonzero result in units of 2^-149)."
    );
    println!(
        "allowance ratio = max err / (8 floor + 64 (ulp + 2^-24)); floor = |ref(fl32(v-p)) - \
         ref(v-p)|; <=64 = share of cases with err <= 64 (ulp + 2^-24); F med = the median reference value; floor (column) = the floor's median in ulps."
    );
    println!(
        "zero/≠0/tie: cases whose reference is 0 by construction (receiver behind, source wholly \
         behind, a surface facing away) / of those, results not exactly 0.0 with the decision's \
         margin at least 2^-18 of the inputs' size (failures) / ties: cases whose zero-or-not \
         decision went the other way (nonzero for a zero reference, or exactly 0 for a nonzero \
         one) with a margin under 2^-18, which the rounding of the inputs decides (reported \
         only). Ulp statistics leave the zero references out; the ties are left out of every \
         statistic."
    );
    println!();
    println!(
        "{:<12} {:>6} {:>4} {:>7} {:>6} {:>11} {:>8} {:>7} {:>7} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9}",
        "family",
        "cases",
        "Err",
        "NaN/Inf",
        "out01",
        "zero/≠0/tie",
        "F med",
        "median",
        "floor",
        "p99",
        "p99.9",
        "max ulp",
        "max abs",
        "ratio",
        "<=64"
    );
    let mut summaries = Vec::new();
    for &(f, _) in &jobs {
        let s = summarise(&FAMILIES[f], &by[f]);
        println!(
            "{:<12} {:>6} {:>4} {:>7} {:>6} {:>11} {:>8.1e} {:>7} {:>7} {:>9} {:>9} {:>9} {:>9.2e} {:>9} {:>8.4}%",
            FAMILIES[f].name,
            s.count,
            s.errs,
            s.non_finite,
            s.out_of_range,
            format!("{}/{}/{}", s.ref_zeros, s.zero_violations, s.zero_ties),
            s.value_median,
            num(s.median),
            num(s.floor_median),
            num(s.p99),
            num(s.p999),
            num(s.max_ulps),
            s.max_abs,
            num(s.max_ratio),
            100.0 * s.within_64
        );
        summaries.push((f, s));
    }

    println!();
    println!("worst cases (inputs bit-exact: {{:e}} prints the shortest f32 that round-trips):");
    for (f, s) in &summaries {
        let out = &by[*f];
        if let Some(i) = s.worst_ulps {
            print_case(o.seed, *f, &out[i], "max ulp");
        }
        if let Some(i) = s.worst_ratio {
            if Some(i) != s.worst_ulps {
                print_case(o.seed, *f, &out[i], "max allowance ratio");
            }
        }
    }

    println!();
    println!("goals:");
    let mut missed = 0;
    for (f, s) in &summaries {
        let fam = &FAMILIES[*f];
        let goal = match fam.goal {
            Goal::WellConditioned => "median <= 4 ulp, all <= 64 (ulp + 2^-24)",
            Goal::TinyFar => "median <= 2, p99.9 <= 32, max <= 256 ulp",
            Goal::Straddling => "median <= 4 ulp, all <= 8 floor + 64 (ulp + 2^-24)",
            Goal::IllConditioned => "all <= 8 floor + 64 (ulp + 2^-24)",
            Goal::Formula => "all <= 16 ulp + 2^-24",
            Goal::DiskFront => "median <= 2 ulp, all <= 8 floor + 64 (ulp + 2^-24)",
            Goal::Measured => "measured: no NaN/Err, in range, exact zeros",
        };
        match goal_missed(fam, s) {
            None => println!("  {:<12} met     ({goal})", fam.name),
            Some(why) => {
                missed += 1;
                println!("  {:<12} MISSED  ({goal}): {why}", fam.name);
            }
        }
    }

    // Robustness: what --short fails on.
    let failures: Vec<&Outcome> = by
        .iter()
        .flatten()
        .filter(|x| {
            let bounded = FAMILIES[x.family].name != "kernel";
            x.result.is_err()
                || x.non_finite()
                || x.out_of_range(bounded)
                || x.hard_zero_violation()
        })
        .collect();
    let ties: Vec<&Outcome> = by
        .iter()
        .flatten()
        .filter(|x| x.decided_by_rounding())
        .collect();
    println!();
    println!(
        "robustness: {} case(s) with an Err, NaN/Inf, out-of-range value or nonzero result \
         where the reference is 0",
        failures.len()
    );
    for x in failures.iter().take(10) {
        print_case(o.seed, x.family, x, "robustness failure");
    }
    println!(
        "ties (not failures): {} case(s) whose zero-or-not decision went the other way with a \
         margin under 2^-18 of the inputs' size",
        ties.len()
    );
    for x in ties.iter().take(3) {
        print_case(o.seed, x.family, x, "tie");
    }
    println!();
    println!(
        "{} cases in {:.1} s",
        by.iter().map(Vec::len).sum::<usize>(),
        elapsed.as_secs_f64()
    );

    if o.short && !failures.is_empty() {
        println!("FAILED: robustness check");
        return ExitCode::FAILURE;
    }
    if o.check_goals && missed > 0 {
        println!("FAILED: {missed} family goal(s) missed");
        return ExitCode::FAILURE;
    }
    println!(
        "{}",
        if o.check_goals {
            "all goals met"
        } else {
            "done"
        }
    );
    ExitCode::SUCCESS
}
