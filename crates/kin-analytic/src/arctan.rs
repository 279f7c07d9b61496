//! The arctangent every angle here comes from, written for speed: a table and a short series instead
//! of the C library's general routine (which took a third of a solve's time).
//!
//! `atan2(y, x)`: the ratio `a = min / max` of `|x|` and `|y|` lies in `[0, 1]`; with `c = k / 8` the
//! nearest eighth, `atan a = atan c + atan r`, `r = (a - c) / (1 + a c)`, `|r| <= 1/16` (at most
//! 1/16 + rounding: `k` is chosen by comparisons, not from a rounded quotient), and the odd
//! Taylor series of `atan r` to `r^13` leaves a relative error below 1e-18. The octant and quadrant
//! are restored with `pi / 2` and `pi` split into a rounded value and its remainder. The result is
//! within a few units in the last place of the true angle (checked against the C library below);
//! directions on an axis, infinities and NaN go to the C library (`RealField::atan2`) for their IEEE
//! conventions (signed zeros).

use nalgebra::RealField;

/// `atan(k / 8)` for `k = 0..=8`, correctly rounded.
pub(crate) const EIGHTHS: [f64; 9] = [
    0.0,
    0.12435499454676144,
    0.24497866312686414,
    0.35877067027057225,
    0.4636476090008061,
    0.5585993153435624,
    0.6435011087932844,
    0.7188299996216245,
    core::f64::consts::FRAC_PI_4,
];

/// `pi / 2` rounded, and what the rounding left out.
pub(crate) const HALF_PI: (f64, f64) = (core::f64::consts::FRAC_PI_2, 6.123233995736766e-17);
/// `pi` rounded, and what the rounding left out.
pub(crate) const PI: (f64, f64) = (core::f64::consts::PI, 1.2246467991473532e-16);

fn c<T: RealField + Copy>(x: f64) -> T {
    nalgebra::convert(x)
}

/// The angle of the direction `(x, y)` in `[-pi, pi]`, as `y.atan2(x)`.
#[inline(always)]
pub(crate) fn atan2<T: RealField + Copy>(y: T, x: T) -> T {
    if special(y, x) { library(y, x) } else { general(y, x) }
}

/// On an axis (signed zeros), infinite or NaN: the directions [`general`] does not handle.
#[inline(always)]
pub(crate) fn special<T: RealField + Copy>(y: T, x: T) -> bool {
    let (ax, ay) = (x.abs(), y.abs());
    // Selects rather than min and max, which would drop a NaN.
    let (lo, hi) = if ay > ax { (ax, ay) } else { (ay, ax) };
    !(lo > T::zero() && hi.is_finite())
}

/// The C library's `atan2`, for [`special`] directions (out of line: a call in the inlined fast
/// path would make the compiler keep the caller's values out of the registers a call clobbers).
#[cold]
#[inline(never)]
pub(crate) fn library<T: RealField + Copy>(y: T, x: T) -> T {
    y.atan2(x)
}

/// The angle of `(x, y)` when neither is zero and both are finite (anything else gives some
/// number); no branch.
#[inline(always)]
pub(crate) fn general<T: RealField + Copy>(y: T, x: T) -> T {
    let (ax, ay) = (x.abs(), y.abs());
    let (lo, hi) = if ay > ax { (ax, ay) } else { (ay, ax) };
    // The nearest eighth k / 8 of a = lo / hi, by comparisons (no division on the critical path):
    // the number of odd sixteenths below a.
    let lo16 = lo * c(16.0);
    let k = (0..8).map(|j| usize::from(lo16 > hi * c(f64::from(2 * j + 1)))).sum::<usize>();
    let ck: T = c(k as f64 * 0.125);
    // r = (a - c) / (1 + a c), with one division.
    let r = (lo - ck * hi) / (hi + ck * lo);
    let z = r * r;
    // The series' tail -1/3 + z/5 - z^2/7 + z^3/9 - z^4/11 + z^5/13, in Estrin's pairs.
    let z2 = z * z;
    let z4 = z2 * z2;
    let p0 = c::<T>(1.0 / 5.0) * z - c(1.0 / 3.0);
    let p1 = c::<T>(1.0 / 9.0) * z - c(1.0 / 7.0);
    let p2 = c::<T>(1.0 / 13.0) * z - c(1.0 / 11.0);
    let series = p0 + z2 * p1 + z4 * p2;
    let mut t = c::<T>(EIGHTHS[k]) + (r + r * z * series);
    if ay > ax {
        t = (c::<T>(HALF_PI.0) - t) + c(HALF_PI.1);
    }
    if x < T::zero() {
        t = (c::<T>(PI.0) - t) + c(PI.1);
    }
    // t >= 0 here: the sign of y, without a branch (y's sign is a coin toss to a predictor).
    t.copysign(y)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Within `ulps` units in the last place of the C library's `atan2` (itself within one).
    fn close(y: f64, x: f64, ulps: f64) -> bool {
        let (ours, theirs) = (atan2(y, x), y.atan2(x));
        (ours - theirs).abs() <= ulps * f64::EPSILON * theirs.abs().max(f64::MIN_POSITIVE)
    }

    #[test]
    fn matches_the_c_library_to_a_few_ulps() {
        let mut state = 0x9E37_79B9_7F4A_7C15u64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for _ in 0..200_000 {
            let (y, x) = (next(), next());
            let scale = 10f64.powf(next() * 30.0);
            assert!(close(y * scale, x * scale, 3.0), "{y} {x} {scale}: {} vs {}", atan2(y, x), y.atan2(x));
            // Near the axes, the diagonals and the table's boundaries.
            assert!(close(y * 1e-9, x, 3.0) && close(y, x * 1e-9, 3.0), "{y} {x}");
            assert!(close(x.abs() * (1.0 + y * 1e-9), x.abs(), 3.0));
            let k = (next().abs() * 16.0).floor();
            assert!(close(k / 16.0 + y * 1e-12, 1.0, 3.0) && close(-1.0, -k / 16.0 - y * 1e-12, 3.0));
        }
    }

    #[test]
    fn special_values_follow_the_c_library() {
        for (y, x) in [(0.0, 0.0), (-0.0, -0.0), (0.0, -1.0), (-0.0, -1.0), (1.0, 0.0), (f64::INFINITY, 1.0)] {
            assert_eq!(atan2(y, x).to_bits(), y.atan2(x).to_bits(), "{y} {x}");
        }
        assert!(atan2(f64::NAN, 1.0).is_nan() && atan2(1.0, f64::NAN).is_nan());
        assert!((atan2(1.0f32, 1.0) - core::f32::consts::FRAC_PI_4).abs() <= f32::EPSILON);
        assert_eq!(atan2(1.0, -1.0), 3.0 * core::f64::consts::FRAC_PI_4);
    }
}
