//! The math backend: every transcendental call of the crate goes through here.
//!
//! [`Libm`] (the `libm` crate, correctly rounded or within 1 ulp for `sqrtf`
//! and within a few ulp for `atan2f`) backs every public function. With the
//! `micromath` feature, [`Micromath`] backs the functions of the `fast`
//! module only; it is never chosen behind a user's back.
//!
//! Also here: the fused multiply-add of the error-free product where the
//! core has one (`fma_error`), and the arctangent and `ln(1 + z)` in
//! double-`f32` ([`atan2_f2`], [`log1p_f2`]) for the exact disk's
//! straddling case.

use crate::compensated::F2;

/// The transcendental functions the crate needs, in `f32`.
pub(crate) trait Backend {
    /// Square root; `x ≥ 0` always at the call sites.
    fn sqrt(x: f32) -> f32;
    /// Four-quadrant arctangent of `y / x`, in `[-π, π]`.
    fn atan2(y: f32, x: f32) -> f32;
    /// Whether `atan2` is accurate relative to its result (a few ulp), so
    /// that a sum of angles keeps the accuracy of its terms; an absolute
    /// error instead swamps small angles, and `point_to_polygon` then
    /// always takes its regrouped sum.
    const RELATIVE_ATAN2: bool;
}

/// The accurate backend, `libm`.
pub(crate) struct Libm;

impl Backend for Libm {
    const RELATIVE_ATAN2: bool = true;
    #[inline]
    fn sqrt(x: f32) -> f32 {
        #[cfg(all(target_arch = "arm", target_abi = "eabihf"))]
        {
            hardware_sqrt(x)
        }
        // No FPU: the integer square root, bit for bit the same.
        #[cfg(all(target_arch = "arm", not(target_abi = "eabihf")))]
        {
            crate::soft_sqrt::sqrt(x)
        }
        #[cfg(not(target_arch = "arm"))]
        {
            libm::sqrtf(x)
        }
    }
    #[inline]
    fn atan2(y: f32, x: f32) -> f32 {
        libm::atan2f(y, x)
    }
}

/// The FPU's square root on hard-float ARM targets (Cortex-M4F, M7, M33…).
///
/// libm has no hardware path on ARM: its `sqrtf` is a software loop of
/// about 76 instructions on a Cortex-M4F, and a polygon evaluation takes
/// about eleven square roots. `vsqrt.f32` is correctly rounded, like
/// `sqrtf`, so results are bit-identical; `examples/cortex-m` measures
/// 10–21 % fewer instructions per evaluation with it. Stable `core` has no
/// `f32::sqrt`, so this is one of the crate's four `unsafe` blocks (the
/// others are [`sse_sqrt`] and the two `fma_error`s, below; all are in
/// this module).
#[cfg(all(target_arch = "arm", target_abi = "eabihf"))]
#[allow(unsafe_code)]
#[inline]
fn hardware_sqrt(x: f32) -> f32 {
    let r: u32;
    // The value travels in a core register: stable Rust cannot name the
    // FPU's registers on these targets (its `sreg` class asks for a `vfp2`
    // feature that single-precision FPUs lack), so the block saves `s0`,
    // uses it, and restores it.
    //
    // SAFETY: the block reads `x`'s bits from one core register and writes
    // the root's bits to another. It saves and restores `s0` on the stack
    // (balanced push and pop), touches no other memory and no condition
    // flags (only FPSCR's cumulative exception bits, which nothing reads),
    // and every hard-float ARM ABI target has the VFP unit that executes
    // it.
    unsafe {
        core::arch::asm!(
            "vpush {{s0}}",
            "vmov s0, {x}",
            "vsqrt.f32 s0, s0",
            "vmov {r}, s0",
            "vpop {{s0}}",
            x = in(reg) x.to_bits(),
            r = lateout(reg) r,
            options(pure, nomem, preserves_flags)
        );
    }
    f32::from_bits(r)
}

/// The SSE square root of one `f32` (`sqrtss`, correctly rounded), for
/// the lanes of the batch functions on x86-64: written with the
/// `core::arch` intrinsics so that LLVM sees its generic square root and
/// widens a loop of them to `sqrtps` (or `vsqrtps` with AVX); `libm::sqrtf`
/// is inline assembly there, which it cannot. The crate's second `unsafe`
/// block.
#[cfg(target_arch = "x86_64")]
#[allow(unsafe_code)]
#[inline(always)]
pub(crate) fn sse_sqrt(x: f32) -> f32 {
    use core::arch::x86_64::{_mm_cvtss_f32, _mm_set_ss, _mm_sqrt_ss};
    // SAFETY: the three intrinsics need SSE, which every x86-64 target has
    // (it is part of the architecture's baseline, so
    // `cfg(target_feature = "sse")` holds for every build of this block);
    // they touch no memory.
    unsafe { _mm_cvtss_f32(_mm_sqrt_ss(_mm_set_ss(x))) }
}

/// `a · b − p` with one rounding (a fused multiply-add), for the
/// error-free product of `two_product` (in `compensated`): for
/// `p = fl(a · b)` the error is exact, so this gives the same bits as
/// Dekker's splitting in one instruction instead of seventeen.
///
/// On hard-float ARM it is `vfnms.f32` (`d = −d + n·m`; the FPv4-SP unit
/// of a Cortex-M4F has it, and so has every later single-precision FPU);
/// the crate's third `unsafe` block. The values travel in core registers,
/// as in [`hardware_sqrt`] (stable Rust cannot name the FPU registers in
/// inline assembly on these targets), which costs moves and, in
/// `dot_split`'s loop, a larger frame (`examples/cortex-m`: the
/// `point_to_point` stack bound 436 → 464 B); a naked function with the
/// values in `s0`–`s2` was tried and made that frame larger still (the
/// caller then keeps its values in callee-saved FPU registers).
#[cfg(all(target_arch = "arm", target_abi = "eabihf"))]
#[allow(unsafe_code)]
#[inline]
pub(crate) fn fma_error(a: f32, b: f32, p: f32) -> f32 {
    let r: u32;
    // SAFETY: the block reads three core registers and writes one. It
    // saves and restores `s0`–`s2` on the stack (balanced push and pop),
    // touches no other memory and no condition flags (only FPSCR's
    // cumulative exception bits, which nothing reads); every hard-float
    // ARM ABI target has a VFPv4 (or later) unit, which executes
    // `vfnms.f32`.
    unsafe {
        core::arch::asm!(
            "vpush {{s0-s2}}",
            "vmov s0, {a}",
            "vmov s1, {b}",
            "vmov s2, {p}",
            "vfnms.f32 s2, s0, s1",
            "vmov {r}, s2",
            "vpop {{s0-s2}}",
            a = in(reg) a.to_bits(),
            b = in(reg) b.to_bits(),
            p = in(reg) p.to_bits(),
            r = lateout(reg) r,
            options(pure, nomem, preserves_flags)
        );
    }
    f32::from_bits(r)
}

/// `a · b − p` with one rounding on x86-64 built with the `fma` target
/// feature (`vfmsub231ss`; `-C target-cpu=native` on any x86-64 since
/// 2013): the crate's fourth `unsafe` block. `f32::mul_add` is `std`
/// only.
#[cfg(all(target_arch = "x86_64", target_feature = "fma"))]
#[allow(unsafe_code)]
#[inline(always)]
pub(crate) fn fma_error(a: f32, b: f32, p: f32) -> f32 {
    use core::arch::x86_64::{_mm_cvtss_f32, _mm_fmsub_ss, _mm_set_ss};
    // SAFETY: the intrinsics need FMA and SSE, which this build's
    // `target_feature = "fma"` guarantees (`cfg` above); they touch no
    // memory.
    unsafe { _mm_cvtss_f32(_mm_fmsub_ss(_mm_set_ss(a), _mm_set_ss(b), _mm_set_ss(p))) }
}

/// `π` as a double-`f32`.
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), allow(dead_code))]
const PI2: F2 = F2 {
    hi: core::f32::consts::PI,
    lo: -8.742_278e-8,
};

/// `1/3` as a double-`f32`.
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), allow(dead_code))]
const THIRD: F2 = F2 {
    hi: 0.333_333_34,
    lo: -9.934_108e-9,
};

/// `ln 2` as a double-`f32`.
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), allow(dead_code))]
const LN2: F2 = F2 {
    hi: core::f32::consts::LN_2,
    lo: -1.904_654_2e-9,
};

/// The odd series `x + x q/3 + x q²/5 + x q³/7 + …` for `|q| ≤ 2⁻⁸`
/// (`q = −x²`: `atan x`; `q = x²`: `atanh x`), its first two terms in
/// double-`f32` and the rest (below `q²/5 ≈ 3·10⁻⁶` of the sum) in `f32`,
/// to the term `q⁵/11` (the next below `2⁻⁴⁸`): about `2⁻⁴⁴` relative.
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), allow(dead_code))]
#[cfg_attr(target_arch = "arm", inline(never))]
#[cfg_attr(not(target_arch = "arm"), inline)]
fn odd_series(x: F2, sign: f32) -> F2 {
    let q = (x * x).scale(sign);
    let v = q.hi;
    let tail = 0.2 + v * (1.0 / 7.0 + v * (1.0 / 9.0 + v * (1.0 / 11.0)));
    x + x * q * THIRD + F2::of(x.hi * v * v * tail)
}

/// The nearest eighth `k/8` of `t ∈ [0, 1]` (or `[0, 2)`), as `k`.
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), allow(dead_code))]
#[inline]
fn eighth(t: f32) -> usize {
    // t ≥ 0 and finite at the call sites; the cast saturates otherwise.
    (t * 8.0 + 0.5) as usize
}

/// The four-quadrant arctangent of `y / x` in double-`f32` (`[−π, π]`;
/// zero for `x = y = 0`), within about `2⁻⁴³` of the angle, relative, for
/// the exact disk's straddling case, whose terms cancel.
///
/// The octant reduction `t = min / max ∈ [0, 1]`, then `atan t = atan(k/8)
/// + atan r` with `k/8` the nearest eighth and `r = (t − k/8) / (1 + t k/8)`
/// (`|r| ≤ 1/16`), `atan(k/8)` from a table and `atan r` by
/// [`odd_series`].
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), allow(dead_code))]
#[cfg_attr(target_arch = "arm", inline(never))]
#[cfg_attr(not(target_arch = "arm"), inline)]
pub(crate) fn atan2_f2(y: F2, x: F2) -> F2 {
    let (ay, ax) = (y.abs(), x.abs());
    let swap = ay.hi > ax.hi;
    let (num, den) = if swap { (ax, ay) } else { (ay, ax) };
    if !(den.hi > 0.0) {
        return F2::of(0.0);
    }
    let t = num / den;
    let k = eighth(t.hi);
    let c = F2::of(k as f32 * 0.125);
    let r = (t - c) / (F2::of(1.0) + t * c);
    let base = ATAN_EIGHTHS.get(k).copied().unwrap_or(F2::of(0.0));
    let mut a = base + odd_series(r, -1.0);
    if swap {
        a = PI2.scale(0.5) - a;
    }
    if x.hi < 0.0 {
        a = PI2 - a;
    }
    if y.hi < 0.0 { -a } else { a }
}

/// `ln(1 + z)` in double-`f32` for `z > −1`, within about `2⁻⁴³` of the
/// result, relative: `1 + z = 2^k w` with `w ∈ [1, 2)`, `c = 1 + j/8` the
/// nearest eighth, `ln(1 + z) = k ln 2 + ln c + 2 atanh v` with
/// `v = (w − c) / (w + c)` (`|v| ≤ 1/32`; for `k = j = 0`, `v = z / (2 +
/// z)`, relative-accurate however small `z` is), `ln c` from a table and
/// `atanh v` by [`odd_series`].
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), allow(dead_code))]
#[cfg_attr(target_arch = "arm", inline(never))]
#[cfg_attr(not(target_arch = "arm"), inline)]
pub(crate) fn log1p_f2(z: F2) -> F2 {
    let one = F2::of(1.0);
    let w = one + z;
    let k = crate::scale::exponent_of(w.hi);
    let w = w.scale(crate::scale::mul_pow2(1.0, k.saturating_neg()));
    let j = eighth(w.hi - 1.0);
    let (num, den) = if k == 0 && j == 0 {
        (z, F2::of(2.0) + z)
    } else {
        let c = F2::of(1.0 + j as f32 * 0.125);
        (w - c, w + c)
    };
    let base = LN_EIGHTHS.get(j).copied().unwrap_or(F2::of(0.0));
    LN2 * F2::of(k as f32) + base + odd_series(num / den, 1.0).scale(2.0)
}

/// `atan(k/8)`, `k = 0..=8`, as double-`f32`.
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), allow(dead_code))]
const ATAN_EIGHTHS: [F2; 9] = [
    F2 { hi: 0.0, lo: 0.0 },
    F2 {
        hi: 0.124354996,
        lo: -1.2403822e-9,
    },
    F2 {
        hi: 0.24497867,
        lo: -3.1786778e-9,
    },
    F2 {
        hi: 0.35877067,
        lo: 1.7639499e-9,
    },
    F2 {
        hi: 0.4636476,
        lo: 5.0121587e-9,
    },
    F2 {
        hi: 0.5585993,
        lo: 2.2111598e-8,
    },
    F2 {
        hi: 0.6435011,
        lo: 5.8689373e-9,
    },
    F2 {
        hi: 0.71883,
        lo: 1.01883355e-8,
    },
    F2 {
        hi: core::f32::consts::FRAC_PI_4,
        lo: -2.1855694e-8,
    },
];
/// `ln(1 + j/8)`, `j = 0..=8`, as double-`f32`.
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), allow(dead_code))]
const LN_EIGHTHS: [F2; 9] = [
    F2 { hi: 0.0, lo: 0.0 },
    F2 {
        hi: 0.11778303,
        lo: 3.2986907e-9,
    },
    F2 {
        hi: 0.22314355,
        lo: 3.5408485e-9,
    },
    F2 {
        hi: 0.31845373,
        lo: 1.965855e-9,
    },
    F2 {
        hi: 0.4054651,
        lo: 1.1872889e-8,
    },
    F2 {
        hi: 0.48550782,
        lo: -2.9457792e-10,
    },
    F2 {
        hi: 0.5596158,
        lo: -2.908541e-9,
    },
    F2 {
        hi: 0.62860864,
        lo: 1.5413738e-8,
    },
    F2 {
        hi: core::f32::consts::LN_2,
        lo: -1.9046542e-9,
    },
];

/// The approximate backend, `micromath` (about 2.8e-3 rad error in atan2;
/// its sqrt, up to several percent off, refined by one Newton step; the
/// `fast` module documents the effect on form factors).
#[cfg(feature = "micromath")]
pub(crate) struct Micromath;

#[cfg(feature = "micromath")]
impl Backend for Micromath {
    const RELATIVE_ATAN2: bool = false;
    #[inline]
    fn sqrt(x: f32) -> f32 {
        // micromath's estimate is off by up to a few percent, and the
        // contour sum's fan terms scale with it directly; one Newton step
        // (one division) brings it to about 1e-3 of that.
        // sqrt(0) must be 0 exactly (a zero vector area is an error):
        // micromath's estimate of it is not.
        if !(x > 0.0) {
            return x;
        }
        let s = micromath::F32(x).sqrt().0;
        if s > 0.0 { 0.5 * (s + x / s) } else { s }
    }
    #[inline]
    fn atan2(y: f32, x: f32) -> f32 {
        micromath::F32(y).atan2(micromath::F32(x)).0
    }
}
