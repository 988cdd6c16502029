//! The 256-bit MPFR reference, evaluated on the exact `f32` inputs that the
//! crate receives.
//!
//! Every function here takes the crate's inputs as `f32` triples, converts
//! them exactly to 256-bit floats and evaluates the defining formula there.
//! The `*_floor` variants first round the receiver-relative differences to
//! `f32` (`fl32(v − p)`), then evaluate the same formula with the receiver
//! at the origin: the difference between the two is the part of the error
//! that no `f32` formulation working from `v − p` can avoid.

use core::cmp::Ordering;

use rug::Float;
use rug::float::Constant;

/// Working precision of the reference, in bits.
pub const PREC: u32 = 256;

/// A point or direction with 256-bit components.
#[derive(Clone, Debug)]
pub struct Hp {
    x: Float,
    y: Float,
    z: Float,
}

fn hp(v: f32) -> Float {
    Float::with_val(PREC, v)
}

impl Hp {
    /// The exact value of an `f32` triple.
    pub fn from_f32(v: [f32; 3]) -> Hp {
        Hp {
            x: hp(v[0]),
            y: hp(v[1]),
            z: hp(v[2]),
        }
    }

    fn sub(&self, o: &Hp) -> Hp {
        Hp {
            x: Float::with_val(PREC, &self.x - &o.x),
            y: Float::with_val(PREC, &self.y - &o.y),
            z: Float::with_val(PREC, &self.z - &o.z),
        }
    }

    fn add(&self, o: &Hp) -> Hp {
        Hp {
            x: Float::with_val(PREC, &self.x + &o.x),
            y: Float::with_val(PREC, &self.y + &o.y),
            z: Float::with_val(PREC, &self.z + &o.z),
        }
    }

    fn scale(&self, s: &Float) -> Hp {
        Hp {
            x: Float::with_val(PREC, &self.x * s),
            y: Float::with_val(PREC, &self.y * s),
            z: Float::with_val(PREC, &self.z * s),
        }
    }

    fn dot(&self, o: &Hp) -> Float {
        let mut s = Float::with_val(PREC, &self.x * &o.x);
        s += Float::with_val(PREC, &self.y * &o.y);
        s += Float::with_val(PREC, &self.z * &o.z);
        s
    }

    fn cross(&self, o: &Hp) -> Hp {
        let mut x = Float::with_val(PREC, &self.y * &o.z);
        x -= Float::with_val(PREC, &self.z * &o.y);
        let mut y = Float::with_val(PREC, &self.z * &o.x);
        y -= Float::with_val(PREC, &self.x * &o.z);
        let mut z = Float::with_val(PREC, &self.x * &o.y);
        z -= Float::with_val(PREC, &self.y * &o.x);
        Hp { x, y, z }
    }

    fn length(&self) -> Float {
        self.dot(self).sqrt()
    }

    fn unit(&self) -> Hp {
        let l = self.length();
        Hp {
            x: Float::with_val(PREC, &self.x / &l),
            y: Float::with_val(PREC, &self.y / &l),
            z: Float::with_val(PREC, &self.z / &l),
        }
    }
}

/// The receiver-relative differences rounded to `f32`, as the crate's
/// plain `v − p` would compute them.
pub fn rounded_difference(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// How close a zero-by-construction decision is to going the other way,
/// relative to the size of the inputs, below which the `f32` rounding of
/// the inputs can flip it: `2⁻¹⁸`.
pub const TIE_MARGIN: f64 = 1.0 / 262_144.0;

/// A reference value, with the reason when it is zero by construction.
///
/// The zero variants carry the decision's margin, a relative distance `≥ 0`:
/// for the polygon, how far the receiver is behind the source plane, or the
/// highest vertex below the tangent plane, over the largest `|v − p|`; for
/// the kernel and the disk, how far the smaller cosine is below zero.
#[derive(Clone, Debug)]
pub enum Reference {
    /// The receiver is behind the source's plane or in it (one-sided
    /// source), or a surface faces away (kernel, disk).
    Behind(f64),
    /// Every vertex is on or behind the receiver's tangent plane.
    WhollyBehind(f64),
    /// A value from the formula (it may still round or clamp to zero).
    Value(Float),
}

impl Reference {
    /// Whether the reference is exactly zero by construction (the crate
    /// must then return exactly `0.0`).
    pub fn is_structural_zero(&self) -> bool {
        !matches!(self, Reference::Value(_))
    }

    /// Whether a structural zero is within [`TIE_MARGIN`] of going the
    /// other way (a tie that the rounding of the inputs may decide).
    pub fn is_tie(&self) -> bool {
        match self {
            Reference::Behind(m) | Reference::WhollyBehind(m) => *m < TIE_MARGIN,
            Reference::Value(_) => false,
        }
    }

    /// The value, zero for the structural zeros.
    pub fn value(&self) -> Float {
        match self {
            Reference::Value(v) => v.clone(),
            _ => Float::with_val(PREC, 0),
        }
    }
}

fn two_pi() -> Float {
    Float::with_val(PREC, Constant::Pi) * 2u32
}

/// The point-to-polygon form factor on the exact inputs.
pub fn polygon(p: [f32; 3], n: [f32; 3], vertices: &[[f32; 3]]) -> Reference {
    let ph = Hp::from_f32(p);
    let r: Vec<Hp> = vertices.iter().map(|&v| Hp::from_f32(v).sub(&ph)).collect();
    contour(&Hp::from_f32(n).unit(), &r)
}

/// The point-to-polygon form factor on `fl32(v_i − p)`, receiver at the
/// origin: the floor.
pub fn polygon_floor(p: [f32; 3], n: [f32; 3], vertices: &[[f32; 3]]) -> Reference {
    let r: Vec<Hp> = vertices
        .iter()
        .map(|&v| Hp::from_f32(rounded_difference(v, p)))
        .collect();
    contour(&Hp::from_f32(n).unit(), &r)
}

/// How close the polygon case's two decisions (receiver in front of the
/// source; some vertex above the tangent plane) are to going the other way,
/// relative to the size of the inputs, whichever way they go: the smaller
/// of `|N · (p − centroid)| / (k |N| reach)` and `|max height| / reach`.
/// Below [`TIE_MARGIN`] the `f32` rounding of the inputs can flip either.
pub fn polygon_margin(p: [f32; 3], n: [f32; 3], vertices: &[[f32; 3]]) -> f64 {
    let ph = Hp::from_f32(p);
    let r: Vec<Hp> = vertices.iter().map(|&v| Hp::from_f32(v).sub(&ph)).collect();
    let n = Hp::from_f32(n).unit();
    let k = r.len();
    let (newell, centroid, reach) = newell_centroid_reach(&r);
    let nl = newell.length().to_f64();
    let side = (newell.dot(&centroid).to_f64() / (k as f64 * nl * reach)).abs();
    let top = r
        .iter()
        .map(|x| n.dot(x).to_f64())
        .fold(f64::NEG_INFINITY, f64::max)
        .abs()
        / reach;
    let m = side.min(top);
    if m.is_finite() { m } else { 0.0 }
}

/// For receiver-relative vertices `r`: twice the vector area (Newell), the
/// sum of the vertices (`k` times the centroid) and the largest `|r|`.
fn newell_centroid_reach(r: &[Hp]) -> (Hp, Hp, f64) {
    let k = r.len();
    let mut newell = Hp::from_f32([0.0; 3]);
    let mut centroid = Hp::from_f32([0.0; 3]);
    for i in 0..k {
        newell = newell.add(&r[i].cross(&r[(i + 1) % k]));
        centroid = centroid.add(&r[i]);
    }
    let reach = r.iter().map(|x| x.length().to_f64()).fold(0.0, f64::max);
    (newell, centroid, reach)
}

/// The contour sum for the receiver at the origin with unit normal `n` and
/// receiver-relative vertices `r`.
fn contour(n: &Hp, r: &[Hp]) -> Reference {
    let k = r.len();
    // One-sided source: the Newell normal must point towards the receiver,
    // N · (p − centroid) > 0 with p at the origin.
    let (newell, centroid, reach) = newell_centroid_reach(r);
    let side = newell.dot(&centroid);
    if side.cmp0() != Some(Ordering::Less) {
        let nl = newell.length().to_f64();
        let margin = side.to_f64() / (k as f64 * nl * reach);
        return Reference::Behind(if margin.is_finite() { margin } else { 0.0 });
    }
    // Sutherland–Hodgman against n · x ≥ 0.
    let h: Vec<Float> = r.iter().map(|x| n.dot(x)).collect();
    if h.iter().all(|x| x.cmp0() != Some(Ordering::Greater)) {
        let top = h
            .iter()
            .map(Float::to_f64)
            .fold(f64::NEG_INFINITY, f64::max);
        return Reference::WhollyBehind(-top / reach);
    }
    let mut clipped: Vec<Hp> = Vec::with_capacity(2 * k);
    for i in 0..k {
        let j = (i + 1) % k;
        let a_in = h[i].cmp0() != Some(Ordering::Less);
        let b_in = h[j].cmp0() != Some(Ordering::Less);
        if a_in {
            clipped.push(r[i].clone());
        }
        if a_in != b_in {
            let t = Float::with_val(PREC, &h[i] / Float::with_val(PREC, &h[i] - &h[j]));
            clipped.push(r[i].add(&r[j].sub(&r[i]).scale(&t)));
        }
    }
    let m = clipped.len();
    let mut sum = Float::with_val(PREC, 0);
    for i in 0..m {
        let a = &clipped[i];
        let b = &clipped[(i + 1) % m];
        let c = a.cross(&b.sub(a));
        let cl = c.length();
        if cl.is_zero() {
            continue;
        }
        let theta = Float::with_val(PREC, cl.atan2_ref(&a.dot(b)));
        let w = Float::with_val(PREC, -n.dot(&c) / &cl);
        sum += theta * w;
    }
    sum /= two_pi();
    if sum.is_sign_negative() {
        sum = Float::with_val(PREC, 0);
    }
    Reference::Value(sum)
}

/// The cosines `n̂ · d̂` and `−m̂ · d̂` and `|d|²` for the separation `d`.
fn cosines(d: &Hp, n: [f32; 3], m: [f32; 3]) -> (Float, Float, Float) {
    let len = d.length();
    let cr = Float::with_val(PREC, Hp::from_f32(n).unit().dot(d) / &len);
    let cs = Float::with_val(PREC, -Hp::from_f32(m).unit().dot(d) / &len);
    (cr, cs, d.dot(d))
}

fn kernel_of(d: &Hp, n: [f32; 3], m: [f32; 3]) -> Reference {
    let (cr, cs, d2) = cosines(d, n, m);
    if cr.cmp0() != Some(Ordering::Greater) || cs.cmp0() != Some(Ordering::Greater) {
        return Reference::Behind(-cr.to_f64().min(cs.to_f64()));
    }
    let pi = Float::with_val(PREC, Constant::Pi);
    Reference::Value(cr * cs / (pi * d2))
}

/// The point kernel `max(0, cos θr) max(0, cos θs) / (π r²)` on the exact
/// inputs.
pub fn kernel(p: [f32; 3], n: [f32; 3], q: [f32; 3], m: [f32; 3]) -> Reference {
    kernel_of(&Hp::from_f32(q).sub(&Hp::from_f32(p)), n, m)
}

/// The point kernel on `fl32(q − p)`.
pub fn kernel_floor(p: [f32; 3], n: [f32; 3], q: [f32; 3], m: [f32; 3]) -> Reference {
    kernel_of(&Hp::from_f32(rounded_difference(q, p)), n, m)
}

fn disk_of(d: &Hp, n: [f32; 3], m: [f32; 3], area: f32) -> Reference {
    let (cr, cs, d2) = cosines(d, n, m);
    if cr.cmp0() != Some(Ordering::Greater) || cs.cmp0() != Some(Ordering::Greater) || !(area > 0.0)
    {
        let margin = if area > 0.0 {
            -cr.to_f64().min(cs.to_f64())
        } else {
            f64::INFINITY
        };
        return Reference::Behind(margin);
    }
    let a = hp(area);
    let pi = Float::with_val(PREC, Constant::Pi);
    let den = pi * d2 + &a;
    Reference::Value(a * cr * cs / den)
}

/// The disk approximation `A cos θr cos θs / (π d² + A)` on the exact
/// inputs (zero when either cosine is ≤ 0).
pub fn disk(p: [f32; 3], n: [f32; 3], c: [f32; 3], m: [f32; 3], area: f32) -> Reference {
    disk_of(&Hp::from_f32(c).sub(&Hp::from_f32(p)), n, m, area)
}

/// The disk approximation on `fl32(c − p)`.
pub fn disk_floor(p: [f32; 3], n: [f32; 3], c: [f32; 3], m: [f32; 3], area: f32) -> Reference {
    disk_of(&Hp::from_f32(rounded_difference(c, p)), n, m, area)
}
