//! The serial chain: validated DH rows, base and tool, and the queries that need no kinematics.

use nalgebra::{Isometry3, Matrix3, Quaternion, RealField, SVector, Translation3, UnitQuaternion, Vector3};

use crate::joint::cast;
use crate::{Joint, JointKind, KinError, Limits, SplitMix64};

/// A serial chain of `N` modified (Craig) DH joints between a base and a tool transform.
///
/// The tool frame in the world is
/// `base * A_1(q_1) * ... * A_N(q_N) * tool`, with
/// `A_i = RotX(alpha_{i-1}) TransX(a_{i-1}) RotZ(theta_i) TransZ(d_i)` (see [`Joint`]).
/// Frame {0} is the base frame, frame {i} is attached to link i and moves with joint i, and joint i
/// turns (or slides) about (along) the z axis of frame {i}. Lengths in metres, angles in radians.
///
/// A chain is immutable data: it is validated once, when it is built, and every kinematic query
/// afterwards is a pure, total function of the chain and `q` that allocates nothing.
///
/// # Contents
/// - Building: [`Chain::new`], [`Chain::from_standard_dh`], [`Chain::with_base`], [`Chain::with_tool`]
///   (and their checked `try_` forms), [`Chain::append_tool`], [`Chain::cast`] (another scalar).
/// - Forward kinematics: [`Chain::fk`], [`Chain::fk_matrix`], [`Chain::link_frames`],
///   [`Chain::transform_point`].
/// - Jacobians: [`Chain::jacobian`], [`Chain::jacobian_in_tool_frame`], [`Chain::jacobian_at`],
///   [`Chain::position_jacobian`], [`Chain::fk_and_jacobian`], [`Chain::manipulability`].
/// - Many configurations at once, on SIMD lanes: [`Chain::fk_batch`], [`Chain::jacobian_batch`],
///   [`Chain::fk_and_jacobian_batch`].
/// - Limits and size: [`Chain::within_limits`], [`Chain::clamp_to_limits`], [`Chain::limit_centres`],
///   [`Chain::random_configuration`], [`Chain::reach_bound`].
/// - Sized at run time: [`DynChain`](crate::DynChain) (with `std`) holds a chain of 1 to 12 joints
///   behind the same methods on slices.
///
/// ```
/// use kin_core::{Chain, Dh, Joint, JointKind::Revolute};
/// use nalgebra::{Point3, SVector, Translation3};
/// use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};
///
/// // The lab report's excavator: rows (a_{i-1}, alpha_{i-1}, d_i, theta_i).
/// let row = |a, alpha, d| Joint::from_dh(Dh { a, alpha, d, theta: 0.0 }, Revolute);
/// let chain: Chain<f64, 4> = Chain::new([
///     row(0.0, 0.0, 1.0),
///     row(-0.3, FRAC_PI_2, 0.0),
///     row(-3.0, 0.0, 0.0),
///     row(-2.0, 0.0, 0.0),
/// ])?
/// .with_tool(Translation3::new(-0.5, 0.0, 0.0).into());
///
/// let q = SVector::<f64, 4>::new(0.0, -FRAC_PI_4, FRAC_PI_4, 0.0);
/// let tip = chain.fk(&q).translation.vector;
/// assert!((tip - nalgebra::Vector3::new(-4.9213, 0.0, 3.1213)).norm() < 1e-4);
/// # Ok::<(), kin_core::KinError>(())
/// ```
#[derive(Debug, Clone)]
pub struct Chain<T, const N: usize> {
    pub(crate) joints: [Joint<T>; N],
    /// `(cos alpha_{i-1}, sin alpha_{i-1})`, computed once.
    pub(crate) alpha_cs: [(T, T); N],
    pub(crate) base: Isometry3<T>,
    pub(crate) tool: Isometry3<T>,
    /// `base` and `tool` as rotation matrices, computed once.
    pub(crate) base_rot: Matrix3<T>,
    pub(crate) tool_rot: Matrix3<T>,
}

/// Chains are equal when their joints, base and tool are (the precomputed parts follow from those).
///
/// Every number is compared, without stopping at the first difference: a few dozen comparisons
/// combined with `&` cost less than as many branches (solvers check that they are given the chain
/// they were built for on every call).
impl<T: RealField + Copy, const N: usize> PartialEq for Chain<T, N> {
    fn eq(&self, other: &Self) -> bool {
        let same = |a: &[T], b: &[T]| a.iter().zip(b).fold(true, |e, (x, y)| e & (x == y));
        let same_iso = |a: &Isometry3<T>, b: &Isometry3<T>| {
            same(a.translation.vector.as_slice(), b.translation.vector.as_slice())
                & same(a.rotation.coords.as_slice(), b.rotation.coords.as_slice())
        };
        let joints = self.joints.iter().zip(&other.joints).fold(true, |e, (a, b)| {
            let (x, y) = (a.dh(), b.dh());
            let limits = match (a.limits(), b.limits()) {
                (Limits::Continuous, Limits::Continuous) => true,
                (Limits::Bounded { lower: l1, upper: u1 }, Limits::Bounded { lower: l2, upper: u2 }) => {
                    (l1 == l2) & (u1 == u2)
                }
                _ => false,
            };
            e & (a.kind() == b.kind())
                & (x.a == y.a)
                & (x.alpha == y.alpha)
                & (x.d == y.d)
                & (x.theta == y.theta)
                & limits
        });
        joints & same_iso(&self.base, &other.base) & same_iso(&self.tool, &other.tool)
    }
}

fn check_finite<T: RealField + Copy>(joint: usize, parameter: &'static str, x: T) -> Result<(), KinError> {
    if x.is_finite() { Ok(()) } else { Err(KinError::NonFiniteParameter { joint, parameter }) }
}

fn isometry_is_finite<T: RealField + Copy>(iso: &Isometry3<T>) -> bool {
    iso.translation.vector.iter().all(|x| x.is_finite()) && iso.rotation.coords.iter().all(|x| x.is_finite())
}

pub(crate) fn to_f64<T: RealField + Copy>(x: T) -> f64 {
    cast(x)
}

/// `iso` in another scalar type, number by number (through `f64`, as [`Joint::cast`]). The
/// quaternion's coordinates are converted as they are, not renormalised, so a cast to the same type is
/// exact.
pub(crate) fn cast_isometry<T: RealField + Copy, U: RealField + Copy>(iso: &Isometry3<T>) -> Isometry3<U> {
    let t = iso.translation.vector.map(cast::<T, U>);
    let q = iso.rotation.coords.map(cast::<T, U>);
    Isometry3::from_parts(Translation3::from(t), UnitQuaternion::new_unchecked(Quaternion::from(q)))
}

impl<T: RealField + Copy, const N: usize> Chain<T, N> {
    /// A chain of the given joints, base frame and tool frame both the identity.
    ///
    /// # Errors
    /// [`KinError::NonFiniteParameter`] if a DH parameter is NaN or infinite,
    /// [`KinError::NonFiniteLimit`] or [`KinError::InvertedLimits`] if a joint's limits are not finite
    /// or `lower > upper`; each names the first offending joint.
    ///
    /// ```
    /// use kin_core::{Chain, Joint, KinError};
    ///
    /// let ok = Chain::new([Joint::revolute(0.0, 0.0, 1.0, 0.0).with_limits(-1.0, 1.0)]);
    /// assert!(ok.is_ok());
    /// let bad = Chain::new([Joint::revolute(0.0, 0.0, 1.0, 0.0).with_limits(1.0, -1.0)]);
    /// assert_eq!(bad.unwrap_err(), KinError::InvertedLimits { joint: 0, lower: 1.0, upper: -1.0 });
    /// ```
    pub fn new(joints: [Joint<T>; N]) -> Result<Self, KinError> {
        for (i, j) in joints.iter().enumerate() {
            check_finite(i, "a", j.a())?;
            check_finite(i, "alpha", j.alpha())?;
            check_finite(i, "d", j.d())?;
            check_finite(i, "theta", j.theta())?;
            if let Limits::Bounded { lower, upper } = j.limits() {
                if !lower.is_finite() {
                    return Err(KinError::NonFiniteLimit { joint: i, bound: "lower" });
                }
                if !upper.is_finite() {
                    return Err(KinError::NonFiniteLimit { joint: i, bound: "upper" });
                }
                if lower > upper {
                    return Err(KinError::InvertedLimits { joint: i, lower: to_f64(lower), upper: to_f64(upper) });
                }
            }
        }
        let alpha_cs = joints.map(|j| (j.alpha().cos(), j.alpha().sin()));
        Ok(Chain {
            joints,
            alpha_cs,
            base: Isometry3::identity(),
            tool: Isometry3::identity(),
            base_rot: Matrix3::identity(),
            tool_rot: Matrix3::identity(),
        })
    }

    /// A chain from a standard (distal) DH table, converted exactly to modified DH.
    ///
    /// Each row is read as a standard row `RotZ(theta_i) TransZ(d_i) TransX(a_i) RotX(alpha_i)`: its
    /// [`Joint::a`] and [`Joint::alpha`] are `a_i` and `alpha_i`, which come *after* the joint. The
    /// product regroups into modified rows: row 1 gets `a_0 = alpha_0 = 0`, row i gets `a_{i-1}` and
    /// `alpha_{i-1}` of standard row i-1, and the last row's `TransX(a_N) RotX(alpha_N)` becomes the
    /// tool transform. Append a further tool with [`Chain::append_tool`]; [`Chain::with_tool`] would
    /// replace it. Joint values, zeros, signs and limits are unchanged.
    ///
    /// # Errors
    /// As [`Chain::new`].
    ///
    /// ```
    /// use kin_core::{Chain, Joint};
    /// use nalgebra::SVector;
    ///
    /// // A planar two-link arm: standard DH rows (a_i, alpha_i, d_i, theta_i) = (1, 0, 0, 0), (1, 0, 0, 0).
    /// let arm: Chain<f64, 2> = Chain::from_standard_dh([
    ///     Joint::revolute(1.0, 0.0, 0.0, 0.0),
    ///     Joint::revolute(1.0, 0.0, 0.0, 0.0),
    /// ])?;
    /// let tip = arm.fk(&SVector::<f64, 2>::new(0.0, std::f64::consts::FRAC_PI_2)).translation.vector;
    /// assert!((tip - nalgebra::Vector3::new(1.0, 1.0, 0.0)).norm() < 1e-12);
    /// # Ok::<(), kin_core::KinError>(())
    /// ```
    pub fn from_standard_dh(rows: [Joint<T>; N]) -> Result<Self, KinError> {
        // Validate the rows as given, so errors name the caller's row and parameter.
        Chain::new(rows)?;
        let mut joints = rows;
        for i in 0..N {
            let (a, alpha) = if i == 0 { (T::zero(), T::zero()) } else { (rows[i - 1].a(), rows[i - 1].alpha()) };
            let r = rows[i];
            let row = crate::Dh { a, alpha, ..r.dh() };
            joints[i] = Joint::from_dh(row, r.kind()).with_range(r.limits());
        }
        let chain = Chain::new(joints)?;
        Ok(match rows.last() {
            Some(last) => {
                let tool = Isometry3::from_parts(
                    Translation3::new(last.a(), T::zero(), T::zero()),
                    UnitQuaternion::from_axis_angle(&Vector3::x_axis(), last.alpha()),
                );
                chain.with_tool(tool)
            }
            None => chain,
        })
    }

    /// The same chain in another scalar type (`f64` to `f32` and back, or to any `RealField`): every
    /// joint by [`Joint::cast`], base and tool number by number, then validated as [`Chain::new`] and
    /// [`Chain::try_with_base`] validate. A cast to the same type, or from `f32` to `f64`, is exact.
    ///
    /// # Errors
    /// A number that is finite in `T` but not in `U` (an `f64` beyond `f32::MAX`) gives the error
    /// [`Chain::new`] gives for it: [`KinError::NonFiniteParameter`] or [`KinError::NonFiniteLimit`]
    /// naming the joint, or [`KinError::NonFiniteTransform`] naming the base or tool. Nothing is
    /// replaced silently.
    ///
    /// ```
    /// use kin_core::{Chain, Joint, KinError};
    ///
    /// let arm: Chain<f64, 2> =
    ///     Chain::new([Joint::revolute(0.0, 0.0, 0.3, 0.0), Joint::revolute(0.5, 0.0, 0.0, 0.0)])?;
    /// let arm32: Chain<f32, 2> = arm.cast()?;
    /// assert_eq!(arm32.cast::<f64>()?.joints()[0].d(), 0.30000001192092896); // f32's nearest 0.3
    /// assert_eq!(arm.cast::<f64>()?, arm);
    ///
    /// let huge: Chain<f64, 1> = Chain::new([Joint::revolute(1e300, 0.0, 0.0, 0.0)])?;
    /// assert_eq!(huge.cast::<f32>(), Err(KinError::NonFiniteParameter { joint: 0, parameter: "a" }));
    /// # Ok::<(), KinError>(())
    /// ```
    pub fn cast<U: RealField + Copy>(&self) -> Result<Chain<U, N>, KinError> {
        let joints = self.joints.map(|j| j.cast::<U>());
        Chain::new(joints)?.try_with_base(cast_isometry(&self.base))?.try_with_tool(cast_isometry(&self.tool))
    }

    /// The same chain with its base frame (the pose of frame {0} in the world) replaced.
    ///
    /// The base is not validated: a non-finite base makes every result non-finite. Use
    /// [`Chain::try_with_base`] for untrusted input.
    pub fn with_base(self, base: Isometry3<T>) -> Self {
        let base_rot = base.rotation.to_rotation_matrix().into_inner();
        Chain { base, base_rot, ..self }
    }

    /// The same chain with its tool frame (the pose of the tool in frame {N}) replaced.
    ///
    /// The tool is not validated: a non-finite tool makes every result non-finite. Use
    /// [`Chain::try_with_tool`] for untrusted input.
    pub fn with_tool(self, tool: Isometry3<T>) -> Self {
        let tool_rot = tool.rotation.to_rotation_matrix().into_inner();
        Chain { tool, tool_rot, ..self }
    }

    /// The same chain with `extra` appended after the current tool: the new tool is `tool * extra`.
    pub fn append_tool(self, extra: Isometry3<T>) -> Self {
        let tool = self.tool * extra;
        self.with_tool(tool)
    }

    /// [`Chain::with_base`], refusing a base with a non-finite entry.
    ///
    /// # Errors
    /// [`KinError::NonFiniteTransform`] naming `"base"`.
    pub fn try_with_base(self, base: Isometry3<T>) -> Result<Self, KinError> {
        if isometry_is_finite(&base) {
            Ok(self.with_base(base))
        } else {
            Err(KinError::NonFiniteTransform { transform: "base" })
        }
    }

    /// [`Chain::with_tool`], refusing a tool with a non-finite entry.
    ///
    /// # Errors
    /// [`KinError::NonFiniteTransform`] naming `"tool"`.
    pub fn try_with_tool(self, tool: Isometry3<T>) -> Result<Self, KinError> {
        if isometry_is_finite(&tool) {
            Ok(self.with_tool(tool))
        } else {
            Err(KinError::NonFiniteTransform { transform: "tool" })
        }
    }

    /// The joints, in chain order.
    pub fn joints(&self) -> &[Joint<T>; N] {
        &self.joints
    }

    /// The pose of frame {0} in the world.
    pub fn base(&self) -> &Isometry3<T> {
        &self.base
    }

    /// The pose of the tool in frame {N}.
    pub fn tool(&self) -> &Isometry3<T> {
        &self.tool
    }

    /// The number of joints, `N`.
    pub const fn dof(&self) -> usize {
        N
    }

    /// Whether every joint value is within its limits (continuous joints accept any finite value).
    /// A non-finite value is never within limits.
    ///
    /// ```
    /// use kin_core::{Chain, Joint};
    /// use nalgebra::Vector2;
    ///
    /// let c: Chain<f64, 2> = Chain::new([
    ///     Joint::revolute(0.0, 0.0, 0.0, 0.0).with_limits(-1.0, 1.0),
    ///     Joint::revolute(1.0, 0.0, 0.0, 0.0),
    /// ])?;
    /// assert!(c.within_limits(&Vector2::new(0.5, 10.0)));
    /// assert!(!c.within_limits(&Vector2::new(1.5, 0.0)));
    /// assert_eq!(c.clamp_to_limits(&Vector2::new(1.5, 10.0)), Vector2::new(1.0, 10.0));
    /// # Ok::<(), kin_core::KinError>(())
    /// ```
    pub fn within_limits(&self, q: &SVector<T, N>) -> bool {
        self.joints.iter().zip(q.iter()).all(|(j, &x)| j.limits().contains(x))
    }

    /// `q` with every bounded joint clamped into its limits; continuous joints are unchanged, and so are
    /// NaN values.
    pub fn clamp_to_limits(&self, q: &SVector<T, N>) -> SVector<T, N> {
        SVector::from_fn(|i, _| self.joints[i].limits().clamp(q[i]))
    }

    /// A configuration drawn at random by `rng`, one joint after the other, by the one rule kin uses
    /// wherever it samples (restarts, benchmark sets, property-test strategies, fuzz targets):
    ///
    /// - a bounded joint: uniform in `[lower, upper]` (computed as `lower (1 - u) + upper u`, so limits
    ///   near the largest float do not overflow, and clamped into the limits);
    /// - a continuous revolute joint: uniform in `[-pi, pi)`;
    /// - a continuous (unbounded) prismatic joint: uniform in `[-1, 1)` metres.
    ///
    /// Every joint draws one number, so the result depends only on the chain and the generator's state.
    /// The result is always within the limits.
    ///
    /// ```
    /// use kin_core::{Chain, Joint, SplitMix64};
    ///
    /// let c: Chain<f64, 3> = Chain::new([
    ///     Joint::revolute(0.0, 0.0, 0.0, 0.0).with_limits(-0.5, 0.5),
    ///     Joint::revolute(1.0, 0.0, 0.0, 0.0),
    ///     Joint::prismatic(0.0, 0.0, 0.0, 0.0),
    /// ])?;
    /// let mut rng = SplitMix64::new(42);
    /// for _ in 0..100 {
    ///     let q = c.random_configuration(&mut rng);
    ///     assert!(c.within_limits(&q) && q[0].abs() <= 0.5);
    ///     assert!(q[1].abs() <= std::f64::consts::PI && q[2].abs() <= 1.0);
    /// }
    /// // The same generator state gives the same configuration.
    /// assert_eq!(c.random_configuration(&mut SplitMix64::new(1)), c.random_configuration(&mut SplitMix64::new(1)));
    /// # Ok::<(), kin_core::KinError>(())
    /// ```
    pub fn random_configuration(&self, rng: &mut SplitMix64) -> SVector<T, N> {
        SVector::from_fn(|i, _| {
            let u = nalgebra::convert::<f64, T>(rng.next_f64());
            let joint = &self.joints[i];
            match (joint.limits(), joint.kind()) {
                (Limits::Bounded { lower, upper }, _) => (lower * (T::one() - u) + upper * u).max(lower).min(upper),
                (Limits::Continuous, JointKind::Revolute) => T::pi() * (u + u - T::one()),
                (Limits::Continuous, JointKind::Prismatic) => u + u - T::one(),
            }
        })
    }

    /// The centre of every joint's range; continuous joints give 0.
    pub fn limit_centres(&self) -> SVector<T, N> {
        SVector::from_fn(|i, _| self.joints[i].limits().centre().unwrap_or_else(T::zero))
    }

    /// An upper bound on the distance from the base frame's origin to the tool origin, over every
    /// configuration within the limits, or `None` if a prismatic joint is unbounded.
    ///
    /// It is the sum of the link lengths `sqrt(a_{i-1}^2 + d_i^2)` (a prismatic joint's largest `|d_i|`
    /// within its limits) plus the tool's offset: exact for a straight chain, conservative otherwise.
    ///
    /// ```
    /// use kin_core::{Chain, Joint};
    ///
    /// let c: Chain<f64, 2> =
    ///     Chain::new([Joint::revolute(0.0, 0.0, 1.0, 0.0), Joint::revolute(3.0, 0.0, 4.0, 0.0)])?;
    /// assert_eq!(c.reach_bound(), Some(6.0));
    /// # Ok::<(), kin_core::KinError>(())
    /// ```
    pub fn reach_bound(&self) -> Option<T> {
        let mut reach = self.tool.translation.vector.norm();
        for j in &self.joints {
            let d = match (j.kind(), j.limits()) {
                (JointKind::Revolute, _) => j.d().abs(),
                (JointKind::Prismatic, Limits::Bounded { lower, upper }) => {
                    (j.d() + lower).abs().max((j.d() + upper).abs())
                }
                (JointKind::Prismatic, Limits::Continuous) => return None,
            };
            reach += (j.a() * j.a() + d * d).sqrt();
        }
        Some(reach)
    }
}
