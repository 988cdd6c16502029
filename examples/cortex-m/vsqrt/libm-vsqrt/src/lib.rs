//! libm with a hardware `sqrtf` (experiment only, see `../Cargo.toml`).
#![no_std]

pub use upstream::*;

/// `√x` by the FPU's `vsqrt.f32`: correctly rounded, like libm's.
#[cfg(all(target_arch = "arm", target_abi = "eabihf"))]
#[inline]
pub fn sqrtf(x: f32) -> f32 {
    // SAFETY: eabihf cores have the FPU; the routine below follows the
    // hard-float calling convention (argument and result in s0).
    unsafe { formfactor_vsqrtf(x) }
}

#[cfg(all(target_arch = "arm", target_abi = "eabihf"))]
unsafe extern "C" {
    fn formfactor_vsqrtf(x: f32) -> f32;
}

// A two-instruction routine in module-level assembly: rustc's `asm!`
// refuses FPU register operands on this target (it wants the `vfp2`
// feature), and the module assembler needs the FPU named.
#[cfg(all(target_arch = "arm", target_abi = "eabihf"))]
core::arch::global_asm!(
    ".section .text.formfactor_vsqrtf,\"ax\",%progbits",
    ".global formfactor_vsqrtf",
    ".type formfactor_vsqrtf,%function",
    ".thumb_func",
    "formfactor_vsqrtf:",
    ".fpu fpv4-sp-d16",
    "vsqrt.f32 s0, s0",
    "bx lr",
    ".size formfactor_vsqrtf, . - formfactor_vsqrtf",
);
