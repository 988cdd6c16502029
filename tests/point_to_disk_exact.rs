//! The exact disk against an independent `f64` reference (adaptive
//! quadrature of the kernel over the visible area, itself checked against
//! Howell's closed forms), the published values, the dark cases and the
//! errors.

mod common;
use common::disk::{disk_quadrature, whole_disk};
use common::oracle::{V3, coaxial_disk, offset_disk};
use common::{Rng, frame, ulp32, v32, v64};
use formfactor::{Error, Vec3, point_to_disk_exact};

/// A disk pose: receiver, its normal, centre, disk normal, radius.
type Pose = (Vec3, Vec3, Vec3, Vec3, f32);

fn exact(p: &Pose) -> Result<f32, Error> {
    point_to_disk_exact(p.0, p.1, p.2, p.3, p.4)
}

fn reference(p: &Pose) -> f64 {
    disk_quadrature(v64(p.0), v64(p.1), v64(p.2), v64(p.3), p.4 as f64)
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

fn survey(name: &str, rng: &mut Rng, count: usize, make: &dyn Fn(&mut Rng) -> Pose) -> Vec<f64> {
    let mut e: Vec<f64> = (0..count)
        .map(|_| {
            let pose = make(rng);
            let got = exact(&pose).unwrap();
            let want = reference(&pose);
            let u = ulps(got, want);
            if u > 1000.0 {
                println!("{name}: {u:.1} ulp got {got:e} want {want:e} {pose:?}");
            }
            u
        })
        .collect();
    e.sort_by(f64::total_cmp);
    println!(
        "{name}: median {:.2} p90 {:.2} max {:.2} ulp",
        e[e.len() / 2],
        e[e.len() * 9 / 10],
        e[e.len() - 1]
    );
    e
}

#[test]
fn explore() {
    let mut rng = Rng(7);
    survey("front", &mut rng, 100, &|r| {
        let d = r.range(0.3, 5.0);
        let rad = r.range(0.2, 2.0);
        in_front(r, d, rad)
    });
    survey("near", &mut rng, 100, &|r| {
        let d = r.range(0.1, 1.0);
        straddling(r, d, 1.0)
    });
    survey("far", &mut rng, 100, &|r| {
        let d = r.range(1.0, 16.0);
        straddling(r, d, 1.0)
    });
    survey("tiny", &mut rng, 100, &|r| {
        let k = 10f64.powf(r.range(-6.0, -1.3));
        straddling(r, 1.0, k)
    });
}

#[test]
fn reference_matches_howell() {
    let o = V3::new(0.0, 0.0, 0.0);
    let z = V3::new(0.0, 0.0, 1.0);
    let down = V3::new(0.0, 0.0, -1.0);
    for &(r, h) in &[(1.0, 1.0), (0.1, 1.0), (3.0, 1.0)] {
        let q = disk_quadrature(o, z, V3::new(0.0, 0.0, h), down, r);
        assert!((q - coaxial_disk(r, h)).abs() < 1e-10, "{q} {r} {h}");
    }
    for &(r, h, a) in &[(1.0, 1.0, 1.0), (0.1, 1.0, 5.0), (2.0, 0.5, 1.0)] {
        let q = disk_quadrature(o, z, V3::new(a, 0.0, h), down, r);
        let w = offset_disk(r, h, a);
        assert!((q - w).abs() < 1e-10 * w.max(1e-3), "{q} {w}");
    }
    let _ = whole_disk;
}

#[test]
fn debug_one() {
    let p = Vec3::new(0.021963136, 0.0033138064, 0.0022516032);
    let n = Vec3::new(0.038859524, -0.93628395, -0.3490879);
    let c = Vec3::new(-0.8880285, -0.16495198, 0.3811999);
    let m = Vec3::new(0.24703102, 0.7236217, 0.6444744);
    let r = 0.038500685;
    println!("{:e}", point_to_disk_exact(p, n, c, m, r).unwrap());
    println!(
        "{:e}",
        point_to_disk_exact(Vec3::ZERO, n, c - p, m, r).unwrap()
    );
    println!(
        "{:e}",
        point_to_disk_exact(Vec3::ZERO, n, (c - p) * 0.5, m, r * 0.5).unwrap()
    );
}
