//! A correctly rounded `f32` square root in integer arithmetic, for ARM
//! cores without an FPU (Cortex-M0, M0+, M3): there every float operation
//! is a library call, and libm's `sqrtf` (a reciprocal-square-root table
//! and Newton steps in 64-bit integers) takes about 600 instructions and
//! 0.9 KB on a Cortex-M0. This one takes one bit of the root per step of
//! a shift-and-subtract loop: no table, no float operation.
//!
//! Self-contained (no `crate::` paths) so that `tests/soft_sqrt.rs` can
//! compile it on the host and compare it with `libm::sqrtf`.

/// `√x` rounded to nearest (ties cannot occur: the square root of a
/// float is never halfway between two floats), bit for bit what a correctly
/// rounded `sqrtf` returns for every non-NaN input: `+0` and `−0` give
/// themselves, `+∞` gives `+∞`, a negative number NaN; NaN gives NaN.
#[inline(never)]
#[must_use]
pub(crate) fn sqrt(x: f32) -> f32 {
    let bits = x.to_bits();
    if bits & 0x7fff_ffff == 0 || bits == 0x7f80_0000 {
        // ±0 and +∞.
        return x;
    }
    if bits > 0x7f80_0000 {
        // NaN, or below zero.
        return f32::NAN;
    }
    // x = m · 2^(e − 23) with m in [2^23, 2^24), subnormals normalised.
    let mut e = (bits >> 23) as i32;
    let mut m = bits & 0x007f_ffff;
    if e == 0 {
        let shift = m.leading_zeros() - 8;
        m <<= shift;
        e = 1 - shift as i32;
    } else {
        m |= 0x0080_0000;
    }
    e -= 127;
    // An even exponent: x = m · 2^(2h − 23), m in [2^23, 2^25).
    if e & 1 != 0 {
        m <<= 1;
    }
    let h = e >> 1;
    // The root of m · 2^25 (an integer in [2^24, 2^25)), one bit at a
    // time from the top: `root` is the root so far, `rest` what m · 2^25
    // exceeds its square by, both kept shifted so that nothing overflows
    // 32 bits.
    let mut rest = m << 1;
    let mut root = 0_u32;
    let mut twice = 0_u32;
    let mut bit = 1_u32 << 24;
    while bit != 0 {
        let t = twice + bit;
        if t <= rest {
            twice = t + bit;
            rest -= t;
            root += bit;
        }
        rest <<= 1;
        bit >>= 1;
    }
    // root = ⌊√(m · 2^25)⌋ in [2^24, 2^25): 25 bits, one more than the
    // result keeps. Round to nearest on the last one: up when it is set
    // and there is a remainder beyond it (the exact root is then above the
    // halfway point). A zero remainder with the last bit set cannot occur:
    // that root would lie exactly halfway.
    if rest != 0 {
        root += root & 1;
    }
    // The significand's hidden bit carries into the exponent field:
    // (root >> 1) is in [2^23, 2^24], and 2^24 (a carry) is exactly the
    // next binade.
    let out = (root >> 1) + (((h + 126) as u32) << 23);
    f32::from_bits(out)
}
