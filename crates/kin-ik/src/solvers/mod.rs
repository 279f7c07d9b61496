//! The step rules: each turns the weighted Jacobian and error into a joint step.

mod damped_least_squares;
mod jacobian_transpose;
mod pseudo_inverse;

pub use damped_least_squares::{DampedLeastSquares, Damping};
pub use jacobian_transpose::JacobianTranspose;
pub use pseudo_inverse::PseudoInverse;
