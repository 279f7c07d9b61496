use nalgebra::{RealField, SMatrix, SVector, Vector6};

use crate::Settings;
use crate::driver::{StepRule, StepState, c};
use crate::solver::driven_solver;

/// Newton–Raphson with the Moore–Penrose pseudo-inverse: `dq = step_scale * J^+ e`.
///
/// `J^+` is rank-revealing: singular values of `J` below `singular_value_cutoff` times the largest are
/// dropped rather than inverted, so a step at a singularity stays finite (it does not move along lost directions). Computed
/// as `J^T (J J^T)^+` from the 6x6 symmetric eigen-decomposition of `J J^T`. A full step
/// (`step_scale = 1`) converges quadratically near a solution and can overshoot far from one, so the
/// default settings bound every step to a norm of 0.5 (`settings.max_step`, radians and metres; set it
/// to `None` for the pure Newton step).
///
/// With [`Target::PositionZeroRotation`](crate::Target::PositionZeroRotation), limits off
/// ([`LimitPolicy::Ignore`](crate::LimitPolicy::Ignore)) and `max_step: None`, this is the lab report's
/// method.
///
/// ```
/// use kin_ik::{IkSolver, PseudoInverse, Target};
/// use nalgebra::{Point3, Vector4};
///
/// let arm = kin_robots::excavator::<f64>();
/// let sol = PseudoInverse::default().solve(
///     &arm,
///     &Target::Position(Point3::new(-3.0, 0.0, 3.0)),
///     &Vector4::new(0.0, -0.8, 0.8, 0.0),
/// )?;
/// assert!(sol.position_error <= 1e-6);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PseudoInverse {
    /// Termination, limits and the null-space term.
    pub settings: Settings,
    /// The fraction of the Newton step taken, in `(0, 1]` (default 1: the full step).
    pub step_scale: f64,
    /// Singular values of `J` below this fraction of its largest are treated as zero (default 1e-6;
    /// relative, so the same arm in millimetres or in hundreds of metres keeps the same directions).
    /// Never below what `T` resolves through `J J^T`: `8 sqrt(eps)`, 1.2e-7 in `f64`, 2.8e-3 in `f32`.
    pub singular_value_cutoff: f64,
}

impl Default for PseudoInverse {
    fn default() -> Self {
        PseudoInverse {
            settings: Settings { max_step: Some(0.5), ..Settings::default() },
            step_scale: 1.0,
            singular_value_cutoff: 1e-6,
        }
    }
}

impl PseudoInverse {
    /// The lab report's method: full Newton steps (`max_step: None`), joint limits ignored, converged
    /// at 1e-5 m; solve a [`Target::PositionZeroRotation`](crate::Target::PositionZeroRotation) with
    /// it to reproduce the report's iterations (docs/excavator.md).
    ///
    /// ```
    /// use kin_ik::{IkSolver, PseudoInverse, Target};
    /// use nalgebra::{Point3, Vector4};
    ///
    /// let arm = kin_robots::excavator::<f64>();
    /// let q0 = Vector4::new(0.0, -std::f64::consts::FRAC_PI_4, std::f64::consts::FRAC_PI_4, 0.0);
    /// let sol = PseudoInverse::lab_report().solve(&arm, &Target::PositionZeroRotation(Point3::new(-0.5, 0.0, 5.0)), &q0)?;
    /// assert_eq!(sol.iterations, 7); // the report's table: 8 rows, the first the guess
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn lab_report() -> Self {
        PseudoInverse::default().with_settings(Settings {
            limits: crate::LimitPolicy::Ignore,
            max_step: None,
            position_tolerance: 1e-5,
            ..Settings::default()
        })
    }
}

impl StepRule for PseudoInverse {
    fn validate(&self) -> Result<(), &'static str> {
        if !(self.step_scale.is_finite() && self.step_scale > 0.0 && self.step_scale <= 1.0) {
            return Err("PseudoInverse step_scale must be in (0, 1]");
        }
        if !(self.singular_value_cutoff.is_finite() && self.singular_value_cutoff >= 0.0) {
            return Err("PseudoInverse singular_value_cutoff must be finite and non-negative");
        }
        Ok(())
    }

    fn step<T: RealField + Copy, const N: usize>(
        &self,
        j: &SMatrix<T, 6, N>,
        e: &Vector6<T>,
        _cost: T,
        _rows: crate::driver::Rows,
        _state: &mut StepState<T>,
    ) -> SVector<T, N> {
        crate::linalg::pinv_step(j, e, c(self.singular_value_cutoff)) * c::<T>(self.step_scale)
    }
}

driven_solver!(PseudoInverse);
