//! The error type of chain construction.

/// Why a [`Chain`](crate::Chain) could not be built, or why a call with run-time lengths was refused.
///
/// Chains are validated once, when they are built; kinematics on a built chain cannot fail, except
/// that a call taking slices (joint values, output buffers) refuses a slice of the wrong length with
/// [`KinError::LengthMismatch`].
/// Joint indices are zero-based, in chain order (the index of the joint's value in `q`).
///
/// # When this occurs / how to handle it
/// Every variant names the offending joint or transform: the table or the limits given to
/// [`Chain::new`](crate::Chain::new) (or [`Chain::from_standard_dh`](crate::Chain::from_standard_dh),
/// [`Chain::try_with_base`](crate::Chain::try_with_base), [`Chain::try_with_tool`](crate::Chain::try_with_tool))
/// are wrong and must be corrected by the caller; retrying with the same input gives the same error.
///
/// ```
/// use kin_core::{Chain, Joint, KinError};
///
/// let err = Chain::new([Joint::revolute(f64::NAN, 0.0, 1.0, 0.0)]).unwrap_err();
/// assert_eq!(err, KinError::NonFiniteParameter { joint: 0, parameter: "a" });
/// ```
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum KinError {
    /// A DH parameter (`a`, `alpha`, `d` or `theta`) is NaN or infinite.
    #[error("joint {joint}: DH parameter `{parameter}` is not finite")]
    NonFiniteParameter {
        /// Zero-based joint index.
        joint: usize,
        /// `"a"`, `"alpha"`, `"d"` or `"theta"`.
        parameter: &'static str,
    },
    /// A joint limit is NaN or infinite. A joint without limits is [`Limits::Continuous`](crate::Limits::Continuous),
    /// never a bound at infinity.
    #[error("joint {joint}: {bound} limit is not finite (a joint without limits is continuous)")]
    NonFiniteLimit {
        /// Zero-based joint index.
        joint: usize,
        /// `"lower"` or `"upper"`.
        bound: &'static str,
    },
    /// The lower limit exceeds the upper limit.
    #[error("joint {joint}: lower limit {lower} exceeds upper limit {upper}")]
    InvertedLimits {
        /// Zero-based joint index.
        joint: usize,
        /// The lower limit given, as `f64`.
        lower: f64,
        /// The upper limit given, as `f64`.
        upper: f64,
    },
    /// The base or tool transform has a non-finite entry.
    #[error("the {transform} transform is not finite")]
    NonFiniteTransform {
        /// `"base"` or `"tool"`.
        transform: &'static str,
    },
    /// A slice (joint values, an output buffer) or a chain has another length than the call needs.
    #[error("{what}: expected {expected} values, found {found}")]
    LengthMismatch {
        /// What has the wrong length, e.g. `"q"`, `"seed"`, `"out"` or `"joints"`.
        what: &'static str,
        /// The length the call needs (usually the chain's number of joints).
        expected: usize,
        /// The length given.
        found: usize,
    },
    /// A chain sized at run time ([`DynChain`](crate::DynChain)) was asked for no joints or more than
    /// [`MAX_DOF`](crate::MAX_DOF).
    #[error("{found} joints: a chain sized at run time has 1 to 12 joints")]
    UnsupportedDof {
        /// The number of joints given.
        found: usize,
    },
}
