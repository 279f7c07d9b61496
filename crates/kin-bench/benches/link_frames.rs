//! `Chain::link_frames` on the excavator, UR5 and Panda, f64 and f32: `cargo bench -p kin-bench --bench link_frames`.

mod common;

use criterion::{Criterion, criterion_group, criterion_main};

fn link_frames(c: &mut Criterion) {
    let mut group = c.benchmark_group("link_frames");
    for_robots!(&mut group, |chain, q| chain.link_frames(q));
    group.finish();
}

criterion_group!(benches, link_frames);
criterion_main!(benches);
