//! The exact form factor from a differential receiver to a planar polygon.
//!
//! Method: Lambert's contour integral (J. H. Lambert, *Photometria*, 1760;
//! in radiosity form in Cohen & Wallace, *Radiosity and Realistic Image
//! Synthesis*, 1993, and Baum, Rushmeier & Winget, "Improving radiosity
//! solutions through the use of analytically determined form factors",
//! SIGGRAPH 1989), with the source first clipped to the receiver's tangent
//! plane (the clip streamed into the sum, no buffer).
//!
//! Evaluation: Lambert's sum is `2π F = Σ w θ` over the edges, `θ` the
//! angle an edge subtends and `w` the cosine weight of its plane. Read as
//! the area of the source's projection onto the receiver's unit disk (the
//! Nusselt analogue), each term is an elliptic sector from the disk's
//! centre, and sectors cancel heavily for sources near the horizon or small
//! against their distance. The crate regroups the same sum into terms that
//! are each no larger than the region they measure:
//!
//! ```text
//! 2π F = Σ w (θ − sin θ)  −  Σ n · (uₐ × u_b),   u = r̂ − q̂
//! ```
//!
//! the arc-minus-chord segment of each edge (`θ − sin θ` by its series for
//! small angles) and the fan triangulation of the chord polygon from an
//! anchor vertex `q` (the highest), with `r̂ − q̂` formed from the
//! anchor-relative coordinates so that nearby directions keep their
//! relative accuracy. The edge angle is `atan2(|rₐ × e|, rₐ · r_b)` on the
//! edge vector `e = v_b − v_a` taken from the input coordinates, never
//! `acos`; the horizon edges that the clip creates lie in the tangent plane
//! and get their weight `w = ±1` exactly.
//!
//! A source wholly above the tangent plane whose sum does not cancel takes
//! the plain sum `Σ w θ` instead, at about half the cost: when every edge's
//! moment is well conditioned and the angles `θ` total at most 16 times
//! `|Σ w θ|`, each term's error is a few ε of its angle and the plain sum
//! is within a few ulp, like the regrouped one (the accuracy report
//! measures the two paths together; `examples/accuracy/scripts/bench.sh`
//! measures their cost on one quad, one clipped quad and a mix of the
//! report's generic poses).
//! A source across the horizon whose boundary stays below 30° elevation
//! takes the crescent sum (`crescent.rs`): `2π F = Σ ∫ ẑ² dφ` over its
//! edges, measured from the horizon, where a sliver's terms are as small
//! as the sliver (the regrouped sum's segments are as large as its
//! angular length and cancel).
//! Anything else (clipped and steep, small against its distance, seen
//! edge-on, an edge near the receiver) takes the regrouped sum.
//!
//! Each of the three sums is compensated (Kahan's summation, `kahan.rs`;
//! the plain sum by blocks of 16 terms), so that a polygon of many
//! vertices keeps the accuracy of a quad: a plain running sum of `n`
//! terms loses up to `n ε`.

use core::f32::consts::PI;

use crate::compensated::cross_split;
use crate::crescent::crescent_sum;
use crate::error::Error;
use crate::kahan::KahanSum;
use crate::math::{Backend, Libm};
use crate::plane::{ReceiverFrame, Scan};
use crate::scale::{exponent_of, frame_length, frame_length_of, unit};
use crate::vec3::Vec3;

/// The form factor from a differential area at `receiver` to a planar
/// polygon, exact up to `f32` rounding.
///
/// ```text
/// F = −(1 / 2π) · Σᵢ θᵢ · (n · ĉᵢ)
///     rᵢ = vᵢ − p,  cᵢ = rᵢ × rᵢ₊₁,  θᵢ = ∠(rᵢ, rᵢ₊₁) = atan2(|cᵢ|, rᵢ · rᵢ₊₁)
/// ```
///
/// summed over the edges of the part of the polygon in front of the
/// receiver's tangent plane `n · (x − p) ≥ 0`. `F` is the cosine-weighted
/// fraction of the receiver's hemisphere that the polygon covers; multiply
/// by π for the projected solid angle ([`projected_solid_angle`](crate::projected_solid_angle)).
///
/// # Conventions
///
/// - `receiver_normal` points out of the receiving surface, into the
///   hemisphere that receives. It need not be unit length.
/// - The source is one-sided. Its front, the emitting side, is the side from
///   which its vertices run counter-clockwise (the right-hand-rule normal of
///   the vertex list points out of the front). A receiver behind the
///   source's plane, or in it, gets exactly `0.0`.
/// - A source partly behind the receiver's tangent plane is clipped to it
///   (streamed into the sum, no buffer); a source wholly on or behind the
///   plane gets exactly `0.0`.
/// - Any simple planar polygon works, convex or not, with any number of
///   vertices ≥ 3. The sign of the result comes from the geometry; the sum
///   is never passed through `abs()`.
///
/// # Errors
///
/// In this order: [`Error::TooFewVertices`] for fewer than three vertices;
/// [`Error::NonFinite`] for a NaN or infinite coordinate;
/// [`Error::ZeroNormal`] for a zero `receiver_normal`; [`Error::ZeroArea`]
/// for vertices that enclose no area; [`Error::NonPlanar`] beyond
/// [`PLANARITY_TOLERANCE`](crate::PLANARITY_TOLERANCE).
///
/// # Accuracy
///
/// The result is in `[0, 1]` for every valid input, and finite at every
/// coordinate scale (power-of-two prescaling: scaling a scene by `2^k`
/// gives bit-identical results). Against a 256-bit reference on the same
/// inputs (the accuracy report, `examples/accuracy`, 600 000 polygon cases; the
/// README has its table): median error 1.4–1.7 ulp on generic, offset,
/// scaled and non-convex sources, every case within `64 (ulp + 2⁻²⁴)`;
/// 2.4 ulp median on sources straddling the horizon (thin clipped slivers
/// included; their rounding floor has a median of 0.5 ulp), every case
/// within `8 × floor + 64 (ulp + 2⁻²⁴)`; 1.2 ulp median and at most 71 ulp on tiny far sources
/// facing the receiver; on ill-conditioned poses (receiver near the source
/// plane, an edge near the receiver, huge close sources) every case within
/// `8 × floor + 64 (ulp + 2⁻²⁴)`, the floor being the effect of rounding the
/// inputs' differences. A receiver within about 1e-7 (relative) of the
/// source's plane or of its own horizon through a vertex has its side
/// decided by rounding. The error grows as `ε / cos` for a small source
/// seen at a grazing angle. Also measured by `tests/point_to_polygon.rs`
/// and `tests/properties.rs` against an independent `f64` oracle on the
/// same `f32` inputs (`cargo test --release --test point_to_polygon --
/// --nocapture` prints the figures):
///
/// - published closed-form cases: within `2e-6` relative (or `1e-9`
///   absolute below `1e-3`);
/// - well-conditioned poses, where the contour terms' magnitudes sum to at
///   most `8 F` and the input sensitivity `Σ |∂F/∂x|·|x|` over the
///   coordinates relative to the receiver and the normal's is at most
///   `64 F` (sources in front of the receiver and not seen nearly edge-on,
///   and most straddling ones): within `1e-5` relative (or `1e-9` absolute
///   below `1e-3`); measured worst `8.6e-7` on 1970 random poses;
/// - ill-conditioned poses (slivers just above the tangent plane, sources
///   seen nearly edge-on, where the terms cancel): within
///   `max(64 ε (mass + sensitivity), 1e-8)` absolute, where `mass` is the
///   sum of the terms' magnitudes and `sensitivity` the effect of rounding
///   the inputs; measured worst `2.3e-8` absolute on 1030 random poses.
/// - sources far smaller than their distance keep their relative accuracy
///   (no cancellation: the fan terms are formed from anchor-relative
///   coordinates), and so do edges passing close to the receiving point
///   (the clip points are formed from the edge's moment `rₐ × e`).
/// - any vertex count from 3 to at least 10⁵ (tessellated disks, CAD
///   outlines): the contour sums are compensated (Kahan's summation), so
///   the sum of `n` terms adds about `2ε` of their magnitudes, not `n ε`.
///   On regular n-gons and 0.6-ratio stars of 3 to 10⁵ vertices, wholly
///   above the tangent plane, clipped steeply, low across the horizon (the
///   crescent sum) and wide (`F` = 0.81), every result within
///   `64 (ulp + 2⁻²⁴)` of the exact `f64` form factor (the closed form of a
///   regular n-gon seen from its axis, or an `f64` contour sum on the same
///   vertices): at most 3.0e-6 relative and 0.08 of the bound (the
///   coaxial 10⁵-gon of radius 0.5 at height 1: 1.5e-8, where a plain sum
///   drifted to 3.5e-4), and a small far n-gon (`F` = 1e-6) within 64 ulp
///   (at most 0.24 of that); `cargo test --release --test many_vertices
///   -- --nocapture` prints every figure. The remaining growth with `n` (a
///   random walk of the fan terms' rounding, at most 3e-6 at 10⁵) stays
///   well inside the bound through 10⁵ vertices; beyond that it is not
///   measured.
///
/// # Cost
///
/// Linear in the vertex count `n`, with no allocation: one pass over the
/// vertices for the validation, the frame and the survey, and one for the
/// sum (two, where the plain sum gives way to the regrouped one), each edge
/// one square root and one `atan2` (the crescent sum: a six-point rule per
/// edge instead). Measured by `examples/accuracy/scripts/bench.sh`
/// (callgrind, x86-64): 1648 instructions for a quad in front of the
/// receiver, 2657 for a clipped quad, 3276 on the report's generic mix of 3–8
/// vertices; the README's Cortex-M table has the firmware figures.
///
/// # Example
///
/// ```
/// use formfactor::{point_to_polygon, Vec3};
/// // A unit square one unit above the receiver, listed counter-clockwise
/// // as seen from the receiver.
/// let square = [
///     Vec3::new(-0.5, -0.5, 1.0),
///     Vec3::new(-0.5, 0.5, 1.0),
///     Vec3::new(0.5, 0.5, 1.0),
///     Vec3::new(0.5, -0.5, 1.0),
/// ];
/// let f = point_to_polygon(Vec3::ZERO, Vec3::Z, &square)?;
/// assert!((f - 0.239_456_47).abs() < 1e-6);
/// # Ok::<(), formfactor::Error>(())
/// ```
#[inline]
pub fn point_to_polygon(
    receiver: Vec3,
    receiver_normal: Vec3,
    vertices: &[Vec3],
) -> Result<f32, Error> {
    form_factor::<Libm>(receiver, receiver_normal, vertices)
}

/// The contour sum, generic over the math backend.
pub(crate) fn form_factor<M: Backend>(
    receiver: Vec3,
    receiver_normal: Vec3,
    vertices: &[Vec3],
) -> Result<f32, Error> {
    let scan = Scan::seen_from(vertices, receiver)?;
    if !receiver.is_finite() || !receiver_normal.is_finite() {
        return Err(Error::NonFinite);
    }
    let n = unit::<M>(receiver_normal).ok_or(Error::ZeroNormal)?;
    let plane = scan.plane::<M>(vertices)?;
    let source_normal = plane.normal;

    // Receiver-relative coordinates, prescaled by powers of two.
    let frame = ReceiverFrame::with_reach(receiver, vertices, scan.reach);

    // One pass for the side of the source the receiver is on, and for the
    // heights above the tangent plane: the clip starts at the highest vertex.
    // The planarity check rides along; its error comes before any result.
    // With normal scale factors (all but subnormal extents and reaches) the
    // pass applies them directly: the same arithmetic, without a test per
    // vertex.
    let Survey {
        planar,
        side,
        top,
        top_r,
        start,
        low,
    } = match (plane.scaled_holds(), frame.scaled_rel()) {
        (Some(holds), Some(rel)) => survey(vertices, n, source_normal, holds, rel),
        _ => survey(
            vertices,
            n,
            source_normal,
            |v| plane.holds(v),
            |v| frame.rel(v),
        ),
    };
    if !planar {
        return Err(Error::NonPlanar);
    }
    // One-sided source: the receiver must be strictly in front of its
    // plane; and some of the source must be above the tangent plane.
    if !(side < 0.0 && top > 0.0) {
        return Ok(0.0);
    }
    if M::RELATIVE_ATAN2
        && low > 0.0
        && let Some(f) = plain_sum::<M>(&frame, n, vertices)
    {
        return Ok(f);
    }
    // A source across the horizon: the crescent sum where it applies (a
    // highest vertex above 30° elevation rules it out at once).
    if M::RELATIVE_ATAN2 && low < 0.0 && 4.0 * top * top <= top_r.length_squared() {
        let scaled =
            receiver_normal.scaled_by_pow2(exponent_of(receiver_normal.max_abs()).saturating_neg());
        let len = M::sqrt(scaled.length_squared());
        if let Some(s) = crescent_sum::<M>(&frame, scaled, len, n, vertices, start) {
            return Ok(unit_interval(s * (0.5 / PI)));
        }
    }
    Ok(regrouped_sum::<M>(&frame, n, vertices, start, top))
}

/// The regrouped sum over the part of the source above the tangent plane,
/// starting at its highest vertex `start` (height `top`): the form factor.
/// Out of line on the host (fewer instructions for every path there),
/// inline on ARM (where that is 536 bytes smaller on the Cortex-M4F).
#[cfg_attr(target_arch = "arm", inline(always))]
#[cfg_attr(not(target_arch = "arm"), inline(never))]
fn regrouped_sum<M: Backend>(
    frame: &ReceiverFrame,
    n: Vec3,
    vertices: &[Vec3],
    start: usize,
    top: f32,
) -> f32 {
    let Some(&anchor) = vertices.get(start) else {
        return 0.0;
    };

    let q = Anchor::new::<M>(rel(frame, anchor));
    let mut sum = Sum::new(n, &q);
    // The edge's start: its input, receiver-relative position and height,
    // and (while it is kept) its clipped-polygon vertex.
    let (mut a, mut ra, mut ha) = (anchor, q.r, top);
    let mut prev = q.point();
    // The vertices after the anchor, round to it again, by index: one copy
    // of the loop (a chain of iterators is compiled as one loop per part).
    let mut j = start;
    for _ in 0..vertices.len() {
        j += 1;
        if j == vertices.len() {
            j = 0;
        }
        let Some(&b) = vertices.get(j) else {
            break;
        };
        let rb = rel(frame, b);
        let hb = n.dot(rb);
        let (a_in, b_in) = (ha >= 0.0, hb >= 0.0);
        if a_in || b_in {
            let e = edge(frame, a, b);
            // The edge's moment: its great circle's axis, |c| = |rₐ × r_b|.
            let c = moment::<M>(frame, a, b, ra, e);
            // The kept part of the edge: from `from` to `to`, with
            // `|r_from × r_to| = s` and `r_from · r_to = d`; one call of
            // the edge's sum for every case.
            let (pb, px);
            let (from, to, s, d) = if a_in && b_in {
                pb = q.vertex::<M>(rb, edge(frame, anchor, b));
                (&prev, &pb, c.1, ra.dot(rb))
            } else {
                // Leaves the half-space at x, or enters at y.
                let (rx, dx) = crossing(&q, n, edge(frame, anchor, a), e, c.0, (ha, hb));
                px = q.vertex::<M>(rx, dx);
                if a_in {
                    (&prev, &px, frame_length::<M>(ra.cross(rx)), ra.dot(rx))
                } else {
                    // The horizon edge x→y lies in the tangent plane, so
                    // its plane normal is ±n exactly.
                    // (`prev` is where the source left it: every edge
                    // between is below the plane.)
                    sum.horizon::<M>(&prev, &px);
                    pb = q.vertex::<M>(rb, edge(frame, anchor, b));
                    (&px, &pb, frame_length::<M>(rx.cross(rb)), rx.dot(rb))
                }
            };
            sum.edge::<M>(c, s, d, from, to);
            prev = *to;
        }
        (a, ra, ha) = (b, rb, hb);
    }
    unit_interval(sum.total() * (0.5 / PI))
}

/// [`ReceiverFrame::edge`] for [`regrouped_sum`]: out of line on ARM, one
/// copy for the loop's four calls; inline on the host.
#[cfg_attr(target_arch = "arm", inline(never))]
#[cfg_attr(not(target_arch = "arm"), inline(always))]
fn edge(frame: &ReceiverFrame, a: Vec3, b: Vec3) -> Vec3 {
    frame.edge(a, b)
}

/// [`ReceiverFrame::rel`] for [`regrouped_sum`], out of line on ARM like
/// [`edge`].
#[cfg_attr(target_arch = "arm", inline(never))]
#[cfg_attr(not(target_arch = "arm"), inline(always))]
fn rel(frame: &ReceiverFrame, v: Vec3) -> Vec3 {
    frame.rel(v)
}

/// [`frame_length_of`] for the regrouped sum's moments and vertices: out
/// of line on ARM (one copy for both), inline on the host.
#[cfg_attr(target_arch = "arm", inline(never))]
#[cfg_attr(not(target_arch = "arm"), inline(always))]
fn length_of<M: Backend>(v: Vec3, v2: f32) -> f32 {
    frame_length_of::<M>(v, v2)
}

/// What the first pass over the vertices finds.
struct Survey {
    /// Every vertex within the planarity tolerance.
    planar: bool,
    /// `Σ m · rᵢ` for the source's unit normal `m`: negative when the
    /// receiver is in front of the source.
    side: f32,
    /// The largest and smallest height `n · rᵢ` above the tangent plane,
    /// and the index of the highest vertex (the first if tied).
    top: f32,
    /// `rᵢ` of the highest vertex.
    top_r: Vec3,
    start: usize,
    low: f32,
}

/// The first pass: `holds` tests planarity, `rel` gives `rᵢ` in the frame.
#[inline(always)]
fn survey(
    vertices: &[Vec3],
    n: Vec3,
    m: Vec3,
    holds: impl Fn(Vec3) -> bool,
    rel: impl Fn(Vec3) -> Vec3,
) -> Survey {
    let mut s = Survey {
        planar: true,
        side: 0.0,
        top: f32::NEG_INFINITY,
        top_r: Vec3::ZERO,
        start: 0,
        low: f32::INFINITY,
    };
    for (i, &v) in vertices.iter().enumerate() {
        s.planar &= holds(v);
        let r = rel(v);
        s.side += m.dot(r);
        let h = n.dot(r);
        if h > s.top {
            s.top = h;
            s.top_r = r;
            s.start = i;
        }
        if h < s.low {
            s.low = h;
        }
    }
    s
}

/// The plain sum `2π F = Σ w θ` over a source wholly above the tangent
/// plane, used where it is as accurate as the regrouped one: every edge's
/// moment well conditioned (as in [`moment`]) and the angles' total at most
/// [`PLAIN_PERIMETER`] times the sum (no cancellation: each term's error is
/// a few ε of its angle). `None` sends the source to the regrouped sum.
#[inline]
fn plain_sum<M: Backend>(frame: &ReceiverFrame, n: Vec3, vertices: &[Vec3]) -> Option<f32> {
    let (pre, post, p) = frame.factors()?;
    let (&last, _) = vertices.split_last()?;
    let mut a = last * pre;
    let mut ra = (a - p) * post;
    let (mut sum, mut perimeter) = (KahanSum::new(0.0), 0.0_f32);
    // Plain sums of up to BLOCK terms, compensated from block to block:
    // a quad's sum is the plain one.
    for block in vertices.chunks(BLOCK) {
        let mut part = 0.0_f32;
        for &b in block {
            let b = b * pre;
            let rb = (b - p) * post;
            let e = (b - a) * post;
            let c = ra.cross(e);
            let c2 = c.length_squared();
            if !(c2 >= 1.0e-30 && c2 * 4096.0 >= ra.length_squared() * e.length_squared()) {
                return None;
            }
            let cl = M::sqrt(c2);
            let theta = M::atan2(cl, ra.dot(rb));
            part -= n.dot(c) / cl * theta;
            perimeter += theta;
            (a, ra) = (b, rb);
        }
        sum.add(part);
    }
    let sum = sum.value();
    if perimeter <= PLAIN_PERIMETER * sum {
        Some(unit_interval(sum * (0.5 / PI)))
    } else {
        None
    }
}

/// The most terms [`plain_sum`] adds in plain `f32` before the block's
/// sum goes into the compensated total: its summation error is then below
/// `(BLOCK + 2) ε` of the terms' magnitudes for any vertex count.
const BLOCK: usize = 16;

/// The largest ratio of the edges' angles' total to `Σ w θ = 2π F` for
/// which [`plain_sum`] is kept. Beyond it the terms cancel: a small source
/// at distance `d` has a ratio of about `2 d / size` divided by its two
/// cosines, so in the report's tiny-far family (size at most `d / 10`)
/// only the largest sources, facing the receiver squarely, take the plain
/// sum; the family's ulp figures are the same with and without it.
/// The bound of the plain sum's error, a few ε times the angles' total,
/// is then at most a few dozen ε of `2π F`; measured by the report, the
/// generic family's median is 1.77 ulp with it and 1.53 without (rerun the
/// report with this constant at 0, which turns the plain sum off).
const PLAIN_PERIMETER: f32 = 16.0;

/// The moment `c = rₐ × e` of the edge from `a` to `b`: its great circle's
/// axis, with `|c| = |e|` times the distance from the receiver to the
/// edge's line. Where that line passes close to the receiver (the angle
/// between `rₐ` and `e` below 1/64), the plain product has lost its digits
/// to cancellation, and rounding `rₐ` and `e` to `f32` has already moved
/// the axis by `ε |rₐ| / distance`: the moment is then recomputed from the
/// exact differences with a compensated product, so the arc stays
/// consistent with its endpoints.
#[inline(always)]
fn moment<M: Backend>(frame: &ReceiverFrame, a: Vec3, b: Vec3, ra: Vec3, e: Vec3) -> (Vec3, f32) {
    let c = ra.cross(e);
    let c2 = c.length_squared();
    if c2 * 4096.0 >= ra.length_squared() * e.length_squared() {
        return (c, length_of::<M>(c, c2));
    }
    moment_split::<M>(frame, a, b)
}

/// [`moment`] from the exact differences, for an edge whose line passes
/// close to the receiver. Out of line on ARM (rare, and one copy there);
/// inline on the host, where that takes fewer instructions.
#[cfg_attr(target_arch = "arm", inline(never))]
#[cfg_attr(not(target_arch = "arm"), inline(always))]
fn moment_split<M: Backend>(frame: &ReceiverFrame, a: Vec3, b: Vec3) -> (Vec3, f32) {
    let (rh, rl) = frame.rel_split(a);
    let (eh, el) = frame.edge_split(a, b);
    let c = cross_split(rh, rl, eh, el);
    (c, frame_length::<M>(c))
}

/// Where the edge from `a` along `e` crosses the tangent plane, as the
/// crossing's receiver-relative and anchor-relative positions `(r, d)`,
/// given `a`'s anchor-relative `dₐ`, the edge's moment `c = rₐ × e` and the heights
/// of both ends.
///
/// The two positions describe one point to within rounding of the smaller
/// of them (the form factor is stationary under moving a crossing along
/// the horizon, so consistency matters more than position). Near the
/// receiver the point is `n × c / (n · e)`: on the plane (`n · x = 0`) and
/// on the edge's line (`x × e = c`) by construction, and accurate relative
/// to its own small distance from the receiver, where `rₐ + t e` would lose
/// everything to cancellation; `d` follows from it. Elsewhere `d = dₐ + t e`,
/// accurate relative to the distance from the anchor, and `r` follows.
#[inline]
fn crossing(q: &Anchor, n: Vec3, da: Vec3, e: Vec3, c: Vec3, (ha, hb): (f32, f32)) -> (Vec3, Vec3) {
    let ne = n.dot(e);
    // Rounding can leave n · e without the sign of the crossing when the
    // edge barely leaves the plane; the heights then give t.
    let proper = if ha >= 0.0 { ne < 0.0 } else { ne > 0.0 };
    let t = if proper {
        (ha / -ne).clamp(0.0, 1.0)
    } else {
        ha / (ha - hb)
    };
    let d = da + e * t;
    if proper {
        let r = n.cross(c) / ne;
        let d2 = d.length_squared();
        // The formula's rounding, about ε |c| / |n · e|, must also stay
        // below that of `q.r + d`, about ε (|r_q| + |d|): for an edge
        // nearly parallel to the plane it does not, and the point would
        // move off the edge's line (fuzz finding 10).
        if r.length_squared() < d2 && c.length_squared() <= ne * ne * (q.len * q.len + d2) {
            return (r, r - q.r);
        }
    }
    (q.r + d, d)
}

/// The anchor of the fan: the first vertex of the clipped polygon (the
/// source's highest vertex above the tangent plane).
struct Anchor {
    r: Vec3,
    len: f32,
    /// `r / |r|`.
    dir: Vec3,
}

impl Anchor {
    #[inline]
    fn new<M: Backend>(r: Vec3) -> Anchor {
        let len = frame_length::<M>(r);
        Anchor {
            r,
            len,
            dir: r / len,
        }
    }

    /// The anchor itself as a vertex of the clipped polygon.
    #[inline]
    fn point(&self) -> Point {
        Point {
            r: self.r,
            len: self.len,
            u: Vec3::ZERO,
        }
    }

    /// The vertex at receiver-relative `r` and anchor-relative `d`. Out of
    /// line on ARM: one copy.
    #[cfg_attr(target_arch = "arm", inline(never))]
    #[cfg_attr(not(target_arch = "arm"), inline)]
    fn vertex<M: Backend>(&self, r: Vec3, d: Vec3) -> Point {
        let r2 = r.length_squared();
        let len = length_of::<M>(r, r2);
        // r̂ − q̂ = [d − q̂ (d · (r_q + r)) / (|r_q| + |r|)] / |r|: exact
        // algebra that never subtracts two nearly equal unit vectors, and
        // accurate to ε |d| / |r|. When the vertex is nearer the receiver
        // than the anchor is to it (|r| < |d|, a clip point beside the
        // receiver), the plain difference of unit vectors is the accurate
        // one instead.
        let u = if d.length_squared() < r2 {
            (d - self.dir * (d.dot(self.r + r) / (self.len + len))) / len
        } else {
            r / len - self.dir
        };
        Point { r, len, u }
    }
}

/// A vertex of the clipped polygon: its receiver-relative position `r`,
/// `|r|`, and `u = r̂ − q̂`, its unit direction minus the anchor's, with full
/// relative accuracy however close the two directions are.
#[derive(Clone, Copy)]
struct Point {
    r: Vec3,
    len: f32,
    u: Vec3,
}

/// `θ − sin θ` for `0 ≤ θ ≤ SERIES_LIMIT` by its series, with relative
/// error below 2⁻²⁴ (the first omitted term, `θ¹⁵/15!`, is below 2⁻³⁰ of
/// `θ³/6` there).
#[inline]
fn theta_minus_sin(theta: f32) -> f32 {
    let t2 = theta * theta;
    theta
        * t2
        * (1.0 / 6.0
            - t2 * (1.0 / 120.0
                - t2 * (1.0 / 5040.0
                    - t2 * (1.0 / 362_880.0
                        - t2 * (1.0 / 39_916_800.0 - t2 * (1.0 / 6_227_020_800.0))))))
}

/// Arcs longer than this are halved (at most twice, as `π / 4` is below
/// it) before their segment is taken from the series: the area of a
/// long arc's segment then goes into fan triangles, formed from
/// coordinates, instead of into `θ − sin θ` with its cancellation.
const SERIES_LIMIT: f32 = 1.5;

/// Lambert's sum regrouped into small terms. For each edge of the clipped
/// polygon: the area between its projected arc and its chord,
/// `w (θ − sin θ)`, and the chord's fan triangle from the anchor,
/// `n · (uₐ × u_b)`:
///
/// ```text
/// 2π F = Σ w (θ − sin θ) − Σ n · (uₐ × u_b)
/// ```
///
/// (since `w sin θ = −n · (r̂ₐ × r̂_b)` and the shoelace sum is the same
/// from any anchor). No term is larger than the region it measures, so
/// sources straddling the horizon or small against their distance keep
/// their accuracy.
struct Sum {
    /// `Σ w (θ − sin θ) − n · (uₐ × u_b)`, one term per piece, compensated:
    /// a polygon of many vertices has as many terms.
    total: KahanSum<f32>,
    /// The receiver's unit normal.
    n: Vec3,
    /// The anchor's unit direction `q̂`.
    q: Vec3,
}

impl Sum {
    #[inline]
    fn new(n: Vec3, q: &Anchor) -> Sum {
        Sum {
            total: KahanSum::new(0.0),
            n,
            q: q.dir,
        }
    }

    /// An edge (or sub-edge) from `a` to `b` on the great circle with
    /// moment `c` (`c ∥ rₐ × r_b`), with `|rₐ × r_b| = s` and `rₐ · r_b = d`.
    #[inline(always)]
    fn edge<M: Backend>(&mut self, (c, cl): (Vec3, f32), s: f32, d: f32, a: &Point, b: &Point) {
        if !(cl > 0.0) {
            // A degenerate edge through the receiver: no area.
            self.total.add(-self.n.dot(a.u.cross(b.u)));
            return;
        }
        self.arc::<M>(-self.n.dot(c) / cl, c, M::atan2(s, d), a, b);
    }

    /// A horizon edge from `x` to `y`, in the tangent plane: its great
    /// circle's axis is `±n`, so `w = ∓1` exactly, with the sign of the turn.
    #[inline(always)]
    fn horizon<M: Backend>(&mut self, x: &Point, y: &Point) {
        let n = self.n;
        let s = n.dot(x.r.cross(y.r));
        let (w, axis) = if s < 0.0 { (1.0, -n) } else { (-1.0, n) };
        self.arc::<M>(w, axis, M::atan2(s.abs(), x.r.dot(y.r)), x, y);
    }

    /// The arc of angle `theta` from `a` to `b` about `axis` (any length), with weight
    /// `w`: its segment and its chord's fan triangle, halved while longer
    /// than [`SERIES_LIMIT`] (at most three times). Out of line: one copy
    /// for every kind of edge.
    #[inline(never)]
    fn arc<M: Backend>(&mut self, w: f32, axis: Vec3, theta: f32, a: &Point, b: &Point) {
        let (mut piece, mut levels) = (theta, 0_u32);
        while !(piece <= SERIES_LIMIT) && levels < 3 {
            piece *= 0.5;
            levels += 1;
        }
        if levels == 0 {
            self.piece(w, theta, a, b);
        } else {
            self.halves::<M>(w, axis, piece, levels, a, b);
        }
    }

    /// One piece of an arc: its segment and its chord's fan triangle.
    #[inline(always)]
    fn piece(&mut self, w: f32, theta: f32, a: &Point, b: &Point) {
        self.total
            .add(w * theta_minus_sin(theta) - self.n.dot(a.u.cross(b.u)));
    }

    /// [`arc`](Self::arc) for an arc halved `levels` times: its
    /// `2^levels` pieces of angle `piece`, in order along the arc, each
    /// split at the midpoint of its parent (the same points and the same
    /// order of additions as halving it recursively, without recursion:
    /// the right ends still to visit wait in a fixed array, one per level).
    #[inline(never)]
    fn halves<M: Backend>(
        &mut self,
        w: f32,
        axis: Vec3,
        piece: f32,
        levels: u32,
        a: &Point,
        b: &Point,
    ) {
        let mut pending = [(*b, 0_u32); 3];
        let mut waiting = 0_usize;
        let (mut left, mut right, mut depth) = (*a, *b, 0_u32);
        loop {
            if depth < levels {
                // Down to the left half; its right half waits.
                let mid = self.midpoint::<M>(axis, &left, &right);
                depth += 1;
                if let Some(slot) = pending.get_mut(waiting) {
                    *slot = (right, depth);
                    waiting += 1;
                }
                right = mid;
                continue;
            }
            self.piece(w, piece, &left, &right);
            let Some(k) = waiting.checked_sub(1) else {
                break;
            };
            let Some(&(next, d)) = pending.get(k) else {
                break;
            };
            waiting = k;
            (left, right, depth) = (right, next, d);
        }
    }

    /// The midpoint of the arc from `a` to `b` about `axis`: along the
    /// bisector `axis × (â − b̂)`, well conditioned for long arcs
    /// (`|â − b̂| > 1.3`), also near `θ = π`.
    #[cfg_attr(target_arch = "arm", inline(never))]
    #[cfg_attr(not(target_arch = "arm"), inline(always))]
    fn midpoint<M: Backend>(&self, axis: Vec3, a: &Point, b: &Point) -> Point {
        let m = axis.cross(a.r / a.len - b.r / b.len);
        let r = m / frame_length::<M>(m);
        Point {
            r,
            len: 1.0,
            u: r - self.q,
        }
    }

    #[inline]
    fn total(&self) -> f32 {
        self.total.value()
    }
}

/// Clamps a form factor that rounding pushed just outside `[0, 1]`.
#[inline]
#[allow(clippy::manual_clamp)] // `clamp` would pass a NaN through; this maps it to 0.
pub(crate) fn unit_interval(f: f32) -> f32 {
    // Rounding can push a sum a few ulp outside [0, 1]. The clamp cannot
    // hide a sign error: a wrong sign gives a large negative sum, which the
    // tests catch as a wrong 0. (`max` would also map a NaN to 0; no path
    // produces one for finite input.)
    crate::scale::unit_clamp(f)
}
