//! One polygonal source seen from many receivers: an illuminance map over
//! a plane, or a form-factor row.
//!
//! Method: [`LANES`] receivers at once in structure-of-arrays form, the
//! source validated once. A first pass over each chunk (the scalar
//! function's survey: frame, side, heights) settles the exact zeros and
//! sends each other lane to one of three evaluations, each of which is the
//! scalar function's own (its module documentation has the derivations):
//!
//! - sources wholly above the tangent plane, within a third of the
//!   distance, whose first term does not cancel: a far-field form of
//!   Lambert's sum (no square root, no `atan`), evaluated in the lanes at
//!   once;
//! - sources across the horizon whose highest vertex stays below 30°: the
//!   crescent sum `2π F = Σ ∫ ẑ² dφ` of `crescent.rs`, step by step (the
//!   heights from the same compensated dot product, the same arcs,
//!   Gauss–Legendre rule and acceptance test); where it does not apply the
//!   lane goes on to
//! - the regrouped sum with the clip to each lane's tangent plane inside
//!   the lanes (the same frame, anchor, crossings, arcs and fan).
//!
//! Lanes of the last two kinds are queued until they fill a chunk of their
//! own, so that no lane waits on another kind's work. The lanes use a
//! vectorisable correctly rounded square root and a polynomial `atan2`
//! within one ulp of `libm`'s. Wherever the scalar function leaves its
//! plain arithmetic for a careful one, the lane leaves too and that
//! receiver is computed by [`point_to_polygon`] itself: a receiver frame
//! that needs a prescale or a subnormal scale, an edge whose line passes
//! within 1/64 rad of the receiver (the compensated moment), a length whose
//! square is below `10⁻³⁰` in the frame (the rescaled length), a normal
//! with a subnormal or huge largest component. These are the only
//! differences in conditioning between the two paths, so the batch keeps
//! the scalar function's accuracy everywhere.

use core::f32::consts::PI;

use crate::error::{Argument, Error, LocatedError};
use crate::kahan::KahanSum;
use crate::lanes::{
    F, LANES, Mask, V3, atan2, dot_accurate, inverse_pow2, select, select3, sqrt, theta_minus_sin,
};
use crate::math::Libm;
use crate::plane::Scan;
use crate::point_to_polygon::{point_to_polygon, unit_interval};
use crate::scale::unit;
use crate::vec3::Vec3;

/// The form factors from many receivers to one planar polygon:
/// `out[i] = point_to_polygon(receivers[i], normal_i, vertices)`, within
/// that function's documented accuracy.
///
/// ```text
/// out[i] = F(receivers[i], nᵢ, vertices),   nᵢ = receiver_normals[i]
///                                            (or receiver_normals[0] for all)
/// F = −(1 / 2π) · Σⱼ θⱼ · (n · ĉⱼ)            (see point_to_polygon)
/// ```
///
/// # Conventions
///
/// As [`point_to_polygon`]: normals point out of the receiving surface and
/// need not be unit length; the source emits from the side from which its
/// vertices run counter-clockwise; the source is clipped to each receiver's
/// tangent plane. `receiver_normals` holds one normal per receiver, or
/// exactly one normal shared by all (a map over a plane).
///
/// # Errors
///
/// A [`LocatedError`]: the [`Error`] with the argument and the index it
/// concerns. [`Error::LengthMismatch`] in [`Argument::Out`] when `out` is
/// not as long as `receivers`, then in [`Argument::ReceiverNormals`] when
/// `receiver_normals` holds neither one normal nor one per receiver.
/// Otherwise the error that [`point_to_polygon`] returns for the first
/// receiver `i` for which it fails, in its order: the source's vertex
/// count and non-finite vertices ([`Argument::Vertices`]), a non-finite
/// receiver ([`Argument::Receivers`], index `i`), a non-finite or zero
/// normal ([`Argument::ReceiverNormals`], index `i`, or 0 for a shared
/// normal), the source's zero area or non-planarity
/// ([`Argument::Vertices`]); with no receivers, the source's own error.
/// `Error::from` (or `?` into a plain [`Error`]) keeps the error alone.
/// On any error every element of `out` is set to `0.0`; `out` never holds
/// a NaN.
///
/// # Accuracy
///
/// Each result is within the documented accuracy of [`point_to_polygon`],
/// and exact zeros (receiver behind the source, source wholly behind the
/// tangent plane) are exactly `0.0`. Measured against a 256-bit reference by
/// the accuracy report's batch families (`cd examples/accuracy && cargo run
/// --release --bin batch`; `docs/accuracy.md` has its table), every goal of the
/// scalar function met: illuminance maps at median 0.89 ulp, generic rows
/// 1.22, clipped rows 1.49, tiny far sources 1.43 (p99.9 25 ulp), the
/// report's straddling family 2.29 (the scalar function 2.43), every
/// receiver within `8 × floor + 64 (ulp + 2⁻²⁴)` (at most 0.50 of it, in
/// the near-edge family, as the scalar function), and at most `3 · 10⁻⁷`
/// from [`point_to_polygon`]'s result (`1.8 · 10⁻⁷` on the maps and rows).
/// The bound holds for any vertex count from 3 to at least 10⁵: the
/// lanes' regrouped and crescent sums are compensated as the scalar
/// function's are (with a plain sum a wide 10⁵-gon reached 1.4e-5
/// relative, over its bound of 9.4e-6); on the n-gons and stars of
/// `tests/many_vertices.rs` every result within `64 (ulp + 2⁻²⁴)` of the
/// exact `f64` value, at most 3.0e-6 relative (`cargo test --release
/// --test many_vertices -- --nocapture`).
///
/// # Cost
///
/// Linear in the vertex count `n` per receiver: the source is validated
/// once (`O(n)`), then each chunk of receivers takes one survey pass and
/// one sum pass over the vertices (`O(n)` per receiver, in the lanes).
///
/// Measured by the `throughput` bin of `examples/accuracy` (wall-clock,
/// best of 25 interleaved rounds; `docs/cost.md` has the table): in a default
/// x86-64 build 12× a loop of [`point_to_polygon`] on a 65 536-point map
/// under four quads (59 M receiver-quads/s, 224 instructions per
/// receiver-quad) and 5.4× on form-factor rows with 13 % of the pairs
/// clipped (22 M/s, 523 instructions); with `-C target-cpu=native` on
/// AVX-512 146 M/s and 55 M/s. No allocation,
/// no panic; the stack holds a few chunks of 8 lanes (16 with AVX-512).
///
/// # Example
///
/// ```
/// use formfactor::{point_to_polygon, point_to_polygon_many, Vec3};
/// let panel = [
///     Vec3::new(-0.3, -0.3, 2.0),
///     Vec3::new(-0.3, 0.3, 2.0),
///     Vec3::new(0.3, 0.3, 2.0),
///     Vec3::new(0.3, -0.3, 2.0),
/// ];
/// // A 10 × 10 grid of desk points sharing the desk's normal.
/// let points: Vec<Vec3> = (0..100)
///     .map(|i| Vec3::new(0.1 * (i % 10) as f32, 0.1 * (i / 10) as f32, 0.0))
///     .collect();
/// let mut f = vec![0.0; points.len()];
/// point_to_polygon_many(&points, &[Vec3::Z], &panel, &mut f)?;
/// // Each result is within 64 (ulp + 2⁻²⁴) of the true factor (the
/// // documented bound of both functions), so the two within twice that.
/// let bound = |x: f32| 64.0 * (x * f32::EPSILON + 1.0 / 16_777_216.0);
/// for (p, f) in points.iter().zip(&f) {
///     let one = point_to_polygon(*p, Vec3::Z, &panel)?;
///     assert!((f - one).abs() <= 2.0 * bound(one));
/// }
/// # Ok::<(), formfactor::Error>(())
/// ```
pub fn point_to_polygon_many(
    receivers: &[Vec3],
    receiver_normals: &[Vec3],
    vertices: &[Vec3],
    out: &mut [f32],
) -> Result<(), LocatedError> {
    let r = evaluate(receivers, receiver_normals, vertices, out);
    if r.is_err() {
        out.fill(0.0);
    }
    r
}

/// The normals of a batch.
#[derive(Clone, Copy)]
enum Normals<'a> {
    /// One unit normal for every receiver, and the caller's.
    Shared(Vec3, Vec3),
    /// One per receiver (the caller's, not normalised).
    Each(&'a [Vec3]),
}

fn evaluate(
    receivers: &[Vec3],
    receiver_normals: &[Vec3],
    vertices: &[Vec3],
    out: &mut [f32],
) -> Result<(), LocatedError> {
    if out.len() != receivers.len() {
        return Err(LocatedError::whole(Error::LengthMismatch, Argument::Out));
    }
    if !(receiver_normals.len() == 1 || receiver_normals.len() == receivers.len()) {
        return Err(LocatedError::whole(
            Error::LengthMismatch,
            Argument::ReceiverNormals,
        ));
    }
    let source = |e| LocatedError::whole(e, Argument::Vertices);
    let scan = Scan::of(vertices).map_err(source)?;
    // The first receiver that point_to_polygon would refuse: one
    // branch-free pass, and a search only when it finds something.
    let shared = match receiver_normals {
        [n] => Some(*n),
        _ => None,
    };
    let any_bad = receivers.iter().fold(0, |b, &p| b | non_finite(p))
        | receiver_normals
            .iter()
            .fold(0, |b, &n| b | non_finite(n) | zero(n))
        != 0;
    // The source's plane errors come after the first receiver's own.
    let plane = scan.plane::<Libm>(vertices).and_then(|plane| {
        if vertices.iter().all(|&v| plane.holds(v)) {
            Ok(plane)
        } else {
            Err(Error::NonPlanar)
        }
    });
    if any_bad || plane.is_err() {
        for (i, &p) in receivers.iter().enumerate() {
            // The normal's index: its own, or 0 for the shared one.
            let k = if shared.is_some() { 0 } else { i };
            let n = receiver_normals.get(k).copied().unwrap_or(Vec3::ZERO);
            if !p.is_finite() {
                return Err(LocatedError::at(Error::NonFinite, Argument::Receivers, i));
            }
            let normal = |e| LocatedError::at(e, Argument::ReceiverNormals, k);
            if !n.is_finite() {
                return Err(normal(Error::NonFinite));
            }
            if n.max_abs() == 0.0 {
                return Err(normal(Error::ZeroNormal));
            }
            if let Err(e) = plane {
                return Err(source(e));
            }
        }
    }
    let plane = plane.map_err(source)?;
    let normals = match shared {
        Some(n) => match unit::<Libm>(n) {
            Some(u) => Normals::Shared(u, n),
            // Only without receivers (the loop above refuses the rest).
            None => return Ok(()),
        },
        None => Normals::Each(receiver_normals),
    };
    let source = Source {
        vertices,
        normal: plane.normal,
        far: Far::of(vertices),
    };
    let mut batch = Batch {
        source: &source,
        receivers,
        normals,
        queue: Queue::EMPTY,
        crescent: Queue::EMPTY,
    };
    let mut first = 0;
    while first < receivers.len() {
        batch.far_chunk(first, out);
        first = first.saturating_add(LANES);
    }
    batch.flush_crescent(out);
    batch.flush(out);
    Ok(())
}

/// The top bit set where a component of `v` is infinite or NaN (its
/// exponent field all ones: adding one to that field carries into the top
/// bit), integer operations alone, so that a pass over many vectors
/// vectorises.
#[inline(always)]
fn non_finite(v: Vec3) -> u32 {
    let e = |x: f32| (x.to_bits() & 0x7f80_0000).wrapping_add(0x0080_0000);
    (e(v.x) | e(v.y) | e(v.z)) & 0x8000_0000
}

/// The top bit set where every component of `v` is zero (either sign).
#[inline(always)]
fn zero(v: Vec3) -> u32 {
    ((v.x.to_bits() | v.y.to_bits() | v.z.to_bits()) & 0x7fff_ffff).wrapping_sub(1) & 0x8000_0000
}

/// Receiver indices waiting for a chunk of their own, with their frames'
/// scales from the first pass (queued lanes are in front of the source,
/// some of it above their tangent plane, in a normal frame).
#[derive(Clone, Copy)]
struct Queue {
    indices: [usize; LANES],
    scales: [f32; LANES],
    len: usize,
}

impl Queue {
    const EMPTY: Queue = Queue {
        indices: [0; LANES],
        scales: [1.0; LANES],
        len: 0,
    };

    /// Adds `i`, whose frame's scale is `s`; whether the queue is now
    /// full.
    #[inline(always)]
    fn push(&mut self, i: usize, s: f32) -> bool {
        if let (Some(q), Some(t)) = (
            self.indices.get_mut(self.len),
            self.scales.get_mut(self.len),
        ) {
            (*q, *t) = (i, s);
        }
        self.len = self.len.saturating_add(1);
        self.len >= LANES
    }

    /// Empties the queue, returning what it held.
    #[inline(always)]
    fn take(&mut self) -> Queue {
        let q = *self;
        self.len = 0;
        q
    }
}

/// A batch in progress: receivers that the far-field form does not take
/// are queued until they fill a chunk of their own, one queue for the
/// crescent sum (sources across the horizon below 30°) and one for the
/// regrouped sum, so that no kind of lane waits on another's work.
struct Batch<'a> {
    source: &'a Source<'a>,
    receivers: &'a [Vec3],
    normals: Normals<'a>,
    queue: Queue,
    crescent: Queue,
}

/// `out[i] = f` where `i` is in range.
#[inline(always)]
fn set(out: &mut [f32], i: usize, f: f32) {
    if let Some(o) = out.get_mut(i) {
        *o = f;
    }
}

impl Batch<'_> {
    /// The caller's normal of receiver `i`.
    #[inline(always)]
    fn normal(&self, i: usize) -> Vec3 {
        match self.normals {
            Normals::Shared(_, n) => n,
            Normals::Each(ns) => ns.get(i).copied().unwrap_or(Vec3::Z),
        }
    }

    /// Receiver `i` by the scalar function (validated input: it cannot
    /// fail).
    #[cold]
    fn scalar(&self, i: usize) -> f32 {
        let p = self.receivers.get(i).copied().unwrap_or(Vec3::ZERO);
        point_to_polygon(p, self.normal(i), self.source.vertices).unwrap_or(0.0)
    }

    /// Unit normals for lanes of caller normals.
    #[inline(always)]
    fn units(&self, m: V3) -> (V3, Mask) {
        match self.normals {
            Normals::Shared(u, _) => (V3::splat(u), Mask::splat(false)),
            Normals::Each(_) => unit_lanes(m),
        }
    }

    /// The chunk of receivers from `first`: zeros and far-field lanes
    /// written now, so are the scalar path's; the rest queued.
    fn far_chunk(&mut self, first: usize, out: &mut [f32]) {
        let end = first.saturating_add(LANES).min(self.receivers.len());
        let p = load(self.receivers.get(first..end).unwrap_or(&[]));
        let m = match self.normals {
            Normals::Shared(..) => V3::ZERO,
            Normals::Each(ns) => load(ns.get(first..end).unwrap_or(&[])),
        };
        let (n, careful) = self.units(m);
        let (f, done, frame, low_arc, scale) = far_lanes(self.source, p, n);
        let careful = careful.or(frame);
        // Every lane's far-field value or zero, as one fixed-size copy for
        // a full chunk; the lanes that are not done are overwritten below
        // or when their queue is flushed, after this.
        match out.get_mut(first..end).map(<&mut [f32; LANES]>::try_from) {
            Some(Ok(o)) => *o = f.0,
            Some(Err(_)) => {
                for (o, &f) in out
                    .iter_mut()
                    .skip(first)
                    .take(end.saturating_sub(first))
                    .zip(f.0.iter())
                {
                    *o = f;
                }
            }
            None => {}
        }
        if !careful.any() && done.all() {
            // The common case: every lane is done.
            return;
        }
        // The other lanes in order, visited by their bits alone.
        let count = end.saturating_sub(first);
        let mut pending = careful.or(done.not()).bits() & low_bits(count);
        while pending != 0 {
            let i = pending.trailing_zeros() as usize;
            pending &= pending.wrapping_sub(1);
            let index = first.saturating_add(i);
            let s = scale.0.get(i).copied().unwrap_or(1.0);
            if careful.lane(i) {
                set(out, index, self.scalar(index));
            } else if low_arc.lane(i) {
                if self.crescent.push(index, s) {
                    self.flush_crescent(out);
                }
            } else if self.queue.push(index, s) {
                self.flush(out);
            }
        }
    }

    /// The receivers of a queue in lanes (the last repeated to fill):
    /// positions, caller normals and frame scales.
    #[inline(always)]
    fn gather(&self, queue: &Queue) -> Option<(V3, V3, F)> {
        let indices = queue.indices.get(..queue.len).unwrap_or(&[]);
        let &last = indices.last()?;
        let last_s = queue.scales.get(queue.len.wrapping_sub(1)).copied()?;
        let mut p = V3::ZERO;
        let mut m = V3::ZERO;
        let mut s = F::splat(last_s);
        for (lane, (&i, &t)) in indices.iter().zip(queue.scales.iter()).enumerate() {
            let r = self.receivers.get(i).copied().unwrap_or(Vec3::ZERO);
            put(&mut p, lane, r);
            put(&mut m, lane, self.normal(i));
            if let Some(x) = s.0.get_mut(lane) {
                *x = t;
            }
        }
        let r = self.receivers.get(last).copied().unwrap_or(Vec3::ZERO);
        for lane in indices.len()..LANES {
            put(&mut p, lane, r);
            put(&mut m, lane, self.normal(last));
        }
        Some((p, m, s))
    }

    /// The queued receivers by the regrouped sum.
    fn flush(&mut self, out: &mut [f32]) {
        let queue = self.queue.take();
        let indices = queue.indices.get(..queue.len).unwrap_or(&[]);
        let Some((p, m, s)) = self.gather(&queue) else {
            return;
        };
        let (n, careful) = self.units(m);
        let (f, needs) = regrouped_lanes(self.source, p, n, s);
        let careful = careful.or(needs);
        for (lane, (&i, &f)) in indices.iter().zip(f.0.iter()).enumerate() {
            let f = if careful.lane(lane) {
                self.scalar(i)
            } else {
                f
            };
            set(out, i, f);
        }
    }

    /// The queued receivers by the crescent sum; those where it does not
    /// apply go on to the regrouped sum's queue, as the scalar function
    /// goes on to that sum.
    fn flush_crescent(&mut self, out: &mut [f32]) {
        let queue = self.crescent.take();
        let indices = queue.indices.get(..queue.len).unwrap_or(&[]);
        let Some((p, m, s)) = self.gather(&queue) else {
            return;
        };
        let (n, careful) = self.units(m);
        let (f, applies, needs) = crescent_lanes(self.source, p, n, m, s);
        let careful = careful.or(needs);
        for (lane, (&i, &f)) in indices.iter().zip(f.0.iter()).enumerate() {
            if careful.lane(lane) {
                set(out, i, self.scalar(i));
            } else if applies.lane(lane) {
                set(out, i, f);
            } else if self.queue.push(i, s.0.get(lane).copied().unwrap_or(1.0)) {
                self.flush(out);
            }
        }
    }
}

/// The `count` lowest bits set (all of a `u32` from 32).
#[inline(always)]
fn low_bits(count: usize) -> u32 {
    1_u32
        .checked_shl(u32::try_from(count).unwrap_or(u32::MAX))
        .map_or(u32::MAX, |b| b.wrapping_sub(1))
}

/// Sets lane `lane` of `v`.
#[inline(always)]
fn put(v: &mut V3, lane: usize, x: Vec3) {
    if let (Some(a), Some(b), Some(c)) = (
        v.x.0.get_mut(lane),
        v.y.0.get_mut(lane),
        v.z.0.get_mut(lane),
    ) {
        (*a, *b, *c) = (x.x, x.y, x.z);
    }
}

/// A validated source.
struct Source<'a> {
    vertices: &'a [Vec3],
    /// Its unit normal.
    normal: Vec3,
    /// The far-field constants, where the source has them.
    far: Option<Far>,
}

/// Loads up to [`LANES`] vectors into lanes, repeating the last to fill.
#[inline(always)]
fn load(vs: &[Vec3]) -> V3 {
    let mut o = V3::ZERO;
    if let Ok(full) = <&[Vec3; LANES]>::try_from(vs) {
        // A full chunk: a loop of known length.
        for (((x, y), z), v) in
            o.x.0
                .iter_mut()
                .zip(o.y.0.iter_mut())
                .zip(o.z.0.iter_mut())
                .zip(full.iter())
        {
            (*x, *y, *z) = (v.x, v.y, v.z);
        }
        return o;
    }
    let last = vs.last().copied().unwrap_or(Vec3::Z);
    let all = vs.iter().chain(core::iter::repeat(&last));
    for (((x, y), z), v) in
        o.x.0
            .iter_mut()
            .zip(o.y.0.iter_mut())
            .zip(o.z.0.iter_mut())
            .zip(all)
    {
        (*x, *y, *z) = (v.x, v.y, v.z);
    }
    o
}

/// Unit normals per lane, as `scale::unit` computes them; the mask marks
/// lanes whose largest component is subnormal or beyond `2¹²⁶` (left to
/// the scalar path).
#[inline(always)]
fn unit_lanes(v: V3) -> (V3, Mask) {
    let (s, ok) = inverse_pow2(v.max_abs());
    let v = v.scale(s);
    let len = sqrt(v.length_squared());
    (v.div(len), ok.not())
}

/// A vertex of the clipped polygon, as in `point_to_polygon`: its
/// receiver-relative position, length, and `u = r̂ − q̂`.
#[derive(Clone, Copy)]
struct Point {
    r: V3,
    len: F,
    u: V3,
}

/// The fan's anchor: per lane, the highest vertex above the tangent plane.
struct Anchor {
    r: V3,
    len: F,
    dir: V3,
}

/// The smallest squared length in the frame taken by a plain square root;
/// below it the scalar function rescales, and so the lane leaves.
const TINY: f32 = 1.0e-30;

impl Anchor {
    /// The point at receiver-relative `r` and anchor-relative `d`; the mask
    /// marks lanes whose `|r|²` is below [`TINY`].
    #[inline(always)]
    fn vertex(&self, r: V3, d: V3) -> (Point, Mask) {
        let r2 = r.length_squared();
        let len = sqrt(r2);
        let d2 = d.length_squared();
        let near = d2.lt(r2);
        // r̂ − q̂ = [d − q̂ (d · (r_q + r)) / (|r_q| + |r|)] / |r| where the
        // vertex is farther from the receiver than from the anchor, the
        // plain difference of unit vectors elsewhere.
        let k = d.dot(self.r + r) / (self.len + len);
        let num = select3(near, d - self.dir.scale(k), r);
        let u = num.div(len) - select3(near, V3::ZERO, self.dir);
        (Point { r, len, u }, r2.lt(F::splat(TINY)))
    }
}

/// The running sums of one chunk.
struct Sums {
    /// The receivers' unit normals.
    n: V3,
    /// The anchors' unit directions `q̂`.
    q: V3,
    /// `Σ w (θ − sin θ) − n · (uₐ × u_b)`, compensated (as the scalar
    /// path's): a polygon of many vertices has as many terms.
    total: KahanSum<F>,
    /// Lanes that need the scalar path.
    careful: Mask,
}

impl Sums {
    /// The arc of angle `theta` from `a` to `b` about `axis`, weight `w`,
    /// in the lanes of `m`: its segment `w (θ − sin θ)` and its chord's fan
    /// triangle, halved once where longer than 1.5 rad (as the scalar path
    /// does; the halves, at most π/2, are within the series' range).
    #[inline(always)]
    fn arc(&mut self, m: Mask, w: F, axis: V3, theta: F, a: &Point, b: &Point) {
        let n = self.n;
        let long = theta.gt(F::splat(1.5)).and(m);
        let fan = n.dot(a.u.cross(b.u));
        let mut seg = w * theta_minus_sin(theta);
        let mut tri = fan;
        if long.any() {
            let mid = axis.cross(a.r.div(a.len) - b.r.div(b.len));
            let m2 = mid.length_squared();
            self.careful = self.careful.or(long.and(m2.lt(F::splat(TINY))));
            let r = mid.div(sqrt(m2));
            let u = r - self.q;
            let half = theta * 0.5;
            let seg2 = w * theta_minus_sin(half) * 2.0;
            let tri2 = n.dot(a.u.cross(u)) + n.dot(u.cross(b.u));
            seg = select(long, seg2, seg);
            tri = select(long, tri2, tri);
        }
        self.total.add(select(m, seg - tri, F::splat(0.0)));
    }

    /// The horizon edge from `x` to `y` (in the tangent plane, weight ±1
    /// exactly) in the lanes of `m`.
    #[inline(always)]
    fn horizon(&mut self, m: Mask, x: &Point, y: &Point) {
        let n = self.n;
        let s = n.dot(x.r.cross(y.r));
        let neg = s.lt(F::splat(0.0));
        let w = select(neg, F::splat(1.0), F::splat(-1.0));
        let axis = select3(neg, -n, n);
        let theta = atan2(s.abs(), x.r.dot(y.r));
        self.arc(m, w, axis, theta, x, y);
    }
}

/// Where each lane's edge from `a` along `e` crosses its tangent plane (the
/// scalar path's `crossing`, lane by lane): receiver- and anchor-relative.
#[inline(always)]
fn crossing(q: &Anchor, n: V3, da: V3, e: V3, c: V3, ha: F, hb: F) -> (V3, V3) {
    let zero = F::splat(0.0);
    let ne = n.dot(e);
    let proper = select_mask(ha.ge(zero), ne.lt(zero), ne.gt(zero));
    let t = ha / select(proper, -ne, ha - hb);
    let t = select(proper, t.map(|t| t.clamp(0.0, 1.0)), t);
    let d = da + e.scale(t);
    let r = n.cross(c).div(ne);
    let d2 = d.length_squared();
    let qlen2 = q.len * q.len;
    let formula = proper
        .and(r.length_squared().lt(d2))
        .and(c.length_squared().le(ne * ne * (qlen2 + d2)));
    (select3(formula, r, q.r + d), select3(formula, r - q.r, d))
}

/// `if m { a } else { b }` for masks.
#[inline(always)]
fn select_mask(m: Mask, a: Mask, b: Mask) -> Mask {
    a.and(m).or(b.and_not(m))
}

/// What the first pass over the vertices finds for each lane, as the
/// scalar path's survey does (the same frame and arithmetic, so the same
/// zero decisions).
struct Survey {
    /// The frame's scale `2^post`, and whether it is a normal power of two.
    s: F,
    frame_ok: Mask,
    /// The receiver is in front of the source and some of the source above
    /// the tangent plane.
    lit: Mask,
    /// The lowest height above the tangent plane.
    low: F,
}

#[inline(never)]
fn survey(source: &Source, p: V3, n: V3) -> Survey {
    let vs = source.vertices;
    let zero = F::splat(0.0);
    // The frame: (v − p) · 2^post with the largest component of the
    // farthest vertex in [1, 2), as ReceiverFrame::with_reach.
    let mut reach = zero;
    for &v in vs {
        reach = reach.max(p.to(v).max_abs());
    }
    let (s, frame_ok) = inverse_pow2(reach);
    // The side of the source, and the highest vertex (the first if tied).
    let mut side = zero;
    let mut top = F::splat(f32::NEG_INFINITY);
    let mut low = F::splat(f32::INFINITY);
    for &v in vs {
        let r = p.to(v).scale(s);
        side = side + r.dot_splat(source.normal);
        let h = n.dot(r);
        top = top.max(h);
        low = select(h.lt(low), h, low);
    }
    Survey {
        s,
        frame_ok,
        lit: side.lt(zero).and(top.gt(zero)),
        low,
    }
}

/// The far-field and zero lanes of a chunk: their form factors, which
/// lanes they are, and the lanes whose frame needs the scalar path.
#[inline(never)]
fn far_lanes(source: &Source, p: V3, n: V3) -> (F, Mask, Mask, Mask, F) {
    let zero = F::splat(0.0);
    let sv = survey(source, p, n);
    let careful = sv.frame_ok.not();
    let lit = sv.lit.and(sv.frame_ok);
    // Sources wholly above the tangent plane and small against their
    // distance take the far-field form; the rest the regrouped sum.
    let (far, f_far) = match &source.far {
        Some(far) if lit.and(sv.low.gt(zero)).any() => {
            let (ok, f) = far_field(far, p, n);
            (ok.and(lit).and(sv.low.gt(zero)), f)
        }
        _ => (Mask::splat(false), zero),
    };
    let done = lit.not().or(far);
    let low_arc = crescent_candidates(source, p, n, &sv).and(lit);
    (select(far, f_far, zero), done, careful, low_arc, sv.s)
}

/// The lanes whose source crosses the tangent plane with its highest
/// vertex (the first if tied) at most 30° above it, `4 h² ≤ |r|²`: the
/// scalar function's test for the crescent sum, on the same heights.
#[inline(always)]
fn crescent_candidates(source: &Source, p: V3, n: V3, sv: &Survey) -> Mask {
    let zero = F::splat(0.0);
    let across = sv.low.lt(zero);
    if !across.any() {
        return Mask::splat(false);
    }
    let mut top = F::splat(f32::NEG_INFINITY);
    let mut top_l2 = zero;
    for &v in source.vertices {
        let r = p.to(v).scale(sv.s);
        let h = n.dot(r);
        let higher = h.gt(top);
        top = select(higher, h, top);
        top_l2 = select(higher, r.length_squared(), top_l2);
    }
    across.and((top * top * 4.0).le(top_l2))
}

/// The regrouped sum of a chunk of queued lanes (in front of the source,
/// some of it above their tangent planes, in frames of scale `s` that the
/// first pass found), and the lanes that need the scalar path.
#[inline(never)]
fn regrouped_lanes(source: &Source, p: V3, n: V3, s: F) -> (F, Mask) {
    regrouped(source, p, n, s, Mask::splat(true))
}

/// The crescent sum of a chunk of queued lanes whose sources cross the
/// horizon with their highest vertex below 30° (`4 h² ≤ |r|²` at the
/// highest vertex; found by the first pass, as the frames' scales `s`), as
/// the scalar function takes it: its form factors, the lanes where it
/// applies, and the lanes that need the scalar path. The others take the
/// regrouped sum, as there.
#[inline(never)]
fn crescent_lanes(source: &Source, p: V3, n: V3, m: V3, s: F) -> (F, Mask, Mask) {
    let lanes = Mask::splat(true);
    let (f, applies, tiny) = crescent(source, p, n, m, s, lanes);
    (f, applies, tiny)
}

/// Gauss–Legendre nodes and weights on `[0, 1]`, six points (the scalar
/// crescent sum's rule).
const NODES: [(f32, f32); 6] = crate::crescent::NODES;

/// The crescent sum `2π F = Σ ∫ ẑ² dφ` of `crescent.rs` in the lanes of
/// `m_lanes`, step by step as the scalar one (edges taken from vertex 0
/// rather than from the highest vertex: the same terms summed in another
/// order). Returns `F`, the lanes where it applies (every arc within its
/// range, `Σ D > 0` and `Σ |D| ≤ 4 Σ D`), and the lanes where a length is
/// so small that the scalar path rescales it (left to the scalar path).
#[inline(never)]
fn crescent(source: &Source, p: V3, n: V3, m: V3, s: F, lanes: Mask) -> (F, Mask, Mask) {
    let zero = F::splat(0.0);
    let vs = source.vertices;
    let Some(&first) = vs.first() else {
        return (zero, Mask::splat(false), lanes);
    };
    // The caller's normal scaled exactly by a power of two, and its length:
    // heights from an accurate dot product with it.
    let (k, _) = inverse_pow2(m.max_abs());
    let ms = m.scale(k);
    let ml = sqrt(ms.length_squared());
    let rel = |v: Vec3| p.to(v).scale(s);
    let height = |r: V3| dot_accurate(ms, r) / ml;
    let mut ra = rel(first);
    let mut ha = height(ra);
    let mut a = first;
    let (mut sum, mut mass) = (KahanSum::new(zero), zero);
    let mut fail = Mask::splat(false);
    let mut tiny = Mask::splat(false);
    let next = vs.iter().skip(1).chain(core::iter::once(&first));
    for &b in next {
        let rb = rel(b);
        let hb = height(rb);
        let a_in = ha.ge(zero);
        let b_in = hb.ge(zero);
        let active = a_in.or(b_in).and(lanes);
        if active.any() {
            let e = V3::splat(b - a).scale(s);
            // Each crossing from the kept end.
            let leaves = a_in.and_not(b_in);
            let enters = b_in.and_not(a_in);
            let out_part = e.scale(ha / (ha - hb));
            let in_part = e.scale(hb / (hb - ha));
            let r1 = select3(enters, rb - in_part, ra);
            let e1 = select3(leaves, out_part, select3(enters, in_part, e));
            let h1 = select(enters, zero, ha);
            let h2 = select(leaves, zero, hb);
            let (d, ok, small) = arc(n, r1, h1, e1, h2);
            fail = fail.or(ok.not().and(active));
            tiny = tiny.or(small.and(active));
            let d = select(active, d, zero);
            sum.add(d);
            mass = mass + d.abs();
        }
        (a, ra, ha) = (b, rb, hb);
    }
    let sum = sum.value();
    let applies = sum
        .gt(zero)
        .and(mass.le(sum * MASS_RATIO))
        .and_not(fail)
        .and(lanes);
    let f = (sum * (0.5 / PI)).map(unit_interval);
    (select(applies, f, zero), applies, tiny)
}

/// The crescent sum's largest `Σ |D| / Σ D` (as `crescent.rs`).
const MASS_RATIO: f32 = crate::crescent::MASS_RATIO;
/// The crescent sum's largest sine of elevation along an arc (30°).
const MAX_ELEVATION: f32 = crate::crescent::MAX_ELEVATION;

/// One arc's `D = ∫ ẑ² dφ` from `r1` along `e` (heights `h1`, `h2`), lane
/// by lane as `crescent::arc`: the value, the lanes where it applies, and
/// the lanes with a length squared below [`TINY`].
#[inline(always)]
fn arc(n: V3, r1: V3, h1: F, e: V3, h2: F) -> (F, Mask, Mask) {
    let zero = F::splat(0.0);
    let flat = h1.eq_zero().and(h2.eq_zero());
    let c = r1.cross(e);
    let k2 = c.length_squared();
    let k = sqrt(k2);
    let p = n.dot(c);
    let dh = h2 - h1;
    let r2 = r1 + e;
    let (l1s, l2s) = (r1.length_squared(), r2.length_squared());
    let small = k2
        .lt(F::splat(TINY))
        .or(l1s.lt(F::splat(TINY)))
        .or(l2s.lt(F::splat(TINY)))
        .and_not(flat);
    let (l1, l2) = (sqrt(l1s), sqrt(l2s));
    let rising = (dh * l1 * l1).gt(h1 * r1.dot(e));
    let falling = (dh * l2 * l2).lt(h2 * r2.dot(e));
    let peak = sqrt((r1.scale(dh) - e.scale(h1)).length_squared()) / k;
    let top = select(rising.and(falling), peak, (h1 / l1).max(h2 / l2));
    let reach = e.length_squared() * 0.9 / k;
    let pieces = select(
        reach.le(F::splat(1.0)),
        F::splat(1.0),
        select(
            reach.le(F::splat(2.0)),
            F::splat(2.0),
            select(reach.le(F::splat(3.0)), F::splat(3.0), F::splat(4.0)),
        ),
    );
    let ok = k
        .gt(zero)
        .and(top.le(F::splat(MAX_ELEVATION)))
        .and(reach.le(F::splat(4.0)));
    let step = F::splat(1.0) / pieces;
    let mut integral = zero;
    for piece in 0..4_u8 {
        let pf = f32::from(piece);
        let on = F::splat(pf).lt(pieces).and(ok);
        if !on.any() {
            break;
        }
        let t0 = step * pf;
        let mut part = zero;
        for &(x, w) in &NODES {
            let t = t0 + step * x;
            let r = r1 + e.scale(t);
            let h = h1 + dh * t;
            let rr = r.length_squared();
            let hh = h * h;
            part = part + (hh / (rr * (rr - hh))) * w;
        }
        integral = integral + select(on, part, zero);
    }
    let d = p * integral * step;
    let finite = d.map(|x| if x.is_finite() { 0.0 } else { 1.0 }).eq_zero();
    (select(flat, zero, d), flat.or(ok.and(finite)), small)
}

/// The regrouped sum with the clip, for the lanes of `lit`.
#[inline(always)]
fn regrouped(source: &Source, p: V3, n: V3, s: F, lit: Mask) -> (F, Mask) {
    let vs = source.vertices;
    let zero = F::splat(0.0);
    let Some(&first) = vs.first() else {
        return (zero, Mask::splat(true));
    };
    let rel = |v: Vec3| p.to(v).scale(s);
    let mut careful = Mask::splat(false);
    // The fan's anchor: the highest vertex (the first if tied).
    let mut top = F::splat(f32::NEG_INFINITY);
    let mut anchor = V3::splat(first);
    for &v in vs {
        let h = n.dot(rel(v));
        let higher = h.gt(top);
        top = select(higher, h, top);
        anchor = select3(higher, V3::splat(v), anchor);
    }
    let qr = rel_of(&anchor, p, s);
    let ql2 = qr.length_squared();
    careful = careful.or(ql2.lt(F::splat(TINY)).and(lit));
    let qlen = sqrt(ql2);
    let q = Anchor {
        r: qr,
        len: qlen,
        dir: qr.div(qlen),
    };
    let anchor_rel = |v: Vec3| anchor.to(v).scale(s);

    let mut sums = Sums {
        n,
        q: q.dir,
        total: KahanSum::new(zero),
        careful,
    };
    // Stream the clip round the polygon from vertex 0; an exit pairs with
    // the next entry, and an entry before any exit with the last exit.
    let mut ra = rel(first);
    let mut ha = n.dot(ra);
    let mut da = anchor_rel(first);
    let (mut pa, tiny) = q.vertex(ra, da);
    sums.careful = sums.careful.or(tiny.and(ha.ge(zero)).and(lit));
    let mut exit = pa;
    let mut has_exit = Mask::splat(false);
    let mut entry = pa;
    let mut has_entry = Mask::splat(false);
    let mut a = first;
    let next = vs.iter().skip(1).chain(core::iter::once(&first));
    for &b in next {
        let rb = rel(b);
        let hb = n.dot(rb);
        let db = anchor_rel(b);
        let (pb, tiny_b) = q.vertex(rb, db);
        let a_in = ha.ge(zero);
        let b_in = hb.ge(zero);
        let active = a_in.or(b_in).and(lit);
        if active.any() {
            sums.careful = sums.careful.or(tiny_b.and(b_in).and(lit));
            let e = V3::splat(b - a).scale(s);
            let c = ra.cross(e);
            let c2 = c.length_squared();
            // The scalar path's compensated moment and rescaled length.
            let ill = (c2 * 4096.0)
                .lt(ra.length_squared() * e.length_squared())
                .or(c2.lt(F::splat(TINY)));
            sums.careful = sums.careful.or(ill.and(active));
            let cl = sqrt(c2);
            let w = -(n.dot(c) / cl);
            let leaves = a_in.and_not(b_in).and(lit);
            let enters = b_in.and_not(a_in).and(lit);
            let (mut start, mut end) = (pa, pb);
            let (mut sarc, mut darc) = (cl, ra.dot(rb));
            if leaves.or(enters).any() {
                let (rx, dx) = crossing(&q, n, da, e, c, ha, hb);
                let (px, tiny_x) = q.vertex(rx, dx);
                let crossed = leaves.or(enters);
                sums.careful = sums.careful.or(tiny_x.and(crossed));
                // Leaving: the arc a → x; entering: y → b.
                let cross_l = ra.cross(rx);
                let cross_e = rx.cross(rb);
                let sub = select3(leaves, cross_l, cross_e);
                let sub2 = sub.length_squared();
                sums.careful = sums.careful.or(sub2.lt(F::splat(TINY)).and(crossed));
                sarc = select(crossed, sqrt(sub2), sarc);
                darc = select(leaves, ra.dot(rx), select(enters, rx.dot(rb), darc));
                end = select_point(leaves, &px, &end);
                start = select_point(enters, &px, &start);
                // The horizon edge from the pending exit to this entry, or
                // the entry kept for the last exit.
                let close = enters.and(has_exit);
                if close.any() {
                    sums.horizon(close, &exit, &px);
                }
                let keep = enters.and_not(has_exit).and_not(has_entry);
                entry = select_point(keep, &px, &entry);
                has_entry = has_entry.or(keep);
                has_exit = has_exit.and_not(enters);
                exit = select_point(leaves, &px, &exit);
                has_exit = has_exit.or(leaves);
            }
            let theta = atan2(sarc, darc);
            sums.arc(active, w, c, theta, &start, &end);
        }
        (a, ra, ha, da, pa) = (b, rb, hb, db, pb);
    }
    let close = has_exit.and(has_entry);
    if close.any() {
        sums.horizon(close, &exit, &entry);
    }
    let total = sums.total.value();
    let f = (total * (0.5 / PI)).map(unit_interval);
    // No NaN ever leaves: a non-finite sum (not expected on the lanes'
    // domain) goes to the scalar path.
    let bad = total
        .map(|t| if t.is_finite() { 0.0 } else { 1.0 })
        .gt(zero);
    let careful = sums.careful.or(bad.and(lit));
    (select(lit, f, zero), careful)
}

/// `(v − p) · s` for per-lane `v`.
#[inline(always)]
fn rel_of(v: &V3, p: V3, s: F) -> V3 {
    (*v - p).scale(s)
}

/// `if m { a } else { b }` for points.
#[inline(always)]
fn select_point(m: Mask, a: &Point, b: &Point) -> Point {
    Point {
        r: select3(m, a.r, b.r),
        len: select(m, a.len, b.len),
        u: select3(m, a.u, b.u),
    }
}

/// The most vertices for which the far-field constants are kept (larger
/// sources take the regrouped sum): 16, or 8 on 32-bit ARM, where the
/// constants' 40 bytes per vertex are on a small stack.
#[cfg(not(target_arch = "arm"))]
const FAR_VERTICES: usize = 16;
/// See the other definition.
#[cfg(target_arch = "arm")]
const FAR_VERTICES: usize = 8;

/// One edge's constants for the far-field form, in the source's scale:
/// the edge vector `eᵢ`, `qᵢ × qᵢ₊₁`, `qᵢ + qᵢ₊₁` and `qᵢ · qᵢ₊₁`.
#[derive(Clone, Copy, Default)]
struct FarEdge {
    e: Vec3,
    k: Vec3,
    sum: Vec3,
    dot: f32,
}

/// The source's constants for the far-field form: its centroid `o`, the
/// power of two `t` that brings its largest offset `vᵢ − o` into `[1, 2)`,
/// and its doubled vector area in that scale.
pub(crate) struct Far {
    o: Vec3,
    t: f32,
    /// `9 · max |(vᵢ − o) t|²`: a lane is far when `|(o − p) t|²` is at
    /// least this (every vertex within a third of the distance).
    near_limit: f32,
    /// `Σ qᵢ × qᵢ₊₁`, `qᵢ = (vᵢ − o) t`.
    area2: Vec3,
    edges: [FarEdge; FAR_VERTICES],
    count: usize,
}

/// `φ(u)/u = (atan(√u)/√u − 1)/u` as a polynomial in `u` on `[0, 0.66]`
/// (Chebyshev interpolation at 8 nodes; error below 0.06 · 2⁻²⁴ in
/// `1 + φ`).
const FAR_TAIL: [f32; 8] = [
    -0.333_333_3,
    0.199_998_42,
    -0.142_805_74,
    0.110_459_36,
    -0.086_721_95,
    0.061_535_127,
    -0.032_067_537,
    0.008_426_81,
];

/// The largest cancellation `(|n · A₂| + Σ |(n · cᵢ) ddᵢ / dᵢ|) / |n · A₂ −
/// Σ (n · cᵢ) ddᵢ / dᵢ|` taken by the far-field form: at 16 the tiny-far
/// family's p99.9 is 25 ulp through the batch (37 at 32), and no receiver
/// of the throughput benchmark's map leaves.
const CANCEL: f32 = 16.0;

/// The largest `|(o − p) t|²` taken by the far-field form (`2⁹⁶`): its
/// products, of order `|r₀|⁴ |q|²`, stay finite.
const FAR_LIMIT: f32 = 7.922_816_3e28;

impl Far {
    /// The far-field constants of validated vertices; `None` where the
    /// offsets from the centroid are zero, subnormal or beyond `2¹²⁶`.
    pub(crate) fn of(vertices: &[Vec3]) -> Option<Far> {
        let k = vertices.len() as f32;
        let sum = vertices
            .iter()
            .fold(Vec3::ZERO, |a, &v| a + v * (1.0 / 1024.0));
        let o = sum * (1024.0 / k);
        if !o.is_finite() {
            return None;
        }
        let big = vertices
            .iter()
            .fold(0.0_f32, |m, &v| m.max((v - o).max_abs()));
        let (t, ok) = inverse_pow2(F::splat(big));
        let t = *t.0.first()?;
        if !ok.any() || !big.is_finite() {
            return None;
        }
        if vertices.len() > FAR_VERTICES {
            return None;
        }
        let q = |v: Vec3| (v - o) * t;
        let (&last, _) = vertices.split_last()?;
        let (mut a, mut qa) = (last, q(last));
        let (mut area2, mut m2) = (Vec3::ZERO, 0.0_f32);
        let mut edges = [FarEdge::default(); FAR_VERTICES];
        for (&b, edge) in vertices.iter().zip(edges.iter_mut()) {
            let qb = q(b);
            *edge = FarEdge {
                e: (b - a) * t,
                k: qa.cross(qb),
                sum: qa + qb,
                dot: qa.dot(qb),
            };
            area2 += edge.k;
            m2 = m2.max(qb.length_squared());
            (a, qa) = (b, qb);
        }
        Some(Far {
            o,
            t,
            near_limit: 9.0 * m2,
            area2,
            edges,
            count: vertices.len(),
        })
    }
}

/// The far-field form of Lambert's sum for sources small against their
/// distance, with `rᵢ = r₀ + qᵢ` about the centroid:
///
/// ```text
/// cᵢ = r₀ × eᵢ + qᵢ × qᵢ₊₁,   dᵢ = D + ddᵢ,   D = |r₀|²,
/// ddᵢ = r₀ · (qᵢ + qᵢ₊₁) + qᵢ · qᵢ₊₁,   uᵢ = |cᵢ|² / dᵢ²,
/// −2π F = [n · Σ qᵢ × qᵢ₊₁ − Σ (n · cᵢ) ddᵢ / dᵢ] / D + Σ φ(uᵢ) (n · cᵢ) / dᵢ,
/// φ(u) = atan(√u)/√u − 1
/// ```
///
/// exact algebra (`θᵢ/|cᵢ| = (1 + φ(uᵢ))/dᵢ` and `Σ r₀ × eᵢ = 0`) that
/// drops the large cancelling terms: each remaining term is accurate
/// relative to the result. Valid with every vertex within a third of the
/// distance (then `uᵢ ≤ 0.65` and `dᵢ > 0`); the mask marks those lanes.
#[inline(never)]
fn far_field(far: &Far, p: V3, n: V3) -> (Mask, F) {
    let zero = F::splat(0.0);
    let t = far.t;
    let r0 = p.to(far.o).scale(F::splat(t));
    let d0 = r0.length_squared();
    let ok = d0
        .ge(F::splat(far.near_limit))
        .and(d0.le(F::splat(FAR_LIMIT)));
    let (mut moments, mut bends, mut mass) = (zero, zero, zero);
    for edge in far.edges.iter().take(far.count) {
        let c = r0.cross(V3::splat(edge.e)) + V3::splat(edge.k);
        let nc = n.dot(c);
        let dd = r0.dot_splat(edge.sum) + edge.dot;
        let inv = F::splat(1.0) / (d0 + dd);
        let u = c.length_squared() * inv * inv;
        let mut poly = zero;
        for &coef in FAR_TAIL.iter().rev() {
            poly = poly * u + coef;
        }
        let nci = nc * inv;
        let moment = nci * dd;
        moments = moments + moment;
        mass = mass + moment.abs();
        bends = bends + u * poly * nci;
    }
    let na = n.dot_splat(far.area2);
    let first = na - moments;
    // The two parts of the first term cancel where the source is seen
    // obliquely; beyond CANCEL their rounding would show, and the
    // regrouped sum takes the lane.
    let ok = ok.and((na.abs() + mass).le(first.abs() * CANCEL));
    let total = first / d0 + bends;
    let f = (total * (-0.5 / PI)).map(unit_interval);
    let finite = total
        .map(|x| if x.is_finite() { 1.0 } else { 0.0 })
        .gt(zero);
    (ok.and(finite), f)
}
