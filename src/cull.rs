//! Culling: is one polygon wholly behind another?

use crate::error::{Argument, Error, LocatedError};
use crate::math::Libm;
use crate::plane::{check_vertices, polygon_normal};
use crate::vec3::Vec3;

/// Whether every vertex of `polygon` lies on or behind the plane of
/// `reference`.
///
/// ```text
/// wholly behind  ⇔  N · (v − r₀) ≤ 0 for every vertex v of polygon
///     N = right-hand-rule normal of reference, r₀ its first vertex
/// ```
///
/// The front of `reference` is the side its right-hand-rule normal points
/// to (the side from which its vertices run counter-clockwise), as for the
/// sources of [`point_to_polygon`](crate::point_to_polygon). When the
/// answer is `true`, nothing on `polygon` sees the front of `reference`, so
/// no energy passes between them in either direction; see
/// [`pair_is_culled`] for the test that a radiosity solver runs per pair.
/// Vertices exactly in the plane count as behind, so a polygon that only
/// touches the plane is culled.
///
/// # Errors
///
/// A [`LocatedError`] naming the argument, in this order:
/// [`Error::TooFewVertices`] and [`Error::NonFinite`] for `polygon`
/// ([`Argument::Polygon`]); then [`Error::TooFewVertices`],
/// [`Error::NonFinite`], [`Error::ZeroArea`] and [`Error::NonPlanar`] for
/// `reference` ([`Argument::Reference`]), which must have a plane. The
/// index is `None`.
pub fn is_wholly_behind(polygon: &[Vec3], reference: &[Vec3]) -> Result<bool, LocatedError> {
    check_vertices(polygon).map_err(|e| LocatedError::whole(e, Argument::Polygon))?;
    let normal = polygon_normal::<Libm>(reference)
        .map_err(|e| LocatedError::whole(e, Argument::Reference))?;
    let Some(&origin) = reference.first() else {
        return Err(LocatedError::whole(
            Error::TooFewVertices,
            Argument::Reference,
        ));
    };
    Ok(behind_plane(polygon, normal, origin))
}

/// Whether every vertex of `polygon` lies on or behind the plane through
/// `origin` with unit normal `normal` (a validated polygon's
/// [`polygon_normal`] and first vertex): the test of [`is_wholly_behind`],
/// for callers that computed the plane once.
pub(crate) fn behind_plane(polygon: &[Vec3], normal: Vec3, origin: Vec3) -> bool {
    // Prescale only if a difference overflows (a prescale would round
    // subnormal coordinates).
    let overflows = polygon.iter().any(|&v| !normal.dot(v - origin).is_finite());
    if !overflows {
        return polygon.iter().all(|&v| normal.dot(v - origin) <= 0.0);
    }
    let o = origin.scaled_by_pow2(-2);
    polygon
        .iter()
        .all(|v| normal.dot(v.scaled_by_pow2(-2) - o) <= 0.0)
}

/// Whether a pair of one-sided polygons can be skipped: either one is wholly
/// behind the other ([`is_wholly_behind`] in both directions). The test is
/// symmetric: the names `receiver` and `source` only say which argument an
/// error is about.
///
/// Two one-sided surfaces exchange energy only if each is at least partly
/// in front of the other. When this returns `true`, the form factors between
/// `a` and `b` are zero both ways. When it returns `false` they may still be
/// zero (occlusion is the caller's), but the pair needs evaluating, with
/// the per-evaluation orientation checks that the point functions make.
///
/// # Errors
///
/// Those of [`is_wholly_behind`], for both polygons as reference, as a
/// [`LocatedError`] naming [`Argument::Receiver`] or [`Argument::Source`]
/// (index `None`): first [`Error::TooFewVertices`] and
/// [`Error::NonFinite`] for `receiver`, then the four errors of a
/// reference ([`Error::TooFewVertices`], [`Error::NonFinite`],
/// [`Error::ZeroArea`], [`Error::NonPlanar`]) for `source`, then
/// [`Error::ZeroArea`] and [`Error::NonPlanar`] for `receiver`.
pub fn pair_is_culled(receiver: &[Vec3], source: &[Vec3]) -> Result<bool, LocatedError> {
    let name = |e: LocatedError, polygon, reference| {
        let argument = if e.argument == Argument::Polygon {
            polygon
        } else {
            reference
        };
        LocatedError::whole(e.error, argument)
    };
    // Both directions are evaluated, so that an invalid `source` is
    // reported even when `receiver` is already known to be behind it.
    let r_behind_s = is_wholly_behind(receiver, source)
        .map_err(|e| name(e, Argument::Receiver, Argument::Source))?;
    let s_behind_r = is_wholly_behind(source, receiver)
        .map_err(|e| name(e, Argument::Source, Argument::Receiver))?;
    Ok(r_behind_s || s_behind_r)
}
