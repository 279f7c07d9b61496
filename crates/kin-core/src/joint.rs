//! One row of a modified (Craig) Denavit–Hartenberg table, with its joint kind and limits.

use nalgebra::{Isometry3, RealField, Translation3, UnitQuaternion, Vector3};

/// What a joint's value moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum JointKind {
    /// The joint value (radians) is added to `theta_i`.
    Revolute,
    /// The joint value (metres) is added to `d_i`.
    Prismatic,
}

/// The range of a joint's value: radians for a revolute joint, metres for a prismatic one.
///
/// A joint without limits is `Continuous`: a state of its own, never a sentinel number.
///
/// ```
/// use kin_core::Limits;
///
/// let l = Limits::Bounded { lower: -1.0, upper: 2.0 };
/// assert!(l.contains(1.5));
/// assert_eq!(l.clamp(3.0), 2.0);
/// assert!(Limits::<f64>::Continuous.contains(100.0));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Limits<T> {
    /// No limits: any finite value is allowed (a continuous revolute joint, an unbounded slide).
    Continuous,
    /// `lower <= q <= upper`.
    Bounded {
        /// Lowest allowed value.
        lower: T,
        /// Highest allowed value.
        upper: T,
    },
}

impl<T: RealField + Copy> Limits<T> {
    /// Whether `x` is allowed. A non-finite `x` is never allowed.
    pub fn contains(&self, x: T) -> bool {
        match *self {
            Limits::Continuous => x.is_finite(),
            Limits::Bounded { lower, upper } => lower <= x && x <= upper,
        }
    }

    /// `x` clamped into the range; continuous joints return `x` unchanged. NaN stays NaN.
    pub fn clamp(&self, x: T) -> T {
        match *self {
            Limits::Continuous => x,
            Limits::Bounded { lower, upper } => {
                if x < lower {
                    lower
                } else if x > upper {
                    upper
                } else {
                    x
                }
            }
        }
    }

    /// The middle of the range, or `None` for a continuous joint. Within the limits for any finite
    /// limits (the halves are added, so limits near the largest float do not overflow, and the result is
    /// clamped so that subnormal halves cannot round out of the range).
    pub fn centre(&self) -> Option<T> {
        let half = nalgebra::convert::<f64, T>(0.5);
        match *self {
            Limits::Continuous => None,
            Limits::Bounded { lower, upper } => Some((lower * half + upper * half).max(lower).min(upper)),
        }
    }
}

/// One joint of a serial chain: a modified (Craig) DH row `(a_{i-1}, alpha_{i-1}, d_i, theta_i)`,
/// the joint's kind and its limits.
///
/// The row's transform from frame {i-1} to frame {i} is
/// `A_i = RotX(alpha_{i-1}) TransX(a_{i-1}) RotZ(theta_i) TransZ(d_i)`, where a revolute joint's value is
/// added to `theta_i` and a prismatic joint's value to `d_i`. Lengths in metres, angles in radians.
/// Joints are built without limits (continuous); add them with [`Joint::with_limits`].
///
/// ```
/// use kin_core::{Joint, JointKind, Limits};
/// use std::f64::consts::FRAC_PI_2;
///
/// let j = Joint::revolute(-0.3, FRAC_PI_2, 0.0, 0.0).with_limits(-3.0, 3.0);
/// assert_eq!(j.kind(), JointKind::Revolute);
/// assert_eq!(j.limits(), Limits::Bounded { lower: -3.0, upper: 3.0 });
/// // At q = 0, frame {i} sits at a_{i-1} along x_{i-1}.
/// assert!((j.transform(0.0).translation.vector.x + 0.3).abs() < 1e-15);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Joint<T> {
    kind: JointKind,
    a: T,
    alpha: T,
    d: T,
    theta: T,
    limits: Limits<T>,
}

impl<T: RealField + Copy> Joint<T> {
    /// A revolute joint: `theta_i = theta_offset + q_i`, `d_i = d`.
    pub fn revolute(a: T, alpha: T, d: T, theta_offset: T) -> Self {
        Joint { kind: JointKind::Revolute, a, alpha, d, theta: theta_offset, limits: Limits::Continuous }
    }

    /// A prismatic joint: `d_i = d_offset + q_i`, `theta_i = theta`.
    pub fn prismatic(a: T, alpha: T, theta: T, d_offset: T) -> Self {
        Joint { kind: JointKind::Prismatic, a, alpha, d: d_offset, theta, limits: Limits::Continuous }
    }

    /// The same joint limited to `lower <= q <= upper` (radians or metres).
    ///
    /// Limits are checked when the chain is built: non-finite or inverted limits make
    /// [`Chain::new`](crate::Chain::new) fail with a [`KinError`](crate::KinError) naming this joint.
    pub fn with_limits(self, lower: T, upper: T) -> Self {
        Joint { limits: Limits::Bounded { lower, upper }, ..self }
    }

    /// The same joint with the given limits (use [`Limits::Continuous`] to remove them).
    pub fn with_range(self, limits: Limits<T>) -> Self {
        Joint { limits, ..self }
    }

    /// Revolute or prismatic.
    pub fn kind(&self) -> JointKind {
        self.kind
    }

    /// `a_{i-1}`: the distance from z_{i-1} to z_i along x_{i-1} (metres).
    pub fn a(&self) -> T {
        self.a
    }

    /// `alpha_{i-1}`: the angle from z_{i-1} to z_i about x_{i-1} (radians).
    pub fn alpha(&self) -> T {
        self.alpha
    }

    /// `d_i` (metres); for a prismatic joint, the offset added to the joint value.
    pub fn d(&self) -> T {
        self.d
    }

    /// `theta_i` (radians); for a revolute joint, the offset added to the joint value.
    pub fn theta(&self) -> T {
        self.theta
    }

    /// The joint's range.
    pub fn limits(&self) -> Limits<T> {
        self.limits
    }

    /// `A_i(q)`: the pose of frame {i} in frame {i-1} at joint value `q`.
    ///
    /// This is the reference form of the row's transform; [`Chain`](crate::Chain) composes rows with a
    /// faster specialised product. A non-finite `q` gives a non-finite transform.
    pub fn transform(&self, q: T) -> Isometry3<T> {
        let (theta, d) = self.theta_d(q);
        let rot_x = Isometry3::from_parts(
            Translation3::identity(),
            UnitQuaternion::from_axis_angle(&Vector3::x_axis(), self.alpha),
        );
        let trans_x: Isometry3<T> = Translation3::new(self.a, T::zero(), T::zero()).into();
        let rot_z =
            Isometry3::from_parts(Translation3::identity(), UnitQuaternion::from_axis_angle(&Vector3::z_axis(), theta));
        let trans_z: Isometry3<T> = Translation3::new(T::zero(), T::zero(), d).into();
        rot_x * trans_x * rot_z * trans_z
    }

    /// `(theta_i, d_i)` at joint value `q`.
    #[inline(always)]
    pub(crate) fn theta_d(&self, q: T) -> (T, T) {
        match self.kind {
            JointKind::Revolute => (self.theta + q, self.d),
            JointKind::Prismatic => (self.theta, self.d + q),
        }
    }
}
