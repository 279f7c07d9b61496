#![doc = include_str!("../README.md")]
#![forbid(unsafe_code)]
#![cfg_attr(not(test), deny(clippy::unwrap_used, clippy::expect_used))]

mod constraints;
mod error;
mod joint_path;
mod limits;
mod lp2;
mod retime;
mod spline;
mod trajectory;

pub use error::RetimeError;
pub use joint_path::JointPath;
pub use limits::JointLimits;
pub use retime::{DEFAULT_GRIDPOINTS, MAX_PATH_SPEED_SQUARED, Parameterization, RetimeOptions, retime};
pub use spline::CubicSpline;
pub use trajectory::{MAX_SAMPLES, Trajectory};
