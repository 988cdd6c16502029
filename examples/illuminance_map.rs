//! The work-plane illuminance of a 6 m × 4 m office (ceiling 2.6 m, work
//! plane 0.75 m) lit by four 0.6 m square ceiling panels and a round downlight, over a 480 × 320 grid, with
//! `point_to_polygon_many`; written as a false-colour PNG with a colour
//! scale and lux contours.
//!
//! ```text
//! cargo run --release --example illuminance_map [OUTPUT.png]
//! ```
//!
//! The picture goes to `OUTPUT.png`, by default
//! `target/illuminance_map.png` (`$CARGO_TARGET_DIR` if set);
//! `cargo run --release --example illuminance_map docs/illuminance_map.png`
//! regenerates the README's. It prints the
//! time per receiver and source for the batch function and for a loop of
//! `point_to_polygon`, and ends with assertions (the batch agrees with the
//! scalar function everywhere, and with the closed form under a panel).
//!
//! The downlight, a disk of radius 0.1 m, is taken as a regular 16-gon of
//! the same area (directly under it the form factor is then within 0.01 %
//! of the disk's closed form `R² / (h² + R²)`, checked at the end).

use core::f32::consts::PI;
use std::time::Instant;

use formfactor::{Vec3, point_to_polygon, point_to_polygon_many};

/// Room size, ceiling and work-plane heights, m.
const ROOM: (f32, f32) = (6.0, 4.0);
const CEILING: f32 = 2.6;
const DESK: f32 = 0.75;
/// Grid of receivers.
const NX: usize = 480;
const NY: usize = 320;
/// Luminance of the panels and of the downlight, cd/m².
const PANEL_L: f32 = 2500.0;
const DOWNLIGHT_L: f32 = 60_000.0;
/// Contour levels, lux.
const LEVELS: [f32; 10] = [
    150.0, 200.0, 250.0, 300.0, 350.0, 400.0, 500.0, 600.0, 700.0, 800.0,
];

/// A ceiling panel of side `s` centred at `(x, y)`, emitting downwards
/// (counter-clockwise seen from below).
fn panel(x: f32, y: f32, s: f32) -> Vec<Vec3> {
    let h = 0.5 * s;
    vec![
        Vec3::new(x - h, y - h, CEILING),
        Vec3::new(x - h, y + h, CEILING),
        Vec3::new(x + h, y + h, CEILING),
        Vec3::new(x + h, y - h, CEILING),
    ]
}

/// A downlight of radius `r` at `(x, y)`: the regular `k`-gon of the
/// disk's area, emitting downwards.
fn downlight(x: f32, y: f32, r: f32, k: usize) -> Vec<Vec3> {
    let step = 2.0 * std::f64::consts::PI / k as f64;
    // Equal area: k/2 R² sin(2π/k) = π r².
    let big = (r as f64) * (std::f64::consts::PI / (0.5 * k as f64 * step.sin())).sqrt();
    (0..k)
        .map(|i| {
            let a = -(i as f64) * step;
            Vec3::new(
                x + (big * a.cos()) as f32,
                y + (big * a.sin()) as f32,
                CEILING,
            )
        })
        .collect()
}

/// The closed form for a receiver under the corner of a parallel
/// rectangle `a × b` at height `c` (f64, independent of the crate).
fn corner_rectangle(a: f64, b: f64, c: f64) -> f64 {
    let (x, y) = (a / c, b / c);
    let (sx, sy) = ((1.0 + x * x).sqrt(), (1.0 + y * y).sqrt());
    (x / sx * (y / sx).atan() + y / sy * (x / sy).atan()) / (2.0 * std::f64::consts::PI)
}

/// A false-colour scale: dark blue, blue, cyan, green, yellow, red, white.
fn colour(t: f32) -> [u8; 3] {
    const STOPS: [[f32; 3]; 7] = [
        [0.05, 0.03, 0.25],
        [0.10, 0.25, 0.75],
        [0.05, 0.65, 0.85],
        [0.20, 0.75, 0.30],
        [0.95, 0.85, 0.15],
        [0.90, 0.25, 0.10],
        [1.00, 0.95, 0.90],
    ];
    let x = t.clamp(0.0, 1.0) * (STOPS.len() - 1) as f32;
    let i = (x as usize).min(STOPS.len() - 2);
    let f = x - i as f32;
    let mut c = [0u8; 3];
    for k in 0..3 {
        let v = STOPS[i][k] * (1.0 - f) + STOPS[i + 1][k] * f;
        c[k] = (255.0 * v).round() as u8;
    }
    c
}

/// 3 × 5 pixel digits, for the scale's labels.
const DIGITS: [[u8; 5]; 10] = [
    [7, 5, 5, 5, 7],
    [2, 6, 2, 2, 7],
    [7, 1, 7, 4, 7],
    [7, 1, 7, 1, 7],
    [5, 5, 7, 1, 1],
    [7, 4, 7, 1, 7],
    [7, 4, 7, 5, 7],
    [7, 1, 1, 1, 1],
    [7, 5, 7, 5, 7],
    [7, 5, 7, 1, 7],
];

struct Image {
    w: usize,
    h: usize,
    rgb: Vec<u8>,
}

impl Image {
    fn set(&mut self, x: usize, y: usize, c: [u8; 3]) {
        if x < self.w && y < self.h {
            let i = 3 * (y * self.w + x);
            self.rgb[i..i + 3].copy_from_slice(&c);
        }
    }

    /// A number at `(x, y)`, each font pixel `scale` pixels wide.
    fn number(&mut self, x: usize, y: usize, value: u32, scale: usize) {
        for (k, ch) in value.to_string().bytes().enumerate() {
            let glyph = DIGITS[(ch - b'0') as usize];
            for (row, bits) in glyph.iter().enumerate() {
                for col in 0..3 {
                    if bits >> (2 - col) & 1 == 1 {
                        for dy in 0..scale {
                            for dx in 0..scale {
                                let px = x + (4 * k + col) * scale + dx;
                                self.set(px, y + row * scale + dy, [0, 0, 0]);
                            }
                        }
                    }
                }
            }
        }
    }
}

impl Image {
    /// "lx", the scale's unit, at `(x, y)` (3 × 5 pixel capitals).
    fn lux_unit(&mut self, x: usize, y: usize, scale: usize) {
        const L: [u8; 5] = [4, 4, 4, 4, 7];
        const X: [u8; 5] = [5, 5, 2, 5, 5];
        for (k, glyph) in [L, X].iter().enumerate() {
            for (row, bits) in glyph.iter().enumerate() {
                for col in 0..3 {
                    if bits >> (2 - col) & 1 == 1 {
                        for dy in 0..scale {
                            for dx in 0..scale {
                                let px = x + (4 * k + col) * scale + dx;
                                self.set(px, y + row * scale + dy, [0, 0, 0]);
                            }
                        }
                    }
                }
            }
        }
    }
}

fn main() {
    let sources: Vec<(Vec<Vec3>, f32)> = vec![
        (panel(1.5, 1.0, 0.6), PANEL_L),
        (panel(4.5, 1.0, 0.6), PANEL_L),
        (panel(1.5, 3.0, 0.6), PANEL_L),
        (panel(4.5, 3.0, 0.6), PANEL_L),
        (downlight(3.0, 2.0, 0.1, 16), DOWNLIGHT_L),
    ];
    let receivers: Vec<Vec3> = (0..NX * NY)
        .map(|i| {
            let (x, y) = ((i % NX) as f32 + 0.5, (i / NX) as f32 + 0.5);
            Vec3::new(ROOM.0 * x / NX as f32, ROOM.1 * y / NY as f32, DESK)
        })
        .collect();

    // The batch: one call per source, the work-plane normal shared.
    let mut lux = vec![0.0_f32; receivers.len()];
    let mut f = vec![0.0_f32; receivers.len()];
    let start = Instant::now();
    for (v, l) in &sources {
        point_to_polygon_many(&receivers, &[Vec3::Z], v, &mut f).expect("valid scene");
        for (e, &f) in lux.iter_mut().zip(&f) {
            *e += PI * l * f;
        }
    }
    let batch = start.elapsed().as_secs_f64();

    // The same with the scalar function, for the time and the comparison.
    let start = Instant::now();
    let mut scalar_lux = vec![0.0_f32; receivers.len()];
    let mut worst = 0.0_f32;
    for (v, l) in &sources {
        point_to_polygon_many(&receivers, &[Vec3::Z], v, &mut f).expect("valid scene");
        for ((e, &p), &fb) in scalar_lux.iter_mut().zip(&receivers).zip(&f) {
            let fs = point_to_polygon(p, Vec3::Z, v).expect("valid scene");
            *e += PI * l * fs;
            worst = worst.max((fb - fs).abs() / fs.max(1e-30));
        }
    }
    let scalar = start.elapsed().as_secs_f64() - batch;
    let pairs = (receivers.len() * sources.len()) as f64;
    println!(
        "{} receivers × {} sources: batch {:.1} ns per receiver-source, scalar loop {:.1} ns, \
         speed-up {:.1}×",
        receivers.len(),
        sources.len(),
        1e9 * batch / pairs,
        1e9 * scalar / pairs,
        scalar / batch
    );
    println!("largest relative difference between the batch and the scalar function: {worst:.2e}");

    let (lo, hi) = lux
        .iter()
        .fold((f32::INFINITY, 0.0_f32), |(a, b), &e| (a.min(e), b.max(e)));
    let mean = lux.iter().sum::<f32>() / lux.len() as f32;
    println!("work-plane illuminance: min {lo:.0} lx, mean {mean:.0} lx, max {hi:.0} lx");

    // The picture: the map, contours at LEVELS, and a scale bar.
    let top = 900.0_f32;
    let bar_x = NX + 20;
    let mut img = Image {
        w: NX + 100,
        h: NY,
        rgb: vec![255; (NX + 100) * NY * 3],
    };
    let at = |x: usize, y: usize| lux[(NY - 1 - y) * NX + x];
    for y in 0..NY {
        for x in 0..NX {
            let e = at(x, y);
            let mut c = colour(e / top);
            // A contour where a level lies between this pixel and its
            // right or lower neighbour.
            let cross = |o: f32| LEVELS.iter().any(|&l| (e - l) * (o - l) < 0.0);
            if (x + 1 < NX && cross(at(x + 1, y))) || (y + 1 < NY && cross(at(x, y + 1))) {
                c = [0, 0, 0];
            }
            img.set(x, y, c);
        }
    }
    for y in 0..NY {
        let e = top * (NY - 1 - y) as f32 / (NY - 1) as f32;
        let on_level = LEVELS
            .iter()
            .any(|&l| (e - l).abs() <= 0.5 * top / NY as f32);
        for x in bar_x..bar_x + 16 {
            img.set(x, y, if on_level { [0, 0, 0] } else { colour(e / top) });
        }
    }
    for &l in LEVELS.iter().chain(&[top]) {
        let y = ((1.0 - l / top) * (NY - 1) as f32) as usize;
        img.number(bar_x + 20, y.saturating_sub(5).min(NY - 11), l as u32, 2);
    }
    img.number(bar_x + 20, NY - 11, 0, 2);
    // The unit beside the top label.
    // (The top label is drawn at y = 0.)
    img.lux_unit(bar_x + 52, 1, 2);
    let path = output_path("illuminance_map.png");
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).expect("create the output folder");
    }
    let file = std::fs::File::create(&path).expect("create the PNG");
    let mut enc = png::Encoder::new(std::io::BufWriter::new(file), img.w as u32, img.h as u32);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    enc.set_compression(png::Compression::High);
    enc.write_header()
        .and_then(|mut w| w.write_image_data(&img.rgb))
        .expect("write the PNG");
    println!("wrote {} ({} × {} pixels)", path.display(), img.w, img.h);

    // Checks.
    assert!(lux.iter().all(|e| e.is_finite() && *e >= 0.0));
    assert!(worst < 1e-5, "batch and scalar differ by {worst:e}");
    for (a, b) in lux.iter().zip(&scalar_lux) {
        assert!((a - b).abs() <= 1e-5 * b.max(1.0), "{a} vs {b}");
    }
    // Under the centre of the first panel: four corner rectangles.
    let under = [Vec3::new(1.5, 1.0, DESK)];
    let mut one = [0.0_f32];
    point_to_polygon_many(&under, &[Vec3::Z], &sources[0].0, &mut one).expect("valid");
    let exact = 4.0 * corner_rectangle(0.3, 0.3, (CEILING - DESK) as f64);
    assert!(
        ((one[0] as f64) - exact).abs() <= 2e-6 * exact,
        "{} vs {exact}",
        one[0]
    );
    // Under the downlight: the disk's closed form.
    let under = [Vec3::new(3.0, 2.0, DESK)];
    point_to_polygon_many(&under, &[Vec3::Z], &sources[4].0, &mut one).expect("valid");
    let (r, h) = (0.1_f64, (CEILING - DESK) as f64);
    let disk = r * r / (h * h + r * r);
    println!(
        "under the downlight: 16-gon {:.7e}, disk {disk:.7e}",
        one[0]
    );
    assert!(
        ((one[0] as f64) - disk).abs() <= 1e-4 * disk,
        "{} vs {disk}",
        one[0]
    );
    assert!(hi > 300.0 && hi < 2000.0 && lo > 10.0, "{lo} {hi}");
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
