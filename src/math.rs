//! The math backend: every transcendental call of the crate goes through here.
//!
//! [`Libm`] (the `libm` crate, correctly rounded or within 1 ulp for `sqrtf`
//! and within a few ulp for `atan2f`) backs every public function. With the
//! `micromath` feature, [`Micromath`] backs the functions of the `fast`
//! module only; it is never chosen behind a user's back.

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
