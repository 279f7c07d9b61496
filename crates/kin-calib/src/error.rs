//! The error type of reading measurements and calibrating.

/// Why measurements could not be read or a calibration could not be run.
///
/// # When this occurs / how to handle it
/// - Reading a CSV ([`read_csv`](crate::read_csv)): [`CalibError::Csv`], [`CalibError::ColumnCount`],
///   [`CalibError::Header`], [`CalibError::RowLength`], [`CalibError::NotANumber`] and
///   [`CalibError::NonFinite`] name the file's line (1 is the header) and the column: fix the file.
/// - Calibrating ([`calibrate`](crate::calibrate)): [`CalibError::NonFinite`],
///   [`CalibError::BadQuaternion`] and [`CalibError::MixedKinds`] name the measurement's index in the
///   slice (from 0, with `line: None`); [`CalibError::TooFewMeasurements`] asks for more data (or a
///   mask that frees fewer parameters); [`CalibError::BadOption`] names the option.
/// - [`CalibError::Urdf`] and [`CalibError::RobotFile`] come from exporting the result.
///
/// ```
/// use kin_calib::CalibError;
///
/// let err = kin_calib::read_csv("q1,x,y,z\n0.1,1,2\n", 1).unwrap_err();
/// assert_eq!(err, CalibError::RowLength { line: 2, expected: 4, found: 3 });
/// ```
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CalibError {
    /// The CSV reader could not read the text (e.g. invalid UTF-8).
    #[error("measurements, line {line}: {message}")]
    Csv {
        /// The line (1 is the header).
        line: u64,
        /// The reader's message.
        message: String,
    },
    /// The header's number of columns fits neither positions nor poses for the chain's joints.
    #[error(
        "measurements: the header has {found} columns; a chain of {dof} joints needs {} (q1..q{dof},x,y,z) \
         or {} (q1..q{dof},x,y,z,qx,qy,qz,qw)",
        dof + 3,
        dof + 7
    )]
    ColumnCount {
        /// The chain's number of joints.
        dof: usize,
        /// The number of columns in the header.
        found: usize,
    },
    /// A header column has the wrong name.
    #[error("measurements: header column {column} is `{found}`, expected `{expected}`")]
    Header {
        /// The column, from 1.
        column: usize,
        /// The name found.
        found: String,
        /// The name expected there.
        expected: String,
    },
    /// A data line has another number of values than the header.
    #[error("measurements, line {line}: {found} values, expected {expected}")]
    RowLength {
        /// The line (1 is the header).
        line: u64,
        /// The header's number of columns.
        expected: usize,
        /// The number of values on the line.
        found: usize,
    },
    /// A value is not a number.
    #[error("measurements, line {line}, column `{column}`: `{text}` is not a number")]
    NotANumber {
        /// The line (1 is the header).
        line: u64,
        /// The column's name.
        column: String,
        /// The text found.
        text: String,
    },
    /// A value is NaN or infinite.
    #[error("measurement {row}{}: `{column}` is not finite", line.map(|l| format!(" (line {l})")).unwrap_or_default())]
    NonFinite {
        /// The measurement's index, from 0.
        row: usize,
        /// The file's line, when read from a file.
        line: Option<u64>,
        /// The column's name (`q1`..`qN`, `x`, `y`, `z`, `qx`..`qw`).
        column: String,
    },
    /// A measured orientation's quaternion is zero (or not finite).
    #[error("measurement {row}{}: the orientation quaternion is zero", line.map(|l| format!(" (line {l})")).unwrap_or_default())]
    BadQuaternion {
        /// The measurement's index, from 0.
        row: usize,
        /// The file's line, when read from a file.
        line: Option<u64>,
    },
    /// Some measurements have an orientation and others do not.
    #[error("measurement {row} has {} orientation, measurement 0 {}", if *has_orientation { "an" } else { "no" }, if *has_orientation { "has none" } else { "has one" })]
    MixedKinds {
        /// The first measurement that differs from measurement 0.
        row: usize,
        /// Whether that measurement has an orientation.
        has_orientation: bool,
    },
    /// The measurements' number of joint values is not the chain's.
    #[error("measurements have {found} joint values, the chain has {expected} joints")]
    Dof {
        /// The chain's number of joints.
        expected: usize,
        /// The measurements' number of joint values.
        found: usize,
    },
    /// There are fewer residuals than parameters to fit.
    #[error(
        "{measurements} measurements give {residuals} residuals, fewer than the {parameters} parameters to fit; \
         measure more configurations or fix parameters"
    )]
    TooFewMeasurements {
        /// The number of measurements.
        measurements: usize,
        /// The number of residuals they give (3 or 6 each).
        residuals: usize,
        /// The number of parameters that would be fitted.
        parameters: usize,
    },
    /// An option is out of its range.
    #[error("option `{option}` = {value}: {reason}")]
    BadOption {
        /// The option's name.
        option: &'static str,
        /// The value given.
        value: f64,
        /// What the option needs.
        reason: &'static str,
    },
    /// A parameter name (in a mask given as text) is not one of [`Parameter`](crate::Parameter)'s.
    #[error("`{name}` is not a parameter name (a1, alpha1, beta1, d1, theta1, base.x .. base.rz, tool.x .. tool.rz)")]
    UnknownParameter {
        /// The name given.
        name: String,
    },
    /// A parameter names a joint the chain does not have.
    #[error("parameter `{name}` names a joint the chain of {dof} joints does not have")]
    NoSuchJoint {
        /// The parameter's name.
        name: String,
        /// The chain's number of joints.
        dof: usize,
    },
    /// The calibrated model could not be turned into a chain (its URDF could not be converted).
    #[error(transparent)]
    Urdf(#[from] kin_urdf::UrdfError),
    /// The calibrated chain could not be written as a robot file.
    #[error(transparent)]
    RobotFile(#[from] kin_core::robot_file::RobotFileError),
}
