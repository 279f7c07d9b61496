"""The robots built into kin: the same chains as the Rust crate ``kin-robots``, with their joint names."""

from ._kin import ROBOT_NAMES, Robot

__all__ = ["NAMES", "excavator", "panda", "ur5", "puma560", "stanford"]

#: The names ``Robot.builtin`` accepts.
NAMES = tuple(ROBOT_NAMES)


def excavator() -> Robot:
    """The 4-joint excavator arm of the lab report (position-only IK; tool at (-0.5, 0, 0))."""
    return Robot.builtin("excavator")


def panda() -> Robot:
    """The Franka Emika Panda, 7 joints, Craig's modified DH, tool at the flange (d = 0.107 m)."""
    return Robot.builtin("panda")


def ur5() -> Robot:
    """The Universal Robots UR5, 6 joints (its standard-DH table converted exactly to modified DH)."""
    return Robot.builtin("ur5")


def puma560() -> Robot:
    """The Puma 560, 6 joints, in Craig's modified DH."""
    return Robot.builtin("puma560")


def stanford() -> Robot:
    """The Stanford arm, 6 joints, the third prismatic."""
    return Robot.builtin("stanford")
