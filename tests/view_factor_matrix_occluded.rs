//! `view_factor_matrix_occluded` on enclosures that only conserve when
//! obstruction is right: a box inside a box, and an L-shaped room. Rows
//! sum to 1, reciprocity holds, mirror-symmetric pairs are equal.
//!
//! `cargo test --release --test view_factor_matrix_occluded -- --nocapture`
//! prints the figures (the heavy cases run in release builds only).

use formfactor::{Vec3, matrix_report, view_factor_matrix_occluded};

fn v(x: f32, y: f32, z: f32) -> Vec3 {
    Vec3::new(x, y, z)
}

/// The six faces of the box `[a, b]³`, facing inwards (`inward`) or
/// outwards.
fn cube(a: f32, b: f32, inward: bool) -> Vec<Vec<Vec3>> {
    let faces = vec![
        vec![v(a, a, a), v(b, a, a), v(b, b, a), v(a, b, a)], // z = a, normal +z
        vec![v(a, a, b), v(a, b, b), v(b, b, b), v(b, a, b)], // z = b, normal −z
        vec![v(a, a, a), v(a, b, a), v(a, b, b), v(a, a, b)], // x = a, normal +x
        vec![v(b, a, a), v(b, a, b), v(b, b, b), v(b, b, a)], // x = b, normal −x
        vec![v(a, a, a), v(a, a, b), v(b, a, b), v(b, a, a)], // y = a, normal +y
        vec![v(a, b, a), v(b, b, a), v(b, b, b), v(a, b, b)], // y = b, normal −y
    ];
    faces
        .into_iter()
        .map(|mut f| {
            if !inward {
                f.reverse();
            }
            f
        })
        .collect()
}

fn rows_and_reciprocity(name: &str, set: &[Vec<Vec3>], m: &[f32]) -> (f64, f64) {
    let r = matrix_report(set, m).unwrap();
    let n = set.len();
    let mut worst_row = 0.0_f64;
    for i in 0..n {
        let s: f64 = m[i * n..(i + 1) * n].iter().map(|&x| x as f64).sum();
        worst_row = worst_row.max((s - 1.0).abs());
    }
    println!(
        "{name}: worst |row sum − 1| {worst_row:.2e}, worst reciprocity {:.2e}",
        r.max_reciprocity_error
    );
    (worst_row, r.max_reciprocity_error as f64)
}

#[test]
#[cfg_attr(debug_assertions, ignore = "heavy: run in release")]
fn a_box_inside_a_box_conserves() {
    let mut set = cube(0.0, 2.0, true);
    set.extend(cube(0.7, 1.3, false));
    let n = set.len();
    let mut m = vec![0.0_f32; n * n];
    let t = std::time::Instant::now();
    let s = view_factor_matrix_occluded(&set, &mut m).unwrap();
    println!("box in a box: {:.2} s, {s:?}", t.elapsed().as_secs_f64());
    let (row, rec) = rows_and_reciprocity("box in a box", &set, &m);
    assert!(row <= 1e-5 && rec <= 1e-5);
    // The inner box sees only the outer one: F(inner face → outer) sums to 1.
    for i in 6..12 {
        let outer: f64 = m[i * n..i * n + 6].iter().map(|&x| x as f64).sum();
        assert!((outer - 1.0).abs() <= 1e-5, "{outer}");
    }
    // Mirror symmetry: the outer floor sees the four outer walls alike,
    // and the four inner side faces alike.
    let walls = [2, 3, 4, 5].map(|j| m[j] as f64);
    let inner = [8, 9, 10, 11].map(|j| m[j] as f64);
    for w in [walls, inner] {
        let spread =
            w.iter().cloned().fold(f64::MIN, f64::max) - w.iter().cloned().fold(f64::MAX, f64::min);
        println!("box in a box: symmetric entries {w:?}, spread {spread:.2e}");
        assert!(spread <= 1e-5);
    }
    // The opposite face is partly hidden: below the unoccluded 0.19982.
    assert!(m[1] < 0.199_82 && m[1] > 0.0);
}

/// An L-shaped room, `[0, 2]² minus [1, 2]²`, height 1: floor, ceiling
/// and six walls, all facing in. Mirror-symmetric about `x = y`.
fn ell_room() -> Vec<Vec<Vec3>> {
    let plan = [
        (0.0, 0.0),
        (2.0, 0.0),
        (2.0, 1.0),
        (1.0, 1.0),
        (1.0, 2.0),
        (0.0, 2.0),
    ];
    let floor: Vec<Vec3> = plan.iter().map(|&(x, y)| v(x, y, 0.0)).collect();
    let mut ceiling: Vec<Vec3> = plan.iter().map(|&(x, y)| v(x, y, 1.0)).collect();
    ceiling.reverse();
    let mut set = vec![floor, ceiling];
    for k in 0..plan.len() {
        let (a, b) = (plan[k], plan[(k + 1) % plan.len()]);
        // Counter-clockwise plan: the inside is to the left of a → b, and
        // up the wall at a, along the top, down at b runs counter-clockwise
        // seen from there.
        set.push(vec![
            v(a.0, a.1, 0.0),
            v(a.0, a.1, 1.0),
            v(b.0, b.1, 1.0),
            v(b.0, b.1, 0.0),
        ]);
    }
    set
}

#[test]
#[cfg_attr(debug_assertions, ignore = "heavy: run in release")]
fn an_l_shaped_room_conserves() {
    let set = ell_room();
    let n = set.len();
    let mut m = vec![0.0_f32; n * n];
    let t = std::time::Instant::now();
    let s = view_factor_matrix_occluded(&set, &mut m).unwrap();
    println!("L-shaped room: {:.2} s, {s:?}", t.elapsed().as_secs_f64());
    let (row, rec) = rows_and_reciprocity("L-shaped room", &set, &m);
    assert!(row <= 1e-5 && rec <= 1e-5);
    // Mirror x ↔ y maps wall k to wall 5 − k (walls 2..8): wall (0,0)-(2,0)
    // ↔ wall (0,2)-(0,0), etc. Floor and ceiling map to themselves.
    let mirror = |k: usize| if k < 2 { k } else { 2 + (5 - (k - 2)) };
    let mut worst = 0.0_f64;
    for i in 0..n {
        for j in 0..n {
            let d = (m[i * n + j] as f64 - m[mirror(i) * n + mirror(j)] as f64).abs();
            worst = worst.max(d);
        }
    }
    println!("L-shaped room: worst mirror difference {worst:.2e}");
    assert!(worst <= 1e-5);
    // Without obstruction the rows do not close (the inner corner's walls
    // see each other through the room's solid corner).
    let mut open = vec![0.0_f32; n * n];
    formfactor::view_factor_matrix(&set, &mut open).unwrap();
    let (open_row, _) = rows_and_reciprocity("L-shaped room, unoccluded", &set, &open);
    assert!(open_row > 1e-3);
}

#[test]
fn a_plate_between_floor_and_ceiling_is_reciprocal() {
    // Small and quick: also in debug builds.
    let floor = vec![
        v(0.0, 0.0, 0.0),
        v(1.0, 0.0, 0.0),
        v(1.0, 1.0, 0.0),
        v(0.0, 1.0, 0.0),
    ];
    let ceiling = vec![
        v(0.0, 0.0, 1.0),
        v(0.0, 1.0, 1.0),
        v(1.0, 1.0, 1.0),
        v(1.0, 0.0, 1.0),
    ];
    let plate = vec![
        v(0.3, 0.3, 0.5),
        v(0.3, 0.7, 0.5),
        v(0.7, 0.7, 0.5),
        v(0.7, 0.3, 0.5),
    ];
    let set = vec![floor, ceiling, plate];
    let mut m = vec![0.0_f32; 9];
    view_factor_matrix_occluded(&set, &mut m).unwrap();
    let r = matrix_report(&set, &m).unwrap();
    assert!(r.max_reciprocity_error < 1e-5, "{r:?}");
    assert!(m[1] < 0.199_82 && m[1] > 0.1);
    // The plate faces down: it sees the floor, not the ceiling.
    assert_eq!(m[2 * 3 + 1], 0.0);
    assert!(m[2 * 3] > 0.0);
}

/// The View3D comparison case (`examples/occluded_cube.rs`): a unit cube,
/// 4 × 4 patches a face, with a floating 0.5 × 0.5 plate at mid height
/// (its top and its bottom, 98 patches). Every row closes within 1e-5.
#[test]
#[cfg_attr(debug_assertions, ignore = "heavy: run in release")]
fn a_subdivided_cube_with_a_plate_conserves() {
    let n = 4;
    let faces = [
        (v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(0.0, 1.0, 0.0)),
        (v(0.0, 0.0, 1.0), v(0.0, 1.0, 0.0), v(1.0, 0.0, 0.0)),
        (v(0.0, 0.0, 0.0), v(0.0, 1.0, 0.0), v(0.0, 0.0, 1.0)),
        (v(1.0, 0.0, 0.0), v(0.0, 0.0, 1.0), v(0.0, 1.0, 0.0)),
        (v(0.0, 0.0, 0.0), v(0.0, 0.0, 1.0), v(1.0, 0.0, 0.0)),
        (v(0.0, 1.0, 0.0), v(1.0, 0.0, 0.0), v(0.0, 0.0, 1.0)),
    ];
    let h = 1.0 / n as f32;
    let mut set: Vec<Vec<Vec3>> = Vec::new();
    for (o, u, w) in faces {
        for i in 0..n {
            for j in 0..n {
                let a = o + u * (i as f32 * h) + w * (j as f32 * h);
                set.push(vec![a, a + u * h, a + u * h + w * h, a + w * h]);
            }
        }
    }
    let top = vec![
        v(0.25, 0.25, 0.5),
        v(0.75, 0.25, 0.5),
        v(0.75, 0.75, 0.5),
        v(0.25, 0.75, 0.5),
    ];
    let mut bottom = top.clone();
    bottom.reverse();
    set.push(top);
    set.push(bottom);
    let count = set.len();
    let mut m = vec![0.0_f32; count * count];
    let start = std::time::Instant::now();
    let summary = view_factor_matrix_occluded(&set, &mut m).expect("valid scene");
    println!(
        "cube + plate: {:.2} s, {summary:?}",
        start.elapsed().as_secs_f64()
    );
    let (rows, reciprocity) = rows_and_reciprocity("cube + plate", &set, &m);
    assert!(rows < 1e-5, "rows {rows:e}");
    assert!(reciprocity < 1e-5, "reciprocity {reciprocity:e}");
    // The plate hides part of the ceiling from each floor patch: the
    // floor's row to the ceiling is below the unobstructed C-11 value.
    let floor_to_ceiling: f64 = (0..16)
        .flat_map(|a| (16..32).map(move |b| (a, b)))
        .map(|(a, b)| f64::from(m[a * count + b]))
        .sum::<f64>()
        / 16.0;
    assert!(floor_to_ceiling < 0.199_824_9 - 0.05, "{floor_to_ceiling}");
}
