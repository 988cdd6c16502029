//! Validation of a polygon and its supporting plane (shared by the polygon
//! form factor, the clip and the culling test).

use crate::compensated::difference;
use crate::error::Error;
use crate::math::Backend;
use crate::scale::{exponent_of, mul_pow2, normal_pow2};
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

/// The largest absolute component of a finite vector (no NaN handling:
/// callers have checked finiteness).
#[inline]
fn max_abs_finite(v: Vec3) -> f32 {
    let (x, y, z) = (v.x.abs(), v.y.abs(), v.z.abs());
    let m = if x > y { x } else { y };
    if z > m { z } else { m }
}

/// A validated polygon's supporting plane: its unit normal (right-hand rule
/// over the vertex order: it points to the side from which the vertices run
/// counter-clockwise) and what is needed to test the planarity of vertices.
pub(crate) struct Plane {
    /// The unit normal.
    pub(crate) normal: Vec3,
    /// The first vertex, prescaled.
    origin: Vec3,
    /// `2^pre`: 1, or 1/4 for coordinates beyond 1e38.
    pub(crate) pre_factor: f32,
    /// The exponent that brings the extent into [1, 2), and `2^k` when
    /// it is a normal `f32`.
    k: i32,
    k_factor: Option<f32>,
    /// The planarity allowance, in the scaled frame.
    allowed: f32,
}

/// The first look at a polygon's vertices: their count and finiteness,
/// the largest coordinate and the extent, in one pass.
pub(crate) struct Scan {
    /// The largest absolute coordinate.
    pub(crate) big: f32,
    /// `2^pre`: 1, or 1/4 when coordinate differences overflow.
    pre_factor: f32,
    /// The largest coordinate difference from the first vertex (as
    /// measured with the prescale of `big`).
    extent: f32,
    /// The largest coordinate difference from the receiver
    /// ([`Scan::seen_from`]; 0 from [`Scan::of`]), unscaled: infinite when
    /// a difference overflows.
    pub(crate) reach: f32,
}

impl Scan {
    /// Checks, in order, the vertex count and finiteness.
    pub(crate) fn of(vertices: &[Vec3]) -> Result<Scan, Error> {
        Scan::measure::<false>(vertices, Vec3::ZERO)
    }

    /// [`Scan::of`], also measuring the reach from a finite `receiver`
    /// for [`ReceiverFrame::new`] in the same pass.
    pub(crate) fn seen_from(vertices: &[Vec3], receiver: Vec3) -> Result<Scan, Error> {
        Scan::measure::<true>(vertices, receiver)
    }

    #[inline(always)]
    fn measure<const REACH: bool>(vertices: &[Vec3], receiver: Vec3) -> Result<Scan, Error> {
        let Some((&first, rest)) = vertices.split_first() else {
            return Err(Error::TooFewVertices);
        };
        if rest.len() < 2 {
            return Err(Error::TooFewVertices);
        }
        let (mut finite, mut big, mut extent) = (first.is_finite(), max_abs_finite(first), 0.0_f32);
        let mut reach = if REACH {
            max_abs_finite(first - receiver)
        } else {
            0.0
        };
        for &v in rest {
            finite &= v.is_finite();
            let b = max_abs_finite(v);
            let d = max_abs_finite(v - first);
            if b > big {
                big = b;
            }
            if d > extent {
                extent = d;
            }
            if REACH {
                let r = max_abs_finite(v - receiver);
                if r > reach {
                    reach = r;
                }
            }
        }
        if !finite {
            return Err(Error::NonFinite);
        }
        // Prescale only when a difference overflowed: a prescale would round
        // subnormal coordinates.
        let mut pre_factor = 1.0;
        if !extent.is_finite() {
            pre_factor = 0.25;
            let origin = first * pre_factor;
            extent = rest.iter().fold(0.0_f32, |m, &v| {
                m.max(max_abs_finite(v * pre_factor - origin))
            });
        }
        Ok(Scan {
            big,
            pre_factor,
            extent,
            reach,
        })
    }

    /// The polygon's plane; checks that it has a non-zero area (planarity
    /// is [`Plane::holds`]).
    pub(crate) fn plane<M: Backend>(&self, vertices: &[Vec3]) -> Result<Plane, Error> {
        let Some((&first, rest)) = vertices.split_first() else {
            return Err(Error::TooFewVertices);
        };
        let (big, extent, pre_factor) = (self.big, self.extent, self.pre_factor);
        if !(extent > 0.0) {
            return Err(Error::ZeroArea);
        }
        let pre: i32 = if pre_factor == 1.0 { 0 } else { -2 };
        // Scale so that the extent lies in [1, 2).
        let k = exponent_of(extent).saturating_neg();
        let k_factor = normal_pow2(k);
        let origin = first * pre_factor;
        let mut plane = Plane {
            normal: Vec3::ZERO,
            origin,
            pre_factor,
            k,
            k_factor,
            allowed: 0.0,
        };
        // Newell normal with q_0 = 0: twice the vector area (with a normal
        // scale factor, applied without the per-vertex test).
        let area2 = match k_factor {
            Some(f) => newell(rest, |v| (v * pre_factor - origin) * f),
            None => newell(rest, |v| plane.q(v)),
        };
        // With the extent in [1, 2), |area2| ≤ 8 n: no overflow. A vector
        // area above `8 n ε` is far above the rounding of its own sum; below
        // it (slivers, long strips) the rounding bound decides.
        let n = vertices.len() as f32;
        let len = M::sqrt(area2.length_squared());
        if !(len > 8.0 * n * f32::EPSILON) {
            let magnitude = match k_factor {
                Some(f) => newell_magnitude(rest, |v| (v * pre_factor - origin) * f),
                None => newell_magnitude(rest, |v| plane.q(v)),
            };
            if !has_area(len, magnitude, n) {
                return Err(Error::ZeroArea);
            }
        }
        plane.normal = area2 / len;
        // The planarity allowance, in the scaled frame where the extent is
        // in [1, 2).
        let scaled_extent = mul_pow2(extent, k);
        let coordinate_allowance = mul_pow2(big, pre.saturating_add(k)) * (1.0 / 524_288.0);
        plane.allowed = PLANARITY_TOLERANCE * scaled_extent + coordinate_allowance;
        Ok(plane)
    }
}

/// `Σ qᵢ × qᵢ₊₁` over `0, q(v₁), …, q(vₖ)`: twice the vector area of a
/// polygon whose first vertex maps to the origin.
#[inline(always)]
fn newell(rest: &[Vec3], q: impl Fn(Vec3) -> Vec3) -> Vec3 {
    let mut area2 = Vec3::ZERO;
    let mut prev = Vec3::ZERO;
    for &v in rest {
        let cur = q(v);
        area2 += prev.cross(cur);
        prev = cur;
    }
    area2
}

/// The magnitudes of the Newell sum's products: the vector whose
/// components are `Σ (|a_y b_z| + |a_z b_y|)`, … over the same terms as
/// [`newell`]. The rounding error of that sum (and of the differences
/// `qᵢ` it is made of) is below `(n + 3) ε` times its length.
#[cold]
#[inline(never)]
fn newell_magnitude(rest: &[Vec3], q: impl Fn(Vec3) -> Vec3) -> f32 {
    let mut sum = Vec3::ZERO;
    let mut prev = Vec3::ZERO;
    for &v in rest {
        let cur = q(v);
        let (a, b) = (prev.abs(), cur.abs());
        sum += Vec3::new(
            a.y * b.z + a.z * b.y,
            a.z * b.x + a.x * b.z,
            a.x * b.y + a.y * b.x,
        );
        prev = cur;
    }
    sum.x + sum.y + sum.z
}

/// The zero-area criterion: a polygon has an area when the length of its
/// computed vector area `len` exceeds the rounding bound of its own
/// computation, `(n + 3) ε · magnitude` (n vertices, `magnitude` from
/// [`newell_magnitude`], in the frame where the extent is in [1, 2)), and
/// `2⁻¹⁰⁰`, which keeps the products that follow clear of the subnormals.
#[inline]
fn has_area(len: f32, magnitude: f32, n: f32) -> bool {
    const TINY: f32 = 7.888_609e-31; // 2^-100
    len > (n + 3.0) * f32::EPSILON * magnitude && len > TINY
}

impl Plane {
    /// `v − v₀`, prescaled and scaled so that the extent is in [1, 2).
    #[inline]
    fn q(&self, v: Vec3) -> Vec3 {
        let d = v * self.pre_factor - self.origin;
        match self.k_factor {
            Some(f) => d * f,
            None => d.scaled_by_pow2(self.k),
        }
    }

    /// [`holds`](Self::holds) with the scale factor `2^k` fixed, when it is
    /// a normal `f32`: the same arithmetic without the per-call test, for
    /// a loop over the vertices.
    #[inline]
    pub(crate) fn scaled_holds(&self) -> Option<impl Fn(Vec3) -> bool> {
        let (pre, origin, normal, allowed) =
            (self.pre_factor, self.origin, self.normal, self.allowed);
        self.k_factor
            .map(move |k| move |v: Vec3| normal.dot((v * pre - origin) * k).abs() <= allowed)
    }

    /// Whether `v` lies within the planarity tolerance of the plane.
    #[inline]
    pub(crate) fn holds(&self, v: Vec3) -> bool {
        self.normal.dot(self.q(v)).abs() <= self.allowed
    }
}

/// The unit normal of a validated polygon, or the reason the polygon has
/// none. Checks, in order: vertex count, finiteness, non-zero area,
/// planarity.
pub(crate) fn polygon_normal<M: Backend>(vertices: &[Vec3]) -> Result<Vec3, Error> {
    let plane = Scan::of(vertices)?.plane::<M>(vertices)?;
    if vertices.iter().all(|&v| plane.holds(v)) {
        Ok(plane.normal)
    } else {
        Err(Error::NonPlanar)
    }
}

/// Receiver-relative coordinates `(v − p) · 2^k`, with the power of two
/// chosen so that the farthest vertex has its largest component in
/// `[1, 2)`: no product of two coordinates overflows or underflows, for any
/// finite input. Form factors are scale-free, so nothing needs undoing.
pub(crate) struct ReceiverFrame {
    post: i32,
    /// `2^pre` (1 or 1/4).
    pre_factor: f32,
    /// `2^post`, when it is a normal `f32` (all but subnormal reaches).
    post_factor: Option<f32>,
    p: Vec3,
}

impl ReceiverFrame {
    /// The frame of a finite `receiver` for validated vertices.
    #[inline]
    pub(crate) fn new(receiver: Vec3, vertices: &[Vec3]) -> ReceiverFrame {
        let reach = vertices
            .iter()
            .fold(0.0_f32, |m, &v| m.max(max_abs_finite(v - receiver)));
        ReceiverFrame::with_reach(receiver, vertices, reach)
    }

    /// [`ReceiverFrame::new`] given the unscaled reach
    /// ([`Scan::seen_from`]).
    #[inline]
    pub(crate) fn with_reach(receiver: Vec3, vertices: &[Vec3], reach: f32) -> ReceiverFrame {
        let reach_with = |f: f32| {
            let p = receiver * f;
            vertices
                .iter()
                .fold(0.0_f32, |m, &v| m.max(max_abs_finite(v * f - p)))
        };
        // Prescale only when a difference overflows: a prescale would round
        // subnormal coordinates.
        let mut pre_factor = 1.0;
        let mut reach = reach;
        if !reach.is_finite() {
            pre_factor = 0.25;
            reach = reach_with(0.25);
        }
        let p = receiver * pre_factor;
        let post = exponent_of(reach).saturating_neg();
        let post_factor = normal_pow2(post);
        ReceiverFrame {
            post,
            pre_factor,
            post_factor,
            p,
        }
    }

    /// Scales a prescaled difference into the frame.
    #[inline(always)]
    fn post(&self, v: Vec3) -> Vec3 {
        match self.post_factor {
            Some(f) => v * f,
            None => v.scaled_by_pow2(self.post),
        }
    }

    /// `(2^pre, 2^post, p · 2^pre)` when `2^post` is a normal `f32` (every
    /// frame but those of subnormal reaches): [`rel`](Self::rel) is then
    /// `(v · 2^pre − p · 2^pre) · 2^post` and [`edge`](Self::edge)
    /// `(b · 2^pre − a · 2^pre) · 2^post`, which a loop can apply without
    /// the per-call test.
    #[inline]
    pub(crate) fn factors(&self) -> Option<(f32, f32, Vec3)> {
        self.post_factor.map(|f| (self.pre_factor, f, self.p))
    }

    /// [`rel`](Self::rel) with the [`factors`](Self::factors) fixed, when
    /// `2^post` is a normal `f32`.
    #[inline]
    pub(crate) fn scaled_rel(&self) -> Option<impl Fn(Vec3) -> Vec3> {
        self.factors()
            .map(|(pre, post, p)| move |v: Vec3| (v * pre - p) * post)
    }

    /// `v − p` in the frame.
    #[inline(always)]
    pub(crate) fn rel(&self, v: Vec3) -> Vec3 {
        self.post(v * self.pre_factor - self.p)
    }

    /// `v − p` in the frame, exactly, as `hi + lo` (`hi` is [`rel`](Self::rel)).
    #[inline]
    pub(crate) fn rel_split(&self, v: Vec3) -> (Vec3, Vec3) {
        let (hi, lo) = difference(v * self.pre_factor, self.p);
        (self.post(hi), self.post(lo))
    }

    /// The edge vector `b − a` in the frame, exactly, as `hi + lo` (`hi` is
    /// [`edge`](Self::edge)).
    #[inline]
    pub(crate) fn edge_split(&self, a: Vec3, b: Vec3) -> (Vec3, Vec3) {
        let (hi, lo) = difference(b * self.pre_factor, a * self.pre_factor);
        (self.post(hi), self.post(lo))
    }

    /// The edge vector `b − a` in the frame, taken from the input
    /// coordinates (not from `rel(b) − rel(a)`, which would carry the
    /// rounding of both differences).
    #[inline(always)]
    pub(crate) fn edge(&self, a: Vec3, b: Vec3) -> Vec3 {
        self.post(b * self.pre_factor - a * self.pre_factor)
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
