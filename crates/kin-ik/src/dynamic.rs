//! IK on chains sized at run time ([`DynChain`]), with solvers chosen at run time.

use core::fmt::{Debug, Display};
use core::str::FromStr;

use kin_core::{Chain, DynChain, KinError, MAX_DOF, with_chain};
use nalgebra::{IsometryMatrix3, RealField, SVector};

use crate::{
    DampedLeastSquares, IkError, IkSolver, JacobianTranspose, PseudoInverse, Restarts, Settings, Solution, Target,
};

/// A [`Solution`] of a chain sized at run time: the same figures, with `q` as a slice.
///
/// Holds its joint values inline (at most [`MAX_DOF`]), so a solve allocates nothing.
///
/// ```
/// use kin_ik::{DampedLeastSquares, DynIkSolver, Target};
/// use nalgebra::Point3;
///
/// let arm = kin_core::DynChain::from(kin_robots::excavator::<f64>());
/// let target = Target::Position(Point3::new(-3.0, 0.0, 3.0));
/// let sol = DampedLeastSquares::default().solve_dyn(&arm, &target, &[0.0, -0.8, 0.8, 0.0])?;
/// assert_eq!(sol.q().len(), 4);
/// assert!(sol.position_error <= 1e-6);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, Copy)]
#[non_exhaustive]
pub struct DynSolution<T> {
    q: [T; MAX_DOF],
    dof: usize,
    /// The tool pose at `q`.
    pub pose: IsometryMatrix3<T>,
    /// As [`Solution::position_error`].
    pub position_error: T,
    /// As [`Solution::orientation_error`].
    pub orientation_error: T,
    /// As [`Solution::cost`].
    pub cost: T,
    /// As [`Solution::iterations`].
    pub iterations: usize,
    /// As [`Solution::total_iterations`].
    pub total_iterations: usize,
    /// As [`Solution::restarts`].
    pub restarts: usize,
}

impl<T: RealField + Copy> DynSolution<T> {
    /// The joint configuration, one value per joint.
    pub fn q(&self) -> &[T] {
        &self.q[..self.dof]
    }

    /// As [`Solution::evaluate`]: the solution `q` would be for `target` (its tool pose and errors, no
    /// iterations), for example the seed when a solve refused an unreachable target. A non-finite `q`
    /// gives non-finite errors.
    ///
    /// # Errors
    /// [`KinError::LengthMismatch`] if `q` does not have one value per joint.
    ///
    /// ```
    /// use kin_ik::{DynSolution, Target};
    /// use nalgebra::Point3;
    ///
    /// let arm = kin_core::DynChain::from(kin_robots::excavator::<f64>());
    /// let far = Target::Position(Point3::new(100.0, 0.0, 0.0));
    /// let seed = [0.0, -0.8, 0.8, 0.0];
    /// let sol = DynSolution::evaluate(&arm, &far, &seed)?;
    /// assert_eq!((sol.q(), sol.iterations), (&seed[..], 0));
    /// assert!(sol.position_error > 90.0);
    /// # Ok::<(), kin_core::KinError>(())
    /// ```
    pub fn evaluate(chain: &DynChain<T>, target: &Target<T>, q: &[T]) -> Result<Self, KinError> {
        if q.len() != chain.dof() {
            return Err(KinError::LengthMismatch { what: "q", expected: chain.dof(), found: q.len() });
        }
        Ok(with_chain!(chain, c => DynSolution::from(&Solution::evaluate(c, target, SVector::from_column_slice(q)))))
    }
}

impl<T: RealField + Copy, const N: usize> From<&Solution<T, N>> for DynSolution<T> {
    /// The same figures. `N` is at most [`MAX_DOF`]: another `N` does not compile.
    fn from(s: &Solution<T, N>) -> Self {
        const { assert!(N <= MAX_DOF, "a DynSolution holds at most MAX_DOF (12) joints") };
        let mut q = [T::zero(); MAX_DOF];
        q[..N].copy_from_slice(s.q.as_slice());
        DynSolution {
            q,
            dof: N,
            pose: s.pose,
            position_error: s.position_error,
            orientation_error: s.orientation_error,
            cost: s.cost,
            iterations: s.iterations,
            total_iterations: s.total_iterations,
            restarts: s.restarts,
        }
    }
}

impl<T: RealField + Copy> PartialEq for DynSolution<T> {
    fn eq(&self, o: &Self) -> bool {
        (self.q(), self.pose, self.position_error, self.orientation_error, self.cost)
            == (o.q(), o.pose, o.position_error, o.orientation_error, o.cost)
            && (self.iterations, self.total_iterations, self.restarts) == (o.iterations, o.total_iterations, o.restarts)
    }
}

/// Why a solve on a chain sized at run time failed: the [`IkError`] of the sized solve, or a seed of
/// the wrong length.
///
/// # When this occurs / how to handle it
/// As [`IkError`]; [`DynIkError::Length`] means the seed does not have one value per joint.
#[derive(Debug, Clone, thiserror::Error)]
#[non_exhaustive]
pub enum DynIkError<T: Debug + Display> {
    /// The seed's length is not the chain's number of joints ([`KinError::LengthMismatch`]).
    #[error(transparent)]
    Length(KinError),
    /// As [`IkError::NonFiniteTarget`].
    #[error("the target is not finite")]
    NonFiniteTarget,
    /// As [`IkError::NonFiniteSeed`].
    #[error("seed joint {joint} is not finite")]
    NonFiniteSeed {
        /// Zero-based joint index.
        joint: usize,
    },
    /// As [`IkError::InvalidWeights`].
    #[error("target weights must be non-negative and not all zero")]
    InvalidWeights,
    /// As [`IkError::InvalidSettings`].
    #[error("invalid settings: {0}")]
    InvalidSettings(&'static str),
    /// As [`IkError::Unreachable`].
    #[error("target at {distance} m from the base is beyond the chain's reach bound of {reach} m")]
    Unreachable {
        /// Distance of the target position from the base frame's origin, metres.
        distance: f64,
        /// The chain's reach bound, metres.
        reach: f64,
    },
    /// As [`IkError::OutOfRange`].
    #[error(
        "target at {distance} m from the base, weights up to {heaviest_weight}, is beyond what the solver's \
         arithmetic can judge: its squared tolerance overflows"
    )]
    OutOfRange {
        /// Distance of the target position from the base frame's origin, metres.
        distance: f64,
        /// The target's largest weight.
        heaviest_weight: f64,
    },
    /// As [`IkError::NotConverged`]: `best` is the best configuration found.
    #[error(
        "not converged after {} iterations ({} restarts): position error {}, orientation error {}",
        best.total_iterations, best.restarts, best.position_error, best.orientation_error
    )]
    NotConverged {
        /// The best configuration found.
        best: DynSolution<T>,
    },
    /// As [`IkError::InCollision`].
    #[error("every answer found collides ({attempts} attempts)")]
    InCollision {
        /// The first converged answer, in collision.
        best: DynSolution<T>,
        /// Attempts made.
        attempts: usize,
    },
}

impl<T: RealField + Copy, const N: usize> From<IkError<T, N>> for DynIkError<T> {
    fn from(e: IkError<T, N>) -> Self {
        match e {
            IkError::NonFiniteTarget => DynIkError::NonFiniteTarget,
            IkError::NonFiniteSeed { joint } => DynIkError::NonFiniteSeed { joint },
            IkError::InvalidWeights => DynIkError::InvalidWeights,
            IkError::InvalidSettings(why) => DynIkError::InvalidSettings(why),
            IkError::Unreachable { distance, reach } => DynIkError::Unreachable { distance, reach },
            IkError::OutOfRange { distance, heaviest_weight } => DynIkError::OutOfRange { distance, heaviest_weight },
            IkError::NotConverged { best } => DynIkError::NotConverged { best: DynSolution::from(&best) },
            IkError::InCollision { best, attempts } => {
                DynIkError::InCollision { best: DynSolution::from(&best), attempts }
            }
        }
    }
}

/// IK on a [`DynChain`]: any solver that solves every size from 1 to [`MAX_DOF`] (all of kin-ik's,
/// [`Restarts`] of them, and boxes of them) solves a chain sized at run time, by running its sized
/// solve on the chain inside, so the figures are the sized solve's, bit for bit.
///
/// Object-safe: `Box<dyn DynIkSolver<f64>>` holds a solver chosen at run time (see
/// [`SolverConfig`]).
///
/// ```
/// use kin_ik::{DynIkSolver, SolverConfig, SolverKind, Target};
///
/// let panda = kin_core::DynChain::from(kin_robots::panda::<f64>());
/// let kind: SolverKind = "dls".parse()?; // e.g. from a config file
/// let solver: Box<dyn DynIkSolver<f64>> = SolverConfig::new(kind, 50).build();
/// let goal = panda.fk(&[0.3, -0.4, 0.2, -2.0, 0.1, 1.8, 0.5])?;
/// let sol = solver.solve_dyn(&panda, &Target::Pose(goal), &panda.limit_centres())?;
/// assert!(sol.position_error <= 1e-6 && panda.within_limits(sol.q())?);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub trait DynIkSolver<T: RealField + Copy>: Send + Sync {
    /// Solves for `target` from `seed` (one value per joint).
    ///
    /// # Errors
    /// [`DynIkError::Length`] for a seed of the wrong length, and otherwise the [`IkError`] of the
    /// sized solve as a [`DynIkError`].
    fn solve_dyn(&self, chain: &DynChain<T>, target: &Target<T>, seed: &[T]) -> Result<DynSolution<T>, DynIkError<T>>;
}

/// The sized solve behind [`DynIkSolver::solve_dyn`].
fn solve_sized<T: RealField + Copy, const N: usize, S: IkSolver<T, N> + ?Sized>(
    solver: &S,
    chain: &Chain<T, N>,
    target: &Target<T>,
    seed: &[T],
) -> Result<DynSolution<T>, DynIkError<T>> {
    if seed.len() != N {
        return Err(DynIkError::Length(KinError::LengthMismatch { what: "seed", expected: N, found: seed.len() }));
    }
    match solver.solve(chain, target, &SVector::from_column_slice(seed)) {
        Ok(sol) => Ok(DynSolution::from(&sol)),
        Err(e) => Err(e.into()),
    }
}

impl<T: RealField + Copy, S> DynIkSolver<T> for S
where
    S: IkSolver<T, 1>
        + IkSolver<T, 2>
        + IkSolver<T, 3>
        + IkSolver<T, 4>
        + IkSolver<T, 5>
        + IkSolver<T, 6>
        + IkSolver<T, 7>
        + IkSolver<T, 8>
        + IkSolver<T, 9>
        + IkSolver<T, 10>
        + IkSolver<T, 11>
        + IkSolver<T, 12>,
{
    fn solve_dyn(&self, chain: &DynChain<T>, target: &Target<T>, seed: &[T]) -> Result<DynSolution<T>, DynIkError<T>> {
        with_chain!(chain, c => solve_sized(self, c, target, seed))
    }
}

/// A solver chosen by name: `"dls"`, `"pinv"` or `"transpose"` (as in a config file or on the
/// command line).
///
/// ```
/// use kin_ik::SolverKind;
///
/// assert_eq!("pinv".parse::<SolverKind>()?, SolverKind::PseudoInverse);
/// assert_eq!(SolverKind::DampedLeastSquares.name(), "dls");
/// let err = "newton".parse::<SolverKind>().unwrap_err();
/// assert_eq!(err.to_string(), "unknown solver `newton` (expected dls, pinv or transpose)");
/// # Ok::<(), kin_ik::UnknownSolver>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SolverKind {
    /// [`DampedLeastSquares`], `"dls"`.
    DampedLeastSquares,
    /// [`PseudoInverse`], `"pinv"`.
    PseudoInverse,
    /// [`JacobianTranspose`], `"transpose"`.
    JacobianTranspose,
}

impl SolverKind {
    /// Every kind, in the order of [`SolverKind::name`]s `dls`, `pinv`, `transpose`.
    pub const ALL: [SolverKind; 3] =
        [SolverKind::DampedLeastSquares, SolverKind::PseudoInverse, SolverKind::JacobianTranspose];

    /// The kind's name, as [`FromStr`] reads it.
    pub fn name(self) -> &'static str {
        match self {
            SolverKind::DampedLeastSquares => "dls",
            SolverKind::PseudoInverse => "pinv",
            SolverKind::JacobianTranspose => "transpose",
        }
    }
}

/// A solver name that is not `dls`, `pinv` or `transpose`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown solver `{name}` (expected dls, pinv or transpose)")]
pub struct UnknownSolver {
    /// The name given.
    pub name: String,
}

impl FromStr for SolverKind {
    type Err = UnknownSolver;

    fn from_str(s: &str) -> Result<Self, UnknownSolver> {
        SolverKind::ALL.into_iter().find(|k| k.name() == s).ok_or_else(|| UnknownSolver { name: s.to_owned() })
    }
}

/// A solver chosen at run time: its kind, its settings and its restarts, built into a
/// `Box<dyn DynIkSolver<T>>` by [`SolverConfig::build`].
///
/// With `restarts > 0` the solver is wrapped in [`Restarts`] (seeded with `seed`), and damped least
/// squares is [`DampedLeastSquares::for_restarts`]'s (with stall detection); with `restarts == 0` each
/// kind is its default solver. [`SolverConfig::new`] starts from that solver's settings, so changing
/// a field of `settings` changes only that.
///
/// ```
/// use kin_ik::{DampedLeastSquares, IkSolver, Restarts, SolverConfig, SolverKind};
///
/// let config = SolverConfig::new(SolverKind::DampedLeastSquares, 100);
/// assert_eq!(config.settings, *DampedLeastSquares::for_restarts().settings());
/// let mut plain = SolverConfig::new(SolverKind::JacobianTranspose, 0);
/// plain.settings.max_iterations = 5000; // the transpose's default is 2000
/// let _solver = plain.build::<f64>();
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolverConfig {
    /// Which solver.
    pub kind: SolverKind,
    /// Attempts after the first, from random configurations (0: none).
    pub restarts: usize,
    /// The restarts' generator seed (as [`Restarts::seed`]).
    pub seed: u64,
    /// The settings every attempt iterates with.
    pub settings: Settings,
}

impl SolverConfig {
    /// The kind's default solver, with `restarts` restarts and generator seed 0.
    pub fn new(kind: SolverKind, restarts: usize) -> Self {
        let settings = match kind {
            SolverKind::DampedLeastSquares if restarts > 0 => DampedLeastSquares::for_restarts().settings,
            SolverKind::DampedLeastSquares => DampedLeastSquares::default().settings,
            SolverKind::PseudoInverse => PseudoInverse::default().settings,
            SolverKind::JacobianTranspose => JacobianTranspose::default().settings,
        };
        SolverConfig { kind, restarts, seed: 0, settings }
    }

    /// The solver.
    pub fn build<T: RealField + Copy>(&self) -> Box<dyn DynIkSolver<T>> {
        fn wrap<T: RealField + Copy, S: DynIkSolver<T> + 'static>(
            inner: S,
            config: &SolverConfig,
        ) -> Box<dyn DynIkSolver<T>>
        where
            Restarts<S>: DynIkSolver<T>,
        {
            if config.restarts == 0 {
                Box::new(inner)
            } else {
                Box::new(Restarts::new(inner).with_restarts(config.restarts).with_seed(config.seed))
            }
        }
        let settings = self.settings;
        match self.kind {
            SolverKind::DampedLeastSquares => {
                let base =
                    if self.restarts > 0 { DampedLeastSquares::for_restarts() } else { DampedLeastSquares::default() };
                wrap(base.with_settings(settings), self)
            }
            SolverKind::PseudoInverse => wrap(PseudoInverse::default().with_settings(settings), self),
            SolverKind::JacobianTranspose => wrap(JacobianTranspose::default().with_settings(settings), self),
        }
    }
}
