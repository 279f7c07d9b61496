//! The error type of URDF import.

use kin_core::KinError;

/// Why a URDF could not be read, or a path in it could not be converted to a chain.
///
/// Every variant that concerns one element names it: the link or joint, as spelled in the file.
///
/// # When this occurs / how to handle it
/// - [`UrdfError::Xml`]: the text is not well-formed XML or not a `<robot>` description. Fix the file.
/// - [`UrdfError::TooLarge`]: the document exceeds [`Urdf::MAX_BYTES`](crate::Urdf::MAX_BYTES); nothing
///   was parsed.
/// - [`UrdfError::UnknownLink`], [`UrdfError::TipNotBelowBase`]: the base or tip link name is wrong, or
///   swapped. [`Urdf::link_names`](crate::Urdf::link_names) lists the links there are.
/// - [`UrdfError::JointCount`]: the chain's `N` differs from the number of movable joints on the path.
///   The error says how many there are; [`movable_joint_count`](crate::movable_joint_count) tells it
///   up front.
/// - [`UrdfError::UnsupportedJoint`]: the path crosses a joint that a serial chain of revolute and
///   prismatic joints cannot represent. Choose another path or edit the file.
/// - [`UrdfError::MimicJoint`]: a fixed-size chain was asked of a path with a mimic joint on it, whose
///   value follows another joint's. [`DhTable::to_mimic_chain`](crate::DhTable::to_mimic_chain) (and
///   `kin::Robot`) give the path's kinematics in its coordinates.
/// - [`UrdfError::InvalidMimic`]: a mimic joint on the path follows nothing a chain can follow.
/// - [`UrdfError::NonFinite`], [`UrdfError::ZeroAxis`], [`UrdfError::InvertedLimits`],
///   [`UrdfError::MultipleParents`], [`UrdfError::KinematicLoop`], [`UrdfError::DuplicateLink`],
///   [`UrdfError::DanglingJoint`]: the file is invalid URDF.
/// - [`UrdfError::NotSerial`]: [`Urdf::path_or_serial`](crate::Urdf::path_or_serial) was left to find an
///   end of a robot that branches; the error lists its roots and leaves, among which to choose a base and tip.
/// - [`UrdfError::Chain`]: the converted parameters do not make a valid chain in the requested scalar
///   type (for example a length too large for `f32`).
///
/// Retrying with the same input gives the same variant; only an [`UrdfError::Xml`] message's line and
/// column may differ, since the `urdf-rs` parser reorders attributes in hash order before it parses.
///
/// ```
/// let xml = r#"<robot name="r"><link name="a"/><link name="b"/>
///   <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
///     <limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"#;
/// let err = kin_urdf::load_chain::<f64, 2>(xml, "a", "b").unwrap_err();
/// assert_eq!(
///     err,
///     kin_urdf::UrdfError::JointCount { base: "a".into(), tip: "b".into(), expected: 2, found: 1 }
/// );
/// assert!(err.to_string().contains("1 movable joint"));
/// ```
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum UrdfError {
    /// The text is not well-formed XML, or not a URDF `<robot>` (the parser's message).
    #[error("malformed URDF: {message}")]
    Xml {
        /// The XML parser's description of the problem.
        message: String,
    },
    /// The document is larger than [`Urdf::MAX_BYTES`](crate::Urdf::MAX_BYTES).
    #[error("the document is {bytes} bytes long, over the {limit}-byte limit")]
    TooLarge {
        /// The document's length.
        bytes: usize,
        /// The limit.
        limit: usize,
    },
    /// Two `<link>` elements share a name.
    #[error("two links are named `{link}`")]
    DuplicateLink {
        /// The repeated name.
        link: String,
    },
    /// A joint on the path names a parent link that is not declared.
    #[error("joint `{joint}` names link `{link}` as its parent, which is not declared")]
    DanglingJoint {
        /// The joint.
        joint: String,
        /// The undeclared link.
        link: String,
    },
    /// No `<link>` of this name exists.
    #[error("unknown link `{link}`")]
    UnknownLink {
        /// The link name asked for.
        link: String,
    },
    /// The tip link is not a descendant of the base link: walking up from the tip reaches the root of
    /// the tree without passing through the base.
    #[error("link `{tip}` is not below link `{base}`")]
    TipNotBelowBase {
        /// The base link asked for.
        base: String,
        /// The tip link asked for.
        tip: String,
    },
    /// A link is the child of more than one joint (URDF describes trees).
    #[error("link `{link}` is the child of two joints, `{first}` and `{second}`")]
    MultipleParents {
        /// The link with two parents.
        link: String,
        /// The first joint naming it as child.
        first: String,
        /// The second joint naming it as child.
        second: String,
    },
    /// Walking up from the tip came back to a link already visited.
    #[error("the joints above link `{link}` form a loop")]
    KinematicLoop {
        /// A link on the loop.
        link: String,
    },
    /// The chain type's `N` differs from the number of movable joints on the path.
    #[error(
        "the path from `{base}` to `{tip}` has {found} movable joint{}, not {expected}",
        if *found == 1 { "" } else { "s" }
    )]
    JointCount {
        /// The base link.
        base: String,
        /// The tip link.
        tip: String,
        /// The `N` asked for.
        expected: usize,
        /// The number of revolute, continuous and prismatic joints on the path.
        found: usize,
    },
    /// A floating, planar or spherical joint lies on the path.
    #[error("joint `{joint}` on the path is {kind}, which a serial revolute/prismatic chain cannot represent")]
    UnsupportedJoint {
        /// The joint's name.
        joint: String,
        /// `"floating"`, `"planar"` or `"spherical"`.
        kind: &'static str,
    },
    /// A chain of independent joints was asked of a path with a mimic joint on it (its value is tied
    /// to another joint's). [`DhTable::to_mimic_chain`](crate::DhTable::to_mimic_chain) takes such paths.
    #[error(
        "joint `{joint}` on the path mimics joint `{mimics}`, which a chain of independent joints cannot \
         follow: take the table's mimic chain (DhTable::to_mimic_chain)"
    )]
    MimicJoint {
        /// The mimic joint's name.
        joint: String,
        /// The joint it follows.
        mimics: String,
    },
    /// A mimic joint on the path follows nothing a chain can follow.
    #[error("joint `{joint}` on the path mimics `{mimics}`, but {reason}")]
    InvalidMimic {
        /// The mimic joint's name.
        joint: String,
        /// The joint its `<mimic>` tag names.
        mimics: String,
        /// `"its mimic tags form a loop"`, `"the joint it follows is not revolute, continuous or
        /// prismatic"` or `"the joint it mimics is missing"`.
        reason: &'static str,
    },
    /// A number of a joint on the path is NaN or infinite (limits may be infinite: that means no limit).
    #[error("joint `{joint}`: {field} is not finite")]
    NonFinite {
        /// The joint's name.
        joint: String,
        /// `"origin xyz"`, `"origin rpy"`, `"axis"`, `"limit lower"`, `"limit upper"`, `"mimic multiplier"`
        /// or `"mimic offset"`.
        field: &'static str,
    },
    /// A movable joint's axis is the zero vector.
    #[error("joint `{joint}` has a zero axis")]
    ZeroAxis {
        /// The joint's name.
        joint: String,
    },
    /// A movable joint's lower limit exceeds its upper limit.
    #[error("joint `{joint}`: lower limit {lower} exceeds upper limit {upper}")]
    InvertedLimits {
        /// The joint's name.
        joint: String,
        /// The lower limit in the file.
        lower: f64,
        /// The upper limit in the file.
        upper: f64,
    },
    /// The robot is not one serial chain, so a path needs its base and tip links named: it has more
    /// than one root (a link that is no joint's child) or more than one leaf (a link that is no
    /// joint's parent).
    #[error("the robot is not a single serial chain (roots: {}; leaves: {}): name the base and tip links", roots.join(", "), leaves.join(", "))]
    NotSerial {
        /// The links that are no joint's child, in file order.
        roots: Vec<String>,
        /// The links that are no joint's parent, in file order.
        leaves: Vec<String>,
    },
    /// The converted table is not a valid chain in the requested scalar type.
    #[error("the converted chain is invalid: {0}")]
    Chain(#[from] KinError),
}
