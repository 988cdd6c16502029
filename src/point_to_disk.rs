//! The point-to-disk approximation.

use core::f32::consts::PI;

use crate::error::Error;
use crate::math::{Backend, Libm};
use crate::point_to_point::{Pair, cosines, status};
use crate::scale::{greater, mul_pow2, positive, pow2};
use crate::vec3::Vec3;
use crate::visibility::{Visibility, checked_fraction};

/// The form factor from a differential receiver to a disk, by the
/// point-to-disk approximation.
///
/// ```text
/// F ≈ A · cos θr · cos θs / (π d² + A)
///     d = |center − receiver|,  A = disk area
///     cos θr = n_r · d̂,  cos θs = −n_d · d̂   (both clamped at 0)
/// ```
///
/// Exact for a disk parallel to the receiver and centred on its normal
/// (`F = R² / (R² + h²)`); elsewhere an approximation that treats the disk as
/// seen from its centre. Off axis it can be far off (a unit-radius disk at
/// height 1 and offset 1 gives 0.167 against the exact 0.276), and it does
/// not clip a disk straddling the receiver's tangent plane: use it for disks
/// that are small against their distance, as when each ray of a ray tracer
/// samples a disk of the source ([`point_to_polygon_disks`](crate::point_to_polygon_disks)).
///
/// # Which disk function to use
///
/// For the form factor of a real disk (a round luminaire, port or
/// opening), use [`point_to_disk_exact`](crate::point_to_disk_exact): exact
/// at any size, distance and orientation, clipped to the tangent plane, and
/// cheaper than this function for a disk wholly in front (336 against 800
/// instructions per call on the accuracy report's `xdisk-front` cases,
/// `examples/accuracy/scripts/disk_bench.sh`); this approximation is far
/// off near the disk and off its axis (above) and cannot clip a disk
/// straddling the tangent plane. Keep this one where
/// the disk stands for a small piece of a larger source sampled by rays,
/// with [`point_to_disk_visible`]'s one visibility query per disk.
///
/// # Conventions
///
/// `receiver_normal` points into the receiving hemisphere; `disk_normal`
/// points out of the disk's emitting face. Neither needs unit length. The
/// result is exactly `0.0` when either faces away (or is edge-on), and for
/// `area == 0.0`.
///
/// # Errors
///
/// [`Error::NonFinite`] for a NaN or infinite input (area included),
/// [`Error::NegativeArea`], [`Error::ZeroNormal`], and
/// [`Error::CoincidentPoints`] when the receiver is at the disk's centre.
///
/// # Accuracy
///
/// In `[0, 1]` for every valid input and free of overflow at any scale;
/// against the same formula evaluated exactly on the same inputs, within
/// `16 ulp + 2⁻²⁴` (measured worst 9.3 ulp over the accuracy report's
/// 100 000 cases, and 9.3 ulp at grazing angles, cosines down to 1e-6). As
/// for [`point_to_point`](crate::point_to_point), whose cosine pair it
/// shares: the inputs scaled exactly by powers of two, the cosines by plain
/// `f32` products where well conditioned and by compensated dot products
/// on the exactly formed separation where they cancel, so grazing angles
/// keep the bound. Checked on 10 000 random and grazing poses by
/// `tests/point_to_disk.rs` (`cargo test --release --test point_to_disk --
/// --nocapture`).
#[inline]
pub fn point_to_disk(
    receiver: Vec3,
    receiver_normal: Vec3,
    center: Vec3,
    disk_normal: Vec3,
    area: f32,
) -> Result<f32, Error> {
    disk::<Libm>(receiver, receiver_normal, center, disk_normal, area)
}

/// [`point_to_disk`] times the visible fraction `vis(receiver, center)`
/// that the caller's [`Visibility`] hook reports.
///
/// ```text
/// F ≈ A · cos θr · cos θs · vis(r, s) / (π d² + A)
/// ```
///
/// The hook is asked at most once, and not at all when the geometry alone
/// already gives `0.0` (so a ray is never cast for a disk facing away).
///
/// # Errors
///
/// Those of [`point_to_disk`], and [`Error::InvalidVisibility`] when the
/// hook returns NaN or a value outside `[0, 1]`.
#[inline]
pub fn point_to_disk_visible<V: Visibility + ?Sized>(
    receiver: Vec3,
    receiver_normal: Vec3,
    center: Vec3,
    disk_normal: Vec3,
    area: f32,
    visibility: &mut V,
) -> Result<f32, Error> {
    let f = point_to_disk(receiver, receiver_normal, center, disk_normal, area)?;
    if f == 0.0 {
        return Ok(0.0);
    }
    let v = checked_fraction(visibility.visible_fraction(receiver, center))?;
    Ok(f * v)
}

/// The disk approximation, generic over the math backend.
#[inline]
pub(crate) fn disk<M: Backend>(
    receiver: Vec3,
    receiver_normal: Vec3,
    center: Vec3,
    disk_normal: Vec3,
    area: f32,
) -> Result<f32, Error> {
    let mut p = Pair::ZERO;
    status(cosines(
        &receiver,
        receiver_normal,
        &center,
        disk_normal,
        area,
        &mut p,
    ))?;
    Ok(p.disk::<M>(area))
}

impl Pair {
    /// The disk approximation `cos θr cos θs · A / (π d² + A)` for `area`
    /// measured in the caller's units (the separation being `d' · 2^k`).
    #[inline(never)]
    pub(crate) fn disk<M: Backend>(&self, area: f32) -> f32 {
        if !(positive(self.m) && positive(area)) {
            return 0.0;
        }
        // A / (π d² + A) with ρ = A / d², the true d² being d2 · 2^(2k):
        // ρ / (ρ + π) for small ρ (subnormal ρ stays exact), 1 / (1 + π / ρ)
        // for large ρ (an infinite ρ gives 1). `2^-k` twice (clamped to a
        // normal factor: beyond, ρ is below 2⁻¹²⁰, F below the absolute
        // allowance); scale before dividing when scaling up, after when
        // scaling down, so that neither step underflows (a subnormal area
        // beside a tiny separation) before the other restores the range.
        let f = pow2(self.k.saturating_neg());
        let rho = if greater(f, 1.0) {
            area * f * f / self.d2
        } else {
            area / self.d2 * f * f
        };
        let g = if greater(1.0, rho) {
            rho / (rho + PI)
        } else {
            1.0 / (1.0 + PI / rho)
        };
        // Positive, and at most 1 but for the rounding of the cosines.
        let f = mul_pow2(self.cosines::<M>(), self.e) * g;
        if greater(f, 1.0) { 1.0 } else { f }
    }
}
