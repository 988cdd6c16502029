//! The crescent sum: the form factor of a source near the receiver's
//! horizon, measured from the horizon instead of from the zenith.
//!
//! Nusselt's analogue reads `π F` as the area of the source's projection
//! onto the receiver's unit disk; in polar coordinates about the disk's
//! centre that area is `½ ∮ ρ² dφ`, and a direction at height `ẑ` above the
//! tangent plane projects to `ρ² = 1 − ẑ²`. Around a projection that does
//! not enclose the centre `∮ dφ = 0`, so
//!
//! ```text
//! 2π F = Σ D,   D = ∫ ẑ² dφ  along each edge's arc
//! ```
//!
//! (a horizon edge, at `ẑ = 0`, contributes nothing). For a sliver just
//! above the horizon every `D` is of the order of the sliver's own area,
//! where Lambert's terms (and the regrouped segments) are of the order of
//! its angular length and cancel. Each `D` has a closed form
//! (`ẑ = c_h cos u` along a great circle whose axis has horizontal part
//! `c_h` and vertical part `a`, `u` measured from its highest point):
//!
//! ```text
//! D = sign(n · c) [ (1 − a) θ + atan X(u₂) − atan X(u₁) ],
//! X(u) = (1 − a) sin u cos u / (a cos² u + sin² u)
//! ```
//!
//! with `1 − a = |n × c|² / (|c| (|c| + |n · c|))` and the difference of
//! arctangents taken as one `atan2` of `(X₂ − X₁, 1 + X₁ X₂)`, `X₂ − X₁`
//! itself in factored form: no term cancels. Every height `ẑ` comes from an
//! accurate dot product with the exactly scaled receiver normal, and the
//! tilt of each edge's plane from `n × c = h_b rₐ − hₐ r_b`: a sliver's
//! result depends on heights that are small against the distances, which
//! a plain `f32` dot product (or a rounded unit normal) would blur.

use crate::compensated::dot_accurate;
use crate::kahan::KahanSum;
use crate::math::Backend;
use crate::plane::ReceiverFrame;
use crate::scale::frame_length;
use crate::vec3::Vec3;

/// The largest ratio `Σ |D| / Σ D` for which the crescent sum is kept:
/// beyond it its terms cancel, and the regrouped sum is at least as
/// accurate.
pub(crate) const MASS_RATIO: f32 = 4.0;

/// The largest sine of the elevation of any direction along the boundary
/// (30°) for which the crescent sum is used: a projection that encloses
/// the disk's centre then has `Σ D = 2π (F − 1) ≤ 0` (it covers the cap
/// above 30°, `F ≥ 3/4`), one that does not `Σ D = 2π F ≥ 0`, and the
/// integrand's poles where `ẑ = 1` stay far from the arcs (at 60° some
/// steep arcs lost 1e-5 to the six-point rule).
pub(crate) const MAX_ELEVATION: f32 = 0.5;

/// `2π F` by the crescent sum for a source straddling the tangent plane,
/// or `None` where it does not apply (the boundary rising above 30°,
/// terms that cancel, a projection around the centre, a frame with a
/// subnormal scale). `normal` is the receiver normal scaled exactly by a
/// power of two (components below 2), `normal_len` its length, `unit` the
/// unit normal; `start` is the index of a vertex strictly above the plane.
#[inline(never)]
pub(crate) fn crescent_sum<M: Backend>(
    frame: &ReceiverFrame,
    normal: Vec3,
    normal_len: f32,
    unit: Vec3,
    vertices: &[Vec3],
    start: usize,
) -> Option<f32> {
    let rel = frame.scaled_rel()?;
    let &first = vertices.get(start)?;
    let height = |r: Vec3| dot_accurate(normal, r) / normal_len;
    let (mut a, mut ra, mut ha) = (first, Vec3::ZERO, 0.0_f32);
    let (mut sum, mut mass) = (KahanSum::new(0.0), 0.0_f32);
    // The first vertex (which only starts the first edge), the others, and
    // the first again, by index: one copy of the loop and of its height.
    let mut j = start;
    for k in 0..=vertices.len() {
        let &b = vertices.get(j)?;
        j += 1;
        if j == vertices.len() {
            j = 0;
        }
        let rb = rel(b);
        let hb = height(rb);
        let (a_in, b_in) = (ha >= 0.0, hb >= 0.0);
        if k > 0 && (a_in || b_in) {
            // The edge vector from the input coordinates, and the part of
            // it above the plane, from the crossing's parameter.
            let e = frame.edge(a, b);
            // Each crossing is interpolated from the kept end: a short
            // piece beside the receiver keeps its position to ε of itself.
            let (r1, h1, e, h2) = if a_in && b_in {
                (ra, ha, e, hb)
            } else if a_in {
                (ra, ha, e * (ha / (ha - hb)), 0.0)
            } else {
                let piece = e * (hb / (hb - ha));
                (rb - piece, 0.0, piece, hb)
            };
            let d = arc::<M>(unit, r1, h1, e, h2)?;
            sum.add(d);
            mass += d.abs();
        }
        (a, ra, ha) = (b, rb, hb);
    }
    let sum = sum.value();
    (sum > 0.0 && mass <= MASS_RATIO * sum).then_some(sum)
}

/// Gauss–Legendre nodes and weights on `[0, 1]`, six points: exact for
/// polynomials of degree 11.
pub(crate) const NODES: [(f32, f32); 6] = [
    (0.033_765_24, 0.085_662_25),
    (0.169_395_3, 0.180_380_79),
    (0.380_690_4, 0.233_956_97),
    (0.619_309_6, 0.233_956_97),
    (0.830_604_7, 0.180_380_79),
    (0.966_234_76, 0.085_662_25),
];

/// `D = ∫ ẑ² dφ` along the arc from `r1` to `r1 + e` (heights `h1`, `h2`
/// above the tangent plane of unit normal `n`), signed by the direction of
/// the azimuth; `None` when the arc rises above 30° or passes too close to
/// the receiver for the rule.
///
/// Along the chord `r(t) = r1 + t e` the height is exactly linear,
/// `h(t) = h1 + t (h2 − h1)`, and `dφ/dt = P / Q` with `P = n · (r1 × e)`
/// and `Q = |r|² − h²` the horizontal distance squared, so
///
/// ```text
/// D = P ∫₀¹ h² / (|r|² (|r|² − h²)) dt
/// ```
///
/// a positive integrand without cancellation, integrated by Gauss–Legendre
/// on pieces each seen under at most about 0.8 rad (its poles, where the
/// chord's line meets the receiver or its vertical, stay far enough for
/// six points to reach `f32` precision).
#[inline]
fn arc<M: Backend>(n: Vec3, r1: Vec3, h1: f32, e: Vec3, h2: f32) -> Option<f32> {
    if h1 == 0.0 && h2 == 0.0 {
        return Some(0.0);
    }
    // The moment from the edge vector: a short piece keeps its digits.
    let c = r1.cross(e);
    let k = frame_length::<M>(c);
    if !(k > 0.0) {
        return None;
    }
    let p = n.dot(c);
    let dh = h2 - h1;
    let r2 = r1 + e;
    let (l1, l2) = (frame_length::<M>(r1), frame_length::<M>(r2));
    let rising = dh * l1 * l1 > h1 * r1.dot(e);
    let falling = dh * l2 * l2 < h2 * r2.dot(e);
    let top = if rising && falling {
        frame_length::<M>(r1 * dh - e * h1) / k
    } else {
        (h1 / l1).max(h2 / l2)
    };
    if !(top <= MAX_ELEVATION) {
        return None;
    }
    // The integrand's poles nearest the chord lie `|r1 × e| / |e|²` (in
    // units of t) off its line, at the receiver's foot on it: pieces of at
    // most 1.1 times that keep six points at f32 precision.
    let reach = 0.9 * e.length_squared() / k;
    let pieces: u8 = if reach <= 1.0 {
        1
    } else if reach <= 2.0 {
        2
    } else if reach <= 3.0 {
        3
    } else if reach <= 4.0 {
        4
    } else {
        return None;
    };
    let step = 1.0 / f32::from(pieces);
    let mut integral = 0.0_f32;
    for piece in 0..pieces {
        let t0 = f32::from(piece) * step;
        let mut part = 0.0_f32;
        for &(x, w) in &NODES {
            let t = t0 + x * step;
            let r = r1 + e * t;
            let h = h1 + dh * t;
            let r2 = r.length_squared();
            let h2 = h * h;
            part += w * (h2 / (r2 * (r2 - h2)));
        }
        integral += part;
    }
    let d = p * integral * step;
    d.is_finite().then_some(d)
}
