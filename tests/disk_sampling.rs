//! `point_to_polygon_disks`: convergence to the exact form factor,
//! visibility queries, and dark configurations.

mod common;
use common::{Rng, generic_pose, to_f32};
use formfactor::{Unoccluded, Vec3, point_to_polygon, point_to_polygon_disks};

fn unit_square() -> [Vec3; 4] {
    [
        Vec3::new(-0.5, -0.5, 1.0),
        Vec3::new(-0.5, 0.5, 1.0),
        Vec3::new(0.5, 0.5, 1.0),
        Vec3::new(0.5, -0.5, 1.0),
    ]
}

#[test]
fn converges_to_the_exact_value() {
    let sq = unit_square();
    let exact = point_to_polygon(Vec3::ZERO, Vec3::Z, &sq).unwrap();
    let mut last = f32::INFINITY;
    for k in [1_u16, 2, 4, 8, 16] {
        let f = point_to_polygon_disks(Vec3::ZERO, Vec3::Z, &sq, k, &mut Unoccluded).unwrap();
        let err = (f - exact).abs() / exact;
        assert!(
            err < last,
            "error must shrink with subdivision: {err} at {k}"
        );
        last = err;
        if k == 8 {
            assert!(err < 0.01, "1 % at 8 subdivisions, got {err}");
        }
    }
}

#[test]
fn random_fully_in_front_sources_converge() {
    let mut rng = Rng(0xD15C_0001);
    let mut checked = 0;
    while checked < 100 {
        let pose = generic_pose(&mut rng, 0.0);
        let (p, n, poly) = to_f32(&pose);
        // Fully in front and not too close: where the disk method is sound.
        let near = poly
            .iter()
            .map(|v| (*v - p).length())
            .fold(f32::INFINITY, f32::min);
        if poly.iter().any(|v| n.dot(*v - p) < 0.2 * near) {
            continue;
        }
        checked += 1;
        let exact = point_to_polygon(p, n, &poly).unwrap();
        let f = point_to_polygon_disks(p, n, &poly, 12, &mut Unoccluded).unwrap();
        assert!((f - exact).abs() <= 0.03 * exact, "{f} vs exact {exact}");
    }
}

#[test]
fn one_query_per_lit_disk_at_points_on_the_polygon() {
    let sq = unit_square();
    let mut points = Vec::new();
    let mut hook = |r: Vec3, s: Vec3| {
        points.push((r, s));
        1.0
    };
    let k = 3;
    point_to_polygon_disks(Vec3::ZERO, Vec3::Z, &sq, k, &mut hook).unwrap();
    // Two fan triangles of k² disks each.
    assert_eq!(points.len(), 2 * 9);
    for (r, s) in points {
        assert_eq!(r, Vec3::ZERO);
        assert!(
            (s.z - 1.0).abs() < 1e-6 && s.x.abs() <= 0.5 && s.y.abs() <= 0.5,
            "{s:?}"
        );
    }
}

#[test]
fn visibility_weights_each_disk() {
    // Block the half x > 0: the result is about half the unoccluded one.
    let sq = unit_square();
    let full = point_to_polygon_disks(Vec3::ZERO, Vec3::Z, &sq, 8, &mut Unoccluded).unwrap();
    let mut left = |_: Vec3, s: Vec3| if s.x < 0.0 { 1.0 } else { 0.0 };
    let half = point_to_polygon_disks(Vec3::ZERO, Vec3::Z, &sq, 8, &mut left).unwrap();
    assert!((half - 0.5 * full).abs() < 0.02 * full, "{half} vs {full}");
    let mut none = |_: Vec3, _: Vec3| 0.0;
    assert_eq!(
        point_to_polygon_disks(Vec3::ZERO, Vec3::Z, &sq, 8, &mut none).unwrap(),
        0.0
    );
}

#[test]
fn dark_configurations_are_zero_without_queries() {
    let mut sq = unit_square();
    sq.reverse();
    let mut count = 0;
    let mut hook = |_: Vec3, _: Vec3| {
        count += 1;
        1.0
    };
    assert_eq!(
        point_to_polygon_disks(Vec3::ZERO, Vec3::Z, &sq, 4, &mut hook).unwrap(),
        0.0
    );
    // Wholly behind the tangent plane.
    let below: Vec<Vec3> = unit_square()
        .iter()
        .map(|v| Vec3::new(v.x, v.y, -v.z))
        .rev()
        .collect();
    assert_eq!(
        point_to_polygon_disks(Vec3::ZERO, Vec3::Z, &below, 4, &mut hook).unwrap(),
        0.0
    );
    assert_eq!(count, 0);
}

#[test]
fn non_convex_polygon_is_handled_by_signed_fan() {
    // L shape with a reflex vertex at (1, 1), front facing down; the fan
    // from (2, 0) has a negatively oriented triangle (2,0),(1,2),(1,1).
    let l = [
        Vec3::new(2.0, 0.0, 1.0),
        Vec3::new(0.0, 0.0, 1.0),
        Vec3::new(0.0, 2.0, 1.0),
        Vec3::new(1.0, 2.0, 1.0),
        Vec3::new(1.0, 1.0, 1.0),
        Vec3::new(2.0, 1.0, 1.0),
    ];
    let n = Vec3::Z;
    let exact = point_to_polygon(Vec3::new(0.5, 0.5, 0.0), n, &l).unwrap();
    assert!(exact > 0.05);
    let f = point_to_polygon_disks(Vec3::new(0.5, 0.5, 0.0), n, &l, 16, &mut Unoccluded).unwrap();
    assert!((f - exact).abs() < 0.03 * exact, "{f} vs {exact}");
}
