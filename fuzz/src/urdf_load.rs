//! `urdf_load`: arbitrary bytes as URDF text, loaded between links picked from the file, for several
//! `N` and in `f64` and `f32`.
//!
//! Properties: parsing gives [`UrdfError::Xml`] or a model; a path between two of its links gives a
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

/// The size of the path's geometry: the sum of its joints' offsets (and prismatic travel at `q`).
fn path_size(xml: &str, base: &str, tip: &str, q: &[f64]) -> f64 {
    // The URDF's own link poses, walked: the offsets between consecutive links bound every position.
    let Ok(path) = Urdf::parse(xml).and_then(|u| u.path(base, tip)) else { return f64::INFINITY };
    let Ok(poses) = path.link_poses(q) else { return f64::INFINITY };
    let zero = path.link_poses(&vec![0.0; q.len()]).unwrap_or_default();
    let step = |p: &[(&str, nalgebra::Isometry3<f64>)]| {
        p.windows(2).map(|w| (w[1].1.translation.vector - w[0].1.translation.vector).norm()).sum::<f64>()
    };
    step(&poses).max(step(&zero)) + q.iter().map(|x| x.abs()).sum::<f64>()
}

fn load<T: RealField + Copy, const N: usize>(xml: &str, path: &UrdfPath) -> Option<Chain<T, N>> {
    let (base, tip) = (path.base_link(), path.tip_link());
    match kin_urdf::load_chain::<T, N>(xml, base, tip) {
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
        Err(e) => panic!("load_chain of a valid path failed with {e:?}"),
    }
}

/// The chain's FK agrees with the URDF's own product of joint transforms (the conversion is exact to
/// rounding, see `kin_urdf::ConvertOptions`), for paths of moderate size.
fn agrees_with_urdf<const N: usize>(xml: &str, path: &UrdfPath, chain: &Chain<f64, N>) {
    for q in checks::configurations(chain, &probes()) {
        let Ok(tip) = path.tip_pose(q.as_slice()) else { panic!("tip_pose refused {N} values") };
        let size = path_size(xml, path.base_link(), path.tip_link(), q.as_slice());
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

fn with_n<const N: usize>(xml: &str, path: &UrdfPath) {
    if let Some(chain) = load::<f64, N>(xml, path) {
        agrees_with_urdf(xml, path, &chain);
    }
    load::<f32, N>(xml, path);
}

fn check_path(xml: &str, urdf: &Urdf, base: &str, tip: &str) {
    let path = urdf.path(base, tip);
    let count = kin_urdf::movable_joint_count(xml, base, tip);
    let names = kin_urdf::joint_names(xml, base, tip);
    let path = match path {
        Err(e) => {
            assert_eq!(count.as_ref(), Err(&e), "movable_joint_count disagrees with Urdf::path");
            assert_eq!(names.as_ref(), Err(&e), "joint_names disagrees with Urdf::path");
            assert_eq!(kin_urdf::load_chain::<f64, 6>(xml, base, tip).as_ref().err(), Some(&e));
            assert!(
                !matches!(e, UrdfError::Xml { .. } | UrdfError::JointCount { .. } | UrdfError::Chain(_)),
                "Urdf::path failed with {e:?}"
            );
            return;
        }
        Ok(path) => path,
    };
    let dof = path.dof();
    assert_eq!(count.as_ref(), Ok(&dof), "movable_joint_count disagrees with Urdf::path");
    let names = names.expect("joint_names of a valid path");
    assert_eq!(names.len(), dof);
    assert_eq!(path.joint_kinds().len(), dof);
    assert_eq!(path.link_names().len(), path.link_poses(&vec![0.0; dof]).map(|p| p.len()).unwrap_or(usize::MAX));
    let table = path.table().expect("a valid path converts to a table");
    assert_eq!(table.dof(), dof);
    assert_eq!(table.names, names);
    assert_eq!(table.links.len(), path.link_names().len());
    match dof {
        0 => with_n::<0>(xml, &path),
        1 => with_n::<1>(xml, &path),
        2 => with_n::<2>(xml, &path),
        3 => with_n::<3>(xml, &path),
        4 => with_n::<4>(xml, &path),
        5 => with_n::<5>(xml, &path),
        6 => with_n::<6>(xml, &path),
        7 => with_n::<7>(xml, &path),
        8 => with_n::<8>(xml, &path),
        _ => {}
    }
    // The wrong sizes are refused by count.
    for n in [1, 4, 6, 7] {
        if n != dof {
            match n {
                1 => load::<f64, 1>(xml, &path).map(|_| ()),
                4 => load::<f64, 4>(xml, &path).map(|_| ()),
                6 => load::<f64, 6>(xml, &path).map(|_| ()),
                _ => load::<f64, 7>(xml, &path).map(|_| ()),
            };
        }
    }
}

/// The check of the `urdf_load` target.
pub fn check(data: &[u8]) {
    let xml = String::from_utf8_lossy(data);
    let urdf = match Urdf::parse(&xml) {
        Ok(urdf) => urdf,
        Err(e) => {
            assert!(matches!(e, UrdfError::Xml { .. }), "parse failed with {e:?}");
            assert_eq!(kin_urdf::load_chain::<f64, 1>(&xml, "a", "b").err(), Some(e));
            return;
        }
    };
    let links: Vec<&str> = urdf.link_names().collect();
    let mut pairs = Vec::new();
    let first = &links[..links.len().min(6)];
    for &b in first {
        for &t in first {
            pairs.push((b, t));
        }
    }
    if let (Some(&a), Some(&z)) = (links.first(), links.last()) {
        pairs.extend([(a, z), (z, a), ("", z), (a, "")]);
    }
    for (base, tip) in pairs {
        check_path(&xml, &urdf, base, tip);
    }
}
