//! The input of each fuzz target, shared with the seed generator
//! (`examples/seed_corpus.rs`), which writes them with
//! [`Encode`](crate::Encode).
//!
//! Each struct ends in an integer field: `Arbitrary::arbitrary_take_rest`
//! (how libFuzzer's bytes are decoded) fills the last element of a trailing
//! array from the bytes after it, which an exact encoding leaves empty.

use arbitrary::Arbitrary;

use crate::{PoseParams, RawPolygon, Shape};

/// The input of the `point_to_point` target.
#[derive(Arbitrary, Clone, Debug, PartialEq)]
pub struct PointInput {
    /// The receiving point, raw bits (for `differential`: fractions mapped to `[-4, 4)³`).
    pub receiver: [u32; 3],
    /// The receiver's normal, raw bits.
    pub receiver_normal: [u32; 3],
    /// The source point, raw bits.
    pub source: [u32; 3],
    /// The source's normal, raw bits.
    pub source_normal: [u32; 3],
    /// Both points are scaled by `2^(scale % 64)` for the second check.
    pub scale: i8,
    /// Bit `i` (0–2): the source takes the receiver's component `i`, so
    /// near-coincident points, at any magnitude, are common.
    pub share: u8,
}

crate::encode_fields!(PointInput {
    receiver,
    receiver_normal,
    source,
    source_normal,
    scale,
    share
});

/// The input of the `point_to_disk` target.
#[derive(Arbitrary, Clone, Debug, PartialEq)]
pub struct DiskInput {
    /// The receiving point, raw bits (for `differential`: fractions mapped to `[-4, 4)³`).
    pub receiver: [u32; 3],
    /// The receiver's normal, raw bits.
    pub receiver_normal: [u32; 3],
    /// The disk's centre, raw bits.
    pub center: [u32; 3],
    /// The disk's normal, raw bits.
    pub disk_normal: [u32; 3],
    /// The disk's area, raw bits.
    pub area: u32,
    /// What the visibility hook returns.
    pub visible: u32,
    /// A form factor for `with_visibility`.
    pub form_factor: u32,
    /// Bit `i` (0–2): the centre takes the receiver's component `i`.
    pub share: u8,
}

crate::encode_fields!(DiskInput {
    receiver,
    receiver_normal,
    center,
    disk_normal,
    area,
    visible,
    form_factor,
    share
});

/// The input of the `point_to_polygon` target.
#[derive(Arbitrary, Clone, Debug, PartialEq)]
pub struct PolygonInput {
    /// The receiving point, raw bits (for `differential`: fractions mapped to `[-4, 4)³`).
    pub receiver: [u32; 3],
    /// The receiver's normal, raw bits (for `differential`: a direction).
    pub normal: [u32; 3],
    /// The raw polygon.
    pub raw: RawPolygon,
    /// The pose valid by construction.
    pub pose: PoseParams,
    /// Cyclic shift of the constructed polygon.
    pub shift: u8,
    /// Grid translation of the constructed pose.
    pub translate: [u32; 3],
    /// Where the split's second cut lies.
    pub split: u8,
    /// Power-of-two scaling of the raw scene and of the constructed one.
    pub scale: i8,
}

crate::encode_fields!(PolygonInput {
    receiver,
    normal,
    raw,
    pose,
    shift,
    translate,
    split,
    scale
});

/// The input of the `clip_polygon` target.
#[derive(Arbitrary, Clone, Debug, PartialEq)]
pub struct ClipInput {
    /// The raw polygon.
    pub raw: RawPolygon,
    /// The clip plane's point, raw bits.
    pub plane_point: [u32; 3],
    /// The clip plane's normal, raw bits.
    pub plane_normal: [u32; 3],
    /// The pose valid by construction.
    pub pose: PoseParams,
    /// The constructed plane's point, relative to the polygon's centre.
    pub cut_point: [u32; 3],
    /// The cyclic shift of the raw and of the constructed polygon.
    pub shift: u8,
}

crate::encode_fields!(ClipInput {
    raw,
    plane_point,
    plane_normal,
    pose,
    cut_point,
    shift
});

/// The input of the `culling` target.
#[derive(Arbitrary, Clone, Debug, PartialEq)]
pub struct CullingInput {
    /// The first raw polygon.
    pub a: RawPolygon,
    /// The second raw polygon.
    pub b: RawPolygon,
    /// The first constructed polygon (its pose's source).
    pub pose_a: PoseParams,
    /// The second constructed polygon (at the first one's scale).
    pub pose_b: PoseParams,
}

crate::encode_fields!(CullingInput {
    a,
    b,
    pose_a,
    pose_b
});

/// The input of the `disk_sampling` target.
#[derive(Arbitrary, Clone, Debug, PartialEq)]
pub struct DiskSamplingInput {
    /// The receiving point, raw bits (for `differential`: fractions mapped to `[-4, 4)³`).
    pub receiver: [u32; 3],
    /// The receiver's normal, raw bits (for `differential`: a direction).
    pub normal: [u32; 3],
    /// The raw polygon.
    pub raw: RawPolygon,
    /// `% 9`: 0 (an error) to 8 subdivisions.
    pub subdivisions: u8,
    /// The hook's answers, in turn.
    pub visible: [u32; 4],
    /// The pose valid by construction.
    pub pose: PoseParams,
    /// The grid translation of the constructed pose.
    pub translate: [u32; 3],
    /// A constant visibility in `[0, 1]` for the constructed pose.
    pub constant: u32,
}

crate::encode_fields!(DiskSamplingInput {
    receiver,
    normal,
    raw,
    subdivisions,
    visible,
    pose,
    translate,
    constant
});

/// The input of the `differential` target.
#[derive(Arbitrary, Clone, Debug, PartialEq)]
pub struct DifferentialInput {
    /// The receiving point, raw bits (for `differential`: fractions mapped to `[-4, 4)³`).
    pub receiver: [u32; 3],
    /// The receiver's normal, raw bits (for `differential`: a direction).
    pub normal: [u32; 3],
    /// The direction from the receiver to the source's centre.
    pub direction: [u32; 3],
    /// The distance to the source's centre, mapped to `[0.5, 3)`.
    pub distance: u32,
    /// The tilt of the source's normal away from the receiver's direction.
    pub tilt: [u32; 3],
    /// The source's extent, mapped to `[0.2, 2)` (at most 0.9 of the distance).
    pub extent: u32,
    /// The source's outline (made convex).
    pub shape: Shape,
    /// Bit 0: also run the quadrature oracle (one input in eight on average).
    pub quadrature: u8,
    /// Which published case, and its motion.
    pub case: u8,
    /// Which of the 24 axis rotations moves the published case.
    pub rotation: u8,
    /// The translation of the published case, on the grid, where exact.
    pub translate: [u32; 3],
    /// The published case is scaled by `2^(scale % 60)`.
    pub scale: i8,
}

crate::encode_fields!(DifferentialInput {
    receiver,
    normal,
    direction,
    distance,
    tilt,
    extent,
    shape,
    quadrature,
    case,
    rotation,
    translate,
    scale
});

/// The input of the `simplicity` target.
#[derive(Arbitrary, Clone, Debug, PartialEq)]
pub struct SimplicityInput {
    /// Any polygon, raw bits.
    pub raw: RawPolygon,
    /// The grid polygon's vertex count, taken modulo 65.
    pub count: u8,
    /// Its grid size, `2 + grid % 14` cells a side.
    pub grid: u8,
    /// Its vertices' cells.
    pub cells: [[u8; 2]; 64],
    /// Moves of its coordinates by `(u % 5) − 2` ulp.
    pub ulps: [[u8; 2]; 64],
    /// Its scale, `2^(scale % 201 − 100)`.
    pub scale: u8,
    /// The cyclic shift of both polygons; its low bit puts the grid
    /// polygon in a plane `z` constant (0) or `y` constant (1).
    pub shift: u8,
}
crate::encode_fields!(SimplicityInput {
    raw,
    count,
    grid,
    cells,
    ulps,
    scale,
    shift
});
