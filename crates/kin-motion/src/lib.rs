#![doc = include_str!("../README.md")]
#![forbid(unsafe_code)]
#![cfg_attr(not(test), deny(clippy::unwrap_used, clippy::expect_used))]

mod error;
mod joint_path;
mod spline;

pub use error::RetimeError;
pub use joint_path::JointPath;
pub use spline::CubicSpline;
