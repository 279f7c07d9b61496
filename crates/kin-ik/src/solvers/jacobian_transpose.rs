use nalgebra::{RealField, SMatrix, SVector, Vector6};

use crate::Settings;
use crate::driver::{StepRule, StepState};
use crate::solver::driven_solver;

/// The Jacobian transpose method: `dq = alpha J^T e`, with Buss's step length
/// `alpha = <e, J J^T e> / |J J^T e|^2` (the step that best reduces the error along `J J^T e` to first
/// order; S. R. Buss, *Introduction to Inverse Kinematics with Jacobian Transpose, Pseudoinverse and
/// Damped Least Squares methods*, 2004).
///
/// Needs no matrix decomposition and never blows up at singularities, but converges linearly: it gets a
/// default budget of 2000 iterations.
///
/// ```
/// use kin_ik::{IkSolver, JacobianTranspose, Target};
/// use nalgebra::{Point3, Vector4};
///
/// let arm = kin_robots::excavator::<f64>();
/// let sol = JacobianTranspose::default().solve(
///     &arm,
///     &Target::Position(Point3::new(-3.0, 0.0, 3.0)),
///     &Vector4::new(0.0, -0.8, 0.8, 0.0),
/// )?;
/// assert!(sol.position_error <= 1e-6);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JacobianTranspose {
    /// Termination, limits and the null-space term.
    pub settings: Settings,
}

impl Default for JacobianTranspose {
    fn default() -> Self {
        JacobianTranspose { settings: Settings { max_iterations: 2000, ..Settings::default() } }
    }
}

impl StepRule for JacobianTranspose {
    fn step<T: RealField + Copy, const N: usize>(
        &self,
        j: &SMatrix<T, 6, N>,
        e: &Vector6<T>,
        _cost: T,
        _rows: crate::driver::Rows,
        _state: &mut StepState<T>,
    ) -> SVector<T, N> {
        let g = j.transpose() * e;
        let jg = j * g;
        let denom = jg.norm_squared();
        if denom > T::zero() { g * (e.dot(&jg) / denom) } else { SVector::zeros() }
    }
}

driven_solver!(JacobianTranspose);
