//! A Cornell box: a closed room with a red left wall, a green right wall
//! and white others, lit by a light in the ceiling; its view-factor matrix
//! and a radiosity solution per colour channel. The example to run first
//! for surfaces.
//!
//! ```text
//! cargo run --release --example cornell_box [OUTPUT.png]
//! ```
//!
//! A 1 m cube room, every wall cut into 7 × 7 patches (294 patches), the
//! centre patch of the ceiling a diffuse light of exitance 1 in each
//! channel (red, green, blue). The matrix comes from `view_factor_rows`,
//! one row at a time (a progress bar on stderr); the room is convex, so
//! nothing occludes and the visibility hook is `1`. Each row must sum to 1
//! (a closed room: unlike the original box, the front wall is closed too)
//! and each pair must be reciprocal (`A_i F_ij = A_j F_ji`); the example
//! asserts both, then solves `B = E + ρ F B` by Gauss–Seidel for each
//! channel, asserts the balance of energy in each and the colour bleeding
//! (the floor is redder by the red wall than by the green one), and writes
//! the unfolded walls in colour, labelled, with a scale of the radiosity in
//! units of the light's exitance. The picture goes to `OUTPUT.png`, by
//! default `target/cornell_box.png` (`$CARGO_TARGET_DIR` if set);
//! `cargo run --release --example cornell_box docs/cornell_box.png`
//! regenerates the README's.

use std::time::Instant;

use formfactor::{Tolerance, Vec3, matrix_report, view_factor_rows};

/// Patches per wall side.
const K: usize = 7;
/// Pixels per patch in the picture.
const PX: usize = 24;

/// White, red and green reflectances (red, green, blue channels), of the
/// order of the original box's paints.
const WHITE: [f32; 3] = [0.73, 0.73, 0.73];
const RED: [f32; 3] = [0.63, 0.07, 0.05];
const GREEN: [f32; 3] = [0.12, 0.45, 0.09];

/// The walls: a name, a reflectance per channel, and the map from picture
/// coordinates `(s, t)` (`s` to the right, `t` down, both in `[0, 1]`) to
/// the room, so that the unfolded cross lines up at its folds. The cross:
/// ceiling above the back wall, left and right walls beside it, floor
/// below, front wall below the floor.
struct Wall {
    name: &'static str,
    /// Reflectance in red, green and blue.
    reflectance: [f32; 3],
    cell: (usize, usize),
    map: fn(f32, f32) -> Vec3,
}

const WALLS: [Wall; 6] = [
    Wall {
        name: "CEILING",
        reflectance: WHITE,
        cell: (1, 0),
        map: |s, t| Vec3::new(s, t, 1.0),
    },
    Wall {
        name: "LEFT (RED)",
        reflectance: RED,
        cell: (0, 1),
        map: |s, t| Vec3::new(0.0, s, 1.0 - t),
    },
    Wall {
        name: "BACK",
        reflectance: WHITE,
        cell: (1, 1),
        map: |s, t| Vec3::new(s, 1.0, 1.0 - t),
    },
    Wall {
        name: "RIGHT (GREEN)",
        reflectance: GREEN,
        cell: (2, 1),
        map: |s, t| Vec3::new(1.0, 1.0 - s, 1.0 - t),
    },
    Wall {
        name: "FLOOR",
        reflectance: WHITE,
        cell: (1, 2),
        map: |s, t| Vec3::new(s, 1.0 - t, 0.0),
    },
    Wall {
        name: "FRONT (CLOSED)",
        reflectance: WHITE,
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

/// The first command-line argument, or `name` in the target folder
/// (`$CARGO_TARGET_DIR`, else `target/` of this package): the tracked
/// picture in `docs/` changes only when asked for.
fn output_path(name: &str) -> std::path::PathBuf {
    match std::env::args_os().nth(1) {
        Some(p) => p.into(),
        None => std::env::var_os("CARGO_TARGET_DIR")
            .map(std::path::PathBuf::from)
            .unwrap_or_else(|| concat!(env!("CARGO_MANIFEST_DIR"), "/target").into())
            .join(name),
    }
}

/// The channels' names, for the printout.
const CHANNELS: [&str; 3] = ["red", "green", "blue"];

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = output_path("cornell_box.png");
    let patches = patches();
    let n = patches.len();
    let polygons: Vec<&[Vec3]> = patches.iter().map(|p| &p.vertices[..]).collect();
    // The ceiling is wall 0; its patches run row by row.
    let light = K * K / 2;
    println!("{n} patches, light at patch {light} (ceiling centre), exitance 1 per channel");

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
        "row sums in [{:.7}, {:.7}]; reciprocity worst {:.1e} (patches {:?}); {} zero rows",
        report.min_row_sum,
        report.max_row_sum,
        report.max_reciprocity_error,
        report.reciprocity_pair,
        report.zero_rows
    );
    assert!((report.min_row_sum - 1.0).abs() <= 2e-5 && (report.max_row_sum - 1.0).abs() <= 2e-5);
    assert!(report.max_reciprocity_error <= 2e-5);
    assert!(report.is_enclosure(2e-5));

    // Radiosity per channel: B = E + ρ F B, Gauss–Seidel.
    let areas: Vec<f32> = patches.iter().map(|p| area(&p.vertices)).collect();
    let mut e = vec![0.0_f32; n];
    e[light] = 1.0;
    let mut b = vec![[0.0_f32; 3]; n];
    for (ch, name) in CHANNELS.iter().enumerate() {
        let rho: Vec<f32> = patches
            .iter()
            .map(|p| WALLS[p.wall].reflectance[ch])
            .collect();
        let mut x = e.clone();
        let mut sweeps = 0;
        loop {
            let mut change = 0.0_f32;
            for i in 0..n {
                let row = &f[i * n..(i + 1) * n];
                let gathered: f32 = row.iter().zip(&x).map(|(fij, bj)| fij * bj).sum();
                let new = e[i] + rho[i] * gathered;
                change = change.max((new - x[i]).abs());
                x[i] = new;
            }
            sweeps += 1;
            if change < 1e-7 || sweeps >= 500 {
                break;
            }
        }
        // Energy balance: what the light emits is what the walls absorb,
        // Σ A_i E_i = Σ A_i (1 − ρ_i) H_i, with H_i = (B_i − E_i) / ρ_i the
        // light arriving at patch i.
        let emitted: f64 = (0..n).map(|i| (areas[i] * e[i]) as f64).sum();
        let absorbed: f64 = (0..n)
            .map(|i| (areas[i] * (1.0 - rho[i]) * (x[i] - e[i]) / rho[i]) as f64)
            .sum();
        println!(
            "{name:5}: Gauss–Seidel {sweeps} sweeps; emitted {emitted:.6}, absorbed {absorbed:.6} (balance {:.1e})",
            (absorbed - emitted).abs() / emitted
        );
        assert!((absorbed - emitted).abs() <= 1e-4 * emitted);
        for (i, bi) in b.iter_mut().enumerate() {
            bi[ch] = x[i];
        }
    }
    println!("mean radiosity (units of the light's exitance), red / green / blue:");
    for (w, wall) in WALLS.iter().enumerate() {
        let mut sum = [0.0_f32; 3];
        let mut cnt = 0;
        for i in (0..n).filter(|&i| patches[i].wall == w && i != light) {
            for ch in 0..3 {
                sum[ch] += b[i][ch];
            }
            cnt += 1;
        }
        let m = sum.map(|s| s / cnt as f32);
        println!("  {:14} {:.4} / {:.4} / {:.4}", wall.name, m[0], m[1], m[2]);
    }
    // Colour bleeding: the floor's column by the red wall (x = 0) is
    // redder than its column by the green wall (x = 1).
    let floor = 4 * K * K;
    let column = |i: usize| {
        (0..K).fold([0.0_f32; 3], |s, j| {
            let p = b[floor + j * K + i];
            [s[0] + p[0], s[1] + p[1], s[2] + p[2]]
        })
    };
    let (by_red, by_green) = (column(0), column(K - 1));
    println!(
        "floor by the red wall: red / green {:.3}; by the green wall {:.3}",
        by_red[0] / by_red[1],
        by_green[0] / by_green[1]
    );
    assert!(by_red[0] / by_red[1] > 1.1 * (by_green[0] / by_green[1]));

    write_png(&out, &patches, &b, light)?;
    println!("wrote {}", out.display());
    Ok(())
}

/// A 3 × 5 pixel font: digits, capitals, and a few signs (no comma) (rows top to
/// bottom, bit 4 the left column). Lower case is drawn as capitals.
fn glyph(c: char) -> [u8; 5] {
    match c.to_ascii_uppercase() {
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
        'A' => [2, 5, 7, 5, 5],
        'B' => [6, 5, 6, 5, 6],
        'C' => [3, 4, 4, 4, 3],
        'D' => [6, 5, 5, 5, 6],
        'E' => [7, 4, 6, 4, 7],
        'F' => [7, 4, 6, 4, 4],
        'G' => [3, 4, 5, 5, 3],
        'H' => [5, 5, 7, 5, 5],
        'I' => [7, 2, 2, 2, 7],
        'J' => [1, 1, 1, 5, 2],
        'K' => [5, 5, 6, 5, 5],
        'L' => [4, 4, 4, 4, 7],
        'M' => [5, 7, 7, 5, 5],
        'N' => [6, 5, 5, 5, 5],
        'O' => [2, 5, 5, 5, 2],
        'P' => [6, 5, 6, 4, 4],
        'Q' => [2, 5, 5, 6, 3],
        'R' => [6, 5, 6, 5, 5],
        'S' => [3, 4, 2, 1, 6],
        'T' => [7, 2, 2, 2, 2],
        'U' => [5, 5, 5, 5, 7],
        'V' => [5, 5, 5, 5, 2],
        'W' => [5, 5, 7, 7, 5],
        'X' => [5, 5, 2, 5, 5],
        'Y' => [5, 5, 2, 2, 2],
        'Z' => [7, 1, 2, 4, 7],
        '.' => [0, 0, 0, 0, 2],
        ':' => [0, 2, 0, 2, 0],
        '=' => [0, 7, 0, 7, 0],
        '-' => [0, 0, 7, 0, 0],
        '/' => [1, 1, 2, 4, 4],
        '(' => [2, 4, 4, 4, 2],
        ')' => [2, 1, 1, 1, 2],
        _ => [0; 5],
    }
}

const TEXT: [u8; 3] = [240, 240, 240];
const SHADOW: [u8; 3] = [0, 0, 0];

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

    fn glyphs(&mut self, x: usize, y: usize, s: &str, scale: usize, c: [u8; 3]) {
        for (n, ch) in s.chars().enumerate() {
            for (row, bits) in glyph(ch).iter().enumerate() {
                for col in 0..3 {
                    if bits & (4 >> col) != 0 {
                        for dy in 0..scale {
                            for dx in 0..scale {
                                let gx = x + (n * 4 + col) * scale + dx;
                                self.set(gx, y + row * scale + dy, c);
                            }
                        }
                    }
                }
            }
        }
    }

    /// Text at `(x, y)`, each font pixel `scale` pixels, with a dark
    /// outline so that it reads on any colour.
    fn text(&mut self, x: usize, y: usize, s: &str, scale: usize) {
        for (dx, dy) in [(0, 1), (2, 1), (1, 0), (1, 2), (2, 2)] {
            self.glyphs(x + dx, y + dy, s, scale, SHADOW);
        }
        self.glyphs(x + 1, y + 1, s, scale, TEXT);
    }

    /// The width of `s` in pixels at `scale`.
    fn width(s: &str, scale: usize) -> usize {
        (s.chars().count() * 4).saturating_sub(1) * scale + 2
    }
}

/// Display value of a radiosity relative to `top`: clamped, gamma 2.2.
fn display(x: f32, top: f32) -> u8 {
    ((x / top).clamp(0.0, 1.0).powf(1.0 / 2.2) * 255.0).round() as u8
}

/// The unfolded walls in colour, each patch's radiosity interpolated
/// bilinearly between the patch centres of its wall (the light's own
/// exitance left out there and the light drawn as a white square), the
/// wall names, and a scale of the radiosity of a white surface.
fn write_png(
    path: &std::path::Path,
    patches: &[Patch],
    b: &[[f32; 3]],
    light: usize,
) -> Result<(), Box<dyn std::error::Error>> {
    let (margin_top, margin_left) = (44, 12);
    let (grid_w, grid_h) = (3 * K * PX, 4 * K * PX);
    let bar_x = margin_left + grid_w + 40;
    let w = bar_x + 150;
    let h = margin_top + grid_h + 16;
    let mut img = Image {
        w,
        h,
        px: vec![28; w * h * 3],
    };
    // The brightest channel of any patch but the light: the scale's top.
    let top = (0..b.len())
        .filter(|&i| i != light)
        .flat_map(|i| b[i])
        .fold(0.0_f32, f32::max);
    // The light's reflected part only, for the interpolation.
    let value = |i: usize| {
        let mut v = b[i];
        if i == light {
            v = v.map(|c| c - 1.0);
        }
        v
    };
    for (wall_index, _) in WALLS.iter().enumerate() {
        let base = wall_index * K * K;
        let (cx, cy) = (WALLS[wall_index].cell.0 * K, WALLS[wall_index].cell.1 * K);
        for py in 0..K * PX {
            for px in 0..K * PX {
                // Patch-centre coordinates of this pixel, clamped.
                let u = ((px as f32 + 0.5) / PX as f32 - 0.5).clamp(0.0, (K - 1) as f32);
                let v = ((py as f32 + 0.5) / PX as f32 - 0.5).clamp(0.0, (K - 1) as f32);
                let (i0, j0) = ((u as usize).min(K - 2), (v as usize).min(K - 2));
                let (fu, fv) = (u - i0 as f32, v - j0 as f32);
                let at = |i: usize, j: usize| value(base + j * K + i);
                let (a, bb, c, d) = (
                    at(i0, j0),
                    at(i0 + 1, j0),
                    at(i0, j0 + 1),
                    at(i0 + 1, j0 + 1),
                );
                let mut rgb = [0u8; 3];
                for ch in 0..3 {
                    let x = (a[ch] * (1.0 - fu) + bb[ch] * fu) * (1.0 - fv)
                        + (c[ch] * (1.0 - fu) + d[ch] * fu) * fv;
                    rgb[ch] = display(x, top);
                }
                img.set(margin_left + cx * PX + px, margin_top + cy * PX + py, rgb);
            }
        }
    }
    // The light, white, and the walls' outlines.
    let (lx, ly) = patches[light].at;
    for dy in 0..PX {
        for dx in 0..PX {
            img.set(
                margin_left + lx * PX + dx,
                margin_top + ly * PX + dy,
                [255, 255, 255],
            );
        }
    }
    for wall in &WALLS {
        let (x0, y0) = (
            margin_left + wall.cell.0 * K * PX,
            margin_top + wall.cell.1 * K * PX,
        );
        let side = K * PX;
        for t in 0..side {
            for (x, y) in [
                (x0 + t, y0),
                (x0 + t, y0 + side - 1),
                (x0, y0 + t),
                (x0 + side - 1, y0 + t),
            ] {
                img.set(x, y, [90, 90, 90]);
            }
        }
        img.text(x0 + 5, y0 + 5, wall.name, 2);
    }
    img.text(
        margin_left + lx * PX + PX / 2 - Image::width("LIGHT", 2) / 2,
        margin_top + ly * PX + PX + 4,
        "LIGHT",
        2,
    );
    // Title and notes.
    img.text(margin_left, 8, "CORNELL BOX: RADIOSITY OF 294 PATCHES", 3);
    let notes_y = margin_top + 2 * K * PX + 8;
    for (k, line) in [
        "UNFOLDED WALLS",
        "SEEN FROM INSIDE",
        "",
        "LIGHT: CEILING",
        "CENTRE: EXITANCE 1",
        "",
        "REFLECTANCE R/G/B",
        "WHITE .73/.73/.73",
        "RED .63/.07/.05",
        "GREEN .12/.45/.09",
    ]
    .iter()
    .enumerate()
    {
        img.text(margin_left + 4, notes_y + k * 14, line, 2);
    }
    // The scale: a vertical bar from 0 (bottom) to `top`, the colour of a
    // white surface of that radiosity, with labels.
    let (bar_top, bar_bottom) = (margin_top + 40, margin_top + grid_h - 40);
    img.text(bar_x - 6, margin_top + 2, "RADIOSITY B", 2);
    img.text(bar_x - 6, margin_top + 18, "(LIGHT = 1)", 2);
    for y in bar_top..=bar_bottom {
        let x = (bar_bottom - y) as f32 / (bar_bottom - bar_top) as f32 * top;
        let g = display(x, top);
        for dx in 0..24 {
            img.set(bar_x + dx, y, [g, g, g]);
        }
    }
    for k in 0..=5 {
        let v = top * k as f32 / 5.0;
        let y = bar_bottom - (bar_bottom - bar_top) * k / 5;
        for dx in 24..32 {
            img.set(bar_x + dx, y, TEXT);
        }
        img.text(bar_x + 36, y.saturating_sub(6), &format!("{v:.3}"), 2);
    }
    if let Some(dir) = path.parent() {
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
