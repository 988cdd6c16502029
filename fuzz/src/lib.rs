//! Shared pieces of the fuzz targets: the `Arbitrary` inputs (raw `f32`
//! bit patterns, so every NaN, infinity, subnormal and `-0.0` reaches the
//! crate), builders that turn some of those bits into inputs that are valid
//! by construction, the error predicates read off the crate's docs, the
//! tolerances, and an encoder that the seed generator uses to write corpus
//! files.
//!
//! Tolerances are stated next to the checks that use them; `EPS` is
//! `f32::EPSILON` (2⁻²³) in `f64`.

#![allow(clippy::too_many_arguments)] // Property helpers take whole configurations.

use arbitrary::Arbitrary;
use formfactor::{Error, Vec3};

pub mod inputs;
/// The input of the `point_to_polygon_occluded` target.
pub mod occlusion;

/// The crate's independent `f64` oracle, shared with its tests (not copied).
#[allow(clippy::should_implement_trait)] // Its `V3::add` / `sub` are plain methods.
#[path = "../../tests/common/oracle.rs"]
pub mod oracle;

pub use oracle::V3;

/// `f32::EPSILON` in `f64`.
pub const EPS: f64 = f32::EPSILON as f64;

/// The smallest positive subnormal `f32` in `f64` (2⁻¹⁴⁹).
pub const TINY: f64 = 1.401_298_464_324_817e-45;

/// The most vertices a fuzzed polygon has.
pub const MAX_VERTICES: usize = 8;

// ---------------------------------------------------------------------------
// Raw inputs.

/// One `f32` from its bits.
#[inline]
pub fn f(bits: u32) -> f32 {
    f32::from_bits(bits)
}

/// A `Vec3` from three bit patterns.
#[inline]
pub fn vec(bits: [u32; 3]) -> Vec3 {
    Vec3::new(f(bits[0]), f(bits[1]), f(bits[2]))
}

/// The bit patterns of a `Vec3` (the seed generator's inverse of [`vec`]).
#[inline]
pub fn bits(v: Vec3) -> [u32; 3] {
    [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()]
}

/// A polygon of 0 to [`MAX_VERTICES`] raw vertices (`len % 9` of them), so
/// too-short polygons are fuzzed as well.
#[derive(Arbitrary, Clone, Debug, PartialEq)]
pub struct RawPolygon {
    /// Vertex count, taken modulo `MAX_VERTICES + 1`.
    pub len: u8,
    /// Vertex coordinates as bit patterns.
    pub verts: [[u32; 3]; MAX_VERTICES],
}

impl RawPolygon {
    /// The vertices the crate sees, in a fixed buffer, and their count.
    pub fn vertices(&self) -> ([Vec3; MAX_VERTICES], usize) {
        let mut out = [Vec3::ZERO; MAX_VERTICES];
        for (o, b) in out.iter_mut().zip(self.verts.iter()) {
            *o = vec(*b);
        }
        (out, usize::from(self.len) % (MAX_VERTICES + 1))
    }

    /// A raw polygon holding `poly` exactly (at most `MAX_VERTICES`).
    pub fn from_vertices(poly: &[Vec3]) -> RawPolygon {
        let mut verts = [[0_u32; 3]; MAX_VERTICES];
        for (o, v) in verts.iter_mut().zip(poly.iter()) {
            *o = bits(*v);
        }
        RawPolygon {
            len: poly.len().min(MAX_VERTICES) as u8,
            verts,
        }
    }
}

// ---------------------------------------------------------------------------
// Inputs valid by construction.

/// A uniform fraction in `[0, 1)` from the top 24 bits.
#[inline]
pub fn unit01(bits: u32) -> f64 {
    f64::from(bits >> 8) / 16_777_216.0
}

/// A uniform value in `[lo, hi)`.
#[inline]
pub fn range(bits: u32, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * unit01(bits)
}

/// A unit direction from three fractions (a point of the cube `[-1, 1)³`
/// normalised; `+z` when it falls too close to the centre).
pub fn direction(bits: [u32; 3]) -> V3 {
    let v = V3::new(
        range(bits[0], -1.0, 1.0),
        range(bits[1], -1.0, 1.0),
        range(bits[2], -1.0, 1.0),
    );
    if v.norm() < 0.05 {
        V3::new(0.0, 0.0, 1.0)
    } else {
        v.unit()
    }
}

/// Two unit vectors `(u, v)` with `(u, v, m)` right-handed orthonormal.
pub fn frame(m: V3) -> (V3, V3) {
    let a = if m.x.abs() < 0.9 {
        V3::new(1.0, 0.0, 0.0)
    } else {
        V3::new(0.0, 1.0, 0.0)
    };
    let u = a.cross(m).unit();
    (u, m.cross(u))
}

/// The outline of a simple polygon in its own plane, before placement.
#[derive(Arbitrary, Clone, Debug, PartialEq)]
pub struct Shape {
    /// `3 + count % 6` vertices.
    pub count: u8,
    /// Bit 0 set: star-shaped (varying radii, usually non-convex);
    /// clear: convex (points of an ellipse).
    pub kind: u8,
    /// The semi-axes, as fractions mapped to `[0.3, 1]`.
    pub axes: [u32; 2],
    /// Per-vertex angular jitter within its sector.
    pub angles: [u32; MAX_VERTICES],
    /// Per-vertex radius factor of a star-shaped outline, in `[0.35, 1]`.
    pub radii: [u32; MAX_VERTICES],
}

impl Shape {
    /// Whether the outline is convex by construction.
    pub fn is_convex(&self) -> bool {
        self.kind & 1 == 0
    }

    /// The 2-D vertices, counter-clockwise, and their count.
    ///
    /// Vertex `i` sits at angle `2π (i + j t_i) / k` (`j = 0.8`, or `0.45`
    /// for a triangle): strictly increasing angles with gaps between
    /// `(1 − j) · 2π / k` and `(1 + j) · 2π / k < π`, so the outline is
    /// simple and star-shaped about the origin (the origin is inside it),
    /// and convex when all radii are equal (points of an ellipse). Its area is at least a few percent of its
    /// extent squared, far above the crate's zero-area threshold.
    pub fn outline(&self) -> ([(f64, f64); MAX_VERTICES], usize) {
        let k = 3 + usize::from(self.count) % 6;
        let a = range(self.axes[0], 0.3, 1.0);
        let b = range(self.axes[1], 0.3, 1.0);
        let mut out = [(0.0, 0.0); MAX_VERTICES];
        let jitter = if k == 3 { 0.45 } else { 0.8 };
        for (i, o) in out.iter_mut().enumerate().take(k) {
            let t = (i as f64 + jitter * unit01(self.angles[i])) / k as f64;
            let theta = 2.0 * core::f64::consts::PI * t;
            let r = if self.is_convex() {
                1.0
            } else {
                range(self.radii[i], 0.35, 1.0)
            };
            *o = (a * r * theta.cos(), b * r * theta.sin());
        }
        (out, k)
    }
}

/// A receiver and a planar polygon source, valid by construction, that the
/// property targets transform.
#[derive(Arbitrary, Clone, Debug, PartialEq)]
pub struct PoseParams {
    /// The source outline.
    pub shape: Shape,
    /// The source's centre, in `[-4, 4)³`.
    pub centre: [u32; 3],
    /// The direction of the source's front normal.
    pub source_normal: [u32; 3],
    /// The receiver relative to the source's centre, in the source's frame:
    /// lateral offsets in `[-2, 2)`, height in front in `[0.05, 3)`.
    pub offset: [u32; 3],
    /// The receiver's normal direction.
    pub receiver_normal: [u32; 3],
    /// Bit 0: turn the receiver away from the source (its tangent plane
    /// then has every vertex behind it where the geometry allows).
    pub flags: u8,
    /// The whole pose is scaled by `2^(scale % 64)` (exact).
    pub scale: i8,
}

/// A pose as the crate sees it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// The receiving point.
    pub p: Vec3,
    /// The receiver's normal (close to unit length).
    pub n: Vec3,
    /// The source polygon's vertices; the first `len` are used.
    pub poly: [Vec3; MAX_VERTICES],
    /// The vertex count.
    pub len: usize,
    /// Whether the outline is convex.
    pub convex: bool,
    /// The source's front normal (close to unit length).
    pub m: Vec3,
    /// The centre of the source's outline (on the grid, within rounding of
    /// the source's plane): every part of a split through it is simple.
    pub centre: Vec3,
}

impl Pose {
    /// The source vertices.
    pub fn vertices(&self) -> &[Vec3] {
        self.poly.get(..self.len).unwrap_or(&[])
    }
}

/// The grid every coordinate of a property pose lies on before scaling:
/// multiples of 2⁻¹⁶. Coordinates below 2⁸ in magnitude on this grid are
/// exact in `f32`, and so are their sums and differences, which makes the
/// translated pose exactly the same geometry.
pub const GRID: f64 = 1.0 / 65_536.0;

/// Rounds to the [`GRID`].
#[inline]
pub fn snap(x: f64) -> f64 {
    (x / GRID).round() * GRID
}

/// A `V3` snapped to the grid, in `f32` (exact), times `2^e` (exact while
/// the result stays normal).
pub fn snap32(v: V3, e: i32) -> Vec3 {
    let s = 2.0_f64.powi(e);
    Vec3::new(
        (snap(v.x) * s) as f32,
        (snap(v.y) * s) as f32,
        (snap(v.z) * s) as f32,
    )
}

/// The power-of-two exponent of a pose (`scale % 64`, so in `[-63, 63]`).
pub fn pose_exponent(p: &PoseParams) -> i32 {
    i32::from(p.scale) % 64
}

/// Builds a property pose: every coordinate on the [`GRID`] (scaled by the
/// pose's power of two), the source planar to within the grid's rounding
/// (2⁻¹⁷ · √3, far inside the planarity tolerance), the receiver strictly
/// in front of the source at a height of at least 0.05 of its extent.
pub fn build_pose(params: &PoseParams) -> Pose {
    let e = pose_exponent(params);
    let c = V3::new(
        range(params.centre[0], -4.0, 4.0),
        range(params.centre[1], -4.0, 4.0),
        range(params.centre[2], -4.0, 4.0),
    );
    let m = direction(params.source_normal);
    let (u, v) = frame(m);
    let (outline, len) = params.shape.outline();
    let mut poly = [Vec3::ZERO; MAX_VERTICES];
    for (o, &(x, y)) in poly.iter_mut().zip(outline.iter()).take(len) {
        *o = snap32(c.add(u.scale(x)).add(v.scale(y)), e);
    }
    let p64 = c
        .add(u.scale(range(params.offset[0], -2.0, 2.0)))
        .add(v.scale(range(params.offset[1], -2.0, 2.0)))
        .add(m.scale(range(params.offset[2], 0.05, 3.0)));
    let p = snap32(p64, e);
    let mut n64 = direction(params.receiver_normal);
    if params.flags & 1 == 1 {
        // Facing away from the source's centre, tilted a little.
        n64 = c.sub(p64).unit().scale(-1.0).add(n64.scale(0.2)).unit();
    }
    Pose {
        p,
        n: Vec3::new(n64.x as f32, n64.y as f32, n64.z as f32),
        poly,
        len,
        convex: params.shape.is_convex(),
        m: Vec3::new(m.x as f32, m.y as f32, m.z as f32),
        centre: snap32(c, e),
    }
}

/// A translation on the [`GRID`], each component in `[-16, 16)`, scaled
/// like the pose.
pub fn grid_translation(bits3: [u32; 3], e: i32) -> Vec3 {
    snap32(
        V3::new(
            range(bits3[0], -16.0, 16.0),
            range(bits3[1], -16.0, 16.0),
            range(bits3[2], -16.0, 16.0),
        ),
        e,
    )
}

// ---------------------------------------------------------------------------
// f64 helpers.

/// `Vec3` → `V3`, exactly.
#[inline]
pub fn v64(v: Vec3) -> V3 {
    V3::new(f64::from(v.x), f64::from(v.y), f64::from(v.z))
}

/// A polygon in `f64`, exactly.
pub fn poly64(poly: &[Vec3]) -> Vec<V3> {
    poly.iter().map(|&v| v64(v)).collect()
}

/// Heights `n̂ · (v − p)` of the vertices above the plane through `p` with
/// normal `n`, in `f64` on the exact inputs.
pub fn heights(poly: &[Vec3], p: Vec3, n: Vec3) -> Vec<f64> {
    let n = v64(n).unit();
    poly.iter().map(|&v| n.dot(v64(v).sub(v64(p)))).collect()
}

/// The largest distance from `p` to a vertex, in `f64`.
pub fn reach(poly: &[Vec3], p: Vec3) -> f64 {
    poly.iter()
        .map(|&v| v64(v).sub(v64(p)).norm())
        .fold(0.0, f64::max)
}

/// Whether every vertex is behind the plane through `p` with normal `n` by
/// more than `1e-5` of the polygon's reach from `p` (far beyond the
/// rounding of any `f32` height test, so the crate must agree).
pub fn clearly_behind(poly: &[Vec3], p: Vec3, n: Vec3) -> bool {
    let margin = 1e-5 * reach(poly, p);
    heights(poly, p, n).iter().all(|&h| h < -margin)
}

/// Whether every vertex is behind the plane through `p` with normal `n` by
/// more than `margin`.
pub fn behind_by(poly: &[Vec3], p: Vec3, n: Vec3, margin: f64) -> bool {
    heights(poly, p, n).iter().all(|&h| h < -margin)
}

/// Whether some vertex is in front of the plane through `p` with normal `n`
/// by more than `margin`.
pub fn some_in_front_by(poly: &[Vec3], p: Vec3, n: Vec3, margin: f64) -> bool {
    heights(poly, p, n).iter().any(|&h| h > margin)
}

/// The right-hand-rule (Newell) normal of a polygon in `f64`, rounded to
/// `f32` (unit length).
pub fn newell_normal(poly: &[Vec3]) -> Vec3 {
    let a = oracle::area2(&poly64(poly)).unit();
    Vec3::new(a.x as f32, a.y as f32, a.z as f32)
}

/// The rounding budget of an `f32` contour sum over `p`, `n`, `poly`: the
/// sum of the magnitudes of its terms, `S = Σ |θᵢ| / 2π` over the edges of
/// the polygon clipped exactly (in `f64`) to the tangent plane, times
/// `(edges + 8) · ε`. Reordering the terms of the sum, or rounding each of
/// them to a few ulp, changes the result by less than this.
pub fn contour_budget(p: Vec3, n: Vec3, poly: &[Vec3]) -> f64 {
    let pp = v64(p);
    let clipped = oracle::clip(&poly64(poly), pp, v64(n).unit());
    let k = clipped.len();
    let mut s = 0.0;
    for i in 0..k {
        let ra = clipped[i].sub(pp);
        let rb = clipped[(i + 1) % k].sub(pp);
        s += ra.cross(rb).norm().atan2(ra.dot(rb)).abs();
    }
    (k as f64 + 8.0) * EPS * s / (2.0 * core::f64::consts::PI)
}

/// The documented accuracy of `point_to_polygon` against the `f64` oracle
/// (its docs, "Accuracy"), for one pose: the oracle's value, the
/// tolerance, and whether the docs call the pose well-conditioned.
/// Well-conditioned poses ([`oracle::is_well_conditioned`]: the contour
/// terms' magnitudes sum to at most `8 F` and the input sensitivity is at
/// most `64 F`): `1e-5` relative, or `1e-9` absolute below `1e-3` (the
/// larger of the two is allowed). Ill-conditioned ones: `max(64 ε (mass +
/// sensitivity), 1e-8)` absolute.
pub fn contract_tolerance(p: Vec3, n: Vec3, poly: &[Vec3]) -> (f64, f64, bool) {
    let (p, n, q) = (v64(p), v64(n), poly64(poly));
    let want = oracle::polygon_contour(p, n, &q);
    let mass = oracle::polygon_contour_mass(p, n, &q);
    if oracle::is_well_conditioned(p, n, &q, want, mass) {
        let abs = if want < 1e-3 { 1e-9 } else { 0.0 };
        (want, (1e-5 * want).max(abs), true)
    } else {
        let sensitivity = oracle::polygon_sensitivity(p, n, &q);
        (want, (64.0 * EPS * (mass + sensitivity)).max(1e-8), false)
    }
}

/// One `f32` ulp at `x ≥ 0` (`2⁻¹⁴⁹` in the subnormal range).
pub fn ulp32(x: f64) -> f64 {
    if x < 2.0_f64.powi(-126) {
        TINY
    } else {
        2.0_f64.powi(x.log2().floor() as i32 - 23)
    }
}

/// The documented bound of the point kernel and the disk approximation
/// against the formula evaluated exactly, for a reference computed by the
/// crate's `f64` oracle: `16 ulp` of the value (plus `abs`), widened by the
/// oracle's own error: its cosines carry about `δ = 4 · 2⁻⁵³` absolute
/// each, so `(δ (|cr| + |cs|) + δ²)` times the remaining factor `scale`.
/// `cr`, `cs` are the unclamped cosines. For generic poses; at extreme
/// grazing angles use [`separation_geometry`] instead.
pub fn kernel_tolerance(want: f64, cr: f64, cs: f64, scale: f64, abs: f64) -> f64 {
    let delta = 2.0 * f64::EPSILON;
    let oracle_error = (delta * (cr.abs() + cs.abs()) + delta * delta) * scale;
    16.0 * ulp32(want) + abs + oracle_error
}

/// The exact sum of `f64` terms, rounded once at the end (Shewchuk's
/// non-overlapping partials, as in Python's `math.fsum`; within an ulp).
pub fn exact_sum(terms: &[f64]) -> f64 {
    let mut partials: Vec<f64> = Vec::new();
    for &t in terms {
        let mut x = t;
        let mut kept = 0;
        for j in 0..partials.len() {
            let mut y = partials[j];
            if x.abs() < y.abs() {
                core::mem::swap(&mut x, &mut y);
            }
            let hi = x + y;
            let lo = y - (hi - x);
            if lo != 0.0 {
                partials[kept] = lo;
                kept += 1;
            }
            x = hi;
        }
        partials.truncate(kept);
        partials.push(x);
    }
    partials.iter().sum()
}

/// The geometry of a pair of points with normals, to `f64` precision for
/// any `f32` input: the cosines `cr = n_r · d / (|n_r| |d|)` and
/// `cs = −n_s · d / (|n_s| |d|)` (unclamped) and `|d|`, `d = s − r`. The
/// dot products `n · (s − r)` are summed exactly from the products
/// `nᵢ sᵢ`, `nᵢ rᵢ` (exact in `f64`: `f32` times `f32`), so a cosine that
/// cancels down to `1e-30` keeps its digits, where the plain `f64` formula
/// (the crate's oracle) loses them.
pub fn separation_geometry(r: Vec3, nr: Vec3, s: Vec3, ns: Vec3) -> (f64, f64, f64) {
    let dot = |n: Vec3| {
        let (n, r, s) = (v64(n), v64(r), v64(s));
        exact_sum(&[
            n.x * s.x,
            n.y * s.y,
            n.z * s.z,
            -n.x * r.x,
            -n.y * r.y,
            -n.z * r.z,
        ])
    };
    let len = v64(s).sub(v64(r)).norm();
    let cr = dot(nr) / (v64(nr).norm() * len);
    let cs = -dot(ns) / (v64(ns).norm() * len);
    (cr, cs, len)
}

/// `got` within `rel · |want| + abs` of `want`, not NaN.
#[inline]
pub fn close(got: f64, want: f64, rel: f64, abs: f64) -> bool {
    !got.is_nan() && (got - want).abs() <= rel * want.abs() + abs
}

/// A form factor the crate returned: finite and in `[0, 1]`.
#[inline]
pub fn is_form_factor(x: f32) -> bool {
    x.is_finite() && (0.0..=1.0).contains(&x)
}

// ---------------------------------------------------------------------------
// Error predicates, from the docs.

/// A normal the crate must call zero: every component `±0`.
#[inline]
pub fn is_zero(v: Vec3) -> bool {
    v.x == 0.0 && v.y == 0.0 && v.z == 0.0
}

/// The errors a polygon's own vertex list can justify before its plane is
/// known: `TooFewVertices` below three vertices, then `NonFinite`.
pub fn vertex_list_error(poly: &[Vec3]) -> Option<Error> {
    if poly.len() < 3 {
        Some(Error::TooFewVertices)
    } else if !poly.iter().all(|v| v.is_finite()) {
        Some(Error::NonFinite)
    } else {
        None
    }
}

/// The error `point_to_polygon` documents for input that is invalid before
/// the polygon's area and planarity are looked at, in the documented order:
/// `TooFewVertices`, `NonFinite` (vertices, receiver, normal), `ZeroNormal`.
/// `None` means only `ZeroArea` or `NonPlanar` may still be returned.
pub fn polygon_input_error(p: Vec3, n: Vec3, poly: &[Vec3]) -> Option<Error> {
    if let Some(e) = vertex_list_error(poly) {
        Some(e)
    } else if !p.is_finite() || !n.is_finite() {
        Some(Error::NonFinite)
    } else if is_zero(n) {
        Some(Error::ZeroNormal)
    } else {
        None
    }
}

/// Whether an error is one a polygon's plane can justify.
#[inline]
pub fn is_plane_error(e: Error) -> bool {
    matches!(e, Error::ZeroArea | Error::NonPlanar)
}

// ---------------------------------------------------------------------------
// Exact motions.

/// A proper rotation that permutes and negates axes (exact in `f32`):
/// `index % 24` picks one of the 24.
pub fn axis_rotation(index: u8, v: Vec3) -> Vec3 {
    let a = [v.x, v.y, v.z];
    let i = usize::from(index % 24);
    // Even permutations keep the handedness with an even number of sign
    // flips; odd ones with an odd number.
    const PERMS: [([usize; 3], bool); 6] = [
        ([0, 1, 2], true),
        ([1, 2, 0], true),
        ([2, 0, 1], true),
        ([1, 0, 2], false),
        ([0, 2, 1], false),
        ([2, 1, 0], false),
    ];
    const EVEN_FLIPS: [[f32; 3]; 4] = [
        [1.0, 1.0, 1.0],
        [-1.0, -1.0, 1.0],
        [-1.0, 1.0, -1.0],
        [1.0, -1.0, -1.0],
    ];
    let (perm, even) = PERMS[i / 4];
    let flips = EVEN_FLIPS[i % 4];
    let s = if even {
        flips
    } else {
        [-flips[0], -flips[1], -flips[2]]
    };
    Vec3::new(s[0] * a[perm[0]], s[1] * a[perm[1]], s[2] * a[perm[2]])
}

/// `2^e · v`, exact while the result stays normal.
#[inline]
pub fn pow2_scale(v: Vec3, e: i32) -> Vec3 {
    let s = 2.0_f32.powi(e);
    Vec3::new(v.x * s, v.y * s, v.z * s)
}

// ---------------------------------------------------------------------------
// Findings the targets tolerate until the crate is fixed.

/// Whether the targets tolerate open crate findings. While a finding is
/// open (its regression test in `tests/fuzz_regressions.rs` `#[ignore]`d),
/// the target it hit skips the one property it breaks, for the inputs it
/// concerns only (a predicate next to this function), so a campaign keeps
/// looking for others; `FUZZ_STRICT=1` makes them fail again, to confirm a
/// fix. Open: none. Findings 1, 2, 4–9, 11 and 12 are fixed and their
/// tolerances removed; findings 3 and 10 were fixed before they had one.
pub fn tolerate_known_findings() -> bool {
    static STRICT: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    !*STRICT.get_or_init(|| std::env::var_os("FUZZ_STRICT").is_some_and(|v| v == "1"))
}

/// [`contract_tolerance`]'s tolerance alone.
pub fn polygon_tolerance(p: Vec3, n: Vec3, poly: &[Vec3]) -> f64 {
    contract_tolerance(p, n, poly).1
}

// ---------------------------------------------------------------------------
// Seed encoding.

/// Writes a value as the bytes `Arbitrary` reads it back from (integers
/// little-endian, fields and array elements in order).
pub trait Encode {
    /// Appends the encoding to `out`.
    fn encode(&self, out: &mut Vec<u8>);
}

impl Encode for u8 {
    fn encode(&self, out: &mut Vec<u8>) {
        out.push(*self);
    }
}

impl Encode for i8 {
    fn encode(&self, out: &mut Vec<u8>) {
        out.push(*self as u8);
    }
}

impl Encode for u16 {
    fn encode(&self, out: &mut Vec<u8>) {
        out.extend_from_slice(&self.to_le_bytes());
    }
}

impl Encode for u32 {
    fn encode(&self, out: &mut Vec<u8>) {
        out.extend_from_slice(&self.to_le_bytes());
    }
}

impl<T: Encode, const N: usize> Encode for [T; N] {
    fn encode(&self, out: &mut Vec<u8>) {
        for x in self {
            x.encode(out);
        }
    }
}

/// Implements [`Encode`] for a struct by listing its fields in declaration
/// order (the order `#[derive(Arbitrary)]` reads them).
#[macro_export]
macro_rules! encode_fields {
    ($t:ty { $($field:ident),* $(,)? }) => {
        impl $crate::Encode for $t {
            fn encode(&self, out: &mut Vec<u8>) {
                $( $crate::Encode::encode(&self.$field, out); )*
            }
        }
    };
}

encode_fields!(RawPolygon { len, verts });
encode_fields!(Shape {
    count,
    kind,
    axes,
    angles,
    radii
});
encode_fields!(PoseParams {
    shape,
    centre,
    source_normal,
    offset,
    receiver_normal,
    flags,
    scale
});

/// A default pose parameter set: a convex quadrilateral facing a receiver
/// one unit in front of it.
pub fn default_pose() -> PoseParams {
    let half = 1_u32 << 31;
    PoseParams {
        shape: Shape {
            count: 1,
            kind: 0,
            axes: [half, half],
            angles: [half; MAX_VERTICES],
            radii: [half; MAX_VERTICES],
        },
        centre: [half; 3],
        source_normal: [half, half, u32::MAX],
        offset: [half, half, half / 2],
        receiver_normal: [half, half, 0],
        flags: 0,
        scale: 0,
    }
}

// ---------------------------------------------------------------------------
// Published cases (/work/shared/reference/verification-cases.md).

/// A published point-to-polygon case: receiver at the origin with normal
/// `+z`, the polygon, and the published form factor.
#[derive(Clone, Copy, Debug)]
pub struct PolygonCase {
    /// What the case is.
    pub name: &'static str,
    /// The vertices (4 in every published case).
    pub poly: [[f32; 3]; 4],
    /// The published value.
    pub value: f64,
}

/// The published point-to-polygon cases, receiver `p = 0`, `n = +z`.
pub const POLYGON_CASES: [PolygonCase; 11] = [
    PolygonCase {
        name: "Howell B-3 corner rectangle (1, 1, 1)",
        poly: [
            [0.0, 0.0, 1.0],
            [0.0, 1.0, 1.0],
            [1.0, 1.0, 1.0],
            [1.0, 0.0, 1.0],
        ],
        value: 0.138_531_606_0,
    },
    PolygonCase {
        name: "Howell B-3 corner rectangle (2, 1, 1)",
        poly: [
            [0.0, 0.0, 1.0],
            [0.0, 1.0, 1.0],
            [2.0, 1.0, 1.0],
            [2.0, 0.0, 1.0],
        ],
        value: 0.167_375_009_9,
    },
    PolygonCase {
        name: "Howell B-3 corner rectangle (0.5, 0.5, 1)",
        poly: [
            [0.0, 0.0, 1.0],
            [0.0, 0.5, 1.0],
            [0.5, 0.5, 1.0],
            [0.5, 0.0, 1.0],
        ],
        value: 0.059_864_117_6,
    },
    PolygonCase {
        name: "unit square centred at height 1",
        poly: [
            [-0.5, -0.5, 1.0],
            [-0.5, 0.5, 1.0],
            [0.5, 0.5, 1.0],
            [0.5, -0.5, 1.0],
        ],
        value: 0.239_456_470_5,
    },
    PolygonCase {
        name: "perpendicular rectangle, one edge in the receiver's plane",
        poly: [
            [0.0, 1.0, 0.0],
            [1.0, 1.0, 0.0],
            [1.0, 1.0, 1.0],
            [0.0, 1.0, 1.0],
        ],
        value: 0.055_734_197_0,
    },
    PolygonCase {
        name: "perpendicular square, half below the receiver's plane",
        poly: [
            [-0.5, 1.0, -0.5],
            [0.5, 1.0, -0.5],
            [0.5, 1.0, 0.5],
            [-0.5, 1.0, 0.5],
        ],
        value: 0.027_855_382_4,
    },
    PolygonCase {
        name: "perpendicular square wholly below the receiver's plane",
        poly: [
            [-0.5, 1.0, -1.5],
            [0.5, 1.0, -1.5],
            [0.5, 1.0, -0.5],
            [-0.5, 1.0, -0.5],
        ],
        value: 0.0,
    },
    PolygonCase {
        name: "unit square behind the receiver, front towards it",
        poly: [
            [-0.5, -0.5, -1.0],
            [0.5, -0.5, -1.0],
            [0.5, 0.5, -1.0],
            [-0.5, 0.5, -1.0],
        ],
        value: 0.0,
    },
    PolygonCase {
        name: "square of side 1e-3 at height 1",
        poly: [
            [-0.0005, -0.0005, 1.0],
            [-0.0005, 0.0005, 1.0],
            [0.0005, 0.0005, 1.0],
            [0.0005, -0.0005, 1.0],
        ],
        value: 3.183_097_801e-7,
    },
    PolygonCase {
        name: "unit square at height 1e-3",
        poly: [
            [-0.5, -0.5, 0.001],
            [-0.5, 0.5, 0.001],
            [0.5, 0.5, 0.001],
            [0.5, -0.5, 0.001],
        ],
        value: 0.999_996_726_8,
    },
    PolygonCase {
        name: "unit square above, listed in reverse (back towards the receiver)",
        poly: [
            [0.5, -0.5, 1.0],
            [0.5, 0.5, 1.0],
            [-0.5, 0.5, 1.0],
            [-0.5, -0.5, 1.0],
        ],
        value: 0.0,
    },
];

/// A published point-to-disk case: receiver at the origin, normal `+z`, a
/// disk of radius `r` facing down at height `h`, its centre offset by
/// `offset` along `x`; `value` is what the point-to-disk approximation
/// gives (the published values for the approximation, or the exact value
/// where the two coincide, on the axis).
#[derive(Clone, Copy, Debug)]
pub struct DiskCase {
    /// What the case is.
    pub name: &'static str,
    /// The disk's radius.
    pub r: f32,
    /// The disk's height above the receiver.
    pub h: f32,
    /// The centre's offset from the receiver's normal.
    pub offset: f32,
    /// The published value of the approximation.
    pub value: f64,
    /// The relative precision of the published value.
    pub digits: f64,
}

/// The published point-to-disk cases.
pub const DISK_CASES: [DiskCase; 5] = [
    DiskCase {
        name: "coaxial r = h = 1",
        r: 1.0,
        h: 1.0,
        offset: 0.0,
        value: 0.5,
        digits: 1e-9,
    },
    DiskCase {
        name: "coaxial r = 0.1, h = 1",
        r: 0.1,
        h: 1.0,
        offset: 0.0,
        value: 0.009_900_99,
        digits: 1e-6,
    },
    DiskCase {
        name: "coaxial r = 3, h = 1",
        r: 3.0,
        h: 1.0,
        offset: 0.0,
        value: 0.9,
        digits: 1e-9,
    },
    DiskCase {
        name: "off-axis r = 1, h = 1, offset 1 (approximation)",
        r: 1.0,
        h: 1.0,
        offset: 1.0,
        value: 0.166_666_7,
        digits: 1e-6,
    },
    DiskCase {
        name: "off-axis r = 0.1, h = 1, offset 5 (approximation)",
        r: 0.1,
        h: 1.0,
        offset: 5.0,
        value: 1.478_721e-5,
        digits: 1e-6,
    },
];

/// A convex occluder on a `2⁻¹⁶` grid from 8 fractions: its centre in
/// `[-1, 1]² × [0.05, 1.95]`, its normal, its size `[0.02, 0.8]` and its
/// vertex count (3–6, points of an ellipse), for the
/// `point_to_polygon_occluded` target.
pub fn convex_occluder(s: &[u32]) -> Vec<Vec3> {
    let g = |k: usize| s.get(k).copied().unwrap_or(0);
    let centre = V3::new(
        range(g(0), -1.0, 1.0),
        range(g(1), -1.0, 1.0),
        range(g(2), 0.05, 1.95),
    );
    let m = direction([g(3), g(4), g(5)]);
    let size = range(g(6), 0.02, 0.8);
    let k = 3 + (g(7) % 4) as usize;
    let (u, w) = frame(m);
    (0..k)
        .map(|i| {
            let t = 2.0 * core::f64::consts::PI * i as f64 / k as f64;
            let q = centre
                .add(u.scale(size * t.cos()))
                .add(w.scale(0.7 * size * t.sin()));
            Vec3::new(snap(q.x) as f32, snap(q.y) as f32, snap(q.z) as f32)
        })
        .collect()
}
