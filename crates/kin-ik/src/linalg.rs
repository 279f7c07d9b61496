//! The small dense solves the step rules need, sized at compile time (no heap, no N-dependent bounds).

// Index loops mirror the formulas of the factorisation, and unroll at these fixed sizes.
#![allow(clippy::needless_range_loop)]

use nalgebra::{Matrix6, RealField, SMatrix, SVector, Vector6};

/// Which rows of the weighted task carry weight.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Rows {
    /// All six (or a pattern other than position-only): the 6-row machinery.
    All,
    /// Only the three position rows: the rotation rows of `J` and `e` are zero, and the steps are
    /// computed on the 3xN position block.
    Position,
}

/// The pseudo-inverse of a 6x6 Gram matrix `J J^T` from its symmetric eigen-decomposition, with
/// eigenvalues below `cutoff^2` (squared singular values of `J`) dropped: `J^T (J J^T)^+ = J^+`
/// (Moore–Penrose), with no decomposition of an N-sized matrix.
pub(crate) struct GramPinv<T> {
    /// Eigenvectors scaled by the inverse square root of their kept eigenvalues (zero columns for
    /// dropped ones), so that `(J J^T)^+ = V V^T`.
    v: Matrix6<T>,
}

impl<T: RealField + Copy> GramPinv<T> {
    pub(crate) fn new(jjt: Matrix6<T>, cutoff: T) -> Self {
        let eig = jjt.symmetric_eigen();
        let floor = cutoff * cutoff;
        let mut v = eig.eigenvectors;
        for k in 0..6 {
            let l = eig.eigenvalues[k];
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
        let mut rng = crate::restarts::SplitMix64::new(seed);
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

    #[test]
    fn a_singular_undamped_system_gives_no_step() {
        let j = SMatrix::<f64, 6, 2>::zeros();
        assert!(dls_step(&j, &Vector6::repeat(1.0), 0.0, Rows::All).is_none());
        assert!(dls_step(&j, &Vector6::repeat(f64::NAN), 1.0, Rows::All).is_none_or(|s| s.iter().any(|x| x.is_nan())));
    }
}
