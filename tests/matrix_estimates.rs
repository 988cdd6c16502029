//! The matrix's per-entry estimates against an independent `f64`
//! reference, at every tolerance from 1e-2 to 1e-6, on pairs of every kind
//! the matrix sends to its three methods (the product rule for separated
//! pairs, the contour sum for near ones, the adaptive quadrature for the
//! rest): separated in general position, far, tiny, large, parallel and
//! perpendicular plates near each other, sharing an edge, touching at a
//! corner, slivers and pairs straddling each other's planes; and the row
//! sums and face factors of subdivided enclosures.
//!
//! `cargo test --release --test matrix_estimates -- --nocapture` prints
//! the figures (`MATRIX_SCAN=n` pairs per family; 2 in debug builds, 16 in
//! release).

mod common;
use common::oracle::V3;
use common::surface::{c11, c14, polygon_to_polygon as reference};
use common::{Rng, poly64, v32};
use formfactor::{Tolerance, Vec3, matrix_report, view_factor_rows};

const TOLERANCES: [f32; 5] = [1e-2, 1e-3, 1e-4, 1e-5, 1e-6];

#[derive(Clone, Copy, Debug)]
enum Family {
    Separated,
    Far,
    Tiny,
    Large,
    NearParallel,
    NearPerpendicular,
    SharedEdge,
    Corner,
    NearTilted,
    Sliver,
    Straddling,
}

/// A convex polygon of `k` vertices on an ellipse about `c` in the plane
/// with unit normal `n`, counter-clockwise about `n`.
fn ellipse(rng: &mut Rng, c: V3, n: V3, size: f64, k: usize) -> Vec<V3> {
    let (u, v) = common::frame(n);
    let (a, b) = (size * rng.range(0.6, 1.0), size * rng.range(0.6, 1.0));
    let phase = rng.range(0.0, std::f64::consts::TAU);
    (0..k)
        .map(|i| {
            let t = phase + std::f64::consts::TAU * (i as f64 + rng.range(-0.2, 0.2)) / k as f64;
            c.add(u.scale(a * t.cos())).add(v.scale(b * t.sin()))
        })
        .collect()
}

fn quad(o: V3, e1: V3, e2: V3) -> Vec<V3> {
    vec![o, o.add(e1), o.add(e1).add(e2), o.add(e2)]
}

fn pair(rng: &mut Rng, family: Family) -> (Vec<V3>, Vec<V3>) {
    let z = V3::new(0.0, 0.0, 1.0);
    let k1 = 3 + (rng.next_u64() % 4) as usize;
    let k2 = 3 + (rng.next_u64() % 4) as usize;
    let tilt = |rng: &mut Rng, t: V3, amount: f64| t.add(rng.direction().scale(amount)).unit();
    let (r, s) = match family {
        Family::Separated | Family::Far | Family::Tiny | Family::Large => {
            let (dist, size) = match family {
                Family::Far => (rng.range(10.0, 300.0), rng.range(0.3, 1.0)),
                Family::Large => (rng.range(3.0, 8.0), rng.range(1.0, 2.0)),
                _ => (rng.range(1.5, 4.0), rng.range(0.2, 0.7)),
            };
            let dir = tilt(rng, z, 0.6);
            let (nr, ns) = (tilt(rng, dir, 0.4), tilt(rng, dir.scale(-1.0), 0.4));
            let size2 = size * rng.range(0.5, 1.5);
            let r = ellipse(rng, V3::default(), nr, size, k1);
            let s = ellipse(rng, dir.scale(dist), ns, size2, k2);
            (r, s)
        }
        Family::NearParallel => {
            let (w, h) = (rng.range(0.2, 1.0), rng.range(0.2, 1.0));
            let gap = rng.range(0.05, 1.0);
            let (dx, dy) = (rng.range(-0.5, 0.5), rng.range(-0.5, 0.5));
            let r = quad(V3::default(), V3::new(w, 0.0, 0.0), V3::new(0.0, h, 0.0));
            let s = quad(
                V3::new(dx, dy, gap),
                V3::new(0.0, rng.range(0.2, 1.0), 0.0),
                V3::new(rng.range(0.2, 1.0), 0.0, 0.0),
            );
            (r, s)
        }
        Family::NearPerpendicular | Family::SharedEdge | Family::Corner => {
            // Receiver in z = 0 on y > 0; source in the plane y = 0 (or
            // tilted) above it, facing +y.
            let l = rng.range(0.3, 1.5);
            let (w, h) = (rng.range(0.2, 1.5), rng.range(0.2, 1.5));
            let (off, gap) = match family {
                Family::SharedEdge => (0.0, 0.0),
                Family::Corner => (l, 0.0),
                _ => (rng.range(-0.5, 0.5), rng.range(0.02, 0.4)),
            };
            let r = quad(
                V3::new(0.0, gap, 0.0),
                V3::new(l, 0.0, 0.0),
                V3::new(0.0, w, 0.0),
            );
            let lean = if matches!(family, Family::SharedEdge) {
                rng.range(-0.6, 0.6)
            } else {
                0.0
            };
            let up = V3::new(0.0, lean, 1.0).unit().scale(h);
            let s = quad(V3::new(off, 0.0, gap * 0.5), up, V3::new(l, 0.0, 0.0));
            (r, s)
        }
        Family::NearTilted => {
            // A tilted polygon hovering over another: skew edges, near.
            let size1 = rng.range(0.3, 1.0);
            let r = ellipse(rng, V3::default(), z, size1, k1);
            let m = tilt(rng, z.scale(-1.0), 0.35);
            let size2 = rng.range(0.3, 1.0);
            let c = V3::new(rng.range(-0.3, 0.3), rng.range(-0.3, 0.3), 0.0);
            let s = ellipse(rng, c, m, size2, k2);
            let low = s.iter().map(|p| p.z).fold(f64::MAX, f64::min);
            let h = rng.range(0.01, 0.3) * size2;
            let s = s
                .iter()
                .map(|p| p.add(V3::new(0.0, 0.0, h - low)))
                .collect();
            (r, s)
        }
        Family::Sliver => {
            let size1 = rng.range(0.5, 1.0);
            let r = ellipse(rng, V3::default(), z, size1, k1);
            let size2 = rng.range(0.5, 1.0);
            let along = V3::new(rng.range(-0.5, 0.5), rng.range(1.2, 1.8), 0.0);
            let m = tilt(rng, along.scale(-1.0).add(z.scale(0.3)), 0.3);
            let s = ellipse(rng, along, m, size2, k2);
            let top = s.iter().map(|p| p.z).fold(f64::MIN, f64::max);
            let t = size2 * 10f64.powf(rng.range(-3.0, -1.5));
            let s = s
                .iter()
                .map(|p| p.add(V3::new(0.0, 0.0, t - top)))
                .collect();
            (r, s)
        }
        Family::Straddling => {
            let size1 = rng.range(0.5, 1.0);
            let r = ellipse(rng, V3::default(), z, size1, k1);
            let along = V3::new(
                rng.range(-0.5, 0.5),
                rng.range(1.0, 1.6),
                rng.range(-0.2, 0.2),
            );
            let m = tilt(rng, along.scale(-1.0).add(z.scale(0.3)), 0.3);
            let size2 = rng.range(0.5, 1.2);
            let s = ellipse(rng, along, m, size2, k2);
            (r, s)
        }
    };
    let scale = match family {
        Family::Tiny => 1e-4,
        Family::Large => 1e3,
        _ => 1.0,
    };
    let shift = V3::new(
        rng.range(-2.0, 2.0),
        rng.range(-2.0, 2.0),
        rng.range(-2.0, 2.0),
    );
    let place = |p: &[V3]| -> Vec<V3> {
        p.iter()
            .map(|&x| v64(v32(x.add(shift).scale(scale))))
            .collect()
    };
    (place(&r), place(&s))
}

fn v64(v: Vec3) -> V3 {
    common::v64(v)
}

/// Both entries of a pair's 2 × 2 matrix against the reference: every
/// error within the entry's estimate (the summary's largest relative
/// estimate: the two entries share theirs by reciprocity), at every
/// tolerance. Returns the smallest estimate-to-error ratio.
fn check_pair(r: &[Vec3], s: &[Vec3], family: Family) -> Option<f64> {
    let want = [
        reference(&poly64(r), &poly64(s), 1e-11),
        reference(&poly64(s), &poly64(r), 1e-11),
    ];
    if want.iter().any(|&w| w < 1e-9) {
        return None;
    }
    let mut worst = f64::INFINITY;
    let polygons = [r, s];
    for tol in TOLERANCES {
        let mut m = [0.0_f32; 4];
        let summary = view_factor_rows(
            &polygons,
            0..2,
            &mut m,
            &Tolerance {
                relative: tol,
                ..Tolerance::DEFAULT
            },
            |_, _| 1.0,
        )
        .unwrap();
        for (got, want) in [m[1], m[2]].into_iter().zip(want) {
            let err = (got as f64 - want).abs();
            let estimate = summary.max_relative_error as f64 * got as f64;
            worst = worst.min(estimate / err.max(1e-300));
            assert!(
                err <= estimate,
                "{family:?} tol {tol:e}: F {got} vs {want}: error {err:e} above the estimate {estimate:e} ({summary:?}); r {r:?} s {s:?}"
            );
        }
    }
    Some(worst)
}

#[test]
fn estimates_hold_at_every_tolerance() {
    let per_family: usize = std::env::var("MATRIX_SCAN")
        .ok()
        .and_then(|n| n.parse().ok())
        .unwrap_or(if cfg!(debug_assertions) { 2 } else { 16 });
    for (fi, family) in [
        Family::Separated,
        Family::Far,
        Family::Tiny,
        Family::Large,
        Family::NearParallel,
        Family::NearPerpendicular,
        Family::SharedEdge,
        Family::Corner,
        Family::NearTilted,
        Family::Sliver,
        Family::Straddling,
    ]
    .into_iter()
    .enumerate()
    {
        let mut rng = Rng(0x5EED_0000 + fi as u64);
        let (mut n, mut worst) = (0, f64::INFINITY);
        let mut tries = 0;
        while n < per_family && tries < 20 * per_family {
            tries += 1;
            let (r, s) = pair(&mut rng, family);
            let (r, s): (Vec<Vec3>, Vec<Vec3>) = (
                r.iter().map(|&p| v32(p)).collect(),
                s.iter().map(|&p| v32(p)).collect(),
            );
            if let Some(w) = check_pair(&r, &s, family) {
                worst = worst.min(w);
                n += 1;
            }
        }
        assert!(n > 0, "{family:?}: no pair generated");
        println!(
            "{family:18?} {n:3} pairs: estimate / error at least {worst:.2} over tolerances 1e-2..1e-6"
        );
    }
}

/// The box `[0, d₀] × [0, d₁] × [0, d₂]`, each face split into `k × k`
/// patches counter-clockwise seen from inside, with each patch's face.
fn split_box(d: [f32; 3], k: usize) -> (Vec<Vec<Vec3>>, Vec<usize>) {
    let x = |t: f32| [t, 0.0, 0.0];
    let y = |t: f32| [0.0, t, 0.0];
    let zz = |t: f32| [0.0, 0.0, t];
    let faces: [([f32; 3], [f32; 3], [f32; 3]); 6] = [
        ([0.0; 3], x(d[0]), y(d[1])),
        ([0.0, 0.0, d[2]], y(d[1]), x(d[0])),
        ([0.0; 3], zz(d[2]), x(d[0])),
        ([0.0, d[1], 0.0], x(d[0]), zz(d[2])),
        ([0.0; 3], y(d[1]), zz(d[2])),
        ([d[0], 0.0, 0.0], zz(d[2]), y(d[1])),
    ];
    let (mut out, mut face) = (Vec::new(), Vec::new());
    for (f, (o, u, v)) in faces.into_iter().enumerate() {
        let p = |i: usize, j: usize| {
            let (s, t) = (i as f32 / k as f32, j as f32 / k as f32);
            Vec3::new(
                o[0] + s * u[0] + t * v[0],
                o[1] + s * u[1] + t * v[1],
                o[2] + s * u[2] + t * v[2],
            )
        };
        for i in 0..k {
            for j in 0..k {
                out.push(vec![p(i, j), p(i + 1, j), p(i + 1, j + 1), p(i, j + 1)]);
                face.push(f);
            }
        }
    }
    (out, face)
}

/// Row sums and the face factors summed back from the patches, against
/// Howell C-11 / C-14, at `1e-4` and the default.
fn enclosure(d: [f32; 3], k: usize) {
    let (p, face) = split_box(d, k);
    let n = p.len();
    let axis = [2, 2, 1, 1, 0, 0];
    let dd = d.map(f64::from);
    for (tol, face_goal, row_goal) in [
        (1e-4_f32, 5e-6, 5e-5),
        (Tolerance::DEFAULT.relative, 1e-6, 3e-6),
    ] {
        let mut m = vec![0.0_f32; n * n];
        let summary = view_factor_rows(
            &p,
            0..n,
            &mut m,
            &Tolerance {
                relative: tol,
                ..Tolerance::DEFAULT
            },
            |_, _| 1.0,
        )
        .unwrap();
        let report = matrix_report(&p, &m).unwrap();
        let row = (report.max_row_sum - 1.0)
            .abs()
            .max((report.min_row_sum - 1.0).abs()) as f64;
        // Face factors: patches of equal area on a face.
        let per = (k * k) as f64;
        let mut ff = [[0.0_f64; 6]; 6];
        for i in 0..n {
            for j in 0..n {
                ff[face[i]][face[j]] += m[i * n + j] as f64 / per;
            }
        }
        let mut worst = 0.0_f64;
        for a in 0..6 {
            for b in 0..6 {
                if a == b {
                    continue;
                }
                let (ia, ib) = (axis[a], axis[b]);
                let want = if ia == ib {
                    let o: Vec<f64> = (0..3).filter(|&c| c != ia).map(|c| dd[c]).collect();
                    c11(o[0], o[1], dd[ia])
                } else {
                    c14(dd[ib], dd[ia], dd[3 - ia - ib])
                };
                worst = worst.max((ff[a][b] - want).abs());
            }
        }
        println!(
            "box {d:?}, {k}x{k} a face ({n}) at {tol:e}: face error {worst:.1e}, max |row sum - 1| {row:.1e}, reciprocity {:.1e}; {} kernel and {} point_to_polygon evaluations",
            report.max_reciprocity_error, summary.kernel_evaluations, summary.evaluations
        );
        assert!(worst <= face_goal, "face error {worst:e} at {tol:e}");
        assert!(row <= row_goal, "row sums {report:?} at {tol:e}");
        assert_eq!(summary.unconverged, 0);
    }
}

#[test]
fn subdivided_cube_closes() {
    enclosure([1.0, 1.0, 1.0], if cfg!(debug_assertions) { 2 } else { 4 });
}

#[test]
fn subdivided_box_closes() {
    enclosure([1.0, 2.0, 3.0], if cfg!(debug_assertions) { 2 } else { 3 });
}

/// Two parallel rectangles facing each other, 0.81 apart and offset,
/// nearer than the a-priori bound takes: the product rule's orders 3 and 4
/// agree within 1e-8 and are both 1.1e-5 off (Gauss errors in pairs), so
/// the comparison of two successive orders alone reported 1.9e-6 (the
/// rounding allowance) for an error of 1.1e-5 at every tolerance (found by
/// `MATRIX_SCAN=400` in the near-parallel family); the value is now
/// compared with the two orders below it.
#[test]
fn successive_orders_agreeing_by_chance() {
    let v = Vec3::new;
    let r = vec![
        v(1.307_225_8, 0.901_118_16, -1.714_117_6),
        v(1.978_672_7, 0.901_118_16, -1.714_117_6),
        v(1.978_672_7, 1.719_030_7, -1.714_117_6),
        v(1.307_225_8, 1.719_030_7, -1.714_117_6),
    ];
    let s = vec![
        v(1.558_826, 0.438_316_02, -0.901_035_4),
        v(1.558_826, 0.825_845_2, -0.901_035_4),
        v(2.324_731_3, 0.825_845_2, -0.901_035_4),
        v(2.324_731_3, 0.438_316_02, -0.901_035_4),
    ];
    assert!(check_pair(&r, &s, Family::NearParallel).is_some());
}

/// A triangle and a slightly tilted quadrilateral 0.04 to 0.07 above it,
/// an edge of each passing within about 0.04 of the other's in space
/// (nearer than the product rule takes: the contour sum): the 12-point
/// rule along the edges was not 2⁻¹² of the 6-point one's error there, and
/// the estimate `|Q₁₂ − Q₆| / 16` was 7.5e-5 for an error of 8.4e-5 at
/// `1e-2` (found by `MATRIX_SCAN=1000` in the near-and-tilted family); the
/// factor is now 1/8.
#[test]
fn contour_sum_beside_a_near_crossing_edge() {
    let v = Vec3::new;
    let r = vec![
        v(-0.914_762, 2.109_124_2, 0.340_839_9),
        v(-0.279_436_23, 1.229_720_8, 0.340_839_9),
        v(-0.149_229_54, 2.141_145_2, 0.340_839_9),
    ];
    let s = vec![
        v(-0.463_120_52, 1.767_343_9, 0.409_569),
        v(-0.180_129_36, 1.656_190_8, 0.390_475_54),
        v(-0.250_372_1, 1.312_848_9, 0.378_005_62),
        v(-0.589_458_94, 1.383_889, 0.398_000_63),
    ];
    assert!(check_pair(&r, &s, Family::NearTilted).is_some());
}
