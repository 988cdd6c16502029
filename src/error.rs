//! The crate's error type.

use core::fmt;

/// Why an input has no meaningful form factor.
///
/// Every function of the crate either returns a finite result or one of
/// these (the functions over many polygons or receivers wrap it in a
/// [`LocatedError`], with the argument and the index it concerns). Configurations that are merely dark (a surface facing away, a
/// source wholly behind the receiver) are not errors: they give `Ok(0.0)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[non_exhaustive]
pub enum Error {
    /// A coordinate, a normal component, an area or another input is NaN
    /// or infinite.
    NonFinite,
    /// A normal vector is zero, so it has no direction.
    ZeroNormal,
    /// The receiving point coincides with the source point
    /// ([`point_to_point`](crate::point_to_point)) or with the disk's
    /// centre ([`point_to_disk`](crate::point_to_disk)), where the kernel
    /// is singular.
    CoincidentPoints,
    /// A disk area is negative.
    NegativeArea,
    /// A disk radius is negative.
    NegativeRadius,
    /// A polygon has fewer than three vertices.
    TooFewVertices,
    /// A polygon's vertices enclose no area (they are coincident or
    /// collinear, or the signed areas of its loops cancel).
    ///
    /// The criterion is the rounding of the crate's own computation, not
    /// an aspect ratio: in a frame scaled by a power of two so that the
    /// polygon's extent (its largest coordinate difference from the first
    /// vertex) lies in `[1, 2)`, the length of the Newell vector area
    /// `Σ qᵢ × qᵢ₊₁` (`qᵢ = vᵢ − v₀`) must exceed both `(n + 3) ε` times the
    /// sum of its products' magnitudes `Σ (|q_y q'_z| + |q_z q'_y| + …)` and
    /// `2⁻¹⁰⁰`. Long strips (a 2·10⁷ × 1 rectangle, or 2⁴⁰ × 2⁻²⁰) are
    /// accepted; so is any polygon whose area the `f32` sum resolves.
    ZeroArea,
    /// A polygon's vertices are farther from their common plane than the
    /// documented tolerance ([`PLANARITY_TOLERANCE`](crate::PLANARITY_TOLERANCE)).
    NonPlanar,
    /// A clipped polygon has more vertices than the output capacity.
    CapacityExceeded,
    /// A visibility hook returned a fraction outside `[0, 1]` or NaN.
    InvalidVisibility,
    /// A form factor passed in is NaN or outside `[0, 1]`.
    OutOfRange,
    /// A sampling density of zero was asked for.
    ZeroSubdivisions,
    /// Two edges of a polygon that are not neighbours cross or touch, or
    /// two neighbours fold back onto each other
    /// ([`polygon_normal`](crate::polygon_normal), the checked way in).
    SelfIntersecting,
    /// More subdivisions were asked for than
    /// [`MAX_SUBDIVISIONS`](crate::MAX_SUBDIVISIONS).
    TooManySubdivisions,
    /// The point kernel is larger than `f32::MAX` (the two points are
    /// closer than about `1e-19` in the caller's units).
    Overflow,
    /// A quadrature tolerance is zero, negative, NaN or infinite, or its
    /// evaluation budget is zero.
    InvalidTolerance,
    /// A view-factor matrix buffer is not `N × N` for `N` polygons.
    MatrixSize,
    /// A range of matrix rows is empty-ended, reversed or reaches past the
    /// last polygon.
    RowRange,
    /// Slices that must match in length do not (a batch's receivers,
    /// normals and output).
    LengthMismatch,
    /// The visible region of an occluded source needs more convex pieces
    /// or vertices than its fixed capacity, or an occluder (or a
    /// non-convex source to be cut into triangles) has more vertices than
    /// the booleans take
    /// ([`point_to_polygon_occluded`](crate::point_to_polygon_occluded)).
    ShadowCapacity,
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Error::NonFinite => "input is NaN or infinite",
            Error::ZeroNormal => "normal vector is zero",
            Error::CoincidentPoints => {
                "receiving point coincides with the source point or the disk centre"
            }
            Error::NegativeArea => "area is negative",
            Error::NegativeRadius => "radius is negative",
            Error::TooFewVertices => "polygon has fewer than three vertices",
            Error::ZeroArea => "polygon has zero area",
            Error::NonPlanar => "polygon is not planar within tolerance",
            Error::CapacityExceeded => "clipped polygon exceeds the output capacity",
            Error::InvalidVisibility => "visible fraction is outside [0, 1]",
            Error::OutOfRange => "form factor is outside [0, 1]",
            Error::ZeroSubdivisions => "zero subdivisions asked for",
            Error::SelfIntersecting => "polygon edges cross or touch (not a simple polygon)",
            Error::TooManySubdivisions => "more subdivisions asked for than MAX_SUBDIVISIONS",
            Error::Overflow => "kernel value exceeds f32::MAX",
            Error::InvalidTolerance => {
                "tolerance is not positive and finite, or the budget is zero"
            }
            Error::MatrixSize => "matrix buffer is not N x N for N polygons",
            Error::RowRange => "row range is reversed or out of bounds",
            Error::LengthMismatch => "slice lengths do not match",
            Error::ShadowCapacity => "visible region exceeds the fixed capacity of its pieces",
        })
    }
}

impl core::error::Error for Error {}

/// An [`Error`] from a function that takes several inputs, with the input
/// it concerns: which argument and, for a slice, which element.
///
/// The functions over many polygons or receivers ([`view_factor_matrix`],
/// [`view_factor_rows`], [`matrix_report`], [`point_to_polygon_many`],
/// [`view_factor_matrix_occluded`], and `view_factor_matrix_par` with the
/// `rayon` feature) return this, so that a bad polygon in a 58-polygon
/// matrix or a bad receiver in a batch of 100 is named without checking
/// each one by hand:
///
/// ```
/// use formfactor::{view_factor_matrix, Argument, Error, LocatedError, Vec3};
/// let v = |x, y, z| Vec3::new(x, y, z);
/// let square = [v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(1.0, 1.0, 0.0), v(0.0, 1.0, 0.0)];
/// let line = [v(0.0, 0.0, 1.0), v(1.0, 0.0, 1.0), v(2.0, 0.0, 1.0)];
/// let mut f = [0.0_f32; 9];
/// let e = view_factor_matrix(&[&square[..], &square[..], &line[..]], &mut f).unwrap_err();
/// assert_eq!(e, LocatedError { error: Error::ZeroArea, argument: Argument::Polygons, index: Some(2) });
/// assert_eq!(e.to_string(), "polygons[2]: polygon has zero area");
/// // `?` into a plain `Error` keeps the cause and drops the place.
/// assert_eq!(Error::from(e), Error::ZeroArea);
/// ```
///
/// So do the functions over two polygons or a polygon and occluders
/// ([`polygon_to_polygon`], [`polygon_to_polygon_with`],
/// [`polygon_to_polygon_in`], [`polygon_to_polygon_occluded`],
/// [`polygon_to_polygon_occluded_with`], [`point_to_polygon_occluded`],
/// [`point_to_polygon_occluded_by`], [`pair_is_culled`],
/// [`is_wholly_behind`], [`OccluderTree::build`]): they name the
/// `receiver`, the `source`, or the occluder `occluders[k]`:
///
/// ```
/// use formfactor::{polygon_to_polygon, Argument, Error, LocatedError, Vec3};
/// let v = |x, y, z| Vec3::new(x, y, z);
/// let floor = [v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(1.0, 1.0, 0.0), v(0.0, 1.0, 0.0)];
/// let bad = [v(0.0, 0.0, 1.0), v(f32::NAN, 1.0, 1.0), v(1.0, 1.0, 1.0)];
/// let e = polygon_to_polygon(&floor, &bad).unwrap_err();
/// assert_eq!(e, LocatedError { error: Error::NonFinite, argument: Argument::Source, index: None });
/// assert_eq!(e.to_string(), "source: input is NaN or infinite");
/// ```
///
/// The functions of one polygon ([`point_to_polygon`], [`polygon_normal`],
/// [`clip_polygon`], [`point_to_polygon_disks`], the [`fast`](crate::fast)
/// module) and of none ([`point_to_point`], [`point_to_disk`]) return
/// the plain [`Error`]: each variant there names its input by kind (a
/// polygon's [`Error::ZeroArea`], a normal's [`Error::ZeroNormal`]); only
/// [`Error::NonFinite`] may be the point, the normal or the polygon, told
/// apart by [`Vec3::is_finite`](crate::Vec3::is_finite) on the one of each.
///
/// [`view_factor_matrix`]: crate::view_factor_matrix
/// [`view_factor_rows`]: crate::view_factor_rows
/// [`view_factor_matrix_occluded`]: crate::view_factor_matrix_occluded
/// [`matrix_report`]: crate::matrix_report
/// [`point_to_polygon_many`]: crate::point_to_polygon_many
/// [`polygon_to_polygon`]: crate::polygon_to_polygon
/// [`polygon_to_polygon_with`]: crate::polygon_to_polygon_with
/// [`polygon_to_polygon_in`]: crate::polygon_to_polygon_in
/// [`polygon_to_polygon_occluded`]: crate::polygon_to_polygon_occluded
/// [`polygon_to_polygon_occluded_with`]: crate::polygon_to_polygon_occluded_with
/// [`point_to_polygon_occluded`]: crate::point_to_polygon_occluded
/// [`point_to_polygon_occluded_by`]: crate::point_to_polygon_occluded_by
/// [`pair_is_culled`]: crate::pair_is_culled
/// [`is_wholly_behind`]: crate::is_wholly_behind
/// [`OccluderTree::build`]: crate::OccluderTree::build
/// [`point_to_polygon`]: crate::point_to_polygon
/// [`polygon_normal`]: crate::polygon_normal
/// [`clip_polygon`]: crate::clip_polygon
/// [`point_to_polygon_disks`]: crate::point_to_polygon_disks
/// [`point_to_point`]: crate::point_to_point
/// [`point_to_disk`]: crate::point_to_disk
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct LocatedError {
    /// What is wrong, as the single-input functions report it.
    pub error: Error,
    /// The argument it is wrong in (named as the function's parameter).
    pub argument: Argument,
    /// The element of that argument, where the fault lies in one element:
    /// `polygons[i]`, `receivers[i]`, `receiver_normals[i]`,
    /// `occluders[k]`, `extra[k]`, the matrix entry `i · N + j` (pair
    /// `(i, j)`), or for the visibility hook the row `i` being filled.
    /// `None` where the fault is the argument as a whole (a length, a
    /// range, a tolerance, a single polygon such as `receiver` or
    /// `source`, an occluder of an [`Occluders`](crate::Occluders) set
    /// that does not tell its index).
    pub index: Option<usize>,
}

/// The argument of a [`LocatedError`]: the parameter of that name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[non_exhaustive]
pub enum Argument {
    /// `polygons`: the polygons of a matrix (index: the polygon).
    Polygons,
    /// `matrix`: its length (no index) or an entry (index `i · N + j`).
    Matrix,
    /// `rows`: the range of rows to fill.
    Rows,
    /// `tolerance`: the quadrature tolerance.
    Tolerance,
    /// `visibility`: the hook's value for a pair `(i, j)` (index: the row
    /// `i`).
    Visibility,
    /// `receivers`: the receiving points of a batch (index: the receiver).
    Receivers,
    /// `receiver_normals`: their normals (index: the normal, 0 for a
    /// shared one; no index for a length mismatch).
    ReceiverNormals,
    /// `vertices`: the source polygon of a batch.
    Vertices,
    /// `out`: the output of a batch (its length).
    Out,
    /// `receiver`: the receiving polygon of a pair, or the receiving point
    /// of [`point_to_polygon_occluded`](crate::point_to_polygon_occluded).
    Receiver,
    /// `receiver_normal`: the receiving point's normal.
    ReceiverNormal,
    /// `source`: the source polygon.
    Source,
    /// `occluders`: the occluders (index: the occluder, where the set
    /// tells it).
    Occluders,
    /// `extra`: the extra occluders of a matrix (index: the occluder).
    Extra,
    /// `polygon`: the polygon tested by
    /// [`is_wholly_behind`](crate::is_wholly_behind).
    Polygon,
    /// `reference`: the polygon whose plane it is tested against.
    Reference,
    /// `nodes`: the node buffer of an [`OccluderTree`](crate::OccluderTree)
    /// (its length).
    Nodes,
}

impl Argument {
    /// The parameter's name, as in the function's signature.
    pub const fn name(self) -> &'static str {
        match self {
            Argument::Polygons => "polygons",
            Argument::Matrix => "matrix",
            Argument::Rows => "rows",
            Argument::Tolerance => "tolerance",
            Argument::Visibility => "visibility",
            Argument::Receivers => "receivers",
            Argument::ReceiverNormals => "receiver_normals",
            Argument::Vertices => "vertices",
            Argument::Out => "out",
            Argument::Receiver => "receiver",
            Argument::ReceiverNormal => "receiver_normal",
            Argument::Source => "source",
            Argument::Occluders => "occluders",
            Argument::Extra => "extra",
            Argument::Polygon => "polygon",
            Argument::Reference => "reference",
            Argument::Nodes => "nodes",
        }
    }
}

impl LocatedError {
    /// `error` in the whole of `argument`.
    pub(crate) const fn whole(error: Error, argument: Argument) -> LocatedError {
        LocatedError {
            error,
            argument,
            index: None,
        }
    }

    /// `error` in element `index` of `argument`.
    pub(crate) const fn at(error: Error, argument: Argument, index: usize) -> LocatedError {
        LocatedError {
            error,
            argument,
            index: Some(index),
        }
    }

    /// `error` in element `index` (where known) of `argument`.
    pub(crate) const fn maybe_at(
        error: Error,
        argument: Argument,
        index: Option<usize>,
    ) -> LocatedError {
        LocatedError {
            error,
            argument,
            index,
        }
    }
}

impl From<LocatedError> for Error {
    fn from(e: LocatedError) -> Error {
        e.error
    }
}

impl fmt::Display for LocatedError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.index {
            Some(i) => write!(f, "{}[{i}]: {}", self.argument.name(), self.error),
            None => write!(f, "{}: {}", self.argument.name(), self.error),
        }
    }
}

impl core::error::Error for LocatedError {
    fn source(&self) -> Option<&(dyn core::error::Error + 'static)> {
        Some(&self.error)
    }
}
