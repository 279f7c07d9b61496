//! The time of one calibration: the UR5 campaign of the `calibrate` example (700 positions with
//! 0.05 mm noise, the perturbation), with Hayati's twist (the default) and in plain modified DH.
//!
//! `cargo bench -p kin-calib --bench calibrate -- --warm-up-time 1 --measurement-time 10`

use criterion::{Criterion, criterion_group, criterion_main};
use kin_calib::synthetic::{Perturbation, configurations, measure, perturb};
use kin_calib::{Options, calibrate};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let nominal = kin_robots::ur5::<f64>();
    let truth = perturb(&nominal, &Perturbation::default(), 2026);
    let qs = configurations(&nominal, 700, 7);
    let train = measure(&truth, &qs, 0.05e-3, 11);
    let mut group = c.benchmark_group("calibrate_ur5_700");
    group.sample_size(10);
    group.bench_function("hayati", |b| {
        b.iter(|| calibrate(black_box(&nominal), black_box(&train), &Options::default()))
    });
    let plain = Options { parallel_tolerance: 0.0, ..Options::default() };
    group.bench_function("plain_mdh", |b| b.iter(|| calibrate(black_box(&nominal), black_box(&train), &plain)));
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
