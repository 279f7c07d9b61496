//! The hot paths never touch the heap: a counting global allocator sees zero allocations in `fk`,
//! `link_frames`, `jacobian`, `fk_and_jacobian` and in full solves without a trace, for every solver
//! and for `Restarts`, and in the run-time-sized chain's methods and solves. The allocator is
//! `counting/mod.rs`.

mod counting;

use counting::allocations;
use kin_core::{Chain, DynChain};
use kin_ik::{
    DampedLeastSquares, IkSolver, JacobianTranspose, PseudoInverse, Restarts, SolverConfig, SolverKind, Target,
};
use nalgebra::{Point3, SVector};

fn kinematics<const N: usize>(name: &str, chain: &Chain<f64, N>) {
    for q in kin_bench::configurations(chain, 8) {
        assert_eq!(allocations(|| chain.fk(&q)).0, 0, "{name} fk");
        assert_eq!(allocations(|| chain.fk_matrix(&q)).0, 0, "{name} fk_matrix");
        assert_eq!(allocations(|| chain.link_frames(&q)).0, 0, "{name} link_frames");
        assert_eq!(allocations(|| chain.jacobian(&q)).0, 0, "{name} jacobian");
        assert_eq!(allocations(|| chain.fk_and_jacobian(&q)).0, 0, "{name} fk_and_jacobian");
    }
}

fn solves<const N: usize>(name: &str, chain: &Chain<f64, N>, full_pose: bool) {
    let dls = DampedLeastSquares::default();
    let pi = PseudoInverse::default();
    let solvers: Vec<(&str, Box<dyn IkSolver<f64, N>>)> = vec![
        ("PseudoInverse", Box::new(pi)),
        ("DampedLeastSquares", Box::new(dls)),
        ("JacobianTranspose", Box::new(JacobianTranspose::default())),
        ("Restarts<DLS>", Box::new(Restarts::new(dls).with_restarts(5))),
        (
            "Restarts<DLS> with stall detection",
            Box::new(Restarts::new(dls.with_settings(kin_bench::solvers::with_stall(dls.settings)))),
        ),
        ("Restarts<PseudoInverse>", Box::new(Restarts::new(pi).with_restarts(5))),
    ];
    let qs = kin_bench::configurations(chain, 16);
    for (label, solver) in &solvers {
        let mut converged = 0;
        for (k, q) in qs.iter().enumerate() {
            let pose = chain.fk(q);
            let target =
                if full_pose { Target::Pose(pose) } else { Target::Position(Point3::from(pose.translation.vector)) };
            // Seeds near and far, so that solves converge, fail and restart.
            let seed: SVector<f64, N> = qs[(k + 5) % qs.len()];
            let (n, result) = allocations(|| solver.solve(chain, &target, &seed).ok());
            assert_eq!(n, 0, "{name} {label}: {n} allocations");
            converged += usize::from(result.is_some());
        }
        assert!(converged > 0, "{name} {label}: nothing converged, so little was exercised");
    }
}

#[test]
fn kinematics_never_allocate() {
    kinematics("excavator", &kin_robots::excavator::<f64>());
    kinematics("ur5", &kin_robots::ur5::<f64>());
    kinematics("panda", &kin_robots::panda::<f64>());
    kinematics("synthetic 16", &kin_bench::synthetic::chain::<f64, 16>());
}

#[test]
fn solves_without_a_trace_never_allocate() {
    solves("excavator", &kin_robots::excavator::<f64>(), false);
    solves("ur5", &kin_robots::ur5::<f64>(), true);
    solves("panda", &kin_robots::panda::<f64>(), true);
}

/// The chain sized at run time: FK, the Jacobian into a buffer, link frames into a buffer and solves
/// (a solver chosen by name, with restarts) allocate nothing either.
#[test]
fn dyn_chains_never_allocate() {
    for chain in [
        DynChain::from(kin_robots::excavator::<f64>()),
        DynChain::from(kin_robots::ur5::<f64>()),
        DynChain::from(kin_robots::panda::<f64>()),
    ] {
        let n = chain.dof();
        let mut j = nalgebra::DMatrix::zeros(6, n);
        let mut frames = vec![nalgebra::IsometryMatrix3::identity(); n];
        let solver = SolverConfig::new(SolverKind::DampedLeastSquares, 20).build::<f64>();
        let centres = chain.limit_centres();
        let mut converged = 0;
        for k in 0..8 {
            let q: Vec<f64> = centres.iter().map(|c| c + 0.1 * k as f64 - 0.3).collect();
            let q = chain.clamp_to_limits(&q).unwrap();
            assert_eq!(allocations(|| chain.fk(&q).unwrap()).0, 0, "dof {n} fk");
            assert_eq!(allocations(|| chain.fk_matrix(&q).unwrap()).0, 0, "dof {n} fk_matrix");
            assert_eq!(allocations(|| chain.jacobian_into(&q, &mut j).unwrap()).0, 0, "dof {n} jacobian_into");
            assert_eq!(allocations(|| chain.link_frames_into(&q, &mut frames).unwrap()).0, 0, "dof {n} frames");
            let flat: Vec<f64> = q.iter().copied().cycle().take(70 * n).collect();
            let mut poses = vec![nalgebra::IsometryMatrix3::identity(); 70];
            assert_eq!(allocations(|| chain.fk_batch(&flat, &mut poses).unwrap()).0, 0, "dof {n} fk_batch");
            let mut js = vec![0.0; 70 * 6 * n];
            assert_eq!(allocations(|| chain.jacobian_batch(&flat, &mut js).unwrap()).0, 0, "dof {n} jacobian_batch");
            let target = Target::Pose(chain.fk(&q).unwrap());
            let (count, result) = allocations(|| solver.solve_dyn(&chain, &target, &centres).ok());
            assert_eq!(count, 0, "dof {n} solve_dyn: {count} allocations");
            converged += usize::from(result.is_some());
        }
        assert!(converged > 0, "dof {n}: nothing converged");
    }
}

#[test]
fn the_counter_sees_allocations() {
    let (n, v) = allocations(|| vec![1u8; 100]);
    assert!(n >= 1 && v.len() == 100);
}
