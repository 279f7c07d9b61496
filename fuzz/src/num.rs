//! Numbers for structure-aware fuzzing: every kind of `f64` a caller can pass, hostile ones included.

use arbitrary::{Arbitrary, Result, Unstructured};

/// An `f64` drawn from the classes that break numerical code: NaN, infinities, signed zeros,
/// subnormals, the extremes, huge and tiny powers of ten, raw bit patterns, and (most often)
/// moderate values and multiples of pi/4, which reach the code behind the input checks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Num(pub f64);

impl<'a> Arbitrary<'a> for Num {
    fn arbitrary(u: &mut Unstructured<'a>) -> Result<Self> {
        let tag: u8 = u.arbitrary()?;
        let sign = if tag & 0x80 == 0 { 1.0 } else { -1.0 };
        let x = match tag & 0x7f {
            0..=3 => f64::from_bits(u.arbitrary()?),
            4 => f64::NAN,
            5 => f64::INFINITY,
            6 => f64::NEG_INFINITY,
            7 => 0.0 * sign,
            8 => sign * f64::from_bits(u.int_in_range(1..=(1u64 << 52) - 1)?),
            9 => sign * f64::MAX,
            10 => sign * f64::MIN_POSITIVE,
            11 => sign * 10f64.powi(u.int_in_range(100..=308)?),
            12 => sign * 10f64.powi(-u.int_in_range(100..=320)?),
            13..=23 => f64::from(u.arbitrary::<i8>()?) * core::f64::consts::FRAC_PI_4,
            24..=31 => sign * 10f64.powi(u.int_in_range(-12..=12)?),
            _ => f64::from(u.arbitrary::<i16>()?) / 1000.0,
        };
        Ok(Num(x))
    }

    fn size_hint(_depth: usize) -> (usize, Option<usize>) {
        (1, Some(9))
    }
}

/// Draws `K` numbers.
///
/// # Errors
/// When the data runs out.
pub fn nums<const K: usize>(u: &mut Unstructured<'_>) -> Result<[f64; K]> {
    let mut out = [0.0; K];
    for x in &mut out {
        *x = Num::arbitrary(u)?.0;
    }
    Ok(out)
}

/// A moderate number in `[-range, range]` (never NaN or infinite), for values that should mostly be
/// plausible.
///
/// # Errors
/// When the data runs out.
pub fn moderate(u: &mut Unstructured<'_>, range: f64) -> Result<f64> {
    Ok(f64::from(u.arbitrary::<i16>()?) / f64::from(i16::MAX) * range)
}
