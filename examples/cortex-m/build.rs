//! Host side of the firmware package.
//!
//! 1. Writes `memory.x` for the target (the QEMU machine's memory map) and
//!    links with cortex-m-rt's `link.x`.
//! 2. Generates the test-vector table `vectors.rs` in `OUT_DIR`: the
//!    published cases of `shared/reference/verification-cases.md` and a few
//!    hundred seeded random cases whose expected values come from the crate's
//!    `f64` oracle, `tests/common/oracle.rs`, included here (shared, not
//!    copied). Every case also records the host's own `f32` result
//!    (fingerprinted), so the target can count bit-identical results.

use std::fmt::Write as _;
use std::{env, fs, path::PathBuf};

#[path = "../../tests/common/oracle.rs"]
mod oracle;

#[path = "src/cases.rs"]
#[allow(dead_code)]
mod cases;

#[path = "../../tests/common/surface.rs"]
mod surface;

/// The exact disk's `f64` area quadrature (`tests/common/disk.rs`), which
/// names the oracle as `super::oracle`.
#[path = "../../tests/common/disk.rs"]
mod disk;

mod surfaces_vectors;

use cases::{CLIP_N, Op, evaluate, fingerprint};
use formfactor::{Error, Vec3};
use oracle::V3;

/// Seed of the random cases (SplitMix64).
const SEED: u64 = 0xC0A7_E3F4_2026_0004;

// Tolerances: the host tests' (`tests/verification.rs`,
// `tests/common/mod.rs`, `tests/point_to_point.rs`, `tests/point_to_disk.rs`).
/// Published cases: 2e-6 relative, or 1e-9 absolute below 1e-3.
const PUB_REL: f64 = 2e-6;
const PUB_ABS: f64 = 1e-9;
/// Well-conditioned polygon poses (`oracle::is_well_conditioned`: contour
/// mass at most 8 F, input sensitivity at most 64 F): 1e-5 relative, or
/// 1e-9 absolute below 1e-3.
const POLY_REL: f64 = 1e-5;
const POLY_ABS: f64 = 1e-9;
/// Ill-conditioned poses: `max(POLY_COND · ε₃₂ · (mass + sensitivity),
/// POLY_ILL_ABS)` absolute.
const POLY_COND: f64 = 64.0;
const POLY_ILL_ABS: f64 = 1e-8;
/// Kernel and disk against their own f64 formulas: 1e-6 relative plus the
/// conditioning of the two f32 cosines, `8 ε (1/cos θr + 1/cos θs)`.
const FORMULA_REL: f64 = 1e-6;

fn formula_rel(cr: f64, cs: f64) -> f64 {
    FORMULA_REL + 8.0 * f64::from(f32::EPSILON) * (1.0 / cr + 1.0 / cs)
}

fn main() {
    let out = PathBuf::from(env::var("OUT_DIR").expect("OUT_DIR"));
    let target = env::var("TARGET").unwrap_or_default();
    let memory = if target.starts_with("thumbv6m") {
        // BBC micro:bit (nRF51822): 256 KiB flash, 16 KiB RAM.
        "MEMORY\n{\n  FLASH : ORIGIN = 0x00000000, LENGTH = 256K\n  RAM : ORIGIN = 0x20000000, LENGTH = 16K\n}\n"
    } else {
        // MPS2 AN386: 4 MiB SSRAM at 0 (code), 4 MiB at 0x20000000 (data).
        "MEMORY\n{\n  FLASH : ORIGIN = 0x00000000, LENGTH = 4M\n  RAM : ORIGIN = 0x20000000, LENGTH = 4M\n}\n"
    };
    fs::write(out.join("memory.x"), memory).expect("write memory.x");
    println!("cargo:rustc-link-search={}", out.display());
    println!("cargo:rustc-link-arg-bins=-Tlink.x");
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-changed=src/cases.rs");
    println!("cargo:rerun-if-changed=../../tests/common/oracle.rs");
    println!("cargo:rerun-if-changed=../../tests/common/surface.rs");
    println!("cargo:rerun-if-changed=surfaces_vectors.rs");
    println!("cargo:rerun-if-changed=../../tests/common/disk.rs");

    let mut t = Table::default();
    published(&mut t);
    random(&mut t);
    many(&mut t);
    errors(&mut t);
    surfaces_vectors::cases(&mut t);
    exact_disks(&mut t);
    fs::write(out.join("vectors.rs"), t.finish()).expect("write vectors.rs");
}

// ---------------------------------------------------------------- table --

#[derive(Default)]
struct Table {
    body: String,
    count: usize,
}

/// The expectation of a case, as the generator knows it.
enum W {
    Value(f64, f64, f64),
    Bool(bool),
    Vertices(Vec<V3>, f64),
    Err(Error),
}

impl Table {
    fn push(&mut self, name: &str, op: Op, want: W) {
        let host = fingerprint(&evaluate(&op));
        // The contour mass of polygon cases (the sum of the magnitudes of
        // the contour terms), against which the `fast` module's error is
        // bounded.
        let mass = match op {
            Op::Polygon { p, n, verts } | Op::PolygonDisks { p, n, verts, .. } => {
                oracle::polygon_contour_mass(to64(p), to64(n), &poly64(verts))
            }
            Op::PolygonMany {
                ps,
                ns,
                verts,
                index,
            } => {
                let n = if ns.len() == 1 { ns[0] } else { ns[index] };
                oracle::polygon_contour_mass(to64(ps[index]), to64(n), &poly64(verts))
            }
            _ => 0.0,
        };
        let want = match want {
            W::Value(x, rel, abs) => format!(
                "Want::Value {{ x: {}, rel: {}, abs: {} }}",
                f64lit(x),
                f64lit(rel),
                f64lit(abs)
            ),
            W::Bool(b) => format!("Want::Bool({b})"),
            W::Vertices(v, tol) => {
                let mut s = String::from("Want::Vertices { v: &[");
                for p in v {
                    write!(s, "[{}, {}, {}], ", f64lit(p.x), f64lit(p.y), f64lit(p.z)).unwrap();
                }
                write!(s, "], tol: {} }}", f64lit(tol)).unwrap();
                s
            }
            W::Err(e) => format!("Want::Err(formfactor::Error::{e:?})"),
        };
        writeln!(
            self.body,
            "    Case {{ name: {name:?}, op: {}, want: {want}, host: {host:#010x}, mass: {} }},",
            op_text(&op),
            f64lit(mass)
        )
        .unwrap();
        self.count += 1;
    }

    fn finish(self) -> String {
        format!(
            "// Generated by build.rs from tests/common/oracle.rs; seed {SEED:#x}.\n\
             #[allow(clippy::all)]\n\
             pub static CASES: [Case; {}] = [\n{}];\n",
            self.count, self.body
        )
    }
}

fn f32lit(x: f32) -> String {
    format!("f32::from_bits({:#010x})", x.to_bits())
}

fn f64lit(x: f64) -> String {
    format!("f64::from_bits({:#018x})", x.to_bits())
}

fn vlit(v: Vec3) -> String {
    format!(
        "v({:#010x}, {:#010x}, {:#010x})",
        v.x.to_bits(),
        v.y.to_bits(),
        v.z.to_bits()
    )
}

fn slit(s: &[Vec3]) -> String {
    let items: Vec<String> = s.iter().map(|&v| vlit(v)).collect();
    format!("&[{}]", items.join(", "))
}

fn op_text(op: &Op) -> String {
    match *op {
        Op::Kernel { p, n, q, nq } => format!(
            "Op::Kernel {{ p: {}, n: {}, q: {}, nq: {} }}",
            vlit(p),
            vlit(n),
            vlit(q),
            vlit(nq)
        ),
        Op::Disk { p, n, c, nc, area } => format!(
            "Op::Disk {{ p: {}, n: {}, c: {}, nc: {}, area: {} }}",
            vlit(p),
            vlit(n),
            vlit(c),
            vlit(nc),
            f32lit(area)
        ),
        Op::DiskExact {
            p,
            n,
            c,
            nc,
            radius,
        } => format!(
            "Op::DiskExact {{ p: {}, n: {}, c: {}, nc: {}, radius: {} }}",
            vlit(p),
            vlit(n),
            vlit(c),
            vlit(nc),
            f32lit(radius)
        ),
        Op::DiskVisible {
            p,
            n,
            c,
            nc,
            area,
            vis,
        } => format!(
            "Op::DiskVisible {{ p: {}, n: {}, c: {}, nc: {}, area: {}, vis: {} }}",
            vlit(p),
            vlit(n),
            vlit(c),
            vlit(nc),
            f32lit(area),
            f32lit(vis)
        ),
        Op::Polygon { p, n, verts } => format!(
            "Op::Polygon {{ p: {}, n: {}, verts: {} }}",
            vlit(p),
            vlit(n),
            slit(verts)
        ),
        Op::PolygonMany {
            ps,
            ns,
            verts,
            index,
        } => format!(
            "Op::PolygonMany {{ ps: {}, ns: {}, verts: {}, index: {index} }}",
            slit(ps),
            slit(ns),
            slit(verts)
        ),
        Op::PolygonDisks {
            p,
            n,
            verts,
            sub,
            vis,
        } => format!(
            "Op::PolygonDisks {{ p: {}, n: {}, verts: {}, sub: {sub}, vis: {} }}",
            vlit(p),
            vlit(n),
            slit(verts),
            f32lit(vis)
        ),
        Op::Clip {
            verts,
            at,
            normal,
            small,
        } => format!(
            "Op::Clip {{ verts: {}, at: {}, normal: {}, small: {small} }}",
            slit(verts),
            vlit(at),
            vlit(normal)
        ),
        Op::Behind { a, b } => format!("Op::Behind {{ a: {}, b: {} }}", slit(a), slit(b)),
        Op::Culled { a, b } => format!("Op::Culled {{ a: {}, b: {} }}", slit(a), slit(b)),
        Op::WithVisibility { f, vis } => {
            format!(
                "Op::WithVisibility {{ f: {}, vis: {} }}",
                f32lit(f),
                f32lit(vis)
            )
        }
        Op::SolidAngle { f } => format!("Op::SolidAngle {{ f: {} }}", f32lit(f)),
        Op::PolygonToPolygon {
            r,
            s,
            relative,
            budget,
        } => format!(
            "Op::PolygonToPolygon {{ r: {}, s: {}, relative: {}, budget: {budget} }}",
            slit(r),
            slit(s),
            f32lit(relative)
        ),
        Op::MatrixRow { polygons, row } => {
            let items: Vec<String> = polygons.iter().map(|p| slit(p)).collect();
            format!(
                "Op::MatrixRow {{ polygons: &[{}], row: {row} }}",
                items.join(", ")
            )
        }
    }
}

fn leak(v: Vec<Vec3>) -> &'static [Vec3] {
    Box::leak(v.into_boxed_slice())
}

fn v(x: f32, y: f32, z: f32) -> Vec3 {
    Vec3::new(x, y, z)
}

fn to64(v: Vec3) -> V3 {
    V3::new(f64::from(v.x), f64::from(v.y), f64::from(v.z))
}

fn to32(v: V3) -> Vec3 {
    Vec3::new(v.x as f32, v.y as f32, v.z as f32)
}

fn poly64(p: &[Vec3]) -> Vec<V3> {
    p.iter().map(|&v| to64(v)).collect()
}

// ------------------------------------------------------ published cases --

fn published(t: &mut Table) {
    let o = Vec3::ZERO;
    let z = Vec3::Z;
    let pub_tol = |x: f64| W::Value(x, PUB_REL, if x < 1e-3 { PUB_ABS } else { 0.0 });
    let exact_zero = W::Value(0.0, 0.0, 0.0);

    t.push(
        "published: kernel facing, 1/pi",
        Op::Kernel {
            p: o,
            n: z,
            q: v(0.0, 0.0, 1.0),
            nq: -z,
        },
        pub_tol(core::f64::consts::FRAC_1_PI),
    );
    t.push(
        "published: kernel back to back, 0",
        Op::Kernel {
            p: o,
            n: z,
            q: v(0.0, 0.0, 1.0),
            nq: z,
        },
        W::Value(0.0, 0.0, 0.0),
    );
    for (r, h) in [(1.0_f32, 1.0_f32), (0.1, 1.0), (3.0, 1.0)] {
        let area = core::f32::consts::PI * r * r;
        t.push(
            "published: coaxial disk",
            Op::Disk {
                p: o,
                n: z,
                c: v(0.0, 0.0, h),
                nc: -z,
                area,
            },
            pub_tol(oracle::coaxial_disk(f64::from(r), f64::from(h))),
        );
    }
    // Off-axis disks: the approximation against its own formula (the
    // published approximation values 0.1666667 and 1.478721e-5).
    for (r, h, a) in [(1.0_f32, 1.0_f32, 1.0_f32), (0.1, 1.0, 5.0)] {
        let area = core::f32::consts::PI * r * r;
        let (c, nc) = (v(a, 0.0, h), -z);
        let want = oracle::disk_approx(to64(o), to64(z), to64(c), to64(nc), f64::from(area));
        t.push(
            "published: off-axis disk (approximation)",
            Op::Disk {
                p: o,
                n: z,
                c,
                nc,
                area,
            },
            W::Value(want, FORMULA_REL, 0.0),
        );
    }
    let rect =
        |a: f32, b: f32, c: f32| leak(vec![v(0.0, 0.0, c), v(0.0, b, c), v(a, b, c), v(a, 0.0, c)]);
    let square = |h: f32, side: f32| {
        let s = side / 2.0;
        leak(vec![v(-s, -s, h), v(-s, s, h), v(s, s, h), v(s, -s, h)])
    };
    let poly = |t: &mut Table, name: &str, verts: &'static [Vec3], want: W| {
        t.push(name, Op::Polygon { p: o, n: z, verts }, want);
    };
    poly(
        t,
        "published: corner rectangle 1x1x1",
        rect(1.0, 1.0, 1.0),
        pub_tol(0.1385316060),
    );
    poly(
        t,
        "published: corner rectangle 2x1x1",
        rect(2.0, 1.0, 1.0),
        pub_tol(0.1673750099),
    );
    poly(
        t,
        "published: corner rectangle 0.5x0.5x1",
        rect(0.5, 0.5, 1.0),
        pub_tol(0.0598641176),
    );
    poly(
        t,
        "published: centred unit square",
        square(1.0, 1.0),
        pub_tol(0.2394564705),
    );
    poly(
        t,
        "published: perpendicular rectangle",
        leak(vec![
            v(0.0, 1.0, 0.0),
            v(1.0, 1.0, 0.0),
            v(1.0, 1.0, 1.0),
            v(0.0, 1.0, 1.0),
        ]),
        pub_tol(0.0557341970),
    );
    poly(
        t,
        "published: square half below the tangent plane (clipped)",
        leak(vec![
            v(-0.5, 1.0, -0.5),
            v(0.5, 1.0, -0.5),
            v(0.5, 1.0, 0.5),
            v(-0.5, 1.0, 0.5),
        ]),
        pub_tol(0.0278553824),
    );
    poly(
        t,
        "published: square wholly below the tangent plane",
        leak(vec![
            v(-0.5, 1.0, -1.5),
            v(0.5, 1.0, -1.5),
            v(0.5, 1.0, -0.5),
            v(-0.5, 1.0, -0.5),
        ]),
        W::Value(0.0, 0.0, 0.0),
    );
    poly(
        t,
        "published: square behind, facing up",
        leak(vec![
            v(-0.5, -0.5, -1.0),
            v(0.5, -0.5, -1.0),
            v(0.5, 0.5, -1.0),
            v(-0.5, 0.5, -1.0),
        ]),
        W::Value(0.0, 0.0, 0.0),
    );
    poly(
        t,
        "published: tiny square",
        square(1.0, 1e-3),
        pub_tol(3.183097801e-7),
    );
    poly(
        t,
        "published: huge close square",
        square(1e-3, 1.0),
        pub_tol(0.9999967268),
    );
    let mut rev = square(1.0, 1.0).to_vec();
    rev.reverse();
    poly(t, "published: reversed square", leak(rev), exact_zero);

    // The disk sampling converges to the exact value: 1 % at 8 subdivisions
    // on the unit square at height 1 (as the host tests check).
    t.push(
        "disk sampling: unit square, 8 subdivisions",
        Op::PolygonDisks {
            p: o,
            n: z,
            verts: square(1.0, 1.0),
            sub: 8,
            vis: 1.0,
        },
        W::Value(0.2394564705, 1e-2, 0.0),
    );
    t.push(
        "disk sampling: unit square, half visible",
        Op::PolygonDisks {
            p: o,
            n: z,
            verts: square(1.0, 1.0),
            sub: 8,
            vis: 0.5,
        },
        W::Value(0.5 * 0.2394564705, 1e-2, 0.0),
    );
    t.push(
        "with_visibility of the unit square",
        Op::WithVisibility {
            f: 0.239_456_47,
            vis: 0.75,
        },
        W::Value(f64::from(0.239_456_47_f32) * 0.75, 1e-7, 0.0),
    );
    t.push(
        "projected solid angle of F = 1",
        Op::SolidAngle { f: 1.0 },
        W::Value(core::f64::consts::PI, 1e-7, 0.0),
    );
    // Culling: the published wholly-behind square against a floor patch.
    let floor = leak(vec![
        v(-1.0, -1.0, 0.0),
        v(1.0, -1.0, 0.0),
        v(1.0, 1.0, 0.0),
        v(-1.0, 1.0, 0.0),
    ]);
    let below = leak(vec![
        v(-0.5, 1.0, -1.5),
        v(0.5, 1.0, -1.5),
        v(0.5, 1.0, -0.5),
        v(-0.5, 1.0, -0.5),
    ]);
    t.push(
        "square wholly below a floor patch is behind it",
        Op::Behind { a: below, b: floor },
        W::Bool(true),
    );
    t.push(
        "floor patch is not behind the square above it",
        Op::Behind {
            a: floor,
            b: square(1.0, 1.0),
        },
        W::Bool(false),
    );
    t.push(
        "floor patch and square below: culled",
        Op::Culled { a: floor, b: below },
        W::Bool(true),
    );
    t.push(
        "floor patch and panel above: not culled",
        Op::Culled {
            a: floor,
            b: square(1.0, 1.0),
        },
        W::Bool(false),
    );
    // Clip of the straddling square.
    let straddle = leak(vec![
        v(-0.5, 1.0, -0.5),
        v(0.5, 1.0, -0.5),
        v(0.5, 1.0, 0.5),
        v(-0.5, 1.0, 0.5),
    ]);
    let kept = oracle::clip(&poly64(straddle), V3::default(), V3::new(0.0, 0.0, 1.0));
    t.push(
        "clip of the straddling square",
        Op::Clip {
            verts: straddle,
            at: o,
            normal: z,
            small: false,
        },
        W::Vertices(kept, 1e-6),
    );
}

// ------------------------------------------------------- random cases --

struct Rng(u64);

impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    fn direction(&mut self) -> V3 {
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
    fn point(&mut self, r: f64) -> V3 {
        V3::new(self.range(-r, r), self.range(-r, r), self.range(-r, r))
    }
}

/// Two unit vectors completing `m` to a right-handed frame.
fn frame(m: V3) -> (V3, V3) {
    let a = if m.x.abs() < 0.9 {
        V3::new(1.0, 0.0, 0.0)
    } else {
        V3::new(0.0, 1.0, 0.0)
    };
    let u = a.cross(m).unit();
    (u, m.cross(u))
}

/// A convex `k`-gon around `centre` in the plane with normal `m`,
/// counter-clockwise about `m` (its front faces along `m`), rounded to f32.
fn convex(rng: &mut Rng, centre: V3, m: V3, size: f64, k: usize) -> Vec<Vec3> {
    let (u, w) = frame(m);
    let (a, b) = (size * rng.range(0.5, 1.0), size * rng.range(0.5, 1.0));
    let phase = rng.range(0.0, core::f64::consts::TAU);
    (0..k)
        .map(|i| {
            let t = phase + core::f64::consts::TAU * (i as f64 + rng.range(-0.3, 0.3)) / k as f64;
            to32(centre.add(u.scale(a * t.cos())).add(w.scale(b * t.sin())))
        })
        .collect()
}

/// A receiver and a source polygon facing it (or, with probability
/// `p_back`, facing away) at distance 0.5-3: generic poses, a good share of
/// which straddle the receiver's tangent plane.
fn pose(rng: &mut Rng, p_back: f64, k: usize) -> (Vec3, Vec3, Vec<Vec3>) {
    let p = rng.point(1.0);
    let n = rng.direction();
    let dir = rng.direction();
    let dist = rng.range(0.5, 3.0);
    let towards = dir.scale(-1.0);
    let mut m = towards.add(rng.direction().scale(0.6)).unit();
    if m.dot(towards) < 0.2 {
        m = towards;
    }
    if rng.unit() < p_back {
        m = m.scale(-1.0);
    }
    let size = rng.range(0.2, 2.0).min(0.9 * dist);
    let poly = convex(rng, p.add(dir.scale(dist)), m, size, k);
    (to32(p), to32(n), poly)
}

fn random(t: &mut Table) {
    let mut rng = Rng(SEED);

    // Polygons: 120 quads, 150 others (3-7 vertices), 30 back-facing.
    let (mut straddling, mut kept) = (0, 0);
    while kept < 300 {
        let k = if kept < 120 {
            4
        } else {
            3 + (rng.next_u64() % 5) as usize
        };
        let back = if kept >= 270 { 1.0 } else { 0.0 };
        let (p, n, poly) = pose(&mut rng, back, k);
        let (p64, n64, q64) = (to64(p), to64(n), poly64(&poly));
        let heights: Vec<f64> = q64.iter().map(|v| n64.unit().dot(v.sub(p64))).collect();
        // Keep clear of vertices on the tangent plane, where the f32 and
        // f64 clips may decide differently.
        if heights.iter().any(|h| h.abs() < 1e-4) {
            continue;
        }
        let crosses = heights.iter().any(|&h| h < 0.0) && heights.iter().any(|&h| h > 0.0);
        straddling += usize::from(crosses);
        let want = oracle::polygon_contour(p64, n64, &q64);
        let mass = oracle::polygon_contour_mass(p64, n64, &q64);
        let ill = !oracle::is_well_conditioned(p64, n64, &q64, want, mass);
        let name = match (back > 0.0, ill, crosses, k) {
            (true, _, _, _) => "random back-facing polygon",
            (false, true, _, _) => "random ill-conditioned polygon",
            (false, false, true, 4) => "random clipped quad",
            (false, false, false, 4) => "random quad",
            (false, false, true, _) => "random clipped polygon",
            (false, false, false, _) => "random polygon",
        };
        let want = if back > 0.0 {
            W::Value(0.0, 0.0, 0.0)
        } else if ill {
            let floor = oracle::polygon_sensitivity(p64, n64, &q64);
            let bound = (POLY_COND * f64::from(f32::EPSILON) * (mass + floor)).max(POLY_ILL_ABS);
            W::Value(want, 0.0, bound)
        } else {
            W::Value(want, POLY_REL, if want < 1e-3 { POLY_ABS } else { 0.0 })
        };
        t.push(
            name,
            Op::Polygon {
                p,
                n,
                verts: leak(poly),
            },
            want,
        );
        kept += 1;
    }
    assert!(straddling > 40, "too few straddling poses: {straddling}");

    // Kernels and disks: random points and normals, away from grazing.
    let mut kernels = 0;
    while kernels < 60 {
        let (p, q) = (to32(rng.point(2.0)), to32(rng.point(2.0)));
        let (n, nq) = (to32(rng.direction()), to32(rng.direction()));
        let d = to64(q).sub(to64(p));
        if d.norm() < 0.05 {
            continue;
        }
        let cr = to64(n).unit().dot(d.unit());
        let cs = -to64(nq).unit().dot(d.unit());
        if cr.abs() < 1e-3 || cs.abs() < 1e-3 {
            continue;
        }
        let want = oracle::kernel(to64(p), to64(n), to64(q), to64(nq));
        t.push(
            "random kernel",
            Op::Kernel { p, n, q, nq },
            W::Value(want, formula_rel(cr, cs), 0.0),
        );
        kernels += 1;
    }
    let mut disks = 0;
    while disks < 60 {
        let (p, c) = (to32(rng.point(2.0)), to32(rng.point(2.0)));
        let (n, nc) = (to32(rng.direction()), to32(rng.direction()));
        let d = to64(c).sub(to64(p));
        if d.norm() < 0.05 {
            continue;
        }
        let cr = to64(n).unit().dot(d.unit());
        let cs = -to64(nc).unit().dot(d.unit());
        if cr.abs() < 1e-3 || cs.abs() < 1e-3 {
            continue;
        }
        let area = (10f64.powf(rng.range(-4.0, 0.6))) as f32;
        let want = oracle::disk_approx(to64(p), to64(n), to64(c), to64(nc), f64::from(area));
        if disks % 4 == 3 {
            let vis = 0.25_f32;
            t.push(
                "random disk, visible quarter",
                Op::DiskVisible {
                    p,
                    n,
                    c,
                    nc,
                    area,
                    vis,
                },
                W::Value(want * f64::from(vis), formula_rel(cr, cs), 0.0),
            );
        } else {
            t.push(
                "random disk",
                Op::Disk { p, n, c, nc, area },
                W::Value(want, formula_rel(cr, cs), 0.0),
            );
        }
        disks += 1;
    }

    // Clips: random polygons against random planes through a random point.
    let mut clips = 0;
    while clips < 30 {
        let k = 3 + (rng.next_u64() % 5) as usize;
        let (centre, m) = (rng.point(2.0), rng.direction());
        let poly = convex(&mut rng, centre, m, 1.0, k);
        let at = to32(rng.point(0.5));
        let normal = to32(rng.direction());
        let (a64, n64) = (to64(at), to64(normal).unit());
        let q64 = poly64(&poly);
        if q64.iter().any(|v| n64.dot(v.sub(a64)).abs() < 1e-4) {
            continue;
        }
        let want = oracle::clip(&q64, a64, n64);
        if want.len() > CLIP_N {
            continue;
        }
        t.push(
            "random clip",
            Op::Clip {
                verts: leak(poly),
                at,
                normal,
                small: false,
            },
            W::Vertices(want, 1e-5),
        );
        clips += 1;
    }

    // Culling: random pairs, away from the boundary.
    let mut culls = 0;
    while culls < 30 {
        let (ca, ma, cb, mb) = (
            rng.point(2.0),
            rng.direction(),
            rng.point(2.0),
            rng.direction(),
        );
        let a = convex(&mut rng, ca, ma, 1.0, 4);
        let b = convex(&mut rng, cb, mb, 1.0, 3);
        let (a64, b64) = (poly64(&a), poly64(&b));
        let behind = |x: &[V3], r: &[V3]| -> Option<bool> {
            let nrm = oracle::area2(r).unit();
            let hs: Vec<f64> = x.iter().map(|v| nrm.dot(v.sub(r[0]))).collect();
            if hs.iter().any(|h| h.abs() < 1e-4) {
                return None;
            }
            Some(hs.iter().all(|&h| h <= 0.0))
        };
        let (Some(ab), Some(ba)) = (behind(&a64, &b64), behind(&b64, &a64)) else {
            continue;
        };
        let (a, b) = (leak(a), leak(b));
        if culls % 2 == 0 {
            t.push(
                "random wholly-behind test",
                Op::Behind { a, b },
                W::Bool(ab),
            );
        } else {
            t.push("random pair cull", Op::Culled { a, b }, W::Bool(ab || ba));
        }
        culls += 1;
    }
}

// -------------------------------------------------------- error cases --

/// `point_to_polygon_many`: a 3 × 3 map under a unit square with one
/// shared normal, a row of 10 random receivers with their own normals
/// (some clipped), each receiver one case against the oracle, and its two
/// kinds of error.
fn many(t: &mut Table) {
    let sq: &'static [Vec3] = leak(vec![
        v(-0.5, -0.5, 1.0),
        v(-0.5, 0.5, 1.0),
        v(0.5, 0.5, 1.0),
        v(0.5, -0.5, 1.0),
    ]);
    let expect = |p: Vec3, n: Vec3, verts: &[Vec3]| {
        let (p64, n64, q64) = (to64(p), to64(n), poly64(verts));
        let want = oracle::polygon_contour(p64, n64, &q64);
        let mass = oracle::polygon_contour_mass(p64, n64, &q64);
        if oracle::is_well_conditioned(p64, n64, &q64, want, mass) {
            W::Value(want, POLY_REL, if want < 1e-3 { POLY_ABS } else { 0.0 })
        } else {
            let floor = oracle::polygon_sensitivity(p64, n64, &q64);
            W::Value(
                want,
                0.0,
                (POLY_COND * f64::from(f32::EPSILON) * (mass + floor)).max(POLY_ILL_ABS),
            )
        }
    };
    let grid: Vec<Vec3> = (0..9)
        .map(|i| v(0.6 * (i % 3) as f32 - 0.6, 0.6 * (i / 3) as f32 - 0.6, 0.0))
        .collect();
    let grid = leak(grid);
    let up = leak(vec![Vec3::Z]);
    for index in 0..grid.len() {
        t.push(
            "batch map under a square",
            Op::PolygonMany {
                ps: grid,
                ns: up,
                verts: sq,
                index,
            },
            expect(grid[index], Vec3::Z, sq),
        );
    }
    let mut rng = Rng(SEED ^ 0x6d61_6e79);
    let (centre, _, poly) = pose(&mut rng, 0.0, 5);
    let poly = leak(poly);
    let (mut ps, mut ns) = (Vec::new(), Vec::new());
    while ps.len() < 10 {
        let p = to32(to64(centre).add(rng.point(0.3)));
        let n = to32(rng.direction());
        let heights: Vec<f64> = poly64(poly)
            .iter()
            .map(|q| to64(n).unit().dot(q.sub(to64(p))))
            .collect();
        if heights.iter().any(|h| h.abs() < 1e-4) {
            continue;
        }
        ps.push(p);
        ns.push(n);
    }
    let (ps, ns) = (leak(ps), leak(ns));
    for index in 0..ps.len() {
        t.push(
            "batch row",
            Op::PolygonMany {
                ps,
                ns,
                verts: poly,
                index,
            },
            expect(ps[index], ns[index], poly),
        );
    }
    t.push(
        "error: batch lengths",
        Op::PolygonMany {
            ps,
            ns: leak(ns[..2].to_vec()),
            verts: poly,
            index: 0,
        },
        W::Err(Error::LengthMismatch),
    );
    let mut bad = ps.to_vec();
    bad[3].x = f32::NAN;
    t.push(
        "error: NaN receiver in a batch",
        Op::PolygonMany {
            ps: leak(bad),
            ns,
            verts: poly,
            index: 0,
        },
        W::Err(Error::NonFinite),
    );
}

fn errors(t: &mut Table) {
    let o = Vec3::ZERO;
    let z = Vec3::Z;
    let nan = f32::NAN;
    let sq: &'static [Vec3] = leak(vec![
        v(-0.5, -0.5, 1.0),
        v(-0.5, 0.5, 1.0),
        v(0.5, 0.5, 1.0),
        v(0.5, -0.5, 1.0),
    ]);
    let e = |t: &mut Table, name: &str, op: Op, err: Error| t.push(name, op, W::Err(err));
    e(
        t,
        "error: NaN receiver",
        Op::Polygon {
            p: v(nan, 0.0, 0.0),
            n: z,
            verts: sq,
        },
        Error::NonFinite,
    );
    e(
        t,
        "error: infinite vertex",
        Op::Polygon {
            p: o,
            n: z,
            verts: leak(vec![
                v(f32::INFINITY, 0.0, 1.0),
                v(0.0, 1.0, 1.0),
                v(1.0, 1.0, 1.0),
            ]),
        },
        Error::NonFinite,
    );
    e(
        t,
        "error: zero receiver normal",
        Op::Polygon {
            p: o,
            n: o,
            verts: sq,
        },
        Error::ZeroNormal,
    );
    e(
        t,
        "error: two vertices",
        Op::Polygon {
            p: o,
            n: z,
            verts: leak(vec![v(0.0, 0.0, 1.0), v(1.0, 0.0, 1.0)]),
        },
        Error::TooFewVertices,
    );
    e(
        t,
        "error: collinear vertices",
        Op::Polygon {
            p: o,
            n: z,
            verts: leak(vec![v(0.0, 0.0, 1.0), v(1.0, 0.0, 1.0), v(2.0, 0.0, 1.0)]),
        },
        Error::ZeroArea,
    );
    e(
        t,
        "error: non-planar quad",
        Op::Polygon {
            p: o,
            n: z,
            verts: leak(vec![
                v(-0.5, -0.5, 1.0),
                v(-0.5, 0.5, 1.2),
                v(0.5, 0.5, 1.0),
                v(0.5, -0.5, 1.2),
            ]),
        },
        Error::NonPlanar,
    );
    e(
        t,
        "error: kernel at coincident points",
        Op::Kernel {
            p: o,
            n: z,
            q: o,
            nq: -z,
        },
        Error::CoincidentPoints,
    );
    e(
        t,
        "error: kernel NaN normal",
        Op::Kernel {
            p: o,
            n: v(nan, 0.0, 1.0),
            q: z,
            nq: -z,
        },
        Error::NonFinite,
    );
    e(
        t,
        "error: kernel overflow",
        Op::Kernel {
            p: o,
            n: z,
            q: v(0.0, 0.0, 1e-25),
            nq: -z,
        },
        Error::Overflow,
    );
    e(
        t,
        "error: disk negative area",
        Op::Disk {
            p: o,
            n: z,
            c: z,
            nc: -z,
            area: -1.0,
        },
        Error::NegativeArea,
    );
    e(
        t,
        "error: disk zero normal",
        Op::Disk {
            p: o,
            n: z,
            c: z,
            nc: o,
            area: 1.0,
        },
        Error::ZeroNormal,
    );
    e(
        t,
        "error: disk infinite area",
        Op::Disk {
            p: o,
            n: z,
            c: z,
            nc: -z,
            area: f32::INFINITY,
        },
        Error::NonFinite,
    );
    e(
        t,
        "error: visibility 1.5",
        Op::DiskVisible {
            p: o,
            n: z,
            c: z,
            nc: -z,
            area: 1.0,
            vis: 1.5,
        },
        Error::InvalidVisibility,
    );
    e(
        t,
        "error: visibility NaN",
        Op::PolygonDisks {
            p: o,
            n: z,
            verts: sq,
            sub: 2,
            vis: nan,
        },
        Error::InvalidVisibility,
    );
    e(
        t,
        "error: zero subdivisions",
        Op::PolygonDisks {
            p: o,
            n: z,
            verts: sq,
            sub: 0,
            vis: 1.0,
        },
        Error::ZeroSubdivisions,
    );
    e(
        t,
        "error: form factor out of range",
        Op::WithVisibility { f: 1.5, vis: 0.5 },
        Error::OutOfRange,
    );
    e(
        t,
        "error: NaN visible fraction",
        Op::WithVisibility { f: 0.5, vis: nan },
        Error::InvalidVisibility,
    );
    let hexagon = leak(
        (0..6u8)
            .map(|i| {
                let a = f64::from(i) * core::f64::consts::FRAC_PI_3;
                v(a.cos() as f32, a.sin() as f32, 0.0)
            })
            .collect(),
    );
    e(
        t,
        "error: clip output over capacity",
        Op::Clip {
            verts: hexagon,
            at: o,
            normal: v(1.0, 0.1, 0.0),
            small: true,
        },
        Error::CapacityExceeded,
    );
    e(
        t,
        "error: clip zero plane normal",
        Op::Clip {
            verts: sq,
            at: o,
            normal: o,
            small: false,
        },
        Error::ZeroNormal,
    );
    e(
        t,
        "error: cull reference with zero area",
        Op::Behind {
            a: sq,
            b: leak(vec![o, o, o]),
        },
        Error::ZeroArea,
    );
    e(
        t,
        "error: cull NaN polygon",
        Op::Culled {
            a: leak(vec![v(nan, 0.0, 0.0), o, z]),
            b: sq,
        },
        Error::NonFinite,
    );
    // Dark is not an error: zero area disk.
    t.push(
        "zero-area disk is 0",
        Op::Disk {
            p: o,
            n: z,
            c: z,
            nc: -z,
            area: 0.0,
        },
        W::Value(0.0, 0.0, 0.0),
    );
    // The capacity-4 clip of a triangle fits.
    let tri = leak(vec![v(0.0, 0.0, -1.0), v(1.0, 0.0, 1.0), v(0.0, 1.0, 1.0)]);
    let kept = oracle::clip(&poly64(tri), V3::default(), V3::new(0.0, 0.0, 1.0));
    t.push(
        "clip of a triangle into capacity 4",
        Op::Clip {
            verts: tri,
            at: o,
            normal: z,
            small: true,
        },
        W::Vertices(kept, 1e-6),
    );
}

// ----------------------------------------------------------- exact disk --

/// `point_to_disk_exact`: Howell's coaxial disk, wholly-in-front and
/// straddling random poses against the `f64` area quadrature of the clipped
/// disk (`tests/common/disk.rs`, 1e-9 relative; the vectors allow 4 ulp
/// plus 1e-8 relative), dark poses (exactly 0) and the errors.
fn exact_disks(t: &mut Table) {
    let (o, z) = (v(0.0, 0.0, 0.0), v(0.0, 0.0, 1.0));
    for (r, h) in [(1.0_f32, 1.0_f32), (0.1, 1.0), (3.0, 1.0)] {
        t.push(
            "exact disk: coaxial (Howell)",
            Op::DiskExact {
                p: o,
                n: z,
                c: v(0.0, 0.0, h),
                nc: -z,
                radius: r,
            },
            W::Value(
                oracle::coaxial_disk(f64::from(r), f64::from(h)),
                PUB_REL,
                0.0,
            ),
        );
    }
    let mut rng = Rng(SEED ^ 0xD15C);
    let mut made = [0; 3];
    while made.iter().sum::<usize>() < 48 {
        let p = V3::new(
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
        );
        let n = rng.direction();
        let m = rng.direction();
        let radius = 10f64.powf(rng.range(-3.0, 0.5));
        let dist = radius * 10f64.powf(rng.range(-1.0, 2.0));
        let c = p.add(rng.direction().scale(dist));
        let d = c.sub(p);
        let s = n.cross(m).norm();
        let delta = -d.dot(m);
        let zc = n.dot(d);
        let kind = if delta > 0.05 * dist && zc > radius * s * 1.01 {
            0
        } else if delta > 0.05 * dist && zc.abs() < radius * s * 0.99 && s > 0.05 {
            1
        } else if delta < -0.01 * dist || zc < -radius * s - 0.01 * dist {
            2
        } else {
            continue;
        };
        if made[kind] >= 16 {
            continue;
        }
        made[kind] += 1;
        let (p3, n3, c3, m3) = (to32(p), to32(n), to32(c), to32(m));
        let r3 = radius as f32;
        let (p, n, c, m) = (to64(p3), to64(n3), to64(c3), to64(m3));
        let want = if kind == 2 {
            0.0
        } else {
            disk::disk_quadrature_tol(p, n, c, m, f64::from(r3), 1e-9)
        };
        let ulp = f64::from(f32::EPSILON) * want;
        t.push(
            [
                "exact disk: in front",
                "exact disk: straddling",
                "exact disk: dark",
            ][kind],
            Op::DiskExact {
                p: p3,
                n: n3,
                c: c3,
                nc: m3,
                radius: r3,
            },
            W::Value(want, 1e-8, 4.0 * ulp),
        );
    }
    let op = |n: Vec3, c: Vec3, nc: Vec3, radius: f32| Op::DiskExact {
        p: o,
        n,
        c,
        nc,
        radius,
    };
    t.push(
        "exact disk: radius 0",
        op(z, z, -z, 0.0),
        W::Value(0.0, 0.0, 0.0),
    );
    for (name, case, err) in [
        (
            "error: exact disk NaN centre",
            op(z, v(f32::NAN, 0.0, 1.0), -z, 1.0),
            Error::NonFinite,
        ),
        (
            "error: exact disk infinite radius",
            op(z, z, -z, f32::INFINITY),
            Error::NonFinite,
        ),
        (
            "error: exact disk negative radius",
            op(z, z, -z, -1.0),
            Error::NegativeRadius,
        ),
        (
            "error: exact disk zero receiver normal",
            op(o, z, -z, 1.0),
            Error::ZeroNormal,
        ),
        (
            "error: exact disk zero disk normal",
            op(z, z, o, 1.0),
            Error::ZeroNormal,
        ),
    ] {
        t.push(name, case, W::Err(err));
    }
}
