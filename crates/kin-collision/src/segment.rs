//! Motion validation: does a straight joint-space segment collide anywhere?
//!
//! The segment from `qa` to `qb` is sampled at `P + 1` equally spaced configurations, `P` the
//! smallest power of two with `P * max_step >= max_i |qb_i - qa_i|`, so that no joint moves more than
//! `max_step` between neighbouring samples. The samples are checked in bisection order (both ends,
//! the middle, the quarter points, the eighth points, ...: the bit-reversed order of `1..P`), the
//! order VAMP checks motions in (Thomason, Kingston and Kavraki, "Motions in Microseconds via
//! Vectorized Sampling-Based Planning", ICRA 2024): each round halves the largest unchecked stretch,
//! so a collision anywhere along the segment is met early. Sixteen samples at a time go through the
//! batch forward kinematics on SIMD lanes.

use nalgebra::{RealField, SVector};

use crate::checker::CHUNK;
use crate::{CollisionChecker, CollisionError};

/// The most samples a segment is cut into (`2^32`); a finer step is refused.
const MAX_SAMPLES_LOG2: u32 = 32;

/// `j`'s lowest `bits` bits in reverse order.
fn reverse_bits(j: u64, bits: u32) -> u64 {
    if bits == 0 { 0 } else { j.reverse_bits() >> (64 - bits) }
}

impl<T: RealField + Copy, const N: usize> CollisionChecker<'_, T, N> {
    /// Whether any configuration on the joint-space segment from `qa` to `qb` collides, sampled so
    /// that no joint moves more than `max_step` (radians or metres) between samples, in bisection
    /// order (see the [module documentation](crate::segment)). Both ends are checked. Stops at the
    /// first collision; allocates nothing.
    ///
    /// # Errors
    /// [`CollisionError::NonFiniteConfiguration`] (configuration 0 for `qa`, 1 for `qb`);
    /// [`CollisionError::InvalidStep`] if `max_step` is not positive and finite, or so small that the
    /// segment would need more than 2^32 samples.
    pub fn segment_collides(
        &self,
        qa: &SVector<T, N>,
        qb: &SVector<T, N>,
        max_step: f64,
    ) -> Result<bool, CollisionError> {
        Self::check_finite(qa, 0)?;
        Self::check_finite(qb, 1)?;
        if !(max_step > 0.0 && max_step.is_finite()) {
            return Err(CollisionError::InvalidStep { max_step });
        }
        let delta = qb - qa;
        let longest: f64 = delta.iter().map(|v| v.abs().to_subset_unchecked()).fold(0.0, f64::max);
        let intervals = (longest / max_step).ceil().max(1.0);
        if intervals > (1u64 << MAX_SAMPLES_LOG2) as f64 {
            return Err(CollisionError::InvalidStep { max_step });
        }
        let bits = (intervals as u64).next_power_of_two().trailing_zeros();
        let p = 1u64 << bits;
        let sample = |m: u64| -> SVector<T, N> { qa + delta * T::from_subset(&(m as f64 / p as f64)) };
        // Sample indices in order: 0, P, then bit-reversed 1..P (j = 0 reverses to 0, already done).
        let order = [0, p].into_iter().chain((1..p).map(|j| reverse_bits(j, bits)));
        let mut buf = [SVector::<T, N>::zeros(); CHUNK];
        let mut len = 0;
        for m in order {
            buf[len] = sample(m);
            len += 1;
            if len == CHUNK {
                if self.first_colliding(&buf).is_some() {
                    return Ok(true);
                }
                len = 0;
            }
        }
        Ok(self.first_colliding(&buf[..len]).is_some())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bisection_order_visits_every_sample_once_halving_the_gaps() {
        for bits in 0..6 {
            let p = 1u64 << bits;
            let order: Vec<u64> = [0, p].into_iter().chain((1..p).map(|j| reverse_bits(j, bits))).collect();
            let mut sorted = order.clone();
            sorted.sort();
            sorted.dedup();
            assert_eq!(sorted, (0..=p).collect::<Vec<_>>(), "bits {bits}");
            if bits >= 2 {
                assert_eq!(&order[..5], &[0, p, p / 2, p / 4, 3 * p / 4]);
            }
        }
    }
}
