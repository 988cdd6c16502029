//! The distance between a triangle and a polygon or its boundary, for the surface
//! quadrature's check that a triangle is small against its distance to the
//! source (where the point factor varies on a scale smaller than the
//! triangle, a rule's nodes can miss the variation altogether).
//!
//! The distance between two planar polygons that do not intersect is
//! attained between a vertex of one and the other's face, or between two
//! edges (C. Ericson, *Real-Time Collision Detection*, 2005, §5.1); an edge
//! of one passing through the other gives 0. All in `f32`, as a measure of
//! scale: rounding of a few ulp of the coordinates does not matter here.

use crate::vec3::Vec3;

/// The squared distance from `p` to the segment `a b`.
fn point_segment(p: Vec3, a: Vec3, b: Vec3) -> f32 {
    let e = b - a;
    let l2 = e.length_squared();
    let t = if l2 > 0.0 {
        (e.dot(p - a) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (a + e * t)).length_squared()
}

/// The squared distance between the segments `p1 q1` and `p2 q2`.
fn segment_segment(p1: Vec3, q1: Vec3, p2: Vec3, q2: Vec3) -> f32 {
    let (d1, d2, r) = (q1 - p1, q2 - p2, p1 - p2);
    let (a, e, f) = (d1.length_squared(), d2.length_squared(), d2.dot(r));
    let c = d1.dot(r);
    let b = d1.dot(d2);
    let denom = a * e - b * b;
    // The closest points of the two lines, clamped to the segments; the
    // end-point distances cover the parallel and degenerate cases.
    let mut best = point_segment(p1, p2, q2)
        .min(point_segment(q1, p2, q2))
        .min(point_segment(p2, p1, q1))
        .min(point_segment(q2, p1, q1));
    if denom > 0.0 && a > 0.0 && e > 0.0 {
        let s = ((b * f - c * e) / denom).clamp(0.0, 1.0);
        let t = ((b * s + f) / e).clamp(0.0, 1.0);
        let s = ((b * t - c) / a).clamp(0.0, 1.0);
        best = best.min((p1 + d1 * s - (p2 + d2 * t)).length_squared());
    }
    best
}

/// Whether `p`, assumed in the plane of `poly` (normal `n`), is inside
/// it (crossing number in the plane most nearly facing `n`).
fn inside(p: Vec3, poly: &[Vec3], n: Vec3) -> bool {
    let (ax, ay, az) = (n.x.abs(), n.y.abs(), n.z.abs());
    let flat = |v: Vec3| -> (f32, f32) {
        if az >= ax && az >= ay {
            (v.x, v.y)
        } else if ay >= ax {
            (v.z, v.x)
        } else {
            (v.y, v.z)
        }
    };
    let (px, py) = flat(p);
    let mut odd = false;
    let next = poly.iter().skip(1).chain(poly.iter().take(1));
    for (&a, &b) in poly.iter().zip(next) {
        let ((ax, ay), (bx, by)) = (flat(a), flat(b));
        if (ay > py) != (by > py) {
            let x = ax + (py - ay) / (by - ay) * (bx - ax);
            if px < x {
                odd = !odd;
            }
        }
    }
    odd
}

/// The squared distance from `p` to the polygon `poly` (a face with unit
/// normal `n` through `origin`).
fn point_polygon(p: Vec3, poly: &[Vec3], n: Vec3, origin: Vec3) -> f32 {
    let h = n.dot(p - origin);
    let foot = p - n * h;
    if inside(foot, poly, n) {
        return h * h;
    }
    let next = poly.iter().skip(1).chain(poly.iter().take(1));
    poly.iter()
        .zip(next)
        .fold(f32::INFINITY, |m, (&a, &b)| m.min(point_segment(p, a, b)))
}

/// Whether some edge of `a` passes through the face of `b`.
fn pierces(a: &[Vec3], b: &[Vec3], n: Vec3, origin: Vec3) -> bool {
    let next = a.iter().skip(1).chain(a.iter().take(1));
    a.iter().zip(next).any(|(&p, &q)| {
        let (hp, hq) = (n.dot(p - origin), n.dot(q - origin));
        if (hp > 0.0 && hq < 0.0) || (hp < 0.0 && hq > 0.0) {
            let x = p + (q - p) * (hp / (hp - hq));
            inside(x, b, n)
        } else {
            false
        }
    })
}

/// The squared distance between the triangle `t` (unit normal `nt`) and
/// the polygon `s` (unit normal `ns`); 0 where they touch or intersect.
pub(crate) fn triangle_polygon_squared(t: &[Vec3; 3], nt: Vec3, s: &[Vec3], ns: Vec3) -> f32 {
    let (Some(&s0), [t0, _, _]) = (s.first(), *t) else {
        return 0.0;
    };
    if pierces(s, t, nt, t0) || pierces(t, s, ns, s0) {
        return 0.0;
    }
    let mut best = t
        .iter()
        .fold(f32::INFINITY, |m, &v| m.min(point_polygon(v, s, ns, s0)));
    best = s
        .iter()
        .fold(best, |m, &w| m.min(point_polygon(w, t, nt, t0)));
    let tn = t.iter().skip(1).chain(t.iter().take(1));
    for (&a, &b) in t.iter().zip(tn) {
        let sn = s.iter().skip(1).chain(s.iter().take(1));
        for (&c, &d) in s.iter().zip(sn) {
            best = best.min(segment_segment(a, b, c, d));
        }
    }
    best
}

/// The squared distances between the triangle `t` (unit normal `nt`) and
/// the boundary of the polygon `s` (its closed chain of edges): to the
/// nearest edge, and to the nearest edge farther than `touch` (infinite
/// when there is none); and whether an edge within `touch` leaves the
/// triangle's plane (a *point contact*: an edge lying in the plane, a
/// shared edge, touches along a line). An edge that crosses the triangle
/// is at 0. The point factor of a polygon is analytic away from its
/// boundary, so these distances are the scales on which it varies: the
/// second is what a triangle touching the boundary along a shared edge
/// has beyond the contact. About a point contact (a source corner on the
/// triangle, an edge leaving it or passing through it) the point factor is
/// homogeneous of degree 0, its limit depending on the direction.
pub(crate) fn triangle_boundary_squared(
    t: &[Vec3; 3],
    nt: Vec3,
    s: &[Vec3],
    touch: f32,
) -> (f32, f32, bool) {
    let [t0, _, _] = *t;
    let touch2 = touch * touch;
    let (mut all, mut rest, mut point) = (f32::INFINITY, f32::INFINITY, false);
    let sn = s.iter().skip(1).chain(s.iter().take(1));
    for (&c, &d) in s.iter().zip(sn) {
        let (hc, hd) = (nt.dot(c - t0), nt.dot(d - t0));
        let crosses = ((hc > 0.0 && hd < 0.0) || (hc < 0.0 && hd > 0.0))
            && inside(c + (d - c) * (hc / (hc - hd)), t, nt);
        let mut e = if crosses {
            0.0
        } else {
            point_polygon(c, t, nt, t0).min(point_polygon(d, t, nt, t0))
        };
        let tn = t.iter().skip(1).chain(t.iter().take(1));
        for (&a, &b) in t.iter().zip(tn) {
            e = e.min(segment_segment(a, b, c, d));
        }
        all = all.min(e);
        if e > touch2 {
            rest = rest.min(e);
        } else if hc.abs() > touch || hd.abs() > touch {
            point = true;
        }
    }
    (all, rest, point)
}
