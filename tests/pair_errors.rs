//! The functions of two polygons, or of a polygon and occluders, name the
//! argument an error is in (issue 16, finding 4): a bad receiver, a bad
//! source and a bad occluder at index `k` each give the `LocatedError`
//! that says so, and `?` still turns it into the plain `Error`.

use formfactor::{
    Argument, Error, LocatedError, OccluderTree, Tolerance, TreeNode, Vec3, is_wholly_behind,
    pair_is_culled, point_to_polygon_occluded, point_to_polygon_occluded_by, polygon_to_polygon,
    polygon_to_polygon_in, polygon_to_polygon_occluded, polygon_to_polygon_occluded_with,
    polygon_to_polygon_with, view_factor_matrix_occluded_with,
};

fn v(x: f32, y: f32, z: f32) -> Vec3 {
    Vec3::new(x, y, z)
}

/// The unit floor, facing up.
fn floor() -> Vec<Vec3> {
    vec![
        v(0.0, 0.0, 0.0),
        v(1.0, 0.0, 0.0),
        v(1.0, 1.0, 0.0),
        v(0.0, 1.0, 0.0),
    ]
}

/// The unit ceiling one above, facing down.
fn ceiling() -> Vec<Vec3> {
    vec![
        v(0.0, 0.0, 1.0),
        v(0.0, 1.0, 1.0),
        v(1.0, 1.0, 1.0),
        v(1.0, 0.0, 1.0),
    ]
}

/// A small plate between them at height `z`, around `(x, y)`.
fn plate(x: f32, y: f32, z: f32) -> Vec<Vec3> {
    vec![
        v(x - 0.05, y - 0.05, z),
        v(x + 0.05, y - 0.05, z),
        v(x + 0.05, y + 0.05, z),
        v(x - 0.05, y + 0.05, z),
    ]
}

/// The bad polygons and the error each must give, as a receiver, a
/// source or an occluder in view (each has its first vertex in the box
/// between floor and ceiling, so the lazy occluder checks reach it).
fn bad_polygons() -> Vec<(Vec<Vec3>, Error)> {
    vec![
        (
            vec![v(0.4, 0.4, 0.5), v(0.6, 0.4, 0.5)],
            Error::TooFewVertices,
        ),
        (
            vec![v(0.4, 0.4, 0.5), v(f32::NAN, 0.4, 0.5), v(0.6, 0.6, 0.5)],
            Error::NonFinite,
        ),
        (
            vec![v(0.4, 0.4, 0.5), v(0.5, 0.5, 0.5), v(0.6, 0.6, 0.5)],
            Error::ZeroArea,
        ),
        (
            vec![
                v(0.4, 0.4, 0.5),
                v(0.6, 0.4, 0.5),
                v(0.6, 0.6, 0.6),
                v(0.4, 0.6, 0.5),
            ],
            Error::NonPlanar,
        ),
    ]
}

fn whole(error: Error, argument: Argument) -> LocatedError {
    LocatedError {
        error,
        argument,
        index: None,
    }
}

fn at(error: Error, argument: Argument, k: usize) -> LocatedError {
    LocatedError {
        error,
        argument,
        index: Some(k),
    }
}

/// Occluders with the bad one at `k`, valid plates in view elsewhere.
fn with_bad_at(bad: &[Vec3], k: usize, count: usize) -> Vec<Vec<Vec3>> {
    (0..count)
        .map(|i| {
            if i == k {
                bad.to_vec()
            } else {
                plate(0.2 + 0.15 * i as f32, 0.2, 0.3)
            }
        })
        .collect()
}

#[test]
fn polygon_to_polygon_names_the_receiver_and_the_source() {
    let (r, s) = (floor(), ceiling());
    let t = Tolerance::DEFAULT;
    for (bad, error) in bad_polygons() {
        // The bad polygon lies in the plane z = 0.5 (or near it), which
        // the floor and the ceiling each see: it is a valid pairing but
        // for the bad polygon itself.
        let receiver = Some(whole(error, Argument::Receiver));
        let source = Some(whole(error, Argument::Source));
        assert_eq!(polygon_to_polygon(&bad, &s).err(), receiver, "{bad:?}");
        assert_eq!(polygon_to_polygon(&r, &bad).err(), source, "{bad:?}");
        assert_eq!(polygon_to_polygon_with(&bad, &s, &t).err(), receiver);
        assert_eq!(polygon_to_polygon_with(&r, &bad, &t).err(), source);
        assert_eq!(polygon_to_polygon_in::<4>(&bad, &s, &t).err(), receiver);
        assert_eq!(polygon_to_polygon_in::<4>(&r, &bad, &t).err(), source);
        // Both bad: the receiver is named.
        assert_eq!(polygon_to_polygon(&bad, &bad).err(), receiver);
    }
    let zero = Tolerance::new(0.0, 100);
    assert_eq!(
        polygon_to_polygon_with(&r, &s, &zero),
        Err(whole(Error::InvalidTolerance, Argument::Tolerance))
    );
    // `?` into the plain error keeps the cause.
    let plain = || -> Result<f32, Error> { Ok(polygon_to_polygon(&r, &r[..2])?) };
    assert_eq!(plain(), Err(Error::TooFewVertices));
    assert_eq!(
        polygon_to_polygon(&r, &r[..2]).unwrap_err().to_string(),
        "source: polygon has fewer than three vertices"
    );
}

#[test]
fn culling_names_the_polygon_and_the_reference() {
    let (r, s) = (floor(), ceiling());
    for (bad, error) in bad_polygons() {
        // `is_wholly_behind` checks the tested polygon's list only.
        let list = matches!(error, Error::TooFewVertices | Error::NonFinite);
        if list {
            assert_eq!(
                is_wholly_behind(&bad, &s),
                Err(whole(error, Argument::Polygon))
            );
            assert_eq!(
                pair_is_culled(&bad, &s),
                Err(whole(error, Argument::Receiver))
            );
        } else {
            assert!(is_wholly_behind(&bad, &s).is_ok(), "{bad:?}");
            // As the other direction's reference it is checked, and named.
            assert_eq!(
                pair_is_culled(&bad, &s),
                Err(whole(error, Argument::Receiver))
            );
        }
        assert_eq!(
            is_wholly_behind(&r, &bad),
            Err(whole(error, Argument::Reference))
        );
        assert_eq!(
            pair_is_culled(&r, &bad),
            Err(whole(error, Argument::Source))
        );
    }
}

#[test]
fn occluded_polygon_pairs_name_the_receiver_the_source_and_the_occluder() {
    let (r, s) = (floor(), ceiling());
    let t = Tolerance::new(1e-3, 20_000);
    let good = with_bad_at(&plate(0.5, 0.5, 0.5), 9, 3);
    for (bad, error) in bad_polygons() {
        let receiver = Some(whole(error, Argument::Receiver));
        let source = Some(whole(error, Argument::Source));
        assert_eq!(polygon_to_polygon_occluded(&bad, &s, &good).err(), receiver);
        assert_eq!(polygon_to_polygon_occluded(&r, &bad, &good).err(), source);
        assert_eq!(
            polygon_to_polygon_occluded_with(&bad, &s, &good[..], &t).err(),
            receiver
        );
        assert_eq!(
            polygon_to_polygon_occluded_with(&r, &bad, &good[..], &t).err(),
            source
        );
        for k in [0, 2] {
            let occluders = with_bad_at(&bad, k, 3);
            let want = Some(at(error, Argument::Occluders, k));
            assert_eq!(
                polygon_to_polygon_occluded(&r, &s, &occluders).err(),
                want,
                "{bad:?} at {k}"
            );
            assert_eq!(
                polygon_to_polygon_occluded_with(&r, &s, &occluders[..], &t).err(),
                want,
                "{bad:?} at {k}"
            );
        }
    }
    // The display names the slot.
    let occluders = with_bad_at(&bad_polygons()[1].0, 2, 3);
    assert_eq!(
        polygon_to_polygon_occluded(&r, &s, &occluders)
            .unwrap_err()
            .to_string(),
        "occluders[2]: input is NaN or infinite"
    );
}

#[test]
fn occluded_point_factors_name_the_point_the_normal_the_source_and_the_occluder() {
    let (p, n, s) = (v(0.5, 0.5, 0.0), Vec3::Z, ceiling());
    let good = with_bad_at(&plate(0.5, 0.5, 0.5), 9, 3);
    let nan = v(f32::NAN, 0.0, 0.0);
    assert_eq!(
        point_to_polygon_occluded(nan, n, &s, &good),
        Err(whole(Error::NonFinite, Argument::Receiver))
    );
    assert_eq!(
        point_to_polygon_occluded(p, nan, &s, &good),
        Err(whole(Error::NonFinite, Argument::ReceiverNormal))
    );
    assert_eq!(
        point_to_polygon_occluded(p, Vec3::ZERO, &s, &good),
        Err(whole(Error::ZeroNormal, Argument::ReceiverNormal))
    );
    // Without occluders too (the unoccluded path).
    assert_eq!(
        point_to_polygon_occluded::<Vec<Vec3>>(p, Vec3::ZERO, &s, &[]),
        Err(whole(Error::ZeroNormal, Argument::ReceiverNormal))
    );
    for (bad, error) in bad_polygons() {
        assert_eq!(
            point_to_polygon_occluded(p, n, &bad, &good),
            Err(whole(error, Argument::Source)),
            "{bad:?}"
        );
        for k in [0, 1, 2] {
            let occluders = with_bad_at(&bad, k, 3);
            let want = Some(at(error, Argument::Occluders, k));
            assert_eq!(
                point_to_polygon_occluded(p, n, &s, &occluders).err(),
                want,
                "{bad:?} at {k}"
            );
            assert_eq!(
                point_to_polygon_occluded_by(p, n, &s, &occluders[..]).err(),
                want,
                "{bad:?} at {k}"
            );
        }
    }
}

#[test]
fn occluder_trees_name_the_occluder_and_the_nodes() {
    let (p, n, s) = (v(0.5, 0.5, 0.0), Vec3::Z, ceiling());
    for (bad, error) in bad_polygons() {
        for k in [0, 3] {
            let occluders = with_bad_at(&bad, k, 5);
            let mut nodes = vec![TreeNode::EMPTY; OccluderTree::<Vec<Vec3>>::nodes_for(5)];
            match OccluderTree::build(&occluders, &mut nodes) {
                // The build checks the vertex lists.
                Err(e) => {
                    assert!(matches!(error, Error::TooFewVertices | Error::NonFinite));
                    assert_eq!(e, at(error, Argument::Occluders, k), "{bad:?}");
                }
                // The plane errors wait for a query in view, which names
                // the occluder by its index in the tree's slice.
                Ok(tree) => {
                    assert!(matches!(error, Error::ZeroArea | Error::NonPlanar));
                    assert_eq!(
                        point_to_polygon_occluded_by(p, n, &s, &tree),
                        Err(at(error, Argument::Occluders, k)),
                        "{bad:?} at {k}"
                    );
                }
            }
        }
    }
    let occluders = with_bad_at(&plate(0.5, 0.5, 0.5), 9, 5);
    let mut nodes = vec![TreeNode::EMPTY; 3];
    assert_eq!(
        OccluderTree::build(&occluders, &mut nodes).err(),
        Some(whole(Error::LengthMismatch, Argument::Nodes))
    );
}

#[test]
fn occluded_matrices_name_the_extra_occluder() {
    let polygons = [floor(), ceiling()];
    let mut m = [0.0_f32; 4];
    for (bad, error) in bad_polygons() {
        // Extra occluders are checked where they are in view; the plane
        // errors of one in view, and the list errors, name `extra[k]`.
        for k in [0, 2] {
            let extra = with_bad_at(&bad, k, 3);
            let got =
                view_factor_matrix_occluded_with(&polygons, &extra, &mut m, &Tolerance::DEFAULT);
            assert_eq!(
                got.err(),
                Some(at(error, Argument::Extra, k)),
                "{bad:?} at {k}"
            );
            assert_eq!(m, [0.0; 4]);
        }
    }
}
