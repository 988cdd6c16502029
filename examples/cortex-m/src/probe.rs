//! The body of the size and no-panic probes (`src/bin/probe.rs`,
//! `src/bin/empty.rs`): every public function of the crate called on inputs
//! the compiler cannot see (volatile loads of statics), every result kept
//! (volatile stores), nothing formatted.

use formfactor::{
    Tolerance, Unoccluded, Vec3, clip_polygon, is_wholly_behind, pair_is_culled, point_to_disk,
    point_to_disk_visible, point_to_point, point_to_polygon, point_to_polygon_disks,
    polygon_to_polygon_with, projected_solid_angle, view_factor_rows, with_visibility,
};

use crate::volatile::{input, polygon, sink, sink_bool, sink_result, sink_vec3};

/// What [`exercise`] can call: bit `i` of its mask calls `FUNCTIONS[i]`
/// (`vec3` is the methods and operators of `Vec3`, `fast::` the `fast`
/// module, present with the `fast` feature). The last, `self_test_panic`,
/// is no function of the crate: it indexes out of bounds, so its build must
/// fail to link, which shows that the no-panic check works. The surface
/// functions follow it (bits 16 and 17).
pub const FUNCTIONS: [&str; 18] = [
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
];

/// The mask of one function by name, every function for `None`. Evaluated
/// at compile time: an unknown name stops the build.
pub const fn mask(only: Option<&str>) -> u32 {
    let Some(only) = only else {
        let surfaces = (1 << 16) | (1 << 17);
        return if cfg!(feature = "fast") {
            ((1 << 15) - 1) | surfaces
        } else {
            ((1 << 11) - 1) | surfaces
        };
    };
    let mut i = 0;
    while i < FUNCTIONS.len() {
        if eq(FUNCTIONS[i].as_bytes(), only.as_bytes()) {
            return 1 << i;
        }
        i += 1;
    }
    panic!("FORMFACTOR_PROBE_ONLY names no function of probe::FUNCTIONS")
}

const fn eq(a: &[u8], b: &[u8]) -> bool {
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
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

/// Reads the inputs and calls the functions of `MASK`. With `MASK = 0`
/// only the inputs are read: the empty probe.
#[inline(always)]
pub fn exercise<const MASK: u32>() {
    let (p, n, q, nq) = (input(&P), input(&N), input(&Q), input(&NQ));
    let (area, vis, f, sub) = (input(&AREA), input(&VIS), input(&F), input(&SUB));
    let (poly, len) = polygon(&POLY, &LEN);
    let (other, other_len) = polygon(&OTHER, &LEN);
    let poly = poly.get(..len).unwrap_or(&poly[..]);
    let other = other.get(..other_len).unwrap_or(&other[..]);
    let mut hook = |_: Vec3, _: Vec3| input(&VIS);

    if MASK & (1 << 0) != 0 {
        sink_result(point_to_point(p, n, q, nq));
    }
    if MASK & (1 << 1) != 0 {
        sink_result(point_to_disk(p, n, q, nq, area));
    }
    if MASK & (1 << 2) != 0 {
        sink_result(point_to_disk_visible(p, n, q, nq, area, &mut hook));
        sink_result(point_to_disk_visible(p, n, q, nq, area, &mut Unoccluded));
    }
    if MASK & (1 << 3) != 0 {
        sink_result(point_to_polygon(p, n, poly));
    }
    if MASK & (1 << 4) != 0 {
        sink_result(point_to_polygon_disks(p, n, poly, sub, &mut hook));
        sink_result(point_to_polygon_disks(p, n, poly, sub, &mut Unoccluded));
    }
    if MASK & (1 << 5) != 0 {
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
    if MASK & (1 << 6) != 0 {
        sink_bool(is_wholly_behind(poly, other));
    }
    if MASK & (1 << 7) != 0 {
        sink_bool(pair_is_culled(poly, other));
    }
    if MASK & (1 << 8) != 0 {
        sink_result(with_visibility(f, vis));
    }
    if MASK & (1 << 9) != 0 {
        sink(projected_solid_angle(f).to_bits());
    }
    if MASK & (1 << 10) != 0 {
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
    if MASK & (1 << 16) != 0 {
        let t = Tolerance::new(input(&F) * 1e-4, 1 << input(&SUB));
        match polygon_to_polygon_with(poly, other, &t) {
            Ok(e) => {
                sink(e.value.to_bits());
                sink(e.error.to_bits());
                sink(e.evaluations);
            }
            Err(e) => sink(crate::cases::error_code(e)),
        }
    }
    if MASK & (1 << 17) != 0 {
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
            Err(e) => sink(crate::cases::error_code(e)),
        }
    }
    if MASK & (1 << 15) != 0 {
        let i = input(&LEN);
        sink(POLY[i.wrapping_mul(3)].x.to_bits());
    }
    #[cfg(feature = "fast")]
    {
        use formfactor::fast;
        if MASK & (1 << 11) != 0 {
            sink_result(fast::point_to_point(p, n, q, nq));
        }
        if MASK & (1 << 12) != 0 {
            sink_result(fast::point_to_disk(p, n, q, nq, area));
        }
        if MASK & (1 << 13) != 0 {
            sink_result(fast::point_to_polygon(p, n, poly));
        }
        if MASK & (1 << 14) != 0 {
            sink_result(fast::point_to_polygon_disks(p, n, poly, sub, &mut hook));
        }
    }
}
