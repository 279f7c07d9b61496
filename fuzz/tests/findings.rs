//! What the fuzzers found (docs/reliability.md, "Fuzzing"), as regression tests. F1 and F2 are fixed in
//! kin-core; the last test shows F2's root in nalgebra, which kin no longer relies on for
//! manipulability, and stays ignored while nalgebra behaves so.

use kin_core::{Chain, Joint};
use nalgebra::{SVector, Translation3, UnitQuaternion, Vector3};

/// F1 (fixed): `Limits::centre` was `(lower + upper) / 2`, which overflowed for huge bounds.
#[test]
fn limit_centres_of_huge_bounds_are_within_them() {
    for (lower, upper) in [(-f64::MAX, -f64::MAX), (1e308, 1.5e308), (f64::MAX, f64::MAX)] {
        let chain: Chain<f64, 1> = Chain::new([Joint::revolute(0.0, 0.0, 0.0, 0.0).with_limits(lower, upper)]).unwrap();
        let centres = chain.limit_centres();
        assert!(chain.within_limits(&centres), "centre {centres:?} of [{lower:e}, {upper:e}]");
    }
}

/// F2 (fixed: manipulability now uses pivoted elimination): in `f32`, nalgebra's symmetric
/// eigen-decomposition of `J J^T` gives inf and NaN eigenvalues for this rank-2 Jacobian of ordinary
/// size (a mutated Puma 560 export, loaded by `urdf_load`).
#[test]
fn f32_manipulability_is_finite() {
    let chain: Chain<f32, 3> = Chain::new([
        Joint::revolute(0.0, -1.5707964, 0.0, 1.2881467e-17).with_limits(-0.7853982, 3.9269907),
        Joint::revolute(0.4318, -0.0, -1.2350603e-33, 0.0).with_limits(0.0, 0.7853982),
        Joint::revolute(0.0, -0.0, 0.0, 0.0).with_limits(-1.9198622, 3.9670596),
    ])
    .unwrap()
    .with_tool(nalgebra::Isometry3::from_parts(
        Translation3::new(0.0, 0.0, 0.15005),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), -1.2881467e-17),
    ));
    let q = SVector::<f32, 3>::new(1.5707963, 0.3926991, 1.0235987);
    let m = chain.manipulability(&q);
    assert!(m.is_finite() && m >= 0.0, "manipulability {m} at {q:?}");
}

/// F2's root, without kin: the eigenvalues of `J J^T` for that Jacobian.
#[test]
#[ignore = "F2: nalgebra 0.35 SymmetricEigen in f32"]
fn f32_symmetric_eigen_of_a_gram_matrix_is_finite() {
    let j = nalgebra::SMatrix::<f32, 6, 3>::from_column_slice(&[
        -0.4318,
        -1.4249911e-15,
        -3.2599996e-8,
        0.0,
        1.0,
        -4.371139e-8,
        6.558894e-9,
        -0.0,
        0.0,
        0.0,
        1.0,
        -4.371139e-8,
        6.558894e-9,
        -0.0,
        0.0,
        0.0,
        1.0,
        -4.371139e-8,
    ]);
    let eigenvalues = (j * j.transpose()).symmetric_eigen().eigenvalues;
    assert!(eigenvalues.iter().all(|x| x.is_finite()), "{eigenvalues:?}");
}
