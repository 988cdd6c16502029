//! The View3D comparison case: a unit cube, 4 × 4 patches a face (all
//! facing in), with a floating 0.5 × 0.5 plate at mid height (two patches,
//! its top and its bottom): `view_factor_matrix_occluded`, every patch
//! blocking every other pair. Prints the time and how well the rows close
//! and reciprocity holds.
//!
//! `cargo run --release --example occluded_cube`

use std::time::Instant;

use formfactor::{
    Tolerance, Vec3, matrix_report, view_factor_matrix, view_factor_matrix_occluded,
    view_factor_matrix_occluded_with,
};

fn main() {
    let v = Vec3::new;
    let n = 4;
    let mut set: Vec<Vec<Vec3>> = Vec::new();
    // Each face as (origin, u, w): u × w points into the cube.
    let faces = [
        (v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(0.0, 1.0, 0.0)), // floor
        (v(0.0, 0.0, 1.0), v(0.0, 1.0, 0.0), v(1.0, 0.0, 0.0)), // ceiling
        (v(0.0, 0.0, 0.0), v(0.0, 1.0, 0.0), v(0.0, 0.0, 1.0)), // x = 0
        (v(1.0, 0.0, 0.0), v(0.0, 0.0, 1.0), v(0.0, 1.0, 0.0)), // x = 1
        (v(0.0, 0.0, 0.0), v(0.0, 0.0, 1.0), v(1.0, 0.0, 0.0)), // y = 0
        (v(0.0, 1.0, 0.0), v(1.0, 0.0, 0.0), v(0.0, 0.0, 1.0)), // y = 1
    ];
    let h = 1.0 / n as f32;
    for (o, u, w) in faces {
        for i in 0..n {
            for j in 0..n {
                let a = o + u * (i as f32 * h) + w * (j as f32 * h);
                set.push(vec![a, a + u * h, a + u * h + w * h, a + w * h]);
            }
        }
    }
    // The plate: its top faces up, its bottom down.
    let top = vec![
        v(0.25, 0.25, 0.5),
        v(0.75, 0.25, 0.5),
        v(0.75, 0.75, 0.5),
        v(0.25, 0.75, 0.5),
    ];
    let mut bottom = top.clone();
    bottom.reverse();
    set.push(top);
    set.push(bottom);
    let count = set.len();
    let mut m = vec![0.0_f32; count * count];
    let start = Instant::now();
    let summary = view_factor_matrix_occluded(&set, &mut m).expect("valid scene");
    let t = start.elapsed().as_secs_f64();
    let report = matrix_report(&set, &m).expect("valid matrix");
    let mut worst_row = 0.0_f64;
    for i in 0..count {
        let s: f64 = m[i * count..(i + 1) * count]
            .iter()
            .map(|&x| f64::from(x))
            .sum();
        worst_row = worst_row.max((s - 1.0).abs());
    }
    println!("{count} patches: {t:.2} s, {summary:?}");
    let mut u = vec![0.0_f32; count * count];
    let start = Instant::now();
    view_factor_matrix(&set, &mut u).expect("valid scene");
    println!(
        "the same without obstruction (view_factor_matrix): {:.4} s",
        start.elapsed().as_secs_f64()
    );
    println!(
        "worst |row sum - 1| {worst_row:.2e}, worst reciprocity {:.2e}",
        report.max_reciprocity_error
    );
    // Looser tolerances: what the rows keep, and the time.
    for relative in [1e-5_f32, 1e-4] {
        let tolerance = Tolerance::new(relative, 200_000);
        let start = Instant::now();
        let summary =
            view_factor_matrix_occluded_with::<_, Vec<Vec3>>(&set, &[], &mut m, &tolerance)
                .expect("valid scene");
        let t = start.elapsed().as_secs_f64();
        let mut worst_row = 0.0_f64;
        for i in 0..count {
            let s: f64 = m[i * count..(i + 1) * count]
                .iter()
                .map(|&x| f64::from(x))
                .sum();
            worst_row = worst_row.max((s - 1.0).abs());
        }
        println!(
            "relative {relative:e}: {t:.3} s, {} evaluations, worst |row sum - 1| {worst_row:.2e}",
            summary.evaluations
        );
    }
}
