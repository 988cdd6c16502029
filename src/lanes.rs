//! Fixed-width lanes of `f32` for the batch functions: plain arrays with
//! element-wise operations written as loops over zipped iterators, which
//! LLVM turns into vector instructions on every target with vector units
//! (SSE2 in a default x86-64 build, AVX2 or AVX-512 with
//! `-C target-cpu=native`, NEON on `aarch64`) and into scalar code
//! elsewhere. No allocation; no `unsafe` but the SSE square root, which
//! lives with the crate's other hardware square root in `math`.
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

/// The number of lanes processed together: 16 with AVX-512 (one register),
/// 8 on the other 64-bit targets (one AVX register, two SSE2 or NEON ones:
/// measured faster than 4 on SSE2 by `examples/accuracy`'s throughput bin,
/// as the two halves' instructions overlap), and 1 on 32-bit ARM, which has
/// no vector unit for `f32` lanes and little stack (the Cortex-M vectors
/// measure the batch's stack, with 8 far-field vertices: 1.6 KB on a
/// Cortex-M4F and 1.9 KB on a Cortex-M0 with 1 lane; 3.8 KB on the M4F
/// with 2 lanes and 16 vertices).
#[cfg(target_feature = "avx512f")]
pub(crate) const LANES: usize = 16;
/// See the AVX-512 definition.
#[cfg(all(not(target_feature = "avx512f"), not(target_arch = "arm")))]
pub(crate) const LANES: usize = 8;
/// See the AVX-512 definition.
#[cfg(target_arch = "arm")]
pub(crate) const LANES: usize = 1;

/// One `f32` per lane.
#[derive(Clone, Copy, Debug)]
pub(crate) struct F(pub(crate) [f32; LANES]);

/// One flag per lane: all bits set for true, none for false (the form
/// vector comparisons produce, so that selects are bitwise).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Mask(pub(crate) [u32; LANES]);

/// The mask word of a flag.
#[inline(always)]
const fn word(b: bool) -> u32 {
    if b { u32::MAX } else { 0 }
}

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
        let mut o = [0_u32; LANES];
        for ((m, &x), &y) in o.iter_mut().zip(self.0.iter()).zip(b.0.iter()) {
            *m = word(f(x, y));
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

    /// Whether each lane is zero (either sign).
    #[inline(always)]
    pub(crate) fn eq_zero(self) -> Mask {
        self.test(F::splat(0.0), |x, y| x == y)
    }
}

impl Mask {
    #[inline(always)]
    pub(crate) const fn splat(b: bool) -> Mask {
        Mask([word(b); LANES])
    }
    #[inline(always)]
    fn zip(self, b: Mask, f: impl Fn(u32, u32) -> u32) -> Mask {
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
    pub(crate) fn xor(self, b: Mask) -> Mask {
        self.zip(b, |x, y| x ^ y)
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
        self.0.iter().fold(0, |a, &b| a | b) != 0
    }
    /// Whether every lane is set.
    #[inline(always)]
    pub(crate) fn all(self) -> bool {
        self.0.iter().fold(u32::MAX, |a, &b| a & b) != 0
    }
    /// One bit per lane, lane `i` in bit `i` (at most 16 lanes).
    #[inline(always)]
    pub(crate) fn bits(self) -> u32 {
        self.0
            .iter()
            .enumerate()
            .fold(0, |b, (i, &m)| b | ((m & 1) << (i & 31)))
    }
    /// Whether lane `i` is set (false beyond the last lane).
    #[inline(always)]
    pub(crate) fn lane(self, i: usize) -> bool {
        self.0.get(i).is_some_and(|&m| m != 0)
    }
}

/// `if m { a } else { b }`, lane by lane.
#[inline(always)]
pub(crate) fn select(m: Mask, a: F, b: F) -> F {
    let mut o = b.0;
    for ((x, &y), &c) in o.iter_mut().zip(a.0.iter()).zip(m.0.iter()) {
        *x = f32::from_bits((y.to_bits() & c) | (x.to_bits() & !c));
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
    #[cfg(target_arch = "x86_64")]
    {
        x.map(crate::math::sse_sqrt)
    }
    #[cfg(all(not(target_arch = "arm"), not(target_arch = "x86_64")))]
    {
        sqrt_rounded(x)
    }
    #[cfg(target_arch = "arm")]
    {
        use crate::math::{Backend, Libm};
        x.map(Libm::sqrt)
    }
}

/// `f64` per lane, for the steps of [`sqrt`].
#[cfg(any(all(not(target_arch = "arm"), not(target_arch = "x86_64")), test))]
type D = [f64; LANES];

/// `f(a[i])` for every lane, as one loop the vectoriser sees whole.
#[cfg(any(all(not(target_arch = "arm"), not(target_arch = "x86_64")), test))]
#[inline(always)]
fn each<T: Copy, U: Copy + Default>(a: [T; LANES], f: impl Fn(T) -> U) -> [U; LANES] {
    let mut o = [U::default(); LANES];
    for (o, &a) in o.iter_mut().zip(a.iter()) {
        *o = f(a);
    }
    o
}

/// `f(a[i], b[i])` for every lane.
#[cfg(any(all(not(target_arch = "arm"), not(target_arch = "x86_64")), test))]
#[inline(always)]
fn each2<T: Copy, S: Copy, U: Copy + Default>(
    a: [T; LANES],
    b: [S; LANES],
    f: impl Fn(T, S) -> U,
) -> [U; LANES] {
    let mut o = [U::default(); LANES];
    for ((o, &a), &b) in o.iter_mut().zip(a.iter()).zip(b.iter()) {
        *o = f(a, b);
    }
    o
}

/// The steps of [`sqrt`], each one loop over the lanes (a loop whose body
/// held the whole algorithm would keep its branches and stay scalar).
#[cfg(any(all(not(target_arch = "arm"), not(target_arch = "x86_64")), test))]
#[inline(always)]
fn sqrt_rounded(x: F) -> F {
    let xd: D = each(x.0, f64::from);
    let mut y: D = each(xd, |x| {
        f64::from_bits(0x5fe6_eb50_c7b5_37a9_u64.wrapping_sub(x.to_bits() >> 1))
    });
    let h: D = each(xd, |x| 0.5 * x);
    for _ in 0..3 {
        y = each2(y, h, |y, h| y * (1.5 - h * y * y));
    }
    #[allow(clippy::cast_possible_truncation)] // the rounding to f32 is the point
    let t: [f32; LANES] = each2(xd, y, |x, y| (x * y) as f32);
    let td: D = each(t, f64::from);
    // Exact: t² has at most 48 significant bits and lies within a few ulp
    // of x.
    let r: D = each2(xd, td, |x, t| x - t * t);
    // Half the spacing of the f32 numbers above t, and below it (half of
    // that where t is a power of two).
    let half: D = each(t, |t| {
        f64::from(f32::from_bits(t.to_bits() & 0x7f80_0000)) * (1.0 / 16_777_216.0)
    });
    let pow2: [u32; LANES] = each(t, |t| word(t.to_bits() & 0x007f_ffff == 0));
    let below: D = each2(half, pow2, |h, p| {
        f64::from_bits(h.to_bits() - (u64::from(p & 1) << 52))
    });
    // (t + half)² < x  ⟺  r > (2t + half) · half, and the mirror image;
    // no midpoint is a square root of an f32, so there are no ties.
    let lim_up: D = each2(td, half, |t, h| (2.0 * t + h) * h);
    let lim_down: D = each2(td, below, |t, b| (b - 2.0 * t) * b);
    let up: [u32; LANES] = each2(r, lim_up, |r, l| u32::from(r > l));
    let down: [u32; LANES] = each2(r, lim_down, |r, l| u32::from(r < l));
    let bits = each2(each(t, f32::to_bits), up, u32::wrapping_add);
    F(each(each2(bits, down, u32::wrapping_sub), f32::from_bits))
}

/// `(atan(a) − a) / a³` as a polynomial in `z = a²` on `[0, 1]`
/// (Chebyshev interpolation at 10 nodes; its own error is below 0.03 ulp
/// of `atan`, under the rounding of its evaluation).
const ATAN_TAIL: [f32; 10] = [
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
    // π/2 and π as f32 plus their rounding errors.
    const PI_2: (f32, f32) = (core::f32::consts::FRAC_PI_2, -4.371_139e-8);
    const PI: (f32, f32) = (core::f32::consts::PI, -8.742_278e-8);
    let zero = F::splat(0.0);
    let ax = x.abs();
    let steep = y.gt(ax);
    let num = select(steep, ax, y);
    let den = select(steep, y, ax);
    let a = select(den.gt(zero), num / den, zero);
    let z = a * a;
    let mut q = F::splat(0.0);
    for &c in ATAN_TAIL.iter().rev() {
        q = q * z + c;
    }
    let tail = a * z * q;
    // θ = base ± atan(a): base 0 (+), π/2 (−) when steep, π (−) for x < 0,
    // π/2 (+) for both.
    let back = x.lt(zero);
    let minus = steep.xor(back);
    let hi = select(steep, F::splat(PI_2.0), select(back, F::splat(PI.0), zero));
    let lo = select(steep, F::splat(PI_2.1), select(back, F::splat(PI.1), zero));
    let plus = hi + (a + (lo + tail));
    let less = hi + ((lo - tail) - a);
    select(minus, less, plus)
}

#[cfg(test)]
fn atan2_lane(y: f32, x: f32) -> f32 {
    atan2(F::splat(y), F::splat(x)).0[0]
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

/// `a · b` per lane by the crate's compensated `f32` dot product (Dekker's
/// product, Knuth's sum: error about `ε |a · b| + ε² Σ |aᵢ bᵢ|`), the same
/// operations as the scalar path's, so the same bits on every target and
/// lane count; branch-free, so the lanes vectorise.
#[inline(always)]
pub(crate) fn dot_accurate(a: V3, b: V3) -> F {
    let mut o = [0.0_f32; LANES];
    let lanes =
        a.x.0
            .iter()
            .zip(a.y.0.iter())
            .zip(a.z.0.iter())
            .zip(b.x.0.iter().zip(b.y.0.iter()).zip(b.z.0.iter()));
    for (o, (((&ax, &ay), &az), ((&bx, &by), &bz))) in o.iter_mut().zip(lanes) {
        *o = crate::compensated::dot_accurate(Vec3::new(ax, ay, az), Vec3::new(bx, by, bz));
    }
    F(o)
}

/// `2^−e` for each lane's `m = 2^e · (1 + f)`, where `m` is positive and
/// normal with `e ≤ 126`, so that `m · 2^−e ∈ [1, 2)`; and whether the lane
/// met that condition (zero, subnormal, too large, infinite or NaN do not).
#[inline(always)]
pub(crate) fn inverse_pow2(m: F) -> (F, Mask) {
    let mut o = [0.0_f32; LANES];
    let mut ok = [0_u32; LANES];
    for ((o, ok), &m) in o.iter_mut().zip(ok.iter_mut()).zip(m.0.iter()) {
        let biased = (m.to_bits() >> 23) & 0x1ff;
        // biased in [1, 253]: 254 − biased is a normal biased exponent.
        *ok = word((1..=253).contains(&biased));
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
        // the range (2^-126 and the largest finite numbers). A debug build
        // checks every 61st mantissa.
        let step = if cfg!(debug_assertions) { 61 } else { 1 };
        let mut mismatches = 0_u32;
        let mut checked = 0_u32;
        for e in [1_u32, 2, 126, 127, 253, 254] {
            let mut m = 0_u32;
            while m < (1 << 23) {
                let mut x = F::splat(1.0);
                for v in x.0.iter_mut() {
                    *v = f32::from_bits((e << 23) | (m % (1 << 23)));
                    m += step;
                }
                let got = sqrt_rounded(x);
                for (&g, &x) in got.0.iter().zip(x.0.iter()) {
                    checked += 1;
                    if g.to_bits() != libm::sqrtf(x).to_bits() {
                        mismatches += 1;
                    }
                }
            }
        }
        assert_eq!(mismatches, 0, "of {checked}");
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
