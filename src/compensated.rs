//! Error-free transformations in `f32` (Dekker's product, Knuth's sum),
//! for dot products that stay accurate when their terms cancel, as the
//! cosine of a grazing angle does. Only plain `f32` operations: no FMA, so
//! the same results on every target.
//!
//! Source: T. J. Dekker, "A floating-point technique for extending the
//! available precision", Numer. Math. 18, 1971; T. Ogita, S. M. Rump and
//! S. Oishi, "Accurate sum and dot product", SIAM J. Sci. Comput. 26, 2005.

use crate::vec3::Vec3;

/// `a + b = s + e` exactly (Knuth's two-sum).
#[inline]
fn two_sum(a: f32, b: f32) -> (f32, f32) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// Splits `a` into two halves of 12 significant bits, `a = hi + lo`.
#[inline]
fn split(a: f32) -> (f32, f32) {
    let c = 4097.0 * a;
    let hi = c - (c - a);
    (hi, a - hi)
}

/// `a · b = p + e` exactly (Dekker's two-product), for `|a|, |b|` well
/// inside the range (the callers pass scaled vectors, components below 4).
#[inline]
fn two_product(a: f32, b: f32) -> (f32, f32) {
    let p = a * b;
    let (ah, al) = split(a);
    let (bh, bl) = split(b);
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
