#![doc = include_str!("../README.md")]
#![forbid(unsafe_code)]
#![cfg_attr(not(test), deny(clippy::unwrap_used, clippy::expect_used))]

mod error;
mod geometry;
mod model;

pub use error::ModelError;
pub use geometry::{BodyGeometry, MeshPaths, Piece, RobotGeometry, Shape, TriMesh};
pub use model::{Body, BodyFrame, Exclusion, ExclusionReason, Sphere, SphereModel};
