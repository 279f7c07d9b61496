"""Every bad input raises a kin.KinError subclass naming what is wrong; nothing crashes."""

import math

import numpy as np
import pytest

import kin

PANDA = kin.robots.panda()
POSE = PANDA.fk(PANDA.limit_centres())


def test_hierarchy():
    assert issubclass(kin.KinError, ValueError)
    for sub in (kin.UrdfError, kin.RobotFileError, kin.IkInputError):
        assert issubclass(sub, kin.KinError)
    assert kin.KinError.__module__ == "kin"


BAD_Q = [
    ([0.0] * 6, r"q: expected shape \(7,\) or \(m, 7\), got \(6,\)"),
    (np.zeros((2, 6)), r"got \(2, 6\)"),
    (np.zeros((2, 3, 7)), r"got \(2, 3, 7\)"),
    (np.zeros(()), r"got \(\)"),
    (3.0, r"got \(\)"),
    ([[0.0] * 7, [0.0] * 6], "q: expected a float array of shape"),
    (["a"] * 7, "dtype"),
    (np.zeros(7, dtype=complex), "dtype"),
    (np.zeros(7, dtype=bool), "dtype"),
    (np.array([None] * 7), "dtype"),
    ("abcdefg", "dtype"),
    (None, "dtype"),
    ([0, 0, math.nan, 0, 0, 0, 0], r"q: entry \[2\] = NaN is not finite"),
    (np.where(np.eye(3, 7) > 0, np.inf, 0.1), r"entry \[0, 0\] = inf is not finite"),
]


@pytest.mark.parametrize("q,message", BAD_Q)
@pytest.mark.parametrize("method", ["fk", "jacobian", "link_frames"])
def test_bad_joint_values(method, q, message):
    with pytest.raises(kin.KinError, match=message):
        getattr(PANDA, method)(q)


def test_within_limits_takes_one_configuration():
    assert not PANDA.within_limits(np.zeros(7))  # joint 4's range excludes 0
    with pytest.raises(kin.KinError, match=r"expected shape \(7,\)"):
        PANDA.within_limits(np.zeros((2, 7)))


def rotated(t):
    bad = POSE.copy()
    t(bad)
    return bad


BAD_TARGETS = [
    (np.eye(3), r"target: expected shape \(4, 4\) \(a pose\) or \(3,\) \(a position\), got \(3, 3\)"),
    (np.zeros(4), r"got \(4,\)"),
    ([1.0, 2.0], r"got \(2,\)"),
    ([0.1, math.nan, 0.2], "not finite"),
    ([0.1, math.inf, 0.2], "not finite"),
    (rotated(lambda m: m.__setitem__((0, 3), math.nan)), r"entry \[0, 3\] = NaN is not finite"),
    (rotated(lambda m: m.__setitem__((3, 0), 1.0)), r"last row must be \(0, 0, 0, 1\)"),
    (rotated(lambda m: m.__setitem__((0, 0), 2.0)), "not a rotation"),
    (rotated(lambda m: m.__setitem__(slice(0, 3), -m[:3])), "not a rotation"),  # a reflection
    (np.zeros((4, 4)), "last row"),
    ("pose", "dtype"),
]


@pytest.mark.parametrize("target,message", BAD_TARGETS)
def test_bad_ik_targets(target, message):
    with pytest.raises(kin.IkInputError, match=message):
        PANDA.ik(target)


@pytest.mark.parametrize(
    "kwargs,message",
    [
        ({"q0": [0.0] * 6}, r"q0: expected shape \(7,\) or \(m, 7\), got \(6,\)"),
        ({"q0": np.zeros((2, 7))}, r"q0: expected shape \(7,\)"),
        ({"q0": [math.nan] * 7}, "q0: entry"),
        ({"solver": "newton"}, "unknown solver `newton`"),
        ({"position_tolerance": -1.0}, "position_tolerance"),
        ({"orientation_tolerance": math.nan}, "orientation_tolerance"),
        ({"max_iterations": 0}, "max_iterations"),
    ],
)
def test_bad_ik_arguments(kwargs, message):
    with pytest.raises(kin.IkInputError, match=message):
        PANDA.ik(POSE, **kwargs)


def test_bad_ik_argument_types():
    with pytest.raises(TypeError):
        PANDA.ik(POSE, solver=3)
    with pytest.raises(TypeError):
        PANDA.ik(POSE, restarts=1.5)


@pytest.mark.parametrize(
    "targets,kwargs,message",
    [
        (POSE, {}, r"targets: expected shape \(m, 4, 4\) \(poses\) or \(m, 3\) \(positions\), got \(4, 4\)"),
        (np.zeros((5, 4)), {}, r"got \(5, 4\)"),
        (np.stack([POSE, POSE * 2]), {}, r"targets\[1\]: the last row"),
        (np.stack([POSE, POSE]), {"q0": np.zeros((3, 7))}, r"q0: expected shape \(7,\) or \(2, 7\), got \(3, 7\)"),
        (np.stack([POSE, POSE]), {"q0": [math.inf] * 7}, "q0: entry"),
        (np.stack([POSE, POSE]), {"threads": 0}, "threads: expected an integer of at least 1, got 0"),
        (np.stack([POSE, POSE]), {"solver": "x"}, "unknown solver"),
        ([[0.1, 0.2, math.nan]], {}, r"targets\[0\]: entry \[2\] = NaN"),
    ],
)
def test_bad_ik_batch_arguments(targets, kwargs, message):
    with pytest.raises(kin.IkInputError, match=message):
        PANDA.ik_batch(targets, **kwargs)


def test_empty_ik_batch():
    q, ok = PANDA.ik_batch(np.zeros((0, 4, 4)))
    assert q.shape == (0, 7) and ok.shape == (0,)


@pytest.mark.parametrize(
    "args,kwargs,message",
    [
        (([[0, 0, 0]],), {}, r"rows: expected shape \(n, 4\)"),
        ((np.zeros((13, 4)),), {}, "13 joints"),
        ((np.zeros((0, 4)),), {}, "0 joints"),
        (([[0, 0, 0, math.nan]],), {}, "joint 0: DH parameter `theta` is not finite"),
        (([[0, 0, 0, 0]],), {"kinds": "RP"}, "kinds: expected 1 joint kinds"),
        (([[0, 0, 0, 0]],), {"kinds": "X"}, r"kinds\[0\]"),
        (([[0, 0, 0, 0]],), {"kinds": 3}, "kinds: expected a string"),
        (([[0, 0, 0, 0]],), {"limits": [[1, -1]]}, "lower limit 1 exceeds upper limit -1"),
        (([[0, 0, 0, 0]],), {"limits": [[-math.inf, 1]]}, "lower limit is not finite"),
        (([[0, 0, 0, 0]],), {"limits": [[-1, 1], [-1, 1]]}, r"limits: expected shape \(1, 2\)"),
        (([[0, 0, 0, 0]],), {"tool": np.eye(3)}, r"tool: expected shape \(4, 4\)"),
        (([[0, 0, 0, 0]],), {"base": np.diag([1.0, 1.0, -1.0, 1.0])}, "base: the upper-left 3x3 block is not a rotation"),
        (([[0, 0, 0, 0]],), {"joint_names": ["a", "b"]}, "joint_names: expected 1 values, found 2"),
    ],
)
def test_bad_dh_rows(args, kwargs, message):
    with pytest.raises(kin.KinError, match=message):
        kin.Robot.from_dh(*args, **kwargs)


def test_bad_files(tmp_path):
    with pytest.raises(kin.UrdfError, match="nowhere.urdf"):
        kin.Robot.from_urdf(tmp_path / "nowhere.urdf")
    with pytest.raises(kin.UrdfError):
        kin.Robot.from_urdf_string("<robot")
    with pytest.raises(kin.UrdfError):
        kin.Robot.from_urdf_string(PANDA.to_urdf(), base="no_such_link")
    with pytest.raises(kin.RobotFileError, match="nowhere.toml"):
        kin.Robot.from_file(tmp_path / "nowhere.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("format = 'kin-robot/1'\nname = 3\n")
    with pytest.raises(kin.RobotFileError, match="bad.toml"):
        kin.Robot.from_file(bad)
    with pytest.raises(kin.RobotFileError):
        kin.Robot.from_json_string("{")
    with pytest.raises(kin.RobotFileError):
        kin.Robot.from_toml_string("not toml [")
    with pytest.raises(kin.KinError, match="unknown robot `kuka`"):
        kin.Robot.builtin("kuka")


def test_robot_is_immutable():
    with pytest.raises(AttributeError):
        PANDA.dof = 3
    limits = PANDA.limits
    limits[:] = 0.0  # a copy: the robot is unchanged
    assert PANDA.limits[0, 1] == pytest.approx(2.8973)
