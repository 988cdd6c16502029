//! The independent `f64` oracle for the crate's tests, fuzz targets and
//! firmware vectors.
//!
//! Standalone on purpose: no crate types, no dependencies, so the fuzz
//! package and the firmware vector generator include this same file with
//! `#[path = ".../tests/common/oracle.rs"] mod oracle;` instead of copying
//! it.
//!
//! Two methods for the polygon form factor, independent of each other and
//! of the crate:
//!
//! - [`polygon_quadrature`]: the kernel `cos θr cos θs / (π r²)` integrated
//!   numerically (adaptive Gauss–Legendre on a collapsed square per
//!   triangle) over the part of the polygon in front of the receiver's
//!   tangent plane, after an exact `f64` clip. It knows nothing of contour
//!   integrals, so it catches a wrong sign, a wrong clip or a missing cull.
//! - [`polygon_contour`]: the contour sum in `f64`, `acos`-free, for
//!   precision comparisons where quadrature is too slow.
//!
//! Both are checked against published closed forms in `tests/oracle.rs`.
#![allow(dead_code)]

use core::f64::consts::PI;

/// A vector in `f64`.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct V3 {
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

impl V3 {
    pub const fn new(x: f64, y: f64, z: f64) -> V3 {
        V3 { x, y, z }
    }
    pub fn add(self, o: V3) -> V3 {
        V3::new(self.x + o.x, self.y + o.y, self.z + o.z)
    }
    pub fn sub(self, o: V3) -> V3 {
        V3::new(self.x - o.x, self.y - o.y, self.z - o.z)
    }
    pub fn scale(self, s: f64) -> V3 {
        V3::new(self.x * s, self.y * s, self.z * s)
    }
    pub fn dot(self, o: V3) -> f64 {
        self.x * o.x + self.y * o.y + self.z * o.z
    }
    pub fn cross(self, o: V3) -> V3 {
        V3::new(
            self.y * o.z - self.z * o.y,
            self.z * o.x - self.x * o.z,
            self.x * o.y - self.y * o.x,
        )
    }
    pub fn norm(self) -> f64 {
        self.dot(self).sqrt()
    }
    pub fn unit(self) -> V3 {
        self.scale(1.0 / self.norm())
    }
    /// From `[x, y, z]` in `f32` (exact).
    pub fn from_f32(a: [f32; 3]) -> V3 {
        V3::new(a[0] as f64, a[1] as f64, a[2] as f64)
    }
}

/// Twice the vector area of a polygon (Newell), right-hand rule.
pub fn area2(poly: &[V3]) -> V3 {
    let o = poly[0];
    let mut a = V3::default();
    for i in 1..poly.len().saturating_sub(1) {
        a = a.add(poly[i].sub(o).cross(poly[i + 1].sub(o)));
    }
    a
}

/// Sutherland–Hodgman clip to `n · (v − p) ≥ 0`, in `f64`.
pub fn clip(poly: &[V3], p: V3, n: V3) -> Vec<V3> {
    let mut out = Vec::new();
    let len = poly.len();
    for i in 0..len {
        let a = poly[i];
        let b = poly[(i + 1) % len];
        let ha = n.dot(a.sub(p));
        let hb = n.dot(b.sub(p));
        if ha >= 0.0 {
            out.push(a);
        }
        if (ha >= 0.0) != (hb >= 0.0) {
            let t = ha / (ha - hb);
            out.push(a.add(b.sub(a).scale(t)));
        }
    }
    out
}

/// Whether the receiver at `p` is strictly in front of the one-sided
/// polygon (on the side its right-hand normal points to).
pub fn receiver_in_front(p: V3, poly: &[V3]) -> bool {
    let a = area2(poly);
    let c = poly
        .iter()
        .fold(V3::default(), |s, v| s.add(*v))
        .scale(1.0 / poly.len() as f64);
    a.dot(p.sub(c)) > 0.0
}

/// Gauss–Legendre nodes and weights on [0, 1], by Newton iteration on the
/// Legendre polynomial.
pub fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let mut x = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 0.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=n {
                let k = k as f64;
                let p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
                p0 = p1;
                p1 = p2;
            }
            dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
            let dx = p1 / dp;
            x -= dx;
            if dx.abs() < 1e-16 {
                break;
            }
        }
        let w = 2.0 / ((1.0 - x * x) * dp * dp);
        out.push((0.5 * (x + 1.0), 0.5 * w));
    }
    out
}

/// The raw kernel towards a source point `x` of a planar source with unit
/// normal `m`: (n·(x−p)) (m·(p−x)) / (π |x−p|⁴). Not clamped: the caller
/// integrates over a region where both factors have fixed signs.
pub fn raw_kernel(p: V3, n: V3, x: V3, m: V3) -> f64 {
    let d = x.sub(p);
    let d2 = d.dot(d);
    n.dot(d) * (-m.dot(d)) / (PI * d2 * d2)
}

struct Quad {
    rule: Vec<(f64, f64)>,
}

impl Quad {
    /// Signed integral of `f` over triangle (a, b, c), collapsed-square
    /// Gauss rule; sign from the orientation of the triangle against `m`.
    fn tri(&self, a: V3, b: V3, c: V3, m: V3, f: &dyn Fn(V3) -> f64) -> f64 {
        let jac = b.sub(a).cross(c.sub(a)).dot(m);
        let mut s = 0.0;
        for &(u, wu) in &self.rule {
            for &(v, wv) in &self.rule {
                // x = a + u (b − a) + u v (c − b), Jacobian u·|2A|.
                let x = a.add(b.sub(a).scale(u)).add(c.sub(b).scale(u * v));
                s += wu * wv * u * f(x);
            }
        }
        s * jac
    }

    fn adaptive(
        &self,
        [a, b, c]: [V3; 3],
        m: V3,
        f: &dyn Fn(V3) -> f64,
        whole: f64,
        tol: f64,
        depth: u32,
    ) -> f64 {
        let ab = a.add(b).scale(0.5);
        let bc = b.add(c).scale(0.5);
        let ca = c.add(a).scale(0.5);
        let parts = [
            self.tri(a, ab, ca, m, f),
            self.tri(ab, b, bc, m, f),
            self.tri(ca, bc, c, m, f),
            self.tri(ab, bc, ca, m, f),
        ];
        let sum: f64 = parts.iter().sum();
        if depth == 0 || (sum - whole).abs() <= tol {
            return sum;
        }
        let t = tol * 0.5;
        self.adaptive([a, ab, ca], m, f, parts[0], t, depth - 1)
            + self.adaptive([ab, b, bc], m, f, parts[1], t, depth - 1)
            + self.adaptive([ca, bc, c], m, f, parts[2], t, depth - 1)
            + self.adaptive([ab, bc, ca], m, f, parts[3], t, depth - 1)
    }
}

/// The form factor by adaptive quadrature of the kernel over the part of
/// the polygon in front of the tangent plane, to an absolute tolerance
/// `tol`. Zero when the receiver is not in front of the one-sided polygon.
pub fn polygon_quadrature_tol(p: V3, n: V3, poly: &[V3], tol: f64) -> f64 {
    let n = n.unit();
    if !receiver_in_front(p, poly) {
        return 0.0;
    }
    let m = area2(poly).unit();
    let clipped = clip(poly, p, n);
    if clipped.len() < 3 {
        return 0.0;
    }
    let q = Quad {
        rule: gauss_legendre(12),
    };
    let f = |x: V3| raw_kernel(p, n, x, m);
    let o = clipped[0];
    let mut total = 0.0;
    let fan = clipped.len() - 2;
    for i in 1..clipped.len() - 1 {
        let (b, c) = (clipped[i], clipped[i + 1]);
        let whole = q.tri(o, b, c, m, &f);
        total += q.adaptive([o, b, c], m, &f, whole, tol / fan as f64, 14);
    }
    total
}

/// [`polygon_quadrature_tol`] to an absolute tolerance of `1e-12`.
pub fn polygon_quadrature(p: V3, n: V3, poly: &[V3]) -> f64 {
    polygon_quadrature_tol(p, n, poly, 1e-12)
}

/// The terms `θ (−n · ĉ)` of the contour sum over the exactly clipped
/// polygon, `c = rₐ × (b − a)`; empty when the receiver is not in front.
fn contour_terms(p: V3, n: V3, poly: &[V3]) -> Vec<f64> {
    let n = n.unit();
    if !receiver_in_front(p, poly) {
        return Vec::new();
    }
    let clipped = clip(poly, p, n);
    if clipped.len() < 3 {
        return Vec::new();
    }
    let len = clipped.len();
    (0..len)
        .filter_map(|i| {
            let ra = clipped[i].sub(p);
            let rb = clipped[(i + 1) % len].sub(p);
            let c = ra.cross(rb.sub(ra));
            let cl = c.norm();
            (cl != 0.0).then(|| cl.atan2(ra.dot(rb)) * (-n.dot(c) / cl))
        })
        .collect()
}

/// The form factor by the contour sum in `f64` over the exactly clipped
/// polygon: F = (1/2π) Σ atan2(|c|, rₐ·r_b) · (−n·ĉ), c = rₐ × (b − a).
pub fn polygon_contour(p: V3, n: V3, poly: &[V3]) -> f64 {
    (contour_terms(p, n, poly).iter().sum::<f64>() / (2.0 * PI)).max(0.0)
}

/// The point kernel in `f64`: max(0, cos θr) max(0, cos θs) / (π r²).
pub fn kernel(p: V3, np: V3, q: V3, nq: V3) -> f64 {
    let d = q.sub(p);
    let r = d.norm();
    let cr = np.unit().dot(d) / r;
    let cs = -nq.unit().dot(d) / r;
    if cr <= 0.0 || cs <= 0.0 {
        return 0.0;
    }
    cr * cs / (PI * r * r)
}

/// The point-to-disk approximation in `f64`: A cr cs / (π d² + A).
pub fn disk_approx(p: V3, np: V3, c: V3, nc: V3, area: f64) -> f64 {
    let d = c.sub(p);
    let r = d.norm();
    let cr = np.unit().dot(d) / r;
    let cs = -nc.unit().dot(d) / r;
    if cr <= 0.0 || cs <= 0.0 {
        return 0.0;
    }
    area * cr * cs / (PI * r * r + area)
}

/// Howell B-3: element to a parallel rectangle `a × b` at height `c`, the
/// element below one corner.
pub fn howell_corner(a: f64, b: f64, c: f64) -> f64 {
    let (x, y) = (a / c, b / c);
    let sx = (1.0 + x * x).sqrt();
    let sy = (1.0 + y * y).sqrt();
    (x / sx * (y / sx).atan() + y / sy * (x / sy).atan()) / (2.0 * PI)
}

/// Element to a parallel coaxial disk of radius `r` at height `h`.
pub fn coaxial_disk(r: f64, h: f64) -> f64 {
    r * r / (r * r + h * h)
}

/// Howell: element to a parallel disk of radius `r` at height `h`, its
/// centre offset by `a` from the element's normal.
pub fn offset_disk(r: f64, h: f64, a: f64) -> f64 {
    let (hh, rr) = (h / a, r / a);
    let z = 1.0 + hh * hh + rr * rr;
    0.5 * (1.0 - (z - 2.0 * rr * rr) / (z * z - 4.0 * rr * rr).sqrt())
}

/// Element perpendicular to a rectangle that has one edge in the element's
/// plane: the rectangle is `a` wide along that edge and `b` high, its plane
/// at distance `c`, and the element faces it from opposite one end of the
/// edge. F = (1/2π) [atan X − atan(X / √(1+Y²)) / √(1+Y²)], X = a/c,
/// Y = b/c (limits: b → ∞ gives atan X / 2π; a, b → ∞ gives 1/4).
pub fn howell_perpendicular_corner(a: f64, b: f64, c: f64) -> f64 {
    let (x, y) = (a / c, b / c);
    let t = 1.0 / (1.0 + y * y).sqrt();
    (x.atan() - t * (x * t).atan()) / (2.0 * PI)
}

/// The condition of the contour sum: `(1/2π) Σ |θᵢ (n · ĉᵢ)|` over the
/// clipped polygon's edges. Rounding the terms of the sum to `f32` can
/// change `F` by about `ε₃₂` times this, whatever the formulation, when
/// the terms cancel (slivers above the tangent plane, sources seen almost
/// edge-on); for a source wholly in front it is about `F`.
pub fn polygon_contour_mass(p: V3, n: V3, poly: &[V3]) -> f64 {
    contour_terms(p, n, poly)
        .iter()
        .map(|t| t.abs())
        .sum::<f64>()
        / (2.0 * PI)
}

/// The sensitivity of `F` to relative perturbations of every input
/// coordinate: `Σⱼ |∂F/∂xⱼ| · |xⱼ|` over the vertices' coordinates
/// relative to `p` and the normal's, by central differences of
/// [`polygon_contour`]. Rounding each input to `f32` (or any intermediate
/// of the same size) moves `F` by about `ε₃₂` times this: the floor that no
/// `f32` formulation goes below.
pub fn polygon_sensitivity(p: V3, n: V3, poly: &[V3]) -> f64 {
    let base: Vec<V3> = poly.iter().map(|v| v.sub(p)).collect();
    let o = V3::default();
    let get = |v: V3, k: usize| [v.x, v.y, v.z][k];
    let set = |v: &mut V3, k: usize, x: f64| match k {
        0 => v.x = x,
        1 => v.y = x,
        _ => v.z = x,
    };
    let mut s = 0.0;
    for i in 0..=base.len() {
        for k in 0..3 {
            let x = if i < base.len() {
                get(base[i], k)
            } else {
                get(n, k)
            };
            if x == 0.0 {
                continue;
            }
            let h = 1e-7 * x.abs();
            let (mut a, mut b) = (base.clone(), base.clone());
            let (mut na, mut nb) = (n, n);
            if i < base.len() {
                set(&mut a[i], k, x + h);
                set(&mut b[i], k, x - h);
            } else {
                set(&mut na, k, x + h);
                set(&mut nb, k, x - h);
            }
            let d = (polygon_contour(o, na, &a) - polygon_contour(o, nb, &b)) / (2.0 * h);
            s += d.abs() * x.abs();
        }
    }
    s
}

/// The docs' well-conditioned poses (`point_to_polygon`, "Accuracy"): the
/// contour terms' magnitudes sum to at most `WELL_MASS · F` (the sum does
/// not cancel) and the input sensitivity ([`polygon_sensitivity`]) is at
/// most `WELL_SENSITIVITY · F` (rounding the inputs moves `F` by little
/// relative to itself; a source seen nearly edge-on fails this one while
/// passing the first).
pub const WELL_MASS: f64 = 8.0;
pub const WELL_SENSITIVITY: f64 = 64.0;

/// Whether a pose is well-conditioned in the docs' sense, given the
/// oracle's `F` and contour mass for it (see [`WELL_MASS`]).
pub fn is_well_conditioned(p: V3, n: V3, poly: &[V3], f: f64, mass: f64) -> bool {
    mass <= WELL_MASS * f && polygon_sensitivity(p, n, poly) <= WELL_SENSITIVITY * f
}
