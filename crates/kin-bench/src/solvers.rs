//! The solver configurations the IK protocol and the `ik` bench measure, defined once.

use kin_ik::{DampedLeastSquares, IkSolver, JacobianTranspose, PseudoInverse, Restarts, Settings, Stall};
use nalgebra::RealField;

/// `settings` with stall detection ([`Stall::default`]: the error must quarter every 4 steps), the
/// setting every restarted configuration uses, so that a hopeless attempt hands over early.
pub fn with_stall(settings: Settings) -> Settings {
    Settings { stall: Some(Stall::default()), ..settings }
}

/// The damped least-squares configuration for restarts: Levenberg–Marquardt with `mu_min` 0.1 (the
/// default is Sugihara's 1), which takes longer steps far from a solution, and stall detection.
pub fn dls_for_restarts() -> DampedLeastSquares {
    DampedLeastSquares::for_restarts()
}

/// kin's configurations, labelled: each solver alone from the seed with its defaults, then
/// DampedLeastSquares ([`dls_for_restarts`]) and PseudoInverse (its defaults, no stall detection: its
/// step bound of 0.5 keeps it from quartering a large error in 4 steps) under [`Restarts`] with
/// `restarts` restarts. `tolerances` (metres, radians) replace the default 1e-6 in every configuration when
/// given (f32 chains cannot resolve 1e-6 reliably).
///
/// ```
/// let solvers = kin_bench::solvers::kin_solvers::<f64, 7>(100, None);
/// assert_eq!(solvers.len(), 5);
/// ```
pub fn kin_solvers<T: RealField + Copy, const N: usize>(
    restarts: usize,
    tolerances: Option<(f64, f64)>,
) -> Vec<(&'static str, Box<dyn IkSolver<T, N>>)> {
    let tol = |s: Settings| match tolerances {
        Some((p, r)) => Settings { position_tolerance: p, orientation_tolerance: r, ..s },
        None => s,
    };
    let pi = PseudoInverse::default();
    let pi = pi.with_settings(tol(pi.settings));
    let dls = DampedLeastSquares::default();
    let dls = dls.with_settings(tol(dls.settings));
    let jt = JacobianTranspose::default();
    let jt = jt.with_settings(tol(jt.settings));
    vec![
        ("kin PseudoInverse", Box::new(pi)),
        ("kin DampedLeastSquares", Box::new(dls)),
        ("kin JacobianTranspose", Box::new(jt)),
        (
            "kin DampedLeastSquares (mu_min 0.1, stall) + Restarts",
            Box::new(
                Restarts::new(dls_for_restarts().with_settings(tol(dls_for_restarts().settings)))
                    .with_restarts(restarts),
            ),
        ),
        ("kin PseudoInverse + Restarts", Box::new(Restarts::new(pi).with_restarts(restarts))),
    ]
}
