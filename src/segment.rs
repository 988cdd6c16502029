//! The ray query: whether a segment between two points meets an
//! occluder, as a [`Visibility`] for the disk methods and
//! [`with_visibility`](crate::with_visibility).

use crate::error::Error;
use crate::occluded::Occluders;
use crate::vec3::Vec3;
use crate::visibility::Visibility;

/// Whether the open segment from `a` to `b` meets one of the occluders
/// (opaque, two-sided, planar simple polygons, convex or not).
///
/// ```text
/// blocked  ⇔  ∃ O, t ∈ (δ, 1 − δ):  a + t (b − a) ∈ O,   δ = 2⁻²⁰
/// ```
///
/// The segment's ends are excluded (by `δ` of its length), so a segment
/// from a point on one surface to a point on another is not blocked by
/// those surfaces themselves. A segment lying in an occluder's plane is
/// not blocked by it. Invalid occluders (fewer than three vertices, a NaN
/// or infinite coordinate, zero area) block nothing; validate them once
/// with [`polygon_normal`](crate::polygon_normal) or
/// [`OccluderTree::build`](crate::OccluderTree::build).
///
/// Cost: a box test per occluder offered (for a tree, those near the
/// segment's box), then a plane test and a point-in-polygon test
/// (`O(n)` in the occluder's vertices) for those it reaches.
///
/// # Example
///
/// ```
/// use formfactor::{segment_is_blocked, Vec3};
/// let v = Vec3::new;
/// let plate = [v(-1.0, -1.0, 1.0), v(1.0, -1.0, 1.0), v(1.0, 1.0, 1.0), v(-1.0, 1.0, 1.0)];
/// assert!(segment_is_blocked(Vec3::ZERO, v(0.0, 0.0, 2.0), &[&plate[..]]));
/// assert!(!segment_is_blocked(Vec3::ZERO, v(3.0, 0.0, 2.0), &[&plate[..]]));
/// ```
#[must_use]
pub fn segment_is_blocked<O: Occluders + ?Sized>(a: Vec3, b: Vec3, occluders: &O) -> bool {
    let lo = Vec3::new(a.x.min(b.x), a.y.min(b.y), a.z.min(b.z));
    let hi = Vec3::new(a.x.max(b.x), a.y.max(b.y), a.z.max(b.z));
    let mut blocked = false;
    let _ = occluders.visit_near(lo, hi, |o| {
        blocked = meets(a, b, o);
        Ok::<bool, Error>(blocked)
    });
    blocked
}

/// The segment ends excluded, as a fraction of its length.
const ENDS: f32 = 1.0 / 1_048_576.0;

/// Whether the open segment `a → b` meets the polygon `o`.
fn meets(a: Vec3, b: Vec3, o: &[Vec3]) -> bool {
    let Some(&o0) = o.first() else {
        return false;
    };
    // Newell normal (unnormalised).
    let mut m = Vec3::ZERO;
    let mut prev = o.last().copied().unwrap_or(o0) - o0;
    for &v in o {
        let q = v - o0;
        m += prev.cross(q);
        prev = q;
    }
    let (ha, hb) = (m.dot(a - o0), m.dot(b - o0));
    // Strictly on opposite sides, beyond the ends' margin.
    if !((ha > 0.0 && hb < 0.0) || (ha < 0.0 && hb > 0.0)) {
        return false;
    }
    let t = ha / (ha - hb);
    if !(t > ENDS && t < 1.0 - ENDS) {
        return false;
    }
    let x = a + (b - a) * t;
    // Crossing parity in the plane, dropping the normal's largest axis.
    let (ax, ay, az) = (m.x.abs(), m.y.abs(), m.z.abs());
    let uv = |v: Vec3| -> (f32, f32) {
        if az >= ax && az >= ay {
            (v.x, v.y)
        } else if ay >= ax {
            (v.z, v.x)
        } else {
            (v.y, v.z)
        }
    };
    let (qx, qy) = uv(x);
    let mut inside = false;
    let mut p = uv(o.last().copied().unwrap_or(o0));
    for &v in o {
        let c = uv(v);
        if (p.1 > qy) != (c.1 > qy) {
            let xc = p.0 + (qy - p.1) / (c.1 - p.1) * (c.0 - p.0);
            if qx < xc {
                inside = !inside;
            }
        }
        p = c;
    }
    inside
}

/// Built-in shadows for the crate's sampling methods: a [`Visibility`]
/// that answers `0.0` where the segment between the two points meets one
/// of the occluders ([`segment_is_blocked`]) and `1.0` elsewhere.
///
/// ```
/// use formfactor::{point_to_polygon_disks, Obstruction, Vec3};
/// let v = Vec3::new;
/// let panel = [v(-0.5, -0.5, 2.0), v(-0.5, 0.5, 2.0), v(0.5, 0.5, 2.0), v(0.5, -0.5, 2.0)];
/// let plate = [v(-0.1, -0.1, 1.0), v(0.1, -0.1, 1.0), v(0.1, 0.1, 1.0), v(-0.1, 0.1, 1.0)];
/// let open = point_to_polygon_disks(Vec3::ZERO, Vec3::Z, &panel, 16, &mut |_, _| 1.0)?;
/// let occluders = [&plate[..]];
/// let shaded = point_to_polygon_disks(Vec3::ZERO, Vec3::Z, &panel, 16, &mut Obstruction(&occluders[..]))?;
/// assert!(shaded < open);
/// # Ok::<(), formfactor::Error>(())
/// ```
#[derive(Clone, Copy, Debug)]
pub struct Obstruction<'a, O: ?Sized>(pub &'a O);

impl<O: Occluders + ?Sized> Visibility for Obstruction<'_, O> {
    #[inline]
    fn visible_fraction(&mut self, receiver: Vec3, source: Vec3) -> f32 {
        if segment_is_blocked(receiver, source, self.0) {
            0.0
        } else {
            1.0
        }
    }
}
