#![doc = include_str!("../README.md")]
#![forbid(unsafe_code)]
#![cfg_attr(not(test), deny(clippy::unwrap_used, clippy::expect_used))]

pub mod batch;
pub mod driver;
mod dynamic;
mod error;
mod linalg;
mod quintic;
mod restarts;
mod settings;
mod solution;
mod solver;
mod solvers;
mod target;
mod trajectory;

pub use dynamic::{DynIkError, DynIkSolver, DynSolution, SolverConfig, SolverKind, UnknownSolver};
pub use error::IkError;
pub use quintic::{InvalidQuintic, JointSample, Quintic};
pub use restarts::Restarts;
pub use settings::{LimitPolicy, NullSpace, Preferred, Settings, Stall};
pub use solution::{Iteration, Observer, Solution, Trace};
pub use solver::IkSolver;
pub use solvers::{DampedLeastSquares, Damping, JacobianTranspose, PseudoInverse};
pub use target::Target;
pub use trajectory::{CartesianPath, PathError, Segments, Waypoint, straight_line};
