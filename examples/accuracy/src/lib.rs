//! The accuracy report of `formfactor`: case families, a 256-bit MPFR
//! reference on the same `f32` inputs, and the per-case error measures.
//! See `README.md` for how to run it and what each column means.

// `!(x > 0.0)` is written on purpose: it is true for NaN, so a NaN takes the
// failing branch.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod batch;
pub mod cases;
pub mod eval;
pub mod reference;
pub mod rng;
