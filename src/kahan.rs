//! Kahan's compensated summation, for the contour sums of polygons with
//! many vertices.
//!
//! A plain `f32` running sum of `n` terms of one sign loses up to `n ε`
//! of the total: each addition rounds to the ulp of the sum so far, and
//! terms far smaller than the sum (the edges of a tessellated disk) round
//! the same way many times over. Measured on a coaxial regular n-gon
//! (`tests/many_vertices.rs`), the plain sum drifted to 3.5e-4 relative at
//! 10⁵ vertices. Kahan's sum carries each addition's rounding error into
//! the next term, so that the error of the whole sum is
//! `(2ε + O(n ε²)) Σ |xᵢ|` whatever the count (Knuth, *The Art of
//! Computer Programming* vol. 2, 4.2.2; Higham, *Accuracy and Stability of
//! Numerical Algorithms*, 2002, §4.3): below `3ε Σ |xᵢ|` for
//! `n ≤ 10⁶`. Only plain `f32` operations in a fixed order (the
//! compiler neither reassociates nor contracts them), so the same results
//! on every target.

use core::ops::{Add, Sub};

/// A running sum `sum − carry` of terms (`f32`, or the lanes' `F`), with
/// the rounding error of each addition carried into the next.
#[derive(Clone, Copy)]
pub(crate) struct KahanSum<T> {
    sum: T,
    /// The part of the last term that the sum rounded away, negated.
    carry: T,
}

impl<T: Copy + Add<Output = T> + Sub<Output = T>> KahanSum<T> {
    /// The empty sum, given the type's zero.
    #[inline(always)]
    pub(crate) fn new(zero: T) -> KahanSum<T> {
        KahanSum {
            sum: zero,
            carry: zero,
        }
    }

    /// Adds `x`.
    #[inline(always)]
    pub(crate) fn add(&mut self, x: T) {
        let y = x - self.carry;
        let t = self.sum + y;
        self.carry = (t - self.sum) - y;
        self.sum = t;
    }

    /// The sum of the terms so far.
    #[inline(always)]
    pub(crate) fn value(self) -> T {
        self.sum - self.carry
    }
}
