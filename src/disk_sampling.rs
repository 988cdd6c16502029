//! A polygon approximated as a set of disks, one visibility query each.

use crate::error::Error;
use crate::kahan::KahanSum;
use crate::math::{Backend, Libm};
use crate::plane::{ReceiverFrame, check_vertices, polygon_normal};
use crate::point_to_point::{Pair, cosines};
use crate::point_to_polygon::unit_interval;
use crate::scale::{length, unit};
use crate::vec3::Vec3;
use crate::visibility::{Visibility, checked_fraction};

/// The form factor from a differential receiver to a polygon, approximated
/// by [`point_to_disk`](crate::point_to_disk) over disks sampled across its
/// area, each weighted by the caller's visibility.
///
/// ```text
/// F ≈ Σⱼ sⱼ · Aⱼ · cos θr,j · cos θs,j · vis(p, cⱼ) / (π dⱼ² + Aⱼ)
/// ```
///
/// The polygon is fanned into triangles from its first vertex, and each
/// triangle cut into `subdivisions²` equal sub-triangles; disk `j` sits at a
/// sub-triangle's centroid `cⱼ` with its area `Aⱼ` and the polygon's normal.
/// `sⱼ = ±1` is the orientation of its fan triangle: all `+1` for a convex
/// polygon; a non-convex polygon's fan has negatively oriented triangles
/// whose disks are subtracted (their centroids may then lie outside the
/// polygon, and are queried there). Each disk with a non-zero geometric
/// term asks `visibility` once, which is how a ray tracer spends one ray per
/// disk; disks facing away or behind the receiver's tangent plane give 0
/// and are not queried.
///
/// This is the ray-tracing method the exact [`point_to_polygon`](crate::point_to_polygon)
/// improves on: use it when occlusion varies across the source. It converges to the exact value as
/// `subdivisions` grows (error roughly proportional to `1 / subdivisions²`
/// for a source in front of the tangent plane; the test suite checks 1 % at
/// `subdivisions = 8` on the unit square at height 1), and it shows corner
/// artefacts when the source is close to the receiver. It does not clip the
/// disks themselves to the tangent plane. With `|_, _| 1.0` or
/// [`Unoccluded`](crate::Unoccluded) it is the unoccluded approximation.
///
/// # Conventions
///
/// As for [`point_to_polygon`](crate::point_to_polygon): the front of the
/// source is the side from which its vertices run counter-clockwise; a
/// receiver behind it gets `0.0`.
///
/// # Errors
///
/// Those of [`point_to_polygon`](crate::point_to_polygon), plus
/// [`Error::ZeroSubdivisions`] for `subdivisions == 0`,
/// [`Error::TooManySubdivisions`] above [`MAX_SUBDIVISIONS`], and
/// [`Error::InvalidVisibility`] when the hook returns NaN or a value outside
/// `[0, 1]`.
///
/// # Cost
///
/// `(n − 2) · subdivisions²` disk evaluations for `n` vertices and as many
/// visibility queries, each disk about one
/// [`point_to_disk`](crate::point_to_disk) (`docs/firmware.md` gives its
/// instruction count), after an `O(n)` validation. At the cap, a
/// quad is 131 072 disks: bound `subdivisions` by what a watchdog allows.
/// The disks' sum is compensated (Kahan's summation), so its rounding
/// stays about `2ε` of the terms whatever their count: on a 10⁵-gon at 16
/// subdivisions (2.6e7 disks) the result is within 2.1e-4 of the exact
/// value, the method's own error, where a plain `f32` sum lost 2.5 %
/// (`cargo test --release --test many_vertices disk -- --nocapture`).
pub fn point_to_polygon_disks<V: Visibility + ?Sized>(
    receiver: Vec3,
    receiver_normal: Vec3,
    vertices: &[Vec3],
    subdivisions: u16,
    visibility: &mut V,
) -> Result<f32, Error> {
    sampled::<Libm>(
        receiver,
        receiver_normal,
        vertices,
        subdivisions,
        &mut Hook(visibility),
    )
}

/// The caller's hook behind a `dyn Visibility`: the sampling is compiled
/// once, not once per hook type (a second instance cost 4.3 KB on a
/// Cortex-M4F); the price is one indirect call per queried disk.
pub(crate) struct Hook<'a, V: Visibility + ?Sized>(pub(crate) &'a mut V);

impl<V: Visibility + ?Sized> Visibility for Hook<'_, V> {
    #[inline]
    fn visible_fraction(&mut self, receiver: Vec3, source: Vec3) -> f32 {
        self.0.visible_fraction(receiver, source)
    }
}

/// The largest `subdivisions` that [`point_to_polygon_disks`] accepts:
/// `256² = 65 536` disks per triangle of the fan. The disk sum's error
/// falls as `1 / subdivisions²`, so beyond this the visibility hook, not
/// the sampling, limits the accuracy, and the time per call (tens of
/// milliseconds on a host) becomes a watchdog risk on firmware.
pub const MAX_SUBDIVISIONS: u16 = 256;

/// The world-space point `w0 + a (w1 − w0) + b (w2 − w0)` of a triangle,
/// finite for any finite corners: formed from halved coordinates as
/// `(1 − a − b) w0 + a w1 + b w2` (no edge vector, which could overflow),
/// and kept within the corners' bounding box, which rounding at the very
/// top of the range could otherwise leave.
#[inline]
fn barycentric(w0: Vec3, w1: Vec3, w2: Vec3, a: f32, b: f32) -> Vec3 {
    let c = 1.0 - a - b;
    let one = |x0: f32, x1: f32, x2: f32| {
        let v = 2.0 * (c * (0.5 * x0) + a * (0.5 * x1) + b * (0.5 * x2));
        let (lo, hi) = (x0.min(x1).min(x2), x0.max(x1).max(x2));
        v.max(lo).min(hi)
    };
    Vec3::new(
        one(w0.x, w1.x, w2.x),
        one(w0.y, w1.y, w2.y),
        one(w0.z, w1.z, w2.z),
    )
}

/// The disk sampling, generic over the math backend.
#[inline(never)]
pub(crate) fn sampled<M: Backend>(
    receiver: Vec3,
    receiver_normal: Vec3,
    vertices: &[Vec3],
    subdivisions: u16,
    visibility: &mut dyn Visibility,
) -> Result<f32, Error> {
    check_vertices(vertices)?;
    if !receiver.is_finite() || !receiver_normal.is_finite() {
        return Err(Error::NonFinite);
    }
    let nr = unit::<M>(receiver_normal).ok_or(Error::ZeroNormal)?;
    let ns = polygon_normal::<M>(vertices)?;
    if subdivisions == 0 {
        return Err(Error::ZeroSubdivisions);
    }
    if subdivisions > MAX_SUBDIVISIONS {
        return Err(Error::TooManySubdivisions);
    }
    let frame = ReceiverFrame::new(receiver, vertices);
    let rel = |v: Vec3| frame.rel(v);
    if !frame.sees_front(ns, vertices) {
        return Ok(0.0);
    }

    let k = u32::from(subdivisions);
    let inv_k = 1.0 / f32::from(subdivisions);
    let count = f32::from(subdivisions) * f32::from(subdivisions);
    let Some((&w0, rest)) = vertices.split_first() else {
        return Err(Error::TooFewVertices);
    };
    let r0 = rel(w0);
    // Compensated: (n − 2) · subdivisions² terms (2.6e7 for a 10⁵-gon at
    // 16 subdivisions, where a plain f32 sum lost 2.5 %).
    let mut sum = KahanSum::new(0.0);
    for (&w1, &w2) in rest.iter().zip(rest.iter().skip(1)) {
        let (e1, e2) = (rel(w1) - r0, rel(w2) - r0);
        let t = e1.cross(e2);
        let orientation = if ns.dot(t) >= 0.0 { 1.0 } else { -1.0 };
        // Area of each sub-triangle, in the scaled frame.
        let area = 0.5 * length::<M>(t) / count;
        let mut disk = |a: f32, b: f32| -> Result<f32, Error> {
            let c = r0 + e1 * a + e2 * b;
            let m = c.max_abs();
            if !(m > 0.0) {
                return Ok(0.0);
            }
            // Finite unit normals and a non-zero separation: no error.
            let mut p = Pair::ZERO;
            let g = if cosines(&Vec3::ZERO, nr, &c, ns, area, &mut p) == 0 {
                p.disk::<M>(area)
            } else {
                0.0
            };
            if g == 0.0 {
                return Ok(0.0);
            }
            let center = barycentric(w0, w1, w2, a, b);
            Ok(g * checked_fraction(visibility.visible_fraction(receiver, center))?)
        };
        for i in 0..k {
            let row = k.saturating_sub(i);
            for j in 0..row {
                let (fi, fj) = (i as f32, j as f32);
                sum.add(orientation * disk((fi + 1.0 / 3.0) * inv_k, (fj + 1.0 / 3.0) * inv_k)?);
                if j.saturating_add(1) < row {
                    sum.add(
                        orientation * disk((fi + 2.0 / 3.0) * inv_k, (fj + 2.0 / 3.0) * inv_k)?,
                    );
                }
            }
        }
    }
    Ok(unit_interval(sum.value()))
}
