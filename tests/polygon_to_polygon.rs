//! `polygon_to_polygon` against Howell's closed forms and against an
//! independent `f64` nested quadrature (`tests/common/surface.rs`, itself
//! checked against C-11, C-14 and C-41 here), on the published cases and
//! on seeded random pairs: accuracy, the error estimate's honesty,
//! reciprocity, exact zeros and the errors.
//!
//! `cargo test --release --test polygon_to_polygon -- --nocapture` prints
//! the figures the README quotes.

mod common;
use common::oracle::{V3, area2};
use common::surface::{self, c11, c14, c41};
use common::{Rng, frame, poly64, v32};
use formfactor::{
    Argument, Error, LocatedError, Tolerance, Vec3, polygon_to_polygon, polygon_to_polygon_in,
    polygon_to_polygon_with,
};

fn v(x: f32, y: f32, z: f32) -> Vec3 {
    Vec3::new(x, y, z)
}

/// A `w × l` rectangle in the plane `z = h`, facing down (`down`) or up.
fn rect(w: f32, l: f32, h: f32, down: bool) -> Vec<Vec3> {
    let mut p = vec![v(0.0, 0.0, h), v(w, 0.0, h), v(w, l, h), v(0.0, l, h)];
    if down {
        p.reverse();
    }
    p
}

/// A regular `n`-gon of radius `r` in the plane `z = h`.
fn ngon(n: usize, r: f64, h: f32, down: bool) -> Vec<Vec3> {
    let mut p: Vec<Vec3> = (0..n)
        .map(|i| {
            let a = 2.0 * core::f64::consts::PI * i as f64 / n as f64;
            v((r * a.cos()) as f32, (r * a.sin()) as f32, h)
        })
        .collect();
    if down {
        p.reverse();
    }
    p
}

fn rel_err(got: f64, want: f64) -> f64 {
    ((got - want) / want).abs()
}

fn reference(r: &[Vec3], s: &[Vec3]) -> f64 {
    surface::polygon_to_polygon(&poly64(r), &poly64(s), 1e-11)
}

/// The reference itself against the closed forms (on exactly
/// representable rectangles, so the inputs are the closed forms' own).
#[test]
fn reference_matches_howell() {
    for &(c, want) in &[
        (1.0, 0.1998248957),
        (0.1, 0.8269945201),
        (10.0, 0.003162056839),
    ] {
        let got = reference(&rect(1.0, 1.0, 0.0, false), &rect(1.0, 1.0, c as f32, true));
        let exact = c11(1.0, 1.0, c as f32 as f64);
        assert!(
            rel_err(exact, want) < 1e-9,
            "C-11 formula at c = {c}: {exact} vs {want}"
        );
        assert!(
            rel_err(got, exact) < 1e-9,
            "reference C-11 c = {c}: {got} vs {exact}"
        );
    }
    let got = reference(&rect(2.0, 0.5, 0.0, false), &rect(2.0, 0.5, 0.25, true));
    assert!(
        rel_err(got, c11(2.0, 0.5, 0.25)) < 1e-9,
        "C-11 2 x 0.5 at 0.25: {got}"
    );
    // C-14: receiver in z = 0 (y ∈ [0, w]), source in y = 0 (z ∈ [0, h]),
    // common edge along x of length l.
    for &(w, h, l) in &[
        (1.0_f32, 1.0_f32, 1.0_f32),
        (1.0, 0.25, 2.0),
        (0.5, 3.0, 1.0),
    ] {
        let (r, s) = perpendicular(w, h, l);
        let got = reference(&r, &s);
        let exact = c14(w as f64, h as f64, l as f64);
        assert!(
            rel_err(got, exact) < 1e-8,
            "reference C-14 {w} {h} {l}: {got} vs {exact}"
        );
    }
    assert!(rel_err(c14(1.0, 1.0, 1.0), 0.2000437761) < 1e-9);
    // C-41 from regular n-gons: the n-gon undershoots the disk as 1/n²
    // (0.072 % at n = 64); Richardson extrapolation over n = 64, 128
    // removes that term and leaves about 1e-7.
    let f: Vec<f64> = [64, 128]
        .iter()
        .map(|&n| {
            let r = poly64(&ngon(n, 1.0, 0.0, false));
            let s = poly64(&ngon(n, 1.0, 1.0, true));
            surface::polygon_to_polygon(&r, &s, 1e-11)
        })
        .collect();
    let disk = f[1] + (f[1] - f[0]) / 3.0;
    let want = c41(1.0, 1.0, 1.0);
    assert!(rel_err(want, 0.3819660113) < 1e-9);
    println!("reference n-gons {f:?}, extrapolated {disk:.10} vs C-41 {want:.10}");
    assert!(
        rel_err(disk, want) < 3e-7,
        "reference C-41 extrapolated {disk} vs {want}"
    );
}

/// Receiver in `z = 0` (`y ∈ [0, w]`, facing +z), source in `y = 0`
/// (`z ∈ [0, h]`, facing +y), sharing the edge `x ∈ [0, l]`.
fn perpendicular(w: f32, h: f32, l: f32) -> (Vec<Vec3>, Vec<Vec3>) {
    let r = vec![
        v(0.0, 0.0, 0.0),
        v(l, 0.0, 0.0),
        v(l, w, 0.0),
        v(0.0, w, 0.0),
    ];
    let s = vec![
        v(0.0, 0.0, 0.0),
        v(0.0, 0.0, h),
        v(l, 0.0, h),
        v(l, 0.0, 0.0),
    ];
    (r, s)
}

/// Every case of the surface-to-surface verification table within 1e-6
/// relative, with an honest estimate.
#[test]
fn published_cases() {
    let check = |name: &str, r: &[Vec3], s: &[Vec3], want: f64| {
        let e = polygon_to_polygon_with(r, s, &Tolerance::DEFAULT).unwrap();
        let err = (e.value as f64 - want).abs();
        println!(
            "{name:40} F {:.10} want {want:.10} rel err {:.1e} estimate {:.1e} ({} evaluations)",
            e.value,
            err / want,
            e.error as f64 / want,
            e.evaluations
        );
        assert!(err <= 1e-6 * want, "{name}: {} vs {want}", e.value);
        assert!(
            err <= e.error as f64,
            "{name}: estimate {} below the error {err}",
            e.error
        );
        assert_eq!(polygon_to_polygon(r, s).unwrap(), e.value);
        e.value as f64
    };
    check(
        "C-11 unit squares, distance 1",
        &rect(1.0, 1.0, 0.0, false),
        &rect(1.0, 1.0, 1.0, true),
        0.1998248957,
    );
    check(
        "C-11 unit squares, distance 0.1",
        &rect(1.0, 1.0, 0.0, false),
        &rect(1.0, 1.0, 0.1, true),
        c11(1.0, 1.0, 0.1_f32 as f64),
    );
    check(
        "C-11 unit squares, distance 10",
        &rect(1.0, 1.0, 0.0, false),
        &rect(1.0, 1.0, 10.0, true),
        0.003162056839,
    );
    let (r, s) = perpendicular(1.0, 1.0, 1.0);
    check("C-14 perpendicular unit squares", &r, &s, 0.2000437761);
    let (r, s) = perpendicular(1.0, 0.25, 2.0);
    check(
        "C-14 receiver 2 x 1, source 0.25 high",
        &r,
        &s,
        c14(1.0, 0.25, 2.0),
    );
    // C-41 through n-gons: each n-gon against the reference, then the
    // extrapolation to the disk.
    let mut f = Vec::new();
    for n in [64, 128] {
        let (r, s) = (ngon(n, 1.0, 0.0, false), ngon(n, 1.0, 1.0, true));
        let want = reference(&r, &s);
        f.push(check(
            &format!("coaxial unit disks as {n}-gons"),
            &r,
            &s,
            want,
        ));
    }
    let disk = f[1] + (f[1] - f[0]) / 3.0;
    let want = c41(1.0, 1.0, 1.0);
    println!(
        "C-41 extrapolated from the crate's n-gons: {disk:.10} vs {want:.10}, rel err {:.1e}",
        rel_err(disk, want)
    );
    assert!(
        rel_err(disk, want) < 1e-6,
        "C-41 extrapolated {disk} vs {want}"
    );
}

/// A random rotation and a translation, applied in `f64` before rounding.
struct Motion {
    u: V3,
    w: V3,
    n: V3,
    t: V3,
}

impl Motion {
    fn random(rng: &mut Rng, scale: f64) -> Motion {
        let n = rng.direction();
        let (u, w) = frame(n);
        let t = V3::new(
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
        )
        .scale(scale);
        Motion { u, w, n, t }
    }
    fn apply(&self, p: V3) -> V3 {
        self.u
            .scale(p.x)
            .add(self.w.scale(p.y))
            .add(self.n.scale(p.z))
            .add(self.t)
    }
}

/// A convex polygon of `k` vertices on an ellipse, centre `c`, normal `m`.
fn ellipse(rng: &mut Rng, c: V3, m: V3, size: f64, k: usize) -> Vec<V3> {
    common::convex_polygon(rng, c, m, size, k)
}

fn round(p: &[V3]) -> Vec<Vec3> {
    p.iter().map(|&x| v32(x)).collect()
}

#[derive(Clone, Copy, Debug)]
enum Family {
    Generic,
    Clipped,
    Touching,
    Far,
    Tiny,
    Large,
    /// The source's highest vertex `10⁻⁴`–`10⁻²` of its size above the
    /// receiver's plane: F a small remainder (only the estimate checked).
    Sliver,
}

/// A random pair of the family, in `f32`.
fn pair(rng: &mut Rng, family: Family) -> (Vec<Vec3>, Vec<Vec3>) {
    let k1 = 3 + (rng.next_u64() % 4) as usize;
    let k2 = 3 + (rng.next_u64() % 4) as usize;
    let z = V3::new(0.0, 0.0, 1.0);
    let tilt =
        |rng: &mut Rng, towards: V3, amount: f64| towards.add(rng.direction().scale(amount)).unit();
    let (r, s): (Vec<V3>, Vec<V3>) = match family {
        Family::Sliver => {
            let size = rng.range(0.5, 1.2);
            let r = ellipse(rng, V3::default(), z, size, k1);
            let along = V3::new(rng.range(-1.0, 1.0), rng.range(0.8, 1.5), 0.0);
            let m = tilt(rng, along.scale(-1.0).add(z.scale(0.3)), 0.4);
            let size2 = rng.range(0.5, 1.5);
            let s = ellipse(rng, along, m, size2, k2);
            let top = s.iter().map(|p| p.z).fold(f64::MIN, f64::max);
            let t = size2 * 10f64.powf(rng.range(-4.0, -2.0));
            let s = s
                .iter()
                .map(|p| p.add(V3::new(0.0, 0.0, t - top)))
                .collect();
            (r, s)
        }
        Family::Generic | Family::Far | Family::Tiny | Family::Large => {
            let (dist, size) = match family {
                Family::Far => (rng.range(10.0, 300.0), rng.range(0.3, 1.0)),
                Family::Large => (rng.range(0.3, 1.0), rng.range(2.0, 6.0)),
                _ => (rng.range(0.5, 3.0), rng.range(0.3, 1.5)),
            };
            let dir = tilt(rng, z, 0.8);
            let nr = tilt(rng, dir, 0.5);
            let r = ellipse(rng, V3::default(), nr, size, k1);
            let c = dir.scale(dist);
            let ns = tilt(rng, dir.scale(-1.0), 0.5);
            let size2 = size * rng.range(0.5, 1.5);
            let s = ellipse(rng, c, ns, size2, k2);
            (r, s)
        }
        Family::Clipped => {
            // The source's centre near the receiver's plane, both tilted:
            // each straddles the other's plane.
            let along = V3::new(
                rng.range(-1.0, 1.0),
                rng.range(0.8, 1.5),
                rng.range(-0.3, 0.3),
            );
            let size = rng.range(0.5, 1.2);
            let r = ellipse(rng, V3::default(), z, size, k1);
            let m = tilt(rng, along.scale(-1.0).add(z.scale(0.3)), 0.4);
            let size = rng.range(0.5, 1.5);
            let s = ellipse(rng, along, m, size, k2);
            (r, s)
        }
        Family::Touching => {
            // A shared edge from (0,0,0) to (l,0,0); the receiver in z = 0
            // on y > 0, the source on the half-plane at a dihedral angle φ.
            let l = rng.range(0.5, 2.0);
            let phi = rng.range(0.3, 2.8);
            let d = V3::new(0.0, phi.cos(), phi.sin());
            let (w, h) = (rng.range(0.3, 2.0), rng.range(0.3, 2.0));
            let (a, b) = (V3::new(0.0, 0.0, 0.0), V3::new(l, 0.0, 0.0));
            let (s1, s2) = (rng.range(-0.4, 0.4), rng.range(-0.4, 0.4));
            let r = vec![a, b, V3::new(l + s1, w, 0.0), V3::new(s2, w, 0.0)];
            let (t1, t2) = (rng.range(-0.4, 0.4), rng.range(-0.4, 0.4));
            let s = vec![
                b,
                a,
                d.scale(h).add(V3::new(t2, 0.0, 0.0)),
                d.scale(h).add(V3::new(l + t1, 0.0, 0.0)),
            ];
            (r, s)
        }
    };
    let scale = match family {
        Family::Tiny => 1e-4,
        Family::Large => 1e3,
        _ => 1.0,
    };
    let motion = Motion::random(rng, 2.0);
    let place = |p: &[V3]| -> Vec<V3> { p.iter().map(|&x| motion.apply(x).scale(scale)).collect() };
    (round(&place(&r)), round(&place(&s)))
}

/// Whether two convex polygons cross each other (interpenetrate): then
/// the integrand is singular along their line of intersection.
fn crossing(r: &[Vec3], s: &[Vec3]) -> bool {
    surface::crossing(&poly64(r), &poly64(s))
}

/// Whether either polygon has less than 1 % of its area in front of the
/// other's plane: a sliver, where the form factor is a small remainder of
/// cancelling contour terms and only absolute accuracy is possible (the
/// ill-conditioned class of `point_to_polygon`).
fn sliver(r: &[Vec3], s: &[Vec3]) -> bool {
    let (r, s) = (poly64(r), poly64(s));
    let front = |a: &[V3], b: &[V3]| {
        let f = common::oracle::clip(a, b[0], area2(b).unit());
        if f.len() < 3 {
            0.0
        } else {
            surface::area(&f) / surface::area(a)
        }
    };
    front(&r, &s) < 1e-2 || front(&s, &r) < 1e-2
}

/// The estimate at the default tolerance; where the default leaf array
/// runs out (pairs nearly touching along a line), the unconverged estimate
/// must still bound the error, and 256 leaves must converge.
fn solve(r: &[Vec3], s: &[Vec3], want: f64) -> (formfactor::Estimate, bool) {
    let e = polygon_to_polygon_with(r, s, &Tolerance::DEFAULT).unwrap();
    if e.converged {
        return (e, false);
    }
    let err = (e.value as f64 - want).abs();
    assert!(
        err <= e.error as f64,
        "unconverged estimate {:e} below {err:e}: r {r:?} s {s:?}",
        e.error
    );
    let e = polygon_to_polygon_in::<256>(r, s, &Tolerance::DEFAULT).unwrap();
    assert!(e.converged, "256 leaves: r {r:?} s {s:?}");
    (e, true)
}

fn median(mut x: Vec<f64>) -> f64 {
    x.sort_by(|a, b| a.partial_cmp(b).unwrap());
    x.get(x.len() / 2).copied().unwrap_or(0.0)
}

fn area32(p: &[Vec3]) -> f64 {
    0.5 * area2(&poly64(p)).norm()
}

/// Random pairs: within 3e-6 relative of the reference (median near the
/// f32 floor), the estimate at least the true error, and reciprocity
/// within 3e-6.
#[test]
fn random_pairs_against_the_reference() {
    // P2P_PAIRS overrides the count per family for longer runs.
    let per_family = std::env::var("P2P_PAIRS")
        .ok()
        .and_then(|n| n.parse().ok())
        .unwrap_or(if cfg!(debug_assertions) { 6 } else { 60 });
    let mut all_errs = Vec::new();
    let mut worst_recip = 0.0_f64;
    for (fi, family) in [
        Family::Generic,
        Family::Clipped,
        Family::Touching,
        Family::Far,
        Family::Tiny,
        Family::Large,
    ]
    .into_iter()
    .enumerate()
    {
        let seed = 0x5EED_0000 + fi as u64;
        let mut rng = Rng(seed);
        let (mut errs, mut ratios, mut evals, mut recips) =
            (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        let mut slivers = Vec::new();
        let mut unconverged = 0;
        let mut tried = 0;
        while errs.len() < per_family && tried < 20 * per_family {
            tried += 1;
            let (r, s) = pair(&mut rng, family);
            if crossing(&r, &s) {
                continue;
            }
            let want = reference(&r, &s);
            if want < 1e-12 {
                continue;
            }
            let ctx = format!("{family:?} seed {seed:#x} case {tried}: r {r:?} s {s:?}");
            if sliver(&r, &s) {
                // Ill-conditioned (and often unconverged): the estimate
                // must still hold.
                let e = polygon_to_polygon_with(&r, &s, &Tolerance::DEFAULT).unwrap();
                let err = (e.value as f64 - want).abs();
                assert!(
                    err <= e.error as f64,
                    "{ctx}: sliver estimate {:e} below {err:e}",
                    e.error
                );
                slivers.push(err / want);
                continue;
            }
            let (e, redone) = solve(&r, &s, want);
            unconverged += usize::from(redone);
            let err = (e.value as f64 - want).abs();
            assert!(
                err <= 3e-6 * want,
                "{ctx}: {} vs {want} ({:.1e} rel)",
                e.value,
                err / want
            );
            assert!(
                err <= e.error as f64,
                "{ctx}: estimate {:e} below the error {err:e}",
                e.error
            );
            let want_back = reference(&s, &r);
            let (back, redone) = solve(&s, &r, want_back);
            unconverged += usize::from(redone);
            let err_back = (back.value as f64 - want_back).abs();
            assert!(
                err_back <= 3e-6 * want_back,
                "{ctx} (back): {} vs {want_back}",
                back.value
            );
            assert!(
                err_back <= back.error as f64,
                "{ctx} (back): estimate {:e} below {err_back:e}",
                back.error
            );
            let (ab, ba) = (area32(&r) * e.value as f64, area32(&s) * back.value as f64);
            let recip = (ab - ba).abs() / ab.max(ba);
            assert!(
                recip <= 3e-6,
                "{ctx}: reciprocity {ab} vs {ba} ({recip:.1e})"
            );
            errs.push(err / want);
            ratios.push(e.error as f64 / err.max(1e-300));
            evals.push(e.evaluations as f64);
            recips.push(recip);
            worst_recip = worst_recip.max(recip);
        }
        assert_eq!(
            errs.len(),
            per_family,
            "{family:?}: too few pairs not culled"
        );
        println!(
            "{:10} {} pairs: rel err median {:.1e} max {:.1e}; estimate / error min {:.1} median {:.0}; evaluations median {:.0} max {:.0}; reciprocity max {:.1e}",
            format!("{family:?}"),
            errs.len(),
            median(errs.clone()),
            errs.iter().cloned().fold(0.0, f64::max),
            ratios.iter().cloned().fold(f64::INFINITY, f64::min),
            median(ratios.clone()),
            median(evals.clone()),
            evals.iter().cloned().fold(0.0, f64::max),
            recips.iter().cloned().fold(0.0, f64::max),
        );
        if unconverged > 0 {
            println!(
                "{:10} {unconverged} pairs did not converge with the default {} leaves (estimate checked) and were redone with 256",
                "",
                formfactor::LEAF_CAPACITY
            );
        }
        if !slivers.is_empty() {
            println!(
                "{:10} {} sliver pairs (estimate checked only): rel err max {:.1e}",
                "",
                slivers.len(),
                slivers.iter().cloned().fold(0.0, f64::max)
            );
        }
        all_errs.extend(errs);
    }
    let med = median(all_errs.clone());
    println!(
        "all {} pairs: median rel err {med:.1e}, worst reciprocity {worst_recip:.1e}",
        all_errs.len()
    );
    assert!(med <= 3e-7, "median relative error {med:e}");
}

/// Exact zeros: back to back, wholly behind, coplanar, a polygon with
/// itself.
#[test]
fn dark_pairs_are_exactly_zero() {
    let floor = rect(1.0, 1.0, 0.0, false);
    let cases: Vec<(&str, Vec<Vec3>, Vec<Vec3>)> = vec![
        ("with itself", floor.clone(), floor.clone()),
        (
            "coplanar neighbour",
            floor.clone(),
            rect(1.0, 1.0, 0.0, false)
                .iter()
                .map(|&p| p + v(2.0, 0.0, 0.0))
                .collect(),
        ),
        (
            "coplanar, facing down",
            floor.clone(),
            rect(1.0, 1.0, 0.0, true),
        ),
        (
            "source facing away",
            floor.clone(),
            rect(1.0, 1.0, 1.0, false),
        ),
        ("source below", floor.clone(), rect(1.0, 1.0, -1.0, false)),
        (
            "receiver facing away",
            rect(1.0, 1.0, 0.0, true),
            rect(1.0, 1.0, 1.0, true),
        ),
    ];
    for (name, r, s) in cases {
        let e = polygon_to_polygon_with(&r, &s, &Tolerance::DEFAULT).unwrap();
        assert_eq!((e.value, e.error, e.evaluations), (0.0, 0.0, 0), "{name}");
        assert_eq!(polygon_to_polygon(&r, &s).unwrap(), 0.0, "{name}");
    }
}

/// Each meaningless input gives its own error, receiver first, then
/// source, then tolerance.
#[test]
fn errors() {
    let good = rect(1.0, 1.0, 0.0, false);
    let up = rect(1.0, 1.0, 1.0, true);
    let two = vec![v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0)];
    let nan = vec![v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(f32::NAN, 1.0, 0.0)];
    let inf = vec![
        v(0.0, 0.0, 0.0),
        v(1.0, 0.0, 0.0),
        v(1.0, f32::INFINITY, 0.0),
    ];
    let line = vec![v(0.0, 0.0, 1.0), v(1.0, 0.0, 1.0), v(2.0, 0.0, 1.0)];
    let bent = vec![
        v(0.0, 0.0, 1.0),
        v(0.0, 1.0, 1.0),
        v(1.0, 1.0, 1.5),
        v(1.0, 0.0, 1.0),
    ];
    for (bad, want) in [
        (&two, Error::TooFewVertices),
        (&nan, Error::NonFinite),
        (&inf, Error::NonFinite),
        (&line, Error::ZeroArea),
        (&bent, Error::NonPlanar),
    ] {
        let at = |argument| {
            Err(LocatedError {
                error: want,
                argument,
                index: None,
            })
        };
        assert_eq!(
            polygon_to_polygon(bad, &up),
            at(Argument::Receiver),
            "receiver {bad:?}"
        );
        assert_eq!(
            polygon_to_polygon(&good, bad),
            at(Argument::Source),
            "source {bad:?}"
        );
        // The receiver is checked first.
        assert_eq!(
            polygon_to_polygon(bad, &two),
            at(Argument::Receiver),
            "receiver first {bad:?}"
        );
    }
    for t in [
        Tolerance::new(0.0, 1000),
        Tolerance::new(-1e-6, 1000),
        Tolerance::new(f32::NAN, 1000),
        Tolerance::new(f32::INFINITY, 1000),
        Tolerance::new(1e-6, 0),
    ] {
        assert_eq!(
            polygon_to_polygon_with(&good, &up, &t),
            Err(LocatedError {
                error: Error::InvalidTolerance,
                argument: Argument::Tolerance,
                index: None
            }),
            "{t:?}"
        );
    }
    assert_eq!(
        Error::InvalidTolerance.to_string(),
        "tolerance is not positive and finite, or the budget is zero"
    );
}

/// A small budget ends the refinement with an honest, unconverged
/// estimate.
#[test]
fn budget_ends_refinement_honestly() {
    let (r, s) = perpendicular(1.0, 1.0, 1.0);
    let want = 0.2000437761;
    let e = polygon_to_polygon_with(&r, &s, &Tolerance::new(1e-7, 500)).unwrap();
    assert!(!e.converged);
    assert!(e.evaluations <= 500, "{e:?}");
    let err = (e.value as f64 - want).abs();
    assert!(
        err <= e.error as f64 && e.error as f64 > 1e-7 * want,
        "{e:?} err {err:e}"
    );
    let loose = polygon_to_polygon_with(&r, &s, &Tolerance::new(1e-3, 200_000)).unwrap();
    assert!(
        loose.converged && loose.error <= 1e-3 * loose.value,
        "{loose:?}"
    );
    assert!((loose.value as f64 - want).abs() <= loose.error as f64);
}

/// Triangles near the source but large against their distance to it
/// (found by fuzzing): a small source close to a large receiver, and two
/// large polygons a fraction of their size apart. The four-children
/// estimate of such a triangle was up to 2x low (err / estimate 1.95 at
/// `1e-4`, 1.73 at `3e-6` with the proximity factor taken as 1); the
/// proximity factor `(h / 2d)²` scales it up. Checked at four tolerances.
#[test]
fn near_source_estimates_hold() {
    let cases: Vec<(Vec<Vec3>, Vec<Vec3>)> = vec![
        (
            vec![
                v(-0.2116117, -1.2102755, 0.80192256),
                v(0.29534268, 0.03517008, -1.3148106),
                v(-0.71865046, 1.0676547, -0.115865946),
            ],
            vec![
                v(0.0, 0.14364804, -0.13915904),
                v(0.09847542, -0.121036924, 0.018779105),
                v(-0.09847542, -0.022611119, 0.12037994),
            ],
        ),
        (
            vec![
                v(-312.48996, 576.8307, -2253.1042),
                v(-1832.7104, -942.57526, -2531.7065),
                v(-1986.6776, -2673.4595, -1013.1212),
                v(-1646.4375, -2827.6082, -466.0241),
            ],
            vec![
                v(-2195.2913, -730.3507, -2338.171),
                v(-628.4073, 453.21533, -1176.5325),
                v(-339.80518, -1027.0968, 79.90556),
                v(-2168.4973, -1827.8276, -1632.2169),
            ],
        ),
        (
            vec![
                v(-0.6137731, 0.12366021, 1.3820397),
                v(-0.34729528, 0.82785714, 1.5734191),
                v(-0.5329478, 1.4231468, 0.13595106),
            ],
            vec![
                v(0.51325417, 1.428145, 1.0024348),
                v(0.4759695, 1.3709592, 1.2491314),
                v(0.26284224, 1.3726827, 1.6388403),
                v(0.021701863, 1.4870844, 1.7305661),
                v(-0.35753223, 2.0520682, 0.679034),
                v(0.47230148, 1.5787218, 0.61074674),
            ],
        ),
    ];
    for (r, s) in cases {
        let want = reference(&r, &s);
        for tol in [1e-3, 1e-4, 1e-5, 3e-6] {
            let e = polygon_to_polygon_with(&r, &s, &Tolerance::new(tol, 200_000)).unwrap();
            let err = (e.value as f64 - want).abs();
            println!(
                "tol {tol:e}: {} evaluations, converged {}, error / estimate {:.2}",
                e.evaluations,
                e.converged,
                err / e.error as f64
            );
            assert!(
                e.converged && err <= e.error as f64,
                "tol {tol:e}: estimate {:e} below the error {err:e}: r {r:?} s {s:?}",
                e.error
            );
        }
    }
}

/// A pair of which each has a sliver in front of the other (F = 1.2e-8):
/// the quadrature converges, but rounding the nodes to `f32` moves F by
/// 1.7e-5 relative, 3.6 times the estimate without the conditioning term.
#[test]
fn sliver_estimates_cover_rounding() {
    let r = vec![
        v(1.528781, -0.36273152, -0.2181466),
        v(2.0531406, -0.42822564, -0.054725364),
        v(2.0514853, -0.631211, 0.28047258),
        v(1.6099087, -0.7402177, 0.41407803),
        v(1.3120154, -0.7379882, 0.37902814),
        v(1.0115058, -0.65120965, 0.20401092),
    ];
    let s = vec![
        v(2.1502998, 0.3501191, 0.5380541),
        v(2.548387, 0.026172003, -0.14995266),
        v(2.776197, -0.244633, -0.29384023),
        v(2.529682, -0.27595064, 0.81050074),
        v(2.2309344, 0.1529292, 0.7835014),
    ];
    assert!(sliver(&r, &s) && !crossing(&r, &s));
    for (a, b) in [(&r, &s), (&s, &r)] {
        let want = reference(a, b);
        for tol in [1e-4, 1e-5, 3e-6] {
            let e = polygon_to_polygon_with(a, b, &Tolerance::new(tol, 200_000)).unwrap();
            let err = (e.value as f64 - want).abs();
            println!(
                "tol {tol:e}: F {want:.3e}, rel err {:.1e}, error / estimate {:.2}",
                err / want,
                err / e.error as f64
            );
            assert!(
                err <= e.error as f64,
                "tol {tol:e}: estimate {:e} below the error {err:e}",
                e.error
            );
        }
    }
}

/// `2⁻²⁴ (M / t_r + M / t_s + M² / (t_r t_s))`, the pair's conditioning
/// as the crate documents it (in `f64`, from the `f32` inputs).
fn kappa(r: &[Vec3], s: &[Vec3]) -> f64 {
    let (r, s) = (poly64(r), poly64(s));
    let m = r
        .iter()
        .chain(&s)
        .map(|p| p.x.abs().max(p.y.abs()).max(p.z.abs()))
        .fold(0.0, f64::max);
    let (nr, ns) = (area2(&r).unit(), area2(&s).unit());
    let tr = r.iter().map(|p| ns.dot(p.sub(s[0]))).fold(0.0, f64::max);
    let ts = s.iter().map(|p| nr.dot(p.sub(r[0]))).fold(0.0, f64::max);
    2f64.powi(-24) * (m / tr + m / ts + (m / tr) * (m / ts))
}

/// The estimate at every tolerance from 1e-2 to 1e-6 and two budgets, in
/// seven families (slivers included), both ways round: at least the
/// error. Prints, per family, the smallest ratio of estimate to error, the
/// evaluations, and the largest error at `1e-6` in units of `κ F` (the
/// pair's conditioning, which the estimate counts 16 times). `P2P_SCAN=n` sets
/// the pairs per family (default 1 in debug builds, 12 in release).
#[test]
fn estimates_hold_at_every_tolerance() {
    let per_family: usize = std::env::var("P2P_SCAN")
        .ok()
        .and_then(|n| n.parse().ok())
        .unwrap_or(if cfg!(debug_assertions) { 1 } else { 12 });
    let mut worst = f64::INFINITY;
    for (fi, family) in [
        Family::Generic,
        Family::Clipped,
        Family::Touching,
        Family::Far,
        Family::Tiny,
        Family::Large,
        Family::Sliver,
    ]
    .into_iter()
    .enumerate()
    {
        let mut rng = Rng(0xABCD_0000 + fi as u64);
        let (mut n, mut fam_worst, mut in_kappa) = (0, f64::INFINITY, 0.0_f64);
        let mut evals = [0_u64; 5];
        while n < per_family {
            let (r, s) = pair(&mut rng, family);
            if crossing(&r, &s) {
                continue;
            }
            n += 1;
            for (a, b) in [(&r, &s), (&s, &r)] {
                let want = reference(a, b);
                if want < 1e-12 {
                    continue;
                }
                for (ti, tol) in [1e-2_f32, 1e-3, 1e-4, 1e-5, 1e-6].into_iter().enumerate() {
                    for budget in [20_000_u32, 200_000] {
                        let e =
                            polygon_to_polygon_with(a, b, &Tolerance::new(tol, budget)).unwrap();
                        let err = (e.value as f64 - want).abs();
                        if budget == 200_000 {
                            evals[ti] += u64::from(e.evaluations);
                        }
                        if budget == 200_000 && ti == 4 {
                            in_kappa = in_kappa.max(err / (want * kappa(a, b)));
                        }
                        fam_worst = fam_worst.min(e.error as f64 / err.max(1e-300));
                        assert!(
                            err <= e.error as f64,
                            "{family:?} tol {tol:e} budget {budget}: estimate {:e} below the error {err:e} (converged {}): r {a:?} s {b:?}",
                            e.error,
                            e.converged
                        );
                    }
                }
            }
        }
        worst = worst.min(fam_worst);
        println!(
            "{:8} {n} pairs both ways: estimate / error min {fam_worst:.2}; error at most {in_kappa:.2} kappa F; evaluations per pair at 1e-2..1e-6 {:?}",
            format!("{family:?}"),
            evals.map(|e| e / (2 * n as u64))
        );
    }
    println!("estimate / error min {worst:.2}");
}
