//! What an integrator trips over: the facing check, naming `clip_polygon`'s
//! output type, error messages that name what each function calls its
//! inputs, the subdivision cap, and the mint conversions.

use formfactor::{
    Error, MAX_SUBDIVISIONS, Unoccluded, Vec3, clip_polygon, point_to_polygon,
    point_to_polygon_disks, polygon_normal,
};

fn plan_view_ccw_panel() -> [Vec3; 4] {
    [
        Vec3::new(0.0, 0.0, 2.0),
        Vec3::new(1.0, 0.0, 2.0),
        Vec3::new(1.0, 1.0, 2.0),
        Vec3::new(0.0, 1.0, 2.0),
    ]
}

#[test]
fn polygon_normal_shows_a_panel_listed_counter_clockwise_in_plan_view_faces_up() {
    let panel = plan_view_ccw_panel();
    let below = Vec3::new(0.5, 0.5, 0.0);
    let m = polygon_normal(&panel).expect("a valid panel");
    assert_eq!(m, Vec3::Z);
    assert!(m.dot(below - panel[0]) < 0.0, "the point below is behind");
    assert_eq!(point_to_polygon(below, Vec3::Z, &panel), Ok(0.0));
    let mut flipped = panel;
    flipped.reverse();
    assert_eq!(polygon_normal(&flipped), Ok(-Vec3::Z));
    assert!(point_to_polygon(below, Vec3::Z, &flipped).expect("valid") > 0.05);
}

#[test]
fn polygon_normal_reports_the_form_factor_errors_in_their_order() {
    assert_eq!(
        polygon_normal(&[Vec3::ZERO, Vec3::X]),
        Err(Error::TooFewVertices)
    );
    assert_eq!(
        polygon_normal(&[Vec3::ZERO, Vec3::X, Vec3::new(f32::NAN, 0.0, 0.0)]),
        Err(Error::NonFinite)
    );
    assert_eq!(
        polygon_normal(&[Vec3::ZERO, Vec3::X, Vec3::X * 2.0]),
        Err(Error::ZeroArea)
    );
    let bent = [Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.5), Vec3::Y];
    assert_eq!(polygon_normal(&bent), Err(Error::NonPlanar));
}

#[test]
fn heapless_is_re_exported_for_clip_polygon_output() {
    let panel = plan_view_ccw_panel();
    let out: formfactor::heapless::Vec<Vec3, 8> =
        clip_polygon(&panel, Vec3::new(0.5, 0.0, 0.0), Vec3::X).expect("fits");
    assert_eq!(out.len(), 4);
    assert!(out.iter().all(|v| v.x >= 0.5));
}

#[test]
fn coincident_points_message_names_the_disk_centre_too() {
    let text = format!("{}", Error::CoincidentPoints);
    assert!(
        text.contains("source point") && text.contains("disk centre"),
        "{text}"
    );
    let text = format!("{}", Error::SelfIntersecting);
    assert!(text.contains("simple polygon"), "{text}");
}

#[test]
fn disk_sampling_refuses_more_subdivisions_than_the_cap() {
    let mut panel = plan_view_ccw_panel();
    panel.reverse();
    let p = Vec3::new(0.5, 0.5, 0.0);
    assert!(point_to_polygon_disks(p, Vec3::Z, &panel, MAX_SUBDIVISIONS, &mut Unoccluded).is_ok());
    assert_eq!(
        point_to_polygon_disks(p, Vec3::Z, &panel, MAX_SUBDIVISIONS + 1, &mut Unoccluded),
        Err(Error::TooManySubdivisions)
    );
}

#[cfg(feature = "mint")]
#[test]
fn mint_round_trips() {
    let v = Vec3::new(1.0, -2.0, 3.5);
    let m: mint::Vector3<f32> = v.into();
    assert_eq!((m.x, m.y, m.z), (1.0, -2.0, 3.5));
    assert_eq!(Vec3::from(m), v);
    let p: mint::Point3<f32> = v.into();
    assert_eq!(Vec3::from(p), v);
}
