#!/usr/bin/env python3
"""Solves the shared Panda workload's 1000 IK targets on a Dask cluster, in chunks, and checks the
answer equals one process's ``ik_batch`` bit for bit.

A ``Robot`` pickles, so it is scattered to the workers once; each task solves its chunk with
``threads=1`` (Dask's process workers already run one task per core). Run from the repository root
with kin and ``dask[distributed]`` installed:

    python python/examples/ik_dask.py [SCHEDULER_ADDRESS]

Without an address it starts a local cluster of one single-threaded worker process per core.
"""

import sys
import time
from pathlib import Path

import numpy as np
from dask.distributed import Client, LocalCluster

import kin

WORKLOAD = Path(__file__).resolve().parents[2] / "crates" / "kin-bench" / "data" / "workload"


def solve(robot, targets, seeds):
    return robot.ik_batch(targets, q0=seeds, threads=1)


def main():
    targets = np.loadtxt(WORKLOAD / "panda_target.csv", delimiter=",").reshape(-1, 4, 4)
    seeds = np.loadtxt(WORKLOAD / "panda_seed.csv", delimiter=",")
    robot = kin.robots.panda()
    if len(sys.argv) > 1:
        client = Client(sys.argv[1])
    else:
        client = Client(LocalCluster(threads_per_worker=1, processes=True))
    with client:
        robot_on_workers = client.scatter(robot, broadcast=True)  # pickled once per worker
        chunks = np.array_split(np.arange(len(targets)), 16)
        start = time.perf_counter()
        futures = [client.submit(solve, robot_on_workers, targets[i], seeds[i]) for i in chunks]
        parts = client.gather(futures)
        elapsed = time.perf_counter() - start
    q = np.concatenate([p[0] for p in parts])
    success = np.concatenate([p[1] for p in parts])
    q_one, success_one = robot.ik_batch(targets, q0=seeds, threads=1)
    assert np.array_equal(q, q_one) and np.array_equal(success, success_one), "the cluster's answer differs"
    print(f"dask: {len(targets)} targets in {len(chunks)} tasks, {success.sum()} reached, "
          f"{elapsed * 1e3:.0f} ms, equal to one process's ik_batch")


if __name__ == "__main__":
    main()
