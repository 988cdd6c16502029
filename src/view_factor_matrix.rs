//! The view-factor matrix of a set of one-sided polygons, and the checks
//! that an enclosure's matrix must pass (row sums, reciprocity).
//!
//! Each polygon is prepared once per tile of rows (validated, its plane,
//! bounding sphere, area and rule pieces: [`Patch`]), and each unordered
//! pair is computed once, from its lower index to its higher one; the
//! other direction follows by reciprocity, `A_i F_ij = A_j F_ji`. Pairs
//! that [`pair_is_culled`](crate::pair_is_culled) rejects are exactly 0
//! without quadrature. The others take the first of three methods that
//! applies and meets the tolerance:
//!
//! 1. pairs whose centres are at least the sum of their bounding radii
//!    apart, each wholly in front of the other: a product Gauss rule on
//!    both polygons with the point-to-point kernel, orders `n` and `n + 1`
//!    compared (`pair_rule`);
//! 2. other pairs each wholly in front of the other (near, sharing an edge
//!    or a corner): the double contour sum, exact for parallel edges
//!    (`contour`);
//! 3. the rest (a polygon straddling the other's plane, non-convex
//!    polygons far from convex, what the first two cannot resolve):
//!    [`polygon_to_polygon_with`].
//!
//! The caller's visibility hook scales each entry (Cohen & Wallace,
//! *Radiosity and Realistic Image Synthesis*, 1993, ch. 4: the unoccluded
//! factor times a visible fraction). The matrix is the caller's buffer;
//! the rows to fill are the caller's choice, so that rows can be spread
//! over threads, cores or machines by any engine (the `rayon` feature adds
//! one).

use core::ops::Range;

use crate::contour::contour;
use crate::error::{Argument, Error, LocatedError};
use crate::math::Libm;
use crate::pair_rule::{Receiver, Source, separated};
use crate::patch::{Facing, Patch, area};
use crate::plane::polygon_normal;
use crate::polygon_to_polygon::{Tolerance, polygon_to_polygon_with};
use crate::scale::mul_pow2;
use crate::vec3::Vec3;

/// What filling rows of a matrix cost and reached.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct MatrixSummary {
    /// The [`point_to_polygon`](crate::point_to_polygon) evaluations spent
    /// (by the pairs left to the adaptive quadrature).
    pub evaluations: u64,
    /// The point-to-point kernel evaluations spent by the separated-pair
    /// rule.
    pub kernel_evaluations: u64,
    /// Pairs skipped by [`pair_is_culled`](crate::pair_is_culled) (exact zeros, diagonal included).
    pub culled: u32,
    /// Pairs whose visibility hook returned 0.
    pub occluded: u32,
    /// Entries whose quadrature did not reach the tolerance within the
    /// budget (their estimates are still counted below).
    pub unconverged: u32,
    /// The largest error estimate relative to its entry, over the non-zero
    /// entries filled.
    pub max_relative_error: f32,
}

impl MatrixSummary {
    fn merge(self, o: MatrixSummary) -> MatrixSummary {
        MatrixSummary {
            evaluations: self.evaluations.saturating_add(o.evaluations),
            kernel_evaluations: self.kernel_evaluations.saturating_add(o.kernel_evaluations),
            culled: self.culled.saturating_add(o.culled),
            occluded: self.occluded.saturating_add(o.occluded),
            unconverged: self.unconverged.saturating_add(o.unconverged),
            max_relative_error: self.max_relative_error.max(o.max_relative_error),
        }
    }
}

/// The view-factor matrix of a set of polygons, unoccluded, at
/// [`Tolerance::DEFAULT`]: every row of [`view_factor_rows`].
///
/// ```text
/// matrix[i · N + j] = F(i → j),   N = polygons.len()
/// ```
///
/// # Errors
///
/// Those of [`view_factor_rows`].
///
/// # Example
///
/// ```
/// use formfactor::{matrix_report, view_factor_matrix, Vec3};
/// let v = |x, y, z| Vec3::new(x, y, z);
/// // Floor and ceiling of a unit cube, facing each other.
/// let floor = [v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(1.0, 1.0, 0.0), v(0.0, 1.0, 0.0)];
/// let ceiling = [v(0.0, 0.0, 1.0), v(0.0, 1.0, 1.0), v(1.0, 1.0, 1.0), v(1.0, 0.0, 1.0)];
/// let mut f = [0.0_f32; 4];
/// view_factor_matrix(&[&floor[..], &ceiling[..]], &mut f)?;
/// assert_eq!(f[0], 0.0); // a polygon does not see itself
/// assert!((f[1] - 0.199_824_9).abs() < 1e-6); // Howell C-11
/// let report = matrix_report(&[&floor[..], &ceiling[..]], &f)?;
/// assert!(report.max_reciprocity_error < 1e-6);
/// # Ok::<(), formfactor::Error>(())
/// ```
pub fn view_factor_matrix<P: AsRef<[Vec3]>>(
    polygons: &[P],
    matrix: &mut [f32],
) -> Result<MatrixSummary, LocatedError> {
    view_factor_rows(
        polygons,
        0..polygons.len(),
        matrix,
        &Tolerance::DEFAULT,
        |_, _| 1.0,
    )
}

/// Fills rows `rows` of the view-factor matrix of a set of polygons.
///
/// ```text
/// matrix[i · N + j] = vis(i, j) · F(i → j)   for i ∈ rows, j ∈ 0..N
///     F(i → j) = (1 / A_i) ∫_i ∫_j cos θ_i cos θ_j / (π r²) dA_j dA_i
///     = 0 exactly, without calling vis, where pair_is_culled(i, j)
///     F(j → i) = F(i → j) · A_i / A_j   (each unordered pair computed once)
/// ```
///
/// `matrix` is the whole `N × N` matrix, row-major (`F(i → j)` from `i` to
/// `j`); entries outside `rows` are left as they were. The polygons follow
/// the crate's one-sided convention (the front is the side from which the
/// vertices run counter-clockwise); for a closed room, list every wall so
/// that it runs counter-clockwise seen from inside. `visibility(i, j)` is
/// the caller's visible fraction for the pair (`|_, _| 1.0` for none),
/// called once per ordered pair that is not culled, before its quadrature
/// (where both directions are 0 the quadrature is skipped). The diagonal
/// is 0: a planar polygon does not see itself. Every pair is computed from
/// its lower index to its higher one, so an entry does not depend on which
/// rows are asked for (row ranges match the whole matrix bit for bit).
///
/// # Tolerance
///
/// `tolerance.relative` is relative to each entry: every entry's error
/// estimate is at most `relative · F(i → j)`, plus a rounding allowance
/// that no refinement reduces (at most `2⁻¹³ F` for the contour sum,
/// `2⁻¹⁹ F` for the product rule, [`polygon_to_polygon_with`]'s for the
/// pairs left to it); the summary's `max_relative_error` is the largest
/// estimate over the entries, `unconverged` counts the entries that did
/// not reach it within `max_evaluations` (which bounds the adaptive
/// quadrature's pairs only). A relative tolerance on each entry bounds the
/// row sums' error by `relative` too: `Σⱼ |ΔF_ij| ≤ relative · Σⱼ F_ij`.
///
/// # Errors
///
/// A [`LocatedError`] (the [`Error`], the argument and the index), in
/// this order: [`Error::MatrixSize`] in [`Argument::Matrix`] unless
/// `matrix.len() == N²`; [`Error::RowRange`] in [`Argument::Rows`] for
/// `rows.start > rows.end` or `rows.end > N`; those of
/// [`polygon_normal`](crate::polygon_normal) but simplicity for the first
/// invalid polygon `i`, in [`Argument::Polygons`] with index `i` (every
/// polygon is checked, whatever the rows); [`Error::InvalidTolerance`] in
/// [`Argument::Tolerance`]; [`Error::InvalidVisibility`] in
/// [`Argument::Visibility`] for a hook value outside `[0, 1]` or NaN, with
/// the index of the row `i` (the pair `(i, j)` of the first such value
/// in that row); any other error met while filling row `i` (none is
/// known after the checks above) in [`Argument::Polygons`] with index
/// `i`. On any error the entries this call would fill are set to `0.0`
/// (every entry of `rows`; the whole `matrix` when its size or the row
/// range is wrong), as
/// [`point_to_polygon_many`](crate::point_to_polygon_many) does with its
/// `out`: a failed call never leaves part of a result.
///
/// # Accuracy
///
/// Every entry's error was within its estimate at every tolerance from
/// `1e-2` to `1e-6` on eleven seeded families of pairs (separated, far,
/// tiny, large, near parallel, near perpendicular, sharing an edge,
/// touching at a corner, near and tilted, slivers, straddling), the
/// estimate at least 3.5 times the error against an independent `f64`
/// reference (`MATRIX_SCAN=60`, 60 pairs a family) (`cargo test --release --test matrix_estimates --
/// --nocapture`). Subdivided closed boxes (cube, 4 × 4 patches a face;
/// 1 × 2 × 3 box, 3 × 3) sum their rows to 1 within 4e-7 at `1e-4` and
/// the default, and their patch factors summed back to faces meet Howell
/// C-11 and C-14 within 2e-7; the six faces of a cube and of a 1 × 2 × 3
/// box give rows and reciprocity within 3e-6 (`cargo test --release
/// --test view_factor_matrix`). `docs/matrices.md` has the side-by-side
/// table on enclosures of 96 to 864 patches.
///
/// # Cost
///
/// Each unordered pair once; culled and coplanar pairs two plane tests.
/// A separated pair costs `n⁴` kernel evaluations for quadrilaterals
/// where the a-priori bound from its clearance suffices, else the sum of
/// `n⁴` over the orders compared (at least three), `n` from 1 to 8 as the
/// tolerance and the clearance need (16 at `1e-2`, 81 at `1e-3` to
/// `1e-5`, 256 at `1e-6` for the floor–ceiling pairs of an 8 × 8-patch cube:
/// `cargo run --release --example matrix_cost`); a near pair 4 logarithms and 4 arctangents per
/// pair of parallel edges (none for perpendicular ones), 72 of each per
/// pair of skew ones. The
/// stack holds two tiles of prepared patches (32 patches a tile on 64-bit
/// hosts, 2 on ARM) and the product rule's points (every order to 8 of
/// the receiver on hosts; on ARM orders to 3, one set at a time): about
/// 31 KiB on a 64-bit host, under 2 KiB on ARM beside the adaptive
/// quadrature's; on hosts also each column tile's sources' points of
/// orders 1 to 6 (32 sources × 4 arrays × 25 chunks of 8 `f32`, about
/// 100 KiB).
pub fn view_factor_rows<P: AsRef<[Vec3]>, V: FnMut(usize, usize) -> f32>(
    polygons: &[P],
    rows: Range<usize>,
    matrix: &mut [f32],
    tolerance: &Tolerance,
    mut visibility: V,
) -> Result<MatrixSummary, LocatedError> {
    let result = fill_rows(polygons, &rows, matrix, tolerance, &mut visibility);
    if result.is_err() {
        clear(polygons.len(), &rows, matrix);
    }
    result
}

/// [`view_factor_rows`] but for the clearing on an error.
fn fill_rows<P: AsRef<[Vec3]>>(
    polygons: &[P],
    rows: &Range<usize>,
    matrix: &mut [f32],
    tolerance: &Tolerance,
    visibility: &mut impl FnMut(usize, usize) -> f32,
) -> Result<MatrixSummary, LocatedError> {
    check(polygons, rows, matrix.len(), tolerance)?;
    let n = polygons.len();
    let mut summary = MatrixSummary::default();
    let mut put = |i: usize, j: usize, f: f32| {
        if let Some(x) = matrix.get_mut(i.saturating_mul(n).saturating_add(j)) {
            *x = f;
        }
    };
    let mut start = rows.start;
    while start < rows.end {
        let tile = start..start.saturating_add(TILE).min(rows.end);
        start = tile.end;
        let s = fill_tile(polygons, tile, rows, tolerance, visibility, &mut put)?;
        summary = summary.merge(s);
    }
    Ok(summary)
}

/// Sets the entries of `rows` to 0, or the whole matrix where its size or
/// the range is wrong (the rule of [`view_factor_rows`] on an error).
fn clear(n: usize, rows: &Range<usize>, matrix: &mut [f32]) {
    let valid = n.checked_mul(n) == Some(matrix.len()) && rows.start <= rows.end && rows.end <= n;
    for (i, row) in matrix.chunks_mut(n.max(1)).enumerate() {
        if !valid || rows.contains(&i) {
            row.fill(0.0);
        }
    }
}

/// The checks of [`view_factor_rows`], in its order, each error with its
/// argument and index.
fn check<P: AsRef<[Vec3]>>(
    polygons: &[P],
    rows: &Range<usize>,
    len: usize,
    tolerance: &Tolerance,
) -> Result<(), LocatedError> {
    let n = polygons.len();
    if n.checked_mul(n) != Some(len) {
        return Err(LocatedError::whole(Error::MatrixSize, Argument::Matrix));
    }
    if rows.start > rows.end || rows.end > n {
        return Err(LocatedError::whole(Error::RowRange, Argument::Rows));
    }
    check_polygons(polygons)?;
    if !(tolerance.relative > 0.0 && tolerance.relative.is_finite())
        || tolerance.max_evaluations == 0
    {
        return Err(LocatedError::whole(
            Error::InvalidTolerance,
            Argument::Tolerance,
        ));
    }
    Ok(())
}

/// Every polygon of a set through [`polygon_normal`], the first failure
/// with its index.
fn check_polygons<P: AsRef<[Vec3]>>(polygons: &[P]) -> Result<(), LocatedError> {
    for (i, p) in polygons.iter().enumerate() {
        polygon_normal::<Libm>(p.as_ref())
            .map_err(|e| LocatedError::at(e, Argument::Polygons, i))?;
    }
    Ok(())
}

/// The rows prepared together (and the columns prepared against them):
/// each polygon is prepared `N / TILE` times for a whole matrix instead of
/// once per pair, with `2 · TILE` prepared patches on the stack.
#[cfg(not(target_arch = "arm"))]
const TILE: usize = 32;
/// See the other definition (less stack on the microcontrollers).
#[cfg(target_arch = "arm")]
const TILE: usize = 2;

/// The unoccluded factor of a pair, its estimate and its cost.
#[derive(Clone, Copy)]
struct PairValue {
    value: f32,
    error: f32,
    evaluations: u32,
    kernels: u32,
    converged: bool,
}

impl PairValue {
    /// Whether the value and its estimate are finite numbers.
    fn is_finite(&self) -> bool {
        self.value.is_finite() && self.error.is_finite()
    }

    /// The other direction by reciprocity, `F(b → a) = F(a → b) A_a / A_b`
    /// (the same relative estimate).
    fn reciprocal(self, ratio: f32) -> PairValue {
        let value = (self.value * ratio).clamp(0.0, 1.0);
        PairValue {
            value,
            error: self.error * ratio,
            ..self
        }
    }
}

/// `F(a → b)` for a pair that is not culled: the separated-pair rule where
/// it applies and meets the tolerance, else the adaptive quadrature.
fn pair(
    a: &Patch,
    b: &Patch,
    facing: Facing,
    receiver: &mut Receiver,
    source: &mut Source,
    tolerance: &Tolerance,
) -> Result<PairValue, Error> {
    if let Some(r) = separated(a, b, facing, receiver, source, tolerance.relative) {
        return Ok(PairValue {
            value: r.value,
            error: r.error,
            evaluations: 0,
            kernels: r.kernels,
            converged: true,
        });
    }
    if let Some(r) = contour(a, b, facing, tolerance.relative) {
        return Ok(PairValue {
            value: r.value,
            error: r.error,
            evaluations: 0,
            kernels: 0,
            converged: true,
        });
    }
    let e = polygon_to_polygon_with(a.vertices, b.vertices, tolerance)?;
    Ok(PairValue {
        value: e.value,
        error: e.error,
        evaluations: e.evaluations,
        kernels: 0,
        converged: e.converged,
    })
}

/// Prepares `polygons[range]` into `out` (in order).
fn prepare<'a, P: AsRef<[Vec3]>>(
    polygons: &'a [P],
    range: Range<usize>,
    out: &mut [Option<Patch<'a>>; TILE],
) -> Result<(), LocatedError> {
    let start = range.start;
    for (k, (slot, p)) in out
        .iter_mut()
        .zip(polygons.get(range).unwrap_or(&[]))
        .enumerate()
    {
        *slot = Some(
            Patch::new(p.as_ref())
                .map_err(|e| LocatedError::at(e, Argument::Polygons, start.saturating_add(k)))?,
        );
    }
    Ok(())
}

/// An error met while filling row `i` (after [`check`]): the visibility
/// hook's value for a pair of receiver `i`, or that pair's quadrature.
fn in_row(e: Error, i: usize) -> LocatedError {
    let argument = match e {
        Error::InvalidVisibility => Argument::Visibility,
        _ => Argument::Polygons,
    };
    LocatedError::at(e, argument, i)
}

/// The entries of rows `tile` (a sub-range of `rows`), each unordered pair
/// once: entry `(i, j)` for `i ∈ tile`, and with it `(j, i)` when `j ∈
/// rows` (then `(i, j)` for `j < i` in `rows` was written with row `j`).
/// A pair is always computed from its lower index to its higher one, so
/// the values do not depend on the rows asked for. `put(i, j, F)` stores
/// an entry.
fn fill_tile<P: AsRef<[Vec3]>>(
    polygons: &[P],
    tile: Range<usize>,
    rows: &Range<usize>,
    tolerance: &Tolerance,
    visibility: &mut impl FnMut(usize, usize) -> f32,
    put: &mut impl FnMut(usize, usize, f32),
) -> Result<MatrixSummary, LocatedError> {
    let n = polygons.len();
    let mut summary = MatrixSummary::default();
    let mut mine = [None; TILE];
    prepare(polygons, tile.clone(), &mut mine)?;
    let mut theirs = [None; TILE];
    let mut receiver = Receiver::EMPTY;
    let mut sources = [Source::EMPTY; TILE];
    let mut from = 0_usize;
    while from < n {
        let to = from.saturating_add(TILE).min(n);
        let columns = from..to;
        from = to;
        // Columns wholly in `rows` and before the tile were written with
        // their own rows.
        if columns.end <= tile.start && columns.start >= rows.start {
            continue;
        }
        if columns == tile {
            // The tile's own columns: its rows' patches, already prepared.
            theirs = mine;
        } else {
            prepare(polygons, columns.clone(), &mut theirs)?;
        }
        for s in sources.iter_mut() {
            s.clear();
        }
        for (i, a) in tile.clone().zip(mine.iter()) {
            let Some(a) = a else {
                return Err(LocatedError::whole(Error::RowRange, Argument::Rows));
            };
            receiver.clear();
            // The pair's receiver is its lower index's patch: `a` for the
            // columns after `i`, so the points it keeps serve those.
            for ((j, b), source) in columns.clone().zip(theirs.iter()).zip(sources.iter_mut()) {
                let Some(b) = b else {
                    return Err(LocatedError::whole(Error::RowRange, Argument::Rows));
                };
                let both = rows.contains(&j);
                if j == i {
                    put(i, i, 0.0);
                    summary.culled = summary.culled.saturating_add(1);
                    continue;
                }
                if both && j < i {
                    continue;
                }
                let entries = if both { 2 } else { 1 };
                let Some(facing) = a.facing(b) else {
                    put(i, j, 0.0);
                    if both {
                        put(j, i, 0.0);
                    }
                    summary.culled = summary.culled.saturating_add(entries);
                    continue;
                };
                let vij = visible(visibility(i, j)).map_err(|e| in_row(e, i))?;
                let vji = if both {
                    visible(visibility(j, i)).map_err(|e| in_row(e, j))?
                } else {
                    0.0
                };
                if vij == 0.0 && vji == 0.0 {
                    put(i, j, 0.0);
                    if both {
                        put(j, i, 0.0);
                    }
                    summary.occluded = summary.occluded.saturating_add(entries);
                    continue;
                }
                let flipped = Facing {
                    a_over_b: facing.b_over_a,
                    b_over_a: facing.a_over_b,
                };
                // The other direction by reciprocity, or directly where the
                // area ratio leaves the range of f32 (a polygon of subnormal
                // area beside a finite one: `0 · ∞`).
                let (fij, fji) = if i < j {
                    let f = pair(a, b, facing, &mut receiver, source, tolerance)
                        .map_err(|e| in_row(e, i))?;
                    let r = f.reciprocal(a.area_ratio(b));
                    let r = if r.is_finite() {
                        r
                    } else {
                        let (mut other, mut none) = (Receiver::EMPTY, Source::EMPTY);
                        pair(b, a, flipped, &mut other, &mut none, tolerance)
                            .map_err(|e| in_row(e, j))?
                    };
                    (f, r)
                } else {
                    let (mut other, mut none) = (Receiver::EMPTY, Source::EMPTY);
                    let f = pair(b, a, flipped, &mut other, &mut none, tolerance)
                        .map_err(|e| in_row(e, i))?;
                    let r = f.reciprocal(b.area_ratio(a));
                    let r = if r.is_finite() {
                        r
                    } else {
                        pair(a, b, facing, &mut receiver, source, tolerance)
                            .map_err(|e| in_row(e, i))?
                    };
                    (r, f)
                };
                summary = summary.merge(record(put, i, j, fij, vij));
                if both {
                    summary = summary.merge(record(put, j, i, fji, vji));
                }
                // The pair's cost once.
                summary.evaluations = summary.evaluations.saturating_sub(if both {
                    u64::from(fij.evaluations)
                } else {
                    0
                });
                summary.kernel_evaluations = summary.kernel_evaluations.saturating_sub(if both {
                    u64::from(fij.kernels)
                } else {
                    0
                });
            }
        }
    }
    Ok(summary)
}

/// A hook's visible fraction, checked.
fn visible(v: f32) -> Result<f32, Error> {
    if (0.0..=1.0).contains(&v) {
        Ok(v)
    } else {
        Err(Error::InvalidVisibility)
    }
}

/// Stores entry `(i, j) = vis · F` and what it adds to the summary.
fn record(
    put: &mut impl FnMut(usize, usize, f32),
    i: usize,
    j: usize,
    f: PairValue,
    vis: f32,
) -> MatrixSummary {
    let mut s = MatrixSummary {
        evaluations: u64::from(f.evaluations),
        kernel_evaluations: u64::from(f.kernels),
        ..MatrixSummary::default()
    };
    if vis == 0.0 {
        put(i, j, 0.0);
        s.occluded = 1;
        return s;
    }
    put(i, j, f.value * vis);
    if !f.converged {
        s.unconverged = 1;
    }
    if f.value > 0.0 {
        s.max_relative_error = f.error / f.value;
    }
    s
}

/// The rows of the view-factor matrix, all of them, on every core
/// (feature `rayon`): the entries of [`view_factor_rows`] over `0..N`
/// (bit for bit), one task per tile of rows, each unordered pair once.
/// Needs `N²` floats of scratch on the heap (the only allocation, in this
/// `std` feature).
///
/// # Errors
///
/// Those of [`view_factor_rows`] (one of them, if several rows fail); on
/// any error every entry of `matrix` is set to `0.0`.
#[cfg(feature = "rayon")]
pub fn view_factor_matrix_par<P, V>(
    polygons: &[P],
    matrix: &mut [f32],
    tolerance: &Tolerance,
    visibility: V,
) -> Result<MatrixSummary, LocatedError>
where
    P: AsRef<[Vec3]> + Sync,
    V: Fn(usize, usize) -> f32 + Sync,
{
    let n = polygons.len();
    let result = matrix_par(polygons, matrix, tolerance, &visibility);
    if result.is_err() {
        clear(n, &(0..n), matrix);
    }
    result
}

/// [`view_factor_matrix_par`] but for the clearing on an error.
#[cfg(feature = "rayon")]
fn matrix_par<P, V>(
    polygons: &[P],
    matrix: &mut [f32],
    tolerance: &Tolerance,
    visibility: &V,
) -> Result<MatrixSummary, LocatedError>
where
    P: AsRef<[Vec3]> + Sync,
    V: Fn(usize, usize) -> f32 + Sync,
{
    use rayon::prelude::*;
    let n = polygons.len();
    check(polygons, &(0..n), matrix.len(), tolerance)?;
    if n == 0 {
        return Ok(MatrixSummary::default());
    }
    // lower[i·N + j], j > i: the entry (j, i), written by row i's tile.
    let mut lower = alloc::vec![0.0_f32; matrix.len()];
    let band = n.saturating_mul(TILE);
    let summary = matrix
        .par_chunks_mut(band)
        .zip(lower.par_chunks_mut(band))
        .enumerate()
        .map(|(t, (mine, low))| {
            let start = t.saturating_mul(TILE);
            let tile = start..start.saturating_add(TILE).min(n);
            let mut put = |i: usize, j: usize, f: f32| {
                // Upper entries (and the diagonal) are the tile's own; a
                // lower one `(i, j)`, `i > j`, waits in `lower` at (j, i).
                let slot = if i <= j {
                    mine.get_mut((i - start).saturating_mul(n).saturating_add(j))
                } else {
                    low.get_mut(j.saturating_sub(start).saturating_mul(n).saturating_add(i))
                };
                if let Some(s) = slot {
                    *s = f;
                }
            };
            fill_tile(
                polygons,
                tile.clone(),
                &(0..n),
                tolerance,
                &mut |a, b| visibility(a, b),
                &mut put,
            )
        })
        .try_reduce(MatrixSummary::default, |a, b| Ok(a.merge(b)))?;
    matrix.par_chunks_mut(n).enumerate().for_each(|(i, row)| {
        for (j, x) in row.iter_mut().enumerate().take(i) {
            if let Some(&f) = lower.get(j.saturating_mul(n).saturating_add(i)) {
                *x = f;
            }
        }
    });
    Ok(summary)
}

/// How far a filled matrix is from the identities of an enclosure.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct MatrixReport {
    /// The smallest row sum `Σⱼ F(i → j)`, and its row.
    pub min_row_sum: f32,
    /// The row of `min_row_sum`.
    pub min_row: usize,
    /// The largest row sum, and its row.
    pub max_row_sum: f32,
    /// The row of `max_row_sum`.
    pub max_row: usize,
    /// The largest reciprocity error
    /// `|A_i F_ij − A_j F_ji| / max(A_i F_ij, A_j F_ji)` over the pairs
    /// with either entry non-zero (0 when there are none).
    pub max_reciprocity_error: f32,
    /// The pair `(i, j)`, `i < j`, of `max_reciprocity_error`.
    pub reciprocity_pair: (usize, usize),
    /// The rows that sum to exactly 0: polygons that see nothing. In a
    /// closed set every row sums to 1, so a zero row there is a polygon
    /// turned the wrong way (its front out of the room); a whole matrix of
    /// zeros (`zero_rows == N`) is a set wound with its fronts out of the
    /// solid, as modelling tools export a closed mesh. Turn it over with
    /// [`reverse_winding`](crate::reverse_winding).
    pub zero_rows: usize,
    /// The first row of `zero_rows`, if any.
    pub first_zero_row: Option<usize>,
    /// The largest diagonal entry `F(i → i)`. Every polygon the crate
    /// accepts is planar (within
    /// [`PLANARITY_TOLERANCE`](crate::PLANARITY_TOLERANCE)) and does not
    /// see itself, so anything but 0 here is an error in the matrix.
    pub max_diagonal: f32,
    /// The row of `max_diagonal`.
    pub diagonal_row: usize,
}

impl MatrixReport {
    /// Whether the matrix passes the identities of a closed enclosure
    /// within `tolerance`: every row sum within `tolerance` of 1,
    /// reciprocity errors at most `tolerance`, a zero diagonal (and hence
    /// no zero rows). `false` for an open set, whose rows sum below 1 by
    /// what escapes, and for a NaN `tolerance`.
    ///
    /// ```
    /// use formfactor::{matrix_report, reverse_winding, view_factor_matrix, Vec3};
    /// let v = |x, y, z| Vec3::new(x, y, z);
    /// // A unit cube as modelling tools export it: counter-clockwise seen
    /// // from outside, fronts out of the solid.
    /// let mut cube = [
    ///     [v(0., 0., 0.), v(0., 1., 0.), v(1., 1., 0.), v(1., 0., 0.)], // floor
    ///     [v(0., 0., 1.), v(1., 0., 1.), v(1., 1., 1.), v(0., 1., 1.)], // ceiling
    ///     [v(0., 0., 0.), v(1., 0., 0.), v(1., 0., 1.), v(0., 0., 1.)], // y = 0
    ///     [v(0., 1., 0.), v(0., 1., 1.), v(1., 1., 1.), v(1., 1., 0.)], // y = 1
    ///     [v(0., 0., 0.), v(0., 0., 1.), v(0., 1., 1.), v(0., 1., 0.)], // x = 0
    ///     [v(1., 0., 0.), v(1., 1., 0.), v(1., 1., 1.), v(1., 0., 1.)], // x = 1
    /// ];
    /// let mut f = [0.0_f32; 36];
    /// view_factor_matrix(&cube, &mut f)?;
    /// let report = matrix_report(&cube, &f)?;
    /// assert_eq!(report.zero_rows, 6); // every pair culled: all zeros
    /// assert!(!report.is_enclosure(1e-3));
    /// reverse_winding(&mut cube); // fronts into the room
    /// view_factor_matrix(&cube, &mut f)?;
    /// let report = matrix_report(&cube, &f)?;
    /// assert_eq!(report.zero_rows, 0);
    /// assert!(report.is_enclosure(1e-4));
    /// # Ok::<(), formfactor::LocatedError>(())
    /// ```
    pub fn is_enclosure(&self, tolerance: f32) -> bool {
        (self.min_row_sum - 1.0).abs() <= tolerance
            && (self.max_row_sum - 1.0).abs() <= tolerance
            && self.max_reciprocity_error <= tolerance
            && self.max_diagonal == 0.0
    }
}

/// The row sums and the reciprocity of a filled view-factor matrix, and
/// the signs of a set turned the wrong way.
///
/// ```text
/// row sum    Σⱼ F(i → j)                  (1 for a closed enclosure)
/// reciprocity  |A_i F_ij − A_j F_ji| / max(A_i F_ij, A_j F_ji)   (0)
/// zero rows    rows with Σⱼ F(i → j) = 0   (none in an enclosure)
/// diagonal     F(i → i)                    (0: planar polygons)
/// ```
///
/// [`MatrixReport::is_enclosure`] checks them all at once. Entries are only
/// read, so the report costs `O(N²)` plus the `N` polygon checks, each
/// linear in its vertex count.
///
/// # My matrix is all zeros
///
/// Every pair was culled: each polygon lies behind the others' fronts.
/// That is a closed set wound with its fronts out of the solid, the way
/// modelling tools export a closed mesh (counter-clockwise seen from
/// outside). The crate's front is the side from which the vertices run
/// counter-clockwise, and a room's walls must face into the room. The
/// report shows it as `zero_rows == N`; [`reverse_winding`](crate::reverse_winding)
/// turns the whole set over in place (or `polygon.reverse()` on one
/// polygon), and the matrix then sums to 1 by rows (the example of
/// [`MatrixReport::is_enclosure`]). A single zero row is one polygon
/// turned over, or one that sees nothing.
///
/// `A_i` is polygon `i`'s area (its Newell vector area's length, computed
/// without overflow: areas are compared as mantissa and power of two).
/// Row sums are compensated (Neumaier) sums.
///
/// # Errors
///
/// A [`LocatedError`]: [`Error::MatrixSize`] in [`Argument::Matrix`]
/// unless `matrix.len() == N²`, then those of
/// [`polygon_normal`](crate::polygon_normal) but simplicity for the first
/// invalid polygon `i` ([`Argument::Polygons`], index `i`), and
/// [`Error::OutOfRange`] for the first entry outside `[0, 1]` or NaN
/// ([`Argument::Matrix`], index `i · N + j`).
pub fn matrix_report<P: AsRef<[Vec3]>>(
    polygons: &[P],
    matrix: &[f32],
) -> Result<MatrixReport, LocatedError> {
    let n = polygons.len();
    if n.checked_mul(n) != Some(matrix.len()) {
        return Err(LocatedError::whole(Error::MatrixSize, Argument::Matrix));
    }
    check_polygons(polygons)?;
    if let Some(k) = matrix.iter().position(|f| !(0.0..=1.0).contains(f)) {
        return Err(LocatedError::at(Error::OutOfRange, Argument::Matrix, k));
    }
    let mut report = MatrixReport {
        min_row_sum: f32::INFINITY,
        min_row: 0,
        max_row_sum: f32::NEG_INFINITY,
        max_row: 0,
        max_reciprocity_error: 0.0,
        reciprocity_pair: (0, 0),
        zero_rows: 0,
        first_zero_row: None,
        max_diagonal: 0.0,
        diagonal_row: 0,
    };
    if n == 0 {
        report.min_row_sum = 0.0;
        report.max_row_sum = 0.0;
        return Ok(report);
    }
    for (i, row) in matrix.chunks_exact(n).enumerate() {
        let (mut s, mut c) = (0.0_f32, 0.0_f32);
        for &x in row {
            let t = s + x;
            c += if s.abs() >= x.abs() {
                (s - t) + x
            } else {
                (x - t) + s
            };
            s = t;
        }
        let sum = s + c;
        if sum == 0.0 {
            report.zero_rows = report.zero_rows.saturating_add(1);
            report.first_zero_row = report.first_zero_row.or(Some(i));
        }
        let d = row.get(i).copied().unwrap_or(0.0);
        if d > report.max_diagonal {
            (report.max_diagonal, report.diagonal_row) = (d, i);
        }
        if sum < report.min_row_sum {
            (report.min_row_sum, report.min_row) = (sum, i);
        }
        if sum > report.max_row_sum {
            (report.max_row_sum, report.max_row) = (sum, i);
        }
    }
    for (i, a) in polygons.iter().enumerate() {
        let (ma, ea) = area(a.as_ref());
        for (j, b) in polygons.iter().enumerate().skip(i.saturating_add(1)) {
            let (mb, eb) = area(b.as_ref());
            let fij = matrix.get(i.saturating_mul(n).saturating_add(j)).copied();
            let fji = matrix.get(j.saturating_mul(n).saturating_add(i)).copied();
            let (Some(fij), Some(fji)) = (fij, fji) else {
                continue;
            };
            // A_i F_ij and A_j F_ji, both scaled by 2^-max(ea, eb).
            let e = ea.max(eb);
            let x = mul_pow2(ma * fij, ea.saturating_sub(e));
            let y = mul_pow2(mb * fji, eb.saturating_sub(e));
            let big = x.max(y);
            if big > 0.0 {
                let r = (x - y).abs() / big;
                if r > report.max_reciprocity_error {
                    report.max_reciprocity_error = r;
                    report.reciprocity_pair = (i, j);
                }
            }
        }
    }
    Ok(report)
}
