#![doc = include_str!("../README.md")]
#![forbid(unsafe_code)]
#![cfg_attr(not(test), deny(clippy::unwrap_used, clippy::expect_used))]

mod cartesian;
mod dyn_cartesian;
mod path;
mod refusal;

pub use cartesian::{MAX_TRIALS, Method, PathSamples, Tolerances, follow, follow_checked};
pub use dyn_cartesian::{DynPathError, DynPathSamples, MethodChoice, follow_dyn};
pub use path::{CartesianPath, InvalidPath};
pub use refusal::{PathError, Refusal};
