//! `robot_file`: arbitrary text read as a TOML and as a JSON robot file (kin-core's `serde` feature).
//!
//! Properties: reading gives a typed error or a file; a file's chain, for every `N` from 0 to 8 and in
//! `f64` and `f32`, is a typed error (`JointCount` exactly when `N` is not the file's number of joints)
//! or a chain with the kinematic properties of [`checks::kinematics`]. What reads also writes: TOML
//! output reads back to the same TOML, JSON output (when every number is finite) to the same file, and
//! a chain saved with its names and read back is the same chain (the documented exact round trip).

use kin_core::robot_file::{FORMAT, RobotFile, RobotFileError};
use kin_core::{Chain, KinError};
use nalgebra::{RealField, SVector};

use crate::checks;

/// A few configurations to check a chain at (`q[i] = k * 0.37 * (i + 1)`, folded into a moderate
/// range), besides those of [`checks::configurations`].
fn probes<T: RealField + Copy, const N: usize>() -> Vec<SVector<T, N>> {
    (1..=2).map(|k| SVector::from_fn(|i, _| nalgebra::convert(((k * (i + 1)) as f64 * 0.37).sin() * 2.5))).collect()
}

fn chain_of<T: RealField + Copy, const N: usize>(file: &RobotFile) -> Option<Chain<T, N>> {
    match file.to_chain::<T, N>() {
        Ok(chain) => {
            assert_eq!(N, file.dof(), "a chain of {N} joints from a file of {}", file.dof());
            for q in checks::configurations(&chain, &probes()) {
                checks::kinematics(&chain, &q);
            }
            Some(chain)
        }
        Err(RobotFileError::JointCount { expected, found }) => {
            assert_eq!((expected, found), (N, file.dof()), "wrong JointCount");
            assert_ne!(N, file.dof(), "JointCount with the right count");
            None
        }
        Err(e @ (RobotFileError::BothRotations { .. } | RobotFileError::BadQuaternion { .. })) => {
            assert_eq!(N, file.dof(), "{e} before the joint count was checked");
            None
        }
        Err(RobotFileError::Chain(e)) => {
            assert_eq!(N, file.dof(), "{e} before the joint count was checked");
            assert!(
                matches!(
                    e,
                    KinError::NonFiniteParameter { .. }
                        | KinError::NonFiniteLimit { .. }
                        | KinError::InvertedLimits { .. }
                        | KinError::NonFiniteTransform { .. }
                ),
                "{e:?}"
            );
            None
        }
        Err(e) => panic!("to_chain of a read file failed with {e:?}"),
    }
}

/// The chain of an `f64` file, saved with its names and read back, is the same chain.
fn chain_round_trip<const N: usize>(file: &RobotFile) {
    let Some(chain) = chain_of::<f64, N>(file) else { return };
    let names: [&str; N] = core::array::from_fn(|i| file.joints[i].name.as_str());
    let saved = RobotFile::from_chain(&chain, &file.name, names);
    assert_eq!(saved.to_chain::<f64, N>().as_ref(), Ok(&chain), "from_chain/to_chain is not exact");
    let toml = saved.to_toml().expect("a file made by from_chain writes as TOML");
    let back = RobotFile::from_toml(&toml).expect("a written file reads back");
    assert_eq!(back.to_chain::<f64, N>().as_ref(), Ok(&chain), "the TOML round trip changed the chain\n{toml}");
    let json = saved.to_json().expect("a file made by from_chain writes as JSON");
    let back = RobotFile::from_json(&json).expect("written JSON reads back");
    assert_eq!(back.to_chain::<f64, N>().as_ref(), Ok(&chain), "the JSON round trip changed the chain\n{json}");
}

fn chains<const N: usize>(file: &RobotFile) {
    chain_round_trip::<N>(file);
    chain_of::<f32, N>(file);
}

fn finite_numbers(file: &RobotFile) -> bool {
    let pose = |p: &kin_core::robot_file::Pose| {
        p.xyz.iter().chain(p.rpy.iter().flatten()).chain(p.quat_xyzw.iter().flatten()).all(|x| x.is_finite())
    };
    pose(&file.base)
        && pose(&file.tool)
        && file
            .joints
            .iter()
            .all(|j| [j.a, j.alpha, j.d, j.theta].iter().chain(j.limits.iter().flatten()).all(|x| x.is_finite()))
}

fn check_file(file: &RobotFile) {
    assert_eq!(file.format, FORMAT, "read a file of another format");
    assert_eq!(file.joint_names().len(), file.dof());
    // Writing never fails, and what is written reads back as written.
    let toml = file.to_toml().expect("a read file writes as TOML");
    let again = RobotFile::from_toml(&toml).expect("written TOML reads back");
    assert_eq!(again.to_toml().as_ref(), Ok(&toml), "TOML does not round-trip");
    if finite_numbers(file) {
        let json = file.to_json().expect("a read file writes as JSON");
        assert_eq!(RobotFile::from_json(&json).as_ref(), Ok(file), "JSON does not round-trip\n{json}");
    }
    chains::<0>(file);
    chains::<1>(file);
    chains::<2>(file);
    chains::<3>(file);
    chains::<4>(file);
    chains::<5>(file);
    chains::<6>(file);
    chains::<7>(file);
    chains::<8>(file);
}

/// The check of the `robot_file` target.
pub fn check(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    match RobotFile::from_toml(&text) {
        Ok(file) => check_file(&file),
        Err(RobotFileError::Toml { .. } | RobotFileError::Format { .. }) => {}
        Err(e) => panic!("from_toml failed with {e:?}"),
    }
    match RobotFile::from_json(&text) {
        Ok(file) => check_file(&file),
        Err(RobotFileError::Json { .. } | RobotFileError::Format { .. }) => {}
        Err(e) => panic!("from_json failed with {e:?}"),
    }
}
