//! One case: the crate's result, the reference, the floor and the error
//! measures.

use formfactor::{Error, Vec3};
use rug::Float;

use crate::cases::Case;
use crate::reference::{self, PREC, Reference};

/// `2⁻²⁴`, the absolute term of the allowances.
pub const ABS_TERM: f64 = 1.0 / 16_777_216.0;

/// The measures of one case.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// Index of the family.
    pub family: usize,
    /// Index of the case in its family.
    pub index: usize,
    /// What the crate returned.
    pub result: Result<f32, Error>,
    /// The reference, rounded to `f64` (for printing).
    pub reference: f64,
    /// The reference is zero by construction (receiver behind, source
    /// wholly behind, a surface facing away).
    pub structural_zero: bool,
    /// The case's zero-or-not decision is a tie: within
    /// [`TIE_MARGIN`](reference::TIE_MARGIN) of going the other way (for a
    /// structural zero, its margin; for a polygon with a value, the margin
    /// of its side and horizon decisions).
    pub tie: bool,
    /// `|crate − reference|`, computed in 256 bits, rounded to `f64`.
    pub err: f64,
    /// The ulp of the reference rounded to `f32`.
    pub ulp: f64,
    /// `|reference(fl32(v − p)) − reference(v − p)|`.
    pub floor: f64,
}

impl Outcome {
    /// The error in ulps of the reference.
    pub fn ulps(&self) -> f64 {
        self.err / self.ulp
    }

    /// `err / (8 · floor + 64 (ulp + 2⁻²⁴))`.
    pub fn ratio(&self) -> f64 {
        self.err / (8.0 * self.floor + 64.0 * (self.ulp + ABS_TERM))
    }

    /// Whether `err ≤ 64 (ulp + 2⁻²⁴)`.
    pub fn within_64(&self) -> bool {
        self.err <= 64.0 * (self.ulp + ABS_TERM)
    }

    /// Whether `err ≤ 16 ulp + 2⁻²⁴` (the goal of the disk and the kernel).
    pub fn within_16(&self) -> bool {
        self.err <= 16.0 * self.ulp + ABS_TERM
    }

    /// The crate returned NaN or an infinity.
    pub fn non_finite(&self) -> bool {
        matches!(self.result, Ok(f) if !f.is_finite())
    }

    /// The crate returned a finite value outside the function's range:
    /// `[0, 1]` for form factors, `[0, ∞)` for the kernel.
    pub fn out_of_range(&self, bounded: bool) -> bool {
        match self.result {
            Ok(f) if f.is_finite() => f < 0.0 || (bounded && f > 1.0),
            _ => false,
        }
    }

    /// The reference is zero by construction and the crate returned
    /// anything but exactly `0.0` (an `Err` included).
    pub fn zero_violation(&self) -> bool {
        self.structural_zero && !matches!(self.result, Ok(f) if f == 0.0)
    }

    /// A [`zero_violation`](Outcome::zero_violation) that is not a tie.
    pub fn hard_zero_violation(&self) -> bool {
        self.zero_violation() && !self.tie
    }

    /// The crate returned exactly `0.0` for a reference that has a value,
    /// with the decision within the tie margin and an error beyond the
    /// allowance: the mirror image of a zero-violation tie. (A zero within
    /// the allowance of a tiny reference is simply measured.)
    pub fn zero_tie(&self) -> bool {
        self.tie
            && !self.structural_zero
            && matches!(self.result, Ok(f) if f == 0.0)
            && self.ratio() > 1.0
    }

    /// The zero-or-not decision went the other way, within the tie margin
    /// (either direction): the rounding of the inputs decides such cases,
    /// so they are counted as ties and left out of the error statistics.
    pub fn decided_by_rounding(&self) -> bool {
        (self.zero_violation() && self.tie) || self.zero_tie()
    }
}

/// The ulp of `x` as an `f32`: `2^(e − 23)` for `x ≥ 2⁻¹²⁶` with
/// `e = ⌊log₂ x⌋` of `x` rounded to `f32`; the subnormal spacing `2⁻¹⁴⁹`
/// below that, zero included.
pub fn ulp_f32(x: &Float) -> f64 {
    let f = x.to_f32().abs();
    if f >= f32::MIN_POSITIVE {
        let e = ((f.to_bits() >> 23) & 0xff) as i32 - 127;
        2f64.powi(e - 23)
    } else {
        2f64.powi(-149)
    }
}

fn v3(a: [f32; 3]) -> Vec3 {
    Vec3::new(a[0], a[1], a[2])
}

/// The crate's result for a case.
pub fn crate_result(case: &Case) -> Result<f32, Error> {
    match case {
        Case::Polygon { p, n, v } => {
            let vs: Vec<Vec3> = v.iter().map(|&x| v3(x)).collect();
            formfactor::point_to_polygon(v3(*p), v3(*n), &vs)
        }
        Case::Disk { p, n, c, m, area } => {
            formfactor::point_to_disk(v3(*p), v3(*n), v3(*c), v3(*m), *area)
        }
        Case::DiskExact { p, n, c, m, radius } => {
            formfactor::point_to_disk_exact(v3(*p), v3(*n), v3(*c), v3(*m), *radius)
        }
        Case::Kernel { p, n, q, m } => formfactor::point_to_point(v3(*p), v3(*n), v3(*q), v3(*m)),
    }
}

/// The reference and the floor reference for a case.
pub fn references(case: &Case) -> (Reference, Reference) {
    match case {
        Case::Polygon { p, n, v } => (
            reference::polygon(*p, *n, v),
            reference::polygon_floor(*p, *n, v),
        ),
        Case::Disk { p, n, c, m, area } => (
            reference::disk(*p, *n, *c, *m, *area),
            reference::disk_floor(*p, *n, *c, *m, *area),
        ),
        Case::DiskExact { p, n, c, m, radius } => (
            reference::exact_disk(*p, *n, *c, *m, *radius),
            reference::exact_disk_floor(*p, *n, *c, *m, *radius),
        ),
        Case::Kernel { p, n, q, m } => (
            reference::kernel(*p, *n, *q, *m),
            reference::kernel_floor(*p, *n, *q, *m),
        ),
    }
}

fn abs_diff(a: &Float, b: &Float) -> f64 {
    Float::with_val(PREC, a - b).abs().to_f64()
}

/// Evaluates one case.
pub fn evaluate(family: usize, index: usize, case: &Case) -> Outcome {
    let result = crate_result(case);
    let (exact, rounded) = references(case);
    let r = exact.value();
    let err = match result {
        Ok(f) if f.is_finite() => abs_diff(&Float::with_val(PREC, f), &r),
        _ => f64::NAN,
    };
    Outcome {
        family,
        index,
        result,
        reference: r.to_f64(),
        structural_zero: exact.is_structural_zero(),
        tie: exact.is_tie()
            || match case {
                Case::Polygon { p, n, v } => {
                    !exact.is_structural_zero()
                        && reference::polygon_margin(*p, *n, v) < reference::TIE_MARGIN
                }
                _ => false,
            },
        err,
        ulp: ulp_f32(&r),
        floor: abs_diff(&rounded.value(), &r),
    }
}
