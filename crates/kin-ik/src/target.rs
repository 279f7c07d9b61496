//! What a solve aims at, and the error vector between that and a tool pose.

use nalgebra::{Isometry3, IsometryMatrix3, Point3, RealField, UnitQuaternion, Vector3, Vector6};

/// The goal of an IK solve, in the chain's world frame.
///
/// Every target turns into a 6-row error `e = (dp; dr)` between it and the tool pose: `dp` is the
/// position error `p_target - p_tool` (metres), `dr` the rotation error as an axis-angle vector
/// `log(R_target R_tool^T)` (radians), both in the world frame, matching the rows of
/// [`Chain::jacobian`](kin_core::Chain::jacobian). Each target kind weighs those rows:
///
/// | target | rows used | converged when |
/// | --- | --- | --- |
/// | `Pose` | all six | `|dp| <= position tolerance` and `|dr| <= orientation tolerance` |
/// | `Position` | `dp` only | `|dp| <= position tolerance` |
/// | `WeightedPose` | every row times its weight | the weighted norms within the tolerances |
/// | `PositionZeroRotation` | `dp`, and `dr` forced to 0 | `|dp| <= position tolerance` |
///
/// ```
/// use kin_ik::Target;
/// use nalgebra::{Isometry3, Point3, Vector6};
///
/// let reach = Target::Position(Point3::new(-0.5, 0.0, 5.0));
/// // Ignore yaw (rotation about world z), weigh centimetres like degrees elsewhere.
/// let relaxed = Target::WeightedPose {
///     pose: Isometry3::translation(0.3, 0.0, 0.5),
///     weights: Vector6::new(1.0, 1.0, 1.0, 0.6, 0.6, 0.0),
/// };
/// # let _ = (reach, relaxed);
/// ```
#[derive(Debug, Clone, Copy)]
pub enum Target<T: nalgebra::Scalar> {
    /// A full tool pose: position and orientation.
    Pose(Isometry3<T>),
    /// A tool position; the orientation is free. The step uses the 3 position rows of the Jacobian.
    Position(Point3<T>),
    /// A pose with a non-negative weight per error row `(x, y, z, rx, ry, rz)` (world frame); a zero
    /// weight ignores that component, and weights also trade metres against radians.
    WeightedPose {
        /// The tool pose aimed at.
        pose: Isometry3<T>,
        /// One weight per error row; finite and non-negative.
        weights: Vector6<T>,
    },
    /// A tool position solved the way the lab report does: the step keeps all six rows of the
    /// geometric Jacobian and asks for zero rotation, `e = (dp, 0, 0, 0)`. With
    /// [`PseudoInverse`](crate::PseudoInverse) at full step this reproduces the report's iterations;
    /// the orientation drifts as it may and only the position is judged.
    PositionZeroRotation(Point3<T>),
}

impl<T: RealField + Copy> PartialEq for Target<T> {
    fn eq(&self, other: &Self) -> bool {
        match (self, other) {
            (Target::Pose(a), Target::Pose(b)) => a == b,
            (Target::Position(a), Target::Position(b)) => a == b,
            (Target::PositionZeroRotation(a), Target::PositionZeroRotation(b)) => a == b,
            (Target::WeightedPose { pose: a, weights: u }, Target::WeightedPose { pose: b, weights: v }) => {
                a == b && u == v
            }
            _ => false,
        }
    }
}

impl<T: RealField + Copy> Target<T> {
    /// The target position.
    pub fn position(&self) -> Point3<T> {
        match self {
            Target::Pose(p) | Target::WeightedPose { pose: p, .. } => Point3::from(p.translation.vector),
            Target::Position(p) | Target::PositionZeroRotation(p) => *p,
        }
    }

    /// Whether every number in the target is finite.
    pub fn is_finite(&self) -> bool {
        let iso = |p: &Isometry3<T>| p.translation.vector.iter().chain(p.rotation.coords.iter()).all(|x| x.is_finite());
        match self {
            Target::Pose(p) => iso(p),
            Target::WeightedPose { pose, weights } => iso(pose) && weights.iter().all(|w| w.is_finite()),
            Target::Position(p) | Target::PositionZeroRotation(p) => p.coords.iter().all(|x| x.is_finite()),
        }
    }

    /// The weight of each error row (1 for used rows, 0 for unused ones).
    pub fn weights(&self) -> Vector6<T> {
        let (o, z) = (T::one(), T::zero());
        match self {
            Target::Pose(_) | Target::PositionZeroRotation(_) => Vector6::repeat(o),
            Target::Position(_) => Vector6::new(o, o, o, z, z, z),
            Target::WeightedPose { weights, .. } => *weights,
        }
    }

    /// The unweighted error `(dp; dr)` from `tool` to this target, world frame.
    ///
    /// ```
    /// use kin_ik::Target;
    /// use nalgebra::{IsometryMatrix3, Point3};
    ///
    /// let e = Target::Position(Point3::new(1.0, 2.0, 3.0)).error(&IsometryMatrix3::identity());
    /// assert_eq!(e.as_slice(), &[1.0, 2.0, 3.0, 0.0, 0.0, 0.0]);
    /// ```
    pub fn error(&self, tool: &IsometryMatrix3<T>) -> Vector6<T> {
        let dp = self.position().coords - tool.translation.vector;
        let dr = match self {
            Target::Pose(p) | Target::WeightedPose { pose: p, .. } => rotation_error(&p.rotation, tool),
            Target::Position(_) | Target::PositionZeroRotation(_) => Vector3::zeros(),
        };
        Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z)
    }
}

/// `log(R_target R_tool^T)` as an axis-angle vector (angle in `[0, pi]`), robust near 0 and pi.
fn rotation_error<T: RealField + Copy>(target: &UnitQuaternion<T>, tool: &IsometryMatrix3<T>) -> Vector3<T> {
    let current = UnitQuaternion::from_rotation_matrix(&tool.rotation);
    let q = target * current.inverse();
    // Take the short way round: w >= 0.
    let (w, v) = if q.w < T::zero() { (-q.w, -q.imag()) } else { (q.w, q.imag()) };
    let s = v.norm();
    if s <= T::default_epsilon() {
        // sin(angle/2) ~ angle/2: the vector part doubled is the small-angle axis-angle vector.
        return v * nalgebra::convert::<f64, T>(2.0);
    }
    let angle = s.atan2(w) * nalgebra::convert::<f64, T>(2.0);
    v * (angle / s)
}
