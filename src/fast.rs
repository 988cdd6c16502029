//! The same functions on micromath's fast approximations (feature
//! `micromath`).
//!
//! micromath's `atan2` is off by up to about `2.8e-3` rad, and its `sqrt`
//! by a few percent (refined here by one Newton step), so these functions
//! trade accuracy for speed on cores without an FPU. Measured by
//! `tests/fast.rs` against the accurate functions on 3000 random poses
//! (`cargo test --features micromath --test fast -- --nocapture` prints the
//! figures):
//!
//! | function | worst error measured | bound the test asserts |
//! |---|---|---|
//! | `point_to_polygon` | 0.30 % of the sum of the contour terms' magnitudes (≈ F for a source wholly in front, more where terms cancel) | 1 % of that sum |
//! | `point_to_disk` | 0.52 % relative | 2 % |
//! | `point_to_point` | 0.17 % relative | 2 % |
//!
//! Results stay in `[0, 1]`; dark configurations stay exactly 0; clipping,
//! culling and errors behave as in the accurate functions. On a Cortex-M0
//! the saving is small, since soft-float arithmetic, not the transcendental
//! functions, dominates there: `examples/cortex-m` measures it.
//!
//! **Code size.** `point_to_point` and `point_to_disk` here share the
//! accurate functions' out-of-line cosine pair (validation, exact scaling,
//! compensated products for grazing angles); only the finish with its
//! square root is their own: beside the accurate function each adds about
//! 0.4 to 0.5 KB on a Cortex-M4F (380 and 512 B; from
//! `examples/cortex-m`, `FORMFACTOR_PROBE_ONLY=point_to_point,fast::point_to_point
//! cargo build --release --features fast --bin probe` against
//! `FORMFACTOR_PROBE_ONLY=point_to_point`, each minus the `empty` probe).
//! `point_to_polygon` and `point_to_polygon_disks` are the accurate
//! functions' code instantiated on the other backend: the whole module
//! beside the accurate functions adds 12.6 KB on a Cortex-M4F and 12.9 KB
//! on a Cortex-M0 (opt-level "s", fat LTO: the rows "all, with fast::*"
//! and "all of the above" of `bash .ci/cortex-m.sh`).

use crate::error::Error;
use crate::math::Micromath;
use crate::vec3::Vec3;
use crate::visibility::Visibility;

/// [`point_to_point`](crate::point_to_point) on micromath's approximations.
///
/// # Errors
///
/// As for [`point_to_point`](crate::point_to_point).
#[inline]
pub fn point_to_point(
    receiver: Vec3,
    receiver_normal: Vec3,
    source: Vec3,
    source_normal: Vec3,
) -> Result<f32, Error> {
    crate::point_to_point::kernel::<Micromath>(receiver, receiver_normal, source, source_normal)
}

/// [`point_to_disk`](crate::point_to_disk) on micromath's approximations.
///
/// # Errors
///
/// As for [`point_to_disk`](crate::point_to_disk).
#[inline]
pub fn point_to_disk(
    receiver: Vec3,
    receiver_normal: Vec3,
    center: Vec3,
    disk_normal: Vec3,
    area: f32,
) -> Result<f32, Error> {
    crate::point_to_disk::disk::<Micromath>(receiver, receiver_normal, center, disk_normal, area)
}

/// [`point_to_polygon`](crate::point_to_polygon) on micromath's
/// approximations, always through the regrouped sum: the accurate
/// function's plain-sum path for sources in front needs an `atan2` accurate
/// relative to small angles, which micromath's is not (with it the worst
/// error was 3 % of the contour mass instead of 0.3 %: `tests/fast.rs`
/// with `RELATIVE_ATAN2` set to `true` for micromath in `src/math.rs`
/// prints it). On a Cortex-M0 this
/// makes a quad wholly in front slower than the accurate function.
///
/// # Errors
///
/// As for [`point_to_polygon`](crate::point_to_polygon).
#[inline]
pub fn point_to_polygon(
    receiver: Vec3,
    receiver_normal: Vec3,
    vertices: &[Vec3],
) -> Result<f32, Error> {
    crate::point_to_polygon::form_factor::<Micromath>(receiver, receiver_normal, vertices)
}

/// [`point_to_polygon_disks`](crate::point_to_polygon_disks) on micromath's
/// approximations.
///
/// # Errors
///
/// As for [`point_to_polygon_disks`](crate::point_to_polygon_disks).
#[inline]
pub fn point_to_polygon_disks<V: Visibility + ?Sized>(
    receiver: Vec3,
    receiver_normal: Vec3,
    vertices: &[Vec3],
    subdivisions: u16,
    visibility: &mut V,
) -> Result<f32, Error> {
    crate::disk_sampling::sampled::<Micromath>(
        receiver,
        receiver_normal,
        vertices,
        subdivisions,
        &mut crate::disk_sampling::Hook(visibility),
    )
}
