"""FK, link frames and Jacobians against reference data computed by other libraries.

`tests/data/reference/` comes from roboticstoolbox-python (DH robots) and `tests/data/urdf/reference/`
from Pinocchio (real URDFs); see their READMEs. Nothing here compares kin with itself.
"""

import json
import math
from pathlib import Path

import numpy as np
import pytest

import kin

DATA = Path(__file__).resolve().parents[2] / "tests" / "data"
DH_FILES = sorted((DATA / "reference").glob("*.json"))
URDF_FILES = sorted((DATA / "urdf" / "reference").glob("*.json"))
TOL = 1e-10

# The reference robots that are also kin's built-ins.
BUILTIN = {"panda": "panda", "ur5": "ur5", "excavator": "excavator", "puma560_mdh": "puma560", "stanford_mdh": "stanford"}


def load(path):
    return json.loads(path.read_text())


def robot_from_rows(ref):
    rows = np.array([r[1:5] for r in ref["rows"]], dtype=float)
    kinds = "".join(r[0] for r in ref["rows"])
    limits = np.array([r[5:7] for r in ref["rows"]], dtype=float)
    tool = np.array(ref["tool"], dtype=float).reshape(4, 4)
    return kin.Robot.from_dh(rows, kinds=kinds, limits=limits, tool=tool, name=ref["robot"])


def samples(ref):
    q = np.array([s["q"] for s in ref["samples"]])
    t = np.array([s["T"] for s in ref["samples"]]).reshape(-1, 4, 4)
    j = np.array([s["J"] for s in ref["samples"]])
    return q, t, j


def test_reference_files_are_there():
    assert len(DH_FILES) == 5 and len(URDF_FILES) == 5


@pytest.mark.parametrize("path", DH_FILES, ids=lambda p: p.stem)
def test_dh_rows_match_reference(path):
    ref = load(path)
    robot = robot_from_rows(ref)
    q, t, j = samples(ref)
    frames = np.array([s["frames"] for s in ref["samples"]]).reshape(len(q), -1, 4, 4)
    assert robot.dof == q.shape[1]
    # One configuration at a time.
    for i in range(len(q)):
        np.testing.assert_allclose(robot.fk(q[i]), t[i], rtol=0, atol=TOL)
        np.testing.assert_allclose(robot.jacobian(q[i]), j[i], rtol=0, atol=TOL)
        np.testing.assert_allclose(robot.link_frames(q[i]), frames[i], rtol=0, atol=TOL)
    # The batch.
    np.testing.assert_allclose(robot.fk(q), t, rtol=0, atol=TOL)
    np.testing.assert_allclose(robot.jacobian(q), j, rtol=0, atol=TOL)
    np.testing.assert_allclose(robot.link_frames(q), frames, rtol=0, atol=TOL)


@pytest.mark.parametrize("path", DH_FILES, ids=lambda p: p.stem)
def test_builtin_robots_match_reference(path):
    ref = load(path)
    robot = kin.Robot.builtin(BUILTIN[ref["robot"]])
    q, t, j = samples(ref)
    np.testing.assert_allclose(robot.fk(q), t, rtol=0, atol=TOL)
    np.testing.assert_allclose(robot.jacobian(q), j, rtol=0, atol=TOL)
    limits = np.array([r[5:7] for r in ref["rows"]])
    np.testing.assert_allclose(robot.limits, limits, rtol=0, atol=1e-12)


def test_excavator_report_figure():
    robot = kin.robots.excavator()
    t = robot.fk([0.0, -math.pi / 4, math.pi / 4, 0.0])
    np.testing.assert_allclose(t[:3, 3], [-4.9213, 0.0, 3.1213], atol=5e-5)


@pytest.mark.parametrize("path", URDF_FILES, ids=lambda p: p.stem)
def test_urdf_matches_pinocchio(path):
    ref = load(path)
    urdf = DATA / "urdf" / ref["urdf"]
    robot = kin.Robot.from_urdf(urdf, base=ref["base_link"], tip=ref["tip_link"])
    assert robot.joint_names == [j["name"] for j in ref["joints"]]
    q, t, j = samples(ref)
    np.testing.assert_allclose(robot.fk(q), t, rtol=0, atol=TOL)
    np.testing.assert_allclose(robot.jacobian(q), j, rtol=0, atol=TOL)
    for i in range(0, len(q), 7):
        np.testing.assert_allclose(robot.fk(q[i]), t[i], rtol=0, atol=TOL)
        np.testing.assert_allclose(robot.jacobian(q[i]), j[i], rtol=0, atol=TOL)
    # Continuous joints have infinite limits; the others the URDF's.
    for (lo, hi), joint in zip(robot.limits, ref["joints"]):
        if joint["continuous"]:
            assert (lo, hi) == (-math.inf, math.inf)
        else:
            assert (lo, hi) == pytest.approx((joint["lo"], joint["hi"]), abs=1e-12)


def test_urdf_string_and_single_chain_default():
    ref = load(DATA / "urdf" / "reference" / "xarm7.json")
    xml = (DATA / "urdf" / "xarm7.urdf").read_text()
    explicit = kin.Robot.from_urdf_string(xml, base=ref["base_link"], tip=ref["tip_link"])
    q, t, _ = samples(ref)
    np.testing.assert_allclose(explicit.fk(q), t, rtol=0, atol=TOL)
    # xarm7.urdf is one serial chain: with no links named, the path from its root to its only leaf,
    # which is the reference's chain.
    default = kin.Robot.from_urdf(str(DATA / "urdf" / "xarm7.urdf"))
    np.testing.assert_allclose(default.fk(q), t, rtol=0, atol=TOL)
    assert default.joint_names == explicit.joint_names
    # A branching URDF needs the links named; the message lists the roots and leaves.
    with pytest.raises(kin.UrdfError, match="leaves: .*tool0"):
        kin.Robot.from_urdf(DATA / "urdf" / "ur5.urdf")


def test_link_frames_end_at_fk():
    robot = kin.robots.panda()
    q = np.random.default_rng(1).uniform(robot.limits[:, 0], robot.limits[:, 1], size=(5, 7))
    frames = robot.link_frames(q)
    assert frames.shape == (5, 7, 4, 4)
    np.testing.assert_allclose(frames[:, -1] @ robot.tool, robot.fk(q), atol=1e-14)


def test_inputs_of_any_float_kind():
    robot = kin.robots.panda()
    q = np.random.default_rng(2).uniform(-1, 1, size=(4, 14))
    view = q[:, ::2]  # non-contiguous
    assert not view.flags.c_contiguous
    expected = robot.fk(np.ascontiguousarray(view))
    np.testing.assert_array_equal(robot.fk(view), expected)
    np.testing.assert_array_equal(robot.fk(view.tolist()), expected)
    np.testing.assert_array_equal(robot.fk(tuple(view[0])), robot.fk(np.ascontiguousarray(view[0])))
    f32 = view.astype(np.float32)
    np.testing.assert_array_equal(robot.fk(f32), robot.fk(f32.astype(np.float64)))
    assert robot.fk([0, 0, 0, -1, 0, 1, 0]).dtype == np.float64
    fortran = np.asfortranarray(view)
    np.testing.assert_array_equal(robot.jacobian(fortran), robot.jacobian(view))
    # A misaligned float64 buffer, as unpickling can give (Dask's workers do): C-contiguous but not
    # aligned, so it is copied through numpy.
    raw = np.zeros(view.size * 8 + 1, dtype=np.uint8)
    misaligned = np.frombuffer(raw.data, dtype=np.float64, count=view.size, offset=1).reshape(view.shape)
    misaligned[...] = view
    assert misaligned.flags.c_contiguous and not misaligned.flags.aligned
    np.testing.assert_array_equal(robot.fk(misaligned), expected)
    targets = robot.fk(view)
    raw_t = np.zeros(targets.size * 8 + 1, dtype=np.uint8)
    misaligned_t = np.frombuffer(raw_t.data, dtype=np.float64, count=targets.size, offset=1).reshape(targets.shape)
    misaligned_t[...] = targets
    np.testing.assert_array_equal(robot.ik_batch(misaligned_t, q0=view, threads=1)[0],
                                  robot.ik_batch(targets, q0=view, threads=1)[0])
    # An empty batch is a batch of nothing.
    assert robot.fk(np.zeros((0, 7))).shape == (0, 4, 4)
    assert robot.jacobian(np.zeros((0, 7))).shape == (0, 6, 7)


def test_properties():
    robot = kin.robots.stanford()
    assert robot.dof == 6 and robot.kinds == "RRPRRR" and robot.name == "stanford"
    assert robot.limits.shape == (6, 2) and robot.limits.dtype == np.float64
    assert robot.dh.shape == (6, 4)
    np.testing.assert_array_equal(robot.base, np.eye(4))
    assert "Modified (Craig) DH table" in repr(robot) and "joint3" in repr(robot)
    assert kin.robots.NAMES == ("excavator", "panda", "ur5", "puma560", "stanford")
    for name in kin.robots.NAMES:
        assert getattr(kin.robots, name)() == kin.Robot.builtin(name)


def test_from_dh_base_tool_and_continuous_joints():
    base = np.eye(4)
    base[:3, 3] = [1.0, 2.0, 3.0]
    robot = kin.Robot.from_dh([[0, 0, 0, 0], [1.0, 0, 0, 0]], base=base, limits=[[-np.inf, np.inf], [-1, 1]])
    assert robot.joint_names == ["joint1", "joint2"]
    assert robot.limits[0].tolist() == [-math.inf, math.inf]
    # Two unit links in a plane: at q = 0 the tool is 1 m along x from the base (the first link has
    # no length), at q2 = pi/2 it stays there (the second link is the last frame's origin).
    np.testing.assert_allclose(robot.fk([0.0, 0.0])[:3, 3], [2.0, 2.0, 3.0], atol=1e-15)
    np.testing.assert_allclose(robot.fk([math.pi / 2, 0.0])[:3, 3], [1.0, 3.0, 3.0], atol=1e-15)
    np.testing.assert_array_equal(robot.base, base)


def test_round_trips_through_files(tmp_path):
    panda = kin.robots.panda()
    assert kin.Robot.from_json_string(panda.to_json()) == panda
    assert kin.Robot.from_toml_string(panda.to_toml()) == panda
    (tmp_path / "p.toml").write_text(panda.to_toml())
    (tmp_path / "p.json").write_text(panda.to_json())
    assert kin.Robot.from_file(tmp_path / "p.toml") == panda
    assert kin.Robot.from_file(str(tmp_path / "p.json")) == panda
    urdf = kin.Robot.from_urdf_string(panda.to_urdf())
    q = np.random.default_rng(3).uniform(-1, 1, size=(10, 7))
    np.testing.assert_allclose(urdf.fk(q), panda.fk(q), atol=1e-12)


def test_from_dh_kinds_as_a_sequence():
    rows = [[0, 0, 0.4, 0], [0, -math.pi / 2, 0.1, 0], [0, math.pi / 2, 0, -math.pi / 2]]
    a = kin.Robot.from_dh(rows, kinds=["revolute", "R", "prismatic"])
    b = kin.Robot.from_dh(rows, kinds="RRP")
    assert a == b and a.kinds == "RRP"
    # The prismatic joint's q adds to d: moving it by 0.2 moves the tool by 0.2 along its z axis.
    t0, t1 = a.fk([0.3, 0.2, 0.0]), a.fk([0.3, 0.2, 0.2])
    np.testing.assert_allclose(t1[:3, 3] - t0[:3, 3], 0.2 * t0[:3, 2], atol=1e-15)


def test_package_docstring_example_and_version():
    import doctest

    assert doctest.testmod(kin, raise_on_error=True).attempted >= 3
    assert kin.__version__.count(".") == 2
    assert kin.MAX_DOF == 12
