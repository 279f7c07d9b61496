//! The one loop every solver runs: validation, termination, weights, limits, the null-space term, the
//! trace and the statistics. A solver supplies only its [`StepRule`].

use kin_core::{Chain, JointKind, Limits};
use nalgebra::{IsometryMatrix3, RealField, SMatrix, SVector, Vector6};

use crate::linalg::{Rows, null_projector};
use crate::target::Goal;
use crate::{IkError, Iteration, LimitPolicy, Observer, Preferred, Settings, Solution, Target};

/// With a null-space term, a step that raises the task error is still kept while the error stays
/// within this many times the tolerances: the pull's second-order drift is corrected by the next step,
/// and the attempt only ends once the pull has settled and the task is within its tolerances.
const NULL_SPACE_SLACK: f64 = 1000.0;

/// The damping a step rule carries from one iteration to the next.
#[derive(Debug, Clone, Copy)]
pub(crate) struct StepState<T> {
    /// The rule's adaptive multiplier (Levenberg–Marquardt's mu), if it has one.
    pub mu: T,
    /// The damping the last step used, as reported in the trace.
    pub damping: T,
}

/// How a solver turns the weighted Jacobian and error into a joint step.
pub(crate) trait StepRule {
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

pub(crate) fn c<T: RealField + Copy>(x: f64) -> T {
    nalgebra::convert(x)
}

pub(crate) fn to_f64<T: RealField + Copy>(x: T) -> f64 {
    x.to_subset().unwrap_or(f64::NAN)
}

/// Checks what can be checked before iterating: settings, target, weights, seed and reach.
pub(crate) fn validate<T: RealField + Copy, const N: usize>(
    settings: &Settings,
    chain: &Chain<T, N>,
    target: &Target<T>,
    seed: &SVector<T, N>,
) -> Result<(), IkError<T, N>> {
    if let Some(why) = settings.invalid() {
        return Err(IkError::InvalidSettings(why));
    }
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
    let position_matters = w.fixed_rows::<3>(0).iter().any(|x| *x > T::zero());
    if let (true, Some(reach)) = (position_matters, chain.reach_bound()) {
        let distance = (target.position().coords - chain.base().translation.vector).norm();
        // A hair of slack so that targets computed by FK at full stretch are not refused.
        if distance > reach * (T::one() + c(1e-9)) + c(1e-12) {
            return Err(IkError::Unreachable { distance: to_f64(distance), reach: to_f64(reach) });
        }
    }
    Ok(())
}

/// `q` projected onto the joint box: bounded joints clamped, continuous revolute joints wrapped into
/// `[-pi, pi]`.
pub(crate) fn project<T: RealField + Copy, const N: usize>(chain: &Chain<T, N>, q: &SVector<T, N>) -> SVector<T, N> {
    SVector::from_fn(|i, _| {
        let joint = &chain.joints()[i];
        match (joint.limits(), joint.kind()) {
            (Limits::Bounded { .. }, _) => joint.limits().clamp(q[i]),
            (Limits::Continuous, JointKind::Revolute) => {
                let x = q[i];
                if x.abs() <= T::pi() { x } else { x - T::two_pi() * (x / T::two_pi()).round() }
            }
            (Limits::Continuous, JointKind::Prismatic) => q[i],
        }
    })
}

/// One evaluated iterate (its Jacobian is kept apart: only the accepted iterate's is needed).
#[derive(Clone, Copy)]
struct Point<T, const N: usize> {
    q: SVector<T, N>,
    pose: IsometryMatrix3<T>,
    /// The weighted error.
    e: Vector6<T>,
    cost: T,
}

/// What one solve evaluates at every iterate: the chain, the prepared target and the weights.
struct Task<'a, T: RealField + Copy, const N: usize> {
    chain: &'a Chain<T, N>,
    goal: Goal<T>,
    w: Vector6<T>,
    /// Every weight is 1: the weighting can be skipped.
    unit: bool,
}

impl<T: RealField + Copy, const N: usize> Task<'_, T, N> {
    /// The iterate at `q` and its weighted Jacobian.
    #[inline(always)]
    fn at(&self, q: SVector<T, N>) -> (Point<T, N>, SMatrix<T, 6, N>) {
        let (pose, mut jacobian) = self.chain.fk_and_jacobian(&q);
        let mut e = self.goal.error(&pose);
        if !self.unit {
            e.component_mul_assign(&self.w);
            for r in 0..6 {
                let mut row = jacobian.row_mut(r);
                row *= self.w[r];
            }
        }
        let cost = e.norm_squared() * c(0.5);
        (Point { q, pose, e, cost }, jacobian)
    }
}

impl<T: RealField + Copy, const N: usize> Point<T, N> {
    fn errors(&self) -> (T, T) {
        (self.e.fixed_rows::<3>(0).norm(), self.e.fixed_rows::<3>(3).norm())
    }

    /// Whether both error norms are within the tolerances (compared squared: no square roots).
    #[inline(always)]
    fn within(&self, tol_p2: T, tol_r2: T) -> bool {
        self.e.fixed_rows::<3>(0).norm_squared() <= tol_p2 && self.e.fixed_rows::<3>(3).norm_squared() <= tol_r2
    }

    fn solution(&self, iterations: usize) -> Solution<T, N> {
        let (position_error, orientation_error) = self.errors();
        Solution {
            q: self.q,
            pose: self.pose,
            position_error,
            orientation_error,
            iterations,
            total_iterations: iterations,
            restarts: 0,
        }
    }
}

/// Runs one attempt of `rule` from `seed` (validated here too), reporting iterations to `observer` as
/// attempt 0 ([`Restarts`](crate::Restarts) renumbers them).
pub(crate) fn solve<T: RealField + Copy, const N: usize, R: StepRule>(
    rule: &R,
    settings: &Settings,
    chain: &Chain<T, N>,
    target: &Target<T>,
    seed: &SVector<T, N>,
    observer: &mut dyn Observer<T, N>,
) -> Result<Solution<T, N>, IkError<T, N>> {
    validate(settings, chain, target, seed)?;
    let w = target.weights();
    let task = Task { chain, goal: Goal::new(target), w, unit: w.iter().all(|x| *x == T::one()) };
    let rows = if w.fixed_rows::<3>(3).iter().all(|x| *x == T::zero()) { Rows::Position } else { Rows::All };
    let (tol_p, tol_r) = (c::<T>(settings.position_tolerance), c::<T>(settings.orientation_tolerance));
    let (tol_p2, tol_r2) = (tol_p * tol_p, tol_r * tol_r);
    let clamp = settings.limits == LimitPolicy::Clamp;
    let q0 = if clamp { project(chain, seed) } else { *seed };
    let preferred = settings.null_space.map(|ns| {
        let q = match ns.preferred {
            Preferred::RangeCentres => chain.limit_centres(),
            Preferred::Seed => q0,
        };
        (q, c::<T>(ns.gain), c::<T>(ns.tolerance))
    });
    let max_step = settings.max_step.map(c::<T>);
    // Stall detection compares costs (|e|^2 / 2), so the ratio of norms is squared.
    let stall = settings.stall.map(|st| (st.window, c::<T>(st.ratio * st.ratio)));

    let observing = observer.enabled();
    let mut state = rule.initial_state::<T>();
    let (mut base, mut base_j) = task.at(q0);
    let mut last = base;
    let mut best = base;
    let mut checkpoint = base.cost;
    let mut accepted = true;
    let mut steps = 0;
    // The fraction of the null-space step taken: halved when a step it dominates is refused.
    let mut null_scale = T::one();
    loop {
        let mut jw = base_j;
        // The secondary task's step, (I - J^+ J) gain (q_preferred - q), shortened while the task
        // refuses it.
        let null_step = preferred
            .map(|(preferred, gain, _)| null_projector(&jw, c(1e-9)) * ((preferred - base.q) * (gain * null_scale)));
        let task_done = base.within(tol_p2, tol_r2);
        // With a secondary task, a converged attempt goes on until that task settles too.
        let settled = match (null_step, preferred) {
            (Some(step), Some((_, _, tol))) => step.norm() <= tol,
            _ => true,
        };
        // An attempt whose best error has not fallen enough over the last window is abandoned.
        let mut stalled = false;
        if let Some((window, ratio2)) = stall
            && steps > 0
            && steps % window == 0
            && !task_done
        {
            stalled = best.cost > checkpoint * ratio2;
            checkpoint = best.cost;
        }
        let mut report = |step: Option<SVector<T, N>>, damping: T| {
            if !observing {
                return;
            }
            let (position_error, orientation_error) = last.errors();
            observer.iteration(&Iteration {
                attempt: 0,
                index: steps,
                q: last.q,
                pose: last.pose,
                position_error,
                orientation_error,
                step,
                damping,
                accepted,
            });
        };
        if task_done && (settled || steps >= settings.max_iterations) {
            report(None, state.damping);
            return Ok(base.solution(steps));
        }
        if steps >= settings.max_iterations || stalled {
            report(None, state.damping);
            return if best.within(tol_p2, tol_r2) {
                Ok(best.solution(steps))
            } else {
                Err(IkError::NotConverged { best: best.solution(steps) })
            };
        }

        let mut dq = rule.step(&jw, &base.e, base.cost, rows, &mut state);
        if clamp {
            // Active set: a joint resting on a limit that the step pushes further out is held there,
            // and the step is solved again for the other joints (a clamped step is not a descent
            // direction in general; this one is).
            let mut held = false;
            for i in 0..N {
                let pushed_out = match chain.joints()[i].limits() {
                    Limits::Bounded { lower, upper } => {
                        (base.q[i] <= lower && dq[i] < T::zero()) || (base.q[i] >= upper && dq[i] > T::zero())
                    }
                    Limits::Continuous => false,
                };
                if pushed_out {
                    jw.column_mut(i).fill(T::zero());
                    held = true;
                }
            }
            if held {
                dq = rule.step(&jw, &base.e, base.cost, rows, &mut state);
            }
        }
        if let Some(step) = null_step {
            dq += step;
        }
        if let Some(m) = max_step {
            let n = dq.norm();
            if n > m {
                dq *= m / n;
            }
        }
        let mut q = base.q + dq;
        if clamp {
            q = project(chain, &q);
        }
        if !q.iter().all(|x| x.is_finite()) {
            report(None, state.damping);
            return Err(IkError::NotConverged { best: best.solution(steps) });
        }
        report(Some(q - base.q), state.damping);
        steps += 1;

        let (candidate, candidate_j) = task.at(q);
        // A step is kept if it lowers the cost, or, with a secondary task, if it keeps the task within
        // NULL_SPACE_SLACK times its tolerances (the next step corrects it). A NaN cost never compares
        // less, so it is refused too.
        let slack: T = c(NULL_SPACE_SLACK);
        let near = null_step.is_some() && candidate.within(tol_p2 * slack * slack, tol_r2 * slack * slack);
        accepted = !rule.rejects_worse() || candidate.cost < base.cost || near;
        if accepted {
            rule.accepted(&mut state);
            base = candidate;
            base_j = candidate_j;
            null_scale = (null_scale * c(2.0)).min(T::one());
        } else {
            // Shorten the secondary task's step, and damp the task's unless it had converged.
            if null_step.is_some() {
                null_scale *= c(0.5);
            }
            if !(null_step.is_some() && task_done) {
                rule.rejected(&mut state);
            }
        }
        if candidate.cost < best.cost {
            best = candidate;
        }
        last = candidate;
    }
}
