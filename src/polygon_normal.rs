//! The checked way into the polygon functions: a polygon's front normal,
//! after every check the form factors make and one they do not (that the
//! polygon is simple).

use crate::error::Error;
use crate::math::Libm;
use crate::plane;
use crate::vec3::Vec3;

/// The unit normal of a polygon's front (its emitting side), after checking
/// that the polygon is one the crate's polygon functions accept and that
/// it is simple.
///
/// ```text
/// m = A / |A|,   A = ½ Σᵢ vᵢ × vᵢ₊₁   (right-hand rule over the vertex order)
/// ```
///
/// The front is the side from which the vertices run counter-clockwise;
/// `m` points out of it. A receiver at `p` sees the front, and can get a
/// non-zero [`point_to_polygon`](crate::point_to_polygon), only when
/// `m · (p − v₀) > 0`: a result of exactly `0.0` with the receiver in
/// front of where the source should emit usually means the vertices are
/// listed the other way round (see "My result is zero" in the crate
/// docs).
///
/// # Errors
///
/// In this order: the errors of [`point_to_polygon`](crate::point_to_polygon)
/// for the vertices ([`Error::TooFewVertices`], [`Error::NonFinite`],
/// [`Error::ZeroArea`], [`Error::NonPlanar`]); then
/// [`Error::SelfIntersecting`] when two edges that are not neighbours
/// cross or touch, or two neighbours fold back onto each other, as seen
/// in the polygon's plane (projected along its normal's largest
/// component). Contacts within the rounding of the `f32` orientation
/// tests count as touching.
///
/// # Cost
///
/// The form factors do not run this check on every call: with the
/// validation it repeats it costs 0.71 of a
/// [`point_to_polygon`](crate::point_to_polygon) call on a quad (1196
/// x86-64 instructions) and 0.80 on the report's generic mix of 3–8
/// vertices, as `examples/accuracy/scripts/bench.sh` measures; the
/// simplicity test alone grows as the `n (n − 3) / 2` pairs of edges.
/// Validate a polygon once, where it is built.
///
/// # Example
///
/// ```
/// use formfactor::{polygon_normal, Error, Vec3};
/// // A ceiling panel listed counter-clockwise in plan view faces up.
/// let panel = [
///     Vec3::new(0.0, 0.0, 2.0),
///     Vec3::new(1.0, 0.0, 2.0),
///     Vec3::new(1.0, 1.0, 2.0),
///     Vec3::new(0.0, 1.0, 2.0),
/// ];
/// assert_eq!(polygon_normal(&panel)?, Vec3::Z);
/// // A bow-tie is refused (its two loops of unequal area).
/// let bow_tie = [
///     Vec3::new(0.0, 0.0, 2.0),
///     Vec3::new(1.0, 1.0, 2.0),
///     Vec3::new(1.0, 0.0, 2.0),
///     Vec3::new(0.0, 1.5, 2.0),
/// ];
/// assert_eq!(polygon_normal(&bow_tie), Err(Error::SelfIntersecting));
/// # Ok::<(), Error>(())
/// ```
pub fn polygon_normal(vertices: &[Vec3]) -> Result<Vec3, Error> {
    let m = plane::polygon_normal::<Libm>(vertices)?;
    if is_simple(vertices, m) {
        Ok(m)
    } else {
        Err(Error::SelfIntersecting)
    }
}

/// Whether no two edges meet except neighbours at their shared vertex,
/// in the plane coordinates that drop `m`'s largest component.
fn is_simple(vertices: &[Vec3], m: Vec3) -> bool {
    let (ax, ay, az) = (m.x.abs(), m.y.abs(), m.z.abs());
    let project = |v: Vec3| -> (f32, f32) {
        if az >= ax && az >= ay {
            (v.x, v.y)
        } else if ax >= ay {
            (v.y, v.z)
        } else {
            (v.z, v.x)
        }
    };
    let n = vertices.len();
    let edge = |i: usize| {
        let a = vertices.get(i).copied().unwrap_or(Vec3::ZERO);
        let b = vertices.get((i + 1) % n).copied().unwrap_or(Vec3::ZERO);
        (project(a), project(b))
    };
    for i in 0..n {
        let (a, b) = edge(i);
        // The next edge: it may only share the vertex b, not fold back.
        let (_, c) = edge((i + 1) % n);
        if orientation(a, b, c) == 0 && folds_back(a, b, c) {
            return false;
        }
        for j in (i + 2)..n {
            // Edges i and j are neighbours when j is i's predecessor.
            if i == 0 && j == n - 1 {
                continue;
            }
            let (c, d) = edge(j);
            if segments_meet(a, b, c, d) {
                return false;
            }
        }
    }
    true
}

/// The sign of the turn `a → b → c`: 1, −1, or 0 when the `f32`
/// determinant is within its rounding bound.
fn orientation(a: (f32, f32), b: (f32, f32), c: (f32, f32)) -> i8 {
    let (ux, uy) = (b.0 - a.0, b.1 - a.1);
    let (vx, vy) = (c.0 - a.0, c.1 - a.1);
    let (p, q) = (ux * vy, uy * vx);
    let det = p - q;
    // The differences and the products are each within ε of exact; the
    // determinant within 4ε (|p| + |q|) (plus the subnormal floor).
    let bound = 4.0 * f32::EPSILON * (p.abs() + q.abs()) + f32::MIN_POSITIVE;
    if det > bound {
        1
    } else if det < -bound {
        -1
    } else {
        0
    }
}

/// For collinear `a, b, c`: whether `c` lies back over the edge `a → b`.
fn folds_back(a: (f32, f32), b: (f32, f32), c: (f32, f32)) -> bool {
    let (ux, uy) = (b.0 - a.0, b.1 - a.1);
    let (wx, wy) = (c.0 - b.0, c.1 - b.1);
    ux * wx + uy * wy < 0.0
}

/// Whether the closed segments `ab` and `cd` meet (cross, touch, or
/// overlap), with touching decided within rounding.
fn segments_meet(a: (f32, f32), b: (f32, f32), c: (f32, f32), d: (f32, f32)) -> bool {
    let (o1, o2) = (orientation(a, b, c), orientation(a, b, d));
    let (o3, o4) = (orientation(c, d, a), orientation(c, d, b));
    if o1 * o2 < 0 && o3 * o4 < 0 {
        return true;
    }
    let within = |p: (f32, f32), q: (f32, f32), r: (f32, f32)| {
        r.0 >= p.0.min(q.0) && r.0 <= p.0.max(q.0) && r.1 >= p.1.min(q.1) && r.1 <= p.1.max(q.1)
    };
    (o1 == 0 && within(a, b, c))
        || (o2 == 0 && within(a, b, d))
        || (o3 == 0 && within(c, d, a))
        || (o4 == 0 && within(c, d, b))
}
