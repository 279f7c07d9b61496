//! One IK solve per solver configuration on the excavator (position), UR5 and Panda (full pose), f64
//! and f32, beside k's `JacobianIkSolver` (f64) on the same problems:
//! `cargo bench -p kin-bench --bench ik`.
//!
//! Each call solves the next of the first 64 workload problems from its seed. f32 configurations use
//! the protocol's tolerances (1e-5 m, 1e-4 rad): f32 cannot resolve the default 1e-6 reliably.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use kin_bench::peer::{KPeer, k_chain, k_default, k_pose, k_strict};
use kin_bench::workload::{self, Problem};
use kin_core::Chain;
use kin_ik::{IkSolver, Target};
use nalgebra::{Point3, RealField};

const PROBLEMS: usize = 64;

fn targets<T: RealField + Copy, const N: usize>(
    problems: &[Problem<N>],
    full_pose: bool,
) -> Vec<(Target<T>, nalgebra::SVector<T, N>)> {
    problems
        .iter()
        .take(PROBLEMS)
        .map(|p| {
            let t = if full_pose {
                Target::Pose(p.target.cast::<T>())
            } else {
                Target::Position(Point3::from(p.target.translation.vector.cast::<T>()))
            };
            (t, p.seed.cast::<T>())
        })
        .collect()
}

fn kin_group<T: RealField + Copy, const N: usize>(
    c: &mut Criterion,
    robot: &str,
    scalar: &str,
    chain: &Chain<T, N>,
    problems: &[Problem<N>],
    full_pose: bool,
    tolerances: Option<(f64, f64)>,
) {
    let mut group = c.benchmark_group(format!("ik/{robot}/{scalar}"));
    let cases = targets::<T, N>(problems, full_pose);
    for (label, solver) in kin_bench::solvers::kin_solvers::<T, N>(100, tolerances) {
        let mut i = 0;
        group.bench_function(label, |b| {
            b.iter(|| {
                i = (i + 1) % cases.len();
                let (target, seed) = &cases[i];
                solver.solve(black_box(chain), black_box(target), black_box(seed)).ok()
            })
        });
    }
    group.finish();
}

fn k_group<const N: usize>(
    c: &mut Criterion,
    robot: &str,
    chain: &Chain<f64, N>,
    problems: &[Problem<N>],
    full_pose: bool,
) {
    let mut group = c.benchmark_group(format!("ik/{robot}/f64"));
    let arm = k_chain::<f64, N>(chain);
    let peers = [
        ("k JacobianIkSolver, defaults", KPeer { solver: k_default(), restarts: 0, position_only: !full_pose }),
        (
            "k JacobianIkSolver + 100 restarts",
            KPeer { solver: k_strict(100), restarts: 100, position_only: !full_pose },
        ),
    ];
    for (label, peer) in &peers {
        let mut rng = kin_bench::SplitMix64::new(0);
        let mut i = 0;
        group.bench_function(*label, |b| {
            b.iter(|| {
                i = (i + 1) % PROBLEMS;
                let p = &problems[i];
                peer.solve(&arm, chain, &k_pose(&p.target), black_box(&p.seed), &mut rng)
            })
        });
    }
    group.finish();
}

fn robot<const N: usize>(
    c: &mut Criterion,
    name: &str,
    f64_chain: Chain<f64, N>,
    f32_chain: Chain<f32, N>,
    full: bool,
) {
    let problems = match workload::load::<N>(&workload::default_dir(), name) {
        Ok(p) => p,
        Err(e) => panic!("{e}"),
    };
    kin_group(c, name, "f64", &f64_chain, &problems, full, None);
    k_group(c, name, &f64_chain, &problems, full);
    kin_group(c, name, "f32", &f32_chain, &problems, full, Some((1e-5, 1e-4)));
}

fn ik(c: &mut Criterion) {
    robot(c, "excavator", kin_robots::excavator::<f64>(), kin_robots::excavator::<f32>(), false);
    robot(c, "ur5", kin_robots::ur5::<f64>(), kin_robots::ur5::<f32>(), true);
    robot(c, "panda", kin_robots::panda::<f64>(), kin_robots::panda::<f32>(), true);
}

criterion_group!(benches, ik);
criterion_main!(benches);
