//! Shared pieces of the Cortex-M probes: the test-vector types, volatile
//! inputs and outputs, stack painting and instruction-count markers.
#![no_std]

pub mod cases;
pub mod probe;
pub mod stack;
pub mod volatile;

/// Marks the start of a measured stretch of code: the QEMU trace is cut
/// between the first instruction of this function and that of
/// [`icount_stop`]. Never inlined, and distinct from `icount_stop` so the
/// linker cannot fold the two.
#[unsafe(no_mangle)]
#[inline(never)]
pub extern "C" fn icount_start() {
    // SAFETY: an empty instruction, no effect on registers or memory.
    unsafe { core::arch::asm!("nop", options(nomem, nostack, preserves_flags)) }
}

/// Marks the end of a measured stretch of code (see [`icount_start`]).
#[unsafe(no_mangle)]
#[inline(never)]
pub extern "C" fn icount_stop() {
    // SAFETY: as above.
    unsafe { core::arch::asm!("nop", "nop", options(nomem, nostack, preserves_flags)) }
}
