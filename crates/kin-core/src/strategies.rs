//! Proptest strategies for chains (feature `proptest-support`).

use nalgebra::{RealField, SVector};
use proptest::prelude::*;

use crate::{Chain, JointKind, Limits};

/// Configurations of `chain` drawn uniformly within its joint limits.
///
/// Continuous revolute joints are drawn in `[-pi, pi]`, continuous prismatic joints in `[-1, 1]` m.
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
    let ranges: Vec<_> = chain
        .joints()
        .iter()
        .map(|j| match (j.limits(), j.kind()) {
            (Limits::Bounded { lower, upper }, _) => crate::chain::to_f64(lower)..=crate::chain::to_f64(upper),
            (Limits::Continuous, JointKind::Revolute) => -core::f64::consts::PI..=core::f64::consts::PI,
            (Limits::Continuous, JointKind::Prismatic) => -1.0..=1.0,
        })
        .collect();
    let chain = chain.clone();
    ranges.prop_map(move |v| chain.clamp_to_limits(&SVector::from_fn(|i, _| nalgebra::convert::<f64, T>(v[i]))))
}
