//! The sphere model of a robot: bodies, their spheres, and the pairs of bodies that are checked.

use kin_core::DynChain;
use nalgebra::Point3;

use crate::{FitOptions, ModelError, PairOptions, RobotGeometry, choose_pairs, fit_spheres};

/// A ball: its centre (metres) in the frame of the body that holds it, and its radius (metres).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sphere {
    /// The centre, in the body's frame ([`BodyFrame`]).
    pub center: Point3<f64>,
    /// The radius, metres; finite and non-negative.
    pub radius: f64,
}

/// The frame a body's spheres are expressed in, and so what moves the body.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum BodyFrame {
    /// The chain's world frame (the URDF base link's frame): the fixed part of the robot.
    Base,
    /// Link frame {i+1} of the chain, `chain.link_frames(q)[i]`: the body moved by chain joint `i`
    /// (0-based).
    Link(usize),
}

/// What one chain joint moves (or the fixed part), with every link hung on it by fixed joints.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    /// The joint's child link in the URDF, or the chain's base link for [`BodyFrame::Base`].
    pub name: String,
    /// The frame its spheres are expressed in.
    pub frame: BodyFrame,
    /// Its spheres.
    pub spheres: Vec<Sphere>,
}

/// Why a pair of bodies is not checked for self-collision.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ExclusionReason {
    /// The bodies are joined by one joint.
    Adjacent,
    /// The pair collides in at least 95 % of random configurations within the limits.
    Always,
    /// The user (or an SRDF's `<disable_collisions>`) disabled it.
    User,
}

/// A pair of bodies (indices into [`SphereModel::bodies`]) that is not checked, and why.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Exclusion {
    /// The first body's index.
    pub a: usize,
    /// The second body's index.
    pub b: usize,
    /// Why the pair is not checked.
    pub reason: ExclusionReason,
}

/// A robot's sphere model: every body with its spheres, the body pairs checked for self-collision and
/// those excluded, and the overshoot ε (metres): how far any sphere reaches outside the geometry it
/// covers.
#[derive(Debug, Clone, PartialEq)]
pub struct SphereModel {
    bodies: Vec<Body>,
    checked: Vec<(usize, usize)>,
    excluded: Vec<Exclusion>,
    overshoot: f64,
}

impl SphereModel {
    /// A model from its parts. `checked` and `excluded` hold indices into `bodies`, `a < b`.
    pub fn from_parts(
        bodies: Vec<Body>,
        checked: Vec<(usize, usize)>,
        excluded: Vec<Exclusion>,
        overshoot: f64,
    ) -> Self {
        SphereModel { bodies, checked, excluded, overshoot }
    }

    /// Fits spheres to `geometry` ([`fit_spheres`]) and chooses the checked pairs ([`choose_pairs`])
    /// with `chain` (the chain of the same base and tip, which moves the bodies).
    ///
    /// # Errors
    /// Those of [`fit_spheres`] and [`choose_pairs`].
    ///
    /// ```
    /// use kin_collision::{FitOptions, PairOptions, RobotGeometry, SphereModel};
    /// let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data");
    /// let urdf = format!("{dir}/example-robot-data/robots/ur_description/urdf/ur5_robot.urdf");
    /// let geometry = RobotGeometry::from_urdf_file(&urdf, "base_link", "tool0", &[dir.into()])?;
    /// let chain = kin_urdf::load_dyn_chain::<f64>(&std::fs::read_to_string(&urdf)?, Some("base_link"), Some("tool0"))?;
    /// let fit = FitOptions { max_spheres: Some(30), overshoot: None, resolution: 16 };
    /// let model = SphereModel::build(&geometry, &chain, &fit, &PairOptions { samples: 50, ..Default::default() })?;
    /// assert_eq!(model.bodies().len(), 7);
    /// assert!(model.bodies().iter().map(|b| b.spheres.len()).sum::<usize>() <= 30);
    /// assert_eq!(model.checked_pairs().len() + model.excluded_pairs().len(), 7 * 6 / 2);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn build(
        geometry: &RobotGeometry,
        chain: &DynChain<f64>,
        fit: &FitOptions,
        pairs: &PairOptions,
    ) -> Result<Self, ModelError> {
        let fit = fit_spheres(geometry, fit)?;
        let chosen = choose_pairs(geometry, &fit.bodies, chain, pairs)?;
        Ok(SphereModel::from_parts(fit.bodies, chosen.checked, chosen.excluded, fit.overshoot))
    }

    /// The index of the body named `name` in [`SphereModel::bodies`].
    pub fn body_index(&self, name: &str) -> Option<usize> {
        self.bodies.iter().position(|b| b.name == name)
    }

    /// The bodies, fixed part first, then in chain order.
    pub fn bodies(&self) -> &[Body] {
        &self.bodies
    }

    /// The body pairs checked for self-collision, as indices into [`SphereModel::bodies`], `a < b`.
    pub fn checked_pairs(&self) -> &[(usize, usize)] {
        &self.checked
    }

    /// The body pairs not checked, each with its reason.
    pub fn excluded_pairs(&self) -> &[Exclusion] {
        &self.excluded
    }

    /// ε, metres: how far any sphere reaches outside the geometry it covers.
    pub fn overshoot(&self) -> f64 {
        self.overshoot
    }
}
