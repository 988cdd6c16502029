//! The differential point-to-point kernel.

use core::f32::consts::PI;

use crate::compensated::{difference, dot_split};
use crate::error::Error;
use crate::math::{Backend, Libm};
use crate::scale::{
    at_least, biased_pow2, finite, mul_pow2, negative, normaliser, positive, pow2, split_exponent,
    top_exponent, zero as is_zero, zero3,
};
use crate::vec3::Vec3;

/// The form-factor kernel between two differential areas, per unit source
/// area.
///
/// ```text
/// K = max(0, cos θr) · max(0, cos θs) / (π r²)
///     d = source − receiver,  r = |d|
///     cos θr = n_r · d / r,   cos θs = −n_s · d / r
/// ```
///
/// `K · dA` is the form factor from the receiving point to a small source
/// patch of area `dA`. Unlike the other functions the kernel is a density,
/// in `1/length²` of the caller's units, so it is not bounded by 1.
///
/// # Conventions
///
/// Both normals point out of their surfaces, into the side that receives or
/// emits, and need not be unit length. The result is exactly `0.0` when
/// either surface faces away from the other or is edge-on (the orientation
/// trap: the bare product of the two cosines would be positive for two
/// surfaces facing away from each other).
///
/// # Errors
///
/// [`Error::NonFinite`] for a NaN or infinite input, [`Error::ZeroNormal`]
/// for a zero normal, [`Error::CoincidentPoints`] when the two points are
/// equal, and [`Error::Overflow`] when the kernel exceeds `f32::MAX`
/// (points closer than about `1e-19`).
///
/// # Accuracy
///
/// No intermediate overflows or underflows at any scale: both normals and
/// the separation are scaled exactly by powers of two (the separation's
/// largest component into `[1, 2)`, the normals' with `2¹⁰⁰` of headroom),
/// so scaling a scene by `2^k` scales the kernel by `2^-2k` exactly. Each
/// cosine's numerator is the plain `f32` dot product where it is well
/// conditioned (its three products summing in magnitude to at most twice
/// it); where the products cancel (grazing angles) it is a compensated dot
/// product on the exactly formed separation (two-sum, error-free products,
/// three error-free distillation passes). Against the formula evaluated
/// exactly on the same inputs, within 16 ulp (measured worst 8.5 ulp over
/// the accuracy report's 100 000 cases, `examples/accuracy`, and 9.2 ulp
/// at grazing angles, cosines down to 1e-6: `cargo test --release --test
/// point_to_point -- --nocapture`). The bound holds for cosines of at
/// least `2⁻¹⁰⁰` (directions farther than 1e-30 rad from either surface's
/// plane); below that the products forming a cosine reach the subnormal
/// range and lose precision, and the kernel, still finite and
/// non-negative, can be off by more. Checked on 10 000 random and grazing
/// pairs by `tests/point_to_point.rs`.
#[inline]
pub fn point_to_point(
    receiver: Vec3,
    receiver_normal: Vec3,
    source: Vec3,
    source_normal: Vec3,
) -> Result<f32, Error> {
    kernel::<Libm>(receiver, receiver_normal, source, source_normal)
}

/// `2⁻¹⁰⁰`: the normals' headroom taken out of their lengths.
const UNHEAD: f32 = 7.888_609e-31;

/// `2⁶⁰`: cosine numerators (with the normals' headroom) from which their
/// product is formed directly.
const LOW: f32 = 1_152_921_504_606_846_976.0;

/// `2⁻¹⁰⁰`: plain cosine numerators below it take the compensated product.
const TINY: f32 = 7.888_609e-31;

/// Why [`cosines`] gave up, as a code (0: it did not).
const NON_FINITE: u32 = 1;
const NEGATIVE_AREA: u32 = 2;
const ZERO_NORMAL: u32 = 3;
const COINCIDENT: u32 = 4;

/// The error of a [`cosines`] code.
#[inline]
pub(crate) fn status(code: u32) -> Result<(), Error> {
    match code {
        0 => Ok(()),
        NON_FINITE => Err(Error::NonFinite),
        NEGATIVE_AREA => Err(Error::NegativeArea),
        ZERO_NORMAL => Err(Error::ZeroNormal),
        _ => Err(Error::CoincidentPoints),
    }
}

/// `cos θr · cos θs = m 2^e / (√l2 · d2)` of two normals and a
/// separation (`cos θr = nr · d / (|nr| |d|)`, `cos θs = −ns · d / (|ns|
/// |d|)`, `m 2^e = (nr · d) (−ns · d) 2⁻²⁰⁰` on the scaled vectors, the
/// normals' headroom taken out, `l2 = |nr|² |ns|²` likewise), with the
/// separation `d = d' · 2^k` and `d2 = |d'|²` (`d'`
/// with its largest component in `[1, 2)`, or in `[2⁻²², 4)` at the ends
/// of the range). `m = 0` when either side faces away (or is edge-on). The
/// square root is the finisher's ([`Pair::cosines`]), so that
/// [`cosines`] has one copy for every math backend.
#[derive(Clone, Copy)]
#[repr(C)]
pub(crate) struct Pair {
    pub(crate) m: f32,
    pub(crate) e: i32,
    pub(crate) l2: f32,
    pub(crate) d2: f32,
    pub(crate) k: i32,
}

/// A normal scaled exactly by a power of two so that its largest
/// component lies in `[2¹⁰⁰, 2¹⁰²)`, given its [`normaliser`] `b`: a
/// component up to `2²²⁶` times smaller stays normal (it may be all that
/// meets the separation).
#[inline]
fn headroom(v: Vec3, b: i32) -> Vec3 {
    let s = b.saturating_sub(27);
    if s > 127 {
        v * pow2(127) * pow2(s.saturating_sub(127))
    } else {
        v * pow2(s)
    }
}

/// `x ≥ b` for a positive `b` and any `x` not NaN: on the bits as signed
/// integers on cores without an FPU (a negative `x` is a negative integer),
/// a float comparison elsewhere.
#[inline]
fn above(x: f32, b: f32) -> bool {
    if cfg!(all(target_arch = "arm", not(target_abi = "eabihf"))) {
        (x.to_bits() as i32) >= (b.to_bits() as i32)
    } else {
        x >= b
    }
}

/// A cosine numerator `n · d` from the plain dot product when it is well
/// conditioned (its terms' magnitudes sum to at most twice the result, so
/// the rounding of the products, of the sum and of `d` itself stays a few
/// ε of it) and far from the subnormal range; `None` otherwise.
#[inline]
fn conditioned(n: Vec3, d: Vec3) -> Option<f32> {
    let (x, y, z) = (n.x * d.x, n.y * d.y, n.z * d.z);
    let s = x + y + z;
    (at_least(s.abs(), TINY) && at_least(s.abs() * 2.0, x.abs() + y.abs() + z.abs())).then_some(s)
}

/// The two cosine numerators `nr · d` and `−ns · d`.
#[repr(C)]
struct Numerators {
    r: f32,
    s: f32,
}

hf_abi! {
    /// [`Numerators`] of `d = (source · f − receiver · f) · scale` when one
    /// of them cancels: the separation formed exactly (two-sum,
    /// `hi + lo`), scaled as [`cosines`] scales it, and the compensated dot
    /// products. Cold and out of line: only grazing directions come here.
    #[cold]
    #[inline(never)]
    fn compensated(
        nr: Vec3,
        ns: Vec3,
        receiver: &Vec3,
        source: &Vec3,
        f: f32,
        scale: f32,
    ) -> Numerators {
        let (hi, lo) = difference(*source * f, *receiver * f);
        let (hi, lo) = (hi * scale, lo * scale);
        Numerators {
            r: dot_split(nr, hi, lo),
            s: dot_split(-ns, hi, lo),
        }
    }
}

hf_abi! {
    /// The cosine pair of the kernel's or the disk's inputs (see [`Pair`]),
    /// written to `out`; a non-zero return is the code of the error
    /// ([`status`]). Checks, in order: every input finite
    /// ([`Error::NonFinite`]), `area` not negative ([`Error::NegativeArea`];
    /// the kernel passes 0), both normals non-zero ([`Error::ZeroNormal`]),
    /// the points distinct ([`Error::CoincidentPoints`]).
    ///
    /// One path for every input: both normals and the separation scaled
    /// exactly by powers of two (their largest components in `[1, 2)`), so
    /// nothing under- or overflows at any scale and scaling a scene by
    /// `2^k` scales `d` by exactly `2^k`; the cosine numerators by plain
    /// `f32` products where well conditioned, by the compensated product
    /// on the exact separation ([`compensated`]) where they cancel.
    #[inline(never)]
    pub(crate) fn cosines(
        receiver: &Vec3,
        nr: Vec3,
        source: &Vec3,
        ns: Vec3,
        area: f32,
        out: &mut Pair,
    ) -> u32 {
        // The separation, prescaled by 1/4 only when the difference of
        // finite points overflows (a prescale would round subnormal
        // components, which may be all there is to a separation); a
        // non-finite point leaves it non-finite either way.
        let (mut f, mut pre) = (1.0, 0_i32);
        let mut d = *source - *receiver;
        let mut td = top_exponent(d);
        if td == 255 {
            (f, pre) = (0.25, 2);
            d = *source * f - *receiver * f;
            td = top_exponent(d);
        }
        // An exponent field of 255 is a NaN or an infinity.
        let (tr, ts) = (top_exponent(nr), top_exponent(ns));
        if td == 255 || tr == 255 || ts == 255 || !finite(area) {
            return NON_FINITE;
        }
        if negative(area) {
            return NEGATIVE_AREA;
        }
        if zero3(nr) || zero3(ns) {
            return ZERO_NORMAL;
        }
        // fl(source − receiver) is zero only for equal points.
        if zero3(d) {
            return COINCIDENT;
        }
        // Each scaled by 2^(b - 127) (`normaliser`).
        let (br, bs, bd) = (normaliser(tr), normaliser(ts), normaliser(td));
        let scale = biased_pow2(bd);
        let (nr, ns, d) = (headroom(nr, br), headroom(ns, bs), d * scale);
        // The lengths first: fewer values then live across the call below.
        let d2 = d.length_squared();
        let l2 = (nr * UNHEAD).length_squared() * (ns * UNHEAD).length_squared();
        let Numerators { r: cr, s: cs } = match (conditioned(nr, d), conditioned(-ns, d)) {
            (Some(r), Some(s)) => Numerators { r, s },
            _ => compensated(nr, ns, receiver, source, f, scale),
        };
        let (m, e) = if above(cr, LOW) && above(cs, LOW) {
            // Both numerators at least 2⁶⁰ (cosines above about 2⁻⁴²): the
            // product without its headroom is normal, the same bits as the
            // split below.
            (cr * UNHEAD * (cs * UNHEAD), 0)
        } else if positive(cr) && positive(cs) {
            // Mantissas in [1, 2) and exponents apart: the product of two
            // tiny cosines does not underflow before the finish.
            let (mr, er) = split_exponent(cr);
            let (ms, es) = split_exponent(cs);
            (mr * ms, er.saturating_add(es).saturating_sub(200))
        } else {
            (0.0, 0)
        };
        let k = pre.saturating_add(127).saturating_sub(bd);
        *out = Pair { m, e, l2, d2, k };
        0
    }
}

impl Pair {
    /// The pair before [`cosines`] writes it.
    pub(crate) const ZERO: Pair = Pair {
        m: 0.0,
        e: 0,
        l2: 1.0,
        d2: 1.0,
        k: 0,
    };

    /// `cos θr · cos θs · 2^-e`, from `m`, `l2` and `d2`.
    #[inline]
    pub(crate) fn cosines<M: Backend>(&self) -> f32 {
        self.m / M::sqrt(self.l2) / self.d2
    }

    /// The kernel `cos θr cos θs / (π d2) · 2^(-2k)`.
    #[inline]
    fn kernel<M: Backend>(&self) -> Result<f32, Error> {
        if is_zero(self.m) {
            return Ok(0.0);
        }
        let value = mul_pow2(
            self.cosines::<M>() / (PI * self.d2),
            self.e.saturating_sub(self.k.saturating_mul(2)),
        );
        if finite(value) {
            Ok(value)
        } else {
            Err(Error::Overflow)
        }
    }
}

/// The kernel, generic over the math backend.
#[inline]
pub(crate) fn kernel<M: Backend>(
    receiver: Vec3,
    receiver_normal: Vec3,
    source: Vec3,
    source_normal: Vec3,
) -> Result<f32, Error> {
    let mut p = Pair::ZERO;
    status(cosines(
        &receiver,
        receiver_normal,
        &source,
        source_normal,
        0.0,
        &mut p,
    ))?;
    p.kernel::<M>()
}
