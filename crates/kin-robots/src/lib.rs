#![doc = include_str!("../README.md")]
#![no_std]
#![forbid(unsafe_code)]
#![cfg_attr(not(test), deny(clippy::unwrap_used, clippy::expect_used))]

use core::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

use kin_core::{Chain, Joint};
use nalgebra::{RealField, Translation3};

/// One modified-DH row `(a_{i-1}, alpha_{i-1}, d_i, theta_i offset, lower, upper)` in `f64`.
type Row = (f64, f64, f64, f64, f64, f64);

fn revolute<T: RealField + Copy>(&(a, alpha, d, theta, lo, hi): &Row) -> Joint<T> {
    let c = nalgebra::convert::<f64, T>;
    Joint::revolute(c(a), c(alpha), c(d), c(theta)).with_limits(c(lo), c(hi))
}

fn prismatic<T: RealField + Copy>(&(a, alpha, d, theta, lo, hi): &Row) -> Joint<T> {
    let c = nalgebra::convert::<f64, T>;
    Joint::prismatic(c(a), c(alpha), c(theta), c(d)).with_limits(c(lo), c(hi))
}

/// Builds a chain from constant tables that the tests check; they are finite and not inverted, so
/// construction cannot fail.
#[allow(clippy::expect_used)]
fn build<T: RealField + Copy, const N: usize>(joints: [Joint<T>; N], tool: [f64; 3]) -> Chain<T, N> {
    let c = nalgebra::convert::<f64, T>;
    Chain::new(joints)
        .expect("kin-robots tables are finite and their limits ordered (checked by the tests)")
        .with_tool(Translation3::new(c(tool[0]), c(tool[1]), c(tool[2])).into())
}

/// The 4-joint excavator arm of the lab report kin began from: swing, boom, stick and bucket.
///
/// Modified DH rows `(a_{i-1}, alpha_{i-1}, d_i)`, all joints revolute with zero offset and limits
/// `[-pi, pi]`:
///
/// | i | a_{i-1} (m) | alpha_{i-1} (rad) | d_i (m) |
/// |---|---|---|---|
/// | 1 | 0 | 0 | 1 |
/// | 2 | -0.3 | pi/2 | 0 |
/// | 3 | -3 | 0 | 0 |
/// | 4 | -2 | 0 | 0 |
///
/// Tool: the bucket tip, at `(-0.5, 0, 0)` in frame {4}. Source: the lab report; the same table as
/// the kin IK workload and reference data.
///
/// ```
/// use nalgebra::{SVector, Vector3};
/// use std::f64::consts::FRAC_PI_4;
///
/// let arm = kin_robots::excavator::<f64>();
/// let tip = arm.fk(&SVector::<f64, 4>::new(0.0, -FRAC_PI_4, FRAC_PI_4, 0.0)).translation.vector;
/// assert!((tip - Vector3::new(-4.9213, 0.0, 3.1213)).norm() < 1e-4);
/// ```
pub fn excavator<T: RealField + Copy>() -> Chain<T, 4> {
    const ROWS: [Row; 4] = [
        (0.0, 0.0, 1.0, 0.0, -PI, PI),
        (-0.3, FRAC_PI_2, 0.0, 0.0, -PI, PI),
        (-3.0, 0.0, 0.0, 0.0, -PI, PI),
        (-2.0, 0.0, 0.0, 0.0, -PI, PI),
    ];
    build(ROWS.each_ref().map(revolute), [-0.5, 0.0, 0.0])
}

/// The Franka Emika Panda, 7 revolute joints, with its flange as the tool.
///
/// | i | a_{i-1} (m) | alpha_{i-1} (rad) | d_i (m) | limits (rad) |
/// |---|---|---|---|---|
/// | 1 | 0 | 0 | 0.333 | ±2.8973 |
/// | 2 | 0 | -pi/2 | 0 | ±1.7628 |
/// | 3 | 0 | pi/2 | 0.316 | ±2.8973 |
/// | 4 | 0.0825 | pi/2 | 0 | [-3.0718, -0.0698] |
/// | 5 | -0.0825 | -pi/2 | 0.384 | ±2.8973 |
/// | 6 | 0 | pi/2 | 0 | [-0.0175, 3.7525] |
/// | 7 | 0.088 | pi/2 | 0 | ±2.8973 |
///
/// Tool: the flange, `(0, 0, 0.107)` in frame {7}. Source: Franka's published modified-DH table and
/// limits (the Franka Control Interface documentation).
///
/// ```
/// let q = nalgebra::SVector::<f64, 7>::zeros();
/// assert!(!kin_robots::panda::<f64>().within_limits(&q)); // joint 4 must be bent
/// ```
pub fn panda<T: RealField + Copy>() -> Chain<T, 7> {
    const ROWS: [Row; 7] = [
        (0.0, 0.0, 0.333, 0.0, -2.8973, 2.8973),
        (0.0, -FRAC_PI_2, 0.0, 0.0, -1.7628, 1.7628),
        (0.0, FRAC_PI_2, 0.316, 0.0, -2.8973, 2.8973),
        (0.0825, FRAC_PI_2, 0.0, 0.0, -3.0718, -0.0698),
        (-0.0825, -FRAC_PI_2, 0.384, 0.0, -2.8973, 2.8973),
        (0.0, FRAC_PI_2, 0.0, 0.0, -0.0175, 3.7525),
        (0.088, FRAC_PI_2, 0.0, 0.0, -2.8973, 2.8973),
    ];
    build(ROWS.each_ref().map(revolute), [0.0, 0.0, 0.107])
}

/// The Panda's published joint velocity limits, rad/s, joints 1 to 7: 2.175 for joints 1-4, 2.61 for
/// joints 5-7.
///
/// Source: Franka Emika, "Robot and interface specifications", Limits for Panda (the Franka Control
/// Interface documentation, frankaemika.github.io/docs/control_parameters.html), `q̇_max`.
///
/// ```
/// assert_eq!(kin_robots::panda_velocity_limits()[4], 2.61);
/// ```
pub fn panda_velocity_limits() -> [f64; 7] {
    [2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61]
}

/// The Panda's published joint acceleration limits, rad/s², joints 1 to 7.
///
/// Source: as [`panda_velocity_limits`], `q̈_max`.
///
/// ```
/// assert_eq!(kin_robots::panda_acceleration_limits(), [15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0]);
/// ```
pub fn panda_acceleration_limits() -> [f64; 7] {
    [15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0]
}

/// The Universal Robots UR5, 6 revolute joints, limits `[-2 pi, 2 pi]`, no tool.
///
/// The manufacturer's standard DH table (d1 = 0.089159, a2 = -0.425, a3 = -0.39225, d4 = 0.10915,
/// d5 = 0.09465, d6 = 0.0823, alpha = (pi/2, 0, 0, pi/2, -pi/2, 0)) converted exactly to modified DH:
///
/// | i | a_{i-1} (m) | alpha_{i-1} (rad) | d_i (m) |
/// |---|---|---|---|
/// | 1 | 0 | 0 | 0.089159 |
/// | 2 | 0 | pi/2 | 0 |
/// | 3 | -0.425 | 0 | 0 |
/// | 4 | -0.39225 | 0 | 0.10915 |
/// | 5 | 0 | pi/2 | 0.09465 |
/// | 6 | 0 | -pi/2 | 0.0823 |
///
/// Source: Universal Robots' published DH parameters for the UR5.
///
/// ```
/// let ur5 = kin_robots::ur5::<f64>();
/// assert_eq!(ur5.dof(), 6);
/// ```
pub fn ur5<T: RealField + Copy>() -> Chain<T, 6> {
    const T2: f64 = 2.0 * PI;
    const ROWS: [Row; 6] = [
        (0.0, 0.0, 0.089159, 0.0, -T2, T2),
        (0.0, FRAC_PI_2, 0.0, 0.0, -T2, T2),
        (-0.425, 0.0, 0.0, 0.0, -T2, T2),
        (-0.39225, 0.0, 0.10915, 0.0, -T2, T2),
        (0.0, FRAC_PI_2, 0.09465, 0.0, -T2, T2),
        (0.0, -FRAC_PI_2, 0.0823, 0.0, -T2, T2),
    ];
    build(ROWS.each_ref().map(revolute), [0.0; 3])
}

/// The Puma 560 in Craig's modified DH, 6 revolute joints, no tool.
///
/// | i | a_{i-1} (m) | alpha_{i-1} (rad) | d_i (m) | limits (rad) |
/// |---|---|---|---|---|
/// | 1 | 0 | 0 | 0 | ±2.7925 (160°) |
/// | 2 | 0 | -pi/2 | 0 | [-0.7854, 3.9270] (-45°, 225°) |
/// | 3 | 0.4318 | 0 | 0.15005 | [-3.9270, 0.7854] (-225°, 45°) |
/// | 4 | 0.0203 | -pi/2 | 0.4318 | [-1.9199, 2.9671] (-110°, 170°) |
/// | 5 | 0 | pi/2 | 0 | ±1.7453 (100°) |
/// | 6 | 0 | -pi/2 | 0 | ±4.6426 (266°) |
///
/// Source: J. J. Craig, *Introduction to Robotics*, the Puma 560 example; the limits are Robotics
/// Toolbox's `Puma560` joint limits, a sampling box (that model's joint-2 zero differs from Craig's).
///
/// ```
/// let puma = kin_robots::puma560::<f64>();
/// assert_eq!(puma.dof(), 6);
/// ```
pub fn puma560<T: RealField + Copy>() -> Chain<T, 6> {
    const ROWS: [Row; 6] = [
        (0.0, 0.0, 0.0, 0.0, -2.792526803190927, 2.792526803190927),
        (0.0, -FRAC_PI_2, 0.0, 0.0, -FRAC_PI_4, 3.9269908169872414),
        (0.4318, 0.0, 0.15005, 0.0, -3.9269908169872414, FRAC_PI_4),
        (0.0203, -FRAC_PI_2, 0.4318, 0.0, -1.9198621771937625, 2.9670597283903604),
        (0.0, FRAC_PI_2, 0.0, 0.0, -1.7453292519943295, 1.7453292519943295),
        (0.0, -FRAC_PI_2, 0.0, 0.0, -4.642575810304916, 4.642575810304916),
    ];
    build(ROWS.each_ref().map(revolute), [0.0; 3])
}

/// The Stanford arm: joints 1, 2, 4, 5, 6 revolute, joint 3 prismatic (0.3048 to 1.27 m), no tool.
///
/// Robotics Toolbox's standard-DH `Stanford` model converted exactly to modified DH:
///
/// | i | kind | a_{i-1} (m) | alpha_{i-1} (rad) | d_i (m) | theta_i (rad) | limits |
/// |---|---|---|---|---|---|---|
/// | 1 | R | 0 | 0 | 0.412 | q1 | ±2.9671 (170°) |
/// | 2 | R | 0 | -pi/2 | 0.154 | q2 | ±2.9671 |
/// | 3 | P | 0 | pi/2 | q3 | -pi/2 | [0.3048, 1.27] m |
/// | 4 | R | 0.0203 | 0 | 0 | q4 | ±2.9671 |
/// | 5 | R | 0 | -pi/2 | 0 | q5 | ±pi/2 |
/// | 6 | R | 0 | pi/2 | 0 | q6 | ±2.9671 |
///
/// Source: V. Scheinman's Stanford arm as tabulated in Robotics Toolbox (`models.DH.Stanford`).
///
/// ```
/// use kin_core::JointKind;
/// let arm = kin_robots::stanford::<f64>();
/// assert_eq!(arm.joints()[2].kind(), JointKind::Prismatic);
/// ```
pub fn stanford<T: RealField + Copy>() -> Chain<T, 6> {
    const L: f64 = 2.9670597283903604;
    const ROWS: [Row; 6] = [
        (0.0, 0.0, 0.412, 0.0, -L, L),
        (0.0, -FRAC_PI_2, 0.154, 0.0, -L, L),
        (0.0, FRAC_PI_2, 0.0, -FRAC_PI_2, 0.30479999999999996, 1.27),
        (0.0203, 0.0, 0.0, 0.0, -L, L),
        (0.0, -FRAC_PI_2, 0.0, 0.0, -FRAC_PI_2, FRAC_PI_2),
        (0.0, FRAC_PI_2, 0.0, 0.0, -L, L),
    ];
    build(
        [
            revolute(&ROWS[0]),
            revolute(&ROWS[1]),
            prismatic(&ROWS[2]),
            revolute(&ROWS[3]),
            revolute(&ROWS[4]),
            revolute(&ROWS[5]),
        ],
        [0.0; 3],
    )
}

/// The names of the robots above, as their robot files and the `kin` command line call them.
pub const NAMES: [&str; 5] = ["excavator", "panda", "ur5", "puma560", "stanford"];

/// The robot file (TOML, `docs/robot-files.md`) of the robot called `name` (one of [`NAMES`]): the
/// same chain as its constructor, with its joints' names. `None` for another name.
///
/// ```
/// let text = kin_robots::robot_file("panda").unwrap();
/// assert!(text.contains("name = \"panda_joint1\""));
/// assert!(kin_robots::robot_file("kuka").is_none());
/// ```
pub fn robot_file(name: &str) -> Option<&'static str> {
    Some(match name {
        "excavator" => include_str!("../robots/excavator.toml"),
        "panda" => include_str!("../robots/panda.toml"),
        "ur5" => include_str!("../robots/ur5.toml"),
        "puma560" => include_str!("../robots/puma560.toml"),
        "stanford" => include_str!("../robots/stanford.toml"),
        _ => return None,
    })
}
