//! Shared pieces of kin's benchmarks: deterministic configuration sets for each robot.

use kin_core::{Chain, Limits};
use nalgebra::{RealField, SVector};

/// `count` configurations within `chain`'s limits (continuous joints in `[-pi, pi]`), from a fixed
/// linear congruential sequence so that every run measures the same inputs.
///
/// ```
/// let panda = kin_robots::panda::<f64>();
/// let qs = kin_bench::configurations(&panda, 16);
/// assert!(qs.iter().all(|q| panda.within_limits(q)));
/// ```
pub fn configurations<T: RealField + Copy, const N: usize>(chain: &Chain<T, N>, count: usize) -> Vec<SVector<T, N>> {
    let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut next = move || {
        state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..count)
        .map(|_| {
            SVector::from_fn(|i, _| {
                let (lo, hi) = match chain.joints()[i].limits() {
                    Limits::Bounded { lower, upper } => (lower, upper),
                    Limits::Continuous => (-T::pi(), T::pi()),
                };
                lo + (hi - lo) * nalgebra::convert::<f64, T>(next())
            })
        })
        .collect()
}
