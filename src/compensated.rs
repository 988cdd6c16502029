//! Error-free transformations in `f32` (Dekker's product, Knuth's sum),
//! for dot products that stay accurate when their terms cancel, as the
//! cosine of a grazing angle does, and the double-`f32` numbers ([`F2`],
//! about 44 significant bits) built on them, for the exact disk's hard
//! cases on cores without double precision.
//!
//! The error-free product takes the core's fused multiply-add where it has
//! one (`vfma` on hard-float ARM, `vfmadd` on x86 built with the `fma`
//! target feature) and Dekker's splitting elsewhere: both are exact, so
//! the results are bit-identical on every target.
//!
//! Sources: T. J. Dekker, "A floating-point technique for extending the
//! available precision", Numer. Math. 18, 1971; T. Ogita, S. M. Rump and
//! S. Oishi, "Accurate sum and dot product", SIAM J. Sci. Comput. 26, 2005;
//! M. Joldes, J.-M. Muller and V. Popescu, "Tight and rigorous error bounds
//! for basic building blocks of double-word arithmetic", ACM TOMS 44, 2017
//! (the double-word sum, product, quotient and square root).

use crate::vec3::Vec3;

/// `a + b = s + e` exactly (Knuth's two-sum).
#[inline]
pub(crate) fn two_sum(a: f32, b: f32) -> (f32, f32) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// Splits `a` into two halves of 12 significant bits, `a = hi + lo`.
#[cfg(not(any(
    all(target_arch = "arm", target_abi = "eabihf"),
    all(target_arch = "x86_64", target_feature = "fma")
)))]
#[inline]
fn split(a: f32) -> (f32, f32) {
    let c = 4097.0 * a;
    let hi = c - (c - a);
    (hi, a - hi)
}

/// `a · b = p + e` exactly (the error-free product), for `|a|, |b|` well
/// inside the range (the callers pass scaled values, below 2⁶⁰ and with
/// products above 2⁻¹⁰⁰): the fused multiply-add's `e = a·b − p` where the
/// core has one (`math::fma_error`), Dekker's
/// splitting otherwise. Both give the exact error, so the same bits.
#[inline]
pub(crate) fn two_product(a: f32, b: f32) -> (f32, f32) {
    let p = a * b;
    #[cfg(any(
        all(target_arch = "arm", target_abi = "eabihf"),
        all(target_arch = "x86_64", target_feature = "fma")
    ))]
    {
        (p, crate::math::fma_error(a, b, p))
    }
    #[cfg(not(any(
        all(target_arch = "arm", target_abi = "eabihf"),
        all(target_arch = "x86_64", target_feature = "fma")
    )))]
    {
        let (ah, al) = split(a);
        let (bh, bl) = split(b);
        (p, ((ah * bh - p) + ah * bl + al * bh) + al * bl)
    }
}

/// Dekker's product alone, for the test that the hardware one gives the
/// same bits.
#[cfg(test)]
fn dekker(a: f32, b: f32) -> (f32, f32) {
    let sp = |a: f32| {
        let c = 4097.0 * a;
        let hi = c - (c - a);
        (hi, a - hi)
    };
    let p = a * b;
    let (ah, al) = sp(a);
    let (bh, bl) = sp(b);
    (p, ((ah * bh - p) + ah * bl + al * bh) + al * bl)
}

/// `a − b` as an unevaluated sum `hi + lo`, exactly (componentwise
/// two-sum), for finite `a`, `b` whose difference does not overflow.
#[inline]
pub(crate) fn difference(a: Vec3, b: Vec3) -> (Vec3, Vec3) {
    let (x, ex) = two_sum(a.x, -b.x);
    let (y, ey) = two_sum(a.y, -b.y);
    let (z, ez) = two_sum(a.z, -b.z);
    (Vec3::new(x, y, z), Vec3::new(ex, ey, ez))
}

hf_abi! {
    /// `a · (hi + lo)` for the exact difference that [`difference`] returns,
    /// accurate to about `ε |r| + ε³ Σ |aᵢ hiᵢ|` however much the terms cancel
    /// (a direction almost in a surface's plane): the twelve exact partial
    /// products summed after three error-free distillation passes. For scaled
    /// vectors (components below 4), where no product under- or overflows.
    /// Out of line, and compact (one loop over the components): it serves
    /// the ill-conditioned inputs only.
    #[inline(never)]
    pub(crate) fn dot_split(a: Vec3, hi: Vec3, lo: Vec3) -> f32 {
        let (a, hi, lo): ([f32; 3], [f32; 3], [f32; 3]) = (a.into(), hi.into(), lo.into());
        let mut t = [[0.0_f32; 4]; 3];
        for (row, (&x, (&h, &l))) in t.iter_mut().zip(a.iter().zip(hi.iter().zip(lo.iter()))) {
            let (p, e) = two_product(x, h);
            let (q, f) = two_product(x, l);
            *row = [p, e, q, f];
        }
        let t = t.as_flattened_mut();
        for _ in 0..3 {
            distill(t);
        }
        t.iter().sum::<f32>()
    }
}

/// `a · b` as accurate as if computed in twice the precision and then
/// rounded (error about `ε |a · b| + ε² Σ |aᵢ bᵢ|`), for components well
/// inside the range (below 4 at the call sites).
#[inline]
pub(crate) fn dot_accurate(a: Vec3, b: Vec3) -> f32 {
    let (px, ex) = two_product(a.x, b.x);
    let (py, ey) = two_product(a.y, b.y);
    let (pz, ez) = two_product(a.z, b.z);
    let (s, t1) = two_sum(px, py);
    let (s, t2) = two_sum(s, pz);
    s + (t1 + t2 + (ex + ey + ez))
}

/// One error-free pass over the terms, in place (Ogita, Rump and Oishi's
/// VecSum): each step's rounding error takes its term's place and the
/// running sum goes into the first slot. The terms' exact sum is
/// unchanged.
#[inline]
fn distill(t: &mut [f32]) {
    let mut s = 0.0_f32;
    for x in t.iter_mut() {
        let (next, e) = two_sum(s, *x);
        *x = e;
        s = next;
    }
    // The first error is always 0 (0 + t₀ is exact): its slot takes the sum.
    if let Some(first) = t.first_mut() {
        *first = s;
    }
}

/// One component of [`cross_split`]: `ay·bz − az·by`, each factor as
/// `(hi, lo)`, paired as the cross product pairs them. Out of line on ARM:
/// one copy for the three components.
#[cfg_attr(target_arch = "arm", inline(never))]
#[cfg_attr(not(target_arch = "arm"), inline)]
fn comp(ay: (f32, f32), bz: (f32, f32), az: (f32, f32), by: (f32, f32)) -> f32 {
    let (p1, e1) = two_product(ay.0, bz.0);
    let (p2, e2) = two_product(az.0, by.0);
    let (s, t) = two_sum(p1, -p2);
    let tails = (ay.0 * bz.1 + ay.1 * bz.0) - (az.0 * by.1 + az.1 * by.0);
    s + (t + (e1 - e2) + tails)
}

/// `(ah + al) × (bh + bl)` with the accuracy of a product computed in twice
/// the precision (the `lo × lo` term, below `ε²` of the inputs, dropped):
/// the moment of an edge whose line passes close to the receiver, where the
/// plain cross product loses all its digits to cancellation.
#[inline]
pub(crate) fn cross_split(ah: Vec3, al: Vec3, bh: Vec3, bl: Vec3) -> Vec3 {
    let (x, y, z) = ((ah.x, al.x), (ah.y, al.y), (ah.z, al.z));
    let (bx, by, bz) = ((bh.x, bl.x), (bh.y, bl.y), (bh.z, bl.z));
    Vec3::new(comp(y, bz, z, by), comp(z, bx, x, bz), comp(x, by, y, bx))
}

/// `a + b = s + e` exactly for `|a| ≥ |b|` (or `a` zero), in three
/// operations (Dekker's fast two-sum).
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), allow(dead_code))]
#[inline]
fn fast_two_sum(a: f32, b: f32) -> (f32, f32) {
    let s = a + b;
    (s, b - (s - a))
}

/// A double-`f32` number, the unevaluated sum `hi + lo` with
/// `|lo| ≤ ulp(hi) / 2`: about 44 significant bits with `f32` operations
/// alone. The sum, product and quotient are within a few `2⁻⁴⁴` of the
/// exact result of their operands, relative, as long as nothing under- or
/// overflows (the callers scale their inputs to about 1 first).
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), allow(dead_code))]
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C)]
pub(crate) struct F2 {
    pub(crate) hi: f32,
    pub(crate) lo: f32,
}

#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), allow(dead_code))]
impl F2 {
    /// `x` exactly.
    #[inline]
    pub(crate) const fn of(x: f32) -> F2 {
        F2 { hi: x, lo: 0.0 }
    }

    /// `a · b` exactly.
    #[inline]
    pub(crate) fn product(a: f32, b: f32) -> F2 {
        let (hi, lo) = two_product(a, b);
        F2 { hi, lo }
    }

    /// The nearest `f32`.
    #[inline]
    pub(crate) fn f32(self) -> f32 {
        self.hi + self.lo
    }

    /// `self · 2^k` for a power of two `k` (exact).
    #[inline]
    pub(crate) fn scale(self, k: f32) -> F2 {
        F2 {
            hi: self.hi * k,
            lo: self.lo * k,
        }
    }

    /// `|self|`.
    #[inline]
    pub(crate) fn abs(self) -> F2 {
        if self.hi < 0.0 { -self } else { self }
    }

    hf_abi! {
        /// `self + o`, within `2⁻⁴⁷ (|self| + |o|)` of the exact sum (the
        /// plain double-word sum: relative to the result when the signs
        /// agree; under cancellation no worse than the operands' own
        /// rounding).
        #[cfg_attr(target_arch = "arm", inline(never))]
        #[cfg_attr(not(target_arch = "arm"), inline)]
        fn sum(self, o: F2) -> F2 {
            let (sh, sl) = two_sum(self.hi, o.hi);
            let (hi, lo) = fast_two_sum(sh, sl + (self.lo + o.lo));
            F2 { hi, lo }
        }
    }

    hf_abi! {
        /// `self · o`, within `5 · 2⁻⁴⁸` of the exact product, relative.
        #[cfg_attr(target_arch = "arm", inline(never))]
        #[cfg_attr(not(target_arch = "arm"), inline)]
        fn prod(self, o: F2) -> F2 {
            let (ch, cl) = two_product(self.hi, o.hi);
            let tl = self.hi * o.lo + self.lo * o.hi;
            let (hi, lo) = fast_two_sum(ch, cl + tl);
            F2 { hi, lo }
        }
    }

    hf_abi! {
        /// `self / o`, within `10 · 2⁻⁴⁸` of the exact quotient, relative.
        #[cfg_attr(target_arch = "arm", inline(never))]
        #[cfg_attr(not(target_arch = "arm"), inline)]
        fn quot(self, o: F2) -> F2 {
            let th = self.hi / o.hi;
            let r = self - o * F2::of(th);
            let (hi, lo) = fast_two_sum(th, r.hi / o.hi);
            F2 { hi, lo }
        }
    }

    hf_abi! {
        /// `√self` for `self ≥ 0` (zero for zero): one Newton step from the
        /// `f32` root, within a few `2⁻⁴⁸` relative.
        #[cfg_attr(target_arch = "arm", inline(never))]
        #[cfg_attr(not(target_arch = "arm"), inline)]
        pub(crate) fn sqrt(self) -> F2 {
            let s = <crate::math::Libm as crate::math::Backend>::sqrt(self.hi);
            if !(s > 0.0) {
                return F2::of(0.0);
            }
            let r = self - F2::product(s, s);
            let (hi, lo) = fast_two_sum(s, r.hi / (2.0 * s));
            F2 { hi, lo }
        }
    }
}

/// The arithmetic of the exact disk's careful path: `f64`, or [`F2`]
/// where the core has no double precision. Comparisons go through
/// [`lead`](Wide::lead), an `f32` with the value's sign.
pub(crate) trait Wide:
    Copy
    + core::ops::Add<Output = Self>
    + core::ops::Sub<Output = Self>
    + core::ops::Mul<Output = Self>
    + core::ops::Div<Output = Self>
    + core::ops::Neg<Output = Self>
{
    /// `1 / (2π)`.
    const INV_TAU: Self;
    /// Whether the exponent range is `f32`'s, so that a vector must be
    /// scaled to about 1 before its square (`F2`); `f64` squares any `f32`
    /// safely.
    const NARROW: bool;
    /// `x` exactly.
    fn of(x: f32) -> Self;
    /// `a · b` exactly.
    fn product(a: f32, b: f32) -> Self;
    /// `hi + lo` for `|lo|` at most half an ulp of `hi` (as [`difference`]
    /// returns them), exactly.
    fn split(hi: f32, lo: f32) -> Self;
    /// The value to `f32` precision, its sign exact.
    fn lead(self) -> f32;
    /// The nearest `f32` (or within an ulp of it).
    fn to_f32(self) -> f32;
    /// Whether the value is exactly zero.
    fn is_zero(self) -> bool;
    /// `self · k` for a power of two `k`, exactly.
    fn scale(self, k: f32) -> Self;
    /// `√self` for `self ≥ 0`.
    fn sqrt(self) -> Self;
    /// The four-quadrant arctangent of `self / x`.
    fn atan2(self, x: Self) -> Self;
    /// `ln(1 + self)` for `self > −1`.
    fn log1p(self) -> Self;
}

impl Wide for F2 {
    const INV_TAU: F2 = F2 {
        hi: 0.159_154_94,
        lo: 6.420_638_2e-9,
    };
    const NARROW: bool = true;
    #[inline]
    fn of(x: f32) -> F2 {
        F2::of(x)
    }
    #[inline]
    fn product(a: f32, b: f32) -> F2 {
        F2::product(a, b)
    }
    #[inline]
    fn split(hi: f32, lo: f32) -> F2 {
        F2 { hi, lo }
    }
    #[inline]
    fn lead(self) -> f32 {
        self.hi
    }
    #[inline]
    fn to_f32(self) -> f32 {
        self.f32()
    }
    #[inline]
    fn is_zero(self) -> bool {
        self.hi == 0.0
    }
    #[inline]
    fn scale(self, k: f32) -> F2 {
        F2::scale(self, k)
    }
    #[inline]
    fn sqrt(self) -> F2 {
        F2::sqrt(self)
    }
    #[inline]
    fn atan2(self, x: F2) -> F2 {
        crate::math::atan2_f2(self, x)
    }
    #[inline]
    fn log1p(self) -> F2 {
        crate::math::log1p_f2(self)
    }
}

impl Wide for f64 {
    const INV_TAU: f64 = 0.5 / core::f64::consts::PI;
    const NARROW: bool = false;
    #[inline]
    fn of(x: f32) -> f64 {
        f64::from(x)
    }
    #[inline]
    fn product(a: f32, b: f32) -> f64 {
        f64::from(a) * f64::from(b)
    }
    #[inline]
    fn split(hi: f32, lo: f32) -> f64 {
        f64::from(hi) + f64::from(lo)
    }
    #[inline]
    fn lead(self) -> f32 {
        // Sign-exact: a value below the f32 range reads as its smallest
        // normal, not as zero.
        let f = self as f32;
        if f == 0.0 && self != 0.0 {
            if self > 0.0 {
                f32::MIN_POSITIVE
            } else {
                -f32::MIN_POSITIVE
            }
        } else {
            f
        }
    }
    #[inline]
    fn to_f32(self) -> f32 {
        self as f32
    }
    #[inline]
    fn is_zero(self) -> bool {
        self == 0.0
    }
    #[inline]
    fn scale(self, k: f32) -> f64 {
        self * f64::from(k)
    }
    #[inline]
    fn sqrt(self) -> f64 {
        libm::sqrt(self)
    }
    #[inline]
    fn atan2(self, x: f64) -> f64 {
        libm::atan2(self, x)
    }
    #[inline]
    fn log1p(self) -> f64 {
        libm::log1p(self)
    }
}

impl core::ops::Neg for F2 {
    type Output = F2;
    #[inline]
    fn neg(self) -> F2 {
        F2 {
            hi: -self.hi,
            lo: -self.lo,
        }
    }
}

impl core::ops::Add for F2 {
    type Output = F2;
    #[inline]
    fn add(self, o: F2) -> F2 {
        self.sum(o)
    }
}

impl core::ops::Sub for F2 {
    type Output = F2;
    #[inline]
    fn sub(self, o: F2) -> F2 {
        self.sum(-o)
    }
}

impl core::ops::Mul for F2 {
    type Output = F2;
    #[inline]
    fn mul(self, o: F2) -> F2 {
        self.prod(o)
    }
}

impl core::ops::Div for F2 {
    type Output = F2;
    #[inline]
    fn div(self, o: F2) -> F2 {
        self.quot(o)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The error-free product of this build (hardware FMA where the
    /// target has it) gives the same bits as Dekker's, and both are exact
    /// (checked in `f64`, where a product of two `f32` is exact).
    #[test]
    fn two_product_is_exact_and_backend_independent() {
        let mut x: u64 = 0x9e37_79b9_7f4a_7c15;
        for _ in 0..100_000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let a =
                f32::from_bits(((x as u32) & 0x807f_ffff) | (((x >> 32) as u32 % 60 + 97) << 23));
            let b = f32::from_bits(
                ((x >> 20) as u32 & 0x807f_ffff) | (((x >> 40) as u32 % 60 + 97) << 23),
            );
            let (p, e) = two_product(a, b);
            assert_eq!((p.to_bits(), e.to_bits()), {
                let (q, f) = dekker(a, b);
                (q.to_bits(), f.to_bits())
            });
            assert_eq!(f64::from(p) + f64::from(e), f64::from(a) * f64::from(b));
        }
    }

    /// The double-`f32` operations against `f64` on random operands.
    #[test]
    fn f2_operations_against_f64() {
        let mut x: u64 = 12345;
        let mut next = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 11) as f64 / (1u64 << 53) as f64
        };
        let of = |v: f64| {
            let hi = v as f32;
            F2 {
                hi,
                lo: (v - f64::from(hi)) as f32,
            }
        };
        let back = |v: F2| f64::from(v.hi) + f64::from(v.lo);
        for _ in 0..20_000 {
            let a = (next() - 0.5) * 8.0;
            let b = (next() - 0.5) * 8.0;
            let (fa, fb) = (of(a), of(b));
            let (a, b) = (back(fa), back(fb));
            let tol = |w: f64, k: f64| k * 2f64.powi(-48) * w.abs();
            let (s, d, m) = (a + b, a - b, a.abs() + b.abs());
            assert!((back(fa + fb) - s).abs() <= tol(m, 2.0), "{a} + {b}");
            assert!((back(fa - fb) - d).abs() <= tol(m, 2.0), "{a} - {b}");
            let p = a * b;
            assert!((back(fa * fb) - p).abs() <= tol(p, 5.0), "{a} * {b}");
            let q = a / b;
            assert!((back(fa / fb) - q).abs() <= tol(q, 10.0), "{a} / {b}");
            let r = a.abs().sqrt();
            assert!((back(fa.abs().sqrt()) - r).abs() <= tol(r, 4.0), "sqrt {a}");
        }
    }
}
