//! Straight-line Cartesian motion by warm-started IK, the way the lab report moves the excavator.

use kin_core::Chain;
use nalgebra::{Isometry3, IsometryMatrix3, Point3, RealField, SVector, UnitQuaternion};

use crate::driver::{c, to_f64, unwrap_near};
use crate::{IkError, IkSolver, Iteration, Target};

/// How a straight line is cut into equal segments.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Segments {
    /// This many equal segments (at least 1; 0 counts as 1; at most [`Segments::MAX`], more is refused
    /// with [`IkError::InvalidSettings`]).
    Count(usize),
    /// As few equal segments as keep each one at most `length` metres long and (for pose targets) at
    /// most `angle` radians of rotation.
    MaxLength {
        /// The longest segment, metres; finite and positive.
        length: f64,
        /// The largest rotation of a segment, radians; finite and positive.
        angle: f64,
    },
}

impl Segments {
    /// The most segments a line is cut into: [`Segments::Count`] above it is refused, and
    /// [`Segments::MaxLength`] is capped at it, so that no request can ask for unbounded work or memory.
    pub const MAX: usize = 1_000_000;
}

/// One solved waypoint of a [`CartesianPath`].
#[derive(Debug, Clone)]
#[non_exhaustive]
pub struct Waypoint<T: nalgebra::Scalar, const N: usize> {
    /// The waypoint's target: a point on the line (a pose on it, for pose targets).
    pub target: Target<T>,
    /// The joint solution, with continuous revolute joints unwrapped to within pi of the previous
    /// waypoint's (see [`CartesianPath::joint_path`]).
    pub q: SVector<T, N>,
    /// The tool pose reached.
    pub pose: IsometryMatrix3<T>,
    /// Steps the solver spent (over all its attempts).
    pub iterations: usize,
    /// The tool position of every iterate, in order: the previous waypoint's solution first, this
    /// waypoint's solution last. This is what the report plots.
    pub iterates: Vec<Point3<T>>,
}

/// A straight-line motion: the waypoints from the start to the goal, and how far the tool strayed.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub struct CartesianPath<T: nalgebra::Scalar, const N: usize> {
    /// The configuration the motion starts from.
    pub start: SVector<T, N>,
    /// The tool pose at `start`.
    pub start_pose: IsometryMatrix3<T>,
    /// The solved waypoints, in order; the last one's target is the goal.
    pub waypoints: Vec<Waypoint<T, N>>,
    /// The largest distance of any iterate's tool position from the straight segment between the
    /// start position and the goal position, metres.
    pub max_deviation: T,
}

impl<T: RealField + Copy, const N: usize> CartesianPath<T, N> {
    /// The tool position of every iterate along the path, starting with the start pose.
    pub fn iterates(&self) -> impl Iterator<Item = &Point3<T>> {
        self.waypoints.iter().flat_map(|w| w.iterates.iter())
    }

    /// The joint solutions of the waypoints, in order. Continuous revolute joints are unwrapped: each
    /// waypoint's value is within pi of the previous one's (the start's, for the first), so the path
    /// is continuous even where the solver's answer wrapped past pi.
    pub fn joint_path(&self) -> impl Iterator<Item = &SVector<T, N>> {
        self.waypoints.iter().map(|w| &w.q)
    }
}

/// A waypoint that could not be solved: which one, why, and the path solved before it.
#[derive(Debug, Clone, thiserror::Error)]
#[error("waypoint {index} of the straight line could not be solved: {error}")]
pub struct PathError<T: RealField + Copy, const N: usize> {
    /// Zero-based index of the waypoint that failed (0 is the first after the start).
    pub index: usize,
    /// The solver's error for it.
    pub error: IkError<T, N>,
    /// The waypoints solved before it, with their deviation.
    pub path: CartesianPath<T, N>,
}

/// The distance from `p` to the segment from `a` to `b`.
fn distance_to_segment<T: RealField + Copy>(p: &Point3<T>, a: &Point3<T>, b: &Point3<T>) -> T {
    let ab = b - a;
    let l2 = ab.norm_squared();
    let s = if l2 > T::zero() { ((p - a).dot(&ab) / l2).clamp(T::zero(), T::one()) } else { T::zero() };
    (p - (a + ab * s)).norm()
}

/// The target a fraction `s` of the way from the start pose to `goal`, of the goal's kind.
fn between<T: RealField + Copy>(start: &Isometry3<T>, goal: &Target<T>, s: T) -> Target<T> {
    let p0 = Point3::from(start.translation.vector);
    let lerp = |p: &Point3<T>| p0 + (p - p0) * s;
    match goal {
        Target::Position(p) => Target::Position(lerp(p)),
        Target::PositionZeroRotation(p) => Target::PositionZeroRotation(lerp(p)),
        Target::Pose(g) => Target::Pose(start.lerp_slerp(g, s)),
        Target::WeightedPose { pose, weights } => {
            Target::WeightedPose { pose: start.lerp_slerp(pose, s), weights: *weights }
        }
    }
}

/// Moves the tool along a straight line from its pose at `start` to `goal`, solving each waypoint with
/// `solver` warm-started from the previous waypoint's solution (the lab report's method).
///
/// The line is cut into equal segments; a point goal (`Position`, `PositionZeroRotation`) interpolates
/// positions, a pose goal also interpolates orientation by slerp. The result holds every waypoint's
/// target, solution, reached pose, iterations and iterate positions, and the path's largest deviation
/// from the ideal line. One `Segments::Count(1)` is a direct solve, whose iterates show how far plain IK
/// strays from the line. Beyond the result itself, nothing is allocated per waypoint.
///
/// # Errors
/// A [`PathError`] naming the first waypoint that could not be solved, carrying the solver's error
/// and the path solved so far. An invalid `Segments::MaxLength` (non-finite or non-positive), a
/// `Segments::Count` above [`Segments::MAX`], or a
/// non-finite goal or start fails at waypoint 0 with the corresponding [`IkError`].
///
/// ```
/// use kin_ik::{PseudoInverse, Segments, Target, straight_line};
/// use nalgebra::{Point3, Vector4};
///
/// let arm = kin_robots::excavator::<f64>();
/// let start = Vector4::new(0.0, -0.8, 0.8, 0.0);
/// let goal = Target::Position(Point3::new(-3.0, 0.0, 4.0));
/// let path = straight_line(&PseudoInverse::default(), &arm, &start, &goal, Segments::Count(20))?;
/// assert_eq!(path.waypoints.len(), 20);
/// let end = path.waypoints.last().unwrap().pose.translation.vector;
/// assert!((end - goal.position().coords).norm() < 1e-6);
/// assert!(path.max_deviation < 0.05);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn straight_line<T: RealField + Copy, const N: usize>(
    solver: &dyn IkSolver<T, N>,
    chain: &Chain<T, N>,
    start: &SVector<T, N>,
    goal: &Target<T>,
    segments: Segments,
) -> Result<CartesianPath<T, N>, PathError<T, N>> {
    let start_pose = chain.fk_matrix(start);
    let start_iso =
        Isometry3::from_parts(start_pose.translation, UnitQuaternion::from_rotation_matrix(&start_pose.rotation));
    let mut path = CartesianPath { start: *start, start_pose, waypoints: Vec::new(), max_deviation: T::zero() };
    let fail = |path, error| Err(PathError { index: 0, error, path });
    if !goal.is_finite() {
        return fail(path, IkError::NonFiniteTarget);
    }
    if let Some(joint) = start.iter().position(|x| !x.is_finite()) {
        return fail(path, IkError::NonFiniteSeed { joint });
    }
    let count = match segments {
        Segments::Count(n) if n > Segments::MAX => {
            return fail(path, IkError::InvalidSettings("Segments::Count must be at most Segments::MAX (1e6)"));
        }
        Segments::Count(n) => n.max(1),
        Segments::MaxLength { length, angle } => {
            if !(length.is_finite() && length > 0.0 && angle.is_finite() && angle > 0.0) {
                return fail(path, IkError::InvalidSettings("Segments::MaxLength needs finite, positive limits"));
            }
            let distance = to_f64((goal.position() - Point3::from(start_iso.translation.vector)).norm());
            let turn = match goal {
                Target::Pose(g) | Target::WeightedPose { pose: g, .. } => {
                    to_f64(start_iso.rotation.angle_to(&g.rotation))
                }
                Target::Position(_) | Target::PositionZeroRotation(_) => 0.0,
            };
            // At most Segments::MAX, so that a tiny limit cannot ask for unbounded work.
            ((distance / length).ceil().max((turn / angle).ceil()).clamp(1.0, Segments::MAX as f64)) as usize
        }
    };
    let (a, b) = (Point3::from(start_iso.translation.vector), goal.position());
    path.waypoints.reserve_exact(count);
    let mut q = *start;
    for k in 1..=count {
        let target = if k == count { *goal } else { between(&start_iso, goal, c::<T>(k as f64 / count as f64)) };
        let mut iterates = Vec::new();
        let mut record = |it: &Iteration<T, N>| iterates.push(Point3::from(it.pose.translation.vector));
        match solver.solve_observed(chain, &target, &q, &mut record) {
            Ok(sol) => {
                for p in &iterates {
                    path.max_deviation = path.max_deviation.max(distance_to_segment(p, &a, &b));
                }
                q = unwrap_near(chain, &q, &sol.q);
                path.waypoints.push(Waypoint { target, q, pose: sol.pose, iterations: sol.total_iterations, iterates });
            }
            Err(error) => return Err(PathError { index: k - 1, error, path }),
        }
    }
    Ok(path)
}
