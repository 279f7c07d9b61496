//! Synthetic calibration campaigns: a "true" arm made by perturbing a nominal table, configurations
//! within the limits, and noisy measurements of the true arm. For tests, examples and benchmarks.
//!
//! Random numbers come from kin-core's seeded [`SplitMix64`] with Box–Muller normals, so a seed gives
//! the same campaign on every platform and version.

use core::f64::consts::PI;

use kin_core::{Chain, Joint, JointKind, SplitMix64};
use nalgebra::{Isometry3, Point3, SVector, Translation3, UnitQuaternion, Vector3};

use crate::Measurement;

/// A seeded random generator for campaigns: kin-core's [`SplitMix64`] with the draws a campaign needs
/// (symmetric intervals, normals, directions).
///
/// ```
/// let mut a = kin_calib::synthetic::Rng::new(7);
/// let mut b = kin_calib::synthetic::Rng::new(7);
/// assert_eq!(a.uniform(), b.uniform());
/// let x = a.uniform();
/// assert!((0.0..1.0).contains(&x));
/// ```
#[derive(Debug, Clone)]
pub struct Rng(SplitMix64);

impl Rng {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Self {
        Rng(SplitMix64::new(seed))
    }

    /// Uniform in `[0, 1)`.
    pub fn uniform(&mut self) -> f64 {
        self.0.next_f64()
    }

    /// Uniform in `[-half, half)`.
    pub fn symmetric(&mut self, half: f64) -> f64 {
        (2.0 * self.uniform() - 1.0) * half
    }

    /// A standard normal number (Box–Muller).
    pub fn normal(&mut self) -> f64 {
        let u1 = 1.0 - self.uniform();
        let u2 = self.uniform();
        (-2.0 * u1.ln()).sqrt() * (2.0 * PI * u2).cos()
    }

    /// A uniformly random unit vector.
    pub fn direction(&mut self) -> Vector3<f64> {
        loop {
            let v = Vector3::new(self.normal(), self.normal(), self.normal());
            let n = v.norm();
            if n > 1e-9 {
                return v / n;
            }
        }
    }
}

/// How far a true arm departs from its nominal table: the issue's campaign by default.
///
/// ```
/// let p = kin_calib::synthetic::Perturbation::default();
/// assert_eq!(p.length, 1e-3);
/// assert!((p.angle - 0.1f64.to_radians()).abs() < 1e-18);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Perturbation {
    /// Each `a` and `d` moves by a uniform amount in `±length` (metres). Default 1 mm.
    pub length: f64,
    /// Each `alpha` and `theta` moves by a uniform amount in `±angle` (radians). Default 0.1°.
    pub angle: f64,
    /// The base moves by this distance in a random direction (metres). Default 2 mm.
    pub base_offset: f64,
    /// The base turns by this angle about a random axis (radians). Default 0.05°.
    pub base_angle: f64,
    /// The tool point moves by this distance in a random direction (metres). Default 3 mm.
    pub tool_offset: f64,
}

impl Default for Perturbation {
    fn default() -> Self {
        Perturbation {
            length: 1e-3,
            angle: 0.1f64.to_radians(),
            base_offset: 2e-3,
            base_angle: 0.05f64.to_radians(),
            tool_offset: 3e-3,
        }
    }
}

/// A "true" arm: `nominal` with every row, the base and the tool perturbed as `p` says. The result is
/// a modified-DH chain (no Hayati twist), with the nominal limits.
///
/// ```
/// use kin_calib::synthetic::{perturb, Perturbation};
///
/// let ur5 = kin_robots::ur5::<f64>();
/// let truth = perturb(&ur5, &Perturbation::default(), 1);
/// let q = nalgebra::SVector::<f64, 6>::from_fn(|i, _| 0.3 * i as f64);
/// let miss = (truth.fk(&q).translation.vector - ur5.fk(&q).translation.vector).norm();
/// assert!(miss > 1e-4 && miss < 2e-2);
/// ```
pub fn perturb<const N: usize>(nominal: &Chain<f64, N>, p: &Perturbation, seed: u64) -> Chain<f64, N> {
    let mut rng = Rng::new(seed);
    let joints = nominal.joints().map(|j| {
        let a = j.a() + rng.symmetric(p.length);
        let alpha = j.alpha() + rng.symmetric(p.angle);
        let d = j.d() + rng.symmetric(p.length);
        let theta = j.theta() + rng.symmetric(p.angle);
        let row = match j.kind() {
            JointKind::Revolute => Joint::revolute(a, alpha, d, theta),
            JointKind::Prismatic => Joint::prismatic(a, alpha, theta, d),
        };
        row.with_range(j.limits())
    });
    let base_shift = Isometry3::from_parts(
        Translation3::from(rng.direction() * p.base_offset),
        UnitQuaternion::from_scaled_axis(rng.direction() * p.base_angle),
    );
    let tool = *nominal.tool();
    let tool = Isometry3::from_parts(
        Translation3::from(tool.translation.vector + rng.direction() * p.tool_offset),
        tool.rotation,
    );
    match Chain::new(joints) {
        Ok(c) => c.with_base(base_shift * nominal.base()).with_tool(tool),
        // Finite perturbations of a valid chain are valid; keep the nominal if they were not.
        Err(_) => nominal.clone(),
    }
}

/// `count` configurations drawn by [`Chain::random_configuration`] (uniform within the limits,
/// continuous revolute joints in `[-pi, pi)`, unbounded prismatic ones in `[-1, 1)` m) from a
/// [`SplitMix64`] seeded with `seed`.
pub fn configurations<const N: usize>(chain: &Chain<f64, N>, count: usize, seed: u64) -> Vec<SVector<f64, N>> {
    let mut rng = SplitMix64::new(seed);
    (0..count).map(|_| chain.random_configuration(&mut rng)).collect()
}

/// Position measurements of `truth` at `configurations`, each axis with Gaussian noise of standard
/// deviation `sigma` (metres; 0 for exact measurements).
///
/// ```
/// use kin_calib::synthetic::{configurations, measure};
///
/// let ur5 = kin_robots::ur5::<f64>();
/// let m = measure(&ur5, &configurations(&ur5, 10, 3), 0.0, 4);
/// assert_eq!(m[0].position.coords, ur5.fk(&m[0].q).translation.vector);
/// ```
pub fn measure<const N: usize>(
    truth: &Chain<f64, N>,
    configurations: &[SVector<f64, N>],
    sigma: f64,
    seed: u64,
) -> Vec<Measurement<N>> {
    let mut rng = Rng::new(seed);
    configurations
        .iter()
        .map(|q| {
            let p = truth.fk(q).translation.vector;
            let noise = Vector3::new(rng.normal(), rng.normal(), rng.normal()) * sigma;
            Measurement::position(*q, Point3::from(p + noise))
        })
        .collect()
}

/// Pose measurements of `truth` at `configurations`: positions with Gaussian noise `sigma` per axis
/// (metres), rotations turned by a Gaussian angle of deviation `angle_sigma` per axis (radians).
pub fn measure_poses<const N: usize>(
    truth: &Chain<f64, N>,
    configurations: &[SVector<f64, N>],
    sigma: f64,
    angle_sigma: f64,
    seed: u64,
) -> Vec<Measurement<N>> {
    let mut rng = Rng::new(seed);
    configurations
        .iter()
        .map(|q| {
            let pose = truth.fk(q);
            let noise = Vector3::new(rng.normal(), rng.normal(), rng.normal()) * sigma;
            let turn = Vector3::new(rng.normal(), rng.normal(), rng.normal()) * angle_sigma;
            let noisy = Isometry3::from_parts(
                Translation3::from(pose.translation.vector + noise),
                pose.rotation * UnitQuaternion::from_scaled_axis(turn),
            );
            Measurement::pose(*q, &noisy)
        })
        .collect()
}

/// A "true" arm whose nearly parallel axes are also tilted sideways: `perturb(nominal, p, seed)`, then
/// every row `i >= 2` whose axis is parallel to the previous one (`sin alpha_{i-1} = 0` in the
/// nominal table) turned by a uniform angle in `±tilt` about `y_{i-1}` (Hayati's twist). Modified DH
/// can hold such an arm only with a far-away common normal: the returned chain (converted exactly
/// by kin-urdf) has `d` values of about `|a| / tilt`, as real UR arms' factory tables do.
///
/// ```
/// use kin_calib::synthetic::{tilted, Perturbation};
///
/// let truth = tilted(&kin_robots::ur5::<f64>(), &Perturbation::default(), 0.05f64.to_radians(), 3);
/// assert!(truth.joints().iter().any(|j| j.d().abs() > 10.0));
/// ```
pub fn tilted<const N: usize>(nominal: &Chain<f64, N>, p: &Perturbation, tilt: f64, seed: u64) -> Chain<f64, N> {
    let base = perturb(nominal, p, seed);
    let mut rng = Rng::new(seed ^ 0x5EED);
    let mut values = crate::model::nominal_values(&base);
    // Base and tool are the perturbed chain's own: express them as corrections of themselves.
    for (i, j) in nominal.joints().iter().enumerate() {
        if i > 0 && j.alpha().sin().abs() < 1e-12 {
            values[crate::model::PER_ROW * i + 2] = rng.symmetric(tilt);
        }
    }
    let xml = crate::result::model_urdf(&base, &values, "tilted");
    kin_urdf::load_table(&xml, "base_link", "tool").and_then(|t| t.to_chain()).unwrap_or(base)
}
