//! Writes the seed corpora, `seeds/<target>/`, from the published cases in
//! `verification-cases.md` (`formfactor_fuzz::POLYGON_CASES`, `DISK_CASES`
//! and the two point-kernel rows), plus, for each target, one copy of a
//! case with a NaN coordinate so the error paths start covered.
//!
//! Run from `fuzz/`: `cargo run --release --example seed_corpus`. Each file
//! is checked to decode back (through `Arbitrary`) to the input it encodes.
//! A campaign then starts from them with
//! `cargo fuzz run <target> corpus/<target> seeds/<target>` (`.ci/fuzz.sh`
//! does so); libFuzzer writes new inputs to the first folder only.

use std::fs;
use std::path::Path;

use arbitrary::{Arbitrary, Unstructured};
use formfactor::Vec3;
use formfactor_fuzz::inputs::{
    ClipInput, CullingInput, DifferentialInput, DiskInput, DiskSamplingInput, PointInput,
    PolygonInput, SimplicityInput,
};
use formfactor_fuzz::occlusion::OccludedInput;
use formfactor_fuzz::{DISK_CASES, Encode, POLYGON_CASES, RawPolygon, bits, default_pose};

/// The bits of `0.5` as a fraction: `unit01` maps `2^31` to exactly `0.5`,
/// so `range(HALF, -a, a)` is exactly 0.
const HALF: u32 = 1 << 31;

fn write<T>(dir: &Path, name: &str, input: &T)
where
    T: Encode + for<'a> Arbitrary<'a> + PartialEq + core::fmt::Debug,
{
    let mut bytes = Vec::new();
    input.encode(&mut bytes);
    let back = T::arbitrary_take_rest(Unstructured::new(&bytes)).expect("decodes");
    assert_eq!(&back, input, "seed {name} does not decode to itself");
    fs::write(dir.join(name), bytes).expect("write seed");
}

fn polygon(case: usize) -> Vec<Vec3> {
    POLYGON_CASES[case]
        .poly
        .iter()
        .map(|&a| Vec3::from(a))
        .collect()
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("seeds");
    let dir = |t: &str| {
        let d = root.join(t);
        let _ = fs::remove_dir_all(&d);
        fs::create_dir_all(&d).expect("create seed folder");
        d
    };
    let zero = bits(Vec3::ZERO);
    let z = bits(Vec3::Z);
    let nan = [f32::NAN.to_bits(), 0, 0];

    // Point kernel: facing (1/π) and back to back (0).
    let d = dir("point_to_point");
    for (name, ns) in [("facing", -Vec3::Z), ("back_to_back", Vec3::Z)] {
        let input = PointInput {
            receiver: zero,
            receiver_normal: z,
            source: z,
            source_normal: bits(ns),
            scale: 0,
            share: 0,
        };
        write(&d, name, &input);
    }
    let input = PointInput {
        receiver: nan,
        receiver_normal: z,
        source: z,
        source_normal: bits(-Vec3::Z),
        scale: 0,
        share: 0,
    };
    write(&d, "nan", &input);

    // Point to disk: the published disks (radius r at height h, offset).
    let d = dir("point_to_disk");
    for (i, c) in DISK_CASES.iter().enumerate() {
        let input = DiskInput {
            receiver: zero,
            receiver_normal: z,
            center: bits(Vec3::new(c.offset, 0.0, c.h)),
            disk_normal: bits(-Vec3::Z),
            area: (core::f32::consts::PI * c.r * c.r).to_bits(),
            visible: 1.0_f32.to_bits(),
            form_factor: 0.5_f32.to_bits(),
            share: 0,
        };
        write(&d, &format!("case_{i}"), &input);
    }
    let input = DiskInput {
        receiver: zero,
        receiver_normal: z,
        center: z,
        disk_normal: bits(-Vec3::Z),
        area: f32::NAN.to_bits(),
        visible: f32::NAN.to_bits(),
        form_factor: f32::INFINITY.to_bits(),
        share: 0,
    };
    write(&d, "nan", &input);

    // The exact disk: the published disks by radius, a straddling tilted
    // disk, radius 0, and a NaN.
    let d = dir("point_to_disk_exact");
    for (i, c) in DISK_CASES.iter().enumerate() {
        let input = DiskInput {
            receiver: zero,
            receiver_normal: z,
            center: bits(Vec3::new(c.offset, 0.0, c.h)),
            disk_normal: bits(-Vec3::Z),
            area: c.r.to_bits(),
            visible: HALF,
            form_factor: 0,
            share: 0,
        };
        write(&d, &format!("case_{i}"), &input);
    }
    let tilted = DiskInput {
        receiver: zero,
        receiver_normal: z,
        center: bits(Vec3::new(2.0, 0.0, 0.1)),
        disk_normal: bits(Vec3::new(-0.8, 0.0, -0.6)),
        area: 1.0_f32.to_bits(),
        visible: HALF,
        form_factor: 0,
        share: 0,
    };
    write(&d, "straddling", &tilted);
    let zero_radius = DiskInput {
        area: 0,
        ..tilted.clone()
    };
    write(&d, "radius_0", &zero_radius);
    let nan_radius = DiskInput {
        area: f32::NAN.to_bits(),
        ..tilted
    };
    write(&d, "nan", &nan_radius);

    // The published polygons, as raw input (receiver 0, normal +z).
    let raw = |case: usize| RawPolygon::from_vertices(&polygon(case));
    let d = dir("point_to_polygon");
    for i in 0..POLYGON_CASES.len() {
        let input = PolygonInput {
            receiver: zero,
            normal: z,
            raw: raw(i),
            pose: default_pose(),
            shift: 1,
            translate: [HALF; 3],
            split: 1,
            scale: 0,
        };
        write(&d, &format!("case_{i}"), &input);
    }
    let mut nan_poly = raw(3);
    nan_poly.verts[2] = nan;
    let input = PolygonInput {
        receiver: zero,
        normal: z,
        raw: nan_poly.clone(),
        pose: default_pose(),
        shift: 1,
        translate: [HALF; 3],
        split: 1,
        scale: 0,
    };
    write(&d, "nan", &input);

    // Clip: each published polygon against the receiver's tangent plane.
    let d = dir("clip_polygon");
    for i in 0..POLYGON_CASES.len() {
        let input = ClipInput {
            raw: raw(i),
            plane_point: zero,
            plane_normal: z,
            pose: default_pose(),
            cut_point: [HALF; 3],
            shift: 1,
        };
        write(&d, &format!("case_{i}"), &input);
    }
    let input = ClipInput {
        raw: nan_poly.clone(),
        plane_point: zero,
        plane_normal: z,
        pose: default_pose(),
        cut_point: [HALF; 3],
        shift: 1,
    };
    write(&d, "nan", &input);

    // Culling: each published polygon against the unit square above the
    // receiver (case 3), which faces down.
    let d = dir("culling");
    for i in 0..POLYGON_CASES.len() {
        let input = CullingInput {
            a: raw(i),
            b: raw(3),
            pose_a: default_pose(),
            pose_b: default_pose(),
        };
        write(&d, &format!("case_{i}"), &input);
    }
    let input = CullingInput {
        a: nan_poly.clone(),
        b: raw(3),
        pose_a: default_pose(),
        pose_b: default_pose(),
    };
    write(&d, "nan", &input);

    // Disk sampling: the published polygons, 8 subdivisions, unoccluded.
    let d = dir("disk_sampling");
    for i in 0..POLYGON_CASES.len() {
        let input = DiskSamplingInput {
            receiver: zero,
            normal: z,
            raw: raw(i),
            subdivisions: 8,
            visible: [1.0_f32.to_bits(); 4],
            pose: default_pose(),
            constant: HALF,
            translate: [HALF; 3],
        };
        write(&d, &format!("case_{i}"), &input);
    }
    let input = DiskSamplingInput {
        receiver: zero,
        normal: z,
        raw: raw(3),
        subdivisions: 2,
        visible: [1.0_f32.to_bits(), f32::NAN.to_bits(), 0, 2.0_f32.to_bits()],
        pose: default_pose(),
        constant: HALF,
        translate: [HALF; 3],
    };
    write(&d, "invalid_visibility", &input);

    // Differential: every published case, unmoved.
    let d = dir("differential");
    let cases = POLYGON_CASES.len() + DISK_CASES.len() + 2;
    for i in 0..cases {
        let input = DifferentialInput {
            receiver: [HALF; 3],
            normal: [HALF, HALF, u32::MAX],
            direction: [HALF, HALF, u32::MAX],
            distance: HALF,
            tilt: [HALF; 3],
            extent: HALF,
            shape: default_pose().shape,
            quadrature: 0,
            case: i as u8,
            rotation: 0,
            scale: 0,
            translate: [HALF; 3],
        };
        write(&d, &format!("case_{i}"), &input);
    }
    println!("seeds written to {}", root.display());

    // Occluded point factor: the first published polygon with a plate
    // between (raw), one with a NaN occluder, and constructed scenes.
    let d = dir("point_to_polygon_occluded");
    let plate = [
        Vec3::new(-0.1, -0.1, 0.5),
        Vec3::new(0.1, -0.1, 0.5),
        Vec3::new(0.1, 0.1, 0.5),
        Vec3::new(-0.1, 0.1, 0.5),
    ];
    for (name, count, bad) in [("plate", 1_u8, false), ("none", 0, false), ("nan", 1, true)] {
        let mut occ = RawPolygon::from_vertices(&plate);
        if bad {
            occ.verts[1] = nan;
        }
        let input = OccludedInput {
            receiver: zero,
            normal: z,
            source: raw(0),
            occluders: [occ.clone(), occ],
            count,
            scene: [HALF; 20],
        };
        write(&d, name, &input);
    }
    for k in 0..4_u32 {
        let mut scene = [HALF; 20];
        for (i, s) in scene.iter_mut().enumerate() {
            *s = (i as u32 + 1)
                .wrapping_mul(0x9E37_79B9)
                .wrapping_add(k.wrapping_mul(0x85EB_CA6B));
        }
        let input = OccludedInput {
            receiver: zero,
            normal: z,
            source: raw(0),
            occluders: [
                RawPolygon::from_vertices(&plate),
                RawPolygon::from_vertices(&plate),
            ],
            count: 2,
            scene,
        };
        write(&d, &format!("scene_{k}"), &input);
    }

    // Simplicity: the published polygons raw, and on the grid a square, a
    // bow-tie and a square with a repeated vertex (the sweep's up-front
    // case); one raw polygon with a NaN.
    let d = dir("simplicity");
    let grid = |cells: &[[u8; 2]]| {
        let mut c = [[0_u8; 2]; 64];
        for (o, x) in c.iter_mut().zip(cells) {
            *o = *x;
        }
        c
    };
    let shapes: [&[[u8; 2]]; 3] = [
        &[[0, 0], [3, 0], [3, 3], [0, 3]],
        &[[0, 0], [3, 3], [3, 0], [0, 3]],
        &[[0, 0], [3, 0], [3, 0], [3, 3], [0, 3]],
    ];
    for (i, shape) in shapes.iter().enumerate() {
        let input = SimplicityInput {
            raw: raw(i % POLYGON_CASES.len()),
            count: shape.len() as u8,
            grid: 2,
            cells: grid(shape),
            ulps: [[2, 2]; 64],
            scale: 100,
            shift: i as u8,
        };
        write(&d, &format!("case_{i}"), &input);
    }
    let input = SimplicityInput {
        raw: nan_poly.clone(),
        count: 0,
        grid: 0,
        cells: [[0, 0]; 64],
        ulps: [[2, 2]; 64],
        scale: 100,
        shift: 0,
    };
    write(&d, "nan", &input);
}
