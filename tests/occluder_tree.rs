//! `OccluderTree` against the slice it is built over (the same point
//! factor up to the rounding of a different order of the occluders, the
//! same segment answers), `segment_is_blocked`
//! against an independent `f64` ray–polygon test, `Obstruction` with the
//! disk sampling, and the tree's errors.

mod common;

use common::Rng;
use formfactor::{
    Argument, Error, LocatedError, Obstruction, OccluderTree, TreeNode, Vec3,
    point_to_polygon_disks, point_to_polygon_occluded, point_to_polygon_occluded_by,
    segment_is_blocked,
};

fn plates(rng: &mut Rng, count: usize) -> Vec<[Vec3; 4]> {
    (0..count)
        .map(|_| {
            let (x, y, z) = (
                rng.range(-3.0, 3.0),
                rng.range(-3.0, 3.0),
                rng.range(0.1, 2.4),
            );
            let (s, t) = (rng.range(0.05, 0.4), rng.range(-0.3, 0.3));
            let q = |a: f64, b: f64| Vec3::new((x + a) as f32, (y + b) as f32, (z + t * a) as f32);
            [q(-s, -s), q(s, -s), q(s, s), q(-s, s)]
        })
        .collect()
}

#[test]
fn the_tree_gives_the_slices_results() {
    let mut rng = Rng(0x7EE_2026);
    let occ = plates(&mut rng, if cfg!(debug_assertions) { 200 } else { 2000 });
    let mut nodes = vec![TreeNode::EMPTY; OccluderTree::<[Vec3; 4]>::nodes_for(occ.len())];
    let tree = OccluderTree::build(&occ, &mut nodes).unwrap();
    let src = [
        Vec3::new(-0.5, -0.5, 2.5),
        Vec3::new(-0.5, 0.5, 2.5),
        Vec3::new(0.5, 0.5, 2.5),
        Vec3::new(0.5, -0.5, 2.5),
    ];
    let (mut shadowed, mut capacity) = (0, 0);
    for _ in 0..200 {
        let p = Vec3::new(
            rng.range(-2.0, 2.0) as f32,
            rng.range(-2.0, 2.0) as f32,
            0.0,
        );
        let a = point_to_polygon_occluded(p, Vec3::Z, &src, &occ);
        let b = point_to_polygon_occluded_by(p, Vec3::Z, &src, &tree);
        match (a, b) {
            (Ok(a), Ok(b)) => {
                // The tree offers the occluders in another order: the
                // pieces differ, by rounding only.
                assert!((a - b).abs() <= 1e-6 + 4e-6 * a, "{a} vs {b} for {p:?}");
                let open = formfactor::point_to_polygon(p, Vec3::Z, &src).unwrap();
                if a < open {
                    shadowed += 1;
                }
            }
            // The capacity can run out in one order and not in the other.
            (Err(e), _) | (_, Err(e)) if e.error == Error::ShadowCapacity => capacity += 1,
            other => panic!("{other:?} for {p:?}"),
        }
        let q = Vec3::new(
            rng.range(-2.0, 2.0) as f32,
            rng.range(-2.0, 2.0) as f32,
            2.5,
        );
        assert_eq!(
            segment_is_blocked(p, q, &occ[..]),
            segment_is_blocked(p, q, &tree)
        );
    }
    println!("{shadowed} of 200 receivers shadowed, {capacity} refused (ShadowCapacity)");
    assert!(shadowed > 20);
}

/// Whether the open segment meets the planar convex plate, in `f64`.
fn meets64(a: Vec3, b: Vec3, o: &[Vec3; 4]) -> bool {
    let f = |v: Vec3| [v.x as f64, v.y as f64, v.z as f64];
    let (a, b) = (f(a), f(b));
    let o: Vec<[f64; 3]> = o.iter().map(|&v| f(v)).collect();
    let sub = |x: [f64; 3], y: [f64; 3]| [x[0] - y[0], x[1] - y[1], x[2] - y[2]];
    let cross = |x: [f64; 3], y: [f64; 3]| {
        [
            x[1] * y[2] - x[2] * y[1],
            x[2] * y[0] - x[0] * y[2],
            x[0] * y[1] - x[1] * y[0],
        ]
    };
    let dot = |x: [f64; 3], y: [f64; 3]| x[0] * y[0] + x[1] * y[1] + x[2] * y[2];
    let m = cross(sub(o[1], o[0]), sub(o[2], o[0]));
    let (ha, hb) = (dot(m, sub(a, o[0])), dot(m, sub(b, o[0])));
    if ha * hb >= 0.0 {
        return false;
    }
    let t = ha / (ha - hb);
    let x = [
        a[0] + t * (b[0] - a[0]),
        a[1] + t * (b[1] - a[1]),
        a[2] + t * (b[2] - a[2]),
    ];
    // Inside the convex plate: the same side of every edge.
    (0..4).all(|k| dot(m, cross(sub(o[(k + 1) % 4], o[k]), sub(x, o[k]))) >= 0.0)
}

#[test]
fn segment_is_blocked_agrees_with_an_f64_ray_test() {
    let mut rng = Rng(0x5E6_2026);
    let occ = plates(&mut rng, 50);
    let (mut blocked, mut near) = (0, 0);
    for _ in 0..if cfg!(debug_assertions) { 2000 } else { 20_000 } {
        let a = Vec3::new(
            rng.range(-3.0, 3.0) as f32,
            rng.range(-3.0, 3.0) as f32,
            0.0,
        );
        let b = Vec3::new(
            rng.range(-3.0, 3.0) as f32,
            rng.range(-3.0, 3.0) as f32,
            2.5,
        );
        let want = occ.iter().any(|o| meets64(a, b, o));
        let got = segment_is_blocked(a, b, &occ[..]);
        if got != want {
            // Only within rounding of a plate's edge.
            near += 1;
        }
        blocked += usize::from(want);
    }
    println!("{blocked} blocked segments, {near} disagreements (at an edge, within rounding)");
    assert!(blocked > 100);
    assert!(near <= 2);
}

#[test]
fn obstruction_shadows_the_disk_sampling() {
    let v = Vec3::new;
    let src = [
        v(-0.5, -0.5, 2.0),
        v(-0.5, 0.5, 2.0),
        v(0.5, 0.5, 2.0),
        v(0.5, -0.5, 2.0),
    ];
    let plate = [
        v(-0.1, -0.1, 1.0),
        v(0.1, -0.1, 1.0),
        v(0.1, 0.1, 1.0),
        v(-0.1, 0.1, 1.0),
    ];
    let occ = [&plate[..]];
    let exact = point_to_polygon_occluded(Vec3::ZERO, Vec3::Z, &src, &occ).unwrap();
    let sampled =
        point_to_polygon_disks(Vec3::ZERO, Vec3::Z, &src, 64, &mut Obstruction(&occ[..])).unwrap();
    println!("exact {exact}, 64 x 64 disks with Obstruction {sampled}");
    assert!((sampled - exact).abs() < 0.01 * exact);
}

#[test]
fn the_tree_refuses_bad_buffers_and_occluders() {
    let occ = [[Vec3::ZERO, Vec3::X, Vec3::Y]; 3];
    let mut small = [TreeNode::EMPTY; 4];
    assert_eq!(
        OccluderTree::build(&occ, &mut small).err(),
        Some(LocatedError {
            error: Error::LengthMismatch,
            argument: Argument::Nodes,
            index: None
        })
    );
    let bad = [
        vec![Vec3::ZERO, Vec3::X, Vec3::Y],
        vec![Vec3::ZERO, Vec3::X],
    ];
    let mut nodes = [TreeNode::EMPTY; 3];
    assert_eq!(
        OccluderTree::build(&bad, &mut nodes).err(),
        Some(LocatedError {
            error: Error::TooFewVertices,
            argument: Argument::Occluders,
            index: Some(1)
        })
    );
    let nan = [vec![Vec3::ZERO, Vec3::new(f32::NAN, 0.0, 0.0), Vec3::Y]];
    let mut nodes = [TreeNode::EMPTY; 1];
    assert_eq!(
        OccluderTree::build(&nan, &mut nodes).err(),
        Some(LocatedError {
            error: Error::NonFinite,
            argument: Argument::Occluders,
            index: Some(0)
        })
    );
    let none: [[Vec3; 3]; 0] = [];
    let mut nodes: [TreeNode; 0] = [];
    let tree = OccluderTree::build(&none, &mut nodes).unwrap();
    assert!(!segment_is_blocked(Vec3::ZERO, Vec3::Z, &tree));
}
