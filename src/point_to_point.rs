//! The differential point-to-point kernel.

use core::f32::consts::PI;

use crate::compensated::{difference, dot_split};
use crate::error::Error;
use crate::math::{Backend, Libm};
use crate::scale::{
    ZERO, at_least, max_exponent, mul_pow2, nan, negative, positive, split_exponent,
    zero as is_zero,
};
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
/// No intermediate overflows or underflows at any scale. Inputs of
/// ordinary size (normals of length `2⁻²⁰…2²⁰`, points `2⁻¹⁵…2¹⁵` apart)
/// whose cosines are well conditioned (each cosine's three products
/// summing in magnitude to at most twice it) are evaluated as given, with
/// plain `f32` products; all others (extreme scales, grazing angles where
/// the products cancel, errors) are scaled exactly by powers of two, the
/// separation formed exactly (two-sum) and the cosines by compensated dot
/// products, which gives bit for bit the plain result wherever both apply
/// (so scaling a scene by `2^k` scales the kernel by `2^-2k` exactly).
/// Against the formula evaluated exactly on the same inputs, within 16 ulp
/// (measured worst 9.4 ulp over the accuracy report's 100 000 cases,
/// `examples/accuracy`, and 7.6 ulp at grazing angles, cosines down to
/// 1e-6). The bound holds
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

/// A separation `(hi + lo) · 2^k`, exactly, with the largest component of
/// `hi` in `[1, 2)`.
pub(crate) struct Separation {
    pub(crate) hi: Vec3,
    pub(crate) lo: Vec3,
    pub(crate) k: i32,
}

/// The cosine pair of the kernel's or the disk's inputs, validated and
/// scaled exactly by powers of two (both normals with their largest
/// component in `[1, 2)`, the separation as [`Separation`]), compensated
/// where the plain products cancel. Checks, in order: every input finite
/// ([`Error::NonFinite`]), `area` not negative ([`Error::NegativeArea`];
/// the kernel passes 0), both normals non-zero, the points distinct.
#[inline(never)]
pub(crate) fn scaled_pair(
    receiver: Vec3,
    receiver_normal: Vec3,
    source: Vec3,
    source_normal: Vec3,
    area: f32,
    out: &mut Pair,
) -> Result<(), Error> {
    // Every input finite: `x · 0` is 0 for finite `x`, NaN otherwise.
    let zero = receiver * 0.0 + receiver_normal * 0.0 + source * 0.0 + source_normal * 0.0;
    if !is_zero(zero.x + zero.y + zero.z + area * 0.0) {
        return Err(Error::NonFinite);
    }
    if negative(area) {
        return Err(Error::NegativeArea);
    }
    let (er, es) = (max_exponent(receiver_normal), max_exponent(source_normal));
    if er == ZERO || es == ZERO {
        return Err(Error::ZeroNormal);
    }
    // Both normals with their largest component in [2¹⁰⁰, 2¹⁰¹).
    let nr = receiver_normal.scaled_by_pow2(100_i32.saturating_sub(er));
    let ns = source_normal.scaled_by_pow2(100_i32.saturating_sub(es));
    // The separation `(hi + lo) · 2^k`, exactly, `hi` with its largest
    // component in [1, 2). Prescale only when the difference overflows: a
    // prescale would round subnormal components, which may be all there is
    // to a separation (a factor of 1 is exact).
    let (f, pre) = if (source - receiver).is_finite() {
        (1.0, 0)
    } else {
        (0.25, -2)
    };
    let (hi, lo) = difference(source * f, receiver * f);
    let e = max_exponent(hi);
    if e == ZERO {
        return Err(Error::CoincidentPoints);
    }
    let (hi, lo) = (
        hi.scaled_by_pow2(e.saturating_neg()),
        lo.scaled_by_pow2(e.saturating_neg()),
    );
    // Written through `out`: a returned `Result<Pair, _>` is moved by
    // `memcpy` on 32-bit ARM, which then links 730 bytes of it.
    *out = pair::<Libm>(nr, ns, hi, Some(&lo)).at(e.saturating_sub(pre));
    Ok(())
}

hf_abi! {
    /// A cosine numerator `n · d` from the plain dot product where the product
    /// is well conditioned: its terms' magnitudes sum to at most
    /// [`CONDITION`] times the result, so the rounding of the products, of the
    /// sum and of `d` itself (about `3 ε` of that sum) stays a few ε of the
    /// result; and the result is far from the subnormal range. Elsewhere the
    /// compensated product with the separation's low part `lo`, or NaN
    /// when there is none (the plain path then gives way to the scaled one).
    /// Out of line: one copy for both cosines.
    #[inline(never)]
    fn numerator(n: Vec3, d: Vec3, lo: Option<&Vec3>) -> f32 {
        let (x, y, z) = (n.x * d.x, n.y * d.y, n.z * d.z);
        let s = x + y + z;
        if at_least(s.abs(), TINY) && at_least(s.abs() * CONDITION, x.abs() + y.abs() + z.abs()) {
            return s;
        }
        match lo {
            Some(lo) => dot_split(n, d, *lo),
            None => f32::NAN,
        }
    }
}

/// `2¹⁰⁰`, the headroom of the scaled path's normals.
pub(crate) const HEADROOM: f32 = 1.267_650_6e30;

/// The largest ratio of `Σ |nᵢ dᵢ|` to `|n · d|` for which the plain dot
/// product is kept (see [`numerator`]).
const CONDITION: f32 = 2.0;

/// `2⁻¹⁰⁰`: plain cosine numerators below it go to the scaled path.
const TINY: f32 = 7.888_609e-31;

/// Whether a squared length lies in `[2^-2b, 2^2b]`, compared on the bits
/// (non-negative floats order as their bits; NaN and infinity are above).
#[inline]
fn in_range(x2: f32, b: u32) -> bool {
    let bits = x2.to_bits();
    let lo = (127 - 2 * b) << 23;
    let hi = (127 + 2 * b) << 23;
    bits.wrapping_sub(lo) <= hi - lo
}

/// `cos θr · cos θs = m · 2^e` of two normals and a separation `d`
/// (`cos θr = nr · d / (|nr| |d|)`, `cos θs = −ns · d / (|ns| |d|)`), and
/// `d2 = |d|²`. `m = 0` when either side faces away (or is edge-on), NaN
/// when the plain path (no `lo`) cannot decide: an input out of
/// range (also NaN, infinity, zero) or a cosine that cancels.
#[derive(Clone, Copy)]
#[repr(C)]
pub(crate) struct Pair {
    pub(crate) m: f32,
    pub(crate) e: i32,
    pub(crate) d2: f32,
    /// The separation was scaled by `2^-k` (0 on the plain path).
    pub(crate) k: i32,
}

hf_abi! {
    /// The cosine pair (see [`Pair`]). Without `lo`, the plain path on the
    /// inputs as given, which requires `|nr|, |ns|` in `[2⁻²⁰, 2²⁰]` and `|d|`
    /// in `[2⁻¹⁵, 2¹⁵]`: then no step below under- or overflows, and the
    /// result is bit for bit that of the scaled path (whose inputs differ by
    /// powers of two only). With `lo`, the scaled inputs of [`Scaled`].
    #[inline(never)]
    pub(crate) fn pair<M: Backend>(nr: Vec3, ns: Vec3, d: Vec3, lo: Option<&Vec3>) -> Pair {
        // The scaled path's normals carry 2¹⁰⁰ of headroom (so that a component
        // 2²²⁶ times smaller than the largest, which may be all that meets the
        // separation, stays normal); their lengths are taken without it.
        let (f, headroom) = if lo.is_some() {
            (1.0 / HEADROOM, 200)
        } else {
            (1.0, 0)
        };
        // The numerators first (the only calls): fewer values then live across
        // them, a smaller frame. They are pure, so an input out of range only
        // costs their work before the check below discards it.
        let (cr, cs) = (numerator(nr, d, lo), numerator(-ns, d, lo));
        let (nr2, ns2, d2) = (
            (nr * f).length_squared(),
            (ns * f).length_squared(),
            d.length_squared(),
        );
        let undecided = Pair {
            d2,
            ..Pair::UNDECIDED
        };
        if lo.is_none() && !(in_range(nr2, 20) && in_range(ns2, 20) && in_range(d2, 15)) {
            return undecided;
        }
        if nan(cr) || nan(cs) {
            return undecided;
        }
        if !(positive(cr) && positive(cs)) {
            return Pair {
                m: 0.0,
                e: 0,
                d2,
                k: 0,
            };
        }
        // Mantissas in [1, 2) and exponents apart: the product of two tiny
        // cosines does not underflow before the caller's scaling.
        let (mr, er) = split_exponent(cr);
        let (ms, es) = split_exponent(cs);
        Pair {
            m: mr * ms / M::sqrt(nr2 * ns2) / d2,
            e: er.saturating_add(es).saturating_sub(headroom),
            d2,
            k: 0,
        }
    }
}

impl Pair {
    /// The plain path's answer when it cannot decide.
    pub(crate) const UNDECIDED: Pair = Pair {
        m: f32::NAN,
        e: 0,
        d2: 0.0,
        k: 0,
    };

    /// The pair of a separation scaled by `2^-k`.
    #[inline]
    pub(crate) fn at(self, k: i32) -> Pair {
        Pair { k, ..self }
    }

    /// The kernel `m 2^e / (π d2) · 2^(2k)`. Out of line: one copy for
    /// both paths.
    #[inline(never)]
    fn kernel(&self) -> Result<f32, Error> {
        let k = self.k;
        if is_zero(self.m) {
            return Ok(0.0);
        }
        let value = mul_pow2(
            self.m / (PI * self.d2),
            self.e.saturating_sub(k.saturating_mul(2)),
        );
        if value.is_finite() {
            Ok(value)
        } else {
            Err(Error::Overflow)
        }
    }
}

/// The kernel, generic over the math backend: the plain path where it
/// applies, the scaled one ([`kernel_scaled`]) for everything else.
#[inline]
pub(crate) fn kernel<M: Backend>(
    receiver: Vec3,
    receiver_normal: Vec3,
    source: Vec3,
    source_normal: Vec3,
) -> Result<f32, Error> {
    let p = pair::<M>(receiver_normal, source_normal, source - receiver, None);
    if nan(p.m) {
        return kernel_scaled(receiver, receiver_normal, source, source_normal);
    }
    p.kernel()
}

/// The kernel for inputs the plain path leaves: errors, extreme scales,
/// grazing angles. Out of line and shared by every backend.
#[cold]
#[inline(never)]
fn kernel_scaled(
    receiver: Vec3,
    receiver_normal: Vec3,
    source: Vec3,
    source_normal: Vec3,
) -> Result<f32, Error> {
    let mut p = Pair::UNDECIDED;
    scaled_pair(
        receiver,
        receiver_normal,
        source,
        source_normal,
        0.0,
        &mut p,
    )?;
    p.kernel()
}
