//! `urdf_load`: arbitrary bytes as URDF text, loaded between links picked from the file, for several
//! `N` and in `f64` and `f32`.
//!
//! Properties: parsing gives [`UrdfError::Xml`], [`UrdfError::TooLarge`], [`UrdfError::DuplicateLink`] or a
//! model; a path between two of its links gives a
//! typed error, the same from every entry point (`Urdf::path`, `load_chain`, `movable_joint_count`,
//! `joint_names`); a path converts to a DH table; `load_chain::<_, N>` fails with `JointCount`
//! exactly when `N` is not the path's joint count; and a loaded chain has the kinematic properties of
//! [`checks::kinematics`] and (in `f64`, for files of moderate size) the same tip pose as the URDF's
//! own joint-by-joint product, [`kin_urdf::UrdfPath::tip_pose`].

use kin_core::Chain;
use kin_urdf::{Urdf, UrdfError, UrdfPath};
use nalgebra::{RealField, SVector};

use crate::checks;

/// Configurations for a chain: a fixed pattern, and its opposite.
fn probes<T: RealField + Copy, const N: usize>() -> Vec<SVector<T, N>> {
    let pattern = [0.3, -0.7, 1.1, -1.3, 0.9, -0.2, 0.6, 1.7];
    vec![
        SVector::from_fn(|i, _| nalgebra::convert(pattern[i % 8])),
        SVector::from_fn(|i, _| nalgebra::convert(-pattern[(i + 3) % 8])),
    ]
}

/// The size of the path's geometry at `q`: the lengths of the offsets between consecutive links (at
/// `q` and at zero), plus the joint travel.
fn path_size(path: &UrdfPath, q: &[f64]) -> f64 {
    let step = |p: Result<Vec<(&str, nalgebra::Isometry3<f64>)>, UrdfError>| {
        p.map_or(f64::INFINITY, |p| {
            p.windows(2).map(|w| (w[1].1.translation.vector - w[0].1.translation.vector).norm()).sum::<f64>()
        })
    };
    step(path.link_poses(q)).max(step(path.link_poses(&vec![0.0; q.len()]))) + q.iter().map(|x| x.abs()).sum::<f64>()
}

fn load<T: RealField + Copy, const N: usize>(path: &UrdfPath) -> Option<Chain<T, N>> {
    match path.chain::<T, N>() {
        Ok(chain) => {
            assert_eq!(N, path.dof(), "a chain of {N} joints from a path of {}", path.dof());
            for (joint, limits) in chain.joints().iter().zip(path.limits()) {
                let same = match (joint.limits(), limits) {
                    (kin_core::Limits::Continuous, kin_core::Limits::Continuous) => true,
                    (kin_core::Limits::Bounded { lower, upper }, kin_core::Limits::Bounded { lower: l, upper: u }) => {
                        checks::f(lower) == checks::f(nalgebra::convert::<f64, T>(l))
                            && checks::f(upper) == checks::f(nalgebra::convert::<f64, T>(u))
                    }
                    _ => false,
                };
                assert!(same, "the chain's limits {:?} are not the file's {limits:?}", joint.limits());
            }
            for q in checks::configurations(&chain, &probes()) {
                checks::kinematics(&chain, &q);
            }
            Some(chain)
        }
        Err(UrdfError::JointCount { expected, found, .. }) => {
            assert_eq!((expected, found), (N, path.dof()), "wrong JointCount");
            assert_ne!(N, path.dof(), "JointCount with the right count");
            None
        }
        Err(UrdfError::Chain(e)) => {
            assert_eq!(N, path.dof(), "{e} before the joint count was checked");
            None
        }
        Err(UrdfError::MimicJoint { .. }) => {
            assert!(!path.coupling().is_identity(), "MimicJoint for a path without mimic joints");
            None
        }
        Err(e) => panic!("load_chain of a valid path failed with {e:?}"),
    }
}

/// The chain's FK agrees with the URDF's own product of joint transforms (the conversion is exact to
/// rounding, see `kin_urdf::ConvertOptions`), for paths of moderate size.
fn agrees_with_urdf<const N: usize>(path: &UrdfPath, chain: &Chain<f64, N>) {
    for q in checks::configurations(chain, &probes()) {
        let Ok(tip) = path.tip_pose(q.as_slice()) else { panic!("tip_pose refused {N} values") };
        let size = path_size(path, q.as_slice());
        if !(size < 1e6) || !checks::iso_finite(&tip) {
            continue;
        }
        let diff = (chain.fk_matrix(&q).to_homogeneous() - tip.to_homogeneous()).abs();
        let dt = diff.fixed_view::<3, 1>(0, 3).max();
        let dr = diff.fixed_view::<3, 3>(0, 0).max();
        let tol = 1e-7 * (1.0 + size);
        assert!(
            dt <= tol && dr <= 1e-7 * (1.0 + size),
            "FK differs from the URDF's tip pose by {dt:e} m and {dr:e} at q = {q:?} (size {size:e}) from {} to {}",
            path.base_link(),
            path.tip_link()
        );
    }
}

/// Loads the path's chain with `N` joints (in `f64` and `f32`) and checks it; with `entry`, also
/// through [`kin_urdf::load_chain`] from the text, which must give the same chain.
fn with_n<const N: usize>(xml: &str, path: &UrdfPath, entry: bool) {
    let chain = load::<f64, N>(path);
    if let Some(chain) = &chain {
        agrees_with_urdf(path, chain);
    }
    if entry {
        let loaded = kin_urdf::load_chain::<f64, N>(xml, path.base_link(), path.tip_link()).ok();
        assert_eq!(loaded, chain, "load_chain differs from Urdf::parse(..).path(..).chain()");
    }
    load::<f32, N>(path);
}

/// Checks the path from `base` to `tip`; with `entry`, also that the text-level entry points
/// (`movable_joint_count`, `joint_names`, `load_chain`), which parse the text again, agree.
fn check_path(xml: &str, urdf: &Urdf, base: &str, tip: &str, entry: bool) {
    let path = match urdf.path(base, tip) {
        Err(e) => {
            if entry {
                let count = kin_urdf::movable_joint_count(xml, base, tip);
                assert_eq!(count.as_ref().err(), Some(&e), "movable_joint_count disagrees with Urdf::path");
                let names = kin_urdf::joint_names(xml, base, tip);
                assert_eq!(names.as_ref().err(), Some(&e), "joint_names disagrees with Urdf::path");
                assert_eq!(kin_urdf::load_chain::<f64, 6>(xml, base, tip).as_ref().err(), Some(&e));
            }
            assert!(
                !matches!(e, UrdfError::Xml { .. } | UrdfError::JointCount { .. } | UrdfError::Chain(_)),
                "Urdf::path failed with {e:?}"
            );
            return;
        }
        Ok(path) => path,
    };
    let dof = path.dof();
    let names: Vec<String> = path.joint_names().into_iter().map(String::from).collect();
    if entry {
        assert_eq!(kin_urdf::movable_joint_count(xml, base, tip), Ok(dof), "movable_joint_count disagrees");
        assert_eq!(kin_urdf::joint_names(xml, base, tip).as_ref(), Ok(&names), "joint_names disagrees");
    }
    assert_eq!(names.len(), dof);
    assert_eq!(path.joint_kinds().len(), dof);
    assert_eq!(path.limits().len(), dof);
    assert_eq!(path.link_names().len(), path.link_poses(&vec![0.0; dof]).map(|p| p.len()).unwrap_or(usize::MAX));
    let table = path.table().expect("a valid path converts to a table");
    assert_eq!(table.dof(), dof);
    assert_eq!(table.names, names);
    assert_eq!(table.links.len(), path.link_names().len());
    match dof {
        0 => with_n::<0>(xml, &path, entry),
        1 => with_n::<1>(xml, &path, entry),
        2 => with_n::<2>(xml, &path, entry),
        3 => with_n::<3>(xml, &path, entry),
        4 => with_n::<4>(xml, &path, entry),
        5 => with_n::<5>(xml, &path, entry),
        6 => with_n::<6>(xml, &path, entry),
        7 => with_n::<7>(xml, &path, entry),
        8 => with_n::<8>(xml, &path, entry),
        _ => {}
    }
    // The other sizes are refused, by count.
    for n in [1, 4, 6, 7] {
        if n != dof {
            let built = match n {
                1 => load::<f64, 1>(&path).is_some(),
                4 => load::<f64, 4>(&path).is_some(),
                6 => load::<f64, 6>(&path).is_some(),
                _ => load::<f64, 7>(&path).is_some(),
            };
            assert!(!built);
        }
    }
}

/// The check of the `urdf_load` target.
pub fn check(data: &[u8]) {
    let xml = String::from_utf8_lossy(data);
    let urdf = match Urdf::parse(&xml) {
        Ok(urdf) => urdf,
        Err(e) => {
            // Parsing refuses malformed text, over-long documents and repeated link names, nothing else.
            assert!(
                matches!(e, UrdfError::Xml { .. } | UrdfError::TooLarge { .. } | UrdfError::DuplicateLink { .. }),
                "parse failed with {e:?}"
            );
            // The same text is refused again, with the same variant. (For `Xml`, not with the same
            // message: urdf-rs re-serialises the document with its attributes in hash order before
            // parsing it, and the position in the message is in that text; see docs/reliability.md.)
            let again = kin_urdf::load_chain::<f64, 1>(&xml, "a", "b");
            let same = match (&e, &again) {
                (UrdfError::Xml { .. }, Err(UrdfError::Xml { .. })) => true,
                (other, Err(second)) => other == second,
                (_, Ok(_)) => false,
            };
            assert!(same, "refused with {e:?}, then {again:?}");
            return;
        }
    };
    let links: Vec<&str> = urdf.link_names().collect();
    // Every pair of the first five links, the first to the last and back, and unknown links; the
    // text-level entry points (which parse again) only for the first to the last.
    let first = &links[..links.len().min(5)];
    for &b in first {
        for &t in first {
            check_path(&xml, &urdf, b, t, false);
        }
    }
    if let (Some(&a), Some(&z)) = (links.first(), links.last()) {
        check_path(&xml, &urdf, a, z, true);
        check_path(&xml, &urdf, z, a, false);
        check_path(&xml, &urdf, "", z, false);
        check_path(&xml, &urdf, a, "", false);
    }
}
