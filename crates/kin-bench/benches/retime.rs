//! Retiming a 7-joint path (TOPP-RA, kin-motion) under the Panda's published limits, at 100 and 1000
//! gridpoints, on the comparison's waypoints (data/retime/path0.csv, the same as
//! scripts/retime_vs_toppra.py feeds toppra). Spline construction included, sampling not.

use criterion::{Criterion, criterion_group, criterion_main};
use kin_motion::{CubicSpline, JointLimits, RetimeOptions, retime};
use std::hint::black_box;

fn waypoints() -> Vec<Vec<f64>> {
    let text = include_str!("../data/retime/path0.csv");
    text.lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
        .map(|l| l.split(',').map(|v| v.trim().parse().unwrap_or(f64::NAN)).collect())
        .collect()
}

fn bench(c: &mut Criterion) {
    let waypoints = waypoints();
    let limits = JointLimits::new(&kin_robots::panda_velocity_limits(), &kin_robots::panda_acceleration_limits())
        .unwrap_or_else(|e| panic!("{e}"));
    let mut group = c.benchmark_group("retime_panda_7joint");
    for gridpoints in [100, 1000] {
        let options = RetimeOptions::new().gridpoints(gridpoints);
        group.bench_function(format!("kin_{gridpoints}_gridpoints"), |b| {
            b.iter(|| {
                let path = CubicSpline::from_waypoints(black_box(&waypoints)).unwrap_or_else(|e| panic!("{e}"));
                retime(&path, &limits, &options).map(|p| p.duration()).unwrap_or_else(|e| panic!("{e}"))
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
