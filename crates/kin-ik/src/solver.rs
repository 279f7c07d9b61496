//! The one trait every solver implements.

use kin_core::Chain;
use nalgebra::{RealField, SVector};

use crate::{IkError, Observer, Settings, Solution, Target};

/// An inverse-kinematics solver for chains of `N` joints over the scalar `T`.
///
/// Object-safe, so solvers are swapped at run time as `Box<dyn IkSolver<f64, N>>`, and `Send + Sync`,
/// so one solver serves many threads. A solver is immutable: it holds its settings, and the same
/// inputs always give the same answer.
///
/// ```
/// use kin_ik::{DampedLeastSquares, IkSolver, JacobianTranspose, PseudoInverse, Target};
/// use nalgebra::{Point3, Vector4};
///
/// let arm = kin_robots::excavator::<f64>();
/// let target = Target::Position(Point3::new(-3.0, 0.0, 3.0));
/// let seed = Vector4::new(0.0, -0.8, 0.8, 0.0);
/// let solvers: Vec<Box<dyn IkSolver<f64, 4>>> = vec![
///     Box::new(PseudoInverse::default()),
///     Box::new(DampedLeastSquares::default()),
///     Box::new(JacobianTranspose::default()),
/// ];
/// for solver in &solvers {
///     let sol = solver.solve(&arm, &target, &seed)?;
///     assert!((arm.fk(&sol.q).translation.vector - target.position().coords).norm() < 1e-6);
/// }
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub trait IkSolver<T: RealField + Copy, const N: usize>: Send + Sync {
    /// Solves for `target` from `seed`, reporting every iteration to `observer`.
    ///
    /// # Errors
    /// See [`IkError`]: invalid input is refused before iterating; [`IkError::NotConverged`] carries
    /// the best configuration found.
    fn solve_observed(
        &self,
        chain: &Chain<T, N>,
        target: &Target<T>,
        seed: &SVector<T, N>,
        observer: &mut dyn Observer<T, N>,
    ) -> Result<Solution<T, N>, IkError<T, N>>;

    /// Solves for `target` from `seed`.
    ///
    /// # Errors
    /// As [`IkSolver::solve_observed`].
    fn solve(
        &self,
        chain: &Chain<T, N>,
        target: &Target<T>,
        seed: &SVector<T, N>,
    ) -> Result<Solution<T, N>, IkError<T, N>> {
        self.solve_observed(chain, target, seed, &mut ())
    }

    /// The settings the solver iterates with (for a wrapper: its inner solver's).
    fn settings(&self) -> &Settings;
}

impl<T: RealField + Copy, const N: usize, S: IkSolver<T, N> + ?Sized> IkSolver<T, N> for Box<S> {
    fn solve_observed(
        &self,
        chain: &Chain<T, N>,
        target: &Target<T>,
        seed: &SVector<T, N>,
        observer: &mut dyn Observer<T, N>,
    ) -> Result<Solution<T, N>, IkError<T, N>> {
        (**self).solve_observed(chain, target, seed, observer)
    }

    fn settings(&self) -> &Settings {
        (**self).settings()
    }
}

/// Implements [`IkSolver`] for a step rule with a `settings` field, through the shared driver, and
/// gives it the inherent `settings` and `with_settings`.
macro_rules! driven_solver {
    ($ty:ident) => {
        impl $ty {
            /// The same solver with other settings.
            pub fn with_settings(mut self, settings: $crate::Settings) -> Self {
                self.settings = settings;
                self
            }

            /// The settings it iterates with (also [`IkSolver::settings`](crate::IkSolver::settings),
            /// which needs the scalar and `N` spelled out when called on the concrete type).
            pub fn settings(&self) -> &$crate::Settings {
                &self.settings
            }
        }

        impl<T: nalgebra::RealField + Copy, const N: usize> $crate::IkSolver<T, N> for $ty {
            fn solve_observed(
                &self,
                chain: &kin_core::Chain<T, N>,
                target: &$crate::Target<T>,
                seed: &nalgebra::SVector<T, N>,
                observer: &mut dyn $crate::Observer<T, N>,
            ) -> Result<$crate::Solution<T, N>, $crate::IkError<T, N>> {
                $crate::driver::solve(self, &self.settings, chain, target, seed, observer)
            }

            fn settings(&self) -> &$crate::Settings {
                &self.settings
            }
        }
    };
}
pub(crate) use driven_solver;
