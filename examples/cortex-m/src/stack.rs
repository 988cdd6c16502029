//! Stack high-water mark by painting: fill the free stack below the current
//! frame with a pattern, run the code, and find the lowest word that no
//! longer holds the pattern.

/// The pattern.
const PAINT: u32 = 0xC3A5_5A3C;

/// How far below the caller's frame the stack is painted and searched.
pub const WINDOW: usize = 4096;

unsafe extern "C" {
    /// End of `.bss`/`.uninit`, from cortex-m-rt's `link.x`: the lowest
    /// address the stack may grow to.
    static __sheap: u32;
}

/// The current stack pointer.
#[inline(always)]
pub fn sp() -> usize {
    let sp: usize;
    // SAFETY: reads a register.
    unsafe {
        core::arch::asm!("mov {}, sp", out(reg) sp, options(nomem, nostack, preserves_flags))
    };
    sp
}

fn floor(top: usize) -> usize {
    let heap = &raw const __sheap as usize;
    top.saturating_sub(WINDOW).max(heap) & !3
}

/// Paints the window below this function's own frame. The loop is
/// assembly that reads the stack pointer itself and touches no stack, so
/// nothing the compiler saves (before or after) can land in painted words.
#[inline(never)]
pub fn paint() {
    let start = floor(sp());
    // SAFETY: writes only the free stack between `start` (at or above the
    // heap start) and the stack pointer, using r0-r2 and no stack.
    unsafe {
        core::arch::asm!(
            "mov r1, sp",
            "2:",
            "cmp r0, r1",
            "bhs 3f",
            "str r2, [r0]",
            "adds r0, #4",
            "b 2b",
            "3:",
            inout("r0") start => _,
            out("r1") _,
            in("r2") PAINT,
            options(nostack),
        );
    }
}

/// Bytes of stack used below `top` since [`paint`]: `top` minus the lowest
/// word that was overwritten. `WINDOW` or more means the window overflowed.
#[inline(never)]
pub fn used(top: usize) -> usize {
    let mut a = floor(top);
    while a < top {
        // SAFETY: as in `paint`; no longer in use by anyone.
        if unsafe { core::ptr::read_volatile(a as *const u32) } != PAINT {
            return top - a;
        }
        a += 4;
    }
    0
}
