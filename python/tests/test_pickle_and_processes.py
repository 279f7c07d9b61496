"""A Robot pickles (through its robot file's JSON), so it crosses process pools and schedulers."""

import multiprocessing
import pickle
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

import kin

DATA = Path(__file__).resolve().parents[2] / "tests" / "data"
WORKLOAD = Path(__file__).resolve().parents[2] / "crates" / "kin-bench" / "data" / "workload"


def test_pickle_round_trips_exactly():
    robots = [getattr(kin.robots, n)() for n in kin.robots.NAMES]
    robots.append(kin.Robot.from_urdf(DATA / "urdf" / "kinova_j2s6s200.urdf",
                                      base="j2s6s200_link_base", tip="j2s6s200_end_effector"))
    base = np.eye(4)
    base[:3, 3] = [0.1, 0.2, 0.3]
    robots.append(kin.Robot.from_dh([[0, 0, 0.3, 0.1], [0.2, 1.0, 0, 0]], kinds="RP", base=base, name="two"))
    rng = np.random.default_rng(5)
    for robot in robots:
        for protocol in range(2, pickle.HIGHEST_PROTOCOL + 1):
            copy = pickle.loads(pickle.dumps(robot, protocol=protocol))
            assert copy == robot and copy.name == robot.name and copy.joint_names == robot.joint_names
            q = rng.uniform(-1, 1, size=(8, robot.dof))
            np.testing.assert_array_equal(copy.fk(q), robot.fk(q))
            np.testing.assert_array_equal(copy.limits, robot.limits)


def solve_chunk(args):
    robot, targets, seeds = args
    return robot.ik_batch(targets, q0=seeds, threads=1)


def test_ik_batch_across_a_process_pool():
    panda = kin.robots.panda()
    seeds = np.loadtxt(WORKLOAD / "panda_seed.csv", delimiter=",", max_rows=40)
    targets = np.loadtxt(WORKLOAD / "panda_target.csv", delimiter=",", max_rows=40).reshape(-1, 4, 4)
    here_q, here_ok = panda.ik_batch(targets, q0=seeds)
    chunks = [(panda, targets[i:i + 10], seeds[i:i + 10]) for i in range(0, 40, 10)]
    # "spawn": the workers start from a fresh interpreter and get the robot only by pickling.
    with ProcessPoolExecutor(max_workers=2, mp_context=multiprocessing.get_context("spawn")) as pool:
        parts = list(pool.map(solve_chunk, chunks))
    np.testing.assert_array_equal(np.concatenate([q for q, _ in parts]), here_q)
    np.testing.assert_array_equal(np.concatenate([ok for _, ok in parts]), here_ok)
    assert here_ok.all()


def test_fork_after_a_parallel_batch():
    # ik_batch keeps no worker threads after it returns, so a forked child can run batches too.
    panda = kin.robots.panda()
    targets = np.loadtxt(WORKLOAD / "panda_target.csv", delimiter=",", max_rows=8).reshape(-1, 4, 4)
    expected, _ = panda.ik_batch(targets, threads=2)
    with ProcessPoolExecutor(max_workers=1, mp_context=multiprocessing.get_context("fork")) as pool:
        q, _ = pool.submit(panda.ik_batch, targets, None, threads=2).result(timeout=60)
    np.testing.assert_array_equal(q, expected)
