//! Closed-form IK, every solution of one pose: kin-analytic's `solve_all` on each family, beside
//! rs-opw-kinematics (pure Rust, crates.io) on the arm it supports, in the same run:
//! `cargo bench -p kin-bench --bench analytic`.
//!
//! Each call solves the next of 64 poses, made by forward kinematics from configurations drawn
//! within the limits, with the configuration as the seed. The OPW arm (rs-opw-kinematics'
//! ABB IRB 2400/10 parameters) is rebuilt as a kin chain from its joint axes, measured on rs-opw's own
//! forward kinematics (each joint turned by 1 rad from zero is a rotation about a fixed line), written
//! as a URDF and converted by kin-urdf; the setup checks that both give the same pose to 1e-9 on
//! every configuration before anything is timed. Also: one `IkSolver::solve` (the nearest solution)
//! on the Panda and the excavator.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use kin_analytic::Analytic;
use kin_core::Chain;
use kin_ik::{IkSolver, Target};
use nalgebra::{Isometry3, Matrix3, Point3, Quaternion, Rotation3, SVector, Translation3, UnitQuaternion, Vector3};
use rs_opw_kinematics::glam::{DQuat, DVec3};
use rs_opw_kinematics::kinematic_traits::Kinematics;
use rs_opw_kinematics::kinematics_impl::OPWKinematics;
use rs_opw_kinematics::parameters::opw_kinematics::Parameters;
use rs_opw_kinematics::pose::Pose;

const POSES: usize = 64;

fn to_iso(p: &Pose) -> Isometry3<f64> {
    let t = p.translation;
    let r = p.rotation;
    Isometry3::from_parts(
        Translation3::new(t.x, t.y, t.z),
        UnitQuaternion::from_quaternion(Quaternion::new(r.w, r.x, r.y, r.z)),
    )
}

fn to_pose(iso: &Isometry3<f64>) -> Pose {
    let t = iso.translation.vector;
    let q = iso.rotation;
    Pose::from_parts(DVec3::new(t.x, t.y, t.z), DQuat::from_xyzw(q.i, q.j, q.k, q.w))
}

/// The OPW arm as a kin chain: each joint's axis from rs-opw's forward kinematics (turning joint i by
/// 1 rad from zero moves the flange by a rotation about joint i's line), as a URDF with world-aligned
/// link frames, converted by kin-urdf.
fn opw_chain(opw: &OPWKinematics) -> Chain<f64, 6> {
    let t0 = to_iso(&opw.forward(&[0.0; 6]));
    let mut xml = String::from("<robot name=\"opw\"><link name=\"l0\"/>");
    let mut prev = Vector3::zeros();
    for i in 0..6 {
        let mut q = [0.0; 6];
        q[i] = 1.0;
        let m = to_iso(&opw.forward(&q)) * t0.inverse();
        let axis = m.rotation.scaled_axis();
        let w = axis / axis.norm();
        let r: Matrix3<f64> = m.rotation.to_rotation_matrix().into_inner();
        // (I - R) c = t with c normal to w: add w w^T to make the system regular.
        let a = Matrix3::identity() - r + w * w.transpose();
        let c = a.try_inverse().expect("regular") * m.translation.vector;
        let o = c - prev;
        xml += &format!(
            "<link name=\"l{}\"/><joint name=\"j{}\" type=\"continuous\"><parent link=\"l{}\"/><child link=\"l{}\"/><origin xyz=\"{:e} {:e} {:e}\" rpy=\"0 0 0\"/><axis xyz=\"{:e} {:e} {:e}\"/></joint>",
            i + 1,
            i + 1,
            i,
            i + 1,
            o.x,
            o.y,
            o.z,
            w.x,
            w.y,
            w.z
        );
        prev = c;
    }
    let o = t0.translation.vector - prev;
    let (roll, pitch, yaw) = Rotation3::from(t0.rotation).euler_angles();
    xml += &format!(
        "<link name=\"tool\"/><joint name=\"flange\" type=\"fixed\"><parent link=\"l6\"/><child link=\"tool\"/><origin xyz=\"{:e} {:e} {:e}\" rpy=\"{:e} {:e} {:e}\"/></joint></robot>",
        o.x, o.y, o.z, roll, pitch, yaw
    );
    kin_urdf::load_chain(&xml, "l0", "tool").expect("the generated URDF loads")
}

fn poses<const N: usize>(chain: &Chain<f64, N>) -> Vec<(Isometry3<f64>, SVector<f64, N>)> {
    kin_bench::configurations(chain, POSES).into_iter().map(|q| (chain.fk(&q), q)).collect()
}

fn solve_all_group<const N: usize>(c: &mut Criterion, name: &str, chain: &Chain<f64, N>) {
    let solver = Analytic::new(chain).expect("a family");
    let set = poses(chain);
    let mut k = 0;
    c.bench_function(&format!("analytic/solve_all/{name}"), |b| {
        b.iter(|| {
            k = (k + 1) % POSES;
            let (pose, seed) = &set[k];
            black_box(solver.solve_all(black_box(pose), black_box(seed)).len())
        })
    });
}

fn bench(c: &mut Criterion) {
    // The OPW peer, on the same arm in the same run.
    let opw = OPWKinematics::new(Parameters::irb2400_10());
    let arm = opw_chain(&opw);
    let set = poses(&arm);
    for (pose, q) in &set {
        let theirs = to_iso(&opw.forward(&[q[0], q[1], q[2], q[3], q[4], q[5]]));
        let ours = arm.fk(q);
        assert!((theirs.translation.vector - ours.translation.vector).norm() < 1e-9, "the chains differ");
        assert!(theirs.rotation.angle_to(&ours.rotation) < 1e-9, "the chains differ");
        let _ = pose;
    }
    let opw_poses: Vec<Pose> = set.iter().map(|(p, _)| to_pose(p)).collect();
    let mut k = 0;
    c.bench_function("analytic/all_solutions/irb2400/rs-opw-kinematics", |b| {
        b.iter(|| {
            k = (k + 1) % POSES;
            black_box(opw.inverse(black_box(&opw_poses[k])).len())
        })
    });
    solve_all_group(c, "irb2400/kin", &arm);
    solve_all_group(c, "puma560", &kin_robots::puma560());
    solve_all_group(c, "stanford", &kin_robots::stanford());
    solve_all_group(c, "ur5", &kin_robots::ur5());
    solve_all_group(c, "panda (joint 7 given)", &kin_robots::panda());

    // Position: the excavator, bucket given.
    let excavator = kin_robots::excavator::<f64>();
    let solver = Analytic::new(&excavator).expect("a family");
    let set: Vec<(Point3<f64>, SVector<f64, 4>)> =
        poses(&excavator).into_iter().map(|(p, q)| (Point3::from(p.translation.vector), q)).collect();
    let mut k = 0;
    c.bench_function("analytic/solve_position_all/excavator", |b| {
        b.iter(|| {
            k = (k + 1) % POSES;
            let (p, seed) = &set[k];
            black_box(solver.solve_position_all(black_box(p), black_box(seed)).len())
        })
    });

    // One IkSolver::solve on the workload's problems (seeds independent of the targets).
    let dir = kin_bench::workload::default_dir();
    let panda = kin_robots::panda::<f64>();
    let solver = Analytic::new(&panda).expect("a family");
    let problems = kin_bench::workload::load::<7>(&dir, "panda").expect("workload");
    let mut k = 0;
    c.bench_function("analytic/solve/panda (workload)", |b| {
        b.iter(|| {
            k = (k + 1) % POSES;
            let p = &problems[k];
            black_box(solver.solve(&panda, &Target::Pose(p.target), &p.seed).is_ok())
        })
    });
    let ur5 = kin_robots::ur5::<f64>();
    let solver = Analytic::new(&ur5).expect("a family");
    let problems = kin_bench::workload::load::<6>(&dir, "ur5").expect("workload");
    let mut k = 0;
    c.bench_function("analytic/solve/ur5 (workload)", |b| {
        b.iter(|| {
            k = (k + 1) % POSES;
            let p = &problems[k];
            black_box(solver.solve(&ur5, &Target::Pose(p.target), &p.seed).is_ok())
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
