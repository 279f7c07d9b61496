//! `Chain::fk` on the excavator, UR5 and Panda, f64 and f32, beside k's `end_transform` on the same
//! chains: `cargo bench -p kin-bench --bench fk`.

mod common;

use criterion::{Criterion, criterion_group, criterion_main};

fn fk(c: &mut Criterion) {
    let mut group = c.benchmark_group("fk");
    for_robots!(&mut group, |chain, q| chain.fk(q), |arm, q| {
        arm.set_joint_positions_unchecked(q);
        arm.end_transform()
    });
    group.finish();
}

criterion_group!(benches, fk);
criterion_main!(benches);
