//! Collision-free inverse kinematics: a wrapper that makes any solver's answers collision-free, and a
//! filter for the closed forms' lists of solutions.

use kin_core::{Chain, SplitMix64};
use kin_ik::{IkError, IkSolver, Observer, Settings, Solution, Target};
use nalgebra::{RealField, SVector};

use crate::CollisionChecker;

/// A solver whose answers are collision-free: it runs `inner` and, when the answer collides (with the
/// robot itself or with the checker's scene) or does not converge, tries again from a fresh seed, as
/// [`kin_ik::Restarts`] does.
///
/// The first attempt starts from the caller's seed, the second from the joint ranges' centres
/// ([`Chain::limit_centres`], unless the seed is there already), and every further one from
/// [`Chain::random_configuration`] with a [`SplitMix64`] seeded by `seed`: the same inputs always give
/// the same answer. At most `1 + restarts` attempts are made. Collision is judged by `checker` (on
/// its own chain, which should be the one passed to `solve`). The answer's `restarts` counts the
/// attempts before it, and its `total_iterations` all iterations.
///
/// # Errors
/// Invalid input from `inner` at once. If no attempt gives a collision-free answer:
/// [`IkError::InCollision`] with the first converged (colliding) answer if any attempt converged,
/// else [`IkError::NotConverged`] with the best attempt.
///
/// ```
/// use kin_collision::{Body, BodyFrame, CollisionChecker, CollisionFree, Scene, Sphere, SphereModel};
/// use kin_core::{Chain, Joint};
/// use kin_ik::{DampedLeastSquares, IkSolver, Target};
/// use nalgebra::{Point3, Vector2, Vector3};
///
/// // A planar arm with a ball at its elbow, and a wall that the elbow-up answer runs into.
/// let arm: Chain<f64, 2> = Chain::new([Joint::revolute(0.0, 0.0, 0.0, 0.0), Joint::revolute(1.0, 0.0, 0.0, 0.0)])?
///     .with_tool(nalgebra::Translation3::new(1.0, 0.0, 0.0).into());
/// let elbow = Body { name: "upper".into(), frame: BodyFrame::Link(1), spheres: vec![Sphere { center: Point3::origin(), radius: 0.05 }] };
/// let model = SphereModel::from_parts(vec![elbow], vec![], vec![], 0.0);
/// let mut scene = Scene::new();
/// scene.add_plane(Vector3::new(0.0, -1.0, 0.0), -0.3)?; // everything at y >= 0.3
/// let checker = CollisionChecker::new(&arm, &model, Some(&scene))?;
/// let solver = CollisionFree::new(DampedLeastSquares::for_restarts(), checker);
/// let target = Target::Position(Point3::new(1.5, 0.0, 0.0));
/// let sol = solver.solve(&arm, &target, &Vector2::new(0.7, -1.4))?; // a seed near elbow-up
/// assert!(!solver.checker().collides(&sol.q)?);
/// assert!(sol.q[0] < 0.0); // elbow down
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone)]
pub struct CollisionFree<'a, S, T, const N: usize> {
    /// The solver each attempt runs.
    pub inner: S,
    checker: CollisionChecker<'a, T, N>,
    /// Attempts after the first (default 20).
    pub restarts: usize,
    /// The random generator's seed (default 0).
    pub seed: u64,
}

impl<'a, S, T: RealField + Copy, const N: usize> CollisionFree<'a, S, T, N> {
    /// `inner` judged by `checker`, with 20 restarts and seed 0.
    pub fn new(inner: S, checker: CollisionChecker<'a, T, N>) -> Self {
        CollisionFree { inner, checker, restarts: 20, seed: 0 }
    }

    /// The same wrapper with `restarts` attempts after the first.
    pub fn with_restarts(self, restarts: usize) -> Self {
        CollisionFree { restarts, ..self }
    }

    /// The same wrapper with another generator seed.
    pub fn with_seed(self, seed: u64) -> Self {
        CollisionFree { seed, ..self }
    }

    /// The checker that judges the answers.
    pub fn checker(&self) -> &CollisionChecker<'a, T, N> {
        &self.checker
    }
}

impl<S: IkSolver<T, N>, T: RealField + Copy, const N: usize> IkSolver<T, N> for CollisionFree<'_, S, T, N> {
    fn solve_observed(
        &self,
        chain: &Chain<T, N>,
        target: &Target<T>,
        seed: &SVector<T, N>,
        observer: &mut dyn Observer<T, N>,
    ) -> Result<Solution<T, N>, IkError<T, N>> {
        let mut rng = SplitMix64::new(self.seed);
        let centres = chain.limit_centres();
        let centres_first = centres != *seed;
        let mut total = 0;
        let mut colliding: Option<Solution<T, N>> = None;
        let mut best: Option<Solution<T, N>> = None;
        for attempt in 0..=self.restarts {
            let start = match attempt {
                0 => *seed,
                1 if centres_first => centres,
                _ => chain.random_configuration(&mut rng),
            };
            match self.inner.solve_observed(chain, target, &start, observer) {
                Ok(mut sol) => {
                    total += sol.total_iterations;
                    // An answer is finite, so the check cannot fail; a failure counts as a collision.
                    if self.checker.collides(&sol.q) == Ok(false) {
                        sol.total_iterations = total;
                        sol.restarts = attempt;
                        return Ok(sol);
                    }
                    colliding.get_or_insert(sol);
                }
                Err(IkError::NotConverged { best: b }) => {
                    total += b.total_iterations;
                    if best.as_ref().is_none_or(|old| b.cost < old.cost) {
                        best = Some(b);
                    }
                }
                Err(other) => return Err(other),
            }
        }
        let attempts = self.restarts + 1;
        match (colliding, best) {
            (Some(mut c), _) => {
                c.total_iterations = total;
                c.restarts = self.restarts;
                Err(IkError::InCollision { best: c, attempts })
            }
            (None, Some(mut b)) => {
                b.total_iterations = total;
                b.restarts = self.restarts;
                Err(IkError::NotConverged { best: b })
            }
            // Unreachable: every attempt either returns or records an answer.
            (None, None) => Err(IkError::InvalidSettings("no attempt was made")),
        }
    }

    fn settings(&self) -> &Settings {
        self.inner.settings()
    }
}

impl<T: RealField + Copy, const N: usize> CollisionChecker<'_, T, N> {
    /// The collision-free configurations among `candidates` (for instance a closed form's
    /// `solve_all`), nearest to `seed` first (Euclidean distance in joint space); among candidates
    /// equally near the seed (within `tie`, radians), the one with more clearance first. Candidates
    /// with a non-finite value are dropped.
    ///
    /// ```
    /// use kin_collision::{Body, BodyFrame, CollisionChecker, Sphere, SphereModel};
    /// use nalgebra::{Point3, Vector2};
    ///
    /// let arm: kin_core::Chain<f64, 2> = kin_core::Chain::new([
    ///     kin_core::Joint::revolute(0.0, 0.0, 0.0, 0.0),
    ///     kin_core::Joint::revolute(1.0, 0.0, 0.0, 0.0),
    /// ])?;
    /// let ball = |frame, x: f64| Body { name: format!("{frame:?}"), frame, spheres: vec![Sphere { center: Point3::new(x, 0.0, 0.0), radius: 0.1 }] };
    /// let model = SphereModel::from_parts(vec![ball(BodyFrame::Base, -0.5), ball(BodyFrame::Link(1), 0.8)], vec![(0, 1)], vec![], 0.0);
    /// let checker = CollisionChecker::new(&arm, &model, None)?;
    /// let q2 = (-0.86875f64).acos(); // folds the fore ball onto the base ball
    /// let folded = Vector2::new(std::f64::consts::PI - (0.8 * q2.sin()).atan2(1.0 + 0.8 * q2.cos()), q2);
    /// let free = checker.collision_free(&[folded, Vector2::new(0.0, 0.0), Vector2::new(0.5, 0.0)], &Vector2::new(0.4, 0.0), 1e-9);
    /// assert_eq!(free, vec![Vector2::new(0.5, 0.0), Vector2::new(0.0, 0.0)]);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn collision_free(&self, candidates: &[SVector<T, N>], seed: &SVector<T, N>, tie: f64) -> Vec<SVector<T, N>> {
        let mut kept: Vec<(f64, f64, SVector<T, N>)> = candidates
            .iter()
            .filter(|q| self.collides(q) == Ok(false))
            .map(|q| {
                let clearance = self.clearance(q).map_or(f64::INFINITY, |c| c.distance.to_subset_unchecked());
                ((q - seed).norm().to_subset_unchecked(), clearance, *q)
            })
            .collect();
        kept.sort_by(|a, b| a.0.total_cmp(&b.0));
        // Within runs of equally near candidates, more clearance first.
        let mut i = 0;
        while i < kept.len() {
            let mut j = i + 1;
            while j < kept.len() && kept[j].0 - kept[i].0 <= tie {
                j += 1;
            }
            kept[i..j].sort_by(|a, b| b.1.total_cmp(&a.1));
            i = j;
        }
        kept.into_iter().map(|(_, _, q)| q).collect()
    }
}
