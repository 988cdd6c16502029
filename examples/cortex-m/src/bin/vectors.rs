//! Test-vector runner: evaluates every case of the generated table (see
//! `build.rs`) on the target, compares it with its expected value and
//! tolerance, measures the stack each public function uses (painting), and
//! reports over semihosting. Exits with a failing code on any mismatch.
//!
//! With the `fast` feature it also evaluates `formfactor::fast` on the
//! numeric cases and reports its error against the same expectations.
#![no_std]
#![no_main]

use core::hint::black_box;

use cortex_m_rt::entry;
use cortex_m_semihosting::{debug, hprintln};
use formfactor::Vec3;
use formfactor_cortex_m::cases::{Case, Function, Op, Outcome, Want, check, evaluate, fingerprint};
use formfactor_cortex_m::stack;

/// A vector from its bits (the generated table spells every float exactly).
const fn v(x: u32, y: u32, z: u32) -> Vec3 {
    Vec3::new(f32::from_bits(x), f32::from_bits(y), f32::from_bits(z))
}

include!(concat!(env!("OUT_DIR"), "/vectors.rs"));

/// Largest relative error (where the expectation is above 1e-3) and
/// absolute error of a group of numeric cases.
#[derive(Clone, Copy, Default)]
struct Errors {
    count: u32,
    rel: f64,
    abs: f64,
    /// The case of the largest relative error.
    worst: usize,
}

impl Errors {
    fn add(&mut self, i: usize, got: f32, want: f64) {
        let diff = (f64::from(got) - want).abs();
        self.count += 1;
        if want.abs() > 1e-3 && diff / want.abs() > self.rel {
            self.rel = diff / want.abs();
            self.worst = i;
        }
        self.abs = self.abs.max(diff);
    }

    fn print(&self, label: &str, group: &str) {
        hprintln!(
            "{} {:<16} n={:<4} max_rel={:.3e} max_abs={:.3e}  (worst: case {}, {})",
            label,
            group,
            self.count,
            self.rel,
            self.abs,
            self.worst,
            CASES[self.worst].name
        );
    }
}

/// The report groups of the numeric cases.
const GROUPS: [&str; 7] = [
    "published",
    "random quad",
    "random clipped",
    "random polygon",
    "random ill-cond.",
    "random kernel",
    "random disk",
];

fn group(name: &str) -> Option<usize> {
    let g = if name.starts_with("published") {
        0
    } else if name.starts_with("random quad") {
        1
    } else if name.starts_with("random clipped") {
        2
    } else if name.starts_with("random polygon") || name.starts_with("random back-facing") {
        3
    } else if name.starts_with("random ill-conditioned") {
        4
    } else if name.starts_with("random kernel") {
        5
    } else if name.starts_with("random disk") {
        6
    } else {
        return None;
    };
    Some(g)
}

fn show(o: &Outcome) {
    match o {
        Outcome::Value(x) => hprintln!("    got {:e} (bits {:#010x})", x, x.to_bits()),
        Outcome::Bool(b) => hprintln!("    got {}", b),
        Outcome::Clipped { len, v } => {
            hprintln!("    got {} vertices", len);
            for p in v.iter().take(*len) {
                hprintln!("      ({:e}, {:e}, {:e})", p.x, p.y, p.z);
            }
        }
        Outcome::Err(e) => hprintln!("    got Err({:?})", e),
    }
}

fn show_want(w: &Want) {
    match w {
        Want::Value { x, rel, abs } => hprintln!("    want {:e} (rel {:e}, abs {:e})", x, rel, abs),
        Want::Bool(b) => hprintln!("    want {}", b),
        Want::Vertices { v, tol } => {
            hprintln!("    want {} vertices (tol {:e})", v.len(), tol);
            for p in v.iter() {
                hprintln!("      ({:e}, {:e}, {:e})", p[0], p[1], p[2]);
            }
        }
        Want::Err(e) => hprintln!("    want Err({:?})", e),
    }
}

#[entry]
fn main() -> ! {
    let mut failed = 0_u32;
    let mut identical = 0_u32;
    let mut errors = [Errors::default(); GROUPS.len()];
    let mut stack_max = [0_usize; Function::ALL.len()];
    let mut fast = FastReport::default();

    hprintln!("target {}", TARGET);
    for (i, case) in CASES.iter().enumerate() {
        let op = black_box(&case.op);
        let top = stack::sp();
        stack::paint();
        let got = evaluate(op);
        let used = stack::used(top);
        let f = case.op.function().index();
        stack_max[f] = stack_max[f].max(used);

        if check(&got, &case.want).is_none() {
            failed += 1;
            hprintln!("FAIL case {}: {}", i, case.name);
            show(&got);
            show_want(&case.want);
        }
        if fingerprint(&got) == case.host {
            identical += 1;
        }
        if let (Outcome::Value(g), Want::Value { x, .. }, Some(k)) =
            (got, case.want, group(case.name))
        {
            errors[k].add(i, g, x);
        }
        fast.run(i, case, &mut failed);
    }

    for (k, e) in errors.iter().enumerate() {
        e.print("ERROR", GROUPS[k]);
    }
    for (k, f) in Function::ALL.iter().enumerate() {
        hprintln!("STACK {:<24} {}", f.name(), stack_max[k]);
    }
    fast.print();
    hprintln!(
        "RESULT cases={} failed={} bit_identical_to_host={}",
        CASES.len(),
        failed,
        identical
    );
    debug::exit(if failed == 0 {
        debug::EXIT_SUCCESS
    } else {
        debug::EXIT_FAILURE
    });
    loop {
        core::hint::spin_loop();
    }
}

const TARGET: &str = if cfg!(target_feature = "vfp2") || cfg!(target_abi = "eabihf") {
    "thumbv7em-none-eabihf"
} else {
    "thumbv6m-none-eabi"
};

/// The `fast` module against the same expectations: its errors, whether its
/// zeros and errors are those of the accurate functions, and how many cases
/// lie outside the bounds its documentation states (polygons: 5 % of the
/// contour mass plus 1e-6; disk and kernel: 25 % relative plus 1e-7).
#[derive(Default)]
struct FastReport {
    errors: [Errors; GROUPS.len()],
    /// Largest polygon error relative to the contour mass.
    per_mass: f64,
    outside_doc_bound: u32,
}

impl FastReport {
    #[cfg(not(feature = "fast"))]
    fn run(&mut self, _: usize, _: &Case, _: &mut u32) {}

    #[cfg(feature = "fast")]
    fn run(&mut self, i: usize, case: &Case, failed: &mut u32) {
        use formfactor::fast;
        let r = match *black_box(&case.op) {
            Op::Kernel { p, n, q, nq } => fast::point_to_point(p, n, q, nq),
            Op::Disk { p, n, c, nc, area } => fast::point_to_disk(p, n, c, nc, area),
            Op::Polygon { p, n, verts } => fast::point_to_polygon(p, n, verts),
            _ => return,
        };
        // Same errors, same exact zeros; finite; form factors in [0, 1].
        let ok = match (r, case.want) {
            (Err(e), Want::Err(w)) => e == w,
            (Ok(g), Want::Value { x, abs, .. }) => {
                let kernel = matches!(case.op, Op::Kernel { .. });
                g.is_finite()
                    && (kernel || (0.0..=1.0).contains(&g))
                    && (x != 0.0 || abs != 0.0 || g == 0.0)
            }
            _ => false,
        };
        if !ok {
            *failed += 1;
            hprintln!("FAIL fast case {}: {}", i, case.name);
            show(&match r {
                Ok(x) => Outcome::Value(x),
                Err(e) => Outcome::Err(e),
            });
            show_want(&case.want);
            return;
        }
        if let (Ok(g), Want::Value { x, .. }) = (r, case.want) {
            if let Some(k) = group(case.name) {
                self.errors[k].add(i, g, x);
            }
            let diff = (f64::from(g) - x).abs();
            let within = if matches!(case.op, Op::Polygon { .. }) {
                if case.mass > 0.0 {
                    self.per_mass = self.per_mass.max(diff / case.mass);
                }
                diff <= 0.05 * case.mass + 1e-6
            } else {
                diff <= 0.25 * x.abs() + 1e-7
            };
            if !within {
                self.outside_doc_bound += 1;
                hprintln!(
                    "FAST outside the documented bound, case {}: {}: got {:e}, want {:e}",
                    i,
                    case.name,
                    g,
                    x
                );
            }
        }
    }

    fn print(&self) {
        if !cfg!(feature = "fast") {
            return;
        }
        for (k, e) in self.errors.iter().enumerate() {
            e.print("FAST", GROUPS[k]);
        }
        hprintln!(
            "FAST polygon max_error/contour_mass={:.3e} outside_doc_bound={}",
            self.per_mass,
            self.outside_doc_bound
        );
    }
}

#[panic_handler]
fn panic(info: &core::panic::PanicInfo) -> ! {
    hprintln!("PANIC {}", info);
    debug::exit(debug::EXIT_FAILURE);
    loop {
        core::hint::spin_loop();
    }
}
