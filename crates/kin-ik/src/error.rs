//! Why a solve gave no answer.

use core::fmt::{Debug, Display};

use crate::Solution;

/// Why a solve failed.
///
/// # When this occurs / how to handle it
/// - `NonFiniteTarget`, `NonFiniteSeed`, `InvalidWeights`, `InvalidSettings`: the caller's input is
///   wrong; nothing was iterated.
/// - `Unreachable`: the target position lies beyond [`Chain::reach_bound`](kin_core::Chain::reach_bound);
///   answered at once, without iterating.
/// - `OutOfRange`: the target is so far from the base (beyond about 1e150 m in `f64` for a chain
///   without a reach bound), or weighted so heavily, that the squared tolerance the solver compares
///   errors with overflows `T`: no iterate's error could be judged. Answered at once; scale the
///   problem (other units, smaller weights).
/// - `NotConverged`: the iteration budget ran out (or every restart did); `best` is the best
///   configuration found, finite and within the limits (under the clamping policy), with its errors.
///   Retry from another seed, wrap the solver in [`Restarts`](crate::Restarts), or accept `best`.
/// - `InCollision`: a collision-aware wrapper (kin-collision's `CollisionFree`) found answers, but
///   every one collides; `best` meets the target in collision. Allow more restarts or move the target.
#[derive(Debug, Clone, thiserror::Error)]
#[non_exhaustive]
pub enum IkError<T: Debug + Display, const N: usize> {
    /// The target holds a NaN or infinite number.
    #[error("the target is not finite")]
    NonFiniteTarget,
    /// The seed holds a NaN or infinite joint value.
    #[error("seed joint {joint} is not finite")]
    NonFiniteSeed {
        /// Zero-based joint index.
        joint: usize,
    },
    /// A weighted target has a negative weight, or all its weights are zero.
    #[error("target weights must be non-negative and not all zero")]
    InvalidWeights,
    /// A setting is out of range.
    #[error("invalid settings: {0}")]
    InvalidSettings(&'static str),
    /// The target position is farther from the base than the chain can reach.
    #[error("target at {distance} m from the base is beyond the chain's reach bound of {reach} m")]
    Unreachable {
        /// Distance of the target position from the base frame's origin, metres.
        distance: f64,
        /// The chain's reach bound, metres.
        reach: f64,
    },
    /// The target's distance from the base (or its weights) make the squared position or orientation
    /// tolerance ([`Settings::tolerances`](crate::Settings::tolerances)) overflow `T`.
    #[error(
        "target at {distance} m from the base, weights up to {heaviest_weight}, is beyond what the solver's \
         arithmetic can judge: its squared tolerance overflows"
    )]
    OutOfRange {
        /// Distance of the target position from the base frame's origin, metres (infinite when even
        /// that overflows).
        distance: f64,
        /// The target's largest weight.
        heaviest_weight: f64,
    },
    /// The iteration budget ran out before the tolerances were met.
    #[error(
        "not converged after {} iterations ({} restarts): position error {}, orientation error {}",
        best.total_iterations, best.restarts, best.position_error, best.orientation_error
    )]
    NotConverged {
        /// The best configuration found, by the weighted error.
        best: Solution<T, N>,
    },
    /// Every answer a collision-aware solver found collides (with the robot itself or its scene).
    #[error("every answer found collides ({attempts} attempts)")]
    InCollision {
        /// The answer of the first attempt that converged: it meets the target but collides.
        best: Solution<T, N>,
        /// Attempts made.
        attempts: usize,
    },
}
