//! The small dense solves the step rules need, sized at compile time (no heap, no N-dependent bounds).

use nalgebra::{Matrix6, RealField, SMatrix, SVector, Vector6};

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

/// The damped least-squares step `J^T (J J^T + lambda2 I)^-1 e`, computed as
/// `(J^T J + lambda2 I)^-1 J^T e` when that system is the smaller one. `None` if the system is not
/// positive definite (only possible with `lambda2 = 0` at a singularity).
pub(crate) fn dls_step<T: RealField + Copy, const N: usize>(
    j: &SMatrix<T, 6, N>,
    e: &Vector6<T>,
    lambda2: T,
) -> Option<SVector<T, N>> {
    if N <= 6 {
        let mut a: SMatrix<T, N, N> = j.transpose() * j;
        for i in 0..N {
            a[(i, i)] += lambda2;
        }
        Some(a.cholesky()?.solve(&(j.transpose() * e)))
    } else {
        let mut a: Matrix6<T> = j * j.transpose();
        for i in 0..6 {
            a[(i, i)] += lambda2;
        }
        Some(j.transpose() * a.cholesky()?.solve(e))
    }
}

/// The null-space projector `I - J^+ J`.
pub(crate) fn null_projector<T: RealField + Copy, const N: usize>(j: &SMatrix<T, 6, N>, cutoff: T) -> SMatrix<T, N, N> {
    let pinv = GramPinv::new(j * j.transpose(), cutoff);
    // J^+ J = J^T V V^T J = (V^T J)^T (V^T J).
    let vj = pinv.v.transpose() * j;
    SMatrix::<T, N, N>::identity() - vj.transpose() * vj
}
