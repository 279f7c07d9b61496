#![doc = include_str!("../README.md")]
#![cfg_attr(not(feature = "std"), no_std)]
#![forbid(unsafe_code)]
#![cfg_attr(not(test), deny(clippy::unwrap_used, clippy::expect_used))]

mod batch;
mod chain;
#[cfg(feature = "std")]
mod dyn_chain;
mod error;
mod jacobian;
mod joint;
mod kinematics;
mod lanes;
mod random;
#[cfg(feature = "serde")]
pub mod robot_file;
mod scalar_switch;
#[cfg(feature = "proptest-support")]
pub mod strategies;
mod trig;

pub use batch::batch_instruction_set;
pub use chain::Chain;
#[cfg(feature = "std")]
pub use dyn_chain::{DynChain, MAX_DOF};
pub use error::KinError;
pub use joint::{Dh, Joint, JointKind, Limits};
pub use random::SplitMix64;
pub use scalar_switch::{SCALAR_ENV, scalar_forced};
pub use trig::sin_cos;

/// The nalgebra version kin-core is built on, re-exported so users name the same types.
pub use nalgebra;
