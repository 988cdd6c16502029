//! The public API compiles from an outside crate with the signatures the
//! crate promises (integration tests are outside crates).

use formfactor::{Error, LocatedError, Vec3};

/// The clip's output type at capacity 8.
type Clipped = Result<heapless::Vec<Vec3, 8>, Error>;

#[test]
fn signatures_are_as_documented() {
    let _: fn(Vec3, Vec3, Vec3, Vec3) -> Result<f32, Error> = formfactor::point_to_point;
    let _: fn(Vec3, Vec3, Vec3, Vec3, f32) -> Result<f32, Error> = formfactor::point_to_disk;
    let _: fn(Vec3, Vec3, &[Vec3]) -> Result<f32, Error> = formfactor::point_to_polygon;
    let _: fn(&[Vec3], Vec3, Vec3) -> Clipped = formfactor::clip_polygon::<8>;
    let _: fn(&[Vec3], &[Vec3]) -> Result<bool, LocatedError> = formfactor::is_wholly_behind;
    let _: fn(&[Vec3], &[Vec3]) -> Result<bool, LocatedError> = formfactor::pair_is_culled;
    let _: fn(&[Vec3], &[Vec3]) -> Result<f32, LocatedError> = formfactor::polygon_to_polygon;
    let _: fn(f32, f32) -> Result<f32, Error> = formfactor::with_visibility;
    let _: fn(f32) -> f32 = formfactor::projected_solid_angle;
    const V: Vec3 = Vec3::new(1.0, 2.0, 3.0);
    let v = Vec3 {
        x: 1.0,
        y: 2.0,
        z: 3.0,
    };
    assert_eq!(v, V);
    assert_eq!(Vec3::default(), Vec3::ZERO);
    // Vector operations.
    assert_eq!(V + V, V * 2.0);
    assert_eq!(V - V, Vec3::ZERO);
    assert_eq!(-V, V * -1.0);
    assert_eq!(2.0 * V, V / 0.5);
    assert_eq!(Vec3::X.cross(Vec3::Y), Vec3::Z);
    assert_eq!(V.dot(Vec3::Y), 2.0);
    assert_eq!(Vec3::new(3.0, 4.0, 0.0).length(), 5.0);
    assert_eq!(Vec3::new(3e30, 4e30, 0.0).length(), 5e30);
    assert_eq!(Vec3::new(0.0, 0.0, 7e-40).normalize(), Some(Vec3::Z));
    assert_eq!(Vec3::ZERO.normalize(), None);
    let a: [f32; 3] = V.into();
    assert_eq!(Vec3::from(a), V);
    // Error is Copy, Eq, Debug, Display and core::error::Error.
    fn traits<T: Copy + Eq + core::fmt::Debug + core::fmt::Display + core::error::Error>() {}
    traits::<Error>();
    // Closures are visibility hooks.
    let mut hook = |_: Vec3, _: Vec3| 1.0_f32;
    let f =
        formfactor::point_to_disk_visible(Vec3::ZERO, Vec3::Z, Vec3::Z, -Vec3::Z, 1.0, &mut hook);
    assert!(f.is_ok());
    let dynamic: &mut dyn formfactor::Visibility = &mut hook;
    let g = formfactor::point_to_disk_visible(Vec3::ZERO, Vec3::Z, Vec3::Z, -Vec3::Z, 1.0, dynamic);
    assert_eq!(f, g);
}
