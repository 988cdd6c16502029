//! Exact power-of-two scaling, so that no intermediate overflows or
//! underflows for any finite input.

use crate::math::Backend;
use crate::vec3::Vec3;

/// The exponent `e` with `m · 2^-e ∈ [1, 2)`, for finite `m > 0`
/// (subnormals included). Returns 0 for zero, NaN or infinity.
#[inline]
pub(crate) fn exponent_of(m: f32) -> i32 {
    if !(m > 0.0) || !m.is_finite() {
        return 0;
    }
    let bits = m.to_bits();
    let biased = (bits >> 23) & 0xff;
    if biased != 0 {
        // Normal: biased ∈ [1, 254].
        (biased as i32).saturating_sub(127)
    } else {
        // Subnormal: m = mantissa · 2^-149, mantissa ∈ [1, 2^23).
        let mantissa = bits & 0x007f_ffff;
        let top = 31_i32.saturating_sub(mantissa.leading_zeros() as i32);
        top.saturating_sub(149)
    }
}

/// `2^e` for `e ∈ [-126, 127]` (clamped), exactly.
#[inline]
pub(crate) fn pow2(e: i32) -> f32 {
    let e = e.clamp(-126, 127);
    // e + 127 ∈ [1, 254]: a normal biased exponent.
    f32::from_bits((e.saturating_add(127) as u32) << 23)
}

/// `2^e` when it is a normal `f32` (`e ∈ [-126, 127]`).
#[inline]
pub(crate) fn normal_pow2(e: i32) -> Option<f32> {
    (-126..=127).contains(&e).then(|| pow2(e))
}

/// `x · 2^e`, exact unless the result overflows or is subnormal.
#[inline]
pub(crate) fn mul_pow2(x: f32, e: i32) -> f32 {
    if (-126..=127).contains(&e) {
        // One step: the common case, inline.
        x * pow2(e)
    } else {
        mul_pow2_steps(x, e)
    }
}

hf_abi! {
    /// [`mul_pow2`] for `e` beyond one normal power of two. Out of line: one
    /// copy serves every caller.
    #[inline(never)]
    fn mul_pow2_steps(x: f32, e: i32) -> f32 {
        // Beyond ±300 every finite non-zero f32 overflows or flushes anyway.
        let mut e = e.clamp(-300, 300);
        let mut x = x;
        // At most two large steps, then the remainder.
        while e > 127 {
            x *= pow2(127);
            e = e.saturating_sub(127);
        }
        while e < -126 {
            x *= pow2(-126);
            e = e.saturating_add(126);
        }
        x * pow2(e)
    }
}

/// The largest exponent field of `v`'s components (`255`: a component is
/// NaN or infinite), on the integer bits: no float comparison.
#[inline]
pub(crate) fn top_exponent(v: Vec3) -> i32 {
    let b = |x: f32| ((x.to_bits() >> 23) & 0xff) as i32;
    b(v.x).max(b(v.y)).max(b(v.z))
}

/// Every component of `v` is `±0`, on the integer bits.
#[inline]
pub(crate) fn zero3(v: Vec3) -> bool {
    (v.x.to_bits() | v.y.to_bits() | v.z.to_bits()) & 0x7fff_ffff == 0
}

/// The power of two `2^s` that brings the largest component of a finite,
/// non-zero `v` whose largest exponent field is `top` ([`top_exponent`])
/// into `[1, 2)`, as its biased exponent field `127 + s`, clamped to a
/// normal factor (`[1, 254]`: above `2¹²⁷` the largest component lands in
/// `[2, 4)`, for a subnormal vector in `[2⁻²², 1)`). The product by `2^s`
/// is exact.
#[inline]
pub(crate) fn normaliser(top: i32) -> i32 {
    254_i32.saturating_sub(top).max(1)
}

/// The power of two whose biased exponent field is `b` (`1..=254`), as
/// [`normaliser`] gives it.
#[inline]
pub(crate) fn biased_pow2(b: i32) -> f32 {
    f32::from_bits(((b & 0xff) as u32) << 23)
}

/// Whether comparisons go through the integer bits: on ARM without an FPU,
/// where a float comparison is a call into the soft-float library (each
/// kind of comparison linked costs 48 to 104 bytes on a Cortex-M0).
const BITWISE: bool = cfg!(all(target_arch = "arm", not(target_abi = "eabihf")));

/// `a ≥ b` for `a, b ≥ 0`, not NaN (non-negative floats order as their
/// bits). A NaN `a` counts as large on the bitwise path.
#[inline]
pub(crate) fn at_least(a: f32, b: f32) -> bool {
    if BITWISE {
        a.to_bits() >= b.to_bits()
    } else {
        a >= b
    }
}

/// `a > b` for `a, b ≥ 0`, not NaN.
#[inline]
pub(crate) fn greater(a: f32, b: f32) -> bool {
    if BITWISE {
        a.to_bits() > b.to_bits()
    } else {
        a > b
    }
}

/// `x > 0` for `x` not NaN (a positive float is a positive integer in its
/// bits; `−0` is the most negative one).
#[inline]
pub(crate) fn positive(x: f32) -> bool {
    if BITWISE {
        (x.to_bits() as i32) > 0
    } else {
        x > 0.0
    }
}

/// `x == 0` (either zero).
#[inline]
pub(crate) fn zero(x: f32) -> bool {
    if BITWISE {
        x.to_bits() & 0x7fff_ffff == 0
    } else {
        x == 0.0
    }
}

/// `x < 0` for `x` not NaN (`−0` is not below zero).
#[inline]
pub(crate) fn negative(x: f32) -> bool {
    if BITWISE {
        x.to_bits() > 0x8000_0000
    } else {
        x < 0.0
    }
}

/// `x` is finite (neither NaN nor infinite).
#[inline]
pub(crate) fn finite(x: f32) -> bool {
    if BITWISE {
        // The exponent field all ones, found by carrying out of it: the
        // plain mask test is turned into a soft-float comparison on
        // cores without an FPU (`__aeabi_fcmpeq`, `__aeabi_fcmpun`).
        x.to_bits().wrapping_add(0x0080_0000) & 0x7f80_0000 != 0
    } else {
        zero(x * 0.0)
    }
}

/// `f` clamped to `[0, 1]`, a NaN to 0 (`f.max(0.0).min(1.0)`; without an
/// FPU on the bits, with no call of `fmaxf` / `fminf`, and `−0` to `+0`).
#[inline]
// Not `clamp`: that keeps a NaN.
#[allow(clippy::manual_clamp)]
pub(crate) fn unit_clamp(f: f32) -> f32 {
    if BITWISE {
        let b = f.to_bits();
        if b > 0x7f80_0000 || (b as i32) <= 0 {
            0.0
        } else if b > 0x3f80_0000 {
            1.0
        } else {
            f
        }
    } else {
        f.max(0.0).min(1.0)
    }
}

/// `x = m · 2^e` with `m ∈ [1, 2)`, for finite `x > 0` (subnormals
/// included: scaled up by `2⁶⁴` first, exactly).
#[inline]
pub(crate) fn split_exponent(x: f32) -> (f32, i32) {
    // 2⁶⁴, and 2⁻¹²⁶ (the smallest normal f32).
    const UP: f32 = 18_446_744_073_709_551_616.0;
    let (y, shift) = if greater(f32::MIN_POSITIVE, x) {
        (x * UP, 64)
    } else {
        (x, 0)
    };
    let bits = y.to_bits();
    let m = f32::from_bits((bits & 0x007f_ffff) | 0x3f80_0000);
    let biased = ((bits >> 23) & 0xff) as i32;
    (m, biased.saturating_sub(127).saturating_sub(shift))
}

/// The unit vector along `v`, or `None` for a zero or non-finite `v`.
#[inline]
pub(crate) fn unit<M: Backend>(v: Vec3) -> Option<Vec3> {
    if !v.is_finite() {
        return None;
    }
    let m = v.max_abs();
    if !(m > 0.0) {
        return None;
    }
    let s = v.scaled_by_pow2(exponent_of(m).saturating_neg());
    // Components of s lie in (-2, 2) with the largest of magnitude ≥ 1, so
    // s · s ∈ [1, 12) and nothing overflows or underflows.
    let len = M::sqrt(s.length_squared());
    Some(s / len)
}

/// The Euclidean length of a finite vector, without intermediate overflow
/// or underflow. Out of line on ARM: one copy serves every caller there
/// (the callers' common case, [`frame_length_of`], needs no scaling).
#[cfg_attr(target_arch = "arm", inline(never))]
#[cfg_attr(not(target_arch = "arm"), inline)]
pub(crate) fn length<M: Backend>(v: Vec3) -> f32 {
    let m = v.max_abs();
    if !(m > 0.0) || !m.is_finite() {
        // Zero, or NaN / infinity passed through.
        return if m == 0.0 { 0.0 } else { m };
    }
    let e = exponent_of(m);
    mul_pow2(
        M::sqrt(v.scaled_by_pow2(e.saturating_neg()).length_squared()),
        e,
    )
}

/// The Euclidean length of a vector whose components are at most a few
/// units (the receiver frame's): the plain square root when the squared
/// length is safely normal, [`length`] otherwise.
#[inline]
pub(crate) fn frame_length<M: Backend>(v: Vec3) -> f32 {
    frame_length_of::<M>(v, v.length_squared())
}

/// [`frame_length`] given `l2 = v · v`.
#[inline]
pub(crate) fn frame_length_of<M: Backend>(v: Vec3, l2: f32) -> f32 {
    if l2 >= 1.0e-30 {
        M::sqrt(l2)
    } else {
        length::<M>(v)
    }
}
