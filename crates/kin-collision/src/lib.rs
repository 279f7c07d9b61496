#![doc = include_str!("../README.md")]
#![forbid(unsafe_code)]
#![cfg_attr(not(test), deny(clippy::unwrap_used, clippy::expect_used))]

mod checker;
mod collision_free;
pub mod distance;
mod error;
mod model;
mod points;
pub mod scene;
pub mod segment;

pub use checker::{Clearance, Collision, CollisionChecker};
pub use collision_free::CollisionFree;
pub use error::{CollisionError, SceneError};
pub use model::{Body, BodyFrame, Exclusion, ExclusionReason, Sphere, SphereModel};
pub use points::PointCloud;
pub use scene::{Capsule, Cuboid, Cylinder, HalfSpace, Obstacle, Scene};
