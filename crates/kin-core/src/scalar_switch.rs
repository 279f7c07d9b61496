//! The run-time switch to kin's scalar code paths: the environment variable `KIN_SCALAR`.

/// The environment variable that forces the scalar code paths.
pub const SCALAR_ENV: &str = "KIN_SCALAR";

/// Whether the scalar code paths are forced: the environment variable [`SCALAR_ENV`] (`KIN_SCALAR`)
/// is set to anything but the empty string or `0`, read once, at the first call in the process
/// (changing it later has no effect).
///
/// When it is, [`Chain::fk_batch`](crate::Chain::fk_batch) and the other batch functions run one
/// configuration at a time on the scalar lane ([`batch_instruction_set`](crate::batch_instruction_set)
/// reports `"scalar"`), and kin-analytic's closed forms run the scalar solver instead of AVX2's lanes:
/// the code that a CPU without SIMD, or a target other than x86-64, runs. Results agree with the SIMD
/// paths to rounding. For testing those paths on any machine (kin's CI runs the tests of kin-core and
/// kin-analytic once with `KIN_SCALAR=1`), and for ruling SIMD out when chasing a difference.
/// Without the `std` feature there is no environment: always `false`.
///
/// ```
/// // `KIN_SCALAR=1 cargo test` takes this branch.
/// if kin_core::scalar_forced() {
///     assert_eq!(kin_core::batch_instruction_set(), "scalar");
/// }
/// ```
pub fn scalar_forced() -> bool {
    #[cfg(feature = "std")]
    {
        static FORCED: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
        *FORCED.get_or_init(|| std::env::var_os(SCALAR_ENV).is_some_and(|v| !v.is_empty() && v != "0"))
    }
    #[cfg(not(feature = "std"))]
    {
        false
    }
}

#[cfg(all(test, feature = "std"))]
mod tests {
    use super::*;

    /// The switch follows the variable as the test process was started with it (`.ci/run` runs
    /// these tests once without it and once with `KIN_SCALAR=1`), and the batches follow the switch.
    #[test]
    fn the_switch_follows_the_environment_and_the_batches_follow_the_switch() {
        let set = std::env::var_os(SCALAR_ENV).is_some_and(|v| !v.is_empty() && v != "0");
        assert_eq!(scalar_forced(), set);
        if set {
            assert_eq!(crate::batch_instruction_set(), "scalar");
            println!("{SCALAR_ENV} is set: every batch runs on the scalar lane");
        } else {
            assert_eq!(crate::batch_instruction_set(), crate::lanes::Isa::detected().name());
        }
    }
}
