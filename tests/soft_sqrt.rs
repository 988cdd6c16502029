//! The integer square root of soft-float ARM builds (`src/soft_sqrt.rs`,
//! compiled here on the host) against `libm::sqrtf`, which is correctly
//! rounded: bit for bit, over every float in `[1, 4)` (both exponent
//! parities, every significand), every subnormal significand with a
//! stride, the ends of the range, the specials and pseudo-random bits.

#[allow(dead_code)]
#[path = "../src/soft_sqrt.rs"]
mod soft_sqrt;

fn same(x: f32) {
    let (got, want) = (soft_sqrt::sqrt(x), libm::sqrtf(x));
    assert!(
        got.to_bits() == want.to_bits() || (got.is_nan() && want.is_nan()),
        "sqrt({x:e}) (bits {:#010x}): {got:e} ({:#010x}), libm {want:e} ({:#010x})",
        x.to_bits(),
        got.to_bits(),
        want.to_bits()
    );
}

#[test]
fn every_float_of_two_binades() {
    for bits in 1.0_f32.to_bits()..4.0_f32.to_bits() {
        same(f32::from_bits(bits));
    }
}

#[test]
fn subnormals_and_range_ends() {
    for bits in (1..0x0080_0000_u32).step_by(97) {
        same(f32::from_bits(bits));
    }
    for bits in [
        1,
        2,
        3,
        0x007f_ffff,
        0x0080_0000,
        0x0080_0001,
        0x7f7f_ffff,
        0x7f7f_fffe,
    ] {
        same(f32::from_bits(bits));
    }
}

#[test]
fn specials() {
    for x in [
        0.0,
        -0.0,
        f32::INFINITY,
        f32::NEG_INFINITY,
        f32::NAN,
        -1.0,
        -f32::MIN_POSITIVE,
        -1e-45,
    ] {
        same(x);
    }
    assert_eq!(soft_sqrt::sqrt(-0.0).to_bits(), (-0.0_f32).to_bits());
    assert_eq!(soft_sqrt::sqrt(4.0), 2.0);
}

#[test]
fn pseudo_random_bits() {
    let mut s = 0x9e37_79b9_u32;
    for _ in 0..2_000_000 {
        s ^= s << 13;
        s ^= s >> 17;
        s ^= s << 5;
        same(f32::from_bits(s));
    }
}
