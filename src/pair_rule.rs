//! The form factor between two separated patches by a product Gauss rule
//! on both surfaces and the point-to-point kernel, with the error
//! estimated by comparing two successive orders.
//!
//! ```text
//! A_a F(a → b) = ∫_a ∫_b cos θ_a cos θ_b / (π r²) dA_b dA_a
//!             ≈ Σᵢ Σⱼ Wᵢ Wⱼ (n_a · d)(−n_b · d) / (π |d|⁴),   d = yⱼ − xᵢ
//! ```
//!
//! Each patch is cut into at most two convex quadrilaterals (a triangle is
//! one with a repeated corner), each the image of the unit square under
//! its bilinear map; the `n × n` Gauss–Legendre product rule on the square
//! carries the map's Jacobian `n · (∂x/∂s × ∂x/∂t)` in its weights `Wᵢ`, so
//! it integrates a polynomial of degree `2n − 1` in each parameter exactly
//! (Stroud, *Approximate Calculation of Multiple Integrals*, 1971, ch. 3).
//! The kernel is analytic on the pair when the patches are apart, and the
//! product rule converges geometrically in `n`, the faster the farther
//! apart they are relative to their sizes.
//!
//! A-priori bound first: where `ENVELOPE_SAFETY` (8) times the largest
//! relative error of `Q(n)` seen at the pair's *clearance* or more on the
//! calibration pairs (`ENVELOPE`) is within `relative` for some `n ≤ 6`,
//! the lowest such `Q(n)` alone is returned with that bound (plus the
//! rounding allowance): one order's kernel sums instead of two or three.
//! The clearance is the gap between the bounding spheres over the longest
//! side of the pieces (`q = (|c_b − c_a| − r_a − r_b) / max(ℓ_a, ℓ_b)`,
//! from 1 up): every parameter line of a piece is a straight segment no
//! longer than `ℓ`, and the kernel's poles along it lie at least the gap
//! away from it, which sets the rule's geometric rate.
//!
//! Otherwise: `Q(n)` is computed from `n = n₀` up; the first `n ≥ n₀ + 2`
//! with `max(SAFETY · |Q(n) − Q(n − 1)|, TWO_STEP · |Q(n) − Q(n − 2)|) ≤
//! relative · Q(n)` returns `Q(n)` with that bound (plus a rounding
//! allowance; `TWO_STEP` 1), from clearance 1/4 (nearer, the orders'
//! errors stall and jump; those pairs go to the contour sum). Where
//! the error falls by at least `SAFETY` per order (geometric convergence
//! with ratio `1 / SAFETY` or better), the difference bounds the error of
//! the better rule; two lower orders, not one, because Gauss rules of
//! successive orders can agree by chance where their errors come in pairs
//! (symmetric pairs). The starting order is chosen from the separation so
//! that the first comparison is already in that range. Pairs that do not
//! meet the tolerance by [`MAX_ORDER`] return `None` and are left to the
//! next method.
//!
//! The coordinates are taken relative to the receiver's centre and scaled
//! by a power of two so that the centres' distance lies in `[1, 2)`:
//! nothing overflows or underflows for any finite pair.

use core::f32::consts::PI;

use crate::lanes::{F, LANES, select};
use crate::patch::{Facing, MAX_PIECES, Patch};
use crate::vec3::Vec3;

/// Gauss–Legendre rules on `[0, 1]`: `(node, weight)`, weights summing to
/// 1, for 1 to [`MAX_ORDER`] points (the `f64` values to 9 digits, each
/// parsed to the nearest `f32`).
#[allow(clippy::excessive_precision)]
pub(crate) const GAUSS: [&[(f32, f32)]; 8] = [
    &[(0.5, 1.0)],
    &[(0.211_324_87, 0.5), (0.788_675_13, 0.5)],
    &[
        (0.112_701_665, 0.277_777_78),
        (0.5, 0.444_444_45),
        (0.887_298_35, 0.277_777_78),
    ],
    &[
        (0.069_431_844, 0.173_927_42),
        (0.330_009_48, 0.326_072_58),
        (0.669_990_5, 0.326_072_58),
        (0.930_568_16, 0.173_927_42),
    ],
    &[
        (0.046_910_077, 0.118_463_44),
        (0.230_765_34, 0.239_314_34),
        (0.5, 0.284_444_44),
        (0.769_234_66, 0.239_314_34),
        (0.953_089_9, 0.118_463_44),
    ],
    &[
        (0.033_765_243, 0.085_662_246),
        (0.169_395_31, 0.180_380_79),
        (0.380_690_4, 0.233_956_97),
        (0.619_309_6, 0.233_956_97),
        (0.830_604_7, 0.180_380_79),
        (0.966_234_76, 0.085_662_246),
    ],
    &[
        (0.025_446_044, 0.064_742_48),
        (0.129_234_4, 0.139_852_7),
        (0.297_077_42, 0.190_915_03),
        (0.5, 0.208_979_6),
        (0.702_922_6, 0.190_915_03),
        (0.870_765_6, 0.139_852_7),
        (0.974_553_96, 0.064_742_48),
    ],
    &[
        (0.019_855_072, 0.050_614_27),
        (0.101_666_76, 0.111_190_52),
        (0.237_233_8, 0.156_853_32),
        (0.408_282_68, 0.181_341_89),
        (0.591_717_3, 0.181_341_89),
        (0.762_766_2, 0.156_853_32),
        (0.898_333_24, 0.111_190_52),
        (0.980_144_9, 0.050_614_27),
    ],
];

/// The highest order (points per parameter) of the product rule.
#[cfg(not(target_arch = "arm"))]
pub(crate) const MAX_ORDER: usize = 8;
/// See the other definition: 3 on ARM, whose points take a few hundred
/// bytes of stack instead of 2.5 KiB a set (the rest go to the contour
/// sum or the adaptive quadrature).
#[cfg(target_arch = "arm")]
pub(crate) const MAX_ORDER: usize = 3;

/// The receiver's point sets kept for its row: every order on hosts, one
/// (refilled when the order changes) on ARM.
#[cfg(not(target_arch = "arm"))]
const CACHED: usize = MAX_ORDER;
/// See the other definition.
#[cfg(target_arch = "arm")]
const CACHED: usize = 1;

/// The most points of one patch at one order.
const MAX_POINTS: usize = MAX_PIECES * MAX_ORDER * MAX_ORDER;

/// The lane chunks that hold [`MAX_POINTS`].
const CHUNKS: usize = MAX_POINTS.div_ceil(LANES);

/// The rule applies only when the centres are at least this many times
/// the sum of the bounding radii apart.
pub(crate) const MIN_SEPARATION: f32 = 1.0;

/// The factor on `|Q(n + 1) − Q(n)|` in the estimate, for pairs at
/// least twice [`MIN_SEPARATION`] apart.
const SAFETY: f32 = 2.0;

/// The factor for nearer pairs.
const NEAR_SAFETY: f32 = 8.0;

/// The least clearance at which orders are compared (nearer pairs go to
/// the contour sum: below it, calibration pairs needed factors up to 2.6
/// on `|Q(n) − Q(n − 2)|`).
const COMPARE_FROM: f32 = 0.25;

/// The factor on `|Q(n) − Q(n − 2)|` in the estimate (where the errors of
/// `Q(n − 1)` and `Q(n)` agree by chance, the difference of the two lower
/// orders bounds them: on 200 000 calibration pairs at separations from 1
/// and clearances from [`COMPARE_FROM`], where `SAFETY |Q(n) − Q(n − 1)|`
/// fell short of the error, a factor of at most 0.17 was needed: `cargo
/// run --release --example pair_rule_envelope 100000`, last line).
const TWO_STEP: f32 = 1.0;

/// The rounding allowance of the estimate, relative to the value (`2⁻¹⁹`:
/// the kernel's few operations, the lane sums and the compensated total).
const ROUNDING: f32 = 1.0 / 524_288.0;

/// A form factor from the rule, its error estimate and its cost.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Rule {
    /// `F(a → b)`.
    pub(crate) value: f32,
    /// The estimated absolute error of `value`.
    pub(crate) error: f32,
    /// Kernel evaluations spent.
    pub(crate) kernels: u32,
}

/// One patch's rule points in the pair's frame, in lanes.
struct Points {
    x: [F; CHUNKS],
    y: [F; CHUNKS],
    z: [F; CHUNKS],
    w: [F; CHUNKS],
    /// `Wᵢ · (m · xᵢ)`: the weight times the height over the other patch's
    /// plane through the origin (`m` its normal; the source's only).
    h: [F; CHUNKS],
    /// The number of points.
    count: usize,
    /// `Σ Wᵢ`: the patch's area in the frame.
    area: f32,
}

impl Points {
    const EMPTY: Points = Points {
        x: [F::splat(0.0); CHUNKS],
        y: [F::splat(0.0); CHUNKS],
        z: [F::splat(0.0); CHUNKS],
        w: [F::splat(0.0); CHUNKS],
        h: [F::splat(0.0); CHUNKS],
        count: 0,
        area: 0.0,
    };

    /// The chunks in use.
    fn chunks(&self) -> usize {
        self.count.div_ceil(LANES)
    }

    /// The product rule of `order` points per parameter on `patch`'s
    /// pieces, at `shift + (x − centre)`, with the heights over the plane
    /// through the origin with normal `other`. `false` when the patch has
    /// no pieces or a weight is not finite.
    fn fill(&mut self, patch: &Patch, order: usize, shift: Vec3, other: Vec3) -> bool {
        let arrays = Arrays {
            x: &mut self.x,
            y: &mut self.y,
            z: &mut self.z,
            w: &mut self.w,
            h: Some(&mut self.h),
        };
        match generate(patch, order, shift, other, arrays) {
            Some((count, area)) => {
                (self.count, self.area) = (count, area);
                true
            }
            None => false,
        }
    }

    /// The points of `local` (a source's, about its centre) moved by
    /// `shift`, with their heights over the plane through the origin with
    /// normal `other`.
    fn shifted(&mut self, local: &Local<'_>, shift: Vec3, other: Vec3) {
        let chunks = local.count.div_ceil(LANES);
        let out = self
            .x
            .iter_mut()
            .zip(self.y.iter_mut())
            .zip(self.z.iter_mut().zip(self.w.iter_mut()))
            .zip(self.h.iter_mut());
        let from = local
            .x
            .iter()
            .zip(local.y.iter())
            .zip(local.z.iter().zip(local.w.iter()));
        for ((((x, y), (z, w)), h), (((&lx, &ly), (&lz, &lw)),)) in
            out.zip(from.map(|v| (v,))).take(chunks)
        {
            *x = lx + shift.x;
            *y = ly + shift.y;
            *z = lz + shift.z;
            *w = lw;
            *h = lw * (*x * other.x + *y * other.y + *z * other.z);
        }
        (self.count, self.area) = (local.count, local.area);
    }
}

/// The arrays [`generate`] fills.
struct Arrays<'p> {
    x: &'p mut [F],
    y: &'p mut [F],
    z: &'p mut [F],
    w: &'p mut [F],
    h: Option<&'p mut [F]>,
}

/// The product rule of `order` points per parameter on `patch`'s pieces
/// into `out`, at `shift + (x − centre)` (with the heights over the plane
/// through the origin with normal `other` where `out.h` is given), the
/// last chunk padded with weight 0: the number of points and their total
/// weight, or `None` when the patch has no pieces, the arrays are too
/// short, or the total weight is not positive and finite.
fn generate(
    patch: &Patch,
    order: usize,
    shift: Vec3,
    other: Vec3,
    out: Arrays,
) -> Option<(usize, f32)> {
    let (pieces, count) = patch.pieces?;
    let rule = GAUSS.get(order.checked_sub(1)?)?;
    let mut area = 0.0_f32;
    let mut m = 0_usize;
    let mut none: [F; 0] = [];
    let with_h = out.h.is_some();
    let hs = out.h.unwrap_or(&mut none);
    let mut slots = out
        .x
        .iter_mut()
        .zip(out.y.iter_mut())
        .zip(out.z.iter_mut().zip(out.w.iter_mut()))
        .flat_map(|((x, y), (z, w))| {
            x.0.iter_mut()
                .zip(y.0.iter_mut())
                .zip(z.0.iter_mut().zip(w.0.iter_mut()))
        });
    let mut heights = hs.iter_mut().flat_map(|h| h.0.iter_mut());
    for piece in pieces.iter().take(count) {
        let base = shift + piece.p0;
        let [j0, j1, j2] = piece.j;
        for &(s, ws) in rule.iter() {
            let row = base + piece.e1 * s;
            let slope = piece.e2 + piece.g * s;
            let js = j0 + j1 * s;
            for &(t, wt) in rule.iter() {
                let ((x, y), (z, w)) = slots.next()?;
                let p = row + slope * t;
                (*x, *y, *z) = (p.x, p.y, p.z);
                *w = ws * wt * (js + j2 * t);
                if with_h {
                    *heights.next()? = *w * other.dot(p);
                }
                area += *w;
                m = m.saturating_add(1);
            }
        }
    }
    // Pad the last chunk: a point of the patch, weight 0.
    let pad = shift + pieces.first().map_or(Vec3::ZERO, |p| p.p0);
    let rest = (LANES - m % LANES) % LANES;
    for ((x, y), (z, w)) in slots.take(rest) {
        (*x, *y, *z, *w) = (pad.x, pad.y, pad.z, 0.0);
    }
    for h in heights.take(if with_h { rest } else { 0 }) {
        *h = 0.0;
    }
    (area > 0.0 && area.is_finite()).then_some((m, area))
}

/// One kept order's points of a source, about its centre (a view into
/// its [`Source`]'s pool).
struct Local<'s> {
    x: &'s [F],
    y: &'s [F],
    z: &'s [F],
    w: &'s [F],
    count: usize,
    area: f32,
}

/// The orders whose points a [`Source`] keeps (6 on hosts: the a-priori
/// bound takes orders up to 6 alone at the default tolerance, and a
/// tile's 32 sources then take about 100 KiB of stack; none on ARM, to
/// save stack).
#[cfg(not(target_arch = "arm"))]
pub(crate) const LOCAL_ORDERS: usize = 6;
/// See the other definition.
#[cfg(target_arch = "arm")]
pub(crate) const LOCAL_ORDERS: usize = 0;

/// The first chunk of each kept order's points in a [`Source`]'s pool
/// (order `n` at `OFFSETS[n − 1]..OFFSETS[n]`, `⌈2 n² / LANES⌉` chunks).
const OFFSETS: [usize; LOCAL_ORDERS + 1] = offsets();

/// The prefix sums of the kept orders' chunk counts (evaluated at compile
/// time only: an index out of range would fail the build, not a call).
#[allow(clippy::indexing_slicing)]
const fn offsets() -> [usize; LOCAL_ORDERS + 1] {
    let mut o = [0_usize; LOCAL_ORDERS + 1];
    let mut n = 1;
    while n <= LOCAL_ORDERS {
        o[n] = o[n - 1] + (MAX_PIECES * n * n).div_ceil(LANES);
        n += 1;
    }
    o
}

/// The chunks of a [`Source`]'s pool.
const POOL: usize = OFFSETS[LOCAL_ORDERS];

/// The lowest orders' points of a source, about its centre, kept for the
/// rows of a tile (each source meets every receiver of the tile), each
/// order filled when first needed.
#[derive(Clone, Copy)]
pub(crate) struct Source {
    x: [F; POOL],
    y: [F; POOL],
    z: [F; POOL],
    w: [F; POOL],
    count: [usize; LOCAL_ORDERS],
    area: [f32; LOCAL_ORDERS],
    /// Whether each order is filled (`Some(false)`: the patch has none).
    filled: [Option<bool>; LOCAL_ORDERS],
}

impl Source {
    pub(crate) const EMPTY: Source = Source {
        x: [F::splat(0.0); POOL],
        y: [F::splat(0.0); POOL],
        z: [F::splat(0.0); POOL],
        w: [F::splat(0.0); POOL],
        count: [0; LOCAL_ORDERS],
        area: [0.0; LOCAL_ORDERS],
        filled: [None; LOCAL_ORDERS],
    };

    /// Forgets the sets (a new source).
    pub(crate) fn clear(&mut self) {
        self.filled = [None; LOCAL_ORDERS];
    }

    /// The points of `order` for `patch`, or `None` beyond the kept orders.
    fn at(&mut self, patch: &Patch, order: usize) -> Option<Local<'_>> {
        let i = order.checked_sub(1)?;
        let range = *OFFSETS.get(i)?..*OFFSETS.get(order)?;
        let filled = self.filled.get_mut(i)?;
        if filled.is_none() {
            let arrays = Arrays {
                x: self.x.get_mut(range.clone())?,
                y: self.y.get_mut(range.clone())?,
                z: self.z.get_mut(range.clone())?,
                w: self.w.get_mut(range.clone())?,
                h: None,
            };
            let got = generate(patch, order, Vec3::ZERO, Vec3::ZERO, arrays);
            if let (Some((count, area)), Some(c), Some(a)) =
                (got, self.count.get_mut(i), self.area.get_mut(i))
            {
                (*c, *a) = (count, area);
            }
            *filled = Some(got.is_some());
        }
        if *filled != Some(true) {
            return None;
        }
        Some(Local {
            x: self.x.get(range.clone())?,
            y: self.y.get(range.clone())?,
            z: self.z.get(range.clone())?,
            w: self.w.get(range)?,
            count: *self.count.get(i)?,
            area: *self.area.get(i)?,
        })
    }
}

/// The receiver's rule points at each order, filled when first needed
/// and reused for every source of the receiver's row.
pub(crate) struct Receiver {
    sets: [Points; CACHED],
    /// The order each set holds (0: none).
    filled: [usize; CACHED],
    /// Scratch for the source's points (kept to save its initialisation).
    source: Points,
}

impl Receiver {
    pub(crate) const EMPTY: Receiver = Receiver {
        sets: [Points::EMPTY; CACHED],
        filled: [0; CACHED],
        source: Points::EMPTY,
    };

    /// Forgets the points (a new receiver).
    pub(crate) fn clear(&mut self) {
        self.filled = [0; CACHED];
    }
}

/// The receiver's points at `order`, filled on first use.
fn points_at<'p>(
    sets: &'p mut [Points; CACHED],
    filled: &mut [usize; CACHED],
    patch: &Patch,
    order: usize,
) -> Option<&'p Points> {
    let i = order.checked_sub(1)? % CACHED;
    let filled = filled.get_mut(i)?;
    let set = sets.get_mut(i)?;
    if *filled != order {
        *filled = 0;
        if !set.fill(patch, order, Vec3::ZERO, Vec3::ZERO) {
            return None;
        }
        *filled = order;
    }
    Some(set)
}

/// `Σᵢ Σⱼ Wᵢ Wⱼ (n_a · d)(−n_b · d) / |d|⁴`, `d = yⱼ − xᵢ`, with the
/// receiver `a` through the origin and the source `b` through `c`: there
/// `n_a · d = n_a · yⱼ` (in `b.h`, times `Wⱼ`) and `−n_b · d = n_b · (xᵢ −
/// c)`, one height per point.
fn kernel_sum(a: &Points, b: &Points, nb: Vec3, c: Vec3) -> f32 {
    // The source's full chunks, taken against one receiver point at a
    // time; its last, partial chunk's points one at a time against the
    // receiver's points in lanes (no lane evaluates padding but the
    // receiver's own).
    let full = b.count / LANES;
    let columns =
        b.x.iter()
            .zip(b.y.iter())
            .zip(b.z.iter().zip(b.h.iter()))
            .take(full);
    let last = (b.x.get(full), b.y.get(full), b.z.get(full), b.h.get(full));
    let rest = b.count % LANES;
    let (mut total, mut comp) = (F::splat(0.0), F::splat(0.0));
    let rows =
        a.x.iter()
            .zip(a.y.iter())
            .zip(a.z.iter().zip(a.w.iter()))
            .take(a.chunks());
    for ((&ax, &ay), (&az, &aw)) in rows {
        // Wᵢ (n_b · (xᵢ − c)) for the chunk's receiver points.
        let g = aw * ((ax - c.x) * nb.x + (ay - c.y) * nb.y + (az - c.z) * nb.z);
        let mut part = F::splat(0.0);
        if full > 0 {
            for (((&x, &y), &z), &gi) in
                ax.0.iter()
                    .zip(ay.0.iter())
                    .zip(az.0.iter())
                    .zip(g.0.iter())
            {
                if gi == 0.0 {
                    continue;
                }
                let mut acc = F::splat(0.0);
                for ((&bx, &by), (&bz, &bh)) in columns.clone() {
                    let (dx, dy, dz) = (bx - x, by - y, bz - z);
                    let r2 = dx * dx + dy * dy + dz * dz;
                    acc = acc + bh / (r2 * r2);
                }
                part = part + acc * gi;
            }
        }
        if let (Some(bx), Some(by), Some(bz), Some(bh)) = last {
            let points =
                bx.0.iter()
                    .zip(by.0.iter())
                    .zip(bz.0.iter().zip(bh.0.iter()));
            for ((&x, &y), (&z, &h)) in points.take(rest) {
                let (dx, dy, dz) = (ax - x, ay - y, az - z);
                let r2 = dx * dx + dy * dy + dz * dz;
                part = part + g * (F::splat(h) / (r2 * r2));
            }
        }
        // Neumaier: the total over the receiver's chunks.
        let t = total + part;
        let big = total.abs().ge(part.abs());
        comp = comp + select(big, (total - t) + part, (part - t) + total);
        total = t;
    }
    (total + comp).0.iter().sum()
}

/// The starting order for a pair `separation` (centre distance over the
/// sum of the radii) apart at tolerance `relative`.
fn start_order(separation: f32, relative: f32) -> usize {
    // From the orders at which the comparison first passes on subdivided
    // boxes: far pairs at loose tolerances pass with one point against
    // four, most others need 2 against 3 points per parameter.
    if relative >= 3e-3 && separation >= 2.0 {
        1
    } else if relative >= 3e-6 || separation >= 2.0 {
        2
    } else {
        3
    }
}

/// `F(a → b)` by the product rule, or `None` where it does not apply (a
/// patch without pieces, the pair closer than [`MIN_SEPARATION`] or
/// farther than `2²⁴` or nearer than `2⁻²⁴` (where the unscaled kernel
/// could leave the `f32` range), one patch reaching behind the other's
/// plane) or does not reach `relative` by [`MAX_ORDER`]. `receiver` holds
/// `a`'s points (cleared by the caller when `a` changes), `source` `b`'s
/// lowest orders (emptied by the caller when `b` changes).
pub(crate) fn separated(
    a: &Patch,
    b: &Patch,
    facing: Facing,
    receiver: &mut Receiver,
    source: &mut Source,
    relative: f32,
) -> Option<Rule> {
    a.pieces?;
    b.pieces?;
    let d = b.centre - a.centre;
    // In the accepted range below the square cannot overflow or underflow.
    let dist = libm::sqrtf(d.length_squared());
    let separation = dist / (a.radius + b.radius);
    if !(separation >= MIN_SEPARATION && (FLOOR..=CEILING).contains(&dist)) {
        return None;
    }
    let slack = -dist * (1.0 / 1_048_576.0);
    if !(facing.a_over_b >= slack && facing.b_over_a >= slack) {
        return None;
    }
    let mut kernels = 0_u32;
    let Receiver {
        sets,
        filled,
        source: pb,
    } = receiver;
    let mut q = |n: usize, kernels: &mut u32| -> Option<f32> {
        if let Some(local) = source.at(b, n) {
            pb.shifted(&local, d, a.normal);
        } else if !pb.fill(b, n, d, a.normal) {
            return None;
        }
        let pa = points_at(sets, filled, a, n)?;
        let count = pa.count.saturating_mul(pb.count);
        *kernels = kernels.saturating_add(u32::try_from(count).unwrap_or(u32::MAX));
        let f = kernel_sum(pa, pb, b.normal, d) / (PI * pa.area);
        f.is_finite().then_some(f)
    };
    let n0 = start_order(separation, relative);
    // One order alone where the envelope already bounds its error (pairs
    // of clearance at least `EDGES[0]`).
    let clear = clearance(a, b, dist);
    let envelope = envelope_order(clear, relative, MAX_ORDER);
    if let Some((n, bound)) = envelope {
        let value = q(n, &mut kernels)?;
        return Some(Rule {
            value: value.clamp(0.0, 1.0),
            error: (bound / (1.0 - bound) + ROUNDING) * value,
            kernels,
        });
    }
    // Nearly touching spheres: the orders' errors stall and jump there;
    // left to the contour sum.
    if !(clear >= COMPARE_FROM) {
        return None;
    }
    // Nearer pairs converge more slowly at first: a wider margin.
    let safety = if separation >= 2.0 {
        SAFETY
    } else {
        NEAR_SAFETY
    };
    // Gauss rules of successive orders can agree by chance where their
    // errors come in pairs (a symmetric pair: Q(3) and Q(4) within 1e-8 of
    // each other, both 1.1e-5 off), so the value of order `n` is compared
    // with both lower ones.
    let mut older = q(n0, &mut kernels)?;
    let mut previous = q(n0.saturating_add(1), &mut kernels)?;
    for n in n0.saturating_add(2)..=MAX_ORDER {
        let value = q(n, &mut kernels)?;
        let bound = (safety * (value - previous).abs()).max(TWO_STEP * (value - older).abs());
        if bound <= relative * value {
            return Some(Rule {
                value: value.clamp(0.0, 1.0),
                error: bound + ROUNDING * value,
                kernels,
            });
        }
        (older, previous) = (previous, value);
    }
    None
}

/// The clearances (the gap between the bounding spheres over the longest
/// side of the two patches' pieces, [`clearance`]) at which the rows of
/// [`ENVELOPE`] begin.
const EDGES: [f32; 10] = [1.0, 1.5, 2.0, 3.0, 4.0, 6.0, 8.0, 12.0, 16.0, 24.0];

/// `ENVELOPE[k][n − 1]`: the largest relative error `|Q(n) − F| / F` of
/// the `n`-point product rule seen on 100 000 pairs (random convex polygons
/// of 3 to 6 vertices, aspect down to 1 : 20, sizes up to 10 : 1 apart,
/// tilted up to grazing, each wholly in front of the other; and patches
/// of split boxes, parallel and perpendicular; all at separations from 1)
/// at clearances from `EDGES[k]` up, against the `f64` rule of 16 points
/// (itself within `1e-12` of 15 points), rounded up to two digits: `cargo
/// run --release --example pair_rule_envelope 100000` (about 4 minutes;
/// 40 000 pairs gave an envelope up to 3 times lower). The rule's error
/// falls geometrically with the order at a rate set by the clearance:
/// each parameter line of a piece is a segment no longer than the longest
/// side `ℓ`, and the kernel's poles along it lie at least the gap `g`
/// away, so the rule converges as `(ℓ / 4 g)^(2n)` or faster.
#[allow(clippy::excessive_precision)]
const ENVELOPE: [[f32; 6]; 10] = [
    [5.8e-1, 3.5e-2, 8.6e-4, 1.1e-5, 1.6e-7, 5.1e-9],
    [4.2e-1, 1.8e-2, 1.9e-4, 1.9e-6, 3.4e-8, 3.7e-10],
    [3.7e-1, 3.3e-3, 2.8e-5, 2.1e-7, 1.3e-9, 1.7e-11],
    [3.7e-1, 1.2e-3, 5.1e-6, 3.8e-8, 1.3e-10, 6.1e-13],
    [3.7e-1, 9.9e-4, 2.7e-6, 7.6e-9, 3.1e-11, 1.1e-13],
    [3.7e-1, 3.3e-4, 4.6e-7, 5.7e-10, 6.6e-13, 6.4e-14],
    [3.7e-1, 2.8e-4, 1.7e-7, 1.1e-10, 8.7e-14, 6.4e-14],
    [3.7e-1, 5.9e-5, 3.2e-8, 9.3e-12, 6.1e-14, 6.4e-14],
    [3.7e-1, 5.9e-5, 1.1e-8, 1.4e-12, 6.1e-14, 6.4e-14],
    [3.7e-1, 1.3e-5, 1.8e-9, 9.1e-14, 4.9e-14, 4.9e-14],
];

/// The factor on [`ENVELOPE`] in the a-priori bound (100 000 fresh pairs,
/// another seed of the same generator, reached at most 3.41 times the
/// envelope at clearances from 1: `cargo run --release --example
/// pair_rule_envelope 100000`).
const ENVELOPE_SAFETY: f32 = 8.0;

/// The clearance of a pair: the gap between the patches' bounding spheres
/// over the longer of their pieces' longest sides (the variable of
/// [`ENVELOPE`]); the centres are `dist` apart.
fn clearance(a: &Patch, b: &Patch, dist: f32) -> f32 {
    (dist - (a.radius + b.radius)) / a.longest.max(b.longest)
}

/// The lowest order `n ≤ highest` whose a-priori bound `ENVELOPE_SAFETY ·
/// ENVELOPE[k][n − 1]` (`k` the last row beginning at or below
/// `clearance`) is within `relative`, with that bound; `None` below the
/// first row.
fn envelope_order(clearance: f32, relative: f32, highest: usize) -> Option<(usize, f32)> {
    let k = EDGES.iter().rposition(|&e| clearance >= e)?;
    let row = ENVELOPE.get(k)?;
    row.iter()
        .take(highest)
        .map(|&e| ENVELOPE_SAFETY * e)
        .enumerate()
        .find(|&(_, b)| b <= relative)
        .map(|(i, b)| (i.saturating_add(1), b))
}

/// `2⁻²⁴`: the nearest centres the rule takes.
const FLOOR: f32 = 1.0 / 16_777_216.0;
/// `2²⁴`: the farthest.
const CEILING: f32 = 16_777_216.0;
