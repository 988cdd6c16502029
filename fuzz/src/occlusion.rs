//! The input of the `point_to_polygon_occluded` target.

use arbitrary::Arbitrary;

use crate::RawPolygon;

/// Raw receiver, normal, source and up to two raw occluders, and the
/// fractions of a scene valid by construction.
#[derive(Arbitrary, Clone, Debug, PartialEq)]
pub struct OccludedInput {
    /// The receiving point, raw bits.
    pub receiver: [u32; 3],
    /// The receiver's normal, raw bits.
    pub normal: [u32; 3],
    /// The raw source.
    pub source: RawPolygon,
    /// Raw occluders (the first `count % 3` of them are passed).
    pub occluders: [RawPolygon; 2],
    /// Fractions for the constructed scene: receiver, normal, two
    /// occluders (centre, normal, size, vertex count).
    pub scene: [u32; 20],
    /// How many raw occluders.
    pub count: u8,
}

crate::encode_fields!(OccludedInput {
    receiver,
    normal,
    source,
    occluders,
    scene,
    count
});
