//! The `probe` calling nothing: the same start-up, the same volatile
//! inputs and the same panic handler. `probe − empty` is the crate's share.
#![no_std]
#![no_main]

use cortex_m_rt::entry;
use formfactor_cortex_m::probe::exercise;

#[entry]
fn main() -> ! {
    exercise::<true>();
    loop {
        core::hint::spin_loop();
    }
}

unsafe extern "C" {
    /// Never defined: referenced only if a panic path survives.
    fn formfactor_has_a_panic_path() -> !;
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    // SAFETY: never called; the link fails first if anything can call it.
    unsafe { formfactor_has_a_panic_path() }
}
