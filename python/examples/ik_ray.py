#!/usr/bin/env python3
"""Solves the shared Panda workload's 1000 IK targets as Ray tasks, in chunks, and checks the answer
equals one process's ``ik_batch`` bit for bit.

A ``Robot`` pickles, so one copy goes into Ray's object store; each task (``num_cpus=1``) solves its
chunk with ``threads=1``. Run from the repository root with kin and ``ray`` installed:

    python python/examples/ik_ray.py [ADDRESS]

Without an address it starts a local Ray instance (``ray.init()``); ``auto`` joins a running cluster.
"""

import sys
import time
from pathlib import Path

import numpy as np
import ray

import kin

WORKLOAD = Path(__file__).resolve().parents[2] / "crates" / "kin-bench" / "data" / "workload"


@ray.remote(num_cpus=1)
def solve(robot, targets, seeds):
    return robot.ik_batch(targets, q0=seeds, threads=1)


def main():
    targets = np.loadtxt(WORKLOAD / "panda_target.csv", delimiter=",").reshape(-1, 4, 4)
    seeds = np.loadtxt(WORKLOAD / "panda_seed.csv", delimiter=",")
    robot = kin.robots.panda()
    ray.init(address=sys.argv[1] if len(sys.argv) > 1 else None)
    try:
        robot_ref = ray.put(robot)  # one pickled copy in the object store
        chunks = np.array_split(np.arange(len(targets)), 16)
        start = time.perf_counter()
        parts = ray.get([solve.remote(robot_ref, targets[i], seeds[i]) for i in chunks])
        elapsed = time.perf_counter() - start
    finally:
        ray.shutdown()
    q = np.concatenate([p[0] for p in parts])
    success = np.concatenate([p[1] for p in parts])
    q_one, success_one = robot.ik_batch(targets, q0=seeds, threads=1)
    assert np.array_equal(q, q_one) and np.array_equal(success, success_one), "the cluster's answer differs"
    print(f"ray: {len(targets)} targets in {len(chunks)} tasks, {success.sum()} reached, "
          f"{elapsed * 1e3:.0f} ms, equal to one process's ik_batch")


if __name__ == "__main__":
    main()
