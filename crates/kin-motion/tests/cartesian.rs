//! The laws of a followed Cartesian path, on random lines for four robots and both methods, and named
//! refusals.

use kin_core::Chain;
use kin_core::strategies::configuration;
use kin_ik::DampedLeastSquares;
use kin_motion::{CartesianPath, Method, PathError, PathSamples, Refusal, Tolerances, follow};
use kin_robots as robots;
use nalgebra::{Isometry3, SVector, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;

/// Interior checks per step in the dense check: far more than the three the algorithm makes.
const DENSE: usize = 32;

/// The angle between two orientations, computed independently of the crate's own: from the
/// Frobenius distance of the rotation matrices, `|Ra - Rb| = 2 sqrt(2) sin(angle / 2)` (precise near 0,
/// where an `acos` of the quaternion dot product is off by 3e-8).
fn angle(a: &UnitQuaternion<f64>, b: &UnitQuaternion<f64>) -> f64 {
    let d = (a.to_rotation_matrix().into_inner() - b.to_rotation_matrix().into_inner()).norm();
    2.0 * (d / (2.0 * 2f64.sqrt())).min(1.0).asin()
}

/// Every law of a followed path (or of a refusal's valid prefix), checked from the outside:
/// - the first sample is `q0` at `s = 0`, and `s` increases strictly;
/// - every sample is within the limits and puts the tool at its path pose (to `accuracy`);
/// - no joint moves more than the threshold between consecutive samples;
/// - the joint-space straight line between consecutive samples keeps the tool within the
///   tolerances of the path at `DENSE` interior points, not only at the midpoints the algorithm used.
fn check_laws<const N: usize>(
    chain: &Chain<f64, N>,
    q0: &SVector<f64, N>,
    path: &CartesianPath<f64>,
    tol: &Tolerances,
    samples: &PathSamples<f64, N>,
    accuracy: f64,
) {
    let position_only = path.is_position_only();
    assert_eq!(samples.q.len(), samples.s.len());
    assert_eq!(samples.q[0], *q0);
    assert_eq!(samples.s[0], 0.0);
    let off = |q: &SVector<f64, N>, s: f64| {
        let tool = chain.fk(q);
        let goal = path.pose(s);
        let p = (tool.translation.vector - goal.translation.vector).norm();
        let r = if position_only { 0.0 } else { angle(&tool.rotation, &goal.rotation) };
        (p, r)
    };
    for (q, &s) in samples.q.iter().zip(&samples.s) {
        assert!(chain.within_limits(q), "sample {q} outside the limits");
        let (p, r) = off(q, s);
        assert!(p <= accuracy && r <= accuracy, "sample at s = {s} misses its pose by {p} m, {r} rad");
    }
    for k in 1..samples.q.len() {
        let (qa, qb, sa, sb) = (samples.q[k - 1], samples.q[k], samples.s[k - 1], samples.s[k]);
        assert!(sb > sa, "s does not increase at sample {k}: {sa} then {sb}");
        let step = (qb - qa).amax();
        assert!(step <= tol.max_joint_step, "joint step {step} at sample {k}");
        for i in 1..DENSE {
            let t = i as f64 / DENSE as f64;
            let (p, r) = off(&(qa + (qb - qa) * t), sa + (sb - sa) * t);
            assert!(p <= tol.position, "{p} m off the path at s = {} (sample {k}, t = {t})", sa + (sb - sa) * t);
            assert!(r <= tol.orientation, "{r} rad off the path at s = {} (sample {k}, t = {t})", sa + (sb - sa) * t);
        }
    }
}

/// Follows `path`; checks the laws on the answer or on the refusal's prefix; returns the outcome.
fn follow_and_check<const N: usize>(
    chain: &Chain<f64, N>,
    method: &Method<f64, N>,
    q0: &SVector<f64, N>,
    path: &CartesianPath<f64>,
) -> Result<PathSamples<f64, N>, PathError<f64, N>> {
    let tol = Tolerances::default();
    let accuracy = match method {
        Method::ClosedForm(_) => 1e-8,
        _ => 1.01e-6,
    };
    let out = follow(chain, method, q0, path, &tol);
    match &out {
        Ok(samples) => {
            check_laws(chain, q0, path, &tol, samples, accuracy);
            assert_eq!(*samples.s.last().unwrap(), 1.0);
        }
        Err(e) => {
            check_laws(chain, q0, path, &tol, &e.valid, accuracy);
            assert_eq!(*e.valid.s.last().unwrap(), e.fraction);
            assert!(e.fraction < 1.0);
            assert!(
                matches!(
                    e.reason,
                    Refusal::Unreachable
                        | Refusal::JointLimit { .. }
                        | Refusal::Singularity { .. }
                        | Refusal::BranchSwitch { .. }
                ),
                "{e}"
            );
        }
    }
    out
}

/// A random line from the tool pose at `q0`: moved by `d` (metres) and turned by `w` (a rotation
/// vector, radians), in the base frame.
fn line_from<const N: usize>(
    chain: &Chain<f64, N>,
    q0: &SVector<f64, N>,
    d: [f64; 3],
    w: [f64; 3],
) -> CartesianPath<f64> {
    let start = chain.fk(q0);
    let turn = UnitQuaternion::from_scaled_axis(Vector3::from(w));
    let end =
        Isometry3::from_parts(Translation3::from(start.translation.vector + Vector3::from(d)), turn * start.rotation);
    CartesianPath::line(&start, &end).unwrap()
}

/// A random position-only line from the tool origin at `q0`, moved by `d` metres.
fn position_line_from<const N: usize>(chain: &Chain<f64, N>, q0: &SVector<f64, N>, d: [f64; 3]) -> CartesianPath<f64> {
    let start = chain.fk(q0).translation.vector;
    CartesianPath::position_line(&start.into(), &(start + Vector3::from(d)).into()).unwrap()
}

macro_rules! laws {
    ($name:ident, $robot:ident, $reach:expr, $turn:expr) => {
        proptest! {
            // Proptest's own random seeding; failures are saved to cartesian.proptest-regressions.
            #![proptest_config(ProptestConfig::with_cases(24))]
            #[test]
            fn $name(
                q0 in configuration(&robots::$robot::<f64>()),
                d in proptest::array::uniform3(-$reach..$reach),
                w in proptest::array::uniform3(-$turn..=$turn),
                numeric in any::<bool>(),
            ) {
                let chain = robots::$robot::<f64>();
                let method = if numeric { Method::Numeric(DampedLeastSquares::default()) } else { Method::auto(&chain) };
                let path = if $turn > 0.0 { line_from(&chain, &q0, d, w) } else { position_line_from(&chain, &q0, d) };
                let _ = follow_and_check(&chain, &method, &q0, &path);
            }
        }
    };
}

laws!(ur5_lines_keep_the_laws, ur5, 0.3, 0.5);
laws!(panda_lines_keep_the_laws, panda, 0.3, 0.5);
laws!(puma560_lines_keep_the_laws, puma560, 0.3, 0.5);
laws!(excavator_lines_keep_the_laws, excavator, 1.5, 0.0);
