//! The exact form factor from a differential receiver to a planar polygon.
//!
//! Method: Lambert's contour integral (J. H. Lambert, *Photometria*, 1760;
//! in radiosity form in Cohen & Wallace, *Radiosity and Realistic Image
//! Synthesis*, 1993, and Baum, Rushmeier & Winget, "Improving radiosity
//! solutions through the use of analytically determined form factors",
//! SIGGRAPH 1989), with the source first clipped to the receiver's tangent
//! plane. Each edge angle is `atan2(|r_a × e|, r_a · r_b)` on the edge
//! vector `e = v_b − v_a` taken from the input coordinates, never `acos`.

use core::f32::consts::PI;

use crate::error::Error;
use crate::math::{Backend, Libm};
use crate::plane::{ReceiverFrame, check_vertices, polygon_normal};
use crate::scale::{length, unit};
use crate::vec3::Vec3;

/// The form factor from a differential area at `receiver` to a planar
/// polygon, exact up to `f32` rounding.
///
/// ```text
/// F = −(1 / 2π) · Σᵢ θᵢ · (n · ĉᵢ)
///     rᵢ = vᵢ − p,  cᵢ = rᵢ × rᵢ₊₁,  θᵢ = ∠(rᵢ, rᵢ₊₁) = atan2(|cᵢ|, rᵢ · rᵢ₊₁)
/// ```
///
/// summed over the edges of the part of the polygon in front of the
/// receiver's tangent plane `n · (x − p) ≥ 0`. `F` is the cosine-weighted
/// fraction of the receiver's hemisphere that the polygon covers; multiply
/// by π for the projected solid angle ([`projected_solid_angle`](crate::projected_solid_angle)).
///
/// # Conventions
///
/// - `receiver_normal` points out of the receiving surface, into the
///   hemisphere that receives. It need not be unit length.
/// - The source is one-sided. Its front, the emitting side, is the side from
///   which its vertices run counter-clockwise (the right-hand-rule normal of
///   the vertex list points out of the front). A receiver behind the
///   source's plane, or in it, gets exactly `0.0`.
/// - A source partly behind the receiver's tangent plane is clipped to it
///   (streamed into the sum, no buffer); a source wholly on or behind the
///   plane gets exactly `0.0`.
/// - Any simple planar polygon works, convex or not, with any number of
///   vertices ≥ 3. The sign of the result comes from the geometry; the sum
///   is never passed through `abs()`.
///
/// # Errors
///
/// In this order: [`Error::TooFewVertices`] for fewer than three vertices;
/// [`Error::NonFinite`] for a NaN or infinite coordinate;
/// [`Error::ZeroNormal`] for a zero `receiver_normal`; [`Error::ZeroArea`]
/// for vertices that enclose no area; [`Error::NonPlanar`] beyond
/// [`PLANARITY_TOLERANCE`](crate::PLANARITY_TOLERANCE).
///
/// # Accuracy
///
/// The result is in `[0, 1]` for every valid input, and finite at every
/// coordinate scale (power-of-two prescaling: scaling a scene by `2^k`
/// gives bit-identical results). Measured by `tests/point_to_polygon.rs`
/// and `tests/properties.rs` against an independent `f64` oracle on the
/// same `f32` inputs (`cargo test --release --test point_to_polygon --
/// --nocapture` prints the figures):
///
/// - published closed-form cases: within `2e-6` relative (or `1e-9`
///   absolute below `1e-3`);
/// - well-conditioned poses, where the contour terms' magnitudes sum to at
///   most `8 F` (sources in front of the receiver, and most straddling
///   ones): within `1e-5` relative (or `1e-9` absolute below `1e-3`);
///   measured worst `9.2e-7` on 1970 random poses;
/// - ill-conditioned poses (slivers just above the tangent plane, sources
///   seen nearly edge-on, where the terms cancel): within
///   `max(64 ε (mass + sensitivity), 1e-8)` absolute, where `mass` is the
///   sum of the terms' magnitudes and `sensitivity` the effect of rounding
///   the inputs; measured worst `3.9e-8` absolute on 1030 random poses.
///
/// The error grows for sources far smaller than their distance
/// (cancellation in the sum, about `ε · distance / size` relative).
///
/// # Example
///
/// ```
/// use formfactor::{point_to_polygon, Vec3};
/// // A unit square one unit above the receiver, listed counter-clockwise
/// // as seen from the receiver.
/// let square = [
///     Vec3::new(-0.5, -0.5, 1.0),
///     Vec3::new(-0.5, 0.5, 1.0),
///     Vec3::new(0.5, 0.5, 1.0),
///     Vec3::new(0.5, -0.5, 1.0),
/// ];
/// let f = point_to_polygon(Vec3::ZERO, Vec3::Z, &square)?;
/// assert!((f - 0.239_456_47).abs() < 1e-6);
/// # Ok::<(), formfactor::Error>(())
/// ```
#[inline]
pub fn point_to_polygon(
    receiver: Vec3,
    receiver_normal: Vec3,
    vertices: &[Vec3],
) -> Result<f32, Error> {
    form_factor::<Libm>(receiver, receiver_normal, vertices)
}

/// The contour sum, generic over the math backend.
pub(crate) fn form_factor<M: Backend>(
    receiver: Vec3,
    receiver_normal: Vec3,
    vertices: &[Vec3],
) -> Result<f32, Error> {
    check_vertices(vertices)?;
    if !receiver.is_finite() || !receiver_normal.is_finite() {
        return Err(Error::NonFinite);
    }
    let n = unit::<M>(receiver_normal).ok_or(Error::ZeroNormal)?;
    let source_normal = polygon_normal::<M>(vertices)?;

    // Receiver-relative coordinates, prescaled by powers of two.
    let frame = ReceiverFrame::new(receiver, vertices);
    let rel = |v: Vec3| frame.rel(v);

    // One-sided source: the receiver must be strictly in front of its plane.
    if !frame.sees_front(source_normal, vertices) {
        return Ok(0.0);
    }

    // Heights above the tangent plane; start the clip at the highest vertex.
    let mut start = 0_usize;
    let mut top = f32::NEG_INFINITY;
    for (i, &v) in vertices.iter().enumerate() {
        let h = n.dot(rel(v));
        if h > top {
            top = h;
            start = i;
        }
    }
    if !(top > 0.0) {
        return Ok(0.0);
    }
    let Some((head, tail)) = vertices.split_at_checked(start) else {
        return Ok(0.0);
    };
    let ordered = || tail.iter().chain(head.iter()).copied();
    let next = ordered().skip(1).chain(ordered().take(1));

    let mut sum = 0.0_f32;
    let mut exit: Option<Vec3> = None;
    for (a, b) in ordered().zip(next) {
        let (ra, rb) = (rel(a), rel(b));
        let (ha, hb) = (n.dot(ra), n.dot(rb));
        let (a_in, b_in) = (ha >= 0.0, hb >= 0.0);
        if !a_in && !b_in {
            continue;
        }
        let e = frame.edge(a, b);
        let c = ra.cross(e);
        let cl = length::<M>(c);
        // The cosine between the receiver normal and the edge's plane
        // normal, oriented so that a front-facing source sums positive.
        let w = if cl > 0.0 { -n.dot(c) / cl } else { 0.0 };
        if a_in && b_in {
            sum += M::atan2(cl, ra.dot(rb)) * w;
        } else if a_in {
            // Leaves the half-space at x = a + t·e; the sub-edge a→x keeps
            // the direction of c.
            let t = ha / (ha - hb);
            let rx = ra + e * t;
            sum += M::atan2(t * cl, ra.dot(rx)) * w;
            exit = Some(rx);
        } else {
            // Enters at y = b − s·e.
            let s = hb / (hb - ha);
            let ry = rb - e * s;
            sum += M::atan2(s * cl, ry.dot(rb)) * w;
            // The horizon edge x→y lies in the tangent plane, so its plane
            // normal is ±n exactly: its term is minus the signed angle.
            if let Some(rx) = exit.take() {
                sum -= M::atan2(n.dot(rx.cross(ry)), rx.dot(ry));
            }
        }
    }
    Ok(unit_interval(sum * (0.5 / PI)))
}

/// Clamps a form factor that rounding pushed just outside `[0, 1]`.
#[inline]
#[allow(clippy::manual_clamp)] // `clamp` would pass a NaN through; this maps it to 0.
pub(crate) fn unit_interval(f: f32) -> f32 {
    // Rounding can push a sum a few ulp outside [0, 1]. The clamp cannot
    // hide a sign error: a wrong sign gives a large negative sum, which the
    // tests catch as a wrong 0. (`max` would also map a NaN to 0; no path
    // produces one for finite input.)
    f.max(0.0).min(1.0)
}
