//! Floor illuminance of a 4 m × 3 m room (ceiling 2.6 m) lit by two
//! 0.6 m square ceiling panels, with a table (1.2 m × 0.8 m top at 0.75 m)
//! and a 1.5 m partition standing on the floor: exact shadows with
//! `point_to_polygon_occluded_by` through an `OccluderTree`, on a
//! 400 × 300 grid; written as a false-colour PNG (`docs/shadow_map.png`).
//!
//! Run with `cargo run --release --example shadow_map`. It prints the time
//! per receiver and ends with assertions (under the table's centre both
//! panels are hidden: exactly 0; far from the occluders the map equals the
//! unoccluded `point_to_polygon` bit for bit).

use core::f32::consts::PI;
use std::time::Instant;

use formfactor::{OccluderTree, TreeNode, Vec3, point_to_polygon, point_to_polygon_occluded_by};

const ROOM: (f32, f32) = (4.0, 3.0);
const CEILING: f32 = 2.6;
const NX: usize = 400;
const NY: usize = 300;
/// Panel luminance, cd/m².
const L: f32 = 2500.0;

fn v(x: f32, y: f32, z: f32) -> Vec3 {
    Vec3::new(x, y, z)
}

/// A ceiling panel centred at `(x, y)`, emitting downwards.
fn panel(x: f32, y: f32, s: f32) -> Vec<Vec3> {
    let h = 0.5 * s;
    vec![
        v(x - h, y - h, CEILING),
        v(x - h, y + h, CEILING),
        v(x + h, y + h, CEILING),
        v(x + h, y - h, CEILING),
    ]
}

fn main() {
    let panels = [panel(1.2, 1.5, 0.6), panel(2.9, 1.5, 0.6)];
    let table = vec![
        v(0.6, 1.1, 0.75),
        v(1.8, 1.1, 0.75),
        v(1.8, 1.9, 0.75),
        v(0.6, 1.9, 0.75),
    ];
    let partition = vec![
        v(2.2, 0.3, 0.0),
        v(2.2, 1.8, 0.0),
        v(2.2, 1.8, 1.5),
        v(2.2, 0.3, 1.5),
    ];
    let occluders = vec![table.clone(), partition];
    let mut nodes = vec![TreeNode::EMPTY; OccluderTree::<Vec<Vec3>>::nodes_for(occluders.len())];
    let tree = OccluderTree::build(&occluders, &mut nodes).expect("valid occluders");

    let mut lux = vec![0.0_f32; NX * NY];
    let start = Instant::now();
    for (i, e) in lux.iter_mut().enumerate() {
        let (x, y) = ((i % NX) as f32 + 0.5, (i / NX) as f32 + 0.5);
        let p = v(ROOM.0 * x / NX as f32, ROOM.1 * y / NY as f32, 0.0);
        for s in &panels {
            *e += PI * L * point_to_polygon_occluded_by(p, Vec3::Z, s, &tree).expect("valid scene");
        }
    }
    let t = start.elapsed().as_secs_f64();
    println!(
        "{} receivers x {} panels: {:.0} ns per receiver-panel (occluded, through the tree)",
        NX * NY,
        panels.len(),
        1e9 * t / (NX * NY * panels.len()) as f64
    );
    let hi = lux.iter().cloned().fold(0.0_f32, f32::max);
    println!("floor illuminance: max {hi:.0} lx");

    // False colour: dark blue (0) through red to yellow-white (max).
    let mut rgb = vec![0_u8; 3 * NX * NY];
    for (i, &e) in lux.iter().enumerate() {
        let t = (e / hi).clamp(0.0, 1.0);
        let c = [
            (255.0 * (1.6 * t).min(1.0)) as u8,
            (255.0 * (1.6 * t - 0.6).clamp(0.0, 1.0)) as u8,
            (255.0 * ((0.5 - t).clamp(0.0, 1.0) * 1.2 + (2.5 * t - 1.5).clamp(0.0, 1.0)).min(1.0))
                as u8,
        ];
        // Rows top-down with y up.
        let (x, y) = (i % NX, NY - 1 - i / NX);
        rgb[3 * (y * NX + x)..3 * (y * NX + x) + 3].copy_from_slice(&c);
    }
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/shadow_map.png");
    let file = std::fs::File::create(path).expect("create the PNG");
    let mut enc = png::Encoder::new(std::io::BufWriter::new(file), NX as u32, NY as u32);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    enc.write_header()
        .and_then(|mut w| w.write_image_data(&rgb))
        .expect("write the PNG");
    println!("wrote {path}");

    // Under the table's centre: no panel is visible.
    let under = v(1.2, 1.5, 0.0);
    for s in &panels {
        assert_eq!(
            point_to_polygon_occluded_by(under, Vec3::Z, s, &tree).unwrap(),
            0.0
        );
    }
    // Far from both occluders, in the room's corner: nothing in view.
    let corner = v(3.8, 2.9, 0.0);
    for s in &panels {
        assert_eq!(
            point_to_polygon_occluded_by(corner, Vec3::Z, s, &tree)
                .unwrap()
                .to_bits(),
            point_to_polygon(corner, Vec3::Z, s).unwrap().to_bits()
        );
    }
}
