//! The exception classes and the mapping of the Rust errors onto them.

use kin::LoadError;
use kin::core::KinError as CoreError;
use kin::core::robot_file::RobotFileError as FileError;
use kin::urdf::UrdfError as UrdfParseError;
use pyo3::PyErr;
use pyo3::create_exception;
use pyo3::exceptions::PyValueError;

create_exception!(
    kin,
    KinError,
    PyValueError,
    "Bad input to kin: a wrong shape, dtype or length, a NaN or infinite value, an invalid chain. The \
     message names what is wrong and what was expected. A ValueError, so `except ValueError` catches it."
);
create_exception!(
    kin,
    UrdfError,
    KinError,
    "A URDF could not be read, parsed or converted to a modified-DH chain (the message names the file)."
);
create_exception!(
    kin,
    RobotFileError,
    KinError,
    "A robot file (TOML or JSON) could not be read or is invalid (the message names the file)."
);
create_exception!(
    kin,
    IkInputError,
    KinError,
    "Bad input to an IK call: the target, the initial guess, the solver's name or its settings. Not \
     converging is not an error: it is `success == False`."
);

/// A [`KinError`] with `message`.
pub fn kin_error(message: impl Into<String>) -> PyErr {
    KinError::new_err(message.into())
}

/// An [`IkInputError`] with `message`.
pub fn ik_error(message: impl Into<String>) -> PyErr {
    IkInputError::new_err(message.into())
}

/// A chain error (lengths, parameters, limits) as a [`KinError`].
pub fn from_core(e: CoreError) -> PyErr {
    kin_error(e.to_string())
}

/// A robot file's error, naming `path`, as a [`RobotFileError`].
pub fn from_file(path: &str, e: FileError) -> PyErr {
    RobotFileError::new_err(format!("{path}: {e}"))
}

/// A URDF error, naming `path`, as a [`UrdfError`].
pub fn from_urdf(path: &str, e: UrdfParseError) -> PyErr {
    UrdfError::new_err(format!("{path}: {e}"))
}

/// A loader's error as the exception class of what failed to load.
pub fn from_load(e: LoadError) -> PyErr {
    match e {
        LoadError::Urdf { .. } => UrdfError::new_err(e.to_string()),
        LoadError::RobotFile { .. } => RobotFileError::new_err(e.to_string()),
        other => kin_error(other.to_string()),
    }
}
