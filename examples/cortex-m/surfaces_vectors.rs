//! Test vectors of `polygon_to_polygon` and `view_factor_rows` for the
//! firmware table (included by `build.rs`): published closed forms (Howell
//! C-11, C-14), seeded random pairs with expectations from the `f64`
//! reference of `tests/common/surface.rs`, exact zeros, a closed cube's row
//! sums, and the errors. Tolerances are the host tests'
//! (`tests/polygon_to_polygon.rs`, `tests/view_factor_matrix.rs`).

use super::cases::Op;
use super::{Rng, Table, W, convex, leak, poly64, surface, v};
use formfactor::{Error, Tolerance, Vec3};

/// Published cases: 1e-6 relative; random pairs: 3e-6; row sums: 3e-6.
const PUBLISHED_REL: f64 = 1e-6;
const PAIR_REL: f64 = 3e-6;
const ROW_REL: f64 = 3e-6;

fn pair(t: &mut Table, name: &str, r: &'static [Vec3], s: &'static [Vec3], want: W) {
    let d = Tolerance::DEFAULT;
    t.push(
        name,
        Op::PolygonToPolygon {
            r,
            s,
            relative: d.relative,
            budget: d.max_evaluations,
        },
        want,
    );
}

/// The six inward faces of the box `[0, a] × [0, b] × [0, c]`.
fn box_faces(a: f32, b: f32, c: f32) -> &'static [&'static [Vec3]] {
    let faces = vec![
        leak(vec![
            v(0.0, 0.0, 0.0),
            v(a, 0.0, 0.0),
            v(a, b, 0.0),
            v(0.0, b, 0.0),
        ]),
        leak(vec![v(0.0, 0.0, c), v(0.0, b, c), v(a, b, c), v(a, 0.0, c)]),
        leak(vec![
            v(0.0, 0.0, 0.0),
            v(0.0, 0.0, c),
            v(a, 0.0, c),
            v(a, 0.0, 0.0),
        ]),
        leak(vec![v(0.0, b, 0.0), v(a, b, 0.0), v(a, b, c), v(0.0, b, c)]),
        leak(vec![
            v(0.0, 0.0, 0.0),
            v(0.0, b, 0.0),
            v(0.0, b, c),
            v(0.0, 0.0, c),
        ]),
        leak(vec![v(a, 0.0, 0.0), v(a, 0.0, c), v(a, b, c), v(a, b, 0.0)]),
    ];
    Box::leak(faces.into_boxed_slice())
}

pub fn cases(t: &mut Table) {
    let floor = box_faces(1.0, 1.0, 1.0);
    let (bottom, top, wall) = (floor[0], floor[1], floor[2]);
    pair(
        t,
        "published: C-11 unit squares at distance 1",
        bottom,
        top,
        W::Value(surface::c11(1.0, 1.0, 1.0), PUBLISHED_REL, 0.0),
    );
    pair(
        t,
        "published: C-14 perpendicular unit squares",
        bottom,
        wall,
        W::Value(surface::c14(1.0, 1.0, 1.0), PUBLISHED_REL, 0.0),
    );
    let far = box_faces(1.0, 1.0, 10.0);
    pair(
        t,
        "published: C-11 unit squares at distance 10",
        far[0],
        far[1],
        W::Value(surface::c11(1.0, 1.0, 10.0), PUBLISHED_REL, 0.0),
    );
    // Exact zeros: with itself, back to back.
    pair(
        t,
        "pair with itself is 0",
        bottom,
        bottom,
        W::Value(0.0, 0.0, 0.0),
    );
    let below: Vec<Vec3> = top.iter().map(|&p| p - v(0.0, 0.0, 2.0)).collect();
    pair(
        t,
        "pair behind the receiver is 0",
        bottom,
        leak(below),
        W::Value(0.0, 0.0, 0.0),
    );

    // Random pairs in general position: a receiver near the origin, a
    // source 0.5-3 away facing it, neither a sliver of the other.
    let mut rng = Rng(0x5EED_F00D_2026_0011);
    let mut kept = 0;
    while kept < 8 {
        let dir = rng.direction();
        let nr = dir.add(rng.direction().scale(0.5)).unit();
        let k1 = 3 + (rng.next_u64() % 4) as usize;
        let k2 = 3 + (rng.next_u64() % 4) as usize;
        let size = rng.range(0.3, 1.2);
        let r = convex(&mut rng, super::V3::default(), nr, size, k1);
        let c = dir.scale(rng.range(0.8, 3.0));
        let ns = dir.scale(-1.0).add(rng.direction().scale(0.5)).unit();
        let s = convex(&mut rng, c, ns, size, k2);
        let want = surface::polygon_to_polygon(&poly64(&r), &poly64(&s), 1e-11);
        // Only pairs wholly in front of each other: no slivers, no
        // crossings (the host tests cover those).
        let m_r = super::oracle::area2(&poly64(&r)).unit();
        let m_s = super::oracle::area2(&poly64(&s)).unit();
        let front = |p: &[Vec3], m: super::V3, o: Vec3| {
            poly64(p)
                .iter()
                .all(|q| m.dot(q.sub(super::to64(o))) > 1e-3)
        };
        if want <= 1e-6 || !front(&s, m_r, r[0]) || !front(&r, m_s, s[0]) {
            continue;
        }
        pair(
            t,
            "random polygon pair",
            leak(r),
            leak(s),
            W::Value(want, PAIR_REL, 0.0),
        );
        kept += 1;
    }

    // A closed cube: rows sum to 1.
    for row in [0, 2] {
        t.push(
            "cube matrix row sums to 1",
            Op::MatrixRow {
                polygons: floor,
                row,
            },
            W::Value(1.0, ROW_REL, 0.0),
        );
    }

    // Errors.
    let nan = leak(vec![
        v(f32::NAN, 0.0, 1.0),
        v(0.0, 1.0, 1.0),
        v(1.0, 1.0, 1.0),
    ]);
    let two = leak(vec![v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0)]);
    pair(
        t,
        "error: pair with a NaN source",
        bottom,
        nan,
        W::Err(Error::NonFinite),
    );
    pair(
        t,
        "error: pair with a two-vertex receiver",
        two,
        top,
        W::Err(Error::TooFewVertices),
    );
    t.push(
        "error: pair with a zero tolerance",
        Op::PolygonToPolygon {
            r: bottom,
            s: top,
            relative: 0.0,
            budget: 1000,
        },
        W::Err(Error::InvalidTolerance),
    );
    t.push(
        "error: matrix row out of range",
        Op::MatrixRow {
            polygons: floor,
            row: 6,
        },
        W::Err(Error::RowRange),
    );
}
