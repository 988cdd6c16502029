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

/// The exact disk (`point_to_disk_exact`) for the receiver at the origin
/// with normal `n`, the centre at `d`, front normal `m`, radius `radius`:
/// Lambert's contour `2π F = −∮ n · (r × dr) / |r|²` over the visible
/// part of the rim and the chord in the tangent plane, the rim integral in
/// its plain closed form (an arctangent, an angle and a logarithm) in
/// polar coordinates about the centre, in 256 bits (its cancellation costs
/// far fewer bits than it has).
fn exact_disk_of(d: &Hp, n: [f32; 3], m: [f32; 3], radius: f32) -> Reference {
    let n = Hp::from_f32(n).unit();
    let m = Hp::from_f32(m).unit();
    let r = hp(radius);
    let dl = d.length().to_f64();
    let delta = Float::with_val(PREC, -m.dot(d));
    if delta.cmp0() != Some(Ordering::Greater) || !(radius > 0.0) {
        let margin = if radius > 0.0 {
            -delta.to_f64() / dl
        } else {
            f64::INFINITY
        };
        return Reference::Behind(if margin.is_finite() { margin } else { 0.0 });
    }
    // An in-plane basis unrelated to the receiver.
    let t = if m.x.to_f64().abs() < 0.6 {
        Hp::from_f32([1.0, 0.0, 0.0])
    } else {
        Hp::from_f32([0.0, 1.0, 0.0])
    };
    let e1 = t.cross(&m).unit();
    let e2 = m.cross(&e1);
    let zc = n.dot(d);
    let (g1, g2) = (n.dot(&e1), n.dot(&e2));
    let s = Float::with_val(
        PREC,
        Float::with_val(PREC, &g1 * &g1) + Float::with_val(PREC, &g2 * &g2),
    )
    .sqrt();
    let rs = Float::with_val(PREC, &r * &s);
    let pi = Float::with_val(PREC, Constant::Pi);
    let rim = |t: &Float| -> Hp {
        let (sn, cs) = (
            Float::with_val(PREC, t.sin_ref()),
            Float::with_val(PREC, t.cos_ref()),
        );
        d.add(&e1.scale(&Float::with_val(PREC, &r * &cs)))
            .add(&e2.scale(&Float::with_val(PREC, &r * &sn)))
    };
    // The visible rim t ∈ [t1, t1 + len] and whether a chord closes it.
    let (t1, len, chord) = if zc >= rs {
        (Float::with_val(PREC, 0), two_pi(), false)
    } else if Float::with_val(PREC, -&zc) >= rs {
        let margin = Float::with_val(PREC, Float::with_val(PREC, -&zc) - &rs).to_f64() / dl;
        return Reference::WhollyBehind(margin);
    } else {
        let phig = Float::with_val(PREC, g2.atan2_ref(&g1));
        let psi = Float::with_val(
            PREC,
            Float::with_val(PREC, Float::with_val(PREC, -&zc) / &rs).acos(),
        );
        (
            Float::with_val(PREC, &phig - &psi),
            Float::with_val(PREC, &psi * 2u32),
            true,
        )
    };
    // |r|² = A + P cos t + Q sin t = A + B cos(t − t_f).
    let a = Float::with_val(PREC, d.dot(d) + Float::with_val(PREC, &r * &r));
    let p = Float::with_val(PREC, Float::with_val(PREC, &r * d.dot(&e1)) * 2u32);
    let q = Float::with_val(PREC, Float::with_val(PREC, &r * d.dot(&e2)) * 2u32);
    let b = Float::with_val(
        PREC,
        Float::with_val(PREC, &p * &p) + Float::with_val(PREC, &q * &q),
    )
    .sqrt();
    let tf = Float::with_val(PREC, q.atan2_ref(&p));
    // n · (r × dr) / dt = α + β cos t + γ sin t.
    let alpha = Float::with_val(PREC, Float::with_val(PREC, &r * &r) * n.dot(&m));
    let beta = Float::with_val(PREC, &r * n.dot(&d.cross(&e2)));
    let gamma = Float::with_val(PREC, -Float::with_val(PREC, &r * n.dot(&d.cross(&e1))));
    let (sf, cf) = (
        Float::with_val(PREC, tf.sin_ref()),
        Float::with_val(PREC, tf.cos_ref()),
    );
    let beta_u = Float::with_val(
        PREC,
        Float::with_val(PREC, &beta * &cf) + Float::with_val(PREC, &gamma * &sf),
    );
    let gamma_u = Float::with_val(
        PREC,
        Float::with_val(PREC, &gamma * &cf) - Float::with_val(PREC, &beta * &sf),
    );
    let big_s = Float::with_val(
        PREC,
        Float::with_val(PREC, &a * &a) - Float::with_val(PREC, &b * &b),
    )
    .sqrt();
    let k = Float::with_val(
        PREC,
        Float::with_val(PREC, &a - &b) / Float::with_val(PREC, &a + &b),
    )
    .sqrt();
    // Antiderivatives on u ∈ [−π, π].
    let i0 = |u: &Float| -> Float {
        let half = Float::with_val(PREC, u / 2u32);
        let x = Float::with_val(PREC, &k * Float::with_val(PREC, half.tan_ref()));
        Float::with_val(PREC, x.atan() * 2u32) / &big_s
    };
    let tiny_b = b < Float::with_val(PREC, &a * Float::with_val(PREC, 1e-40));
    let piece = |u1: &Float, u2: &Float| -> Float {
        let du = Float::with_val(PREC, u2 - u1);
        let dsin = Float::with_val(
            PREC,
            Float::with_val(PREC, u2.sin_ref()) - Float::with_val(PREC, u1.sin_ref()),
        );
        let dcos = Float::with_val(
            PREC,
            Float::with_val(PREC, u2.cos_ref()) - Float::with_val(PREC, u1.cos_ref()),
        );
        if tiny_b {
            let num = Float::with_val(PREC, &alpha * &du) + Float::with_val(PREC, &beta_u * &dsin)
                - Float::with_val(PREC, &gamma_u * &dcos);
            return Float::with_val(PREC, num / &a);
        }
        let j0 = Float::with_val(PREC, i0(u2) - i0(u1));
        let j1 = Float::with_val(
            PREC,
            Float::with_val(PREC, &du - Float::with_val(PREC, &a * &j0)) / &b,
        );
        let den = |u: &Float| {
            Float::with_val(
                PREC,
                &a + Float::with_val(PREC, &b * Float::with_val(PREC, u.cos_ref())),
            )
        };
        let j2 = Float::with_val(PREC, -Float::with_val(PREC, den(u2) / den(u1)).ln() / &b);
        Float::with_val(PREC, &alpha * &j0)
            + Float::with_val(PREC, &beta_u * &j1)
            + Float::with_val(PREC, &gamma_u * &j2)
    };
    // u1 = t1 − t_f brought into [−π, π); split where u passes π.
    let tau = two_pi();
    let mut u1 = Float::with_val(PREC, &t1 - &tf);
    while u1 >= pi {
        u1 -= &tau;
    }
    while u1 < Float::with_val(PREC, -&pi) {
        u1 += &tau;
    }
    let u2 = Float::with_val(PREC, &u1 + &len);
    let mut sum = if u2 > pi {
        let back = Float::with_val(PREC, &u2 - &tau);
        piece(&u1, &pi) + piece(&Float::with_val(PREC, -&pi), &back)
    } else {
        piece(&u1, &u2)
    };
    sum = Float::with_val(PREC, -sum);
    if chord {
        // From the arc's end back to its start, in the tangent plane.
        let ra = rim(&Float::with_val(PREC, &t1 + &len));
        let rb = rim(&t1);
        let theta = Float::with_val(PREC, n.dot(&ra.cross(&rb)).atan2_ref(&ra.dot(&rb)));
        sum -= theta;
    }
    sum /= two_pi();
    if sum.is_sign_negative() {
        sum = Float::with_val(PREC, 0);
    }
    Reference::Value(sum)
}

/// The exact disk on the exact inputs.
pub fn exact_disk(p: [f32; 3], n: [f32; 3], c: [f32; 3], m: [f32; 3], radius: f32) -> Reference {
    exact_disk_of(&Hp::from_f32(c).sub(&Hp::from_f32(p)), n, m, radius)
}

/// The exact disk on `fl32(c − p)`.
pub fn exact_disk_floor(
    p: [f32; 3],
    n: [f32; 3],
    c: [f32; 3],
    m: [f32; 3],
    radius: f32,
) -> Reference {
    exact_disk_of(&Hp::from_f32(rounded_difference(c, p)), n, m, radius)
}
