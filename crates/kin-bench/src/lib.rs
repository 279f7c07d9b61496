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

use kin_core::Chain;
use nalgebra::{RealField, SVector};

pub mod check;
pub mod peer;
pub mod solvers;
pub mod stats;
pub mod synthetic;
pub mod workload;

/// The one generator kin draws with (kin-core's), re-exported for the benches.
pub use kin_core::SplitMix64;

/// `count` configurations within `chain`'s limits, drawn by
/// [`Chain::random_configuration`] (kin's one sampling rule) from a fixed [`SplitMix64`] seed, so that every
/// run measures the same inputs.
///
/// ```
/// let panda = kin_robots::panda::<f64>();
/// let qs = kin_bench::configurations(&panda, 16);
/// assert!(qs.iter().all(|q| panda.within_limits(q)));
/// ```
pub fn configurations<T: RealField + Copy, const N: usize>(chain: &Chain<T, N>, count: usize) -> Vec<SVector<T, N>> {
    let mut rng = SplitMix64::new(0x9E37_79B9_7F4A_7C15);
    (0..count).map(|_| chain.random_configuration(&mut rng)).collect()
}
