//! [`follow`] for chains whose number of joints is known only at run time.

use kin_analytic::Analytic;
use kin_core::{Chain, DynChain};
use kin_ik::DampedLeastSquares;
use nalgebra::{RealField, SVector};

use crate::{CartesianPath, Method, PathError, PathSamples, Refusal, Tolerances, follow};

/// How [`follow_dyn`] solves each sample.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[non_exhaustive]
pub enum MethodChoice {
    /// The closed form when kin-analytic has one for this chain and the path's kind (poses, or
    /// positions for a position-only path), else damped least squares with default settings.
    #[default]
    Auto,
    /// The closed form; refused with [`Refusal::InvalidMethod`] where there is none.
    ClosedForm,
    /// Damped least squares with these settings (see [`Method::Numeric`]).
    Numeric(DampedLeastSquares),
}

/// [`PathSamples`] with run-time size: the samples as rows of a row-major `(m, dof)` array.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct DynPathSamples<T> {
    /// The number of joints: the length of each row of `q`.
    pub dof: usize,
    /// The joint samples, row-major: sample `k` is `q[k * dof..(k + 1) * dof]`, the start first.
    pub q: Vec<T>,
    /// The path parameter of each sample.
    pub s: Vec<T>,
}

impl<T: Copy> DynPathSamples<T> {
    /// The number of samples, `m`.
    pub fn len(&self) -> usize {
        self.s.len()
    }

    /// Whether there are no samples (only in a refusal of bad input).
    pub fn is_empty(&self) -> bool {
        self.s.is_empty()
    }

    /// Sample `k`'s joint values, if there is one.
    pub fn row(&self, k: usize) -> Option<&[T]> {
        self.q.get(k * self.dof..(k + 1) * self.dof)
    }
}

/// [`PathError`] with run-time size.
#[derive(Debug, Clone, thiserror::Error)]
#[error("the Cartesian path was refused at s = {fraction} ({} valid samples): {reason}", valid.len())]
#[non_exhaustive]
pub struct DynPathError<T: RealField + Copy> {
    /// The path parameter reached.
    pub fraction: T,
    /// The valid prefix, the start configuration first (empty for bad input).
    pub valid: DynPathSamples<T>,
    /// Why it stopped. A start of the wrong length is [`Refusal::StartLength`].
    pub reason: Refusal<T>,
}

fn flatten<T: RealField + Copy, const N: usize>(samples: PathSamples<T, N>) -> DynPathSamples<T> {
    DynPathSamples { dof: N, q: samples.q.iter().flat_map(|q| q.iter().copied()).collect(), s: samples.s }
}

/// [`follow`] on a [`DynChain`]: the same algorithm and laws, run on the sized chain inside, with the
/// start as a slice and the samples as a row-major `(m, dof)` array. The closed form, when used, is
/// prepared on each call ([`Analytic::new`]).
///
/// # Errors
/// As [`follow`]; a start of the wrong length is [`Refusal::StartLength`].
///
/// ```
/// use kin_core::DynChain;
/// use kin_motion::{CartesianPath, MethodChoice, Tolerances, follow_dyn};
/// use nalgebra::Translation3;
///
/// let ur5 = DynChain::from(kin_robots::ur5::<f64>());
/// let q0 = [0.0, -1.2, 1.4, -1.5, -1.5, 0.0];
/// let start = ur5.fk(&q0)?;
/// let path = CartesianPath::line(&start, &(Translation3::new(0.1, 0.0, 0.0) * start))?;
/// let samples = follow_dyn(&ur5, &q0, &path, &Tolerances::default(), MethodChoice::Auto).unwrap();
/// assert_eq!(samples.row(0), Some(&q0[..]));
/// assert_eq!(samples.q.len(), samples.len() * 6);
/// let err = follow_dyn(&ur5, &q0[..5], &path, &Tolerances::default(), MethodChoice::Auto).unwrap_err();
/// assert_eq!(err.reason, kin_motion::Refusal::StartLength { expected: 6, found: 5 });
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn follow_dyn<T: RealField + Copy>(
    chain: &DynChain<T>,
    q0: &[T],
    path: &CartesianPath<T>,
    tolerances: &Tolerances,
    method: MethodChoice,
) -> Result<DynPathSamples<T>, DynPathError<T>> {
    kin_core::with_chain!(chain, c => follow_sized(c, q0, path, tolerances, method))
}

fn follow_sized<T: RealField + Copy, const N: usize>(
    chain: &Chain<T, N>,
    q0: &[T],
    path: &CartesianPath<T>,
    tolerances: &Tolerances,
    choice: MethodChoice,
) -> Result<DynPathSamples<T>, DynPathError<T>> {
    let refuse = |reason| {
        Err(DynPathError {
            fraction: T::zero(),
            valid: DynPathSamples { dof: N, q: Vec::new(), s: Vec::new() },
            reason,
        })
    };
    if q0.len() != N {
        return refuse(Refusal::StartLength { expected: N, found: q0.len() });
    }
    let closed = || {
        Analytic::new(chain)
            .ok()
            .filter(|a| if path.is_position_only() { a.solves_positions() } else { a.solves_poses() })
            .map(|a| Method::ClosedForm(Box::new(a)))
    };
    let method = match choice {
        MethodChoice::Auto => closed().unwrap_or(Method::Numeric(DampedLeastSquares::default())),
        MethodChoice::ClosedForm => match closed() {
            Some(m) => m,
            None => return refuse(Refusal::InvalidMethod("no closed form for this chain and path kind")),
        },
        MethodChoice::Numeric(dls) => Method::Numeric(dls),
    };
    let q0 = SVector::<T, N>::from_column_slice(q0);
    follow(chain, &method, &q0, path, tolerances).map(flatten).map_err(|e: PathError<T, N>| DynPathError {
        fraction: e.fraction,
        valid: flatten(e.valid),
        reason: e.reason,
    })
}
