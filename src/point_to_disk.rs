//! The point-to-disk approximation.

use core::f32::consts::PI;

use crate::error::Error;
use crate::math::{Backend, Libm};
use crate::point_to_point::Separation;
use crate::point_to_polygon::unit_interval;
use crate::scale::{direction, mul_pow2};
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
/// against the same formula evaluated exactly on the same inputs, within
/// `16 ulp + 2⁻²⁴` (measured worst 7.8 ulp). The separation is formed
/// exactly (two-sum) and the cosines by compensated dot products with the
/// normals scaled exactly rather than rounded to unit length, so grazing
/// angles (cosines down to 1e-6) keep the bound. Checked on 10 000 random
/// and grazing poses by `tests/point_to_disk.rs`.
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
    let nr = direction::<M>(receiver_normal).ok_or(Error::ZeroNormal)?;
    let nd = direction::<M>(disk_normal).ok_or(Error::ZeroNormal)?;
    let sep = Separation::new(receiver, center)?;
    Ok(disk_term::<M>(nr, nd, &sep, area))
}

/// The disk approximation for normals given as (exactly scaled direction,
/// its length) and a separation, `area` measured in the units in which the
/// separation is `(hi + lo) · 2^k`.
#[inline]
pub(crate) fn disk_term<M: Backend>(
    (nr, lr): (Vec3, f32),
    (nd, ld): (Vec3, f32),
    sep: &Separation,
    area: f32,
) -> f32 {
    let (d, k) = (sep.hi, sep.k);
    let d2 = d.length_squared();
    let len = M::sqrt(d2);
    // Normals scaled exactly (with their lengths) and compensated dot
    // products: grazing angles keep their relative accuracy.
    let cr = sep.dot(nr) / (lr * len);
    let cs = -sep.dot(nd) / (ld * len);
    if !(cr > 0.0 && cs > 0.0 && area > 0.0) {
        return 0.0;
    }
    // A / (π d² + A) with ρ = A / d², the true d² being d2 · 2^(2k):
    // ρ / (ρ + π) for small ρ (subnormal ρ stays exact), 1 / (1 + π / ρ)
    // for large ρ (an infinite ρ gives 1).
    // Scale before dividing when scaling up, after when scaling down, so
    // that neither step underflows (a subnormal area beside a tiny
    // separation) before the other restores the range.
    let up = k.saturating_mul(-2);
    let rho = if up > 0 {
        mul_pow2(area, up) / d2
    } else {
        mul_pow2(area / d2, up)
    };
    let g = if rho < 1.0 {
        rho / (rho + PI)
    } else {
        1.0 / (1.0 + PI / rho)
    };
    unit_interval(cr * cs * g)
}
