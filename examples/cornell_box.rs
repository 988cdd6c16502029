//! A closed room, its view-factor matrix and a radiosity solution: the
//! example to run first for surfaces.
//!
//! ```text
//! cargo run --release --example cornell_box [OUTPUT.png]
//! ```
//!
//! A 1 m cube room, every wall cut into 7 × 7 patches (294 patches), the
//! centre patch of the ceiling a diffuse light. The matrix comes from
//! `view_factor_rows`, one row at a time (a progress bar on stderr); the
//! room is convex, so nothing occludes and the visibility hook is `1`.
//! Each row must sum to 1 (a closed room) and each pair must be
//! reciprocal (`A_i F_ij = A_j F_ji`); the example asserts both, then
//! solves `B = E + ρ F B` by Gauss–Seidel, asserts the balance of energy,
//! and writes the unfolded walls in false colour with a scale
//! (`docs/cornell_box.png` by default).

use std::time::Instant;

use formfactor::{Tolerance, Vec3, matrix_report, view_factor_rows};

/// Patches per wall side.
const K: usize = 7;
/// Pixels per patch in the picture.
const PX: usize = 24;

/// The walls: a name, a reflectance, and the map from picture
/// coordinates `(s, t)` (`s` to the right, `t` down, both in `[0, 1]`) to
/// the room, so that the unfolded cross lines up at its folds. The cross:
/// ceiling above the back wall, left and right walls beside it, floor
/// below, front wall below the floor.
struct Wall {
    name: &'static str,
    reflectance: f32,
    cell: (usize, usize),
    map: fn(f32, f32) -> Vec3,
}

const WALLS: [Wall; 6] = [
    Wall {
        name: "ceiling",
        reflectance: 0.75,
        cell: (1, 0),
        map: |s, t| Vec3::new(s, t, 1.0),
    },
    Wall {
        name: "left (red)",
        reflectance: 0.55,
        cell: (0, 1),
        map: |s, t| Vec3::new(0.0, s, 1.0 - t),
    },
    Wall {
        name: "back",
        reflectance: 0.75,
        cell: (1, 1),
        map: |s, t| Vec3::new(s, 1.0, 1.0 - t),
    },
    Wall {
        name: "right (green)",
        reflectance: 0.45,
        cell: (2, 1),
        map: |s, t| Vec3::new(1.0, 1.0 - s, 1.0 - t),
    },
    Wall {
        name: "floor",
        reflectance: 0.7,
        cell: (1, 2),
        map: |s, t| Vec3::new(s, 1.0 - t, 0.0),
    },
    Wall {
        name: "front",
        reflectance: 0.75,
        cell: (1, 3),
        map: |s, t| Vec3::new(s, 0.0, t),
    },
];

struct Patch {
    vertices: [Vec3; 4],
    wall: usize,
    /// Column and row in the picture's patch grid.
    at: (usize, usize),
}

/// Every wall's patches, each counter-clockwise seen from inside the room.
fn patches() -> Vec<Patch> {
    let centre = Vec3::new(0.5, 0.5, 0.5);
    let mut out = Vec::new();
    for (w, wall) in WALLS.iter().enumerate() {
        for j in 0..K {
            for i in 0..K {
                let (s0, s1) = (i as f32 / K as f32, (i + 1) as f32 / K as f32);
                let (t0, t1) = (j as f32 / K as f32, (j + 1) as f32 / K as f32);
                let m = wall.map;
                let mut vertices = [m(s0, t0), m(s1, t0), m(s1, t1), m(s0, t1)];
                // Face the room's centre.
                let [a, b, c, _] = vertices;
                let mid = (a + c) * 0.5;
                if (b - a).cross(c - a).dot(centre - mid) < 0.0 {
                    vertices.reverse();
                }
                out.push(Patch {
                    vertices,
                    wall: w,
                    at: (wall.cell.0 * K + i, wall.cell.1 * K + j),
                });
            }
        }
    }
    out
}

fn area(p: &[Vec3; 4]) -> f32 {
    let [a, b, c, d] = *p;
    0.5 * ((b - a).cross(c - a) + (c - a).cross(d - a)).length()
}

fn progress(done: usize, total: usize, started: Instant) {
    let width = 40;
    let filled = done * width / total.max(1);
    let secs = started.elapsed().as_secs_f32();
    eprint!(
        "\r  matrix [{}{}] {:3} %  {:5.1} s",
        "#".repeat(filled),
        " ".repeat(width - filled),
        done * 100 / total.max(1),
        secs
    );
    if done == total {
        eprintln!();
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "docs/cornell_box.png".into());
    let patches = patches();
    let n = patches.len();
    let polygons: Vec<&[Vec3]> = patches.iter().map(|p| &p.vertices[..]).collect();
    // The ceiling is wall 0; its patches run row by row.
    let light = K * K / 2;
    println!("{n} patches, light at patch {light} (ceiling centre)");

    // The matrix, one row at a time so that the progress shows.
    let tolerance = Tolerance::new(1e-5, 200_000);
    let mut f = vec![0.0_f32; n * n];
    let started = Instant::now();
    let mut evaluations = 0_u64;
    let mut worst_estimate = 0.0_f32;
    for i in 0..n {
        let s = view_factor_rows(&polygons, i..i + 1, &mut f, &tolerance, |_, _| 1.0)?;
        evaluations += s.evaluations;
        worst_estimate = worst_estimate.max(s.max_relative_error);
        assert_eq!(s.unconverged, 0, "row {i} did not converge");
        if i % 4 == 3 || i + 1 == n {
            progress(i + 1, n, started);
        }
    }
    let secs = started.elapsed().as_secs_f64();
    println!(
        "matrix: {} pairs, {evaluations} point_to_polygon evaluations, {secs:.1} s; largest error estimate {worst_estimate:.1e} of its entry",
        n * n
    );

    // A closed room: every row sums to 1, every pair is reciprocal.
    let report = matrix_report(&polygons, &f)?;
    println!(
        "row sums in [{:.7}, {:.7}]; reciprocity worst {:.1e} (patches {:?})",
        report.min_row_sum,
        report.max_row_sum,
        report.max_reciprocity_error,
        report.reciprocity_pair
    );
    assert!((report.min_row_sum - 1.0).abs() <= 2e-5 && (report.max_row_sum - 1.0).abs() <= 2e-5);
    assert!(report.max_reciprocity_error <= 2e-5);

    // Radiosity: B = E + ρ F B, Gauss–Seidel.
    let rho: Vec<f32> = patches.iter().map(|p| WALLS[p.wall].reflectance).collect();
    let mut e = vec![0.0_f32; n];
    e[light] = 1.0;
    let mut b = e.clone();
    let mut sweeps = 0;
    loop {
        let mut change = 0.0_f32;
        for i in 0..n {
            let row = &f[i * n..(i + 1) * n];
            let gathered: f32 = row.iter().zip(&b).map(|(fij, bj)| fij * bj).sum();
            let new = e[i] + rho[i] * gathered;
            change = change.max((new - b[i]).abs());
            b[i] = new;
        }
        sweeps += 1;
        if change < 1e-7 || sweeps >= 500 {
            break;
        }
    }
    // Energy balance: what the light emits is what the walls absorb,
    // Σ A_i E_i = Σ A_i (1 − ρ_i) H_i, with H_i = (B_i − E_i) / ρ_i the
    // light arriving at patch i.
    let areas: Vec<f32> = patches.iter().map(|p| area(&p.vertices)).collect();
    let emitted: f64 = (0..n).map(|i| (areas[i] * e[i]) as f64).sum();
    let absorbed: f64 = (0..n)
        .map(|i| (areas[i] * (1.0 - rho[i]) * (b[i] - e[i]) / rho[i]) as f64)
        .sum();
    println!(
        "Gauss–Seidel: {sweeps} sweeps; emitted {emitted:.6}, absorbed {absorbed:.6} (balance {:.1e})",
        (absorbed - emitted).abs() / emitted
    );
    assert!((absorbed - emitted).abs() <= 1e-4 * emitted);
    for (w, wall) in WALLS.iter().enumerate() {
        let (sum, cnt) = (0..n)
            .filter(|&i| patches[i].wall == w && i != light)
            .fold((0.0, 0), |(s, c), i| (s + b[i], c + 1));
        println!("  {:14} mean radiosity {:.4}", wall.name, sum / cnt as f32);
    }

    // The picture: the unfolded walls, the light drawn at the top colour.
    let lit = (0..n)
        .filter(|&i| i != light)
        .map(|i| b[i])
        .fold(0.0_f32, f32::max);
    write_png(&out, &patches, &b, lit)?;
    println!("wrote {out}");
    Ok(())
}

/// A perceptual-looking false colour ramp (dark blue, purple, orange,
/// yellow) for `x ∈ [0, 1]`.
fn ramp(x: f32) -> [u8; 3] {
    const STOPS: [[f32; 3]; 5] = [
        [0.05, 0.03, 0.2],
        [0.35, 0.1, 0.55],
        [0.8, 0.25, 0.4],
        [0.98, 0.6, 0.15],
        [0.99, 0.95, 0.6],
    ];
    let x = x.clamp(0.0, 1.0) * (STOPS.len() - 1) as f32;
    let k = (x as usize).min(STOPS.len() - 2);
    let u = x - k as f32;
    let mut c = [0u8; 3];
    for (ch, out) in c.iter_mut().enumerate() {
        let v = STOPS[k][ch] * (1.0 - u) + STOPS[k + 1][ch] * u;
        *out = (v * 255.0).round() as u8;
    }
    c
}

/// 3 × 5 pixel digits, '.', for the scale's labels.
fn glyph(c: char) -> [u8; 5] {
    match c {
        '0' => [7, 5, 5, 5, 7],
        '1' => [2, 6, 2, 2, 7],
        '2' => [7, 1, 7, 4, 7],
        '3' => [7, 1, 7, 1, 7],
        '4' => [5, 5, 7, 1, 1],
        '5' => [7, 4, 7, 1, 7],
        '6' => [7, 4, 7, 5, 7],
        '7' => [7, 1, 1, 1, 1],
        '8' => [7, 5, 7, 5, 7],
        '9' => [7, 5, 7, 1, 7],
        '.' => [0, 0, 0, 0, 2],
        _ => [0; 5],
    }
}

struct Image {
    w: usize,
    h: usize,
    px: Vec<u8>,
}

impl Image {
    fn set(&mut self, x: usize, y: usize, c: [u8; 3]) {
        if x < self.w && y < self.h {
            let k = 3 * (y * self.w + x);
            self.px[k..k + 3].copy_from_slice(&c);
        }
    }
    fn text(&mut self, x: usize, y: usize, s: &str, scale: usize) {
        for (n, ch) in s.chars().enumerate() {
            for (row, bits) in glyph(ch).iter().enumerate() {
                for col in 0..3 {
                    if bits & (4 >> col) != 0 {
                        for dy in 0..scale {
                            for dx in 0..scale {
                                let gx = x + (n * 4 + col) * scale + dx;
                                self.set(gx, y + row * scale + dy, [235, 235, 235]);
                            }
                        }
                    }
                }
            }
        }
    }
}

fn write_png(
    path: &str,
    patches: &[Patch],
    b: &[f32],
    top: f32,
) -> Result<(), Box<dyn std::error::Error>> {
    let (grid_w, grid_h) = (3 * K * PX, 4 * K * PX);
    let bar_x = grid_w + 30;
    let w = bar_x + 110;
    let mut img = Image {
        w,
        h: grid_h,
        px: vec![24; w * grid_h * 3],
    };
    for (p, &bi) in patches.iter().zip(b) {
        let c = ramp(bi / top);
        for dy in 0..PX {
            for dx in 0..PX {
                // A one-pixel seam between patches.
                let edge = dx == 0 || dy == 0;
                let col = if edge {
                    c.map(|v| (v as f32 * 0.85) as u8)
                } else {
                    c
                };
                img.set(p.at.0 * PX + dx, p.at.1 * PX + dy, col);
            }
        }
    }
    // The scale: a vertical bar from 0 (bottom) to `top`, with labels.
    let (bar_top, bar_bottom) = (40, grid_h - 40);
    for y in bar_top..bar_bottom {
        let x = (bar_bottom - y) as f32 / (bar_bottom - bar_top) as f32;
        for dx in 0..24 {
            img.set(bar_x + dx, y, ramp(x));
        }
    }
    for k in 0..=4 {
        let value = top * k as f32 / 4.0;
        let y = bar_bottom - (bar_bottom - bar_top) * k / 4;
        for dx in 24..32 {
            img.set(bar_x + dx, y, [235, 235, 235]);
        }
        img.text(bar_x + 36, y.saturating_sub(7), &format!("{value:.3}"), 3);
    }
    if let Some(dir) = std::path::Path::new(path).parent() {
        std::fs::create_dir_all(dir)?;
    }
    let file = std::io::BufWriter::new(std::fs::File::create(path)?);
    let mut enc = png::Encoder::new(file, img.w as u32, img.h as u32);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    enc.set_compression(png::Compression::High);
    enc.write_header()?.write_image_data(&img.px)?;
    Ok(())
}
