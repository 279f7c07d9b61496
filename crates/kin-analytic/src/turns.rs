//! Joint limits as the closed forms use them: whether a value has an equivalent (by whole turns, for
//! a revolute joint) within the limits, and the equivalent nearest a seed.

use kin_core::{Joint, JointKind, Limits};
use nalgebra::RealField;

/// One joint's limits: `lo..=hi`, and whether values are equivalent by whole turns (revolute).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Window<T> {
    lo: T,
    hi: T,
    /// Revolute: `x` and `x + 2 pi k` are the same joint position.
    turns: bool,
    /// Not [`Limits::Continuous`].
    bounded: bool,
}

/// `d` moved by whole turns into `[-pi, pi]`.
fn centred<T: RealField + Copy>(d: T) -> T {
    let (pi, turn) = (T::pi(), T::two_pi());
    if d.abs() <= pi {
        return d;
    }
    if d.abs() > turn * nalgebra::convert(8.0) {
        // Far out (a seed many turns away): a division and a rounding. Close in (every closed form's
        // angle, a seed within the limits), at most a few subtractions.
        return d - (d / turn).round() * turn;
    }
    let mut d = d;
    while d > pi {
        d -= turn;
    }
    while d < -pi {
        d += turn;
    }
    d
}

impl<T: RealField + Copy> Window<T> {
    pub fn of(joint: &Joint<T>) -> Self {
        let turns = joint.kind() == JointKind::Revolute;
        match joint.limits() {
            Limits::Bounded { lower, upper } => Window { lo: lower, hi: upper, turns, bounded: true },
            Limits::Continuous => Window { lo: T::zero(), hi: T::zero(), turns, bounded: false },
        }
    }

    /// Every value (no pruning).
    pub fn any() -> Self {
        Window { lo: T::zero(), hi: T::zero(), turns: false, bounded: false }
    }

    /// The limits widened by `margin` on either side.
    pub fn widened(self, margin: T) -> Self {
        Window { lo: self.lo - margin, hi: self.hi + margin, ..self }
    }

    /// The window of `-x` (a reversed chain's joint value).
    pub fn negated(self) -> Self {
        Window { lo: -self.hi, hi: -self.lo, ..self }
    }

    /// Whether `x` itself lies within the limits.
    #[inline(always)]
    pub fn holds(&self, x: T) -> bool {
        !self.bounded || (x >= self.lo && x <= self.hi)
    }

    /// The equivalent of `x` nearest `seed` within the limits (for a prismatic joint, `x` if it lies
    /// within them), or `None`. `seed` lies within the limits (a clamped seed): then the equivalent
    /// nearest it, or the next one either side, is the nearest one inside if any is.
    #[inline(always)]
    pub fn nearest(&self, x: T, seed: T) -> Option<T> {
        if !x.is_finite() {
            return None;
        }
        let inside = |v: T| self.holds(v);
        if !self.turns {
            return if inside(x) { Some(x) } else { None };
        }
        let y = seed + centred(x - seed);
        if !self.bounded {
            return Some(y);
        }
        let turn = T::two_pi();
        let (first, second) = if seed >= y { (y + turn, y - turn) } else { (y - turn, y + turn) };
        [y, first, second].into_iter().find(|&v| inside(v))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn windows_find_equivalents_nearest_the_seed() {
        let bounded = Window::of(&Joint::revolute(0.0, 0.0, 0.0, 0.0).with_limits(-1.0, 2.0));
        assert!(bounded.nearest(2.0 + 6.0 * core::f64::consts::PI, 0.0).is_some());
        assert!(bounded.nearest(3.0, 0.0).is_none() && bounded.widened(1.01).nearest(3.0, 0.0) == Some(3.0));
        assert!(bounded.nearest(f64::NAN, 0.0).is_none() && !bounded.holds(f64::NAN) && bounded.holds(2.0));
        assert!(bounded.widened(3.0).nearest(5.0 + core::f64::consts::TAU, 0.0).is_some());
        assert_eq!(Window::any().nearest(1e9, 0.0), Some(1e9));
        assert_eq!(bounded.nearest(0.5 + core::f64::consts::TAU * 3.0, 0.0).map(|v| (v * 1e9).round()), Some(5e8));
        assert_eq!(bounded.nearest(3.0, 0.0), None);
        let wide = Window::of(&Joint::revolute(0.0, 0.0, 0.0, 0.0).with_limits(-5.0, 5.0));
        // 4 and 4 - 2 pi are both inside; the one nearer the seed wins.
        assert!((wide.nearest(4.0, -1.5).unwrap() - (4.0 - core::f64::consts::TAU)).abs() < 1e-12);
        assert!((wide.nearest(4.0, 1.0).unwrap() - 4.0).abs() < 1e-12);
        let continuous = Window::of(&Joint::revolute(0.0, 0.0, 0.0, 0.0).with_range(Limits::Continuous));
        assert!((continuous.nearest(0.1, 100.0).unwrap() - (0.1 + 16.0 * core::f64::consts::TAU)).abs() < 1e-9);
        let slide = Window::of(&Joint::prismatic(0.0, 0.0, 0.0, 0.0).with_limits(0.0, 1.0));
        assert!(slide.holds(1.0) && slide.nearest(1.0 + core::f64::consts::TAU, 0.5).is_none());
        assert_eq!(slide.nearest(0.5, 0.9), Some(0.5));
        assert!(slide.negated().holds(-0.5) && !slide.negated().holds(0.5));
    }
}
