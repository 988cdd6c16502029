//! The exact form factor from a differential area to a disk, clipped to
//! the receiver's tangent plane.
//!
//! A disk wholly in front of the tangent plane has a closed form (the
//! integral of Lambert's contour around the whole rim), written here
//! without its cancelling difference. A disk straddling the plane is cut
//! to a circular segment; its form factor is computed one of two ways:
//!
//! - for a disk that is not small against its distance, Lambert's contour
//!   integral over the visible arc in closed form (its three terms — the
//!   constant, `cos` and `sin` parts of a rational function of the rim
//!   angle — as an angle, an angle difference and a `log1p`, each written so
//!   that nothing divides by a vanishing quantity) plus the chord, which
//!   lies in the tangent plane and contributes exactly the angle it
//!   subtends;
//! - for a small disk (radius at most 1/16 of the distance), the area
//!   integral of the kernel over the smaller of the two segments, whose
//!   integrand has one sign, by a fixed 6 × 4-point Gauss rule after a
//!   substitution that removes the rim's square-root singularity; when the
//!   visible segment is the larger one, the whole disk's closed form plus
//!   the hidden segment's magnitude. Nothing cancels there: the contour's
//!   arc and chord terms would each be `R/d` times larger than the result.
//!
//! Sources: Lambert's contour integral (J. H. Lambert, *Photometria*,
//! 1760), e.g. in M. F. Modest, *Radiative Heat Transfer*, ch. 4; the
//! element-to-disk closed forms in J. R. Howell's catalogue of
//! configuration factors (element to parallel coaxial and offset disks).

use core::f32::consts::PI;

use crate::error::Error;
use crate::math::{Backend, Libm, log1p_ratio};
use crate::point_to_point::Separation;
use crate::point_to_polygon::unit_interval;
use crate::scale::{direction, mul_pow2};
use crate::vec3::Vec3;

/// The exact form factor from a differential receiver to a one-sided disk,
/// clipped to the receiver's tangent plane.
///
/// ```text
/// F = (1/π) ∫_disk max(0, cos θr) · cos θs / r² dA
///
/// wholly in front (z_c ≥ R s):
///   F = R² (μ Y + 2 δ z_c) / (S (A + S))
///   c = center − receiver,  δ = −c·m̂,  z_c = c·n̂,  μ = −n̂·m̂,  s = |n̂ × m̂|
///   ρ = |c × m̂|,  L∓ = √((ρ ∓ R)² + δ²),  S = L₋ L₊,  A = |c|² + R²
///   X = R² − |c|²,  Y = X + S  (X ≥ 0),  Y = 4 R² δ² / (S − X)  (X < 0)
///
/// straddling (|z_c| < R s): the visible circular segment, by Lambert's
///   contour F = (1/2π) ∮ n̂ · (dr × r) / |r|² over its arc and chord
///   (the chord, in the tangent plane, gives the angle it subtends), or
///   for R ≤ |c|/16 by a Gauss rule on the segment's area
/// ```
///
/// Coaxial and parallel (`ρ = 0`, `μ = 1`) this is Howell's
/// `R² / (R² + h²)`.
///
/// # Which disk function to use
///
/// This function is the form factor of a whole disk, any size, distance and
/// orientation: use it for round luminaires, ports and openings. The seed's
/// [`point_to_disk`](crate::point_to_disk) approximation (`A cos θr cos θs
/// / (π d² + A)`) costs about the same when the disk is wholly in front but
/// is exact only on the axis of a parallel disk and cannot clip; keep it
/// for disks that are small against their distance, as when each ray of a
/// ray tracer stands for a small disk of the source.
///
/// # Conventions
///
/// `receiver_normal` points into the receiving hemisphere; `disk_normal`
/// points out of the disk's emitting face (the disk is one-sided); neither
/// needs unit length. `radius` is in the units of the positions.
///
/// # Domain and range
///
/// Any finite input; the result is in `[0, 1]`. It is exactly `0.0` when
/// the receiver is behind the disk's plane or in it (the receiver at the
/// disk's centre included), when the disk is wholly behind the tangent
/// plane (on it counts as behind), and for `radius == 0.0`.
///
/// # Errors
///
/// [`Error::NonFinite`] for a NaN or infinite input (the radius included),
/// [`Error::NegativeRadius`] for a negative radius, [`Error::ZeroNormal`]
/// for a zero normal.
///
/// # Accuracy
///
/// Against a 256-bit reference on the same `f32` inputs (`cargo run
/// --release --bin report -- --family disk-front` and the other `disk-*`
/// families in `examples/accuracy`, whose README has the table): the
/// separation is formed exactly and the two heights `δ`, `z_c` by
/// compensated dot products, so the error is a few ulp where the pose is
/// well conditioned. Receivers that graze the disk's plane or see the disk
/// edge-on lose about `ε / cos` of the grazing angle, as the inputs' own
/// rounding does (measured in the `disk-grazing` family).
#[inline]
pub fn point_to_disk_exact(
    receiver: Vec3,
    receiver_normal: Vec3,
    center: Vec3,
    disk_normal: Vec3,
    radius: f32,
) -> Result<f32, Error> {
    if !(receiver.is_finite()
        && receiver_normal.is_finite()
        && center.is_finite()
        && disk_normal.is_finite()
        && radius.is_finite())
    {
        return Err(Error::NonFinite);
    }
    if radius < 0.0 {
        return Err(Error::NegativeRadius);
    }
    let (nd, ln) = direction::<Libm>(receiver_normal).ok_or(Error::ZeroNormal)?;
    let (md, lm) = direction::<Libm>(disk_normal).ok_or(Error::ZeroNormal)?;
    // The receiver at the centre is in the disk's plane: dark.
    let Ok(sep) = Separation::new(receiver, center) else {
        return Ok(0.0);
    };
    // Heights of the receiver over the disk's plane and of the centre over
    // the tangent plane, in the frame where |c| ∈ [1, 2√3).
    let delta = -sep.dot(md) / lm;
    let zc = sep.dot(nd) / ln;
    // Radii beyond 2³⁰ |c| change F by less than (|c| / R)² = 2⁻⁶⁰.
    let r = mul_pow2(radius, sep.k.saturating_neg()).min(1.073_741_8e9);
    if !(delta > 0.0 && r > 0.0) {
        return Ok(0.0);
    }
    let disk = Disk::new(&sep, nd / ln, md / lm, delta, zc, r);
    Ok(unit_interval(disk.form_factor()))
}

/// A disk seen from the receiver at the origin of the scaled frame.
struct Disk {
    /// Centre, and its squared distance.
    c: Vec3,
    c2: f32,
    /// Unit normals of the receiver and the disk.
    n: Vec3,
    m: Vec3,
    /// `δ`, `z_c`, `R`, `μ = −n·m`.
    delta: f32,
    zc: f32,
    r: f32,
    mu: f32,
    /// `c − (c·m) m`, the foot-to-centre vector in the disk's plane, and
    /// its length `ρ`.
    cp: Vec3,
    rho: f32,
}

impl Disk {
    #[inline]
    fn new(sep: &Separation, n: Vec3, m: Vec3, delta: f32, zc: f32, r: f32) -> Disk {
        let c = sep.hi;
        let c2 = c.length_squared() + 2.0 * c.dot(sep.lo);
        let cp = c + m * delta;
        let rho = Libm::sqrt(cp.length_squared());
        Disk {
            c,
            c2,
            n,
            m,
            delta,
            zc,
            r,
            mu: -n.dot(m),
            cp,
            rho,
        }
    }

    /// `(L₋, L₊, S, A)`.
    #[inline]
    fn lengths(&self) -> (f32, f32, f32, f32) {
        let (rho, r, d) = (self.rho, self.r, self.delta);
        let lm = Libm::sqrt((rho - r) * (rho - r) + d * d);
        let lp = Libm::sqrt((rho + r) * (rho + r) + d * d);
        (lm, lp, lm * lp, self.c2 + r * r)
    }

    fn form_factor(&self) -> f32 {
        let q = self.n.cross(self.m);
        let s = Libm::sqrt(q.length_squared());
        let rs = self.r * s;
        if self.zc >= rs {
            return self.whole();
        }
        if self.zc <= -rs {
            return 0.0;
        }
        // Straddling (so s > 0): b along the chord, a the steepest ascent
        // of height in the disk's plane (n·a = s).
        let b = q / s;
        let a = self.m.cross(b);
        let xi0 = -self.zc / rs;
        if self.r * 16.0 <= Libm::sqrt(self.c2) {
            self.small_segment(a, b, s, xi0)
        } else {
            self.arc_and_chord(a, b, xi0)
        }
    }

    /// The whole disk's signed form factor (its closed form).
    #[inline]
    fn whole(&self) -> f32 {
        let (_, _, s, a) = self.lengths();
        let (r, d) = (self.r, self.delta);
        let x = (r - Libm::sqrt(self.c2)) * (r + Libm::sqrt(self.c2));
        let y = if x >= 0.0 {
            x + s
        } else {
            4.0 * r * r * d * d / (s - x)
        };
        r * r * (self.mu * y + 2.0 * d * self.zc) / (s * (a + s))
    }

    /// A straddling disk by Lambert's contour over the visible arc and
    /// the chord.
    #[inline(never)]
    fn arc_and_chord(&self, a: Vec3, b: Vec3, xi0: f32) -> f32 {
        let (r, d) = (self.r, self.delta);
        let (lm, lp, s, big_a) = self.lengths();
        // Rim parameter t from e1, the rim point nearest the receiver's
        // foot: |x(t)|² = A − B cos t.
        let e1 = if self.rho > 0.0 { self.cp * (-1.0 / self.rho) } else { a };
        let e2 = self.m.cross(e1);
        let (ct, st) = (a.dot(e1), a.dot(e2));
        let sp = Libm::sqrt((1.0 - xi0) * (1.0 + xi0));
        let bb = 2.0 * r * self.rho;
        // The visible arc is t_n ± ψ₀ with cos t_n = ct, cos ψ₀ = ξ₀.
        // J0 = ∫ dt / (A − B cos t) = Δθ / S (Kepler's anomaly map).
        let dtheta = 2.0 * Libm::atan2(s * sp, big_a * xi0 - bb * ct);
        let j0 = dtheta / s;
        // J1 = ∫ cos t / (A − B cos t) = (Δθ − Δt) / B + B Δθ / (S (A + S)),
        // with (Δθ − Δt) / 2 = atan2(Im, Re) and Im ∝ B.
        let dl = 2.0 * bb / (lp + lm);
        let ss = 0.5 * (xi0 - ct);
        let im_b = sp * (lm * ct - dl * ss) * (2.0 / (lp + lm));
        let im = im_b * bb;
        let re = lm * lm + lm * dl * (1.0 - ct * xi0) + dl * dl * ss * xi0;
        let ratio = if im == 0.0 {
            1.0 / re
        } else {
            Libm::atan2(im, re) / im
        };
        let j1 = 2.0 * im_b * ratio + bb * dtheta / (s * (big_a + s));
        // J2 = ∫ sin t / (A − B cos t) = ln(|x₂|² / |x₁|²) / B.
        let x1 = big_a - bb * (ct * xi0 + st * sp);
        let g = 2.0 * st * sp / x1;
        let j2 = g * log1p_ratio(bb * g);
        let (a1, a2) = (self.n.dot(e1), self.n.dot(e2));
        let arc = r * r * self.mu * j0 - r * (self.rho * self.mu + d * a1) * j1 - r * d * a2 * j2;
        // The chord, from x(t_n + ψ₀) back to x(t_n − ψ₀), in the tangent
        // plane: the signed angle it subtends.
        let mid = self.c + a * (r * xi0);
        let w = r * sp;
        let chord = Libm::atan2(2.0 * w * self.n.dot(b.cross(mid)), mid.length_squared() - w * w);
        (arc + chord) * (0.5 / PI)
    }

    /// A small straddling disk by a Gauss rule on the smaller segment's
    /// area.
    #[inline(never)]
    fn small_segment(&self, a: Vec3, b: Vec3, s: f32, xi0: f32) -> f32 {
        // Segment {ξ ≥ ξ₁} along a' (the visible one for ξ₀ ≥ 0, else the
        // hidden one, mirrored).
        let (ap, xi1) = if xi0 >= 0.0 { (a, xi0) } else { (-a, -xi0) };
        let h = 1.0 - xi1;
        let (r, c2) = (self.r, self.c2);
        let alpha = 2.0 * r * self.c.dot(ap) / c2;
        let beta = 2.0 * r * self.c.dot(b) / c2;
        let u00 = r * r / c2;
        // ξ = 1 − h w², η = w √h √(2 − h w²) v; the integrand is even in w.
        let mut sum = 0.0;
        for (&wi, &wwi) in W_NODES.iter().zip(W_WEIGHTS.iter()) {
            let hw2 = h * wi * wi;
            let root = Libm::sqrt(2.0 - hw2);
            let eta = wi * Libm::sqrt(h) * root;
            // |x|² / |c|² = 1 + α ξ + β η + (R / |c|)² (ξ² + η²).
            let xi = 1.0 - hw2;
            let u0 = 1.0 + (alpha + u00 * xi) * xi;
            let u1 = beta * eta;
            let u2 = u00 * eta * eta;
            let mut k = 0.0;
            for (&vj, &wvj) in V_NODES.iter().zip(V_WEIGHTS.iter()) {
                let even = u0 + u2 * vj * vj;
                let p = even + u1 * vj;
                let m = even - u1 * vj;
                k += wvj * (1.0 / (p * p) + 1.0 / (m * m));
            }
            sum += wwi * wi * wi * (1.0 - wi * wi) * root * k;
        }
        let seg = sum * (2.0 / PI) * s * self.delta * (r / c2) * (r / c2) * r * h * h * Libm::sqrt(h);
        if xi0 >= 0.0 { seg } else { self.whole() + seg }
    }
}

/// Positive nodes and weights of the 12-point Gauss–Legendre rule on
/// `[−1, 1]` (for an even integrand on `[0, 1]`).
const W_NODES: [f32; 6] = [
    0.981_560_634,
    0.904_117_256,
    0.769_902_674,
    0.587_317_954,
    0.367_831_499,
    0.125_233_409,
];
const W_WEIGHTS: [f32; 6] = [
    0.047_175_336_4,
    0.106_939_326,
    0.160_078_329,
    0.203_167_427,
    0.233_492_537,
    0.249_147_046,
];
/// Positive nodes and weights of the 4-point Gauss–Legendre rule.
const V_NODES: [f32; 2] = [0.861_136_312, 0.339_981_044];
const V_WEIGHTS: [f32; 2] = [0.347_854_845, 0.652_145_155];
