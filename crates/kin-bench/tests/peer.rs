//! The chains built in k are the same chains: forward kinematics, link frames and Jacobians agree to
//! 1e-12 on every robot before anything is timed. And the workload's targets are kin's FK of its
//! configurations.

use kin_bench::peer::k_chain;
use kin_core::Chain;

fn same_chain<const N: usize>(name: &str, chain: &Chain<f64, N>) {
    let arm = k_chain::<f64, N>(chain);
    assert_eq!(arm.dof(), N);
    for q in kin_bench::configurations(chain, 200) {
        arm.set_joint_positions(q.as_slice()).unwrap();
        let theirs = arm.end_transform().to_homogeneous();
        let ours = chain.fk(&q).to_homogeneous();
        let gap = (0..16).map(|i| (theirs.as_slice()[i] - ours.as_slice()[i]).abs()).fold(0.0, f64::max);
        assert!(gap < 1e-12, "{name}: FK differs by {gap} at {q}");

        let frames = arm.update_transforms();
        for (i, ours) in chain.link_frames(&q).iter().enumerate() {
            let theirs = frames[i].to_homogeneous();
            let ours = ours.to_homogeneous();
            let gap = (0..16).map(|k| (theirs.as_slice()[k] - ours.as_slice()[k]).abs()).fold(0.0, f64::max);
            assert!(gap < 1e-12, "{name}: link frame {i} differs by {gap}");
        }

        let theirs = k::jacobian(&arm);
        let ours = chain.jacobian(&q);
        for r in 0..6 {
            for c in 0..N {
                assert!((theirs[(r, c)] - ours[(r, c)]).abs() < 1e-12, "{name}: Jacobian ({r}, {c})");
            }
        }
    }
}

#[test]
fn k_builds_the_same_chains() {
    same_chain("excavator", &kin_robots::excavator::<f64>());
    same_chain("ur5", &kin_robots::ur5::<f64>());
    same_chain("panda", &kin_robots::panda::<f64>());
    same_chain("puma560", &kin_robots::puma560::<f64>());
    same_chain("stanford", &kin_robots::stanford::<f64>());
    same_chain("synthetic 12", &kin_bench::synthetic::chain::<f64, 12>());
}

fn workload_matches<const N: usize>(name: &str, chain: &Chain<f64, N>, full_pose: bool) {
    let problems = kin_bench::workload::load::<N>(&kin_bench::workload::default_dir(), name).unwrap();
    assert_eq!(problems.len(), 1000);
    for p in &problems {
        assert!(chain.within_limits(&p.q) && chain.within_limits(&p.seed), "{name}");
        let v = kin_bench::check::judge(chain, &p.q, &p.target, full_pose);
        assert!(v.position_error < 1e-9 && v.orientation_error < 1e-9, "{name}: {v:?}");
    }
}

#[test]
fn the_workload_targets_are_the_fk_of_its_configurations() {
    workload_matches("excavator", &kin_robots::excavator::<f64>(), false);
    workload_matches("ur5", &kin_robots::ur5::<f64>(), true);
    workload_matches("panda", &kin_robots::panda::<f64>(), true);
}
