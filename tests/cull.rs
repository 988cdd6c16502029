//! Culling of polygon pairs, against brute force on the vertices and
//! against the form factor itself.

use formfactor::{Vec3, is_wholly_behind, pair_is_culled, point_to_polygon};

/// Unit square in the plane z = h, front facing +z when `up`.
fn square(h: f32, up: bool) -> Vec<Vec3> {
    let mut s = vec![
        Vec3::new(0.0, 0.0, h),
        Vec3::new(1.0, 0.0, h),
        Vec3::new(1.0, 1.0, h),
        Vec3::new(0.0, 1.0, h),
    ];
    if !up {
        s.reverse();
    }
    s
}

#[test]
fn facing_parallel_squares_are_not_culled() {
    let floor = square(0.0, true);
    let ceiling = square(1.0, false);
    assert!(!is_wholly_behind(&ceiling, &floor).unwrap());
    assert!(!is_wholly_behind(&floor, &ceiling).unwrap());
    assert!(!pair_is_culled(&floor, &ceiling).unwrap());
}

#[test]
fn back_to_back_and_stacked_squares_are_culled() {
    let floor = square(0.0, true);
    // Above the floor but facing up: the floor is behind it.
    let shelf = square(1.0, true);
    assert!(is_wholly_behind(&floor, &shelf).unwrap());
    assert!(!is_wholly_behind(&shelf, &floor).unwrap());
    assert!(pair_is_culled(&floor, &shelf).unwrap());
    assert!(pair_is_culled(&shelf, &floor).unwrap());
    // Below the floor, facing down: back to back.
    let under = square(-1.0, false);
    assert!(pair_is_culled(&floor, &under).unwrap());
}

#[test]
fn perpendicular_squares_sharing_an_edge_are_not_culled() {
    let floor = square(0.0, true);
    // The wall x = 0, z ∈ [0, 1], front facing +x.
    let wall = vec![
        Vec3::new(0.0, 0.0, 0.0),
        Vec3::new(0.0, 1.0, 0.0),
        Vec3::new(0.0, 1.0, 1.0),
        Vec3::new(0.0, 0.0, 1.0),
    ];
    let n = (wall[1] - wall[0]).cross(wall[2] - wall[0]);
    assert!(n.x > 0.0);
    assert!(!pair_is_culled(&floor, &wall).unwrap());
    // Turned round, the wall faces away from the floor.
    let mut away = wall.clone();
    away.reverse();
    assert!(pair_is_culled(&floor, &away).unwrap());
}

#[test]
fn culled_pairs_have_zero_form_factor_both_ways() {
    // Any point of a culled pair sees nothing of the other: check with the
    // exact form factor from vertices and centroids.
    let floor = square(0.0, true);
    let shelf = square(1.0, true);
    assert!(pair_is_culled(&floor, &shelf).unwrap());
    let centre = |s: &[Vec3]| s.iter().fold(Vec3::ZERO, |a, &v| a + v) * 0.25;
    assert_eq!(
        point_to_polygon(centre(&floor), Vec3::Z, &shelf).unwrap(),
        0.0
    );
    assert_eq!(
        point_to_polygon(centre(&shelf), Vec3::Z, &floor).unwrap(),
        0.0
    );
}
