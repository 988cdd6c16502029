//! Diffuse form factors (view factors) in `f32`, for radiosity, lighting
//! and radiative heat transfer, built to run inside firmware.
//!
//! `#![no_std]`, no allocation, no panics (and no `unsafe` but the
//! hardware square root and fused multiply-add: `vsqrt` and `vfnms`
//! instructions on hard-float ARM, the `sqrtss` intrinsic on x86-64 and
//! `vfmsub` where the `fma` target feature is on): every function
//! returns a finite value or an [`Error`] (from the functions over many
//! polygons or receivers, over two polygons, or over a polygon and
//! occluders, a [`LocatedError`]: the error, the argument and the index of
//! the input it concerns, such as `source` or `occluders[2]`).
//!
//! | function | computes |
//! |---|---|
//! | [`point_to_point`] | the differential kernel `cos θr cos θs / (π r²)`, zero when either side faces away |
//! | [`point_to_disk`] | the point-to-disk approximation `A cos θr cos θs / (π d² + A)` |
//! | [`point_to_disk_exact`] | the exact point-to-disk form factor, any orientation, clipped to the receiver's tangent plane |
//! | [`point_to_disk_visible`] | the same times the caller's visibility `vis(r, s)` |
//! | [`point_to_polygon`] | the exact point-to-polygon form factor (Lambert's contour sum), clipped to the receiver's tangent plane |
//! | [`point_to_polygon_occluded`] | the same with opaque occluders in the way: the exact shadowed factor (the source minus the occluders' shadows, by polygon booleans in fixed capacity) |
//! | [`OccluderTree`], [`segment_is_blocked`], [`Obstruction`] | many occluders in a caller's buffer; the segment test, and it as a [`Visibility`] |
//! | [`point_to_polygon_many`] | the same for one source and many receivers (a map or a form-factor row), in vector lanes |
//! | [`point_to_polygon_disks`] | a polygon as disks sampled over its area, one visibility query each |
//! | [`polygon_to_polygon`], [`polygon_to_polygon_with`] | the form factor between two polygons (adaptive quadrature of the exact point factor over the receiver), with an error estimate |
//! | [`polygon_to_polygon_occluded`], [`polygon_to_polygon_occluded_with`] | the same with occluders (adaptive quadrature of the exact occluded point factor), with an error estimate |
//! | [`view_factor_matrix`], [`view_factor_rows`] | the view-factor matrix of a set of polygons (all rows or a range, with a per-pair visibility hook); [`matrix_report`] checks row sums and reciprocity |
//! | [`view_factor_matrix_occluded`], [`view_factor_matrix_occluded_with`] | the matrix of a set that blocks its own views (a non-convex room, a box in a room), optionally with obstruction-only occluders |
//! | [`clip_polygon`] | a polygon clipped to a half-space, into a fixed-capacity buffer |
//! | [`is_wholly_behind`], [`pair_is_culled`] | whether a pair of one-sided polygons can be skipped |
//! | [`with_visibility`] | an unoccluded form factor scaled by a coarse visibility estimate |
//! | [`polygon_normal`] | a polygon's front normal, after every check including simplicity (the checked way in) |
//! | [`polygon_normal_in`] | the same with its simplicity test in caller scratch, `O(n log n)` for every shape |
//! | [`reverse_winding`] | turns a set of polygons over in place (a mesh exported with its fronts out of the solid) |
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
//! - **Simple polygons.** The polygon functions do not test every call for
//!   self-intersection (it grows faster than the vertex count `n`: as
//!   `n log n` for most outlines, up to `n (n − 3) / 2` edge pairs). For a
//!   polygon whose edges cross, [`point_to_polygon`] returns Lambert's
//!   contour sum itself: each region of the plane counted with its winding
//!   number about the Newell normal (the vector area's direction, which
//!   also decides the front), clipped to the tangent plane, the total
//!   clamped to `[0, 1]`. A bow-tie whose larger loop faces the receiver
//!   gives `F(larger loop) − F(smaller loop)`. Validate polygons once with
//!   [`polygon_normal`], which refuses them with
//!   [`Error::SelfIntersecting`].
//!
//! # My result is zero
//!
//! `Ok(0.0)` is the exact answer for a dark configuration, and the most
//! common cause in practice is a source listed the wrong way round: a
//! ceiling panel listed counter-clockwise *in plan view* (seen from above)
//! faces up, away from the room below it. Check with [`polygon_normal`]:
//! the receiver must be on the side the normal points to,
//! `m · (p − v₀) > 0`. Reverse the vertex list to turn the source over.
//! The other causes: the source wholly behind the receiver's tangent plane
//! (the receiver normal points away from it), or the receiver in the
//! source's plane.
//!
//! A view-factor matrix of zeros is the same mistake for a whole set: a
//! closed mesh wound with its fronts out of the solid, as modelling tools
//! export it. [`matrix_report`] counts the zero rows
//! ([`MatrixReport::zero_rows`]) and [`reverse_winding`] turns the set
//! over (see [`matrix_report`], *My matrix is all zeros*).
//!
//! ```
//! use formfactor::{point_to_polygon, polygon_normal, Vec3};
//! let mut panel = [
//!     Vec3::new(-0.3, -0.3, 2.0),
//!     Vec3::new(0.3, -0.3, 2.0),
//!     Vec3::new(0.3, 0.3, 2.0),
//!     Vec3::new(-0.3, 0.3, 2.0),
//! ];
//! let desk = Vec3::ZERO;
//! // Counter-clockwise seen from above: it faces up, the desk is behind it.
//! assert!(polygon_normal(&panel)?.dot(desk - panel[0]) < 0.0);
//! assert_eq!(point_to_polygon(desk, Vec3::Z, &panel)?, 0.0);
//! panel.reverse();
//! assert!(point_to_polygon(desk, Vec3::Z, &panel)? > 0.02);
//! # Ok::<(), formfactor::Error>(())
//! ```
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
//!   micromath's approximations, measured against the accurate functions
//!   at up to 0.3 % of the contour terms' magnitudes for polygons, 0.52 %
//!   for the disk and 0.17 % for the kernel (the `fast` module's docs).
//!   The default functions are unaffected.
//! - `defmt`: derives `defmt::Format` on the public types.
//! - `mint`: conversions between [`Vec3`] and `mint::Vector3<f32>` /
//!   `mint::Point3<f32>`, the interoperability types that glam, nalgebra
//!   and cgmath convert to and from.
//! - `rayon`: adds `view_factor_matrix_par`, the matrix rows on all cores
//!   (brings in `std` through rayon; host builds only).
//!
//! The crate re-exports [`heapless`], so that the output type of
//! [`clip_polygon`] can be named without a dependency of one's own.

#![no_std]
#![cfg_attr(docsrs, feature(doc_cfg))]
// Four `unsafe` blocks in the whole crate, all in `math`: the FPU square
// root on hard-float ARM (`math::hardware_sqrt`), measured to save 10–21 %
// per evaluation on a Cortex-M4F, the SSE square root of the batch
// lanes on x86-64 (`math::sse_sqrt`), which LLVM widens to `sqrtps`, and
// the fused multiply-add of the error-free product (`math::fma_error`) on
// hard-float ARM and on x86-64 with the `fma` target feature.
// Everything else is checked safe by this lint.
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

/// Declares an out-of-line helper with the C calling convention on
/// hard-float ARM and the Rust one elsewhere. On hard-float ARM the C
/// convention passes a `Vec3` (three `f32`, `#[repr(C)]`) in three FPU
/// registers, where the Rust one passes it through a stack copy. Measured
/// on the Cortex-M4F `point_to_point` probe of `examples/cortex-m`: the
/// frames of its scaled path of the time (`scaled_pair`, `pair`,
/// `dot_split`) 176 +
/// 80 + 108 -> 128 + 88 + 92 B, flash 2264 -> 2236 B. On soft-float ARM
/// (Cortex-M0) the C convention costs flash (that probe 5400 -> 5528 B), so
/// there the Rust one stays.
macro_rules! hf_abi {
    ($(#[$m:meta])* $v:vis fn $($rest:tt)*) => {
        #[cfg(all(target_arch = "arm", target_abi = "eabihf"))]
        $(#[$m])* $v extern "C" fn $($rest)*
        #[cfg(not(all(target_arch = "arm", target_abi = "eabihf")))]
        $(#[$m])* $v fn $($rest)*
    };
}

#[cfg(feature = "rayon")]
extern crate alloc;

mod clip;
mod compensated;
mod contour;
mod crescent;
mod cull;
mod disk_sampling;
mod distance;
mod error;
#[cfg(feature = "micromath")]
#[cfg_attr(docsrs, doc(cfg(feature = "micromath")))]
pub mod fast;
mod kahan;
mod lanes;
mod math;
mod occluded;
mod occluder_tree;
mod pair_rule;
mod patch;
mod plane;
mod point_to_disk;
mod point_to_disk_exact;
mod point_to_point;
mod point_to_polygon;
mod point_to_polygon_many;
mod polygon_normal;
mod polygon_to_polygon;
mod polygon_to_polygon_occluded;
mod region;
mod scale;
mod segment;
mod simplicity_sweep;
#[cfg(all(target_arch = "arm", not(target_abi = "eabihf")))]
mod soft_sqrt;
mod triangle_rule;
mod vec3;
mod view_factor_matrix;
mod view_factor_matrix_occluded;
mod visibility;
mod winding;

pub use clip::clip_polygon;
pub use cull::{is_wholly_behind, pair_is_culled};
pub use disk_sampling::MAX_SUBDIVISIONS;
pub use disk_sampling::point_to_polygon_disks;
pub use error::{Argument, Error, LocatedError};
/// The fixed-capacity collections of [`clip_polygon`]'s output, re-exported
/// so that `heapless::Vec<Vec3, N>` can be named without a dependency.
pub use heapless;
pub use occluded::{Occluders, point_to_polygon_occluded, point_to_polygon_occluded_by};
pub use occluder_tree::{OccluderTree, TreeNode};
pub use plane::PLANARITY_TOLERANCE;
pub use point_to_disk::{point_to_disk, point_to_disk_visible};
pub use point_to_disk_exact::point_to_disk_exact;
pub use point_to_point::point_to_point;
pub use point_to_polygon::point_to_polygon;
pub use point_to_polygon_many::point_to_polygon_many;
pub use polygon_normal::{POLYGON_NORMAL_WORDS, polygon_normal, polygon_normal_in};
pub use polygon_to_polygon::{
    Estimate, LEAF_CAPACITY, Tolerance, polygon_to_polygon, polygon_to_polygon_in,
    polygon_to_polygon_with,
};
pub use polygon_to_polygon_occluded::{
    polygon_to_polygon_occluded, polygon_to_polygon_occluded_with,
};
pub use segment::{Obstruction, segment_is_blocked};
pub use vec3::Vec3;
#[cfg(feature = "rayon")]
pub use view_factor_matrix::view_factor_matrix_par;
pub use view_factor_matrix::{
    MatrixReport, MatrixSummary, matrix_report, view_factor_matrix, view_factor_rows,
};
pub use view_factor_matrix_occluded::{
    view_factor_matrix_occluded, view_factor_matrix_occluded_with,
};
pub use visibility::{Unoccluded, Visibility, with_visibility};
pub use winding::reverse_winding;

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
