//! The test-vector types and their evaluation, shared by the firmware (the
//! `vectors` binary) and the host (`build.rs` includes this file to record
//! the host's own result of every case, so the target can count the cases
//! it computes bit for bit the same).
//!
//! `no_std`, no allocation, no formatting: it runs on the target as is.

use formfactor::{Error, Vec3};

/// Capacity of the clip output in the clip cases.
pub const CLIP_N: usize = 12;

/// The most receivers of a batch case.
pub const MANY_N: usize = 12;

/// One call of a public function, with its inputs.
#[derive(Clone, Copy)]
pub enum Op {
    /// `point_to_point(p, n, q, nq)`.
    Kernel { p: Vec3, n: Vec3, q: Vec3, nq: Vec3 },
    /// `point_to_disk(p, n, c, nc, area)`.
    Disk {
        p: Vec3,
        n: Vec3,
        c: Vec3,
        nc: Vec3,
        area: f32,
    },
    /// `point_to_disk_exact(p, n, c, nc, radius)`.
    DiskExact {
        p: Vec3,
        n: Vec3,
        c: Vec3,
        nc: Vec3,
        radius: f32,
    },
    /// `point_to_disk_visible(p, n, c, nc, area, |_, _| vis)`.
    DiskVisible {
        p: Vec3,
        n: Vec3,
        c: Vec3,
        nc: Vec3,
        area: f32,
        vis: f32,
    },
    /// `point_to_polygon(p, n, verts)`.
    Polygon {
        p: Vec3,
        n: Vec3,
        verts: &'static [Vec3],
    },
    /// `point_to_polygon_many(ps, ns, verts, out)`, its result `out[index]`
    /// (at most [`MANY_N`] receivers).
    PolygonMany {
        ps: &'static [Vec3],
        ns: &'static [Vec3],
        verts: &'static [Vec3],
        index: usize,
    },
    /// `point_to_polygon_disks(p, n, verts, sub, |_, _| vis)`, or with
    /// `Unoccluded` when `vis` is 1.
    PolygonDisks {
        p: Vec3,
        n: Vec3,
        verts: &'static [Vec3],
        sub: u16,
        vis: f32,
    },
    /// `clip_polygon::<CLIP_N>(verts, at, normal)`, or with capacity 4 when
    /// `small` (to reach the capacity error).
    Clip {
        verts: &'static [Vec3],
        at: Vec3,
        normal: Vec3,
        small: bool,
    },
    /// `is_wholly_behind(a, b)`.
    Behind {
        a: &'static [Vec3],
        b: &'static [Vec3],
    },
    /// `pair_is_culled(a, b)`.
    Culled {
        a: &'static [Vec3],
        b: &'static [Vec3],
    },
    /// `with_visibility(f, vis)`.
    WithVisibility { f: f32, vis: f32 },
    /// `projected_solid_angle(f)`.
    SolidAngle { f: f32 },
    /// `polygon_to_polygon_with(r, s, &Tolerance::new(relative, budget))`,
    /// its value.
    PolygonToPolygon {
        r: &'static [Vec3],
        s: &'static [Vec3],
        relative: f32,
        budget: u32,
    },
    /// `view_factor_rows(polygons, row..row + 1, ..)` at the default
    /// tolerance into an `N × N` buffer (`N ≤ MATRIX_N`), the row's sum.
    MatrixRow {
        polygons: &'static [&'static [Vec3]],
        row: usize,
    },
}

/// The largest polygon count of the matrix cases.
pub const MATRIX_N: usize = 6;

impl Op {
    /// The public function the case calls.
    pub const fn function(&self) -> Function {
        match self {
            Op::Kernel { .. } => Function::PointToPoint,
            Op::Disk { .. } => Function::PointToDisk,
            Op::DiskExact { .. } => Function::PointToDiskExact,
            Op::DiskVisible { .. } => Function::PointToDiskVisible,
            Op::Polygon { .. } => Function::PointToPolygon,
            Op::PolygonMany { .. } => Function::PointToPolygonMany,
            Op::PolygonDisks { .. } => Function::PointToPolygonDisks,
            Op::Clip { .. } => Function::ClipPolygon,
            Op::Behind { .. } => Function::IsWhollyBehind,
            Op::Culled { .. } => Function::PairIsCulled,
            Op::WithVisibility { .. } => Function::WithVisibility,
            Op::SolidAngle { .. } => Function::ProjectedSolidAngle,
            Op::PolygonToPolygon { .. } => Function::PolygonToPolygon,
            Op::MatrixRow { .. } => Function::ViewFactorRows,
        }
    }
}

/// The public functions, for per-function reports.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Function {
    PointToPoint,
    PointToDisk,
    PointToDiskVisible,
    PointToPolygon,
    PointToPolygonMany,
    PointToPolygonDisks,
    ClipPolygon,
    IsWhollyBehind,
    PairIsCulled,
    WithVisibility,
    ProjectedSolidAngle,
    PolygonToPolygon,
    ViewFactorRows,
    PointToDiskExact,
}

impl Function {
    /// Every public function, in report order.
    pub const ALL: [Function; 14] = [
        Function::PointToPoint,
        Function::PointToDisk,
        Function::PointToDiskVisible,
        Function::PointToPolygon,
        Function::PointToPolygonMany,
        Function::PointToPolygonDisks,
        Function::ClipPolygon,
        Function::IsWhollyBehind,
        Function::PairIsCulled,
        Function::WithVisibility,
        Function::ProjectedSolidAngle,
        Function::PolygonToPolygon,
        Function::ViewFactorRows,
        Function::PointToDiskExact,
    ];

    /// The function's name in the crate.
    pub const fn name(self) -> &'static str {
        match self {
            Function::PointToPoint => "point_to_point",
            Function::PointToDisk => "point_to_disk",
            Function::PointToDiskVisible => "point_to_disk_visible",
            Function::PointToPolygon => "point_to_polygon",
            Function::PointToPolygonMany => "point_to_polygon_many",
            Function::PointToPolygonDisks => "point_to_polygon_disks",
            Function::ClipPolygon => "clip_polygon",
            Function::IsWhollyBehind => "is_wholly_behind",
            Function::PairIsCulled => "pair_is_culled",
            Function::WithVisibility => "with_visibility",
            Function::ProjectedSolidAngle => "projected_solid_angle",
            Function::PolygonToPolygon => "polygon_to_polygon",
            Function::ViewFactorRows => "view_factor_rows",
            Function::PointToDiskExact => "point_to_disk_exact",
        }
    }

    /// Position in [`Function::ALL`].
    pub fn index(self) -> usize {
        Function::ALL.iter().position(|&f| f == self).unwrap_or(0)
    }
}

/// What a call returned.
#[derive(Clone, Copy)]
pub enum Outcome {
    /// A number.
    Value(f32),
    /// A yes/no answer.
    Bool(bool),
    /// A clipped polygon: its first `len` vertices.
    Clipped { len: usize, v: [Vec3; CLIP_N] },
    /// An error.
    Err(Error),
}

/// Evaluates one case with the crate's default (libm) functions.
///
/// Inlined into its caller, with each public function called from its own
/// never-inlined wrapper: the stack a wrapper uses is what a caller of that
/// function needs, and the firmware measures it from the caller's frame.
#[inline(always)]
pub fn evaluate(op: &Op) -> Outcome {
    match *op {
        Op::Kernel { p, n, q, nq } => call::kernel(p, n, q, nq),
        Op::Disk { p, n, c, nc, area } => call::disk(p, n, c, nc, area),
        Op::DiskExact {
            p,
            n,
            c,
            nc,
            radius,
        } => call::disk_exact(p, n, c, nc, radius),
        Op::DiskVisible {
            p,
            n,
            c,
            nc,
            area,
            vis,
        } => call::disk_visible(p, n, c, nc, area, vis),
        Op::Polygon { p, n, verts } => call::polygon(p, n, verts),
        Op::PolygonMany {
            ps,
            ns,
            verts,
            index,
        } => call::polygon_many(ps, ns, verts, index),
        Op::PolygonDisks {
            p,
            n,
            verts,
            sub,
            vis,
        } => call::polygon_disks(p, n, verts, sub, vis),
        Op::Clip {
            verts,
            at,
            normal,
            small,
        } => {
            let mut v = [Vec3::ZERO; CLIP_N];
            match call::clip(verts, at, normal, small, &mut v) {
                Ok(len) => Outcome::Clipped { len, v },
                Err(e) => Outcome::Err(e),
            }
        }
        Op::Behind { a, b } => call::behind(a, b),
        Op::Culled { a, b } => call::culled(a, b),
        Op::WithVisibility { f, vis } => call::visibility(f, vis),
        Op::SolidAngle { f } => call::solid_angle(f),
        Op::PolygonToPolygon {
            r,
            s,
            relative,
            budget,
        } => call::polygon_pair(r, s, relative, budget),
        Op::MatrixRow { polygons, row } => call::matrix_row(polygons, row),
    }
}

/// One never-inlined wrapper per public function.
pub mod call {
    use super::{CLIP_N, MANY_N, MATRIX_N, Outcome, copy};
    use formfactor::{
        Error, Tolerance, Unoccluded, Vec3, clip_polygon, is_wholly_behind, pair_is_culled,
        point_to_disk, point_to_disk_exact, point_to_disk_visible, point_to_point,
        point_to_polygon, point_to_polygon_disks, point_to_polygon_many, polygon_to_polygon_with,
        projected_solid_angle, view_factor_rows, with_visibility,
    };

    fn value<E: Into<Error>>(r: Result<f32, E>) -> Outcome {
        match r {
            Ok(x) => Outcome::Value(x),
            Err(e) => Outcome::Err(e.into()),
        }
    }

    fn boolean<E: Into<Error>>(r: Result<bool, E>) -> Outcome {
        match r {
            Ok(x) => Outcome::Bool(x),
            Err(e) => Outcome::Err(e.into()),
        }
    }

    #[inline(never)]
    pub fn kernel(p: Vec3, n: Vec3, q: Vec3, nq: Vec3) -> Outcome {
        value(point_to_point(p, n, q, nq))
    }

    #[inline(never)]
    pub fn disk(p: Vec3, n: Vec3, c: Vec3, nc: Vec3, area: f32) -> Outcome {
        value(point_to_disk(p, n, c, nc, area))
    }

    #[inline(never)]
    pub fn disk_exact(p: Vec3, n: Vec3, c: Vec3, nc: Vec3, radius: f32) -> Outcome {
        value(point_to_disk_exact(p, n, c, nc, radius))
    }

    #[inline(never)]
    pub fn disk_visible(p: Vec3, n: Vec3, c: Vec3, nc: Vec3, area: f32, vis: f32) -> Outcome {
        value(point_to_disk_visible(
            p,
            n,
            c,
            nc,
            area,
            &mut |_: Vec3, _: Vec3| vis,
        ))
    }

    #[inline(never)]
    pub fn polygon(p: Vec3, n: Vec3, verts: &[Vec3]) -> Outcome {
        value(point_to_polygon(p, n, verts))
    }

    /// The batch into a buffer of [`MANY_N`], one of its results returned.
    #[inline(never)]
    pub fn polygon_many(ps: &[Vec3], ns: &[Vec3], verts: &[Vec3], index: usize) -> Outcome {
        let mut buf = [0.0_f32; MANY_N];
        let Some(out) = buf.get_mut(..ps.len()) else {
            return Outcome::Err(Error::CapacityExceeded);
        };
        match point_to_polygon_many(ps, ns, verts, out) {
            Ok(()) => Outcome::Value(out.get(index).copied().unwrap_or(f32::NAN)),
            Err(e) => Outcome::Err(e.error),
        }
    }

    #[inline(never)]
    pub fn polygon_disks(p: Vec3, n: Vec3, verts: &[Vec3], sub: u16, vis: f32) -> Outcome {
        if vis == 1.0 {
            value(point_to_polygon_disks(p, n, verts, sub, &mut Unoccluded))
        } else {
            value(point_to_polygon_disks(
                p,
                n,
                verts,
                sub,
                &mut |_: Vec3, _: Vec3| vis,
            ))
        }
    }

    /// The clip, its output copied to the caller's buffer: the wrapper's
    /// frame holds only what `clip_polygon` itself returns.
    #[inline(never)]
    pub fn clip(
        verts: &[Vec3],
        at: Vec3,
        normal: Vec3,
        small: bool,
        to: &mut [Vec3; CLIP_N],
    ) -> Result<usize, Error> {
        if small {
            clip_polygon::<4>(verts, at, normal).map(|out| copy(to, &out))
        } else {
            clip_polygon::<CLIP_N>(verts, at, normal).map(|out| copy(to, &out))
        }
    }

    #[inline(never)]
    pub fn behind(a: &[Vec3], b: &[Vec3]) -> Outcome {
        boolean(is_wholly_behind(a, b))
    }

    #[inline(never)]
    pub fn culled(a: &[Vec3], b: &[Vec3]) -> Outcome {
        boolean(pair_is_culled(a, b))
    }

    #[inline(never)]
    pub fn visibility(f: f32, vis: f32) -> Outcome {
        value(with_visibility(f, vis))
    }

    #[inline(never)]
    pub fn solid_angle(f: f32) -> Outcome {
        Outcome::Value(projected_solid_angle(f))
    }

    #[inline(never)]
    pub fn polygon_pair(r: &[Vec3], s: &[Vec3], relative: f32, budget: u32) -> Outcome {
        value(polygon_to_polygon_with(r, s, &Tolerance::new(relative, budget)).map(|e| e.value))
    }

    /// One row of a matrix in a stack buffer, summed.
    #[inline(never)]
    pub fn matrix_row(polygons: &[&[Vec3]], row: usize) -> Outcome {
        let mut m = [0.0_f32; MATRIX_N * MATRIX_N];
        let n = polygons.len();
        let Some(buf) = m.get_mut(..n.saturating_mul(n)) else {
            return Outcome::Err(Error::MatrixSize);
        };
        let rows = row..row.saturating_add(1);
        match view_factor_rows(polygons, rows, buf, &Tolerance::DEFAULT, |_, _| 1.0) {
            Ok(_) => Outcome::Value(buf.iter().skip(row.saturating_mul(n)).take(n).sum()),
            Err(e) => Outcome::Err(e.error),
        }
    }
}

fn copy(to: &mut [Vec3; CLIP_N], from: &[Vec3]) -> usize {
    for (t, f) in to.iter_mut().zip(from) {
        *t = *f;
    }
    from.len().min(CLIP_N)
}

/// A small stable number for an error variant.
pub fn error_code(e: Error) -> u32 {
    match e {
        Error::NonFinite => 1,
        Error::ZeroNormal => 2,
        Error::CoincidentPoints => 3,
        Error::NegativeArea => 4,
        Error::TooFewVertices => 5,
        Error::ZeroArea => 6,
        Error::NonPlanar => 7,
        Error::CapacityExceeded => 8,
        Error::InvalidVisibility => 9,
        Error::OutOfRange => 10,
        Error::ZeroSubdivisions => 11,
        Error::Overflow => 12,
        Error::InvalidTolerance => 13,
        Error::MatrixSize => 14,
        Error::RowRange => 15,
        Error::LengthMismatch => 16,
        Error::NegativeRadius => 17,
        _ => 99,
    }
}

/// A 32-bit fingerprint of an outcome's exact bits (FNV-1a), equal on two
/// machines exactly when they computed the same bits.
pub fn fingerprint(o: &Outcome) -> u32 {
    let mut h: u32 = 0x811c_9dc5;
    let mut eat = |w: u32| {
        for b in w.to_le_bytes() {
            h ^= u32::from(b);
            h = h.wrapping_mul(0x0100_0193);
        }
    };
    match o {
        Outcome::Value(x) => {
            eat(1);
            eat(x.to_bits());
        }
        Outcome::Bool(b) => {
            eat(2);
            eat(u32::from(*b));
        }
        Outcome::Clipped { len, v } => {
            eat(3);
            eat(*len as u32);
            for p in v.iter().take(*len) {
                eat(p.x.to_bits());
                eat(p.y.to_bits());
                eat(p.z.to_bits());
            }
        }
        Outcome::Err(e) => {
            eat(4);
            eat(error_code(*e));
        }
    }
    h
}

/// What a case must return.
#[derive(Clone, Copy)]
pub enum Want {
    /// A number within `rel` relative or `abs` absolute of `x` (an exact
    /// zero when `x` is 0 and `abs` is 0).
    Value { x: f64, rel: f64, abs: f64 },
    /// Exactly this answer.
    Bool(bool),
    /// These vertices, each coordinate within `tol`.
    Vertices { v: &'static [[f64; 3]], tol: f64 },
    /// This error.
    Err(Error),
}

/// One test vector.
pub struct Case {
    /// What it is, for the report.
    pub name: &'static str,
    /// The call.
    pub op: Op,
    /// The expected result (published value or the host `f64` oracle).
    pub want: Want,
    /// [`fingerprint`] of the host's `f32` result.
    pub host: u32,
    /// For polygon cases, the oracle's contour mass (the sum of the
    /// magnitudes of the contour terms); 0 otherwise.
    pub mass: f64,
}

/// How a result compares with its expectation: `Some(error)` where `error`
/// is the relative error (or the absolute one, when the expectation is
/// below the absolute floor), `None` on a mismatch.
pub fn check(got: &Outcome, want: &Want) -> Option<f64> {
    match (got, want) {
        (Outcome::Value(g), Want::Value { x, rel, abs }) => {
            // No NaN or infinity ever leaves the crate.
            if !g.is_finite() {
                return None;
            }
            let diff = (f64::from(*g) - x).abs();
            if diff <= *abs || diff <= rel * x.abs() {
                Some(if x.abs() > 0.0 { diff / x.abs() } else { diff })
            } else {
                None
            }
        }
        (Outcome::Bool(g), Want::Bool(w)) if g == w => Some(0.0),
        (Outcome::Clipped { len, v }, Want::Vertices { v: w, tol }) => {
            if *len != w.len() {
                return None;
            }
            let mut worst = 0.0_f64;
            for (g, w) in v.iter().zip(w.iter()) {
                for (a, b) in [(g.x, w[0]), (g.y, w[1]), (g.z, w[2])] {
                    let d = (f64::from(a) - b).abs();
                    if d.is_nan() || d > *tol {
                        return None;
                    }
                    worst = worst.max(d);
                }
            }
            Some(worst)
        }
        (Outcome::Err(g), Want::Err(w)) if g == w => Some(0.0),
        _ => None,
    }
}
