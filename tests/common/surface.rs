//! An independent `f64` reference for polygon-to-polygon form factors:
//! nested quadrature, the inner factor by the `f64` contour sum of
//! [`super::oracle::polygon_contour`] (its own exact clip), the outer by
//! adaptive Gauss–Legendre on collapsed squares (a different rule, fan and
//! clip from the crate's) over the receiver after an exact `f64` clip to
//! the source's front half-space. Checked against Howell C-11, C-14 and
//! C-41 in `tests/polygon_to_polygon.rs`.
//!
//! Standalone but for `super::oracle`, so the fuzz package can include it
//! next to `oracle.rs` with `#[path]`.
#![allow(dead_code)]

use super::oracle::{V3, area2, clip, gauss_legendre, polygon_contour};
use core::f64::consts::PI;

/// A product Gauss rule on the collapsed square, as `(β, γ, w)`: the node
/// `a + β (b − a) + γ (c − a)`, weights summing to 1/2.
pub struct TriRule {
    nodes: Vec<(f64, f64, f64)>,
}

impl TriRule {
    pub fn new(n: usize) -> TriRule {
        let g = gauss_legendre(n);
        let mut nodes = Vec::new();
        for &(u, wu) in &g {
            for &(v, wv) in &g {
                nodes.push((u * (1.0 - v), u * v, wu * wv * u));
            }
        }
        TriRule { nodes }
    }

    /// `∫ f` over the triangle, signed by its orientation against `n`.
    fn tri(&self, [a, b, c]: [V3; 3], n: V3, f: &dyn Fn(V3) -> f64) -> f64 {
        let (e1, e2) = (b.sub(a), c.sub(a));
        let jac = e1.cross(e2).dot(n);
        let s: f64 = self
            .nodes
            .iter()
            .map(|&(p, q, w)| w * f(a.add(e1.scale(p)).add(e2.scale(q))))
            .sum();
        s * jac
    }

    fn adaptive(
        &self,
        t: [V3; 3],
        n: V3,
        f: &dyn Fn(V3) -> f64,
        whole: f64,
        tol: f64,
        depth: u32,
    ) -> f64 {
        let [a, b, c] = t;
        let ab = a.add(b).scale(0.5);
        let bc = b.add(c).scale(0.5);
        let ca = c.add(a).scale(0.5);
        let kids = [[a, ab, ca], [ab, b, bc], [ca, bc, c], [bc, ca, ab]];
        let parts: Vec<f64> = kids.iter().map(|&k| self.tri(k, n, f)).collect();
        let sum: f64 = parts.iter().sum();
        if depth == 0 || (sum - whole).abs() <= tol {
            return sum;
        }
        kids.iter()
            .zip(&parts)
            .map(|(&k, &p)| self.adaptive(k, n, f, p, tol * 0.5, depth - 1))
            .sum()
    }
}

/// The receiver's area.
pub fn area(poly: &[V3]) -> f64 {
    0.5 * area2(poly).norm()
}

/// Whether some vertex of `poly` lies strictly in front of `reference`'s
/// plane.
fn partly_in_front(poly: &[V3], reference: &[V3]) -> bool {
    let m = area2(reference).unit();
    poly.iter().any(|v| m.dot(v.sub(reference[0])) > 0.0)
}

/// `F(receiver → source)` to a relative tolerance of about `rel`.
pub fn polygon_to_polygon(receiver: &[V3], source: &[V3], rel: f64) -> f64 {
    if !partly_in_front(receiver, source) || !partly_in_front(source, receiver) {
        return 0.0;
    }
    let n = area2(receiver).unit();
    let m = area2(source).unit();
    let front = clip(receiver, source[0], m);
    if front.len() < 3 {
        return 0.0;
    }
    let f = |x: V3| polygon_contour(x, n, source);
    let rule = TriRule::new(8);
    let fan: Vec<[V3; 3]> = (1..front.len() - 1)
        .map(|i| [front[0], front[i], front[i + 1]])
        .collect();
    let wholes: Vec<f64> = fan.iter().map(|&t| rule.tri(t, n, &f)).collect();
    let guess: f64 = wholes.iter().sum::<f64>().abs();
    let tol = rel * guess / fan.len() as f64;
    let total: f64 = fan
        .iter()
        .zip(&wholes)
        .map(|(&t, &w)| rule.adaptive(t, n, &f, w, tol, 18))
        .sum();
    (total / area(receiver)).max(0.0)
}

/// Howell C-11: equal parallel rectangles `a × b` at distance `c`.
pub fn c11(a: f64, b: f64, c: f64) -> f64 {
    let (x, y) = (a / c, b / c);
    let (x2, y2) = (x * x, y * y);
    2.0 / (PI * x * y)
        * (0.5 * ((1.0 + x2) * (1.0 + y2) / (1.0 + x2 + y2)).ln()
            + x * (1.0 + y2).sqrt() * (x / (1.0 + y2).sqrt()).atan()
            + y * (1.0 + x2).sqrt() * (y / (1.0 + x2).sqrt()).atan()
            - x * x.atan()
            - y * y.atan())
}

/// Howell C-14: perpendicular rectangles with a common edge of length `l`,
/// the receiver `w` wide, the source `h` high.
pub fn c14(w: f64, h: f64, l: f64) -> f64 {
    let (w, h) = (w / l, h / l);
    let (w2, h2) = (w * w, h * h);
    let s = (h2 + w2).sqrt();
    let a = (1.0 + w2) * (1.0 + h2) / (1.0 + w2 + h2);
    let b = (w2 * (1.0 + w2 + h2) / ((1.0 + w2) * (w2 + h2))).powf(w2);
    let c = (h2 * (1.0 + h2 + w2) / ((1.0 + h2) * (h2 + w2))).powf(h2);
    1.0 / (PI * w)
        * (w * (1.0 / w).atan() + h * (1.0 / h).atan() - s * (1.0 / s).atan()
            + 0.25 * (a.ln() + b.ln() + c.ln()))
}

/// Howell C-41: coaxial parallel disks, receiver radius `r1`, source `r2`,
/// distance `h`.
pub fn c41(r1: f64, r2: f64, h: f64) -> f64 {
    let (a, b) = (r1 / h, r2 / h);
    let x = 1.0 + (1.0 + b * b) / (a * a);
    0.5 * (x - (x * x - 4.0 * (b / a).powi(2)).sqrt())
}

/// Whether an edge of `a` passes through the inside of the convex `b`
/// (counter-clockwise about its normal).
pub fn edge_pierces(a: &[V3], b: &[V3]) -> bool {
    let m = area2(b).unit();
    (0..a.len()).any(|i| {
        let (p, q) = (a[i], a[(i + 1) % a.len()]);
        let (hp, hq) = (m.dot(p.sub(b[0])), m.dot(q.sub(b[0])));
        if (hp > 0.0) == (hq > 0.0) || hp == hq {
            return false;
        }
        let x = p.add(q.sub(p).scale(hp / (hp - hq)));
        (0..b.len()).all(|j| {
            let (u, w) = (b[j], b[(j + 1) % b.len()]);
            w.sub(u).cross(x.sub(u)).dot(m) > 0.0
        })
    })
}

/// Whether two convex polygons cross each other (each pierced by an edge
/// of the other, or one by an edge of the other): the form factor's
/// integrand is then singular along their line of intersection, which the
/// reference's local refinement does not resolve.
pub fn crossing(a: &[V3], b: &[V3]) -> bool {
    edge_pierces(a, b) || edge_pierces(b, a)
}
