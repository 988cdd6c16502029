//! Checks of the 256-bit reference itself: the published values, and the
//! crate's independent f64 quadrature oracle (`tests/common/oracle.rs` of
//! the crate, included by path) on sampled cases of every polygon family.

#[path = "../../../tests/common/oracle.rs"]
mod oracle;

/// The crate's `f64` area quadrature of the clipped disk (it names the
/// oracle as `super::oracle`).
#[path = "../../../tests/common/disk.rs"]
mod disk;

use formfactor_accuracy::cases::{Case, FAMILIES};
use formfactor_accuracy::reference::{self, Reference};
use formfactor_accuracy::rng::Rng;

fn value(r: Reference) -> f64 {
    r.value().to_f64()
}

fn close(got: f64, want: f64, tol: f64, what: &str) {
    assert!(
        (got - want).abs() <= tol,
        "{what}: got {got:e}, want {want:e}, tol {tol:e}"
    );
}

#[test]
fn published_polygon_values() {
    let z = [0.0_f32, 0.0, 1.0];
    let o = [0.0_f32; 3];
    let rect = |a: f32, b: f32, c: f32| vec![[0.0, 0.0, c], [0.0, b, c], [a, b, c], [a, 0.0, c]];
    close(
        value(reference::polygon(o, z, &rect(1.0, 1.0, 1.0))),
        0.138_531_606_0,
        1e-10,
        "B-3 1,1,1",
    );
    close(
        value(reference::polygon(o, z, &rect(2.0, 1.0, 1.0))),
        0.167_375_009_9,
        1e-10,
        "B-3 2,1,1",
    );
    close(
        value(reference::polygon(o, z, &rect(0.5, 0.5, 1.0))),
        0.059_864_117_6,
        1e-10,
        "B-3 .5,.5,1",
    );
    let sq = |h: f32, s: f32| vec![[-s, -s, h], [-s, s, h], [s, s, h], [s, -s, h]];
    close(
        value(reference::polygon(o, z, &sq(1.0, 0.5))),
        0.239_456_470_5,
        1e-10,
        "unit square",
    );
    close(
        value(reference::polygon(o, z, &sq(1.0, 0.0005))),
        3.183_097_801e-7,
        1e-13,
        "tiny square (0.0005 rounds up in f32)",
    );
    close(
        value(reference::polygon(o, z, &sq(1e-3, 0.5))),
        0.999_996_726_8,
        1e-10,
        "close square",
    );
    let mut rev = sq(1.0, 0.5);
    rev.reverse();
    assert!(
        reference::polygon(o, z, &rev).is_structural_zero(),
        "reversed"
    );
    let perp = vec![
        [0.0, 1.0, 0.0],
        [1.0, 1.0, 0.0],
        [1.0, 1.0, 1.0],
        [0.0, 1.0, 1.0],
    ];
    close(
        value(reference::polygon(o, z, &perp)),
        0.055_734_197_0,
        1e-10,
        "perpendicular",
    );
    let half = vec![
        [-0.5, 1.0, -0.5],
        [0.5, 1.0, -0.5],
        [0.5, 1.0, 0.5],
        [-0.5, 1.0, 0.5],
    ];
    close(
        value(reference::polygon(o, z, &half)),
        0.027_855_382_4,
        1e-10,
        "half clipped",
    );
    let behind = vec![
        [-0.5, 1.0, -1.5],
        [0.5, 1.0, -1.5],
        [0.5, 1.0, -0.5],
        [-0.5, 1.0, -0.5],
    ];
    assert!(
        reference::polygon(o, z, &behind).is_structural_zero(),
        "wholly behind"
    );
    let back = vec![
        [-0.5, -0.5, -1.0],
        [0.5, -0.5, -1.0],
        [0.5, 0.5, -1.0],
        [-0.5, 0.5, -1.0],
    ];
    assert!(
        reference::polygon(o, z, &back).is_structural_zero(),
        "behind the receiver"
    );
}

#[test]
fn published_kernel_and_disk_values() {
    let (o, z, mz) = ([0.0_f32; 3], [0.0_f32, 0.0, 1.0], [0.0_f32, 0.0, -1.0]);
    close(
        value(reference::kernel(o, z, [0.0, 0.0, 1.0], mz)),
        1.0 / core::f64::consts::PI,
        1e-15,
        "kernel",
    );
    assert!(
        reference::kernel(o, z, [0.0, 0.0, 1.0], z).is_structural_zero(),
        "back to back"
    );
    let pi = core::f64::consts::PI as f32;
    for (r, want) in [(1.0_f32, 0.5), (0.1, 0.009_900_99), (3.0, 0.9)] {
        let a = pi * r * r;
        close(
            value(reference::disk(o, z, [0.0, 0.0, 1.0], mz, a)),
            want,
            1e-7,
            "coaxial disk",
        );
    }
    close(
        value(reference::disk(o, z, [1.0, 0.0, 1.0], mz, pi)),
        0.166_666_7,
        1e-7,
        "offset disk",
    );
}

/// The reference against adaptive quadrature of the kernel (a different
/// method: no contour, no atan2) on sampled cases of the polygon families.
#[test]
fn agrees_with_quadrature() {
    let mut checked = 0;
    for (f, fam) in FAMILIES.iter().enumerate() {
        if matches!(fam.name, "disk" | "kernel" | "tiny-far" | "huge-close") {
            continue; // tiny or huge sources are beyond the quadrature's reach
        }
        if fam.name.starts_with("xdisk") {
            continue; // exact disks: exact_disk_against_howell_and_area_quadrature
        }
        for i in 0..40 {
            let Case::Polygon { p, n, v } = (fam.make)(&mut Rng::for_case(7, f, i)) else {
                panic!("{} is not a polygon family", fam.name);
            };
            let r = value(reference::polygon(p, n, &v));
            let poly: Vec<oracle::V3> = v.iter().map(|&x| oracle::V3::from_f32(x)).collect();
            let q = oracle::polygon_quadrature_tol(
                oracle::V3::from_f32(p),
                oracle::V3::from_f32(n),
                &poly,
                1e-10,
            );
            let c =
                oracle::polygon_contour(oracle::V3::from_f32(p), oracle::V3::from_f32(n), &poly);
            // Offset sources are non-planar by the rounding of their world
            // coordinates (the contour sum and a planar quadrature differ
            // there); near-plane and near-edge receivers sit next to the
            // kernel's singularity, beyond the quadrature's reach.
            if !matches!(fam.name, "offset" | "near-plane" | "near-edge") {
                close(
                    r,
                    q,
                    1e-7 + 1e-6 * q.abs(),
                    &format!("{} case {i} vs quadrature", fam.name),
                );
            }
            close(r, c, 1e-9, &format!("{} case {i} vs f64 contour", fam.name));
            checked += 1;
        }
    }
    assert!(checked > 200);
}

/// The ill-conditioned families' sources are exactly planar in `f32` (and
/// their vertices exactly the `f64` values they were built from).
#[test]
fn ill_conditioned_sources_are_exactly_planar() {
    use rug::Float;
    let hp = |x: f32| Float::with_val(256, x);
    for (f, fam) in FAMILIES.iter().enumerate() {
        if !matches!(fam.name, "near-plane" | "near-edge" | "huge-close") {
            continue;
        }
        for i in 0..200 {
            let Case::Polygon { v, .. } = (fam.make)(&mut Rng::for_case(11, f, i)) else {
                panic!("{} is not a polygon family", fam.name);
            };
            let d: Vec<[Float; 3]> = v
                .iter()
                .map(|x| [0, 1, 2].map(|k| hp(x[k]) - hp(v[0][k])))
                .collect();
            // A normal from two edges that are not parallel.
            let cross = |a: &[Float; 3], b: &[Float; 3]| {
                [
                    Float::with_val(256, &a[1] * &b[2]) - Float::with_val(256, &a[2] * &b[1]),
                    Float::with_val(256, &a[2] * &b[0]) - Float::with_val(256, &a[0] * &b[2]),
                    Float::with_val(256, &a[0] * &b[1]) - Float::with_val(256, &a[1] * &b[0]),
                ]
            };
            let nrm = (2..d.len())
                .map(|j| cross(&d[1], &d[j]))
                .find(|c| c.iter().any(|x| !x.is_zero()))
                .expect("non-degenerate");
            for (j, x) in d.iter().enumerate() {
                let dot = Float::with_val(256, &nrm[0] * &x[0])
                    + Float::with_val(256, &nrm[1] * &x[1])
                    + Float::with_val(256, &nrm[2] * &x[2]);
                assert!(
                    dot.is_zero(),
                    "{} case {i} vertex {j} off the plane by {dot}",
                    fam.name
                );
            }
        }
    }
}

#[test]
fn exact_disk_against_howell_and_area_quadrature() {
    let z = [0.0_f32, 0.0, 1.0];
    let down = [0.0_f32, 0.0, -1.0];
    let o = [0.0_f32; 3];
    for (r, h) in [(1.0_f32, 1.0_f32), (0.1, 1.0), (3.0, 1.0)] {
        close(
            value(reference::exact_disk(o, z, [0.0, 0.0, h], down, r)),
            oracle::coaxial_disk(f64::from(r), f64::from(h)),
            1e-14,
            "coaxial disk",
        );
    }
    for (r, h, a) in [
        (1.0_f32, 1.0_f32, 1.0_f32),
        (0.1, 1.0, 5.0),
        (2.0, 0.5, 1.0),
    ] {
        let want = oracle::offset_disk(f64::from(r), f64::from(h), f64::from(a));
        close(
            value(reference::exact_disk(o, z, [a, 0.0, h], down, r)),
            want,
            1e-12 * want.max(1e-3),
            "offset disk",
        );
    }
    // The xdisk families, sampled (grazing poses left out: the quadrature
    // is slow there): the 256-bit contour against the f64 area quadrature
    // (its target 1e-10; asserted 1e-8 of the result, plus 1e-15).
    let v = |a: [f32; 3]| oracle::V3::new(f64::from(a[0]), f64::from(a[1]), f64::from(a[2]));
    for (fi, fam) in FAMILIES.iter().enumerate() {
        if !fam.name.starts_with("xdisk") || fam.name == "xdisk-graze" {
            continue;
        }
        for i in 0..8 {
            let Case::DiskExact { p, n, c, m, radius } =
                (fam.make)(&mut Rng::for_case(20_250_505, fi, i))
            else {
                panic!("{} makes no exact disk", fam.name);
            };
            let r = value(reference::exact_disk(p, n, c, m, radius));
            // The quadrature does not converge in reasonable time for disks
            // below 1e-4 of their distance (the 256-bit contour has no such
            // limit; those are left to the crate's agreement with it).
            let d = v(c).sub(v(p)).norm();
            if f64::from(radius) < 1e-4 * d {
                continue;
            }
            let q = disk::disk_quadrature_tol(v(p), v(n), v(c), v(m), f64::from(radius), 1e-10);
            close(r, q, 1e-8 * q + 1e-15, &format!("{} case {i}", fam.name));
        }
    }
}
