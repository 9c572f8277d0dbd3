"""``python -m study_kinematics demo``: interpolate the shipped real poses and show the result.

The poses (flange poses of a UR5e arm along a pick-and-place cycle, time stamps as parameters)
are interpolated by a C1 rational spline motion. The demo prints what it checked (the
interpolation error at the parameters of the poses, the continuity of pose and twist at the
joints between segments, the time taken) and writes a picture like the paper's Figure 3.
It exits with status 1 if a check fails.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from . import MotionSpline, StudyError, __version__

INTERPOLATION_LIMIT = 1e-9
"""Largest accepted entry of ``|γ(t_i) - T_i|``."""
CONTINUITY_LIMIT = 1e-6
"""Largest accepted relative jump of the twist at a joint (C1)."""


def load_poses(path: str | None) -> dict[str, Any]:
    """The demo's data: ``path`` if given, else the poses shipped with the package."""
    if path is not None:
        text = Path(path).read_text(encoding="utf-8")
    else:
        text = resources.files("study_kinematics").joinpath("data/poses.json").read_text(encoding="utf-8")
    data: dict[str, Any] = json.loads(text)
    return data


def _first_sentence(text: str) -> str | None:
    first = text.split(". ")[0].split("; ")[0].strip().rstrip(".")
    return first if 0 < len(first) <= 90 else (first[:87] + "..." if first else None)


def demo(poses_path: str | None, out: str | None, speed: bool) -> int:
    data = load_poses(poses_path)
    poses = np.asarray(data["poses"], dtype=np.float64)
    params = np.asarray(data["params"], dtype=np.float64) if data.get("params") is not None else None
    print(f"study_kinematics {__version__}: motion design with Study's kinematic mapping")
    print(data.get("description", ""))
    print(f"{len(poses)} poses" + (f", parameters {params.tolist()}" if params is not None else ""))

    start = time.perf_counter()
    try:
        motion = MotionSpline(poses, params)
    except StudyError as e:
        print(f"cannot build the motion: {type(e).__name__}: {e}", file=sys.stderr)
        return 1
    built = time.perf_counter() - start
    print(
        f"\nC1 motion on the {motion.image} image: {len(motion.segments)} quartic segments, "
        f"built in {built * 1e3:.2f} ms"
    )
    ok = True

    interp = float(np.max(np.abs(motion.matrices(motion.params) - poses)))
    good = interp <= INTERPOLATION_LIMIT
    ok &= good
    print(f"  interpolation error at the knots, max |γ(t_i) - T_i|: {interp:.2e}  [{'ok' if good else 'FAILED'}]")

    segs = motion.segments
    for left, right in zip(segs[:-1], segs[1:]):
        t = float(left.params[2])
        jump_pose = float(np.max(np.abs(left.matrices(t) - right.matrices(t))))
        wl, wr = left.twists(t), right.twists(t)
        scale = max(float(np.linalg.norm(wl)), float(np.linalg.norm(wr)), 1e-300)
        jump = float(np.linalg.norm(wl - wr)) / scale
        good = jump <= CONTINUITY_LIMIT and jump_pose <= INTERPOLATION_LIMIT
        ok &= good
        print(
            f"  joint at t = {t:g}: pose jump {jump_pose:.1e}, twist left {np.round(wl, 4).tolist()}"
            f"\n{'':20}right {np.round(wr, 4).tolist()}, relative jump {jump:.1e}  [{'ok' if good else 'FAILED'}]"
        )

    t0, t1 = motion.parameter_range
    ts = np.linspace(t0, t1, 100_000)
    start = time.perf_counter()
    motion.matrices(ts)
    dt_m = time.perf_counter() - start
    start = time.perf_counter()
    twists = motion.twists(ts)
    dt_w = time.perf_counter() - start
    print(
        f"  evaluated {len(ts)} poses in {dt_m * 1e3:.1f} ms ({dt_m / len(ts) * 1e9:.0f} ns each), "
        f"{len(ts)} twists in {dt_w * 1e3:.1f} ms"
    )
    w = np.linalg.norm(twists[:, :3], axis=1)
    k = int(np.argmax(w))
    print(f"  largest angular speed along the motion: {w[k]:.3g} rad/s at t = {ts[k]:.3f}")
    # How far the moving origin leaves the box around the poses' origins (a plain look at
    # the samples, no mathematics): a well-behaved motion stays close to it.
    lo, hi = poses[:, :3, 3].min(axis=0), poses[:, :3, 3].max(axis=0)
    path = motion.points(ts[::100], [0.0, 0.0, 0.0])
    outside = float(np.max(np.linalg.norm(np.maximum(lo - path, 0) + np.maximum(path - hi, 0), axis=1)))
    size = float(np.linalg.norm(hi - lo))
    tame = outside <= 0.5 * size
    q = motion.quality()
    print(
        f"  quality: speed ratio {q['speed_ratio']:.2f} (largest speed x interval / chord; about 1-2 is smooth, "
        f"the default limit is 25), margin to G^u {q['exceptional_margin']:.2f}"
    )
    print(
        f"  the moving origin leaves the box of the poses by at most {outside:.3g} "
        f"(box diagonal {size:.3g})  [{'ok' if tame else 'WARNING: the motion swings far away between the poses'}]"
    )

    if out is not None:
        try:
            from .plot import plot_motion
        except ImportError as e:  # matplotlib is an optional extra
            print(f"no picture: {e} (pip install 'study-kinematics[plot]')", file=sys.stderr)
            return 0 if ok else 1
        start = time.perf_counter()
        fig = plot_motion(motion, poses=poses, speed=speed, title=_first_sentence(str(data.get("description", ""))))
        fig.savefig(out, dpi=120)
        print(f"\npicture written to {out} ({time.perf_counter() - start:.1f} s)")
    if not ok:
        print("\nSOME CHECKS FAILED")
    elif not tame:
        print("\nall checks passed, but see the WARNING above")
    else:
        print("\nall checks passed")
    return 0 if ok else 1


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m study_kinematics", description=__doc__.split("\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)
    d = sub.add_parser("demo", help="interpolate the shipped poses, check the motion and draw it")
    d.add_argument("--out", default="study_demo.png", help="the PNG to write (default: study_demo.png)")
    d.add_argument("--no-plot", action="store_true", help="only check, draw nothing")
    d.add_argument("--no-speed", action="store_true", help="leave out the speed panel")
    d.add_argument("--poses", default=None, help="a JSON file {description, params, poses} instead of the shipped poses")
    args = parser.parse_args(argv)
    if args.command == "demo":
        return demo(args.poses, None if args.no_plot else args.out, not args.no_speed)
    return 2


if __name__ == "__main__":
    sys.exit(main())
