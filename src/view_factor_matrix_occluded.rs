//! The view-factor matrix of a set of polygons that block each other's
//! views (a non-convex room, a box inside a room), with optional
//! obstruction-only occluders.

use crate::cull::pair_is_culled;
use crate::error::{Argument, Error, LocatedError};
use crate::math::Libm;
use crate::occluded::Occluders;
use crate::patch::area;
use crate::plane::polygon_normal;
use crate::polygon_to_polygon::{Estimate, Tolerance, polygon_to_polygon_with};
use crate::polygon_to_polygon_occluded::polygon_to_polygon_occluded_with;
use crate::scale::mul_pow2;
use crate::vec3::Vec3;
use crate::view_factor_matrix::{MatrixSummary, view_factor_rows};

/// The most occluders kept for one pair after the shaft test; a pair with
/// more candidates is integrated against all of them.
const CANDIDATES: usize = 256;

/// The view-factor matrix of a set of polygons in which every polygon
/// blocks the views of every other pair, at [`Tolerance::DEFAULT`].
///
/// ```text
/// matrix[i · N + j] = F(i → j) with every polygon k ≠ i, j as an occluder
/// ```
///
/// [`view_factor_matrix_occluded_with`] without extra occluders.
///
/// # Errors
///
/// Those of [`view_factor_matrix_occluded_with`].
///
/// # Example
///
/// ```
/// use formfactor::{matrix_report, view_factor_matrix_occluded, Vec3};
/// let v = Vec3::new;
/// // Floor and ceiling of a unit cube, and a plate between them, facing down.
/// let floor = [v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(1.0, 1.0, 0.0), v(0.0, 1.0, 0.0)];
/// let ceiling = [v(0.0, 0.0, 1.0), v(0.0, 1.0, 1.0), v(1.0, 1.0, 1.0), v(1.0, 0.0, 1.0)];
/// let plate = [v(0.3, 0.3, 0.5), v(0.3, 0.7, 0.5), v(0.7, 0.7, 0.5), v(0.7, 0.3, 0.5)];
/// let set = [&floor[..], &ceiling[..], &plate[..]];
/// let mut f = [0.0_f32; 9];
/// view_factor_matrix_occluded(&set, &mut f)?;
/// assert!(f[1] < 0.199_824_9); // the plate hides part of the ceiling
/// let report = matrix_report(&set, &f)?;
/// assert!(report.max_reciprocity_error < 1e-5);
/// # Ok::<(), formfactor::Error>(())
/// ```
pub fn view_factor_matrix_occluded<P: AsRef<[Vec3]>>(
    polygons: &[P],
    matrix: &mut [f32],
) -> Result<MatrixSummary, LocatedError> {
    view_factor_matrix_occluded_with::<P, P>(polygons, &[], matrix, &Tolerance::DEFAULT)
}

/// The view-factor matrix of a set of polygons that block each other's
/// views, with extra occluders that are not patches (obstruction-only
/// surfaces: they block, but have no row or column).
///
/// ```text
/// matrix[i · N + j] = F(i → j) occluded by { polygons[k] : k ≠ i, j } ∪ extra
///     = 0 exactly where pair_is_culled(i, j)
/// ```
///
/// Per pair, the occluders are first tested against the pair's shaft
/// (the convex hull of the two polygons): one that its own plane, either
/// polygon's plane, or a plane through an edge of one polygon and a vertex
/// of the other separates from both polygons cannot block, and is left
/// out. The pairs with no occluder left are computed by
/// [`view_factor_rows`](crate::view_factor_rows) exactly as in
/// [`view_factor_matrix`](crate::view_factor_matrix) (its pair rules,
/// each unordered pair once); the others by
/// [`polygon_to_polygon_occluded_with`] over the ones left, from the lower
/// index to the higher, the other direction by reciprocity
/// `F(j → i) = F(i → j) A_i / A_j` (exact for the occluded factor: the
/// same double integral), so reciprocity holds to rounding by
/// construction and the rows are the check. In the summary, `occluded`
/// counts the ordered pairs integrated with occluders, `evaluations`
/// their point evaluations.
///
/// # Errors
///
/// In this order: [`Error::MatrixSize`] unless `matrix.len() == N²`; the
/// errors of [`polygon_normal`](crate::polygon_normal) for the first
/// invalid polygon; [`Error::InvalidTolerance`]; then those of the pairs'
/// quadratures ([`polygon_to_polygon_occluded_with`] for the pair
/// `(i, j)`), located at the polygon they name: the receiver
/// `polygons[i]`, the source `polygons[j]`, the occluder `polygons[k]` or
/// `extra[k]` ([`Argument::Extra`]: an extra occluder is checked only
/// where it is in view), and the row `polygons[i]` for an error of the
/// pair's tolerance or of the receiver's triangulation. Every error is a
/// [`LocatedError`]. On any error every entry of
/// `matrix` is set to `0.0`, as [`view_factor_rows`](crate::view_factor_rows)
/// does: a failed call never leaves part of a result.
pub fn view_factor_matrix_occluded_with<P: AsRef<[Vec3]>, Q: AsRef<[Vec3]>>(
    polygons: &[P],
    extra: &[Q],
    matrix: &mut [f32],
    tolerance: &Tolerance,
) -> Result<MatrixSummary, LocatedError> {
    let result = fill(polygons, extra, matrix, tolerance);
    if result.is_err() {
        matrix.fill(0.0);
    }
    result
}

/// [`view_factor_matrix_occluded_with`] but for the clearing on an error.
fn fill<P: AsRef<[Vec3]>, Q: AsRef<[Vec3]>>(
    polygons: &[P],
    extra: &[Q],
    matrix: &mut [f32],
    tolerance: &Tolerance,
) -> Result<MatrixSummary, LocatedError> {
    let n = polygons.len();
    if n.checked_mul(n) != Some(matrix.len()) {
        return Err(LocatedError::whole(Error::MatrixSize, Argument::Matrix));
    }
    for (i, p) in polygons.iter().enumerate() {
        polygon_normal::<Libm>(p.as_ref())
            .map_err(|e| LocatedError::at(e, Argument::Polygons, i))?;
    }
    if !(tolerance.relative > 0.0 && tolerance.relative.is_finite())
        || tolerance.max_evaluations == 0
    {
        return Err(LocatedError::whole(
            Error::InvalidTolerance,
            Argument::Tolerance,
        ));
    }
    // Every pair without an occluder in its shaft exactly as in
    // `view_factor_matrix` (its fast pair rules, each unordered pair once);
    // the others set to 0 there and computed below.
    let mut summary = view_factor_rows(polygons, 0..n, matrix, tolerance, |i, j| {
        if has_occluder(polygons, extra, i, j) {
            0.0
        } else {
            1.0
        }
    })?;
    for i in 0..n {
        for j in i + 1..n {
            let (Some(receiver), Some(source)) = (polygons.get(i), polygons.get(j)) else {
                continue;
            };
            let (receiver, source) = (receiver.as_ref(), source.as_ref());
            if pair_is_culled(receiver, source).map_err(|e| locate(e, n, i, j))?
                || !has_occluder(polygons, extra, i, j)
            {
                continue;
            }
            let e = pair(polygons, extra, i, j, receiver, source, tolerance)
                .map_err(|e| locate(e, n, i, j))?;
            // F(j → i) = F(i → j) A_i / A_j (exact for the occluded
            // factor too: the same double integral).
            let ((ma, ea), (mb, eb)) = (area(receiver), area(source));
            let ratio = mul_pow2(ma / mb, ea.saturating_sub(eb));
            if let Some(x) = matrix.get_mut(i * n + j) {
                *x = e.value;
            }
            let reciprocal = (e.value * ratio).clamp(0.0, 1.0);
            // Directly where the area ratio leaves the range of f32 (a
            // polygon of subnormal area beside a finite one: `0 · ∞`).
            let back = if reciprocal.is_finite() {
                reciprocal
            } else {
                let b = pair(polygons, extra, j, i, source, receiver, tolerance)
                    .map_err(|e| locate(e, n, j, i))?;
                summary.evaluations = summary.evaluations.saturating_add(u64::from(b.evaluations));
                b.value
            };
            if let Some(x) = matrix.get_mut(j * n + i) {
                *x = back;
            }
            summary.evaluations = summary.evaluations.saturating_add(u64::from(e.evaluations));
            if !e.converged {
                summary.unconverged = summary.unconverged.saturating_add(2);
            }
            if e.value > 0.0 {
                summary.max_relative_error = summary.max_relative_error.max(e.error / e.value);
            }
        }
    }
    Ok(summary)
}

/// An error of the pair `(i, j)` (receiver `i`, source `j`) among `n`
/// polygons, located in the matrix's arguments: the receiver, the source,
/// or the occluder (`polygons[k]`, or `extra[k − n]`); the row `i` where
/// the pair's function named no polygon.
fn locate(e: LocatedError, n: usize, i: usize, j: usize) -> LocatedError {
    match (e.argument, e.index) {
        (Argument::Source, _) => LocatedError::at(e.error, Argument::Polygons, j),
        (Argument::Occluders, Some(k)) if k < n => LocatedError::at(e.error, Argument::Polygons, k),
        (Argument::Occluders, Some(k)) => LocatedError::at(e.error, Argument::Extra, k - n),
        _ => LocatedError::at(e.error, Argument::Polygons, i),
    }
}

/// Whether any occluder (a polygon other than `i` and `j`, or an extra
/// one) may reach into the shaft of the pair `(i, j)`.
fn has_occluder<P: AsRef<[Vec3]>, Q: AsRef<[Vec3]>>(
    polygons: &[P],
    extra: &[Q],
    i: usize,
    j: usize,
) -> bool {
    let (Some(r), Some(s)) = (polygons.get(i), polygons.get(j)) else {
        return false;
    };
    let (r, s) = (r.as_ref(), s.as_ref());
    polygons
        .iter()
        .map(AsRef::as_ref)
        .chain(extra.iter().map(AsRef::as_ref))
        .enumerate()
        .any(|(k, o)| k != i && k != j && in_shaft(r, s, o))
}

/// One entry: the occluders in the pair's shaft, then the quadrature.
fn pair<P: AsRef<[Vec3]>, Q: AsRef<[Vec3]>>(
    polygons: &[P],
    extra: &[Q],
    i: usize,
    j: usize,
    receiver: &[Vec3],
    source: &[Vec3],
    tolerance: &Tolerance,
) -> Result<Estimate, LocatedError> {
    let mut kept: heapless::Vec<u32, CANDIDATES> = heapless::Vec::new();
    let mut overflow = false;
    let n = polygons.len();
    let all = polygons
        .iter()
        .map(AsRef::as_ref)
        .chain(extra.iter().map(AsRef::as_ref));
    for (k, o) in all.enumerate() {
        if k == i || k == j || !in_shaft(receiver, source, o) {
            continue;
        }
        // The other side of a two-sided plate (the same vertices, in any
        // order) casts the same shadow: kept once.
        let twin = kept.iter().any(|&c| {
            let c = polygons
                .get(c as usize)
                .map(AsRef::as_ref)
                .or_else(|| extra.get((c as usize).wrapping_sub(n)).map(AsRef::as_ref));
            c.is_some_and(|c| c.len() == o.len() && o.iter().all(|v| c.contains(v)))
        });
        if twin {
            continue;
        }
        if kept.push(k as u32).is_err() {
            overflow = true;
            break;
        }
    }
    if kept.is_empty() {
        return polygon_to_polygon_with(receiver, source, tolerance);
    }
    let set = Picked {
        polygons,
        extra,
        kept: &kept,
        all: overflow,
        skip: (i, j),
    };
    polygon_to_polygon_occluded_with(receiver, source, &set, tolerance)
}

/// The occluders of one pair: those kept by the shaft test (or all but
/// the pair itself, when more were found than kept).
struct Picked<'a, P, Q> {
    polygons: &'a [P],
    extra: &'a [Q],
    kept: &'a [u32],
    all: bool,
    skip: (usize, usize),
}

impl<P: AsRef<[Vec3]>, Q: AsRef<[Vec3]>> Picked<'_, P, Q> {
    fn get(&self, k: usize) -> Option<&[Vec3]> {
        match self.polygons.get(k) {
            Some(p) => Some(p.as_ref()),
            None => self
                .extra
                .get(k.saturating_sub(self.polygons.len()))
                .map(AsRef::as_ref),
        }
    }
}

impl<P: AsRef<[Vec3]>, Q: AsRef<[Vec3]>> Occluders for Picked<'_, P, Q> {
    fn visit_near<F: FnMut(&[Vec3]) -> Result<bool, Error>>(
        &self,
        _lo: Vec3,
        _hi: Vec3,
        mut visit: F,
    ) -> Result<(), Error> {
        if self.all {
            let total = self.polygons.len().saturating_add(self.extra.len());
            for k in (0..total).filter(|&k| k != self.skip.0 && k != self.skip.1) {
                if let Some(o) = self.get(k)
                    && visit(o)?
                {
                    break;
                }
            }
        } else {
            for &k in self.kept {
                if let Some(o) = self.get(k as usize)
                    && visit(o)?
                {
                    break;
                }
            }
        }
        Ok(())
    }
    fn index_of(&self, occluder: &[Vec3]) -> Option<usize> {
        self.polygons.index_of(occluder).or_else(|| {
            self.extra
                .index_of(occluder)
                .map(|k| k.saturating_add(self.polygons.len()))
        })
    }
}

/// Whether `o` may reach into the convex hull of `r` and `s` (false only
/// when a separating plane is found among the polygons' own planes and
/// the planes through an edge of one and a vertex of the other).
fn in_shaft(r: &[Vec3], s: &[Vec3], o: &[Vec3]) -> bool {
    let scale = r
        .iter()
        .chain(s)
        .chain(o)
        .fold(0.0_f32, |m, v| m.max(v.max_abs()));
    let tol = scale * (1.0 / 262_144.0);
    let separates = |a: Vec3, k: Vec3| -> bool {
        let kl = k.max_abs();
        if !(kl > 0.0) {
            return false;
        }
        let t = tol * kl;
        let side = |v: &Vec3| k.dot(*v - a);
        let (mut lo, mut hi) = (f32::INFINITY, f32::NEG_INFINITY);
        for v in r.iter().chain(s) {
            let h = side(v);
            lo = lo.min(h);
            hi = hi.max(h);
        }
        let (mut olo, mut ohi) = (f32::INFINITY, f32::NEG_INFINITY);
        for v in o {
            let h = side(v);
            olo = olo.min(h);
            ohi = ohi.max(h);
        }
        (lo >= -t && ohi <= t) || (hi <= t && olo >= -t)
    };
    // The occluder's own plane (the one that decides for the walls of a
    // convex room: every other patch is in front of it).
    if let Some(&a) = o.first()
        && separates(a, area_vector(o))
    {
        return false;
    }
    for (p, q) in [(r, s), (s, r)] {
        // The polygon's own plane.
        if let Some(&a) = p.first()
            && separates(a, area_vector(p))
        {
            return false;
        }
        for (e, &a) in p.iter().enumerate() {
            let b = p.get(e + 1).or(p.first()).copied().unwrap_or(a);
            for &v in q {
                if separates(a, (b - a).cross(v - a)) {
                    return false;
                }
            }
        }
    }
    true
}

/// Twice the vector area of a polygon, `Σ (v_k − v₀) × (v_{k+1} − v₀)`:
/// its plane's normal, not normalised (the separation test scales by its
/// largest component).
fn area_vector(p: &[Vec3]) -> Vec3 {
    let Some(&first) = p.first() else {
        return Vec3::ZERO;
    };
    p.iter()
        .zip(p.iter().skip(1))
        .fold(Vec3::ZERO, |s, (&a, &b)| s + (a - first).cross(b - first))
}
