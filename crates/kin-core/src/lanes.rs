//! Lanes: `W` configurations side by side, one per element of a fixed-size array, so that every
//! operation of the kinematics runs on all of them at once.
//!
//! The code here is plain, portable Rust on `[F; W]` arrays (`F` is `f32` or `f64`). It contains no
//! intrinsics: the batch functions in `batch.rs` compile it once per instruction set (through the
//! `multiversion` crate) with `W` chosen to fill that instruction set's registers, and LLVM's
//! vectoriser turns each lane-wise loop into vector instructions. Everything is `#[inline(always)]`
//! so that it is compiled inside the clone that carries the target features.
//!
//! The vectorised `sin_cos` follows the classical scheme of Cody and Waite (*Software Manual for the
//! Elementary Functions*, 1980), as used by fdlibm: reduce `x = k pi/2 + r` with `|r| <= pi/4`, using
//! `pi/2` split into three parts so that the products `k * part` are exact; evaluate sine and cosine
//! of `r` by polynomials; and pick and negate them by the quadrant `k mod 4`. The polynomials are the
//! Taylor series truncated where the next term is below half an ulp on `|r| <= pi/4`
//! (through `r^17` and `r^18` in f64, `r^11` and `r^12` in f32). Arguments beyond
//! [`LaneFloat::REDUCE_LIMIT`], where the three-part reduction loses accuracy, and non-finite
//! arguments go to the scalar `sin_cos` of the library instead (per joint and chunk of lanes).

// Lane loops index several arrays by the same lane number, the form the vectoriser handles best.
#![allow(clippy::needless_range_loop)]

use core::ops::{Add, Mul, Neg, Sub};

use nalgebra::RealField;

/// A lane element: `f32` or `f64`, with the constants of its `sin_cos`.
pub(crate) trait LaneFloat:
    Copy + PartialOrd + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Neg<Output = Self> + 'static
{
    const ZERO: Self;
    const ONE: Self;
    const TWO_OVER_PI: Self;
    /// `1.5 * 2^(mantissa bits)`: `(v + M) - M` rounds `v` to the nearest integer for `|v| < 2^(bits-1)`.
    const ROUND: Self;
    /// `pi/2 = PIO2[0] + PIO2[1] + PIO2[2]` (to well beyond the type's precision); the first two parts
    /// have few enough bits that `k * part` is exact for every `k` reached below `REDUCE_LIMIT`.
    const PIO2: [Self; 3];
    /// Largest `|x|` reduced on the lanes.
    const REDUCE_LIMIT: Self;
    /// Taylor coefficients of `sin r = r + r^3 (S[0] + r^2 (S[1] + ...))`.
    const SIN: [Self; 8];
    /// Taylor coefficients of `cos r = 1 + r^2 (C[0] + r^2 (C[1] + ...))`.
    const COS: [Self; 9];
    fn abs(self) -> Self;
    /// A small constant, exactly representable in both types.
    fn c(v: f64) -> Self;
    fn from_real<T: RealField + Copy>(x: T) -> Self;
    fn to_real<T: RealField + Copy>(self) -> T;
}

impl LaneFloat for f64 {
    const ZERO: f64 = 0.0;
    const ONE: f64 = 1.0;
    const TWO_OVER_PI: f64 = core::f64::consts::FRAC_2_PI;
    const ROUND: f64 = 6_755_399_441_055_744.0; // 1.5 * 2^52
    // pi/2 rounded to 33 bits, the next 33 bits, then the rest rounded to 53 bits (the parts of
    // fdlibm's __ieee754_rem_pio2, recomputed here from a 78-digit pi).
    const PIO2: [f64; 3] = [1.570_796_326_734_125_6, 6.077_100_506_303_966e-11, 2.022_266_248_795_950_6e-21];
    // k <= 2^17 here, far inside the 2^20 for which k * PIO2[0] and k * PIO2[1] are exact.
    const REDUCE_LIMIT: f64 = 1.0e5;
    const SIN: [f64; 8] = [
        -1.0 / 6.0,
        1.0 / 120.0,
        -1.0 / 5_040.0,
        1.0 / 362_880.0,
        -1.0 / 39_916_800.0,
        1.0 / 6_227_020_800.0,
        -1.0 / 1_307_674_368_000.0,
        1.0 / 355_687_428_096_000.0,
    ];
    const COS: [f64; 9] = [
        -1.0 / 2.0,
        1.0 / 24.0,
        -1.0 / 720.0,
        1.0 / 40_320.0,
        -1.0 / 3_628_800.0,
        1.0 / 479_001_600.0,
        -1.0 / 87_178_291_200.0,
        1.0 / 20_922_789_888_000.0,
        -1.0 / 6_402_373_705_728_000.0,
    ];
    #[inline(always)]
    fn abs(self) -> f64 {
        f64::abs(self)
    }
    #[inline(always)]
    fn c(v: f64) -> f64 {
        v
    }
    #[inline(always)]
    fn from_real<T: RealField + Copy>(x: T) -> f64 {
        x.to_subset_unchecked()
    }
    #[inline(always)]
    fn to_real<T: RealField + Copy>(self) -> T {
        T::from_subset(&self)
    }
}

impl LaneFloat for f32 {
    const ZERO: f32 = 0.0;
    const ONE: f32 = 1.0;
    const TWO_OVER_PI: f32 = core::f32::consts::FRAC_2_PI;
    const ROUND: f32 = 12_582_912.0; // 1.5 * 2^23
    // pi/2 rounded to 12 bits, the next 12 bits, then the rest rounded to 24 bits.
    const PIO2: [f32; 3] = [1.570_800_8, -4.453_584_6e-6, -8.705_516e-10];
    // k <= 2547 here, inside the 2^12 for which k * PIO2[0] and k * PIO2[1] are exact.
    const REDUCE_LIMIT: f32 = 4_000.0;
    // The higher terms are below half an ulp of f32 and set to 0 (the arrays have the f64 lengths).
    const SIN: [f32; 8] =
        [-1.0 / 6.0, 1.0 / 120.0, -1.0 / 5_040.0, 1.0 / 362_880.0, -1.0 / 39_916_800.0, 0.0, 0.0, 0.0];
    const COS: [f32; 9] =
        [-1.0 / 2.0, 1.0 / 24.0, -1.0 / 720.0, 1.0 / 40_320.0, -1.0 / 3_628_800.0, 1.0 / 479_001_600.0, 0.0, 0.0, 0.0];
    #[inline(always)]
    fn abs(self) -> f32 {
        f32::abs(self)
    }
    #[inline(always)]
    fn c(v: f64) -> f32 {
        v as f32
    }
    #[inline(always)]
    fn from_real<T: RealField + Copy>(x: T) -> f32 {
        // f64 represents every f32 exactly, so for T = f32 this is the identity.
        let wide: f64 = x.to_subset_unchecked();
        wide as f32
    }
    #[inline(always)]
    fn to_real<T: RealField + Copy>(self) -> T {
        T::from_subset(&f64::from(self))
    }
}

/// `W` values of `F`, one per configuration.
#[derive(Clone, Copy)]
pub(crate) struct L<F, const W: usize>(pub [F; W]);

impl<F: LaneFloat, const W: usize> L<F, W> {
    #[inline(always)]
    pub fn splat(v: F) -> Self {
        L([v; W])
    }

    /// Whether every lane is within the range that [`sin_cos`] reduces on the lanes (false for NaN).
    #[inline(always)]
    fn reducible(self) -> bool {
        let mut ok = true;
        for v in self.0 {
            ok &= v.abs() <= F::REDUCE_LIMIT;
        }
        ok
    }
}

// The operators are explicit loops, not closures: a closure is compiled with its defining
// function's target features (none), so one that LLVM declines to inline would run without the
// clone's vector instructions.
macro_rules! lane_op {
    ($tr:ident, $f:ident, $op:tt) => {
        impl<F: LaneFloat, const W: usize> $tr for L<F, W> {
            type Output = Self;
            #[inline(always)]
            fn $f(self, o: Self) -> Self {
                let mut r = self.0;
                for l in 0..W {
                    r[l] = self.0[l] $op o.0[l];
                }
                L(r)
            }
        }
    };
}

lane_op!(Add, add, +);
lane_op!(Sub, sub, -);
lane_op!(Mul, mul, *);

/// Lanes times one value (a chain constant).
impl<F: LaneFloat, const W: usize> Mul<F> for L<F, W> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, s: F) -> Self {
        let mut r = self.0;
        for v in r.iter_mut() {
            *v = *v * s;
        }
        L(r)
    }
}

impl<F: LaneFloat, const W: usize> Neg for L<F, W> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        let mut r = self.0;
        for v in r.iter_mut() {
            *v = -*v;
        }
        L(r)
    }
}

/// `(v + M) - M` lane by lane: the nearest integer (ties to even) for the arguments used here.
#[inline(always)]
fn round<F: LaneFloat, const W: usize>(v: L<F, W>) -> L<F, W> {
    let mut r = v.0;
    for a in r.iter_mut() {
        *a = (*a + F::ROUND) - F::ROUND;
    }
    L(r)
}

/// Horner's scheme for `c[0] + x (c[1] + x (...))`.
#[inline(always)]
fn horner<F: LaneFloat, const W: usize, const K: usize>(c: [F; K], x: L<F, W>) -> L<F, W> {
    let mut acc = L::splat(F::ZERO);
    for &k in c.iter().rev() {
        acc = acc * x + L::splat(k);
    }
    acc
}

/// `(sin x, cos x)` on every lane (see the module's documentation for the method).
///
/// Lanes with `|x| > REDUCE_LIMIT`, NaN or infinite send the whole chunk to the library's `sin_cos`
/// of the chain's scalar type `T` (so a non-finite lane gives NaN, as the scalar path does).
#[inline(always)]
pub(crate) fn sin_cos<T: RealField + Copy, F: LaneFloat, const W: usize>(x: L<F, W>) -> (L<F, W>, L<F, W>) {
    if !x.reducible() {
        let mut s = x;
        let mut c = x;
        for l in 0..W {
            let (st, ct) = x.0[l].to_real::<T>().sin_cos();
            (s.0[l], c.0[l]) = (F::from_real(st), F::from_real(ct));
        }
        return (s, c);
    }
    let k = round(x * F::TWO_OVER_PI);
    let r = ((x - k * F::PIO2[0]) - k * F::PIO2[1]) - k * F::PIO2[2];
    // The quadrant k mod 4 in {0, 1, 2, 3}: floor(k / 4) = round((k - 1.5) / 4), which is never a tie.
    let quadrant = k - round((k - L::splat(F::c(1.5))) * F::c(0.25)) * F::c(4.0);
    let r2 = r * r;
    let sin_r = r + r * r2 * horner(F::SIN, r2);
    let cos_r = L::splat(F::ONE) + r2 * horner(F::COS, r2);
    // Quadrant 0: (s, c); 1: (c, -s); 2: (-s, -c); 3: (-c, s).
    // Quadrant q turns (sin r, cos r) by q quarter turns: with (a, b) = (cos q pi/2, sin q pi/2),
    // a = |q - 2| - 1 and b = 1 - |q - 1| for q in {0, 1, 2, 3}, exactly; one of them is 0. Arithmetic
    // instead of lane selects, which the vectoriser handles less reliably.
    let mut a = quadrant;
    let mut b = quadrant;
    for l in 0..W {
        a.0[l] = (quadrant.0[l] - F::c(2.0)).abs() - F::ONE;
        b.0[l] = F::ONE - (quadrant.0[l] - F::ONE).abs();
    }
    (a * sin_r + b * cos_r, a * cos_r - b * sin_r)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn lanes_sin_cos<F: LaneFloat + RealField, const W: usize>(x: [F; W]) -> ([F; W], [F; W]) {
        let (s, c) = sin_cos::<F, F, W>(L(x));
        (s.0, c.0)
    }

    /// Checks the lanes against the standard library's `sin_cos` (an independent implementation).
    fn check_f64(x: [f64; 4]) {
        let (s, c) = lanes_sin_cos(x);
        for l in 0..4 {
            let (rs, rc) = x[l].sin_cos();
            assert!((s[l] - rs).abs() <= 4e-16, "sin({}) = {} vs {}", x[l], s[l], rs);
            assert!((c[l] - rc).abs() <= 4e-16, "cos({}) = {} vs {}", x[l], c[l], rc);
        }
    }

    fn check_f32(x: [f32; 8]) {
        let (s, c) = lanes_sin_cos(x);
        for l in 0..8 {
            let (rs, rc) = x[l].sin_cos();
            assert!((s[l] - rs).abs() <= 2.4e-7, "sin({}) = {} vs {}", x[l], s[l], rs);
            assert!((c[l] - rc).abs() <= 2.4e-7, "cos({}) = {} vs {}", x[l], c[l], rc);
        }
    }

    #[test]
    fn quadrant_boundaries_and_special_values() {
        use core::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};
        for k in -12..=12 {
            let b = f64::from(k) * FRAC_PI_4;
            check_f64([b, b.next_up(), b.next_down(), -b]);
            let b32 = b as f32;
            check_f32([b32, b32.next_up(), b32.next_down(), -b32, b32 * 0.5, b32 * 1.5, 0.0, -0.0]);
        }
        check_f64([0.0, -0.0, 1e-300, PI]);
        check_f64([FRAC_PI_2 * 1e5 / FRAC_PI_2, 99_999.9, 100_000.1, -3.0e7]); // both sides of the limit
        check_f64([1e300, -1e300, f64::MAX, f64::MIN_POSITIVE]);
        let (s, c) = lanes_sin_cos([f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1.0]);
        assert!(s[..3].iter().chain(&c[..3]).all(|v| v.is_nan()));
        assert_eq!((s[3], c[3]), 1.0f64.sin_cos());
        let (s, c) = lanes_sin_cos([f32::NAN, f32::INFINITY, 1.0, 2.0]);
        assert!(s[0].is_nan() && s[1].is_nan() && c[0].is_nan() && c[1].is_nan());
        check_f32([3999.0, 4001.0, -1.0e6, 1.0e30, 0.1, 0.2, 0.3, 0.4]);
    }

    proptest! {
        #[test]
        fn f64_lanes_match_std(x in prop::array::uniform4(-100.0f64..100.0)) {
            check_f64(x);
        }

        #[test]
        fn f64_lanes_match_std_far(x in prop::array::uniform4(-1.0e5f64..1.0e5)) {
            check_f64(x);
        }

        #[test]
        fn f32_lanes_match_std(x in prop::array::uniform8(-100.0f32..100.0)) {
            check_f32(x);
        }

        #[test]
        fn f32_lanes_match_std_far(x in prop::array::uniform8(-4000.0f32..4000.0)) {
            check_f32(x);
        }
    }
}
