//! `polygon_to_polygon_occluded` against `f64` references built from the
//! corner formula (Howell) for a point under a parallel rectangle,
//! integrated over the receiver by Gauss–Legendre on cells cut at the
//! shadows' breakpoints (where the integrand has its kinks and jumps), so
//! that the reference converges to `f64` precision: coaxial plates with a
//! plate between (kinks), and a wall standing on the receiver (a jump at
//! its foot). The estimate must bound the error.
//!
//! `cargo test --release --test polygon_to_polygon_occluded -- --nocapture`
//! prints the figures.

mod common;

use common::Rng;
use common::oracle::{gauss_legendre, howell_corner};
use formfactor::{Tolerance, Vec3, polygon_to_polygon_occluded_with};

const CASES: usize = if cfg!(debug_assertions) { 1 } else { 60 };

fn corner(x: f64, y: f64, h: f64) -> f64 {
    if x == 0.0 || y == 0.0 {
        return 0.0;
    }
    x.signum() * y.signum() * howell_corner(x.abs(), y.abs(), h)
}

/// A point at the origin under `[x1, x2] × [y1, y2]` at height `h`.
fn rect(x1: f64, x2: f64, y1: f64, y2: f64, h: f64) -> f64 {
    if x2 <= x1 || y2 <= y1 {
        return 0.0;
    }
    corner(x2, y2, h) - corner(x1, y2, h) - corner(x2, y1, h) + corner(x1, y1, h)
}

/// `∫∫ f` over `[x1, x2] × [y1, y2]`, Gauss–Legendre on the cells between
/// the breakpoints.
fn integrate(
    (x1, x2, y1, y2): (f64, f64, f64, f64),
    bx: &[f64],
    by: &[f64],
    f: impl Fn(f64, f64) -> f64,
) -> f64 {
    let gl = gauss_legendre(24);
    let cuts = |lo: f64, hi: f64, b: &[f64]| {
        let mut c: Vec<f64> = b.iter().copied().filter(|&t| t > lo && t < hi).collect();
        c.push(lo);
        c.push(hi);
        c.sort_by(|a, b| a.partial_cmp(b).unwrap());
        c
    };
    let (cx, cy) = (cuts(x1, x2, bx), cuts(y1, y2, by));
    let mut total = 0.0;
    for wx in cx.windows(2) {
        for wy in cy.windows(2) {
            let (dx, dy) = (wx[1] - wx[0], wy[1] - wy[0]);
            for &(u, wu) in &gl {
                for &(v, wv) in &gl {
                    total += wu * wv * dx * dy * f(wx[0] + u * dx, wy[0] + v * dy);
                }
            }
        }
    }
    total
}

fn up(x1: f32, x2: f32, y1: f32, y2: f32, z: f32) -> Vec<Vec3> {
    vec![
        Vec3::new(x1, y1, z),
        Vec3::new(x2, y1, z),
        Vec3::new(x2, y2, z),
        Vec3::new(x1, y2, z),
    ]
}

fn down(x1: f32, x2: f32, y1: f32, y2: f32, z: f32) -> Vec<Vec3> {
    let mut p = up(x1, x2, y1, y2, z);
    p.reverse();
    p
}

struct Stats {
    worst: f64,
    worst_ratio: f64,
    evaluations: u64,
    cases: usize,
    unconverged: usize,
}

impl Stats {
    fn add(&mut self, got: formfactor::Estimate, want: f64, ctx: &dyn core::fmt::Debug) {
        let err = (got.value as f64 - want).abs();
        let rel = err / want;
        self.worst = self.worst.max(rel);
        self.worst_ratio = self.worst_ratio.max(err / got.error as f64);
        self.evaluations += got.evaluations as u64;
        self.cases += 1;
        if !got.converged {
            self.unconverged += 1;
        }
        assert!(
            rel <= 1e-5,
            "relative error {rel:e} ({got:?} vs {want}) for {ctx:?}"
        );
        assert!(
            err <= got.error as f64,
            "estimate {got:?} below the error {err:e} for {ctx:?}"
        );
    }
    fn print(&self, name: &str) {
        println!(
            "{name}: {} cases ({} stopped by the budget), worst relative error {:.2e}, worst error / estimate {:.3}, mean evaluations {}",
            self.cases,
            self.unconverged,
            self.worst,
            self.worst_ratio,
            self.evaluations / self.cases as u64
        );
    }
}

/// A receiver, a source and a plate between them, all parallel, with the
/// reference factor (corner formulas, breakpoints resolved).
fn coaxial_case(rng: &mut Rng) -> (Vec<Vec3>, Vec<Vec3>, Vec<Vec3>, f64) {
    let r32 = |x: f64| x as f32 as f64;
    let h = r32(rng.range(0.5, 2.0));
    let (rx1, ry1) = (r32(rng.range(-1.0, 0.0)), r32(rng.range(-1.0, 0.0)));
    let (rx2, ry2) = (
        r32(rx1 + rng.range(0.3, 1.5)),
        r32(ry1 + rng.range(0.3, 1.5)),
    );
    let (x1, y1) = (r32(rng.range(-1.0, 0.0)), r32(rng.range(-1.0, 0.0)));
    let (x2, y2) = (r32(x1 + rng.range(0.3, 1.5)), r32(y1 + rng.range(0.3, 1.5)));
    let g = r32(h * rng.range(0.2, 0.8));
    let (a1, b1) = (r32(rng.range(-0.8, 0.2)), r32(rng.range(-0.8, 0.2)));
    let (a2, b2) = (r32(a1 + rng.range(0.1, 0.8)), r32(b1 + rng.range(0.1, 0.8)));
    let receiver = up(rx1 as f32, rx2 as f32, ry1 as f32, ry2 as f32, 0.0);
    let source = down(x1 as f32, x2 as f32, y1 as f32, y2 as f32, h as f32);
    let plate = up(a1 as f32, a2 as f32, b1 as f32, b2 as f32, g as f32);
    let k = h / g;
    let point = |px: f64, py: f64| {
        let (sa, sb) = (px + (a1 - px) * k, px + (a2 - px) * k);
        let (ta, tb) = (py + (b1 - py) * k, py + (b2 - py) * k);
        rect(x1 - px, x2 - px, y1 - py, y2 - py, h)
            - rect(
                x1.max(sa) - px,
                x2.min(sb) - px,
                y1.max(ta) - py,
                y2.min(tb) - py,
                h,
            )
    };
    // Where a shadow edge passes a source edge: px + (a − px) k = x.
    let bx: Vec<f64> = [x1, x2]
        .iter()
        .flat_map(|&x| [a1, a2].map(|a| (x - a * k) / (1.0 - k)))
        .collect();
    let by: Vec<f64> = [y1, y2]
        .iter()
        .flat_map(|&y| [b1, b2].map(|b| (y - b * k) / (1.0 - k)))
        .collect();
    let area = (rx2 - rx1) * (ry2 - ry1);
    let want = integrate((rx1, rx2, ry1, ry2), &bx, &by, point) / area;
    (receiver, source, plate, want)
}

/// A receiver, a source parallel to it and a wall standing on the
/// receiver (a jump at its foot), with the reference factor.
fn wall_case(rng: &mut Rng) -> (Vec<Vec3>, Vec<Vec3>, Vec<Vec3>, f64) {
    let r32 = |x: f64| x as f32 as f64;
    let h = r32(rng.range(0.8, 2.0));
    let (rx1, ry1) = (-0.5, r32(rng.range(-1.0, 0.0)));
    let (rx2, ry2) = (0.5, r32(ry1 + rng.range(0.3, 1.5)));
    let (x1, y1) = (r32(rng.range(-1.0, 0.5)), r32(rng.range(-1.0, 0.0)));
    let (x2, y2) = (r32(x1 + rng.range(0.3, 1.5)), r32(y1 + rng.range(0.3, 1.5)));
    // The wall x = c, from the floor to height w, far longer than the
    // pair in y (its ends cast no shadow on the source).
    let c = r32(rng.range(-0.3, 0.3));
    let w = r32(h * rng.range(0.2, 0.8));
    let receiver = up(rx1 as f32, rx2 as f32, ry1 as f32, ry2 as f32, 0.0);
    let source = down(x1 as f32, x2 as f32, y1 as f32, y2 as f32, h as f32);
    let wall = vec![
        Vec3::new(c as f32, -50.0, 0.0),
        Vec3::new(c as f32, 50.0, 0.0),
        Vec3::new(c as f32, 50.0, w as f32),
        Vec3::new(c as f32, -50.0, w as f32),
    ];
    let k = h / w;
    let point = |px: f64, py: f64| {
        let bound = px + (c - px) * k;
        let (lo, hi) = if px < c {
            (x1, x2.min(bound))
        } else {
            (x1.max(bound), x2)
        };
        rect(lo - px, hi - px, y1 - py, y2 - py, h)
    };
    let bx = vec![c, (x1 - c * k) / (1.0 - k), (x2 - c * k) / (1.0 - k)];
    let area = (rx2 - rx1) * (ry2 - ry1);
    let want = integrate((rx1, rx2, ry1, ry2), &bx, &[], point) / area;
    (receiver, source, wall, want)
}

fn stats() -> Stats {
    Stats {
        worst: 0.0,
        worst_ratio: 0.0,
        evaluations: 0,
        cases: 0,
        unconverged: 0,
    }
}

#[test]
fn coaxial_plates_with_a_plate_between() {
    let mut rng = Rng(0x0CC1_2026_0001);
    let mut stats = stats();
    for _ in 0..CASES {
        let (receiver, source, plate, want) = coaxial_case(&mut rng);
        let got = polygon_to_polygon_occluded_with(
            &receiver,
            &source,
            &[&plate[..]],
            &Tolerance::DEFAULT,
        )
        .unwrap();
        stats.add(got, want, &(&receiver, &source, &plate));
    }
    stats.print("coaxial plates with a plate between");
}

#[test]
fn a_wall_standing_on_the_receiver() {
    let mut rng = Rng(0x0CC1_2026_0002);
    let mut stats = stats();
    for _ in 0..CASES {
        let (receiver, source, wall, want) = wall_case(&mut rng);
        let got =
            polygon_to_polygon_occluded_with(&receiver, &source, &[&wall[..]], &Tolerance::DEFAULT)
                .unwrap();
        stats.add(got, want, &(&receiver, &source, &wall));
    }
    stats.print("a wall standing on the receiver (a jump at its foot)");
}

/// The estimate bounds the error at every tolerance from `1e-2` to
/// `1e-5` on the two shadowed families (the shadows' kinks, a wall's
/// foot), not only at the default.
#[test]
fn shadowed_pairs_are_honest_at_every_tolerance() {
    let cases = if cfg!(debug_assertions) { 1 } else { 30 };
    for relative in [1e-2_f32, 1e-3, 1e-4, 1e-5] {
        let tolerance = Tolerance::new(relative, 1_000_000);
        let mut rng = Rng(0x0CC1_2026_0003);
        let (mut worst, mut worst_case) = (0.0_f64, String::new());
        for i in 0..2 * cases {
            let (receiver, source, occluder, want) = if i % 2 == 0 {
                coaxial_case(&mut rng)
            } else {
                wall_case(&mut rng)
            };
            let got =
                polygon_to_polygon_occluded_with(&receiver, &source, &[&occluder[..]], &tolerance)
                    .unwrap();
            let err = (got.value as f64 - want).abs();
            let ratio = err / got.error as f64;
            if ratio > worst {
                worst = ratio;
                worst_case = format!(
                    "{got:?} against {want} for {:?}",
                    (&receiver, &source, &occluder)
                );
            }
            assert!(
                ratio <= 1.0,
                "at {relative:e}: estimate {got:?} below the error {err:e} for {:?}",
                (&receiver, &source, &occluder)
            );
        }
        println!(
            "shadowed pairs at {relative:e}: worst error / estimate {worst:.3} ({worst_case})"
        );
    }
}

/// A receiver wholly in one convex occluder's umbra gives exactly 0 from
/// its vertices alone; one whose corners see a sliver past the occluder
/// goes on to the quadrature and is not 0.
#[test]
fn a_receiver_in_the_umbra_is_exactly_zero() {
    let receiver = up(-0.1, 0.1, -0.1, 0.1, 0.0);
    let source = down(-0.1, 0.1, -0.1, 0.1, 2.0);
    // Every segment from the receiver to the source meets z = 1 within
    // |x|, |y| ≤ 0.1.
    let plate = up(-0.5, 0.5, -0.5, 0.5, 1.0);
    let got =
        polygon_to_polygon_occluded_with(&receiver, &source, &[&plate[..]], &Tolerance::DEFAULT)
            .unwrap();
    assert_eq!((got.value, got.error), (0.0, 0.0), "{got:?}");
    assert!(got.converged && got.evaluations <= 8, "{got:?}");
    // The vertical segment over a corner passes beside this plate.
    let plate = up(-0.099, 0.099, -0.099, 0.099, 1.0);
    let got =
        polygon_to_polygon_occluded_with(&receiver, &source, &[&plate[..]], &Tolerance::DEFAULT)
            .unwrap();
    assert!(got.value > 0.0 && got.evaluations > 8, "{got:?}");
}
