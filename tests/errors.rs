//! Every error variant, reached through every public function that can
//! return it, next to the valid input that does not.

use formfactor::{
    Argument, Error, LocatedError, Unoccluded, Vec3, clip_polygon, is_wholly_behind,
    pair_is_culled, point_to_disk, point_to_disk_visible, point_to_point, point_to_polygon,
    point_to_polygon_disks, with_visibility,
};

const N: f32 = f32::NAN;
const INF: f32 = f32::INFINITY;

fn square() -> [Vec3; 4] {
    [
        Vec3::new(-0.5, -0.5, 1.0),
        Vec3::new(-0.5, 0.5, 1.0),
        Vec3::new(0.5, 0.5, 1.0),
        Vec3::new(0.5, -0.5, 1.0),
    ]
}

#[test]
fn point_to_point_errors() {
    let (p, q) = (Vec3::ZERO, Vec3::Z);
    assert!(point_to_point(p, Vec3::Z, q, -Vec3::Z).is_ok());
    for bad in [
        Vec3::new(N, 0.0, 0.0),
        Vec3::new(0.0, INF, 0.0),
        Vec3::new(0.0, 0.0, -INF),
    ] {
        assert_eq!(
            point_to_point(bad, Vec3::Z, q, -Vec3::Z),
            Err(Error::NonFinite)
        );
        assert_eq!(point_to_point(p, bad, q, -Vec3::Z), Err(Error::NonFinite));
        assert_eq!(
            point_to_point(p, Vec3::Z, bad, -Vec3::Z),
            Err(Error::NonFinite)
        );
        assert_eq!(point_to_point(p, Vec3::Z, q, bad), Err(Error::NonFinite));
    }
    assert_eq!(
        point_to_point(p, Vec3::ZERO, q, -Vec3::Z),
        Err(Error::ZeroNormal)
    );
    assert_eq!(
        point_to_point(p, Vec3::Z, q, Vec3::ZERO),
        Err(Error::ZeroNormal)
    );
    assert_eq!(
        point_to_point(p, Vec3::Z, p, -Vec3::Z),
        Err(Error::CoincidentPoints)
    );
    // Points 1e-30 apart, facing: 1/(π 1e-60) exceeds f32::MAX.
    assert_eq!(
        point_to_point(p, Vec3::Z, Vec3::new(0.0, 0.0, 1e-30), -Vec3::Z),
        Err(Error::Overflow)
    );
    // The same points facing away are dark, not an overflow.
    assert_eq!(
        point_to_point(p, Vec3::Z, Vec3::new(0.0, 0.0, 1e-30), Vec3::Z),
        Ok(0.0)
    );
    // Subnormal normals still have a direction.
    assert!(
        point_to_point(
            p,
            Vec3::new(0.0, 0.0, 1e-40),
            q,
            Vec3::new(0.0, 0.0, -1e-40)
        )
        .unwrap()
            > 0.3
    );
}

#[test]
fn point_to_disk_errors() {
    let (p, c) = (Vec3::ZERO, Vec3::Z);
    assert!(point_to_disk(p, Vec3::Z, c, -Vec3::Z, 1.0).is_ok());
    assert_eq!(
        point_to_disk(p, Vec3::Z, c, -Vec3::Z, N),
        Err(Error::NonFinite)
    );
    assert_eq!(
        point_to_disk(p, Vec3::Z, c, -Vec3::Z, INF),
        Err(Error::NonFinite)
    );
    assert_eq!(
        point_to_disk(Vec3::new(N, 0.0, 0.0), Vec3::Z, c, -Vec3::Z, 1.0),
        Err(Error::NonFinite)
    );
    assert_eq!(
        point_to_disk(p, Vec3::Z, c, -Vec3::Z, -1.0),
        Err(Error::NegativeArea)
    );
    assert_eq!(point_to_disk(p, Vec3::Z, c, -Vec3::Z, -0.0), Ok(0.0));
    assert_eq!(point_to_disk(p, Vec3::Z, c, -Vec3::Z, 0.0), Ok(0.0));
    assert_eq!(
        point_to_disk(p, Vec3::ZERO, c, -Vec3::Z, 1.0),
        Err(Error::ZeroNormal)
    );
    assert_eq!(
        point_to_disk(p, Vec3::Z, c, Vec3::ZERO, 1.0),
        Err(Error::ZeroNormal)
    );
    assert_eq!(
        point_to_disk(p, Vec3::Z, p, -Vec3::Z, 1.0),
        Err(Error::CoincidentPoints)
    );
}

#[test]
fn point_to_disk_visible_errors() {
    let (p, c) = (Vec3::ZERO, Vec3::Z);
    let mut half = |_: Vec3, _: Vec3| 0.5;
    assert!(point_to_disk_visible(p, Vec3::Z, c, -Vec3::Z, 1.0, &mut half).is_ok());
    for bad in [N, -0.1, 1.5, INF] {
        let mut hook = move |_: Vec3, _: Vec3| bad;
        assert_eq!(
            point_to_disk_visible(p, Vec3::Z, c, -Vec3::Z, 1.0, &mut hook),
            Err(Error::InvalidVisibility)
        );
    }
    // The hook is not asked when the geometry is dark, so even a bad hook
    // gives 0 there.
    let mut bad = |_: Vec3, _: Vec3| N;
    assert_eq!(
        point_to_disk_visible(p, Vec3::Z, c, Vec3::Z, 1.0, &mut bad),
        Ok(0.0)
    );
    assert_eq!(
        point_to_disk_visible(p, Vec3::Z, c, -Vec3::Z, -1.0, &mut Unoccluded),
        Err(Error::NegativeArea)
    );
}

#[test]
fn point_to_polygon_errors() {
    let sq = square();
    assert!(point_to_polygon(Vec3::ZERO, Vec3::Z, &sq).is_ok());
    assert_eq!(
        point_to_polygon(Vec3::ZERO, Vec3::Z, &[]),
        Err(Error::TooFewVertices)
    );
    assert_eq!(
        point_to_polygon(Vec3::ZERO, Vec3::Z, &sq[..2]),
        Err(Error::TooFewVertices)
    );
    let mut nan = sq;
    nan[2].y = N;
    assert_eq!(
        point_to_polygon(Vec3::ZERO, Vec3::Z, &nan),
        Err(Error::NonFinite)
    );
    let mut inf = sq;
    inf[0].x = -INF;
    assert_eq!(
        point_to_polygon(Vec3::ZERO, Vec3::Z, &inf),
        Err(Error::NonFinite)
    );
    assert_eq!(
        point_to_polygon(Vec3::new(0.0, N, 0.0), Vec3::Z, &sq),
        Err(Error::NonFinite)
    );
    assert_eq!(
        point_to_polygon(Vec3::ZERO, Vec3::new(0.0, 0.0, INF), &sq),
        Err(Error::NonFinite)
    );
    assert_eq!(
        point_to_polygon(Vec3::ZERO, Vec3::ZERO, &sq),
        Err(Error::ZeroNormal)
    );
    // Zero area: coincident, collinear, and a figure-eight whose loops cancel.
    let same = [Vec3::Z; 4];
    assert_eq!(
        point_to_polygon(Vec3::ZERO, Vec3::Z, &same),
        Err(Error::ZeroArea)
    );
    let line = [
        Vec3::new(0.0, 0.0, 1.0),
        Vec3::new(1.0, 0.0, 1.0),
        Vec3::new(2.0, 0.0, 1.0),
    ];
    assert_eq!(
        point_to_polygon(Vec3::ZERO, Vec3::Z, &line),
        Err(Error::ZeroArea)
    );
    let eight = [
        Vec3::new(0.0, 0.0, 1.0),
        Vec3::new(1.0, 1.0, 1.0),
        Vec3::new(1.0, 0.0, 1.0),
        Vec3::new(0.0, 1.0, 1.0),
    ];
    assert_eq!(
        point_to_polygon(Vec3::ZERO, Vec3::Z, &eight),
        Err(Error::ZeroArea)
    );
    // Non-planar: one corner lifted by 1 % of the size, far beyond 1e-3.
    let mut bent = sq;
    bent[2].z += 0.01;
    assert_eq!(
        point_to_polygon(Vec3::ZERO, Vec3::Z, &bent),
        Err(Error::NonPlanar)
    );
    // ... but a lift of 1e-4 is within the tolerance.
    let mut slight = sq;
    slight[2].z += 1e-4;
    assert!(point_to_polygon(Vec3::ZERO, Vec3::Z, &slight).is_ok());
    // Order: the vertex count is checked before finiteness, and errors come
    // before any dark result.
    assert_eq!(
        point_to_polygon(Vec3::ZERO, Vec3::Z, &[Vec3::new(N, 0.0, 0.0)]),
        Err(Error::TooFewVertices)
    );
    let mut behind_bent = bent;
    for v in &mut behind_bent {
        v.z -= 5.0;
    }
    assert_eq!(
        point_to_polygon(Vec3::ZERO, Vec3::Z, &behind_bent),
        Err(Error::NonPlanar)
    );
}

#[test]
fn point_to_polygon_disks_errors() {
    let sq = square();
    let mut u = Unoccluded;
    assert!(point_to_polygon_disks(Vec3::ZERO, Vec3::Z, &sq, 2, &mut u).is_ok());
    assert_eq!(
        point_to_polygon_disks(Vec3::ZERO, Vec3::Z, &sq, 0, &mut u),
        Err(Error::ZeroSubdivisions)
    );
    assert_eq!(
        point_to_polygon_disks(Vec3::ZERO, Vec3::Z, &sq[..1], 2, &mut u),
        Err(Error::TooFewVertices)
    );
    assert_eq!(
        point_to_polygon_disks(Vec3::ZERO, Vec3::ZERO, &sq, 2, &mut u),
        Err(Error::ZeroNormal)
    );
    assert_eq!(
        point_to_polygon_disks(Vec3::new(INF, 0.0, 0.0), Vec3::Z, &sq, 2, &mut u),
        Err(Error::NonFinite)
    );
    let mut bad = |_: Vec3, _: Vec3| 2.0;
    assert_eq!(
        point_to_polygon_disks(Vec3::ZERO, Vec3::Z, &sq, 2, &mut bad),
        Err(Error::InvalidVisibility)
    );
    let line = [
        Vec3::new(0.0, 0.0, 1.0),
        Vec3::new(1.0, 0.0, 1.0),
        Vec3::new(2.0, 0.0, 1.0),
    ];
    assert_eq!(
        point_to_polygon_disks(Vec3::ZERO, Vec3::Z, &line, 2, &mut u),
        Err(Error::ZeroArea)
    );
    let mut bent = sq;
    bent[2].z += 0.01;
    assert_eq!(
        point_to_polygon_disks(Vec3::ZERO, Vec3::Z, &bent, 2, &mut u),
        Err(Error::NonPlanar)
    );
}

#[test]
fn clip_polygon_errors() {
    let sq = square();
    assert!(clip_polygon::<8>(&sq, Vec3::ZERO, Vec3::Z).is_ok());
    assert_eq!(
        clip_polygon::<8>(&sq[..2], Vec3::ZERO, Vec3::Z),
        Err(Error::TooFewVertices)
    );
    assert_eq!(
        clip_polygon::<8>(&sq, Vec3::new(N, 0.0, 0.0), Vec3::Z),
        Err(Error::NonFinite)
    );
    assert_eq!(
        clip_polygon::<8>(&sq, Vec3::ZERO, Vec3::new(0.0, INF, 0.0)),
        Err(Error::NonFinite)
    );
    assert_eq!(
        clip_polygon::<8>(&sq, Vec3::ZERO, Vec3::ZERO),
        Err(Error::ZeroNormal)
    );
    // Capacity: the square cut by a diagonal-ish plane gives 5 vertices.
    let plane_point = Vec3::new(0.3, 0.0, 0.0);
    let n = Vec3::new(1.0, 1.0, 0.0);
    assert_eq!(
        clip_polygon::<5>(&sq, plane_point, n).map(|v| v.len()),
        Ok(3)
    );
    let corner_cut = clip_polygon::<5>(&sq, Vec3::new(-0.3, 0.0, 0.0), n).map(|v| v.len());
    assert_eq!(corner_cut, Ok(5));
    assert_eq!(
        clip_polygon::<4>(&sq, Vec3::new(-0.3, 0.0, 0.0), n),
        Err(Error::CapacityExceeded)
    );
}

#[test]
fn culling_errors() {
    let sq = square();
    let mut other = sq;
    other.reverse();
    assert!(is_wholly_behind(&sq, &other).is_ok());
    let polygon = |error| Err(whole(error, Argument::Polygon));
    let reference = |error| Err(whole(error, Argument::Reference));
    assert_eq!(
        is_wholly_behind(&sq[..2], &other),
        polygon(Error::TooFewVertices)
    );
    assert_eq!(
        is_wholly_behind(&sq, &other[..2]),
        reference(Error::TooFewVertices)
    );
    let mut nan = sq;
    nan[1].z = N;
    assert_eq!(is_wholly_behind(&nan, &other), polygon(Error::NonFinite));
    assert_eq!(is_wholly_behind(&other, &nan), reference(Error::NonFinite));
    let line = [
        Vec3::new(0.0, 0.0, 1.0),
        Vec3::new(1.0, 0.0, 1.0),
        Vec3::new(2.0, 0.0, 1.0),
    ];
    assert_eq!(is_wholly_behind(&sq, &line), reference(Error::ZeroArea));
    // The polygon tested need not be planar or have area; the reference must.
    assert!(is_wholly_behind(&line, &sq).is_ok());
    let mut bent = sq;
    bent[2].z += 0.01;
    assert_eq!(is_wholly_behind(&other, &bent), reference(Error::NonPlanar));
    assert_eq!(
        pair_is_culled(&sq, &line),
        Err(whole(Error::ZeroArea, Argument::Source))
    );
    assert_eq!(
        pair_is_culled(&line, &sq),
        Err(whole(Error::ZeroArea, Argument::Receiver))
    );
}

/// `error` in the whole of `argument`.
fn whole(error: Error, argument: Argument) -> LocatedError {
    LocatedError {
        error,
        argument,
        index: None,
    }
}

#[test]
fn with_visibility_errors() {
    assert_eq!(with_visibility(0.5, 0.5), Ok(0.25));
    assert_eq!(with_visibility(N, 0.5), Err(Error::OutOfRange));
    assert_eq!(with_visibility(1.5, 0.5), Err(Error::OutOfRange));
    assert_eq!(with_visibility(-0.1, 0.5), Err(Error::OutOfRange));
    assert_eq!(with_visibility(0.5, N), Err(Error::InvalidVisibility));
    assert_eq!(with_visibility(0.5, 1.01), Err(Error::InvalidVisibility));
}

#[test]
fn errors_display_and_are_errors() {
    use core::error::Error as _;
    let all = [
        Error::NonFinite,
        Error::ZeroNormal,
        Error::CoincidentPoints,
        Error::NegativeArea,
        Error::TooFewVertices,
        Error::ZeroArea,
        Error::NonPlanar,
        Error::CapacityExceeded,
        Error::InvalidVisibility,
        Error::OutOfRange,
        Error::ZeroSubdivisions,
        Error::Overflow,
    ];
    let mut texts: Vec<String> = all.iter().map(|e| e.to_string()).collect();
    assert!(all.iter().all(|e| e.source().is_none()));
    texts.sort();
    texts.dedup();
    assert_eq!(texts.len(), all.len(), "each variant has its own message");
}
