//! Clipping a polygon to a half-space (Sutherland–Hodgman against one
//! plane: I. E. Sutherland and G. W. Hodgman, "Reentrant polygon clipping",
//! CACM 17(1), 1974).

use heapless::Vec as HVec;

use crate::error::Error;
use crate::math::Libm;
use crate::plane::check_vertices;
use crate::scale::unit;
use crate::vec3::Vec3;

/// Clips a polygon to the closed half-space `n · (v − plane_point) ≥ 0`.
///
/// ```text
/// keep v  ⇔  n · (v − plane_point) ≥ 0
/// an edge a→b crossing the plane is cut at  x = a + t (b − a),
///     t = h_a / (h_a − h_b),  h = n · (v − plane_point)
/// ```
///
/// The output keeps the input's vertex order, starting from the first kept
/// vertex (and so its winding and front side); a polygon wholly in front
/// comes back unchanged. `point_to_polygon` does not need this function: it streams the
/// same clip into its sum. This is for callers that want the clipped
/// polygon itself, for instance to draw or subdivide it.
///
/// # Conventions
///
/// `plane_normal` points into the kept half-space and need not be unit
/// length. Vertices exactly on the plane are kept. Each cut point is
/// interpolated from the edge's kept endpoint, and lies on the plane to
/// within rounding: `|n̂ · (x − plane_point)|` is at most a few ulp of the
/// edge's coordinates (the tests check `1e-5 · (|a − p| + |b − p|)`).
///
/// For a convex input the output is convex with at most one more vertex
/// than the input. For a non-convex input crossing the plane several times
/// the output is one polygon whose parts are joined along the plane (the
/// contour of the clipped region, as Sutherland–Hodgman produces it), with
/// up to `1.5 ×` the input's vertex count. The output may have fewer than
/// three vertices (empty when the polygon is wholly behind).
///
/// # Errors
///
/// [`Error::TooFewVertices`] for fewer than three vertices,
/// [`Error::NonFinite`] for a NaN or infinite input, [`Error::ZeroNormal`]
/// for a zero `plane_normal`, and [`Error::CapacityExceeded`] when the
/// output needs more than `N` vertices (never a silent truncation).
///
/// # Cost
///
/// Linear in the vertex count `n`: two passes over the vertices (the
/// finiteness and overflow checks, then the clip), one height per vertex
/// and one interpolation per crossing edge; the output, at most `N`
/// vertices (`1.5 n` at most for any input), lives in the returned
/// `heapless::Vec`.
///
/// # Example
///
/// ```
/// use formfactor::{clip_polygon, Vec3};
/// let square = [
///     Vec3::new(0.0, 0.0, -1.0),
///     Vec3::new(1.0, 0.0, -1.0),
///     Vec3::new(1.0, 0.0, 1.0),
///     Vec3::new(0.0, 0.0, 1.0),
/// ];
/// let upper = clip_polygon::<8>(&square, Vec3::ZERO, Vec3::Z)?;
/// assert_eq!(upper.len(), 4);
/// assert!(upper.iter().all(|v| v.z >= 0.0));
/// # Ok::<(), formfactor::Error>(())
/// ```
pub fn clip_polygon<const N: usize>(
    vertices: &[Vec3],
    plane_point: Vec3,
    plane_normal: Vec3,
) -> Result<HVec<Vec3, N>, Error> {
    check_vertices(vertices)?;
    if !plane_point.is_finite() || !plane_normal.is_finite() {
        return Err(Error::NonFinite);
    }
    let n = unit::<Libm>(plane_normal).ok_or(Error::ZeroNormal)?;
    // Prescale only if some difference of coordinates overflows (a prescale
    // would round subnormal coordinates, and with them small heights).
    let next = vertices.iter().skip(1).chain(vertices.iter().take(1));
    // The difference of two heights must not overflow either, hence the
    // bound of f32::MAX / 2 on each; 2^-3 keeps every height below that for
    // any finite input (|n · (v − p)| ≤ √3 · 2 · f32::MAX / 8).
    let overflows = vertices
        .iter()
        .zip(next)
        .any(|(&a, &b)| !(n.dot(a - plane_point).abs() <= 1.0e38) || !(b - a).is_finite());
    let pre = if overflows { -3 } else { 0 };
    let p = plane_point.scaled_by_pow2(pre);
    let height = |v: Vec3| n.dot(v - p);
    let back = pre.saturating_neg();

    let mut out: HVec<Vec3, N> = HVec::new();
    let mut push = |v: Vec3| out.push(v).map_err(|_| Error::CapacityExceeded);
    let pairs = vertices
        .iter()
        .zip(vertices.iter().skip(1).chain(vertices.iter().take(1)));
    for (&a0, &b0) in pairs {
        let (a, b) = (a0.scaled_by_pow2(pre), b0.scaled_by_pow2(pre));
        let (ha, hb) = (height(a), height(b));
        let (a_in, b_in) = (ha >= 0.0, hb >= 0.0);
        if a_in {
            push(a0)?;
        }
        if a_in != b_in {
            // Interpolate from the kept endpoint.
            let x = if a_in {
                a + (b - a) * (ha / (ha - hb))
            } else {
                b + (a - b) * (hb / (hb - ha))
            };
            push(x.scaled_by_pow2(back))?;
        }
    }
    Ok(out)
}
