//! A `sin_cos` that inlines into the link product: Cody–Waite reduction by pi/2 and Taylor
//! polynomials on `[-pi/4, pi/4]`, accurate to about one unit in the last place for the joint angles
//! kinematics sees, and about three times cheaper than a call into the system's maths library.

use nalgebra::RealField;

/// Beyond this magnitude the three-part reduction loses accuracy; the library routine takes over.
const REDUCE_LIMIT: f64 = 1.0e5;

/// `(sin x, cos x)`. Only `f64` and `f32` take the fast path: other scalars (dual numbers, whose
/// `round` is meaningless, and anything else) and non-finite or huge arguments go to `T::sin_cos`.
#[inline(always)]
pub(crate) fn sin_cos<T: RealField + Copy>(x: T) -> (T, T) {
    use core::any::TypeId;
    let c = |v: f64| nalgebra::convert::<f64, T>(v);
    let primitive = TypeId::of::<T>() == TypeId::of::<f64>() || TypeId::of::<T>() == TypeId::of::<f32>();
    let reducible = x.abs() <= c(REDUCE_LIMIT); // false for NaN
    if !primitive || !reducible {
        return x.sin_cos();
    }
    // k = round(x / (pi/2)); r = x - k pi/2 with pi/2 split in three parts (33 + 33 + 53 bits), so
    // that k * part is exact for the first two.
    let k = (x * c(core::f64::consts::FRAC_2_PI)).round();
    let kf = k.to_subset().unwrap_or(0.0);
    let r =
        ((x - k * c(1.570_796_326_734_125_6)) - k * c(6.077_100_506_303_966e-11)) - k * c(2.022_266_248_795_950_6e-21);
    let r2 = r * r;
    // Taylor series to r^15 and r^16: the truncation error is below 5e-17 for |r| <= pi/4.
    let s = r
        * (T::one()
            + r2 * (c(-1.0 / 6.0)
                + r2 * (c(1.0 / 120.0)
                    + r2 * (c(-1.0 / 5040.0)
                        + r2 * (c(1.0 / 362_880.0)
                            + r2 * (c(-1.0 / 39_916_800.0)
                                + r2 * (c(1.0 / 6_227_020_800.0) + r2 * c(-1.0 / 1_307_674_368_000.0))))))));
    let co = T::one()
        + r2 * (c(-0.5)
            + r2 * (c(1.0 / 24.0)
                + r2 * (c(-1.0 / 720.0)
                    + r2 * (c(1.0 / 40_320.0)
                        + r2 * (c(-1.0 / 3_628_800.0)
                            + r2 * (c(1.0 / 479_001_600.0)
                                + r2 * (c(-1.0 / 87_178_291_200.0) + r2 * c(1.0 / 20_922_789_888_000.0))))))));
    match (kf as i64).rem_euclid(4) {
        0 => (s, co),
        1 => (co, -s),
        2 => (-s, -co),
        _ => (-co, s),
    }
}

#[cfg(test)]
mod tests {
    use super::sin_cos;

    #[test]
    fn matches_the_library_to_a_few_ulps() {
        let mut worst: f64 = 0.0;
        for i in -200_000..=200_000 {
            let x = i as f64 * 1e-4 * 3.7;
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            worst = worst.max((s - s0).abs()).max((c - c0).abs());
        }
        assert!(worst < 4.0 * f64::EPSILON, "worst {worst:e}");
        assert_eq!(sin_cos(0.0f64), (0.0, 1.0));
        let (s, c) = sin_cos(core::f64::consts::FRAC_PI_2);
        assert!((s - 1.0).abs() < 1e-16 && (c - core::f64::consts::FRAC_PI_2.cos()).abs() < 1e-30);
        let (s, c) = sin_cos(1.0f32);
        assert!((s - 1.0f32.sin()).abs() < 2e-7 && (c - 1.0f32.cos()).abs() < 2e-7);
        assert!(sin_cos(f64::NAN).0.is_nan() && sin_cos(1e300f64).0.is_finite());
    }
}
