//! Self-intersecting polygons: refused by the checked way in
//! ([`polygon_normal`]), and with a stated result from `point_to_polygon`
//! (the contour sum: each loop counted with its winding number).

use formfactor::{Error, Vec3, point_to_polygon, polygon_normal};

#[test]
fn bow_tie_is_refused_by_polygon_normal_in_both_orders() {
    let a = Vec3::new(-1.0, -1.0, 1.0);
    let b = Vec3::new(1.0, -1.0, 1.0);
    let c = Vec3::new(1.0, 0.5, 1.0);
    let d = Vec3::new(-1.0, 1.5, 1.0);
    assert_eq!(polygon_normal(&[a, c, b, d]), Err(Error::SelfIntersecting));
    assert_eq!(polygon_normal(&[d, b, c, a]), Err(Error::SelfIntersecting));
    // The same four points in a simple order pass.
    assert!(polygon_normal(&[a, b, c, d]).is_ok());
}

#[test]
fn pentagram_is_refused_and_the_convex_pentagon_is_not() {
    let p = |k: u32| {
        let t = core::f32::consts::TAU * k as f32 / 5.0;
        Vec3::new(t.cos(), t.sin(), 0.0)
    };
    let star = [p(0), p(2), p(4), p(1), p(3)];
    assert_eq!(polygon_normal(&star), Err(Error::SelfIntersecting));
    let pentagon = [p(0), p(1), p(2), p(3), p(4)];
    assert_eq!(polygon_normal(&pentagon), Ok(Vec3::Z));
}

#[test]
fn a_vertex_touching_another_edge_and_a_fold_back_are_refused() {
    // A vertex on a non-adjacent edge.
    let touching = [
        Vec3::new(0.0, 0.0, 0.0),
        Vec3::new(2.0, 0.0, 0.0),
        Vec3::new(2.0, 2.0, 0.0),
        Vec3::new(1.0, 0.0, 0.0),
        Vec3::new(0.0, 2.0, 0.0),
    ];
    assert_eq!(polygon_normal(&touching), Err(Error::SelfIntersecting));
    // An edge folding back over its predecessor.
    let fold = [
        Vec3::new(0.0, 0.0, 0.0),
        Vec3::new(2.0, 0.0, 0.0),
        Vec3::new(1.0, 0.0, 0.0),
        Vec3::new(1.0, 1.0, 0.0),
    ];
    assert_eq!(polygon_normal(&fold), Err(Error::SelfIntersecting));
}

#[test]
fn non_convex_simple_polygons_pass() {
    // An L and a U shape.
    let l = [
        Vec3::new(0.0, 0.0, 0.0),
        Vec3::new(2.0, 0.0, 0.0),
        Vec3::new(2.0, 1.0, 0.0),
        Vec3::new(1.0, 1.0, 0.0),
        Vec3::new(1.0, 2.0, 0.0),
        Vec3::new(0.0, 2.0, 0.0),
    ];
    assert_eq!(polygon_normal(&l), Ok(Vec3::Z));
    let u = [
        Vec3::new(0.0, 0.0, 0.0),
        Vec3::new(3.0, 0.0, 0.0),
        Vec3::new(3.0, 2.0, 0.0),
        Vec3::new(2.0, 2.0, 0.0),
        Vec3::new(2.0, 1.0, 0.0),
        Vec3::new(1.0, 1.0, 0.0),
        Vec3::new(1.0, 2.0, 0.0),
        Vec3::new(0.0, 2.0, 0.0),
    ];
    assert_eq!(polygon_normal(&u), Ok(Vec3::Z));
}

#[test]
fn bow_tie_form_factor_is_its_loops_counted_with_their_winding() {
    // Seen from the origin (normal +z), a bow-tie at height 1 crossing at
    // x = 0: its right loop (larger) runs counter-clockwise seen from
    // below (faces the receiver), its left loop the other way. The
    // documented result is F(right) − F(left), each a simple triangle.
    let a = Vec3::new(-0.5, -0.25, 1.0);
    let b = Vec3::new(-0.5, 0.25, 1.0);
    let c = Vec3::new(1.0, -0.5, 1.0);
    let d = Vec3::new(1.0, 0.5, 1.0);
    let x = Vec3::new(0.0, 0.0, 1.0); // where a–d and b–c cross
    let bow = [a, d, c, b];
    // The bow-tie's loops as it runs them: x → d → c → x on the right,
    // x → b → a → x on the left.
    let right = [x, d, c];
    let left_as_run = [x, b, a];
    let f = |poly: &[Vec3]| point_to_polygon(Vec3::ZERO, Vec3::Z, poly).expect("valid");
    // The right loop faces the receiver, the left one away from it.
    let fr = f(&right);
    assert!(fr > 0.0 && f(&left_as_run) == 0.0);
    let mut left_facing = left_as_run;
    left_facing.reverse();
    let fl = f(&left_facing);
    assert!(fl > 0.0 && fl < fr);
    let expected = fr - fl;
    let got = f(&bow);
    assert!(
        (got - expected).abs() <= 1e-6 * fr,
        "bow-tie {got}, expected F(right) − F(left) = {expected}"
    );
    assert_eq!(polygon_normal(&bow), Err(Error::SelfIntersecting));
}
