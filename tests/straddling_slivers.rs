//! Sources straddling the receiver's tangent plane with only a thin sliver
//! above it (held-out finding: a median of 8 ulp where the inputs'
//! rounding allows about 1): the crescent sum brings them to the floor.
//! Checked against the `f64` contour sum after an exact clip, on the same
//! `f32` inputs (its own error, about 1e-16 of the contour terms, is far
//! below an `f32` ulp of these form factors), and that oracle against the
//! oracle's adaptive quadrature of the kernel.

mod common;

use common::{Rng, V3, oracle, poly64, v32, v64};
use formfactor::{Vec3, point_to_polygon};

/// A convex source of `k` vertices across the receiver's horizon, moved
/// along the receiver normal so that only `fraction` of its height range
/// is above the tangent plane; receiver at the origin with a random
/// normal, source 0.05–20 away. Every vertex is rounded to `f32` first, so
/// the oracle sees the crate's inputs.
fn sliver(rng: &mut Rng, k: usize, fraction: f64) -> Option<(Vec3, Vec<Vec3>)> {
    let n = rng.direction();
    let d = 0.05 * (400.0_f64).powf(rng.unit());
    // A direction near the horizon, and the source facing the receiver.
    let side = {
        let t = rng.direction();
        t.sub(n.scale(t.dot(n))).unit()
    };
    let dir = n.scale(rng.range(-0.3, 0.3)).add(side).unit();
    let c = dir.scale(d);
    let m = {
        let t = rng.direction();
        if t.dot(dir) > 0.0 { t.scale(-1.0) } else { t }
    };
    let u = m
        .cross(if m.x.abs() < 0.6 {
            V3::new(1.0, 0.0, 0.0)
        } else {
            V3::new(0.0, 1.0, 0.0)
        })
        .unit();
    let w = m.cross(u);
    let radius = d * rng.range(0.3, 1.2);
    let phase = rng.range(0.0, core::f64::consts::TAU);
    // Counter-clockwise about m: seen from the receiver (m faces it), the
    // vertices run counter-clockwise.
    let mut v: Vec<V3> = (0..k)
        .map(|i| {
            let a = phase + core::f64::consts::TAU * (i as f64 + rng.range(0.2, 0.8)) / k as f64;
            c.add(u.scale(radius * a.cos()))
                .add(w.scale(radius * a.sin()))
        })
        .collect();
    let h: Vec<f64> = v.iter().map(|x| x.dot(n)).collect();
    let (lo, hi) = h
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    let shift = -hi + (hi - lo) * fraction;
    for x in &mut v {
        *x = x.add(n.scale(shift));
    }
    let poly: Vec<Vec3> = v.iter().map(|&x| v32(x)).collect();
    let n32 = v32(n);
    let exact = poly64(&poly);
    let n64 = v64(n32).unit();
    let above = exact.iter().any(|x| x.dot(n64) > 0.0);
    let below = exact.iter().any(|x| x.dot(n64) < 0.0);
    let front = oracle::receiver_in_front(V3::new(0.0, 0.0, 0.0), &exact);
    (above && below && front).then_some((n32, poly))
}

fn ulps(got: f32, expected: f64) -> f64 {
    let ulp = f64::from(f32::EPSILON)
        * 0.5
        * 2f64.powi((expected as f32).abs().log2().floor() as i32 + 1);
    (f64::from(got) - expected).abs() / ulp
}

#[test]
fn thin_clipped_slivers_are_at_the_rounding_floor() {
    let mut rng = Rng(20261215);
    let mut errors = Vec::new();
    let mut tries = 0;
    while errors.len() < 2000 && tries < 20_000 {
        tries += 1;
        let k = [3, 8, 4, 5, 6, 7][tries % 6];
        let fraction = 3e-3 * (0.5_f64 / 3e-3).powf(rng.unit());
        let Some((n, poly)) = sliver(&mut rng, k, fraction) else {
            continue;
        };
        let expected =
            oracle::polygon_contour(V3::new(0.0, 0.0, 0.0), v64(n).unit(), &poly64(&poly));
        if expected.is_nan() || expected <= 1e-30 {
            continue;
        }
        let got = point_to_polygon(Vec3::ZERO, n, &poly).expect("a valid sliver");
        errors.push((ulps(got, expected), got, expected, n, poly));
    }
    assert!(
        errors.len() >= 1000,
        "only {} slivers generated",
        errors.len()
    );
    errors.sort_by(|a, b| a.0.total_cmp(&b.0));
    let median = errors[errors.len() / 2].0;
    let worst = errors.last().expect("cases");
    println!(
        "{} slivers: median {median:.2} ulp, worst {:.1} ulp (got {}, expected {:e}, n {:?}, {:?})",
        errors.len(),
        worst.0,
        worst.1,
        worst.2,
        worst.3,
        worst.4
    );
    // The rounding floor of these inputs has a median of about 1.3 ulp
    // (the accuracy report's straddling family, its clipped slivers); the
    // regrouped sum alone was at about 90 ulp.
    assert!(
        median <= 6.0,
        "median {median:.2} ulp over {} slivers",
        errors.len()
    );
    // And every case within the documented 64 (ulp + 2⁻²⁴).
    for (u, got, expected, n, poly) in &errors {
        let allowed = 64.0 * (expected * f64::from(f32::EPSILON) + 2f64.powi(-24));
        assert!(
            (f64::from(*got) - expected).abs() <= allowed,
            "{u:.1} ulp: got {got}, expected {expected:e}, n {n:?}, {poly:?}"
        );
    }
}

#[test]
fn the_contour_oracle_agrees_with_the_quadrature_on_a_sliver() {
    // A unit square in the plane y = 1, only z ∈ [0, 0.01] above the
    // receiver's plane: the independent check of the oracle used above
    // (exact clip, then adaptive Gauss quadrature of the kernel), and the
    // crate against the published perpendicular-corner closed form.
    let sq = [
        Vec3::new(0.0, 1.0, -0.99),
        Vec3::new(1.0, 1.0, -0.99),
        Vec3::new(1.0, 1.0, 0.01),
        Vec3::new(0.0, 1.0, 0.01),
    ];
    let (p, n) = (V3::new(0.0, 0.0, 0.0), V3::new(0.0, 0.0, 1.0));
    let contour = oracle::polygon_contour(p, n, &poly64(&sq));
    let quadrature = oracle::polygon_quadrature_tol(p, n, &poly64(&sq), 1e-12);
    assert!(
        (contour - quadrature).abs() <= 1e-9 * contour,
        "{contour} vs {quadrature}"
    );
    // 1 wide along the horizon, 0.01 high, its plane 1 away.
    let published = oracle::howell_perpendicular_corner(1.0, f64::from(0.01_f32), 1.0);
    let got = f64::from(point_to_polygon(Vec3::ZERO, Vec3::Z, &sq).expect("valid"));
    assert!(
        (got - published).abs() <= 4e-7 * published,
        "{got} vs {published}"
    );
}

#[test]
fn crossing_beside_the_receiver_is_interpolated_from_the_kept_vertex() {
    // A clipped octagon with a vertex 4e-5 from the receiver, just above
    // its plane: the entry point on the edge from a far vertex below lies
    // beside the receiver. Taken from the far end it lost its digits
    // (6.6e-4 relative in the crescent sum); from the kept vertex it is
    // at the floor.
    let p = Vec3::new(-3.21761e-1, -3.0078667e-1, -5.6160617e-1);
    let n = Vec3::new(-6.98147e-1, -8.038894e-3, 7.1590936e-1);
    let poly = [
        Vec3::new(6.977997e-1, -9.0875244e-1, -1.1388092e0),
        Vec3::new(6.587372e-1, -2.654419e-1, -5.3578186e-1),
        Vec3::new(-3.2176208e-1, -3.0075073e-1, -5.615845e-1),
        Vec3::new(-3.16391e-1, -3.8920593e-1, -6.4450073e-1),
        Vec3::new(6.919861e-2, -3.7532043e-1, -6.3435364e-1),
        Vec3::new(9.751892e-2, -8.417206e-1, -1.0715485e0),
        Vec3::new(-2.8807068e-1, -8.556061e-1, -1.0816956e0),
        Vec3::new(-2.8269958e-1, -9.440613e-1, -1.1646118e0),
    ];
    let expected = oracle::polygon_contour(v64(p), v64(n).unit(), &poly64(&poly));
    let got = point_to_polygon(p, n, &poly).expect("valid");
    assert!(
        ulps(got, expected) <= 64.0,
        "got {got}, expected {expected:e} ({:.1} ulp)",
        ulps(got, expected)
    );
}
