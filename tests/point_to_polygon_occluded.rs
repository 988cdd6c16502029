//! `point_to_polygon_occluded` against closed forms (coaxial plates) and
//! an independent `f64` reference (trapezoid decomposition of the source
//! plane, itself checked by Monte-Carlo ray tests), on general tilted
//! occluders, sources straddling the tangent plane, baffles sharing a
//! source edge, occluders standing on the receiver's plane, several
//! overlapping shadows and non-convex polygons.
//!
//! `cargo test --release --test point_to_polygon_occluded -- --nocapture`
//! prints the figures that docs/obstruction.md quotes.

mod common;
#[path = "occlusion/reference.rs"]
mod reference;

use common::oracle::howell_corner;
use common::{Rng, V3, frame, v32, v64};
use formfactor::{
    Argument, Error, LocatedError, Vec3, point_to_polygon, point_to_polygon_occluded,
};

const SEED: u64 = 0x0CC1_0DED_2026_1224;

/// Cases per family: fewer in debug builds.
const CASES: usize = if cfg!(debug_assertions) { 12 } else { 400 };

/// `(x, y)` signed corner formula: the factor of `[0, x] × [0, y]` at
/// height `h` (odd in each argument).
fn corner(x: f64, y: f64, h: f64) -> f64 {
    if x == 0.0 || y == 0.0 {
        return 0.0;
    }
    x.signum() * y.signum() * howell_corner(x.abs(), y.abs(), h)
}

/// A point under the parallel rectangle `[x1, x2] × [y1, y2]` at height `h`.
fn rect(x1: f64, x2: f64, y1: f64, y2: f64, h: f64) -> f64 {
    if x2 <= x1 || y2 <= y1 {
        return 0.0;
    }
    corner(x2, y2, h) - corner(x1, y2, h) - corner(x2, y1, h) + corner(x1, y1, h)
}

/// A rectangle at height `z`, emitting downwards (counter-clockwise seen
/// from below).
fn panel(x1: f32, x2: f32, y1: f32, y2: f32, z: f32) -> Vec<Vec3> {
    vec![
        Vec3::new(x1, y1, z),
        Vec3::new(x1, y2, z),
        Vec3::new(x2, y2, z),
        Vec3::new(x2, y1, z),
    ]
}

/// Error statistics against the goals: every case within
/// `2e-6 + 1e-5 F`, 95 % within `2e-7 + 2e-6 F`.
#[derive(Default)]
struct Stats {
    cases: usize,
    tight: usize,
    worst: f64,
    worst_rel: f64,
    failures: Vec<String>,
    /// Cases refused with `Error::ShadowCapacity`.
    refused: usize,
}

impl Stats {
    fn add(&mut self, got: f32, want: f64, ctx: &dyn core::fmt::Debug) {
        self.cases += 1;
        assert!(
            got.is_finite() && (0.0..=1.0).contains(&got),
            "{got} for {ctx:?}"
        );
        let d = (got as f64 - want).abs();
        if d <= 2e-7 + 2e-6 * want {
            self.tight += 1;
        }
        // The error in units of the loose goal.
        let r = d / (2e-6 + 1e-5 * want);
        if r > self.worst_rel {
            self.worst_rel = r;
        }
        self.worst = self.worst.max(d);
        if r > 1.0 && self.failures.len() < 5 {
            self.failures
                .push(format!("got {got:e} want {want:e} for {ctx:?}"));
        }
    }

    fn check(&self, family: &str) {
        let share = self.tight as f64 / self.cases as f64;
        println!(
            "{family}: {} cases ({} more refused: ShadowCapacity), worst |error| {:.2e} ({:.3} of 2e-6 + 1e-5 F), {:.1} % within 2e-7 + 2e-6 F",
            self.cases,
            self.refused,
            self.worst,
            self.worst_rel,
            100.0 * share
        );
        assert!(self.failures.is_empty(), "{family}: {:#?}", self.failures);
        assert!(share >= 0.95, "{family}: only {:.1} % tight", 100.0 * share);
        // The capacity (64 visible pieces) is meant for a handful of
        // overlapping shadows: refusals stay rare.
        assert!(
            self.refused * 20 <= self.cases,
            "{family}: {} refused",
            self.refused
        );
    }
}

fn to32(v: &[V3]) -> Vec<Vec3> {
    v.iter().map(|&x| v32(x)).collect()
}

fn to64(v: &[Vec3]) -> Vec<V3> {
    v.iter().map(|&x| v64(x)).collect()
}

/// The crate against the reference on the same `f32` inputs.
fn compare(stats: &mut Stats, p: Vec3, n: Vec3, src: &[Vec3], occ: &[Vec<Vec3>]) {
    let got = match point_to_polygon_occluded(p, n, src, occ) {
        Ok(f) => f,
        // Out of capacity: a typed error, counted and reported.
        Err(e) if e.error == Error::ShadowCapacity => {
            stats.refused += 1;
            return;
        }
        Err(e) => panic!("{e:?} for {p:?} {n:?} {src:?} {occ:?}"),
    };
    let occ64: Vec<Vec<V3>> = occ.iter().map(|o| to64(o)).collect();
    let want = reference::occluded(v64(p), v64(n), &to64(src), &occ64);
    stats.add(got, want, &(p, n, src, occ));
    // Adding occluders never raises the factor (beyond rounding).
    let open = point_to_polygon(p, n, src).unwrap();
    assert!(got <= open + 1e-6 + 4e-6 * open, "{got} > {open}");
}

#[test]
fn coaxial_plates_match_the_corner_formula() {
    let mut rng = Rng(SEED);
    let mut stats = Stats::default();
    for _ in 0..CASES {
        let h = rng.range(0.5, 3.0);
        let (x1, y1) = (rng.range(-2.0, 0.5), rng.range(-2.0, 0.5));
        let (x2, y2) = (x1 + rng.range(0.2, 2.0), y1 + rng.range(0.2, 2.0));
        let g = h * rng.range(0.1, 0.95);
        let (a1, b1) = (rng.range(-1.0, 0.5) * g, rng.range(-1.0, 0.5) * g);
        let (a2, b2) = (a1 + rng.range(0.05, 1.0) * g, b1 + rng.range(0.05, 1.0) * g);
        let src = panel(x1 as f32, x2 as f32, y1 as f32, y2 as f32, h as f32);
        let mut plate = panel(a1 as f32, a2 as f32, b1 as f32, b2 as f32, g as f32);
        if rng.unit() < 0.5 {
            plate.reverse();
        }
        // From the rounded inputs.
        let (x1, x2, y1, y2, h) = (
            src[0].x as f64,
            src[2].x as f64,
            src[0].y as f64,
            src[2].y as f64,
            src[0].z as f64,
        );
        let s = h / plate[0].z as f64;
        let (mut sa, mut sb) = (plate[0].x as f64 * s, plate[2].x as f64 * s);
        let (mut ta, mut tb) = (plate[0].y as f64 * s, plate[2].y as f64 * s);
        if sa > sb {
            core::mem::swap(&mut sa, &mut sb);
        }
        if ta > tb {
            core::mem::swap(&mut ta, &mut tb);
        }
        let want =
            rect(x1, x2, y1, y2, h) - rect(x1.max(sa), x2.min(sb), y1.max(ta), y2.min(tb), h);
        let got = point_to_polygon_occluded(Vec3::ZERO, Vec3::Z, &src, &[&plate[..]]).unwrap();
        stats.add(got, want, &(&src, &plate));
    }
    stats.check("coaxial plates (closed form)");
}

#[test]
fn the_reference_agrees_with_the_closed_form_and_monte_carlo() {
    // Closed form.
    let src = panel(-0.5, 1.0, -0.7, 0.6, 2.0);
    let plate = panel(-0.1, 0.3, -0.2, 0.2, 1.0);
    let r32 = |x: f64| x as f32 as f64;
    let want = rect(-0.5, 1.0, r32(-0.7), r32(0.6), 2.0)
        - rect(
            r32(-0.1) * 2.0,
            r32(0.3) * 2.0,
            r32(-0.2) * 2.0,
            r32(0.2) * 2.0,
            2.0,
        );
    let r = reference::occluded(
        V3::default(),
        V3::new(0.0, 0.0, 1.0),
        &to64(&src),
        &[to64(&plate)],
    );
    assert!((r - want).abs() < 1e-13, "{r} vs {want}");
    // Monte-Carlo on a tilted, overlapping, straddling case.
    let mut rng = Rng(SEED ^ 7);
    let p = V3::default();
    let n = V3::new(0.3, 0.0, 1.0);
    let src = vec![
        V3::new(-1.0, -1.0, 1.5),
        V3::new(-1.0, 1.0, 1.2),
        V3::new(1.5, 1.0, 0.2),
        V3::new(1.5, -1.0, 0.5),
    ];
    let occ = vec![
        vec![
            V3::new(-0.2, -0.3, 0.6),
            V3::new(0.3, -0.2, 0.7),
            V3::new(0.1, 0.4, 0.5),
        ],
        vec![
            V3::new(0.0, 0.0, 0.5),
            V3::new(0.5, 0.0, 0.4),
            V3::new(0.5, 0.5, 0.3),
            V3::new(0.0, 0.5, 0.4),
        ],
    ];
    let r = reference::occluded(p, n, &src, &occ);
    let samples = if cfg!(debug_assertions) {
        20_000
    } else {
        1_000_000
    };
    let (mc, sd) = reference::monte_carlo(p, n, &src, &occ, samples, &mut rng);
    println!("reference {r:.6}, Monte-Carlo {mc:.6} ± {sd:.1e}");
    assert!((r - mc).abs() < 5.0 * sd + 1e-4, "{r} vs {mc} ± {sd}");
    let got = point_to_polygon_occluded(
        Vec3::ZERO,
        v32(n),
        &to32(&src),
        &occ.iter().map(|o| to32(o)).collect::<Vec<_>>(),
    )
    .unwrap();
    assert!((got as f64 - r).abs() < 1e-5, "{got} vs {r}");
}

/// A random convex polygon of `k` vertices about `centre` in the plane
/// with normal `m`.
fn convex(rng: &mut Rng, centre: V3, m: V3, size: f64, k: usize) -> Vec<V3> {
    common::convex_polygon(rng, centre, m, size, k)
}

/// A random receiver and a source in front of it, facing it.
fn pose(rng: &mut Rng) -> (V3, V3, Vec<V3>) {
    let dir = rng.direction();
    let dist = rng.range(0.8, 3.0);
    let centre = dir.scale(dist);
    let m = dir.scale(-1.0).add(rng.direction().scale(0.5)).unit();
    let m = if m.dot(dir) > -0.2 {
        dir.scale(-1.0)
    } else {
        m
    };
    let k = 3 + (rng.next_u64() % 4) as usize;
    let size = rng.range(0.3, 1.5).min(0.8 * dist);
    let src = convex(rng, centre, m, size, k);
    (V3::default(), dir, src)
}

/// An occluder between `p` and a random point of the source.
fn between(rng: &mut Rng, p: V3, src: &[V3]) -> Vec<V3> {
    let i = (rng.next_u64() % src.len() as u64) as usize;
    let c = src
        .iter()
        .fold(V3::default(), |a, &b| a.add(b))
        .scale(1.0 / src.len() as f64);
    let target = c.add(src[i].sub(c).scale(rng.range(0.0, 1.2)));
    let t = rng.range(0.2, 0.9);
    let centre = p.add(target.sub(p).scale(t));
    let size = rng.range(0.05, 0.5) * t * target.sub(p).norm() * 0.5;
    let k = 3 + (rng.next_u64() % 4) as usize;
    let m = rng.direction();
    let mut o = convex(rng, centre, m, size, k);
    if rng.unit() < 0.5 {
        o.reverse();
    }
    o
}

fn family(
    name: &str,
    seed: u64,
    mut make: impl FnMut(&mut Rng) -> (Vec3, Vec3, Vec<Vec3>, Vec<Vec<Vec3>>),
) {
    let mut rng = Rng(seed);
    let mut stats = Stats::default();
    for _ in 0..CASES {
        let (p, n, src, occ) = make(&mut rng);
        compare(&mut stats, p, n, &src, &occ);
    }
    stats.check(name);
}

#[test]
fn tilted_occluders_match_the_reference() {
    family("tilted occluders", SEED ^ 1, |rng| {
        let (p, dir, src) = pose(rng);
        let n = dir.add(rng.direction().scale(0.4)).unit();
        let occ = vec![to32(&between(rng, p, &src))];
        (v32(p), v32(n), to32(&src), occ)
    });
}

#[test]
fn straddling_sources_match_the_reference() {
    family("sources straddling the tangent plane", SEED ^ 2, |rng| {
        let (p, dir, src) = pose(rng);
        // A normal nearly perpendicular to the source's direction.
        let (u, _) = frame(dir);
        let n = u.add(dir.scale(rng.range(-0.3, 0.3))).unit();
        let k = 1 + (rng.next_u64() % 3) as usize;
        let occ = (0..k).map(|_| to32(&between(rng, p, &src))).collect();
        (v32(p), v32(n), to32(&src), occ)
    });
}

#[test]
fn baffles_sharing_a_source_edge_match_the_reference() {
    family("baffles sharing a source edge", SEED ^ 3, |rng| {
        let (p, dir, src) = pose(rng);
        let n = dir.add(rng.direction().scale(0.3)).unit();
        let i = (rng.next_u64() % src.len() as u64) as usize;
        let (a, b) = (src[i], src[(i + 1) % src.len()]);
        // Towards the receiver's side, tilted.
        let m = area2_unit(&src);
        let out = m.add(rng.direction().scale(0.7)).unit();
        let out = if out.dot(m) < 0.1 { m } else { out };
        let h = rng.range(0.05, 0.6) * b.sub(a).norm();
        let baffle = vec![a, b, b.add(out.scale(h)), a.add(out.scale(h))];
        let mut occ = vec![to32(&baffle)];
        if rng.unit() < 0.5 {
            occ.push(to32(&between(rng, p, &src)));
        }
        (v32(p), v32(n), to32(&src), occ)
    });
}

fn area2_unit(src: &[V3]) -> V3 {
    common::oracle::area2(src).unit()
}

#[test]
fn occluders_standing_on_the_receiver_plane_match_the_reference() {
    family(
        "occluders standing on the receiver's plane",
        SEED ^ 4,
        |rng| {
            let (p, dir, src) = pose(rng);
            let n = dir.add(rng.direction().scale(0.3)).unit();
            let (u, w) = frame(n);
            // A wall whose foot lies in the tangent plane, beside the receiver.
            let ang = rng.range(0.0, core::f64::consts::TAU);
            let d = rng.range(0.05, 0.6);
            let foot = u.scale(d * ang.cos()).add(w.scale(d * ang.sin()));
            let along = u
                .scale(-ang.sin())
                .add(w.scale(ang.cos()))
                .scale(rng.range(0.1, 0.8));
            let up = n
                .add(u.scale(rng.range(-0.5, 0.5)))
                .unit()
                .scale(rng.range(0.2, 1.5));
            let wall = vec![
                foot.sub(along),
                foot.add(along),
                foot.add(along).add(up),
                foot.sub(along).add(up),
            ];
            let mut occ = vec![to32(&wall)];
            if rng.unit() < 0.3 {
                occ.push(to32(&between(rng, p, &src)));
            }
            (v32(p), v32(n), to32(&src), occ)
        },
    );
}

#[test]
fn overlapping_shadows_match_the_reference() {
    family("several overlapping shadows", SEED ^ 5, |rng| {
        let (p, dir, src) = pose(rng);
        let n = dir.add(rng.direction().scale(0.5)).unit();
        let k = 3 + (rng.next_u64() % 4) as usize;
        let occ = (0..k).map(|_| to32(&between(rng, p, &src))).collect();
        (v32(p), v32(n), to32(&src), occ)
    });
}

/// An L-shaped hexagon about `centre` in the plane with normal `m`.
fn ell(rng: &mut Rng, centre: V3, m: V3, size: f64) -> Vec<V3> {
    let (u, w) = frame(m);
    let (a, b) = (size * rng.range(0.5, 1.0), size * rng.range(0.5, 1.0));
    let (c, d) = (a * rng.range(0.2, 0.8), b * rng.range(0.2, 0.8));
    [(0.0, 0.0), (a, 0.0), (a, d), (c, d), (c, b), (0.0, b)]
        .iter()
        .map(|&(x, y)| centre.add(u.scale(x - a / 2.0)).add(w.scale(y - b / 2.0)))
        .collect()
}

#[test]
fn non_convex_polygons_match_the_reference() {
    family("non-convex sources and occluders", SEED ^ 6, |rng| {
        let (p, dir, src) = pose(rng);
        let n = dir.add(rng.direction().scale(0.5)).unit();
        let src = if rng.unit() < 0.5 {
            let c = src
                .iter()
                .fold(V3::default(), |a, &b| a.add(b))
                .scale(1.0 / src.len() as f64);
            ell(rng, c, area2_unit(&src), 1.2)
        } else {
            src
        };
        let mut occ = Vec::new();
        for _ in 0..1 + rng.next_u64() % 2 {
            let o = between(rng, p, &src);
            let c = o
                .iter()
                .fold(V3::default(), |a, &b| a.add(b))
                .scale(1.0 / o.len() as f64);
            let size = o[0].sub(c).norm() * 1.5;
            let m = rng.direction();
            occ.push(to32(&ell(rng, c, m, size)));
        }
        (v32(p), v32(n), to32(&src), occ)
    });
}

#[test]
fn out_of_view_occluders_change_nothing_bit_for_bit() {
    let mut rng = Rng(SEED ^ 8);
    let mut cases = 0;
    for _ in 0..CASES * 5 {
        let (p, dir, src) = pose(&mut rng);
        let n = dir.add(rng.direction().scale(0.5)).unit();
        let (p32, n32, s32) = (v32(p), v32(n), to32(&src));
        let open = point_to_polygon(p32, n32, &s32).unwrap();
        // Behind the receiver, beyond the source, and beside the view.
        let c = src
            .iter()
            .fold(V3::default(), |a, &b| a.add(b))
            .scale(1.0 / src.len() as f64);
        let (m1, m2, m3) = (rng.direction(), rng.direction(), rng.direction());
        let behind = convex(&mut rng, p.sub(c.scale(0.5)), m1, 0.3, 4);
        let beyond = convex(&mut rng, c.scale(1.8), m2, 0.3, 4);
        let (u, _) = frame(c.unit());
        let side = convex(
            &mut rng,
            c.scale(0.5).add(u.scale(3.0 * c.norm())),
            m3,
            0.2,
            3,
        );
        for o in [behind, beyond, side] {
            let o32 = to32(&o);
            // Only if the reference agrees that it is out of view.
            let r0 = reference::occluded(v64(p32), v64(n32), &to64(&s32), &[]);
            let r1 = reference::occluded(v64(p32), v64(n32), &to64(&s32), &[to64(&o32)]);
            if r0 != r1 {
                continue;
            }
            cases += 1;
            let got = point_to_polygon_occluded(p32, n32, &s32, &[&o32[..]]).unwrap();
            assert_eq!(got.to_bits(), open.to_bits(), "{o32:?}");
        }
    }
    println!("{cases} out-of-view occluders: bit-identical");
    assert!(cases > CASES * 10);
}

#[test]
fn a_fully_covered_source_is_exactly_zero() {
    let src = panel(-0.5, 0.5, -0.5, 0.5, 2.0);
    let plate = panel(-0.4, 0.4, -0.3, 0.3, 1.0);
    assert_eq!(
        point_to_polygon_occluded(Vec3::ZERO, Vec3::Z, &src, &[&plate[..]]).unwrap(),
        0.0
    );
    // Covered by two overlapping plates together.
    let a = panel(-0.4, 0.1, -0.3, 0.3, 1.0);
    let b = panel(-0.1, 0.4, -0.3, 0.3, 1.2);
    let f = point_to_polygon_occluded(Vec3::ZERO, Vec3::Z, &src, &[&a[..], &b[..]]).unwrap();
    assert_eq!(f, 0.0);
    // With no occluders or none in view: point_to_polygon itself.
    let none: [&[Vec3]; 0] = [];
    assert_eq!(
        point_to_polygon_occluded(Vec3::ZERO, Vec3::Z, &src, &none)
            .unwrap()
            .to_bits(),
        point_to_polygon(Vec3::ZERO, Vec3::Z, &src)
            .unwrap()
            .to_bits()
    );
}

#[test]
fn invalid_occluders_are_errors() {
    let src = panel(-0.5, 0.5, -0.5, 0.5, 2.0);
    let two = [Vec3::ZERO, Vec3::X];
    assert_eq!(
        point_to_polygon_occluded(Vec3::ZERO, Vec3::Z, &src, &[&two[..]]),
        Err(occluder(Error::TooFewVertices, 0))
    );
    // A NaN in the box of the view: an error.
    let nan = [
        Vec3::new(0.1, 0.0, 1.0),
        Vec3::new(0.2, f32::NAN, 1.0),
        Vec3::new(0.0, 0.1, 1.0),
    ];
    assert_eq!(
        point_to_polygon_occluded(Vec3::ZERO, Vec3::Z, &src, &[&nan[..]]),
        Err(occluder(Error::NonFinite, 0))
    );
    // In view and collinear.
    let flat = [
        Vec3::new(0.0, 0.0, 1.0),
        Vec3::new(0.1, 0.0, 1.0),
        Vec3::new(0.2, 0.0, 1.0),
    ];
    assert_eq!(
        point_to_polygon_occluded(Vec3::ZERO, Vec3::Z, &src, &[&flat[..]]),
        Err(occluder(Error::ZeroArea, 0))
    );
    // The source's own errors first.
    assert_eq!(
        point_to_polygon_occluded(Vec3::ZERO, Vec3::ZERO, &src, &[&flat[..]]),
        Err(LocatedError {
            error: Error::ZeroNormal,
            argument: Argument::ReceiverNormal,
            index: None
        })
    );
    // Too many pieces: a capacity error, never a wrong number.
    let mut combs: Vec<Vec<Vec3>> = Vec::new();
    for i in 0..30 {
        let x = -0.45 + 0.03 * i as f32;
        combs.push(panel(x, x + 0.01, -0.2, 0.2, 1.0));
        combs.push(panel(-0.2, 0.2, x, x + 0.01, 1.1));
    }
    let e = point_to_polygon_occluded(Vec3::ZERO, Vec3::Z, &src, &combs).unwrap_err();
    assert_eq!(e.error, Error::ShadowCapacity);
    // Named at the occluder being taken when the pieces ran out.
    assert_eq!(e.argument, Argument::Occluders);
    assert!(e.index.is_some_and(|k| k < combs.len()), "{e:?}");
}

/// The error `error` at occluder `k`.
fn occluder(error: Error, k: usize) -> LocatedError {
    LocatedError {
        error,
        argument: Argument::Occluders,
        index: Some(k),
    }
}

#[test]
fn occluders_in_the_source_plane_or_edge_on_block_nothing() {
    let src = panel(-0.5, 0.5, -0.5, 0.5, 2.0);
    let open = point_to_polygon(Vec3::ZERO, Vec3::Z, &src).unwrap();
    // Edge-on: a vertical plate whose plane contains the receiver.
    let edge_on = [
        Vec3::new(0.0, -0.2, 0.5),
        Vec3::new(0.0, 0.2, 0.5),
        Vec3::new(0.0, 0.2, 1.5),
        Vec3::new(0.0, -0.2, 1.5),
    ];
    let f = point_to_polygon_occluded(Vec3::ZERO, Vec3::Z, &src, &[&edge_on[..]]).unwrap();
    assert!((f - open).abs() <= 1e-7, "{f} vs {open}");
}
