//! Random restarts around any solver.

use std::time::{Duration, Instant};

use kin_core::{Chain, SplitMix64};
use nalgebra::{RealField, SVector};

use crate::{IkError, IkSolver, Iteration, Observer, Settings, Solution, Target};

/// A solver that retries `inner` from other configurations when an attempt does not converge.
///
/// The first attempt starts from the caller's seed. With `centres_first` (the default) the first
/// restart starts from the middle of the joint ranges ([`Chain::limit_centres`]), unless the seed is
/// already there: far from the limits, where a clamped step cannot get stuck, an attempt converges
/// more often (on the shared Panda workload, 64 % of targets from the centres against 30 % from random
/// seeds, and 19 % fewer iterations in all with 100 restarts). Every further restart starts from a
/// configuration drawn by [`Chain::random_configuration`] (uniform within the joint limits, continuous
/// revolute joints in `[-pi, pi)`, unbounded slides in `[-1, 1)` m) with a [`SplitMix64`] generator
/// seeded with `seed`, so the same inputs always give the same answer. Attempts are ranked by their [`Solution::cost`]. Work is bounded by `(1 + restarts) * inner.settings().max_iterations` iterations; an
/// optional `time_budget` also stops restarting once it has passed (checked between attempts, so it
/// makes results depend on the machine's speed; leave it `None` for reproducible answers).
///
/// Wrap [`DampedLeastSquares::for_restarts`](crate::DampedLeastSquares::for_restarts) (stall detection on)
/// rather than the default solver, which spends its whole budget on each hopeless attempt.
///
/// Errors other than [`IkError::NotConverged`] (bad input, unreachable targets) are returned at once.
/// If no attempt converges, `NotConverged` carries the best configuration over all attempts.
///
/// ```
/// use kin_ik::{DampedLeastSquares, IkSolver, Restarts, Target};
/// use nalgebra::SVector;
///
/// let panda = kin_robots::panda::<f64>();
/// let q = SVector::<f64, 7>::from_column_slice(&[0.3, -0.4, 0.2, -2.0, 0.1, 1.8, 0.5]);
/// let goal = panda.fk(&q);
/// let solver = Restarts::new(DampedLeastSquares::for_restarts()).with_restarts(50);
/// let sol = solver.solve(&panda, &Target::Pose(goal), &panda.limit_centres())?;
/// assert!(sol.position_error <= 1e-6 && panda.within_limits(&sol.q));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Restarts<S> {
    /// The solver each attempt runs.
    pub inner: S,
    /// Attempts after the first (default 20).
    pub restarts: usize,
    /// The random generator's seed (default 0).
    pub seed: u64,
    /// Whether the first restart starts from the joint ranges' centres (default `true`); `false`
    /// draws every restart at random.
    pub centres_first: bool,
    /// Stop restarting after this much wall time (default `None`: iteration budgets only).
    pub time_budget: Option<Duration>,
}

impl<S> Restarts<S> {
    /// `inner` with 20 restarts, the first from the limit centres, seed 0 and no time budget.
    pub fn new(inner: S) -> Self {
        Restarts { inner, restarts: 20, seed: 0, centres_first: true, time_budget: None }
    }

    /// The same wrapper with `restarts` attempts after the first.
    pub fn with_restarts(self, restarts: usize) -> Self {
        Restarts { restarts, ..self }
    }

    /// The same wrapper with another generator seed.
    pub fn with_seed(self, seed: u64) -> Self {
        Restarts { seed, ..self }
    }

    /// The same wrapper with every restart drawn at random (`centres_first` off) or not.
    pub fn with_centres_first(self, centres_first: bool) -> Self {
        Restarts { centres_first, ..self }
    }

    /// The same wrapper with a wall-time budget.
    pub fn with_time_budget(self, budget: Duration) -> Self {
        Restarts { time_budget: Some(budget), ..self }
    }
}

/// Tags every iteration with the attempt it belongs to.
struct Attempt<'a, T, const N: usize> {
    observer: &'a mut dyn Observer<T, N>,
    attempt: usize,
}

impl<T: Copy, const N: usize> Observer<T, N> for Attempt<'_, T, N> {
    fn iteration(&mut self, iteration: &Iteration<T, N>) {
        let mut it = *iteration;
        it.attempt = self.attempt;
        self.observer.iteration(&it);
    }

    fn enabled(&self) -> bool {
        self.observer.enabled()
    }
}

impl<T: RealField + Copy, const N: usize, S: IkSolver<T, N>> IkSolver<T, N> for Restarts<S> {
    fn solve_observed(
        &self,
        chain: &Chain<T, N>,
        target: &Target<T>,
        seed: &SVector<T, N>,
        observer: &mut dyn Observer<T, N>,
    ) -> Result<Solution<T, N>, IkError<T, N>> {
        let started = self.time_budget.map(|budget| (Instant::now(), budget));
        let mut rng = SplitMix64::new(self.seed);
        let mut best: Option<Solution<T, N>> = None;
        let mut total = 0;
        let mut attempts = 0;
        let centres = chain.limit_centres();
        let centres_first = self.centres_first && centres != *seed;
        for attempt in 0..=self.restarts {
            let start = match attempt {
                0 => *seed,
                1 if centres_first => centres,
                _ => chain.random_configuration(&mut rng),
            };
            attempts = attempt;
            let mut tagged = Attempt { observer: &mut *observer, attempt };
            match self.inner.solve_observed(chain, target, &start, &mut tagged) {
                Ok(mut sol) => {
                    sol.total_iterations += total;
                    sol.restarts += attempt;
                    return Ok(sol);
                }
                Err(IkError::NotConverged { best: b }) => {
                    total += b.total_iterations;
                    if best.as_ref().is_none_or(|old| b.cost < old.cost) {
                        best = Some(b);
                    }
                }
                Err(other) => return Err(other),
            }
            if started.is_some_and(|(t0, budget)| t0.elapsed() >= budget) {
                break;
            }
        }
        match best {
            Some(mut b) => {
                b.total_iterations = total;
                b.restarts = attempts;
                Err(IkError::NotConverged { best: b })
            }
            // Unreachable: the loop runs at least once and every exit without a best returns.
            None => Err(IkError::InvalidSettings("no attempt was made")),
        }
    }

    fn settings(&self) -> &Settings {
        self.inner.settings()
    }
}
