//! The crate's error type.

use core::fmt;

/// Why an input has no meaningful form factor.
///
/// Every function of the crate either returns a finite result or one of
/// these. Configurations that are merely dark (a surface facing away, a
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
    /// The receiving point coincides with the source point or the disk
    /// centre, where the kernel is singular.
    CoincidentPoints,
    /// A disk area is negative.
    NegativeArea,
    /// A disk radius is negative.
    NegativeRadius,
    /// A polygon has fewer than three vertices.
    TooFewVertices,
    /// A polygon's vertices enclose no area (they are coincident or
    /// collinear, or the signed areas of its loops cancel).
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
    /// The point kernel is larger than `f32::MAX` (the two points are
    /// closer than about `1e-19` in the caller's units).
    Overflow,
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Error::NonFinite => "input is NaN or infinite",
            Error::ZeroNormal => "normal vector is zero",
            Error::CoincidentPoints => "receiving point coincides with the source point",
            Error::NegativeArea => "area is negative",
            Error::NegativeRadius => "radius is negative",
            Error::TooFewVertices => "polygon has fewer than three vertices",
            Error::ZeroArea => "polygon has zero area",
            Error::NonPlanar => "polygon is not planar within tolerance",
            Error::CapacityExceeded => "clipped polygon exceeds the output capacity",
            Error::InvalidVisibility => "visible fraction is outside [0, 1]",
            Error::OutOfRange => "form factor is outside [0, 1]",
            Error::ZeroSubdivisions => "zero subdivisions asked for",
            Error::Overflow => "kernel value exceeds f32::MAX",
        })
    }
}

impl core::error::Error for Error {}
