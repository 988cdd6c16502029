//! Test helpers shared by the integration tests: conversions between the
//! crate's `Vec3` and the oracle's `V3`, a seeded generator, comparison
//! with stated tolerances, and random poses.
#![allow(dead_code)]

pub mod disk;
pub mod oracle;
pub mod surface;

use formfactor::Vec3;
pub use oracle::V3;

/// `Vec3` → `V3`, exactly.
pub fn v64(v: Vec3) -> V3 {
    V3::new(v.x as f64, v.y as f64, v.z as f64)
}

/// A polygon to `f64`, exactly.
pub fn poly64(p: &[Vec3]) -> Vec<V3> {
    p.iter().map(|&v| v64(v)).collect()
}

/// `V3` → `Vec3`, rounded to nearest.
pub fn v32(v: V3) -> Vec3 {
    Vec3::new(v.x as f32, v.y as f32, v.z as f32)
}

/// A small seeded generator (SplitMix64): deterministic, printable seeds.
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    /// A uniformly distributed unit vector.
    pub fn direction(&mut self) -> V3 {
        loop {
            let v = V3::new(
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
            );
            let n = v.norm();
            if n > 0.1 && n <= 1.0 {
                return v.scale(1.0 / n);
            }
        }
    }
}

/// Two unit vectors completing `n` to an orthonormal right-handed frame.
pub fn frame(n: V3) -> (V3, V3) {
    let a = if n.x.abs() < 0.9 {
        V3::new(1.0, 0.0, 0.0)
    } else {
        V3::new(0.0, 1.0, 0.0)
    };
    let u = a.cross(n).unit();
    let v = n.cross(u);
    (u, v)
}

/// A random convex polygon of `k` vertices: points on an ellipse in a plane
/// through `centre` with normal `m`, ordered counter-clockwise about `m`
/// (so its front faces along `m`).
pub fn convex_polygon(rng: &mut Rng, centre: V3, m: V3, size: f64, k: usize) -> Vec<V3> {
    let (u, v) = frame(m);
    let (a, b) = (size * rng.range(0.5, 1.0), size * rng.range(0.5, 1.0));
    let mut angles: Vec<f64> = (0..k)
        .map(|_| rng.range(0.0, 2.0 * core::f64::consts::PI))
        .collect();
    angles.sort_by(|x, y| x.partial_cmp(y).unwrap());
    // Keep vertices apart so the polygon is not degenerate.
    for (i, a) in angles.iter_mut().enumerate() {
        *a = 0.7 * *a + 0.3 * (2.0 * core::f64::consts::PI * i as f64 / k as f64);
    }
    angles.sort_by(|x, y| x.partial_cmp(y).unwrap());
    angles
        .iter()
        .map(|t| centre.add(u.scale(a * t.cos())).add(v.scale(b * t.sin())))
        .collect()
}

/// A generic pose: a receiver at the origin with a random normal, and a
/// convex polygon of 3–8 vertices at distance 0.5–3, size 0.2–2, facing the
/// receiver (its front towards the receiver) or, with probability
/// `p_back`, facing away. Polygons in such poses straddle the tangent plane
/// about a third of the time.
pub struct Pose {
    pub p: V3,
    pub n: V3,
    pub poly: Vec<V3>,
}

pub fn generic_pose(rng: &mut Rng, p_back: f64) -> Pose {
    let n = rng.direction();
    let dir = rng.direction();
    let dist = rng.range(0.5, 3.0);
    let centre = dir.scale(dist);
    // Source normal: towards the receiver, tilted.
    let towards = dir.scale(-1.0);
    let mut m = towards.add(rng.direction().scale(0.6)).unit();
    if m.dot(towards) < 0.2 {
        m = towards;
    }
    if rng.unit() < p_back {
        m = m.scale(-1.0);
    }
    let k = 3 + (rng.next_u64() % 6) as usize;
    let size = rng.range(0.2, 2.0).min(0.9 * dist);
    let poly = convex_polygon(rng, centre, m, size, k);
    Pose {
        p: V3::default(),
        n,
        poly,
    }
}

/// The pose rounded to `f32` for the crate, and the same rounded
/// coordinates back in `f64` for the oracle, so both see identical inputs.
pub fn to_f32(pose: &Pose) -> (Vec3, Vec3, Vec<Vec3>) {
    (
        v32(pose.p),
        v32(pose.n),
        pose.poly.iter().map(|&v| v32(v)).collect(),
    )
}

/// Asserts `got` (f32) against `want` (f64): not NaN, and within `rel`
/// relative or `abs` absolute. Prints the context on failure.
#[track_caller]
pub fn assert_close(got: f32, want: f64, rel: f64, abs: f64, ctx: &dyn core::fmt::Debug) {
    assert!(!got.is_nan(), "NaN for {ctx:?} (want {want:e})");
    let diff = (got as f64 - want).abs();
    let ok = diff <= abs || diff <= rel * want.abs();
    assert!(
        ok,
        "got {got:e}, want {want:e}, |diff| {diff:e} (rel {:e}) > rel {rel:e} / abs {abs:e} for {ctx:?}",
        diff / want.abs()
    );
}

/// The unit in the last place of `x` rounded to `f32` (the spacing of the
/// f32 values at `x`; the smallest subnormal for 0).
pub fn ulp32(x: f64) -> f64 {
    let f = (x.abs() as f32).max(f32::MIN_POSITIVE);
    let e = ((f.to_bits() >> 23) & 0xff) as i32 - 127;
    2f64.powi(e - 23)
}

/// A unit vector at angle `acos(c)` from `axis` (a random azimuth).
pub fn at_cosine(rng: &mut Rng, axis: V3, c: f64) -> V3 {
    let (u, v) = frame(axis.unit());
    let phi = rng.range(0.0, 2.0 * core::f64::consts::PI);
    let s = (1.0 - c * c).sqrt();
    axis.unit()
        .scale(c)
        .add(u.scale(s * phi.cos()))
        .add(v.scale(s * phi.sin()))
}

/// The crate's tolerance for the polygon form factor against the oracle on
/// well-conditioned poses: 1e-5 relative, with an absolute floor of 1e-9
/// for values below 1e-3 (the published-case contract).
pub const POLY_REL: f64 = 1e-5;
pub const POLY_ABS: f64 = 1e-9;

/// Poses that are not well-conditioned (`oracle::is_well_conditioned`: the
/// contour sum cancels, or rounding the inputs alone moves `F` by more than
/// `64 ε F`: slivers above the tangent plane, sources seen nearly edge-on)
/// are ill-conditioned; there no f32 formulation can promise a relative
/// bound. The bound for them:
/// `max(POLY_COND · ε₃₂ · (mass + sensitivity), POLY_ILL_ABS)`, where
/// `sensitivity` is the floor set by rounding the inputs
/// (`oracle::polygon_sensitivity`). The absolute part covers slivers just
/// above the tangent plane, where the current formulation's terms cancel
/// by up to 1e8 (a vertex 1e-3 above the plane at distance 3: F = 8e-13,
/// error 4e-10); issue 5 takes these to the floor.
pub const POLY_COND: f64 = 64.0;
pub const POLY_ILL_ABS: f64 = 1e-8;

/// The tolerance of `point_to_polygon` against the oracle for one pose
/// (receiver at `p`), and the oracle's value.
pub fn polygon_tolerance(p: V3, n: V3, q: &[V3]) -> (f64, f64) {
    let want = oracle::polygon_contour(p, n, q);
    let mass = oracle::polygon_contour_mass(p, n, q);
    if oracle::is_well_conditioned(p, n, q, want, mass) {
        (
            want,
            POLY_REL * want + if want < 1e-3 { POLY_ABS } else { 0.0 },
        )
    } else {
        let floor = oracle::polygon_sensitivity(p, n, q);
        (
            want,
            (POLY_COND * f32::EPSILON as f64 * (mass + floor)).max(POLY_ILL_ABS),
        )
    }
}

/// Which regime a checked pose fell in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Regime {
    WellConditioned,
    IllConditioned,
}

/// Asserts the crate's `point_to_polygon` against the contour oracle on the
/// same (f32) inputs: within `POLY_REL` relative (or `POLY_ABS`) when the
/// pose is well-conditioned, within `POLY_COND · ε · mass` otherwise.
#[track_caller]
pub fn check_polygon(p: Vec3, n: Vec3, poly: &[Vec3]) -> (Regime, f64) {
    let got = formfactor::point_to_polygon(p, n, poly).expect("valid polygon");
    let (p64, n64, q) = (v64(p), v64(n), poly64(poly));
    let want = oracle::polygon_contour(p64, n64, &q);
    let mass = oracle::polygon_contour_mass(p64, n64, &q);
    assert!(
        (0.0..=1.0).contains(&got),
        "out of range: {got} for {p:?} {n:?} {poly:?}"
    );
    if oracle::is_well_conditioned(p64, n64, &q, want, mass) {
        assert_close(got, want, POLY_REL, POLY_ABS, &(p, n, poly));
        (Regime::WellConditioned, (got as f64 - want).abs() / want)
    } else {
        let (_, bound) = polygon_tolerance(p64, n64, &q);
        assert_close(
            got,
            want,
            0.0,
            bound,
            &(p, n, poly, "ill-conditioned", mass),
        );
        (Regime::IllConditioned, (got as f64 - want).abs())
    }
}
