//! Why a chain has no closed form here.

/// Why [`Analytic::new`](crate::Analytic::new) found no closed form for a chain.
///
/// # When this occurs / how to handle it
/// The chain's geometry (or size) fits none of the families this crate solves, within the tolerance
/// given. Use a numeric solver from kin-ik instead (they work on every chain), or, for a chain that is
/// only slightly off a family, a larger tolerance with [`Analytic::with_tolerance`](crate::Analytic::with_tolerance).
///
/// ```
/// use kin_analytic::{Analytic, NotSolvable};
/// use kin_core::{Chain, Joint};
///
/// let two: Chain<f64, 2> = Chain::new([Joint::revolute(0.0, 0.0, 1.0, 0.0), Joint::revolute(1.0, 0.0, 0.0, 0.0)])?;
/// assert_eq!(Analytic::new(&two).unwrap_err(), NotSolvable::TooFewJoints { joints: 2 });
/// # Ok::<(), kin_core::KinError>(())
/// ```
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum NotSolvable {
    /// Fewer than three joints: no 3-joint position problem and no pose problem to decompose.
    #[error("{joints} joints: a closed form needs at least 3 (position) or 6 (pose)")]
    TooFewJoints {
        /// The chain's number of joints.
        joints: usize,
    },
    /// More than seven joints: more than one joint would have to be locked.
    #[error("{joints} joints: at most {max} are solved (one locked joint)")]
    TooManyJoints {
        /// The chain's number of joints.
        joints: usize,
        /// The most joints solved.
        max: usize,
    },
    /// The chain's axes fit no family.
    #[error("no closed form for this {joints}-joint chain: {reason}")]
    NoFamily {
        /// The chain's number of joints.
        joints: usize,
        /// What the chain lacks.
        reason: &'static str,
    },
    /// The tolerance is negative, NaN or larger than 0.05.
    #[error("the family tolerance must be within [0, 0.05] (metres and radians)")]
    InvalidTolerance,
}
