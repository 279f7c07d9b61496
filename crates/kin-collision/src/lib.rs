#![doc = include_str!("../README.md")]
#![forbid(unsafe_code)]
#![cfg_attr(not(test), deny(clippy::unwrap_used, clippy::expect_used))]

mod model;

pub use model::{Body, BodyFrame, Exclusion, ExclusionReason, Sphere, SphereModel};
