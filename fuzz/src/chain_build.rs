//! `chain_build`: arbitrary DH rows, limits, bases and tools, in `f64` and `f32`, with every number
//! class (NaN, infinities, subnormals, huge values).
//!
//! Properties: [`Chain::new`] and [`Chain::from_standard_dh`] refuse exactly the tables with a
//! non-finite parameter or a non-finite or inverted limit, naming the first offending joint;
//! `try_with_base`/`try_with_tool` refuse exactly non-finite transforms; on a built chain every
//! kinematic query holds the properties of [`checks::kinematics`]; a URDF export loads back with the
//! same FK; and a few short IK solves toward the chain's own poses keep the promises of
//! [`checks::solve`].

use arbitrary::{Arbitrary, Unstructured};
use kin_core::{Chain, Dh, Joint, JointKind, KinError, Limits};
use kin_ik::{DampedLeastSquares, Damping, IkSolver, JacobianTranspose, PseudoInverse, Restarts, Settings, Target};
use nalgebra::{Isometry3, RealField, SVector};

use crate::checks;
use crate::num::Num;

/// One row as drawn.
#[derive(Debug, Clone, Copy, Arbitrary)]
struct Row {
    prismatic: bool,
    a: Num,
    alpha: Num,
    d: Num,
    theta: Num,
    limits: Option<(Num, Num)>,
}

/// A base or tool as drawn: a translation and roll-pitch-yaw or a quaternion.
#[derive(Debug, Clone, Copy, Arbitrary)]
struct Transform {
    xyz: [Num; 3],
    rpy: Option<[Num; 3]>,
    quat: [Num; 4],
}

impl Transform {
    fn iso(&self) -> Isometry3<f64> {
        let xyz = self.xyz.map(|n| n.0);
        match self.rpy {
            Some(rpy) => checks::pose(xyz, Ok(rpy.map(|n| n.0))),
            None => checks::pose(xyz, Err(self.quat.map(|n| n.0))),
        }
    }
}

/// The error `Chain::new` must give for these rows (first joint, parameters in order a, alpha, d,
/// theta, then the limits), computed here from the rows' accessors.
fn expected_error<T: RealField + Copy>(joints: &[Joint<T>]) -> Option<KinError> {
    for (i, j) in joints.iter().enumerate() {
        for (name, x) in [("a", j.a()), ("alpha", j.alpha()), ("d", j.d()), ("theta", j.theta())] {
            if !x.is_finite() {
                return Some(KinError::NonFiniteParameter { joint: i, parameter: name });
            }
        }
        if let Limits::Bounded { lower, upper } = j.limits() {
            if !lower.is_finite() {
                return Some(KinError::NonFiniteLimit { joint: i, bound: "lower" });
            }
            if !upper.is_finite() {
                return Some(KinError::NonFiniteLimit { joint: i, bound: "upper" });
            }
            if lower > upper {
                return Some(KinError::InvertedLimits { joint: i, lower: checks::f(lower), upper: checks::f(upper) });
            }
        }
    }
    None
}

/// Builds and checks the chain of the first `N` rows in the scalar `T`; returns it if it was built.
fn build<T: RealField + Copy, const N: usize>(
    rows: &[Row; 7],
    standard: bool,
    base: Option<Transform>,
    tool: Option<Transform>,
    configs: &[[Num; 7]],
) -> Option<Chain<T, N>> {
    // Rows are drawn in f64 and converted by kin's one conversion, Joint::cast.
    let joints: [Joint<T>; N] = core::array::from_fn(|i| {
        let r = rows[i];
        let kind = if r.prismatic { JointKind::Prismatic } else { JointKind::Revolute };
        let j = Joint::from_dh(Dh { a: r.a.0, alpha: r.alpha.0, d: r.d.0, theta: r.theta.0 }, kind);
        match r.limits {
            Some((lo, hi)) => j.with_limits(lo.0, hi.0),
            None => j,
        }
        .cast::<T>()
    });
    let expect = expected_error(&joints);
    let built = if standard { Chain::from_standard_dh(joints) } else { Chain::new(joints) };
    let chain = match (built, expect) {
        (Ok(chain), None) => chain,
        (Err(e), Some(x)) => {
            assert_eq!(e, x, "refused with the wrong error");
            return None;
        }
        (Ok(_), Some(x)) => panic!("built a chain that should be refused with {x}"),
        (Err(e), None) => panic!("refused a valid table: {e}"),
    };
    assert_eq!(chain.dof(), N);
    if standard {
        // The rows shift down by one; the joints' kinds and limits stay.
        for (i, j) in chain.joints().iter().enumerate() {
            assert_eq!(j.kind(), joints[i].kind(), "from_standard_dh changed joint {i}'s kind");
            assert_eq!(j.limits(), joints[i].limits(), "from_standard_dh changed joint {i}'s limits");
        }
    } else {
        assert_eq!(chain.joints(), &joints, "Chain::new changed the rows");
    }
    let mut chain = chain;
    for (which, t) in [("base", base), ("tool", tool)] {
        let Some(t) = t else { continue };
        let iso = nalgebra::convert::<Isometry3<f64>, Isometry3<T>>(t.iso());
        let finite = checks::iso_finite(&iso);
        let next = if which == "base" { chain.clone().try_with_base(iso) } else { chain.clone().try_with_tool(iso) };
        match next {
            Ok(next) => {
                assert!(finite, "try_with_{which} took a non-finite transform");
                chain = next;
            }
            Err(e) => {
                assert!(!finite, "try_with_{which} refused a finite transform");
                assert_eq!(e, KinError::NonFiniteTransform { transform: which });
            }
        }
    }
    let given: Vec<SVector<T, N>> =
        configs.iter().map(|q| SVector::from_fn(|i, _| nalgebra::convert::<f64, T>(q[i].0))).collect();
    for q in checks::configurations(&chain, &given) {
        checks::kinematics(&chain, &q);
    }
    Some(chain)
}

/// A URDF export of the chain loads back with the same FK (to rounding, for chains of moderate size).
fn export_round_trip<const N: usize>(chain: &Chain<f64, N>, q: &SVector<f64, N>) {
    let bound = checks::position_bound(chain, q);
    let xml = kin_urdf::to_urdf(chain);
    let back = kin_urdf::load_chain::<f64, N>(&xml, "base_link", "tool");
    let Ok(back) = back else {
        // Parameters near f64::MAX can overflow in the conversion; anything else is a bug.
        assert!(!(bound < 1e100), "the export of a chain does not load back: {back:?}\n{xml}");
        return;
    };
    // Angles are compared only while `theta + q` keeps the joint value: an offset of 1e279 rad (which
    // the chain accepts, being finite) absorbs any `q` in rounding, while the export writes the offset
    // modulo a turn and the URDF turns by `q` after it.
    let angles = chain.joints().iter().all(|j| j.theta().abs() < 1e3 && j.alpha().abs() < 1e3);
    if bound < 1e6 && angles && q.iter().all(|x| x.abs() < 1e3) {
        let diff = (back.fk_matrix(q).to_homogeneous() - chain.fk_matrix(q).to_homogeneous()).abs();
        let dt = diff.fixed_view::<3, 1>(0, 3).max();
        let dr = diff.fixed_view::<3, 3>(0, 0).max();
        // The export writes rotations as rpy angles; the re-import converts the axes back to DH rows.
        let tol = 1e-9 * (1.0 + bound);
        if !(dt <= tol && dr <= 1e-9) {
            // Which half is wrong: the URDF's own product of the exported joints against the chain.
            let urdf = kin_urdf::Urdf::parse(&xml)
                .and_then(|u| u.path("base_link", "tool"))
                .and_then(|p| p.tip_pose(q.as_slice()));
            let export_error = urdf.map(|t| (t.to_homogeneous() - chain.fk_matrix(q).to_homogeneous()).abs().max());
            panic!(
                "export round trip moves FK by {dt:e} m, {dr:e} at q = {q:?}; the exported URDF's own FK is off by \
                 {export_error:?}\nchain {chain:?}\nback {back:?}\n{xml}"
            );
        }
    }
}

/// Short solves toward the chain's own pose at `goal`, from `seed`.
fn solves<const N: usize>(chain: &Chain<f64, N>, goal: &SVector<f64, N>, seed: &SVector<f64, N>, pick: u8) {
    let pose = chain.fk(goal);
    if !checks::iso_finite(&pose) {
        return;
    }
    let settings = Settings { max_iterations: 6, ..Settings::default() };
    let target = match pick % 3 {
        0 => Target::Pose(pose),
        1 => Target::Position(nalgebra::Point3::from(pose.translation.vector)),
        _ => Target::PositionZeroRotation(nalgebra::Point3::from(pose.translation.vector)),
    };
    let solvers: [Box<dyn IkSolver<f64, N>>; 4] = [
        Box::new(DampedLeastSquares::default().with_settings(settings)),
        Box::new(DampedLeastSquares { damping: Damping::Fixed { lambda: 0.1 }, settings }),
        Box::new(PseudoInverse { settings, ..PseudoInverse::default() }),
        Box::new(JacobianTranspose::default().with_settings(settings)),
    ];
    for s in &solvers {
        checks::solve(s.as_ref(), true, 0, chain, &target, seed);
    }
    let wrapped = Restarts::new(DampedLeastSquares::default().with_settings(settings)).with_restarts(2);
    checks::solve(&wrapped, true, 2, chain, &target, seed);
}

/// The drawn input.
#[derive(Debug, Arbitrary)]
struct Input {
    n: u8,
    f32: bool,
    standard: bool,
    rows: [Row; 7],
    base: Option<Transform>,
    tool: Option<Transform>,
    configs: Vec<[Num; 7]>,
    solve: Option<u8>,
}

fn run<const N: usize>(input: &Input) {
    let configs = &input.configs[..input.configs.len().min(4)];
    if input.f32 {
        build::<f32, N>(&input.rows, input.standard, input.base, input.tool, configs);
        return;
    }
    let Some(chain) = build::<f64, N>(&input.rows, input.standard, input.base, input.tool, configs) else { return };
    let q: SVector<f64, N> = configs.first().map_or_else(SVector::zeros, |q| SVector::from_fn(|i, _| q[i].0));
    if q.iter().all(|x| x.is_finite()) {
        export_round_trip(&chain, &q);
    }
    if let Some(pick) = input.solve {
        let seed = chain.limit_centres();
        solves(&chain, &chain.clamp_to_limits(&q), &seed, pick);
    }
}

/// The check of the `chain_build` target.
pub fn check(data: &[u8]) {
    let Ok(input) = Input::arbitrary_take_rest(Unstructured::new(data)) else { return };
    match input.n % 6 {
        0 => run::<0>(&input),
        1 => run::<1>(&input),
        2 => run::<2>(&input),
        3 => run::<3>(&input),
        4 => run::<6>(&input),
        _ => run::<7>(&input),
    }
}
