//! Size and no-panic probe: calls every public function of the crate (see
//! `src/probe.rs`) and formats nothing.
//!
//! Its panic handler calls a function that is declared and never defined,
//! so the link fails if any panic path survives optimisation.
//!
//! Built with `FORMFACTOR_PROBE_ONLY=<name>[,<name>…]` (names of
//! `probe::FUNCTIONS`) it calls those functions only: the crate's size
//! as that function uses it is this probe minus the `empty` probe.
#![no_std]
#![no_main]

use cortex_m_rt::entry;
use formfactor_cortex_m::probe::exercise;

#[entry]
fn main() -> ! {
    exercise::<false>();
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
