//! The joint path through waypoints: a C2 cubic spline with not-a-knot ends.

use crate::{JointPath, RetimeError};

/// The C2 cubic spline through `m` waypoints at knots `s_i = i / (m - 1)`, with not-a-knot ends.
///
/// This is the curve of scipy's `CubicSpline(s, waypoints)` with its default `bc_type="not-a-knot"`,
/// and so of toppra's `SplineInterpolator`: each joint is interpolated on its own, the third
/// derivative is continuous at the second and the second-to-last knot, and as in scipy two waypoints
/// give a straight line and three a parabola. The domain is `s` in `[0, 1]`.
///
/// Piece `k` holds `q(s) = c0 + c1 t + c2 t² + c3 t³` with `t = s - s_k`.
///
/// ```
/// use kin_motion::CubicSpline;
///
/// // Four waypoints of one joint on the cubic s³: not-a-knot reproduces it exactly.
/// let spline = CubicSpline::from_waypoints(&[[0.0], [1.0 / 27.0], [8.0 / 27.0], [1.0]])?;
/// let (mut q, mut dq, mut ddq) = ([0.0], [0.0], [0.0]);
/// spline.eval(0.5, &mut q, &mut dq, &mut ddq);
/// assert!((q[0] - 0.125).abs() < 1e-15 && (dq[0] - 0.75).abs() < 1e-14 && (ddq[0] - 3.0).abs() < 1e-13);
/// # Ok::<(), kin_motion::RetimeError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct CubicSpline {
    dof: usize,
    /// The knots `s_i = i / (m - 1)`.
    knots: Vec<f64>,
    /// Per piece, per joint, `[c0, c1, c2, c3]`: `coef[(piece * dof + joint) * 4 + power]`.
    coef: Vec<f64>,
}

impl CubicSpline {
    /// The spline through `waypoints` (one row of joint values per waypoint, at least two rows, all of
    /// the first row's width).
    ///
    /// Errors: [`RetimeError::TooFewWaypoints`], [`RetimeError::WaypointWidth`] (a row of another
    /// width, or an empty first row), [`RetimeError::NonFiniteWaypoint`] (NaN or an infinity).
    pub fn from_waypoints<R: AsRef<[f64]>>(waypoints: &[R]) -> Result<Self, RetimeError> {
        let m = waypoints.len();
        if m < 2 {
            return Err(RetimeError::TooFewWaypoints { found: m });
        }
        let dof = waypoints[0].as_ref().len();
        if dof == 0 {
            return Err(RetimeError::WaypointWidth { index: 0, expected: 1, found: 0 });
        }
        for (index, row) in waypoints.iter().enumerate() {
            let row = row.as_ref();
            if row.len() != dof {
                return Err(RetimeError::WaypointWidth { index, expected: dof, found: row.len() });
            }
            if let Some(joint) = row.iter().position(|v| !v.is_finite()) {
                return Err(RetimeError::NonFiniteWaypoint { index, joint });
            }
        }
        let h = 1.0 / (m - 1) as f64;
        let knots = (0..m).map(|i| if i + 1 == m { 1.0 } else { i as f64 * h }).collect();
        let mut coef = vec![0.0; (m - 1) * dof * 4];
        let mut y = vec![0.0; m];
        let mut slope = vec![0.0; m];
        let mut scratch = vec![0.0; m];
        for j in 0..dof {
            for (yi, row) in y.iter_mut().zip(waypoints) {
                *yi = row.as_ref()[j];
            }
            knot_slopes(&y, h, &mut slope, &mut scratch);
            for k in 0..m - 1 {
                // Hermite form on piece k with the knot slopes, as scipy builds its coefficients.
                let d = (y[k + 1] - y[k]) / h;
                let c = &mut coef[(k * dof + j) * 4..(k * dof + j) * 4 + 4];
                c[0] = y[k];
                c[1] = slope[k];
                c[2] = (3.0 * d - 2.0 * slope[k] - slope[k + 1]) / h;
                c[3] = (slope[k] + slope[k + 1] - 2.0 * d) / (h * h);
            }
        }
        Ok(Self { dof, knots, coef })
    }

    /// The number of waypoints the spline passes through.
    pub fn waypoints(&self) -> usize {
        self.knots.len()
    }

    /// The knots `s_i = i / (m - 1)` (the breakpoints of [`JointPath`]).
    pub fn knots(&self) -> &[f64] {
        &self.knots
    }

    /// The coefficients `[c0, c1, c2, c3]` of `joint` on piece `piece`, in powers of `s - s_piece`.
    /// `None` if either index is out of range.
    pub fn coefficients(&self, piece: usize, joint: usize) -> Option<[f64; 4]> {
        if piece + 1 >= self.knots.len() || joint >= self.dof {
            return None;
        }
        let i = (piece * self.dof + joint) * 4;
        Some([self.coef[i], self.coef[i + 1], self.coef[i + 2], self.coef[i + 3]])
    }

    /// Writes `q(s)`, `q'(s)` and `q''(s)`. `s` outside `[0, 1]` extends the end pieces (as scipy's
    /// default `extrapolate=True`); a non-finite `s` gives non-finite values. The slices must have
    /// [`JointPath::dof`] entries; extra entries are left alone, and shorter slices only get the
    /// joints they hold.
    pub fn eval(&self, s: f64, q: &mut [f64], dq: &mut [f64], ddq: &mut [f64]) {
        self.eval_piece(self.piece_at(s), s, q, dq, ddq);
    }
}

/// The knot slopes of the not-a-knot spline through `y` at uniform spacing `h` (`y.len() >= 2`).
fn knot_slopes(y: &[f64], h: f64, slope: &mut [f64], scratch: &mut [f64]) {
    let m = y.len();
    let d = |k: usize| (y[k + 1] - y[k]) / h;
    match m {
        2 => {
            slope[0] = d(0);
            slope[1] = d(0);
        }
        3 => {
            // The parabola through the three points, as scipy does for not-a-knot ends.
            let (d0, d1) = (d(0), d(1));
            slope[0] = 0.5 * (3.0 * d0 - d1);
            slope[1] = 0.5 * (d0 + d1);
            slope[2] = 0.5 * (3.0 * d1 - d0);
        }
        _ => {
            // Interior rows m_{i-1} + 4 m_i + m_{i+1} = 3 (d_{i-1} + d_i); not-a-knot ends
            // m_0 = m_2 + 2 (d_0 - d_1) and m_{n-1} = m_{n-3} + 2 (d_{n-2} - d_{n-3}) folded into the
            // first and last interior rows, leaving a tridiagonal system in m_1 .. m_{n-2} (Thomas).
            let n = m - 2;
            let lower = |i: usize| if i == n - 1 { 2.0 } else { 1.0 };
            let upper = |i: usize| if i == 0 { 2.0 } else { 1.0 };
            let rhs = |i: usize| {
                let k = i + 1;
                let mut r = 3.0 * (d(k - 1) + d(k));
                if i == 0 {
                    r -= 2.0 * (d(0) - d(1));
                }
                if i == n - 1 {
                    r -= 2.0 * (d(m - 2) - d(m - 3));
                }
                r
            };
            // Forward sweep (the diagonal is 4): scratch holds the modified upper diagonal, slope[1..]
            // the right-hand side, then the solution after the backward sweep.
            let (c, x) = (&mut scratch[..n], &mut slope[1..=n]);
            let mut b = 4.0;
            c[0] = upper(0) / b;
            x[0] = rhs(0) / b;
            for i in 1..n {
                b = 4.0 - lower(i) * c[i - 1];
                c[i] = if i + 1 < n { upper(i) / b } else { 0.0 };
                x[i] = (rhs(i) - lower(i) * x[i - 1]) / b;
            }
            for i in (0..n - 1).rev() {
                x[i] -= c[i] * x[i + 1];
            }
            slope[0] = slope[2] + 2.0 * (d(0) - d(1));
            slope[m - 1] = slope[m - 3] + 2.0 * (d(m - 2) - d(m - 3));
        }
    }
}

impl JointPath for CubicSpline {
    fn dof(&self) -> usize {
        self.dof
    }

    fn breakpoints(&self) -> &[f64] {
        &self.knots
    }

    fn eval_piece(&self, piece: usize, s: f64, q: &mut [f64], dq: &mut [f64], ddq: &mut [f64]) {
        let piece = piece.min(self.knots.len() - 2);
        let t = s - self.knots[piece];
        let row = &self.coef[piece * self.dof * 4..(piece + 1) * self.dof * 4];
        for (((c, q), dq), ddq) in row.chunks_exact(4).zip(q).zip(dq).zip(ddq) {
            *q = c[0] + t * (c[1] + t * (c[2] + t * c[3]));
            *dq = c[1] + t * (2.0 * c[2] + t * 3.0 * c[3]);
            *ddq = 2.0 * c[2] + t * 6.0 * c[3];
        }
    }

    fn derivative_bounds(&self, piece: usize, _s0: f64, _s1: f64, d3: &mut [f64], d4: &mut [f64]) {
        let piece = piece.min(self.knots.len() - 2);
        let row = &self.coef[piece * self.dof * 4..(piece + 1) * self.dof * 4];
        for ((c, d3), d4) in row.chunks_exact(4).zip(d3).zip(d4) {
            *d3 = (6.0 * c[3]).abs();
            *d4 = 0.0;
        }
    }
}
