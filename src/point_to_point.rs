//! The differential point-to-point kernel.

use core::f32::consts::PI;

use crate::error::Error;
use crate::math::{Backend, Libm};
use crate::plane::prescale_exponent;
use crate::scale::{exponent_of, mul_pow2, unit};
use crate::vec3::Vec3;

/// The form-factor kernel between two differential areas, per unit source
/// area.
///
/// ```text
/// K = max(0, cos θr) · max(0, cos θs) / (π r²)
///     d = source − receiver,  r = |d|
///     cos θr = n_r · d / r,   cos θs = −n_s · d / r
/// ```
///
/// `K · dA` is the form factor from the receiving point to a small source
/// patch of area `dA`. Unlike the other functions the kernel is a density,
/// in `1/length²` of the caller's units, so it is not bounded by 1.
///
/// # Conventions
///
/// Both normals point out of their surfaces, into the side that receives or
/// emits, and need not be unit length. The result is exactly `0.0` when
/// either surface faces away from the other or is edge-on (the orientation
/// trap: the bare product of the two cosines would be positive for two
/// surfaces facing away from each other).
///
/// # Errors
///
/// [`Error::NonFinite`] for a NaN or infinite input, [`Error::ZeroNormal`]
/// for a zero normal, [`Error::CoincidentPoints`] when the two points are
/// equal, and [`Error::Overflow`] when the kernel exceeds `f32::MAX`
/// (points closer than about `1e-19`).
///
/// # Accuracy
///
/// Computed on the power-of-two-scaled separation, so no intermediate
/// overflows or underflows. Against the formula in `f64` on the same
/// inputs, within `1e-6 + 8ε · (1/cos θr + 1/cos θs)` relative (ε = 2⁻²³;
/// the second term is the conditioning of the two `f32` cosines at grazing
/// angles), checked on 5000 random pairs by `tests/point_to_point.rs`.
#[inline]
pub fn point_to_point(
    receiver: Vec3,
    receiver_normal: Vec3,
    source: Vec3,
    source_normal: Vec3,
) -> Result<f32, Error> {
    kernel::<Libm>(receiver, receiver_normal, source, source_normal)
}

/// The separation `source − receiver` as a direction with the largest
/// component in `[1, 2)`, and the exponent `k` with `d = dir · 2^k`.
#[inline]
pub(crate) fn scaled_separation(receiver: Vec3, source: Vec3) -> Result<(Vec3, i32), Error> {
    let pre = prescale_exponent(receiver.max_abs().max(source.max_abs()));
    let d = source.scaled_by_pow2(pre) - receiver.scaled_by_pow2(pre);
    let m = d.max_abs();
    if !(m > 0.0) {
        return Err(Error::CoincidentPoints);
    }
    let e = exponent_of(m);
    Ok((d.scaled_by_pow2(e.saturating_neg()), e.saturating_sub(pre)))
}

/// The kernel, generic over the math backend.
pub(crate) fn kernel<M: Backend>(
    receiver: Vec3,
    receiver_normal: Vec3,
    source: Vec3,
    source_normal: Vec3,
) -> Result<f32, Error> {
    if !(receiver.is_finite()
        && receiver_normal.is_finite()
        && source.is_finite()
        && source_normal.is_finite())
    {
        return Err(Error::NonFinite);
    }
    let nr = unit::<M>(receiver_normal).ok_or(Error::ZeroNormal)?;
    let ns = unit::<M>(source_normal).ok_or(Error::ZeroNormal)?;
    let (d, k) = scaled_separation(receiver, source)?;
    // With d scaled, |d|² ∈ [1, 12): cos θr · cos θs / (π r²)
    // = (nr·d)(−ns·d) / (π |d|⁴) · 2^(−2k).
    let cr = nr.dot(d);
    let cs = -ns.dot(d);
    if !(cr > 0.0 && cs > 0.0) {
        return Ok(0.0);
    }
    let d2 = d.length_squared();
    let value = mul_pow2(cr * cs / (PI * d2 * d2), k.saturating_mul(-2));
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::Overflow)
    }
}
