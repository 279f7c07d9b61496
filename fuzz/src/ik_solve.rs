//! `ik_solve`: arbitrary targets, seeds, weights and settings for every solver, with and without
//! [`Restarts`], on the excavator (4 joints) and the Panda (7 joints).
//!
//! Properties: those of [`checks::solve`] — no panic; refusals exactly as validation defines them; an
//! `Ok` has a finite `q`, within the limits under `LimitPolicy::Clamp`, whose FK meets the target
//! within the tolerances (by the target kind's rows and weights); and every call's iterations stay
//! within `max_iterations * (1 + restarts)`. `max_iterations` is at most 24 so that runs stay fast.

use arbitrary::{Result, Unstructured};
use kin_core::Chain;
use kin_ik::{
    DampedLeastSquares, Damping, IkSolver, JacobianTranspose, LimitPolicy, NullSpace, Preferred, PseudoInverse,
    Restarts, Settings, Stall, Target,
};
use nalgebra::{Point3, SVector, Vector6};

use crate::checks::{self, Outcome};
use crate::num::{Num, moderate, nums};

/// A tolerance: mostly a plausible one, sometimes any number at all.
fn tolerance(u: &mut Unstructured<'_>) -> Result<f64> {
    Ok(match u.arbitrary::<u8>()? % 8 {
        0 => 1e-6,
        1 => 1e-3,
        2 => 1e-9,
        3 => 0.0,
        4 => 1e-2,
        _ => u.arbitrary::<Num>()?.0,
    })
}

/// A number that is usually `usual`, and otherwise any number.
fn usually(u: &mut Unstructured<'_>, usual: f64) -> Result<f64> {
    Ok(if u.ratio(3, 4)? { usual } else { u.arbitrary::<Num>()?.0 })
}

fn settings(u: &mut Unstructured<'_>) -> Result<Settings> {
    let null_space = if u.ratio(1, 4)? {
        let preferred = if u.arbitrary()? { Preferred::RangeCentres } else { Preferred::Seed };
        Some(NullSpace { preferred, gain: usually(u, 0.1)?, tolerance: usually(u, 1e-4)? })
    } else {
        None
    };
    Ok(Settings {
        max_iterations: usize::from(u.arbitrary::<u8>()? % 25),
        position_tolerance: tolerance(u)?,
        orientation_tolerance: tolerance(u)?,
        limits: if u.ratio(1, 4)? { LimitPolicy::Ignore } else { LimitPolicy::Clamp },
        null_space,
        max_step: if u.arbitrary()? { Some(usually(u, 0.5)?) } else { None },
        // Drawn last, so that the corpus found before stall detection existed decodes as it did.
        stall: if u.ratio(1, 4)? {
            Some(Stall { window: usize::from(u.arbitrary::<u8>()? % 6), ratio: usually(u, 0.25)? })
        } else {
            None
        },
    })
}

/// One of the four solvers (two of them damped least squares), with drawn parameters, and whether
/// those parameters are valid (as the solvers' documentation states the ranges).
fn solver<const N: usize>(u: &mut Unstructured<'_>, settings: Settings) -> Result<(Box<dyn IkSolver<f64, N>>, bool)> {
    let kind = u.arbitrary::<u8>()? % 4;
    let finite_non_negative = |x: f64| x.is_finite() && x >= 0.0;
    Ok(match kind {
        0 => {
            let (step_scale, singular_value_cutoff) = (usually(u, 1.0)?, usually(u, 1e-6)?);
            let valid = step_scale.is_finite()
                && step_scale > 0.0
                && step_scale <= 1.0
                && finite_non_negative(singular_value_cutoff);
            (Box::new(PseudoInverse { settings, step_scale, singular_value_cutoff }), valid)
        }
        1 => {
            let lambda = usually(u, 0.05)?;
            (Box::new(DampedLeastSquares { settings, damping: Damping::Fixed { lambda } }), finite_non_negative(lambda))
        }
        2 => {
            let (mu_min, bias) = (usually(u, 1.0)?, usually(u, 1e-6)?);
            let valid = mu_min.is_finite() && mu_min > 0.0 && finite_non_negative(bias);
            (Box::new(DampedLeastSquares { settings, damping: Damping::Adaptive { mu_min, bias } }), valid)
        }
        _ => (Box::new(JacobianTranspose { settings }), true),
    })
}

/// A target: either made of arbitrary numbers, or the chain's pose at a drawn configuration (then
/// mostly reachable), moved a little.
fn target<const N: usize>(u: &mut Unstructured<'_>, chain: &Chain<f64, N>) -> Result<Target<f64>> {
    let mut pose = if u.arbitrary()? {
        let xyz = nums::<3>(u)?;
        let rot = if u.arbitrary()? { Ok(nums::<3>(u)?) } else { Err(nums::<4>(u)?) };
        checks::pose(xyz, rot)
    } else {
        let q = SVector::<f64, N>::from_fn(|_, _| moderate(u, 3.2).unwrap_or(0.0));
        chain.fk(&chain.clamp_to_limits(&q))
    };
    if u.ratio(1, 3)? {
        pose.translation.vector += nalgebra::Vector3::new(moderate(u, 0.1)?, moderate(u, 0.1)?, moderate(u, 0.1)?);
    }
    let point = Point3::from(pose.translation.vector);
    Ok(match u.arbitrary::<u8>()? % 4 {
        0 => Target::Pose(pose),
        1 => Target::Position(point),
        2 => Target::PositionZeroRotation(point),
        _ => {
            let mut w = [0.0; 6];
            for x in &mut w {
                *x = match u.arbitrary::<u8>()? % 4 {
                    0 => 1.0,
                    1 => 0.0,
                    2 => moderate(u, 2.0)?.abs(),
                    _ => u.arbitrary::<Num>()?.0,
                };
            }
            Target::WeightedPose { pose, weights: Vector6::from(w) }
        }
    })
}

/// A seed: the limit centres, a moderate configuration, or arbitrary numbers.
fn seed<const N: usize>(u: &mut Unstructured<'_>, chain: &Chain<f64, N>) -> Result<SVector<f64, N>> {
    Ok(match u.arbitrary::<u8>()? % 3 {
        0 => chain.limit_centres(),
        1 => SVector::from_fn(|_, _| moderate(u, 4.0).unwrap_or(0.0)),
        _ => SVector::from_column_slice(&nums::<N>(u)?),
    })
}

fn run<const N: usize>(u: &mut Unstructured<'_>, chain: &Chain<f64, N>) -> Result<Outcome> {
    let settings = settings(u)?;
    let (inner, valid) = solver::<N>(u, settings)?;
    let target = target(u, chain)?;
    let seed = seed(u, chain)?;
    Ok(if u.arbitrary()? {
        let restarts = usize::from(u.arbitrary::<u8>()? % 4);
        let wrapped = Restarts::new(inner).with_restarts(restarts).with_seed(u.arbitrary()?);
        checks::solve(&wrapped, valid, restarts, chain, &target, &seed)
    } else {
        checks::solve(inner.as_ref(), valid, 0, chain, &target, &seed)
    })
}

/// Runs the check and tells how the solve ended (`None` if the input was too short to draw one).
pub fn outcome(data: &[u8]) -> Option<Outcome> {
    let mut u = Unstructured::new(data);
    let panda = u.arbitrary::<bool>().ok()?;
    if panda { run(&mut u, &kin_robots::panda::<f64>()) } else { run(&mut u, &kin_robots::excavator::<f64>()) }.ok()
}

/// The check of the `ik_solve` target.
pub fn check(data: &[u8]) {
    let _ = outcome(data);
}
