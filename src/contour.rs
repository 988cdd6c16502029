//! The form factor between two polygons that see each other wholly (each
//! on or in front of the other's plane) as a double contour integral
//! (Stokes' theorem applied twice: Sparrow, *J. Heat Transfer* 1963;
//! Mitalas & Stephenson, 1966):
//!
//! ```text
//! A_a F(a → b) = (1 / 2π) Σ_p Σ_q (ê_p · ê_q) D_pq,
//! D_pq = ∫_p ∫_q ln r dt ds          (edges p of a, q of b, counter-clockwise)
//! ```
//!
//! Each edge pair's `D` is exact for parallel edges (the closed form below)
//! and, for the others, a Gauss–Legendre rule along `p` over the closed
//! form of the inner integral along `q`, graded towards the point of `p`
//! nearest to `q` (where the integrand has a logarithmic kink):
//!
//! ```text
//! parallel, gap h, offsets:  D = H(L_p + c) − H(c) − H(L_p + c − L_q) + H(c − L_q)
//!     H(u) = ¼ (u² − h²) ln(u² + h²) + h u atan(u / h)
//! inner:  ∫_q ln r dt = G(L_q − a) − G(−a),   G(u) = ½ u ln(u² + b²) + b atan(u / b)
//! ```
//!
//! (`c`, `a` the offsets along the edge, `h`, `b` the distances from its
//! line). Terms of the form `κ L_p L_q` are left out of both: their sum
//! over the edge pairs is `κ (Σ e_p) · (Σ e_q) = 0` for closed contours, and
//! so is the logarithm's unit, which lets the coordinates be scaled by a
//! power of two to the pair's size. The sum cancels as the polygons move
//! apart (its terms grow as `ln d` while the result falls as `1 / d²`), so
//! it serves the near pairs; the estimate counts that cancellation.

use core::f32::consts::PI;

use crate::math::{Backend, Libm};
use crate::pair_rule::Rule;
use crate::patch::{Facing, Patch};
use crate::scale::{exponent_of, mul_pow2};
use crate::vec3::Vec3;

/// Gauss–Legendre on `[0, 1]`, 6 points (`(node, weight)`).
#[allow(clippy::excessive_precision)]
const G6: [(f32, f32); 6] = [
    (0.033_765_243, 0.085_662_246),
    (0.169_395_31, 0.180_380_79),
    (0.380_690_4, 0.233_956_97),
    (0.619_309_6, 0.233_956_97),
    (0.830_604_7, 0.180_380_79),
    (0.966_234_76, 0.085_662_246),
];

/// Gauss–Legendre on `[0, 1]`, 12 points.
#[allow(clippy::excessive_precision)]
const G12: [(f32, f32); 12] = [
    (0.009_219_683, 0.023_587_668),
    (0.047_941_372, 0.053_469_663),
    (0.115_048_663, 0.080_039_164),
    (0.206_341_023, 0.101_583_713),
    (0.316_084_251, 0.116_746_268),
    (0.437_383_296, 0.124_573_523),
    (0.562_616_704, 0.124_573_523),
    (0.683_915_749, 0.116_746_268),
    (0.793_658_977, 0.101_583_713),
    (0.884_951_337, 0.080_039_164),
    (0.952_058_628, 0.053_469_663),
    (0.990_780_317, 0.023_587_668),
];

/// The factor on `|Q₁₂ − Q₆|` in the estimate of the 12-point value: the
/// graded rules' error falls as `n⁻¹²` at an end where the integrand has
/// its logarithmic kink (`s ln s` becomes `τ⁵ ln τ`), so `Q₁₂`'s is about
/// `2⁻¹²` of `Q₆`'s; `1/8` keeps a margin of 512 over that. Where an edge
/// of one polygon passes close to an edge of the other in space (not only
/// at the grading's nearest point) the ratio is far from `2⁻¹²`: a
/// triangle and a tilted quadrilateral 0.04 apart there needed more than
/// `1/16` (test `contour_sum_beside_a_near_crossing_edge`).
const SAFETY: f32 = 1.0 / 8.0;

/// The rounding allowance per unit of the terms' magnitude (`2⁻²¹`, 8
/// units in the last place of each term: a logarithm or an arctangent, a
/// few products and the compensated sum).
const ROUNDING: f32 = 1.0 / 2_097_152.0;

/// The largest rounding allowance, relative to the value, that the sum
/// may add beyond the tolerance (`2⁻¹³`; the allowance is otherwise part
/// of the test, and it is always part of the estimate): beyond it the
/// terms cancel too far. The allowance counts every term's magnitude at
/// 8 ulp and is far above the measured errors (`tests/matrix_estimates.rs`
/// prints the ratios).
const MAX_ROUNDING: f32 = 1.0 / 8_192.0;

/// Edges closer to parallel than `|ê_p × ê_q|² ≤ 2⁻⁴⁰` take the closed
/// form.
const PARALLEL: f32 = 1.0 / 1_099_511_627_776.0;

/// `ln x` for `x = u² + h² ≥ 0`, 0 at 0 (where every use multiplies it
/// by a factor that vanishes there).
#[inline]
fn ln0(x: f32) -> f32 {
    if x > 0.0 { libm::logf(x) } else { 0.0 }
}

/// `y atan(x / y)`, 0 for `y = 0`.
#[inline]
fn y_atan(x: f32, y: f32) -> f32 {
    if y > 0.0 { y * Libm::atan2(x, y) } else { 0.0 }
}

/// A sum and the magnitude of its terms.
#[derive(Clone, Copy, Default)]
struct Terms {
    sum: f32,
    comp: f32,
    size: f32,
}

impl Terms {
    #[inline]
    fn add(&mut self, x: f32, size: f32) {
        let t = self.sum + x;
        self.comp += if self.sum.abs() >= x.abs() {
            (self.sum - t) + x
        } else {
            (x - t) + self.sum
        };
        self.sum = t;
        self.size += size;
    }

    fn total(&self) -> f32 {
        self.sum + self.comp
    }
}

/// `H(u)` of parallel edges `h` apart, with its magnitude.
#[inline]
fn h_parallel(u: f32, h: f32) -> (f32, f32) {
    let r2 = u * u + h * h;
    let l = ln0(r2);
    let a = 0.25 * (u * u - h * h) * l;
    let b = u * y_atan(u, h);
    (a + b, 0.25 * r2 * l.abs() + b.abs())
}

/// `G(u)` of the inner integral at distance `b` from the edge's line.
#[inline]
fn g_inner(u: f32, b: f32) -> (f32, f32) {
    let a = 0.5 * u * ln0(u * u + b * b);
    let c = y_atan(u, b);
    (a + c, a.abs() + c.abs())
}

/// `∫_q ln |x − q(t)| dt` (less the `L_q`-proportional term), and its
/// magnitude.
#[inline]
fn inner(x: Vec3, q0: Vec3, uq: Vec3, lq: f32) -> (f32, f32) {
    let w = x - q0;
    let a = w.dot(uq);
    let b = (w - uq * a).length();
    let (g1, m1) = g_inner(lq - a, b);
    let (g0, m0) = g_inner(-a, b);
    (g1 - g0, m1 + m0)
}

/// The parameter on `p0 + s u_p` (`s ∈ [0, l_p]`) nearest to the segment
/// `q0 + t u_q` (`t ∈ [0, l_q]`), approximately (two alternating
/// projections from the segment's ends suffice for the grading).
fn nearest(p0: Vec3, up: Vec3, lp: f32, q0: Vec3, uq: Vec3, lq: f32) -> f32 {
    let clamp_p = |x: Vec3| (x - p0).dot(up).clamp(0.0, lp);
    let clamp_q = |x: Vec3| (x - q0).dot(uq).clamp(0.0, lq);
    let mut best = (f32::INFINITY, 0.0_f32);
    for start in [q0, q0 + uq * lq] {
        let mut s = clamp_p(start);
        for _ in 0..4 {
            let t = clamp_q(p0 + up * s);
            s = clamp_p(q0 + uq * t);
        }
        let t = clamp_q(p0 + up * s);
        let d = ((p0 + up * s) - (q0 + uq * t)).length_squared();
        if d < best.0 {
            best = (d, s);
        }
    }
    best.1
}

/// `D_pq` for non-parallel edges by graded Gauss rules of 6 and 12 points
/// on each side of the nearest point: the 12-point value, the difference,
/// and the magnitude.
fn skew(p0: Vec3, up: Vec3, lp: f32, q0: Vec3, uq: Vec3, lq: f32) -> (f32, f32, f32) {
    let star = nearest(p0, up, lp, q0, uq, lq);
    let (mut fine, mut coarse, mut size) = (0.0_f32, 0.0_f32, 0.0_f32);
    for (len, dir) in [(star, -1.0_f32), (lp - star, 1.0)] {
        if !(len > 0.0) {
            continue;
        }
        // s = star + dir · len · τ³, ds = 3 len τ² dτ.
        let rule = |nodes: &[(f32, f32)], size: &mut f32| {
            nodes.iter().fold(0.0_f32, |acc, &(tau, w)| {
                let s = star + dir * len * (tau * tau * tau);
                let (v, m) = inner(p0 + up * s, q0, uq, lq);
                let weight = 3.0 * len * tau * tau * w;
                *size += weight * m;
                acc + weight * v
            })
        };
        let mut unused = 0.0;
        coarse += rule(&G6, &mut unused);
        fine += rule(&G12, &mut size);
    }
    (fine, (fine - coarse).abs(), size)
}

/// `F(a → b)` for a pair each of whose polygons lies on or in front of the
/// other's plane, with its estimate: `None` where that does not hold, the
/// coordinates leave the scaled range, or the estimate exceeds
/// `relative · F`.
pub(crate) fn contour<'a>(
    a: &Patch<'a>,
    b: &Patch<'a>,
    facing: Facing,
    relative: f32,
) -> Option<Rule> {
    let reach = (b.centre - a.centre).length() + a.radius + b.radius;
    let slack = -reach * (1.0 / 1_048_576.0);
    if !(facing.a_over_b >= slack && facing.b_over_a >= slack) {
        return None;
    }
    let k = exponent_of(reach).saturating_neg();
    let q = |v: Vec3| (v - a.centre).scaled_by_pow2(k);
    let mut total = Terms::default();
    let mut gauss = 0.0_f32;
    let edges = |v: &'a [Vec3]| {
        v.iter()
            .zip(v.iter().skip(1).chain(v.iter().take(1)))
            .map(|(&s, &e)| (q(s), q(e)))
    };
    for (p0, p1) in edges(a.vertices) {
        let ep = p1 - p0;
        let lp = ep.length();
        if !(lp > 0.0) {
            continue;
        }
        let up = ep / lp;
        for (q0, q1) in edges(b.vertices) {
            let eq = q1 - q0;
            let lq = eq.length();
            if !(lq > 0.0) {
                continue;
            }
            let uq = eq / lq;
            let dot = up.dot(uq);
            if dot == 0.0 {
                continue;
            }
            if up.cross(uq).length_squared() <= PARALLEL {
                // q from the end that makes it run along ê_p.
                let start = if dot > 0.0 { q0 } else { q1 };
                let w = p0 - start;
                let c = w.dot(up);
                let h = (w - up * c).length();
                let mut d = Terms::default();
                for (u, sign) in [(lp + c, 1.0), (c, -1.0), (lp + c - lq, -1.0), (c - lq, 1.0)] {
                    let (v, m) = h_parallel(u, h);
                    d.add(sign * v, m);
                }
                total.add(dot * d.total(), dot.abs() * d.size);
            } else {
                let (v, diff, m) = skew(p0, up, lp, q0, uq, lq);
                total.add(dot * v, dot.abs() * m);
                gauss += dot.abs() * diff;
            }
        }
    }
    // A_a in the frame: m · 2^(e + 2k).
    let (ma, ea) = a.area;
    let area = mul_pow2(ma, ea.saturating_add(k.saturating_mul(2)));
    let scale = 1.0 / (2.0 * PI * area);
    let value = total.total() * scale;
    let error = (SAFETY * gauss + ROUNDING * total.size) * scale;
    if !(value > 0.0 && value <= 1.0 + relative && error.is_finite()) {
        return None;
    }
    let rounding = ROUNDING * total.size * scale;
    let gauss = error - rounding;
    let fits = error <= relative * value;
    let fits_but_rounding = gauss <= relative * value && rounding <= MAX_ROUNDING * value;
    (fits || fits_but_rounding).then_some(Rule {
        value: value.min(1.0),
        error,
        kernels: 0,
    })
}
