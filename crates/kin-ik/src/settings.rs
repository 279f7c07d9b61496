//! Settings every solver shares: termination, limits and the null-space term.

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

/// Settings shared by every solver: the driver owns termination, the limit policy and the null-space
/// term; a solver adds only its step rule.
///
/// Numbers are `f64` whatever the chain's scalar and are converted when a solve starts. Defaults:
/// 100 iterations, 1e-6 m and 1e-6 rad, limits clamped, no null-space term, no step clamp.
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
    /// Converged when the (weighted) position error is at most this, in metres.
    pub position_tolerance: f64,
    /// Converged when the (weighted) orientation error is at most this, in radians.
    pub orientation_tolerance: f64,
    /// What to do with joint limits.
    pub limits: LimitPolicy,
    /// An optional pull toward a preferred configuration, for redundant chains.
    pub null_space: Option<NullSpace>,
    /// Scale every joint step down to at most this norm (radians or metres), if set.
    pub max_step: Option<f64>,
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
        }
    }
}

impl Settings {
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
        None
    }
}
