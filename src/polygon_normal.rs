//! The checked way into the polygon functions: a polygon's front normal,
//! after every check the form factors make and one they do not (that the
//! polygon is simple).

use crate::error::Error;
use crate::math::Libm;
use crate::plane;
use crate::scale::{exponent_of, mul_pow2, normal_pow2};
use crate::simplicity_sweep::{Sweep, WORDS_PER_VERTEX, sweep};
use crate::vec3::Vec3;

/// The unit normal of a polygon's front (its emitting side), after checking
/// that the polygon is one the crate's polygon functions accept and that
/// it is simple.
///
/// ```text
/// m = A / |A|,   A = ½ Σᵢ vᵢ × vᵢ₊₁   (right-hand rule over the vertex order)
/// ```
///
/// The front is the side from which the vertices run counter-clockwise;
/// `m` points out of it. A receiver at `p` sees the front, and can get a
/// non-zero [`point_to_polygon`](crate::point_to_polygon), only when
/// `m · (p − v₀) > 0`: a result of exactly `0.0` with the receiver in
/// front of where the source should emit usually means the vertices are
/// listed the other way round (see "My result is zero" in the crate
/// docs).
///
/// # Errors
///
/// In this order: the errors of [`point_to_polygon`](crate::point_to_polygon)
/// for the vertices ([`Error::TooFewVertices`], [`Error::NonFinite`],
/// [`Error::ZeroArea`], [`Error::NonPlanar`]); then
/// [`Error::SelfIntersecting`] when two edges that are not neighbours
/// cross or touch, or two neighbours fold back onto each other, as seen
/// in the polygon's plane (projected along its normal's largest
/// component). Contacts within the rounding of the `f32` orientation
/// tests count as touching.
///
/// # Cost
///
/// The validation is linear in the vertex count `n`. The simplicity test
/// groups the edges into runs of 8, 16, 32, … consecutive edges and
/// compares two runs edge by edge only where their vertices' extents
/// overlap along `x`, `y`, and both runs' chords and chord normals; each
/// pair of edges is tested at most once, by the same orientation tests as
/// every pair would be. Exactly, in the worst case: `n` fold tests, at
/// most `n (n − 3) / 2` tests of a pair of edges (four orientation tests
/// each), and fewer than `n²` vertex projections (onto six axes each) for
/// the extents of the pairs of runs compared (at most `(n / 8 2ʲ)²` pairs
/// of runs of `8 · 2ʲ` edges, each projecting its `16 · 2ʲ + 2` vertices,
/// and as many of mixed levels): `Θ(n²)`, reached where every run lies
/// beside every other. Where stretches of consecutive edges are thin or
/// compact (tessellated curves, stars, gears, CAD outlines) each run
/// overlaps a bounded number of others at every level, and the cost
/// grows as `n log n`; where stretches lie beside many others it grows
/// with their number (a spiral strip of `t` turns: about `t n`). No
/// allocation: a fixed stack of 48 pairs of runs (768 bytes on 32-bit
/// targets). For a bound of `O(n log n)` on every shape, pass scratch
/// memory to [`polygon_normal_in`] (20 bytes a vertex). Measured on 10⁵
/// vertices (`cargo test --release --test simplicity -- --nocapture`, a
/// shared 2-core x86-64 host; `docs/many_vertices.md` has the table): a
/// regular polygon, a 100-spike star with subdivided sides, a gear of 2000
/// teeth and a zigzag star of 50 000 spikes each 0.04–0.16 s; spiral
/// strips of 20, 100 and 500 turns 0.38–0.46 s, 2.0–2.6 s and 10.5–13.6 s
/// (the sweep of [`polygon_normal_in`]: 0.24–0.35, 0.30–0.41,
/// 0.35–0.48 s); testing every pair took 34 s on the regular polygon, 139 s
/// on the same loaded host.
///
/// The form factors do not run this check on every call: with the
/// validation it repeats it costs 1.22 of a
/// [`point_to_polygon`](crate::point_to_polygon) call on a quad (2006
/// x86-64 instructions) and 1.15 on the report's generic mix of 3–8
/// vertices, as `examples/accuracy/scripts/bench.sh` measures. Validate a
/// polygon once, where it is built.
///
/// # Example
///
/// ```
/// use formfactor::{polygon_normal, Error, Vec3};
/// // A ceiling panel listed counter-clockwise in plan view faces up.
/// let panel = [
///     Vec3::new(0.0, 0.0, 2.0),
///     Vec3::new(1.0, 0.0, 2.0),
///     Vec3::new(1.0, 1.0, 2.0),
///     Vec3::new(0.0, 1.0, 2.0),
/// ];
/// assert_eq!(polygon_normal(&panel)?, Vec3::Z);
/// // A bow-tie is refused (its two loops of unequal area).
/// let bow_tie = [
///     Vec3::new(0.0, 0.0, 2.0),
///     Vec3::new(1.0, 1.0, 2.0),
///     Vec3::new(1.0, 0.0, 2.0),
///     Vec3::new(0.0, 1.5, 2.0),
/// ];
/// assert_eq!(polygon_normal(&bow_tie), Err(Error::SelfIntersecting));
/// # Ok::<(), Error>(())
/// ```
pub fn polygon_normal(vertices: &[Vec3]) -> Result<Vec3, Error> {
    let m = plane::polygon_normal::<Libm>(vertices)?;
    if is_simple(vertices, m) {
        Ok(m)
    } else {
        Err(Error::SelfIntersecting)
    }
}

/// [`polygon_normal`] with its simplicity test as a plane sweep in
/// caller memory: `O(n log n)` in the worst case, where
/// [`polygon_normal`]'s grows with the stretches of edges that lie side
/// by side (a spiral strip of `t` turns: about `t n`), up to `n²`.
///
/// `scratch` holds [`POLYGON_NORMAL_WORDS`] `u32` words per vertex (5 `n`,
/// 20 bytes a vertex: 2 MB for 10⁵ vertices); its contents on entry do not
/// matter and on return are unspecified.
///
/// # Errors
///
/// Those of [`polygon_normal`], in its order, then
/// [`Error::LengthMismatch`] when `scratch` is shorter than
/// [`POLYGON_NORMAL_WORDS`]` · vertices.len()` (checked after the vertices,
/// so an invalid polygon reports its own error first), then
/// [`Error::SelfIntersecting`]. The sweep tests a pair of edges by the
/// very call [`polygon_normal`] makes for it, so a polygon it refuses,
/// [`polygon_normal`] refuses too. It accepts a polygon by itself only
/// where every order and every "not meeting" it relied on was decided
/// outside the rounding of the `f32` orientation tests, where those are
/// exact: then no two edges that are not neighbours share a point in the
/// exact geometry of the (projected) `f32` coordinates. Where one was
/// within rounding it hands the decision to [`polygon_normal`]'s test.
/// So the two differ only where [`polygon_normal`] refuses a polygon that
/// is exactly simple for a contact within rounding (a vertex within about
/// `1e-7` of the coordinates of another edge, not on it) that the sweep
/// never examines: the `simplicity` fuzz target checks this against an
/// exact integer test (its grid polygons moved by a few ulp), and every
/// polygon of `tests/simplicity.rs` (200 000 random polygons on small
/// integer grids, 20 000 perturbed stars, 3 000 polygons with contacts and
/// near-contacts moved by a few ulp at every start vertex, scales from
/// `1e-30` to `3e38`) gets the same result from both.
///
/// # Cost
///
/// The validation is linear in the vertex count `n`. The sweep sorts the
/// `2 n` endpoints (heapsort in place, `O(n log n)` in the worst case)
/// and keeps the edges crossing the sweep line in a balanced (AVL) tree in
/// `scratch`: each of the `2 n` events costs `O(log n)` comparisons of one
/// orientation test (two where an endpoint is on the other edge's line)
/// and at most two tests of a pair of edges, so the worst case is
/// `O(n log n)` for every shape; no allocation, no panic path, recursion
/// at most `1.44 log₂ n + 2` frames deep. The exception is the handover
/// above, at [`polygon_normal`]'s cost. Measured on 10⁵ vertices against
/// [`polygon_normal`] in the same run (`cargo test --release --test
/// simplicity the_sweep -- --nocapture`, a shared 2-core x86-64 host):
/// spiral strips of 20, 100 and 500 turns 0.24–0.32, 0.30–0.39 and
/// 0.35–0.37 s (against 0.38–0.45, 2.0–2.5 and 10.5 s); a regular polygon,
/// a star, a gear and a zigzag star 0.13–0.34 s (against 0.04–0.11 s: the
/// sort and the tree cost more where the runs prune well).
/// `docs/many_vertices.md` has the table.
///
/// # Example
///
/// ```
/// use formfactor::{polygon_normal, polygon_normal_in, Vec3, POLYGON_NORMAL_WORDS};
/// let n = 1000;
/// let circle: Vec<Vec3> = (0..n)
///     .map(|k| {
///         let t = core::f32::consts::TAU * k as f32 / n as f32;
///         Vec3::new(t.cos(), t.sin(), 0.0)
///     })
///     .collect();
/// let mut scratch = vec![0_u32; POLYGON_NORMAL_WORDS * n];
/// assert_eq!(polygon_normal_in(&circle, &mut scratch)?, polygon_normal(&circle)?);
/// # Ok::<(), formfactor::Error>(())
/// ```
pub fn polygon_normal_in(vertices: &[Vec3], scratch: &mut [u32]) -> Result<Vec3, Error> {
    let m = plane::polygon_normal::<Libm>(vertices)?;
    let n = vertices.len();
    if n.checked_mul(POLYGON_NORMAL_WORDS)
        .is_none_or(|words| scratch.len() < words)
    {
        return Err(Error::LengthMismatch);
    }
    let outline = Outline::new(vertices, m);
    let simple = match sweep(&outline, n, scratch) {
        Sweep::Simple => true,
        Sweep::Meets => false,
        Sweep::Undecided => is_simple(vertices, m),
    };
    if simple {
        Ok(m)
    } else {
        Err(Error::SelfIntersecting)
    }
}

/// The `u32` words of scratch per vertex that [`polygon_normal_in`] needs:
/// 5 (two endpoint events and a tree node of three words per edge).
pub const POLYGON_NORMAL_WORDS: usize = WORDS_PER_VERTEX;

/// Whether no two edges meet except neighbours at their shared vertex,
/// in the plane coordinates that drop `m`'s largest component.
///
/// The same pairs are decided as by testing every pair of edges, by the
/// same [`segments_meet`], but only where they can meet: the edges are
/// grouped into runs of consecutive edges (a binary hierarchy of runs of
/// [`LEAF`], 2 [`LEAF`], 4 [`LEAF`], … edges, implicit in the indices, no
/// storage), and two runs whose vertices' extents are apart
/// ([`Outline::apart`]) are skipped whole. A pair that `segments_meet`
/// finds meeting (crossing, or touching within rounding) has overlapping
/// extents, and so has every pair of runs holding it: nothing is missed.
/// Each pair of sibling runs is visited depth first, the larger split,
/// with a fixed stack.
fn is_simple(vertices: &[Vec3], m: Vec3) -> bool {
    let outline = Outline::new(vertices, m);
    let n = vertices.len();
    let (mut a, mut b) = (outline.point(0), outline.point(1));
    for i in 0..n {
        let c = outline.point(i + 2);
        // The next edge may only share the vertex b, not fold back.
        if orientation(a, b, c) == 0 && folds_back(a, b, c) {
            return false;
        }
        (a, b) = (b, c);
    }
    // Within each leaf run, then between the two halves of every larger
    // run, level by level.
    let mut level = 0_u32;
    while let Some(size) = LEAF.checked_shl(level) {
        // `size` is never 0 here (the loop ends at one run), but a
        // division by it must not leave a panic path.
        let Some(count) = n
            .checked_add(size.saturating_sub(1))
            .and_then(|m| m.checked_div(size))
        else {
            break;
        };
        for i in 0..count {
            let run = Run { level, index: i };
            let meets = match run.halves() {
                None => outline.meet_within(run.edges(n)),
                Some((left, right)) => !right.is_empty(n) && outline.runs_meet(left, right),
            };
            if meets {
                return false;
            }
        }
        if count <= 1 {
            break;
        }
        level += 1;
    }
    true
}

/// The edges in the smallest runs of [`is_simple`]'s hierarchy, tested
/// pair by pair: 8.
const LEAF: usize = 8;

/// The most pairs of runs waiting in [`Outline::runs_meet`]'s stack. Each
/// split adds one; a chain of splits is at most as long as the two runs'
/// levels together, 46 for up to `8 · 2²³` (6.7e7) edges. Past that the
/// pair that does not fit is tested edge by edge (the same result, more
/// work).
const STACK: usize = 48;

/// A run of consecutive edges: `LEAF · 2^level` of them from edge
/// `index · LEAF · 2^level` (fewer at the end of the polygon).
#[derive(Clone, Copy)]
struct Run {
    level: u32,
    index: usize,
}

impl Run {
    /// The edge indices `[start, end)`, within `0..n`.
    fn edges(self, n: usize) -> (usize, usize) {
        let size = LEAF.checked_shl(self.level).unwrap_or(usize::MAX);
        let start = self.index.saturating_mul(size).min(n);
        (start, start.saturating_add(size).min(n))
    }

    fn is_empty(self, n: usize) -> bool {
        let (start, end) = self.edges(n);
        start >= end
    }

    /// Its two halves, or `None` for a leaf.
    fn halves(self) -> Option<(Run, Run)> {
        let level = self.level.checked_sub(1)?;
        let index = self.index.saturating_mul(2);
        Some((
            Run { level, index },
            Run {
                level,
                index: index.saturating_add(1),
            },
        ))
    }
}

/// A polygon's vertices projected to the plane of two coordinates, scaled
/// exactly by a power of two where their magnitude calls for it, so that
/// no product of two differences overflows or underflows at any scale of
/// the input.
pub(crate) struct Outline<'a> {
    vertices: &'a [Vec3],
    /// Which coordinate is dropped: 0 (x), 1 (y) or 2 (z).
    drop: u8,
    scale: Scale,
}

/// How [`Outline::point`] scales the coordinates.
#[derive(Clone, Copy)]
enum Scale {
    /// Not at all: the largest coordinate is within `2^±30`, where no
    /// product of two differences that matters overflows or underflows
    /// (so that scaling would round every operation the same way).
    One,
    /// By a normal power of two, bringing the largest coordinate into
    /// `[1, 2)`.
    Factor(f32),
    /// By `2^k` in steps (subnormal coordinates).
    Shift(i32),
}

/// The chords of two runs and their normals: the axes, besides `x` and
/// `y`, along which [`Outline::apart`] looks for a gap.
const AXES: usize = 4;

/// A run's vertices' smallest and largest values along `x`, `y` and the
/// [`AXES`], and their largest coordinate magnitude.
struct Extent {
    lo: [f32; AXES + 2],
    hi: [f32; AXES + 2],
    big: f32,
}

impl Outline<'_> {
    /// Drops the largest component of `m`.
    pub(crate) fn new(vertices: &[Vec3], m: Vec3) -> Outline<'_> {
        let (ax, ay, az) = (m.x.abs(), m.y.abs(), m.z.abs());
        let drop = if az >= ax && az >= ay {
            2
        } else if ax >= ay {
            0
        } else {
            1
        };
        let mut outline = Outline {
            vertices,
            drop,
            scale: Scale::One,
        };
        let big = (0..vertices.len()).fold(0.0_f32, |m, i| {
            let (x, y) = outline.point(i);
            m.max(x.abs()).max(y.abs())
        });
        let k = exponent_of(big).saturating_neg();
        if !(-30..=30).contains(&k) {
            outline.scale = normal_pow2(k).map_or(Scale::Shift(k), Scale::Factor);
        }
        outline
    }

    /// Vertex `i` (for `i < 2n`: `i − n` from `n` on), projected.
    pub(crate) fn point(&self, i: usize) -> (f32, f32) {
        let n = self.vertices.len();
        let i = if i >= n { i - n } else { i };
        let v = self.vertices.get(i).copied().unwrap_or(Vec3::ZERO);
        let (x, y) = match self.drop {
            2 => (v.x, v.y),
            0 => (v.y, v.z),
            _ => (v.z, v.x),
        };
        match self.scale {
            Scale::One => (x, y),
            Scale::Factor(f) => (x * f, y * f),
            Scale::Shift(k) => (mul_pow2(x, k), mul_pow2(y, k)),
        }
    }

    /// Whether edges `i` and `j` (from vertex `i` to `i + 1`) are
    /// neighbours: they share a vertex by construction.
    pub(crate) fn neighbours(&self, i: usize, j: usize) -> bool {
        let n = self.vertices.len();
        let (lo, hi) = if i < j { (i, j) } else { (j, i) };
        hi - lo == 1 || (lo == 0 && hi + 1 == n)
    }

    /// Whether edge `i` (from `p` to `q`) meets an edge of `[b0, b1)`
    /// other than itself and its neighbours.
    #[inline(always)]
    fn edge_meets(
        &self,
        i: usize,
        (p, q): ((f32, f32), (f32, f32)),
        (b0, b1): (usize, usize),
    ) -> bool {
        let mut c = self.point(b0);
        for j in b0..b1 {
            let d = self.point(j + 1);
            if i != j && !self.neighbours(i, j) && segments_meet(p, q, c, d) {
                return true;
            }
            c = d;
        }
        false
    }

    /// Whether two edges of the range `[start, end)` meet (edge `i`
    /// against `i + 2` on: `i + 1` is its neighbour).
    fn meet_within(&self, (start, end): (usize, usize)) -> bool {
        (start..end).any(|i| {
            let edge = (self.point(i), self.point(i + 1));
            self.edge_meets(i, edge, (i + 2, end))
        })
    }

    /// Whether an edge of `a` meets one of `b`, edge by edge.
    fn meet_between(&self, (a0, a1): (usize, usize), b: (usize, usize)) -> bool {
        (a0..a1).any(|i| {
            let edge = (self.point(i), self.point(i + 1));
            self.edge_meets(i, edge, b)
        })
    }

    /// The direction from the first vertex of the edges `[start, end)` to
    /// the last, `(0, 0)` when it is not finite.
    fn chord(&self, (start, end): (usize, usize)) -> (f32, f32) {
        let (a, b) = (self.point(start), self.point(end));
        let d = (b.0 - a.0, b.1 - a.1);
        if d.0.is_finite() && d.1.is_finite() {
            d
        } else {
            (0.0, 0.0)
        }
    }

    /// The extents of the vertices `start ..= end` of the edges
    /// `[start, end)` along the axes `x`, `y` and each of `axes`.
    fn extent(&self, (start, end): (usize, usize), axes: &[(f32, f32); AXES]) -> Extent {
        let mut e = Extent {
            lo: [f32::INFINITY; AXES + 2],
            hi: [f32::NEG_INFINITY; AXES + 2],
            big: 0.0,
        };
        for i in start..=end {
            let (x, y) = self.point(i);
            let along = |d: &(f32, f32)| d.0 * x + d.1 * y;
            let values = [x, y].into_iter().chain(axes.iter().map(along));
            for ((lo, hi), v) in e.lo.iter_mut().zip(e.hi.iter_mut()).zip(values) {
                *lo = lo.min(v);
                *hi = hi.max(v);
            }
            e.big = e.big.max(x.abs()).max(y.abs());
        }
        e
    }

    /// Whether no edge of `[a0, a1)` can meet one of `[b0, b1)`: their
    /// vertices' extents are apart along `x` or `y` (exact comparisons) or
    /// along a run's chord or its normal, by more than the rounding of the
    /// projections and of the orientation tests. Closed segments that
    /// meet, or come within the rounding of the orientation tests, have
    /// extents that overlap (within that allowance) along every axis, so
    /// no pair that [`segments_meet`] would find meeting is skipped.
    fn apart(&self, a: (usize, usize), b: (usize, usize)) -> bool {
        let (ua, ub) = (self.chord(a), self.chord(b));
        let axes = [ua, (-ua.1, ua.0), ub, (-ub.1, ub.0)];
        let (ea, eb) = (self.extent(a, &axes), self.extent(b, &axes));
        let big = ea.big.max(eb.big);
        let slack = |k: usize| -> f32 {
            match k.checked_sub(2).and_then(|j| axes.get(j)) {
                // Each projection is within 2ε |d|₁ big of exact (plus the
                // subnormal floor), and a contact that the orientation
                // tests accept within rounding may leave a vertex up to
                // about 46ε big off the other segment: 64ε |d|₁ big covers
                // both runs' rounding and the contact.
                Some(d) => 64.0 * f32::EPSILON * (d.0.abs() + d.1.abs()) * big + f32::MIN_POSITIVE,
                None => 0.0,
            }
        };
        (0..AXES + 2).any(|k| {
            let m = slack(k);
            let (Some(&alo), Some(&ahi), Some(&blo), Some(&bhi)) =
                (ea.lo.get(k), ea.hi.get(k), eb.lo.get(k), eb.hi.get(k))
            else {
                return false;
            };
            ahi + m < blo || bhi + m < alo
        })
    }

    /// Whether an edge of run `a` meets one of run `b` (disjoint runs):
    /// pairs of runs whose boxes overlap are split, the larger first, down
    /// to leaves tested edge by edge.
    fn runs_meet(&self, a: Run, b: Run) -> bool {
        let n = self.vertices.len();
        let mut stack = [(a, b); STACK];
        let mut waiting = 1_usize;
        while let Some(top) = waiting.checked_sub(1) {
            waiting = top;
            let Some(&(a, b)) = stack.get(top) else {
                break;
            };
            let (ea, eb) = (a.edges(n), b.edges(n));
            if ea.0 >= ea.1 || eb.0 >= eb.1 {
                continue;
            }
            // Runs that share a vertex always overlap: split them at once.
            let touching = ea.1 == eb.0
                || eb.1 == ea.0
                || (ea.0 == 0 && eb.1 == n)
                || (eb.0 == 0 && ea.1 == n);
            if !touching && self.apart(ea, eb) {
                continue;
            }
            // Split the larger run (either, when both are leaves).
            let split = if a.level >= b.level {
                a.halves().map(|(l, r)| ((l, b), (r, b)))
            } else {
                b.halves().map(|(l, r)| ((a, l), (a, r)))
            };
            match split {
                Some((first, second)) if waiting + 2 <= STACK => {
                    if let Some(slot) = stack.get_mut(waiting) {
                        *slot = second;
                    }
                    if let Some(slot) = stack.get_mut(waiting + 1) {
                        *slot = first;
                    }
                    waiting += 2;
                }
                _ => {
                    if self.meet_between(ea, eb) {
                        return true;
                    }
                }
            }
        }
        false
    }
}

/// The sign of the turn `a → b → c`: 1, −1, or 0 when the `f32`
/// determinant is within its rounding bound.
pub(crate) fn orientation(a: (f32, f32), b: (f32, f32), c: (f32, f32)) -> i8 {
    let (ux, uy) = (b.0 - a.0, b.1 - a.1);
    let (vx, vy) = (c.0 - a.0, c.1 - a.1);
    let (p, q) = (ux * vy, uy * vx);
    let det = p - q;
    // The differences and the products are each within ε of exact; the
    // determinant within 4ε (|p| + |q|) (plus the subnormal floor).
    let bound = 4.0 * f32::EPSILON * (p.abs() + q.abs()) + f32::MIN_POSITIVE;
    if det > bound {
        1
    } else if det < -bound {
        -1
    } else {
        0
    }
}

/// For collinear `a, b, c`: whether `c` lies back over the edge `a → b`.
pub(crate) fn folds_back(a: (f32, f32), b: (f32, f32), c: (f32, f32)) -> bool {
    let (ux, uy) = (b.0 - a.0, b.1 - a.1);
    let (wx, wy) = (c.0 - b.0, c.1 - b.1);
    ux * wx + uy * wy < 0.0
}

/// Whether the closed segments `ab` and `cd` meet (cross, touch, or
/// overlap), with touching decided within rounding.
pub(crate) fn segments_meet(a: (f32, f32), b: (f32, f32), c: (f32, f32), d: (f32, f32)) -> bool {
    let (o1, o2) = (orientation(a, b, c), orientation(a, b, d));
    let (o3, o4) = (orientation(c, d, a), orientation(c, d, b));
    if o1 * o2 < 0 && o3 * o4 < 0 {
        return true;
    }
    let within = |p: (f32, f32), q: (f32, f32), r: (f32, f32)| {
        r.0 >= p.0.min(q.0) && r.0 <= p.0.max(q.0) && r.1 >= p.1.min(q.1) && r.1 <= p.1.max(q.1)
    };
    (o1 == 0 && within(a, b, c))
        || (o2 == 0 && within(a, b, d))
        || (o3 == 0 && within(c, d, a))
        || (o4 == 0 && within(c, d, b))
}
