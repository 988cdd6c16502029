//! A prepared patch: a validated polygon with what every pair it belongs
//! to needs (its plane, bounding sphere, area, and the pieces its product
//! quadrature rule maps from the unit square), computed once instead of
//! once per pair.

use crate::cull::behind_plane;
use crate::error::Error;
use crate::math::Libm;
use crate::plane::polygon_normal;
use crate::scale::{exponent_of, normal_pow2};
use crate::vec3::Vec3;

/// The most vertices of a patch that the product rule of
/// [`pair_rule`](crate::pair_rule) takes (two quadrilateral pieces);
/// larger or non-convex polygons go to the adaptive quadrature.
pub(crate) const MAX_RULE_VERTICES: usize = 6;

/// The most quadrilateral pieces of a patch.
pub(crate) const MAX_PIECES: usize = 2;

/// How a pair that is not culled faces itself: each patch's least vertex
/// height over the other's plane.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Facing {
    pub(crate) a_over_b: f32,
    pub(crate) b_over_a: f32,
}

/// A validated polygon, prepared.
#[derive(Clone, Copy)]
pub(crate) struct Patch<'a> {
    pub(crate) vertices: &'a [Vec3],
    /// The unit normal ([`polygon_normal`]), out of the front.
    pub(crate) normal: Vec3,
    /// The first vertex (the plane's point for culling).
    pub(crate) origin: Vec3,
    /// The mean of the vertices.
    pub(crate) centre: Vec3,
    /// The largest distance from `centre` to a vertex.
    pub(crate) radius: f32,
    /// The area as `m · 2^e` (`m` of order 1), never overflowing.
    pub(crate) area: (f32, i32),
    /// Convex pieces covering the polygon, each the image of the unit
    /// square under a bilinear map; `None` for a polygon the rule does not
    /// take.
    pub(crate) pieces: Option<([Piece; MAX_PIECES], usize)>,
    /// The longest side of the pieces (every parameter line of a piece is
    /// a segment no longer than this); 0 without pieces.
    pub(crate) longest: f32,
}

/// A convex quadrilateral `(p₀, p₁, p₂, p₃)` (a triangle repeats its last
/// corner) as the bilinear map of the unit square, relative to the patch's
/// centre:
///
/// ```text
/// x(s, t) = p₀ + s e₁ + t e₂ + s t g,   e₁ = p₁ − p₀, e₂ = p₃ − p₀,
///                                       g = p₂ − p₃ − p₁ + p₀
/// J(s, t) = n · (∂x/∂s × ∂x/∂t) = j₀ + s j₁ + t j₂
/// ```
#[derive(Clone, Copy, Debug)]
pub(crate) struct Piece {
    pub(crate) p0: Vec3,
    pub(crate) e1: Vec3,
    pub(crate) e2: Vec3,
    pub(crate) g: Vec3,
    pub(crate) j: [f32; 3],
}

impl Piece {
    fn new([p0, p1, p2, p3]: [Vec3; 4], n: Vec3) -> Piece {
        let (e1, e2) = (p1 - p0, p3 - p0);
        let g = (p2 - p3) - e1;
        // (e₁ + t g) × (e₂ + s g) = e₁ × e₂ + s e₁ × g + t g × e₂.
        Piece {
            p0,
            e1,
            e2,
            g,
            j: [n.dot(e1.cross(e2)), n.dot(e1.cross(g)), n.dot(g.cross(e2))],
        }
    }
}

impl<'a> Patch<'a> {
    /// Prepares a polygon: the errors of [`polygon_normal`].
    pub(crate) fn new(vertices: &'a [Vec3]) -> Result<Patch<'a>, Error> {
        let normal = polygon_normal::<Libm>(vertices)?;
        let Some(&origin) = vertices.first() else {
            return Err(Error::TooFewVertices);
        };
        let count = vertices.len() as f32;
        let centre = vertices
            .iter()
            .fold(Vec3::ZERO, |s, &v| s + v * (1.0 / count));
        let radius = vertices
            .iter()
            .fold(0.0_f32, |m, &v| m.max((v - centre).length()));
        let pieces = pieces(vertices, normal, centre);
        Ok(Patch {
            vertices,
            normal,
            origin,
            centre,
            radius,
            area: area(vertices),
            pieces,
            longest: pieces.map_or(0.0, |(p, count)| longest(&p, count)),
        })
    }

    /// Whether the patch lies wholly on or behind `other`'s plane (the
    /// test of [`is_wholly_behind`](crate::is_wholly_behind)).
    #[inline]
    pub(crate) fn behind(&self, other: &Patch) -> bool {
        behind_plane(self.vertices, other.normal, other.origin)
    }

    /// [`pair_is_culled`](crate::pair_is_culled) for two prepared patches,
    /// and where the pair is not culled, each patch's least vertex height
    /// over the other's plane (negative where it straddles the plane):
    /// `None` for a culled pair.
    pub(crate) fn facing(&self, other: &Patch) -> Option<Facing> {
        let (lo_a, hi_a) = self.heights(other);
        // Wholly on or behind the other's plane: culled, whatever the
        // other's heights (the finite case of the test below).
        if hi_a <= 0.0 && lo_a.is_finite() {
            return None;
        }
        let (lo_b, hi_b) = other.heights(self);
        if (lo_a + hi_a + lo_b + hi_b).is_finite() {
            // The test of `behind_plane` (no prescale needed).
            return (hi_a > 0.0 && hi_b > 0.0).then_some(Facing {
                a_over_b: lo_a,
                b_over_a: lo_b,
            });
        }
        (!(self.behind(other) || other.behind(self))).then_some(Facing {
            a_over_b: f32::NEG_INFINITY,
            b_over_a: f32::NEG_INFINITY,
        })
    }

    /// The least and greatest height of a vertex over `other`'s plane.
    fn heights(&self, other: &Patch) -> (f32, f32) {
        // Plain comparisons (a NaN height is skipped, as `f32::min` does,
        // without its NaN handling's extra instructions).
        let (n, o) = (other.normal, other.origin);
        let (mut lo, mut hi) = (f32::INFINITY, f32::NEG_INFINITY);
        for &v in self.vertices {
            let h = n.dot(v - o);
            if h < lo {
                lo = h;
            }
            if h > hi {
                hi = h;
            }
        }
        (lo, hi)
    }

    /// `A_self / A_other`, computed without overflow.
    pub(crate) fn area_ratio(&self, other: &Patch) -> f32 {
        let (ma, ea) = self.area;
        let (mb, eb) = other.area;
        crate::scale::mul_pow2(ma / mb, ea.saturating_sub(eb))
    }
}

/// The pieces of a convex polygon of at most [`MAX_RULE_VERTICES`]
/// vertices: `(v₀ v₁ v₂ v₃)`, `(v₀ v₃ v₄ v₅)`, a triangle closing with its
/// last vertex repeated. `None` when a corner turns the wrong way (not
/// convex) or the polygon has more vertices.
fn pieces(v: &[Vec3], normal: Vec3, centre: Vec3) -> Option<([Piece; MAX_PIECES], usize)> {
    let n = v.len();
    if n > MAX_RULE_VERTICES {
        return None;
    }
    // Convex: every corner turns counter-clockwise about the normal.
    for k in 0..n {
        let a = *v.get(k)?;
        let b = *v.get((k + 1) % n)?;
        let c = *v.get((k + 2) % n)?;
        if !(normal.dot((b - a).cross(c - b)) >= 0.0) {
            return None;
        }
    }
    let at = |k: usize| v.get(k.min(n.saturating_sub(1))).map(|&p| p - centre);
    let first = Piece::new([at(0)?, at(1)?, at(2)?, at(3)?], normal);
    if n <= 4 {
        return Some(([first, first], 1));
    }
    let second = Piece::new([at(0)?, at(3)?, at(4)?, at(5)?], normal);
    Some(([first, second], 2))
}

/// The longest side of the first `count` pieces.
fn longest(pieces: &[Piece], count: usize) -> f32 {
    pieces.iter().take(count).fold(0.0_f32, |m, p| {
        // Sides p₀p₁ = e₁, p₀p₃ = e₂, p₃p₂ = e₁ + g, p₁p₂ = e₂ + g.
        m.max(p.e1.length())
            .max(p.e2.length())
            .max((p.e1 + p.g).length())
            .max((p.e2 + p.g).length())
    })
}

/// A validated polygon's area as `m · 2^e` (`m` of order 1).
pub(crate) fn area(p: &[Vec3]) -> (f32, i32) {
    let Some(&first) = p.first() else {
        return (0.0, 0);
    };
    let extent = p
        .iter()
        .fold(0.0_f32, |m, &v| m.max((v * 0.25 - first * 0.25).max_abs()));
    let k = exponent_of(extent).saturating_neg();
    // One multiplication by `2^k` where it is a normal number (the same
    // product as `scaled_by_pow2`), each vertex scaled once.
    let scale = normal_pow2(k);
    let q = |v: Vec3| {
        let d = v * 0.25 - first * 0.25;
        scale.map_or_else(|| d.scaled_by_pow2(k), |s| d * s)
    };
    let mut a2 = Vec3::ZERO;
    let mut previous = q(first);
    for &v in p.iter().skip(1) {
        let here = q(v);
        a2 += previous.cross(here);
        previous = here;
    }
    a2 += previous.cross(q(first));
    // (v/4 − v₀/4) · 2^k has squared area 2^(2k − 4) times the true one.
    let e = (k.saturating_mul(2).saturating_sub(4)).saturating_neg();
    (0.5 * a2.length(), e)
}
