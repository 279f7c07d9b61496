//! Shared pieces of kin's benchmarks: deterministic configuration sets, the IK workload, the protocol's
//! success check, and the same chains built in the `k` crate (the peer every bench runs beside kin).
//!
//! # Contents
//! - [`configurations`]: fixed configuration sets within a chain's limits.
//! - [`workload`]: the published IK target sets (`data/workload/`, format in its README).
//! - [`check`]: the protocol's own success test (position, orientation, limits).
//! - [`peer`]: a kin chain rebuilt as a `k::SerialChain`, and k's solver with restarts.
//! - [`solvers`]: the solver configurations measured, defined once.
//! - [`synthetic`]: chains of any length for the scaling runs.
//! - [`stats`]: medians and percentiles of timings.

use kin_core::{Chain, Limits};
use nalgebra::{RealField, SVector};

pub mod check;
pub mod peer;
pub mod solvers;
pub mod stats;
pub mod synthetic;
pub mod workload;

/// SplitMix64 (Steele, Lea and Flood, 2014): the benches' small deterministic generator.
///
/// ```
/// let mut a = kin_bench::SplitMix64::new(7);
/// let mut b = kin_bench::SplitMix64::new(7);
/// let x = a.next_f64();
/// assert!((0.0..1.0).contains(&x) && x == b.next_f64());
/// ```
#[derive(Debug, Clone)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// A generator started from `seed`.
    pub fn new(seed: u64) -> Self {
        SplitMix64(seed)
    }

    /// A uniform number in `[0, 1)`.
    pub fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// `count` configurations within `chain`'s limits (continuous joints in `[-pi, pi]`), drawn by
/// [`random_configuration`] from a fixed [`SplitMix64`] seed, so that every run measures the same inputs.
///
/// ```
/// let panda = kin_robots::panda::<f64>();
/// let qs = kin_bench::configurations(&panda, 16);
/// assert!(qs.iter().all(|q| panda.within_limits(q)));
/// ```
pub fn configurations<T: RealField + Copy, const N: usize>(chain: &Chain<T, N>, count: usize) -> Vec<SVector<T, N>> {
    let mut rng = SplitMix64::new(0x9E37_79B9_7F4A_7C15);
    (0..count).map(|_| random_configuration(chain, &mut rng)).collect()
}

/// A configuration drawn uniformly within `chain`'s limits (continuous joints in `[-pi, pi]`).
///
/// ```
/// let ur5 = kin_robots::ur5::<f64>();
/// let mut rng = kin_bench::SplitMix64::new(1);
/// assert!(ur5.within_limits(&kin_bench::random_configuration(&ur5, &mut rng)));
/// ```
pub fn random_configuration<T: RealField + Copy, const N: usize>(
    chain: &Chain<T, N>,
    rng: &mut SplitMix64,
) -> SVector<T, N> {
    SVector::from_fn(|i, _| {
        let (lo, hi) = match chain.joints()[i].limits() {
            Limits::Bounded { lower, upper } => (lower, upper),
            Limits::Continuous => (-T::pi(), T::pi()),
        };
        (lo + (hi - lo) * nalgebra::convert::<f64, T>(rng.next_f64())).min(hi)
    })
}
