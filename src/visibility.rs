//! Visibility: the caller's hook, and how to apply it coarsely.
//!
//! The crate knows nothing of the scene's occluders. Visibility comes from
//! the caller in one of two ways:
//!
//! - **Per evaluation.** [`point_to_disk_visible`](crate::point_to_disk_visible)
//!   and [`point_to_polygon_disks`](crate::point_to_polygon_disks) ask a
//!   [`Visibility`] hook for `vis(r, s)` at each disk they evaluate: one
//!   query (typically one shadow ray) per disk.
//! - **Coarsely.** Compute the unoccluded form factor once, exactly, with
//!   [`point_to_polygon`](crate::point_to_polygon), estimate the visible
//!   fraction of the source separately (a few rays, a shadow map, a cached
//!   value per patch pair, at whatever resolution the scene needs), and
//!   combine the two with [`with_visibility`]. Visibility may then be
//!   sampled far more coarsely than the form factor is computed, and the
//!   form factor keeps its exact geometry where nothing occludes.

use crate::error::Error;
use crate::vec3::Vec3;

/// A source of visibility between two points.
///
/// `visible_fraction(receiver, source)` returns the fraction of the segment
/// between the two points, or of whatever neighbourhood the caller chooses,
/// that is unoccluded: `1.0` fully visible, `0.0` fully blocked. Values
/// outside `[0, 1]` or NaN are reported as [`Error::InvalidVisibility`] by
/// the functions that ask.
///
/// Implemented for every closure `FnMut(Vec3, Vec3) -> f32`, so a ray caster
/// plugs in as `|r, s| if scene.blocked(r, s) { 0.0 } else { 1.0 }`.
pub trait Visibility {
    /// The visible fraction between `receiver` and `source`, in `[0, 1]`.
    fn visible_fraction(&mut self, receiver: Vec3, source: Vec3) -> f32;
}

impl<F: FnMut(Vec3, Vec3) -> f32> Visibility for F {
    #[inline]
    fn visible_fraction(&mut self, receiver: Vec3, source: Vec3) -> f32 {
        self(receiver, source)
    }
}

/// Visibility for an empty scene: every query returns `1.0`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Unoccluded;

impl Visibility for Unoccluded {
    #[inline]
    fn visible_fraction(&mut self, _receiver: Vec3, _source: Vec3) -> f32 {
        1.0
    }
}

/// Accepts a visible fraction in `[0, 1]`.
#[inline]
pub(crate) fn checked_fraction(v: f32) -> Result<f32, Error> {
    if (0.0..=1.0).contains(&v) {
        Ok(v)
    } else {
        Err(Error::InvalidVisibility)
    }
}

/// Scales an unoccluded form factor by a separately estimated visible
/// fraction: the coarse way of applying visibility.
///
/// ```text
/// F_visible = F · vis,   F ∈ [0, 1],  vis ∈ [0, 1]
/// ```
///
/// Exact when the occluded part of the source carries the same share of the
/// form factor as of the visibility estimate; in general an approximation
/// whose quality is that of the visibility estimate.
///
/// # Errors
///
/// [`Error::OutOfRange`] when `form_factor` is NaN or not in `[0, 1]` (it
/// did not come from this crate), [`Error::InvalidVisibility`] when
/// `visible_fraction` is NaN or outside `[0, 1]`.
///
/// # Example
///
/// ```
/// use formfactor::{point_to_polygon, with_visibility, Vec3};
/// let quad = [
///     Vec3::new(-0.5, -0.5, 1.0),
///     Vec3::new(-0.5, 0.5, 1.0),
///     Vec3::new(0.5, 0.5, 1.0),
///     Vec3::new(0.5, -0.5, 1.0),
/// ];
/// let f = point_to_polygon(Vec3::ZERO, Vec3::Z, &quad)?;
/// // Say 3 of 4 shadow rays towards the quad got through.
/// let seen = with_visibility(f, 0.75)?;
/// assert!((seen - 0.75 * f).abs() < 1e-7);
/// # Ok::<(), formfactor::Error>(())
/// ```
#[inline]
pub fn with_visibility(form_factor: f32, visible_fraction: f32) -> Result<f32, Error> {
    if !(0.0..=1.0).contains(&form_factor) {
        return Err(Error::OutOfRange);
    }
    Ok(form_factor * checked_fraction(visible_fraction)?)
}
