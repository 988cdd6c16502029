//! The view-factor matrix of a set of one-sided polygons, and the checks
//! that an enclosure's matrix must pass (row sums, reciprocity).
//!
//! Each entry is [`polygon_to_polygon_with`]; pairs that
//! [`pair_is_culled`] rejects are exactly 0 without quadrature, and the
//! caller's visibility hook scales the others (Cohen & Wallace, *Radiosity
//! and Realistic Image Synthesis*, 1993, ch. 4: the unoccluded factor
//! times a visible fraction). The matrix is the caller's buffer; the rows
//! to fill are the caller's choice, so that rows can be spread over
//! threads, cores or machines by any engine (the `rayon` feature adds one).

use core::ops::Range;

use crate::cull::pair_is_culled;
use crate::error::Error;
use crate::math::Libm;
use crate::plane::polygon_normal;
use crate::polygon_to_polygon::{Tolerance, polygon_to_polygon_with};
use crate::scale::{exponent_of, mul_pow2};
use crate::vec3::Vec3;

/// What filling rows of a matrix cost and reached.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct MatrixSummary {
    /// The [`point_to_polygon`](crate::point_to_polygon) evaluations spent.
    pub evaluations: u64,
    /// Pairs skipped by [`pair_is_culled`] (exact zeros, diagonal included).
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
) -> Result<MatrixSummary, Error> {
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
///     F(i → j) = polygon_to_polygon_with(polygons[i], polygons[j], tolerance)
///     = 0 exactly, without calling vis, where pair_is_culled(i, j)
/// ```
///
/// `matrix` is the whole `N × N` matrix, row-major (`F(i → j)` from `i` to
/// `j`); entries outside `rows` are left as they were. The polygons follow
/// the crate's one-sided convention (the front is the side from which the
/// vertices run counter-clockwise); for a closed room, list every wall so
/// that it runs counter-clockwise seen from inside. `visibility(i, j)` is
/// the caller's visible fraction for the pair (`|_, _| 1.0` for none),
/// called once per pair that is not culled, before its quadrature (a 0
/// skips it). The diagonal is 0: a planar polygon does not see itself.
///
/// # Errors
///
/// In this order: [`Error::MatrixSize`] unless `matrix.len() == N²`;
/// [`Error::RowRange`] for `rows.start > rows.end` or `rows.end > N`;
/// those of [`polygon_to_polygon`](crate::polygon_to_polygon) for the
/// first invalid polygon (every polygon is checked, whatever the rows);
/// [`Error::InvalidTolerance`]; [`Error::InvalidVisibility`] for a hook
/// value outside `[0, 1]` or NaN. On any error the entries this call
/// would fill are set to `0.0` (every entry of `rows`; the whole `matrix`
/// when its size or the row range is wrong), as
/// [`point_to_polygon_many`](crate::point_to_polygon_many) does with its
/// `out`: a failed call never leaves part of a result.
///
/// # Accuracy
///
/// Each entry as [`polygon_to_polygon_with`] (its estimate is in the
/// summary). The six inward faces of a cube and of a 1 × 2 × 3 box give
/// rows summing to 1 within 3e-6 and reciprocity within 3e-6
/// (`cargo test --release --test view_factor_matrix -- --nocapture`).
pub fn view_factor_rows<P: AsRef<[Vec3]>, V: FnMut(usize, usize) -> f32>(
    polygons: &[P],
    rows: Range<usize>,
    matrix: &mut [f32],
    tolerance: &Tolerance,
    mut visibility: V,
) -> Result<MatrixSummary, Error> {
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
) -> Result<MatrixSummary, Error> {
    let n = polygons.len();
    check(polygons, rows, matrix.len(), tolerance)?;
    let mut summary = MatrixSummary::default();
    for (i, row) in matrix.chunks_exact_mut(n.max(1)).enumerate() {
        if rows.contains(&i) {
            summary = summary.merge(fill_row(polygons, i, row, tolerance, visibility)?);
        }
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

/// The checks of [`view_factor_rows`], in its order.
fn check<P: AsRef<[Vec3]>>(
    polygons: &[P],
    rows: &Range<usize>,
    len: usize,
    tolerance: &Tolerance,
) -> Result<(), Error> {
    let n = polygons.len();
    if n.checked_mul(n) != Some(len) {
        return Err(Error::MatrixSize);
    }
    if rows.start > rows.end || rows.end > n {
        return Err(Error::RowRange);
    }
    for p in polygons {
        polygon_normal::<Libm>(p.as_ref())?;
    }
    if !(tolerance.relative > 0.0 && tolerance.relative.is_finite())
        || tolerance.max_evaluations == 0
    {
        return Err(Error::InvalidTolerance);
    }
    Ok(())
}

/// Row `i` of the matrix.
fn fill_row<P: AsRef<[Vec3]>>(
    polygons: &[P],
    i: usize,
    row: &mut [f32],
    tolerance: &Tolerance,
    visibility: &mut impl FnMut(usize, usize) -> f32,
) -> Result<MatrixSummary, Error> {
    let mut summary = MatrixSummary::default();
    let Some(receiver) = polygons.get(i) else {
        return Err(Error::RowRange);
    };
    let receiver = receiver.as_ref();
    for (j, (entry, source)) in row.iter_mut().zip(polygons.iter()).enumerate() {
        let source = source.as_ref();
        *entry = 0.0;
        if i == j || pair_is_culled(receiver, source)? {
            summary.culled = summary.culled.saturating_add(1);
            continue;
        }
        let vis = visibility(i, j);
        if !(0.0..=1.0).contains(&vis) {
            return Err(Error::InvalidVisibility);
        }
        if vis == 0.0 {
            summary.occluded = summary.occluded.saturating_add(1);
            continue;
        }
        let e = polygon_to_polygon_with(receiver, source, tolerance)?;
        *entry = e.value * vis;
        summary.evaluations = summary.evaluations.saturating_add(u64::from(e.evaluations));
        if !e.converged {
            summary.unconverged = summary.unconverged.saturating_add(1);
        }
        if e.value > 0.0 {
            summary.max_relative_error = summary.max_relative_error.max(e.error / e.value);
        }
    }
    Ok(summary)
}

/// The rows of the view-factor matrix, all of them, on every core
/// (feature `rayon`): [`view_factor_rows`] over `0..N`, one task per row.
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
) -> Result<MatrixSummary, Error>
where
    P: AsRef<[Vec3]> + Sync,
    V: Fn(usize, usize) -> f32 + Sync,
{
    use rayon::prelude::*;
    let n = polygons.len();
    let result = check(polygons, &(0..n), matrix.len(), tolerance).and_then(|()| {
        matrix
            .par_chunks_mut(n.max(1))
            .enumerate()
            .map(|(i, row)| fill_row(polygons, i, row, tolerance, &mut |a, b| visibility(a, b)))
            .try_reduce(MatrixSummary::default, |a, b| Ok(a.merge(b)))
    });
    if result.is_err() {
        clear(n, &(0..n), matrix);
    }
    result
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
}

/// The row sums and the reciprocity of a filled view-factor matrix.
///
/// ```text
/// row sum    Σⱼ F(i → j)                  (1 for a closed enclosure)
/// reciprocity  |A_i F_ij − A_j F_ji| / max(A_i F_ij, A_j F_ji)   (0)
/// ```
///
/// `A_i` is polygon `i`'s area (its Newell vector area's length, computed
/// without overflow: areas are compared as mantissa and power of two).
/// Row sums are compensated (Neumaier) sums.
///
/// # Errors
///
/// [`Error::MatrixSize`] unless `matrix.len() == N²`, then those of
/// [`polygon_to_polygon`](crate::polygon_to_polygon) for an invalid
/// polygon, and [`Error::OutOfRange`] for an entry outside `[0, 1]` or
/// NaN.
pub fn matrix_report<P: AsRef<[Vec3]>>(
    polygons: &[P],
    matrix: &[f32],
) -> Result<MatrixReport, Error> {
    let n = polygons.len();
    if n.checked_mul(n) != Some(matrix.len()) {
        return Err(Error::MatrixSize);
    }
    for p in polygons {
        polygon_normal::<Libm>(p.as_ref())?;
    }
    if !matrix.iter().all(|f| (0.0..=1.0).contains(f)) {
        return Err(Error::OutOfRange);
    }
    let mut report = MatrixReport {
        min_row_sum: f32::INFINITY,
        min_row: 0,
        max_row_sum: f32::NEG_INFINITY,
        max_row: 0,
        max_reciprocity_error: 0.0,
        reciprocity_pair: (0, 0),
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

/// A validated polygon's area as `m · 2^e` (`m` of order 1).
fn area(p: &[Vec3]) -> (f32, i32) {
    let Some(&first) = p.first() else {
        return (0.0, 0);
    };
    let extent = p
        .iter()
        .fold(0.0_f32, |m, &v| m.max((v * 0.25 - first * 0.25).max_abs()));
    let k = exponent_of(extent).saturating_neg();
    let q = |v: Vec3| (v * 0.25 - first * 0.25).scaled_by_pow2(k);
    let next = p.iter().skip(1).chain(p.iter().take(1));
    let a2 = p
        .iter()
        .zip(next)
        .fold(Vec3::ZERO, |s, (&a, &b)| s + q(a).cross(q(b)));
    // (v/4 − v₀/4) · 2^k has squared area 2^(2k − 4) times the true one.
    let e = (k.saturating_mul(2).saturating_sub(4)).saturating_neg();
    (0.5 * a2.length(), e)
}
