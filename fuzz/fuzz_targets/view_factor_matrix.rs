//! `view_factor_rows` and `matrix_report` on closed boxes and on raw
//! inputs.
//!
//! Properties:
//! - a box `a × b × c` (sides from the input, 0.1 to 10), its six faces
//!   inwards, optionally cut into 2 × 2 patches each: every entry in
//!   `[0, 1]`, the diagonal and coplanar pairs exactly 0, every row sums to
//!   1 within the tolerance, reciprocity within it (`matrix_report`);
//! - a range of rows leaves the other entries untouched, and its entries
//!   equal the whole matrix's bit for bit;
//! - the hook's value scales the entries; a value outside `[0, 1]` is
//!   `InvalidVisibility`; a wrong buffer `MatrixSize`; a range past the
//!   end `RowRange`; raw polygons give only the documented errors.
#![no_main]

use arbitrary::Arbitrary;
use formfactor::{
    Argument, Error, Tolerance, Vec3, matrix_report, reverse_winding, view_factor_rows,
};
use formfactor_fuzz::{range, vec};
use libfuzzer_sys::fuzz_target;

#[derive(Arbitrary, Debug)]
struct Input {
    sides: [u32; 3],
    split: bool,
    rows: [u8; 2],
    hook: u32,
    raw: [[u32; 3]; 4],
    tol: u8,
}

fn v(x: f32, y: f32, z: f32) -> Vec3 {
    Vec3::new(x, y, z)
}

/// The box's faces (inwards), each optionally cut into 2 × 2 patches.
fn faces(a: f32, b: f32, c: f32, split: bool) -> Vec<Vec<Vec3>> {
    // Each face: a corner and two edges, counter-clockwise seen from inside.
    let o = Vec3::ZERO;
    let (x, y, z) = (v(a, 0.0, 0.0), v(0.0, b, 0.0), v(0.0, 0.0, c));
    let quads = [
        (o, x, y),
        (z, y, x),
        (o, z, x),
        (y, x, z),
        (o, y, z),
        (x, z, y),
    ];
    let mut out = Vec::new();
    for (p, e1, e2) in quads {
        let n = if split { 2 } else { 1 };
        for i in 0..n {
            for j in 0..n {
                let (s0, s1) = (i as f32 / n as f32, (i + 1) as f32 / n as f32);
                let (t0, t1) = (j as f32 / n as f32, (j + 1) as f32 / n as f32);
                let at = |s: f32, t: f32| p + e1 * s + e2 * t;
                out.push(vec![at(s0, t0), at(s1, t0), at(s1, t1), at(s0, t1)]);
            }
        }
    }
    out
}

fuzz_target!(|input: Input| {
    let [a, b, c] = input.sides.map(|s| range(s, 0.1, 10.0) as f32);
    let polys = faces(a, b, c, input.split);
    let n = polys.len();
    let rel = 10f32.powi(-3 - i32::from(input.tol % 3));
    let t = Tolerance::new(rel, 50_000);
    let mut m = vec![0.0_f32; n * n];
    let s = view_factor_rows(&polys, 0..n, &mut m, &t, |_, _| 1.0).expect("a box");
    assert!(m.iter().all(|f| (0.0..=1.0).contains(f)));
    for i in 0..n {
        assert_eq!(m[i * n + i], 0.0);
    }
    let report = matrix_report(&polys, &m).expect("a box");
    // The estimate covers each entry; a row has n − 1 of them.
    let slack = 4.0 * f64::from(rel.max(s.max_relative_error)) + 1e-6;
    for sum in [report.min_row_sum, report.max_row_sum] {
        assert!(
            (f64::from(sum) - 1.0).abs() <= slack,
            "row sum {sum} ({report:?}, {s:?}) for sides {a} {b} {c}"
        );
    }
    assert!(
        f64::from(report.max_reciprocity_error) <= 2.0 * slack,
        "{report:?} {s:?} for sides {a} {b} {c}"
    );

    // A range of rows, with a hook.
    let (r0, r1) = (
        usize::from(input.rows[0]) % (n + 2),
        usize::from(input.rows[1]) % (n + 2),
    );
    let vis = f32::from_bits(input.hook);
    let mut part = vec![-1.0_f32; n * n];
    let got = view_factor_rows(&polys, r0..r1, &mut part, &t, |_, _| vis);
    if r0 > r1 || r1 > n {
        assert_eq!(
            got.map_err(|e| (e.error, e.argument)),
            Err((Error::RowRange, Argument::Rows))
        );
    } else if r0 < r1 && !(0.0..=1.0).contains(&vis) {
        // The first row asked for names it.
        assert_eq!(
            got.map_err(|e| (e.error, e.argument, e.index)),
            Err((Error::InvalidVisibility, Argument::Visibility, Some(r0)))
        );
    } else {
        got.expect("valid rows and hook");
        for (k, (&p, &w)) in part.iter().zip(&m).enumerate() {
            if (r0 * n..r1 * n).contains(&k) {
                let want = if w == 0.0 { 0.0 } else { w * vis };
                assert_eq!(p, want, "entry {k}");
            } else {
                assert_eq!(p, -1.0, "entry {k} outside the rows");
            }
        }
    }
    assert_eq!(
        view_factor_rows(&polys, 0..n, &mut part[1..], &t, |_, _| 1.0).map_err(|e| e.error),
        Err(Error::MatrixSize)
    );

    // A raw polygon among them: only the documented errors.
    let raw: Vec<Vec3> = input.raw.iter().map(|&b| vec(b)).collect();
    let mixed = [polys[0].clone(), raw.clone()];
    let mut small = [0.0_f32; 4];
    if let Err(e) = view_factor_rows(&mixed, 0..2, &mut small, &t, |_, _| 1.0) {
        assert!(
            [Error::NonFinite, Error::ZeroArea, Error::NonPlanar].contains(&e.error),
            "{e:?} for {raw:?}"
        );
        // The raw polygon is polygons[1].
        assert_eq!(
            (e.argument, e.index),
            (Argument::Polygons, Some(1)),
            "{e:?}"
        );
    } else {
        assert!(small.iter().all(|f| (0.0..=1.0).contains(f)));
    }

    // The box turned inside out (fronts out of the solid, as modelling
    // tools export it): every pair culled, every row flagged; turned back
    // by reverse_winding, the same matrix bit for bit.
    let mut out = polys.clone();
    reverse_winding(&mut out);
    let mut z = vec![0.5_f32; n * n];
    view_factor_rows(&out, 0..n, &mut z, &t, |_, _| 1.0).expect("a box");
    assert!(z.iter().all(|&f| f == 0.0));
    let flagged = matrix_report(&out, &z).expect("a box");
    assert_eq!((flagged.zero_rows, flagged.first_zero_row), (n, Some(0)));
    assert!(!flagged.is_enclosure(0.5));
    assert_eq!(report.zero_rows, 0);
    assert_eq!(report.max_diagonal, 0.0);
    reverse_winding(&mut out);
    assert_eq!(out, polys);
});
