//! Proptest strategies for joints, chains and configurations (feature `proptest-support`).
//!
//! - [`configuration`]: configurations of a chain, drawn by [`Chain::random_configuration`] (the one
//!   sampling rule kin uses everywhere) from a seed proptest draws.
//! - [`joint`]: one modified-DH row of either kind, with or without limits.
//! - [`chain`]: a chain of `N` such rows with a base and a tool.

use nalgebra::{Isometry3, RealField, SVector, Translation3, UnitQuaternion};
use proptest::prelude::*;

use crate::{Chain, Dh, Joint, JointKind, SplitMix64};

/// Configurations of `chain`, drawn by [`Chain::random_configuration`] from a generator seeded by
/// proptest: uniform within bounded joints' limits, continuous revolute joints in `[-pi, pi)`,
/// continuous prismatic joints in `[-1, 1)` m. Shrinking shrinks the seed, not the joint values.
///
/// ```
/// use kin_core::{Chain, Joint, strategies::configuration};
/// use proptest::strategy::{Strategy, ValueTree};
/// use proptest::test_runner::TestRunner;
///
/// let c: Chain<f64, 2> = Chain::new([
///     Joint::revolute(0.0, 0.0, 0.0, 0.0).with_limits(-0.5, 0.5),
///     Joint::revolute(1.0, 0.0, 0.0, 0.0),
/// ])?;
/// let q = configuration(&c).new_tree(&mut TestRunner::default()).unwrap().current();
/// assert!(c.within_limits(&q));
/// # Ok::<(), kin_core::KinError>(())
/// ```
pub fn configuration<T: RealField + Copy, const N: usize>(chain: &Chain<T, N>) -> impl Strategy<Value = SVector<T, N>> {
    let chain = chain.clone();
    any::<u64>().prop_map(move |seed| chain.random_configuration(&mut SplitMix64::new(seed)))
}

/// One joint: revolute or prismatic (one in four), `a` and `d` in `[-1, 1]` m, `alpha` and `theta` in
/// `[-pi, pi]`, and limits on three in four joints (revolute within `[-pi, pi]`, prismatic within
/// `[-1, 1]` m, at least 0.1 wide). Every joint it makes builds a chain.
///
/// ```
/// use kin_core::{Chain, strategies::joint};
/// use proptest::strategy::{Strategy, ValueTree};
/// use proptest::test_runner::TestRunner;
///
/// let j = joint().new_tree(&mut TestRunner::default()).unwrap().current();
/// assert!(Chain::new([j]).is_ok());
/// ```
pub fn joint() -> impl Strategy<Value = Joint<f64>> {
    use core::f64::consts::PI;
    let kind = prop_oneof![3 => Just(JointKind::Revolute), 1 => Just(JointKind::Prismatic)];
    let row = (-1.0..=1.0, -PI..=PI, -1.0..=1.0, -PI..=PI).prop_map(|(a, alpha, d, theta)| Dh { a, alpha, d, theta });
    let limits = prop::option::weighted(0.75, (0.0..=1.0f64, 0.0..=1.0f64));
    (row, kind, limits).prop_map(|(row, kind, limits)| {
        let joint = Joint::from_dh(row, kind);
        match limits {
            None => joint,
            Some((u, v)) => {
                let span = if kind == JointKind::Revolute { PI } else { 1.0 };
                let (lo, hi) = (u.min(v), u.max(v));
                let lower = span * (2.0 * lo - 1.0);
                joint.with_limits(lower, (span * (2.0 * hi - 1.0)).max(lower + 0.1))
            }
        }
    })
}

/// A chain of `N` [`joint`]s, with a base and a tool of up to 1 m and any rotation. Every chain it
/// makes is valid, so the strategy never fails.
///
/// ```
/// use kin_core::strategies::chain;
/// use proptest::strategy::{Strategy, ValueTree};
/// use proptest::test_runner::TestRunner;
///
/// let c = chain::<4>().new_tree(&mut TestRunner::default()).unwrap().current();
/// assert_eq!(c.dof(), 4);
/// assert!(c.fk(&c.limit_centres()).translation.vector.iter().all(|x| x.is_finite()));
/// ```
pub fn chain<const N: usize>() -> impl Strategy<Value = Chain<f64, N>> {
    let pose = || {
        (prop::array::uniform3(-1.0..=1.0f64), prop::array::uniform3(-3.0..=3.0f64)).prop_map(|(t, r)| {
            Isometry3::from_parts(
                Translation3::new(t[0], t[1], t[2]),
                UnitQuaternion::from_euler_angles(r[0], r[1], r[2]),
            )
        })
    };
    (prop::collection::vec(joint(), N), pose(), pose()).prop_filter_map(
        "a chain of N joints",
        |(joints, base, tool)| {
            let joints: [Joint<f64>; N] = joints.try_into().ok()?;
            Some(Chain::new(joints).ok()?.with_base(base).with_tool(tool))
        },
    )
}
