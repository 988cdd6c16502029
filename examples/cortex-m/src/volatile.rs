//! Inputs the optimiser cannot see through, and outputs it cannot drop.

use core::ptr::{read_volatile, write_volatile};

use formfactor::{Error, Vec3};

/// Reads a value through a volatile load, so the compiler knows nothing of it.
#[inline(always)]
pub fn input<T: Copy>(x: &T) -> T {
    // SAFETY: `x` is a valid, aligned reference.
    unsafe { read_volatile(x) }
}

static mut SINK: u32 = 0;

/// Stores a word where the compiler must assume someone reads it.
#[inline(always)]
pub fn sink(w: u32) {
    // SAFETY: a word-sized static written by one thread only.
    unsafe { write_volatile(&raw mut SINK, w) }
}

/// Keeps a numeric result (or its error) alive.
#[inline(always)]
pub fn sink_result<E: Into<Error>>(r: Result<f32, E>) {
    match r {
        Ok(x) => sink(x.to_bits()),
        Err(e) => sink(crate::cases::error_code(e.into())),
    }
}

/// Keeps a yes/no result (or its error) alive.
#[inline(always)]
pub fn sink_bool<E: Into<Error>>(r: Result<bool, E>) {
    match r {
        Ok(x) => sink(u32::from(x)),
        Err(e) => sink(crate::cases::error_code(e.into())),
    }
}

/// Keeps a vector alive.
#[inline(always)]
pub fn sink_vec3(v: Vec3) {
    sink(v.x.to_bits() ^ v.y.to_bits().rotate_left(7) ^ v.z.to_bits().rotate_left(13));
}

/// A polygon read through volatile loads: a copy of `src` and a length that
/// the compiler cannot know (clamped to the array, without a panic path).
#[inline(always)]
pub fn polygon<const N: usize>(src: &[Vec3; N], len: &usize) -> ([Vec3; N], usize) {
    (input(src), input(len).min(N))
}
