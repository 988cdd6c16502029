//! The accuracy report of `formfactor`: case families, a 256-bit MPFR
//! reference on the same `f32` inputs, and the per-case error measures.
//! See `README.md` for how to run it and what each column means.

pub mod cases;
pub mod eval;
pub mod reference;
pub mod rng;
