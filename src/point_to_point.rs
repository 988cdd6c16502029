//! The differential point-to-point kernel.

use core::f32::consts::PI;

use crate::compensated::{difference, dot_split};
use crate::error::Error;
use crate::math::{Backend, Libm};
use crate::scale::{direction, exponent_of, mul_pow2, split_exponent};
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
/// overflows or underflows. Against the formula evaluated exactly on the
/// same inputs, within 16 ulp (measured worst 7.5 ulp): the separation is
/// formed exactly (two-sum) and the cosines by compensated dot products
/// with the normals scaled exactly rather than rounded to unit length, so
/// grazing angles (cosines down to 1e-6) keep the bound. The bound holds
/// for cosines of at least `2⁻¹⁰⁰` (directions farther than 1e-30 rad from
/// either surface's plane); below that the products forming a cosine reach
/// the subnormal range and lose precision, and the kernel, still finite and
/// non-negative, can be off by more. Checked on 10 000
/// random and grazing pairs by `tests/point_to_point.rs`.
#[inline]
pub fn point_to_point(
    receiver: Vec3,
    receiver_normal: Vec3,
    source: Vec3,
    source_normal: Vec3,
) -> Result<f32, Error> {
    kernel::<Libm>(receiver, receiver_normal, source, source_normal)
}

/// The separation `source − receiver`, exactly, as `(hi + lo) · 2^k` with
/// the largest component of `hi` in `[1, 2)`.
pub(crate) struct Separation {
    pub(crate) hi: Vec3,
    pub(crate) lo: Vec3,
    pub(crate) k: i32,
}

impl Separation {
    /// The separation of two finite points, or `CoincidentPoints`.
    #[inline]
    pub(crate) fn new(receiver: Vec3, source: Vec3) -> Result<Separation, Error> {
        // Prescale only when the difference overflows: a prescale would
        // round subnormal components, which may be all there is to a
        // separation.
        let (mut hi, mut lo) = difference(source, receiver);
        let mut pre = 0;
        if !hi.is_finite() {
            pre = -2;
            (hi, lo) = difference(source * 0.25, receiver * 0.25);
        }
        let m = hi.max_abs();
        if !(m > 0.0) {
            return Err(Error::CoincidentPoints);
        }
        let e = exponent_of(m).saturating_neg();
        Ok(Separation {
            hi: hi.scaled_by_pow2(e),
            lo: lo.scaled_by_pow2(e),
            k: e.saturating_add(pre).saturating_neg(),
        })
    }

    /// `n · (hi + lo)`, compensated.
    #[inline]
    pub(crate) fn dot(&self, n: Vec3) -> f32 {
        dot_split(n, self.hi, self.lo)
    }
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
    let (nr, lr) = direction::<M>(receiver_normal).ok_or(Error::ZeroNormal)?;
    let (ns, ls) = direction::<M>(source_normal).ok_or(Error::ZeroNormal)?;
    let sep = Separation::new(receiver, source)?;
    let (d, k) = (sep.hi, sep.k);
    // With d scaled, |d|² ∈ [1, 12): cos θr · cos θs / (π r²)
    // = (nr·d)(−ns·d) / (π |nr| |ns| |d|⁴) · 2^(−2k). The normals are
    // scaled exactly (not rounded to unit length) and the two dot products
    // are compensated, so grazing angles keep their relative accuracy.
    let cr = sep.dot(nr);
    let cs = -sep.dot(ns);
    if !(cr > 0.0 && cs > 0.0) {
        return Ok(0.0);
    }
    // Every factor split into a mantissa in [1, 2) and an exponent, and the
    // exponents added before the one final scaling: a cosine below the f32
    // range times a tiny distance's huge 1/r² is still a finite kernel.
    let d2 = d.length_squared();
    let (mr, er) = split_exponent(cr);
    let (ms, es) = split_exponent(cs);
    let (mlr, elr) = split_exponent(lr);
    let (mls, els) = split_exponent(ls);
    let mantissa = (mr * ms) / (mlr * mls * PI * d2 * d2);
    let exponent = er
        .saturating_add(es)
        .saturating_sub(elr)
        .saturating_sub(els)
        .saturating_sub(k.saturating_mul(2));
    let value = mul_pow2(mantissa, exponent);
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::Overflow)
    }
}
