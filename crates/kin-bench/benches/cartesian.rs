//! Following a Cartesian path on one branch: a 1 m straight line for the Panda at the default
//! tolerances (1 mm, 1 mrad, 0.05 rad a joint step), by the closed form (joint 7 locked, as
//! kin-analytic solves the Panda) and by warm-started damped least squares:
//! `cargo bench -p kin-bench --bench cartesian`.
//!
//! The line runs 1 m straight up at x = 0.4 m, y = 0, from z = -0.2 m to 0.8 m, the flange pointing
//! down, from a start configuration that both methods follow to the end (the setup checks it, and
//! prints the number of samples each method takes). (A 1 m horizontal line with a fixed orientation
//! is refused by the closed form: with joint 7 locked the other six reach a joint limit.) Each iteration is one whole `follow`, allocations of the samples
//! included.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use kin_analytic::Analytic;
use kin_ik::DampedLeastSquares;
use kin_motion::{CartesianPath, Method, Tolerances, follow};
use nalgebra::{Isometry3, SVector, Translation3, UnitQuaternion, Vector3};

fn bench(c: &mut Criterion) {
    let panda = kin_robots::panda::<f64>();
    let down = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI);
    let start = Isometry3::from_parts(Translation3::new(0.4, 0.0, -0.2), down);
    let end = Isometry3::from_parts(Translation3::new(0.4, 0.0, 0.8), down);
    let path = CartesianPath::line(&start, &end).expect("finite poses");
    let tol = Tolerances::default();
    let closed = Method::auto(&panda);
    let numeric = Method::Numeric(DampedLeastSquares::default());
    let seed = SVector::<f64, 7>::from_column_slice(&[0.0, 0.3, 0.0, -1.8, 0.0, 2.1, 0.785]);
    let analytic = Analytic::new(&panda).expect("the Panda has a closed form");
    let q0 = *analytic
        .solve_all(&start, &seed)
        .iter()
        .find(|q| [&closed, &numeric].iter().all(|m| follow(&panda, m, q, &path, &tol).is_ok()))
        .expect("a start configuration from which both methods follow the whole line");
    for (name, m) in [("closed form", &closed), ("numeric", &numeric)] {
        let samples = follow(&panda, m, &q0, &path, &tol).expect("checked above");
        eprintln!("cartesian/panda_1m_line ({name}): {} samples from q0 = {:?}", samples.q.len(), q0.as_slice());
    }
    let mut group = c.benchmark_group("cartesian/panda_1m_line");
    group.bench_function("closed_form", |b| {
        b.iter(|| follow(black_box(&panda), &closed, black_box(&q0), black_box(&path), &tol))
    });
    group.bench_function("numeric_dls", |b| {
        b.iter(|| follow(black_box(&panda), &numeric, black_box(&q0), black_box(&path), &tol))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
