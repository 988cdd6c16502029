//! The view-factor matrix: enclosures (row sums, reciprocity, Howell's
//! values), row ranges, the visibility hook and the errors.
//!
//! `cargo test --release --test view_factor_matrix -- --nocapture` prints
//! the figures `docs/surfaces.md` quotes.

mod common;
use common::surface::{c11, c14};
use formfactor::{
    Argument, Error, LocatedError, Tolerance, Vec3, matrix_report, reverse_winding,
    view_factor_matrix, view_factor_rows,
};

fn v(x: f32, y: f32, z: f32) -> Vec3 {
    Vec3::new(x, y, z)
}

/// The six faces of the box `[0, a] × [0, b] × [0, c]`, each
/// counter-clockwise seen from inside: floor, ceiling, y = 0, y = b,
/// x = 0, x = a.
fn box_faces(a: f32, b: f32, c: f32) -> Vec<Vec<Vec3>> {
    vec![
        vec![
            v(0.0, 0.0, 0.0),
            v(a, 0.0, 0.0),
            v(a, b, 0.0),
            v(0.0, b, 0.0),
        ],
        vec![v(0.0, 0.0, c), v(0.0, b, c), v(a, b, c), v(a, 0.0, c)],
        vec![
            v(0.0, 0.0, 0.0),
            v(0.0, 0.0, c),
            v(a, 0.0, c),
            v(a, 0.0, 0.0),
        ],
        vec![v(0.0, b, 0.0), v(a, b, 0.0), v(a, b, c), v(0.0, b, c)],
        vec![
            v(0.0, 0.0, 0.0),
            v(0.0, b, 0.0),
            v(0.0, b, c),
            v(0.0, 0.0, c),
        ],
        vec![v(a, 0.0, 0.0), v(a, 0.0, c), v(a, b, c), v(a, b, 0.0)],
    ]
}

/// The box's matrix from Howell C-11 (opposite faces) and C-14 (adjacent
/// faces), in `f64`.
fn box_exact(a: f64, b: f64, c: f64) -> [[f64; 6]; 6] {
    // Face i: its two side lengths along the axes and its normal axis.
    let dims = [
        (a, b, c),
        (a, b, c),
        (a, c, b),
        (a, c, b),
        (b, c, a),
        (b, c, a),
    ];
    // The axis each face is perpendicular to: z, z, y, y, x, x.
    let axis = [2, 2, 1, 1, 0, 0];
    let len = [a, b, c];
    let mut f = [[0.0; 6]; 6];
    for i in 0..6 {
        for j in 0..6 {
            if i == j {
                continue;
            }
            if axis[i] == axis[j] {
                f[i][j] = c11(dims[i].0, dims[i].1, dims[i].2);
            } else {
                // Common edge along the third axis; the receiver's width
                // is its extent along the source's normal axis, the
                // source's height its extent along the receiver's.
                let third = 3 - axis[i] - axis[j];
                f[i][j] = c14(len[axis[j]], len[axis[i]], len[third]);
            }
        }
    }
    f
}

fn enclosure(a: f32, b: f32, c: f32) {
    let faces = box_faces(a, b, c);
    let mut m = vec![0.0_f32; 36];
    let summary = view_factor_matrix(&faces, &mut m).unwrap();
    let report = matrix_report(&faces, &m).unwrap();
    let exact = box_exact(a as f64, b as f64, c as f64);
    let mut worst = 0.0_f64;
    for i in 0..6 {
        for j in 0..6 {
            let (got, want) = (m[i * 6 + j] as f64, exact[i][j]);
            if i == j {
                assert_eq!(got, 0.0);
                continue;
            }
            let rel = (got - want).abs() / want;
            worst = worst.max(rel);
            assert!(
                rel <= 1e-6,
                "box {a}x{b}x{c} F[{i}][{j}] = {got} vs Howell {want}"
            );
        }
        let sum: f64 = exact[i].iter().sum();
        assert!(
            (sum - 1.0).abs() < 1e-12,
            "closed forms' row {i} sums to {sum}"
        );
    }
    let row_dev = (report.min_row_sum - 1.0)
        .abs()
        .max((report.max_row_sum - 1.0).abs());
    println!(
        "box {a} x {b} x {c}: worst entry vs Howell {worst:.1e}; row sums in [{:.8}, {:.8}] (max |sum − 1| {row_dev:.1e}); reciprocity max {:.1e} at {:?}; {} evaluations, {} culled, worst estimate {:.1e}",
        report.min_row_sum,
        report.max_row_sum,
        report.max_reciprocity_error,
        report.reciprocity_pair,
        summary.evaluations,
        summary.culled,
        summary.max_relative_error
    );
    assert!(row_dev <= 3e-6, "row sums {report:?}");
    assert!(
        report.max_reciprocity_error <= 3e-6,
        "reciprocity {report:?}"
    );
    assert_eq!(summary.culled, 6);
    assert_eq!(summary.unconverged, 0);
}

#[test]
fn unit_cube() {
    enclosure(1.0, 1.0, 1.0);
}

#[test]
fn box_1_2_3() {
    enclosure(1.0, 2.0, 3.0);
}

/// Filling a range of rows leaves the others alone, and the rows match
/// the whole matrix's bit for bit.
#[test]
fn row_ranges() {
    let faces = box_faces(1.0, 2.0, 3.0);
    let mut whole = vec![0.0_f32; 36];
    view_factor_matrix(&faces, &mut whole).unwrap();
    let mut part = vec![-1.0_f32; 36];
    view_factor_rows(&faces, 2..4, &mut part, &Tolerance::DEFAULT, |_, _| 1.0).unwrap();
    for (k, (&p, &w)) in part.iter().zip(&whole).enumerate() {
        if (12..24).contains(&k) {
            assert_eq!(p, w, "entry {k}");
        } else {
            assert_eq!(p, -1.0, "entry {k} outside the rows was written");
        }
    }
    // An empty range fills nothing.
    let s = view_factor_rows(&faces, 3..3, &mut part, &Tolerance::DEFAULT, |_, _| 1.0).unwrap();
    assert_eq!(s.evaluations, 0);
}

/// The hook scales each entry, is never asked about culled pairs, and a 0
/// skips the quadrature.
#[test]
fn visibility_hook() {
    let faces = box_faces(1.0, 1.0, 1.0);
    let mut whole = vec![0.0_f32; 36];
    view_factor_matrix(&faces, &mut whole).unwrap();
    let mut m = vec![0.0_f32; 36];
    let mut asked = Vec::new();
    let s = view_factor_rows(&faces, 0..6, &mut m, &Tolerance::DEFAULT, |i, j| {
        asked.push((i, j));
        if j == 1 { 0.0 } else { 0.5 }
    })
    .unwrap();
    assert_eq!(asked.len(), 30, "the diagonal is culled");
    assert!(asked.iter().all(|&(i, j)| i != j));
    assert_eq!(s.occluded, 5);
    for i in 0..6 {
        for j in 0..6 {
            let want = if j == 1 { 0.0 } else { 0.5 * whole[i * 6 + j] };
            assert_eq!(m[i * 6 + j], want, "[{i}][{j}]");
        }
    }
    for bad in [-0.1_f32, 1.5, f32::NAN] {
        assert_eq!(
            view_factor_rows(&faces, 0..6, &mut m, &Tolerance::DEFAULT, |_, _| bad),
            Err(at(Error::InvalidVisibility, Argument::Visibility, 0))
        );
    }
}

fn at(error: Error, argument: Argument, index: usize) -> LocatedError {
    LocatedError {
        error,
        argument,
        index: Some(index),
    }
}

fn whole(error: Error, argument: Argument) -> LocatedError {
    LocatedError {
        error,
        argument,
        index: None,
    }
}

#[test]
fn errors() {
    let faces = box_faces(1.0, 1.0, 1.0);
    let t = Tolerance::DEFAULT;
    let one = |_: usize, _: usize| 1.0;
    let mut small = vec![0.0_f32; 35];
    assert_eq!(
        view_factor_rows(&faces, 0..6, &mut small, &t, one),
        Err(whole(Error::MatrixSize, Argument::Matrix))
    );
    assert_eq!(
        matrix_report(&faces, &small),
        Err(whole(Error::MatrixSize, Argument::Matrix))
    );
    let mut m = vec![0.0_f32; 36];
    #[allow(clippy::reversed_empty_ranges)]
    let reversed = 4..2;
    assert_eq!(
        view_factor_rows(&faces, reversed, &mut m, &t, one),
        Err(whole(Error::RowRange, Argument::Rows))
    );
    assert_eq!(
        view_factor_rows(&faces, 0..7, &mut m, &t, one),
        Err(whole(Error::RowRange, Argument::Rows))
    );
    assert_eq!(
        view_factor_rows(&faces, 0..6, &mut m, &Tolerance::new(0.0, 10), one),
        Err(whole(Error::InvalidTolerance, Argument::Tolerance))
    );
    let mut bad = faces.clone();
    bad[3][2].x = f32::NAN;
    assert_eq!(
        view_factor_rows(&bad, 0..1, &mut m, &t, one),
        Err(at(Error::NonFinite, Argument::Polygons, 3))
    );
    bad[3] = vec![v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0)];
    assert_eq!(
        view_factor_rows(&bad, 0..1, &mut m, &t, one),
        Err(at(Error::TooFewVertices, Argument::Polygons, 3))
    );
    assert_eq!(
        matrix_report(&bad, &m),
        Err(at(Error::TooFewVertices, Argument::Polygons, 3))
    );
    m[5] = 1.5;
    m[20] = f32::NAN;
    assert_eq!(
        matrix_report(&faces, &m),
        Err(at(Error::OutOfRange, Argument::Matrix, 5))
    );
    assert_eq!(
        Error::MatrixSize.to_string(),
        "matrix buffer is not N x N for N polygons"
    );
    assert_eq!(
        Error::RowRange.to_string(),
        "row range is reversed or out of bounds"
    );
    // No polygons: an empty matrix.
    let none: [&[Vec3]; 0] = [];
    assert!(view_factor_matrix(&none, &mut []).is_ok());
}

#[cfg(feature = "rayon")]
#[test]
fn parallel_rows_match() {
    let faces = box_faces(1.0, 2.0, 3.0);
    let mut a = vec![0.0_f32; 36];
    let mut b = vec![0.0_f32; 36];
    let sa = view_factor_matrix(&faces, &mut a).unwrap();
    let sb = formfactor::view_factor_matrix_par(&faces, &mut b, &Tolerance::DEFAULT, |_, _| 1.0)
        .unwrap();
    assert_eq!(a, b);
    assert_eq!(sa, sb, "{sa:?} {sb:?}");
}

/// Issue 16, finding 4: an invalid polygon in a 58-polygon set is named by
/// its index (and the argument `polygons`) by every function over the set,
/// whatever the rows asked for; a bad hook value by its row.
#[test]
fn errors_name_the_polygon_and_the_argument() {
    // 58 unit tiles of a floor, facing up.
    let tile = |k: usize| {
        let (x, y) = ((k % 8) as f32, (k / 8) as f32);
        vec![
            v(x, y, 0.0),
            v(x + 1.0, y, 0.0),
            v(x + 1.0, y + 1.0, 0.0),
            v(x, y + 1.0, 0.0),
        ]
    };
    let good: Vec<Vec<Vec3>> = (0..58).map(tile).collect();
    let mut m = vec![0.0_f32; 58 * 58];
    let t = Tolerance::DEFAULT;
    assert!(view_factor_matrix(&good, &mut m).is_ok());
    let bad_ones: [(usize, Vec<Vec3>, Error); 4] = [
        (
            41,
            vec![v(0.0, 0.0, 0.0), v(f32::NAN, 1.0, 0.0), v(0.0, 1.0, 0.0)],
            Error::NonFinite,
        ),
        (
            57,
            vec![v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(2.0, 0.0, 0.0)],
            Error::ZeroArea,
        ),
        (
            0,
            vec![v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0)],
            Error::TooFewVertices,
        ),
        (
            13,
            vec![
                v(0.0, 0.0, 0.0),
                v(1.0, 0.0, 0.0),
                v(1.0, 1.0, 0.5),
                v(0.0, 1.0, 0.0),
            ],
            Error::NonPlanar,
        ),
    ];
    for (k, polygon, error) in bad_ones {
        let mut set = good.clone();
        set[k] = polygon;
        let want: Result<(), _> = Err(at(error, Argument::Polygons, k));
        assert_eq!(view_factor_matrix(&set, &mut m).map(|_| ()), want);
        let rows = if k == 0 { 57..58 } else { 0..1 };
        assert_eq!(
            view_factor_rows(&set, rows, &mut m, &t, |_, _| 1.0).map(|_| ()),
            want
        );
        assert_eq!(matrix_report(&set, &m).map(|_| ()), want);
        #[cfg(feature = "rayon")]
        assert_eq!(
            formfactor::view_factor_matrix_par(&set, &mut m, &t, |_, _| 1.0).map(|_| ()),
            want
        );
        let e = view_factor_matrix(&set, &mut m).unwrap_err();
        assert_eq!(e.to_string(), format!("polygons[{k}]: {error}"));
        assert_eq!(Error::from(e), error);
    }
    // A bad hook value for the pair (4, 2) of the cube: row 4.
    let faces = box_faces(1.0, 1.0, 1.0);
    let mut m = vec![0.0_f32; 36];
    let hook = |i: usize, j: usize| if (i, j) == (4, 2) { 2.0 } else { 1.0 };
    assert_eq!(
        view_factor_rows(&faces, 0..6, &mut m, &t, hook),
        Err(at(Error::InvalidVisibility, Argument::Visibility, 4))
    );
    #[cfg(feature = "rayon")]
    assert_eq!(
        formfactor::view_factor_matrix_par(&faces, &mut m, &t, hook),
        Err(at(Error::InvalidVisibility, Argument::Visibility, 4))
    );
    // An entry out of range in matrix_report: its index i · N + j.
    let mut m = vec![0.0_f32; 36];
    m[4 * 6 + 2] = -0.25;
    assert_eq!(
        matrix_report(&faces, &m),
        Err(at(Error::OutOfRange, Argument::Matrix, 26))
    );
}

/// Issue 16, finding 5: a closed box wound as modelling tools export it
/// (counter-clockwise seen from outside, fronts out of the solid) gives
/// `Ok` and an all-zero matrix; the report flags every row, and
/// `reverse_winding` turns the set into the enclosure, whose rows sum to 1
/// against Howell's closed forms.
#[test]
fn a_box_wound_outwards_is_flagged_and_turned_over() {
    let inward = box_faces(1.0, 2.0, 3.0);
    let mut outward = inward.clone();
    for p in &mut outward {
        p.reverse();
    }
    let n = outward.len();
    let mut m = vec![0.5_f32; n * n];
    let s = view_factor_matrix(&outward, &mut m).unwrap();
    assert!(m.iter().all(|&f| f == 0.0), "{m:?}");
    assert_eq!(s.culled as usize, n * n, "every pair culled");
    let r = matrix_report(&outward, &m).unwrap();
    assert_eq!((r.zero_rows, r.first_zero_row), (n, Some(0)));
    assert_eq!((r.min_row_sum, r.max_row_sum), (0.0, 0.0));
    assert!(!r.is_enclosure(0.5));
    reverse_winding(&mut outward);
    assert_eq!(outward, inward);
    let s = view_factor_matrix(&outward, &mut m).unwrap();
    assert_eq!(s.culled as usize, n, "only the diagonal is culled");
    let r = matrix_report(&outward, &m).unwrap();
    assert_eq!((r.zero_rows, r.first_zero_row), (0, None));
    assert_eq!(r.max_diagonal, 0.0);
    assert!(r.is_enclosure(1e-5), "{r:?}");
    let exact = box_exact(1.0, 2.0, 3.0);
    for i in 0..n {
        for j in 0..n {
            assert!(
                (f64::from(m[i * n + j]) - exact[i][j]).abs() < 1e-5,
                "[{i}][{j}]"
            );
        }
    }
    // One face turned over: its row is zero (and so is its column).
    let mut one = inward.clone();
    one[3].reverse();
    view_factor_matrix(&one, &mut m).unwrap();
    let r = matrix_report(&one, &m).unwrap();
    assert_eq!((r.zero_rows, r.first_zero_row), (1, Some(3)));
    assert!(!r.is_enclosure(0.5));
    assert!(r.min_row_sum == 0.0 && r.min_row == 3);
}

/// Issue 16, finding 5: a non-zero diagonal (a planar polygon seeing
/// itself) is flagged by the report and fails `is_enclosure`, even where
/// the rows still sum to 1.
#[test]
fn the_report_flags_a_non_zero_diagonal() {
    let faces = box_faces(1.0, 1.0, 1.0);
    let mut m = vec![0.0_f32; 36];
    view_factor_matrix(&faces, &mut m).unwrap();
    let r = matrix_report(&faces, &m).unwrap();
    assert_eq!(r.max_diagonal, 0.0);
    assert!(r.is_enclosure(1e-5), "{r:?}");
    // Row 2 made to sum to 1 with half of it on the diagonal.
    for j in 0..6 {
        m[2 * 6 + j] *= 0.5;
    }
    m[2 * 6 + 2] = 0.5;
    let r = matrix_report(&faces, &m).unwrap();
    assert_eq!((r.max_diagonal, r.diagonal_row), (0.5, 2));
    assert!((r.min_row_sum - 1.0).abs() < 1e-5 && (r.max_row_sum - 1.0).abs() < 1e-5);
    assert!(!r.is_enclosure(1e-5));
    assert!(!r.is_enclosure(f32::NAN));
}
