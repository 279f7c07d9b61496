//! Many configurations at once: forward kinematics and Jacobians on SIMD lanes.
//!
//! The batch functions cut the configurations into chunks of `W` (one configuration per lane of a
//! register, see `lanes.rs`), transpose each chunk's joint values into one register per joint, walk
//! the chain once per chunk, and transpose the results back into each configuration's own slot. The
//! last, partial chunk is padded with zero configurations whose results are thrown away, so any
//! length works with the same code. For `f64` and `f32` the lane code is compiled for AVX-512, for
//! AVX2 with FMA, for SSE4.2 and as plain scalar code, and the best one the CPU has is picked at run
//! time (the `pulp` crate's detection: `std`'s, or `cpuid` without `std`). Other scalar types (dual
//! numbers) run the scalar functions in a loop.

// Lane loops index several arrays by the same lane number, the form the vectoriser handles best.
#![allow(clippy::needless_range_loop)]

use core::any::TypeId;

use nalgebra::{IsometryMatrix3, Matrix3, RealField, Rotation3, SMatrix, SVector, Translation3};

use crate::lanes::{Isa, Kernel, LaneFloat, Lanes, MAX_W, sin_cos};
use crate::{Chain, JointKind, KinError};

/// The chain's constants in the lane scalar.
struct Params<F, const N: usize> {
    ca: [F; N],
    sa: [F; N],
    a: [F; N],
    d: [F; N],
    theta: [F; N],
    revolute: [bool; N],
    /// Columns of the base rotation, and the base origin.
    base_r: [[F; 3]; 3],
    base_p: [F; 3],
    /// `tool_r[j][i]` is entry `(i, j)` of the tool rotation.
    tool_r: [[F; 3]; 3],
    tool_p: [F; 3],
}

impl<F: LaneFloat, const N: usize> Params<F, N> {
    fn new<T: RealField + Copy>(chain: &Chain<T, N>) -> Self {
        let f = |x: T| F::from_real(x);
        let col = |m: &Matrix3<T>, j: usize| [f(m[(0, j)]), f(m[(1, j)]), f(m[(2, j)])];
        let v = |p: &nalgebra::Vector3<T>| [f(p.x), f(p.y), f(p.z)];
        Params {
            ca: chain.alpha_cs.map(|(c, _)| f(c)),
            sa: chain.alpha_cs.map(|(_, s)| f(s)),
            a: chain.joints.map(|j| f(j.a())),
            d: chain.joints.map(|j| f(j.d())),
            theta: chain.joints.map(|j| f(j.theta())),
            revolute: chain.joints.map(|j| j.kind() == JointKind::Revolute),
            base_r: [col(&chain.base_rot, 0), col(&chain.base_rot, 1), col(&chain.base_rot, 2)],
            base_p: v(&chain.base.translation.vector),
            tool_r: [col(&chain.tool_rot, 0), col(&chain.tool_rot, 1), col(&chain.tool_rot, 2)],
            tool_p: v(&chain.tool.translation.vector),
        }
    }
}

/// A 3-vector of lanes.
#[derive(Clone, Copy)]
struct V3<V> {
    x: V,
    y: V,
    z: V,
}

impl<V: Copy> V3<V> {
    #[inline(always)]
    fn splat<X: Lanes<V = V>>(x: X, v: [X::F; 3]) -> Self {
        V3 { x: x.splat(v[0]), y: x.splat(v[1]), z: x.splat(v[2]) }
    }
    #[inline(always)]
    fn zero<X: Lanes<V = V>>(x: X) -> Self {
        let z = x.splat(X::F::ZERO);
        V3 { x: z, y: z, z }
    }
    #[inline(always)]
    fn sub<X: Lanes<V = V>>(self, x: X, o: Self) -> Self {
        V3 { x: x.sub(self.x, o.x), y: x.sub(self.y, o.y), z: x.sub(self.z, o.z) }
    }
    /// `self * s + o`, one value `s` per lane.
    #[inline(always)]
    fn mul_add<X: Lanes<V = V>>(self, x: X, s: V, o: Self) -> Self {
        V3 { x: x.mul_add(self.x, s, o.x), y: x.mul_add(self.y, s, o.y), z: x.mul_add(self.z, s, o.z) }
    }
    /// `o - self * s`.
    #[inline(always)]
    fn neg_mul_add<X: Lanes<V = V>>(self, x: X, s: V, o: Self) -> Self {
        V3 { x: x.neg_mul_add(self.x, s, o.x), y: x.neg_mul_add(self.y, s, o.y), z: x.neg_mul_add(self.z, s, o.z) }
    }
    #[inline(always)]
    fn scale<X: Lanes<V = V>>(self, x: X, s: V) -> Self {
        V3 { x: x.mul(self.x, s), y: x.mul(self.y, s), z: x.mul(self.z, s) }
    }
    #[inline(always)]
    fn cross<X: Lanes<V = V>>(self, x: X, b: Self) -> Self {
        V3 {
            x: x.neg_mul_add(self.z, b.y, x.mul(self.y, b.z)),
            y: x.neg_mul_add(self.x, b.z, x.mul(self.z, b.x)),
            z: x.neg_mul_add(self.y, b.x, x.mul(self.x, b.y)),
        }
    }
    /// Stores the components to rows `k..k + 3` of `b`.
    #[inline(always)]
    fn store<X: Lanes<V = V>>(self, x: X, b: &mut [[X::F; MAX_W]], k: usize) {
        x.store(self.x, &mut b[k]);
        x.store(self.y, &mut b[k + 1]);
        x.store(self.z, &mut b[k + 2]);
    }
}

/// A frame per lane: the rotation's columns and the origin.
#[derive(Clone, Copy)]
struct Frame<V> {
    x: V3<V>,
    y: V3<V>,
    z: V3<V>,
    p: V3<V>,
}

impl<V: Copy> Frame<V> {
    /// The rotation times a constant vector, plus `o`.
    #[inline(always)]
    fn rotate_add<X: Lanes<V = V>>(&self, x: X, c: [X::F; 3], o: V3<V>) -> V3<V> {
        let (c0, c1, c2) = (x.splat(c[0]), x.splat(c[1]), x.splat(c[2]));
        self.z.mul_add(x, c2, self.y.mul_add(x, c1, self.x.mul_add(x, c0, o)))
    }

    /// Stores the frame to the rows of `b`: the columns x, y, z of the rotation, then the origin.
    #[inline(always)]
    fn store<X: Lanes<V = V>>(&self, x: X, b: &mut [[X::F; MAX_W]; 12]) {
        self.x.store(x, b, 0);
        self.y.store(x, b, 3);
        self.z.store(x, b, 6);
        self.p.store(x, b, 9);
    }
}

/// Where the walk puts each frame's axis and origin: nowhere (FK), or the arrays of a Jacobian.
trait Record<V> {
    fn record(&mut self, i: usize, f: &Frame<V>);
}

impl<V> Record<V> for () {
    #[inline(always)]
    fn record(&mut self, _: usize, _: &Frame<V>) {}
}

/// The axes `z[i]` and origins `o[i]` of the frames {i+1}.
struct Axes<V, const N: usize> {
    z: [V3<V>; N],
    o: [V3<V>; N],
}

impl<V: Copy, const N: usize> Record<V> for Axes<V, N> {
    #[inline(always)]
    fn record(&mut self, i: usize, f: &Frame<V>) {
        self.z[i] = f.z;
        self.o[i] = f.p;
    }
}

/// Every frame {i+1}, whole.
struct AllFrames<V, const N: usize>([Frame<V>; N]);

impl<V: Copy, const N: usize> Record<V> for AllFrames<V, N> {
    #[inline(always)]
    fn record(&mut self, i: usize, f: &Frame<V>) {
        self.0[i] = *f;
    }
}

/// The transposition buffers of one kernel call, reused from chunk to chunk (so that they are set to
/// zero once, not per chunk): one row of lanes per joint, per frame entry, per Jacobian entry.
struct Buffers<F, const N: usize> {
    q: [[F; MAX_W]; N],
    frame: [[F; MAX_W]; 12],
    columns: [[[F; MAX_W]; 6]; N],
}

impl<F: LaneFloat, const N: usize> Buffers<F, N> {
    #[inline(always)]
    fn new() -> Self {
        Buffers { q: [[F::ZERO; MAX_W]; N], frame: [[F::ZERO; MAX_W]; 12], columns: [[[F::ZERO; MAX_W]; 6]; N] }
    }

    /// Transposes up to `W` configurations into `q`, one row of lanes per joint. Lanes past
    /// `qs.len()` keep the previous chunk's values (zeros at first): a valid configuration whose
    /// results are thrown away.
    #[inline(always)]
    fn load<T: RealField + Copy>(&mut self, qs: &[SVector<T, N>]) {
        for (l, q) in qs.iter().enumerate() {
            for i in 0..N {
                self.q[i][l] = F::from_real(q[i]);
            }
        }
    }
}

/// The same walk as the scalar `Chain::walk`, on the lanes: returns frame {N}, and gives `rec` the
/// axis and origin of every frame {i+1}.
#[inline(always)]
fn walk<T: RealField + Copy, X: Lanes, R: Record<X::V>, const N: usize>(
    x: X,
    p: &Params<X::F, N>,
    qs: &[[X::F; MAX_W]; N],
    rec: &mut R,
) -> Frame<X::V> {
    let mut f = Frame {
        x: V3::splat(x, p.base_r[0]),
        y: V3::splat(x, p.base_r[1]),
        z: V3::splat(x, p.base_r[2]),
        p: V3::splat(x, p.base_p),
    };
    for i in 0..N {
        let q = x.load(&qs[i]);
        let (theta, d) = if p.revolute[i] {
            (x.add(x.splat(p.theta[i]), q), x.splat(p.d[i]))
        } else {
            (x.splat(p.theta[i]), x.add(x.splat(p.d[i]), q))
        };
        let (st, ct) = sin_cos::<T, X>(x, theta);
        let (ca, sa) = (x.splat(p.ca[i]), x.splat(p.sa[i]));
        // RotX(alpha): u = y ca + z sa, w = z ca - y sa; then RotZ(theta) and the offsets a, d.
        let u = f.z.mul_add(x, sa, f.y.scale(x, ca));
        let w = f.y.neg_mul_add(x, sa, f.z.scale(x, ca));
        let origin = w.mul_add(x, d, f.x.mul_add(x, x.splat(p.a[i]), f.p));
        f = Frame { x: u.mul_add(x, st, f.x.scale(x, ct)), y: f.x.neg_mul_add(x, st, u.scale(x, ct)), z: w, p: origin };
        rec.record(i, &f);
    }
    f
}

/// `last * tool`, lane by lane.
#[inline(always)]
fn tool_frame<X: Lanes, const N: usize>(x: X, p: &Params<X::F, N>, f: &Frame<X::V>) -> Frame<X::V> {
    let zero = V3::zero(x);
    Frame {
        x: f.rotate_add(x, p.tool_r[0], zero),
        y: f.rotate_add(x, p.tool_r[1], zero),
        z: f.rotate_add(x, p.tool_r[2], zero),
        p: f.rotate_add(x, p.tool_p, f.p),
    }
}

/// Writes the frames stored by [`Frame::store`] to `out`, one pose per lane.
#[inline(always)]
fn write_poses<T: RealField + Copy, F: LaneFloat>(b: &[[F; MAX_W]; 12], out: &mut [IsometryMatrix3<T>]) {
    for (l, o) in out.iter_mut().enumerate() {
        let mut v = [T::zero(); 12];
        for k in 0..12 {
            v[k] = b[k][l].to_real();
        }
        *o = IsometryMatrix3::from_parts(
            Translation3::new(v[9], v[10], v[11]),
            Rotation3::from_matrix_unchecked(Matrix3::new(v[0], v[3], v[6], v[1], v[4], v[7], v[2], v[5], v[8])),
        );
    }
}
/// Poses of up to `W` configurations.
#[inline(always)]
fn fk_chunk<T: RealField + Copy, X: Lanes, const N: usize>(
    x: X,
    p: &Params<X::F, N>,
    b: &mut Buffers<X::F, N>,
    qs: &[SVector<T, N>],
    out: &mut [IsometryMatrix3<T>],
) {
    b.load(qs);
    let tool = tool_frame(x, p, &walk::<T, X, (), N>(x, p, &b.q, &mut ()));
    tool.store(x, &mut b.frame);
    write_poses(&b.frame, out);
}

/// Jacobians (and, if asked, poses) of up to `W` configurations.
#[inline(always)]
fn jacobian_chunk<T: RealField + Copy, X: Lanes, const N: usize>(
    x: X,
    p: &Params<X::F, N>,
    (b, axes): (&mut Buffers<X::F, N>, &mut Axes<X::V, N>),
    qs: &[SVector<T, N>],
    poses: Option<&mut [IsometryMatrix3<T>]>,
    out: &mut [SMatrix<T, 6, N>],
) {
    b.load(qs);
    let tool = tool_frame(x, p, &walk::<T, X, _, N>(x, p, &b.q, axes));
    if let Some(poses) = poses {
        tool.store(x, &mut b.frame);
        write_poses(&b.frame, poses);
    }
    for i in 0..N {
        let (z, o) = (axes.z[i], axes.o[i]);
        let column = &mut b.columns[i];
        if p.revolute[i] {
            z.cross(x, tool.p.sub(x, o)).store(x, column, 0);
            z.store(x, column, 3);
        } else {
            z.store(x, column, 0);
            V3::zero(x).store(x, column, 3);
        }
    }
    // One Jacobian at a time, so that each is written front to back.
    for (l, j) in out.iter_mut().enumerate() {
        for i in 0..N {
            for r in 0..6 {
                j[(r, i)] = b.columns[i][r][l].to_real();
            }
        }
    }
}

/// Forward kinematics of every configuration, `W` at a time (the last group padded with zeros).
struct Fk<'a, T, F, const N: usize> {
    p: &'a Params<F, N>,
    qs: &'a [SVector<T, N>],
    out: &'a mut [IsometryMatrix3<T>],
}

impl<T: RealField + Copy, F: LaneFloat, const N: usize> Kernel for Fk<'_, T, F, N> {
    type F = F;
    type Output = ();
    #[inline(always)]
    fn run<X: Lanes<F = F>>(self, x: X) {
        let mut b = Buffers::new();
        for (q, o) in self.qs.chunks(X::W).zip(self.out.chunks_mut(X::W)) {
            fk_chunk(x, self.p, &mut b, q, o);
        }
    }
}

/// Jacobians (and poses, if given) of every configuration, `W` at a time.
struct Jacobians<'a, T, F, const N: usize> {
    p: &'a Params<F, N>,
    qs: &'a [SVector<T, N>],
    poses: Option<&'a mut [IsometryMatrix3<T>]>,
    out: &'a mut [SMatrix<T, 6, N>],
}

impl<T: RealField + Copy, F: LaneFloat, const N: usize> Kernel for Jacobians<'_, T, F, N> {
    type F = F;
    type Output = ();
    #[inline(always)]
    fn run<X: Lanes<F = F>>(self, x: X) {
        let (w, qs, out) = (X::W, self.qs, self.out);
        let (mut b, mut axes) = (Buffers::new(), Axes { z: [V3::zero(x); N], o: [V3::zero(x); N] });
        match self.poses {
            Some(poses) => {
                for ((q, j), pose) in qs.chunks(w).zip(out.chunks_mut(w)).zip(poses.chunks_mut(w)) {
                    jacobian_chunk(x, self.p, (&mut b, &mut axes), q, Some(pose), j);
                }
            }
            None => {
                for (q, j) in qs.chunks(w).zip(out.chunks_mut(w)) {
                    jacobian_chunk(x, self.p, (&mut b, &mut axes), q, None, j);
                }
            }
        }
    }
}

/// Every link frame of every configuration, `W` at a time.
struct LinkFrames<'a, T, F, const N: usize> {
    p: &'a Params<F, N>,
    qs: &'a [SVector<T, N>],
    out: &'a mut [[IsometryMatrix3<T>; N]],
}

impl<T: RealField + Copy, F: LaneFloat, const N: usize> Kernel for LinkFrames<'_, T, F, N> {
    type F = F;
    type Output = ();
    #[inline(always)]
    fn run<X: Lanes<F = F>>(self, x: X) {
        let mut b = Buffers::new();
        let zero = Frame { x: V3::zero(x), y: V3::zero(x), z: V3::zero(x), p: V3::zero(x) };
        let mut frames = AllFrames([zero; N]);
        for (q, o) in self.qs.chunks(X::W).zip(self.out.chunks_mut(X::W)) {
            b.load(q);
            walk::<T, X, _, N>(x, self.p, &b.q, &mut frames);
            for i in 0..N {
                frames.0[i].store(x, &mut b.frame);
                for (l, frames_l) in o.iter_mut().enumerate() {
                    let mut v = [T::zero(); 12];
                    for k in 0..12 {
                        v[k] = b.frame[k][l].to_real();
                    }
                    frames_l[i] = IsometryMatrix3::from_parts(
                        Translation3::new(v[9], v[10], v[11]),
                        Rotation3::from_matrix_unchecked(Matrix3::new(
                            v[0], v[3], v[6], v[1], v[4], v[7], v[2], v[5], v[8],
                        )),
                    );
                }
            }
        }
    }
}

/// Runs `k` on the best instruction set of the CPU.
fn dispatch<K: Kernel>(k: K) {
    // `Isa::best` is available, so `run` runs `k` (the scalar set is always available).
    let _ = Isa::best().run(k);
}

/// Which compiled version of the lane code [`Chain::fk_batch`] and [`Chain::jacobian_batch`] run on
/// this CPU for `f32` and `f64`: `"avx512"` (x86-64-v4: 8 `f64` or 16 `f32` configurations per
/// instruction, with FMA), `"avx2"` (x86-64-v3: 4 or 8, with FMA), `"sse4.2"` (x86-64-v2: 2 or 4) or
/// `"scalar"` (one configuration at a time: other targets, x86 CPUs without SSE4.2, and any CPU
/// when the environment variable `KIN_SCALAR` forces it: [`scalar_forced`](crate::scalar_forced)).
/// Detected from the CPU's features at run time (by `std`, or by `cpuid` without `std`).
///
/// ```
/// let isa = kin_core::batch_instruction_set();
/// assert!(["avx512", "avx2", "sse4.2", "scalar"].contains(&isa));
/// ```
pub fn batch_instruction_set() -> &'static str {
    Isa::best().name()
}

fn check_len(expected: usize, found: usize, what: &'static str) -> Result<(), KinError> {
    if expected == found { Ok(()) } else { Err(KinError::LengthMismatch { what, expected, found }) }
}

impl<T: RealField + Copy, const N: usize> Chain<T, N> {
    /// Forward kinematics of many configurations: `out[k] = self.fk_matrix(&qs[k])`, computed on SIMD
    /// lanes for `f32` and `f64`.
    ///
    /// Configurations are processed up to 16 at a time, one per vector lane, with the instruction set
    /// chosen at run time ([`batch_instruction_set`]); any length works (the last, partial group is
    /// padded). Each result equals [`Chain::fk_matrix`] to about 1e-15 relative to the chain's size in
    /// `f64` and 1e-6 in `f32`: the lanes compute the same products in the same order, fused into
    /// multiply-adds where the CPU has FMA, with their own `sin_cos` (within 2 ulp of the library's). Other scalar types (dual numbers) call
    /// [`Chain::fk_matrix`] in a loop. Allocates nothing. A configuration with a non-finite value
    /// gives a non-finite pose in its own slot only; the other results are unaffected.
    ///
    /// # Errors
    /// [`KinError::LengthMismatch`] with `what: "out"` if `out.len() != qs.len()`; `out` is then left
    /// unchanged.
    ///
    /// ```
    /// use kin_core::{Chain, Joint};
    /// use nalgebra::{IsometryMatrix3, SVector};
    ///
    /// let arm: Chain<f64, 2> =
    ///     Chain::new([Joint::revolute(0.0, 0.0, 0.5, 0.0), Joint::revolute(1.0, 0.3, 0.0, 0.0)])?;
    /// let qs: Vec<SVector<f64, 2>> = (0..11).map(|k| SVector::from([0.1 * k as f64, -0.2 * k as f64])).collect();
    /// let mut poses = vec![IsometryMatrix3::identity(); qs.len()];
    /// arm.fk_batch(&qs, &mut poses)?;
    /// for (q, pose) in qs.iter().zip(&poses) {
    ///     assert!((pose.to_homogeneous() - arm.fk_matrix(q).to_homogeneous()).abs().max() < 1e-14);
    /// }
    /// assert!(arm.fk_batch(&qs, &mut poses[..3]).is_err());
    /// # Ok::<(), kin_core::KinError>(())
    /// ```
    pub fn fk_batch(&self, qs: &[SVector<T, N>], out: &mut [IsometryMatrix3<T>]) -> Result<(), KinError> {
        check_len(qs.len(), out.len(), "out")?;
        if TypeId::of::<T>() == TypeId::of::<f64>() {
            dispatch(Fk { p: &Params::<f64, N>::new(self), qs, out });
        } else if TypeId::of::<T>() == TypeId::of::<f32>() {
            dispatch(Fk { p: &Params::<f32, N>::new(self), qs, out });
        } else {
            for (q, o) in qs.iter().zip(out.iter_mut()) {
                *o = self.fk_matrix(q);
            }
        }
        Ok(())
    }

    /// World-frame geometric Jacobians of many configurations: `out[k] = self.jacobian(&qs[k])`,
    /// computed on SIMD lanes for `f32` and `f64`.
    ///
    /// As [`Chain::fk_batch`]: any length, the instruction set chosen at run time, allocation-free,
    /// a non-finite configuration spoils only its own slot; each result equals [`Chain::jacobian`] to
    /// about 1e-15 relative to the chain's size in `f64` and 1e-6 in `f32`.
    ///
    /// # Errors
    /// [`KinError::LengthMismatch`] with `what: "out"` if `out.len() != qs.len()`.
    ///
    /// ```
    /// use kin_core::{Chain, Joint};
    /// use nalgebra::{SMatrix, SVector};
    ///
    /// let arm: Chain<f32, 2> =
    ///     Chain::new([Joint::revolute(0.0, 0.0, 0.5, 0.0), Joint::prismatic(1.0, 0.3, 0.2, 0.1)])?;
    /// let qs: Vec<SVector<f32, 2>> = (0..21).map(|k| SVector::from([0.1 * k as f32, 0.05 * k as f32])).collect();
    /// let mut js = vec![SMatrix::<f32, 6, 2>::zeros(); qs.len()];
    /// arm.jacobian_batch(&qs, &mut js)?;
    /// for (q, j) in qs.iter().zip(&js) {
    ///     assert!((j - arm.jacobian(q)).abs().max() < 1e-5);
    /// }
    /// # Ok::<(), kin_core::KinError>(())
    /// ```
    pub fn jacobian_batch(&self, qs: &[SVector<T, N>], out: &mut [SMatrix<T, 6, N>]) -> Result<(), KinError> {
        check_len(qs.len(), out.len(), "out")?;
        if TypeId::of::<T>() == TypeId::of::<f64>() {
            dispatch(Jacobians { p: &Params::<f64, N>::new(self), qs, poses: None, out });
        } else if TypeId::of::<T>() == TypeId::of::<f32>() {
            dispatch(Jacobians { p: &Params::<f32, N>::new(self), qs, poses: None, out });
        } else {
            for (q, o) in qs.iter().zip(out.iter_mut()) {
                *o = self.jacobian(q);
            }
        }
        Ok(())
    }

    /// Every link frame of many configurations: `out[k] = self.link_frames_matrix(&qs[k])`, computed
    /// on SIMD lanes for `f32` and `f64`.
    ///
    /// As [`Chain::fk_batch`]: any length, the instruction set chosen at run time, allocation-free, a
    /// non-finite configuration spoils only its own slot; each frame equals
    /// [`Chain::link_frames_matrix`]'s to about 1e-15 relative to the chain's size in `f64` and 1e-6
    /// in `f32`. Other scalar types call [`Chain::link_frames_matrix`] in a loop.
    ///
    /// # Errors
    /// [`KinError::LengthMismatch`] with `what: "out"` if `out.len() != qs.len()`; `out` is then left
    /// unchanged.
    ///
    /// ```
    /// use kin_core::{Chain, Joint};
    /// use nalgebra::{IsometryMatrix3, SVector};
    ///
    /// let arm: Chain<f64, 2> =
    ///     Chain::new([Joint::revolute(0.0, 0.0, 0.5, 0.0), Joint::revolute(1.0, 0.3, 0.0, 0.0)])?;
    /// let qs: Vec<SVector<f64, 2>> = (0..11).map(|k| SVector::from([0.1 * k as f64, -0.2 * k as f64])).collect();
    /// let mut frames = vec![[IsometryMatrix3::identity(); 2]; qs.len()];
    /// arm.link_frames_batch(&qs, &mut frames)?;
    /// for (q, f) in qs.iter().zip(&frames) {
    ///     for (a, b) in f.iter().zip(arm.link_frames_matrix(q)) {
    ///         assert!((a.to_homogeneous() - b.to_homogeneous()).abs().max() < 1e-14);
    ///     }
    /// }
    /// # Ok::<(), kin_core::KinError>(())
    /// ```
    pub fn link_frames_batch(&self, qs: &[SVector<T, N>], out: &mut [[IsometryMatrix3<T>; N]]) -> Result<(), KinError> {
        check_len(qs.len(), out.len(), "out")?;
        if TypeId::of::<T>() == TypeId::of::<f64>() {
            dispatch(LinkFrames { p: &Params::<f64, N>::new(self), qs, out });
        } else if TypeId::of::<T>() == TypeId::of::<f32>() {
            dispatch(LinkFrames { p: &Params::<f32, N>::new(self), qs, out });
        } else {
            for (q, o) in qs.iter().zip(out.iter_mut()) {
                *o = self.link_frames_matrix(q);
            }
        }
        Ok(())
    }

    /// Tool poses and world-frame Jacobians of many configurations from one pass:
    /// `(poses[k], jacobians[k]) = self.fk_and_jacobian(&qs[k])`. As [`Chain::jacobian_batch`].
    ///
    /// # Errors
    /// [`KinError::LengthMismatch`] with `what: "poses"` or `what: "jacobians"` if that slice's
    /// length differs from `qs.len()`; nothing is written then.
    ///
    /// ```
    /// use kin_core::{Chain, Joint};
    /// use nalgebra::{IsometryMatrix3, SMatrix, SVector};
    ///
    /// let arm: Chain<f64, 1> = Chain::new([Joint::revolute(0.0, 0.0, 0.0, 0.0)])?
    ///     .with_tool(nalgebra::Translation3::new(2.0, 0.0, 0.0).into());
    /// let qs = [SVector::from([0.0]), SVector::from([std::f64::consts::FRAC_PI_2])];
    /// let mut poses = [IsometryMatrix3::identity(); 2];
    /// let mut js = [SMatrix::<f64, 6, 1>::zeros(); 2];
    /// arm.fk_and_jacobian_batch(&qs, &mut poses, &mut js)?;
    /// assert!((poses[1].translation.vector - nalgebra::Vector3::new(0.0, 2.0, 0.0)).norm() < 1e-15);
    /// assert!((js[1][(0, 0)] + 2.0).abs() < 1e-15); // the tip moves along -x at 2 m/rad
    /// # Ok::<(), kin_core::KinError>(())
    /// ```
    pub fn fk_and_jacobian_batch(
        &self,
        qs: &[SVector<T, N>],
        poses: &mut [IsometryMatrix3<T>],
        jacobians: &mut [SMatrix<T, 6, N>],
    ) -> Result<(), KinError> {
        check_len(qs.len(), poses.len(), "poses")?;
        check_len(qs.len(), jacobians.len(), "jacobians")?;
        if TypeId::of::<T>() == TypeId::of::<f64>() {
            dispatch(Jacobians { p: &Params::<f64, N>::new(self), qs, poses: Some(poses), out: jacobians });
        } else if TypeId::of::<T>() == TypeId::of::<f32>() {
            dispatch(Jacobians { p: &Params::<f32, N>::new(self), qs, poses: Some(poses), out: jacobians });
        } else {
            for ((q, p), j) in qs.iter().zip(poses.iter_mut()).zip(jacobians.iter_mut()) {
                (*p, *j) = self.fk_and_jacobian(q);
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Joint;

    fn chain<T: RealField + Copy>() -> Chain<T, 3> {
        let c = |x: f64| nalgebra::convert::<f64, T>(x);
        Chain::new([
            Joint::revolute(c(0.1), c(0.4), c(0.3), c(0.2)),
            Joint::prismatic(c(-0.5), c(1.9), c(0.7), c(0.1)),
            Joint::revolute(c(0.8), c(-1.2), c(0.0), c(-0.4)),
        ])
        .unwrap()
        .with_base(nalgebra::convert(nalgebra::Isometry3::new(
            nalgebra::Vector3::new(0.1, 0.2, 0.3),
            nalgebra::Vector3::new(0.3, -0.2, 0.5),
        )))
        .with_tool(nalgebra::convert(nalgebra::Isometry3::new(
            nalgebra::Vector3::new(0.0, 0.0, 0.2),
            nalgebra::Vector3::new(0.1, 0.0, 0.0),
        )))
    }

    fn qs<T: RealField + Copy>(n: usize) -> Vec<SVector<T, 3>> {
        (0..n).map(|k| SVector::from_fn(|i, _| nalgebra::convert(((k * 3 + i * 7) % 23) as f64 * 0.4 - 4.4))).collect()
    }

    /// Every instruction set this CPU has, called directly (the batch functions pick the best; this
    /// runs the others' lane code too), on lengths around their register widths.
    fn every_isa<T: RealField + Copy, F: LaneFloat>(tol: f64) {
        let chain = chain::<T>();
        let p = Params::<F, 3>::new(&chain);
        let mut ran = 0;
        for isa in Isa::ALL {
            for n in [0, 1, 2, 3, 4, 5, 7, 8, 9, 15, 16, 17, 50] {
                let q = qs::<T>(n);
                let mut poses = vec![IsometryMatrix3::identity(); n];
                let mut js = vec![SMatrix::zeros(); n];
                let mut both = (vec![IsometryMatrix3::identity(); n], vec![SMatrix::zeros(); n]);
                if isa.run(Fk { p: &p, qs: &q, out: &mut poses }).is_none() {
                    continue;
                }
                ran += 1;
                let _ = isa.run(Jacobians { p: &p, qs: &q, poses: None, out: &mut js });
                let mut frames = vec![[IsometryMatrix3::identity(); 3]; n];
                let _ = isa.run(LinkFrames { p: &p, qs: &q, out: &mut frames });
                for k in 0..n {
                    for (a, b) in frames[k].iter().zip(chain.link_frames_matrix(&q[k])) {
                        let d = (a.to_homogeneous() - b.to_homogeneous()).abs().max();
                        assert!(crate::chain::to_f64(d) < tol, "{isa:?}, n {n}, k {k}: link frames");
                    }
                }
                let _ = isa.run(Jacobians { p: &p, qs: &q, poses: Some(&mut both.0), out: &mut both.1 });
                for k in 0..n {
                    let (rp, rj) = chain.fk_and_jacobian(&q[k]);
                    let dp = (poses[k].to_homogeneous() - rp.to_homogeneous()).abs().max();
                    let dj = (js[k] - rj).abs().max();
                    let ok = crate::chain::to_f64(dp) < tol && crate::chain::to_f64(dj) < tol;
                    assert!(ok, "{isa:?}, n {n}, k {k}");
                    assert_eq!((both.0[k], both.1[k]), (poses[k], js[k]));
                }
            }
        }
        assert!(ran > 0);
    }

    #[test]
    fn every_instruction_set_matches_the_scalar_functions() {
        every_isa::<f64, f64>(1e-12);
        every_isa::<f32, f32>(1e-5);
    }
}
