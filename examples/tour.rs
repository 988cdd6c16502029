//! A tour of `formfactor` on a small office scene: a 0.6 m square ceiling
//! panel luminaire, a desk under it, a wall beside it and a tilted screen.
//!
//! Run with `cargo run --release --example tour`. It prints each method's
//! value next to the exact one and what it means as illuminance
//! (`E = π · L · F` under a Lambertian panel of luminance `L`), and ends
//! with assertions, so running it checks it.

use core::f32::consts::PI;

use formfactor::{
    Unoccluded, Vec3, clip_polygon, pair_is_culled, point_to_disk, point_to_point,
    point_to_polygon, point_to_polygon_disks, with_visibility,
};

/// Luminance of the panel, cd/m².
const L: f32 = 3000.0;
/// Ceiling height and desk height, m.
const CEILING: f32 = 2.8;
const DESK: f32 = 0.75;

/// The element-to-parallel-rectangle closed form (corner above the
/// element), in f64, independent of the crate.
fn corner_rectangle(a: f64, b: f64, c: f64) -> f64 {
    let (x, y) = (a / c, b / c);
    let (sx, sy) = ((1.0 + x * x).sqrt(), (1.0 + y * y).sqrt());
    (x / sx * (y / sx).atan() + y / sy * (x / sy).atan()) / (2.0 * core::f64::consts::PI)
}

fn lux(f: f32) -> f32 {
    PI * L * f
}

fn main() -> Result<(), formfactor::Error> {
    // The panel, emitting downwards: counter-clockwise as seen from below.
    let panel = [
        Vec3::new(-0.3, -0.3, CEILING),
        Vec3::new(-0.3, 0.3, CEILING),
        Vec3::new(0.3, 0.3, CEILING),
        Vec3::new(0.3, -0.3, CEILING),
    ];
    let centre = Vec3::new(0.0, 0.0, CEILING);
    let area = 0.36_f32;

    println!("formfactor tour: 0.6 m panel at {CEILING} m, luminance {L} cd/m²\n");

    // 1. A desk point right under the panel: the four methods.
    let desk = Vec3::new(0.0, 0.0, DESK);
    let h = f64::from(CEILING - DESK);
    let closed = 4.0 * corner_rectangle(0.3, 0.3, h);
    let exact = point_to_polygon(desk, Vec3::Z, &panel)?;
    let disk = point_to_disk(desk, Vec3::Z, centre, -Vec3::Z, area)?;
    let sampled = point_to_polygon_disks(desk, Vec3::Z, &panel, 4, &mut Unoccluded)?;
    let kernel = point_to_point(desk, Vec3::Z, centre, -Vec3::Z)? * area;
    println!("desk under the panel (closed form F = {closed:.7}):");
    println!(
        "  point_to_polygon (exact)        F = {exact:.7}  E = {:6.1} lx",
        lux(exact)
    );
    println!(
        "  point_to_disk (one disk)        F = {disk:.7}  E = {:6.1} lx",
        lux(disk)
    );
    println!(
        "  point_to_polygon_disks (4x4x2)  F = {sampled:.7}  E = {:6.1} lx",
        lux(sampled)
    );
    println!(
        "  point_to_point x area (naive)   F = {kernel:.7}  E = {:6.1} lx",
        lux(kernel)
    );
    assert!((f64::from(exact) - closed).abs() < 2e-6 * closed);
    assert!(
        (disk - exact).abs() < 0.01 * exact,
        "on axis the disk is within 1 %"
    );
    assert!((sampled - exact).abs() < 0.01 * exact);
    assert!(
        kernel > exact,
        "the naive kernel overestimates a source this close"
    );

    // 2. A desk point 1.2 m off to the side: the one-disk approximation
    //    drifts, sampling more disks recovers the exact value.
    let side = Vec3::new(1.2, 0.4, DESK);
    let exact = point_to_polygon(side, Vec3::Z, &panel)?;
    let disk = point_to_disk(side, Vec3::Z, centre, -Vec3::Z, area)?;
    let sampled = point_to_polygon_disks(side, Vec3::Z, &panel, 8, &mut Unoccluded)?;
    println!("\ndesk point 1.2 m to the side:");
    println!(
        "  exact F = {exact:.7} ({:.1} lx), one disk {disk:.7}, 8x8x2 disks {sampled:.7}",
        lux(exact)
    );
    assert!((sampled - exact).abs() < 0.005 * exact);

    // 3. A point on the wall x = 1.5, facing into the room (−x): the panel
    //    is wholly in front of the wall's tangent plane.
    let wall = Vec3::new(1.5, 0.0, 1.6);
    let on_wall = point_to_polygon(wall, -Vec3::X, &panel)?;
    println!(
        "\nwall at x = 1.5 m, 1.6 m up: F = {on_wall:.7} ({:.1} lx)",
        lux(on_wall)
    );
    assert!(
        on_wall > 0.0 && on_wall < closed as f32,
        "the wall sees less than the desk below"
    );

    // 4. A screen tilted 80° from the horizontal, facing +x: the panel's
    //    far edge (x = −0.3) is behind the screen's tangent plane, so the
    //    panel straddles it and is clipped to it.
    let screen = Vec3::new(0.15, 0.0, 1.1);
    let tilt = Vec3::new(80f32.to_radians().sin(), 0.0, 80f32.to_radians().cos());
    let clipped = point_to_polygon(screen, tilt, &panel)?;
    let kept = clip_polygon::<5>(&panel, screen, tilt)?;
    let kept_exact = point_to_polygon(screen, tilt, &kept)?;
    println!(
        "\ntilted screen: panel clipped to {} vertices, F = {clipped:.7} ({:.1} lx)",
        kept.len(),
        lux(clipped)
    );
    let behind = panel
        .iter()
        .filter(|v| tilt.dot(**v - screen) < 0.0)
        .count();
    assert_eq!(behind, 2, "two corners of the panel are behind the screen");
    assert!(kept.iter().all(|v| tilt.dot(*v - screen) >= -1e-6));
    assert!(kept.len() == 4 && (kept_exact - clipped).abs() < 1e-6);
    assert!(clipped > 0.0);

    // 5. Culling: the desk top sees the panel; the desk's underside
    //    (facing down) has the panel wholly behind it.
    let top = [
        Vec3::new(-0.8, -0.4, DESK),
        Vec3::new(0.8, -0.4, DESK),
        Vec3::new(0.8, 0.4, DESK),
        Vec3::new(-0.8, 0.4, DESK),
    ];
    let mut under = top;
    under.reverse();
    let top_culled = pair_is_culled(&top, &panel)?;
    let under_culled = pair_is_culled(&under, &panel)?;
    println!(
        "\nculling: desk top vs panel skipped? {top_culled}; underside vs panel skipped? {under_culled}"
    );
    assert!(!top_culled && under_culled);

    // 6. Coarse visibility: a monitor blocks about a quarter of the panel
    //    from the side point; scale the exact factor by that fraction.
    let shaded = with_visibility(exact, 0.75)?;
    println!(
        "side point with 25 % of the panel hidden: F = {shaded:.7} ({:.1} lx)",
        lux(shaded)
    );
    assert!((shaded - 0.75 * exact).abs() < 1e-7);

    println!("\nall checks passed");
    Ok(())
}
