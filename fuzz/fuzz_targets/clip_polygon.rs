//! `clip_polygon::<N>`: raw bit patterns and convex polygons valid by
//! construction, clipped to a half-space.
//!
//! Properties (with `h(x) = n̂ · (x − plane_point)` in `f64` on the exact
//! inputs and the docs' tolerance for a cut point,
//! `tol = 1e-5 · max(|a − p| + |b − p|) + 8 ε · max|coordinate| + 8 · 2⁻¹⁴⁹`
//! over the edges, "a few ulp of the edge's coordinates", subnormal ulps
//! included):
//! - errors in the documented order: `TooFewVertices`, `NonFinite`
//!   (vertices, then plane), `ZeroNormal`; with capacity 12 (= 1.5 × 8) a
//!   valid input is always `Ok`; with capacity 4 it is `CapacityExceeded`
//!   exactly when the output has more than 4 vertices, and otherwise the
//!   same output;
//! - every output vertex is finite and on the kept side (`h ≥ −tol`); an
//!   output vertex that is not an input vertex (a cut point) lies on the
//!   plane (`|h| ≤ tol`);
//! - every input vertex clearly in front (`h > tol`) is in the output, none
//!   clearly behind (`h < −tol`) is;
//! - at most `⌊1.5 n⌋` vertices; at most `n + 1` for a convex input whose
//!   vertices are all farther from the plane than `tol` and than its own
//!   non-planarity (4 grid steps);
//! - wholly in front: the input comes back unchanged (bit for bit, as
//!   documented); wholly behind: empty;
//! - where no vertex is within `tol` of the plane, the output matches the
//!   oracle's `f64` clip vertex for vertex, within `2 tol (1 + |b − a| /
//!   |ha − hb|)` (a height error moves a cut along its edge by that
//!   factor);
//! - a cyclic shift of the input shifts the output cyclically, bit for bit
//!   (each output vertex depends on its own edge only);
//! - for a constructed convex polygon cut cleanly (every vertex farther
//!   from the plane than `tol` and than its non-planarity), the vector
//!   areas of the two sides (`n` and `−n`) add up to the whole within
//!   `1e-6 |A| + 64 ε · perimeter · reach`.
#![no_main]

use formfactor::{Error, Vec3, clip_polygon};
use formfactor_fuzz::{
    EPS, TINY, V3, bits, build_pose, is_zero, oracle, pose_exponent, range, snap32, v64, vec,
    vertex_list_error,
};
use libfuzzer_sys::fuzz_target;

use formfactor_fuzz::inputs::ClipInput as Input;

fn same(a: Vec3, b: Vec3) -> bool {
    bits(a) == bits(b)
}

/// Whether `out` is a cyclic rotation of `of`, bit for bit.
fn is_rotation(out: &[Vec3], of: &[Vec3]) -> bool {
    if out.len() != of.len() {
        return false;
    }
    if out.is_empty() {
        return true;
    }
    (0..of.len()).any(|s| (0..of.len()).all(|i| same(out[i], of[(i + s) % of.len()])))
}

/// The docs' tolerance for the cut points of this polygon.
fn cut_tolerance(poly: &[Vec3], p: Vec3) -> f64 {
    let k = poly.len();
    let mut t: f64 = 0.0;
    for i in 0..k {
        let (a, b) = (poly[i], poly[(i + 1) % k]);
        let reach = v64(a).sub(v64(p)).norm() + v64(b).sub(v64(p)).norm();
        let coords = f64::from(a.max_abs().max(b.max_abs()).max(p.max_abs()));
        t = t.max(1e-5 * reach + 8.0 * EPS * coords + 8.0 * TINY);
    }
    t
}

/// Twice the vector area, in f64.
fn area2(poly: &[Vec3]) -> V3 {
    if poly.len() < 3 {
        return V3::default();
    }
    oracle::area2(&formfactor_fuzz::poly64(poly))
}

/// Checks one clip; returns the output (capacity 12) when `Ok`.
/// `convex`: `Some(margin)` for a convex polygon that is planar to within
/// `margin` (the construction's grid).
fn check(poly: &[Vec3], p: Vec3, n: Vec3, convex: Option<f64>) -> Option<Vec<Vec3>> {
    let big = clip_polygon::<12>(poly, p, n);
    let small = clip_polygon::<4>(poly, p, n);
    let ctx = format!("clip_polygon({poly:?}, {p:?}, {n:?}) = {big:?}");
    let expected_error = vertex_list_error(poly).or(if !p.is_finite() || !n.is_finite() {
        Some(Error::NonFinite)
    } else if is_zero(n) {
        Some(Error::ZeroNormal)
    } else {
        None
    });
    if let Some(e) = expected_error {
        assert_eq!(big.map(|_| ()), Err(e), "{ctx}");
        assert_eq!(small.map(|_| ()), Err(e), "capacity 4: {ctx}");
        return None;
    }
    let out: Vec<Vec3> = match big {
        Ok(v) => v.to_vec(),
        Err(e) => panic!("{e:?} for valid input: {ctx}"),
    };
    match small {
        Ok(v) => assert!(
            out.len() <= 4 && v.len() == out.len() && v.iter().zip(&out).all(|(&a, &b)| same(a, b)),
            "capacity 4 gives {v:?}: {ctx}"
        ),
        Err(e) => assert!(
            e == Error::CapacityExceeded && out.len() > 4,
            "capacity 4 gives {e:?}: {ctx}"
        ),
    }

    let k = poly.len();
    assert!(
        out.len() <= 3 * k / 2,
        "{} vertices from {k}: {ctx}",
        out.len()
    );
    let tol = cut_tolerance(poly, p);
    let nn = v64(n).unit();
    let h = |x: Vec3| nn.dot(v64(x).sub(v64(p)));
    if let Some(margin) = convex {
        // Only where rounding and the grid cannot flip a vertex's side.
        if poly.iter().all(|&v| h(v).abs() > tol.max(margin)) {
            assert!(
                out.len() <= k + 1,
                "{} vertices from convex {k}: {ctx}",
                out.len()
            );
        }
    }
    for &x in &out {
        assert!(x.is_finite(), "non-finite vertex {x:?}: {ctx}");
        let hx = h(x);
        assert!(
            hx >= -tol,
            "vertex {x:?} behind: h = {hx:e}, tol {tol:e}: {ctx}"
        );
        if !poly.iter().any(|&v| same(v, x)) {
            assert!(
                hx.abs() <= tol,
                "cut point {x:?} off the plane: h = {hx:e}, tol {tol:e}: {ctx}"
            );
        }
    }
    let hs: Vec<f64> = poly.iter().map(|&v| h(v)).collect();
    for (&v, &hv) in poly.iter().zip(&hs) {
        let present = out.iter().any(|&x| same(x, v));
        if hv > tol {
            assert!(present, "vertex {v:?} in front (h = {hv:e}) dropped: {ctx}");
        } else if hv < -tol {
            assert!(!present, "vertex {v:?} behind (h = {hv:e}) kept: {ctx}");
        }
    }
    if hs.iter().all(|&x| x > tol) {
        assert!(
            out.len() == k && out.iter().zip(poly).all(|(&a, &b)| same(a, b)),
            "wholly in front but changed: {ctx}"
        );
    }
    if hs.iter().all(|&x| x < -tol) {
        assert!(out.is_empty(), "wholly behind but not empty: {ctx}");
    }
    if hs.iter().all(|&x| x.abs() > tol) {
        // Along an edge, a height error δ moves the cut by δ |b − a| / |ha − hb|.
        let slope = (0..k)
            .filter(|&i| (hs[i] >= 0.0) != (hs[(i + 1) % k] >= 0.0))
            .map(|i| {
                let e = v64(poly[(i + 1) % k]).sub(v64(poly[i])).norm();
                e / (hs[i] - hs[(i + 1) % k]).abs()
            })
            .fold(1.0, f64::max);
        let want = oracle::clip(&formfactor_fuzz::poly64(poly), v64(p), nn);
        assert_eq!(want.len(), out.len(), "oracle clip {want:?}: {ctx}");
        for (w, &x) in want.iter().zip(&out) {
            let d = w.sub(v64(x)).norm();
            assert!(
                d <= 2.0 * tol * (1.0 + slope),
                "oracle vertex {w:?} vs {x:?} ({d:e}): {ctx}"
            );
        }
    }
    Some(out)
}

fn check_shift(poly: &[Vec3], p: Vec3, n: Vec3, shift: u8, out: &[Vec3], convex: Option<f64>) {
    let s = usize::from(shift) % poly.len();
    let mut rotated = poly.to_vec();
    rotated.rotate_left(s);
    let again = check(&rotated, p, n, convex).unwrap_or_default();
    assert!(
        is_rotation(&again, out),
        "shift {s}: {again:?} is not a rotation of {out:?} for {poly:?}, {p:?}, {n:?}"
    );
}

fuzz_target!(|input: Input| {
    // Raw.
    let (buf, len) = input.raw.vertices();
    let poly = &buf[..len];
    let p = vec(input.plane_point);
    let n = vec(input.plane_normal);
    if let Some(out) = check(poly, p, n, None) {
        check_shift(poly, p, n, input.shift, &out, None);
    }

    // Constructed: a planar polygon and a plane through its neighbourhood.
    let pose = build_pose(&input.pose);
    let e = pose_exponent(&input.pose);
    let poly = pose.vertices();
    let c = formfactor_fuzz::v64(pose.centre);
    let s = 2.0_f64.powi(-e);
    let offset = V3::new(
        range(input.cut_point[0], -1.0, 1.0),
        range(input.cut_point[1], -1.0, 1.0),
        range(input.cut_point[2], -1.0, 1.0),
    );
    let p = snap32(c.scale(s).add(offset), e);
    let n = pose.n;
    let convex = pose
        .convex
        .then_some(4.0 * formfactor_fuzz::GRID * 2.0_f64.powi(e));
    let front = check(poly, p, n, convex).unwrap_or_else(|| panic!("valid clip refused"));
    check_shift(poly, p, n, input.shift, &front, convex);
    // Area additivity, where the plane cuts the polygon cleanly: every
    // vertex farther from it than the cut tolerance and than the polygon's
    // own non-planarity, so that there are exactly two crossings (several,
    // on a polygon that is not quite planar, are joined differently on the
    // two sides and their areas need not add up).
    let clean = convex.is_some_and(|margin| {
        let tol = cut_tolerance(poly, p).max(margin);
        formfactor_fuzz::heights(poly, p, n)
            .iter()
            .all(|&h| h.abs() > tol)
    });
    if clean {
        let back = check(poly, p, -n, convex).unwrap_or_else(|| panic!("valid clip refused"));
        let (a, af, ab) = (area2(poly), area2(&front), area2(&back));
        let k = poly.len();
        let perimeter: f64 = (0..k)
            .map(|i| v64(poly[(i + 1) % k]).sub(v64(poly[i])).norm())
            .sum();
        let reach = formfactor_fuzz::reach(poly, p);
        let tol = 1e-6 * a.norm() + 64.0 * EPS * perimeter * reach;
        let gap = af.add(ab).sub(a).norm();
        assert!(
            gap <= tol,
            "areas {af:?} + {ab:?} != {a:?} (gap {gap:e}, tol {tol:e}) for {poly:?}, {p:?}, {n:?}"
        );
    }
});
