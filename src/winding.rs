//! Turning a set of one-sided polygons over.

use crate::vec3::Vec3;

/// Reverses the vertex order of every polygon of a set, in place: turns
/// each one over, so that its front (the side from which its vertices run
/// counter-clockwise) becomes its back.
///
/// ```text
/// polygons[i] = [v₀, v₁, …, vₙ₋₁]  →  [vₙ₋₁, …, v₁, v₀]
/// ```
///
/// For a closed mesh from a modelling tool, whose faces run
/// counter-clockwise seen from outside (normals out of the solid): the
/// crate's matrix of such a set is all zeros, every pair culled
/// ([`MatrixReport::zero_rows`](crate::MatrixReport::zero_rows) `== N`);
/// after this call the fronts face into the room. For one polygon,
/// `polygon.reverse()` does the same. No allocation; cost linear in the
/// total vertex count; the vertices themselves are not changed, so the
/// polygons keep their validity, area and plane.
///
/// # Example
///
/// ```
/// use formfactor::{polygon_normal, reverse_winding, Vec3};
/// let mut set = [[Vec3::ZERO, Vec3::X, Vec3::Y]];
/// assert_eq!(polygon_normal(&set[0])?, Vec3::Z);
/// reverse_winding(&mut set);
/// assert_eq!(polygon_normal(&set[0])?, -Vec3::Z);
/// # Ok::<(), formfactor::Error>(())
/// ```
pub fn reverse_winding<P: AsMut<[Vec3]>>(polygons: &mut [P]) {
    for p in polygons {
        p.as_mut().reverse();
    }
}
