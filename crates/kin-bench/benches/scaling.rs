//! Cost against chain length, and batch throughput on 1 and 2 threads:
//! `cargo bench -p kin-bench --bench scaling`.
//!
//! - `scaling/{fk,jacobian,dls}/N`: synthetic chains (`kin_bench::synthetic`) of N = 2, 4, 6, 8, 12,
//!   16 joints; `dls` is one DampedLeastSquares solve of a full-pose target from a seed 0.3 rad away
//!   in every joint (targets made by FK, so always reachable).
//! - `batch/panda/...`: the 1000 Panda workload problems through `kin_ik::batch::solve_batch` and
//!   `solve_batch_parallel` on rayon pools of 1 and 2 threads, DampedLeastSquares with restarts and
//!   stall detection (criterion's throughput line reads in solves per second).

use std::hint::black_box;

use criterion::{BenchmarkGroup, Criterion, Throughput, criterion_group, criterion_main, measurement::WallTime};
use kin_bench::solvers::dls_for_restarts;
use kin_ik::batch::{solve_batch, solve_batch_parallel};
use kin_ik::{DampedLeastSquares, IkSolver, Restarts, Target};
use nalgebra::SVector;

fn chain_length<const N: usize>(fk: &mut BenchmarkGroup<'_, WallTime>) {
    let chain = kin_bench::synthetic::chain::<f64, N>();
    let qs = kin_bench::configurations(&chain, 64);
    let mut i = 0;
    fk.bench_function(format!("fk/{N}"), |b| {
        b.iter(|| {
            i = (i + 1) & 63;
            chain.fk(black_box(&qs[i]))
        })
    });
    fk.bench_function(format!("jacobian/{N}"), |b| {
        b.iter(|| {
            i = (i + 1) & 63;
            chain.jacobian(black_box(&qs[i]))
        })
    });
    let cases: Vec<(Target<f64>, SVector<f64, N>)> =
        qs.iter().map(|q| (Target::Pose(chain.fk(q)), chain.clamp_to_limits(&q.add_scalar(0.3)))).collect();
    let solver = DampedLeastSquares::default();
    fk.bench_function(format!("dls/{N}"), |b| {
        b.iter(|| {
            i = (i + 1) & 63;
            let (target, seed) = &cases[i];
            solver.solve(&chain, black_box(target), black_box(seed)).ok()
        })
    });
}

fn scaling(c: &mut Criterion) {
    let mut group = c.benchmark_group("scaling");
    chain_length::<2>(&mut group);
    chain_length::<4>(&mut group);
    chain_length::<6>(&mut group);
    chain_length::<8>(&mut group);
    chain_length::<12>(&mut group);
    chain_length::<16>(&mut group);
    group.finish();
}

fn batch(c: &mut Criterion) {
    let problems = match kin_bench::workload::load::<7>(&kin_bench::workload::default_dir(), "panda") {
        Ok(p) => p,
        Err(e) => panic!("{e}"),
    };
    let panda = kin_robots::panda::<f64>();
    let targets: Vec<Target<f64>> = problems.iter().map(|p| Target::Pose(p.target)).collect();
    let seeds: Vec<SVector<f64, 7>> = problems.iter().map(|p| p.seed).collect();
    let solver = Restarts::new(dls_for_restarts()).with_restarts(100);
    let mut group = c.benchmark_group("batch/panda");
    group.throughput(Throughput::Elements(targets.len() as u64));
    group.sample_size(10);
    group.bench_function("serial", |b| b.iter(|| solve_batch(&solver, &panda, black_box(&targets), &seeds)));
    for threads in [1, 2] {
        let pool = match rayon::ThreadPoolBuilder::new().num_threads(threads).build() {
            Ok(pool) => pool,
            Err(e) => panic!("rayon pool: {e}"),
        };
        group.bench_function(format!("rayon/{threads}"), |b| {
            b.iter(|| pool.install(|| solve_batch_parallel(&solver, &panda, black_box(&targets), &seeds)))
        });
    }
    group.finish();
}

criterion_group!(benches, scaling, batch);
criterion_main!(benches);
