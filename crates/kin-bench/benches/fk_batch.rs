//! Many configurations at once: `Chain::fk_batch` and `Chain::jacobian_batch` on SIMD lanes, beside
//! the scalar loop (`fk_matrix` / `jacobian` once per configuration) in the same run, on the Panda,
//! UR5 and excavator in f64 and f32, and the batch on 1 and 2 threads (rayon, over chunks):
//! `cargo bench -p kin-bench --bench fk_batch`.
//!
//! The scalar and batch rows are one call over the same 4096 configurations within the limits. The
//! rayon rows run on 65536 configurations (in chunks of 512), beside one direct call on the same
//! 65536 (`batch-65536`): each `install` on a pool costs a fixed wake-up of its threads (about
//! 90 µs on the development VM), which would hide the second thread's gain at 4096, and 65536
//! results no longer fit in the caches, so the direct call at that size is the 2-thread row's
//! baseline. Criterion's throughput line reads in configurations per second; divide the time by
//! the row's count for the time per configuration. The instruction set the lanes ran on is printed
//! first.

use std::hint::black_box;

use criterion::{BenchmarkGroup, Criterion, Throughput, criterion_group, criterion_main, measurement::WallTime};
use kin_core::Chain;
use nalgebra::{IsometryMatrix3, RealField, SMatrix};
use rayon::prelude::*;

const COUNT: usize = 4096;
/// Configurations per call in the rayon rows.
const PARALLEL_COUNT: usize = 65536;
/// Configurations per rayon task.
const CHUNK: usize = 512;

fn pools() -> Vec<(usize, rayon::ThreadPool)> {
    [1, 2]
        .into_iter()
        .map(|n| match rayon::ThreadPoolBuilder::new().num_threads(n).build() {
            Ok(pool) => (n, pool),
            Err(e) => panic!("rayon pool: {e}"),
        })
        .collect()
}

// The rayon rows' buffers (up to 22 MB) belong on the heap, not on the stack.
#[allow(clippy::useless_vec)]
fn robot<T: RealField + Copy + Send + Sync, const N: usize>(
    group: &mut BenchmarkGroup<'_, WallTime>,
    name: &str,
    chain: &Chain<T, N>,
    pools: &[(usize, rayon::ThreadPool)],
) {
    let qs = kin_bench::configurations(chain, COUNT);
    let mut poses = vec![IsometryMatrix3::identity(); COUNT];
    let mut js = vec![SMatrix::<T, 6, N>::zeros(); COUNT];
    group.bench_function(format!("{name}/fk/scalar"), |b| {
        b.iter(|| {
            for (q, o) in black_box(&qs).iter().zip(poses.iter_mut()) {
                *o = chain.fk_matrix(q);
            }
        })
    });
    group.bench_function(format!("{name}/fk/batch"), |b| b.iter(|| chain.fk_batch(black_box(&qs), &mut poses).is_ok()));
    group.bench_function(format!("{name}/jacobian/scalar"), |b| {
        b.iter(|| {
            for (q, o) in black_box(&qs).iter().zip(js.iter_mut()) {
                *o = chain.jacobian(q);
            }
        })
    });
    group.bench_function(format!("{name}/jacobian/batch"), |b| {
        b.iter(|| chain.jacobian_batch(black_box(&qs), &mut js).is_ok())
    });
    group.throughput(Throughput::Elements(PARALLEL_COUNT as u64));
    let qs = kin_bench::configurations(chain, PARALLEL_COUNT);
    let mut poses = vec![IsometryMatrix3::identity(); PARALLEL_COUNT];
    let mut js = vec![SMatrix::<T, 6, N>::zeros(); PARALLEL_COUNT];
    group.bench_function(format!("{name}/fk/batch-{PARALLEL_COUNT}"), |b| {
        b.iter(|| chain.fk_batch(black_box(&qs), &mut poses).is_ok())
    });
    group.bench_function(format!("{name}/jacobian/batch-{PARALLEL_COUNT}"), |b| {
        b.iter(|| chain.jacobian_batch(black_box(&qs), &mut js).is_ok())
    });
    for (threads, pool) in pools {
        group.bench_function(format!("{name}/fk/batch-rayon{threads}"), |b| {
            b.iter(|| {
                pool.install(|| {
                    black_box(&qs).par_chunks(CHUNK).zip(poses.par_chunks_mut(CHUNK)).for_each(|(q, o)| {
                        let _ = chain.fk_batch(q, o);
                    })
                })
            })
        });
        group.bench_function(format!("{name}/jacobian/batch-rayon{threads}"), |b| {
            b.iter(|| {
                pool.install(|| {
                    black_box(&qs).par_chunks(CHUNK).zip(js.par_chunks_mut(CHUNK)).for_each(|(q, o)| {
                        let _ = chain.jacobian_batch(q, o);
                    })
                })
            })
        });
    }
    group.throughput(Throughput::Elements(COUNT as u64));
}

fn fk_batch(c: &mut Criterion) {
    eprintln!("batch lanes: {}", kin_core::batch_instruction_set());
    let pools = pools();
    let mut group = c.benchmark_group("fk_batch");
    group.throughput(Throughput::Elements(COUNT as u64));
    robot(&mut group, "panda/f64", &kin_robots::panda::<f64>(), &pools);
    robot(&mut group, "panda/f32", &kin_robots::panda::<f32>(), &pools);
    robot(&mut group, "ur5/f64", &kin_robots::ur5::<f64>(), &pools);
    robot(&mut group, "ur5/f32", &kin_robots::ur5::<f32>(), &pools);
    robot(&mut group, "excavator/f64", &kin_robots::excavator::<f64>(), &pools);
    robot(&mut group, "excavator/f32", &kin_robots::excavator::<f32>(), &pools);
    group.finish();
}

criterion_group!(benches, fk_batch);
criterion_main!(benches);
