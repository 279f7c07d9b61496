//! The robots every kinematics bench runs on, in f64 and f32.

use criterion::{BenchmarkGroup, measurement::WallTime};
use kin_core::Chain;
use nalgebra::{RealField, SVector};
use std::hint::black_box;

/// Benchmarks `op` on `chain`, cycling through 64 fixed configurations so that branch predictors and
/// caches see varying input.
pub fn bench_op<T: RealField + Copy, const N: usize, R>(
    group: &mut BenchmarkGroup<'_, WallTime>,
    name: &str,
    chain: &Chain<T, N>,
    op: impl Fn(&Chain<T, N>, &SVector<T, N>) -> R,
) {
    let qs = kin_bench::configurations(chain, 64);
    let mut k = 0;
    group.bench_function(name, |b| {
        b.iter(|| {
            k = (k + 1) & 63;
            op(black_box(chain), black_box(&qs[k]))
        })
    });
}

/// Runs `$op` (a closure-like `|chain, q| ...`) on the excavator, UR5 and Panda, in f64 and f32.
#[macro_export]
macro_rules! for_robots {
    ($group:expr, |$c:ident, $q:ident| $body:expr) => {{
        common::bench_op($group, "excavator/f64", &kin_robots::excavator::<f64>(), |$c, $q| $body);
        common::bench_op($group, "excavator/f32", &kin_robots::excavator::<f32>(), |$c, $q| $body);
        common::bench_op($group, "ur5/f64", &kin_robots::ur5::<f64>(), |$c, $q| $body);
        common::bench_op($group, "ur5/f32", &kin_robots::ur5::<f32>(), |$c, $q| $body);
        common::bench_op($group, "panda/f64", &kin_robots::panda::<f64>(), |$c, $q| $body);
        common::bench_op($group, "panda/f32", &kin_robots::panda::<f32>(), |$c, $q| $body);
    }};
}
