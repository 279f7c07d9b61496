use nalgebra::{RealField, SMatrix, SVector, Vector6};

use crate::Settings;
use crate::driver::{StepRule, StepState, c};
use crate::solver::driven_solver;

/// How [`DampedLeastSquares`] chooses its damping `lambda^2`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Damping {
    /// A constant `lambda` (metres or radians): every step is taken, `lambda^2 = lambda * lambda`.
    Fixed {
        /// The damping factor.
        lambda: f64,
    },
    /// Levenberg–Marquardt with error-dependent damping (T. Sugihara, *Solvability-unconcerned inverse
    /// kinematics by the Levenberg–Marquardt method*, IEEE T-RO 27(5), 2011; C. Chan and P. Lawrence,
    /// 1988): `lambda^2 = mu * E + bias * s^2`, with `E = |e|^2 / 2` the current weighted cost, so the damping
    /// fades as the error does. A step that does not lower the cost is taken back and `mu` multiplied
    /// by 10; an accepted step divides `mu` by 10, down to `mu_min`.
    Adaptive {
        /// `mu` at the first step and its floor (Sugihara's 1). Under [`Restarts`](crate::Restarts)
        /// with [`Stall`](crate::Stall) detection, 0.1 (longer steps far from a solution) needs
        /// fewer iterations on the benchmark workload (`docs/benchmarks.md`).
        mu_min: f64,
        /// The bias added to `lambda^2`, which keeps the step finite at singularities (Sugihara's
        /// `w_bar_N`; he suggests 1e-3 for arms about a metre long without step rejection; with it,
        /// the default 1e-6 converges in far fewer iterations near a solution). Relative to the
        /// Jacobian's scale: the term added is `bias * s^2`, with `s^2` the smaller of the mean
        /// squared row norms of the weighted Jacobian's position rows and of its rotation rows (each
        /// counted only if used and not zero). So the same arm in millimetres or in hundreds of
        /// metres is damped alike; an absolute bias would swamp a millimetre arm's position rows.
        bias: f64,
    },
}

/// Damped least squares: `dq = J^T (J J^T + lambda^2 I)^-1 e`, the step that minimises
/// `|J dq - e|^2 + lambda^2 |dq|^2`.
///
/// The damping trades accuracy of a step for its size near singularities (Nakamura & Hanafusa 1986,
/// Wampler 1986). The default, [`Damping::Adaptive`], is the most robust mode: it solves from poor seeds,
/// through singular configurations and toward unreachable targets (ending at the closest point). The
/// system solved is the smaller of `J^T J + lambda^2 I` (N x N) and `J J^T + lambda^2 I` (6 x 6), by
/// Cholesky factorisation.
///
/// ```
/// use kin_ik::{DampedLeastSquares, Damping, IkSolver, Target};
/// use nalgebra::{Point3, Vector4};
///
/// let arm = kin_robots::excavator::<f64>();
/// let target = Target::Position(Point3::new(-3.0, 0.0, 3.0));
/// let seed = Vector4::new(0.0, -0.8, 0.8, 0.0);
/// let adaptive = DampedLeastSquares::default().solve(&arm, &target, &seed)?;
/// let fixed = DampedLeastSquares { damping: Damping::Fixed { lambda: 0.05 }, ..Default::default() }
///     .solve(&arm, &target, &seed)?;
/// assert!(adaptive.position_error <= 1e-6 && fixed.position_error <= 1e-6);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DampedLeastSquares {
    /// Termination, limits and the null-space term.
    pub settings: Settings,
    /// How the damping is chosen.
    pub damping: Damping,
}

impl Default for DampedLeastSquares {
    fn default() -> Self {
        DampedLeastSquares { settings: Settings::default(), damping: Damping::Adaptive { mu_min: 1.0, bias: 1e-6 } }
    }
}

impl DampedLeastSquares {
    /// The configuration to wrap in [`Restarts`](crate::Restarts): adaptive damping with `mu_min` 0.1
    /// (longer steps far from a solution) and [`Stall`](crate::Stall) detection, so that an attempt
    /// heading nowhere hands over to a restart after a few steps instead of spending its whole budget.
    /// On its own, without restarts, prefer [`DampedLeastSquares::default`], which never gives up early.
    /// This is the configuration the benchmark protocol measures (`docs/benchmarks.md`).
    ///
    /// ```
    /// use kin_ik::{DampedLeastSquares, IkSolver, Restarts, Target};
    /// use nalgebra::SVector;
    ///
    /// let panda = kin_robots::panda::<f64>();
    /// let q = SVector::<f64, 7>::from_column_slice(&[0.3, -0.4, 0.2, -2.0, 0.1, 1.8, 0.5]);
    /// let solver = Restarts::new(DampedLeastSquares::for_restarts()).with_restarts(100);
    /// let sol = solver.solve(&panda, &Target::Pose(panda.fk(&q)), &panda.limit_centres())?;
    /// assert!(sol.position_error <= 1e-6 && sol.orientation_error <= 1e-6);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn for_restarts() -> Self {
        DampedLeastSquares {
            settings: Settings { stall: Some(crate::Stall::default()), ..Settings::default() },
            damping: Damping::Adaptive { mu_min: 0.1, bias: 1e-6 },
        }
    }
}

impl StepRule for DampedLeastSquares {
    fn validate(&self) -> Result<(), &'static str> {
        match self.damping {
            Damping::Fixed { lambda } if !(lambda.is_finite() && lambda >= 0.0) => {
                Err("Damping::Fixed lambda must be finite and non-negative")
            }
            Damping::Adaptive { mu_min, .. } if !(mu_min.is_finite() && mu_min > 0.0) => {
                Err("Damping::Adaptive mu_min must be finite and positive")
            }
            Damping::Adaptive { bias, .. } if !(bias.is_finite() && bias >= 0.0) => {
                Err("Damping::Adaptive bias must be finite and non-negative")
            }
            _ => Ok(()),
        }
    }

    fn rejects_worse(&self) -> bool {
        matches!(self.damping, Damping::Adaptive { .. })
    }

    fn initial_state<T: RealField + Copy>(&self) -> StepState<T> {
        let mu = match self.damping {
            Damping::Adaptive { mu_min, .. } => c(mu_min),
            Damping::Fixed { .. } => T::zero(),
        };
        StepState { mu, damping: T::zero() }
    }

    fn step<T: RealField + Copy, const N: usize>(
        &self,
        j: &SMatrix<T, 6, N>,
        e: &Vector6<T>,
        cost: T,
        rows: crate::driver::Rows,
        state: &mut StepState<T>,
    ) -> SVector<T, N> {
        let lambda2 = match self.damping {
            Damping::Fixed { lambda } => c::<T>(lambda * lambda),
            Damping::Adaptive { bias, .. } => state.mu * cost + c::<T>(bias) * crate::linalg::row_scale2(j, rows),
        };
        state.damping = lambda2;
        // Only a zero damping at a singular J fails to factorise; then no step is the honest answer.
        crate::linalg::dls_step(j, e, lambda2, rows).unwrap_or_else(SVector::zeros)
    }

    fn accepted<T: RealField + Copy>(&self, state: &mut StepState<T>) {
        if let Damping::Adaptive { mu_min, .. } = self.damping {
            state.mu = (state.mu * c(0.1)).max(c(mu_min));
        }
    }

    fn rejected<T: RealField + Copy>(&self, state: &mut StepState<T>) {
        state.mu = (state.mu * c(10.0)).min(c(1e12));
    }
}

driven_solver!(DampedLeastSquares);
