//! The one loop every solver runs: validation, termination, weights, limits, the null-space term, the
//! trace and the statistics. A solver supplies only its [`StepRule`].

use kin_core::{Chain, JointKind, Limits};
use nalgebra::{IsometryMatrix3, RealField, SMatrix, SVector, Vector6};

use crate::linalg::null_projector;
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
    fn step<T: RealField + Copy, const N: usize>(
        &self,
        j: &SMatrix<T, 6, N>,
        e: &Vector6<T>,
        cost: T,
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

/// One evaluated iterate.
#[derive(Clone, Copy)]
struct Point<T, const N: usize> {
    q: SVector<T, N>,
    pose: IsometryMatrix3<T>,
    jacobian: SMatrix<T, 6, N>,
    /// The weighted error.
    e: Vector6<T>,
    cost: T,
}

impl<T: RealField + Copy, const N: usize> Point<T, N> {
    fn at(chain: &Chain<T, N>, target: &Target<T>, w: &Vector6<T>, q: SVector<T, N>) -> Self {
        let (pose, jacobian) = chain.fk_and_jacobian(&q);
        let e = target.error(&pose).component_mul(w);
        let cost = e.norm_squared() * c(0.5);
        Point { q, pose, jacobian, e, cost }
    }

    fn errors(&self) -> (T, T) {
        (self.e.fixed_rows::<3>(0).norm(), self.e.fixed_rows::<3>(3).norm())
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

/// Runs one attempt of `rule` from `seed` (validated here too), reporting iterations to `observer`
/// with the given attempt number.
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
    let (tol_p, tol_r) = (c::<T>(settings.position_tolerance), c::<T>(settings.orientation_tolerance));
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

    let mut state = rule.initial_state::<T>();
    let mut base = Point::at(chain, target, &w, q0);
    let mut last = base;
    let mut best = base;
    let mut accepted = true;
    let mut steps = 0;
    // The fraction of the null-space step taken: halved when a step it dominates is refused.
    let mut null_scale = T::one();
    loop {
        let mut jw = base.jacobian;
        for r in 0..6 {
            let mut row = jw.row_mut(r);
            row *= w[r];
        }
        // The secondary task's step, (I - J^+ J) gain (q_preferred - q), shortened while the task
        // refuses it.
        let null_step = preferred
            .map(|(preferred, gain, _)| null_projector(&jw, c(1e-9)) * ((preferred - base.q) * (gain * null_scale)));
        let (ep, er) = base.errors();
        let task_done = ep <= tol_p && er <= tol_r;
        // With a secondary task, a converged attempt goes on until that task settles too.
        let settled = match (null_step, preferred) {
            (Some(step), Some((_, _, tol))) => step.norm() <= tol,
            _ => true,
        };
        let mut report = |step: Option<SVector<T, N>>, damping: T| {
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
        if steps >= settings.max_iterations {
            report(None, state.damping);
            let (bp, br) = best.errors();
            return if bp <= tol_p && br <= tol_r {
                Ok(best.solution(steps))
            } else {
                Err(IkError::NotConverged { best: best.solution(steps) })
            };
        }

        let mut dq = rule.step(&jw, &base.e, base.cost, &mut state);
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
                dq = rule.step(&jw, &base.e, base.cost, &mut state);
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

        let candidate = Point::at(chain, target, &w, q);
        // A step is kept if it lowers the cost, or, with a secondary task, if it keeps the task within
        // NULL_SPACE_SLACK times its tolerances (the next step corrects it). A NaN cost never compares less, so it
        // is refused too.
        let (cp, cr) = candidate.errors();
        let slack: T = c(NULL_SPACE_SLACK);
        let near = null_step.is_some() && cp <= tol_p * slack && cr <= tol_r * slack;
        accepted = !rule.rejects_worse() || candidate.cost < base.cost || near;
        if accepted {
            rule.accepted(&mut state);
            base = candidate;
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
