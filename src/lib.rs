//! Diffuse form factors (view factors) in `f32`, for radiosity, lighting
//! and radiative heat transfer, built to run inside firmware.
//!
//! `#![no_std]`, no allocation, no panics (and no `unsafe` but one `vsqrt`
//! instruction on hard-float ARM): every function
//! returns a finite value or an [`Error`].
//!
//! | function | computes |
//! |---|---|
//! | [`point_to_point`] | the differential kernel `cos θr cos θs / (π r²)`, zero when either side faces away |
//! | [`point_to_disk`] | the point-to-disk approximation `A cos θr cos θs / (π d² + A)` |
//! | [`point_to_disk_exact`] | the exact point-to-disk form factor, any orientation, clipped to the receiver's tangent plane |
//! | [`point_to_disk_visible`] | the same times the caller's visibility `vis(r, s)` |
//! | [`point_to_polygon`] | the exact point-to-polygon form factor (Lambert's contour sum), clipped to the receiver's tangent plane |
//! | [`point_to_polygon_disks`] | a polygon as disks sampled over its area, one visibility query each |
//! | [`clip_polygon`] | a polygon clipped to a half-space, into a fixed-capacity buffer |
//! | [`is_wholly_behind`], [`pair_is_culled`] | whether a pair of one-sided polygons can be skipped |
//! | [`with_visibility`] | an unoccluded form factor scaled by a coarse visibility estimate |
//!
//! # Conventions
//!
//! - **Normalisation.** Results are form factors in `[0, 1]`: the
//!   cosine-weighted fraction of the receiver's hemisphere that the source
//!   covers. A source filling the whole hemisphere gives 1. The quantity
//!   that some texts write "in [0-π] terms" is the *projected solid angle*,
//!   π times the form factor ([`projected_solid_angle`]). The illuminance at
//!   a point from a Lambertian source of uniform luminance `L` is
//!   `E = π · L · F`.
//! - **Normals** point out of their surface into the side that receives or
//!   emits, and need not be unit length: the crate normalises them. A zero
//!   normal is an error.
//! - **Polygons are one-sided.** A source emits from its front, the side
//!   from which its vertices run counter-clockwise (the right-hand-rule
//!   normal points out of the front). Reversing the vertex order turns the
//!   source away.
//! - **Dark is not an error.** A surface facing away, a source wholly behind
//!   the receiver's tangent plane, a receiver behind a source: `Ok(0.0)`,
//!   exactly. NaN or infinite input, zero normals, fewer than three
//!   vertices, zero area: `Err`.
//!
//! # Example
//!
//! ```
//! use formfactor::{point_to_polygon, Vec3};
//! // A 0.6 m square panel 2 m above a desk point, emitting downwards
//! // (counter-clockwise as seen from below).
//! let panel = [
//!     Vec3::new(-0.3, -0.3, 2.0),
//!     Vec3::new(-0.3, 0.3, 2.0),
//!     Vec3::new(0.3, 0.3, 2.0),
//!     Vec3::new(0.3, -0.3, 2.0),
//! ];
//! let f = point_to_polygon(Vec3::ZERO, Vec3::Z, &panel)?;
//! // Illuminance under a panel of luminance 3000 cd/m²:
//! let lux = core::f32::consts::PI * 3000.0 * f;
//! assert!(f > 0.02 && f < 0.03 && lux > 200.0);
//! # Ok::<(), formfactor::Error>(())
//! ```
//!
//! # Features
//!
//! - `micromath`: adds the `fast` module, the same functions on
//!   micromath's approximations (a few percent error). The default
//!   functions are unaffected.
//! - `defmt`: derives `defmt::Format` on the public types.

#![no_std]
// One `unsafe` block in the whole crate: the FPU square root on hard-float
// ARM (`math::hardware_sqrt`), measured to save 10–21 % per evaluation on a
// Cortex-M4F. Everything else is checked safe by this lint.
#![deny(unsafe_code)]
#![deny(missing_docs)]
#![deny(
    clippy::panic,
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::unreachable,
    clippy::todo,
    clippy::unimplemented
)]
// `clippy::arithmetic_side_effects` is left off: the crate's arithmetic is
// f32 (it flags every `Vec3` operator), and its few integer operations on
// exponents use saturating arithmetic.
//
// `!(x > 0.0)` is written on purpose throughout: it is true for NaN, so a
// NaN takes the same branch as the degenerate case it would come from.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod clip;
mod compensated;
mod cull;
mod disk_sampling;
mod error;
#[cfg(feature = "micromath")]
pub mod fast;
mod math;
mod plane;
mod point_to_disk;
mod point_to_disk_exact;
mod point_to_point;
mod point_to_polygon;
mod scale;
mod vec3;
mod visibility;

pub use clip::clip_polygon;
pub use cull::{is_wholly_behind, pair_is_culled};
pub use disk_sampling::point_to_polygon_disks;
pub use error::Error;
pub use plane::PLANARITY_TOLERANCE;
pub use point_to_disk::{point_to_disk, point_to_disk_visible};
pub use point_to_disk_exact::point_to_disk_exact;
pub use point_to_point::point_to_point;
pub use point_to_polygon::point_to_polygon;
pub use vec3::Vec3;
pub use visibility::{Unoccluded, Visibility, with_visibility};

/// The projected solid angle of a source, `π · F`: the quantity some texts
/// give "in [0-π] terms".
///
/// ```text
/// Ω⊥ = π · F,   F ∈ [0, 1]  ⇒  Ω⊥ ∈ [0, π]
/// ```
///
/// # Example
///
/// ```
/// assert_eq!(formfactor::projected_solid_angle(1.0), core::f32::consts::PI);
/// ```
#[inline]
#[must_use]
pub fn projected_solid_angle(form_factor: f32) -> f32 {
    core::f32::consts::PI * form_factor
}

// The README's code blocks are compiled and run as doc tests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
