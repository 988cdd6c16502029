//! The point-to-disk approximation.

use core::f32::consts::PI;

use crate::error::Error;
use crate::math::{Backend, Libm};
use crate::point_to_point::scaled_separation;
use crate::point_to_polygon::unit_interval;
use crate::scale::{mul_pow2, unit};
use crate::vec3::Vec3;
use crate::visibility::{Visibility, checked_fraction};

/// The form factor from a differential receiver to a disk, by the
/// point-to-disk approximation.
///
/// ```text
/// F ≈ A · cos θr · cos θs / (π d² + A)
///     d = |center − receiver|,  A = disk area
///     cos θr = n_r · d̂,  cos θs = −n_d · d̂   (both clamped at 0)
/// ```
///
/// Exact for a disk parallel to the receiver and centred on its normal
/// (`F = R² / (R² + h²)`); elsewhere an approximation that treats the disk as
/// seen from its centre. Off axis it can be far off (a unit-radius disk at
/// height 1 and offset 1 gives 0.167 against the exact 0.276), and it does
/// not clip a disk straddling the receiver's tangent plane: use it for disks
/// that are small against their distance, as when each ray of a ray tracer
/// samples a disk of the source ([`point_to_polygon_disks`](crate::point_to_polygon_disks)).
///
/// # Conventions
///
/// `receiver_normal` points into the receiving hemisphere; `disk_normal`
/// points out of the disk's emitting face. Neither needs unit length. The
/// result is exactly `0.0` when either faces away (or is edge-on), and for
/// `area == 0.0`.
///
/// # Errors
///
/// [`Error::NonFinite`] for a NaN or infinite input (area included),
/// [`Error::NegativeArea`], [`Error::ZeroNormal`], and
/// [`Error::CoincidentPoints`] when the receiver is at the disk's centre.
///
/// # Accuracy
///
/// In `[0, 1]` for every valid input and free of overflow at any scale;
/// against the same formula in `f64` on the same inputs, within
/// `1e-6 + 8ε · (1/cos θr + 1/cos θs)` relative (ε = 2⁻²³; the second term
/// is the conditioning of the two `f32` cosines at grazing angles), checked
/// on 5000 random poses by `tests/point_to_disk.rs`.
#[inline]
pub fn point_to_disk(
    receiver: Vec3,
    receiver_normal: Vec3,
    center: Vec3,
    disk_normal: Vec3,
    area: f32,
) -> Result<f32, Error> {
    disk::<Libm>(receiver, receiver_normal, center, disk_normal, area)
}

/// [`point_to_disk`] times the visible fraction `vis(receiver, center)`
/// that the caller's [`Visibility`] hook reports.
///
/// ```text
/// F ≈ A · cos θr · cos θs · vis(r, s) / (π d² + A)
/// ```
///
/// The hook is asked at most once, and not at all when the geometry alone
/// already gives `0.0` (so a ray is never cast for a disk facing away).
///
/// # Errors
///
/// Those of [`point_to_disk`], and [`Error::InvalidVisibility`] when the
/// hook returns NaN or a value outside `[0, 1]`.
#[inline]
pub fn point_to_disk_visible<V: Visibility + ?Sized>(
    receiver: Vec3,
    receiver_normal: Vec3,
    center: Vec3,
    disk_normal: Vec3,
    area: f32,
    visibility: &mut V,
) -> Result<f32, Error> {
    let f = point_to_disk(receiver, receiver_normal, center, disk_normal, area)?;
    if f == 0.0 {
        return Ok(0.0);
    }
    let v = checked_fraction(visibility.visible_fraction(receiver, center))?;
    Ok(f * v)
}

/// The disk approximation, generic over the math backend.
pub(crate) fn disk<M: Backend>(
    receiver: Vec3,
    receiver_normal: Vec3,
    center: Vec3,
    disk_normal: Vec3,
    area: f32,
) -> Result<f32, Error> {
    if !(receiver.is_finite()
        && receiver_normal.is_finite()
        && center.is_finite()
        && disk_normal.is_finite()
        && area.is_finite())
    {
        return Err(Error::NonFinite);
    }
    if area < 0.0 {
        return Err(Error::NegativeArea);
    }
    let nr = unit::<M>(receiver_normal).ok_or(Error::ZeroNormal)?;
    let nd = unit::<M>(disk_normal).ok_or(Error::ZeroNormal)?;
    let (d, k) = scaled_separation(receiver, center)?;
    Ok(disk_term::<M>(nr, nd, d, k, area))
}

/// The disk approximation for unit normals and a separation `d · 2^k` with
/// the largest component of `d` in `[1, 2)`, `area` measured in the same
/// units as that separation.
#[inline]
pub(crate) fn disk_term<M: Backend>(nr: Vec3, nd: Vec3, d: Vec3, k: i32, area: f32) -> f32 {
    let d2 = d.length_squared();
    let len = M::sqrt(d2);
    let cr = nr.dot(d) / len;
    let cs = -nd.dot(d) / len;
    if !(cr > 0.0 && cs > 0.0 && area > 0.0) {
        return 0.0;
    }
    // A / (π d² + A) with ρ = A / d², the true d² being d2 · 2^(2k):
    // ρ / (ρ + π) for small ρ (subnormal ρ stays exact), 1 / (1 + π / ρ)
    // for large ρ (an infinite ρ gives 1).
    let rho = mul_pow2(area / d2, k.saturating_mul(-2));
    let g = if rho < 1.0 {
        rho / (rho + PI)
    } else {
        1.0 / (1.0 + PI / rho)
    };
    unit_interval(cr * cs * g)
}
