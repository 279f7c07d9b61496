"""Retiming beside toppra 0.6.10 in one run: the same splines, the same Panda limits, the same grids.

For each path in crates/kin-bench/data/retime/path*.csv (7-joint waypoints) and for 100 and 1000
gridpoints, times toppra (SplineInterpolator + JointVelocityConstraint + JointAccelerationConstraint +
TOPPRA with ParametrizeConstAccel, compute_trajectory) and kin (the retime-compare binary: spline +
retime), reports the durations, the median times and their ratio, and the largest |qd|/vmax and
|qdd|/amax over samples every 1 ms and over dense samples (20 per grid interval), for both. The load
average is printed first and last: the figures are only as good as the machine was quiet.

Run (from the repository root):
    python3 -m venv /tmp/venv-retime && /tmp/venv-retime/bin/pip install scipy numpy toppra==0.6.10
    cargo build --release -p kin-bench --bin retime-compare
    /tmp/venv-retime/bin/python crates/kin-bench/scripts/retime_vs_toppra.py [--generate] [--repeats N]
--generate writes the waypoint files first (5 paths, 6 waypoints each, seeded, inside the Panda's
joint limits); they are committed, so this is only needed to change them.
"""
import argparse
import glob
import json
import os
import statistics
import subprocess
import time

import numpy as np
import toppra as ta
import toppra.algorithm as algo
import toppra.constraint as constraint

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
DATA = os.path.join(ROOT, "crates", "kin-bench", "data", "retime")
TARGET = os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target"))
BINARY = os.path.join(TARGET, "release", "retime-compare")
# Franka Emika, "Robot and interface specifications", Limits for Panda (kin_robots::panda_*_limits).
VMAX = np.array([2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61])
AMAX = np.array([15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0])
LOWER = np.array([-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973])
UPPER = np.array([2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973])
DT = 1e-3


def generate():
    rng = np.random.default_rng(20261222)
    os.makedirs(DATA, exist_ok=True)
    for k in range(5):
        waypoints = rng.uniform(LOWER * 0.8 + UPPER * 0.2, LOWER * 0.2 + UPPER * 0.8, size=(6, 7))
        with open(os.path.join(DATA, f"path{k}.csv"), "w") as f:
            f.write(f"# 6 random Panda configurations (numpy default_rng(20261222), path {k})\n")
            for row in waypoints:
                f.write(",".join(repr(float(v)) for v in row) + "\n")


def toppra_run(waypoints, gridpoints, repeats):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        path = ta.SplineInterpolator(np.linspace(0, 1, len(waypoints)), waypoints, bc_type="not-a-knot")
        constraints = [
            constraint.JointVelocityConstraint(np.stack([-VMAX, VMAX], axis=1)),
            constraint.JointAccelerationConstraint(np.stack([-AMAX, AMAX], axis=1)),
        ]
        instance = algo.TOPPRA(constraints, path, gridpoints=np.linspace(0, 1, gridpoints),
                               parametrizer="ParametrizeConstAccel")
        trajectory = instance.compute_trajectory(0, 0)
        times.append(time.perf_counter() - start)
    duration = trajectory.duration

    def worst(ts):
        qd, qdd = trajectory(ts, 1), trajectory(ts, 2)
        return float(np.max(np.abs(qd) / VMAX)), float(np.max(np.abs(qdd) / AMAX))

    v, a = worst(np.append(np.arange(0, duration, DT), duration))
    dv, da = worst(np.linspace(0, duration, 20 * gridpoints + 1))
    return {"duration": duration, "median_s": statistics.median(times), "max_v_ratio": v, "max_a_ratio": a,
            "dense_max_v_ratio": dv, "dense_max_a_ratio": da}


def kin_run(csv, gridpoints, repeats):
    out = subprocess.run([BINARY, csv, str(gridpoints), str(repeats), str(DT)], check=True,
                         capture_output=True, text=True).stdout
    return json.loads(out)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--generate", action="store_true", help="write the waypoint files first")
    parser.add_argument("--repeats", type=int, default=20, help="runs per case (toppra); kin runs 50x as many")
    args = parser.parse_args()
    if args.generate:
        generate()
    print(f"load average before: {os.getloadavg()}")
    print(f"toppra {ta.__version__ if hasattr(ta, '__version__') else '0.6.10'}, kin {BINARY}")
    print("| path | grid | toppra duration (s) | kin duration (s) | kin / toppra | toppra time | kin time | "
          "speed-up | toppra max v, a (1 ms; dense) | kin max v, a (1 ms; dense) |")
    print("| --- " * 10 + "|")
    ratios = {}
    for csv in sorted(glob.glob(os.path.join(DATA, "path*.csv"))):
        waypoints = np.loadtxt(csv, delimiter=",", comments="#")
        for gridpoints in (100, 1000):
            t = toppra_run(waypoints, gridpoints, args.repeats)
            k = kin_run(csv, gridpoints, args.repeats * 50)
            speedup = t["median_s"] / k["median_s"]
            ratios.setdefault(gridpoints, []).append((k["duration"] / t["duration"], speedup))
            print(f"| {os.path.basename(csv)} | {gridpoints} | {t['duration']:.4f} | {k['duration']:.4f} | "
                  f"{k['duration'] / t['duration']:.4f} | {t['median_s'] * 1e3:.2f} ms | {k['median_s'] * 1e6:.1f} µs | "
                  f"{speedup:.0f}x | {t['max_v_ratio']:.4f}, {t['max_a_ratio']:.4f}; {t['dense_max_v_ratio']:.4f}, "
                  f"{t['dense_max_a_ratio']:.4f} | {k['max_v_ratio']:.4f}, {k['max_a_ratio']:.4f}; "
                  f"{k['dense_max_v_ratio']:.4f}, {k['dense_max_a_ratio']:.4f} |")
    for gridpoints, r in ratios.items():
        d = [x[0] for x in r]
        s = [x[1] for x in r]
        print(f"{gridpoints} gridpoints: kin/toppra duration {min(d):.4f}..{max(d):.4f}, "
              f"speed-up median {statistics.median(s):.0f}x (min {min(s):.0f}x)")
    print(f"load average after: {os.getloadavg()}")


if __name__ == "__main__":
    main()
