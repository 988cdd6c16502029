//! Batch families for `point_to_polygon_many`: one source and many
//! receivers, each receiver measured against the 256-bit reference like a
//! case of the report, and sorted into a class with its own goal.
//!
//! ```text
//! map        8 × 8 work-plane grids under one source, one shared normal
//! row        64 receivers around a source, each with its own normal turned
//!            up to 100° from the source (about 15 % of them clipped)
//! tiny-far   32 receivers about a tiny far source (the report's tiny-far
//!            poses, receivers moved by up to a tenth of the distance)
//! ```
//!
//! Classes per receiver: `map` (every receiver of a map group), `generic`
//! and `clipped` (row receivers whose source is wholly above / straddles
//! the tangent plane), `tiny-far`.

use formfactor::{Error, Vec3};
use rug::Float;

use crate::cases::{Case, FAMILIES};
use crate::eval::{Outcome, ulp_f32};
use crate::reference::{self, PREC};
use crate::rng::Rng;

/// One source and its receivers.
pub struct Group {
    pub vertices: Vec<[f32; 3]>,
    pub receivers: Vec<[f32; 3]>,
    /// One shared normal, or one per receiver.
    pub normals: Vec<[f32; 3]>,
    pub kind: Kind,
}

/// The kind of a group.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Map,
    Row,
    TinyFar,
}

/// The class of one receiver, each with its goal.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Class {
    Map,
    Generic,
    Clipped,
    TinyFar,
}

impl Class {
    pub const ALL: [Class; 4] = [Class::Map, Class::Generic, Class::Clipped, Class::TinyFar];

    pub fn name(self) -> &'static str {
        match self {
            Class::Map => "map",
            Class::Generic => "generic row",
            Class::Clipped => "clipped row",
            Class::TinyFar => "tiny-far",
        }
    }

    /// The median goal in ulps.
    pub fn median_goal(self) -> f64 {
        match self {
            Class::TinyFar => 2.0,
            _ => 4.0,
        }
    }
}

#[derive(Clone, Copy)]
struct D(f64, f64, f64);

impl D {
    fn add(self, o: D) -> D {
        D(self.0 + o.0, self.1 + o.1, self.2 + o.2)
    }
    fn sub(self, o: D) -> D {
        D(self.0 - o.0, self.1 - o.1, self.2 - o.2)
    }
    fn mul(self, s: f64) -> D {
        D(self.0 * s, self.1 * s, self.2 * s)
    }
    fn dot(self, o: D) -> f64 {
        self.0 * o.0 + self.1 * o.1 + self.2 * o.2
    }
    fn cross(self, o: D) -> D {
        D(
            self.1 * o.2 - self.2 * o.1,
            self.2 * o.0 - self.0 * o.2,
            self.0 * o.1 - self.1 * o.0,
        )
    }
    fn unit(self) -> D {
        self.mul(1.0 / self.dot(self).sqrt())
    }
    fn f32(self) -> [f32; 3] {
        [self.0 as f32, self.1 as f32, self.2 as f32]
    }
}

fn sphere(rng: &mut Rng) -> D {
    loop {
        let v = D(rng.normal(), rng.normal(), rng.normal());
        if v.dot(v) > 1e-6 {
            return v.unit();
        }
    }
}

/// Two unit vectors spanning the plane normal to the unit vector `m`.
fn frame(m: D) -> (D, D) {
    let a = if m.0.abs() < 0.6 { D(1.0, 0.0, 0.0) } else { D(0.0, 1.0, 0.0) };
    let u = a.cross(m).unit();
    (u, m.cross(u))
}

/// A convex polygon of `k` vertices (3–8) of size `size` centred at `c`
/// with unit normal `m` (counter-clockwise seen from the front).
fn convex(rng: &mut Rng, c: D, m: D, size: f64) -> Vec<[f32; 3]> {
    let k = rng.int(3, 8);
    let (u, w) = frame(m);
    let aspect = rng.range(0.4, 1.0);
    let phase = rng.range(0.0, std::f64::consts::TAU);
    (0..k)
        .map(|i| {
            let a = phase + (i as f64 + rng.range(0.2, 0.8)) * std::f64::consts::TAU / k as f64;
            c.add(u.mul(size * a.cos())).add(w.mul(size * aspect * a.sin())).f32()
        })
        .collect()
}

/// A map group: a source above the plane z = 0 facing down within 70°,
/// an 8 × 8 grid of receivers on the plane with the shared normal +z.
fn map(rng: &mut Rng) -> Group {
    let h = rng.range(0.5, 4.0);
    let c = D(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), h);
    let m = D(0.0, 0.0, -1.0).add(sphere(rng).mul(0.9)).unit();
    let m = if m.2 > -0.3 { D(0.0, 0.0, -1.0) } else { m };
    let size = rng.range(0.05, 1.0) * h;
    let vertices = convex(rng, c, m, size);
    let span = rng.range(0.5, 3.0) * h;
    let receivers = (0..64)
        .map(|i| {
            let (x, y) = ((i % 8) as f64 / 7.0 - 0.5, (i / 8) as f64 / 7.0 - 0.5);
            D(
                c.0 + span * x + rng.range(-0.01, 0.01),
                c.1 + span * y,
                0.0,
            )
            .f32()
        })
        .collect();
    Group {
        vertices,
        receivers,
        normals: vec![[0.0, 0.0, 1.0]],
        kind: Kind::Map,
    }
}

/// A row group: a source at a random pose, 64 receivers at 0.7–5 sizes
/// from it (8 % behind its plane), normals turned from the source by up
/// to 100°.
fn row(rng: &mut Rng) -> Group {
    let c = D(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), rng.range(-1.0, 1.0));
    let m = sphere(rng);
    let size = rng.range(0.1, 1.0);
    let vertices = convex(rng, c, m, size);
    let mut receivers = Vec::new();
    let mut normals = Vec::new();
    for _ in 0..64 {
        let mut d = sphere(rng);
        let behind = rng.unit() < 0.08;
        if (d.dot(m) > 0.0) == behind {
            d = d.mul(-1.0);
        }
        let p = c.add(d.mul(size * rng.range(0.7, 5.0)));
        let to = c.sub(p).unit();
        let tilt = rng.range(0.0, 1.75);
        let (u, _) = frame(to);
        let n = to.mul(tilt.cos()).add(u.mul(tilt.sin()));
        receivers.push(p.f32());
        normals.push(n.f32());
    }
    Group {
        vertices,
        receivers,
        normals,
        kind: Kind::Row,
    }
}

/// A tiny-far group: a pose of the report's tiny-far family, and 32
/// receivers moved from its receiver by up to a tenth of the distance,
/// normals within 0.1 of its normal.
fn tiny_far(rng: &mut Rng, seed: u64, index: usize) -> Option<Group> {
    let f = FAMILIES.iter().position(|f| f.name == "tiny-far")?;
    let Case::Polygon { p, n, v } = (FAMILIES[f].make)(&mut Rng::for_case(seed, f, index)) else {
        return None;
    };
    let pd = D(p[0] as f64, p[1] as f64, p[2] as f64);
    let nd = D(n[0] as f64, n[1] as f64, n[2] as f64);
    let c = v.iter().fold(D(0.0, 0.0, 0.0), |a, x| a.add(D(x[0] as f64, x[1] as f64, x[2] as f64)));
    let c = c.mul(1.0 / v.len() as f64);
    let dist = c.sub(pd).dot(c.sub(pd)).sqrt();
    let mut receivers = vec![p];
    let mut normals = vec![n];
    while receivers.len() < 32 {
        let q = pd.add(sphere(rng).mul(0.1 * dist * rng.unit()));
        let nq = nd.add(sphere(rng).mul(0.1)).unit();
        let to = c.sub(q).unit();
        if nq.dot(to) > 0.2 {
            receivers.push(q.f32());
            normals.push(nq.f32());
        }
    }
    Some(Group {
        vertices: v,
        receivers,
        normals,
        kind: Kind::TinyFar,
    })
}

/// Group `index` of kind `kind`.
pub fn group(seed: u64, kind: Kind, index: usize) -> Option<Group> {
    let family = match kind {
        Kind::Map => 101,
        Kind::Row => 102,
        Kind::TinyFar => 103,
    };
    let mut rng = Rng::for_case(seed, family, index);
    match kind {
        Kind::Map => Some(map(&mut rng)),
        Kind::Row => Some(row(&mut rng)),
        Kind::TinyFar => tiny_far(&mut rng, seed, index),
    }
}

fn v3(a: [f32; 3]) -> Vec3 {
    Vec3::new(a[0], a[1], a[2])
}

/// One receiver's measures, with its class and the scalar function's
/// result.
pub struct Measured {
    pub class: Class,
    pub outcome: Outcome,
    pub scalar: Result<f32, Error>,
}

/// The measures of a polygon case given the batch's result (the same
/// measures as `eval::evaluate` takes of the scalar function's).
pub fn outcome(result: Result<f32, Error>, p: [f32; 3], n: [f32; 3], v: &[[f32; 3]]) -> Outcome {
    let exact = reference::polygon(p, n, v);
    let rounded = reference::polygon_floor(p, n, v);
    let r = exact.value();
    let diff = |a: &Float, b: &Float| Float::with_val(PREC, a - b).abs().to_f64();
    let err = match result {
        Ok(f) if f.is_finite() => diff(&Float::with_val(PREC, f), &r),
        _ => f64::NAN,
    };
    Outcome {
        family: 0,
        index: 0,
        result,
        reference: r.to_f64(),
        structural_zero: exact.is_structural_zero(),
        tie: exact.is_tie()
            || (!exact.is_structural_zero()
                && reference::polygon_margin(p, n, v) < reference::TIE_MARGIN),
        err,
        ulp: ulp_f32(&r),
        floor: diff(&rounded.value(), &r),
    }
}

/// Runs one group through the batch function and measures every receiver.
pub fn measure(g: &Group) -> Vec<Measured> {
    let vs: Vec<Vec3> = g.vertices.iter().map(|&v| v3(v)).collect();
    let ps: Vec<Vec3> = g.receivers.iter().map(|&v| v3(v)).collect();
    let ns: Vec<Vec3> = g.normals.iter().map(|&v| v3(v)).collect();
    let mut out = vec![f32::NAN; ps.len()];
    let r = formfactor::point_to_polygon_many(&ps, &ns, &vs, &mut out).map_err(Error::from);
    g.receivers
        .iter()
        .enumerate()
        .map(|(i, &p)| {
            let n = if g.normals.len() == 1 { g.normals[0] } else { g.normals[i] };
            let result = r.map(|()| out[i]);
            let scalar = formfactor::point_to_polygon(v3(p), v3(n), &vs);
            let clipped = vs.iter().any(|&v| v3(n).dot(v - v3(p)) < 0.0);
            let class = match g.kind {
                Kind::Map => Class::Map,
                Kind::TinyFar => Class::TinyFar,
                Kind::Row if clipped => Class::Clipped,
                Kind::Row => Class::Generic,
            };
            Measured {
                class,
                outcome: outcome(result, p, n, &g.vertices),
                scalar,
            }
        })
        .collect()
}

/// The batch function on one case of the report (a batch of one).
pub fn single(case: &Case) -> Option<(Outcome, Result<f32, Error>)> {
    let Case::Polygon { p, n, v } = case else {
        return None;
    };
    let vs: Vec<Vec3> = v.iter().map(|&x| v3(x)).collect();
    let mut out = [f32::NAN];
    let r = formfactor::point_to_polygon_many(&[v3(*p)], &[v3(*n)], &vs, &mut out)
        .map_err(Error::from);
    let scalar = formfactor::point_to_polygon(v3(*p), v3(*n), &vs);
    Some((outcome(r.map(|()| out[0]), *p, *n, v), scalar))
}
