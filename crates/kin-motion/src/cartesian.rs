//! Following a Cartesian path on one IK branch: adaptive samples checked between them, refused
//! rather than jumped.

use kin_analytic::Analytic;
use kin_core::{Chain, JointKind, Limits};
use kin_ik::{DampedLeastSquares, IkSolver, LimitPolicy, Settings, Target};
use nalgebra::{Isometry3, Matrix3, Point3, RealField, SVector, UnitQuaternion};

use crate::{CartesianPath, PathError, Refusal};

/// The joint samples of a followed path and the path parameter of each.
///
/// `q[k]` puts the tool at `path.pose(s[k])` (to the solver's accuracy: exactly for the closed form,
/// to a thousandth of the tolerances for the numeric method); `s` increases from 0 strictly.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct PathSamples<T: nalgebra::Scalar, const N: usize> {
    /// The joint samples, the start configuration first.
    pub q: Vec<SVector<T, N>>,
    /// The path parameter of each sample, in `[0, 1]`.
    pub s: Vec<T>,
}

/// The most trial steps one [`follow`] takes (accepted or not), so that no request asks for unbounded
/// work; beyond it the path is refused with [`Refusal::StepBudget`].
pub const MAX_TRIALS: usize = 1_000_000;

/// What a followed path must meet. Numbers are `f64` whatever the chain's scalar.
///
/// ```
/// let t = kin_motion::Tolerances::default();
/// assert_eq!((t.position, t.orientation, t.max_joint_step), (1e-3, 1e-3, 0.05));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    /// The largest distance of the tool origin from the path between two samples, metres (default
    /// 1 mm).
    pub position: f64,
    /// The largest angle of the tool's orientation from the path's between two samples, radians
    /// (default 1 mrad); not used by position-only paths.
    pub orientation: f64,
    /// The largest move of any single joint between two samples, radians for a revolute joint and
    /// metres for a prismatic one (default 0.05).
    pub max_joint_step: f64,
}

impl Default for Tolerances {
    fn default() -> Self {
        Tolerances { position: 1e-3, orientation: 1e-3, max_joint_step: 0.05 }
    }
}

impl Tolerances {
    fn invalid(&self) -> Option<&'static str> {
        let ok = |x: f64| x.is_finite() && x > 0.0;
        if !ok(self.position) {
            Some("position must be finite and positive")
        } else if !ok(self.orientation) {
            Some("orientation must be finite and positive")
        } else if !ok(self.max_joint_step) {
            Some("max_joint_step must be finite and positive")
        } else {
            None
        }
    }
}

/// How each sample is solved, keeping the branch.
///
/// - [`Method::ClosedForm`]: every solution of the sample's pose from kin-analytic's closed form, and
///   of them the one nearest the previous sample by the largest single-joint move. Joints the closed
///   form locks (the Panda's joint 7, the excavator's bucket: [`Analytic::locked_joints`]) stay at the
///   start's values along the whole path.
/// - [`Method::Numeric`]: damped least squares warm-started from the previous sample, every iteration's
///   step bounded to [`Tolerances::max_joint_step`] (norm) and limits clamped, converged to a thousandth
///   of the tolerances (the given solver's tolerances are used if tighter; its `max_step` and limit
///   policy are replaced). Works on every chain; a redundant chain moves all its joints.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub enum Method<T: nalgebra::Scalar, const N: usize> {
    /// kin-analytic's closed form (boxed: it holds its chain).
    ClosedForm(Box<Analytic<T, N>>),
    /// Warm-started numeric IK.
    Numeric(DampedLeastSquares),
}

impl<T: RealField + Copy, const N: usize> Method<T, N> {
    /// The closed form if kin-analytic finds one for `chain`, else damped least squares with default
    /// settings.
    ///
    /// ```
    /// use kin_motion::Method;
    ///
    /// assert!(matches!(Method::auto(&kin_robots::panda::<f64>()), Method::ClosedForm(_)));
    /// let two: kin_core::Chain<f64, 2> = kin_core::Chain::new([kin_core::Joint::revolute(0.5, 0.0, 0.0, 0.0); 2])?;
    /// assert!(matches!(Method::auto(&two), Method::Numeric(_)));
    /// # Ok::<(), kin_core::KinError>(())
    /// ```
    pub fn auto(chain: &Chain<T, N>) -> Self {
        match Analytic::new(chain) {
            Ok(a) => Method::ClosedForm(Box::new(a)),
            Err(_) => Method::Numeric(DampedLeastSquares::default()),
        }
    }
}

fn c<T: RealField + Copy>(x: f64) -> T {
    nalgebra::convert(x)
}

fn to_f64<T: RealField + Copy>(x: T) -> f64 {
    x.to_subset().unwrap_or(f64::NAN)
}

/// The angle between two orientations, radians: `2 atan2(|v|, |w|)` of the relative quaternion, which
/// keeps its precision near 0 (an `acos` would not).
fn angle_between<T: RealField + Copy>(a: &UnitQuaternion<T>, b: &UnitQuaternion<T>) -> T {
    let d = a.inverse() * b;
    let two: T = c(2.0);
    d.imag().norm().atan2(d.w.abs()) * two
}

/// The tool's distance (metres) and angle (radians; 0 when `position_only`) from `goal`.
fn deviation<T: RealField + Copy>(tool: &Isometry3<T>, goal: &Isometry3<T>, position_only: bool) -> (T, T) {
    let p = (tool.translation.vector - goal.translation.vector).norm();
    let r = if position_only { T::zero() } else { angle_between(&tool.rotation, &goal.rotation) };
    (p, r)
}

/// `q` with every continuous revolute joint moved by whole turns to within pi of `reference`.
fn unwrap_near<T: RealField + Copy, const N: usize>(
    chain: &Chain<T, N>,
    reference: &SVector<T, N>,
    q: &SVector<T, N>,
) -> SVector<T, N> {
    SVector::from_fn(|i, _| {
        let j = &chain.joints()[i];
        match (j.limits(), j.kind()) {
            (Limits::Continuous, JointKind::Revolute) => {
                let d = q[i] - reference[i];
                let turns = (d / T::two_pi()).round();
                q[i] - turns * T::two_pi()
            }
            _ => q[i],
        }
    })
}

/// The solution of `all` nearest `seed` by the largest single-joint move.
fn nearest<T: RealField + Copy, const N: usize>(all: &[SVector<T, N>], seed: &SVector<T, N>) -> Option<SVector<T, N>> {
    let mut best: Option<(SVector<T, N>, T)> = None;
    for s in all {
        let d = (s - seed).amax();
        if best.is_none_or(|(_, b)| d < b) {
            best = Some((*s, d));
        }
    }
    best.map(|(s, _)| s)
}

/// The prepared solver of one call: the limited one used for samples, and how to solve without
/// limits when classifying a refusal.
enum Solver<'a, T: nalgebra::Scalar, const N: usize> {
    Closed(&'a Analytic<T, N>),
    Numeric(DampedLeastSquares),
}

/// One call's state: the chain, path, solver and the tolerances in `T`.
struct Follower<'a, T: nalgebra::Scalar, const N: usize> {
    chain: &'a Chain<T, N>,
    path: &'a CartesianPath<T>,
    solver: Solver<'a, T, N>,
    position_only: bool,
    tol_p: T,
    tol_r: T,
    max_step: T,
}

/// The outcome of one trial step from `s_a` to `s_b`.
enum Trial<T: nalgebra::Scalar, const N: usize> {
    /// Accepted: the sample, and the largest ratios of joint step and deviation to their bounds.
    Accepted { q: SVector<T, N>, step: T, off: T },
    /// A solution, but too far in joint space or off the path between: the same ratios (one > 1).
    Rejected { step: T, off: T },
    /// No solution within the limits.
    Unsolved,
}

/// Interior points of a step where the joint-space interpolation is checked against the path: the
/// midpoint, and the quarter points (the deviation is quadratic in the step to leading order, largest
/// at the midpoint; the quarter points catch the cubic term that moves the largest deviation off it).
const CHECKS: [f64; 3] = [0.5, 0.25, 0.75];

impl<'a, T: RealField + Copy, const N: usize> Follower<'a, T, N> {
    fn target(&self, pose: &Isometry3<T>) -> Target<T> {
        if self.position_only { Target::Position(Point3::from(pose.translation.vector)) } else { Target::Pose(*pose) }
    }

    /// The sample at `pose` on the branch of `seed`, within the limits.
    fn solve(&self, seed: &SVector<T, N>, pose: &Isometry3<T>) -> Option<SVector<T, N>> {
        match &self.solver {
            Solver::Closed(a) => {
                let all = if self.position_only {
                    a.solve_position_all(&Point3::from(pose.translation.vector), seed)
                } else {
                    a.solve_all(pose, seed)
                };
                nearest(&all, seed)
            }
            Solver::Numeric(dls) => {
                let sol = dls.solve(self.chain, &self.target(pose), seed).ok()?;
                Some(unwrap_near(self.chain, seed, &sol.q))
            }
        }
    }

    /// The solution at `pose` nearest `seed` with the joint limits lifted, if any.
    fn solve_unlimited(&self, seed: &SVector<T, N>, pose: &Isometry3<T>) -> Option<SVector<T, N>> {
        let free = Chain::new(self.chain.joints().map(|j| j.with_range(Limits::Continuous)))
            .ok()?
            .with_base(*self.chain.base())
            .with_tool(*self.chain.tool());
        match &self.solver {
            Solver::Closed(a) => {
                let a = Analytic::with_tolerance(&free, a.tolerance()).ok()?;
                let all = if self.position_only {
                    a.solve_position_all(&Point3::from(pose.translation.vector), seed)
                } else {
                    a.solve_all(pose, seed)
                };
                nearest(&all, seed)
            }
            Solver::Numeric(dls) => {
                let settings = Settings { limits: LimitPolicy::Ignore, ..dls.settings };
                let sol = dls.with_settings(settings).solve(&free, &self.target(pose), seed).ok()?;
                Some(unwrap_near(self.chain, seed, &sol.q))
            }
        }
    }

    /// The largest ratio of deviation to tolerance at the check points between `(qa, sa)` and
    /// `(qb, sb)`.
    fn off_path(&self, qa: &SVector<T, N>, sa: T, qb: &SVector<T, N>, sb: T) -> T {
        let mut worst = T::zero();
        for t in CHECKS.map(c::<T>) {
            let tool = self.chain.fk(&(qa + (qb - qa) * t));
            let (p, r) = deviation(&tool, &self.path.pose(sa + (sb - sa) * t), self.position_only);
            worst = worst.max(p / self.tol_p).max(r / self.tol_r);
        }
        worst
    }

    fn trial(&self, qa: &SVector<T, N>, sa: T, sb: T) -> Trial<T, N> {
        let Some(qb) = self.solve(qa, &self.path.pose(sb)) else { return Trial::Unsolved };
        if !self.chain.within_limits(&qb) {
            return Trial::Unsolved;
        }
        let step = (qb - qa).amax() / self.max_step;
        // A joint jump makes the interpolation meaningless: skip the FK checks.
        let off = if step <= T::one() { self.off_path(qa, sa, &qb, sb) } else { T::zero() };
        if step <= T::one() && off <= T::one() {
            Trial::Accepted { q: qb, step, off }
        } else {
            Trial::Rejected { step, off }
        }
    }

    /// The smallest singular value of the task Jacobian at `q` over its largest: the `k`-th largest
    /// eigenvalue of `J J^T` (6x6, or 3x3 of the position rows), `k = min(rows, N)`, square-rooted.
    fn conditioning(&self, q: &SVector<T, N>) -> T {
        let j = self.chain.jacobian(q);
        let mut ev: Vec<T> = if self.position_only {
            let jp = j.fixed_rows::<3>(0);
            let m: Matrix3<T> = jp * jp.transpose();
            m.symmetric_eigenvalues().iter().copied().collect()
        } else {
            (j * j.transpose()).symmetric_eigenvalues().iter().copied().collect()
        };
        ev.sort_by(|a, b| b.partial_cmp(a).unwrap_or(core::cmp::Ordering::Equal));
        let k = ev.len().min(N);
        let (top, low) = (ev[0].max(T::zero()), ev[k - 1].max(T::zero()));
        if top > T::zero() { (low / top).sqrt() } else { T::zero() }
    }

    /// Why the path cannot go on from `qa` toward `sb` however finely it is sampled.
    fn classify(&self, qa: &SVector<T, N>, sa: T, sb: T, ds_min: T) -> Refusal<T> {
        let free = self.solve_unlimited(qa, &self.path.pose(sb));
        if let Some(qb) = free
            && let Some(joint) = (0..N).find(|&i| !self.chain.joints()[i].limits().contains(qb[i]))
            && (qb - qa).amax() <= self.max_step
        {
            return Refusal::JointLimit { joint };
        }
        let sigma = self.conditioning(qa);
        if sigma < c(SINGULAR) {
            // A fold of the workspace's boundary is singular too: it is the reach that ends if the
            // poses a little further on have no solution at all. Only the closed form can tell (a
            // numeric solve that fails proves nothing).
            let beyond = matches!(self.solver, Solver::Closed(_))
                && PROBES.iter().any(|&k| {
                    let s = (sa + ds_min * c(k)).min(T::one());
                    self.solve_unlimited(qa, &self.path.pose(s)).is_none()
                });
            return if beyond { Refusal::Unreachable } else { Refusal::Singularity { sigma } };
        }
        match free {
            None => Refusal::Unreachable,
            Some(qb) => Refusal::BranchSwitch { joint: (qb - qa).iamax(), step: (qb - qa).amax() },
        }
    }
}

/// Below this ratio of smallest to largest singular value of the task Jacobian, a configuration where
/// the branch cannot go on counts as singular.
const SINGULAR: f64 = 1e-2;

/// Where a refusal at a singular configuration looks ahead for the reach's end: this many smallest
/// parameter steps past the last sample (a hundredth of the tolerance each, so up to ten tolerances).
const PROBES: [f64; 3] = [10.0, 100.0, 1000.0];

/// Follows `path` from the configuration `q0` on one IK branch: the joint samples (with their path
/// parameters), `q0` first and the path's end last, such that
///
/// 1. **the tool stays on the path**: between two consecutive samples, the joint-space straight line
///    keeps the tool within [`Tolerances::position`] and [`Tolerances::orientation`] of the path's
///    pose at the corresponding parameter (checked at the midpoint and the quarter points of each
///    step, and the step halved until it holds: checking only the samples is the hole in MoveIt's
///    `computeCartesianPath`);
/// 2. **no joint jumps**: no joint moves by more than [`Tolerances::max_joint_step`] between
///    consecutive samples (continuous joints are unwrapped, so that is the real motion);
/// 3. every sample is within the joint limits and meets its path pose to the solver's accuracy; the
///    corners of a path through waypoints are samples.
///
/// Steps adapt: after each accepted step the next is scaled by the margin left to the bounds (the
/// deviation grows with the square of the step), at most doubled; a rejected step is cut likewise,
/// to at least half. When a step of a hundredth of the tolerance (in travel and in turn) still fails,
/// the path is refused with the reason classified from a solve without limits at the next pose:
/// no solution at all ([`Refusal::Unreachable`]); a nearby solution outside the limits
/// ([`Refusal::JointLimit`]); otherwise, a singular configuration at the last sample
/// ([`Refusal::Singularity`]; for the closed form, [`Refusal::Unreachable`] when poses up to ten
/// tolerances further on have no solution: the fold where the reach ends is singular too; the numeric
/// method cannot tell the two apart and reports a singularity) or else another branch
/// ([`Refusal::BranchSwitch`]).
///
/// `q0` must be within the limits and its tool at the path's start within the tolerances. The
/// method must be built for `chain`. Non-finite values in `q0` are refused; the path is finite by
/// construction.
///
/// # Errors
/// A [`PathError`] with the fraction of the path reached, the valid prefix and the [`Refusal`].
///
/// ```
/// use kin_motion::{CartesianPath, Method, Tolerances, follow};
/// use nalgebra::{SVector, Translation3};
///
/// let panda = kin_robots::panda::<f64>();
/// let q0 = SVector::<f64, 7>::from_column_slice(&[0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.8]);
/// let start = panda.fk(&q0);
/// let path = CartesianPath::line(&start, &(Translation3::new(0.0, 0.3, 0.0) * start))?;
/// let tol = Tolerances::default();
/// let q = follow(&panda, &Method::auto(&panda), &q0, &path, &tol).unwrap().q;
/// assert_eq!(q[0], q0);
/// assert!(q.windows(2).all(|w| (w[1] - w[0]).amax() <= tol.max_joint_step));
/// let end = panda.fk(q.last().unwrap());
/// assert!((end.translation.vector - path.end().translation.vector).norm() < 1e-9);
/// # Ok::<(), kin_motion::InvalidPath>(())
/// ```
pub fn follow<T: RealField + Copy, const N: usize>(
    chain: &Chain<T, N>,
    method: &Method<T, N>,
    q0: &SVector<T, N>,
    path: &CartesianPath<T>,
    tolerances: &Tolerances,
) -> Result<PathSamples<T, N>, PathError<T, N>> {
    follow_checked(chain, method, q0, path, tolerances, &mut |_: &SVector<T, N>| true)
}

/// [`follow`] with a check of every sample: `allowed(q)` returning `false` refuses the path there with
/// [`Refusal::Collision`] (the start is checked too). A collision checker plugs in here; the samples
/// are at most [`Tolerances::max_joint_step`] apart per joint, so a check of samples is a check of the
/// motion to that resolution.
///
/// # Errors
/// As [`follow`].
///
/// ```
/// use kin_motion::{CartesianPath, Method, Refusal, Tolerances, follow_checked};
/// use nalgebra::{SVector, Translation3};
///
/// let panda = kin_robots::panda::<f64>();
/// let q0 = SVector::<f64, 7>::from_column_slice(&[0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.8]);
/// let start = panda.fk(&q0);
/// let path = CartesianPath::line(&start, &(Translation3::new(0.0, 0.3, 0.0) * start))?;
/// // A wall at y = 0.1 (checked on the tool origin only, for the example).
/// let mut wall = |q: &SVector<f64, 7>| panda.fk(q).translation.y < 0.1;
/// let err = follow_checked(&panda, &Method::auto(&panda), &q0, &path, &Tolerances::default(), &mut wall).unwrap_err();
/// assert_eq!(err.reason, Refusal::Collision);
/// assert!(err.fraction > 0.2 && err.fraction < 1.0 / 3.0);
/// # Ok::<(), kin_motion::InvalidPath>(())
/// ```
pub fn follow_checked<T: RealField + Copy, const N: usize>(
    chain: &Chain<T, N>,
    method: &Method<T, N>,
    q0: &SVector<T, N>,
    path: &CartesianPath<T>,
    tolerances: &Tolerances,
    allowed: &mut dyn FnMut(&SVector<T, N>) -> bool,
) -> Result<PathSamples<T, N>, PathError<T, N>> {
    let refuse =
        |reason| Err(PathError { fraction: T::zero(), valid: PathSamples { q: Vec::new(), s: Vec::new() }, reason });
    if let Some(why) = tolerances.invalid() {
        return refuse(Refusal::InvalidTolerances(why));
    }
    if let Some(joint) = q0.iter().position(|x| !x.is_finite()) {
        return refuse(Refusal::NonFiniteStart { joint });
    }
    if let Some(joint) = (0..N).find(|&i| !chain.joints()[i].limits().contains(q0[i])) {
        return refuse(Refusal::StartOutsideLimits { joint });
    }
    let position_only = path.is_position_only();
    let solver = match method {
        Method::ClosedForm(a) => {
            if a.chain() != chain {
                return refuse(Refusal::InvalidMethod("the closed form was built for another chain"));
            }
            if position_only && !a.solves_positions() {
                return refuse(Refusal::InvalidMethod("the closed form does not solve positions on this chain"));
            }
            if !position_only && !a.solves_poses() {
                return refuse(Refusal::InvalidMethod("the closed form does not solve poses on this chain"));
            }
            Solver::Closed(a)
        }
        Method::Numeric(dls) => {
            let s = dls.settings;
            let settings = Settings {
                position_tolerance: s.position_tolerance.min(tolerances.position * 1e-3),
                orientation_tolerance: s.orientation_tolerance.min(tolerances.orientation * 1e-3),
                limits: LimitPolicy::Clamp,
                max_step: Some(tolerances.max_joint_step),
                ..s
            };
            Solver::Numeric(dls.with_settings(settings))
        }
    };
    let f = Follower {
        chain,
        path,
        solver,
        position_only,
        tol_p: c(tolerances.position),
        tol_r: c(tolerances.orientation),
        max_step: c(tolerances.max_joint_step),
    };
    let (p, r) = deviation(&chain.fk(q0), &path.start(), position_only);
    if p > f.tol_p || r > f.tol_r {
        return refuse(Refusal::StartOffPath { position: p, orientation: r });
    }
    if !allowed(q0) {
        return refuse(Refusal::Collision);
    }

    // Parameter steps: the first moves the tool at most 2 cm and turns it by at most the joint step;
    // the smallest changes the pose by a hundredth of the tolerances.
    let (travel, turn) = path.lengths();
    let (travel, turn) = (to_f64(travel), to_f64(turn));
    let per = |x: f64, length: f64| if length > 0.0 { x / length } else { f64::INFINITY };
    let ds_first = per(0.02, travel).min(per(tolerances.max_joint_step, turn)).min(1.0);
    let ds_min: T =
        c(per(tolerances.position * 1e-2, travel).min(per(tolerances.orientation * 1e-2, turn)).clamp(1e-12, 1e-3));
    let mut ds: T = c::<T>(ds_first).max(ds_min);

    let mut samples = PathSamples { q: vec![*q0], s: vec![T::zero()] };
    let (mut q, mut s) = (*q0, T::zero());
    let (half, most, margin): (T, T, T) = (c(0.5), c(2.0), c(0.8));
    for _ in 0..MAX_TRIALS {
        let sb = (s + ds).min(path.knot_after(s));
        // The factor by which the margin left (or the excess) allows the step to change.
        let factor = |step: T, off: T| {
            let by_step = if step > T::zero() { margin / step } else { most };
            let by_off = if off > T::zero() { margin / off.sqrt() } else { most };
            by_step.min(by_off)
        };
        match f.trial(&q, s, sb) {
            Trial::Accepted { q: qb, step, off } => {
                if !allowed(&qb) {
                    return Err(PathError { fraction: s, valid: samples, reason: Refusal::Collision });
                }
                samples.q.push(qb);
                samples.s.push(sb);
                (q, s) = (qb, sb);
                if sb >= T::one() {
                    return Ok(samples);
                }
                ds = (ds * factor(step, off).min(most)).max(ds_min);
            }
            rejected => {
                if ds <= ds_min {
                    return Err(PathError { fraction: s, valid: samples, reason: f.classify(&q, s, sb, ds_min) });
                }
                let cut = match rejected {
                    Trial::Rejected { step, off } => factor(step, off).clamp(c(0.1), half),
                    _ => half,
                };
                ds = (ds * cut).max(ds_min);
            }
        }
    }
    Err(PathError { fraction: s, valid: samples, reason: Refusal::StepBudget { steps: MAX_TRIALS } })
}
