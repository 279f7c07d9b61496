#![doc = include_str!("../README.md")]
#![forbid(unsafe_code)]
#![cfg_attr(not(test), deny(clippy::unwrap_used, clippy::expect_used))]

mod error;
mod exact;
mod file;
mod fit;
mod geometry;
mod model;
mod pairs;
mod svg;

pub use error::ModelError;
pub use fit::{FitOptions, SphereFit, fit_spheres};
pub use geometry::{BodyGeometry, MeshPaths, Piece, RobotGeometry, Shape, TriMesh};
pub use model::{Body, BodyFrame, Exclusion, ExclusionReason, Sphere, SphereModel};
pub use pairs::{PairOptions, Pairs, choose_pairs, srdf_disabled_pairs};
pub use svg::spheres_svg;
