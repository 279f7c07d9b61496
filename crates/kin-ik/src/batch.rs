//! Solving many targets with one solver: serially, or on rayon's thread pool (feature `rayon`).

use kin_core::Chain;
use nalgebra::{RealField, SVector};

use crate::{IkError, IkSolver, Solution, Target};

/// The seed for target `i`, or `None` when `seeds` has neither one seed per target nor exactly one.
fn seed_for<T, const N: usize>(seeds: &[SVector<T, N>], count: usize, i: usize) -> Option<&SVector<T, N>> {
    match seeds.len() {
        1 => seeds.first(),
        n if n == count => seeds.get(i),
        _ => None,
    }
}

const SEEDS_MISMATCH: &str = "solve_batch: give one seed per target, or a single seed for all";

fn solve_one<T: RealField + Copy, const N: usize, S: IkSolver<T, N> + ?Sized>(
    solver: &S,
    chain: &Chain<T, N>,
    targets: &[Target<T>],
    seeds: &[SVector<T, N>],
    i: usize,
) -> Result<Solution<T, N>, IkError<T, N>> {
    match (targets.get(i), seed_for(seeds, targets.len(), i)) {
        (Some(target), Some(seed)) => solver.solve(chain, target, seed),
        _ => Err(IkError::InvalidSettings(SEEDS_MISMATCH)),
    }
}

/// Solves every target in order, target `i` from `seeds[i]` (or from `seeds[0]` for all when a single
/// seed is given); result `i` belongs to target `i`.
///
/// The answers are the ones [`IkSolver::solve`] gives one by one, so they do not depend on the batch.
/// If `seeds` has another length (neither one per target nor exactly one), every result is
/// [`IkError::InvalidSettings`].
///
/// ```
/// use kin_ik::batch::solve_batch;
/// use kin_ik::{DampedLeastSquares, Restarts, Target};
///
/// let panda = kin_robots::panda::<f64>();
/// let seed = panda.limit_centres();
/// let targets: Vec<_> = [0.1, 0.2, 0.3].iter().map(|&x| Target::Pose(panda.fk(&seed.add_scalar(x)))).collect();
/// let results = solve_batch(&Restarts::new(DampedLeastSquares::default()), &panda, &targets, &[seed]);
/// assert!(results.iter().all(|r| r.is_ok()));
/// ```
pub fn solve_batch<T: RealField + Copy, const N: usize, S: IkSolver<T, N> + ?Sized>(
    solver: &S,
    chain: &Chain<T, N>,
    targets: &[Target<T>],
    seeds: &[SVector<T, N>],
) -> Vec<Result<Solution<T, N>, IkError<T, N>>> {
    (0..targets.len()).map(|i| solve_one(solver, chain, targets, seeds, i)).collect()
}

/// [`solve_batch`] on rayon's current thread pool: the same results in the same order (each target is
/// solved independently and deterministically), spread over the pool's threads.
///
/// Run it inside `rayon::ThreadPool::install` to choose the number of threads.
///
/// ```
/// use kin_ik::batch::{solve_batch, solve_batch_parallel};
/// use kin_ik::{DampedLeastSquares, Target};
///
/// let ur5 = kin_robots::ur5::<f64>();
/// let seed = ur5.limit_centres();
/// let targets: Vec<_> = (0..8).map(|k| Target::Pose(ur5.fk(&seed.add_scalar(0.05 * k as f64)))).collect();
/// let solver = DampedLeastSquares::default();
/// let serial = solve_batch(&solver, &ur5, &targets, &[seed]);
/// let parallel = solve_batch_parallel(&solver, &ur5, &targets, &[seed]);
/// assert!(serial.iter().zip(&parallel).all(|(a, b)| a.as_ref().ok() == b.as_ref().ok()));
/// ```
#[cfg(feature = "rayon")]
pub fn solve_batch_parallel<T: RealField + Copy, const N: usize, S: IkSolver<T, N> + ?Sized>(
    solver: &S,
    chain: &Chain<T, N>,
    targets: &[Target<T>],
    seeds: &[SVector<T, N>],
) -> Vec<Result<Solution<T, N>, IkError<T, N>>> {
    use rayon::prelude::*;
    (0..targets.len()).into_par_iter().map(|i| solve_one(solver, chain, targets, seeds, i)).collect()
}
