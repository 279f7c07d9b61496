//! The one scalar `sin_cos` of kin's forward kinematics.

use nalgebra::RealField;

use crate::lanes::{self, LaneFloat};

/// `(sin v, cos v)` of an angle `v` in radians, as kin's forward kinematics computes them, for any
/// scalar type.
///
/// For `f64` and `f32`: the batch lanes' polynomials (fdlibm's and Cephes' minimax approximations
/// after a three-part reduction by `pi/2`) on one lane of plain scalar code, within 2 ulp of the C
/// library's `sin_cos`, which also saves and restores the rounding mode on every call (forward
/// kinematics in f64 is 1.4-1.8x faster with this one; docs/benchmarks.md). Arguments beyond 1e5 in
/// magnitude and non-finite ones go to the library (NaN and infinities give NaN). Other types (dual
/// numbers) use their own `sin_cos`.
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

    /// The lanes' for f64 and f32 (their polynomials are checked densely in `lanes.rs`), the type's
    /// own otherwise.
    #[test]
    fn follows_the_library() {
        for x in [0.3f64, -2.0, 7.0, 99_999.0, 100_001.0, -3.0e7, 0.0, f64::NAN, f64::INFINITY] {
            let ((s, c), (rs, rc)) = (sin_cos(x), x.sin_cos());
            assert!((s - rs).abs() <= 4e-16 || (s.is_nan() && rs.is_nan()), "sin({x})");
            assert!((c - rc).abs() <= 4e-16 || (c.is_nan() && rc.is_nan()), "cos({x})");
            let x = x as f32;
            let ((s, c), (rs, rc)) = (sin_cos(x), x.sin_cos());
            assert!((s - rs).abs() <= 2.4e-7 || (s.is_nan() && rs.is_nan()), "sin({x})");
            assert!((c - rc).abs() <= 2.4e-7 || (c.is_nan() && rc.is_nan()), "cos({x})");
        }
        let d = num_dual::Dual64::new(0.4, 1.0);
        let (s, c) = sin_cos(d);
        assert_eq!((s, c), nalgebra::ComplexField::sin_cos(d));
    }
}
