//! The cost of `polygon_to_polygon` in units of one `point_to_polygon` call
//! on a quad (a unit square one unit above the receiver, wholly in front),
//! measured in the same run.
//!
//! ```text
//! cargo run --release --example surfaces_cost            wall-clock ratios (noisy)
//! cargo run --release --example surfaces_cost count C N  N calls of case C, for callgrind
//! bash examples/surfaces_cost.sh                         exact instruction ratios (callgrind)
//! ```
//!
//! Cases: `quad` (the unit), `d1` (parallel unit squares at distance 1),
//! `touching` (perpendicular unit squares sharing an edge), `d0.1` (close
//! parallel plates), `d10`, `strip` (perpendicular, receiver 2 × 1, source
//! 0.25 high), `disks` (coaxial unit disks as 64-gons at distance 1).

use std::hint::black_box;
use std::time::Instant;

use formfactor::{Tolerance, Vec3, point_to_polygon, polygon_to_polygon_with};

const fn v(x: f32, y: f32, z: f32) -> Vec3 {
    Vec3::new(x, y, z)
}

fn square(h: f32, down: bool) -> Vec<Vec3> {
    let mut p = vec![
        v(0.0, 0.0, h),
        v(1.0, 0.0, h),
        v(1.0, 1.0, h),
        v(0.0, 1.0, h),
    ];
    if down {
        p.reverse();
    }
    p
}

fn ngon(n: usize, h: f32, down: bool) -> Vec<Vec3> {
    let mut p: Vec<Vec3> = (0..n)
        .map(|i| {
            let a = 2.0 * std::f64::consts::PI * i as f64 / n as f64;
            v(a.cos() as f32, a.sin() as f32, h)
        })
        .collect();
    if down {
        p.reverse();
    }
    p
}

/// The pair of each case: receiver, source.
fn case(name: &str) -> Option<(Vec<Vec3>, Vec<Vec3>)> {
    let floor = square(0.0, false);
    Some(match name {
        "d1" => (floor, square(1.0, true)),
        "d0.1" => (floor, square(0.1, true)),
        "d10" => (floor, square(10.0, true)),
        "touching" => (
            floor,
            vec![
                v(0.0, 0.0, 0.0),
                v(0.0, 0.0, 1.0),
                v(1.0, 0.0, 1.0),
                v(1.0, 0.0, 0.0),
            ],
        ),
        "strip" => (
            vec![
                v(0.0, 0.0, 0.0),
                v(2.0, 0.0, 0.0),
                v(2.0, 1.0, 0.0),
                v(0.0, 1.0, 0.0),
            ],
            vec![
                v(0.0, 0.0, 0.0),
                v(0.0, 0.0, 0.25),
                v(2.0, 0.0, 0.25),
                v(2.0, 0.0, 0.0),
            ],
        ),
        "disks" => (ngon(64, 0.0, false), ngon(64, 1.0, true)),
        _ => return None,
    })
}

const QUAD: [Vec3; 4] = [
    v(-0.5, -0.5, 1.0),
    v(-0.5, 0.5, 1.0),
    v(0.5, 0.5, 1.0),
    v(0.5, -0.5, 1.0),
];

fn quad_call() -> f32 {
    point_to_polygon(black_box(Vec3::ZERO), black_box(Vec3::Z), black_box(&QUAD)).unwrap_or(-1.0)
}

fn pair_call(r: &[Vec3], s: &[Vec3]) -> (f32, u32) {
    let e = polygon_to_polygon_with(black_box(r), black_box(s), &Tolerance::DEFAULT)
        .expect("valid pair");
    (e.value, e.evaluations)
}

const CASES: [&str; 6] = ["d1", "touching", "d0.1", "d10", "strip", "disks"];

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if let [_, mode, name, n] = args.as_slice() {
        assert_eq!(mode, "count", "usage: surfaces_cost [count CASE N]");
        let n: u32 = n.parse().expect("N");
        let mut acc = 0.0_f32;
        if name == "quad" {
            for _ in 0..n {
                acc += quad_call();
            }
        } else {
            let (r, s) = case(name).expect("unknown case");
            for _ in 0..n {
                acc += pair_call(&r, &s).0;
            }
        }
        println!("{acc}");
        return;
    }
    // Wall-clock: the quad's time per call, then each case's.
    let reps = 200_000;
    let t0 = Instant::now();
    let mut acc = 0.0_f32;
    for _ in 0..reps {
        acc += quad_call();
    }
    let quad = t0.elapsed().as_secs_f64() / reps as f64;
    assert!(acc > 0.0);
    println!("one point_to_polygon call on a quad: {:.1} ns", quad * 1e9);
    println!(
        "{:10} {:>12} {:>12} {:>14}",
        "case", "F", "evaluations", "quad calls' worth"
    );
    for name in CASES {
        let (r, s) = case(name).expect("case");
        let t0 = Instant::now();
        let mut k = 0;
        let mut out = (0.0, 0);
        while k < 3 || t0.elapsed().as_secs_f64() < 0.5 {
            out = pair_call(&r, &s);
            k += 1;
        }
        let per = t0.elapsed().as_secs_f64() / k as f64;
        println!(
            "{name:10} {:>12.9} {:>12} {:>14.0}",
            out.0,
            out.1,
            per / quad
        );
    }
}
