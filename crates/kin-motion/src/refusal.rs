//! Why a Cartesian path was refused, where, and the part of it that is valid.

use core::fmt::{Debug, Display};

use crate::PathSamples;

/// Why [`follow`](crate::follow) stopped.
///
/// # When this occurs / how to handle it
/// - Bad input, refused before anything is solved (`fraction` 0, no valid samples):
///   [`Refusal::NonFiniteStart`], [`Refusal::StartLength`], [`Refusal::StartOutsideLimits`], [`Refusal::StartOffPath`],
///   [`Refusal::InvalidTolerances`], [`Refusal::InvalidMethod`]. Fix the call.
/// - The path itself cannot be followed from this start on one branch: [`Refusal::Unreachable`],
///   [`Refusal::JointLimit`], [`Refusal::Singularity`], [`Refusal::BranchSwitch`],
///   [`Refusal::Collision`]. The valid prefix is a motion that can be run; to go on, plan a joint-space
///   move to another branch (or around the obstacle) and a new Cartesian path from there.
/// - [`Refusal::StepBudget`]: the work bound was hit (a very long path at very fine tolerances).
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Refusal<T: Debug + Display> {
    /// The start configuration holds a NaN or an infinite value.
    #[error("start joint {joint} is not finite")]
    NonFiniteStart {
        /// Zero-based joint index.
        joint: usize,
    },
    /// The start configuration has the wrong number of joints (run-time sized chains only).
    #[error("the start configuration has {found} joint values, the chain {expected}")]
    StartLength {
        /// The chain's number of joints.
        expected: usize,
        /// The start's length.
        found: usize,
    },
    /// The start configuration is outside the joint limits.
    #[error("start joint {joint} is outside its limits")]
    StartOutsideLimits {
        /// Zero-based joint index.
        joint: usize,
    },
    /// The tool at the start configuration is not at the path's start pose within the tolerances.
    #[error("the start configuration's tool is {position} m and {orientation} rad from the path's start")]
    StartOffPath {
        /// The distance of the tool origin from the path's start, metres.
        position: T,
        /// The angle between the tool's and the path's start orientation, radians (0 for a
        /// position-only path).
        orientation: T,
    },
    /// A tolerance is not finite and positive.
    #[error("invalid tolerances: {0}")]
    InvalidTolerances(&'static str),
    /// The method cannot follow this path on this chain (a closed form built for another chain, or
    /// one that has no closed form for the path's kind: a pose path on the excavator).
    #[error("invalid method: {0}")]
    InvalidMethod(&'static str),
    /// The next pose has no inverse-kinematics solution even without joint limits: it is beyond the
    /// reach (for the numeric method: none was found from a well-conditioned last sample).
    #[error("the path leaves the reach")]
    Unreachable,
    /// Going on along the path, on this branch, would take joint `joint` outside its limits.
    #[error("the path would take joint {joint} outside its limits")]
    JointLimit {
        /// Zero-based joint index.
        joint: usize,
    },
    /// The branch cannot go on: the last sample is at (or next to) a singular configuration, where
    /// staying on the path needs joint motion without bound.
    #[error("the path crosses a singularity (smallest singular value {sigma} of the task Jacobian, relative)")]
    Singularity {
        /// The smallest singular value of the task Jacobian at the last sample divided by its largest
        /// (position rows only for a position-only path).
        sigma: T,
    },
    /// Going on needs a joint to jump by more than the threshold however finely the path is
    /// sampled, away from any singularity: the nearest solution is on another branch.
    #[error("the path needs a branch switch: joint {joint} would jump by {step}")]
    BranchSwitch {
        /// The joint that would move most, zero-based.
        joint: usize,
        /// Its move, radians or metres.
        step: T,
    },
    /// The caller's check (a collision check, say) refused the next sample.
    #[error("the caller's check refused the configuration")]
    Collision,
    /// More trial steps than [`MAX_TRIALS`](crate::MAX_TRIALS) were needed.
    #[error("the path needed more than {steps} trial steps")]
    StepBudget {
        /// The bound that was hit.
        steps: usize,
    },
}

/// A Cartesian path that was not followed to its end: where it stopped, the samples that are valid up
/// to there, and why.
///
/// `valid` satisfies every law a full answer does (see [`follow`](crate::follow)): it starts with
/// the start configuration and ends at path parameter `fraction`. It is empty only when the input was
/// refused before anything was solved (then `fraction` is 0).
///
/// ```
/// use kin_motion::{CartesianPath, Method, Refusal, Tolerances, follow};
/// use nalgebra::{Translation3, Vector3, Vector6};
///
/// let ur5 = kin_robots::ur5::<f64>();
/// let q0 = Vector6::new(0.0, -1.2, 1.4, -1.5, -1.5, 0.0);
/// let start = ur5.fk(&q0);
/// // Two metres straight out from the base's axis: the UR5 reaches about 0.95 m.
/// let p = start.translation.vector;
/// let goal = Translation3::from(Vector3::new(p.x, p.y, 0.0).normalize() * 2.0) * start;
/// let path = CartesianPath::line(&start, &goal)?;
/// let err = follow(&ur5, &Method::auto(&ur5), &q0, &path, &Tolerances::default()).unwrap_err();
/// assert_eq!(err.reason, Refusal::Unreachable);
/// assert!(err.fraction > 0.1 && err.fraction < 0.11);
/// assert_eq!(err.valid.q[0], q0);
/// assert_eq!(*err.valid.s.last().unwrap(), err.fraction);
/// # Ok::<(), kin_motion::InvalidPath>(())
/// ```
#[derive(Debug, Clone, thiserror::Error)]
#[error("the Cartesian path was refused at s = {fraction} ({} valid samples): {reason}", valid.q.len())]
#[non_exhaustive]
pub struct PathError<T: Debug + Display + nalgebra::Scalar, const N: usize> {
    /// The path parameter reached, in `[0, 1)`: the fraction of the length for a single line or arc.
    pub fraction: T,
    /// The valid prefix of joint samples, the start configuration first.
    pub valid: PathSamples<T, N>,
    /// Why it stopped.
    pub reason: Refusal<T>,
}
