//! kin-analytic never touches the heap while solving: a counting global allocator sees zero
//! allocations in `solve_all`, `solve_position_all` and `IkSolver::solve` on every family, through
//! the locked-joint search (the Panda's joint 7, an unreachable target searched to the end), the
//! polish of a nearly special chain and the check near a double root. The allocator is
//! `counting/mod.rs`.

mod counting;

use counting::allocations;
use kin_analytic::Analytic;
use kin_core::{Chain, Joint};
use kin_ik::{IkSolver, Target};
use nalgebra::{Isometry3, Point3, SVector, Translation3};

/// `solve_all` from the configuration itself and from an unrelated seed, and `IkSolver::solve` from
/// the unrelated seed; returns the number of solutions found.
fn poses<const N: usize>(name: &str, chain: &Chain<f64, N>) -> usize {
    let solver = Analytic::new(chain).expect("a family");
    let qs = kin_bench::configurations(chain, 16);
    let mut found = 0;
    for (k, q) in qs.iter().enumerate() {
        let pose = chain.fk(q);
        let seed = qs[(k + 5) % qs.len()];
        let (n, all) = allocations(|| solver.solve_all(&pose, q));
        assert_eq!(n, 0, "{name} solve_all: {n} allocations");
        found += all.len();
        let (n, _) = allocations(|| solver.solve_all(&pose, &seed));
        assert_eq!(n, 0, "{name} solve_all from another seed: {n} allocations");
        let (n, _) = allocations(|| solver.solve(chain, &Target::Pose(pose), &seed).ok());
        assert_eq!(n, 0, "{name} IkSolver::solve: {n} allocations");
    }
    assert!(found > 0, "{name}: no solutions, so little was exercised");
    found
}

#[test]
fn solve_all_and_the_solver_never_allocate() {
    poses("puma560", &kin_robots::puma560::<f64>());
    poses("stanford", &kin_robots::stanford::<f64>());
    poses("ur5", &kin_robots::ur5::<f64>());
    poses("panda", &kin_robots::panda::<f64>());
}

#[test]
fn positions_never_allocate() {
    let chain = kin_robots::excavator::<f64>();
    let solver = Analytic::new(&chain).expect("a family");
    let qs = kin_bench::configurations(&chain, 16);
    for (k, q) in qs.iter().enumerate() {
        let p = Point3::from(chain.fk(q).translation.vector);
        let seed = qs[(k + 5) % qs.len()];
        let (n, all) = allocations(|| solver.solve_position_all(&p, q));
        assert!(n == 0 && !all.is_empty(), "excavator solve_position_all: {n} allocations");
        let (n, sol) = allocations(|| solver.solve(&chain, &Target::Position(p), &seed).ok());
        assert!(n == 0 && sol.is_some(), "excavator IkSolver::solve: {n} allocations");
    }
}

/// The workload's problems (seeds independent of the targets: the Panda's search runs on most), an
/// unreachable target (the search tries every value), a nearly special chain (Newton's polish) and a
/// wrist nearly straight (the check near a double root).
#[test]
fn searches_polishes_and_checks_never_allocate() {
    let dir = kin_bench::workload::default_dir();
    let panda = kin_robots::panda::<f64>();
    let solver = Analytic::new(&panda).expect("a family");
    let problems = kin_bench::workload::load::<7>(&dir, "panda").expect("workload");
    for p in problems.iter().take(64) {
        let (n, sol) = allocations(|| solver.solve(&panda, &Target::Pose(p.target), &p.seed).ok());
        assert!(n == 0 && sol.is_some(), "panda workload: {n} allocations");
    }
    let far = Isometry3::from_parts(Translation3::new(5.0, 0.0, 0.0), nalgebra::UnitQuaternion::identity());
    let seed = panda.limit_centres();
    let (n, sol) = allocations(|| solver.solve(&panda, &Target::Pose(far), &seed).ok());
    assert!(n == 0 && sol.is_none(), "panda unreachable: {n} allocations");

    // The UR5 with its second link 1e-4 m longer off the plane: solved on the snapped chain, polished.
    let ur5 = kin_robots::ur5::<f64>();
    let joints = *ur5.joints();
    let mut bent = joints;
    bent[2] = Joint::revolute(joints[2].a(), joints[2].alpha() + 1e-4, joints[2].d() + 1e-4, joints[2].theta())
        .with_range(joints[2].limits());
    let bent = Chain::new(bent).expect("valid").with_base(*ur5.base()).with_tool(*ur5.tool());
    assert!(poses("ur5 perturbed", &bent) > 0);

    let solver = Analytic::new(&ur5).expect("a family");
    let q = SVector::<f64, 6>::new(0.3, -1.1, 1.2, -0.4, 1e-9, 0.6);
    let (n, all) = allocations(|| solver.solve_all(&ur5.fk(&q), &q));
    assert!(n == 0 && !all.is_empty(), "ur5 near q5 = 0: {n} allocations");
}

#[test]
fn the_counter_sees_allocations() {
    let (n, v) = allocations(|| vec![1u8; 100]);
    assert!(n >= 1 && v.len() == 100);
}
