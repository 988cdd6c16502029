//! The form factor between two finite polygons: the exact point-to-polygon
//! factor integrated over the receiver by adaptive triangle quadrature.
//!
//! Method: `F(r → s) = (1/A_r) ∫ F_point(x) dA` (Cohen & Wallace,
//! *Radiosity and Realistic Image Synthesis*, 1993, §4.9; the inner factor
//! exact by Lambert's contour sum, [`point_to_polygon`]). The receiver is
//! clipped to the source's front half-space (the integrand has a kink
//! along that line), cut into triangles fanned from the centroid of its
//! front part, and each triangle integrated by the 7-point degree-5 rule
//! (Radon; Stroud T2:5-1), whose nodes are strictly inside. A triangle's
//! error is estimated by comparing its rule with the sum of the rule on its
//! four midpoint children, the better value. Refinement is global (Piessens
//! et al., QUADPACK, 1983, in two dimensions): the leaf with the largest
//! estimate is split until the sum of the estimates meets the tolerance. A
//! purely local tolerance could never be met near the two ends of an edge
//! shared with the source, where the integrand is singular; global
//! refinement spends its evaluations there only as far as they pay.
//!
//! Three checks keep the estimate honest where the rule has not yet
//! reached its asymptotic range: a split compares how far its children
//! moved the value with what the parent's estimate predicted (and scales
//! the children's estimates up where it moved further); a triangle whose
//! longest side exceeds twice its distance to the source has its estimate
//! scaled up by the square of the excess and is split first; and a
//! triangle whose longest side exceeds 16 times its distance to the
//! source's boundary is *unresolved*: its estimate is at least
//! `a · max(m, 1 − m)` (its area share `a` times how far its mean point
//! factor `m` can be off, the point factor lying in `[0, 1]`). The point
//! factor is analytic away from the source's edges and varies on the scale
//! of the distance to them: with plates a gap `g` apart a step of width `g`
//! lies under every source edge, which the nodes of a triangle much larger
//! than `g` miss altogether, so that a rule and its children agree to the
//! last bit and their difference says nothing (issue 16: unit squares
//! `1e-4` apart gave `0.9999985` against `0.9998001`, converged after 140
//! evaluations). A triangle touching the boundary along a line (a shared
//! edge, within the corners' rounding) is measured against the boundary
//! beyond the contact: the integrand is self-similar about the line, which
//! the comparison follows, but not about the other edges. A triangle that
//! the boundary touches at a point (a source corner on the receiver, a
//! source edge leaving a shared corner or crossing the receiver) is
//! unresolved whatever its size: about the point the integrand depends on
//! the direction alone, and a rule and its children agreed there by
//! chance, 100 times closer than their error (issue 16, finding 12). The
//! estimate also
//! counts what rounding the nodes and the heights to `f32` can do, in
//! proportion to the pair's conditioning (see [`Estimate::error`]): large
//! where only a sliver of one polygon is in front of the other.
//!
//! Memory: the leaves live in a fixed array on the stack
//! ([`LEAF_CAPACITY`] of 36 bytes each; [`polygon_to_polygon_in`] takes
//! another count). When it is full, the leaves with the smallest estimates
//! are retired (their values and estimates summed, no longer refinable)
//! to make room; what was retired stays counted in the returned estimate,
//! and the refinement stops, not converged, when the retired estimates
//! alone pass the tolerance.

use crate::clip::clip_polygon;
use crate::cull::pair_is_culled;
use crate::distance::{triangle_boundary_squared, triangle_polygon_squared};
use crate::error::{Argument, Error, LocatedError};
use crate::math::Libm;
use crate::plane::polygon_normal;
use crate::point_to_polygon::point_to_polygon;
use crate::scale::exponent_of;
use crate::triangle_rule::{NODES, POINTS};
use crate::vec3::Vec3;

/// How accurately [`polygon_to_polygon_with`] should integrate, and how
/// much it may spend.
///
/// ```text
/// stop when  Σ quadrature estimates ≤ relative · F            (converged)
///       or   the next step would pass max_evaluations          (not converged)
///       or   the leaves retired for want of room pass relative · F  (not converged)
/// evaluations ≤ max(max_evaluations, 35)
/// ```
///
/// `relative` must be a positive finite number; below about `1e-7` (the
/// `f32` resolution of `F`) it can only end by the budget.
/// The rounding allowance in [`Estimate::error`] is left out of the
/// test (no refinement reduces it), so a converged estimate's true error
/// is within `relative · F` plus that allowance (`2⁻¹⁹ F + 16 κ min(F,
/// 1 − F)`, a few `1e-6` of `F` in general position), and its `error` can
/// exceed `relative · F` by it.
/// `max_evaluations` counts [`point_to_polygon`] calls in all, the first
/// pass included, and must be positive: the first pass spends 35 per
/// triangle of the receiver's fan (one or two per receiver edge), and a
/// triangle beyond the budget is not evaluated but counted as half its
/// area share, ± half (the point factor lies in `[0, 1]`), not converged;
/// the first triangle always runs, so at most `max(max_evaluations, 35)`
/// evaluations are spent. Each costs `O(n_s)` for a source of `n_s`
/// vertices.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Tolerance {
    /// The relative error sought, as a fraction of `F`.
    pub relative: f32,
    /// The most `point_to_polygon` evaluations to spend, the first pass
    /// included (at least 35 are spent).
    pub max_evaluations: u32,
}

impl Tolerance {
    /// The tolerance of [`polygon_to_polygon`]: `3e-6` relative, at most
    /// 200 000 evaluations (most pairs need a few hundred to a few
    /// thousand; pairs nearly touching, or crossing each other, need more).
    /// The estimate is conservative: at this tolerance the measured errors
    /// are about `1e-7` relative (median), at most `2e-6` (the README's
    /// table).
    pub const DEFAULT: Tolerance = Tolerance {
        relative: 3e-6,
        max_evaluations: 200_000,
    };

    /// A tolerance from its two fields.
    #[inline]
    #[must_use]
    pub const fn new(relative: f32, max_evaluations: u32) -> Tolerance {
        Tolerance {
            relative,
            max_evaluations,
        }
    }

    /// Checks the fields ([`Error::InvalidTolerance`]).
    fn check(&self) -> Result<(), Error> {
        if self.relative > 0.0 && self.relative.is_finite() && self.max_evaluations > 0 {
            Ok(())
        } else {
            Err(Error::InvalidTolerance)
        }
    }
}

impl Default for Tolerance {
    #[inline]
    fn default() -> Tolerance {
        Tolerance::DEFAULT
    }
}

/// A form factor with its error estimate and its cost.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Estimate {
    /// The form factor, in `[0, 1]`.
    pub value: f32,
    /// The estimated absolute error of `value`, a bound on it on every
    /// case of the tests:
    ///
    /// ```text
    /// error = min(Σ_leaves e(T) + 2⁻¹⁹ F + 16 κ min(F, 1 − F),  max(F, 1 − F))
    /// e(T)  = max(t · |Q(T) − Σ Q(children)|,  a · max(m, 1 − m) if T is unresolved)
    /// ```
    ///
    /// `t` is the leaf's trust and proximity factor (at least 1, larger
    /// where a split moved the value further than predicted or the triangle
    /// is near the source); a leaf is unresolved when its longest side
    /// exceeds 16 times its distance to the source's boundary (measured
    /// beyond the contact for a triangle touching it), and then `a` is its
    /// area share and `m` its mean point factor; triangles the budget left
    /// unevaluated count `a / 2`. The rounding allowance counts what
    /// rounding the nodes and the heights to `f32` can do: `κ = 2⁻²⁴ (M /
    /// t_r + M / t_s + M² / (t_r t_s))` (at most 1) is the pair's
    /// conditioning, `M` the largest coordinate magnitude of either
    /// polygon, `t_r` the greatest height of a receiver vertex in front of
    /// the source's plane, `t_s` that of a source vertex in front of the
    /// receiver's (about `2e-7` in general position; large for slivers,
    /// where F is a small remainder, for plates seen nearly edge-on from
    /// each other, where the point factors are small remainders of their
    /// contour sums, and for close plates, where `1 − F` is). `F ∈ [0, 1]` caps the whole at
    /// `max(F, 1 − F)`. Finite and non-negative; 0 for an exact 0.
    pub error: f32,
    /// The number of [`point_to_polygon`] evaluations spent, at most
    /// `max(max_evaluations, 35)`.
    pub evaluations: u32,
    /// Whether the quadrature met the tolerance: `error` without its
    /// rounding allowance is at most `relative · value`. Then the true
    /// error is within `relative · value` plus the allowance (a few `1e-6`
    /// of `value` in general position). `false` when the budget or the
    /// leaf array ended the refinement first, or unresolved triangles
    /// remained whose bound passes the tolerance (plates nearly touching:
    /// see [`polygon_to_polygon_with`] for the capacity they need);
    /// `error` still bounds the error then.
    pub converged: bool,
}

impl Estimate {
    /// An exact zero.
    const ZERO: Estimate = Estimate {
        value: 0.0,
        error: 0.0,
        evaluations: 0,
        converged: true,
    };
}

/// How many leaves [`polygon_to_polygon_with`] keeps on the stack (36
/// bytes each, 1.7 KiB); beyond it the leaves with the smallest error
/// estimates are retired.
pub const LEAF_CAPACITY: usize = 48;

/// A retired leaf is refined locally at most this many levels.
const LOCAL_DEPTH: usize = 4;

/// Local refinement stops 6 levels below the retired leaf (sides `2⁻⁶` of
/// its own).
const LOCAL_LEVELS: u32 = 6;

/// A triangle's estimate is taken as it is when its longest side is at
/// most this times its distance to the source (see
/// [`Refinement::proximity`]).
const RESOLVED_RATIO: f32 = 2.0;

/// A triangle whose longest side exceeds this times its distance to the
/// source's boundary is unresolved: its estimate is at least the bound of
/// [`Refinement::unresolved`].
const UNRESOLVED_RATIO: f32 = 16.0;

/// `2⁻²¹`: a triangle nearer the source's boundary than this times its
/// largest coordinate touches it (its corners are rounded by a few ulp).
const TOUCHING: f32 = 1.0 / 2_097_152.0;

/// The factor on the estimate of a root triangle, not yet checked by a
/// split.
const UNVERIFIED: f32 = 4.0;

/// The largest factor a split puts on its children's estimates.
const MAX_TRUST: f32 = 1024.0;

/// The evaluations of one root triangle: its rule and its four
/// children's.
const ROOT_COST: u32 = 5 * POINTS;

/// The evaluations of one split: four children, each with its four
/// children.
const SPLIT_COST: u32 = 16 * POINTS;

/// The rounding allowance of the estimate, relative to the value: the
/// point factors' own error and the sums' (`2⁻¹⁹ = 16 ε`; the point factors
/// of nodes near the source's plane, seen nearly edge-on, carry more than
/// a few ulp each).
const ROUNDING: f32 = 1.0 / 524_288.0;

/// The factor on the pair's conditioning ([`conditioning`]) in the
/// rounding allowance: 16, against a measured worst error of `2.3 κ F`
/// on seeded sliver pairs (`cargo test --release --test
/// polygon_to_polygon estimates_hold -- --nocapture`; `P2P_SCAN=n` for
/// more pairs).
const CONDITIONING: f32 = 16.0;

/// The relative error that rounding the pair's coordinates to `f32` puts
/// into `F`, up to a factor of order 1:
///
/// ```text
/// κ = 2⁻²⁴ (M / t_r + M / t_s + M² / (t_r t_s))   (at most 1)
/// ```
///
/// where `M` is the largest coordinate magnitude of either polygon, `t_r`
/// the greatest height of a receiver vertex in front of the source's
/// plane and `t_s` that of a source vertex in front of the receiver's.
/// The quadrature nodes are rounded to `f32` (an absolute `2⁻²⁴ M`), and
/// where only a sliver of one polygon is in front of the other (`t` small
/// against its size) `F` varies with the heights in proportion to
/// `1 / t`: the sliver's part is a small remainder. The product term is
/// the point factors' own rounding where each polygon sees the other
/// nearly edge-on: both cosines are about `t / M`, the point factor is
/// then a remainder `(t_r t_s / M²)` of its contour terms, and each
/// carries its `f32` rounding in that ratio (issue 16, fuzz: plates
/// `3.5e-4` apart and 0.8 aside, `F = 3.9e-10`, off by 40 %). For pairs
/// in general position `κ` is about `2e-7`.
fn conditioning(receiver: &[Vec3], source: &[Vec3], nr: Vec3, ns: Vec3) -> f32 {
    let m = receiver
        .iter()
        .chain(source)
        .fold(0.0_f32, |m, v| m.max(v.max_abs()));
    // Scaled by a power of two to below 1/2: differences cannot overflow.
    let k = exponent_of(m).saturating_add(2).saturating_neg();
    let q = |v: Vec3| v.scaled_by_pow2(k);
    let (Some(&r0), Some(&s0)) = (receiver.first(), source.first()) else {
        return 1.0;
    };
    let (r0, s0) = (q(r0), q(s0));
    let tr = receiver
        .iter()
        .fold(0.0_f32, |t, &v| t.max(ns.dot(q(v) - s0)));
    let ts = source
        .iter()
        .fold(0.0_f32, |t, &v| t.max(nr.dot(q(v) - r0)));
    let m = crate::scale::mul_pow2(m, k);
    let (a, b) = (m / tr, m / ts);
    let kappa = (1.0 / 16_777_216.0) * (a + b + a * b);
    if kappa < 1.0 { kappa } else { 1.0 }
}

/// The form factor from one polygon to another.
///
/// ```text
/// F(r → s) = (1 / A_r) ∫_{A_r} point_to_polygon(x, n_r, s) dA(x)
/// ```
///
/// the fraction of the energy leaving the receiver's front diffusely that
/// arrives at the source's front: [`polygon_to_polygon_with`] at
/// [`Tolerance::DEFAULT`], its value only. Reciprocity holds:
/// `A_r F(r → s) = A_s F(s → r)`.
///
/// # Conventions
///
/// Both polygons are one-sided, with the crate's convention: the front is
/// the side from which the vertices run counter-clockwise (the
/// right-hand-rule normal points out of it). The receiver's normal is its
/// own (Newell) normal. The result is exactly `0.0` when either polygon is
/// wholly on or behind the other's plane ([`pair_is_culled`]), which
/// includes a polygon paired with itself or with any coplanar polygon.
/// Any simple planar polygons work, convex or not.
///
/// # Errors
///
/// A [`LocatedError`] naming the polygon (index `None`): for the receiver
/// ([`Argument::Receiver`]), then for the source ([`Argument::Source`]),
/// those of [`point_to_polygon`] for a source: [`Error::TooFewVertices`],
/// [`Error::NonFinite`], [`Error::ZeroArea`], [`Error::NonPlanar`]. `?`
/// turns it into the plain [`Error`] where the place is not wanted.
///
/// # Accuracy
///
/// Against an independent `f64` reference (nested quadrature, itself
/// checked against Howell's C-11, C-14 and C-41): the published cases
/// within `2.2e-7` relative; 360 seeded random pairs (general position,
/// straddling each other's planes, sharing an edge, far, tiny, large)
/// within `1.2e-6`, median `7.3e-8`; reciprocity within `1.2e-6`
/// (`cargo test --release --test polygon_to_polygon -- --nocapture`
/// prints the figures; the README has the table). Pairs where less than
/// 1 % of a polygon is in front of the other (slivers) are
/// ill-conditioned: only the estimate is asserted there. Polygons that
/// cross each other are not covered by the tests.
///
/// Cost, in [`point_to_polygon`] calls on a quad (`bash
/// examples/surfaces_cost.sh`): about 660 for unit squares 1 apart, 4 770
/// for perpendicular squares sharing an edge, 6 000 for squares 0.1
/// apart. In the vertex counts `n_r` and `n_s`: validating both polygons
/// (the checks of [`polygon_normal`](crate::polygon_normal) but its
/// simplicity test, linear), `O(n_r + n_s)` of set-up,
/// and at most `max(max_evaluations, 35)` evaluations of `O(n_s)` each
/// (200 000 at the default). Plates nearly touching do not converge at
/// the default: see [`polygon_to_polygon_with`] for their capacity.
///
/// # Example
///
/// ```
/// use formfactor::{polygon_to_polygon, Vec3};
/// // Two unit squares one unit apart, facing each other.
/// let floor = [
///     Vec3::new(0.0, 0.0, 0.0),
///     Vec3::new(1.0, 0.0, 0.0),
///     Vec3::new(1.0, 1.0, 0.0),
///     Vec3::new(0.0, 1.0, 0.0),
/// ];
/// let ceiling = [
///     Vec3::new(0.0, 0.0, 1.0),
///     Vec3::new(0.0, 1.0, 1.0),
///     Vec3::new(1.0, 1.0, 1.0),
///     Vec3::new(1.0, 0.0, 1.0),
/// ];
/// let f = polygon_to_polygon(&floor, &ceiling)?;
/// assert!((f - 0.199_824_9).abs() < 1e-6); // Howell C-11
/// # Ok::<(), formfactor::Error>(())
/// ```
pub fn polygon_to_polygon(receiver: &[Vec3], source: &[Vec3]) -> Result<f32, LocatedError> {
    polygon_to_polygon_with(receiver, source, &Tolerance::DEFAULT).map(|e| e.value)
}

/// The form factor from one polygon to another, to a tolerance, with its
/// error estimate and cost.
///
/// ```text
/// F(r → s) = (1 / A_r) ∫_{A_r} point_to_polygon(x, n_r, s) dA(x)
///          ≈ Σ_leaves (A_T / A_r) Σₖ wₖ point_to_polygon(xₖ, n_r, s)
/// ```
///
/// Conventions as for [`polygon_to_polygon`]. The refinement stops when
/// the summed estimate (without its rounding allowance) is at most
/// `tolerance.relative · F` (`converged`), when the next split (112
/// evaluations) would pass `tolerance.max_evaluations`, or when the leaves
/// retired for want of room alone pass the tolerance; the estimate is then
/// what was reached, never a silent claim ([`Estimate`]).
///
/// # Cost
///
/// At most `max(tolerance.max_evaluations, 35)` [`point_to_polygon`]
/// evaluations, each `O(n_s)` for a source of `n_s` vertices, plus the
/// validation of both polygons and `O(n_r + n_s)` of set-up. The first
/// pass spends 35 evaluations per triangle of the receiver's fan (`n_r` to
/// `2 n_r` of them); a budget below that leaves triangles unevaluated and
/// the result not converged (two 4 000-gons at `Tolerance::new(1e-2, 1)`:
/// 35 evaluations, 16 ms, `cargo test --release --test honest_estimates
/// max_evaluations -- --nocapture`).
///
/// # Close plates
///
/// Where the polygons nearly touch (parallel plates a gap `g` apart, an
/// edge `g` above a face), the point factor changes by its whole range
/// within `g` of each source edge, and every triangle longer than `16 g`
/// there is unresolved: its bound is its area share. Converging needs the
/// triangles along the source's edges split down to about `16 g`, about
/// `P / (16 g)` leaves for a source perimeter `P`, more than the default
/// 48 leaves and 200 000 evaluations hold below a gap of about `1e-2` of
/// the size; the result then says `converged: false` with an `error`
/// that bounds the true one. Measured on unit squares (`cargo test
/// --release --test honest_estimates close_parallel -- --nocapture`):
///
/// | gap | tolerance | capacity | evaluations | converged |
/// |---|---|---|---|---|
/// | `1e-3` | `1e-2` | `polygon_to_polygon_in::<1024>`, 200 000 | 51 212 | yes |
/// | `1e-3` | `1e-3` | `polygon_to_polygon_in::<1024>`, 200 000 | 89 628 | yes |
/// | `1e-4` | `1e-2` | `polygon_to_polygon_in::<1024>`, 1 000 000 | 375 116 | yes |
/// | `1e-4`..`1e-6` | default | default | 18 000–31 000 | no (`error` ≈ 0.25 ≥ the true `2e-4`..`2e-6`) |
///
/// 1024 leaves are 52 KiB of stack: call it on a thread (or a firmware
/// task) whose stack has that room beside the caller's own.
///
/// # Errors
///
/// Those of [`polygon_to_polygon`], then [`Error::InvalidTolerance`]
/// ([`Argument::Tolerance`]) for a relative tolerance that is zero,
/// negative, NaN or infinite, or a budget of zero evaluations. An error of
/// a point evaluation after the checks (none is known to occur on
/// validated polygons) names the source.
///
/// # Accuracy
///
/// The estimate bounded the true error on every case of the tests
/// (`tests/polygon_to_polygon.rs`, which print how conservative it is).
/// The tests measure it at [`Tolerance::DEFAULT`] on 360 seeded pairs in
/// six families: errors median `7.3e-8`, at most `1.2e-6` relative
/// (pairs of which one straddles the other's plane), the estimate from
/// 16 to a few thousand times the error (median 93–227 per family, most
/// of it the rounding allowance); and at every tolerance from `1e-2` to
/// `1e-6` on seven families, slivers included, at least 2.7 times the
/// error; the nearly touching pairs of `tests/honest_estimates.rs` (close
/// plates, an edge near a face, plates at 11°, seen edge-on) too.
///
/// Stack: [`LEAF_CAPACITY`] leaves of 36 bytes and the frames: at most
/// 4 624 B on a Cortex-M4F and 4 884 B on a Cortex-M0 (the static bound of
/// the call graph, `bash .ci/cortex-m.sh` in the source repository);
/// [`polygon_to_polygon_in`] trades leaves for stack.
///
/// # Example
///
/// ```
/// use formfactor::{polygon_to_polygon_with, Tolerance, Vec3};
/// let floor = [
///     Vec3::new(0.0, 0.0, 0.0),
///     Vec3::new(1.0, 0.0, 0.0),
///     Vec3::new(1.0, 1.0, 0.0),
///     Vec3::new(0.0, 1.0, 0.0),
/// ];
/// // A wall standing on the floor's edge y = 1, facing it.
/// let wall = [
///     Vec3::new(0.0, 1.0, 0.0),
///     Vec3::new(1.0, 1.0, 0.0),
///     Vec3::new(1.0, 1.0, 1.0),
///     Vec3::new(0.0, 1.0, 1.0),
/// ];
/// let e = polygon_to_polygon_with(&floor, &wall, &Tolerance::new(1e-4, 10_000))?;
/// assert!(e.converged && e.error <= 1e-4 * e.value);
/// assert!((e.value - 0.200_043_8).abs() < 1e-4); // Howell C-14
/// # Ok::<(), formfactor::Error>(())
/// ```
pub fn polygon_to_polygon_with(
    receiver: &[Vec3],
    source: &[Vec3],
    tolerance: &Tolerance,
) -> Result<Estimate, LocatedError> {
    polygon_to_polygon_in::<LEAF_CAPACITY>(receiver, source, tolerance)
}

/// [`polygon_to_polygon_with`] with a leaf array of `N` leaves (36 bytes
/// each) on the stack instead of [`LEAF_CAPACITY`].
///
/// ```text
/// stack ≤ 36 N bytes + 2.9 KiB on a Cortex-M4F (3.1 KiB on a Cortex-M0)
/// ```
///
/// Fewer leaves save stack (firmware); more let a pair whose integrand
/// has many small features (polygons nearly touching along a line)
/// converge where a small array runs out: when the array is full, the
/// leaves with the smallest estimates are retired (their value and
/// estimate kept, no longer refinable), and the refinement stops, not
/// converged, once the retired estimates alone pass the tolerance.
/// Any `N` works, 0 included. A leaf is retired when it does not fit:
/// first refined locally (depth first, at most 4 levels, within the
/// budget) until each part's estimate is within half the tolerance of its
/// own value, then frozen, its value and estimate kept. So a small `N`
/// changes how far the refinement can go, never the honesty of the
/// estimate: with `N` below the receiver's fan triangles (two per edge)
/// every leaf is retired as it comes, and the pair converges only where
/// that local refinement meets the tolerance. Measured (`cargo test
/// --release --test honest_estimates small_leaf -- --nocapture`): unit
/// squares 1 apart converge at `N = 0` and `N = 1` (588 evaluations, as
/// at 48); 0.1 apart they do not (3 836 and 2 492 evaluations, `error`
/// 2.6e-5 and 3.0e-2 against true errors 7.8e-8 and 4.9e-5), and do from
/// `N = 8`.
///
/// # Errors
///
/// Those of [`polygon_to_polygon_with`].
///
/// # Example
///
/// ```
/// use formfactor::{polygon_to_polygon_in, Tolerance, Vec3};
/// let floor = [
///     Vec3::new(0.0, 0.0, 0.0),
///     Vec3::new(1.0, 0.0, 0.0),
///     Vec3::new(1.0, 1.0, 0.0),
///     Vec3::new(0.0, 1.0, 0.0),
/// ];
/// let ceiling = [
///     Vec3::new(0.0, 0.0, 1.0),
///     Vec3::new(0.0, 1.0, 1.0),
///     Vec3::new(1.0, 1.0, 1.0),
///     Vec3::new(1.0, 0.0, 1.0),
/// ];
/// // 16 leaves: about 3.4 KiB of stack on a Cortex-M4F.
/// let e = polygon_to_polygon_in::<16>(&floor, &ceiling, &Tolerance::DEFAULT)?;
/// assert!(e.converged && (e.value - 0.199_824_9).abs() < 1e-6);
/// # Ok::<(), formfactor::Error>(())
/// ```
pub fn polygon_to_polygon_in<const N: usize>(
    receiver: &[Vec3],
    source: &[Vec3],
    tolerance: &Tolerance,
) -> Result<Estimate, LocatedError> {
    // `match`, not `?`: on ARM the `?` moved each normal through an
    // unaligned temporary and linked the compiler's `memcpy` (730 B).
    let receiver_normal = match polygon_normal::<Libm>(receiver) {
        Ok(n) => n,
        Err(e) => return Err(LocatedError::whole(e, Argument::Receiver)),
    };
    let source_normal = match polygon_normal::<Libm>(source) {
        Ok(n) => n,
        Err(e) => return Err(LocatedError::whole(e, Argument::Source)),
    };
    tolerance
        .check()
        .map_err(|e| LocatedError::whole(e, Argument::Tolerance))?;
    if pair_is_culled(receiver, source)? {
        return Ok(Estimate::ZERO);
    }
    refine::<N>(receiver, source, receiver_normal, source_normal, tolerance)
}

/// The quadrature of [`polygon_to_polygon_in`] on a validated pair that
/// is not culled. Out of line: the set-up's copies stay plain moves of
/// registers (inlined into a caller, moving the normals and the fan linked
/// the compiler's `memcpy` on ARM).
#[inline(never)]
fn refine<const N: usize>(
    receiver: &[Vec3],
    source: &[Vec3],
    receiver_normal: Vec3,
    source_normal: Vec3,
    tolerance: &Tolerance,
) -> Result<Estimate, LocatedError> {
    let Some(&source_point) = source.first() else {
        return Err(LocatedError::whole(Error::TooFewVertices, Argument::Source));
    };
    let Some(fan) = Fan::new(receiver, receiver_normal, source_point, source_normal) else {
        return Ok(Estimate::ZERO);
    };
    // The leaves in a local array, borrowed: built in place, never moved.
    let mut leaves = [Leaf::EMPTY; N];
    let conditioning =
        CONDITIONING * conditioning(receiver, source, receiver_normal, source_normal);
    let mut run = Refinement {
        fan: &fan,
        source,
        leaves: &mut leaves,
        len: 0,
        retired: Sum::ZERO,
        retired_error: 0.0,
        evaluations: 0,
        relative: tolerance.relative,
        budget: tolerance.max_evaluations,
        conditioning,
    };
    run.integrate(tolerance)
        .map_err(|e| LocatedError::whole(e, Argument::Source))
}

/// Receiver coordinates relative to its first vertex, scaled by a power of
/// two (exactly) so that the extent lies in `[1, 2)`: areas in this frame
/// neither overflow nor underflow.
struct AreaFrame {
    origin: Vec3,
    pre: f32,
    post: i32,
}

impl AreaFrame {
    fn new(vertices: &[Vec3]) -> AreaFrame {
        let first = vertices.first().copied().unwrap_or(Vec3::ZERO);
        let extent = |pre: f32| {
            vertices
                .iter()
                .fold(0.0_f32, |m, &v| m.max((v * pre - first * pre).max_abs()))
        };
        let mut pre = 1.0;
        let mut e = extent(pre);
        if !e.is_finite() {
            pre = 0.25;
            e = extent(pre);
        }
        AreaFrame {
            origin: first * pre,
            pre,
            post: exponent_of(e).saturating_neg(),
        }
    }

    #[inline]
    fn q(&self, v: Vec3) -> Vec3 {
        (v * self.pre - self.origin).scaled_by_pow2(self.post)
    }

    /// The world point of a frame point (rounded: used for the fan's apex).
    #[inline]
    fn world(&self, q: Vec3) -> Vec3 {
        (q.scaled_by_pow2(self.post.saturating_neg()) + self.origin) / self.pre
    }
}

/// The receiver's front part as a fan of triangles from an apex inside
/// it: triangle `i` is `(apex, vᵢ, vᵢ₊₁)` clipped to the source's front
/// half-space (one or two pieces). The signed pieces add up to the clipped
/// receiver exactly, convex or not.
struct Fan<'a> {
    receiver: &'a [Vec3],
    normal: Vec3,
    apex: Vec3,
    plane_point: Vec3,
    plane_normal: Vec3,
    frame: AreaFrame,
    /// `n_r · 2 A_r` in the frame.
    area2: f32,
}

/// One root triangle of the fan: a corner, its two edges, and its signed
/// share of the receiver's area.
#[derive(Clone, Copy)]
struct Root {
    a: Vec3,
    e1: Vec3,
    e2: Vec3,
    weight: f32,
}

impl<'a> Fan<'a> {
    fn new(
        receiver: &'a [Vec3],
        normal: Vec3,
        plane_point: Vec3,
        plane_normal: Vec3,
    ) -> Option<Fan<'a>> {
        let frame = AreaFrame::new(receiver);
        let next = receiver.iter().skip(1).chain(receiver.iter().take(1));
        let mut area2 = 0.0_f32;
        // The apex: the mean of the clipped polygon's vertices, in the frame.
        let p = frame.q(plane_point);
        let (mut sum, mut count) = (Vec3::ZERO, 0.0_f32);
        for (&a, &b) in receiver.iter().zip(next) {
            let (qa, qb) = (frame.q(a), frame.q(b));
            area2 += normal.dot(qa.cross(qb));
            let (ha, hb) = (plane_normal.dot(qa - p), plane_normal.dot(qb - p));
            if ha >= 0.0 {
                sum += qa;
                count += 1.0;
            }
            if (ha >= 0.0) != (hb >= 0.0) && (ha - hb).is_finite() {
                sum += qa + (qb - qa) * (ha / (ha - hb));
                count += 1.0;
            }
        }
        if !(count > 0.0 && area2 > 0.0) {
            return None;
        }
        let apex = frame.world(sum / count);
        if !apex.is_finite() {
            return None;
        }
        Some(Fan {
            receiver,
            normal,
            apex,
            plane_point,
            plane_normal,
            frame,
            area2,
        })
    }

    /// The number of root indices (two per receiver edge).
    fn roots(&self) -> u32 {
        u32::try_from(self.receiver.len())
            .unwrap_or(u32::MAX / 2)
            .saturating_mul(2)
    }

    /// Root triangle `index` (piece `index % 2` of fan triangle
    /// `index / 2`), or `None` where that piece is empty or has no area.
    #[inline(never)]
    fn root(&self, index: u32) -> Option<Root> {
        let i = usize::try_from(index / 2).ok()?;
        let a = *self.receiver.get(i)?;
        let b = *self
            .receiver
            .get(i.saturating_add(1))
            .or(self.receiver.first())?;
        let clipped =
            clip_polygon::<4>(&[self.apex, a, b], self.plane_point, self.plane_normal).ok()?;
        let (p0, p1, p2) = if index.is_multiple_of(2) {
            (*clipped.first()?, *clipped.get(1)?, *clipped.get(2)?)
        } else {
            (*clipped.first()?, *clipped.get(2)?, *clipped.get(3)?)
        };
        let (q0, q1, q2) = (self.frame.q(p0), self.frame.q(p1), self.frame.q(p2));
        let weight = self.normal.dot((q1 - q0).cross(q2 - q0)) / self.area2;
        (weight != 0.0 && weight.is_finite()).then_some(Root {
            a: p0,
            e1: p1 - p0,
            e2: p2 - p0,
            weight,
        })
    }
}

/// A sub-triangle of root `root`, by its [`Path`] from the root, with its
/// refined value `fine` (the sum of its four children's rules), its
/// estimate `|coarse − fine|`, and its children's rules. 36 bytes: what a
/// split needs, nothing it can recompute (the proximity factor and the
/// unresolved bound are used once, when the leaf is made;
/// [`Refinement::split`]).
#[derive(Clone, Copy)]
struct Leaf {
    root: u32,
    path: Path,
    fine: f32,
    /// `|coarse − fine|`.
    raw: f32,
    /// The estimate: `raw` times the leaf's trust factor (see
    /// [`Refinement::split`]) and its proximity factor
    /// ([`Refinement::proximity`]), at least the bound of an unresolved
    /// leaf ([`Refinement::unresolved`]).
    error: f32,
    children: [f32; 4],
}

impl Leaf {
    const EMPTY: Leaf = Leaf {
        root: 0,
        path: Path::FINEST,
        fine: 0.0,
        raw: 0.0,
        error: 0.0,
        children: [0.0; 4],
    };

    /// Makes this leaf a copy of `from`, field by field: on ARM a plain
    /// assignment between two leaves of one array becomes a call of the
    /// compiler's `memmove` (1.5 KB of flash, linked for it alone).
    #[inline]
    fn copy_from(&mut self, from: &Leaf) {
        self.root = from.root;
        self.path = from.path;
        self.fine = from.fine;
        self.raw = from.raw;
        self.error = from.error;
        let [a, b, c, d] = from.children;
        self.children = [a, b, c, d];
    }
}

/// What a new leaf's estimate is made of besides `raw`: its proximity
/// factor ([`Refinement::proximity`], at least 1) and its unresolved bound
/// ([`Refinement::unresolved`], 0 for a resolved leaf).
#[derive(Clone, Copy)]
struct Marks {
    near: f32,
    bound: f32,
}

/// The corners of the sub-triangle `(u, v, s)` of `root`, and its longest
/// side squared.
#[inline(never)]
fn corners(root: &Root, (u, v, s): (f32, f32, f32)) -> ([Vec3; 3], f32) {
    let p0 = root.a + root.e1 * u + root.e2 * v;
    let t = [p0, p0 + root.e1 * s, p0 + root.e2 * s];
    let [a, b, c] = t;
    let h2 = (b - a)
        .length_squared()
        .max((c - b).length_squared())
        .max((a - c).length_squared());
    (t, h2)
}

/// Where a sub-triangle lies in its root triangle: the midpoint children
/// taken from the root down (index `k` of [`children`]), two bits each
/// below a leading 1 (the root is `1`), levels 0 to 15; `0` stands for
/// any triangle of level 16: leaves are not split below `2⁻¹⁶` of their
/// root triangle's side (below that the `f32` nodes no longer resolve the
/// triangle), so where it lies is not needed. The side of a triangle of
/// level `l` is `±2⁻ˡ`, so its coordinates are exactly those the splits
/// computed, decoded again by the same operations ([`Path::triangle`]).
#[derive(Clone, Copy, PartialEq)]
struct Path(u32);

impl Path {
    const ROOT: Path = Path(1);
    const FINEST: Path = Path(0);

    /// The level (0 for the root), 16 for [`Path::FINEST`].
    fn level(self) -> u32 {
        match self.0.checked_ilog2() {
            Some(b) => b / 2,
            None => 16,
        }
    }

    /// Child `k` of this triangle.
    fn child(self, k: u32) -> Path {
        if self.level() < 15 {
            Path((self.0 << 2) | (k & 3))
        } else {
            Path::FINEST
        }
    }

    /// The triangle `(u, v, s)` (see [`children`]), `None` for
    /// [`Path::FINEST`].
    #[inline(never)]
    fn triangle(self) -> Option<(f32, f32, f32)> {
        if self == Path::FINEST {
            return None;
        }
        // Child k of [`children`], one step at a time.
        let (mut u, mut v, mut s) = (0.0_f32, 0.0_f32, 1.0_f32);
        for i in (0..self.level()).rev() {
            let k = (self.0 >> (2 * i)) & 3;
            let h = 0.5 * s;
            if k & 1 != 0 {
                u += h;
            }
            if k & 2 != 0 {
                v += h;
            }
            s = if k == 3 { -h } else { h };
        }
        Some((u, v, s))
    }
}

/// The four midpoint children of the sub-triangle `(u, v, s)`: corners
/// `(u, v)`, `(u + s, v)`, `(u, v + s)` in the root's coordinates (`s <
/// 0`: the inverted centre child).
#[inline]
fn children(u: f32, v: f32, s: f32) -> [(f32, f32, f32); 4] {
    let h = 0.5 * s;
    [(u, v, h), (u + h, v, h), (u, v + h, h), (u + h, v + h, -h)]
}

/// A compensated (Neumaier) sum.
#[derive(Clone, Copy)]
struct Sum {
    s: f32,
    c: f32,
}

impl Sum {
    const ZERO: Sum = Sum { s: 0.0, c: 0.0 };

    #[inline]
    fn add(&mut self, x: f32) {
        let t = self.s + x;
        if self.s.abs() >= x.abs() {
            self.c += (self.s - t) + x;
        } else {
            self.c += (x - t) + self.s;
        }
        self.s = t;
    }

    #[inline]
    fn total(&self) -> f32 {
        self.s + self.c
    }
}

struct Refinement<'a, const N: usize> {
    fan: &'a Fan<'a>,
    source: &'a [Vec3],
    leaves: &'a mut [Leaf; N],
    len: usize,
    retired: Sum,
    retired_error: f32,
    evaluations: u32,
    relative: f32,
    budget: u32,
    /// [`CONDITIONING`] times the pair's [`conditioning`].
    conditioning: f32,
}

impl<const N: usize> Refinement<'_, N> {
    fn integrate(&mut self, tolerance: &Tolerance) -> Result<Estimate, Error> {
        for index in 0..self.fan.roots() {
            if let Some(root) = self.fan.root(index) {
                // The budget bounds the first pass too: a root beyond it
                // counts half its share, ± half (the point factor lies in
                // [0, 1]), not converged. The first root always runs.
                if self.evaluations > 0 && self.evaluations.saturating_add(ROOT_COST) > self.budget
                {
                    self.retired.add(0.5 * root.weight);
                    self.retired_error += 0.5 * root.weight.abs();
                    continue;
                }
                let coarse = self.rule(&root, 0.0, 0.0, 1.0)?;
                let mut leaf = Leaf::EMPTY;
                self.leaf(&mut leaf, index, Path::ROOT, &root, (0.0, 0.0, 1.0), coarse)?;
                self.push(&leaf)?;
            }
        }
        loop {
            let (value, error) = self.totals();
            if error - self.rounding(value) <= tolerance.relative * value.abs() {
                return Ok(self.estimate(value, error, true));
            }
            if self.evaluations.saturating_add(SPLIT_COST) > tolerance.max_evaluations
                || self.retired_error > tolerance.relative * value.abs()
            {
                return Ok(self.estimate(value, error, false));
            }
            let Some(worst) = self.worst() else {
                return Ok(self.estimate(value, error, false));
            };
            let Some(&leaf) = self.leaves.get(worst) else {
                return Ok(self.estimate(value, error, false));
            };
            self.remove(worst);
            let Some(root) = self
                .fan
                .root(leaf.root)
                .filter(|_| leaf.path != Path::FINEST)
            else {
                self.retired.add(leaf.fine);
                self.retired_error += leaf.error;
                continue;
            };
            let mut kids = [Leaf::EMPTY; 4];
            self.split(&leaf, &root, &mut kids)?;
            for next in &kids {
                self.push(next)?;
            }
        }
    }

    /// The value and the summed estimate (without the rounding term).
    fn totals(&self) -> (f32, f32) {
        let mut value = self.retired;
        let mut error = self.retired_error;
        for leaf in self.leaves.iter().take(self.len) {
            value.add(leaf.fine);
            error += leaf.error;
        }
        let value = value.total();
        (value, error + self.rounding(value))
    }

    /// The rounding allowance of a value `f`: `2⁻¹⁹ f + 16 κ min(f, 1 − f)`
    /// (see [`Estimate::error`]).
    fn rounding(&self, f: f32) -> f32 {
        let f = f.abs();
        ROUNDING * f + self.conditioning * f.min((1.0 - f).max(0.0))
    }

    /// The result: the value clamped to `[0, 1]`, the estimate to what that
    /// range allows (`F ∈ [0, 1]`: the error is at most `max(F, 1 − F)`).
    fn estimate(&self, value: f32, error: f32, converged: bool) -> Estimate {
        let value = value.clamp(0.0, 1.0);
        let most = value.max(1.0 - value);
        Estimate {
            value,
            error: if error < most { error } else { most },
            evaluations: self.evaluations,
            converged,
        }
    }

    /// The rule on sub-triangle `(u, v, s)` of `root`, weighted by its
    /// share of the receiver's area.
    #[inline(never)]
    fn rule(&mut self, root: &Root, u: f32, v: f32, s: f32) -> Result<f32, Error> {
        let mut sum = 0.0_f32;
        for &(b, c, w) in NODES.iter() {
            let x = root.a + root.e1 * (u + s * b) + root.e2 * (v + s * c);
            sum += w * point_to_polygon(x, self.fan.normal, self.source)?;
        }
        self.evaluations = self.evaluations.saturating_add(POINTS);
        Ok(sum * (root.weight * (s * s)))
    }

    /// Makes `out` the leaf for sub-triangle `t` whose own rule gave
    /// `coarse`: its four children's rules, their sum and the difference,
    /// the estimate of an unverified leaf; returns what the estimate is
    /// made of ([`Marks`]).
    fn leaf(
        &mut self,
        out: &mut Leaf,
        index: u32,
        path: Path,
        root: &Root,
        (u, v, s): (f32, f32, f32),
        coarse: f32,
    ) -> Result<Marks, Error> {
        for (k, &(cu, cv, cs)) in out.children.iter_mut().zip(children(u, v, s).iter()) {
            *k = self.rule(root, cu, cv, cs)?;
        }
        let [k0, k1, k2, k3] = out.children;
        let fine = (k0 + k1) + (k2 + k3);
        let raw = (coarse - fine).abs();
        let (t, h2) = corners(root, (u, v, s));
        // The distance to the source's boundary, found once for both.
        let mut contact = None;
        let near = self.proximity(&t, h2, &mut contact);
        let share = (root.weight * (s * s)).abs();
        let bound = self.unresolved(&t, h2, share, fine, &mut contact);
        out.root = index;
        out.path = path;
        out.fine = fine;
        out.raw = raw;
        out.error = (raw * UNVERIFIED * near).max(bound);
        Ok(Marks { near, bound })
    }

    /// The proximity factor of a sub-triangle: `(h / (RESOLVED_RATIO ·
    /// d))²` (at most [`MAX_TRUST`]) where its longest side `h` exceeds
    /// `RESOLVED_RATIO` times its distance `d` to the source, else 1.
    /// Nearer than that the point factor varies on the scale `d`, finer
    /// than the rule's nodes, and the four-children estimate was measured
    /// to fall short by up to 2× there; the factor makes such triangles
    /// split first. Touching (`d = 0`) is exempt: the contact then lies on
    /// the triangle's boundary, and the estimate follows it as the
    /// triangles shrink towards it; so is `d` below `2⁻¹⁰ h`, where what
    /// varies covers at most `2⁻²⁰` of the triangle.
    fn proximity(&self, t: &[Vec3; 3], h2: f32, contact: &mut Option<(f32, bool)>) -> f32 {
        // The triangle's least height above the source's plane bounds its
        // distance from below: enough, most of the time.
        let low = t.iter().fold(f32::INFINITY, |m, &p| {
            m.min(self.fan.plane_normal.dot(p - self.fan.plane_point))
        });
        let ratio2 = RESOLVED_RATIO * RESOLVED_RATIO;
        if !h2.is_finite() || (low > 0.0 && h2 <= ratio2 * low * low) {
            return 1.0;
        }
        let mut d2 =
            triangle_polygon_squared(t, self.fan.normal, self.source, self.fan.plane_normal);
        if d2 <= h2 * (1.0 / 1_048_576.0) {
            // Touching (or nearly): what the rule must resolve is the
            // boundary beyond the contact.
            d2 = contact.get_or_insert_with(|| self.boundary(t)).0;
        }
        if h2 > ratio2 * d2 {
            (h2 / (ratio2 * d2)).min(MAX_TRUST)
        } else {
            1.0
        }
    }

    /// The squared distance from sub-triangle `t` to the source's boundary
    /// that its rule has to resolve, and whether the boundary touches it at
    /// a point.
    ///
    /// The distance is to the nearest edge, or, where the triangle touches
    /// the boundary (within [`TOUCHING`] of its largest coordinate, its
    /// corners' rounding), to the nearest edge beyond the contact. An edge
    /// lying along one of the triangle's edges (a shared edge) is a *line
    /// contact*: the integrand is self-similar about the line, which the
    /// four-children comparison follows as the triangles shrink. Any other
    /// touching edge is a *point contact* (a source corner on the
    /// receiver, an edge leaving a shared corner or crossing the receiver):
    /// about such a point the point factor is homogeneous of degree 0, its
    /// limit depending on the direction, and a rule and its children can
    /// agree by chance (see [`Refinement::unresolved`]).
    fn boundary(&self, t: &[Vec3; 3]) -> (f32, bool) {
        let touch = t.iter().fold(0.0_f32, |m, p| m.max(p.max_abs())) * TOUCHING;
        let (all, rest, point) = triangle_boundary_squared(t, self.fan.normal, self.source, touch);
        if all > touch * touch {
            (all, false)
        } else {
            (rest, point)
        }
    }

    /// The bound on the rule's error of a sub-triangle too large for its
    /// distance to the source's boundary or touching it at a point, else 0.
    ///
    /// ```text
    /// unresolved:  h > UNRESOLVED_RATIO · d   (d > 0),  or a point contact
    /// bound     =  a · max(m, 1 − m),   m = fine / a
    /// ```
    ///
    /// `h` is the triangle's longest side, `d` its distance to the source's
    /// boundary (its edges: the point factor is analytic away from them, and
    /// varies on the scale `d` near them), `a` its share of the receiver's
    /// area and `m` its mean point factor by the children's rules. Where
    /// `h > 16 d` the point factor can change by its whole
    /// range between the nodes (a gap `g` far below the triangle puts a
    /// step of width `g` under a source edge), which the four-children
    /// comparison cannot see; since the point factor lies in `[0, 1]`, the
    /// triangle's true share lies in `[0, a]` and the rule's error is at
    /// most the bound.
    ///
    /// A triangle touching the boundary along a line (a shared edge) is
    /// measured against the boundary beyond the contact ([`Refinement::boundary`]).
    /// A triangle touching it at a point is unresolved whatever its size:
    /// about the point the integrand depends on the direction alone, the
    /// child holding the point is a scaled copy of its parent, and the
    /// rule's error there shrinks with the area only, while the difference
    /// between a rule and its children can vanish by chance (issue 16,
    /// finding 12: plates sharing an edge at 11.5°, a leaf beside the
    /// shared corner 100 times less than its error; a source corner on the
    /// receiver's edge, 65 times). The bound shrinks by 4 per level along
    /// the chain of triangles holding the point, so it costs a few splits
    /// per contact (measured in `docs/surfaces-estimates.md`).
    fn unresolved(
        &self,
        t: &[Vec3; 3],
        h2: f32,
        share: f32,
        fine: f32,
        contact: &mut Option<(f32, bool)>,
    ) -> f32 {
        if !h2.is_finite() || share == 0.0 {
            return 0.0;
        }
        let (d2, point) = *contact.get_or_insert_with(|| self.boundary(t));
        if point || h2 > UNRESOLVED_RATIO * UNRESOLVED_RATIO * d2 {
            let m = (fine.abs() / share).clamp(0.0, 1.0);
            share * m.max(1.0 - m)
        } else {
            0.0
        }
    }

    /// The four children of `leaf`, each with its own children evaluated.
    ///
    /// The split also checks the parent's estimate: the children's sum
    /// moves the parent's value by `Δ`, which its estimate `raw` predicted
    /// (asymptotically `Δ ≈ raw / 64` for a smooth integrand, `raw / 4`
    /// at a singular corner). Where `Δ` exceeds `raw` the rule is not yet
    /// in its asymptotic range there, and the children's estimates are
    /// multiplied by `Δ / raw` (at most [`MAX_TRUST`]); elsewhere by 1.
    /// Root triangles, whose estimates nothing has checked yet, count
    /// [`UNVERIFIED`] times theirs.
    #[inline(never)]
    fn split(&mut self, leaf: &Leaf, root: &Root, out: &mut [Leaf; 4]) -> Result<(), Error> {
        // Never called for the finest leaves.
        let Some((u, v, s)) = leaf.path.triangle() else {
            return Ok(());
        };
        let mut marks = [Marks {
            near: 1.0,
            bound: 0.0,
        }; 4];
        for ((((slot, mark), &child), &coarse), k) in out
            .iter_mut()
            .zip(marks.iter_mut())
            .zip(children(u, v, s).iter())
            .zip(leaf.children.iter())
            .zip(0_u32..)
        {
            *mark = self.leaf(slot, leaf.root, leaf.path.child(k), root, child, coarse)?;
        }
        let [a, b, c, d] = [&out[0], &out[1], &out[2], &out[3]].map(|l| l.fine);
        let moved = ((a + b) + (c + d) - leaf.fine).abs();
        let trust = if moved <= leaf.raw {
            1.0
        } else if leaf.raw > 0.0 {
            (moved / leaf.raw).min(MAX_TRUST)
        } else {
            MAX_TRUST
        };
        for (l, m) in out.iter_mut().zip(marks.iter()) {
            l.error = (l.raw * trust * m.near).max(m.bound);
        }
        Ok(())
    }

    /// Stores a leaf, first retiring the one with the smallest estimate
    /// when the array is full.
    fn push(&mut self, leaf: &Leaf) -> Result<(), Error> {
        if self.len >= N {
            let best = self.best();
            match best.and_then(|i| self.leaves.get(i).copied()) {
                Some(b) if b.error < leaf.error => {
                    if let Some(i) = best {
                        self.remove(i);
                    }
                    self.retire(&b)?;
                }
                _ => return self.retire(leaf),
            }
        }
        if let Some(slot) = self.leaves.get_mut(self.len) {
            *slot = *leaf;
            self.len = self.len.saturating_add(1);
            Ok(())
        } else {
            self.retire(leaf)
        }
    }

    /// Adds a leaf to the retired sum, first refining it locally (depth
    /// first, at most [`LOCAL_DEPTH`] levels, within the budget) until
    /// each part's estimate is at most half the relative tolerance of its
    /// own value or `1 / (4 N)` of the tolerance of the whole.
    #[inline(never)]
    fn retire(&mut self, leaf: &Leaf) -> Result<(), Error> {
        let share = self.relative * (self.totals().0 + leaf.fine).abs() / (4.0 * N.max(1) as f32);
        // At most `LOCAL_LEVELS` levels below the leaf (sides above
        // `LOCAL_MIN` of its own).
        let floor = leaf.path.level().saturating_add(LOCAL_LEVELS);
        // The parts still to look at: `stack[..top]`, the last first; a
        // split puts its four children where their parent was.
        let mut stack = [Leaf::EMPTY; 3 * LOCAL_DEPTH + 1];
        let mut top = 1_usize;
        if let Some(first) = stack.first_mut() {
            *first = *leaf;
        }
        while let Some(t) = top.checked_sub(1) {
            top = t;
            let Some(&current) = stack.get(t) else {
                return Ok(());
            };
            let target = (0.5 * self.relative * current.fine.abs()).max(share);
            let split = current.error > target
                && current.path.level() < floor
                && current.path != Path::FINEST
                && self.evaluations.saturating_add(SPLIT_COST) <= self.budget;
            let root = if split {
                self.fan.root(current.root)
            } else {
                None
            };
            let slots = stack
                .get_mut(t..t.saturating_add(4))
                .and_then(|s| <&mut [Leaf; 4]>::try_from(s).ok());
            let (Some(root), Some(slots)) = (root, slots) else {
                self.retired.add(current.fine);
                self.retired_error += current.error;
                continue;
            };
            self.split(&current, &root, slots)?;
            top = t.saturating_add(4);
        }
        Ok(())
    }

    /// Removes leaf `i` (the last one takes its place).
    fn remove(&mut self, i: usize) {
        let Some(last) = self.len.checked_sub(1) else {
            return;
        };
        if let Some((l, rest)) = self
            .leaves
            .get_mut(i..=last)
            .and_then(|s| s.split_last_mut())
            && let Some(slot) = rest.first_mut()
        {
            slot.copy_from(l);
        }
        self.len = last;
    }

    /// The index of the leaf with the largest estimate.
    fn worst(&self) -> Option<usize> {
        self.extreme(|a, b| a > b)
    }

    /// The index of the leaf with the smallest estimate.
    fn best(&self) -> Option<usize> {
        self.extreme(|a, b| a < b)
    }

    fn extreme(&self, better: impl Fn(f32, f32) -> bool) -> Option<usize> {
        let mut found: Option<(usize, f32)> = None;
        for (i, leaf) in self.leaves.iter().take(self.len).enumerate() {
            match found {
                Some((_, e)) if !better(leaf.error, e) => {}
                _ => found = Some((i, leaf.error)),
            }
        }
        found.map(|(i, _)| i)
    }
}
