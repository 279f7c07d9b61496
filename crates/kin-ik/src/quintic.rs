//! Joint-space motion for comparison: quintic interpolation between two configurations.

use nalgebra::{RealField, SVector};

use crate::driver::c;

/// A joint-space motion from `start` to `end` in `duration` seconds along the quintic time law
/// `s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5`, `tau = t / duration`: it starts and ends at rest, with
/// zero velocity and zero acceleration, and hits both ends exactly.
///
/// ```
/// use kin_ik::Quintic;
/// use nalgebra::Vector2;
///
/// let motion = Quintic::new(Vector2::new(0.0, 1.0), Vector2::new(1.0, -1.0), 2.0).unwrap();
/// let mid = motion.sample(1.0);
/// assert!((mid.position - Vector2::new(0.5, 0.0)).norm() < 1e-12);
/// assert_eq!(motion.sample(0.0).velocity, Vector2::zeros());
/// assert_eq!(motion.sample(2.0).position, Vector2::new(1.0, -1.0));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quintic<T: nalgebra::Scalar, const N: usize> {
    start: SVector<T, N>,
    end: SVector<T, N>,
    duration: T,
}

/// The state of a joint-space motion at one time.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct JointSample<T: nalgebra::Scalar, const N: usize> {
    /// Seconds since the start.
    pub time: T,
    /// Joint positions (radians or metres).
    pub position: SVector<T, N>,
    /// Joint velocities (per second).
    pub velocity: SVector<T, N>,
    /// Joint accelerations (per second squared).
    pub acceleration: SVector<T, N>,
}

/// A quintic's duration or ends are not usable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("a quintic needs finite ends and a finite, positive duration")]
pub struct InvalidQuintic;

impl<T: RealField + Copy, const N: usize> Quintic<T, N> {
    /// The motion from `start` to `end` in `duration` seconds.
    ///
    /// # Errors
    /// [`InvalidQuintic`] if an end is not finite or the duration is not finite and positive.
    pub fn new(start: SVector<T, N>, end: SVector<T, N>, duration: T) -> Result<Self, InvalidQuintic> {
        let finite = start.iter().chain(end.iter()).all(|x| x.is_finite());
        if finite && duration.is_finite() && duration > T::zero() {
            Ok(Quintic { start, end, duration })
        } else {
            Err(InvalidQuintic)
        }
    }

    /// The duration, seconds.
    pub fn duration(&self) -> T {
        self.duration
    }

    /// The state at `time` seconds; before 0 the motion rests at `start`, after the duration at `end`.
    pub fn sample(&self, time: T) -> JointSample<T, N> {
        let tau = (time / self.duration).clamp(T::zero(), T::one());
        let (t2, t3) = (tau * tau, tau * tau * tau);
        let s = t3 * (c::<T>(10.0) - c::<T>(15.0) * tau + c::<T>(6.0) * t2);
        let ds = t2 * (c::<T>(30.0) - c::<T>(60.0) * tau + c::<T>(30.0) * t2) / self.duration;
        let dds = tau * (c::<T>(60.0) - c::<T>(180.0) * tau + c::<T>(120.0) * t2) / (self.duration * self.duration);
        let delta = self.end - self.start;
        let position = if tau >= T::one() { self.end } else { self.start + delta * s };
        JointSample { time, position, velocity: delta * ds, acceleration: delta * dds }
    }

    /// The states at each of `times`.
    pub fn samples(&self, times: &[T]) -> Vec<JointSample<T, N>> {
        times.iter().map(|&t| self.sample(t)).collect()
    }
}
