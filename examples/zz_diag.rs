use formfactor::{Tolerance, Vec3, view_factor_rows};
use std::time::Instant;
fn main() {
    let k: usize = std::env::args()
        .nth(1)
        .map(|s| s.parse().unwrap())
        .unwrap_or(8);
    let rel: f32 = std::env::args()
        .nth(2)
        .map(|s| s.parse().unwrap())
        .unwrap_or(1e-4);
    // cube k x k, floor + ceiling + walls
    let mut p: Vec<[Vec3; 4]> = Vec::new();
    let h = 1.0 / k as f32;
    let faces: [([f32; 3], [f32; 3], [f32; 3]); 6] = [
        ([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
        ([0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]),
        ([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]),
        ([0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]),
        ([0.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]),
        ([1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]),
    ];
    for (o, u, v) in faces {
        let pt = |i: usize, j: usize| {
            Vec3::new(
                o[0] + (i as f32 * h) * u[0] + (j as f32 * h) * v[0],
                o[1] + (i as f32 * h) * u[1] + (j as f32 * h) * v[1],
                o[2] + (i as f32 * h) * u[2] + (j as f32 * h) * v[2],
            )
        };
        for i in 0..k {
            for j in 0..k {
                p.push([pt(i, j), pt(i + 1, j), pt(i + 1, j + 1), pt(i, j + 1)]);
            }
        }
    }
    let n = p.len();
    let mut m = vec![0.0f32; n * n];
    let t = Instant::now();
    let s = view_factor_rows(
        &p,
        0..n,
        &mut m,
        &Tolerance {
            relative: rel,
            ..Tolerance::DEFAULT
        },
        |_, _| 1.0,
    )
    .unwrap();
    println!(
        "{n} patches rel {rel}: {:.2} ms {:?}",
        t.elapsed().as_secs_f64() * 1e3,
        s
    );
}
