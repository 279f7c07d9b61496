//! `Chain::jacobian` on the excavator, UR5 and Panda, f64 and f32: `cargo bench -p kin-bench --bench jacobian`.

mod common;

use criterion::{Criterion, criterion_group, criterion_main};

fn jacobian(c: &mut Criterion) {
    let mut group = c.benchmark_group("jacobian");
    for_robots!(&mut group, |chain, q| chain.jacobian(q));
    group.finish();
}

criterion_group!(benches, jacobian);
criterion_main!(benches);
