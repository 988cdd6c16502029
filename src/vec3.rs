//! A plain three-component `f32` vector.

use core::ops::{Add, AddAssign, Div, Mul, Neg, Sub, SubAssign};

use crate::math::Libm;

/// A point or direction in three dimensions, in `f32`.
///
/// The crate takes positions and normals as `Vec3`. Units are the caller's:
/// form factors are dimensionless and invariant under a uniform scaling of
/// the scene, so metres, millimetres or any other length unit give the same
/// result (the point kernel, [`point_to_point`](crate::point_to_point), is
/// per unit area and scales with `1/length²`).
///
/// `#[repr(C)]`: the three components `x`, `y`, `z` in that order, no
/// padding (12 bytes), as a C `struct { float x, y, z; }`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[repr(C)]
pub struct Vec3 {
    /// The x component.
    pub x: f32,
    /// The y component.
    pub y: f32,
    /// The z component.
    pub z: f32,
}

impl Vec3 {
    /// The zero vector.
    pub const ZERO: Vec3 = Vec3::new(0.0, 0.0, 0.0);
    /// The unit vector along +x.
    pub const X: Vec3 = Vec3::new(1.0, 0.0, 0.0);
    /// The unit vector along +y.
    pub const Y: Vec3 = Vec3::new(0.0, 1.0, 0.0);
    /// The unit vector along +z.
    pub const Z: Vec3 = Vec3::new(0.0, 0.0, 1.0);

    /// Builds a vector from its components.
    #[inline]
    #[must_use]
    pub const fn new(x: f32, y: f32, z: f32) -> Vec3 {
        Vec3 { x, y, z }
    }

    /// The dot product `self · other`.
    #[inline]
    #[must_use]
    pub fn dot(self, other: Vec3) -> f32 {
        self.x * other.x + self.y * other.y + self.z * other.z
    }

    /// The cross product `self × other` (right-handed).
    #[inline]
    #[must_use]
    pub fn cross(self, other: Vec3) -> Vec3 {
        Vec3::new(
            self.y * other.z - self.z * other.y,
            self.z * other.x - self.x * other.z,
            self.x * other.y - self.y * other.x,
        )
    }

    /// The component-wise absolute value.
    #[inline]
    #[must_use]
    pub(crate) fn abs(self) -> Vec3 {
        Vec3::new(self.x.abs(), self.y.abs(), self.z.abs())
    }

    /// The squared Euclidean length `self · self`.
    ///
    /// Overflows to infinity for components above about `1.8e19` and
    /// underflows below about `1e-19`; [`length`](Vec3::length) does not.
    #[inline]
    #[must_use]
    pub fn length_squared(self) -> f32 {
        self.dot(self)
    }

    /// The Euclidean length, computed without intermediate overflow or
    /// underflow (the vector is scaled by a power of two first), so it is
    /// finite for every finite vector whose length is representable.
    #[inline]
    #[must_use]
    pub fn length(self) -> f32 {
        crate::scale::length::<Libm>(self)
    }

    /// The unit vector in the direction of `self`, or `None` when `self` is
    /// zero or has a non-finite component. Works for every finite non-zero
    /// vector, subnormal or huge.
    #[inline]
    #[must_use]
    pub fn normalize(self) -> Option<Vec3> {
        crate::scale::unit::<Libm>(self)
    }

    /// The largest absolute value of the three components (NaN if any is NaN).
    // One out-of-line copy on ARM, where the crate calls it from many places
    // and flash counts (372 bytes less for `point_to_polygon` on a
    // Cortex-M4F); inlined elsewhere, where calls cost more than bytes.
    #[cfg_attr(target_arch = "arm", inline(never))]
    #[cfg_attr(not(target_arch = "arm"), inline)]
    #[must_use]
    pub fn max_abs(self) -> f32 {
        let (x, y, z) = (self.x.abs(), self.y.abs(), self.z.abs());
        if x.is_nan() || y.is_nan() || z.is_nan() {
            return f32::NAN;
        }
        // Comparisons, not `f32::max`: no NaN is left, and `max` is a
        // library call (`fmaxf`) on Cortex-M.
        let m = if x > y { x } else { y };
        if z > m { z } else { m }
    }

    /// `true` when all three components are finite.
    #[inline]
    #[must_use]
    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.z.is_finite()
    }

    hf_abi! {
        /// Multiplies every component by `2^e`, exactly unless the result
        /// overflows or falls into the subnormal range. Out of line: one copy
        /// serves every caller.
        #[inline(never)]
        #[must_use]
        pub(crate) fn scaled_by_pow2(self, e: i32) -> Vec3 {
            Vec3::new(
                crate::scale::mul_pow2(self.x, e),
                crate::scale::mul_pow2(self.y, e),
                crate::scale::mul_pow2(self.z, e),
            )
        }
    }
}

impl Add for Vec3 {
    type Output = Vec3;
    #[inline]
    fn add(self, o: Vec3) -> Vec3 {
        Vec3::new(self.x + o.x, self.y + o.y, self.z + o.z)
    }
}

impl AddAssign for Vec3 {
    #[inline]
    fn add_assign(&mut self, o: Vec3) {
        *self = *self + o;
    }
}

impl Sub for Vec3 {
    type Output = Vec3;
    #[inline]
    fn sub(self, o: Vec3) -> Vec3 {
        Vec3::new(self.x - o.x, self.y - o.y, self.z - o.z)
    }
}

impl SubAssign for Vec3 {
    #[inline]
    fn sub_assign(&mut self, o: Vec3) {
        *self = *self - o;
    }
}

impl Mul<f32> for Vec3 {
    type Output = Vec3;
    #[inline]
    fn mul(self, s: f32) -> Vec3 {
        Vec3::new(self.x * s, self.y * s, self.z * s)
    }
}

impl Mul<Vec3> for f32 {
    type Output = Vec3;
    #[inline]
    fn mul(self, v: Vec3) -> Vec3 {
        v * self
    }
}

impl Div<f32> for Vec3 {
    type Output = Vec3;
    #[inline]
    fn div(self, s: f32) -> Vec3 {
        Vec3::new(self.x / s, self.y / s, self.z / s)
    }
}

impl Neg for Vec3 {
    type Output = Vec3;
    #[inline]
    fn neg(self) -> Vec3 {
        Vec3::new(-self.x, -self.y, -self.z)
    }
}

impl From<[f32; 3]> for Vec3 {
    #[inline]
    fn from(a: [f32; 3]) -> Vec3 {
        let [x, y, z] = a;
        Vec3::new(x, y, z)
    }
}

impl From<Vec3> for [f32; 3] {
    #[inline]
    fn from(v: Vec3) -> [f32; 3] {
        [v.x, v.y, v.z]
    }
}

#[cfg(feature = "mint")]
#[cfg_attr(docsrs, doc(cfg(feature = "mint")))]
impl From<mint::Vector3<f32>> for Vec3 {
    #[inline]
    fn from(v: mint::Vector3<f32>) -> Vec3 {
        Vec3::new(v.x, v.y, v.z)
    }
}

#[cfg(feature = "mint")]
#[cfg_attr(docsrs, doc(cfg(feature = "mint")))]
impl From<Vec3> for mint::Vector3<f32> {
    #[inline]
    fn from(v: Vec3) -> mint::Vector3<f32> {
        mint::Vector3 {
            x: v.x,
            y: v.y,
            z: v.z,
        }
    }
}

#[cfg(feature = "mint")]
#[cfg_attr(docsrs, doc(cfg(feature = "mint")))]
impl From<mint::Point3<f32>> for Vec3 {
    #[inline]
    fn from(v: mint::Point3<f32>) -> Vec3 {
        Vec3::new(v.x, v.y, v.z)
    }
}

#[cfg(feature = "mint")]
#[cfg_attr(docsrs, doc(cfg(feature = "mint")))]
impl From<Vec3> for mint::Point3<f32> {
    #[inline]
    fn from(v: Vec3) -> mint::Point3<f32> {
        mint::Point3 {
            x: v.x,
            y: v.y,
            z: v.z,
        }
    }
}
