"""Benchmark of ``study_kinematics.io`` (issue 13): a million poses written as TUM, files of
100,000 lines read in each text format.

    .venv/bin/python benches/io_bench.py [TRAJECTORY]     # default: the TUM ground truth in tests/data/real

The million poses are the default motion through the trajectory, evaluated at evenly spaced
times; every figure is the time of one call, three runs each.
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import study_kinematics as sk
from study_kinematics import io

ROOT = Path(__file__).resolve().parent.parent


def main(argv: list[str]) -> int:
    src = Path(argv[0]) if argv else ROOT / "tests" / "data" / "real" / "tum_fr1_xyz_groundtruth.txt"
    traj = io.read(src)
    assert traj.times is not None
    t0 = traj.times[0]
    motion = sk.MotionSpline(traj.poses, traj.times - t0)
    lo, hi = motion.parameter_range
    ts = np.linspace(lo, hi, 1_000_000)
    with tempfile.TemporaryDirectory() as tmp:
        d = Path(tmp)
        runs = []
        for _ in range(3):
            a = time.perf_counter()
            P = motion.matrices(ts)
            b = time.perf_counter()
            io.write(d / "big.tum", P, ts + t0)
            runs.append((b - a, time.perf_counter() - b))
        size = (d / "big.tum").stat().st_size / 1e6
        print(
            "1,000,000 poses: evaluate " + ", ".join(f"{e:.3f}" for e, _ in runs)
            + " s; write TUM " + ", ".join(f"{w:.2f}" for _, w in runs) + f" s ({size:.0f} MB)"
        )
        for fmt, name in [("tum", "100k.tum"), ("kitti", "100k.txt"), ("euroc", "100k.csv"), ("csv", "100k_named.csv")]:
            io.write(d / name, P[:100_000], ts[:100_000] + t0, fmt)
            times = []
            for _ in range(3):
                a = time.perf_counter()
                io.read(d / name, fmt)
                times.append(time.perf_counter() - a)
            print(f"read 100,000 lines, {fmt}: " + ", ".join(f"{x:.3f}" for x in times) + " s")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
