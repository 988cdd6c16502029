//! Validation of a polygon and its supporting plane (shared by the polygon
//! form factor, the clip and the culling test).

use crate::compensated::difference;
use crate::error::Error;
use crate::math::Backend;
use crate::scale::{exponent_of, mul_pow2, unit};
use crate::vec3::Vec3;

/// How far from planar a polygon may be, relative to its extent.
///
/// A polygon is accepted when every vertex lies within
/// `PLANARITY_TOLERANCE · extent + 2⁻¹⁹ · max|coordinate|` of the plane
/// through its first vertex with its Newell normal, where `extent` is the
/// largest coordinate difference between a vertex and the first vertex.
/// The second term admits the rounding of the coordinates themselves, so a
/// planar polygon far from the origin is never refused. Within the
/// tolerance the contour sum is the form factor of a surface spanning the
/// contour, which differs from any nearby planar polygon's by the same
/// order as the non-planarity.
pub const PLANARITY_TOLERANCE: f32 = 1e-3;

/// Checks the vertex count and that every coordinate is finite.
#[inline]
pub(crate) fn check_vertices(vertices: &[Vec3]) -> Result<(), Error> {
    if vertices.len() < 3 {
        return Err(Error::TooFewVertices);
    }
    if vertices.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(Error::NonFinite)
    }
}

/// The largest absolute coordinate of a set of points.
#[inline]
pub(crate) fn max_abs_coordinate(vertices: &[Vec3]) -> f32 {
    vertices.iter().fold(0.0_f32, |m, v| m.max(v.max_abs()))
}

/// The power-of-two exponent that keeps differences of coordinates up to
/// `m` in magnitude from overflowing.
#[inline]
pub(crate) fn prescale_exponent(m: f32) -> i32 {
    if m > 1.0e38 { -2 } else { 0 }
}

/// The unit normal of a validated polygon (right-hand rule over its vertex
/// order: it points to the side from which the vertices run
/// counter-clockwise), or the reason the polygon has none.
///
/// Checks, in order: vertex count, finiteness, non-zero area, planarity.
pub(crate) fn polygon_normal<M: Backend>(vertices: &[Vec3]) -> Result<Vec3, Error> {
    check_vertices(vertices)?;
    let big = max_abs_coordinate(vertices);
    let pre = prescale_exponent(big);
    let Some(&first) = vertices.first() else {
        return Err(Error::TooFewVertices);
    };
    let origin = first.scaled_by_pow2(pre);
    let rel = |v: &Vec3| v.scaled_by_pow2(pre) - origin;
    let extent = vertices
        .iter()
        .fold(0.0_f32, |m, v| m.max(rel(v).max_abs()));
    if !(extent > 0.0) {
        return Err(Error::ZeroArea);
    }
    // Scale so that the extent lies in [1, 2).
    let k = exponent_of(extent).saturating_neg();
    let q = |v: &Vec3| rel(v).scaled_by_pow2(k);
    // Newell normal with q_0 = 0: twice the vector area.
    let mut area2 = Vec3::ZERO;
    let mut prev = Vec3::ZERO;
    for v in vertices.iter().skip(1) {
        let cur = q(v);
        area2 += prev.cross(cur);
        prev = cur;
    }
    let n = vertices.len() as f32;
    if !(area2.length() > 8.0 * n * f32::EPSILON) {
        return Err(Error::ZeroArea);
    }
    let Some(normal) = unit::<M>(area2) else {
        return Err(Error::ZeroArea);
    };
    // Planarity, in the scaled frame where the extent is in [1, 2).
    let scaled_extent = mul_pow2(extent, k);
    let coordinate_allowance = mul_pow2(big, pre.saturating_add(k)) * (1.0 / 524_288.0);
    let allowed = PLANARITY_TOLERANCE * scaled_extent + coordinate_allowance;
    if vertices.iter().all(|v| normal.dot(q(v)).abs() <= allowed) {
        Ok(normal)
    } else {
        Err(Error::NonPlanar)
    }
}

/// Receiver-relative coordinates `(v − p) · 2^k`, with the power of two
/// chosen so that the farthest vertex has its largest component in
/// `[1, 2)`: no product of two coordinates overflows or underflows, for any
/// finite input. Form factors are scale-free, so nothing needs undoing.
pub(crate) struct ReceiverFrame {
    pre: i32,
    post: i32,
    p: Vec3,
}

impl ReceiverFrame {
    /// The frame of `receiver` for a validated polygon.
    #[inline]
    pub(crate) fn new(receiver: Vec3, vertices: &[Vec3]) -> ReceiverFrame {
        let pre = prescale_exponent(max_abs_coordinate(vertices).max(receiver.max_abs()));
        let p = receiver.scaled_by_pow2(pre);
        let reach = vertices
            .iter()
            .fold(0.0_f32, |m, v| m.max((v.scaled_by_pow2(pre) - p).max_abs()));
        let post = exponent_of(reach).saturating_neg();
        ReceiverFrame { pre, post, p }
    }

    /// `v − p` in the frame.
    #[inline]
    pub(crate) fn rel(&self, v: Vec3) -> Vec3 {
        (v.scaled_by_pow2(self.pre) - self.p).scaled_by_pow2(self.post)
    }

    /// `v − p` in the frame, exactly, as `hi + lo` (`hi` is [`rel`](Self::rel)).
    #[inline]
    pub(crate) fn rel_split(&self, v: Vec3) -> (Vec3, Vec3) {
        let (hi, lo) = difference(v.scaled_by_pow2(self.pre), self.p);
        (hi.scaled_by_pow2(self.post), lo.scaled_by_pow2(self.post))
    }

    /// The edge vector `b − a` in the frame, exactly, as `hi + lo` (`hi` is
    /// [`edge`](Self::edge)).
    #[inline]
    pub(crate) fn edge_split(&self, a: Vec3, b: Vec3) -> (Vec3, Vec3) {
        let (hi, lo) = difference(b.scaled_by_pow2(self.pre), a.scaled_by_pow2(self.pre));
        (hi.scaled_by_pow2(self.post), lo.scaled_by_pow2(self.post))
    }

    /// The edge vector `b − a` in the frame, taken from the input
    /// coordinates (not from `rel(b) − rel(a)`, which would carry the
    /// rounding of both differences).
    #[inline]
    pub(crate) fn edge(&self, a: Vec3, b: Vec3) -> Vec3 {
        (b.scaled_by_pow2(self.pre) - a.scaled_by_pow2(self.pre)).scaled_by_pow2(self.post)
    }

    /// Whether the receiver is strictly in front of a one-sided polygon
    /// with unit normal `source_normal` (the sign of the normal's dot
    /// product with `p − v`, summed over the vertices).
    #[inline]
    pub(crate) fn sees_front(&self, source_normal: Vec3, vertices: &[Vec3]) -> bool {
        let side: f32 = vertices
            .iter()
            .map(|&v| source_normal.dot(self.rel(v)))
            .sum();
        side < 0.0
    }
}
