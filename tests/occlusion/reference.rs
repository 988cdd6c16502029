//! The `f64` reference for occluded point factors, independent of the
//! crate's booleans: the occluders are clipped to the slab and to the
//! pyramid over the source's bounding rectangle, projected centrally onto
//! the source's plane, and the plane is cut into vertical trapezoids at
//! every vertex and every crossing of two edges; a trapezoid is visible
//! when its midpoint is inside the (tangent-clipped) source and inside no
//! shadow (crossing parity), and the visible ones are summed by the `f64`
//! contour sum. A Monte-Carlo estimate with ray tests checks the
//! reference itself.
#![allow(dead_code)]

use crate::common::Rng;
use crate::common::oracle::{V3, area2, clip, polygon_contour, receiver_in_front};

/// Two unit vectors with `u × w = m`.
fn plane_frame(m: V3) -> (V3, V3) {
    let a = if m.x.abs() < 0.9 {
        V3::new(1.0, 0.0, 0.0)
    } else {
        V3::new(0.0, 1.0, 0.0)
    };
    let u = a.cross(m).unit();
    (u, m.cross(u))
}

/// A segment in 2D.
type Seg = ((f64, f64), (f64, f64));

/// Even-odd point-in-polygon in 2D.
fn inside(q: (f64, f64), poly: &[(f64, f64)]) -> bool {
    let mut c = false;
    let n = poly.len();
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        if (a.1 > q.1) != (b.1 > q.1) {
            let x = a.0 + (q.1 - a.1) / (b.1 - a.1) * (b.0 - a.0);
            if q.0 < x {
                c = !c;
            }
        }
    }
    c
}

/// The occluded form factor in `f64`.
pub fn occluded(p: V3, n: V3, src: &[V3], occluders: &[Vec<V3>]) -> f64 {
    let n = n.unit();
    if !receiver_in_front(p, src) {
        return 0.0;
    }
    let m = area2(src).unit();
    let s0 = src[0];
    let depth = m.dot(p.sub(s0));
    let s = clip(src, p, n);
    if s.len() < 3 || depth <= 0.0 {
        return 0.0;
    }
    let (u, w) = plane_frame(m);
    let to2 = |x: V3| (u.dot(x.sub(s0)), w.dot(x.sub(s0)));
    let to3 = |q: (f64, f64)| s0.add(u.scale(q.0)).add(w.scale(q.1));
    let s2: Vec<(f64, f64)> = s.iter().map(|&x| to2(x)).collect();
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for &(x, y) in &s2 {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    let pad = 0.01 * ((x1 - x0) + (y1 - y0));
    let corners = [
        to3((x0 - pad, y0 - pad)),
        to3((x1 + pad, y0 - pad)),
        to3((x1 + pad, y1 + pad)),
        to3((x0 - pad, y1 + pad)),
    ];
    let centre = to3(((x0 + x1) / 2.0, (y0 + y1) / 2.0));
    let mut shadows: Vec<Vec<(f64, f64)>> = Vec::new();
    for o in occluders {
        // Between the receiver's parallel plane and the source's plane.
        let mut c = clip(o, p, m.scale(-1.0));
        c = clip(&c, s0, m);
        for k in 0..4 {
            let (a, b) = (corners[k].sub(p), corners[(k + 1) % 4].sub(p));
            let mut nk = a.cross(b);
            if nk.dot(centre.sub(p)) < 0.0 {
                nk = nk.scale(-1.0);
            }
            if c.len() >= 3 {
                c = clip(&c, p, nk);
            }
        }
        if c.len() < 3 {
            continue;
        }
        let proj: Vec<(f64, f64)> = c
            .iter()
            .map(|&x| {
                let h = m.dot(p.sub(x));
                let t = depth / h.max(1e-300);
                to2(p.add(x.sub(p).scale(t)))
            })
            .collect();
        shadows.push(proj);
    }
    // Segments of every polygon.
    let mut segs: Vec<Seg> = Vec::new();
    let mut xs: Vec<f64> = Vec::new();
    for poly in std::iter::once(&s2).chain(shadows.iter()) {
        for i in 0..poly.len() {
            let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
            xs.push(a.0);
            if a.0 != b.0 {
                segs.push((a, b));
            }
        }
    }
    for i in 0..segs.len() {
        for j in i + 1..segs.len() {
            let (a, b) = segs[i];
            let (c, d) = segs[j];
            let r = (b.0 - a.0, b.1 - a.1);
            let q = (d.0 - c.0, d.1 - c.1);
            let den = r.0 * q.1 - r.1 * q.0;
            if den == 0.0 {
                continue;
            }
            let t = ((c.0 - a.0) * q.1 - (c.1 - a.1) * q.0) / den;
            let v = ((c.0 - a.0) * r.1 - (c.1 - a.1) * r.0) / den;
            if (0.0..=1.0).contains(&t) && (0.0..=1.0).contains(&v) {
                xs.push(a.0 + t * r.0);
            }
        }
    }
    xs.retain(|&x| x >= x0 && x <= x1);
    xs.push(x0);
    xs.push(x1);
    xs.sort_by(|a, b| a.partial_cmp(b).unwrap());
    xs.dedup();
    let y_at = |s: &Seg, x: f64| {
        let (a, b) = *s;
        a.1 + (b.1 - a.1) * (x - a.0) / (b.0 - a.0)
    };
    let mut total = 0.0;
    for k in 0..xs.len().saturating_sub(1) {
        let (xa, xb) = (xs[k], xs[k + 1]);
        if xb - xa <= 1e-14 * (x1 - x0) {
            continue;
        }
        let xm = 0.5 * (xa + xb);
        let mut spanning: Vec<&Seg> = segs
            .iter()
            .filter(|s| s.0.0.min(s.1.0) <= xa && s.0.0.max(s.1.0) >= xb)
            .collect();
        spanning.sort_by(|a, b| y_at(a, xm).partial_cmp(&y_at(b, xm)).unwrap());
        for pair in spanning.windows(2) {
            let (lo, hi) = (pair[0], pair[1]);
            let ym = 0.5 * (y_at(lo, xm) + y_at(hi, xm));
            if y_at(hi, xm) - y_at(lo, xm) <= 0.0 {
                continue;
            }
            let q = (xm, ym);
            if !inside(q, &s2) || shadows.iter().any(|sh| inside(q, sh)) {
                continue;
            }
            // Counter-clockwise in (u, w): its normal is m, facing p.
            let trap = [
                to3((xa, y_at(lo, xa))),
                to3((xb, y_at(lo, xb))),
                to3((xb, y_at(hi, xb))),
                to3((xa, y_at(hi, xa))),
            ];
            total += contour_any(p, n, &trap);
        }
    }
    total
}

/// The contour sum of a polygon in front (degenerate ones, a trapezoid
/// of one zero side, included).
fn contour_any(p: V3, n: V3, poly: &[V3]) -> f64 {
    let mut q: Vec<V3> = Vec::new();
    for &v in poly {
        if q.last().is_none_or(|l: &V3| l.sub(v).norm() > 0.0) {
            q.push(v);
        }
    }
    while q.len() > 1 && q[0].sub(*q.last().unwrap()).norm() == 0.0 {
        q.pop();
    }
    if q.len() < 3 {
        return 0.0;
    }
    polygon_contour(p, n, &q)
}

/// Where a ray `p + t d` meets a planar polygon (`t > 0`), if it does.
fn ray_polygon(p: V3, d: V3, poly: &[V3]) -> Option<f64> {
    let m = area2(poly);
    let den = m.dot(d);
    if den == 0.0 {
        return None;
    }
    let t = m.dot(poly[0].sub(p)) / den;
    if t <= 0.0 {
        return None;
    }
    let x = p.add(d.scale(t));
    let mu = m.unit();
    let (u, w) = plane_frame(mu);
    let q = (u.dot(x), w.dot(x));
    let p2: Vec<(f64, f64)> = poly.iter().map(|&v| (u.dot(v), w.dot(v))).collect();
    inside(q, &p2).then_some(t)
}

/// Monte-Carlo estimate with its standard deviation: cosine-weighted
/// directions about `n`, the fraction that reaches the source's front
/// before any occluder.
pub fn monte_carlo(
    p: V3,
    n: V3,
    src: &[V3],
    occluders: &[Vec<V3>],
    samples: usize,
    rng: &mut Rng,
) -> (f64, f64) {
    let n = n.unit();
    let (u, w) = plane_frame(n);
    let m = area2(src);
    let mut hits = 0usize;
    for _ in 0..samples {
        let r = rng.unit().sqrt();
        let phi = 2.0 * core::f64::consts::PI * rng.unit();
        let z = (1.0 - r * r).max(0.0).sqrt();
        let d = u
            .scale(r * phi.cos())
            .add(w.scale(r * phi.sin()))
            .add(n.scale(z));
        if m.dot(d) >= 0.0 {
            continue;
        }
        let Some(ts) = ray_polygon(p, d, src) else {
            continue;
        };
        if occluders
            .iter()
            .any(|o| ray_polygon(p, d, o).is_some_and(|t| t < ts))
        {
            continue;
        }
        hits += 1;
    }
    let f = hits as f64 / samples as f64;
    (f, (f * (1.0 - f) / samples as f64).sqrt())
}
