//! Many configurations at once: forward kinematics and Jacobians on SIMD lanes.
//!
//! The batch functions cut the configurations into chunks of `W` (one configuration per lane, see
//! `lanes.rs`), walk the chain once per chunk, and write each configuration's result to its own slot.
//! The last, partial chunk is padded with zero configurations whose results are thrown away, so any
//! length works with the same code. For `f64` and `f32` the lane code is compiled for AVX-512, for
//! AVX2 with FMA and for the baseline of the target (SSE2 on x86-64, NEON on AArch64), and the best
//! one the CPU has is picked at run time by the `multiversion` crate (with the `std` feature; without
//! it the choice is made when compiling, from the enabled target features). Other scalar types (dual
//! numbers) run the scalar functions in a loop.

// Lane loops index several arrays by the same lane number, the form the vectoriser handles best.
#![allow(clippy::needless_range_loop)]

use core::any::TypeId;

use multiversion::multiversion;
use multiversion::target::match_target;
use nalgebra::{IsometryMatrix3, Matrix3, RealField, Rotation3, SMatrix, SVector, Translation3};

use crate::lanes::{L, LaneFloat, sin_cos};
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
struct V3<F, const W: usize> {
    x: L<F, W>,
    y: L<F, W>,
    z: L<F, W>,
}

impl<F: LaneFloat, const W: usize> V3<F, W> {
    #[inline(always)]
    fn splat(v: [F; 3]) -> Self {
        V3 { x: L::splat(v[0]), y: L::splat(v[1]), z: L::splat(v[2]) }
    }
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        V3 { x: self.x + o.x, y: self.y + o.y, z: self.z + o.z }
    }
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        V3 { x: self.x - o.x, y: self.y - o.y, z: self.z - o.z }
    }
    /// Times one value per lane.
    #[inline(always)]
    fn scale(self, s: L<F, W>) -> Self {
        V3 { x: self.x * s, y: self.y * s, z: self.z * s }
    }
    /// Times one constant.
    #[inline(always)]
    fn scale_c(self, s: F) -> Self {
        V3 { x: self.x * s, y: self.y * s, z: self.z * s }
    }
    #[inline(always)]
    fn cross(self, b: Self) -> Self {
        V3 { x: self.y * b.z - self.z * b.y, y: self.z * b.x - self.x * b.z, z: self.x * b.y - self.y * b.x }
    }
    #[inline(always)]
    fn get<T: RealField + Copy>(&self, l: usize) -> [T; 3] {
        [self.x.0[l].to_real(), self.y.0[l].to_real(), self.z.0[l].to_real()]
    }
}

/// A frame per lane: the rotation's columns and the origin.
#[derive(Clone, Copy)]
struct Frame<F, const W: usize> {
    x: V3<F, W>,
    y: V3<F, W>,
    z: V3<F, W>,
    p: V3<F, W>,
}

impl<F: LaneFloat, const W: usize> Frame<F, W> {
    /// The rotation times a constant vector.
    #[inline(always)]
    fn rotate(&self, c: [F; 3]) -> V3<F, W> {
        self.x.scale_c(c[0]).add(self.y.scale_c(c[1])).add(self.z.scale_c(c[2]))
    }

    /// The pose of lane `l` as an isometry.
    #[inline(always)]
    fn isometry<T: RealField + Copy>(&self, l: usize) -> IsometryMatrix3<T> {
        let [xx, xy, xz] = self.x.get::<T>(l);
        let [yx, yy, yz] = self.y.get::<T>(l);
        let [zx, zy, zz] = self.z.get::<T>(l);
        let [px, py, pz] = self.p.get::<T>(l);
        IsometryMatrix3::from_parts(
            Translation3::new(px, py, pz),
            Rotation3::from_matrix_unchecked(Matrix3::new(xx, yx, zx, xy, yy, zy, xz, yz, zz)),
        )
    }
}

/// The same walk as the scalar `Chain::walk`, on `W` configurations: returns frame {N}, and with
/// `RECORD` stores the axis `z[i]` and origin `o[i]` of every frame {i+1}. (No closures here or in
/// the other hot functions: a closure is compiled with the target features of the function that
/// defines it, so one that LLVM declines to inline would run without the clone's instructions.)
#[inline(always)]
fn walk<T: RealField + Copy, F: LaneFloat, const N: usize, const W: usize, const RECORD: bool>(
    p: &Params<F, N>,
    qs: &[SVector<T, N>; W],
    z: &mut [V3<F, W>; N],
    o: &mut [V3<F, W>; N],
) -> Frame<F, W> {
    let mut f = Frame {
        x: V3::splat(p.base_r[0]),
        y: V3::splat(p.base_r[1]),
        z: V3::splat(p.base_r[2]),
        p: V3::splat(p.base_p),
    };
    for i in 0..N {
        let mut q = L::splat(F::ZERO);
        for l in 0..W {
            q.0[l] = F::from_real(qs[l][i]);
        }
        let (theta, d) = if p.revolute[i] {
            (L::splat(p.theta[i]) + q, L::splat(p.d[i]))
        } else {
            (L::splat(p.theta[i]), L::splat(p.d[i]) + q)
        };
        let (st, ct) = sin_cos::<T, F, W>(theta);
        let (ca, sa) = (p.ca[i], p.sa[i]);
        let u = f.y.scale_c(ca).add(f.z.scale_c(sa));
        let w = f.z.scale_c(ca).sub(f.y.scale_c(sa));
        f = Frame {
            x: f.x.scale(ct).add(u.scale(st)),
            y: u.scale(ct).sub(f.x.scale(st)),
            z: w,
            p: f.p.add(f.x.scale_c(p.a[i])).add(w.scale(d)),
        };
        if RECORD {
            z[i] = f.z;
            o[i] = f.p;
        }
    }
    f
}

/// `last * tool`, lane by lane.
#[inline(always)]
fn tool_frame<F: LaneFloat, const N: usize, const W: usize>(p: &Params<F, N>, f: &Frame<F, W>) -> Frame<F, W> {
    Frame {
        x: f.rotate(p.tool_r[0]),
        y: f.rotate(p.tool_r[1]),
        z: f.rotate(p.tool_r[2]),
        p: f.p.add(f.rotate(p.tool_p)),
    }
}

#[inline(always)]
fn fk_chunk<T: RealField + Copy, F: LaneFloat, const N: usize, const W: usize>(
    p: &Params<F, N>,
    qs: &[SVector<T, N>; W],
    out: &mut [IsometryMatrix3<T>; W],
) {
    let zero = L::splat(F::ZERO);
    let mut unused = [V3 { x: zero, y: zero, z: zero }; N];
    let mut unused_too = unused;
    let tool = tool_frame(p, &walk::<T, F, N, W, false>(p, qs, &mut unused, &mut unused_too));
    for (l, o) in out.iter_mut().enumerate() {
        *o = tool.isometry(l);
    }
}

#[inline(always)]
fn jacobian_chunk<T: RealField + Copy, F: LaneFloat, const N: usize, const W: usize>(
    p: &Params<F, N>,
    qs: &[SVector<T, N>; W],
    poses: Option<&mut [IsometryMatrix3<T>; W]>,
    out: &mut [SMatrix<T, 6, N>; W],
) {
    let zero = L::splat(F::ZERO);
    let mut z = [V3 { x: zero, y: zero, z: zero }; N];
    let mut o = z;
    let last = walk::<T, F, N, W, true>(p, qs, &mut z, &mut o);
    let tool = tool_frame(p, &last);
    if let Some(poses) = poses {
        for (l, pose) in poses.iter_mut().enumerate() {
            *pose = tool.isometry(l);
        }
    }
    for i in 0..N {
        let (v, w) =
            if p.revolute[i] { (z[i].cross(tool.p.sub(o[i])), z[i]) } else { (z[i], V3 { x: zero, y: zero, z: zero }) };
        for (l, j) in out.iter_mut().enumerate() {
            let [vx, vy, vz] = v.get::<T>(l);
            let [wx, wy, wz] = w.get::<T>(l);
            let mut col = j.fixed_view_mut::<6, 1>(0, i);
            col[0] = vx;
            col[1] = vy;
            col[2] = vz;
            col[3] = wx;
            col[4] = wy;
            col[5] = wz;
        }
    }
}

/// Pads the last, partial chunk of configurations with zeros.
#[inline(always)]
fn padded<T: RealField + Copy, const N: usize, const W: usize>(rest: &[SVector<T, N>]) -> [SVector<T, N>; W] {
    let mut q = [SVector::<T, N>::zeros(); W];
    q[..rest.len()].copy_from_slice(rest);
    q
}

#[inline(always)]
fn fk_lanes<T: RealField + Copy, F: LaneFloat, const N: usize, const W: usize>(
    p: &Params<F, N>,
    qs: &[SVector<T, N>],
    out: &mut [IsometryMatrix3<T>],
) {
    let mut q_chunks = qs.chunks_exact(W);
    let mut o_chunks = out.chunks_exact_mut(W);
    for (q, o) in (&mut q_chunks).zip(&mut o_chunks) {
        if let (Ok(q), Ok(o)) = (<&[SVector<T, N>; W]>::try_from(q), <&mut [IsometryMatrix3<T>; W]>::try_from(o)) {
            fk_chunk(p, q, o);
        }
    }
    let (q_rest, o_rest) = (q_chunks.remainder(), o_chunks.into_remainder());
    if !q_rest.is_empty() {
        let mut o = [IsometryMatrix3::identity(); W];
        fk_chunk(p, &padded(q_rest), &mut o);
        o_rest.copy_from_slice(&o[..o_rest.len()]);
    }
}

#[inline(always)]
fn jacobian_lanes<T: RealField + Copy, F: LaneFloat, const N: usize, const W: usize>(
    p: &Params<F, N>,
    qs: &[SVector<T, N>],
    mut poses: Option<&mut [IsometryMatrix3<T>]>,
    out: &mut [SMatrix<T, 6, N>],
) {
    let full = qs.len() / W * W;
    let mut pc = [IsometryMatrix3::identity(); W];
    for start in (0..full).step_by(W) {
        let q = <&[SVector<T, N>; W]>::try_from(&qs[start..start + W]);
        let jc = <&mut [SMatrix<T, 6, N>; W]>::try_from(&mut out[start..start + W]);
        if let (Ok(q), Ok(jc)) = (q, jc) {
            match poses.as_deref_mut() {
                Some(poses) => {
                    if let Ok(pc) = <&mut [IsometryMatrix3<T>; W]>::try_from(&mut poses[start..start + W]) {
                        jacobian_chunk(p, q, Some(pc), jc);
                    }
                }
                None => jacobian_chunk(p, q, None, jc),
            }
        }
    }
    let rest = qs.len() - full;
    if rest > 0 {
        let mut jc = [SMatrix::zeros(); W];
        jacobian_chunk(p, &padded(&qs[full..]), Some(&mut pc), &mut jc);
        out[full..].copy_from_slice(&jc[..rest]);
        if let Some(poses) = poses {
            poses[full..].copy_from_slice(&pc[..rest]);
        }
    }
}

// The clones. Lane widths fill one vector register per value: 512, 256 or 128 bits. The AVX-512
// clone is chosen only on CPUs with Ice Lake's AVX-512 extensions (multiversion's rule, to avoid the
// clock penalties of older AVX-512 parts); others run the AVX2 clone.

#[multiversion(targets("x86_64+avx512f+avx512vl+avx512dq+avx2+fma", "x86_64+avx2+fma"))]
fn fk_f64<T: RealField + Copy, const N: usize>(
    p: &Params<f64, N>,
    qs: &[SVector<T, N>],
    out: &mut [IsometryMatrix3<T>],
) {
    match_target! {
        "x86_64+avx512f" => fk_lanes::<T, f64, N, 8>(p, qs, out),
        "x86_64+avx2" => fk_lanes::<T, f64, N, 4>(p, qs, out),
        _ => fk_lanes::<T, f64, N, 2>(p, qs, out),
    }
}

#[multiversion(targets("x86_64+avx512f+avx512vl+avx512dq+avx2+fma", "x86_64+avx2+fma"))]
fn fk_f32<T: RealField + Copy, const N: usize>(
    p: &Params<f32, N>,
    qs: &[SVector<T, N>],
    out: &mut [IsometryMatrix3<T>],
) {
    match_target! {
        "x86_64+avx512f" => fk_lanes::<T, f32, N, 16>(p, qs, out),
        "x86_64+avx2" => fk_lanes::<T, f32, N, 8>(p, qs, out),
        _ => fk_lanes::<T, f32, N, 4>(p, qs, out),
    }
}

#[multiversion(targets("x86_64+avx512f+avx512vl+avx512dq+avx2+fma", "x86_64+avx2+fma"))]
fn jacobian_f64<T: RealField + Copy, const N: usize>(
    p: &Params<f64, N>,
    qs: &[SVector<T, N>],
    poses: Option<&mut [IsometryMatrix3<T>]>,
    out: &mut [SMatrix<T, 6, N>],
) {
    match_target! {
        "x86_64+avx512f" => jacobian_lanes::<T, f64, N, 8>(p, qs, poses, out),
        "x86_64+avx2" => jacobian_lanes::<T, f64, N, 4>(p, qs, poses, out),
        _ => jacobian_lanes::<T, f64, N, 2>(p, qs, poses, out),
    }
}

#[multiversion(targets("x86_64+avx512f+avx512vl+avx512dq+avx2+fma", "x86_64+avx2+fma"))]
fn jacobian_f32<T: RealField + Copy, const N: usize>(
    p: &Params<f32, N>,
    qs: &[SVector<T, N>],
    poses: Option<&mut [IsometryMatrix3<T>]>,
    out: &mut [SMatrix<T, 6, N>],
) {
    match_target! {
        "x86_64+avx512f" => jacobian_lanes::<T, f32, N, 16>(p, qs, poses, out),
        "x86_64+avx2" => jacobian_lanes::<T, f32, N, 8>(p, qs, poses, out),
        _ => jacobian_lanes::<T, f32, N, 4>(p, qs, poses, out),
    }
}

#[multiversion(targets("x86_64+avx512f+avx512vl+avx512dq+avx2+fma", "x86_64+avx2+fma"))]
fn selected() -> &'static str {
    match_target! {
        "x86_64+avx512f" => "avx512",
        "x86_64+avx2" => "avx2",
        "x86_64" => "sse2",
        _ => "baseline",
    }
}

/// Which compiled version of the lane code [`Chain::fk_batch`] and [`Chain::jacobian_batch`] run on
/// this CPU for `f32` and `f64`: `"avx512"` (8 `f64` or 16 `f32` configurations per instruction),
/// `"avx2"` (4 or 8, with FMA available), `"sse2"` (2 or 4, the x86-64 baseline) or `"baseline"` (the
/// target's baseline vector unit elsewhere, e.g. NEON on AArch64, or plain scalar code where it has
/// none). Chosen once, at the first call, from the CPU's features (with the `std` feature; without
/// it, from the target features enabled when compiling).
///
/// ```
/// let isa = kin_core::batch_instruction_set();
/// assert!(["avx512", "avx2", "sse2", "baseline"].contains(&isa));
/// ```
pub fn batch_instruction_set() -> &'static str {
    selected()
}

fn check_len(expected: usize, found: usize, what: &'static str) -> Result<(), KinError> {
    if expected == found { Ok(()) } else { Err(KinError::LengthMismatch { what, expected, found }) }
}

impl<T: RealField + Copy, const N: usize> Chain<T, N> {
    /// Forward kinematics of many configurations: `out[k] = self.fk_matrix(&qs[k])`, computed on SIMD
    /// lanes for `f32` and `f64`.
    ///
    /// Configurations are processed 2 to 16 at a time, one per vector lane, with the instruction set
    /// chosen at run time ([`batch_instruction_set`]); any length works (the last, partial group is
    /// padded). Each result equals [`Chain::fk_matrix`] to about 1e-15 relative to the chain's size in
    /// `f64` and 1e-6 in `f32`: the lanes compute the same products in the same order, with their own
    /// `sin_cos` (within 2 ulp of the library's). Other scalar types (dual numbers) call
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
            fk_f64(&Params::<f64, N>::new(self), qs, out);
        } else if TypeId::of::<T>() == TypeId::of::<f32>() {
            fk_f32(&Params::<f32, N>::new(self), qs, out);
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
            jacobian_f64(&Params::<f64, N>::new(self), qs, None, out);
        } else if TypeId::of::<T>() == TypeId::of::<f32>() {
            jacobian_f32(&Params::<f32, N>::new(self), qs, None, out);
        } else {
            for (q, o) in qs.iter().zip(out.iter_mut()) {
                *o = self.jacobian(q);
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
            jacobian_f64(&Params::<f64, N>::new(self), qs, Some(poses), jacobians);
        } else if TypeId::of::<T>() == TypeId::of::<f32>() {
            jacobian_f32(&Params::<f32, N>::new(self), qs, Some(poses), jacobians);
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

    /// Every lane width that a clone uses, called directly (the machine running the tests picks one
    /// clone; this runs the others' lane code), on lengths around the chunk sizes.
    fn widths<T: RealField + Copy, F: LaneFloat, const W: usize>(tol: f64) {
        let chain = chain::<T>();
        let p = Params::<F, 3>::new(&chain);
        for n in [0, 1, W - 1, W, W + 1, 3 * W + 2] {
            let q = qs::<T>(n);
            let mut poses = vec![IsometryMatrix3::identity(); n];
            let mut js = vec![SMatrix::zeros(); n];
            let mut both = (vec![IsometryMatrix3::identity(); n], vec![SMatrix::zeros(); n]);
            fk_lanes::<T, F, 3, W>(&p, &q, &mut poses);
            jacobian_lanes::<T, F, 3, W>(&p, &q, None, &mut js);
            jacobian_lanes::<T, F, 3, W>(&p, &q, Some(&mut both.0), &mut both.1);
            for k in 0..n {
                let (rp, rj) = chain.fk_and_jacobian(&q[k]);
                let dp = (poses[k].to_homogeneous() - rp.to_homogeneous()).abs().max();
                let dj = (js[k] - rj).abs().max();
                assert!(crate::chain::to_f64(dp) < tol && crate::chain::to_f64(dj) < tol, "W {W}, n {n}, k {k}");
                assert_eq!((both.0[k], both.1[k]), (poses[k], js[k]));
            }
        }
    }

    #[test]
    fn every_lane_width_matches_the_scalar_functions() {
        widths::<f64, f64, 2>(1e-12);
        widths::<f64, f64, 4>(1e-12);
        widths::<f64, f64, 8>(1e-12);
        widths::<f32, f32, 4>(1e-5);
        widths::<f32, f32, 8>(1e-5);
        widths::<f32, f32, 16>(1e-5);
    }
}
