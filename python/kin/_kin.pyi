"""The native module behind ``kin`` (PyO3); use the names ``kin`` re-exports."""

from . import (
    MAX_DOF as MAX_DOF,
    IkInputError as IkInputError,
    IkResult as IkResult,
    KinError as KinError,
    Robot as Robot,
    RobotFileError as RobotFileError,
    UrdfError as UrdfError,
    View as View,
    __version__ as __version__,
)

__all__ = [
    "IkInputError",
    "IkResult",
    "KinError",
    "MAX_DOF",
    "ROBOT_NAMES",
    "Robot",
    "RobotFileError",
    "UrdfError",
    "View",
    "__version__",
]

#: The built-in robots' names.
ROBOT_NAMES: list[str]
