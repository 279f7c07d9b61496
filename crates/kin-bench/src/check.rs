//! The protocol's own success test, independent of what a solver reports.

use kin_core::Chain;
use nalgebra::{Isometry3, SVector};

/// Position tolerance of the protocol, metres.
pub const POSITION_TOLERANCE: f64 = 1e-5;
/// Orientation tolerance of the protocol, radians (the angle of `R_solution^T R_target`).
pub const ORIENTATION_TOLERANCE: f64 = 1e-4;

/// How one answer measures up against its target.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Verdict {
    /// Distance from the tool origin to the target position, metres.
    pub position_error: f64,
    /// The angle between the tool orientation and the target's, radians (0 for position targets).
    pub orientation_error: f64,
    /// Whether every joint is within its limits.
    pub within_limits: bool,
}

impl Verdict {
    /// Within 1e-5 m, within 1e-4 rad (full-pose targets only) and within the limits.
    pub fn success(&self) -> bool {
        self.within_limits
            && self.position_error <= POSITION_TOLERANCE
            && self.orientation_error <= ORIENTATION_TOLERANCE
    }
}

/// Judges `q` against `target` on `chain` with kin's forward kinematics; `full_pose` false judges the
/// position only.
///
/// ```
/// use kin_bench::check::judge;
///
/// let panda = kin_robots::panda::<f64>();
/// let q = panda.limit_centres();
/// let v = judge(&panda, &q, &panda.fk(&q), true);
/// assert!(v.success());
/// ```
pub fn judge<const N: usize>(
    chain: &Chain<f64, N>,
    q: &SVector<f64, N>,
    target: &Isometry3<f64>,
    full_pose: bool,
) -> Verdict {
    let pose = chain.fk(q);
    let position_error = (pose.translation.vector - target.translation.vector).norm();
    let orientation_error = if full_pose { pose.rotation.angle_to(&target.rotation) } else { 0.0 };
    let finite = position_error.is_finite() && orientation_error.is_finite();
    Verdict {
        position_error: if finite { position_error } else { f64::INFINITY },
        orientation_error: if finite { orientation_error } else { f64::INFINITY },
        within_limits: chain.within_limits(q),
    }
}
