//! What a solve returns, and what it reports at every iteration.

use kin_core::Chain;
use nalgebra::{IsometryMatrix3, RealField, SVector, Vector6};

use crate::Target;

/// A solved configuration and how it was reached.
///
/// `position_error` and `orientation_error` are physical: the norms of the unweighted error
/// `(dp; dr)` at `q` (see [`Target`](crate::Target)) over the rows the target uses (weight above
/// zero), in metres and radians; a row the target ignores does not count, so a position-only target
/// has `orientation_error` 0. `cost` is what the solver minimised: the weighted `|W e|^2 / 2`.
/// Convergence is judged by the weighted norms (see [`Settings`](crate::Settings)), which for
/// `Pose`, `Position` and `PositionZeroRotation` targets (unit weights) are these errors.
#[derive(Debug, Clone, Copy)]
#[non_exhaustive]
pub struct Solution<T, const N: usize> {
    /// The joint configuration; within the limits unless the limit policy is
    /// [`LimitPolicy::Ignore`](crate::LimitPolicy::Ignore).
    pub q: SVector<T, N>,
    /// The tool pose at `q`.
    pub pose: IsometryMatrix3<T>,
    /// The position error at `q` over the position rows the target uses, metres (unweighted).
    pub position_error: T,
    /// The orientation error at `q` over the rotation rows the target uses, radians (unweighted).
    pub orientation_error: T,
    /// The weighted cost `|W e|^2 / 2` at `q`: what the solver minimises, and how
    /// [`Restarts`](crate::Restarts) ranks attempts.
    pub cost: T,
    /// Steps taken in the attempt that produced `q`.
    pub iterations: usize,
    /// Steps taken over all attempts (equal to `iterations` without restarts).
    pub total_iterations: usize,
    /// Attempts after the first (0 without restarts).
    pub restarts: usize,
}

impl<T: RealField + Copy, const N: usize> Solution<T, N> {
    /// The solution `q` would be for `target`: its tool pose and errors, with no iterations and no
    /// restarts. For solvers that do not iterate (closed forms) and for judging a configuration found
    /// elsewhere; a non-finite `q` gives non-finite errors.
    ///
    /// ```
    /// use kin_ik::{Solution, Target};
    /// use nalgebra::{Point3, Vector4};
    ///
    /// let arm = kin_robots::excavator::<f64>();
    /// let q = Vector4::new(0.0, -0.8, 0.8, 0.0);
    /// let tip = Point3::from(arm.fk(&q).translation.vector);
    /// let sol = Solution::evaluate(&arm, &Target::Position(tip), q);
    /// assert!(sol.position_error < 1e-12 && sol.iterations == 0);
    /// ```
    pub fn evaluate(chain: &Chain<T, N>, target: &Target<T>, q: SVector<T, N>) -> Self {
        let pose = chain.fk_matrix(&q);
        let w = target.weights();
        let raw = target.error(&pose);
        let (position_error, orientation_error) = physical_errors(&raw, &w);
        Solution {
            q,
            pose,
            position_error,
            orientation_error,
            cost: raw.component_mul(&w).norm_squared() * nalgebra::convert::<f64, T>(0.5),
            iterations: 0,
            total_iterations: 0,
            restarts: 0,
        }
    }
}

/// The norms of the unweighted error's position and rotation rows, counting only rows with a positive
/// weight.
pub(crate) fn physical_errors<T: RealField + Copy>(raw: &Vector6<T>, w: &Vector6<T>) -> (T, T) {
    let used = Vector6::from_fn(|i, _| if w[i] > T::zero() { raw[i] } else { T::zero() });
    let norm = |r: usize| crate::target::scaled_norm(used.fixed_rows::<3>(r).as_slice());
    (norm(0), norm(3))
}

impl<T: RealField + Copy, const N: usize> PartialEq for Solution<T, N> {
    fn eq(&self, o: &Self) -> bool {
        (self.q, self.pose, self.position_error, self.orientation_error, self.cost)
            == (o.q, o.pose, o.position_error, o.orientation_error, o.cost)
            && (self.iterations, self.total_iterations, self.restarts) == (o.iterations, o.total_iterations, o.restarts)
    }
}

/// One iteration of a solve, as an [`Observer`] sees it: the iterate, its errors, and the step taken
/// from it.
#[derive(Debug, Clone, Copy)]
#[non_exhaustive]
pub struct Iteration<T, const N: usize> {
    /// The attempt: 0 for the first, k for the k-th restart.
    pub attempt: usize,
    /// Steps taken before this iterate in this attempt: 0 is the (clamped) seed.
    pub index: usize,
    /// The iterate.
    pub q: SVector<T, N>,
    /// The tool pose at `q`.
    pub pose: IsometryMatrix3<T>,
    /// The position error at `q`, metres, as [`Solution::position_error`] (unweighted, used rows).
    pub position_error: T,
    /// The orientation error at `q`, radians, as [`Solution::orientation_error`].
    pub orientation_error: T,
    /// The weighted cost `|W e|^2 / 2` at `q`, as [`Solution::cost`].
    pub cost: T,
    /// The step taken from `q` (after limits), or `None` when the attempt ends here.
    pub step: Option<SVector<T, N>>,
    /// The damping used for the step (`lambda^2` of damped least squares; 0 for undamped rules).
    pub damping: T,
    /// `false` if this iterate was worse than the previous one and the solver stepped back from it
    /// (Levenberg–Marquardt mode only).
    pub accepted: bool,
}

impl<T: RealField + Copy, const N: usize> PartialEq for Iteration<T, N> {
    fn eq(&self, o: &Self) -> bool {
        (self.attempt, self.index, self.accepted) == (o.attempt, o.index, o.accepted)
            && (self.q, self.pose, self.step) == (o.q, o.pose, o.step)
            && (self.position_error, self.orientation_error, self.cost, self.damping)
                == (o.position_error, o.orientation_error, o.cost, o.damping)
    }
}

/// Sees every iteration of a solve, through `dyn IkSolver` too.
///
/// Closures `FnMut(&Iteration<T, N>)` are observers; `()` observes nothing.
///
/// ```
/// use kin_ik::{IkSolver, Iteration, PseudoInverse, Target};
/// use nalgebra::{Point3, Vector4};
///
/// let arm = kin_robots::excavator::<f64>();
/// let mut positions = Vec::new();
/// let solver = PseudoInverse::default();
/// let mut watch = |it: &Iteration<f64, 4>| positions.push(it.pose.translation.vector);
/// let seed = Vector4::new(0.0, -0.8, 0.8, 0.0);
/// solver.solve_observed(&arm, &Target::Position(Point3::new(-3.0, 0.0, 3.0)), &seed, &mut watch)?;
/// assert!(positions.len() > 1);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub trait Observer<T, const N: usize> {
    /// Called once per iterate, in order.
    fn iteration(&mut self, iteration: &Iteration<T, N>);

    /// Whether [`Observer::iteration`] does anything. A solver may skip building [`Iteration`]s for
    /// an observer that answers `false` (and never calls it then). The default is `true`; only `()`
    /// answers `false`.
    ///
    /// ```
    /// use kin_ik::{Observer, Trace};
    ///
    /// assert!(!Observer::<f64, 3>::enabled(&()));
    /// assert!(Observer::<f64, 3>::enabled(&Trace::<f64, 3>::default()));
    /// ```
    fn enabled(&self) -> bool {
        true
    }
}

impl<T, const N: usize> Observer<T, N> for () {
    fn iteration(&mut self, _: &Iteration<T, N>) {}

    fn enabled(&self) -> bool {
        false
    }
}

impl<T, const N: usize, F: FnMut(&Iteration<T, N>)> Observer<T, N> for F {
    fn iteration(&mut self, iteration: &Iteration<T, N>) {
        self(iteration)
    }
}

/// An observer that records every iteration.
///
/// ```
/// use kin_ik::{DampedLeastSquares, IkSolver, Target, Trace};
/// use nalgebra::{Point3, Vector4};
///
/// let arm = kin_robots::excavator::<f64>();
/// let mut trace = Trace::default();
/// let seed = Vector4::new(0.0, -0.8, 0.8, 0.0);
/// let sol = DampedLeastSquares::default()
///     .solve_observed(&arm, &Target::Position(Point3::new(-3.0, 0.0, 3.0)), &seed, &mut trace)?;
/// assert_eq!(trace.iterations.len(), sol.total_iterations + 1);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, Default)]
pub struct Trace<T, const N: usize> {
    /// Every iteration, in order.
    pub iterations: Vec<Iteration<T, N>>,
}

impl<T: Copy, const N: usize> Observer<T, N> for Trace<T, N> {
    fn iteration(&mut self, iteration: &Iteration<T, N>) {
        self.iterations.push(*iteration);
    }
}
