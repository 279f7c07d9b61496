//! Which body pairs are checked for self-collision: all but adjacent ones, those in collision nearly
//! always, and those the user (or an SRDF) disabled.

use kin_core::{DynChain, JointKind, Limits, SplitMix64};
use nalgebra::Isometry3;

use crate::geometry::RobotGeometry;
use crate::{Body, BodyFrame, Exclusion, ExclusionReason, ModelError};

/// How the excluded pairs are chosen.
///
/// ```
/// let options = kin_collision::PairOptions::default();
/// assert_eq!(options.samples, 1000);
/// assert_eq!(options.always_fraction, 0.95);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct PairOptions {
    /// Random configurations within the limits drawn to find pairs that always collide (the rule of
    /// [`kin_core::Chain::random_configuration`]).
    pub samples: usize,
    /// The seed of the [`SplitMix64`] generator that draws them.
    pub seed: u64,
    /// A pair in collision in at least this fraction of the samples is excluded as "always".
    pub always_fraction: f64,
    /// Pairs the user disables, by URDF link name (each link is mapped to the body that holds it; a pair
    /// within one body is ignored).
    pub disabled: Vec<(String, String)>,
}

impl Default for PairOptions {
    fn default() -> Self {
        PairOptions { samples: 1000, seed: 0x5eed, always_fraction: 0.95, disabled: Vec::new() }
    }
}

impl core::fmt::Display for ExclusionReason {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            ExclusionReason::Adjacent => "adjacent",
            ExclusionReason::Always => "always",
            ExclusionReason::User => "user",
        })
    }
}

/// The result of [`choose_pairs`]: body pairs (indices, `a < b`) that are checked, and those excluded.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Pairs {
    /// Checked for self-collision.
    pub checked: Vec<(usize, usize)>,
    /// Not checked, each with its reason.
    pub excluded: Vec<Exclusion>,
}

/// The `(link1, link2)` pairs of an SRDF's `<disable_collisions>` elements, in file order.
///
/// # Errors
/// [`ModelError::Xml`] for text that is not XML; [`ModelError::BadAttribute`] for an element without
/// `link1` or `link2`.
///
/// ```
/// let srdf = r#"<robot name="r"><disable_collisions link1="a" link2="b" reason="Never"/></robot>"#;
/// assert_eq!(kin_collision::srdf_disabled_pairs(srdf)?, vec![("a".to_string(), "b".to_string())]);
/// # Ok::<(), kin_collision::ModelError>(())
/// ```
pub fn srdf_disabled_pairs(xml: &str) -> Result<Vec<(String, String)>, ModelError> {
    let doc = roxmltree::Document::parse(xml).map_err(|e| ModelError::Xml { message: e.to_string() })?;
    doc.root_element()
        .children()
        .filter(|n| n.has_tag_name("disable_collisions"))
        .map(|n| {
            let get = |attribute: &str| {
                n.attribute(attribute).map(str::to_owned).ok_or_else(|| ModelError::BadAttribute {
                    link: n.attribute("link1").unwrap_or_default().to_owned(),
                    element: "disable_collisions".to_owned(),
                    attribute: attribute.to_owned(),
                    value: String::new(),
                })
            };
            Ok((get("link1")?, get("link2")?))
        })
        .collect()
}

/// The world pose of a body's frame, from the chain's link frames.
fn frame_pose(frames: &[Isometry3<f64>], frame: BodyFrame) -> Isometry3<f64> {
    match frame {
        BodyFrame::Base => Isometry3::identity(),
        BodyFrame::Link(i) => frames[i],
    }
}

/// Splits every body pair `(a, b)`, `a < b`, into checked pairs and exclusions.
///
/// Reasons, in this order: bodies `k` and `k + 1` are [`ExclusionReason::Adjacent`] (one joint joins
/// them); pairs in `options.disabled` are [`ExclusionReason::User`]; pairs whose spheres overlap in at
/// least `options.always_fraction` of `options.samples` random configurations within the chain's limits
/// are [`ExclusionReason::Always`] (as MoveIt's setup assistant does). `bodies` are the fitted bodies,
/// `geometry` maps link names to bodies, `chain` moves them.
///
/// # Errors
/// [`ModelError::UnknownLink`] for a disabled pair naming a link of no body.
///
/// ```
/// use kin_collision::{Body, BodyFrame, ExclusionReason, PairOptions, RobotGeometry, Sphere, choose_pairs};
/// let xml = r#"<robot name="r"><link name="a"/><link name="b"/><link name="c"/>
///   <joint name="j1" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint>
///   <joint name="j2" type="continuous"><parent link="b"/><child link="c"/><origin xyz="1 0 0"/><axis xyz="0 0 1"/></joint>
///   </robot>"#;
/// let geometry = RobotGeometry::from_urdf(xml, "a", "c", &Default::default())?;
/// let chain = kin_urdf::load_dyn_chain::<f64>(xml, Some("a"), Some("c"))?;
/// let ball = |x: f64| vec![Sphere { center: nalgebra::Point3::new(x, 0.0, 0.0), radius: 0.1 }];
/// let bodies = vec![
///     Body { name: "a".into(), frame: BodyFrame::Base, spheres: ball(0.0) },
///     Body { name: "b".into(), frame: BodyFrame::Link(0), spheres: ball(0.5) },
///     Body { name: "c".into(), frame: BodyFrame::Link(1), spheres: ball(0.5) },
/// ];
/// let pairs = choose_pairs(&geometry, &bodies, &chain, &PairOptions::default())?;
/// assert_eq!(pairs.checked, vec![(0, 2)]);
/// assert!(pairs.excluded.iter().all(|e| e.reason == ExclusionReason::Adjacent));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn choose_pairs(
    geometry: &RobotGeometry,
    bodies: &[Body],
    chain: &DynChain<f64>,
    options: &PairOptions,
) -> Result<Pairs, ModelError> {
    let body_of = |link: &str| -> Result<usize, ModelError> {
        geometry
            .bodies
            .iter()
            .position(|b| b.links.iter().any(|l| l == link) || b.name == link)
            .ok_or_else(|| ModelError::UnknownLink { link: link.to_owned() })
    };
    let n = bodies.len();
    let mut reason: Vec<Option<ExclusionReason>> = vec![None; n * n];
    for a in 0..n.saturating_sub(1) {
        reason[a * n + a + 1] = Some(ExclusionReason::Adjacent);
    }
    for (l1, l2) in &options.disabled {
        let (a, b) = (body_of(l1)?, body_of(l2)?);
        let (a, b) = (a.min(b), a.max(b));
        if a != b && a < n && b < n && reason[a * n + b].is_none() {
            reason[a * n + b] = Some(ExclusionReason::User);
        }
    }
    // Sampling: how often each remaining pair's spheres overlap.
    let mut hits = vec![0usize; n * n];
    let mut rng = SplitMix64::new(options.seed);
    let mut world: Vec<Vec<(nalgebra::Point3<f64>, f64)>> = vec![Vec::new(); n];
    for _ in 0..options.samples {
        let q: Vec<f64> = chain
            .joints()
            .iter()
            .map(|j| {
                let u = rng.next_f64();
                match (j.limits(), j.kind()) {
                    (Limits::Bounded { lower, upper }, _) => (lower * (1.0 - u) + upper * u).clamp(lower, upper),
                    (Limits::Continuous, JointKind::Revolute) => core::f64::consts::PI * (2.0 * u - 1.0),
                    (Limits::Continuous, JointKind::Prismatic) => 2.0 * u - 1.0,
                }
            })
            .collect();
        let frames = chain.link_frames(&q).map_err(kin_urdf::UrdfError::Chain)?;
        for (w, body) in world.iter_mut().zip(bodies) {
            let pose = frame_pose(&frames, body.frame);
            w.clear();
            w.extend(body.spheres.iter().map(|s| (pose * s.center, s.radius)));
        }
        for a in 0..n {
            for b in a + 1..n {
                if reason[a * n + b].is_some() {
                    continue;
                }
                let touch = world[a].iter().any(|(ca, ra)| world[b].iter().any(|(cb, rb)| (ca - cb).norm() < ra + rb));
                hits[a * n + b] += usize::from(touch);
            }
        }
    }
    let mut checked = Vec::new();
    let mut excluded = Vec::new();
    for a in 0..n {
        for b in a + 1..n {
            let always =
                options.samples > 0 && hits[a * n + b] as f64 >= options.always_fraction * options.samples as f64;
            match reason[a * n + b].or(always.then_some(ExclusionReason::Always)) {
                Some(reason) => excluded.push(Exclusion { a, b, reason }),
                None => checked.push((a, b)),
            }
        }
    }
    Ok(Pairs { checked, excluded })
}
