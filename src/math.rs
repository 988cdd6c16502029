//! The math backend: every transcendental call of the crate goes through here.
//!
//! [`Libm`] (the `libm` crate, correctly rounded or within 1 ulp for `sqrtf`
//! and within a few ulp for `atan2f`) backs every public function. With the
//! `micromath` feature, [`Micromath`] backs the functions of the `fast`
//! module only; it is never chosen behind a user's back.

/// The transcendental functions the crate needs, in `f32`.
pub(crate) trait Backend {
    /// Square root; `x ≥ 0` always at the call sites.
    fn sqrt(x: f32) -> f32;
    /// Four-quadrant arctangent of `y / x`, in `[-π, π]`.
    fn atan2(y: f32, x: f32) -> f32;
}

/// The accurate backend, `libm`.
pub(crate) struct Libm;

impl Backend for Libm {
    #[inline]
    fn sqrt(x: f32) -> f32 {
        libm::sqrtf(x)
    }
    #[inline]
    fn atan2(y: f32, x: f32) -> f32 {
        libm::atan2f(y, x)
    }
}

/// The approximate backend, `micromath` (about 2.8e-3 rad error in atan2;
/// its sqrt, up to several percent off, refined by one Newton step; the
/// `fast` module documents the effect on form factors).
#[cfg(feature = "micromath")]
pub(crate) struct Micromath;

#[cfg(feature = "micromath")]
impl Backend for Micromath {
    #[inline]
    fn sqrt(x: f32) -> f32 {
        // micromath's estimate is off by up to a few percent, and the
        // contour sum's fan terms scale with it directly; one Newton step
        // (one division) brings it to about 1e-3 of that.
        let s = micromath::F32(x).sqrt().0;
        if s > 0.0 { 0.5 * (s + x / s) } else { s }
    }
    #[inline]
    fn atan2(y: f32, x: f32) -> f32 {
        micromath::F32(y).atan2(micromath::F32(x)).0
    }
}
