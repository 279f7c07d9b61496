//! The one loop every solver runs, and the extension point for new solvers.
//!
//! A solver is a [`StepRule`]: how it turns the weighted Jacobian and error into a joint step. The
//! driver ([`solve`]) owns everything else: validation, termination, weights, joint limits, the
//! null-space term, stall detection, the trace and the statistics. [`Driven`] makes any step rule an
//! [`IkSolver`], so a rule written outside this crate (selective damping, a QP step) gets the same
//! behaviour as the built-in solvers. See docs/solvers.md, "Writing a step rule".
//!
//! ```
//! use kin_ik::driver::{Driven, Rows, StepRule, StepState};
//! use kin_ik::{IkSolver, Target};
//! use nalgebra::{Point3, RealField, SMatrix, SVector, Vector4, Vector6};
//!
//! /// Gradient descent with a fixed gain: the Jacobian transpose step without its line search.
//! struct Gradient(f64);
//!
//! impl StepRule for Gradient {
//!     fn step<T: RealField + Copy, const N: usize>(
//!         &self, j: &SMatrix<T, 6, N>, e: &Vector6<T>, _cost: T, _rows: Rows, _state: &mut StepState<T>,
//!     ) -> SVector<T, N> {
//!         j.transpose() * e * nalgebra::convert::<f64, T>(self.0)
//!     }
//! }
//!
//! let arm = kin_robots::excavator::<f64>();
//! let solver = Driven::new(Gradient(0.05));
//! let target = Target::Position(Point3::new(-3.0, 0.0, 3.0));
//! let seed = Vector4::new(0.0, -0.8, 0.8, 0.0);
//! // Converged or not, the driver's bookkeeping holds: a finite best within the budget.
//! let best = match solver.solve(&arm, &target, &seed) {
//!     Ok(sol) => sol,
//!     Err(kin_ik::IkError::NotConverged { best }) => best,
//!     Err(e) => return Err(e.into()),
//! };
//! assert!(best.iterations <= 100 && best.position_error < 1.0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use kin_core::{Chain, JointKind, Limits};
use nalgebra::{IsometryMatrix3, RealField, SMatrix, SVector, Vector6};

pub use crate::linalg::Rows;
use crate::linalg::null_projector;
use crate::target::Goal;
use crate::{IkError, IkSolver, Iteration, LimitPolicy, Observer, Preferred, Settings, Solution, Target};

/// With a null-space term, a step that raises the task error is still kept while the error stays
/// within this many times the tolerances: the pull's second-order drift is corrected by the next step,
/// and the attempt only ends once the pull has settled and the task is within its tolerances.
const NULL_SPACE_SLACK: f64 = 1000.0;

/// Singular values below this fraction of the largest are dropped from the null-space projector
/// (never below what `T` resolves, see [`crate::linalg`]).
const NULL_SPACE_CUTOFF: f64 = 1e-9;

/// The damping a step rule carries from one iteration to the next.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepState<T> {
    /// The rule's adaptive multiplier (Levenberg–Marquardt's mu), if it has one.
    pub mu: T,
    /// The damping the last step used, as reported in [`Iteration::damping`].
    pub damping: T,
}

/// How a solver turns the weighted Jacobian and error into a joint step: the one thing a solver
/// supplies. Run it with [`Driven`] (or [`solve`]).
///
/// The driver calls [`StepRule::validate`] once before iterating, [`StepRule::initial_state`] once
/// per attempt, then [`StepRule::step`] for every iterate (twice when a joint limit holds a joint:
/// the second time with that joint's column zeroed), and [`StepRule::accepted`] or
/// [`StepRule::rejected`] after each step's outcome.
pub trait StepRule {
    /// The first of the rule's own parameters that makes no sense, named (for example
    /// `"lambda must be finite and non-negative"`), or `Ok`. The driver refuses a solve with
    /// [`IkError::InvalidSettings`] carrying the message, before iterating. The default accepts.
    ///
    /// # Errors
    /// The message naming the parameter.
    fn validate(&self) -> Result<(), &'static str> {
        Ok(())
    }

    /// Whether a step that does not lower the error is taken back (and [`StepRule::rejected`] called).
    fn rejects_worse(&self) -> bool {
        false
    }

    /// The state before the first step.
    fn initial_state<T: RealField + Copy>(&self) -> StepState<T> {
        StepState { mu: T::zero(), damping: T::zero() }
    }

    /// The step from the weighted Jacobian `j` and weighted error `e`, whose cost is `cost = |e|^2 / 2`.
    /// With `rows` = [`Rows::Position`], the rotation rows of `j` and `e` are zero and may be skipped.
    /// A non-finite step ends the attempt with [`IkError::NotConverged`].
    fn step<T: RealField + Copy, const N: usize>(
        &self,
        j: &SMatrix<T, 6, N>,
        e: &Vector6<T>,
        cost: T,
        rows: Rows,
        state: &mut StepState<T>,
    ) -> SVector<T, N>;

    /// The last step lowered the error.
    fn accepted<T: RealField + Copy>(&self, _state: &mut StepState<T>) {}

    /// The last step did not lower the error and was taken back.
    fn rejected<T: RealField + Copy>(&self, _state: &mut StepState<T>) {}
}

/// Any [`StepRule`] as an [`IkSolver`], with the driver's [`Settings`].
///
/// The built-in solvers are step rules run the same way; `Driven` is for rules written elsewhere
/// (see the module example).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Driven<R> {
    /// The step rule.
    pub rule: R,
    /// Termination, limits and the null-space term.
    pub settings: Settings,
}

impl<R> Driven<R> {
    /// `rule` with the default settings.
    pub fn new(rule: R) -> Self {
        Driven { rule, settings: Settings::default() }
    }

    /// The same solver with other settings.
    pub fn with_settings(self, settings: Settings) -> Self {
        Driven { settings, ..self }
    }
}

impl<T: RealField + Copy, const N: usize, R: StepRule + Send + Sync> IkSolver<T, N> for Driven<R> {
    fn solve_observed(
        &self,
        chain: &Chain<T, N>,
        target: &Target<T>,
        seed: &SVector<T, N>,
        observer: &mut dyn Observer<T, N>,
    ) -> Result<Solution<T, N>, IkError<T, N>> {
        solve(&self.rule, &self.settings, chain, target, seed, observer)
    }

    fn settings(&self) -> &Settings {
        &self.settings
    }
}

pub(crate) fn c<T: RealField + Copy>(x: f64) -> T {
    nalgebra::convert(x)
}

pub(crate) fn to_f64<T: RealField + Copy>(x: T) -> f64 {
    x.to_subset().unwrap_or(f64::NAN)
}

/// Checks what can be checked before iterating, in the order [`IkError`] documents: settings (the
/// driver's, then the rule's), target, weights, seed, reach and range.
fn validate<T: RealField + Copy, const N: usize, R: StepRule>(
    rule: &R,
    settings: &Settings,
    chain: &Chain<T, N>,
    target: &Target<T>,
    seed: &SVector<T, N>,
) -> Result<(), IkError<T, N>> {
    if let Some(why) = settings.invalid() {
        return Err(IkError::InvalidSettings(why));
    }
    rule.validate().map_err(IkError::InvalidSettings)?;
    if !target.is_finite() {
        return Err(IkError::NonFiniteTarget);
    }
    let w = target.weights();
    if w.iter().any(|x| *x < T::zero()) || w.iter().all(|x| *x == T::zero()) {
        return Err(IkError::InvalidWeights);
    }
    if let Some(joint) = seed.iter().position(|x| !x.is_finite()) {
        return Err(IkError::NonFiniteSeed { joint });
    }
    check_reach(settings, chain, target)?;
    check_range(settings, chain, target)
}

/// Refuses a target that no configuration can meet within the position tolerance, judged only by
/// the weighted axes. Every point the chain reaches lies within `reach` of the base origin, and so
/// does its projection onto the weighted axes; so if the target's distance over those axes exceeds
/// `reach` by `excess`, the weighted position error is at least `min weight * excess`. Only when that
/// exceeds the tolerance is the target refused: a target weighted only in z, at x = 100 m, is not.
/// The distance is scaled (finite for every finite target short of `T`'s largest value), and a
/// distance that overflows even so is refused too.
fn check_reach<T: RealField + Copy, const N: usize>(
    settings: &Settings,
    chain: &Chain<T, N>,
    target: &Target<T>,
) -> Result<(), IkError<T, N>> {
    let Some(reach) = chain.reach_bound() else { return Ok(()) };
    let w = target.weights();
    let d = target.position().coords - chain.base().translation.vector;
    let (mut axes, mut lightest) = ([T::zero(); 3], None::<T>);
    for i in 0..3 {
        if w[i] > T::zero() {
            axes[i] = d[i];
            lightest = Some(lightest.map_or(w[i], |m: T| m.min(w[i])));
        }
    }
    let Some(lightest) = lightest else { return Ok(()) };
    let distance = crate::target::scaled_norm(&axes);
    // A hair of slack so that targets computed by FK at full stretch are not refused.
    let excess = distance - reach * (T::one() + c(1e-9)) - c(1e-12);
    let (tol_p, _) = settings.tolerances(target);
    if !distance.is_finite() || (excess > T::zero() && lightest * excess > tol_p) {
        return Err(IkError::Unreachable { distance: to_f64(distance), reach: to_f64(reach) });
    }
    Ok(())
}

/// Refuses a target whose squared tolerances overflow (a target beyond about 1e150 m in `f64` that
/// [`check_reach`] let through: a chain without a reach bound; or huge weights). Convergence compares
/// squared weighted errors with them, and an infinite one would accept any iterate.
fn check_range<T: RealField + Copy, const N: usize>(
    settings: &Settings,
    chain: &Chain<T, N>,
    target: &Target<T>,
) -> Result<(), IkError<T, N>> {
    let (tol_p, tol_r) = settings.tolerances(target);
    if (tol_p * tol_p).is_finite() && (tol_r * tol_r).is_finite() {
        return Ok(());
    }
    let d = target.position().coords - chain.base().translation.vector;
    let heaviest = target.weights().iter().fold(T::zero(), |m, w| m.max(*w));
    Err(IkError::OutOfRange {
        distance: to_f64(crate::target::scaled_norm(d.as_slice())),
        heaviest_weight: to_f64(heaviest),
    })
}

/// An angle wrapped into `[-pi, pi]`, for every finite `x` (however large: the remainder of a float
/// division is exact, unlike `x - 2 pi round(x / 2 pi)`, which misses the range by the rounding of
/// `2 pi round(..)` once `|x|` is large). Non-finite `x` is returned as it is.
pub(crate) fn wrap_angle<T: RealField + Copy>(x: T) -> T {
    if x.abs() <= T::pi() || !x.is_finite() {
        return x;
    }
    let two_pi = T::two_pi();
    let mut r = x % two_pi;
    if r > T::pi() {
        r -= two_pi;
    } else if r < -T::pi() {
        r += two_pi;
    }
    r.max(-T::pi()).min(T::pi())
}

/// `q` projected onto the joint box: bounded joints clamped, continuous revolute joints wrapped into
/// `[-pi, pi]`.
pub(crate) fn project<T: RealField + Copy, const N: usize>(chain: &Chain<T, N>, q: &SVector<T, N>) -> SVector<T, N> {
    SVector::from_fn(|i, _| {
        let joint = &chain.joints()[i];
        match (joint.limits(), joint.kind()) {
            (Limits::Bounded { .. }, _) => joint.limits().clamp(q[i]),
            (Limits::Continuous, JointKind::Revolute) => wrap_angle(q[i]),
            (Limits::Continuous, JointKind::Prismatic) => q[i],
        }
    })
}

/// `q` with every continuous revolute joint moved by whole turns to within pi of `reference` (other
/// joints unchanged): the same pose, reached the short way from `reference`.
pub(crate) fn unwrap_near<T: RealField + Copy, const N: usize>(
    chain: &Chain<T, N>,
    reference: &SVector<T, N>,
    q: &SVector<T, N>,
) -> SVector<T, N> {
    SVector::from_fn(|i, _| {
        let joint = &chain.joints()[i];
        match (joint.limits(), joint.kind()) {
            (Limits::Continuous, JointKind::Revolute) => reference[i] + wrap_angle(q[i] - reference[i]),
            _ => q[i],
        }
    })
}

/// One evaluated iterate (its Jacobian is kept apart: only the accepted iterate's is needed).
#[derive(Clone, Copy)]
struct Point<T, const N: usize> {
    q: SVector<T, N>,
    pose: IsometryMatrix3<T>,
    /// The unweighted error `(dp; dr)`.
    raw: Vector6<T>,
    /// The step-weighted error, and its cost `|e|^2 / 2`.
    e: Vector6<T>,
    cost: T,
}

/// The chain's unit of length for [`Target::Pose`]: the power of ten nearest its length (the sum of
/// its rows' `|a| + |d|` and its tool's offset, a prismatic joint's travel not counted), or 1 for a
/// chain of no length. A power of ten, so that an arm between about 0.3 m and 3 m is stepped in metres
/// exactly as before this scaling existed, and the same arm in millimetres or in hundreds of metres
/// takes exactly the steps it takes in metres.
fn length_scale<T: RealField + Copy, const N: usize>(chain: &Chain<T, N>) -> T {
    let rows = chain.joints().iter().fold(T::zero(), |s, j| s + j.a().abs() + j.d().abs());
    let length = rows + chain.tool().translation.vector.norm();
    if !(length > T::zero() && length.is_finite()) {
        return T::one();
    }
    let unit = nalgebra::convert::<f64, T>(10.0).powf(length.log10().round());
    if unit > T::zero() && unit.is_finite() { unit } else { T::one() }
}

/// What one solve evaluates at every iterate: the chain, the prepared target and the weights.
struct Task<'a, T: RealField + Copy, const N: usize> {
    chain: &'a Chain<T, N>,
    goal: Goal<T>,
    /// The target's own weights: what convergence and the reported errors are judged by.
    w: Vector6<T>,
    /// The weights the steps are computed with: `w`, except that a [`Target::Pose`] measures position
    /// in the chain's unit of length (rows 0..3 weighted 1 / [`length_scale`], a power of ten), so that
    /// metres and radians weigh alike for an arm of any size. The solutions are the same (a pose is met or
    /// not); the path to them no longer depends on the unit of length.
    step_w: Vector6<T>,
    /// Every step weight is 1: the weighting can be skipped.
    unit: bool,
}

impl<'a, T: RealField + Copy, const N: usize> Task<'a, T, N> {
    fn new(chain: &'a Chain<T, N>, target: &Target<T>) -> Self {
        let w = target.weights();
        let mut step_w = w;
        if let Target::Pose(_) = target {
            let inv = T::one() / length_scale(chain);
            step_w.fixed_rows_mut::<3>(0).fill(inv);
        }
        Task { chain, goal: Goal::new(target), w, step_w, unit: step_w.iter().all(|x| *x == T::one()) }
    }

    /// The iterate at `q` and its step-weighted Jacobian.
    #[inline(always)]
    fn at(&self, q: SVector<T, N>) -> (Point<T, N>, SMatrix<T, 6, N>) {
        let (pose, mut jacobian) = self.chain.fk_and_jacobian(&q);
        let raw = self.goal.error(&pose);
        let mut e = raw;
        if !self.unit {
            e.component_mul_assign(&self.step_w);
            for r in 0..6 {
                let mut row = jacobian.row_mut(r);
                row *= self.step_w[r];
            }
        }
        let cost = e.norm_squared() * c(0.5);
        (Point { q, pose, raw, e, cost }, jacobian)
    }

    /// Whether both of `p`'s error norms, weighted by the target's weights, are within the squared
    /// tolerances (compared squared: no roots).
    #[inline(always)]
    fn within(&self, p: &Point<T, N>, tol_p2: T, tol_r2: T) -> bool {
        let e = p.raw.component_mul(&self.w);
        e.fixed_rows::<3>(0).norm_squared() <= tol_p2 && e.fixed_rows::<3>(3).norm_squared() <= tol_r2
    }

    /// The physical errors of `p` over the rows the target uses (metres, radians).
    fn errors(&self, p: &Point<T, N>) -> (T, T) {
        crate::solution::physical_errors(&p.raw, &self.w)
    }

    /// The target-weighted cost `|W e|^2 / 2` of `p`.
    fn cost(&self, p: &Point<T, N>) -> T {
        p.raw.component_mul(&self.w).norm_squared() * c(0.5)
    }

    fn solution(&self, p: &Point<T, N>, iterations: usize) -> Solution<T, N> {
        let (position_error, orientation_error) = self.errors(p);
        Solution {
            q: p.q,
            pose: p.pose,
            position_error,
            orientation_error,
            cost: self.cost(p),
            iterations,
            total_iterations: iterations,
            restarts: 0,
        }
    }
}

/// Runs one attempt of `rule` from `seed`, reporting iterations to `observer` as attempt 0
/// ([`Restarts`](crate::Restarts) renumbers them): the loop behind every built-in solver and
/// [`Driven`].
///
/// Each iteration, in order: the null-space term (if set), the convergence and stall checks, the
/// rule's step (solved again without the joints a limit holds), the null-space step added, the step
/// clamp, the projection onto the limits, and the acceptance test. Work is bounded by
/// `settings.max_iterations` evaluations.
///
/// # Errors
/// Invalid input as [`IkError`] documents, before iterating; [`IkError::NotConverged`] with the best
/// iterate when the budget runs out, the attempt stalls, or a step is not finite.
pub fn solve<T: RealField + Copy, const N: usize, R: StepRule>(
    rule: &R,
    settings: &Settings,
    chain: &Chain<T, N>,
    target: &Target<T>,
    seed: &SVector<T, N>,
    observer: &mut dyn Observer<T, N>,
) -> Result<Solution<T, N>, IkError<T, N>> {
    validate(rule, settings, chain, target, seed)?;
    let mut attempt = Attempt::new(rule, settings, chain, target, seed, observer);
    loop {
        if let Some(outcome) = attempt.iterate() {
            return outcome;
        }
    }
}

/// The state of one attempt between iterations.
struct Attempt<'a, T: RealField + Copy, const N: usize, R> {
    rule: &'a R,
    task: Task<'a, T, N>,
    observer: &'a mut dyn Observer<T, N>,
    observing: bool,
    rows: Rows,
    /// The squared (weighted) tolerances.
    tol_p2: T,
    tol_r2: T,
    clamp: bool,
    max_iterations: usize,
    /// The null-space target, gain and tolerance.
    preferred: Option<(SVector<T, N>, T, T)>,
    max_step: Option<T>,
    /// The stall window and the squared ratio (costs are squared norms).
    stall: Option<(usize, T)>,
    state: StepState<T>,
    /// The accepted iterate and its weighted Jacobian.
    base: Point<T, N>,
    base_j: SMatrix<T, 6, N>,
    /// The last iterate evaluated (accepted or not): what the observer sees.
    last: Point<T, N>,
    best: Point<T, N>,
    /// The best cost at the last stall check.
    checkpoint: T,
    accepted: bool,
    steps: usize,
    /// The fraction of the null-space step taken: halved when a step it dominates is refused.
    null_scale: T,
}

impl<'a, T: RealField + Copy, const N: usize, R: StepRule> Attempt<'a, T, N, R> {
    /// The attempt at the seed (clamped into the limits under [`LimitPolicy::Clamp`]).
    fn new(
        rule: &'a R,
        settings: &Settings,
        chain: &'a Chain<T, N>,
        target: &Target<T>,
        seed: &SVector<T, N>,
        observer: &'a mut dyn Observer<T, N>,
    ) -> Self {
        let w = target.weights();
        let task = Task::new(chain, target);
        let rows = if w.fixed_rows::<3>(3).iter().all(|x| *x == T::zero()) { Rows::Position } else { Rows::All };
        let (tol_p, tol_r) = settings.tolerances(target);
        let clamp = settings.limits == LimitPolicy::Clamp;
        let q0 = if clamp { project(chain, seed) } else { *seed };
        let preferred = settings.null_space.map(|ns| {
            let q = match ns.preferred {
                Preferred::RangeCentres => chain.limit_centres(),
                Preferred::Seed => q0,
            };
            (q, c::<T>(ns.gain), c::<T>(ns.tolerance))
        });
        let (base, base_j) = task.at(q0);
        Attempt {
            rule,
            task,
            observing: observer.enabled(),
            observer,
            rows,
            tol_p2: tol_p * tol_p,
            tol_r2: tol_r * tol_r,
            clamp,
            max_iterations: settings.max_iterations,
            preferred,
            max_step: settings.max_step.map(c::<T>),
            stall: settings.stall.map(|st| (st.window, c::<T>(st.ratio * st.ratio))),
            state: rule.initial_state::<T>(),
            base,
            base_j,
            last: base,
            best: base,
            checkpoint: base.cost,
            accepted: true,
            steps: 0,
            null_scale: T::one(),
        }
    }

    /// One iteration: the attempt's outcome if it ends here, else `None` after one step.
    fn iterate(&mut self) -> Option<Result<Solution<T, N>, IkError<T, N>>> {
        let null_step = self.null_space_step();
        let task_done = self.task.within(&self.base, self.tol_p2, self.tol_r2);
        // With a secondary task, a converged attempt goes on until that task settles too.
        let settled = match (null_step, self.preferred) {
            (Some(step), Some((_, _, tol))) => step.norm() <= tol,
            _ => true,
        };
        let stalled = self.stalled(task_done);
        if task_done && (settled || self.steps >= self.max_iterations) {
            self.report(None);
            return Some(Ok(self.task.solution(&self.base, self.steps)));
        }
        if self.steps >= self.max_iterations || stalled {
            self.report(None);
            let best = self.task.solution(&self.best, self.steps);
            return Some(if self.task.within(&self.best, self.tol_p2, self.tol_r2) {
                Ok(best)
            } else {
                Err(IkError::NotConverged { best })
            });
        }

        let mut dq = self.task_step();
        if let Some(step) = null_step {
            dq += step;
        }
        if let Some(m) = self.max_step {
            let n = dq.norm();
            if n > m {
                dq *= m / n;
            }
        }
        let mut q = self.base.q + dq;
        if self.clamp {
            q = project(self.task.chain, &q);
        }
        if !q.iter().all(|x| x.is_finite()) {
            self.report(None);
            return Some(Err(IkError::NotConverged { best: self.task.solution(&self.best, self.steps) }));
        }
        self.report(Some(q - self.base.q));
        self.steps += 1;
        self.consider(q, null_step.is_some(), task_done);
        None
    }

    /// The secondary task's step, `(I - J^+ J) gain (q_preferred - q)`, shortened while the task
    /// refuses it. Continuous revolute joints are pulled the short way round.
    fn null_space_step(&self) -> Option<SVector<T, N>> {
        let (preferred, gain, _) = self.preferred?;
        let toward = unwrap_near(self.task.chain, &self.base.q, &preferred) - self.base.q;
        Some(null_projector(&self.base_j, c(NULL_SPACE_CUTOFF)) * (toward * (gain * self.null_scale)))
    }

    /// Whether the best error has not fallen enough over the last stall window (checked every
    /// `window` steps; an attempt whose task has converged never stalls).
    fn stalled(&mut self, task_done: bool) -> bool {
        let Some((window, ratio2)) = self.stall else { return false };
        if self.steps == 0 || !self.steps.is_multiple_of(window) || task_done {
            return false;
        }
        let stalled = self.best.cost > self.checkpoint * ratio2;
        self.checkpoint = self.best.cost;
        stalled
    }

    /// The rule's step from the accepted iterate. Under [`LimitPolicy::Clamp`], a joint resting on a
    /// limit that the step pushes further out is held there (its column zeroed) and the step solved
    /// again for the other joints: a clamped step is not a descent direction in general; this one is.
    fn task_step(&mut self) -> SVector<T, N> {
        let dq = self.rule.step(&self.base_j, &self.base.e, self.base.cost, self.rows, &mut self.state);
        if !self.clamp {
            return dq;
        }
        let mut jw = self.base_j;
        let mut held = false;
        for i in 0..N {
            if let Limits::Bounded { lower, upper } = self.task.chain.joints()[i].limits() {
                let q = self.base.q[i];
                if (q <= lower && dq[i] < T::zero()) || (q >= upper && dq[i] > T::zero()) {
                    jw.column_mut(i).fill(T::zero());
                    held = true;
                }
            }
        }
        if held { self.rule.step(&jw, &self.base.e, self.base.cost, self.rows, &mut self.state) } else { dq }
    }

    /// Evaluates the new iterate and keeps it if it lowers the cost, or, with a secondary task, if it
    /// keeps the task within `NULL_SPACE_SLACK` times its tolerances (the next step corrects it). A
    /// NaN cost never compares less, so it is refused too.
    fn consider(&mut self, q: SVector<T, N>, pulling: bool, task_done: bool) {
        let (candidate, candidate_j) = self.task.at(q);
        let slack2: T = c(NULL_SPACE_SLACK * NULL_SPACE_SLACK);
        let near = pulling && self.task.within(&candidate, self.tol_p2 * slack2, self.tol_r2 * slack2);
        self.accepted = !self.rule.rejects_worse() || candidate.cost < self.base.cost || near;
        if self.accepted {
            self.rule.accepted(&mut self.state);
            self.base = candidate;
            self.base_j = candidate_j;
            self.null_scale = (self.null_scale * c(2.0)).min(T::one());
        } else {
            // Shorten the secondary task's step, and damp the task's unless it had converged.
            if pulling {
                self.null_scale *= c(0.5);
            }
            if !(pulling && task_done) {
                self.rule.rejected(&mut self.state);
            }
        }
        if candidate.cost < self.best.cost {
            self.best = candidate;
        }
        self.last = candidate;
    }

    /// Reports the last iterate, and the step taken from it, to the observer.
    fn report(&mut self, step: Option<SVector<T, N>>) {
        if !self.observing {
            return;
        }
        let (position_error, orientation_error) = self.task.errors(&self.last);
        self.observer.iteration(&Iteration {
            attempt: 0,
            index: self.steps,
            q: self.last.q,
            pose: self.last.pose,
            position_error,
            orientation_error,
            cost: self.task.cost(&self.last),
            step,
            damping: self.state.damping,
            accepted: self.accepted,
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn angles_wrap_into_the_half_open_turn_at_every_size() {
        use std::f64::consts::PI;
        for x in [0.0, 3.0, PI, -PI, 3.5, -3.5, 7.0, 100.0, -1e6 + 0.1, 1e10, 1.37e15, -1.3e16, 3.3e19, 1e300, f64::MAX]
        {
            let w = wrap_angle(x);
            assert!((-PI..=PI).contains(&w), "{x:e} wrapped to {w}");
            // The same angle: a whole number of turns apart (to the rounding of x itself).
            let turns = (x - w) / (2.0 * PI);
            if x.abs() < 1e15 {
                let tol = 1e-12 + 4.0 * f64::EPSILON * x.abs();
                assert!((turns - turns.round()).abs() < tol, "{x:e}: {turns} turns");
            }
        }
        // The old formula misses the range for large |x| (1.3e16 gives -4, 3.3e19 gives 4096).
        let old = |x: f64| x - 2.0 * PI * (x / (2.0 * PI)).round();
        assert!(old(1.3e16).abs() > PI && old(3.3e19).abs() > PI);
        assert!(wrap_angle(1.3e16_f64).abs() <= PI && wrap_angle(3.3e19_f64).abs() <= PI);
        assert!(wrap_angle(f64::NAN).is_nan() && wrap_angle(f64::INFINITY).is_infinite());
        for x in [1e6_f32, -3.3e19, f32::MAX] {
            assert!(wrap_angle(x).abs() <= std::f32::consts::PI, "{x:e}");
        }
    }

    #[test]
    fn unwrapping_moves_continuous_joints_only_and_by_whole_turns() {
        let chain: Chain<f64, 3> = Chain::new([
            kin_core::Joint::revolute(0.0, 0.0, 0.0, 0.0),
            kin_core::Joint::revolute(0.0, 0.0, 0.0, 0.0).with_limits(-3.0, 3.0),
            kin_core::Joint::prismatic(0.0, 0.0, 0.0, 0.0),
        ])
        .unwrap();
        let reference = SVector::<f64, 3>::new(3.0, 2.9, 5.0);
        let q = SVector::<f64, 3>::new(-3.0, -2.9, -5.0);
        let u = unwrap_near(&chain, &reference, &q);
        assert!((u[0] - (2.0 * std::f64::consts::PI - 3.0)).abs() < 1e-12, "{u}");
        assert_eq!((u[1], u[2]), (-2.9, -5.0));
    }
}
