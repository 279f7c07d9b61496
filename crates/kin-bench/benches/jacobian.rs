//! `Chain::jacobian` on the excavator, UR5 and Panda, f64 and f32, beside `k::jacobian` on the same
//! chains: `cargo bench -p kin-bench --bench jacobian`.

mod common;

use criterion::{Criterion, criterion_group, criterion_main};

fn jacobian(c: &mut Criterion) {
    let mut group = c.benchmark_group("jacobian");
    for_robots!(&mut group, |chain, q| chain.jacobian(q), |arm, q| {
        arm.set_joint_positions_unchecked(q);
        k::jacobian(arm)
    });
    group.finish();
}

criterion_group!(benches, jacobian);
criterion_main!(benches);
