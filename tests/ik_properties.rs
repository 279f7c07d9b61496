//! FK then IK: for every solver on every robot, a target made by FK from a configuration within the
//! limits is solved to a configuration within the limits whose FK matches it.
//!
//! From a seed near the answer (the answer plus noise of up to 0.1 rad per joint), a local solver can
//! still end in a constrained local minimum: a step that crosses a singularity toward another IK
//! branch lands on a joint limit, and the solver rests there (seen on the UR5 near its elbow
//! singularity). So the law is stated for every solver with a few random restarts after the noisy
//! seed; how often the first attempt alone succeeds is measured below, with a floor.
//!
//! The Jacobian transpose method converges linearly, at a rate set by the Jacobian's conditioning: on
//! full-pose targets it stalls short of 1e-5 m on a tenth of the problems even with 20 000 iterations
//! (the position rows' singular values are a tenth of the rotation rows'), and near singular
//! excavator poses it crawls, restarts or not; so only its measured success rate is checked.

use kin::core::{Chain, strategies::configuration};
use kin::ik::{DampedLeastSquares, IkSolver, JacobianTranspose, PseudoInverse, Restarts, Settings, Target};
use kin::robots;
use nalgebra::SVector;
use proptest::prelude::*;
use proptest::strategy::ValueTree;

/// Jacobian transpose converges linearly; it gets a larger budget and the benchmark tolerances
/// (1e-5 m, 1e-4 rad) in these tests.
fn jacobian_transpose() -> JacobianTranspose {
    JacobianTranspose {
        settings: Settings {
            max_iterations: 20_000,
            position_tolerance: 1e-5,
            orientation_tolerance: 1e-4,
            ..Settings::default()
        },
    }
}

/// Every solver, through trait objects.
fn solvers<const N: usize>() -> Vec<(&'static str, Box<dyn IkSolver<f64, N>>)> {
    vec![
        ("pseudo-inverse", Box::new(PseudoInverse::default())),
        ("damped least squares", Box::new(DampedLeastSquares::default())),
        ("jacobian transpose", Box::new(jacobian_transpose())),
    ]
}

fn target_for<const N: usize>(chain: &Chain<f64, N>, q: &SVector<f64, N>, pose: bool) -> Target<f64> {
    let goal = chain.fk(q);
    if pose { Target::Pose(goal) } else { Target::Position(goal.translation.vector.into()) }
}

/// Whether `sol` is within the limits and its FK meets `target` within `solver`'s tolerances, and the
/// errors it reports are FK's.
fn meets<const N: usize>(
    chain: &Chain<f64, N>,
    solver: &dyn IkSolver<f64, N>,
    target: &Target<f64>,
    q: &SVector<f64, N>,
) -> Result<(), String> {
    let s = solver.settings();
    let reached = chain.fk(q);
    let dp = (reached.translation.vector - target.position().coords).norm();
    if !chain.within_limits(q) {
        return Err(format!("outside the limits: {q}"));
    }
    if dp > s.position_tolerance * (1.0 + 1e-9) {
        return Err(format!("position off by {dp}"));
    }
    if let Target::Pose(goal) = target {
        let da = reached.rotation.angle_to(&goal.rotation);
        if da > s.orientation_tolerance * (1.0 + 1e-6) {
            return Err(format!("orientation off by {da}"));
        }
    }
    Ok(())
}

fn check_round_trip<const N: usize>(chain: &Chain<f64, N>, q: SVector<f64, N>, noise: SVector<f64, N>, pose: bool) {
    let target = target_for(chain, &q, pose);
    let seed = q + noise;
    for (name, solver) in solvers::<N>() {
        if name == "jacobian transpose" {
            // Measured instead: see first_attempt_success_rates.
            continue;
        }
        let solver = Restarts::new(solver).with_restarts(5);
        let sol =
            solver.solve(chain, &target, &seed).unwrap_or_else(|e| panic!("{name}: {e} (q = {q}, seed = {seed})"));
        meets(chain, &solver, &target, &sol.q).unwrap_or_else(|e| panic!("{name}: {e} (q = {q}, seed = {seed})"));
        let dp = (chain.fk(&sol.q).translation.vector - target.position().coords).norm();
        assert!((sol.position_error - dp).abs() < 1e-12, "{name}: reported error {} vs {dp}", sol.position_error);
    }
}

/// A fixed generator seed: a local solver fails on a rare problem (see above), so CI runs the same
/// problems every time rather than a new sample.
fn fixed(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x6b69_6e21),
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

fn noise<const N: usize>() -> impl Strategy<Value = SVector<f64, N>> {
    proptest::collection::vec(-0.1..0.1f64, N).prop_map(|v| SVector::from_column_slice(&v))
}

macro_rules! round_trip {
    ($name:ident, $robot:ident, $n:literal, $pose:expr) => {
        proptest! {
            #![proptest_config(fixed(64))]
            #[test]
            fn $name(q in configuration(&robots::$robot::<f64>()), dq in noise::<$n>()) {
                check_round_trip(&robots::$robot(), q, dq, $pose);
            }
        }
    };
}

round_trip!(excavator_position_round_trip, excavator, 4, false);
round_trip!(panda_pose_round_trip, panda, 7, true);
round_trip!(ur5_pose_round_trip, ur5, 6, true);
round_trip!(puma560_pose_round_trip, puma560, 6, true);
round_trip!(stanford_pose_round_trip, stanford, 6, true);

/// The share of `count` fixed problems (q within limits, seed = q + noise up to 0.1 rad) that each
/// solver's first attempt solves, with its mean iterations over the solved ones.
fn first_attempt_rates<const N: usize>(
    chain: &Chain<f64, N>,
    pose: bool,
    count: usize,
) -> Vec<(&'static str, f64, f64)> {
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let strategy = (configuration(chain), noise::<N>());
    let cases: Vec<_> = (0..count).map(|_| strategy.new_tree(&mut runner).unwrap().current()).collect();
    solvers::<N>()
        .into_iter()
        .map(|(name, solver)| {
            let (mut solved, mut iterations) = (0, 0);
            for (q, dq) in &cases {
                let target = target_for(chain, q, pose);
                match solver.solve(chain, &target, &(q + dq)) {
                    Ok(sol) if meets(chain, solver.as_ref(), &target, &sol.q).is_ok() => {
                        solved += 1;
                        iterations += sol.iterations;
                    }
                    _ => {}
                }
            }
            (name, solved as f64 / count as f64, iterations as f64 / solved.max(1) as f64)
        })
        .collect()
}

/// Floors for the first attempt alone (measured: see docs/solvers.md). Printed with `--nocapture`.
#[test]
fn first_attempt_success_rates() {
    let floors = [("pseudo-inverse", 0.98), ("damped least squares", 0.98), ("jacobian transpose", 0.75)];
    let report = |robot: &str, rates: Vec<(&'static str, f64, f64)>| {
        for ((name, rate, its), (_, floor)) in rates.into_iter().zip(floors) {
            println!("{robot:10} {name:22} {:6.1} % solved, {its:8.1} iterations", rate * 100.0);
            assert!(rate >= floor, "{robot} {name}: {rate} below {floor}");
        }
    };
    report("excavator", first_attempt_rates(&robots::excavator(), false, 300));
    report("panda", first_attempt_rates(&robots::panda(), true, 300));
    report("ur5", first_attempt_rates(&robots::ur5(), true, 300));
    report("puma560", first_attempt_rates(&robots::puma560(), true, 300));
    report("stanford", first_attempt_rates(&robots::stanford(), true, 300));
}

/// The share of random reachable poses that DampedLeastSquares with restarts solves from a random
/// seed (not near the answer), to 1e-6 m and 1e-6 rad within the limits.
fn success_rate<const N: usize>(chain: &Chain<f64, N>, count: usize) -> f64 {
    let solver = Restarts::new(DampedLeastSquares::default()).with_restarts(50);
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let strategy = (configuration(chain), configuration(chain));
    let mut solved = 0;
    for _ in 0..count {
        let (q, seed) = strategy.new_tree(&mut runner).unwrap().current();
        let target = Target::Pose(chain.fk(&q));
        if let Ok(sol) = solver.solve(chain, &target, &seed) {
            solved += usize::from(meets(chain, &solver, &target, &sol.q).is_ok());
        }
    }
    solved as f64 / count as f64
}

#[test]
fn restarts_solve_random_panda_poses() {
    let rate = success_rate(&robots::panda(), 300);
    println!("panda: DampedLeastSquares + 50 restarts from random seeds: {:.1} % of 300 poses", rate * 100.0);
    assert!(rate >= 0.99, "Panda success {rate}");
}

#[test]
fn restarts_solve_random_ur5_poses() {
    let rate = success_rate(&robots::ur5(), 300);
    println!("ur5: DampedLeastSquares + 50 restarts from random seeds: {:.1} % of 300 poses", rate * 100.0);
    assert!(rate >= 0.99, "UR5 success {rate}");
}
