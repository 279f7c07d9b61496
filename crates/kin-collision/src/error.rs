//! Why a scene was refused, and why a query failed.

use std::path::PathBuf;

/// Why a scene, a scene entry or a scene file was refused.
///
/// Entries are named by their kind as written in the scene file (`"sphere"`, `"box"`, `"capsule"`,
/// `"cylinder"`, `"plane"`, `"points"`) and their zero-based index among entries of that kind.
///
/// # When this occurs / how to handle it
/// Every variant is the caller's input: fix the named entry and field, or the file.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SceneError {
    /// A field holds a value outside its domain (a negative or NaN radius or extent, a zero quaternion
    /// or normal, a non-finite coordinate, a cylinder whose ends coincide).
    #[error("{kind} {index}: field `{field}` {problem}")]
    InvalidValue {
        /// The entry's kind.
        kind: &'static str,
        /// The entry's index among entries of its kind.
        index: usize,
        /// The field.
        field: &'static str,
        /// What is wrong with it.
        problem: &'static str,
    },
    /// A field has the wrong type or shape (for instance a vector that is not 3 numbers).
    #[error("{kind} {index}: field `{field}` must be {expected}")]
    WrongType {
        /// The entry's kind.
        kind: &'static str,
        /// The entry's index among entries of its kind.
        index: usize,
        /// The field.
        field: &'static str,
        /// What was expected.
        expected: &'static str,
    },
    /// A required field is missing.
    #[error("{kind} {index}: missing field `{field}`")]
    MissingField {
        /// The entry's kind.
        kind: &'static str,
        /// The entry's index among entries of its kind.
        index: usize,
        /// The field.
        field: &'static str,
    },
    /// An entry has a field this kind does not know.
    #[error("{kind} {index}: unknown field `{field}`")]
    UnknownField {
        /// The entry's kind.
        kind: &'static str,
        /// The entry's index among entries of its kind.
        index: usize,
        /// The field as written.
        field: String,
    },
    /// The file has a top-level key that is no kind of entry, or a kind that is not a list of tables.
    #[error("unknown scene entry kind `{name}` (expected sphere, box, capsule, cylinder, plane or points)")]
    UnknownKind {
        /// The key as written.
        name: String,
    },
    /// A `points` entry gives both `points` and `file`, or neither.
    #[error("points {index}: give exactly one of `points` and `file`")]
    PointsSource {
        /// The entry's index among `points` entries.
        index: usize,
    },
    /// The text is not valid TOML or JSON.
    #[error("malformed {format} scene: {message}")]
    Malformed {
        /// `"TOML"` or `"JSON"`.
        format: &'static str,
        /// The parser's message (with its line and column).
        message: String,
    },
    /// A file could not be read or written.
    #[error("{}: {message}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The system's message.
        message: String,
    },
    /// A point-cloud CSV file has a malformed line.
    #[error("{}: line {line}: {problem}", path.display())]
    Csv {
        /// The file.
        path: PathBuf,
        /// One-based line number.
        line: usize,
        /// What is wrong with it.
        problem: String,
    },
}

/// Why a collision query, or building a checker, failed.
///
/// # When this occurs / how to handle it
/// - `NonFiniteConfiguration`: a joint value is NaN or infinite; nothing was checked.
/// - `LengthMismatch`: a batch's output slice is not as long as its input.
/// - `InvalidModel`: the sphere model does not fit the chain (a frame past the chain's joints, a body
///   index out of range, a bad sphere) or is larger than the checker holds; fix the model.
/// - `NothingToCheck`: `clearance` was asked of a model with no checked pair and no scene object.
/// - `InvalidStep`: `segment_collides` got a maximum step that is not positive and finite.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CollisionError {
    /// A configuration holds a NaN or infinite joint value.
    #[error("configuration {configuration}: joint {joint} is not finite")]
    NonFiniteConfiguration {
        /// The configuration's index in the batch (0 for a single configuration; for a segment, 0 is
        /// `qa` and 1 is `qb`).
        configuration: usize,
        /// Zero-based joint index.
        joint: usize,
    },
    /// An output slice's length differs from the number of configurations.
    #[error("`{what}` holds {found} entries, expected {expected}")]
    LengthMismatch {
        /// The slice.
        what: &'static str,
        /// The number of configurations.
        expected: usize,
        /// Its length.
        found: usize,
    },
    /// The sphere model does not fit the chain or the checker.
    #[error("invalid sphere model: {problem}")]
    InvalidModel {
        /// What is wrong, naming the body, sphere or pair.
        problem: String,
    },
    /// There is nothing to measure a clearance to: no checked pair and no scene object.
    #[error("nothing to measure: the model checks no pair and there is no scene object")]
    NothingToCheck,
    /// A motion's maximum joint step is not positive and finite.
    #[error("the maximum joint step must be positive and finite, got {max_step}")]
    InvalidStep {
        /// The step given.
        max_step: f64,
    },
}
