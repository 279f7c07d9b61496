//! `Chain::fk` on the excavator, UR5 and Panda, f64 and f32: `cargo bench -p kin-bench --bench fk`.

mod common;

use criterion::{Criterion, criterion_group, criterion_main};

fn fk(c: &mut Criterion) {
    let mut group = c.benchmark_group("fk");
    for_robots!(&mut group, |chain, q| chain.fk(q));
    group.finish();
}

criterion_group!(benches, fk);
criterion_main!(benches);
