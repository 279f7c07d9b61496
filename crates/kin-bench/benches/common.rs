//! The robots every kinematics bench runs on, in f64 and f32, each beside the same chain built in k.

#![allow(dead_code)]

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

/// Benchmarks `op` on `chain` rebuilt in k over the scalar `T`, on the same 64 configurations as
/// [`bench_op`] (k's chains hold their joint values, so `op` sets them first).
pub fn bench_k<T: k::RealField + k::SubsetOf<f64> + Copy, const N: usize, R>(
    group: &mut BenchmarkGroup<'_, WallTime>,
    name: &str,
    chain: &Chain<f64, N>,
    op: impl Fn(&k::SerialChain<T>, &[T]) -> R,
) {
    let arm = kin_bench::peer::k_chain::<T, N>(chain);
    let qs: Vec<Vec<T>> = kin_bench::configurations(chain, 64)
        .iter()
        .map(|q| q.iter().map(|&x| k::nalgebra::convert::<f64, T>(x)).collect())
        .collect();
    let mut i = 0;
    group.bench_function(name, |b| {
        b.iter(|| {
            i = (i + 1) & 63;
            op(black_box(&arm), black_box(&qs[i]))
        })
    });
}

/// Runs `$op` (`|chain, q| ...`) on kin's excavator, UR5 and Panda and `$kop` (`|arm, q| ...`) on
/// the same chains in k, in f64 and f32: names `robot/scalar/kin` and `robot/scalar/k`.
#[macro_export]
macro_rules! for_robots {
    ($group:expr, |$c:ident, $q:ident| $body:expr, |$arm:ident, $kq:ident| $kbody:expr) => {{
        $crate::for_robot!($group, "excavator", excavator, 4, |$c, $q| $body, |$arm, $kq| $kbody);
        $crate::for_robot!($group, "ur5", ur5, 6, |$c, $q| $body, |$arm, $kq| $kbody);
        $crate::for_robot!($group, "panda", panda, 7, |$c, $q| $body, |$arm, $kq| $kbody);
    }};
}

/// One robot of [`for_robots`].
#[macro_export]
macro_rules! for_robot {
    ($group:expr, $name:literal, $ctor:ident, $n:literal, |$c:ident, $q:ident| $body:expr, |$arm:ident, $kq:ident| $kbody:expr) => {{
        common::bench_op($group, concat!($name, "/f64/kin"), &kin_robots::$ctor::<f64>(), |$c, $q| $body);
        common::bench_k::<f64, $n, _>($group, concat!($name, "/f64/k"), &kin_robots::$ctor::<f64>(), |$arm, $kq| {
            $kbody
        });
        common::bench_op($group, concat!($name, "/f32/kin"), &kin_robots::$ctor::<f32>(), |$c, $q| $body);
        common::bench_k::<f32, $n, _>($group, concat!($name, "/f32/k"), &kin_robots::$ctor::<f64>(), |$arm, $kq| {
            $kbody
        });
    }};
}
