//! Synthetic chains of any length, for the scaling runs.

use kin_core::{Chain, Joint};
use nalgebra::RealField;

/// A revolute chain of `N` joints with varied, non-degenerate MDH rows (link lengths 0.1–0.4 m,
/// twists cycling through 0, ±pi/2 and a skewed angle), limits `[-pi, pi]` and a 0.1 m tool.
///
/// ```
/// let c = kin_bench::synthetic::chain::<f64, 12>();
/// assert_eq!(c.dof(), 12);
/// ```
pub fn chain<T: RealField + Copy, const N: usize>() -> Chain<T, N> {
    let c = nalgebra::convert::<f64, T>;
    let twists = [0.0, -std::f64::consts::FRAC_PI_2, std::f64::consts::FRAC_PI_2, 0.7];
    let joints = std::array::from_fn(|i| {
        let a = if i == 0 { 0.0 } else { 0.1 + 0.3 * ((i * 7 % 5) as f64) / 4.0 };
        let alpha = if i == 0 { 0.0 } else { twists[i % 4] };
        let d = 0.05 * ((i * 3 % 4) as f64);
        Joint::revolute(c(a), c(alpha), c(d), T::zero()).with_limits(-T::pi(), T::pi())
    });
    match Chain::new(joints) {
        Ok(chain) => chain.with_tool(nalgebra::Translation3::new(T::zero(), T::zero(), c(0.1)).into()),
        // The rows above are finite and the limits ordered, so construction cannot fail.
        Err(e) => panic!("synthetic chain: {e}"),
    }
}
