//! The case families: poses generated in `f64`, then rounded to `f32` for
//! the crate. The reference always uses the rounded `f32` values exactly.

use core::f64::consts::{PI, TAU};
use core::ops::{Add, Mul, Neg, Sub};

use crate::rng::Rng;

/// An `f64` vector for building poses.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct D3(pub f64, pub f64, pub f64);

impl Add for D3 {
    type Output = D3;
    fn add(self, o: D3) -> D3 {
        D3(self.0 + o.0, self.1 + o.1, self.2 + o.2)
    }
}
impl Sub for D3 {
    type Output = D3;
    fn sub(self, o: D3) -> D3 {
        D3(self.0 - o.0, self.1 - o.1, self.2 - o.2)
    }
}
impl Mul<f64> for D3 {
    type Output = D3;
    fn mul(self, s: f64) -> D3 {
        D3(self.0 * s, self.1 * s, self.2 * s)
    }
}
impl Neg for D3 {
    type Output = D3;
    fn neg(self) -> D3 {
        D3(-self.0, -self.1, -self.2)
    }
}

impl D3 {
    fn dot(self, o: D3) -> f64 {
        self.0 * o.0 + self.1 * o.1 + self.2 * o.2
    }
    fn cross(self, o: D3) -> D3 {
        D3(
            self.1 * o.2 - self.2 * o.1,
            self.2 * o.0 - self.0 * o.2,
            self.0 * o.1 - self.1 * o.0,
        )
    }
    fn unit(self) -> D3 {
        self * (1.0 / self.dot(self).sqrt())
    }
    /// Rounded to `f32`.
    pub fn f32(self) -> [f32; 3] {
        [self.0 as f32, self.1 as f32, self.2 as f32]
    }
}

fn sphere(rng: &mut Rng) -> D3 {
    loop {
        let v = D3(rng.normal(), rng.normal(), rng.normal());
        let l = v.dot(v);
        if l > 1e-6 {
            return v * (1.0 / l.sqrt());
        }
    }
}

/// A unit vector with `v · toward > 0`.
fn hemisphere(rng: &mut Rng, toward: D3) -> D3 {
    let v = sphere(rng);
    if v.dot(toward) < 0.0 { -v } else { v }
}

/// A unit vector at angle `acos(cos)` from the unit vector `axis`, at a
/// random azimuth.
fn at_cosine(rng: &mut Rng, axis: D3, cos: f64) -> D3 {
    let (u, _) = frame(rng, axis);
    axis * cos + u * (1.0 - cos * cos).max(0.0).sqrt()
}

fn cube(rng: &mut Rng, half: f64) -> D3 {
    D3(
        rng.range(-half, half),
        rng.range(-half, half),
        rng.range(-half, half),
    )
}

/// Two unit vectors `(u, w)` with `u × w = m`, at a random rotation about `m`.
fn frame(rng: &mut Rng, m: D3) -> (D3, D3) {
    let a = if m.0.abs() < 0.6 {
        D3(1.0, 0.0, 0.0)
    } else {
        D3(0.0, 1.0, 0.0)
    };
    let u0 = a.cross(m).unit();
    let w0 = m.cross(u0);
    let phi = rng.range(0.0, TAU);
    let u = u0 * phi.cos() + w0 * phi.sin();
    (u, m.cross(u))
}

/// A convex polygon: `k` points on an ellipse of semi-axes `1` and `aspect`
/// at stratified angles, counter-clockwise in the plane coordinates.
fn convex_outline(rng: &mut Rng, k: usize) -> Vec<(f64, f64)> {
    let aspect = rng.range(0.3, 1.0);
    let phase = rng.range(0.0, TAU);
    (0..k)
        .map(|i| {
            let a = phase + (i as f64 + rng.range(0.15, 0.85)) * TAU / k as f64;
            (a.cos(), aspect * a.sin())
        })
        .collect()
}

/// A simple non-convex outline: a star-shaped polygon (5–12 vertices), an
/// L (6) or a U (8), counter-clockwise, within the unit disk.
fn nonconvex_outline(rng: &mut Rng) -> Vec<(f64, f64)> {
    match rng.int(0, 3) {
        0 | 1 => {
            let k = rng.int(5, 12);
            let phase = rng.range(0.0, TAU);
            (0..k)
                .map(|i| {
                    let a = phase + (i as f64 + rng.range(0.2, 0.8)) * TAU / k as f64;
                    let r = if i % 2 == 0 {
                        rng.range(0.7, 1.0)
                    } else {
                        rng.range(0.2, 0.6)
                    };
                    (r * a.cos(), r * a.sin())
                })
                .collect()
        }
        2 => {
            let (a, d) = (rng.range(0.6, 1.0), rng.range(0.6, 1.0));
            let (b, c) = (rng.range(0.15, 0.8) * d, rng.range(0.15, 0.8) * a);
            centred(vec![(0.0, 0.0), (a, 0.0), (a, b), (c, b), (c, d), (0.0, d)])
        }
        _ => {
            let (a, d) = (rng.range(0.6, 1.0), rng.range(0.6, 1.0));
            let w = rng.range(0.1, 0.4) * a;
            let b = rng.range(0.1, 0.7) * d;
            centred(vec![
                (0.0, 0.0),
                (a, 0.0),
                (a, d),
                (a - w, d),
                (a - w, b),
                (w, b),
                (w, d),
                (0.0, d),
            ])
        }
    }
}

fn centred(pts: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    let n = pts.len() as f64;
    let (cx, cy) = pts
        .iter()
        .fold((0.0, 0.0), |s, p| (s.0 + p.0 / n, s.1 + p.1 / n));
    pts.iter()
        .map(|p| ((p.0 - cx) * 1.4, (p.1 - cy) * 1.4))
        .collect()
}

/// An outline placed at `center` in the plane with front normal `m`,
/// scaled by `radius`.
fn place(rng: &mut Rng, outline: &[(f64, f64)], center: D3, m: D3, radius: f64) -> Vec<D3> {
    let (u, w) = frame(rng, m);
    outline
        .iter()
        .map(|&(a, b)| center + (u * a + w * b) * radius)
        .collect()
}

/// One input of the crate, in `f32`.
#[derive(Clone, Debug)]
pub enum Case {
    /// `point_to_polygon(p, n, vertices)`.
    Polygon {
        /// Receiving point.
        p: [f32; 3],
        /// Receiver normal.
        n: [f32; 3],
        /// Source vertices.
        v: Vec<[f32; 3]>,
    },
    /// `point_to_disk(p, n, c, m, area)`.
    Disk {
        /// Receiving point.
        p: [f32; 3],
        /// Receiver normal.
        n: [f32; 3],
        /// Disk centre.
        c: [f32; 3],
        /// Disk normal.
        m: [f32; 3],
        /// Disk area.
        area: f32,
    },
    /// `point_to_disk_exact(p, n, c, m, radius)`.
    DiskExact {
        /// Receiving point.
        p: [f32; 3],
        /// Receiver normal.
        n: [f32; 3],
        /// Disk centre.
        c: [f32; 3],
        /// Disk normal.
        m: [f32; 3],
        /// Disk radius.
        radius: f32,
    },
    /// `point_to_point(p, n, q, m)`.
    Kernel {
        /// Receiving point.
        p: [f32; 3],
        /// Receiver normal.
        n: [f32; 3],
        /// Source point.
        q: [f32; 3],
        /// Source normal.
        m: [f32; 3],
    },
}

fn polygon(p: D3, n: D3, v: &[D3]) -> Case {
    Case::Polygon {
        p: p.f32(),
        n: n.f32(),
        v: v.iter().map(|x| x.f32()).collect(),
    }
}

/// The goal that applies to a family.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Goal {
    /// Median ≤ 4 ulp, every case within 64 (ulp + 2⁻²⁴).
    WellConditioned,
    /// Median ≤ 2 ulp, p99.9 ≤ 32 ulp, max ≤ 256 ulp.
    TinyFar,
    /// Median ≤ 4 ulp, every case within 8 · floor + 64 (ulp + 2⁻²⁴).
    Straddling,
    /// Every case within 8 · floor + 64 (ulp + 2⁻²⁴).
    IllConditioned,
    /// Every case within 16 ulp + 2⁻²⁴.
    Formula,
    /// Median ≤ 2 ulp, every case within 8 · floor + 64 (ulp + 2⁻²⁴).
    DiskFront,
    /// Measured only (no NaN, no `Err`, in range, exact zeros).
    Measured,
}

/// The statistics a [`Goal`] is checked on: ulp statistics over a
/// family's measured cases (references that are zero by construction and
/// zero-or-not ties left out), shares over the measured cases.
pub struct Quality {
    /// Median error, ulps.
    pub median: f64,
    /// 99.9th percentile of the error, ulps.
    pub p999: f64,
    /// Largest error, ulps.
    pub max_ulps: f64,
    /// Largest error over its allowance `8 floor + 64 (ulp + 2⁻²⁴)`.
    pub max_ratio: f64,
    /// Share of cases within `64 (ulp + 2⁻²⁴)`.
    pub within_64: f64,
    /// Share of cases within `16 ulp + 2⁻²⁴`.
    pub within_16: f64,
}

impl Goal {
    /// What `q` misses of this goal, one entry per condition; empty when
    /// the goal is met. Robustness (`Err`, NaN, range, exact zeros) is the
    /// caller's, as each program counts it its own way.
    pub fn missed(self, q: &Quality) -> Vec<String> {
        let mut why = Vec::new();
        let median = |why: &mut Vec<String>, goal: f64| {
            if !(q.median <= goal) {
                why.push(format!("median {:.3} ulp > {goal}", q.median));
            }
        };
        let ratio = |why: &mut Vec<String>| {
            if !(q.max_ratio <= 1.0) {
                why.push(format!("allowance ratio {:.3} > 1", q.max_ratio));
            }
        };
        match self {
            Goal::WellConditioned => {
                median(&mut why, 4.0);
                if q.within_64 < 1.0 {
                    why.push(format!(
                        "{:.4} % of cases beyond 64 (ulp + 2^-24)",
                        100.0 * (1.0 - q.within_64)
                    ));
                }
            }
            Goal::TinyFar => {
                median(&mut why, 2.0);
                if !(q.p999 <= 32.0) {
                    why.push(format!("p99.9 {:.1} ulp > 32", q.p999));
                }
                if !(q.max_ulps <= 256.0) {
                    why.push(format!("max {:.1} ulp > 256", q.max_ulps));
                }
            }
            Goal::Straddling => {
                median(&mut why, 4.0);
                ratio(&mut why);
            }
            Goal::IllConditioned => ratio(&mut why),
            Goal::DiskFront => {
                median(&mut why, 2.0);
                ratio(&mut why);
            }
            Goal::Measured => {}
            Goal::Formula => {
                if q.within_16 < 1.0 {
                    why.push(format!(
                        "{:.4} % of cases beyond 16 ulp + 2^-24",
                        100.0 * (1.0 - q.within_16)
                    ));
                }
            }
        }
        why
    }
}

/// A family of cases.
pub struct Family {
    /// Short name, for `--family`.
    pub name: &'static str,
    /// What the family covers.
    pub about: &'static str,
    /// Its goal.
    pub goal: Goal,
    /// Cases in the full report.
    pub full: usize,
    /// Cases in `--short`.
    pub short: usize,
    /// The generator.
    pub make: fn(&mut Rng) -> Case,
}

/// A generic pose in `f64`: receiver in `[-1, 1]³` with a random normal, a
/// convex source of 3–8 vertices at distance 0.5–3 in the receiver's
/// hemisphere, radius 0.2–1 times the distance, its front towards the
/// receiver (some straddle the tangent plane).
fn generic_pose(rng: &mut Rng) -> (D3, D3, Vec<D3>) {
    let p = cube(rng, 1.0);
    let n = sphere(rng);
    let d = rng.range(0.5, 3.0);
    let s = hemisphere(rng, n);
    let c = p + s * d;
    let m = hemisphere(rng, -s);
    let k = rng.int(3, 8);
    let outline = convex_outline(rng, k);
    let radius = d * rng.range(0.2, 1.0);
    let v = place(rng, &outline, c, m, radius);
    (p, n, v)
}

fn generic(rng: &mut Rng) -> Case {
    let (p, n, v) = generic_pose(rng);
    polygon(p, n, &v)
}

fn offset(rng: &mut Rng) -> Case {
    let (p, n, v) = generic_pose(rng);
    let o = sphere(rng) * rng.log_range(1.0, 1e4);
    let v: Vec<D3> = v.iter().map(|&x| x + o).collect();
    polygon(p + o, n, &v)
}

/// A tiny source near the origin (its f32 coordinates resolve its shape),
/// the receiver at distance 0.5–3, the two surfaces' cosines drawn
/// uniformly from `[lo, hi]` (`tiny-far`) or log-uniformly from
/// `[1e-6, 0.2]` for one of them (`tiny-grazing`).
fn tiny(rng: &mut Rng, grazing: bool) -> Case {
    let ratio = rng.log_range(1e-6, 1e-1);
    let d = rng.range(0.5, 3.0);
    let radius = ratio * d;
    let c = cube(rng, radius);
    let s = sphere(rng);
    let p = c - s * d;
    let (mut cr, mut cs) = (rng.range(0.2, 1.0), rng.range(0.2, 1.0));
    if grazing {
        let g = rng.log_range(1e-6, 0.2);
        if rng.range(0.0, 1.0) < 0.5 {
            cr = g
        } else {
            cs = g
        }
    }
    let n = at_cosine(rng, s, cr);
    let m = at_cosine(rng, -s, cs);
    let k = rng.int(3, 8);
    let outline = convex_outline(rng, k);
    let v = place(rng, &outline, c, m, radius);
    polygon(p, n, &v)
}

/// Tiny far sources, both surfaces within 78° of facing each other.
fn tiny_far(rng: &mut Rng) -> Case {
    tiny(rng, false)
}

/// Tiny far sources seen at a grazing angle, or grazing the receiver's
/// horizon: one cosine in 1e-6…0.2.
fn tiny_grazing(rng: &mut Rng) -> Case {
    tiny(rng, true)
}

fn snap(x: f64, q: f64) -> f64 {
    (x / q).round() * q
}

fn snap3(v: D3, q: f64) -> D3 {
    D3(snap(v.0, q), snap(v.1, q), snap(v.2, q))
}

/// An outline placed exactly planar in `f32`: the vertices are
/// `c + a_i U + b_i W` with `c` on a 2⁻¹⁶ grid, `U` and `W` (the in-plane
/// axes, `radius` long, `|radius| ≤ 2`) on a 2⁻¹⁰ grid and `a_i, b_i` on a
/// 2⁻⁶ grid, so every vertex is a multiple of 2⁻¹⁶ below 8 in magnitude,
/// represented exactly, and all lie exactly in the plane through `c`
/// spanned by `U` and `W`. Returns the vertices and that plane's unit normal.
///
/// Receivers closer to a source than its non-planarity would make the form
/// factor depend on which surface spans the contour; exactly planar sources
/// keep the ill-conditioned families well defined.
fn place_planar(
    rng: &mut Rng,
    outline: &[(f64, f64)],
    center: D3,
    m: D3,
    radius: f64,
) -> (Vec<D3>, D3) {
    let (u, w) = frame(rng, m);
    let (cu, cw) = (
        snap3(u * radius, 1.0 / 1024.0),
        snap3(w * radius, 1.0 / 1024.0),
    );
    let c = snap3(center, 1.0 / 65536.0);
    let v: Vec<D3> = outline
        .iter()
        .map(|&(a, b)| c + cu * snap(a, 1.0 / 64.0) + cw * snap(b, 1.0 / 64.0))
        .collect();
    (v, cu.cross(cw).unit())
}

/// An exactly planar convex (3/4) or non-convex (1/4) source of radius
/// 0.5–2 centred in `[-1, 1]³`: centre, unit normal, radius, vertices.
fn source(rng: &mut Rng) -> (D3, D3, f64, Vec<D3>) {
    let c = cube(rng, 1.0);
    let m = sphere(rng);
    let radius = rng.range(0.5, 2.0);
    let outline = if rng.int(0, 3) == 0 {
        nonconvex_outline(rng)
    } else {
        let k = rng.int(3, 8);
        convex_outline(rng, k)
    };
    let (v, m) = place_planar(rng, &outline, c, m, radius);
    (snap3(c, 1.0 / 65536.0), m, radius, v)
}

fn near_plane(rng: &mut Rng) -> Case {
    let (c, m, radius, v) = source(rng);
    let (u, w) = frame(rng, m);
    let h = radius * rng.log_range(1e-7, 1e-1);
    let p = c + u * (radius * rng.range(-1.5, 1.5)) + w * (radius * rng.range(-1.5, 1.5)) + m * h;
    polygon(p, sphere(rng), &v)
}

fn near_edge(rng: &mut Rng) -> Case {
    let (_, m, radius, v) = source(rng);
    let i = rng.int(0, v.len() - 1);
    let (a, b) = (v[i], v[(i + 1) % v.len()]);
    let e = b - a;
    let x = a + e * rng.range(-0.5, 1.5);
    // A direction perpendicular to the edge, on the front side.
    let eu = e.unit();
    let mut dir = sphere(rng);
    dir = (dir - eu * dir.dot(eu)).unit();
    if dir.dot(m) < 0.0 {
        dir = -dir;
    }
    let delta = radius * rng.log_range(1e-7, 1e-1);
    polygon(x + dir * delta, sphere(rng), &v)
}

fn huge_close(rng: &mut Rng) -> Case {
    // An exactly planar source of radius 1 in a plane through the origin,
    // the receiver at distance 10⁻⁶…10⁻¹ from it (so its coordinates, and
    // their rounding, are as small as that distance), the receiver normal
    // tilted 0–85° from the source's.
    let d = rng.log_range(1e-6, 1e-1);
    let k = rng.int(3, 8);
    let outline = convex_outline(rng, k);
    // Off-centre by up to half the radius, within the plane.
    let (a0, b0) = (rng.range(-0.5, 0.5), rng.range(-0.5, 0.5));
    let outline: Vec<(f64, f64)> = outline.iter().map(|&(a, b)| (a + a0, b + b0)).collect();
    let m0 = sphere(rng);
    let (v, m) = place_planar(rng, &outline, D3(0.0, 0.0, 0.0), m0, 1.0);
    let (u, w) = frame(rng, m);
    let p = m * d + (u * rng.range(-1.0, 1.0) + w * rng.range(-1.0, 1.0)) * d;
    let tilt = rng.range(0.0, 85.0_f64.to_radians());
    let az = rng.range(0.0, TAU);
    let n = m * tilt.cos() + (u * az.cos() + w * az.sin()) * tilt.sin();
    polygon(p, n, &v)
}

/// Sources across or just above the receiver's horizon, in four equal
/// kinds: a convex source forced across the tangent plane near the
/// horizon direction (the original family); a thin sliver of a source
/// left above the plane (twice as often: the commonest clipped case in
/// practice); and a source wholly above the plane but within a sliver of
/// it. Triangles, octagons and 3-8 vertices, receivers near and far
/// (distance 0.05-20); clipped slivers 3e-3-0.5 of the source's height
/// range above the plane, unclipped ones 1e-4-0.1 of it above the plane.
/// With these the family's median form factor is about 1e-3 and its
/// floor's median about 0.5 ulp, and the regrouped sum alone has a median
/// of 12 ulp, as the held-out straddling set of 12 000 sources measured
/// (8.2 ulp on a floor of 0.94).
fn straddling(rng: &mut Rng) -> Case {
    loop {
        let p = cube(rng, 1.0);
        let n = sphere(rng);
        let kind = rng.int(0, 3);
        let d = if kind == 0 {
            rng.range(0.5, 3.0)
        } else {
            rng.log_range(0.05, 20.0)
        };
        let (u, _) = frame(rng, n);
        let beta = rng.range(-0.5, 0.5);
        let s = n * beta.sin() + u * beta.cos();
        let c = p + s * d;
        let m = hemisphere(rng, -s);
        let k = match rng.int(0, 2) {
            0 => 3,
            1 => 8,
            _ => rng.int(3, 8),
        };
        let outline = convex_outline(rng, k);
        let radius = d * rng.range(0.3, 1.2);
        let mut v = place(rng, &outline, c, m, radius);
        let h: Vec<f64> = v.iter().map(|&x| n.dot(x - p)).collect();
        let (lo, hi) = h
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                (a.min(x), b.max(x))
            });
        let span = hi - lo;
        // Move the source along the receiver's normal so that the part
        // above the plane is the asked-for sliver.
        let shift = match kind {
            0 => 0.0,
            1 | 2 => -hi + span * rng.log_range(3e-3, 0.5),
            _ => -lo + span * rng.log_range(1e-4, 0.1),
        };
        for x in &mut v {
            *x = *x + n * shift;
        }
        let h: Vec<f64> = v.iter().map(|&x| n.dot(x - p)).collect();
        let above = h.iter().any(|&x| x > 0.0);
        let across = above && h.iter().any(|&x| x < 0.0);
        // The receiver in front of the source's plane (m faces it).
        let front = m.dot(p - v[0]) > 0.0;
        if front && (if kind == 3 { above } else { across }) {
            return polygon(p, n, &v);
        }
    }
}

fn scaled(rng: &mut Rng) -> Case {
    let (p, n, v) = generic_pose(rng);
    let s = 10f64.powf(rng.range(-18.0, 18.0));
    let sn = 10f64.powf(rng.range(-18.0, 18.0));
    let v: Vec<D3> = v.iter().map(|&x| x * s).collect();
    polygon(p * s, n * sn, &v)
}

fn nonconvex(rng: &mut Rng) -> Case {
    let p = cube(rng, 1.0);
    let n = sphere(rng);
    let d = rng.range(0.5, 3.0);
    let s = hemisphere(rng, n);
    let m = hemisphere(rng, -s);
    let outline = nonconvex_outline(rng);
    let radius = d * rng.range(0.2, 1.0);
    let v = place(rng, &outline, p + s * d, m, radius);
    polygon(p, n, &v)
}

/// A direction from the receiver: generic (2/3) or grazing its tangent
/// plane at 10⁻⁶…10⁻¹ rad (1/3).
fn direction(rng: &mut Rng, n: D3) -> D3 {
    if rng.int(0, 2) == 0 {
        let (u, _) = frame(rng, n);
        let g = rng.log_range(1e-6, 1e-1);
        n * g.sin() + u * g.cos()
    } else {
        hemisphere(rng, n)
    }
}

/// A source normal facing `-s`: generic (2/3) or grazing (1/3).
fn facing(rng: &mut Rng, s: D3) -> D3 {
    direction(rng, -s)
}

fn disk(rng: &mut Rng) -> Case {
    let p = cube(rng, 1.0);
    let n = sphere(rng);
    let d = rng.range(0.5, 3.0);
    let s = direction(rng, n);
    let c = p + s * d;
    let m = facing(rng, s);
    let radius = d * rng.log_range(1e-3, 3.0);
    Case::Disk {
        p: p.f32(),
        n: n.f32(),
        c: c.f32(),
        m: m.f32(),
        area: (PI * radius * radius) as f32,
    }
}

/// The `f64` height of the disk's centre over the tangent plane against
/// `R s`: `> 1` wholly in front, `< −1` wholly behind, between straddling.
fn disk_side(p: D3, n: D3, c: D3, m: D3, radius: f64) -> f64 {
    let s = n.cross(m).dot(n.cross(m)).sqrt();
    n.dot(c - p) / (radius * s).max(1e-300)
}

fn exact_case(p: D3, n: D3, c: D3, m: D3, radius: f64) -> Case {
    Case::DiskExact {
        p: p.f32(),
        n: n.f32(),
        c: c.f32(),
        m: m.f32(),
        radius: radius as f32,
    }
}

/// A disk wholly in front of the tangent plane: radius 0.1–10, distance
/// 0.05–100 radii (near field included), any orientation with the front
/// towards the receiver, the receiver at least 0.05 of the distance off
/// the disk's plane, the disk at least 1 % clear of the tangent plane.
fn disk_front(rng: &mut Rng) -> Case {
    loop {
        let p = cube(rng, 1.0);
        let n = sphere(rng);
        let radius = rng.log_range(0.1, 10.0);
        let d = radius * rng.log_range(0.05, 100.0);
        let s = hemisphere(rng, n);
        let c = p + s * d;
        let m = hemisphere(rng, -s);
        let r_off = -m.dot(c - p) / d;
        if r_off > 0.05 && disk_side(p, n, c, m, radius) > 1.01 {
            return exact_case(p, n, c, m, radius);
        }
    }
}

/// Wholly in front but grazing: the receiver 1e-6–1e-2 of the distance off
/// the disk's plane, or the disk within 1e-6–1e-2 of touching the tangent
/// plane.
fn disk_grazing(rng: &mut Rng) -> Case {
    loop {
        let p = cube(rng, 1.0);
        let n = sphere(rng);
        let radius = rng.log_range(0.1, 10.0);
        let d = radius * rng.log_range(0.05, 100.0);
        let s = hemisphere(rng, n);
        let c = p + s * d;
        let g = rng.log_range(1e-6, 1e-2);
        let m = if rng.int(0, 1) == 0 {
            // The receiver at height g·d over the disk's plane.
            let (u, _) = frame(rng, s);
            (u * (1.0 - g * g).sqrt() - s * g).unit()
        } else {
            hemisphere(rng, -s)
        };
        let side = disk_side(p, n, c, m, radius);
        let r_off = -m.dot(c - p) / d;
        if r_off > 0.0 && side > 1.0 && (r_off < 0.02 || side < 1.0 + g) {
            return exact_case(p, n, c, m, radius);
        }
        if r_off > 0.0 && side > 1.0 && rng.int(0, 3) == 0 {
            // Move the disk to touch the tangent plane within g of R s.
            let sn = n.cross(m).dot(n.cross(m)).sqrt();
            let h = n.dot(c - p);
            let c2 = c + n * (radius * sn * (1.0 + g) - h);
            if -m.dot(c2 - p) > 0.0 {
                return exact_case(p, n, c2, m, radius);
            }
        }
    }
}

/// A disk straddling the tangent plane: the chord at `ξ₀ ∈ (−0.999, 0.999)`
/// of the radius from the centre, the centre at `dist` (in radii) from the
/// receiver, the receiver clearly in front of the disk's plane.
fn disk_straddle(rng: &mut Rng, dist: f64, radius: f64) -> Case {
    loop {
        let p = cube(rng, 1.0);
        let n = sphere(rng);
        let m = sphere(rng);
        let s = n.cross(m).dot(n.cross(m)).sqrt();
        let xi0 = rng.range(-0.999, 0.999);
        let zc = -xi0 * radius * s;
        let d = dist * radius;
        let (u, w) = frame(rng, n);
        let phi = rng.range(0.0, TAU);
        let l = (d * d - zc * zc).max(0.0).sqrt();
        let c = p + (u * phi.cos() + w * phi.sin()) * l + n * zc;
        if -m.dot(c - p) > 0.02 * d && s > 0.02 {
            return exact_case(p, n, c, m, radius);
        }
    }
}

/// Straddling, near: the centre 0.05–1 radius away.
fn disk_near(rng: &mut Rng) -> Case {
    let radius = rng.log_range(0.1, 10.0);
    let dist = rng.log_range(0.05, 1.0);
    disk_straddle(rng, dist, radius)
}

/// Straddling, far: the centre 1–100 radii away.
fn disk_far(rng: &mut Rng) -> Case {
    let radius = rng.log_range(0.1, 10.0);
    let dist = rng.log_range(1.0, 100.0);
    disk_straddle(rng, dist, radius)
}

/// Straddling, tiny: radius 1e-6–1e-2 of a distance 0.5–3.
fn disk_tiny(rng: &mut Rng) -> Case {
    let ratio = rng.log_range(1e-6, 1e-2);
    let d = rng.range(0.5, 3.0);
    disk_straddle(rng, 1.0 / ratio, d * ratio)
}

/// Dark: the receiver behind the disk's plane (half), or the disk wholly
/// behind the tangent plane (half), some of them within 1e-6 of the edge.
fn disk_dark(rng: &mut Rng) -> Case {
    loop {
        let p = cube(rng, 1.0);
        let n = sphere(rng);
        let radius = rng.log_range(0.01, 10.0);
        let d = radius * rng.log_range(0.05, 100.0);
        let c = p + sphere(rng) * d;
        let m = sphere(rng);
        let behind = -m.dot(c - p) <= 0.0;
        let side = disk_side(p, n, c, m, radius);
        if behind || side < -1.0 {
            return exact_case(p, n, c, m, radius);
        }
    }
}

fn kernel(rng: &mut Rng) -> Case {
    let p = cube(rng, 1.0);
    let n = sphere(rng);
    let d = rng.log_range(1e-2, 1e2);
    let s = direction(rng, n);
    let m = facing(rng, s);
    Case::Kernel {
        p: p.f32(),
        n: n.f32(),
        q: (p + s * d).f32(),
        m: m.f32(),
    }
}

/// Every family, in report order.
pub const FAMILIES: &[Family] = &[
    Family {
        name: "generic",
        about: "generic poses, convex 3-8 vertices",
        goal: Goal::WellConditioned,
        full: 50_000,
        short: 10_000,
        make: generic,
    },
    Family {
        name: "offset",
        about: "generic poses translated by |o| up to 1e4",
        goal: Goal::WellConditioned,
        full: 50_000,
        short: 10_000,
        make: offset,
    },
    Family {
        name: "straddling",
        about: "across or just above the horizon, slivers, near and far",
        goal: Goal::Straddling,
        full: 50_000,
        short: 10_000,
        make: straddling,
    },
    Family {
        name: "scaled",
        about: "generic poses scaled by 10^(-18..18)",
        goal: Goal::WellConditioned,
        full: 50_000,
        short: 10_000,
        make: scaled,
    },
    Family {
        name: "nonconvex",
        about: "star, L and U sources, 5-12 vertices",
        goal: Goal::WellConditioned,
        full: 50_000,
        short: 10_000,
        make: nonconvex,
    },
    Family {
        name: "tiny-far",
        about: "size/distance 1e-6..1e-1, cosines 0.2..1",
        goal: Goal::TinyFar,
        full: 50_000,
        short: 10_000,
        make: tiny_far,
    },
    Family {
        name: "tiny-grazing",
        about: "size/distance 1e-6..1e-1, one cosine 1e-6..0.2",
        goal: Goal::IllConditioned,
        full: 50_000,
        short: 10_000,
        make: tiny_grazing,
    },
    Family {
        name: "near-plane",
        about: "receiver 1e-7..1e-1 above the source plane",
        goal: Goal::IllConditioned,
        full: 50_000,
        short: 10_000,
        make: near_plane,
    },
    Family {
        name: "near-edge",
        about: "an edge 1e-7..1e-1 from the receiver",
        goal: Goal::IllConditioned,
        full: 50_000,
        short: 10_000,
        make: near_edge,
    },
    Family {
        name: "huge-close",
        about: "size/distance 1e1..1e6, tilted receivers",
        goal: Goal::IllConditioned,
        full: 50_000,
        short: 10_000,
        make: huge_close,
    },
    Family {
        name: "disk",
        about: "point_to_disk, generic and grazing",
        goal: Goal::Formula,
        full: 100_000,
        short: 20_000,
        make: disk,
    },
    Family {
        name: "xdisk-front",
        about: "point_to_disk_exact, wholly in front, 0.05-100 radii",
        goal: Goal::DiskFront,
        full: 50_000,
        short: 5_000,
        make: disk_front,
    },
    Family {
        name: "xdisk-graze",
        about: "point_to_disk_exact, in front, grazing 1e-6..1e-2",
        goal: Goal::Measured,
        full: 20_000,
        short: 2_000,
        make: disk_grazing,
    },
    Family {
        name: "xdisk-near",
        about: "point_to_disk_exact, straddling, 0.05-1 radius away",
        goal: Goal::Straddling,
        full: 20_000,
        short: 2_000,
        make: disk_near,
    },
    Family {
        name: "xdisk-far",
        about: "point_to_disk_exact, straddling, 1-100 radii away",
        goal: Goal::Straddling,
        full: 20_000,
        short: 2_000,
        make: disk_far,
    },
    Family {
        name: "xdisk-tiny",
        about: "point_to_disk_exact, straddling, radius/distance 1e-6..1e-2",
        goal: Goal::Straddling,
        full: 20_000,
        short: 2_000,
        make: disk_tiny,
    },
    Family {
        name: "xdisk-dark",
        about: "point_to_disk_exact, behind or wholly behind",
        goal: Goal::IllConditioned,
        full: 20_000,
        short: 2_000,
        make: disk_dark,
    },
    Family {
        name: "kernel",
        about: "point_to_point, generic and grazing",
        goal: Goal::Formula,
        full: 100_000,
        short: 20_000,
        make: kernel,
    },
];
