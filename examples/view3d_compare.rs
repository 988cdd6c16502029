//! Side-by-side figures for `docs/matrices.md`: closed enclosures split
//! into patches, their view-factor matrices from this crate at two
//! tolerances, and (when given) the same matrices from another program.
//!
//! ```text
//! cargo run --release --example view3d_compare -- write DIR
//!     writes DIR/<case>.vs3 for every case (View3D's input format)
//! cargo run --release --example view3d_compare -- compare DIR
//!     reads DIR/<case>.vf (binary matrix) and DIR/<case>.seconds (its
//!     compute time) where present, computes the crate's matrices, prints
//!     the table
//! cargo run --release --example view3d_compare -- crate
//!     the crate's columns only
//! ```
//!
//! `examples/view3d_compare.sh VIEW3D_SOURCE_DIR` runs the whole
//! comparison. Face error: the patch factors summed back to face-to-face
//! factors, `F(A → B) = Σ_{i∈A} A_i Σ_{j∈B} F_ij / A_A`, against Howell
//! C-11 (parallel rectangles) and C-14 (perpendicular rectangles sharing
//! an edge) in `f64`; the largest absolute difference over the face pairs.

use std::collections::HashMap;
use std::fmt::Write as _;

use formfactor::{Tolerance, Vec3, view_factor_rows};

/// A box `[0, a] × [0, b] × [0, c]` whose faces are split into patches of
/// side `a / na`, `b / nb`, `c / nc` along the three axes.
struct Case {
    name: &'static str,
    dims: [f64; 3],
    div: [usize; 3],
}

const CASES: [Case; 5] = [
    Case {
        name: "cube4",
        dims: [1.0, 1.0, 1.0],
        div: [4, 4, 4],
    },
    Case {
        name: "cube8",
        dims: [1.0, 1.0, 1.0],
        div: [8, 8, 8],
    },
    Case {
        name: "cube12",
        dims: [1.0, 1.0, 1.0],
        div: [12, 12, 12],
    },
    Case {
        name: "box123_4",
        dims: [1.0, 2.0, 3.0],
        div: [4, 8, 12],
    },
    Case {
        name: "box123_6",
        dims: [1.0, 2.0, 3.0],
        div: [6, 12, 18],
    },
];

/// A face: origin, the two side vectors (`u × v` inward), the divisions
/// along each.
type Face = ([f64; 3], [f64; 3], [f64; 3], usize, usize);

/// The patches of a case, with the face each belongs to. Face order:
/// floor, ceiling, y = 0, y = b, x = 0, x = a; every patch
/// counter-clockwise seen from inside.
fn patches(case: &Case) -> (Vec<[Vec3; 4]>, Vec<usize>) {
    let [a, b, c] = case.dims;
    let [na, nb, nc] = case.div;
    let x = |t: f64| [t, 0.0, 0.0];
    let y = |t: f64| [0.0, t, 0.0];
    let z = |t: f64| [0.0, 0.0, t];
    // (origin, u, v, divisions along u, along v): u × v points inside.
    let faces: [Face; 6] = [
        ([0.0, 0.0, 0.0], x(a), y(b), na, nb),
        ([0.0, 0.0, c], y(b), x(a), nb, na),
        ([0.0, 0.0, 0.0], z(c), x(a), nc, na),
        ([0.0, b, 0.0], x(a), z(c), na, nc),
        ([0.0, 0.0, 0.0], y(b), z(c), nb, nc),
        ([a, 0.0, 0.0], z(c), y(b), nc, nb),
    ];
    let mut out = Vec::new();
    let mut face = Vec::new();
    for (f, &(o, u, v, nu, nv)) in faces.iter().enumerate() {
        let p = |i: usize, j: usize| {
            let (s, t) = (i as f64 / nu as f64, j as f64 / nv as f64);
            Vec3::new(
                (o[0] + s * u[0] + t * v[0]) as f32,
                (o[1] + s * u[1] + t * v[1]) as f32,
                (o[2] + s * u[2] + t * v[2]) as f32,
            )
        };
        for i in 0..nu {
            for j in 0..nv {
                out.push([p(i, j), p(i + 1, j), p(i + 1, j + 1), p(i, j + 1)]);
                face.push(f);
            }
        }
    }
    (out, face)
}

/// Howell C-11: parallel directly opposed `x × y` rectangles `h` apart.
fn c11(x: f64, y: f64, h: f64) -> f64 {
    let (x, y) = (x / h, y / h);
    let (xx, yy) = (1.0 + x * x, 1.0 + y * y);
    2.0 / (std::f64::consts::PI * x * y)
        * ((xx * yy / (1.0 + x * x + y * y)).sqrt().ln()
            + x * yy.sqrt() * (x / yy.sqrt()).atan()
            + y * xx.sqrt() * (y / xx.sqrt()).atan()
            - x * x.atan()
            - y * y.atan())
}

/// Howell C-14: from a `w × l` rectangle to a perpendicular `h × l` one
/// sharing its side `l`.
fn c14(w: f64, h: f64, l: f64) -> f64 {
    let (hh, ww) = (h / l, w / l);
    let a = hh * hh + ww * ww;
    let t1 = ww * (1.0 / ww).atan() + hh * (1.0 / hh).atan() - a.sqrt() * (1.0 / a.sqrt()).atan();
    let g1 = (1.0 + ww * ww) * (1.0 + hh * hh) / (1.0 + a);
    let g2 = ww * ww * (1.0 + a) / ((1.0 + ww * ww) * a);
    let g3 = hh * hh * (1.0 + a) / ((1.0 + hh * hh) * a);
    let t2 = 0.25 * (g1.ln() + ww * ww * g2.ln() + hh * hh * g3.ln());
    (t1 + t2) / (std::f64::consts::PI * ww)
}

/// The exact face-to-face factors of the box.
fn faces_exact(dims: [f64; 3]) -> [[f64; 6]; 6] {
    // Face f is perpendicular to axis[f]; its side lengths are the other two.
    let axis = [2, 2, 1, 1, 0, 0];
    let mut f = [[0.0; 6]; 6];
    for i in 0..6 {
        for j in 0..6 {
            if i == j {
                continue;
            }
            let (ai, aj) = (axis[i], axis[j]);
            if ai == aj {
                let others: Vec<f64> = (0..3).filter(|&k| k != ai).map(|k| dims[k]).collect();
                f[i][j] = c11(others[0], others[1], dims[ai]);
            } else {
                let third = 3 - ai - aj;
                f[i][j] = c14(dims[aj], dims[ai], dims[third]);
            }
        }
    }
    f
}

/// Area of a planar quad (f64).
fn area(p: &[Vec3; 4]) -> f64 {
    let v: Vec<[f64; 3]> = p
        .iter()
        .map(|q| [q.x as f64, q.y as f64, q.z as f64])
        .collect();
    let mut s = [0.0; 3];
    for k in 0..4 {
        let (a, b) = (v[k], v[(k + 1) % 4]);
        s[0] += a[1] * b[2] - a[2] * b[1];
        s[1] += a[2] * b[0] - a[0] * b[2];
        s[2] += a[0] * b[1] - a[1] * b[0];
    }
    0.5 * (s[0] * s[0] + s[1] * s[1] + s[2] * s[2]).sqrt()
}

/// Face error and max |row sum − 1| of a patch matrix.
fn quality(case: &Case, p: &[[Vec3; 4]], face: &[usize], m: &[f32]) -> (f64, f64) {
    let n = p.len();
    let areas: Vec<f64> = p.iter().map(area).collect();
    let mut af = [[0.0_f64; 6]; 6];
    let mut fa = [0.0_f64; 6];
    let mut row = 0.0_f64;
    for i in 0..n {
        fa[face[i]] += areas[i];
        let mut s = 0.0;
        for j in 0..n {
            let f = m[i * n + j] as f64;
            s += f;
            af[face[i]][face[j]] += areas[i] * f;
        }
        row = row.max((s - 1.0).abs());
    }
    let exact = faces_exact(case.dims);
    let mut worst = 0.0_f64;
    for a in 0..6 {
        for b in 0..6 {
            if a != b {
                worst = worst.max((af[a][b] / fa[a] - exact[a][b]).abs());
            }
        }
    }
    (worst, row)
}

fn write_vs3(case: &Case, dir: &str) {
    let (p, _) = patches(case);
    let mut index: HashMap<[u32; 3], usize> = HashMap::new();
    let mut verts = String::new();
    let mut srfs = String::new();
    for (k, q) in p.iter().enumerate() {
        let mut ids = [0; 4];
        for (id, v) in ids.iter_mut().zip(q) {
            let key = [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()];
            let next = index.len() + 1;
            *id = *index.entry(key).or_insert_with(|| {
                writeln!(verts, "V {next} {:.9} {:.9} {:.9}", v.x, v.y, v.z).unwrap();
                next
            });
        }
        writeln!(
            srfs,
            "S {} {} {} {} {} 0 0 0.9 p{}",
            k + 1,
            ids[0],
            ids[1],
            ids[2],
            ids[3],
            k + 1
        )
        .unwrap();
    }
    let text = format!(
        "T {}\nC encl=0 list=0 eps=1.0e-4 out=1\nF 3\n{verts}{srfs}End of data\n",
        case.name
    );
    std::fs::write(format!("{dir}/{}.vs3", case.name), text).unwrap();
}

/// Reads the other program's binary matrix: a 32-byte header, the areas,
/// the rows, the emittances (all `f32`).
fn read_vf(path: &str, n: usize) -> Option<Vec<f32>> {
    let bytes = std::fs::read(path).ok()?;
    let f: Vec<f32> = bytes
        .get(32..)?
        .chunks_exact(4)
        .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
        .collect();
    (f.len() >= n + n * n).then(|| f[n..n + n * n].to_vec())
}

/// The calling thread's CPU time in seconds (Linux `clock_gettime` with
/// `CLOCK_THREAD_CPUTIME_ID`), the clock the other program's own figure
/// uses (`clock()`, process CPU time, single-threaded).
fn cpu_seconds() -> f64 {
    #[repr(C)]
    struct Timespec {
        sec: i64,
        nsec: i64,
    }
    unsafe extern "C" {
        fn clock_gettime(clock: i32, ts: *mut Timespec) -> i32;
    }
    let mut ts = Timespec { sec: 0, nsec: 0 };
    // SAFETY: a valid pointer to a timespec; clock 3 is the thread's CPU
    // clock on Linux.
    let rc = unsafe { clock_gettime(3, &mut ts) };
    assert_eq!(rc, 0, "clock_gettime failed");
    ts.sec as f64 + ts.nsec as f64 * 1e-9
}

/// The crate's matrix at `tol`, the best CPU time of `reps` runs
/// (seconds), and the kernel and point-to-polygon evaluations.
fn ours(p: &[[Vec3; 4]], tol: &Tolerance, reps: usize) -> (Vec<f32>, f64, (u64, u64)) {
    let n = p.len();
    let mut m = vec![0.0_f32; n * n];
    let mut best = f64::INFINITY;
    let mut cost = (0, 0);
    for _ in 0..reps {
        let t = cpu_seconds();
        let s = view_factor_rows(p, 0..n, &mut m, tol, |_, _| 1.0).unwrap();
        best = best.min(cpu_seconds() - t);
        cost = (s.kernel_evaluations, s.evaluations);
    }
    (m, best, cost)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let mode = args.get(1).map(String::as_str).unwrap_or("");
    let dir = args.get(2).cloned().unwrap_or_else(|| ".".into());
    let only: Option<&str> = args.get(3).map(String::as_str);
    match mode {
        "write" => {
            for case in &CASES {
                write_vs3(case, &dir);
            }
            println!("wrote {} cases to {dir}", CASES.len());
            return;
        }
        "compare" | "crate" => {}
        _ => {
            println!("usage: view3d_compare write DIR | compare DIR [case] | crate . [case]");
            return;
        }
    }
    let loose = Tolerance {
        relative: 1e-4,
        ..Tolerance::DEFAULT
    };
    println!(
        "| enclosure | patches | View3D eps 1e-4: time, face error, max abs(row sum - 1) | formfactor 1e-4: time (x View3D), face error, row | formfactor default: time (x View3D), face error, row |"
    );
    println!("|---|---|---|---|---|");
    for case in CASES.iter().filter(|c| only.is_none_or(|o| o == c.name)) {
        let (p, face) = patches(case);
        let n = p.len();
        let reps: usize = std::env::var("REPS")
            .ok()
            .and_then(|r| r.parse().ok())
            .unwrap_or(if n > 500 { 3 } else { 5 });
        let other = if mode == "compare" {
            let secs: Option<f64> = std::fs::read_to_string(format!("{dir}/{}.seconds", case.name))
                .ok()
                .and_then(|s| s.trim().parse().ok());
            read_vf(&format!("{dir}/{}.vf", case.name), n).zip(secs)
        } else {
            None
        };
        let (m1, t1, c1) = ours(&p, &loose, reps);
        let (m2, t2, c2) = ours(&p, &Tolerance::DEFAULT, reps);
        eprintln!(
            "{}: kernel / point_to_polygon evaluations at 1e-4 {c1:?}, default {c2:?}",
            case.name
        );
        let (e1, r1) = quality(case, &p, &face, &m1);
        let (e2, r2) = quality(case, &p, &face, &m2);
        let (v3, ratio) = match &other {
            Some((m, secs)) => {
                let (e, r) = quality(case, &p, &face, m);
                (
                    format!("{:.2} ms, {e:.1e}, {r:.1e}", secs * 1e3),
                    Some(*secs),
                )
            }
            None => ("-".into(), None),
        };
        let x = |t: f64| ratio.map_or(String::new(), |s| format!(" ({:.2}x)", t / s));
        println!(
            "| {} | {n} | {v3} | {:.2} ms{}, {e1:.1e}, {r1:.1e} | {:.2} ms{}, {e2:.1e}, {r2:.1e} |",
            case.name,
            t1 * 1e3,
            x(t1),
            t2 * 1e3,
            x(t2),
        );
    }
}
