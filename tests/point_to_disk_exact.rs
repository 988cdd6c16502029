//! The exact disk against an independent `f64` reference (adaptive
//! quadrature of the kernel over the visible area, itself checked against
//! Howell's closed forms), the published values, the dark cases and the
//! errors.

mod common;
use common::disk::{disk_quadrature_tol, whole_disk};
use common::oracle::{V3, area2, clip, coaxial_disk, offset_disk};
use common::{Rng, frame, ulp32, v32, v64};
use formfactor::point_to_polygon;
use formfactor::{Error, Vec3, point_to_disk_exact};

/// A disk pose: receiver, its normal, centre, disk normal, radius.
type Pose = (Vec3, Vec3, Vec3, Vec3, f32);

fn exact(p: &Pose) -> Result<f32, Error> {
    point_to_disk_exact(p.0, p.1, p.2, p.3, p.4)
}

fn reference(p: &Pose) -> f64 {
    disk_quadrature_tol(v64(p.0), v64(p.1), v64(p.2), v64(p.3), p.4 as f64, 1e-9)
}

/// A random straddling pose: the disk's centre at distance `d` in a random
/// direction near the tangent plane, its chord at `ξ₀ ∈ (−1, 1)` of the
/// radius, its front towards the receiver.
fn straddling(rng: &mut Rng, d: f64, radius: f64) -> Pose {
    loop {
        let p = rng.direction().scale(rng.range(0.0, 1.0));
        let n = rng.direction();
        let m = rng.direction();
        let s = n.cross(m).norm();
        let xi0 = rng.range(-0.98, 0.98);
        let zc = -xi0 * radius * s;
        let (u, v) = frame(n);
        let phi = rng.range(0.0, 2.0 * core::f64::consts::PI);
        let inplane = u.scale(phi.cos()).add(v.scale(phi.sin()));
        let l = (d * d - zc * zc).max(0.0).sqrt();
        let c = p.add(inplane.scale(l)).add(n.scale(zc));
        // The receiver in front of the disk, clearly.
        if -(c.sub(p)).dot(m) > 0.05 * d && s > 0.05 {
            return (v32(p), v32(n), v32(c), v32(m), radius as f32);
        }
    }
}

/// A random pose with the disk wholly in front of the tangent plane.
fn in_front(rng: &mut Rng, d: f64, radius: f64) -> Pose {
    loop {
        let p = rng.direction().scale(rng.range(0.0, 1.0));
        let n = rng.direction();
        let dir = rng.direction();
        let c = p.add(dir.scale(d));
        let m = rng.direction();
        let s = n.cross(m).norm();
        let zc = n.dot(dir) * d;
        if -(dir.dot(m)) > 0.05 && zc > radius * s * 1.02 {
            return (v32(p), v32(n), v32(c), v32(m), radius as f32);
        }
    }
}

fn ulps(got: f32, want: f64) -> f64 {
    (got as f64 - want).abs() / ulp32(want)
}

/// Checks `count` poses against the area quadrature: every result within
/// `4 ulp` plus the quadrature's own tolerance (`1e-8` relative, a bound
/// on its `1e-9` target); returns the median error in ulps.
fn check(name: &str, rng: &mut Rng, count: usize, make: &dyn Fn(&mut Rng) -> Pose) -> f64 {
    let mut e: Vec<f64> = (0..count)
        .map(|_| {
            let pose = make(rng);
            let got = exact(&pose).unwrap();
            let want = reference(&pose);
            let err = (got as f64 - want).abs();
            assert!(
                err <= 4.0 * ulp32(want) + 1e-8 * want,
                "{name}: got {got:e} want {want:e} ({:.1} ulp) {pose:?}",
                ulps(got, want)
            );
            assert!((0.0..=1.0).contains(&got));
            ulps(got, want)
        })
        .collect();
    e.sort_by(f64::total_cmp);
    e[e.len() / 2]
}

#[test]
fn in_front_against_area_quadrature() {
    let mut rng = Rng(7);
    let med = check("front", &mut rng, 12, &|r| {
        let d = r.range(0.3, 5.0);
        let rad = r.range(0.2, 2.0);
        in_front(r, d, rad)
    });
    assert!(med <= 2.0, "median {med}");
}

#[test]
fn straddling_against_area_quadrature() {
    let mut rng = Rng(11);
    let near = check("near", &mut rng, 8, &|r| {
        let d = r.range(0.1, 1.0);
        straddling(r, d, 1.0)
    });
    let far = check("far", &mut rng, 8, &|r| {
        let d = r.range(1.0, 16.0);
        straddling(r, d, 1.0)
    });
    let tiny = check("tiny", &mut rng, 8, &|r| {
        let k = 10f64.powf(r.range(-4.0, -1.3));
        straddling(r, 1.0, k)
    });
    assert!(
        near <= 4.0 && far <= 4.0 && tiny <= 4.0,
        "{near} {far} {tiny}"
    );
}

#[test]
fn reference_matches_howell() {
    let o = V3::new(0.0, 0.0, 0.0);
    let z = V3::new(0.0, 0.0, 1.0);
    let down = V3::new(0.0, 0.0, -1.0);
    for &(r, h) in &[(1.0, 1.0), (0.1, 1.0), (3.0, 1.0)] {
        let q = disk_quadrature_tol(o, z, V3::new(0.0, 0.0, h), down, r, 1e-10);
        assert!((q - coaxial_disk(r, h)).abs() < 1e-10, "{q} {r} {h}");
    }
    for &(r, h, a) in &[(1.0, 1.0, 1.0), (0.1, 1.0, 5.0), (2.0, 0.5, 1.0)] {
        let q = disk_quadrature_tol(o, z, V3::new(a, 0.0, h), down, r, 1e-10);
        let w = offset_disk(r, h, a);
        assert!((q - w).abs() < 1e-10 * w.max(1e-3), "{q} {w}");
    }
}

#[test]
fn published_values() {
    // Coaxial and parallel: R² / (R² + h²) (Howell), and the offset disk.
    let z = Vec3::new(0.0, 0.0, 1.0);
    let down = Vec3::new(0.0, 0.0, -1.0);
    for &(r, h) in &[(1.0_f32, 1.0_f32), (0.1, 1.0), (3.0, 1.0), (1.0, 1e-3)] {
        let got = point_to_disk_exact(Vec3::ZERO, z, Vec3::new(0.0, 0.0, h), down, r).unwrap();
        let want = coaxial_disk(r as f64, h as f64);
        assert!(ulps(got, want) <= 2.0, "{got} {want}");
    }
    for &(r, h, a) in &[
        (1.0_f32, 1.0_f32, 1.0_f32),
        (0.1, 1.0, 5.0),
        (2.0, 0.5, 1.0),
    ] {
        let got = point_to_disk_exact(Vec3::ZERO, z, Vec3::new(a, 0.0, h), down, r).unwrap();
        let want = offset_disk(r as f64, h as f64, a as f64);
        assert!(ulps(got, want) <= 4.0, "{got} {want}");
    }
    // The closed form in its plain arrangement, on well-conditioned poses.
    let mut rng = Rng(3);
    for _ in 0..200 {
        let pose = {
            let (d, r) = (rng.range(1.0, 4.0), rng.range(0.2, 1.0));
            in_front(&mut rng, d, r)
        };
        let want = whole_disk(
            v64(pose.0),
            v64(pose.1),
            v64(pose.2),
            v64(pose.3),
            pose.4 as f64,
        );
        let got = exact(&pose).unwrap();
        assert!(ulps(got, want) <= 16.0, "{got} {want} {pose:?}");
    }
}

#[test]
fn dark_is_exactly_zero() {
    let z = Vec3::new(0.0, 0.0, 1.0);
    let down = Vec3::new(0.0, 0.0, -1.0);
    let up = Vec3::new(0.0, 0.0, 1.0);
    // Receiver behind the disk's plane, in it, at its centre.
    assert_eq!(
        point_to_disk_exact(Vec3::ZERO, z, Vec3::new(0.0, 0.0, 1.0), up, 1.0),
        Ok(0.0)
    );
    assert_eq!(
        point_to_disk_exact(Vec3::ZERO, z, Vec3::new(0.5, 0.0, 0.0), Vec3::X, 1.0),
        Ok(0.0)
    );
    assert_eq!(
        point_to_disk_exact(Vec3::ZERO, z, Vec3::ZERO, down, 1.0),
        Ok(0.0)
    );
    // Wholly behind the tangent plane, and touching it from behind.
    let tilt = Vec3::new(1.0, 0.0, 0.0);
    assert_eq!(
        point_to_disk_exact(Vec3::ZERO, z, Vec3::new(-3.0, 0.0, -1.0), tilt * -1.0, 1.0),
        Ok(0.0)
    );
    assert_eq!(
        point_to_disk_exact(
            Vec3::ZERO,
            z,
            Vec3::new(-3.0, 0.0, -1.0),
            Vec3::new(-1.0, 0.0, 0.0),
            1.0
        ),
        Ok(0.0)
    );
    // Random dark poses: the reference's own decision in f64.
    let mut rng = Rng(5);
    let mut seen = 0;
    while seen < 2000 {
        let p = rng.direction().scale(rng.range(0.0, 1.0));
        let n = rng.direction();
        let c = p.add(rng.direction().scale(rng.range(0.1, 10.0)));
        let m = rng.direction();
        let rad = rng.range(0.01, 3.0);
        let d = c.sub(p);
        let s = n.cross(m).norm();
        let behind = d.dot(m) > 1e-6 * d.norm();
        let wholly_behind = n.dot(d) < -rad * s - 1e-6 * d.norm();
        if behind || wholly_behind {
            let pose = (v32(p), v32(n), v32(c), v32(m), rad as f32);
            assert_eq!(exact(&pose), Ok(0.0), "{pose:?}");
            seen += 1;
        }
    }
}

#[test]
fn errors() {
    let (p, n, c, m) = (
        Vec3::ZERO,
        Vec3::Z,
        Vec3::new(0.0, 0.0, 1.0),
        Vec3::new(0.0, 0.0, -1.0),
    );
    for bad in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
        let v = Vec3::new(0.0, bad, 0.0);
        assert_eq!(point_to_disk_exact(v, n, c, m, 1.0), Err(Error::NonFinite));
        assert_eq!(point_to_disk_exact(p, v, c, m, 1.0), Err(Error::NonFinite));
        assert_eq!(point_to_disk_exact(p, n, v, m, 1.0), Err(Error::NonFinite));
        assert_eq!(point_to_disk_exact(p, n, c, v, 1.0), Err(Error::NonFinite));
        assert_eq!(point_to_disk_exact(p, n, c, m, bad), Err(Error::NonFinite));
    }
    assert_eq!(
        point_to_disk_exact(p, Vec3::ZERO, c, m, 1.0),
        Err(Error::ZeroNormal)
    );
    assert_eq!(
        point_to_disk_exact(p, n, c, Vec3::ZERO, 1.0),
        Err(Error::ZeroNormal)
    );
    assert_eq!(
        point_to_disk_exact(p, n, c, m, -1.0),
        Err(Error::NegativeRadius)
    );
    assert_eq!(point_to_disk_exact(p, n, c, m, -0.0), Ok(0.0));
    assert_eq!(point_to_disk_exact(p, n, c, m, 0.0), Ok(0.0));
    // Extreme but finite inputs are not errors.
    for &(s, r) in &[
        (1e-30_f32, 1e-30_f32),
        (1e30, 1e30),
        (1.0, 3e38),
        (1.0, 1e-45),
    ] {
        let f = point_to_disk_exact(p, n, c * s, m, r).unwrap();
        assert!((0.0..=1.0).contains(&f), "{s} {r} {f}");
    }
}

#[test]
fn scale_invariant_and_extreme_scales() {
    let mut rng = Rng(13);
    for _ in 0..300 {
        let pose = if rng.range(0.0, 1.0) < 0.5 {
            {
                let (d, r) = (rng.range(0.3, 5.0), rng.range(0.2, 2.0));
                in_front(&mut rng, d, r)
            }
        } else {
            {
                let d = rng.range(0.2, 5.0);
                straddling(&mut rng, d, 1.0)
            }
        };
        let f = exact(&pose).unwrap();
        for &k in &[2f32.powi(-100), 2f32.powi(60)] {
            let g = point_to_disk_exact(pose.0 * k, pose.1, pose.2 * k, pose.3 * 0.5, pose.4 * k)
                .unwrap();
            assert!(
                (g - f).abs() <= 8.0 * f32::EPSILON * f.max(1e-30),
                "{f} {g} {k} {pose:?}"
            );
        }
    }
}

#[test]
fn continuous_across_the_tangent_plane() {
    // A tilted disk moved along the receiver normal through the heights
    // where it starts and stops straddling: no jump between the whole-disk
    // closed form and the straddling one.
    let n = Vec3::Z;
    let m = Vec3::new(-0.6, 0.0, -0.8);
    let s = 0.6_f64;
    for &(x, rad) in &[(2.0_f32, 1.0_f32), (1.2, 1.0), (50.0, 0.01)] {
        let edge = rad as f64 * s;
        let top =
            point_to_disk_exact(Vec3::ZERO, n, Vec3::new(x, 0.0, edge as f32), m, rad).unwrap();
        for &side in &[1.0, -1.0] {
            let mut last = None;
            for i in -20..=20 {
                let zc = side * edge * (1.0 + i as f64 * 1e-4);
                let f = point_to_disk_exact(Vec3::ZERO, n, Vec3::new(x, 0.0, zc as f32), m, rad)
                    .unwrap();
                if let Some(g) = last {
                    let step: f32 = f - g;
                    assert!(step.abs() <= 1e-3 * top, "{x} {rad} {zc} {f} {g}");
                }
                last = Some(f);
            }
        }
    }
}

#[test]
fn agrees_with_a_fine_inscribed_polygon() {
    // A regular 256-gon inscribed in the disk misses a share
    // 1 − sin(x)/x (x = 2π/256, 1.0e-4) of its area: its F is below the
    // disk's, by a few times that share at most (the kernel varies over
    // the missing rim).
    let mut rng = Rng(17);
    const K: usize = 256;
    for i in 0..40 {
        let pose = if i % 2 == 0 {
            {
                let (d, r) = (rng.range(0.5, 5.0), rng.range(0.2, 1.0));
                in_front(&mut rng, d, r)
            }
        } else {
            {
                let d = rng.range(0.5, 5.0);
                straddling(&mut rng, d, 1.0)
            }
        };
        let (u, w) = frame(v64(pose.3).unit());
        let c = v64(pose.2);
        let verts: Vec<Vec3> = (0..K)
            .map(|k| {
                let a = (k as f64) * core::f64::consts::TAU / K as f64;
                v32(c
                    .add(u.scale(pose.4 as f64 * a.cos()))
                    .add(w.scale(pose.4 as f64 * a.sin())))
            })
            .collect();
        let poly = point_to_polygon(pose.0, pose.1, &verts);
        let Ok(poly) = poly else { continue };
        let disk = exact(&pose).unwrap();
        // The deficit: the share of the visible disk area that the clipped
        // polygon misses, both in f64 on the f32 inputs.
        let (p, n, m) = (v64(pose.0), v64(pose.1).unit(), v64(pose.3).unit());
        let rad = pose.4 as f64;
        let (dc, s) = (c.sub(p), n.cross(m).norm());
        let xi0 = (-n.dot(dc) / (rad * s)).clamp(-1.0, 1.0);
        let seg = rad * rad * (xi0.acos() - xi0 * (1.0 - xi0 * xi0).sqrt());
        let vis = clip(&verts.iter().map(|&v| v64(v)).collect::<Vec<_>>(), p, n);
        let area = if vis.len() >= 3 {
            0.5 * area2(&vis).norm()
        } else {
            0.0
        };
        let deficit = (1.0 - area / seg).max(0.0);
        let gap = disk as f64 - poly as f64;
        assert!(gap >= -1e-6 * disk as f64, "{disk} {poly} {pose:?}");
        assert!(
            gap <= 4.0 * deficit * disk as f64 + 1e-6 * disk as f64 + 1e-12,
            "{disk} {poly} {gap:e} {deficit:e} {pose:?}"
        );
    }
}
