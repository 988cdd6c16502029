//! The exact form factor from a differential area to a disk, clipped to
//! the receiver's tangent plane.
//!
//! A disk wholly in front of the tangent plane has a closed form (the
//! integral of Lambert's contour around the whole rim), written here
//! without its cancelling difference; in the common case (ordinary scales,
//! well-conditioned heights, the disk clearly clear of the tangent plane)
//! it is evaluated in `f32`. Every other case goes to one careful path,
//! in `f64` on x86-64 and AArch64 and in double-`f32` elsewhere (pairs of
//! `f32`, about 44 bits, from error-free sums and products: a core without
//! double precision runs it on its `f32` unit, and no software `f64` is
//! linked): the whole disk's closed form again, or for a disk
//! straddling the plane the visible circular segment, one of two ways:
//!
//! - for a disk that is not small against its distance, Lambert's contour
//!   integral over the visible arc in closed form (its three terms — the
//!   constant, `cos` and `sin` parts of a rational function of the rim
//!   angle — as an angle, an angle difference and a `log1p`, each written so
//!   that nothing divides by a vanishing quantity) plus the chord, which
//!   lies in the tangent plane and contributes exactly the angle it
//!   subtends. Its arc and chord terms cancel by up to a factor of about
//!   `|c| / R` (and more in the near field): `f64` or double-`f32` keeps
//!   that below the `f32` result's rounding;
//! - for a small disk (radius at most 1/16 of the distance), or a thin
//!   segment (half-chord at most 1/16 of its distance) of a disk at least
//!   four radii away, the area
//!   integral of the kernel over the smaller of the two segments, whose
//!   integrand has one sign, by a fixed 6 × 4-point Gauss rule after a
//!   substitution that removes the rim's square-root singularity; when the
//!   visible segment is the larger one, the whole disk's closed form plus
//!   the hidden segment's magnitude. Nothing cancels there, and the rule
//!   runs in `f32` from the careful geometry.
//!
//! Sources: Lambert's contour integral (J. H. Lambert, *Photometria*,
//! 1760), e.g. in M. F. Modest, *Radiative Heat Transfer*, ch. 4; the
//! element-to-disk closed forms in J. R. Howell's catalogue of
//! configuration factors (element to parallel coaxial and offset disks).

#[cfg(not(any(target_arch = "x86_64", target_arch = "aarch64")))]
use crate::compensated::F2;
use crate::compensated::{Wide, difference};
use crate::error::Error;
use crate::math::{Backend, Libm};
use crate::point_to_polygon::unit_interval;
use crate::scale::{exponent_of, mul_pow2};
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
///   X = (R − ρ)(R + ρ) − δ²,  Y = X + S  (X ≥ 0),  Y = 4 R² δ² / (S − X)  (X < 0)
///
/// straddling (|z_c| < R s): the visible circular segment, by Lambert's
///   contour F = (1/2π) ∮ n̂ · (dr × r) / |r|² over its arc and chord
///   (the chord, in the tangent plane, gives the angle it subtends), or
///   for R ≤ |c|/16 by a Gauss rule on the smaller segment's area
/// ```
///
/// Coaxial and parallel (`ρ = 0`, `μ = 1`) this is Howell's
/// `R² / (R² + h²)`.
///
/// # Which disk function to use
///
/// Use this function for the form factor of a real disk — round
/// luminaires, ports and openings — at any size, distance and orientation,
/// a disk straddling the receiver's horizon included. It costs less than
/// [`point_to_disk`](crate::point_to_disk) for a disk wholly in front (387
/// against 792 instructions per call, callgrind, on the accuracy report's
/// `xdisk-front` cases, x86-64) and about the same for straddling ones
/// (1056 against 1169), measured by
/// `examples/accuracy/scripts/disk_bench.sh`.
/// [`point_to_disk`](crate::point_to_disk) is the seed's approximation
/// `A cos θr cos θs / (π d² + A)`, exact only on the axis of a parallel
/// disk and unable to clip: keep it where the disk is a stand-in for a small piece of
/// a larger source, as when each ray of a ray tracer samples a small disk
/// ([`point_to_polygon_disks`](crate::point_to_polygon_disks)), and for
/// [`point_to_disk_visible`](crate::point_to_disk_visible)'s one
/// visibility query per disk.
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
/// plane (touching it from behind included), and for `radius == 0.0`.
///
/// # Errors
///
/// [`Error::NonFinite`] for a NaN or infinite input (the radius included),
/// then [`Error::NegativeRadius`] for a negative radius, then
/// [`Error::ZeroNormal`] for a zero normal.
///
/// # Accuracy
///
/// Against a 256-bit reference on the same `f32` inputs (Lambert's contour
/// in its plain closed form; `examples/accuracy`, families `xdisk-*`,
/// `report --short --check-goals --family xdisk-…`, on x86-64): disks
/// wholly in front, median 0.44 ulp, at most 8.4 ulp (5000 cases; every
/// case within a sixteenth of `8 floor + 64 (ulp + 2⁻²⁴)`); straddling
/// disks near, far and tiny (radius down to 1e-6 of the distance), medians
/// 0.25, 0.31 and 0.41 ulp, at most 0.50, 3.5 and 3.9 ulp (2000 cases
/// each); receivers grazing the disk's plane or disks grazing the tangent
/// plane (1e-6…1e-2), median 0.26, at most 5.2 ulp: the plain path hands
/// grazing poses to the careful one, so the `ε / cos` growth of an `f32`
/// formulation does not appear. The careful path runs in `f64` on x86-64
/// and AArch64 and in double-`f32` elsewhere (Cortex-M): the two agree
/// within 4 ulp on 20 000 random poses (`cargo test --lib
/// point_to_disk_exact`). Dark poses give exactly 0. Checked against an `f64` area
/// quadrature of the clipped disk (itself checked against Howell's coaxial
/// and offset closed forms) by `tests/point_to_disk_exact.rs`.
///
/// # Cost on cores without double precision
///
/// No `f64` on targets other than x86-64 and AArch64: there the careful
/// path (straddling disks, grazing or extreme poses) is double-`f32`
/// arithmetic on the `f32` unit, with the fused multiply-add for its
/// error-free products where the core has one. On a core without any FPU
/// (Cortex-M0) it costs more instructions than the soft `f64` it replaces.
/// `bash .ci/cortex-m.sh` measures its flash and instructions per call on
/// a Cortex-M4F and M0 (`docs/firmware.md`, "Budgets (issue 17)").
#[inline]
pub fn point_to_disk_exact(
    receiver: Vec3,
    receiver_normal: Vec3,
    center: Vec3,
    disk_normal: Vec3,
    radius: f32,
) -> Result<f32, Error> {
    // Every input finite: `x · 0` is 0 for finite `x`, NaN otherwise.
    let zero = receiver * 0.0 + receiver_normal * 0.0 + center * 0.0 + disk_normal * 0.0;
    if !(zero.x + zero.y + zero.z + radius * 0.0 == 0.0) {
        return Err(Error::NonFinite);
    }
    if radius < 0.0 {
        return Err(Error::NegativeRadius);
    }
    if receiver_normal == Vec3::ZERO || disk_normal == Vec3::ZERO {
        return Err(Error::ZeroNormal);
    }
    if radius == 0.0 {
        return Ok(0.0);
    }
    match plain(receiver, receiver_normal, center, disk_normal, radius) {
        Some(f) => Ok(f),
        None => Ok(careful(
            receiver,
            receiver_normal,
            center,
            disk_normal,
            radius,
        )),
    }
}

/// Whether a squared length lies in `[2^-2b, 2^2b]`, compared on the bits
/// (non-negative floats order as their bits).
#[inline]
fn in_range(x2: f32, b: u32) -> bool {
    let bits = x2.to_bits();
    let lo = (127 - 2 * b) << 23;
    let hi = (127 + 2 * b) << 23;
    bits.wrapping_sub(lo) <= hi - lo
}

/// `a · b` when well conditioned (its terms' magnitudes sum to at most
/// twice the result, so the rounding of the products, of the sum and of
/// the separation itself stays a few ε of it), else `None`.
#[inline]
fn conditioned_dot(a: Vec3, b: Vec3) -> Option<f32> {
    let (x, y, z) = (a.x * b.x, a.y * b.y, a.z * b.z);
    let s = x + y + z;
    (s.abs() * 2.0 >= x.abs() + y.abs() + z.abs()).then_some(s)
}

/// The whole disk's closed form in `f32` for the common case: inputs of
/// ordinary size, the disk clearly in front of or behind the tangent plane,
/// the receiver clearly off the disk's plane, both heights well
/// conditioned. `None` hands the case to [`careful`].
#[inline]
fn plain(receiver: Vec3, nv: Vec3, center: Vec3, mv: Vec3, r: f32) -> Option<f32> {
    let c = center - receiver;
    let (c2, n2, m2, r2) = (
        c.length_squared(),
        nv.length_squared(),
        mv.length_squared(),
        r * r,
    );
    if !(in_range(c2, 15) && in_range(r2, 15) && in_range(n2, 20) && in_range(m2, 20)) {
        return None;
    }
    let dm = conditioned_dot(c, mv)?;
    if dm >= 0.0 {
        // The receiver behind the disk's plane or in it (the sign of a
        // well-conditioned product is exact).
        return Some(0.0);
    }
    let dn = conditioned_dot(c, nv)?;
    // s² = |n × m|² / (|n|² |m|²), compared as z_c² against R² s².
    let q2 = nv.cross(mv).length_squared();
    let zc2 = dn * dn * m2;
    let rs2 = r2 * q2;
    // A margin of 2⁻¹⁰ on either side: near-tangent disks go the careful
    // way, which decides with the exact separation.
    if zc2 * (1.0 - 1.0 / 1024.0) <= rs2 {
        return None;
    }
    if dn < 0.0 {
        return Some(0.0);
    }
    // The receiver not grazing the disk's plane: δ ≥ 2⁻¹⁰ |c|.
    let dm2 = dm * dm;
    if dm2 * 1_048_576.0 < c2 * m2 {
        return None;
    }
    // Three square roots: δ² = dm² / |m|², ρ = |c × m| / |m|,
    // δ z_c = −dm dn / (|n| |m|), μ = −n·m / (|n| |m|).
    let im2 = 1.0 / m2;
    let k = 1.0 / Libm::sqrt(n2 * m2);
    let rho = Libm::sqrt(c.cross(mv).length_squared() * im2);
    let mu = -nv.dot(mv) * k;
    Some(unit_interval(whole32(
        rho,
        dm2 * im2,
        -dm * dn * k,
        mu,
        r,
        c2,
    )))
}

/// The whole disk's closed form in `f32` (see [`point_to_disk_exact`]),
/// from `ρ`, `δ²`, `δ z_c`, `μ`, `R` and `|c|²`: `S = L₋ L₊` as one square
/// root of the product.
#[inline]
fn whole32(rho: f32, d2: f32, dz: f32, mu: f32, r: f32, c2: f32) -> f32 {
    let s = Libm::sqrt(((rho - r) * (rho - r) + d2) * ((rho + r) * (rho + r) + d2));
    let x = (r - rho) * (r + rho) - d2;
    let y = if x >= 0.0 {
        x + s
    } else {
        4.0 * r * r * d2 / (s - x)
    };
    r * r * (mu * y + 2.0 * dz) / (s * (c2 + r * r + s))
}

/// Every case the plain path leaves (straddling disks, grazing receivers,
/// extreme scales, ill-conditioned heights), in the arithmetic
/// [`Careful`] where the terms cancel and in `f32` where they do not: for
/// double-`f32` the positions and the radius scaled by powers of two to
/// about 1 (so no square over- or underflows) and the separation exact
/// ([`difference`]); the unit normals, heights and lengths in `Careful`;
/// the straddling closed form keeps its 44 (double-`f32`) or 53 bits less
/// the cancellation between its arc and chord terms (a factor of about
/// `|c| / R`), far below `f32` rounding; the small disk's Gauss rule, whose
/// integrand has one sign, in `f32` from scale-free ratios.
#[cold]
#[inline(never)]
fn careful(receiver: Vec3, nv: Vec3, center: Vec3, mv: Vec3, radius: f32) -> f32 {
    careful_in::<Careful>(receiver, nv, center, mv, radius)
}

/// The careful path's arithmetic: `f64` where the core has double
/// precision in hardware (x86-64, AArch64: the hosts), double-`f32`
/// ([`F2`](crate::compensated::F2)) everywhere else (Cortex-M, RISC-V…), so no software double
/// precision is ever linked. One implementation, [`careful_in`], for both;
/// the host tests run it in both (`tests` below, and the `vectors` binary
/// of `examples/cortex-m` runs the `F2` one on the target).
#[cfg(any(target_arch = "x86_64", target_arch = "aarch64"))]
type Careful = f64;
#[cfg(not(any(target_arch = "x86_64", target_arch = "aarch64")))]
type Careful = F2;

/// [`careful`] in the arithmetic `T`.
#[inline]
fn careful_in<T: Wide>(receiver: Vec3, nv: Vec3, center: Vec3, mv: Vec3, radius: f32) -> f32 {
    let (c, radius) = if T::NARROW {
        // Scaled twice by powers of two (exactly): the positions below 2,
        // then their exact separation and the radius to about 1.
        let big = max3(center.max_abs(), receiver.max_abs(), radius);
        let e = exponent_of(big);
        let (ch, cl) = difference(center.scaled_by_pow2(-e), receiver.scaled_by_pow2(-e));
        let radius = mul_pow2(radius, -e);
        let e = exponent_of(max3(ch.max_abs(), radius, 0.0));
        let (ch, cl) = (ch.scaled_by_pow2(-e), cl.scaled_by_pow2(-e));
        (W3::<T>::split(ch, cl), mul_pow2(radius, -e))
    } else {
        // f64: the separation exact (or within 2⁻⁵³ of the larger), and no
        // square of an f32 over- or underflows.
        let (p, q) = (
            W3::<T>::split(center, Vec3::ZERO),
            W3::<T>::split(receiver, Vec3::ZERO),
        );
        (p.add(q.scale(T::of(-1.0))), radius)
    };
    if !(radius > 0.0) {
        return 0.0;
    }
    let n = W3::unit(nv);
    let m = W3::unit(mv);
    let delta = -c.dot(m);
    let r = T::of(radius);
    if !(delta.lead() > 0.0) {
        return 0.0;
    }
    let zc = c.dot(n);
    let q = n.cross(m);
    let s = q.dot(q).sqrt();
    let rs = r * s;
    let disk = Disk::new(c, n, m, delta, zc, r);
    let f = if (zc - rs).lead() >= 0.0 {
        disk.whole()
    } else if (zc + rs).lead() <= 0.0 {
        T::of(0.0)
    } else {
        // Straddling (so s > 0): b along the chord, a the steepest ascent
        // of height in the disk's plane (n·a = s).
        let b = q.scale(T::of(1.0) / s);
        let a = m.cross(b);
        let xi0 = -zc / rs;
        // The Gauss rule where the smaller segment is small against its
        // distance: a small disk (R ≤ |c| / 16), or a thin segment of a
        // disk at least 4 R away, its half-chord w = R √(1 − ξ₀²) at most
        // 1/16 of the distance of its midpoint c + ξ₀ R a (where the arc
        // and chord terms cancel by far more than |c| / R).
        // In units of |c|² (scale-free): u = R² / |c|².
        let rc = r / disk.c2;
        let (x, u) = (xi0.lead(), (rc * r).lead());
        let w2 = u * (1.0 - x) * (1.0 + x);
        let mid2 = 1.0 + 2.0 * x * (rc * c.dot(a)).lead() + u * x * x;
        if u * 256.0 <= 1.0 || (u * 16.0 <= 1.0 && w2 * 256.0 <= mid2) {
            disk.small_segment(a, b, s, xi0)
        } else {
            disk.arc_and_chord(a, b, xi0)
        }
    };
    unit_interval(f.to_f32())
}

/// The largest of three non-negative numbers (NaN-free here).
#[inline]
fn max3(a: f32, b: f32, c: f32) -> f32 {
    let m = if a > b { a } else { b };
    if c > m { c } else { m }
}

/// A vector of double-`f32` numbers, for [`careful`].
#[derive(Clone, Copy)]
#[repr(C)]
struct W3<T> {
    x: T,
    y: T,
    z: T,
}

impl<T: Wide> W3<T> {
    /// `hi + lo`, componentwise.
    #[inline]
    fn split(hi: Vec3, lo: Vec3) -> W3<T> {
        // `T::split` adds the parts: exact for `F2` when `lo` is a
        // difference's error, within 2⁻⁵³ for `f64`.
        W3 {
            x: T::split(hi.x, lo.x),
            y: T::split(hi.y, lo.y),
            z: T::split(hi.z, lo.z),
        }
    }
    /// `v / |v|` for a finite non-zero `v` (scaled by a power of two
    /// first, so its square neither over- nor underflows).
    #[inline]
    fn unit(v: Vec3) -> W3<T> {
        let v = if T::NARROW {
            v.scaled_by_pow2(-exponent_of(v.max_abs()))
        } else {
            v
        };
        let l2 = T::product(v.x, v.x) + T::product(v.y, v.y) + T::product(v.z, v.z);
        let inv = T::of(1.0) / l2.sqrt();
        W3 {
            x: T::of(v.x) * inv,
            y: T::of(v.y) * inv,
            z: T::of(v.z) * inv,
        }
    }
    #[cfg_attr(target_arch = "arm", inline(never))]
    #[cfg_attr(not(target_arch = "arm"), inline)]
    fn add(self, o: W3<T>) -> W3<T> {
        W3 {
            x: self.x + o.x,
            y: self.y + o.y,
            z: self.z + o.z,
        }
    }
    #[cfg_attr(target_arch = "arm", inline(never))]
    #[cfg_attr(not(target_arch = "arm"), inline)]
    fn scale(self, k: T) -> W3<T> {
        W3 {
            x: self.x * k,
            y: self.y * k,
            z: self.z * k,
        }
    }
    #[cfg_attr(target_arch = "arm", inline(never))]
    #[cfg_attr(not(target_arch = "arm"), inline)]
    fn dot(self, o: W3<T>) -> T {
        self.x * o.x + self.y * o.y + self.z * o.z
    }
    #[cfg_attr(target_arch = "arm", inline(never))]
    #[cfg_attr(not(target_arch = "arm"), inline)]
    fn cross(self, o: W3<T>) -> W3<T> {
        W3 {
            x: self.y * o.z - self.z * o.y,
            y: self.z * o.x - self.x * o.z,
            z: self.x * o.y - self.y * o.x,
        }
    }
}

/// A disk seen from the receiver at the origin, in the arithmetic `T`.
struct Disk<T> {
    /// Centre, and its squared distance.
    c: W3<T>,
    c2: T,
    /// Unit normals of the receiver and the disk.
    n: W3<T>,
    m: W3<T>,
    /// `δ`, `z_c`, `R`, `μ = −n·m`.
    delta: T,
    zc: T,
    r: T,
    mu: T,
    /// `c + δ m`, the foot-to-centre vector in the disk's plane, and its
    /// length `ρ`.
    cp: W3<T>,
    rho: T,
}

impl<T: Wide> Disk<T> {
    #[inline]
    fn new(c: W3<T>, n: W3<T>, m: W3<T>, delta: T, zc: T, r: T) -> Disk<T> {
        let cm = c.cross(m);
        Disk {
            c,
            c2: c.dot(c),
            n,
            m,
            delta,
            zc,
            r,
            mu: -n.dot(m),
            cp: c.add(m.scale(delta)),
            rho: cm.dot(cm).sqrt(),
        }
    }

    /// `(L₋, L₊, S, A)`.
    #[inline]
    fn lengths(&self) -> (T, T, T, T) {
        let (rho, r, d) = (self.rho, self.r, self.delta);
        let lm = ((rho - r) * (rho - r) + d * d).sqrt();
        let lp = ((rho + r) * (rho + r) + d * d).sqrt();
        (lm, lp, lm * lp, self.c2 + r * r)
    }

    /// The whole disk's signed form factor (its closed form).
    #[inline(never)]
    fn whole(&self) -> T {
        let (_, _, s, a) = self.lengths();
        let (r, d, rho) = (self.r, self.delta, self.rho);
        let x = (r - rho) * (r + rho) - d * d;
        let y = if x.lead() >= 0.0 {
            x + s
        } else {
            (r * d).scale(2.0) * (r * d).scale(2.0) / (s - x)
        };
        r * r * (self.mu * y + (d * self.zc).scale(2.0)) / (s * (a + s))
    }

    /// A straddling disk by Lambert's contour over the visible arc and
    /// the chord.
    fn arc_and_chord(&self, a: W3<T>, b: W3<T>, xi0: T) -> T {
        let (r, d) = (self.r, self.delta);
        let one = T::of(1.0);
        let (lm, lp, s, big_a) = self.lengths();
        // Rim parameter t from e1, the rim point nearest the receiver's
        // foot: |x(t)|² = A − B cos t.
        let e1 = if self.rho.lead() > 0.0 {
            self.cp.scale(-one / self.rho)
        } else {
            a
        };
        let e2 = self.m.cross(e1);
        let (ct, st) = (a.dot(e1), a.dot(e2));
        let sp = ((one - xi0) * (one + xi0)).sqrt();
        let bb = (r * self.rho).scale(2.0);
        // The visible arc is t_n ± ψ₀ with cos t_n = ct, cos ψ₀ = ξ₀.
        // J0 = ∫ dt / (A − B cos t) = Δθ / S (Kepler's anomaly map).
        let dtheta = T::atan2(s * sp, big_a * xi0 - bb * ct).scale(2.0);
        let j0 = dtheta / s;
        // J1 = ∫ cos t / (A − B cos t) = (Δθ − Δt) / B + B Δθ / (S (A + S)),
        // with (Δθ − Δt) / 2 = atan2(Im, Re) and Im ∝ B.
        let lsum = lp + lm;
        let dl = bb.scale(2.0) / lsum;
        let ss = (xi0 - ct).scale(0.5);
        let im_b = (sp * (lm * ct - dl * ss)).scale(2.0) / lsum;
        let im = im_b * bb;
        let re = lm * lm + lm * dl * (one - ct * xi0) + dl * dl * ss * xi0;
        let ratio = if im.is_zero() {
            one / re
        } else {
            T::atan2(im, re) / im
        };
        let j1 = im_b.scale(2.0) * ratio + bb * dtheta / (s * (big_a + s));
        // J2 = ∫ sin t / (A − B cos t) = ln(|x₂|² / |x₁|²) / B.
        let x1 = big_a - bb * (ct * xi0 + st * sp);
        let g = (st * sp).scale(2.0) / x1;
        let bg = bb * g;
        let j2 = g * if bg.is_zero() { one } else { T::log1p(bg) / bg };
        let (a1, a2) = (self.n.dot(e1), self.n.dot(e2));
        let arc = r * r * self.mu * j0 - r * (self.rho * self.mu + d * a1) * j1 - r * d * a2 * j2;
        // The chord, from x(t_n + ψ₀) back to x(t_n − ψ₀), in the tangent
        // plane: the signed angle it subtends.
        let mid = self.c.add(a.scale(r * xi0));
        let w = r * sp;
        let chord = T::atan2(
            (w * self.n.dot(b.cross(mid))).scale(2.0),
            mid.dot(mid) - w * w,
        );
        (arc + chord) * T::INV_TAU
    }

    /// A small straddling disk by a Gauss rule on the smaller segment's
    /// area, whose integrand has one sign (the arc and chord terms would
    /// each be about `|c| / R` times larger than the result): in `f32`,
    /// from the double-`f32` geometry.
    fn small_segment(&self, a: W3<T>, b: W3<T>, s: T, xi0: T) -> T {
        // Segment {ξ ≥ ξ₁} along a' (the visible one for ξ₀ ≥ 0, else the
        // hidden one, mirrored).
        let visible = xi0.lead() >= 0.0;
        let (ap, xi1) = if visible {
            (a, xi0)
        } else {
            (a.scale(-T::of(1.0)), -xi0)
        };
        let hh = T::of(1.0) - xi1;
        let h = hh.to_f32();
        // Scale-free ratios (no f32 under- or overflow at any scale).
        let rc = self.r / self.c2;
        let alpha = (rc * self.c.dot(ap)).scale(2.0).to_f32();
        let beta = (rc * self.c.dot(b)).scale(2.0).to_f32();
        let u00 = (rc * self.r).to_f32();
        let sh = Libm::sqrt(h);
        // ξ = 1 − h w², η = w √h √(2 − h w²) v; the integrand is even in w.
        let mut sum = 0.0;
        for (&wi, &wwi) in W_NODES.iter().zip(W_WEIGHTS.iter()) {
            let hw2 = h * wi * wi;
            let root = Libm::sqrt(2.0 - hw2);
            let eta = wi * sh * root;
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
        // The prefactor in double-`f32`: a dozen factors, whose `f32`
        // roundings would add up to several ulp.
        let rc = self.r / self.c2;
        let seg = T::product(sum, 2.0 / core::f32::consts::PI)
            * (s * self.delta)
            * (rc * rc * self.r)
            * (hh * hh * hh.sqrt());
        if visible { seg } else { self.whole() + seg }
    }
}

/// Positive nodes and weights of the 12-point Gauss–Legendre rule on
/// `[−1, 1]` (for an even integrand on `[0, 1]`).
const W_NODES: [f32; 6] = [
    0.981_560_6,
    0.904_117_3,
    0.769_902_7,
    0.587_317_97,
    0.367_831_5,
    0.125_233_41,
];
const W_WEIGHTS: [f32; 6] = [
    0.047_175_336,
    0.106_939_33,
    0.160_078_33,
    0.203_167_43,
    0.233_492_54,
    0.249_147_05,
];
/// Positive nodes and weights of the 4-point Gauss–Legendre rule.
const V_NODES: [f32; 2] = [0.861_136_3, 0.339_981_04];
const V_WEIGHTS: [f32; 2] = [0.347_854_84, 0.652_145_17];

#[cfg(all(test, any(target_arch = "x86_64", target_arch = "aarch64")))]
mod tests {
    use super::*;
    use crate::compensated::F2;

    /// The careful path in the firmware's arithmetic (double-`f32`)
    /// against the same code in `f64` on the host, on random poses of every
    /// kind (in front, straddling, behind; radius 1e-6…10 of the distance,
    /// the receiver at any height over the disk's plane): within 4 ulp of
    /// the `f64` result (plus `2⁻⁴⁰` absolute, where the thinnest segments'
    /// cancellation eats the double-`f32` digits), so the accuracy report's
    /// host figures stand for the firmware too.
    #[test]
    fn double_f32_agrees_with_f64() {
        let mut x: u64 = 0x2545_f491_4f6c_dd1d;
        let mut u = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 11) as f32 / (1u64 << 53) as f32
        };
        let dir = |u: &mut dyn FnMut() -> f32| loop {
            let v = Vec3::new(2.0 * u() - 1.0, 2.0 * u() - 1.0, 2.0 * u() - 1.0);
            let l = v.length_squared();
            if l > 1e-3 && l <= 1.0 {
                return v;
            }
        };
        let (mut worst, mut nonzero) = (0.0_f64, 0);
        for _ in 0..20_000 {
            let p = dir(&mut u);
            let n = dir(&mut u);
            let m = dir(&mut u);
            let d = 0.05 + 5.0 * u();
            let c = p + dir(&mut u) * d;
            let r = d * libm::powf(10.0, -6.0 * u() + 1.0);
            let a = careful_in::<F2>(p, n, c, m, r);
            let b = careful_in::<f64>(p, n, c, m, r);
            let ulp = f64::from(f32::EPSILON) * f64::from(b.abs()).max(1e-38);
            let err = (f64::from(a) - f64::from(b)).abs();
            assert!(
                err <= 4.0 * ulp + 2f64.powi(-40),
                "{a:e} vs {b:e}: {p:?} {n:?} {c:?} {m:?} {r:e}"
            );
            if b > 0.0 {
                nonzero += 1;
                worst = worst.max(err / ulp);
            }
        }
        // Most poses have a value (and the test would catch a path that
        // returned 0 for both).
        assert!(nonzero > 5_000, "{nonzero}");
        assert!(worst < 4.0, "{worst}");
    }
}
