//! What a separated pair costs at each tolerance: the floor and ceiling of
//! a unit cube, each split into `k × k` patches (every floor–ceiling pair
//! separated: centres at least 1 apart, radii `0.71 / k`), their matrix at
//! `relative` from `1e-2` to `1e-6`; CPU time per pair (best of `REPS`
//! runs) and kernel evaluations per pair, and the ratio of the cost at
//! `1e-6` to that at `1e-2`.
//!
//! ```text
//! cargo run --release --example matrix_cost [k] [relative]
//!     (k = 8 by default; one tolerance only where `relative` is given)
//! ```

use formfactor::{Tolerance, Vec3, view_factor_rows};

/// The calling thread's CPU time in seconds (Linux `clock_gettime` with
/// `CLOCK_THREAD_CPUTIME_ID`).
fn cpu_seconds() -> f64 {
    #[repr(C)]
    struct Timespec {
        sec: i64,
        nsec: i64,
    }
    unsafe extern "C" {
        fn clock_gettime(clock: i32, ts: *mut Timespec) -> i32;
    }
    let mut ts = Timespec { sec: 0, nsec: 0 };
    // SAFETY: a valid pointer to a timespec; clock 3 is the thread's CPU
    // clock on Linux.
    let rc = unsafe { clock_gettime(3, &mut ts) };
    assert_eq!(rc, 0, "clock_gettime failed");
    ts.sec as f64 + ts.nsec as f64 * 1e-9
}

fn main() {
    let k: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(8);
    let reps: usize = std::env::var("REPS")
        .ok()
        .and_then(|r| r.parse().ok())
        .unwrap_or(7);
    let h = 1.0 / k as f32;
    let mut p: Vec<[Vec3; 4]> = Vec::new();
    for i in 0..k {
        for j in 0..k {
            let (x, y) = (i as f32 * h, j as f32 * h);
            // Floor, facing up; ceiling, facing down.
            p.push([
                Vec3::new(x, y, 0.0),
                Vec3::new(x + h, y, 0.0),
                Vec3::new(x + h, y + h, 0.0),
                Vec3::new(x, y + h, 0.0),
            ]);
            p.push([
                Vec3::new(x, y, 1.0),
                Vec3::new(x, y + h, 1.0),
                Vec3::new(x + h, y + h, 1.0),
                Vec3::new(x + h, y, 1.0),
            ]);
        }
    }
    let n = p.len();
    let pairs = (k * k * k * k) as f64;
    let mut m = vec![0.0_f32; n * n];
    let mut first = None;
    println!("{k}x{k} floor to {k}x{k} ceiling: {pairs} separated pairs");
    println!("| relative | ns per pair | kernel evaluations per pair |");
    println!("|---|---|---|");
    let mut last = 0.0;
    // One tolerance where given (for profiling), else the five.
    let only: Option<f32> = std::env::args().nth(2).and_then(|s| s.parse().ok());
    let all = [1e-2_f32, 1e-3, 1e-4, 1e-5, 1e-6];
    for relative in all.into_iter().filter(|&r| only.is_none_or(|o| o == r)) {
        let tol = Tolerance {
            relative,
            ..Tolerance::DEFAULT
        };
        let mut best = f64::INFINITY;
        let mut kernels = 0;
        for _ in 0..reps {
            let t = cpu_seconds();
            let s = view_factor_rows(&p, 0..n, &mut m, &tol, |_, _| 1.0).unwrap();
            best = best.min(cpu_seconds() - t);
            kernels = s.kernel_evaluations;
            assert_eq!(s.evaluations, 0, "a pair left the separated-pair rule");
        }
        let ns = best * 1e9 / pairs;
        first.get_or_insert(ns);
        last = ns;
        println!("| {relative:e} | {ns:.0} | {:.0} |", kernels as f64 / pairs);
    }
    if let Some(f) = first {
        println!("cost at 1e-6 / cost at 1e-2: {:.1}x", last / f);
    }
}
