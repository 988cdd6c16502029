//! Fixed-width lanes of `f32` for the batch functions: plain arrays with
//! element-wise operations written as loops over zipped iterators, which
//! LLVM turns into vector instructions on every target with vector units
//! (SSE2 in a default x86-64 build, AVX2 or AVX-512 with
//! `-C target-cpu=native`, NEON on `aarch64`) and into scalar code
//! elsewhere. No `unsafe`, no allocation.
//!
//! Branches inside a lane become selects: both sides are computed for every
//! lane and [`select`] keeps one, so a side that would divide by zero in a
//! lane that does not take it is harmless. Work that only some lanes need
//! is skipped for a whole chunk with [`Mask::any`].
//!
//! The two transcendental functions are written here rather than taken from
//! `libm`, whose scalar calls (and, on x86 and `aarch64`, inline assembly
//! for the square root) stop the loops from vectorising:
//!
//! - [`sqrt`]: correctly rounded, from an `f64` reciprocal square root
//!   (three Newton steps from a bit-level estimate) and an exact `f64`
//!   residual that moves the candidate by at most one ulp; checked against
//!   `libm::sqrtf` on every mantissa at both exponent parities and at the
//!   extreme exponents (`lanes::tests`). Hard-float and soft-float ARM take
//!   the crate's scalar square root per lane instead (no vector unit, and
//!   `f64` is emulated there).
//! - [`atan2`] for `y ≥ 0`: reduction to `[0, 1]` by one division and a
//!   degree-21 odd polynomial, within 1 ulp of the correctly rounded value
//!   (measured by `lanes::tests`).

use core::ops::{Add, Div, Mul, Neg, Sub};

use crate::vec3::Vec3;

/// The number of lanes processed together.
pub(crate) const LANES: usize = 8;

/// One `f32` per lane.
#[derive(Clone, Copy, Debug)]
pub(crate) struct F(pub(crate) [f32; LANES]);

/// One flag per lane.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Mask(pub(crate) [bool; LANES]);

impl F {
    #[inline(always)]
    pub(crate) const fn splat(x: f32) -> F {
        F([x; LANES])
    }

    #[inline(always)]
    pub(crate) fn map(self, f: impl Fn(f32) -> f32) -> F {
        let mut o = self.0;
        for x in o.iter_mut() {
            *x = f(*x);
        }
        F(o)
    }

    #[inline(always)]
    pub(crate) fn zip(self, b: F, f: impl Fn(f32, f32) -> f32) -> F {
        let mut o = self.0;
        for (x, &y) in o.iter_mut().zip(b.0.iter()) {
            *x = f(*x, y);
        }
        F(o)
    }

    #[inline(always)]
    fn test(self, b: F, f: impl Fn(f32, f32) -> bool) -> Mask {
        let mut o = [false; LANES];
        for ((m, &x), &y) in o.iter_mut().zip(self.0.iter()).zip(b.0.iter()) {
            *m = f(x, y);
        }
        Mask(o)
    }

    #[inline(always)]
    pub(crate) fn lt(self, b: F) -> Mask {
        self.test(b, |x, y| x < y)
    }
    #[inline(always)]
    pub(crate) fn le(self, b: F) -> Mask {
        self.test(b, |x, y| x <= y)
    }
    #[inline(always)]
    pub(crate) fn gt(self, b: F) -> Mask {
        self.test(b, |x, y| x > y)
    }
    #[inline(always)]
    pub(crate) fn ge(self, b: F) -> Mask {
        self.test(b, |x, y| x >= y)
    }

    #[inline(always)]
    pub(crate) fn abs(self) -> F {
        self.map(f32::abs)
    }

    /// The larger of the two, lane by lane (`self` where either is NaN is
    /// not needed: callers pass finite values).
    #[inline(always)]
    pub(crate) fn max(self, b: F) -> F {
        self.zip(b, |x, y| if y > x { y } else { x })
    }
}

impl Mask {
    #[inline(always)]
    pub(crate) const fn splat(b: bool) -> Mask {
        Mask([b; LANES])
    }
    #[inline(always)]
    fn zip(self, b: Mask, f: impl Fn(bool, bool) -> bool) -> Mask {
        let mut o = self.0;
        for (x, &y) in o.iter_mut().zip(b.0.iter()) {
            *x = f(*x, y);
        }
        Mask(o)
    }
    #[inline(always)]
    pub(crate) fn and(self, b: Mask) -> Mask {
        self.zip(b, |x, y| x & y)
    }
    #[inline(always)]
    pub(crate) fn or(self, b: Mask) -> Mask {
        self.zip(b, |x, y| x | y)
    }
    #[inline(always)]
    pub(crate) fn and_not(self, b: Mask) -> Mask {
        self.zip(b, |x, y| x & !y)
    }
    #[inline(always)]
    pub(crate) fn not(self) -> Mask {
        let mut o = self.0;
        for x in o.iter_mut() {
            *x = !*x;
        }
        Mask(o)
    }
    /// Whether any lane is set.
    #[inline(always)]
    pub(crate) fn any(self) -> bool {
        self.0.iter().fold(false, |a, &b| a | b)
    }
}

/// `if m { a } else { b }`, lane by lane.
#[inline(always)]
pub(crate) fn select(m: Mask, a: F, b: F) -> F {
    let mut o = b.0;
    for ((x, &y), &c) in o.iter_mut().zip(a.0.iter()).zip(m.0.iter()) {
        *x = if c { y } else { *x };
    }
    F(o)
}

macro_rules! binary {
    ($trait:ident, $method:ident, $op:tt) => {
        impl $trait for F {
            type Output = F;
            #[inline(always)]
            fn $method(self, b: F) -> F {
                self.zip(b, |x, y| x $op y)
            }
        }
        impl $trait<f32> for F {
            type Output = F;
            #[inline(always)]
            fn $method(self, b: f32) -> F {
                self.map(|x| x $op b)
            }
        }
    };
}
binary!(Add, add, +);
binary!(Sub, sub, -);
binary!(Mul, mul, *);
binary!(Div, div, /);

impl Neg for F {
    type Output = F;
    #[inline(always)]
    fn neg(self) -> F {
        self.map(|x| -x)
    }
}

/// A vector per lane, structure of arrays.
#[derive(Clone, Copy, Debug)]
pub(crate) struct V3 {
    pub(crate) x: F,
    pub(crate) y: F,
    pub(crate) z: F,
}

impl V3 {
    pub(crate) const ZERO: V3 = V3::splat(Vec3::ZERO);

    #[inline(always)]
    pub(crate) const fn splat(v: Vec3) -> V3 {
        V3 {
            x: F::splat(v.x),
            y: F::splat(v.y),
            z: F::splat(v.z),
        }
    }

    /// `v − self` for one vector `v` shared by every lane.
    #[inline(always)]
    pub(crate) fn to(self, v: Vec3) -> V3 {
        V3 {
            x: F::splat(v.x) - self.x,
            y: F::splat(v.y) - self.y,
            z: F::splat(v.z) - self.z,
        }
    }

    #[inline(always)]
    pub(crate) fn dot(self, o: V3) -> F {
        self.x * o.x + self.y * o.y + self.z * o.z
    }

    /// The dot product with one vector shared by every lane.
    #[inline(always)]
    pub(crate) fn dot_splat(self, o: Vec3) -> F {
        self.x * o.x + self.y * o.y + self.z * o.z
    }

    #[inline(always)]
    pub(crate) fn cross(self, o: V3) -> V3 {
        V3 {
            x: self.y * o.z - self.z * o.y,
            y: self.z * o.x - self.x * o.z,
            z: self.x * o.y - self.y * o.x,
        }
    }

    #[inline(always)]
    pub(crate) fn length_squared(self) -> F {
        self.dot(self)
    }

    #[inline(always)]
    pub(crate) fn scale(self, s: F) -> V3 {
        V3 {
            x: self.x * s,
            y: self.y * s,
            z: self.z * s,
        }
    }

    #[inline(always)]
    pub(crate) fn div(self, s: F) -> V3 {
        V3 {
            x: self.x / s,
            y: self.y / s,
            z: self.z / s,
        }
    }

    #[inline(always)]
    pub(crate) fn max_abs(self) -> F {
        self.x.abs().max(self.y.abs()).max(self.z.abs())
    }
}

/// `if m { a } else { b }` for vectors.
#[inline(always)]
pub(crate) fn select3(m: Mask, a: V3, b: V3) -> V3 {
    V3 {
        x: select(m, a.x, b.x),
        y: select(m, a.y, b.y),
        z: select(m, a.z, b.z),
    }
}

impl Add for V3 {
    type Output = V3;
    #[inline(always)]
    fn add(self, o: V3) -> V3 {
        V3 {
            x: self.x + o.x,
            y: self.y + o.y,
            z: self.z + o.z,
        }
    }
}

impl Sub for V3 {
    type Output = V3;
    #[inline(always)]
    fn sub(self, o: V3) -> V3 {
        V3 {
            x: self.x - o.x,
            y: self.y - o.y,
            z: self.z - o.z,
        }
    }
}

impl Neg for V3 {
    type Output = V3;
    #[inline(always)]
    fn neg(self) -> V3 {
        V3 {
            x: -self.x,
            y: -self.y,
            z: -self.z,
        }
    }
}

/// The correctly rounded square root of `x`, for `x` positive and normal
/// (`f32::MIN_POSITIVE ≤ x ≤ f32::MAX`; the callers test `x ≥ 10⁻³⁰`
/// before they use the result). Other inputs give a finite or NaN value
/// that the callers discard.
///
/// ```text
/// y ≈ 1/√x: bit-level estimate (3.4 %), three Newton steps in f64 (≈ 2⁻³⁵)
/// t = fl32(x · y)                    within one ulp of √x
/// r = x − t²                          exact in f64 (t² has 48 bits)
/// t ± 1 ulp where (t ± ulp/2)² is on the other side of x  (exact in f64)
/// ```
#[inline(always)]
pub(crate) fn sqrt(x: F) -> F {
    #[cfg(not(target_arch = "arm"))]
    {
        x.map(sqrt_rounded)
    }
    #[cfg(target_arch = "arm")]
    {
        use crate::math::{Backend, Libm};
        x.map(Libm::sqrt)
    }
}

/// One lane of [`sqrt`].
#[cfg(any(not(target_arch = "arm"), test))]
#[inline(always)]
fn sqrt_rounded(x: f32) -> f32 {
    let xd = f64::from(x);
    let mut y = f64::from_bits(0x5fe6_eb50_c7b5_37a9_u64.wrapping_sub(xd.to_bits() >> 1));
    let h = 0.5 * xd;
    y *= 1.5 - h * y * y;
    y *= 1.5 - h * y * y;
    y *= 1.5 - h * y * y;
    #[allow(clippy::cast_possible_truncation)] // the rounding to f32 is the point
    let t = (xd * y) as f32;
    let td = f64::from(t);
    // Exact: t² has at most 48 significant bits and lies within a few ulp
    // of x.
    let r = xd - td * td;
    // Half the spacing of the f32 numbers above t, and below it (half of
    // that where t is a power of two).
    let half = f64::from(f32::from_bits(t.to_bits() & 0x7f80_0000)) * (1.0 / 16_777_216.0);
    let below = if t.to_bits() & 0x007f_ffff == 0 {
        0.5 * half
    } else {
        half
    };
    // (t + half)² < x  ⟺  r > (2t + half) · half, and the mirror image;
    // no midpoint is a square root of an f32, so there are no ties.
    let bits = t.to_bits();
    let bits = if r > (2.0 * td + half) * half {
        bits.wrapping_add(1)
    } else if r < (below - 2.0 * td) * below {
        bits.wrapping_sub(1)
    } else {
        bits
    };
    f32::from_bits(bits)
}

/// `(atan(a) − a) / a³` as a polynomial in `z = a²` on `[0, 1]`
/// (Chebyshev interpolation at 10 nodes; its own error is below 0.03 ulp
/// of `atan`, under the rounding of its evaluation).
const ATAN_POLY: [f32; 10] = [
    -0.333_333_34,
    0.199_999_5,
    -0.142_840_03,
    0.110_882_52,
    -0.089_317_724,
    0.070_317_49,
    -0.048_957_55,
    0.026_301_91,
    -0.009_142_896,
    0.001_488_287_8,
];

/// `atan2(y, x)` for `y ≥ 0` (in `[0, π]`), lane by lane, within one ulp
/// of the correctly rounded value; `atan2(0, 0) = 0`.
///
/// ```text
/// a = min(y, |x|) / max(y, |x|) ∈ [0, 1],  atan(a) = a + a z P(z),  z = a²
/// θ = atan(a), π/2 − atan(a), π − atan(a) or π/2 + atan(a) by octant,
///     the multiple of π/2 carried as a sum of two f32
/// ```
#[inline(always)]
pub(crate) fn atan2(y: F, x: F) -> F {
    let mut o = [0.0_f32; LANES];
    for ((o, &y), &x) in o.iter_mut().zip(y.0.iter()).zip(x.0.iter()) {
        *o = atan2_lane(y, x);
    }
    F(o)
}

#[inline(always)]
fn atan2_lane(y: f32, x: f32) -> f32 {
    // π/2 and π as f32 plus their rounding errors.
    const PI_2: (f32, f32) = (core::f32::consts::FRAC_PI_2, -4.371_139e-8);
    const PI: (f32, f32) = (core::f32::consts::PI, -8.742_278e-8);
    let ax = x.abs();
    let steep = y > ax;
    let (num, den) = if steep { (ax, y) } else { (y, ax) };
    let a = if den > 0.0 { num / den } else { 0.0 };
    let z = a * a;
    let q = ATAN_POLY.iter().rev().fold(0.0_f32, |acc, &c| acc * z + c);
    let tail = a * z * q;
    // θ = base ± atan(a).
    let (base, minus) = match (steep, x < 0.0) {
        (false, false) => ((0.0, 0.0), false),
        (true, false) => (PI_2, true),
        (false, true) => (PI, true),
        (true, true) => (PI_2, false),
    };
    if minus {
        base.0 + ((base.1 - tail) - a)
    } else {
        base.0 + (a + (base.1 + tail))
    }
}

/// `θ − sin θ` by its series (the scalar path's, `point_to_polygon`), for
/// `0 ≤ θ ≤ π/2`, with relative error below 2⁻²⁴.
#[inline(always)]
pub(crate) fn theta_minus_sin(theta: F) -> F {
    theta.map(|theta| {
        let t2 = theta * theta;
        theta
            * t2
            * (1.0 / 6.0
                - t2 * (1.0 / 120.0
                    - t2 * (1.0 / 5040.0
                        - t2 * (1.0 / 362_880.0
                            - t2 * (1.0 / 39_916_800.0 - t2 * (1.0 / 6_227_020_800.0))))))
    })
}

/// `2^−e` for each lane's `m = 2^e · (1 + f)`, where `m` is positive and
/// normal with `e ≤ 126`, so that `m · 2^−e ∈ [1, 2)`; and whether the lane
/// met that condition (zero, subnormal, too large, infinite or NaN do not).
#[inline(always)]
pub(crate) fn inverse_pow2(m: F) -> (F, Mask) {
    let mut o = [0.0_f32; LANES];
    let mut ok = [false; LANES];
    for ((o, ok), &m) in o.iter_mut().zip(ok.iter_mut()).zip(m.0.iter()) {
        let biased = (m.to_bits() >> 23) & 0x1ff;
        // biased in [1, 253]: 254 − biased is a normal biased exponent.
        *ok = (1..=253).contains(&biased);
        *o = f32::from_bits(254_u32.wrapping_sub(biased).wrapping_shl(23) & 0x7f80_0000);
    }
    (F(o), Mask(ok))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sqrt_is_correctly_rounded_on_every_mantissa() {
        // √(m · 2^e) depends on m and the parity of e only, up to an
        // exact power-of-two factor; the extreme exponents add the ends of
        // the range (2^-126 and the largest finite numbers).
        let mut mismatches = 0_u32;
        for e in [1_u32, 2, 126, 127, 253, 254] {
            for m in 0..(1_u32 << 23) {
                let x = f32::from_bits((e << 23) | m);
                if sqrt_rounded(x).to_bits() != libm::sqrtf(x).to_bits() {
                    mismatches += 1;
                }
            }
        }
        assert_eq!(mismatches, 0);
    }

    #[test]
    fn atan2_within_one_ulp_of_the_rounded_value() {
        let mut worst = 0_i64;
        let mut state = 0x1234_5678_9abc_def0_u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        for i in 0..2_000_000_u32 {
            let r = next();
            // Positive y over 2^-60…2^60, x of either sign, and ratios
            // spread over every octant.
            let y = f32::from_bits(0x0d80_0000 + ((r as u32) % 0x6000_0000));
            let ratio = f32::from_bits(0x2000_0000 + (((r >> 32) as u32) % 0x3f00_0000));
            let x = if i % 2 == 0 { y * ratio } else { -y * ratio };
            let got = atan2_lane(y, x);
            #[allow(clippy::cast_possible_truncation)]
            let want = libm::atan2(f64::from(y), f64::from(x)) as f32;
            let d = (i64::from(got.to_bits()) - i64::from(want.to_bits())).abs();
            assert!(d <= 1, "atan2({y:e}, {x:e}) = {got:e}, libm {want:e}");
            worst = worst.max(d);
        }
        assert_eq!(atan2_lane(0.0, 0.0), 0.0);
        assert_eq!(atan2_lane(0.0, -1.0), core::f32::consts::PI);
        assert_eq!(atan2_lane(1.0, 0.0), core::f32::consts::FRAC_PI_2);
        assert!(worst <= 1);
    }
}
