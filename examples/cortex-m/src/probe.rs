//! The body of the size and no-panic probes (`src/bin/probe.rs`,
//! `src/bin/empty.rs`): every public function of the crate called on inputs
//! the compiler cannot see (volatile loads of statics), every result kept
//! (volatile stores), nothing formatted.

use formfactor::{
    Tolerance, Unoccluded, Vec3, clip_polygon, is_wholly_behind, pair_is_culled, point_to_disk,
    point_to_disk_exact, point_to_disk_visible, point_to_point, point_to_polygon,
    point_to_polygon_disks, point_to_polygon_occluded, polygon_normal, polygon_normal_in, polygon_to_polygon_with,
    projected_solid_angle, view_factor_rows, with_visibility,
};

use crate::volatile::{input, polygon, sink, sink_bool, sink_result, sink_vec3};

/// What [`exercise`] can call, by name (`vec3` is the methods and
/// operators of `Vec3`, `fast::` the `fast` module, present with the `fast`
/// feature). The last, `self_test_panic`, is no function of the crate: it
/// indexes out of bounds, so its build must fail to link, which shows that
/// the no-panic check works.
///
/// A new public function gets a name here and an `if on("name")` block in
/// [`exercise`]; `.ci/cortex-m.sh` measures the rows of its budget table
/// whose names appear in this list.
pub const FUNCTIONS: &[&str] = &[
    "point_to_point",
    "point_to_disk",
    "point_to_disk_visible",
    "point_to_polygon",
    "point_to_polygon_disks",
    "clip_polygon",
    "is_wholly_behind",
    "pair_is_culled",
    "with_visibility",
    "projected_solid_angle",
    "vec3",
    "fast::point_to_point",
    "fast::point_to_disk",
    "fast::point_to_polygon",
    "fast::point_to_polygon_disks",
    "self_test_panic",
    "polygon_to_polygon",
    "view_factor_rows",
    "point_to_disk_exact",
    "point_to_polygon_occluded",
    "polygon_normal",
    "polygon_normal_in",
];

/// The functions the probe calls: `FORMFACTOR_PROBE_ONLY`, a
/// comma-separated list of names of [`FUNCTIONS`], or unset for all of
/// them (the `fast::` ones with the `fast` feature only, never
/// `self_test_panic`).
pub const ONLY: Option<&str> = option_env!("FORMFACTOR_PROBE_ONLY");

// An unknown name stops the build.
const _: () = check(ONLY);

const fn check(only: Option<&str>) {
    let Some(only) = only else { return };
    let b = only.as_bytes();
    let mut start = 0;
    while start <= b.len() {
        let mut end = start;
        while end < b.len() && b[end] != b',' {
            end += 1;
        }
        let mut i = 0;
        let mut found = false;
        while i < FUNCTIONS.len() {
            if eq_range(FUNCTIONS[i].as_bytes(), b, start, end) {
                found = true;
            }
            i += 1;
        }
        if !found {
            panic!("FORMFACTOR_PROBE_ONLY names no function of probe::FUNCTIONS");
        }
        start = end + 1;
    }
}

/// Whether the probe calls `name` (evaluated at compile time).
pub const fn on(name: &str) -> bool {
    let Some(only) = ONLY else {
        let n = name.as_bytes();
        if eq_range(b"self_test_panic", n, 0, n.len()) {
            return false;
        }
        return cfg!(feature = "fast") || !(n.len() > 6 && starts_fast(n));
    };
    let b = only.as_bytes();
    let mut start = 0;
    while start <= b.len() {
        let mut end = start;
        while end < b.len() && b[end] != b',' {
            end += 1;
        }
        if eq_range(name.as_bytes(), b, start, end) {
            return true;
        }
        start = end + 1;
    }
    false
}

const fn starts_fast(n: &[u8]) -> bool {
    n[0] == b'f' && n[1] == b'a' && n[2] == b's' && n[3] == b't' && n[4] == b':' && n[5] == b':'
}

/// `a == b[start..end]`.
const fn eq_range(a: &[u8], b: &[u8], start: usize, end: usize) -> bool {
    if a.len() != end - start {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[start + i] {
            return false;
        }
        i += 1;
    }
    true
}

static P: Vec3 = Vec3::new(0.1, -0.2, 0.0);
static N: Vec3 = Vec3::new(0.0, 0.1, 1.0);
static Q: Vec3 = Vec3::new(0.3, 0.2, 1.5);
static NQ: Vec3 = Vec3::new(0.0, -0.2, -1.0);
static AREA: f32 = 0.25;
static VIS: f32 = 0.75;
static F: f32 = 0.2;
static SUB: u16 = 3;
static LEN: usize = 4;
static POLY: [Vec3; 8] = [
    Vec3::new(-0.5, -0.5, 1.0),
    Vec3::new(-0.5, 0.5, 1.0),
    Vec3::new(0.5, 0.5, 1.0),
    Vec3::new(0.5, -0.5, 1.0),
    Vec3::ZERO,
    Vec3::ZERO,
    Vec3::ZERO,
    Vec3::ZERO,
];
/// An occluder (a plate between the receiver and `POLY`), passed up to
/// eight times: `OCCLUDERS` of them.
static OCC: [Vec3; 8] = [
    Vec3::new(-0.1, -0.1, 0.5),
    Vec3::new(0.1, -0.1, 0.5),
    Vec3::new(0.1, 0.1, 0.5),
    Vec3::new(-0.1, 0.1, 0.5),
    Vec3::ZERO,
    Vec3::ZERO,
    Vec3::ZERO,
    Vec3::ZERO,
];
static OCCLUDERS: usize = 8;
static OTHER: [Vec3; 8] = [
    Vec3::new(-1.0, -1.0, 0.0),
    Vec3::new(1.0, -1.0, 0.0),
    Vec3::new(1.0, 1.0, 0.0),
    Vec3::new(-1.0, 1.0, 0.0),
    Vec3::ZERO,
    Vec3::ZERO,
    Vec3::ZERO,
    Vec3::ZERO,
];

/// Reads the inputs and calls the functions that [`on`] names. With
/// `EMPTY` only the inputs are read: the empty probe.
#[inline(always)]
pub fn exercise<const EMPTY: bool>() {
    let (p, n, q, nq) = (input(&P), input(&N), input(&Q), input(&NQ));
    let (area, vis, f, sub) = (input(&AREA), input(&VIS), input(&F), input(&SUB));
    let (poly, len) = polygon(&POLY, &LEN);
    let (other, other_len) = polygon(&OTHER, &LEN);
    let poly = poly.get(..len).unwrap_or(&poly[..]);
    let other = other.get(..other_len).unwrap_or(&other[..]);
    let mut hook = |_: Vec3, _: Vec3| input(&VIS);

    if !EMPTY && const { on("point_to_point") } {
        sink_result(point_to_point(p, n, q, nq));
    }
    if !EMPTY && const { on("point_to_disk") } {
        sink_result(point_to_disk(p, n, q, nq, area));
    }
    if !EMPTY && const { on("point_to_disk_exact") } {
        // The radius from the area input.
        sink_result(point_to_disk_exact(p, n, q, nq, area));
    }
    if !EMPTY && const { on("point_to_disk_visible") } {
        sink_result(point_to_disk_visible(p, n, q, nq, area, &mut hook));
        sink_result(point_to_disk_visible(p, n, q, nq, area, &mut Unoccluded));
    }
    if !EMPTY && const { on("point_to_polygon") } {
        sink_result(point_to_polygon(p, n, poly));
    }
    if !EMPTY && const { on("point_to_polygon_occluded") } {
        let (occ, occ_len) = polygon(&OCC, &LEN);
        let occ = occ.get(..occ_len).unwrap_or(&occ[..]);
        let all: [&[Vec3]; 8] = [occ; 8];
        let count = input(&OCCLUDERS).min(8);
        sink_result(point_to_polygon_occluded(
            p,
            n,
            poly,
            all.get(..count).unwrap_or(&all[..]),
        ));
    }
    if !EMPTY && const { on("polygon_normal") } {
        match polygon_normal(poly) {
            Ok(m) => sink_vec3(m),
            Err(e) => sink(crate::cases::error_code(e)),
        }
    }
    if !EMPTY && const { on("polygon_normal_in") } {
        // The sweep in a scratch of eight vertices' words.
        let mut scratch = [0_u32; 5 * 8];
        match polygon_normal_in(poly, &mut scratch) {
            Ok(m) => sink_vec3(m),
            Err(e) => sink(crate::cases::error_code(e)),
        }
    }
    if !EMPTY && const { on("point_to_polygon_disks") } {
        sink_result(point_to_polygon_disks(p, n, poly, sub, &mut hook));
        sink_result(point_to_polygon_disks(p, n, poly, sub, &mut Unoccluded));
    }
    if !EMPTY && const { on("clip_polygon") } {
        match clip_polygon::<8>(poly, p, n) {
            Ok(out) => {
                sink(out.len() as u32);
                for &v in out.iter() {
                    sink_vec3(v);
                }
            }
            Err(e) => sink(crate::cases::error_code(e)),
        }
    }
    if !EMPTY && const { on("is_wholly_behind") } {
        sink_bool(is_wholly_behind(poly, other));
    }
    if !EMPTY && const { on("pair_is_culled") } {
        sink_bool(pair_is_culled(poly, other));
    }
    if !EMPTY && const { on("with_visibility") } {
        sink_result(with_visibility(f, vis));
    }
    if !EMPTY && const { on("projected_solid_angle") } {
        sink(projected_solid_angle(f).to_bits());
    }
    if !EMPTY && const { on("vec3") } {
        sink(p.dot(q).to_bits());
        sink_vec3(p.cross(q));
        sink(p.length_squared().to_bits());
        sink(q.length().to_bits());
        match n.normalize() {
            Some(u) => sink_vec3(u),
            None => sink(0),
        }
        sink(q.max_abs().to_bits());
        sink(u32::from(q.is_finite()));
        sink_vec3((p + q - nq) * f / area);
        sink_vec3(-(f * p));
        let a: [f32; 3] = q.into();
        sink_vec3(Vec3::from(a));
    }
    if !EMPTY && const { on("polygon_to_polygon") } {
        let t = Tolerance::new(input(&F) * 1e-4, 1 << input(&SUB));
        match polygon_to_polygon_with(poly, other, &t) {
            Ok(e) => {
                sink(e.value.to_bits());
                sink(e.error.to_bits());
                sink(e.evaluations);
            }
            Err(e) => sink(crate::cases::error_code(e.error)),
        }
    }
    if !EMPTY && const { on("view_factor_rows") } {
        let mut m = [0.0_f32; 4];
        let polygons = [poly, other];
        let rows = 0..input(&LEN) / 4;
        let t = Tolerance::new(input(&F) * 1e-4, 1 << input(&SUB));
        match view_factor_rows(&polygons, rows, &mut m, &t, |_, _| input(&VIS)) {
            Ok(s) => {
                sink(s.evaluations as u32);
                for x in m {
                    sink(x.to_bits());
                }
            }
            Err(e) => sink(crate::cases::error_code(e.error)),
        }
    }
    if !EMPTY && const { on("self_test_panic") } {
        let i = input(&LEN);
        sink(POLY[i.wrapping_mul(3)].x.to_bits());
    }
    #[cfg(feature = "fast")]
    {
        use formfactor::fast;
        if !EMPTY && const { on("fast::point_to_point") } {
            sink_result(fast::point_to_point(p, n, q, nq));
        }
        if !EMPTY && const { on("fast::point_to_disk") } {
            sink_result(fast::point_to_disk(p, n, q, nq, area));
        }
        if !EMPTY && const { on("fast::point_to_polygon") } {
            sink_result(fast::point_to_polygon(p, n, poly));
        }
        if !EMPTY && const { on("fast::point_to_polygon_disks") } {
            sink_result(fast::point_to_polygon_disks(p, n, poly, sub, &mut hook));
        }
    }
}
