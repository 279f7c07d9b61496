//! The chain sized at run time beside the sized chain it holds, in one run, on the Panda (f64): FK,
//! the Jacobian, and a DLS-with-restarts solve of the workload's poses.
//! `cargo bench -p kin-bench --bench dyn_chain`.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use kin_core::DynChain;
use kin_ik::{DampedLeastSquares, DynIkSolver, IkSolver, Restarts, Target};
use nalgebra::DMatrix;

fn bench(c: &mut Criterion) {
    let sized = kin_robots::panda::<f64>();
    let dynamic = DynChain::from(sized.clone());
    let qs = kin_bench::configurations(&sized, 64);
    let slices: Vec<Vec<f64>> = qs.iter().map(|q| q.as_slice().to_vec()).collect();

    let mut group = c.benchmark_group("dyn_chain/panda");
    let mut k = 0;
    group.bench_function("fk/sized", |b| {
        b.iter(|| {
            k = (k + 1) & 63;
            black_box(&sized).fk(black_box(&qs[k]))
        })
    });
    group.bench_function("fk/dyn", |b| {
        b.iter(|| {
            k = (k + 1) & 63;
            black_box(&dynamic).fk(black_box(&slices[k])).ok()
        })
    });
    group.bench_function("jacobian/sized", |b| {
        b.iter(|| {
            k = (k + 1) & 63;
            black_box(&sized).jacobian(black_box(&qs[k]))
        })
    });
    let mut j = DMatrix::zeros(6, 7);
    group.bench_function("jacobian/dyn", |b| {
        b.iter(|| {
            k = (k + 1) & 63;
            black_box(&dynamic).jacobian_into(black_box(&slices[k]), &mut j).ok();
            black_box(&j);
        })
    });

    let dir = kin_bench::workload::default_dir();
    let problems = kin_bench::workload::load::<7>(&dir, "panda").expect("the workload is in crates/kin-bench/data");
    let cases: Vec<(Target<f64>, Vec<f64>)> =
        problems.iter().take(64).map(|p| (Target::Pose(p.target), p.seed.as_slice().to_vec())).collect();
    let solver = Restarts::new(DampedLeastSquares::for_restarts()).with_restarts(100);
    group.bench_function("jacobian/dyn_matrix", |b| {
        b.iter(|| {
            k = (k + 1) & 63;
            black_box(&dynamic).jacobian(black_box(&slices[k])).ok()
        })
    });

    group.bench_function("ik_dls_restarts/sized", |b| {
        b.iter(|| {
            k = (k + 1) & 63;
            let (target, seed) = &cases[k];
            solver.solve(black_box(&sized), black_box(target), &nalgebra::SVector::from_column_slice(seed)).ok()
        })
    });
    group.bench_function("ik_dls_restarts/dyn", |b| {
        b.iter(|| {
            k = (k + 1) & 63;
            let (target, seed) = &cases[k];
            solver.solve_dyn(black_box(&dynamic), black_box(target), black_box(seed)).ok()
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
