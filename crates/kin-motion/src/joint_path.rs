//! The joint path that retiming takes: a curve `q(s)` with its first two derivatives, in pieces.

/// A joint-space path `q(s)`, smooth on each piece between consecutive breakpoints.
///
/// Retiming needs `q`, `q' = dq/ds` and `q'' = d²q/ds²` at points, and bounds on `|q'''|` and
/// `|q''''|` over an interval inside one piece: from those it bounds the joint velocities and
/// accelerations *between* gridpoints, so that the limits hold at every instant, not only on the grid.
/// `q'` must be continuous across breakpoints (retiming refuses a jump with
/// [`RetimeError::DiscontinuousTangent`](crate::RetimeError::DiscontinuousTangent)); `q''` may jump.
///
/// [`CubicSpline`](crate::CubicSpline) implements it (its breakpoints are the knots, `q''''` is zero).
/// Units: joint values in radians (or metres for prismatic joints), `s` without unit.
pub trait JointPath {
    /// The number of joints: the length of every slice the methods take.
    fn dof(&self) -> usize;

    /// The breakpoints: strictly increasing and finite, at least two. The first and last are the ends
    /// of the path's domain; piece `k` runs from `breakpoints()[k]` to `breakpoints()[k + 1]`.
    fn breakpoints(&self) -> &[f64];

    /// Writes `q(s)`, `q'(s)` and `q''(s)` as given by piece `piece` (so a breakpoint can be evaluated
    /// from either side). `s` lies in the piece's closed interval.
    fn eval_piece(&self, piece: usize, s: f64, q: &mut [f64], dq: &mut [f64], ddq: &mut [f64]);

    /// Writes upper bounds on `|q'''_j|` into `d3` and on `|q''''_j|` into `d4`, over `[s0, s1]`
    /// inside piece `piece`. Overestimates are safe (they cost a little duration); underestimates
    /// void the guarantee that limits hold between gridpoints.
    fn derivative_bounds(&self, piece: usize, s0: f64, s1: f64, d3: &mut [f64], d4: &mut [f64]);

    /// The index of the piece holding `s`: the last piece whose start is at most `s`, clamped to the
    /// pieces that exist.
    fn piece_at(&self, s: f64) -> usize {
        let b = self.breakpoints();
        if b.len() < 3 {
            return 0;
        }
        b[1..b.len() - 1].partition_point(|&x| x <= s)
    }
}
