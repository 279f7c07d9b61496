//! Settings every solver shares: termination, limits and the null-space term.

use nalgebra::RealField;

use crate::Target;

/// What the driver does with joint limits at every step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum LimitPolicy {
    /// Respect the limits (the default): every iterate is projected onto the joint box (bounded joints
    /// clamped), continuous revolute joints are wrapped into `[-pi, pi]`, and a seed outside the limits
    /// is clamped before the first step.
    #[default]
    Clamp,
    /// Iterate without limits, as the lab report does; the answer may leave the limits.
    Ignore,
}

/// Which configuration the null-space term pulls toward.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Preferred {
    /// The centre of every bounded joint's range (continuous joints: 0).
    RangeCentres,
    /// The seed the solve started from.
    Seed,
}

/// A secondary task for redundant chains: each step adds `(I - J^+ J) * gain * (q_preferred - q)`,
/// which moves the joints toward a preferred configuration without disturbing the tool (to first
/// order). `J^+` is the pseudo-inverse of the weighted task Jacobian, so unused rows (a position
/// target's rotation rows, zero weights) are redundancy too.
///
/// Once the task has converged, the attempt goes on until this step is shorter than `tolerance` (or
/// a step is refused for raising the task error, or the iteration budget runs out), so the answer is
/// the one nearest the preferred configuration that the pull reaches, not just the first within
/// tolerance.
///
/// ```
/// use kin_ik::{NullSpace, Preferred};
///
/// let pull = NullSpace::toward(Preferred::RangeCentres);
/// assert_eq!((pull.gain, pull.tolerance), (0.1, 1e-4));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NullSpace {
    /// The configuration pulled toward.
    pub preferred: Preferred,
    /// The fraction of the distance to the preferred configuration asked for at each step, in `(0, 1]`.
    pub gain: f64,
    /// The length of null-space step (radians or metres) below which the pull has settled.
    pub tolerance: f64,
}

impl NullSpace {
    /// A pull toward `preferred` with gain 0.1 and tolerance 1e-4.
    pub fn toward(preferred: Preferred) -> Self {
        NullSpace { preferred, gain: 0.1, tolerance: 1e-4 }
    }
}

/// Stall detection: an attempt is abandoned when its error stops falling fast, so that a wrapper
/// such as [`Restarts`](crate::Restarts) spends its iterations on a fresh start instead.
///
/// Every `window` steps the attempt compares its best error norm (the weighted `|e|`) with the best
/// at the previous check; if it has not fallen to `ratio` times that, the attempt ends as if its
/// iteration budget had run out ([`IkError::NotConverged`](crate::IkError::NotConverged) with the best
/// iterate, or that iterate if it is within the tolerances). An attempt whose task has converged is
/// never abandoned (a null-space pull may still be settling).
///
/// Newton-type steps cut the error by far more than 4x in 4 steps once they are near a solution, so
/// the default check (`window` 4, `ratio` 0.25) mostly ends attempts caught in a local minimum or
/// crawling along a limit. Without restarts it only makes failures cheaper.
///
/// ```
/// use kin_ik::{DampedLeastSquares, IkSolver, Restarts, Settings, Stall, Target};
///
/// let panda = kin_robots::panda::<f64>();
/// let goal = Target::Pose(panda.fk(&panda.limit_centres().add_scalar(0.4)));
/// let quick = Settings { stall: Some(Stall::default()), ..Settings::default() };
/// let solver = Restarts::new(DampedLeastSquares::default().with_settings(quick)).with_restarts(100);
/// let sol = solver.solve(&panda, &goal, &panda.limit_centres().add_scalar(-0.5))?;
/// assert!(sol.position_error <= 1e-6 && sol.orientation_error <= 1e-6);
/// assert_eq!(Stall::default(), Stall { window: 4, ratio: 0.25 });
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stall {
    /// Steps between two checks, at least 1.
    pub window: usize,
    /// The factor, in `(0, 1]`, by which the best error norm must fall over each window.
    pub ratio: f64,
}

impl Default for Stall {
    /// A window of 4 steps and a ratio of 0.25: the error must quarter every 4 steps.
    fn default() -> Self {
        Stall { window: 4, ratio: 0.25 }
    }
}

/// Settings shared by every solver: the driver owns termination, the limit policy and the null-space
/// term; a solver adds only its step rule.
///
/// Numbers are `f64` whatever the chain's scalar and are converted when a solve starts. Defaults:
/// 100 iterations, 1e-6 m and 1e-6 rad, limits clamped, no null-space term, no step clamp, no stall
/// detection.
///
/// # Tolerances and the scalar type
/// A tolerance finer than the scalar type resolves cannot be met, only run out of iterations. So the
/// tolerances a solve uses ([`Settings::tolerances`]) are never below what `T` resolves at the target:
/// `position_tolerance` is raised to `32 eps (1 + |p|)` metres (with `p` the target position) and
/// `orientation_tolerance` to `32 eps` radians, each times the largest weight of its rows, where `eps`
/// is `T`'s machine epsilon. In `f64` that is 7e-15 m at 1 m and changes nothing in practice; in `f32`
/// it is 7.6e-6 m at 1 m and 3.8e-6 rad, so the default settings mean "as close as `f32` gets" and an
/// `f32` chain solves with them.
///
/// ```
/// use kin_ik::{LimitPolicy, Settings};
///
/// let s = Settings { max_iterations: 500, limits: LimitPolicy::Ignore, ..Settings::default() };
/// assert_eq!(s.position_tolerance, 1e-6);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// The most steps one attempt takes (each evaluation of a rejected step counts too).
    pub max_iterations: usize,
    /// Converged when the weighted position error is at most this, in metres (at least the scalar's
    /// floor, see [`Settings::tolerances`]).
    pub position_tolerance: f64,
    /// Converged when the weighted orientation error is at most this, in radians (at least the
    /// scalar's floor, see [`Settings::tolerances`]).
    pub orientation_tolerance: f64,
    /// What to do with joint limits.
    pub limits: LimitPolicy,
    /// An optional pull toward a preferred configuration, for redundant chains.
    pub null_space: Option<NullSpace>,
    /// Scale every joint step down to at most this norm (radians or metres), if set.
    pub max_step: Option<f64>,
    /// Abandon an attempt whose error stops falling fast (see [`Stall`]), if set. Worth setting under
    /// [`Restarts`](crate::Restarts).
    pub stall: Option<Stall>,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            max_iterations: 100,
            position_tolerance: 1e-6,
            orientation_tolerance: 1e-6,
            limits: LimitPolicy::Clamp,
            null_space: None,
            max_step: None,
            stall: None,
        }
    }
}

/// How many machine epsilons of the scalar type the tolerances are at least (see [`Settings`]).
const TOLERANCE_FLOOR_EPS: f64 = 32.0;

impl Settings {
    /// The (weighted) position and orientation tolerances a solve for `target` in the scalar `T`
    /// converges within: `position_tolerance` and `orientation_tolerance`, each raised to the floor `T`
    /// resolves (see [`Settings`], "Tolerances and the scalar type").
    ///
    /// ```
    /// use kin_ik::{Settings, Target};
    /// use nalgebra::Point3;
    ///
    /// let s = Settings::default();
    /// assert_eq!(s.tolerances(&Target::Position(Point3::new(0.5f64, 0.0, 0.5))), (1e-6, 1e-6));
    /// let (p, r) = s.tolerances(&Target::Pose(nalgebra::Isometry3::<f32>::translation(0.5, 0.0, 0.5)));
    /// assert!(p > 1e-6 && p < 1e-5 && r > 1e-6 && r < 1e-5);
    /// ```
    pub fn tolerances<T: RealField + Copy>(&self, target: &Target<T>) -> (T, T) {
        let w = target.weights();
        let heaviest = |rows: core::ops::Range<usize>| rows.fold(T::zero(), |m, i| m.max(w[i]));
        let eps = T::default_epsilon() * nalgebra::convert::<f64, T>(TOLERANCE_FLOOR_EPS);
        let size = T::one() + crate::target::scaled_norm(target.position().coords.as_slice());
        let p = nalgebra::convert::<f64, T>(self.position_tolerance).max(eps * size * heaviest(0..3));
        let r = nalgebra::convert::<f64, T>(self.orientation_tolerance).max(eps * heaviest(3..6));
        (p, r)
    }

    /// The first setting that makes no sense, named, or `None`.
    pub(crate) fn invalid(&self) -> Option<&'static str> {
        let positive = |x: f64| x.is_finite() && x >= 0.0;
        if !positive(self.position_tolerance) {
            return Some("position_tolerance must be finite and non-negative");
        }
        if !positive(self.orientation_tolerance) {
            return Some("orientation_tolerance must be finite and non-negative");
        }
        if self.null_space.is_some_and(|ns| !(ns.gain.is_finite() && ns.gain > 0.0 && ns.gain <= 1.0)) {
            return Some("null_space.gain must be in (0, 1]");
        }
        if self.null_space.is_some_and(|ns| !(ns.tolerance.is_finite() && ns.tolerance > 0.0)) {
            return Some("null_space.tolerance must be finite and positive");
        }
        if self.max_step.is_some_and(|m| !(m.is_finite() && m > 0.0)) {
            return Some("max_step must be finite and positive");
        }
        if self.stall.is_some_and(|st| st.window == 0) {
            return Some("stall.window must be at least 1");
        }
        if self.stall.is_some_and(|st| !(st.ratio.is_finite() && st.ratio > 0.0 && st.ratio <= 1.0)) {
            return Some("stall.ratio must be in (0, 1]");
        }
        None
    }
}
