//! The calibration model: modified DH with Hayati's extra twist, a base and a tool correction, and
//! its forward kinematics written once for any scalar (so that dual numbers give exact derivatives).

use core::fmt;
use core::str::FromStr;

use kin_core::{Chain, JointKind};
use nalgebra::{Isometry3, Matrix3, RealField, SVector, Vector3};

use crate::CalibError;

/// One of the six coordinates of a small rigid correction: a translation (metres) along x, y or z,
/// or a rotation (radians) about x, y or z.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Axis {
    /// Translation along x (metres).
    X,
    /// Translation along y (metres).
    Y,
    /// Translation along z (metres).
    Z,
    /// Rotation about x (radians).
    Rx,
    /// Rotation about y (radians).
    Ry,
    /// Rotation about z (radians).
    Rz,
}

impl Axis {
    /// The six axes in parameter order.
    pub const ALL: [Axis; 6] = [Axis::X, Axis::Y, Axis::Z, Axis::Rx, Axis::Ry, Axis::Rz];

    fn name(self) -> &'static str {
        match self {
            Axis::X => "x",
            Axis::Y => "y",
            Axis::Z => "z",
            Axis::Rx => "rx",
            Axis::Ry => "ry",
            Axis::Rz => "rz",
        }
    }

    fn index(self) -> usize {
        Axis::ALL.iter().position(|&a| a == self).unwrap_or(0)
    }
}

/// One parameter of the calibration model. Joint indices are zero-based (the index of the joint's
/// value in `q`); names are one-based like a DH table's rows (`Parameter::D(0)` is `"d1"`).
///
/// Row `i` of the model (joint `i`, the transform from frame {i-1} to frame {i}) is
/// `RotX(alpha) RotY(beta) TransX(a) RotZ(theta) TransZ(d)`, where a revolute joint's value is added to
/// `theta` and a prismatic joint's to `d`. `beta` is Hayati's extra twist: it exists only on rows
/// whose axis is nearly parallel to the previous one (see [`Options::parallel_tolerance`](crate::Options::parallel_tolerance)),
/// where modified DH alone would need huge `d` values to tilt the axis about `y`. With `beta = 0`
/// the row is the modified-DH row of [`kin_core::Joint`].
///
/// The base is `Δ_base * nominal_base` with `Δ_base = Trans(x, y, z) Rz(rz) Ry(ry) Rx(rx)` in the world
/// frame; the tool is `Trans(x, y, z) * nominal_tool * Rz(rz) Ry(ry) Rx(rx)`: its translation is
/// corrected in frame {N}, its rotation in the tool frame (so that with positions only, the tool's
/// rotation has no effect and is reported as such).
///
/// ```
/// use kin_calib::{Axis, Parameter};
///
/// assert_eq!(Parameter::D(0).to_string(), "d1");
/// assert_eq!("beta3".parse::<Parameter>(), Ok(Parameter::Beta(2)));
/// assert_eq!("tool.rz".parse::<Parameter>(), Ok(Parameter::Tool(Axis::Rz)));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Parameter {
    /// `a_{i-1}` of row `i` (metres).
    A(usize),
    /// `alpha_{i-1}` of row `i` (radians).
    Alpha(usize),
    /// Hayati's twist `beta_{i-1}` of row `i`, about `y_{i-1}` (radians).
    Beta(usize),
    /// `d_i` (metres).
    D(usize),
    /// `theta_i` (radians): the joint's zero offset for a revolute joint.
    Theta(usize),
    /// A coordinate of the base correction.
    Base(Axis),
    /// A coordinate of the tool correction.
    Tool(Axis),
}

/// Parameters per row, in their order in the value vector: a, alpha, beta, d, theta.
pub(crate) const PER_ROW: usize = 5;

impl Parameter {
    /// The number of parameters of a chain of `dof` joints (some of them, such as `beta` on rows that
    /// are not nearly parallel, are never free).
    pub(crate) fn count(dof: usize) -> usize {
        PER_ROW * dof + 12
    }

    /// The parameter's position in the value vector of a chain of `dof` joints.
    pub(crate) fn index(self, dof: usize) -> usize {
        match self {
            Parameter::A(i) => PER_ROW * i,
            Parameter::Alpha(i) => PER_ROW * i + 1,
            Parameter::Beta(i) => PER_ROW * i + 2,
            Parameter::D(i) => PER_ROW * i + 3,
            Parameter::Theta(i) => PER_ROW * i + 4,
            Parameter::Base(axis) => PER_ROW * dof + axis.index(),
            Parameter::Tool(axis) => PER_ROW * dof + 6 + axis.index(),
        }
    }

    /// The parameter at position `k` of the value vector of a chain of `dof` joints.
    pub(crate) fn from_index(k: usize, dof: usize) -> Parameter {
        if k < PER_ROW * dof {
            let i = k / PER_ROW;
            match k % PER_ROW {
                0 => Parameter::A(i),
                1 => Parameter::Alpha(i),
                2 => Parameter::Beta(i),
                3 => Parameter::D(i),
                _ => Parameter::Theta(i),
            }
        } else if k < PER_ROW * dof + 6 {
            Parameter::Base(Axis::ALL[k - PER_ROW * dof])
        } else {
            Parameter::Tool(Axis::ALL[(k - PER_ROW * dof - 6).min(5)])
        }
    }

    /// Whether the parameter is a length (metres) rather than an angle (radians).
    pub fn is_length(self) -> bool {
        matches!(
            self,
            Parameter::A(_)
                | Parameter::D(_)
                | Parameter::Base(Axis::X | Axis::Y | Axis::Z)
                | Parameter::Tool(Axis::X | Axis::Y | Axis::Z)
        )
    }

    /// The joint the parameter belongs to, if it is a row's.
    pub fn joint(self) -> Option<usize> {
        match self {
            Parameter::A(i) | Parameter::Alpha(i) | Parameter::Beta(i) | Parameter::D(i) | Parameter::Theta(i) => {
                Some(i)
            }
            Parameter::Base(_) | Parameter::Tool(_) => None,
        }
    }
}

impl fmt::Display for Parameter {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Parameter::A(i) => write!(f, "a{}", i + 1),
            Parameter::Alpha(i) => write!(f, "alpha{}", i + 1),
            Parameter::Beta(i) => write!(f, "beta{}", i + 1),
            Parameter::D(i) => write!(f, "d{}", i + 1),
            Parameter::Theta(i) => write!(f, "theta{}", i + 1),
            Parameter::Base(a) => write!(f, "base.{}", a.name()),
            Parameter::Tool(a) => write!(f, "tool.{}", a.name()),
        }
    }
}

/// Parses the names [`Parameter`]'s `Display` writes: `a1`, `alpha2`, `beta3`, `d1`, `theta6`,
/// `base.x` ... `base.rz`, `tool.x` ... `tool.rz` (rows from 1).
impl FromStr for Parameter {
    type Err = CalibError;

    fn from_str(s: &str) -> Result<Self, CalibError> {
        let bad = || CalibError::UnknownParameter { name: s.to_string() };
        let axis = |name: &str| Axis::ALL.into_iter().find(|a| a.name() == name);
        if let Some(rest) = s.strip_prefix("base.") {
            return axis(rest).map(Parameter::Base).ok_or_else(bad);
        }
        if let Some(rest) = s.strip_prefix("tool.") {
            return axis(rest).map(Parameter::Tool).ok_or_else(bad);
        }
        let split = s.find(|c: char| c.is_ascii_digit()).ok_or_else(bad)?;
        let (name, row) = s.split_at(split);
        let row: usize = row.parse().map_err(|_| bad())?;
        let i = row.checked_sub(1).ok_or_else(bad)?;
        match name {
            "a" => Ok(Parameter::A(i)),
            "alpha" => Ok(Parameter::Alpha(i)),
            "beta" => Ok(Parameter::Beta(i)),
            "d" => Ok(Parameter::D(i)),
            "theta" => Ok(Parameter::Theta(i)),
            _ => Err(bad()),
        }
    }
}

/// The values of every parameter at the nominal chain: the rows' own numbers, `beta = 0`, and zero
/// base and tool corrections.
pub(crate) fn nominal_values<const N: usize>(chain: &Chain<f64, N>) -> Vec<f64> {
    let mut v = vec![0.0; Parameter::count(N)];
    for (i, j) in chain.joints().iter().enumerate() {
        v[PER_ROW * i] = j.a();
        v[PER_ROW * i + 1] = j.alpha();
        v[PER_ROW * i + 3] = j.d();
        v[PER_ROW * i + 4] = j.theta();
    }
    v
}

fn rot_x<T: RealField + Copy>(t: T) -> Matrix3<T> {
    let (s, c) = t.sin_cos();
    let (o, l) = (T::zero(), T::one());
    Matrix3::new(l, o, o, o, c, -s, o, s, c)
}

fn rot_y<T: RealField + Copy>(t: T) -> Matrix3<T> {
    let (s, c) = t.sin_cos();
    let (o, l) = (T::zero(), T::one());
    Matrix3::new(c, o, s, o, l, o, -s, o, c)
}

fn rot_z<T: RealField + Copy>(t: T) -> Matrix3<T> {
    let (s, c) = t.sin_cos();
    let (o, l) = (T::zero(), T::one());
    Matrix3::new(c, -s, o, s, c, o, o, o, l)
}

/// `Rz(rz) Ry(ry) Rx(rx)`: smooth at zero, so dual numbers differentiate it there (a rotation vector's
/// norm would not be).
fn small_rotation<T: RealField + Copy>(rx: T, ry: T, rz: T) -> Matrix3<T> {
    rot_z(rz) * rot_y(ry) * rot_x(rx)
}

fn lift<T: RealField + Copy>(x: f64) -> T {
    nalgebra::convert::<f64, T>(x)
}

/// A rigid transform as a rotation matrix and a translation.
pub(crate) type Rigid<T> = (Matrix3<T>, Vector3<T>);

fn lift_iso<T: RealField + Copy>(iso: &Isometry3<f64>) -> Rigid<T> {
    let r = iso.rotation.to_rotation_matrix().into_inner();
    (r.map(lift), iso.translation.vector.map(lift))
}

/// Row `i`'s transform at joint value `q`, `RotX(alpha) RotY(beta) TransX(a) RotZ(theta) TransZ(d)`.
pub(crate) fn row<T: RealField + Copy>(kind: JointKind, p: &[T], q: f64) -> Rigid<T> {
    let (a, alpha, beta, d, theta) = (p[0], p[1], p[2], p[3], p[4]);
    let q = lift::<T>(q);
    let (theta, d) = match kind {
        JointKind::Revolute => (theta + q, d),
        JointKind::Prismatic => (theta, d + q),
    };
    let xy = rot_x(alpha) * rot_y(beta);
    let r = xy * rot_z(theta);
    let t = xy * Vector3::new(a, T::zero(), T::zero()) + r * Vector3::new(T::zero(), T::zero(), d);
    (r, t)
}

/// The world pose of the base frame {0} for parameter values `p`.
pub(crate) fn base<T: RealField + Copy>(nominal: &Isometry3<f64>, p: &[T]) -> Rigid<T> {
    let (r0, t0) = lift_iso::<T>(nominal);
    let dr = small_rotation(p[3], p[4], p[5]);
    (dr * r0, dr * t0 + Vector3::new(p[0], p[1], p[2]))
}

/// The pose of the tool in frame {N} for parameter values `p`.
pub(crate) fn tool<T: RealField + Copy>(nominal: &Isometry3<f64>, p: &[T]) -> Rigid<T> {
    let (r0, t0) = lift_iso::<T>(nominal);
    (r0 * small_rotation(p[3], p[4], p[5]), t0 + Vector3::new(p[0], p[1], p[2]))
}

/// The model's forward kinematics: the tool's world rotation and position for parameter values `p`
/// (the full value vector, [`Parameter::count`] long) at joint values `q`. Generic over the scalar so
/// that dual numbers carry derivatives through it; allocates nothing. Non-finite values give a
/// non-finite pose.
pub(crate) fn tool_pose<T: RealField + Copy, const N: usize>(
    nominal: &Chain<f64, N>,
    p: &[T],
    q: &SVector<f64, N>,
) -> Rigid<T> {
    let frame = base(nominal.base(), &p[PER_ROW * N..PER_ROW * N + 6]);
    tool_pose_from(nominal, p, q, 0, frame)
}

fn tool_pose_from<T: RealField + Copy, const N: usize>(
    nominal: &Chain<f64, N>,
    p: &[T],
    q: &SVector<f64, N>,
    from: usize,
    frame: Rigid<T>,
) -> Rigid<T> {
    let (mut r, mut t) = frame;
    for (i, joint) in nominal.joints().iter().enumerate().skip(from) {
        let (ri, ti) = row(joint.kind(), &p[PER_ROW * i..PER_ROW * (i + 1)], q[i]);
        t += r * ti;
        r *= ri;
    }
    let (rt, tt) = tool(nominal.tool(), &p[PER_ROW * N + 6..PER_ROW * N + 12]);
    t += r * tt;
    r *= rt;
    (r, t)
}

/// `a * b` for rigid transforms.
#[inline(always)]
pub(crate) fn compose<T: RealField + Copy>(a: &Rigid<T>, b: &Rigid<T>) -> Rigid<T> {
    (a.0 * b.0, a.1 + a.0 * b.1)
}

/// For one configuration, in `f64`: `prefix[i]` is the world pose of frame {i} (the base times rows
/// `0..i`), `suffix[i]` the product of rows `i..N` and the tool (so `prefix[i] * suffix[i]` is the
/// tool's world pose for every `i`). Both are `N + 1` long.
pub(crate) fn split_frames<const N: usize>(
    nominal: &Chain<f64, N>,
    p: &[f64],
    q: &SVector<f64, N>,
    prefix: &mut Vec<Rigid<f64>>,
    suffix: &mut Vec<Rigid<f64>>,
) {
    let rows: [Rigid<f64>; N] =
        core::array::from_fn(|i| row(nominal.joints()[i].kind(), &p[PER_ROW * i..PER_ROW * (i + 1)], q[i]));
    let mut f = base(nominal.base(), &p[PER_ROW * N..PER_ROW * N + 6]);
    for r in &rows {
        prefix.push(f);
        f = compose(&f, r);
    }
    prefix.push(f);
    let start = suffix.len();
    let mut s = tool(nominal.tool(), &p[PER_ROW * N + 6..PER_ROW * N + 12]);
    suffix.push(s);
    for r in rows.iter().rev() {
        s = compose(r, &s);
        suffix.push(s);
    }
    suffix[start..].reverse();
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for k in 0..Parameter::count(6) {
            let p = Parameter::from_index(k, 6);
            assert_eq!(p.index(6), k);
            assert_eq!(p.to_string().parse::<Parameter>(), Ok(p));
        }
        assert!("d0".parse::<Parameter>().is_err());
        assert!("gamma1".parse::<Parameter>().is_err());
        assert!("base.w".parse::<Parameter>().is_err());
    }
}
