//! The small dense solves the step rules need, sized at compile time (no heap, no N-dependent bounds).

// Index loops mirror the formulas of the factorisation, and unroll at these fixed sizes.
#![allow(clippy::needless_range_loop)]

use nalgebra::{Matrix6, RealField, SMatrix, SVector, Vector6};

/// Which rows of the weighted task carry weight, as the driver tells a [`StepRule`](crate::driver::StepRule).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Rows {
    /// All six (or a pattern other than position-only): the 6-row machinery.
    All,
    /// Only the three position rows: the rotation rows of `J` and `e` are zero, and the steps are
    /// computed on the 3xN position block.
    Position,
}

/// The most cyclic Jacobi sweeps [`symmetric_eigen`] makes. A sweep is 15 plane rotations; Jacobi's
/// method converges quadratically once the off-diagonal part is small, so a 6x6 matrix needs about 5 to
/// 8 sweeps in `f64` (fewer in `f32`); the cap only ends a loop that rounding keeps from settling.
pub(crate) const MAX_SWEEPS: usize = 24;

/// The eigenvalues and eigenvectors (columns) of a symmetric 6x6 matrix, of which the upper triangle is
/// read, by the cyclic Jacobi method (G. H. Golub and C. F. Van Loan, *Matrix Computations*, 4th ed.,
/// 2013, section 8.5: the symmetric Schur rotation of Algorithm 8.5.1 applied in row order, sweep after
/// sweep).
///
/// Bounded work: at most [`MAX_SWEEPS`] sweeps; it stops earlier when the off-diagonal part is below
/// `eps` of the matrix's norm. Whatever happens, the eigenvector matrix is a product of plane rotations,
/// so it is orthogonal, and for finite input every output is finite (unlike nalgebra 0.35's
/// `symmetric_eigen`, which has no iteration cap and returned `inf` and NaN on a finite `f32` Gram
/// matrix: finding F2 in docs/reliability.md). NaN input gives NaN output, after the same bounded work.
pub(crate) fn symmetric_eigen<T: RealField + Copy>(m: &Matrix6<T>) -> (Vector6<T>, Matrix6<T>) {
    let (values, vectors, _) = symmetric_eigen_sweeps(m);
    (values, vectors)
}

/// [`symmetric_eigen`], and the number of sweeps it made.
fn symmetric_eigen_sweeps<T: RealField + Copy>(m: &Matrix6<T>) -> (Vector6<T>, Matrix6<T>, usize) {
    let mut sweeps = 0;
    let mut a = [[T::zero(); 6]; 6];
    let mut scale = T::zero();
    let mut finite = true;
    for i in 0..6 {
        for j in i..6 {
            let x = m[(i, j)];
            a[i][j] = x;
            a[j][i] = x;
            finite &= x.is_finite();
            scale = scale.max(x.abs());
        }
    }
    let mut v = Matrix6::<T>::identity();
    if !finite {
        // NaN or infinite input: say so (NaN eigenvalues), rather than return a pretend decomposition.
        let nan = T::zero() / T::zero();
        return (Vector6::repeat(nan), v * nan, 0);
    }
    if scale > T::zero() {
        // Work on the matrix divided by its largest entry: no squares overflow or underflow.
        let inv = T::one() / scale;
        for row in a.iter_mut() {
            for x in row.iter_mut() {
                *x *= inv;
            }
        }
        // The matrix's largest entry is now 1, so an off-diagonal entry below eps is below the
        // rounding of every entry: rotating it away changes nothing the result can resolve (the
        // decomposition is accurate to eps times the largest eigenvalue, as a backward-stable one is).
        let eps = T::default_epsilon();
        for _ in 0..MAX_SWEEPS {
            let mut largest = T::zero();
            for p in 0..5 {
                for q in p + 1..6 {
                    largest = largest.max(a[p][q].abs());
                }
            }
            if largest <= eps {
                break;
            }
            sweeps += 1;
            for p in 0..5 {
                for q in p + 1..6 {
                    if a[p][q].abs() > eps {
                        rotate(&mut a, &mut v, p, q);
                    }
                }
            }
        }
        for row in a.iter_mut() {
            for x in row.iter_mut() {
                *x *= scale;
            }
        }
    }
    (Vector6::from_fn(|i, _| a[i][i]), v, sweeps)
}

/// One Jacobi rotation in the plane `(p, q)`: `a <- J^T a J` with `a[p][q]` zeroed, `v <- v J`.
#[inline(always)]
fn rotate<T: RealField + Copy>(a: &mut [[T; 6]; 6], v: &mut Matrix6<T>, p: usize, q: usize) {
    let apq = a[p][q];
    if apq == T::zero() {
        return;
    }
    // The symmetric Schur decomposition of [[a_pp, a_pq], [a_pq, a_qq]]: t = tan(angle), the smaller root.
    let tau = (a[q][q] - a[p][p]) / (apq + apq);
    let big = tau.abs();
    // t = sign(tau) / (|tau| + sqrt(1 + tau^2)); past 1/sqrt(eps), sqrt(1 + tau^2) is |tau| to rounding
    // (and tau^2 could overflow), so t = 1 / (2 tau) there. Square roots, not `hypot`, which costs
    // several times more and ran in every rotation.
    let root = if big * big * T::default_epsilon() > T::one() { big } else { (T::one() + tau * tau).sqrt() };
    let t = if tau >= T::zero() { T::one() / (big + root) } else { -T::one() / (big + root) };
    let c = T::one() / (T::one() + t * t).sqrt();
    let s = t * c;
    // J^T a J, using the symmetry: rows and columns p and q off the 2x2 block, then the block itself
    // (Golub and Van Loan's update: a_pp - t a_pq, a_qq + t a_pq, and a_pq = 0).
    for k in 0..6 {
        if k != p && k != q {
            let (akp, akq) = (a[k][p], a[k][q]);
            let (kp, kq) = (c * akp - s * akq, s * akp + c * akq);
            a[k][p] = kp;
            a[p][k] = kp;
            a[k][q] = kq;
            a[q][k] = kq;
        }
    }
    a[p][p] -= t * apq;
    a[q][q] += t * apq;
    a[p][q] = T::zero();
    a[q][p] = T::zero();
    for k in 0..6 {
        let (vkp, vkq) = (v[(k, p)], v[(k, q)]);
        v[(k, p)] = c * vkp - s * vkq;
        v[(k, q)] = s * vkp + c * vkq;
    }
}

/// The smallest ratio of a kept singular value to the largest that `T` resolves through the Gram
/// matrix: its eigenvalues carry rounding errors of a few `eps` times the largest, so eigenvalue
/// ratios below `64 eps` (singular value ratios below `8 sqrt(eps)`: 1.2e-7 in `f64`, 2.8e-3 in `f32`)
/// are noise.
pub(crate) fn relative_floor<T: RealField + Copy>() -> T {
    T::default_epsilon() * nalgebra::convert::<f64, T>(64.0)
}

/// The pseudo-inverse of a 6x6 Gram matrix `J J^T` from its symmetric eigen-decomposition, with
/// singular values of `J` below `cutoff` times the largest dropped (eigenvalues below `cutoff^2` times
/// the largest, and never below [`relative_floor`] times it): `J^T (J J^T)^+ = J^+` (Moore–Penrose),
/// with no decomposition of an N-sized matrix. The cutoff is relative, so the same chain in
/// millimetres or in hundreds of metres drops the same directions.
pub(crate) struct GramPinv<T> {
    /// Eigenvectors scaled by the inverse square root of their kept eigenvalues (zero columns for
    /// dropped ones), so that `(J J^T)^+ = V V^T`.
    v: Matrix6<T>,
}

impl<T: RealField + Copy> GramPinv<T> {
    pub(crate) fn new(jjt: Matrix6<T>, cutoff: T) -> Self {
        let (values, mut v) = symmetric_eigen(&jjt);
        let largest = values.iter().fold(T::zero(), |m, &l| m.max(l));
        let floor = largest * (cutoff * cutoff).max(relative_floor());
        for k in 0..6 {
            let l = values[k];
            let s = if l > floor { T::one() / l.sqrt() } else { T::zero() };
            let mut col = v.column_mut(k);
            col *= s;
        }
        GramPinv { v }
    }

    /// `(J J^T)^+ y`.
    pub(crate) fn apply(&self, y: &Vector6<T>) -> Vector6<T> {
        self.v * (self.v.transpose() * y)
    }
}

/// The Moore–Penrose step `J^+ e`.
pub(crate) fn pinv_step<T: RealField + Copy, const N: usize>(
    j: &SMatrix<T, 6, N>,
    e: &Vector6<T>,
    cutoff: T,
) -> SVector<T, N> {
    j.transpose() * GramPinv::new(j * j.transpose(), cutoff).apply(e)
}

/// Solves `a x = b` in place (`b` becomes `x`) for a symmetric positive definite `a`, of which only
/// the lower triangle is read, by an `L D L^T` factorisation (Cholesky without square roots: one
/// division per column is the whole serial chain). `false` if `a` is not positive definite (or holds a
/// NaN); `b` is then left partly overwritten.
///
/// Written out for small fixed sizes: the loops unroll, and nothing leaves the stack.
#[inline(always)]
fn cholesky_solve<T: RealField + Copy, const M: usize>(a: &mut [[T; M]; M], b: &mut [T; M]) -> bool {
    // Below the diagonal, row i holds U_ik = L_ik d_k until column i is reached, and L_ik after.
    let mut inv_d = [T::zero(); M];
    for j in 0..M {
        let mut d = a[j][j];
        for k in 0..j {
            let u = a[j][k];
            a[j][k] = u * inv_d[k];
            d -= a[j][k] * u;
        }
        let positive = d > T::zero(); // false for NaN
        if !positive {
            return false;
        }
        inv_d[j] = T::one() / d;
        for i in j + 1..M {
            let mut s = a[i][j];
            for k in 0..j {
                s -= a[i][k] * a[j][k];
            }
            a[i][j] = s;
        }
    }
    // L z = b, D y = z, L^T x = y.
    for i in 0..M {
        let mut s = b[i];
        for k in 0..i {
            s -= a[i][k] * b[k];
        }
        b[i] = s;
    }
    for i in 0..M {
        b[i] *= inv_d[i];
    }
    for i in (0..M).rev() {
        let mut s = b[i];
        for k in i + 1..M {
            s -= a[k][i] * b[k];
        }
        b[i] = s;
    }
    true
}

/// `(J_r J_r^T + lambda2 I)^-1 e_r` for the first `M` rows `J_r` of `j`: the small-system half of the
/// damped step when `M <= N`.
#[inline(always)]
fn row_system<T: RealField + Copy, const M: usize, const N: usize>(
    j: &SMatrix<T, 6, N>,
    e: &Vector6<T>,
    lambda2: T,
) -> Option<[T; M]> {
    let mut a = [[T::zero(); M]; M];
    for r in 0..M {
        for s in 0..=r {
            let mut x = T::zero();
            for k in 0..N {
                x += j[(r, k)] * j[(s, k)];
            }
            a[r][s] = x;
        }
        a[r][r] += lambda2;
    }
    let mut y = [T::zero(); M];
    for r in 0..M {
        y[r] = e[r];
    }
    cholesky_solve(&mut a, &mut y).then_some(y)
}

/// `(J_r^T J_r + lambda2 I)^-1 J_r^T e_r` for the first `M` rows of `j`: the damped step through
/// the N x N system, used when `N < M`.
#[inline(always)]
fn column_system<T: RealField + Copy, const M: usize, const N: usize>(
    j: &SMatrix<T, 6, N>,
    e: &Vector6<T>,
    lambda2: T,
) -> Option<SVector<T, N>> {
    let mut a = [[T::zero(); N]; N];
    let mut g = [T::zero(); N];
    for c in 0..N {
        for d in 0..=c {
            let mut x = T::zero();
            for r in 0..M {
                x += j[(r, c)] * j[(r, d)];
            }
            a[c][d] = x;
        }
        a[c][c] += lambda2;
        let mut x = T::zero();
        for r in 0..M {
            x += j[(r, c)] * e[r];
        }
        g[c] = x;
    }
    cholesky_solve(&mut a, &mut g).then(|| SVector::from(g))
}

/// The damped least-squares step on the first `M` rows.
#[inline(always)]
fn dls_rows<T: RealField + Copy, const M: usize, const N: usize>(
    j: &SMatrix<T, 6, N>,
    e: &Vector6<T>,
    lambda2: T,
) -> Option<SVector<T, N>> {
    if N < M {
        column_system::<T, M, N>(j, e, lambda2)
    } else {
        let y = row_system::<T, M, N>(j, e, lambda2)?;
        Some(SVector::from_fn(|k, _| {
            let mut x = T::zero();
            for r in 0..M {
                x += j[(r, k)] * y[r];
            }
            x
        }))
    }
}

/// The damped least-squares step `J^T (J J^T + lambda2 I)^-1 e`, which equals
/// `(J^T J + lambda2 I)^-1 J^T e`: the smaller of the two systems is factorised (Cholesky), and for a
/// position-only task only the 3 position rows take part. `None` if the system is not positive
/// definite (only possible with `lambda2 = 0` at a singularity, or with NaN input).
pub(crate) fn dls_step<T: RealField + Copy, const N: usize>(
    j: &SMatrix<T, 6, N>,
    e: &Vector6<T>,
    lambda2: T,
    rows: Rows,
) -> Option<SVector<T, N>> {
    match rows {
        Rows::All => dls_rows::<T, 6, N>(j, e, lambda2),
        Rows::Position => dls_rows::<T, 3, N>(j, e, lambda2),
    }
}

/// The squared scale of the weighted Jacobian's used rows: the smaller of the mean squared row norms
/// of its position rows and of its rotation rows (blocks that are all zero do not count; 0 if both
/// are). Metres and radians are not comparable, so each block is measured apart, and the smaller
/// one is what a damping term must not swamp.
pub(crate) fn row_scale2<T: RealField + Copy, const N: usize>(j: &SMatrix<T, 6, N>, rows: Rows) -> T {
    let block = |r0: usize| {
        let mut s = T::zero();
        for r in r0..r0 + 3 {
            s += j.row(r).norm_squared();
        }
        s / nalgebra::convert::<f64, T>(3.0)
    };
    let p = block(0);
    let r = if rows == Rows::All { block(3) } else { T::zero() };
    match (p > T::zero(), r > T::zero()) {
        (true, true) => p.min(r),
        (true, false) => p,
        (false, true) => r,
        (false, false) => T::zero(),
    }
}

/// The null-space projector `I - J^+ J`.
pub(crate) fn null_projector<T: RealField + Copy, const N: usize>(j: &SMatrix<T, 6, N>, cutoff: T) -> SMatrix<T, N, N> {
    let pinv = GramPinv::new(j * j.transpose(), cutoff);
    // J^+ J = J^T V V^T J = (V^T J)^T (V^T J).
    let vj = pinv.v.transpose() * j;
    SMatrix::<T, N, N>::identity() - vj.transpose() * vj
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reference<const N: usize>(j: &SMatrix<f64, 6, N>, e: &Vector6<f64>, lambda2: f64) -> SVector<f64, N> {
        let a = j * j.transpose() + Matrix6::identity() * lambda2;
        j.transpose() * a.cholesky().map(|c| c.solve(e)).unwrap_or_else(Vector6::zeros)
    }

    fn sample<const N: usize>(seed: u64) -> (SMatrix<f64, 6, N>, Vector6<f64>) {
        let mut rng = kin_core::SplitMix64::new(seed);
        (SMatrix::from_fn(|_, _| rng.next_f64() * 2.0 - 1.0), Vector6::from_fn(|_, _| rng.next_f64() - 0.5))
    }

    fn check<const N: usize>() {
        for seed in 0..20 {
            let (j, e) = sample::<N>(seed);
            for lambda2 in [1e-6, 0.01, 1.0] {
                let ours = dls_step(&j, &e, lambda2, Rows::All).unwrap();
                assert!((ours - reference(&j, &e, lambda2)).norm() < 1e-9, "N = {N}, lambda2 = {lambda2}");
                // Position rows only: the same as the 6-row step with the rotation rows zeroed.
                let (mut jp, mut ep) = (j, e);
                jp.fixed_rows_mut::<3>(3).fill(0.0);
                ep.fixed_rows_mut::<3>(3).fill(0.0);
                let ours = dls_step(&jp, &ep, lambda2, Rows::Position).unwrap();
                assert!((ours - reference(&jp, &ep, lambda2)).norm() < 1e-9, "position, N = {N}");
            }
        }
    }

    #[test]
    fn damped_steps_match_a_dense_reference() {
        check::<1>();
        check::<2>();
        check::<3>();
        check::<4>();
        check::<6>();
        check::<7>();
        check::<9>();
    }

    /// The eigenvalues of a symmetric matrix in increasing order, and how far `V diag V^T` is from it.
    fn sorted_and_residual(m: &Matrix6<f64>) -> (Vec<f64>, f64) {
        let (values, v) = symmetric_eigen(m);
        let rebuilt = v * Matrix6::from_diagonal(&values) * v.transpose();
        let orthogonal = (v.transpose() * v - Matrix6::identity()).abs().max();
        let mut sorted: Vec<f64> = values.iter().copied().collect();
        sorted.sort_by(f64::total_cmp);
        (sorted, (rebuilt - m).abs().max().max(orthogonal))
    }

    #[test]
    fn jacobi_agrees_with_nalgebra_on_gram_matrices_of_every_rank() {
        for seed in 0..200 {
            let mut rng = kin_core::SplitMix64::new(seed);
            let mut j = SMatrix::<f64, 6, 7>::from_fn(|_, _| rng.next_f64() * 2.0 - 1.0);
            // Rank 6 down to 1: zero some columns and repeat others.
            let rank = 1 + (seed as usize % 6);
            for c in rank..7 {
                let copy = j.column(c % rank).into_owned() * (c as f64);
                j.set_column(c, &copy);
            }
            let m = j * j.transpose();
            let (ours, residual) = sorted_and_residual(&m);
            let mut theirs: Vec<f64> = m.symmetric_eigen().eigenvalues.iter().copied().collect();
            theirs.sort_by(f64::total_cmp);
            let size = m.abs().max();
            assert!(residual <= 1e-13 * size, "seed {seed}: residual {residual}");
            for (a, b) in ours.iter().zip(&theirs) {
                assert!((a - b).abs() <= 1e-13 * size, "seed {seed}: {ours:?} vs {theirs:?}");
            }
        }
    }

    #[test]
    fn jacobi_converges_in_a_few_sweeps() {
        let mut worst = (0, 0);
        for seed in 0..500 {
            let mut rng = kin_core::SplitMix64::new(seed);
            let j = SMatrix::<f64, 6, 7>::from_fn(|_, _| rng.next_f64() * 2.0 - 1.0);
            let j32 = j.map(|x| x as f32);
            worst.0 = worst.0.max(symmetric_eigen_sweeps(&(j * j.transpose())).2);
            worst.1 = worst.1.max(symmetric_eigen_sweeps(&(j32 * j32.transpose())).2);
        }
        // Quadratic convergence: far below the cap in both precisions.
        assert!(worst.0 <= 8 && worst.1 <= 8, "sweeps: {worst:?} (cap {MAX_SWEEPS})");
    }

    #[test]
    fn jacobi_is_finite_on_the_f32_gram_matrix_nalgebra_breaks_on() {
        // Finding F2 (docs/reliability.md): a rank-2 Puma Jacobian in f32, whose Gram matrix nalgebra
        // 0.35 decomposes into [3.06, 0.12, 1.4e-15, -6.5e-14, inf, NaN].
        let j = SMatrix::<f32, 6, 3>::from_column_slice(&[
            -0.4318,
            -1.4249911e-15,
            -3.2599996e-8,
            0.0,
            1.0,
            -4.371139e-8,
            6.558894e-9,
            -0.0,
            0.0,
            0.0,
            1.0,
            -4.371139e-8,
            6.558894e-9,
            -0.0,
            0.0,
            0.0,
            1.0,
            -4.371139e-8,
        ]);
        let m = j * j.transpose();
        let (values, v) = symmetric_eigen(&m);
        assert!(values.iter().chain(v.iter()).all(|x| x.is_finite()), "{values}");
        // Against the same matrix decomposed in f64 by nalgebra (finite there).
        let m64: Matrix6<f64> = m.map(f64::from);
        let mut theirs: Vec<f64> = m64.symmetric_eigen().eigenvalues.iter().copied().collect();
        theirs.sort_by(f64::total_cmp);
        let mut ours: Vec<f64> = values.iter().map(|&x| f64::from(x)).collect();
        ours.sort_by(f64::total_cmp);
        for (a, b) in ours.iter().zip(&theirs) {
            assert!((a - b).abs() <= 1e-5, "{ours:?} vs {theirs:?}");
        }
        // The pseudo-inverse built on it is finite too, and solves J dq = e on J's range.
        let e = j * nalgebra::Vector3::new(0.1f32, -0.2, 0.3);
        let dq = pinv_step(&j, &e, 1e-6);
        assert!(dq.iter().all(|x| x.is_finite()));
        assert!((j * dq - e).norm() <= 1e-5, "{}", (j * dq - e).norm());
    }

    #[test]
    fn jacobi_refuses_non_finite_input_with_nan() {
        let mut m = Matrix6::<f64>::identity();
        m[(2, 3)] = f64::NAN;
        assert!(symmetric_eigen(&m).0.iter().all(|x| x.is_nan()));
        m[(2, 3)] = f64::INFINITY;
        assert!(symmetric_eigen(&m).0.iter().all(|x| x.is_nan()));
        assert_eq!(symmetric_eigen(&Matrix6::<f64>::zeros()).0, Vector6::zeros());
    }

    #[test]
    fn the_pseudo_inverse_cutoff_is_relative_to_the_jacobian() {
        // The same rank-deficient direction at every scale: a Jacobian with singular values s and 1e-9 s.
        for s in [1e-6, 1e-3, 1.0, 1e3, 1e6] {
            let mut j = SMatrix::<f64, 6, 2>::zeros();
            j[(0, 0)] = s;
            j[(1, 1)] = 1e-9 * s;
            let dq = pinv_step(&j, &Vector6::new(s, s, 0.0, 0.0, 0.0, 0.0), 1e-6);
            // The large direction is inverted, the tiny one dropped (not inverted to 1e9).
            assert!((dq[0] - 1.0).abs() < 1e-12 && dq[1] == 0.0, "scale {s}: {dq}");
            // Above the cutoff, it is inverted at every scale.
            j[(1, 1)] = 1e-3 * s;
            let dq = pinv_step(&j, &Vector6::new(s, 1e-3 * s, 0.0, 0.0, 0.0, 0.0), 1e-6);
            assert!((dq - nalgebra::Vector2::new(1.0, 1.0)).norm() < 1e-9, "scale {s}: {dq}");
        }
    }

    #[test]
    fn a_singular_undamped_system_gives_no_step() {
        let j = SMatrix::<f64, 6, 2>::zeros();
        assert!(dls_step(&j, &Vector6::repeat(1.0), 0.0, Rows::All).is_none());
        assert!(dls_step(&j, &Vector6::repeat(f64::NAN), 1.0, Rows::All).is_none_or(|s| s.iter().any(|x| x.is_nan())));
    }
}
