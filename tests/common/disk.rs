//! An independent `f64` reference for the exact disk: adaptive
//! Gauss–Legendre quadrature of the kernel over the part of the disk in
//! front of the receiver's tangent plane, in polar coordinates about the
//! disk's centre (no contour, no closed form), and the published closed
//! forms it is checked against.
#![allow(dead_code)]

use core::f64::consts::PI;

use super::oracle::{V3, gauss_legendre};

/// `∫ₐᵇ f` by a 10-point Gauss rule, bisected until the two halves agree
/// with the whole to `tol`.
fn adapt(f: &dyn Fn(f64) -> f64, a: f64, b: f64, tol: f64, depth: u32, rule: &[(f64, f64)]) -> f64 {
    let g = |lo: f64, hi: f64| {
        rule.iter()
            .map(|&(x, w)| w * f(lo + (hi - lo) * x))
            .sum::<f64>()
            * (hi - lo)
    };
    fn go(g: &dyn Fn(f64, f64) -> f64, a: f64, b: f64, whole: f64, tol: f64, depth: u32) -> f64 {
        let m = 0.5 * (a + b);
        let (l, r) = (g(a, m), g(m, b));
        if depth == 0 || (l + r - whole).abs() <= tol.max(1e-12 * (l + r).abs()) {
            return l + r;
        }
        go(g, a, m, l, 0.5 * tol, depth - 1) + go(g, m, b, r, 0.5 * tol, depth - 1)
    }
    go(&g, a, b, g(a, b), tol, depth)
}

/// The exact form factor from a point `p` with normal `n` to a one-sided
/// disk (centre `c`, normal `m` out of its emitting face, radius `radius`),
/// clipped to the tangent plane, by adaptive quadrature of
/// `cos θr cos θs / (π r²)` over the visible area, to a relative tolerance
/// of about `tol` of the whole disk's unclipped kernel mass.
pub fn disk_quadrature_tol(p: V3, n: V3, c: V3, m: V3, radius: f64, tol: f64) -> f64 {
    let (n, m) = (n.unit(), m.unit());
    let cc = c.sub(p);
    let delta = -cc.dot(m);
    if delta <= 0.0 || radius <= 0.0 {
        return 0.0;
    }
    // An in-plane orthonormal basis, unrelated to the receiver.
    let t = if m.x.abs() < 0.6 {
        V3::new(1.0, 0.0, 0.0)
    } else {
        V3::new(0.0, 1.0, 0.0)
    };
    let eu = t.cross(m).unit();
    let ev = m.cross(eu);
    let zc = n.dot(cc);
    let (gu, gv) = (n.dot(eu), n.dot(ev));
    // Kernel at polar (r, φ), times the Jacobian r; heights clamped at 0
    // only by the limits of integration.
    let kernel = |r: f64, phi: f64| {
        let (sn, cs) = phi.sin_cos();
        let x = cc.add(eu.scale(r * cs)).add(ev.scale(r * sn));
        let d2 = x.dot(x);
        n.dot(x) * delta / (PI * d2 * d2) * r
    };
    // The scale of the result, for an absolute tolerance: the unclipped
    // kernel's mass over the disk, bounded by the coaxial value.
    let d2 = cc.dot(cc);
    let mass = (radius * radius / (d2 + radius * radius)).max(1e-300);
    let rule = gauss_legendre(10);
    let inner = |phi: f64, mass: f64| {
        let (sn, cs) = phi.sin_cos();
        let g = gu * cs + gv * sn;
        // Visible r ∈ [0, R] with zc + r g ≥ 0.
        let (lo, hi) = if g > 0.0 {
            ((-zc / g).max(0.0), radius)
        } else if g < 0.0 {
            (0.0, (zc / -g).min(radius))
        } else if zc > 0.0 {
            (0.0, radius)
        } else {
            (0.0, 0.0)
        };
        if hi <= lo {
            return 0.0;
        }
        adapt(&|r| kernel(r, phi), lo, hi, tol * mass * 1e-2, 24, &rule)
    };
    // Break the outer integral where the visible r-range changes form:
    // where g = 0 and where the chord meets the rim.
    let mut cuts = vec![0.0, 2.0 * PI];
    let phi_g = gv.atan2(gu);
    let s = (gu * gu + gv * gv).sqrt();
    for k in [-1.0, 0.0, 1.0, 2.0] {
        cuts.push(phi_g + 0.5 * PI + k * PI);
        if s > 0.0 && (zc / (radius * s)).abs() < 1.0 {
            let psi = (-zc / (radius * s)).acos();
            cuts.push(phi_g + psi + 2.0 * PI * k);
            cuts.push(phi_g - psi + 2.0 * PI * k);
        }
    }
    cuts.retain(|&x| (0.0..=2.0 * PI).contains(&x));
    cuts.sort_by(f64::total_cmp);
    let total = |mass: f64| {
        cuts.windows(2)
            .map(|w| adapt(&|phi| inner(phi, mass), w[0], w[1], tol * mass, 20, &rule))
            .sum::<f64>()
    };
    // A first pass to the scale of the unclipped mass, then one to the
    // scale of the result.
    let rough = total(mass);
    if rough <= 0.0 {
        return 0.0;
    }
    total(rough.min(mass)).max(0.0)
}

/// [`disk_quadrature_tol`] to a relative tolerance of `1e-10`.
pub fn disk_quadrature(p: V3, n: V3, c: V3, m: V3, radius: f64) -> f64 {
    disk_quadrature_tol(p, n, c, m, radius, 1e-10)
}

/// The whole disk in front of the tangent plane, by the closed form in
/// the plain arrangement of the numerics notes (with its cancelling terms:
/// only for well-conditioned poses), `m` out of the emitting face:
/// `F = (R²/D)·[2(|d|²(n·m) − (d·m)(n·d)) / (A + D) − n·m]`,
/// `d = c − p`, `A = |d|² + R²`, `D = √((|d|² − R²)² + 4R²(d·m)²)`.
pub fn whole_disk(p: V3, n: V3, c: V3, m: V3, radius: f64) -> f64 {
    let (n, m) = (n.unit(), m.unit());
    let d = c.sub(p);
    let d2 = d.dot(d);
    let r2 = radius * radius;
    let a = d2 + r2;
    let dm = d.dot(m);
    let big_d = ((d2 - r2) * (d2 - r2) + 4.0 * r2 * dm * dm).sqrt();
    (r2 / big_d) * (2.0 * (d2 * n.dot(m) - dm * n.dot(d)) / (a + big_d) - n.dot(m))
}
