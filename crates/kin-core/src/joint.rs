//! One row of a modified (Craig) Denavit–Hartenberg table, with its joint kind and limits.

use nalgebra::{Isometry3, RealField, Translation3, UnitQuaternion, Vector3};

/// `x` in another scalar type, through `f64`: NaN if `T` cannot express it as an `f64`, rounded to `U`.
pub(crate) fn cast<T: RealField + Copy, U: RealField + Copy>(x: T) -> U {
    nalgebra::convert::<f64, U>(x.to_subset().unwrap_or(f64::NAN))
}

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

/// The four numbers of a modified (Craig) DH row, by name: what [`Joint::from_dh`] takes.
///
/// For a revolute joint, `theta` is the offset added to the joint value; for a prismatic joint, `d` is.
///
/// ```
/// use kin_core::{Dh, Joint, JointKind};
///
/// let elbow = Joint::from_dh(Dh { a: 0.0825, alpha: std::f64::consts::FRAC_PI_2, d: 0.0, theta: 0.0 }, JointKind::Revolute);
/// assert_eq!(elbow, Joint::revolute(0.0825, std::f64::consts::FRAC_PI_2, 0.0, 0.0));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Dh<T> {
    /// `a_{i-1}`: the distance from z_{i-1} to z_i along x_{i-1} (metres).
    pub a: T,
    /// `alpha_{i-1}`: the angle from z_{i-1} to z_i about x_{i-1} (radians).
    pub alpha: T,
    /// `d_i`: the offset along z_i (metres); a prismatic joint's value is added to it.
    pub d: T,
    /// `theta_i`: the angle about z_i (radians); a revolute joint's value is added to it.
    pub theta: T,
}

/// One joint of a serial chain: a modified (Craig) DH row `(a_{i-1}, alpha_{i-1}, d_i, theta_i)`,
/// the joint's kind and its limits.
///
/// The row's transform from frame {i-1} to frame {i} is
/// `A_i = RotX(alpha_{i-1}) TransX(a_{i-1}) RotZ(theta_i) TransZ(d_i)`, where a revolute joint's value is
/// added to `theta_i` and a prismatic joint's value to `d_i`. Lengths in metres, angles in radians.
/// Joints are built without limits (continuous); add them with [`Joint::with_limits`].
///
/// Build one with [`Joint::from_dh`], which names the four numbers; [`Joint::revolute`] and
/// [`Joint::prismatic`] take them positionally (their last two in the order that puts the joint's
/// variable last).
///
/// ```
/// use kin_core::{Dh, Joint, JointKind, Limits};
/// use std::f64::consts::FRAC_PI_2;
///
/// let j = Joint::from_dh(Dh { a: -0.3, alpha: FRAC_PI_2, d: 0.0, theta: 0.0 }, JointKind::Revolute)
///     .with_limits(-3.0, 3.0);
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
    /// A joint of the given kind from its DH row, without limits: the joint value is added to
    /// `row.theta` (revolute) or to `row.d` (prismatic).
    ///
    /// ```
    /// use kin_core::{Dh, Joint, JointKind};
    ///
    /// let slide = Joint::from_dh(Dh { a: 0.1, alpha: 0.0, d: 0.3, theta: 0.2 }, JointKind::Prismatic);
    /// assert_eq!((slide.d(), slide.theta()), (0.3, 0.2));
    /// assert_eq!(slide, Joint::prismatic(0.1, 0.0, 0.2, 0.3));
    /// ```
    pub fn from_dh(row: Dh<T>, kind: JointKind) -> Self {
        let Dh { a, alpha, d, theta } = row;
        Joint { kind, a, alpha, d, theta, limits: Limits::Continuous }
    }

    /// The joint's DH row by name.
    pub fn dh(&self) -> Dh<T> {
        Dh { a: self.a, alpha: self.alpha, d: self.d, theta: self.theta }
    }

    /// The same joint in another scalar type: every number converted through `f64` (a value `T`
    /// cannot express as an `f64` becomes NaN) and rounded to `U` (a value beyond `U`'s range becomes
    /// infinite). Joints are validated when a chain is built, so [`Chain::cast`](crate::Chain::cast)
    /// and [`Chain::new`](crate::Chain::new) refuse such a joint, naming it.
    ///
    /// ```
    /// use kin_core::Joint;
    ///
    /// let j = Joint::revolute(0.1f64, 0.2, 0.3, 0.4).with_limits(-1.0, 1.0);
    /// let j32: Joint<f32> = j.cast();
    /// assert_eq!(j32, Joint::revolute(0.1f32, 0.2, 0.3, 0.4).with_limits(-1.0, 1.0));
    /// assert!(Joint::revolute(1e300f64, 0.0, 0.0, 0.0).cast::<f32>().a().is_infinite());
    /// ```
    pub fn cast<U: RealField + Copy>(&self) -> Joint<U> {
        let c = cast::<T, U>;
        Joint {
            kind: self.kind,
            a: c(self.a),
            alpha: c(self.alpha),
            d: c(self.d),
            theta: c(self.theta),
            limits: match self.limits {
                Limits::Continuous => Limits::Continuous,
                Limits::Bounded { lower, upper } => Limits::Bounded { lower: c(lower), upper: c(upper) },
            },
        }
    }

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
