//! Cartesian path geometry: straight lines, sequences of poses and circular arcs, as one curve of a
//! parameter `s` in `[0, 1]`.

use nalgebra::{Isometry3, Point3, RealField, Translation3, Unit, UnitQuaternion, Vector3};

/// One piece of a [`CartesianPath`], from the pose where the previous piece ends.
#[derive(Debug, Clone, Copy)]
enum Segment<T: nalgebra::Scalar> {
    /// Linear in position, slerp in orientation: `p(u) = p0 + u (p1 - p0)`, `R(u) = R0 exp(u w)` with
    /// `w` the rotation vector of `R0^T R1` (at most pi long: the shorter way round).
    Line { p0: Vector3<T>, p1: Vector3<T>, r0: UnitQuaternion<T>, w: Vector3<T> },
    /// The start pose turned about the line through `centre` along `axis` by `u * angle`: position and
    /// orientation turn together, so the tool keeps its attitude relative to the arc.
    Arc { start: Isometry3<T>, centre: Vector3<T>, axis: Unit<Vector3<T>>, angle: T },
}

impl<T: RealField + Copy> Segment<T> {
    fn line(from: &Isometry3<T>, to: &Isometry3<T>) -> Self {
        let w = (from.rotation.inverse() * to.rotation).scaled_axis();
        Segment::Line { p0: from.translation.vector, p1: to.translation.vector, r0: from.rotation, w }
    }

    fn pose(&self, u: T) -> Isometry3<T> {
        match *self {
            Segment::Line { p0, p1, r0, w } => Isometry3::from_parts(
                Translation3::from(p0 + (p1 - p0) * u),
                r0 * UnitQuaternion::from_scaled_axis(w * u),
            ),
            Segment::Arc { start, centre, axis, angle } => {
                let turn = UnitQuaternion::from_axis_angle(&axis, angle * u);
                let p = centre + turn * (start.translation.vector - centre);
                Isometry3::from_parts(Translation3::from(p), turn * start.rotation)
            }
        }
    }

    /// How far the tool travels (metres) and turns (radians) along the piece.
    fn lengths(&self) -> (T, T) {
        match *self {
            Segment::Line { p0, p1, w, .. } => ((p1 - p0).norm(), w.norm()),
            Segment::Arc { start, centre, axis, angle } => {
                let r = start.translation.vector - centre;
                let radius = (r - axis.into_inner() * r.dot(&axis)).norm();
                (radius * angle.abs(), angle.abs())
            }
        }
    }
}

/// Why a [`CartesianPath`] could not be built.
///
/// # When this occurs / how to handle it
/// The caller's numbers do not describe a curve: fix the input. Nothing is built.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum InvalidPath {
    /// A pose, point, axis or angle holds a NaN or an infinite number.
    #[error("the path's {what} is not finite")]
    NonFinite {
        /// Which input: "start", "waypoint", "centre", "axis" or "angle".
        what: &'static str,
    },
    /// A sequence of waypoints is empty.
    #[error("a path through waypoints needs at least one waypoint after the start")]
    NoWaypoints,
    /// An arc's axis has zero length.
    #[error("an arc's axis must not be the zero vector")]
    ZeroAxis,
}

/// A Cartesian path for the tool: a curve of poses `pose(s)` for `s` from 0 (the start) to 1 (the
/// end), made of pieces joined end to end.
///
/// # Contents
/// - Building: [`CartesianPath::line`], [`CartesianPath::through`], [`CartesianPath::arc`]; their
///   position-only forms [`CartesianPath::position_line`], [`CartesianPath::position_through`], and
///   [`CartesianPath::position_only`].
/// - Reading: [`CartesianPath::pose`], [`CartesianPath::start`], [`CartesianPath::end`],
///   [`CartesianPath::pieces`], [`CartesianPath::lengths`], [`CartesianPath::is_position_only`].
///
/// # Conventions
/// Poses are the tool frame in the chain's base frame (what [`kin_core::Chain::fk`] returns), metres
/// and radians. Each piece takes an equal share of the parameter: with `k` pieces, piece `i` runs over
/// `s` in `[i / k, (i + 1) / k]`, and within it the parameter is proportional to the distance along a
/// line (and to the angle along its slerp) or to the angle turned along an arc. So for a single line
/// or arc, `s` is the fraction of the length travelled.
///
/// A *position-only* path constrains the tool's origin only (a 4-joint excavator cannot hold an
/// orientation too): its poses carry the start's orientation, which followers ignore.
///
/// ```
/// use kin_motion::CartesianPath;
/// use nalgebra::{Isometry3, Vector3};
///
/// let a = Isometry3::<f64>::translation(0.4, 0.0, 0.5);
/// let b = Isometry3::new(Vector3::new(0.4, 0.3, 0.5), Vector3::new(0.0, 0.0, 0.2));
/// let line = CartesianPath::line(&a, &b)?;
/// let mid = line.pose(0.5);
/// assert!((mid.translation.vector - Vector3::new(0.4, 0.15, 0.5)).norm() < 1e-12);
/// assert!((mid.rotation.angle() - 0.1).abs() < 1e-12);
/// let (travel, turn) = line.lengths();
/// assert!((travel - 0.3).abs() < 1e-12 && (turn - 0.2).abs() < 1e-12);
/// # Ok::<(), kin_motion::InvalidPath>(())
/// ```
#[derive(Debug, Clone)]
pub struct CartesianPath<T: nalgebra::Scalar> {
    pieces: Vec<Segment<T>>,
    position_only: bool,
}

fn finite_iso<T: RealField + Copy>(iso: &Isometry3<T>) -> bool {
    iso.translation.vector.iter().chain(iso.rotation.coords.iter()).all(|x| x.is_finite())
}

fn point_pose<T: RealField + Copy>(p: &Point3<T>) -> Isometry3<T> {
    Isometry3::from_parts(Translation3::from(p.coords), UnitQuaternion::identity())
}

impl<T: RealField + Copy> CartesianPath<T> {
    /// The straight line from `from` to `to`: linear in position, slerp in orientation (the shorter
    /// way round; for two orientations exactly half a turn apart, the axis nalgebra's
    /// `UnitQuaternion::scaled_axis` gives).
    ///
    /// # Errors
    /// [`InvalidPath::NonFinite`] if a pose holds a NaN or an infinite number.
    pub fn line(from: &Isometry3<T>, to: &Isometry3<T>) -> Result<Self, InvalidPath> {
        Self::through(from, core::slice::from_ref(to))
    }

    /// The lines from `start` through each of `waypoints` in turn (linear in position, slerp in
    /// orientation on each), each line an equal share of the parameter.
    ///
    /// # Errors
    /// [`InvalidPath::NoWaypoints`] if `waypoints` is empty; [`InvalidPath::NonFinite`] if a pose holds
    /// a NaN or an infinite number.
    ///
    /// ```
    /// use kin_motion::CartesianPath;
    /// use nalgebra::Isometry3;
    ///
    /// let start = Isometry3::translation(0.0, 0.0, 0.0);
    /// let corners = [Isometry3::translation(1.0, 0.0, 0.0), Isometry3::translation(1.0, 1.0, 0.0)];
    /// let path = CartesianPath::through(&start, &corners)?;
    /// assert_eq!(path.pieces(), 2);
    /// assert_eq!(path.pose(0.5).translation.vector, corners[0].translation.vector);
    /// assert_eq!(path.pose(0.75).translation.vector, nalgebra::Vector3::new(1.0, 0.5, 0.0));
    /// # Ok::<(), kin_motion::InvalidPath>(())
    /// ```
    pub fn through(start: &Isometry3<T>, waypoints: &[Isometry3<T>]) -> Result<Self, InvalidPath> {
        if !finite_iso(start) {
            return Err(InvalidPath::NonFinite { what: "start" });
        }
        if waypoints.is_empty() {
            return Err(InvalidPath::NoWaypoints);
        }
        if !waypoints.iter().all(finite_iso) {
            return Err(InvalidPath::NonFinite { what: "waypoint" });
        }
        let mut from = *start;
        let pieces = waypoints
            .iter()
            .map(|to| {
                let piece = Segment::line(&from, to);
                from = *to;
                piece
            })
            .collect();
        Ok(CartesianPath { pieces, position_only: false })
    }

    /// The circular arc that turns `start` by `angle` radians about the line through `centre` along
    /// `axis` (right-handed: a positive angle turns counter-clockwise looking down the axis). The tool
    /// turns with the arc, keeping its attitude relative to it; `angle` may exceed a full turn.
    ///
    /// # Errors
    /// [`InvalidPath::NonFinite`] for a non-finite input, [`InvalidPath::ZeroAxis`] for a zero axis.
    ///
    /// ```
    /// use kin_motion::CartesianPath;
    /// use nalgebra::{Isometry3, Point3, Vector3};
    ///
    /// let start = Isometry3::translation(0.5, 0.0, 0.3);
    /// let quarter = std::f64::consts::FRAC_PI_2;
    /// let arc = CartesianPath::arc(&start, &Point3::new(0.4, 0.0, 0.3), &Vector3::z(), quarter)?;
    /// assert!((arc.end().translation.vector - Vector3::new(0.4, 0.1, 0.3)).norm() < 1e-12);
    /// assert!((arc.end().rotation.angle() - quarter).abs() < 1e-12);
    /// let (travel, turn) = arc.lengths();
    /// assert!((travel - 0.1 * quarter).abs() < 1e-12 && (turn - quarter).abs() < 1e-12);
    /// # Ok::<(), kin_motion::InvalidPath>(())
    /// ```
    pub fn arc(start: &Isometry3<T>, centre: &Point3<T>, axis: &Vector3<T>, angle: T) -> Result<Self, InvalidPath> {
        if !finite_iso(start) {
            return Err(InvalidPath::NonFinite { what: "start" });
        }
        if !centre.coords.iter().all(|x| x.is_finite()) {
            return Err(InvalidPath::NonFinite { what: "centre" });
        }
        if !axis.iter().all(|x| x.is_finite()) {
            return Err(InvalidPath::NonFinite { what: "axis" });
        }
        if !angle.is_finite() {
            return Err(InvalidPath::NonFinite { what: "angle" });
        }
        let axis = Unit::try_new(*axis, T::zero()).ok_or(InvalidPath::ZeroAxis)?;
        Ok(CartesianPath {
            pieces: vec![Segment::Arc { start: *start, centre: centre.coords, axis, angle }],
            position_only: false,
        })
    }

    /// The position-only straight line from `from` to `to` (see [`CartesianPath::position_only`]).
    ///
    /// # Errors
    /// [`InvalidPath::NonFinite`] for a non-finite point.
    pub fn position_line(from: &Point3<T>, to: &Point3<T>) -> Result<Self, InvalidPath> {
        Self::position_through(from, core::slice::from_ref(to))
    }

    /// The position-only lines from `start` through each of `points` in turn.
    ///
    /// # Errors
    /// As [`CartesianPath::through`].
    ///
    /// ```
    /// use kin_motion::CartesianPath;
    /// use nalgebra::Point3;
    ///
    /// let path = CartesianPath::position_line(&Point3::new(-4.9, 0.0, 3.1), &Point3::new(-0.5, 0.0, 5.0))?;
    /// assert!(path.is_position_only());
    /// assert!((path.lengths().0 - (4.4f64.powi(2) + 1.9f64.powi(2)).sqrt()).abs() < 1e-12);
    /// # Ok::<(), kin_motion::InvalidPath>(())
    /// ```
    pub fn position_through(start: &Point3<T>, points: &[Point3<T>]) -> Result<Self, InvalidPath> {
        let poses: Vec<_> = points.iter().map(point_pose).collect();
        Ok(Self::through(&point_pose(start), &poses)?.position_only())
    }

    /// The same curve with the orientation left free: a follower holds the tool's origin on the curve
    /// and lets its orientation be whatever the joints give.
    pub fn position_only(mut self) -> Self {
        self.position_only = true;
        self
    }

    /// Whether only the tool's origin is constrained.
    pub fn is_position_only(&self) -> bool {
        self.position_only
    }

    /// The number of pieces (lines or arcs).
    pub fn pieces(&self) -> usize {
        self.pieces.len()
    }

    /// The pose at parameter `s`, clamped into `[0, 1]` (NaN gives the start).
    pub fn pose(&self, s: T) -> Isometry3<T> {
        let k = self.pieces.len();
        let x = if s > T::zero() { s.min(T::one()) } else { T::zero() } * nalgebra::convert::<f64, T>(k as f64);
        // The piece holding x: floor(x), the last piece at s = 1.
        let whole: f64 = x.to_subset().unwrap_or(0.0);
        let i = (whole.floor().max(0.0) as usize).min(k - 1);
        self.pieces[i].pose(x - nalgebra::convert::<f64, T>(i as f64))
    }

    /// The first joint between pieces after `s` (a parameter `i / k`), or 1: where a follower puts a
    /// sample, so that corners are samples.
    pub(crate) fn knot_after(&self, s: T) -> T {
        let k = self.pieces.len();
        (1..k).map(|i| nalgebra::convert::<f64, T>(i as f64 / k as f64)).find(|&x| x > s).unwrap_or_else(T::one)
    }

    /// The pose at `s = 0`.
    pub fn start(&self) -> Isometry3<T> {
        self.pose(T::zero())
    }

    /// The pose at `s = 1`.
    pub fn end(&self) -> Isometry3<T> {
        self.pose(T::one())
    }

    /// How far the tool travels along the whole path (metres) and how far it turns (radians, the sum
    /// of each piece's rotation angle; 0 for a position-only path).
    pub fn lengths(&self) -> (T, T) {
        let (mut travel, mut turn) = (T::zero(), T::zero());
        for piece in &self.pieces {
            let (p, r) = piece.lengths();
            travel += p;
            turn += r;
        }
        if self.position_only { (travel, T::zero()) } else { (travel, turn) }
    }
}
