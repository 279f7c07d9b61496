//! What a solve aims at, and the error vector between that and a tool pose.

use nalgebra::{Isometry3, IsometryMatrix3, Matrix3, Point3, RealField, UnitQuaternion, Vector3, Vector6};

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
        Goal::new(self).error(tool)
    }
}

/// The Euclidean norm of `v`, its entries divided by the largest magnitude first so that no square
/// overflows (or underflows): finite for every finite `v` whose norm is below `T`'s largest value,
/// where a plain `norm()` overflows once an entry passes the square root of it (about 1e154 in
/// `f64`). For the checks before a solve and the errors reported after one, not the iterations.
pub(crate) fn scaled_norm<T: RealField + Copy>(v: &[T]) -> T {
    let largest = v.iter().fold(T::zero(), |m, x| m.max(x.abs()));
    if !(largest > T::zero() && largest.is_finite()) {
        return largest;
    }
    let sum = v.iter().fold(T::zero(), |s, x| {
        let y = *x / largest;
        s + y * y
    });
    largest * sum.sqrt()
}

/// A target prepared for many error evaluations: its position, and its rotation as a matrix so that
/// the rotation error needs no quaternion conversion of the tool pose.
#[derive(Clone, Copy)]
pub(crate) struct Goal<T: nalgebra::Scalar> {
    position: Vector3<T>,
    /// `Some((R_target, q_target))` when the target has an orientation.
    rotation: Option<(Matrix3<T>, UnitQuaternion<T>)>,
}

impl<T: RealField + Copy> Goal<T> {
    pub(crate) fn new(target: &Target<T>) -> Self {
        let rotation = match target {
            Target::Pose(p) | Target::WeightedPose { pose: p, .. } => {
                Some((p.rotation.to_rotation_matrix().into_inner(), p.rotation))
            }
            Target::Position(_) | Target::PositionZeroRotation(_) => None,
        };
        Goal { position: target.position().coords, rotation }
    }

    /// The unweighted error `(dp; dr)` from `tool` to the target, world frame.
    #[inline(always)]
    pub(crate) fn error(&self, tool: &IsometryMatrix3<T>) -> Vector6<T> {
        let dp = self.position - tool.translation.vector;
        let dr = match &self.rotation {
            Some((m, q)) => rotation_error(m, q, tool),
            None => Vector3::zeros(),
        };
        Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z)
    }
}

/// `log(R_target R_tool^T)` as an axis-angle vector (angle in `[0, pi]`).
///
/// With `M = R_target R_tool^T`, `(M - M^T) / 2` is `sin(angle)` times the axis (as a skew matrix) and
/// `(tr M - 1) / 2` is `cos(angle)`: nine dot products of rows and one `atan2`, no conversion of the
/// tool pose. Past 150 degrees the axis is better conditioned from quaternions, which take over.
#[inline(always)]
fn rotation_error<T: RealField + Copy>(
    target: &Matrix3<T>,
    target_q: &UnitQuaternion<T>,
    tool: &IsometryMatrix3<T>,
) -> Vector3<T> {
    let r = tool.rotation.matrix();
    // M_ij = row i of R_target . row j of R_tool.
    let m = |i: usize, j: usize| target[(i, 0)] * r[(j, 0)] + target[(i, 1)] * r[(j, 1)] + target[(i, 2)] * r[(j, 2)];
    let half: T = nalgebra::convert(0.5);
    let cos = (m(0, 0) + m(1, 1) + m(2, 2) - T::one()) * half;
    if cos < nalgebra::convert(-0.866) {
        return rotation_error_quaternion(target_q, tool);
    }
    let v = Vector3::new(m(2, 1) - m(1, 2), m(0, 2) - m(2, 0), m(1, 0) - m(0, 1)) * half;
    let sin = v.norm();
    if sin <= T::default_epsilon() {
        // angle / sin(angle) ~ 1 + angle^2 / 6: v is the axis-angle vector to within rounding.
        return v;
    }
    if sin < nalgebra::convert(0.05) && cos > T::zero() {
        // Near convergence: angle / sin(angle) = asin(s) / s = 1 + s^2/6 + 3s^4/40 + 5s^6/112 +
        // 35s^8/1152 + ..., whose next term is below 2e-15 relative here; no atan2.
        let s2 = sin * sin;
        let c = |x: f64| nalgebra::convert::<f64, T>(x);
        let scale =
            T::one() + s2 * (c(1.0 / 6.0) + s2 * (c(3.0 / 40.0) + s2 * (c(5.0 / 112.0) + s2 * c(35.0 / 1152.0))));
        return v * scale;
    }
    v * (sin.atan2(cos) / sin)
}

/// `log(R_target R_tool^T)` through quaternions, robust up to and at pi.
fn rotation_error_quaternion<T: RealField + Copy>(target: &UnitQuaternion<T>, tool: &IsometryMatrix3<T>) -> Vector3<T> {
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

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Isometry3, Rotation3};

    #[test]
    fn the_scaled_norm_is_finite_to_the_largest_float() {
        assert_eq!(scaled_norm::<f64>(&[3.0, 4.0, 0.0]), 5.0);
        assert_eq!(scaled_norm::<f64>(&[0.0, -0.0]), 0.0);
        assert_eq!(scaled_norm::<f64>(&[3e300, -4e300, 0.0]), 5e300);
        assert_eq!(scaled_norm::<f64>(&[3e-310, 4e-310]), 5e-310);
        assert_eq!(scaled_norm::<f64>(&[f64::MAX, 0.0]), f64::MAX);
        assert_eq!(scaled_norm::<f64>(&[f64::MAX, f64::MAX]), f64::INFINITY);
        assert!(scaled_norm::<f64>(&[1.0, f64::NAN]).is_nan() || scaled_norm::<f64>(&[f64::NAN, 1.0]).is_nan());
        assert_eq!(scaled_norm::<f32>(&[3e30, 4e30]), 5e30);
    }

    #[test]
    fn both_rotation_errors_agree_over_the_whole_range() {
        let mut rng = kin_core::SplitMix64::new(3);
        for k in 0..2000 {
            let axis = Vector3::new(rng.next_f64() - 0.5, rng.next_f64() - 0.5, rng.next_f64() - 0.5);
            let angle = std::f64::consts::PI * (k as f64 / 2000.0).powf(0.3);
            let tool = IsometryMatrix3::from_parts(
                nalgebra::Translation3::identity(),
                Rotation3::from_euler_angles(rng.next_f64(), rng.next_f64(), rng.next_f64()),
            );
            let turn = UnitQuaternion::from_axis_angle(&nalgebra::Unit::new_normalize(axis), angle);
            let target = turn * UnitQuaternion::from_rotation_matrix(&tool.rotation);
            let goal = Goal::new(&Target::Pose(Isometry3::from_parts(nalgebra::Translation3::identity(), target)));
            let fast = goal.error(&tool).fixed_rows::<3>(3).into_owned();
            let slow = rotation_error_quaternion(&target, &tool);
            assert!((fast - slow).norm() < 1e-12, "angle {angle}: {fast} vs {slow}");
            if angle < 3.0 {
                assert!((fast - turn.scaled_axis()).norm() < 1e-12);
            }
        }
    }
}
