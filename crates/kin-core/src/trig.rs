//! The one scalar `sin_cos` of kin's forward kinematics.

use nalgebra::RealField;

use crate::lanes::{self, LaneFloat};

/// `(sin v, cos v)` of an angle `v` in radians, as kin's forward kinematics computes them, for any
/// scalar type.
///
/// For `f64` and `f32`: the batch lanes' polynomials (fdlibm's and Cephes' minimax approximations
/// after a three-part reduction by `pi/2`) on one lane of plain scalar code, within 2 ulp of the C
/// library's `sin` and `cos` (tested in ulps on every instruction set's lanes, the FMA ones
/// included). Rust's `f64::sin_cos` is two library calls, `(self.sin(), self.cos())` (see its source
/// in the standard library), where this shares the reduction between both (forward kinematics in
/// f64 is 1.4-1.8x faster with this one; docs/benchmarks.md). Arguments beyond 1e5 in magnitude
/// (4e3 for `f32`) and non-finite ones go to the library (NaN and infinities give NaN). Other types
/// (dual numbers) use their own `sin_cos`.
///
/// ```
/// let (s, c) = kin_core::sin_cos(0.5f64);
/// assert!((s - 0.5f64.sin()).abs() < 1e-15 && (c - 0.5f64.cos()).abs() < 1e-15);
/// ```
#[inline(always)]
pub fn sin_cos<T: RealField + Copy>(v: T) -> (T, T) {
    use core::any::Any;
    if let Some(&x) = (&v as &dyn Any).downcast_ref::<f64>() {
        let (s, c) = lanes::sin_cos::<f64, _>(f64::lanes::<pulp::Scalar, false>(pulp::Scalar), x);
        return (T::from_subset(&s), T::from_subset(&c));
    }
    if let Some(&x) = (&v as &dyn Any).downcast_ref::<f32>() {
        let (s, c) = lanes::sin_cos::<f32, _>(f32::lanes::<pulp::Scalar, false>(pulp::Scalar), x);
        return (T::from_subset(&f64::from(s)), T::from_subset(&f64::from(c)));
    }
    v.sin_cos()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The lanes' for f64 and f32 (their polynomials are checked densely, in ulps, in `lanes.rs`),
    /// within 2 ulp of the library's on both sides of the reduction limit, the type's own otherwise.
    #[test]
    fn follows_the_library() {
        use crate::lanes::tests::{ulps32, ulps64};
        for x in [0.3f64, -2.0, 7.0, 99_999.0, 100_001.0, -3.0e7, 0.0, -0.0, 1e-300, f64::NAN, f64::INFINITY] {
            let (s, c) = sin_cos(x);
            assert!(ulps64(s, x.sin()) <= 2 && ulps64(c, x.cos()) <= 2, "sin_cos({x:e}) = ({s:e}, {c:e})");
            let x = x as f32;
            let (s, c) = sin_cos(x);
            assert!(ulps32(s, x.sin()) <= 2 && ulps32(c, x.cos()) <= 2, "sin_cos({x:e}) = ({s:e}, {c:e})");
        }
        let d = num_dual::Dual64::new(0.4, 1.0);
        let (s, c) = sin_cos(d);
        assert_eq!((s, c), nalgebra::ComplexField::sin_cos(d));
    }
}
