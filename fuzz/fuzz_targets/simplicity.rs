//! `polygon_normal` against `polygon_normal_in` (the simplicity test as a
//! plane sweep): the same result, error or normal, but where the pairwise
//! test counts a contact within rounding that the sweep does not see; the
//! exact integer test then finds the polygon simple (grid polygons).
//!
//! - raw polygons (any bits, 0–8 vertices): every error in the same order;
//! - grid polygons (up to 64 vertices on a small grid: crossings,
//!   touches, collinear overlaps, repeated vertices), their coordinates
//!   moved by up to 2 ulp (contacts within rounding) and scaled by
//!   `2^-100` to `2^100`, in a plane `z` or `y` constant;
//! - both at a cyclic shift of the vertex list, agreeing there too; for
//!   the grid polygons the same simplicity decision as unshifted (it does
//!   not depend on the start vertex).
#![no_main]

use formfactor::{Error, POLYGON_NORMAL_WORDS, Vec3, polygon_normal, polygon_normal_in};
use formfactor_fuzz::inputs::SimplicityInput as Input;
use libfuzzer_sys::fuzz_target;

/// Exact orientation sign of integer points.
fn orient(a: (i64, i64), b: (i64, i64), c: (i64, i64)) -> i128 {
    let (ux, uy) = (i128::from(b.0 - a.0), i128::from(b.1 - a.1));
    let (vx, vy) = (i128::from(c.0 - a.0), i128::from(c.1 - a.1));
    (ux * vy - uy * vx).signum()
}

/// Exact: no two edges meet but neighbours at their shared vertex, and no
/// neighbour folds back (the integer oracle of `tests/simplicity.rs`).
fn simple_exact(p: &[(i64, i64)]) -> bool {
    let n = p.len();
    let e = |i: usize| (p[i % n], p[(i + 1) % n]);
    let on = |a: (i64, i64), b: (i64, i64), c: (i64, i64)| {
        c.0 >= a.0.min(b.0) && c.0 <= a.0.max(b.0) && c.1 >= a.1.min(b.1) && c.1 <= a.1.max(b.1)
    };
    for i in 0..n {
        let ((a, b), (_, c)) = (e(i), e(i + 1));
        let dot = i128::from(b.0 - a.0) * i128::from(c.0 - b.0)
            + i128::from(b.1 - a.1) * i128::from(c.1 - b.1);
        if orient(a, b, c) == 0 && dot < 0 {
            return false;
        }
        for j in i + 2..n {
            if i == 0 && j == n - 1 {
                continue;
            }
            let ((a, b), (c, d)) = (e(i), e(j));
            let (o1, o2, o3, o4) = (
                orient(a, b, c),
                orient(a, b, d),
                orient(c, d, a),
                orient(c, d, b),
            );
            if (o1 * o2 < 0 && o3 * o4 < 0)
                || (o1 == 0 && on(a, b, c))
                || (o2 == 0 && on(a, b, d))
                || (o3 == 0 && on(c, d, a))
                || (o4 == 0 && on(c, d, b))
            {
                return false;
            }
        }
    }
    true
}

/// The plane coordinates `(x, y)` as exact integers in units of the
/// smallest ulp among them (the grid polygons' coordinates span a few
/// binades, so they fit in 64 bits and their products in 128).
fn exact_coordinates(points: &[(f32, f32)]) -> Option<Vec<(i64, i64)>> {
    let exponent = |v: f32| {
        if v == 0.0 {
            i32::MAX
        } else {
            (v.abs().log2().floor() as i32) - 23
        }
    };
    let e = points
        .iter()
        .flat_map(|&(x, y)| [exponent(x), exponent(y)])
        .min()?
        .min(0);
    let int = |v: f32| -> Option<i64> {
        let w = f64::from(v) * 2.0_f64.powi(-e);
        (w.fract() == 0.0 && w.abs() < 9.0e15).then_some(w as i64)
    };
    points
        .iter()
        .map(|&(x, y)| Some((int(x)?, int(y)?)))
        .collect()
}

/// Both tests on `poly`. Where they disagree, only this may happen: the
/// pairwise test counts a contact within rounding that the sweep does
/// not see (a vertex within about `1e-7` of the coordinates of another
/// edge without being on it: the exact test finds the polygon simple).
/// The sweep never refuses what the pairwise test accepts.
fn check(poly: &[Vec3], plane: Option<&[(f32, f32)]>) -> Result<Vec3, Error> {
    let pairwise = polygon_normal(poly);
    let mut scratch = vec![0_u32; POLYGON_NORMAL_WORDS * poly.len()];
    let swept = polygon_normal_in(poly, &mut scratch);
    if swept != pairwise {
        assert!(
            swept.is_ok() && pairwise == Err(Error::SelfIntersecting),
            "the sweep disagrees on {poly:?}: {swept:?}, pairwise {pairwise:?}"
        );
        if let Some(exact) = plane.and_then(exact_coordinates) {
            assert!(
                simple_exact(&exact),
                "the sweep misses an exact contact in {poly:?}"
            );
        }
    }
    pairwise
}

/// A simplicity decision (not a validation error, whose rounding may
/// depend on the first vertex).
fn decided(r: &Result<Vec3, Error>) -> bool {
    matches!(r, Ok(_) | Err(Error::SelfIntersecting))
}

/// `check` on `poly` and on it shifted; with `plane` (the polygon's
/// plane coordinates, for the exact test), the two decide alike.
fn check_shifted(poly: &[Vec3], shift: u8, plane: Option<&[(f32, f32)]>) {
    let first = check(poly, plane);
    if poly.len() > 1 {
        let k = usize::from(shift) % poly.len();
        let mut q = poly.to_vec();
        q.rotate_left(k);
        let shifted_plane = plane.map(|p| {
            let mut p = p.to_vec();
            p.rotate_left(k);
            p
        });
        let shifted = check(&q, shifted_plane.as_deref());
        if plane.is_some() && decided(&first) && decided(&shifted) {
            assert_eq!(
                shifted.is_ok(),
                first.is_ok(),
                "the start vertex changes the decision on {poly:?}"
            );
        }
    }
}

fuzz_target!(|input: Input| {
    let (raw, len) = input.raw.vertices();
    check_shifted(&raw[..len], input.shift, None);

    let n = usize::from(input.count) % 65;
    let grid = 2 + u32::from(input.grid % 14);
    let k = i32::from(input.scale % 201) - 100;
    let scale = 2.0_f32.powi(k.clamp(-100, 100) / 2) * 2.0_f32.powi(k - k / 2);
    let plane: Vec<(f32, f32)> = input
        .cells
        .iter()
        .zip(input.ulps.iter())
        .take(n)
        .map(|(c, u)| {
            let ulp = |x: f32, m: u8| x * (1.0 + (f32::from(m % 5) - 2.0) * f32::EPSILON);
            let x = ulp((u32::from(c[0]) % grid) as f32 * 0.3 * scale, u[0]);
            let y = ulp((u32::from(c[1]) % grid) as f32 * 0.7 * scale, u[1]);
            (x, y)
        })
        .collect();
    let poly: Vec<Vec3> = plane
        .iter()
        .map(|&(x, y)| {
            if input.shift & 1 == 0 {
                Vec3::new(x, y, 0.5 * scale)
            } else {
                Vec3::new(x, 0.5 * scale, y)
            }
        })
        .collect();
    // In a plane of constant z or y the normal is exactly on an axis,
    // whatever the start vertex: the same projection, the same decision.
    // The projection keeps (x, y) for z constant and (z, x) for y
    // constant: the same orientations up to a reflection, so the exact
    // test on (x, y) decides for both.
    check_shifted(&poly, input.shift, Some(&plane));
});
