//! Chains whose number of joints is chosen at run time, over the const-generic [`Chain`].

use nalgebra::{DMatrix, Dyn, Isometry3, IsometryMatrix3, Matrix, Point3, RealField, SMatrix, SVector, StorageMut};

use crate::{Chain, Joint, KinError};

/// The most joints a [`DynChain`] holds.
pub const MAX_DOF: usize = 12;

/// A serial chain of 1 to [`MAX_DOF`] joints whose count is known only at run time (a URDF, a robot
/// file, a command line): the [`Chain<T, N>`] of that size, inside.
///
/// The name follows nalgebra's dynamically sized `DMatrix` beside the statically sized `SMatrix`:
/// same conventions and numbers as [`Chain`] (modified DH rows, base and tool, metres and radians), and
/// every method runs the sized chain's code after one `match` on the size, so FK, link frames,
/// Jacobians and IK (`kin_ik::DynIkSolver`) are the const-generic implementations, figure for figure.
/// Methods take joint values as slices and refuse a slice of the wrong length with
/// [`KinError::LengthMismatch`] naming both lengths; [`DynChain::fk`], [`DynChain::jacobian_into`] and
/// [`DynChain::link_frames_into`] allocate nothing.
///
/// Convert with `DynChain::from(chain)` (any `Chain<T, N>` with `1 <= N <= 12`; another `N` does not
/// compile) and
/// `Chain::<T, N>::try_from(dyn_chain)`. To run generic code of your own on the sized chain, match
/// on the variants, or use [`with_chain!`](crate::with_chain) (one arm for every size) and
/// [`with_dof!`](crate::with_dof) (a const `N` from a run-time count).
///
/// # Contents
/// - Building: [`DynChain::new`], [`DynChain::with_base`], [`DynChain::with_tool`],
///   [`DynChain::try_with_base`], [`DynChain::try_with_tool`].
/// - Forward kinematics: [`DynChain::fk`], [`DynChain::fk_matrix`], [`DynChain::fk_batch`], [`DynChain::link_frames`],
///   [`DynChain::link_frames_into`], [`DynChain::transform_point`].
/// - Jacobians: [`DynChain::jacobian`], [`DynChain::jacobian_into`], [`DynChain::jacobian_batch`],
///   [`DynChain::jacobian_in_tool_frame`], [`DynChain::manipulability`].
/// - Limits and size: [`DynChain::dof`], [`DynChain::joints`], [`DynChain::within_limits`],
///   [`DynChain::clamp_to_limits`], [`DynChain::limit_centres`], [`DynChain::reach_bound`].
///
/// ```
/// use kin_core::{Chain, DynChain, Joint, KinError};
///
/// // Rows read at run time (here: the lab report's excavator), any count from 1 to 12.
/// let rows = vec![
///     Joint::revolute(0.0, 0.0, 1.0, 0.0),
///     Joint::revolute(-0.3, std::f64::consts::FRAC_PI_2, 0.0, 0.0),
///     Joint::revolute(-3.0, 0.0, 0.0, 0.0),
///     Joint::revolute(-2.0, 0.0, 0.0, 0.0),
/// ];
/// let arm = DynChain::new(&rows)?.with_tool(nalgebra::Translation3::new(-0.5, 0.0, 0.0).into());
/// assert_eq!(arm.dof(), 4);
/// let q = [0.0, -std::f64::consts::FRAC_PI_4, std::f64::consts::FRAC_PI_4, 0.0];
/// let tip = arm.fk(&q)?.translation.vector;
/// assert!((tip - nalgebra::Vector3::new(-4.9213, 0.0, 3.1213)).norm() < 1e-4);
/// assert_eq!(arm.fk(&q[..3]), Err(KinError::LengthMismatch { what: "q", expected: 4, found: 3 }));
///
/// // Back to the sized chain, and forth.
/// let sized: Chain<f64, 4> = arm.clone().try_into()?;
/// assert_eq!(DynChain::from(sized), arm);
/// # Ok::<(), KinError>(())
/// ```
#[derive(Debug, Clone)]
#[allow(missing_docs)] // Variant `DofK` holds the chain of K joints.
pub enum DynChain<T> {
    Dof1(Chain<T, 1>),
    Dof2(Chain<T, 2>),
    Dof3(Chain<T, 3>),
    Dof4(Chain<T, 4>),
    Dof5(Chain<T, 5>),
    Dof6(Chain<T, 6>),
    Dof7(Chain<T, 7>),
    Dof8(Chain<T, 8>),
    Dof9(Chain<T, 9>),
    Dof10(Chain<T, 10>),
    Dof11(Chain<T, 11>),
    Dof12(Chain<T, 12>),
}

/// Chains are equal when their joints, base and tool are, as for [`Chain`].
impl<T: RealField + Copy> PartialEq for DynChain<T> {
    fn eq(&self, other: &Self) -> bool {
        self.joints() == other.joints() && self.base() == other.base() && self.tool() == other.tool()
    }
}

/// Evaluates `$body` with `$c` bound to the sized chain inside a [`DynChain`] (by reference when the
/// scrutinee is a reference): one arm for every size, each compiled for its own `N`.
///
/// ```
/// use kin_core::{Chain, DynChain, with_chain};
///
/// fn joint_count<T, const N: usize>(_: &Chain<T, N>) -> usize {
///     N
/// }
/// let arm = DynChain::from(kin_core::Chain::<f64, 2>::new([kin_core::Joint::revolute(0.0, 0.0, 0.0, 0.0); 2])?);
/// assert_eq!(with_chain!(&arm, c => joint_count(c)), 2);
/// # Ok::<(), kin_core::KinError>(())
/// ```
#[macro_export]
macro_rules! with_chain {
    ($chain:expr, $c:ident => $body:expr) => {
        match $chain {
            $crate::DynChain::Dof1($c) => $body,
            $crate::DynChain::Dof2($c) => $body,
            $crate::DynChain::Dof3($c) => $body,
            $crate::DynChain::Dof4($c) => $body,
            $crate::DynChain::Dof5($c) => $body,
            $crate::DynChain::Dof6($c) => $body,
            $crate::DynChain::Dof7($c) => $body,
            $crate::DynChain::Dof8($c) => $body,
            $crate::DynChain::Dof9($c) => $body,
            $crate::DynChain::Dof10($c) => $body,
            $crate::DynChain::Dof11($c) => $body,
            $crate::DynChain::Dof12($c) => $body,
        }
    };
}

/// Evaluates `$body` with a `const $N: usize` equal to the run-time count `$n`, for every count from 1
/// to [`MAX_DOF`]; `$otherwise` for any other count.
///
/// ```
/// use kin_core::{Chain, DynChain, Joint, with_dof};
///
/// let n = 3; // e.g. read from a file
/// let chain: Option<DynChain<f64>> = with_dof!(n, N => {
///     Chain::<f64, N>::new([Joint::revolute(1.0, 0.0, 0.0, 0.0); N]).ok().map(DynChain::from)
/// }, _ => None);
/// assert_eq!(chain.map(|c| c.dof()), Some(3));
/// ```
#[macro_export]
macro_rules! with_dof {
    ($n:expr, $N:ident => $body:expr, _ => $otherwise:expr) => {
        match $n {
            1 => {
                const $N: usize = 1;
                $body
            }
            2 => {
                const $N: usize = 2;
                $body
            }
            3 => {
                const $N: usize = 3;
                $body
            }
            4 => {
                const $N: usize = 4;
                $body
            }
            5 => {
                const $N: usize = 5;
                $body
            }
            6 => {
                const $N: usize = 6;
                $body
            }
            7 => {
                const $N: usize = 7;
                $body
            }
            8 => {
                const $N: usize = 8;
                $body
            }
            9 => {
                const $N: usize = 9;
                $body
            }
            10 => {
                const $N: usize = 10;
                $body
            }
            11 => {
                const $N: usize = 11;
                $body
            }
            12 => {
                const $N: usize = 12;
                $body
            }
            _ => $otherwise,
        }
    };
}

/// Wraps a chain of one of the supported sizes in its variant.
trait Wrap<T> {
    fn wrap(self) -> DynChain<T>;
}

macro_rules! wrap {
    ($($variant:ident $n:literal),*) => {$(
        impl<T> Wrap<T> for Chain<T, $n> {
            fn wrap(self) -> DynChain<T> {
                DynChain::$variant(self)
            }
        }
    )*};
}

wrap!(Dof1 1, Dof2 2, Dof3 3, Dof4 4, Dof5 5, Dof6 6, Dof7 7, Dof8 8, Dof9 9, Dof10 10, Dof11 11, Dof12 12);

/// The same chain typed with `M` joints, if `M == N`.
fn resize<T: RealField + Copy, const N: usize, const M: usize>(chain: &Chain<T, N>) -> Option<Chain<T, M>> {
    Some(Chain {
        joints: chain.joints.as_slice().try_into().ok()?,
        alpha_cs: chain.alpha_cs.as_slice().try_into().ok()?,
        base: chain.base,
        tool: chain.tool,
        base_rot: chain.base_rot,
        tool_rot: chain.tool_rot,
    })
}

/// Any `Chain<T, N>` with `1 <= N <= MAX_DOF`; another `N` does not compile.
impl<T: RealField + Copy, const N: usize> From<Chain<T, N>> for DynChain<T> {
    fn from(chain: Chain<T, N>) -> Self {
        const { assert!(N >= 1 && N <= MAX_DOF, "a DynChain holds 1 to MAX_DOF (12) joints") };
        with_dof!(N, M => match resize::<T, N, M>(&chain) {
            Some(c) => c.wrap(),
            None => unreachable!("M == N in this arm"),
        }, _ => unreachable!("N is checked at compile time"))
    }
}

/// The sized chain, or [`KinError::LengthMismatch`] (`what: "joints"`) if the count is not `N`.
impl<T: RealField + Copy, const N: usize> TryFrom<DynChain<T>> for Chain<T, N> {
    type Error = KinError;

    fn try_from(chain: DynChain<T>) -> Result<Self, KinError> {
        with_chain!(&chain, c => resize(c)).ok_or(KinError::LengthMismatch {
            what: "joints",
            expected: N,
            found: chain.dof(),
        })
    }
}

/// `values` as a vector of `N`, or [`KinError::LengthMismatch`] naming `what`.
#[inline(always)]
fn vector<T: RealField + Copy, const N: usize>(what: &'static str, values: &[T]) -> Result<SVector<T, N>, KinError> {
    if values.len() == N {
        Ok(SVector::from_column_slice(values))
    } else {
        Err(KinError::LengthMismatch { what, expected: N, found: values.len() })
    }
}

/// [`DynChain::fk_batch`] on the sized chain, through a stack buffer of 64 configurations.
fn fk_batch_sized<T: RealField + Copy, const N: usize>(
    chain: &Chain<T, N>,
    qs: &[T],
    out: &mut [IsometryMatrix3<T>],
) -> Result<(), KinError> {
    const CHUNK: usize = 64;
    check_len("qs", out.len() * N, qs.len())?;
    let mut buffer = [SVector::<T, N>::zeros(); CHUNK];
    for (values, poses) in qs.chunks(CHUNK * N).zip(out.chunks_mut(CHUNK)) {
        for (slot, q) in buffer.iter_mut().zip(values.chunks_exact(N)) {
            *slot = SVector::from_column_slice(q);
        }
        chain.fk_batch(&buffer[..poses.len()], poses)?;
    }
    Ok(())
}

fn jacobian_batch_sized<T: RealField + Copy, const N: usize>(
    chain: &Chain<T, N>,
    qs: &[T],
    out: &mut [T],
) -> Result<(), KinError> {
    const CHUNK: usize = 64;
    let m = qs.len() / N;
    check_len("qs", m * N, qs.len())?;
    check_len("out", m * 6 * N, out.len())?;
    let mut buffer = [SVector::<T, N>::zeros(); CHUNK];
    let mut js = [SMatrix::<T, 6, N>::zeros(); CHUNK];
    for (values, slots) in qs.chunks(CHUNK * N).zip(out.chunks_mut(CHUNK * 6 * N)) {
        let count = values.len() / N;
        for (slot, q) in buffer.iter_mut().zip(values.chunks_exact(N)) {
            *slot = SVector::from_column_slice(q);
        }
        chain.jacobian_batch(&buffer[..count], &mut js[..count])?;
        for (slot, j) in slots.chunks_exact_mut(6 * N).zip(&js[..count]) {
            for (r, row) in slot.chunks_exact_mut(N).enumerate() {
                for (c, x) in row.iter_mut().enumerate() {
                    *x = j[(r, c)];
                }
            }
        }
    }
    Ok(())
}

fn check_len(what: &'static str, expected: usize, found: usize) -> Result<(), KinError> {
    if expected == found { Ok(()) } else { Err(KinError::LengthMismatch { what, expected, found }) }
}

impl<T: RealField + Copy> DynChain<T> {
    /// A chain of the given joints (1 to [`MAX_DOF`]), base and tool the identity: [`Chain::new`] for a
    /// run-time count.
    ///
    /// # Errors
    /// [`KinError::UnsupportedDof`] for no joints or more than [`MAX_DOF`], and the errors of
    /// [`Chain::new`] (naming the first offending joint).
    ///
    /// ```
    /// use kin_core::{DynChain, Joint, KinError};
    ///
    /// assert_eq!(DynChain::<f64>::new(&[]), Err(KinError::UnsupportedDof { found: 0 }));
    /// let bad = [Joint::revolute(0.0, 0.0, 0.0, 0.0), Joint::revolute(f64::NAN, 0.0, 0.0, 0.0)];
    /// assert_eq!(DynChain::new(&bad), Err(KinError::NonFiniteParameter { joint: 1, parameter: "a" }));
    /// ```
    pub fn new(joints: &[Joint<T>]) -> Result<Self, KinError> {
        with_dof!(joints.len(), N => {
            let rows: [Joint<T>; N] = core::array::from_fn(|i| joints[i]);
            Chain::new(rows).map(DynChain::from)
        }, _ => Err(KinError::UnsupportedDof { found: joints.len() }))
    }

    /// [`Chain::with_base`]: the same chain with its base frame (frame {0} in the world) replaced.
    pub fn with_base(self, base: Isometry3<T>) -> Self {
        with_chain!(self, c => c.with_base(base).into())
    }

    /// [`Chain::with_tool`]: the same chain with its tool frame (the tool in frame {N}) replaced.
    pub fn with_tool(self, tool: Isometry3<T>) -> Self {
        with_chain!(self, c => c.with_tool(tool).into())
    }

    /// [`Chain::try_with_base`].
    ///
    /// # Errors
    /// [`KinError::NonFiniteTransform`] naming `"base"`.
    pub fn try_with_base(self, base: Isometry3<T>) -> Result<Self, KinError> {
        with_chain!(self, c => c.try_with_base(base).map(DynChain::from))
    }

    /// [`Chain::try_with_tool`].
    ///
    /// # Errors
    /// [`KinError::NonFiniteTransform`] naming `"tool"`.
    pub fn try_with_tool(self, tool: Isometry3<T>) -> Result<Self, KinError> {
        with_chain!(self, c => c.try_with_tool(tool).map(DynChain::from))
    }

    /// The number of joints.
    pub fn dof(&self) -> usize {
        with_chain!(self, c => c.dof())
    }

    /// The joints, in chain order.
    pub fn joints(&self) -> &[Joint<T>] {
        with_chain!(self, c => c.joints().as_slice())
    }

    /// The pose of frame {0} in the world.
    pub fn base(&self) -> &Isometry3<T> {
        with_chain!(self, c => c.base())
    }

    /// The pose of the tool in frame {N}.
    pub fn tool(&self) -> &Isometry3<T> {
        with_chain!(self, c => c.tool())
    }

    /// [`Chain::fk`]: the tool pose in the world. Allocates nothing; a non-finite joint value gives a
    /// non-finite pose.
    ///
    /// # Errors
    /// [`KinError::LengthMismatch`] (`"q"`) unless `q.len() == self.dof()`.
    pub fn fk(&self, q: &[T]) -> Result<Isometry3<T>, KinError> {
        with_chain!(self, c => Ok(c.fk(&vector("q", q)?)))
    }

    /// [`Chain::fk_matrix`]: the tool pose with its rotation as a matrix.
    ///
    /// # Errors
    /// As [`DynChain::fk`].
    pub fn fk_matrix(&self, q: &[T]) -> Result<IsometryMatrix3<T>, KinError> {
        with_chain!(self, c => Ok(c.fk_matrix(&vector("q", q)?)))
    }

    /// [`Chain::fk_batch`]: the tool poses of many configurations at once, on SIMD lanes. `qs` holds
    /// them one after another, `dof` values each (the layout of a row-major `(m, dof)` array), and
    /// `out[k]` receives the pose of configuration `k`, equal to [`DynChain::fk_matrix`] to rounding
    /// (1e-12 m in `f64`). Allocates nothing: configurations go through the sized chain 64 at a time,
    /// from a buffer on the stack. A non-finite value spoils only its own pose.
    ///
    /// # Errors
    /// [`KinError::LengthMismatch`] naming `"qs"` (not a whole number of configurations, or not one per
    /// pose in `out`); nothing is written then.
    ///
    /// ```
    /// use kin_core::DynChain;
    /// use nalgebra::IsometryMatrix3;
    ///
    /// let arm = DynChain::from(kin_core::Chain::<f64, 2>::new([kin_core::Joint::revolute(1.0, 0.0, 0.0, 0.0); 2])?);
    /// let qs = [0.0, 0.0, 0.5, -0.5, 1.0, 0.2]; // three configurations
    /// let mut poses = [IsometryMatrix3::identity(); 3];
    /// arm.fk_batch(&qs, &mut poses)?;
    /// assert!((poses[1].to_homogeneous() - arm.fk_matrix(&qs[2..4])?.to_homogeneous()).abs().max() < 1e-12);
    /// assert!(arm.fk_batch(&qs[..5], &mut poses).is_err());
    /// # Ok::<(), kin_core::KinError>(())
    /// ```
    pub fn fk_batch(&self, qs: &[T], out: &mut [IsometryMatrix3<T>]) -> Result<(), KinError> {
        with_chain!(self, c => fk_batch_sized(c, qs, out))
    }

    /// [`Chain::jacobian_batch`]: the world-frame Jacobians of many configurations at once, on SIMD
    /// lanes. `qs` holds the configurations one after another (`dof` values each), and `out` receives
    /// their Jacobians one after another, each `6 * dof` values row by row (rows `vx, vy, vz, wx, wy,
    /// wz`): the layouts of row-major `(m, dof)` and `(m, 6, dof)` arrays. Each equals
    /// [`DynChain::jacobian`] to rounding. Allocates nothing (64 configurations at a time, through
    /// buffers on the stack). A non-finite value spoils only its own Jacobian.
    ///
    /// # Errors
    /// [`KinError::LengthMismatch`] naming `"qs"` (not a whole number of configurations) or `"out"`
    /// (not `6 * dof` values per configuration); nothing is written then.
    ///
    /// ```
    /// use kin_core::DynChain;
    ///
    /// let arm = DynChain::from(kin_core::Chain::<f64, 2>::new([kin_core::Joint::revolute(1.0, 0.0, 0.0, 0.0); 2])?);
    /// let qs = [0.0, 0.0, 0.5, -0.5, 1.0, 0.2]; // three configurations
    /// let mut js = [0.0; 3 * 6 * 2];
    /// arm.jacobian_batch(&qs, &mut js)?;
    /// let j1 = arm.jacobian(&qs[2..4])?; // 6 x 2
    /// assert!((0..6).all(|r| (0..2).all(|c| (js[12 + 2 * r + c] - j1[(r, c)]).abs() < 1e-12)));
    /// assert!(arm.jacobian_batch(&qs, &mut js[..30]).is_err());
    /// # Ok::<(), kin_core::KinError>(())
    /// ```
    pub fn jacobian_batch(&self, qs: &[T], out: &mut [T]) -> Result<(), KinError> {
        with_chain!(self, c => jacobian_batch_sized(c, qs, out))
    }

    /// [`Chain::link_frames`]: element i is the world pose of frame {i+1} (the tool not applied).
    ///
    /// # Errors
    /// As [`DynChain::fk`].
    pub fn link_frames(&self, q: &[T]) -> Result<Vec<Isometry3<T>>, KinError> {
        with_chain!(self, c => Ok(c.link_frames(&vector("q", q)?).to_vec()))
    }

    /// [`DynChain::link_frames`] written into `out`, which must hold `dof` frames; allocates nothing.
    ///
    /// # Errors
    /// [`KinError::LengthMismatch`] naming `"q"` or `"out"`.
    ///
    /// ```
    /// use kin_core::DynChain;
    /// use nalgebra::IsometryMatrix3;
    ///
    /// let arm = DynChain::from(kin_core::Chain::<f64, 2>::new([kin_core::Joint::revolute(1.0, 0.0, 0.0, 0.0); 2])?);
    /// let mut frames = [IsometryMatrix3::identity(); 2];
    /// arm.link_frames_into(&[0.0, 0.0], &mut frames)?;
    /// assert_eq!(frames[1].translation.vector.x, 2.0);
    /// # Ok::<(), kin_core::KinError>(())
    /// ```
    pub fn link_frames_into(&self, q: &[T], out: &mut [IsometryMatrix3<T>]) -> Result<(), KinError> {
        with_chain!(self, c => {
            let q = vector("q", q)?;
            check_len("out", c.dof(), out.len())?;
            out.copy_from_slice(&c.link_frames_matrix(&q));
            Ok(())
        })
    }

    /// [`Chain::transform_point`]: a point given in frame {N}, in the world.
    ///
    /// # Errors
    /// As [`DynChain::fk`].
    pub fn transform_point(&self, q: &[T], point: &Point3<T>) -> Result<Point3<T>, KinError> {
        with_chain!(self, c => Ok(c.transform_point(&vector("q", q)?, point)))
    }

    /// [`Chain::jacobian`]: the 6 x dof world-frame geometric Jacobian of the tool origin, rows
    /// `(v_x, v_y, v_z, w_x, w_y, w_z)`, as a heap matrix ([`DynChain::jacobian_into`] writes into yours).
    ///
    /// # Errors
    /// As [`DynChain::fk`].
    ///
    /// ```
    /// use kin_core::DynChain;
    ///
    /// let arm = DynChain::from(kin_core::Chain::<f64, 1>::new([kin_core::Joint::revolute(0.0, 0.0, 0.0, 0.0)])?)
    ///     .with_tool(nalgebra::Translation3::new(2.0, 0.0, 0.0).into());
    /// let j = arm.jacobian(&[0.0])?;
    /// assert_eq!(j.shape(), (6, 1));
    /// assert_eq!(j.column(0).as_slice(), &[0.0, 2.0, 0.0, 0.0, 0.0, 1.0]);
    /// # Ok::<(), kin_core::KinError>(())
    /// ```
    pub fn jacobian(&self, q: &[T]) -> Result<DMatrix<T>, KinError> {
        with_chain!(self, c => Ok(DMatrix::from_column_slice(6, c.dof(), c.jacobian(&vector("q", q)?).as_slice())))
    }

    /// [`DynChain::jacobian`] written into a 6 x dof matrix of yours: a `DMatrix`, or a view of any
    /// strides into your buffer (so a row-major buffer fits as well as nalgebra's column-major one);
    /// allocates nothing.
    ///
    /// # Errors
    /// [`KinError::LengthMismatch`] naming `"q"`, `"out rows"` (not 6) or `"out columns"` (not dof).
    ///
    /// ```
    /// use kin_core::DynChain;
    /// use nalgebra::{Dyn, MatrixViewMut};
    ///
    /// let arm = DynChain::from(kin_core::Chain::<f64, 2>::new([kin_core::Joint::revolute(1.0, 0.0, 0.0, 0.0); 2])?);
    /// // A row-major 6 x 2 buffer: row stride 2, column stride 1.
    /// let mut buffer = [0.0; 12];
    /// let mut view = MatrixViewMut::from_slice_with_strides_generic(&mut buffer, Dyn(6), Dyn(2), Dyn(2), Dyn(1));
    /// arm.jacobian_into(&[0.0, 0.0], &mut view)?;
    /// assert_eq!(&buffer[10..], &[1.0, 1.0]); // row w_z: both joints turn about z
    /// # Ok::<(), kin_core::KinError>(())
    /// ```
    pub fn jacobian_into<S: StorageMut<T, Dyn, Dyn>>(
        &self,
        q: &[T],
        out: &mut Matrix<T, Dyn, Dyn, S>,
    ) -> Result<(), KinError> {
        with_chain!(self, c => {
            let q = vector("q", q)?;
            check_len("out rows", 6, out.nrows())?;
            check_len("out columns", c.dof(), out.ncols())?;
            let j = c.jacobian(&q);
            for (mut to, from) in out.column_iter_mut().zip(j.column_iter()) {
                for r in 0..6 {
                    to[r] = from[r];
                }
            }
            Ok(())
        })
    }

    /// [`Chain::jacobian_in_tool_frame`]: the Jacobian of the tool origin in the tool frame.
    ///
    /// # Errors
    /// As [`DynChain::fk`].
    pub fn jacobian_in_tool_frame(&self, q: &[T]) -> Result<DMatrix<T>, KinError> {
        with_chain!(self, c => {
            let j = c.jacobian_in_tool_frame(&vector("q", q)?);
            Ok(DMatrix::from_column_slice(6, c.dof(), j.as_slice()))
        })
    }

    /// [`Chain::manipulability`]: Yoshikawa's manipulability of the tool.
    ///
    /// # Errors
    /// As [`DynChain::fk`].
    pub fn manipulability(&self, q: &[T]) -> Result<T, KinError> {
        with_chain!(self, c => Ok(c.manipulability(&vector("q", q)?)))
    }

    /// [`Chain::within_limits`].
    ///
    /// # Errors
    /// As [`DynChain::fk`].
    pub fn within_limits(&self, q: &[T]) -> Result<bool, KinError> {
        with_chain!(self, c => Ok(c.within_limits(&vector("q", q)?)))
    }

    /// [`Chain::clamp_to_limits`].
    ///
    /// # Errors
    /// As [`DynChain::fk`].
    pub fn clamp_to_limits(&self, q: &[T]) -> Result<Vec<T>, KinError> {
        with_chain!(self, c => Ok(c.clamp_to_limits(&vector("q", q)?).as_slice().to_vec()))
    }

    /// [`Chain::limit_centres`]: the centre of every joint's range (continuous joints: 0).
    pub fn limit_centres(&self) -> Vec<T> {
        with_chain!(self, c => c.limit_centres().as_slice().to_vec())
    }

    /// [`Chain::reach_bound`].
    pub fn reach_bound(&self) -> Option<T> {
        with_chain!(self, c => c.reach_bound())
    }
}
