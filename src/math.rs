//! The math backend: every transcendental call of the crate goes through here.
//!
//! [`Libm`] (the `libm` crate, correctly rounded or within 1 ulp for `sqrtf`
//! and within a few ulp for `atan2f`) backs every public function. With the
//! `micromath` feature, [`Micromath`] backs the functions of the `fast`
//! module only; it is never chosen behind a user's back.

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
/// `f32::sqrt`, so this is one of the crate's two `unsafe` blocks (the
/// other is [`sse_sqrt`], below; both are in this module).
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
/// error-free product of [`two_product`](crate::compensated::two_product):
/// for `p = fl(a · b)` the error is exact, so this gives the same bits as
/// Dekker's splitting in two instructions instead of seventeen.
///
/// On hard-float ARM it is `vfnms.f32` (`d = −d + n·m`; the FPv4-SP unit
/// of a Cortex-M4F has it, and so has every later single-precision FPU);
/// the crate's third `unsafe` block. The values travel in core registers,
/// as in [`hardware_sqrt`].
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
const PI2: F2 = F2 {
    hi: core::f32::consts::PI,
    lo: -8.742_278e-8,
};

/// `1/3` as a double-`f32`.
const THIRD: F2 = F2 {
    hi: 0.333_333_34,
    lo: -9.934_108e-9,
};

/// `ln 2` as a double-`f32`.
const LN2: F2 = F2 {
    hi: core::f32::consts::LN_2,
    lo: -1.904_654_2e-9,
};

/// The four-quadrant arctangent of `y / x` in double-`f32` (`[−π, π]`;
/// zero for `x = y = 0`), within about `2⁻⁴²` of the angle, relative, for
/// the exact disk's straddling case, whose terms cancel.
///
/// The octant reduction `t = min / max ∈ [0, 1]`, four halvings
/// `t ← t / (1 + √(1 + t²))` (`atan t` halves each time) down to
/// `t ≤ tan(π/64) ≈ 0.049`, then `atan t = t + t u p(u)` with `u = t²`
/// and `p(u) = −1/3 + u/5 − u²/7 + u³/9` in `f32` (the correction is below
/// `u/3 ≈ 8·10⁻⁴` of `t`, so its `f32` rounding is about `2⁻³⁴` of the
/// result; the series' next term `2⁻⁴⁷`).
#[cfg_attr(target_arch = "arm", inline(never))]
#[cfg_attr(not(target_arch = "arm"), inline)]
pub(crate) fn atan2_f2(y: F2, x: F2) -> F2 {
    let (ay, ax) = (y.abs(), x.abs());
    let swap = ay.hi > ax.hi;
    let (num, den) = if swap { (ax, ay) } else { (ay, ax) };
    if !(den.hi > 0.0) {
        return F2::of(0.0);
    }
    let mut t = num / den;
    let one = F2::of(1.0);
    for _ in 0..4 {
        t = t / (one + (one + t * t).sqrt());
    }
    let u = t.hi * t.hi;
    let p = -1.0 / 3.0 + u * (0.2 + u * (-1.0 / 7.0 + u * (1.0 / 9.0)));
    let mut a = (t + F2::of(t.hi * u * p)).scale(16.0);
    if swap {
        a = PI2.scale(0.5) - a;
    }
    if x.hi < 0.0 {
        a = PI2 - a;
    }
    if y.hi < 0.0 { -a } else { a }
}

/// `ln(1 + z)` in double-`f32` for `z > −1`, within about `2⁻⁴²` of the
/// result, relative: `ln(1 + z) = k ln 2 + 2 atanh(v)` with
/// `1 + z = 2^k w`, `w ∈ [√½, √2)`, `v = (w − 1) / (w + 1)` (for `k = 0`,
/// `v = z / (2 + z)`, relative-accurate however small `z` is), `|v| ≤
/// 0.172`; `2 atanh v = 2v + 2v³/3 + 2v⁵ q(v²)` with the first two terms in
/// double-`f32` and `q` in `f32` (below `v⁴/5 ≈ 2⁻¹²·⁵` of the result).
#[cfg_attr(target_arch = "arm", inline(never))]
#[cfg_attr(not(target_arch = "arm"), inline)]
pub(crate) fn log1p_f2(z: F2) -> F2 {
    let one = F2::of(1.0);
    let w = one + z;
    let e = crate::scale::exponent_of(w.hi * core::f32::consts::FRAC_1_SQRT_2);
    // The exponent k with 2^-k (1 + z) ∈ [√½, √2): w·2^-k, exactly.
    let k = e.saturating_add(1);
    let v = if k == 0 {
        z / (F2::of(2.0) + z)
    } else {
        let m = w.scale(crate::scale::mul_pow2(1.0, -k));
        (m - one) / (m + one)
    };
    let v2 = v * v;
    let q = v2.hi;
    let tail = 0.2
        + q * (1.0 / 7.0
            + q * (1.0 / 9.0
                + q * (1.0 / 11.0 + q * (1.0 / 13.0 + q * (1.0 / 15.0 + q * (1.0 / 17.0))))));
    let series = (v + v * v2 * THIRD + F2::of(v.hi * q * q * tail)).scale(2.0);
    LN2 * F2::of(k as f32) + series
}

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
