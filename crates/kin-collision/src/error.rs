//! The error type of sphere models: reading geometry, choosing pairs, and model files.

use std::path::PathBuf;

/// Why a robot's collision geometry, its pairs or a sphere-model file could not be read.
///
/// Every variant names what is wrong: the link (as spelled in the URDF), the file, the entry and field.
///
/// # When this occurs / how to handle it
/// - [`ModelError::Urdf`], [`ModelError::Xml`], [`ModelError::BadAttribute`]: the URDF (or SRDF) text or
///   the chain's path is invalid. Fix the file or the base and tip names.
/// - [`ModelError::UnknownPackage`], [`ModelError::UnsupportedUri`], [`ModelError::MeshRead`]: a mesh could
///   not be found or read. Pass the folder that holds the package (`package_dirs`), or fix the path.
/// - [`ModelError::EmptyMesh`], [`ModelError::NonFiniteVertex`], [`ModelError::BadShape`]: the geometry
///   itself is invalid (no triangles, NaN or infinite coordinates, a negative or NaN size).
/// - [`ModelError::UnknownLink`]: a disabled pair (or an SRDF entry) names a link the robot does not have.
/// - [`ModelError::File`]: a sphere-model file is malformed; the message names the entry and field.
///
/// ```
/// let err = kin_collision::ModelError::UnknownLink { link: "wrist".into() };
/// assert!(err.to_string().contains("wrist"));
/// ```
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ModelError {
    /// The URDF's kinematics (the chain's path or its conversion) failed.
    #[error("URDF: {0}")]
    Urdf(#[from] kin_urdf::UrdfError),
    /// The text is not well-formed XML, or not a `<robot>`.
    #[error("malformed XML: {message}")]
    Xml {
        /// The parser's message.
        message: String,
    },
    /// An attribute of a link's `<collision>` element (or an SRDF element) is missing or not a number list
    /// of the right length.
    #[error("link `{link}`: bad `{attribute}` on <{element}>: `{value}`")]
    BadAttribute {
        /// The link (or, in an SRDF, the element's first link).
        link: String,
        /// The element, e.g. `box` or `origin`.
        element: String,
        /// The attribute, e.g. `size`.
        attribute: String,
        /// The text found (empty when missing).
        value: String,
    },
    /// A `package://NAME/...` mesh names a package found in none of the package directories.
    #[error("link `{link}`: mesh `{uri}` names package `{package}`, found in none of the package directories")]
    UnknownPackage {
        /// The link.
        link: String,
        /// The package name.
        package: String,
        /// The mesh's `filename` as written.
        uri: String,
    },
    /// A mesh `filename` with a scheme other than `package://` and `file://`.
    #[error("link `{link}`: unsupported mesh URI `{uri}`")]
    UnsupportedUri {
        /// The link.
        link: String,
        /// The mesh's `filename` as written.
        uri: String,
    },
    /// A mesh file is missing, unreadable or not a mesh format that is supported (STL, OBJ, Collada).
    #[error("link `{link}`: cannot read mesh {}: {message}", file.display())]
    MeshRead {
        /// The link.
        link: String,
        /// The resolved file path.
        file: PathBuf,
        /// Why.
        message: String,
    },
    /// A mesh file holds no triangles.
    #[error("link `{link}`: mesh {} has no triangles", file.display())]
    EmptyMesh {
        /// The link.
        link: String,
        /// The resolved file path.
        file: PathBuf,
    },
    /// A mesh file holds a NaN or infinite vertex coordinate (after its scale).
    #[error("link `{link}`: mesh {} has a non-finite vertex", file.display())]
    NonFiniteVertex {
        /// The link.
        link: String,
        /// The resolved file path.
        file: PathBuf,
    },
    /// A primitive's size, a mesh's scale or a sphere's radius is negative, NaN or infinite.
    #[error("link `{link}`: {field} is {value}, not a finite non-negative number")]
    BadShape {
        /// The link (or body).
        link: String,
        /// Which size, e.g. `cylinder radius`.
        field: &'static str,
        /// The value found.
        value: f64,
    },
    /// A disabled pair names a link (or body) the robot does not have.
    #[error("unknown link `{link}` in a disabled pair")]
    UnknownLink {
        /// The name as given.
        link: String,
    },
    /// A sphere-model file is malformed.
    #[error("sphere-model file: {message}")]
    File {
        /// What is wrong, naming the entry and field.
        message: String,
    },
}
