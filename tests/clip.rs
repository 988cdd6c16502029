//! `clip_polygon` against the f64 clip, and its output properties.

mod common;
use common::oracle::{area2, clip};
use common::{Rng, V3, convex_polygon, poly64, v32, v64};
use formfactor::{Error, Vec3, clip_polygon};

#[test]
fn random_convex_clips_match_the_f64_clip() {
    let mut rng = Rng(0xC11F_0001);
    let mut cut = 0;
    for _ in 0..2000 {
        let k = 3 + (rng.next_u64() % 6) as usize;
        let (c, m) = (rng.direction().scale(0.5), rng.direction());
        let poly: Vec<Vec3> = convex_polygon(&mut rng, c, m, 1.0, k)
            .into_iter()
            .map(v32)
            .collect();
        let (pp, n) = (v32(rng.direction().scale(0.3)), v32(rng.direction()));
        let got = clip_polygon::<16>(&poly, pp, n).unwrap();
        let want = clip(&poly64(&poly), v64(pp), v64(n).unit());
        assert_eq!(got.len(), want.len(), "{poly:?} {pp:?} {n:?}");
        assert!(
            got.len() <= poly.len() + 1,
            "convex input gains at most one vertex"
        );
        if got.len() != poly.len() {
            cut += 1;
        }
        let nn = v64(n).unit();
        for (g, w) in got.iter().zip(&want) {
            let d = v64(*g).sub(*w).norm();
            assert!(d <= 1e-6, "cut point off by {d}: {g:?} vs {w:?}");
            // On the kept side, to within rounding of the plane.
            let h = nn.dot(v64(*g).sub(v64(pp)));
            assert!(
                h >= -1e-5 * (v64(*g).sub(v64(pp)).norm() + 1e-30),
                "vertex behind the plane by {h}"
            );
        }
        // The kept part keeps the winding: same normal direction.
        if got.len() >= 3 {
            let a = area2(&poly64(&got));
            if a.norm() > 1e-6 {
                assert!(a.dot(area2(&poly64(&poly))) > 0.0, "winding flipped");
            }
        }
    }
    assert!(cut > 500, "too few polygons actually cut: {cut}");
}

#[test]
fn wholly_behind_gives_empty_and_wholly_in_front_is_unchanged() {
    let sq = [
        Vec3::new(0.0, 0.0, -1.0),
        Vec3::new(1.0, 0.0, -1.0),
        Vec3::new(1.0, 1.0, -1.0),
        Vec3::new(0.0, 1.0, -1.0),
    ];
    assert!(
        clip_polygon::<4>(&sq, Vec3::ZERO, Vec3::Z)
            .unwrap()
            .is_empty()
    );
    let all = clip_polygon::<4>(&sq, Vec3::ZERO, -Vec3::Z).unwrap();
    assert_eq!(all.as_slice(), &sq[..]);
    // Vertices on the plane are kept.
    let on = clip_polygon::<4>(&sq, Vec3::new(0.0, 0.0, -1.0), Vec3::Z).unwrap();
    assert_eq!(on.as_slice(), &sq[..]);
}

#[test]
fn non_convex_clip_joins_along_the_plane() {
    // A U shape whose two arms cross the plane z = 0.5: S-H gives one
    // polygon with a bridge along the plane, 8 vertices here.
    let u = [
        Vec3::new(0.0, 0.0, 0.0),
        Vec3::new(3.0, 0.0, 0.0),
        Vec3::new(3.0, 0.0, 1.0),
        Vec3::new(2.0, 0.0, 1.0),
        Vec3::new(2.0, 0.0, 0.2),
        Vec3::new(1.0, 0.0, 0.2),
        Vec3::new(1.0, 0.0, 1.0),
        Vec3::new(0.0, 0.0, 1.0),
    ];
    let got = clip_polygon::<12>(&u, Vec3::new(0.0, 0.0, 0.5), Vec3::Z).unwrap();
    let want = clip(&poly64(&u), V3::new(0.0, 0.0, 0.5), V3::new(0.0, 0.0, 1.0));
    assert_eq!(got.len(), want.len());
    assert!(got.iter().all(|v| v.z >= 0.5));
    assert_eq!(
        clip_polygon::<7>(&u, Vec3::new(0.0, 0.0, 0.5), Vec3::Z),
        Err(Error::CapacityExceeded)
    );
}

#[test]
fn huge_coordinates_clip_without_overflow() {
    let s = 3.0e38_f32;
    let tri = [
        Vec3::new(-s, 0.0, -s),
        Vec3::new(s, 0.0, -s),
        Vec3::new(0.0, 0.0, s),
    ];
    let got = clip_polygon::<4>(&tri, Vec3::ZERO, Vec3::Z).unwrap();
    assert_eq!(got.len(), 3);
    assert!(got.iter().all(|v| v.is_finite() && v.z >= 0.0), "{got:?}");
}
