//! The `k` crate (0.32) as the peer: the same chains, built from the same modified-DH rows, and its
//! `JacobianIkSolver` with random restarts.
//!
//! k puts a joint's fixed origin before its motion, so modified-DH joint i becomes the origin
//! `RotX(alpha_{i-1}) TransX(a_{i-1}) TransZ(d_i) RotZ(theta_i offset)` followed by a rotation about the
//! local z axis (a prismatic joint: origin `RotX TransX RotZ(theta_i) TransZ(d_i offset)`, then a slide
//! along z). The base is folded into the first origin and the tool is a fixed last node.

use k::nalgebra as kna;
use k::{InverseKinematicsSolver, JacobianIkSolver, JointType, NodeBuilder, SerialChain, SubsetOf};
use kin_core::{Chain, JointKind, Limits};
use nalgebra::SVector;

use crate::SplitMix64;

fn iso<T: k::RealField + SubsetOf<f64>>(x: &nalgebra::Isometry3<f64>) -> kna::Isometry3<T> {
    let t = x.translation.vector;
    let q = x.rotation.coords;
    let c = kna::convert::<f64, T>;
    kna::Isometry3::from_parts(
        kna::Translation3::new(c(t.x), c(t.y), c(t.z)),
        kna::UnitQuaternion::new_unchecked(kna::Quaternion::new(c(q.w), c(q.x), c(q.y), c(q.z))),
    )
}

/// `chain` rebuilt as a k `SerialChain` over the scalar `T` (its parameters read in f64).
///
/// ```
/// let panda = kin_robots::panda::<f64>();
/// let arm = kin_bench::peer::k_chain::<f64, 7>(&panda);
/// let q = panda.limit_centres();
/// arm.set_joint_positions(q.as_slice()).unwrap();
/// let theirs = arm.end_transform().translation.vector;
/// let ours = panda.fk(&q).translation.vector;
/// assert!((0..3).all(|i| (theirs[i] - ours[i]).abs() < 1e-12));
/// ```
pub fn k_chain<T: k::RealField + SubsetOf<f64>, const N: usize>(chain: &Chain<f64, N>) -> SerialChain<T> {
    let c = kna::convert::<f64, T>;
    let mut nodes = Vec::with_capacity(N + 1);
    for (i, j) in chain.joints().iter().enumerate() {
        let twist = nalgebra::Isometry3::rotation(nalgebra::Vector3::x() * j.alpha());
        let slide_x = nalgebra::Isometry3::translation(j.a(), 0.0, 0.0);
        let turn = nalgebra::Isometry3::rotation(nalgebra::Vector3::z() * j.theta());
        let slide_z = nalgebra::Isometry3::translation(0.0, 0.0, j.d());
        let mut origin = twist * slide_x * slide_z * turn;
        if i == 0 {
            origin = chain.base() * origin;
        }
        let joint_type = match j.kind() {
            JointKind::Revolute => JointType::Rotational { axis: kna::Vector3::z_axis() },
            JointKind::Prismatic => JointType::Linear { axis: kna::Vector3::z_axis() },
        };
        let limits = match j.limits() {
            Limits::Bounded { lower, upper } => Some((c(lower)..=c(upper)).into()),
            Limits::Continuous => None,
        };
        let node =
            NodeBuilder::new().name(&format!("joint{i}")).joint_type(joint_type).limits(limits).origin(iso(&origin));
        nodes.push(node.into_node());
    }
    let tool = NodeBuilder::new().name("tool").origin(iso(chain.tool())).into_node();
    nodes.push(tool);
    for w in nodes.windows(2) {
        w[1].set_parent(&w[0]);
    }
    // `nodes` is never empty: it holds at least the tool.
    match nodes.last() {
        Some(end) => SerialChain::from_end(end),
        None => unreachable!("the tool node is always there"),
    }
}

/// k's solver with its defaults (0.001 m, 0.005 rad, multiplier 0.5, 10 iterations).
pub fn k_default() -> JacobianIkSolver<f64> {
    JacobianIkSolver::default()
}

/// k's solver asked for the protocol's tolerances (1e-5 m, 1e-4 rad) with `iterations` iterations.
pub fn k_strict(iterations: usize) -> JacobianIkSolver<f64> {
    JacobianIkSolver::new(crate::check::POSITION_TOLERANCE, crate::check::ORIENTATION_TOLERANCE, 0.5, iterations)
}

/// What one k solve returned.
#[derive(Debug, Clone, Copy)]
pub struct KOutcome<const N: usize> {
    /// The configuration k left the arm in (the seed of the last attempt if k failed).
    pub q: SVector<f64, N>,
    /// Whether k reported success.
    pub converged: bool,
    /// Attempts after the first.
    pub restarts: usize,
}

/// k's solver with random restarts: the peer rows of the IK protocol.
#[derive(Debug)]
pub struct KPeer {
    /// The solver each attempt runs.
    pub solver: JacobianIkSolver<f64>,
    /// Attempts after the first, each from a configuration drawn uniformly within the limits.
    pub restarts: usize,
    /// Constrain the translation only (a position target).
    pub position_only: bool,
}

impl KPeer {
    /// Solves with k from `seed`, then from up to `restarts` configurations drawn by `rng`, until k
    /// reports success.
    ///
    /// ```
    /// use kin_bench::peer::{KPeer, k_chain, k_pose, k_strict};
    ///
    /// let ur5 = kin_robots::ur5::<f64>();
    /// let arm = k_chain::<f64, 6>(&ur5);
    /// let q = ur5.limit_centres().add_scalar(0.3);
    /// let peer = KPeer { solver: k_strict(100), restarts: 10, position_only: false };
    /// let mut rng = kin_bench::SplitMix64::new(0);
    /// let out = peer.solve(&arm, &ur5, &k_pose(&ur5.fk(&q)), &q.add_scalar(0.1), &mut rng);
    /// assert!(out.converged);
    /// ```
    pub fn solve<const N: usize>(
        &self,
        arm: &SerialChain<f64>,
        chain: &Chain<f64, N>,
        target: &kna::Isometry3<f64>,
        seed: &SVector<f64, N>,
        rng: &mut SplitMix64,
    ) -> KOutcome<N> {
        let constraints = if self.position_only {
            k::Constraints { rotation_x: false, rotation_y: false, rotation_z: false, ..Default::default() }
        } else {
            k::Constraints::default()
        };
        let mut start = *seed;
        for attempt in 0..=self.restarts {
            if attempt > 0 {
                start = chain.random_configuration(rng);
            }
            arm.set_joint_positions_clamped(start.as_slice());
            if self.solver.solve_with_constraints(arm, target, &constraints).is_ok() {
                let q = SVector::from_iterator(arm.joint_positions());
                return KOutcome { q, converged: true, restarts: attempt };
            }
        }
        KOutcome { q: SVector::from_iterator(arm.joint_positions()), converged: false, restarts: self.restarts }
    }
}

/// A kin pose as k's.
pub fn k_pose(pose: &nalgebra::Isometry3<f64>) -> kna::Isometry3<f64> {
    iso(pose)
}
