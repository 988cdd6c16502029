//! The 7-point, degree-5 quadrature rule on a triangle (Radon, 1948;
//! Stroud's T2:5-1 in *Approximate Calculation of Multiple Integrals*,
//! 1971), with every node strictly inside the triangle.
//!
//! ```text
//! ∫_T f dA ≈ |T| · Σₖ wₖ f(xₖ),   Σ wₖ = 1
//!   centroid (1/3, 1/3, 1/3)                       w = 9/40
//!   (a, a, 1 − 2a) and permutations, a = (6 − √15)/21   w = (155 − √15)/1200
//!   (b, b, 1 − 2b) and permutations, b = (6 + √15)/21   w = (155 + √15)/1200
//! ```
//!
//! Exact for polynomials of degree 5. Interior nodes matter for form
//! factors: a node on a receiver edge lying in the source's plane would see
//! the source edge-on (0) where the limit from inside is not 0.

// The constants rounded to f32 (f64 values in the comments).
/// `(6 − √15)/21 = 0.101286507323456`.
const A: f32 = 0.101_286_51;
/// `1 − 2 (6 − √15)/21 = 0.797426985353087`.
const A1: f32 = 0.797_427;
/// `(6 + √15)/21 = 0.470142064105115`.
const B: f32 = 0.470_142_07;
/// `1 − 2 (6 + √15)/21 = 0.059715871789770`.
const B1: f32 = 0.059_715_87;
/// `(155 − √15)/1200 = 0.125939180544827`.
const WA: f32 = 0.125_939_18;
/// `(155 + √15)/1200 = 0.132394152788506`.
const WB: f32 = 0.132_394_15;
/// `9/40`.
const WC: f32 = 0.225;

/// The rule's nodes as the barycentric weights `(β, γ)` of a triangle's
/// second and third vertices (the first gets `1 − β − γ`), with their
/// weights.
pub(crate) const NODES: [(f32, f32, f32); 7] = [
    (1.0 / 3.0, 1.0 / 3.0, WC),
    (A, A, WA),
    (A1, A, WA),
    (A, A1, WA),
    (B, B, WB),
    (B1, B, WB),
    (B, B1, WB),
];

/// The rule's number of nodes.
pub(crate) const POINTS: u32 = 7;
