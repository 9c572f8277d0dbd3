"""The command line ``study-kinematics`` (also ``python -m study_kinematics``).

Subcommands:

* ``interpolate IN -o OUT``: read a trajectory, build a rational spline motion through its
  poses, write the motion resampled at a rate, a count or given times, and report how well it
  fits and how fast it moves (``--plot`` draws it);
* ``info IN``: what a trajectory file holds (counts, times, rate, gaps, largest steps, the
  kinematic image its poses fit);
* ``demo``: interpolate the shipped UR5e poses, check the motion and draw it.

Exit status 0 when all went well, 1 for bad data (a file that cannot be read, poses the
motion cannot be built through, a failed check of the demo), 2 for a wrong command line.
Errors are one line on stderr; ``-v`` adds the details (the traceback).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import textwrap
import time
import traceback
import warnings
from collections.abc import Iterator
from contextlib import contextmanager
from importlib import resources
from pathlib import Path
from typing import Any, TextIO

import numpy as np
from numpy.typing import NDArray

from . import MotionSpline, StudyError, __version__
from . import io as tio

PROG = "study-kinematics"

INTERPOLATION_LIMIT = 1e-9
"""The demo's largest accepted entry of ``|γ(t_i) - T_i|``."""
CONTINUITY_LIMIT = 1e-6
"""The demo's largest accepted relative jump of the twist at a joint (C1)."""

EXIT_OK, EXIT_DATA, EXIT_USAGE = 0, 1, 2

_POSE_KINDS = {
    "NonFinitePose",
    "NotAffine",
    "NotOrthonormal",
    "Mirrored",
    "ImageMismatch",
    "NonFiniteParameter",
    "ParametersNotIncreasing",
}
"""Kinds of core errors whose ``index`` is a pose (or its parameter)."""


class UsageError(Exception):
    """A command line that cannot be carried out as given (exit status 2)."""


class DataError(Exception):
    """Data the command cannot work with, found by the command line itself (exit status 1)."""


# --------------------------------------------------------------------------------------------
# Progress bar


PROGRESS_DELAY = 1.0
"""Seconds of work before a progress bar is drawn."""


class ProgressBar:
    """A one-line progress bar on a terminal's stderr, for work that takes a while.

    Called as ``bar(done, total)``. Nothing is drawn unless ``stream`` is a terminal, nor before
    ``delay`` seconds (default :data:`PROGRESS_DELAY`) have passed since the bar was made, so
    short work and redirected output stay clean. ``close()`` (or leaving the ``with`` block) clears the line.
    """

    WIDTH = 30

    def __init__(
        self,
        label: str,
        stream: TextIO | None = None,
        *,
        delay: float | None = None,
        enabled: bool | None = None,
    ):
        self.label = label
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = self.stream.isatty() if enabled is None else enabled
        self.delay = PROGRESS_DELAY if delay is None else delay
        self.start = time.monotonic()
        self.drawn_at: float | None = None

    def __call__(self, done: int, total: int) -> None:
        if not self.enabled:
            return
        now = time.monotonic()
        finished = done >= total
        if now - self.start < self.delay or (
            not finished and self.drawn_at is not None and now - self.drawn_at < 0.1
        ):
            return  # too early, or drawn less than 0.1 s ago (the end is always drawn)
        frac = min(max(done / total, 0.0), 1.0) if total > 0 else 1.0
        filled = int(frac * self.WIDTH)
        self.stream.write(f"\r{self.label} [{'#' * filled}{'.' * (self.WIDTH - filled)}] {frac * 100:3.0f}%")
        self.stream.flush()
        self.drawn_at = now

    def close(self) -> None:
        if self.drawn_at is not None:
            self.stream.write("\r" + " " * (len(self.label) + self.WIDTH + 8) + "\r")
            self.stream.flush()
            self.drawn_at = None

    def __enter__(self) -> ProgressBar:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


# --------------------------------------------------------------------------------------------
# Shared pieces


@contextmanager
def _warnings_as_lines(prog: str) -> Iterator[None]:
    """Show the repairs of the readers (and other warnings) as one line each on stderr."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            yield
        finally:
            for w in caught:
                print(f"{prog}: warning: {_one_line(str(w.message))}", file=sys.stderr)


def _read(args: argparse.Namespace) -> tio.Trajectory:
    """The input trajectory of ``args`` (``input``, ``input_format``, ``input_times``,
    ``duplicates``), with the readers' warnings shown as lines."""
    path, fmt, times, duplicates = args.input, args.input_format, args.input_times, args.duplicates
    if times is not None and fmt not in (None, "kitti", "npy"):
        raise UsageError(f"--input-times is for kitti and npy input, not {fmt}")
    # the bar is cleared before the warnings are printed
    with _warnings_as_lines(args.prog), ProgressBar(f"reading {Path(path).name}") as bar:
        try:
            guessed = tio.guess_format(path) if fmt is None else fmt
        except tio.UnknownFormatError as e:
            raise UsageError(str(e).replace("give format=", "give --input-format")) from e
        if times is not None and guessed not in ("kitti", "npy"):
            raise UsageError(f"--input-times is for kitti and npy input; {path} is {guessed}")
        return tio.read(
            path, guessed, times=times, duplicates="error" if duplicates == "error" else "drop", progress=bar
        )


def _build(
    traj: tio.Trajectory,
    params: NDArray[np.float64] | None,
    method: str | None,
    ends: str | None,
    max_speed_ratio: float | None | str,
) -> MotionSpline:
    """The motion through ``traj``'s poses; ``method``, ``ends`` and ``max_speed_ratio`` are
    passed on only when given, so that the construction's defaults apply otherwise."""
    if method == "qb" and ends is not None:
        raise UsageError("--ends is for the cubic construction; the QB construction (--method qb) has none")
    kwargs: dict[str, Any] = {}
    if method is not None:
        kwargs["method"] = method
    if ends is not None:
        kwargs["ends"] = ends
    if max_speed_ratio != "default":
        kwargs["max_speed_ratio"] = max_speed_ratio
    try:
        return MotionSpline(traj.poses, params, **kwargs)
    except StudyError as e:
        where = ""
        if (
            e.kind in _POSE_KINDS
            and e.index is not None
            and 0 <= e.index < len(traj)
            and traj.lines is not None
        ):
            where = f" (pose {e.index} is {traj.where(e.index)} of {traj.path})"
        raise DataError(
            f"cannot build the motion through the poses of {traj.path}: {type(e).__name__}: {e}{where}"
        ) from e


def _angle_between(Ra: NDArray[np.float64], Rb: NDArray[np.float64]) -> NDArray[np.float64]:
    """The rotation angles of ``Raᵀ Rb`` (stacked), from the chord ``|Ra - Rb|_F = 2√2 sin(θ/2)``
    (accurate for small angles, unlike ``arccos`` of the trace)."""
    chord = np.linalg.norm(Ra - Rb, axis=(-2, -1))
    angles: NDArray[np.float64] = 2.0 * np.arcsin(np.minimum(chord / (2.0 * math.sqrt(2.0)), 1.0))
    return angles


def _fmt_time(t: float) -> str:
    return f"{t:.6f}".rstrip("0").rstrip(".") if abs(t) < 1e12 else f"{t:g}"


def _rate_text(times: NDArray[np.float64]) -> str:
    if len(times) < 2:
        return ""
    step = float(np.median(np.diff(times)))
    return f", {1.0 / step:.4g} Hz" if step > 0 else ""


def _count(n: int) -> str:
    return "1 pose" if n == 1 else f"{n} poses"


def _one_line(text: str) -> str:
    return " ".join(str(text).split())


# --------------------------------------------------------------------------------------------
# interpolate


def _output_times(
    args: argparse.Namespace, traj: tio.Trajectory, start: float, end: float
) -> tuple[NDArray[np.float64], str]:
    """The times to write (in the trajectory's time, or its parameter if it has no times) and
    a phrase describing them."""
    if args.rate is not None:
        if traj.times is None:
            raise UsageError(
                f"--rate needs time stamps, and {traj.path} ({traj.format}) has none: give --input-times "
                "FILE, or use --count"
            )
        if not (args.rate > 0 and math.isfinite(args.rate)):
            raise UsageError(f"--rate must be a positive number of Hz, got {args.rate}")
        count = math.floor((end - start) * args.rate * (1 + 1e-12)) + 1
        if count > 50_000_000:
            raise UsageError(f"--rate {args.rate:g} gives {count} poses; that is more than 50 million")
        return start + np.arange(count) / args.rate, f"at {args.rate:g} Hz"
    if args.count is not None:
        if not 2 <= args.count <= 50_000_000:
            raise UsageError(f"--count must be from 2 to 50 million, got {args.count}")
        return np.linspace(start, end, args.count), "evenly spaced over the span"
    path = Path(args.times)
    ts, lines = tio._times_with_lines(path)

    def where(i: int) -> str:
        return f"line {int(lines[i])}" if lines is not None else f"time {i}"

    if ts.size == 0:
        raise DataError(f"{path}: no times in the file")
    outside = np.flatnonzero((ts < start) | (ts > end))
    if outside.size:
        i = int(outside[0])
        raise DataError(
            f"{path}, {where(i)}: the time {float(ts[i])!r} is outside the trajectory's span "
            f"[{start!r}, {end!r}] (the motion is not extrapolated)"
        )
    back = np.flatnonzero(np.diff(ts) <= 0)
    if back.size:
        i = int(back[0]) + 1
        raise DataError(
            f"{path}, {where(i)}: the times must increase: {float(ts[i])!r} follows {float(ts[i - 1])!r}"
        )
    return ts, f"at the {len(ts)} times of {path}"


def _check_not_input(outputs: list[Path], inputs: list[Path], allowed: bool) -> None:
    for out in outputs:
        for inp in inputs:
            if out.exists() and inp.exists() and os.path.samefile(out, inp) and not allowed:
                raise UsageError(
                    f"{out} is the input file {inp}; give another -o (or --overwrite-input to replace it)"
                )


def _speeds(motion: MotionSpline, lo: float, hi: float, n_poses: int) -> tuple[float, float, float, float]:
    """The peak angular and linear speeds (|ω| and the speed of the moving origin) on a dense
    sampling (32 samples per input interval, at most a million), and where they are."""
    count = int(min(32 * max(n_poses - 1, 1) + 1, 1_000_000))
    ts = np.linspace(lo, hi, count)
    body = np.empty((count, 6))
    with ProgressBar("sampling the speeds") as bar:
        for a in range(0, count, 100_000):
            # body twists: |Rᵀω| = |ω| and |Rᵀṗ| = |ṗ|, the speed of the moving origin
            body[a : a + 100_000] = motion.twists(ts[a : a + 100_000], frame="body")
            bar(a + 100_000, count)
    w = np.linalg.norm(body[:, :3], axis=1)
    v = np.linalg.norm(body[:, 3:], axis=1)
    i, j = int(np.argmax(w)), int(np.argmax(v))
    return float(w[i]), float(ts[i]), float(v[j]), float(ts[j])


def _verdict(q: dict[str, float]) -> str:
    ratio, margin = q["speed_ratio"], q["exceptional_margin"]
    if not math.isfinite(ratio) or ratio > 25:
        text = (
            "swings: somewhere the motion moves far faster than between its poses (a loop); look at the plot"
        )
    elif ratio > 3:
        text = "acceptable, but faster than the chord in places; look at the speed profile"
    else:
        text = "smooth"
    if margin < 0.1:
        text += f"; close to the exceptional space G^u (margin {margin:.2g})"
    return text


def _import_plot() -> Any:
    try:
        import matplotlib  # noqa: F401  (plot imports it only when drawing)

        from . import plot
    except ImportError as e:
        raise DataError(
            f"--plot needs matplotlib ({e}); install it with pip install 'study-kinematics[plot]'"
        ) from e
    return plot


def _figure(plot: Any, motion: MotionSpline, traj: tio.Trajectory, t_offset: float, title: str) -> Any:
    """The ``--plot`` picture: the path of the moving origin with the moving frame along it and
    the input poses (at most about 40 of them bold), above the angular speed and the speed of
    the origin against time (with the input times ticked when there are few)."""
    from matplotlib.figure import Figure

    lo, hi = motion.parameter_range
    n = len(traj)
    ts = np.linspace(lo, hi, int(min(max(600, 8 * n), 20_000)))
    dense = motion.matrices(ts)
    origin = dense[:, :3, 3]
    every = max(1, n // 40)
    shown = traj.poses[::every]
    points = np.concatenate([origin, traj.poses[:, :3, 3]])
    size = 0.06 * max(float(np.max(np.ptp(points, axis=0))), 1e-9)

    fig = Figure(figsize=(8.0, 10.0), layout="constrained")
    grid = fig.add_gridspec(2, 1, height_ratios=(3.0, 1.0))
    ax = fig.add_subplot(grid[0], projection="3d")
    ax.plot(
        origin[:, 0], origin[:, 1], origin[:, 2], color="black", linewidth=1.0, label="path of the origin"
    )
    plot.draw_frames(ax, motion.matrices(np.linspace(lo, hi, 80)), size, linewidth=0.6, alpha=0.4)
    plot.draw_frames(ax, shown, 1.3 * size, linewidth=2.2, alpha=1.0)
    ax.scatter(
        shown[:, 0, 3],
        shown[:, 1, 3],
        shown[:, 2, 3],
        color="black",
        s=12,
        depthshade=False,
        label="input poses" + (f" (every {every}th)" if every > 1 else ""),
    )
    plot._set_equal(ax, points)
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_zlabel("z")
    ax.legend(loc="upper left", fontsize=8)
    ax.set_title(title, fontsize=10)

    body = motion.twists(ts, frame="body")  # |Rᵀω| = |ω|, |Rᵀṗ| = |ṗ|
    unit = "s" if traj.times is not None else "parameter unit"
    sp = fig.add_subplot(grid[1])
    sp.plot(ts, np.linalg.norm(body[:, :3], axis=1), color="#9467bd", linewidth=0.8)
    sp.set_ylabel(f"|ω| [rad/{unit}]", color="#9467bd")
    sp.set_xlabel(f"t [{unit}]" + (f" - {_fmt_time(t_offset)}" if t_offset else ""))
    sp2 = sp.twinx()
    sp2.plot(ts, np.linalg.norm(body[:, 3:], axis=1), color="#ff7f0e", linewidth=0.8)
    sp2.set_ylabel(f"speed of the origin [length units/{unit}]", color="#ff7f0e")
    if n <= 60:
        for t in motion.params:
            sp.axvline(float(t), color="grey", linestyle=":", linewidth=0.6)
    sp.set_xlim(lo, hi)
    sp.set_ylim(bottom=0.0)
    sp2.set_ylim(bottom=0.0)
    sp.set_title(
        "angular speed and speed of the moving origin" + (" (dotted: the input times)" if n <= 60 else ""),
        fontsize=9,
    )
    return fig


def interpolate(args: argparse.Namespace) -> int:
    """The ``interpolate`` subcommand."""
    plot = _import_plot() if args.plot else None
    inp, out = Path(args.input), Path(args.output)
    traj = _read(args)
    n = len(traj)
    if n < 2:
        raise DataError(f"{inp}: {_count(n)}; a motion needs at least 2")

    # The motion's parameter is the time since the first pose: absolute times (Unix seconds)
    # would leave a few digits for the spline's parameter.
    t_offset = float(traj.times[0]) if traj.times is not None else 0.0
    start = time.perf_counter()
    if traj.motion is not None and args.method is None and args.ends is None:
        motion, t_offset = traj.motion, 0.0
        how = "the saved motion"
    else:
        params = traj.times - t_offset if traj.times is not None else None
        motion = _build(traj, params, args.method, args.ends, getattr(args, "max_speed_ratio", "default"))
        how = "built"
    built = time.perf_counter() - start
    lo, hi = motion.parameter_range
    # The span in the file's own numbers, so that its first and last time stamps are inside it
    # exactly (lo + t_offset may differ from them in the last bit)
    first, last = (float(traj.times[0]), float(traj.times[-1])) if traj.times is not None else (lo, hi)
    ts, phrase = _output_times(args, traj, first, last)

    preferred = traj.format if traj.format != "motion" else None
    try:
        fmt = args.format or tio.guess_format(out, for_writing=True, preferred=preferred)
    except tio.UnknownFormatError as e:
        raise UsageError(str(e).replace("give format=", "give --format")) from e
    times_out = ts if traj.times is not None or traj.motion is not None else None
    if times_out is None and fmt in ("tum", "euroc"):
        raise UsageError(
            f"{inp} has no time stamps and the {fmt} format needs them: give --input-times FILE, or write "
            "kitti, npy, csv or json"
        )
    times_file = (
        (Path(args.output_times) if args.output_times else tio.times_path_for(out))
        if fmt in ("kitti", "npy") and times_out is not None
        else None
    )
    if args.output_times and times_file is None:
        raise UsageError(f"--output-times is for kitti and npy output, not {fmt}")
    outputs = (
        [out] + ([times_file] if times_file is not None else []) + ([Path(args.plot)] if args.plot else [])
    )
    _check_not_input(outputs, [inp] + ([traj.times_path] if traj.times_path else []), args.overwrite_input)

    rel = np.clip(ts - t_offset, lo, hi)
    with ProgressBar("evaluating") as bar:
        poses_out = np.empty((len(rel), 4, 4))
        for a in range(0, len(rel), 200_000):
            motion.matrices(rel[a : a + 200_000], out=poses_out[a : a + 200_000])
            bar(a + 200_000, len(rel))
    start = time.perf_counter()
    with ProgressBar(f"writing {out.name}") as bar:
        if fmt == "motion":
            written = tio.write(out, motion)
        else:
            written = tio.write(
                out,
                poses_out,
                times_out,
                fmt,
                times_path=times_file,
                description=f"{len(ts)} poses of a {motion.method} motion through the poses of {inp.name}",
                digits=args.digits,
                progress=bar,
            )
    wrote = time.perf_counter() - start

    fitted = motion.matrices(
        np.clip(traj.times - t_offset, lo, hi) if traj.times is not None else motion.params
    )
    pos_err = float(np.max(np.linalg.norm(fitted[:, :3, 3] - traj.poses[:, :3, 3], axis=1)))
    rot_err = float(np.max(_angle_between(fitted[:, :3, :3], traj.poses[:, :3, :3])))
    w, tw, v, tv = _speeds(motion, lo, hi, n)
    quality = motion.quality()
    unit = "s" if traj.times is not None else "parameter unit"
    construction: str = motion.method
    if motion.ends is not None:
        start_end, end_end = (e if isinstance(e, str) else "given-twist" for e in motion.ends)
        construction += f", {start_end} ends" if start_end == end_end else f", ends {start_end} and {end_end}"

    span = f", {hi - lo:.6g} {unit}" + (_rate_text(traj.times) if traj.times is not None else "")
    print(f"read {inp} ({traj.format}): {n} poses{span}")
    print(
        f"motion: {how} ({construction}) on the {motion.image} image, "
        f"{len(motion.segments)} segments, in {built * 1e3:.1f} ms"
    )
    files = " and ".join(str(p) for p in written)
    print(f"wrote {files} ({fmt}): {len(ts)} poses {phrase}, in {wrote:.2f} s")
    print(f"  interpolation error at the input poses: position {pos_err:.2g}, orientation {rot_err:.2g} rad")
    print(
        f"  peak angular speed {w:.4g} rad/{unit} (t = {_fmt_time(tw + t_offset)}), "
        f"peak speed of the origin {v:.4g} length units/{unit} (t = {_fmt_time(tv + t_offset)})"
    )
    print(
        f"  quality: speed ratio {quality['speed_ratio']:.3g}, margin to G^u "
        f"{quality['exceptional_margin']:.2g}: "
        f"{_verdict(quality)}"
    )
    if t_offset:
        print(f"  (the motion's parameter is the time minus {_fmt_time(t_offset)} s)")
    if plot is not None:
        start = time.perf_counter()
        fig = _figure(
            plot,
            motion,
            traj,
            t_offset,
            f"{inp.name}: {n} poses, {motion.method} motion on the {motion.image} image",
        )
        with tio._atomic_files([Path(args.plot)]) as (f,):
            fig.savefig(f, format="png", dpi=120)
        print(f"picture written to {args.plot} ({time.perf_counter() - start:.1f} s)")
    return EXIT_OK


# --------------------------------------------------------------------------------------------
# info


def _image_residuals(poses: NDArray[np.float64]) -> tuple[float, float]:
    """How far the poses are from spherical and from planar data, relative to their size.

    Spherical (the sphere S^3): one body point ``b`` stays at one point ``c`` of space,
    ``R_i b + t_i = c`` for all ``i`` (least squares in ``b, c``). Planar (the cylinder Z^3): a
    body direction ``n_b`` stays a direction ``n_w = R_i n_b`` of space and the origin's height
    ``n_w · t_i`` along it stays the same. Both residuals are 0 for exact data; the library
    treats data as special below about 1e-9.
    """
    R, t = poses[:, :3, :3], poses[:, :3, 3]
    size = float(np.max(np.linalg.norm(t - t.mean(axis=0), axis=1)))
    size = size if size > 1e-12 else 1.0
    A = np.concatenate([R, np.broadcast_to(-np.eye(3), R.shape)], axis=2).reshape(-1, 6)
    x, *_ = np.linalg.lstsq(A, -t.reshape(-1), rcond=None)
    sphere = float(np.max(np.abs(A @ x + t.reshape(-1)))) / size
    turns = (R[1:] - R[0]).reshape(-1, 3)
    if np.max(np.abs(turns), initial=0.0) < 1e-12:  # pure translations: any axis; the plane of the moves
        n_w = np.linalg.svd(t - t[0], full_matrices=False)[2][-1]
        turn_residual = 0.0
    else:
        _, s, vt = np.linalg.svd(turns, full_matrices=False)
        n_w = R[0] @ vt[-1]
        turn_residual = float(s[-1])
    planar = max(turn_residual, float(np.ptp(t @ n_w)) / size)
    return sphere, planar


def _image(traj: tio.Trajectory) -> str:
    """Which kinematic image the poses fit: the library's choice (a motion built without the
    quality limit, only for its ``image``), and how far the data are from the special ones."""
    names = {
        "study": "general (Study's quadric M6)",
        "sphere": "spherical: the poses turn about one point (the sphere S^3)",
        "cylinder": "planar: the poses move in one plane (the cylinder Z^3)",
    }
    if len(traj) < 3:
        return "not decided (fewer than 3 poses)"
    sphere, planar = _image_residuals(traj.poses)
    fits = f"residuals relative to the data's size: spherical {sphere:.2g}, planar {planar:.2g}"
    params = traj.times - traj.times[0] if traj.times is not None else None
    try:  # the QB construction chooses an image (the cubic one works on every image alike)
        image = MotionSpline(traj.poses, params, method="qb", max_speed_ratio=None).image
    except StudyError as e:
        # Decided from the fits, with the library's tolerance of recognition (1e-9)
        image = "sphere" if sphere < 1e-9 else "cylinder" if planar < 1e-9 else "study"
        why = f"decided from them: the QB construction, which chooses the image, fails here: {e.kind}"
        return f"{names[image]}; {fits} ({why})"
    return f"{names.get(image, image)}; {fits}"


def info(args: argparse.Namespace) -> int:
    """The ``info`` subcommand."""
    traj = _read(args)
    n = len(traj)
    lines = (
        ""
        if traj.lines is None or n == 0
        else f" (line {traj.lines[0]})"
        if n == 1
        else f" (lines {traj.lines[0]}-{traj.lines[-1]})"
    )
    print(f"{traj.path}: {traj.format}, {_count(n)}{lines}")
    if traj.description:
        print(f"  {_one_line(traj.description)}")
    if traj.times_path is not None:
        print(f"  times from {traj.times_path}")
    t = traj.times
    if t is None:
        print("  time: no time stamps in the file (kitti and npy: give --input-times FILE)")
    elif n >= 2:
        steps = np.diff(t)
        median = float(np.median(steps))
        print(
            f"  time: {_fmt_time(t[0])} .. {_fmt_time(t[-1])} s, span {t[-1] - t[0]:.6g} s; "
            f"rate {1.0 / median:.4g} Hz (median step {median:.4g} s, steps {steps.min():.4g} .. "
            f"{steps.max():.4g} s)"
        )
        gaps = np.flatnonzero(steps > 2.0 * median)
        if gaps.size:
            worst = gaps[np.argsort(steps[gaps])[::-1][:3]]
            shown = ", ".join(
                f"{steps[i]:.4g} s after {traj.where(int(i))} (t = {_fmt_time(t[i])})" for i in worst
            )
            print(f"  gaps: {gaps.size} step(s) longer than twice the median; the longest {shown}")
        else:
            print("  gaps: none (no step longer than twice the median)")
        short = np.flatnonzero(steps < 0.1 * median)
        if short.size:
            i = int(short[np.argmin(steps[short])])
            print(
                f"  short steps: {short.size} step(s) shorter than a tenth of the median; the shortest "
                f"{steps[i]:.3g} s "
                f"after {traj.where(i)} (poses this close in time make the motion fast between them)"
            )
    if n >= 2:
        R, p = traj.poses[:, :3, :3], traj.poses[:, :3, 3]
        angles = _angle_between(R[:-1], R[1:])
        dist = np.linalg.norm(np.diff(p, axis=0), axis=1)
        i, j = int(np.argmax(angles)), int(np.argmax(dist))
        print(
            f"  largest rotation step: {math.degrees(angles[i]):.4g} deg, from {traj.where(i)} to "
            f"{traj.where(i + 1)}"
        )
        print(f"  largest translation step: {dist[j]:.4g}, from {traj.where(j)} to {traj.where(j + 1)}")
        print(f"  path length {dist.sum():.4g}, total rotation {math.degrees(angles.sum()):.4g} deg")
    print(f"  image: {_image(traj)}")
    return EXIT_OK


# --------------------------------------------------------------------------------------------
# demo

DEFAULT_MAX_SPEED_RATIO = 25.0
"""The gate's default limit (``MotionSpline(max_speed_ratio=25.0)``)."""


DEMO_DATA = "data/pick_and_place.json"
"""The demo's shipped data: a UR5e pick-and-place cycle on which the paper's Algorithm 1 loops
(a copy of ``tests/data/pick_and_place.json``)."""


def load_poses(path: str | None) -> dict[str, Any]:
    """The demo's data as a dict ``{description, params, poses}``: ``path`` in any format
    :func:`study_kinematics.io.read` knows, or the poses shipped with the package."""
    if path is None:
        text = resources.files("study_kinematics").joinpath(DEMO_DATA).read_text(encoding="utf-8")
        data: dict[str, Any] = json.loads(text)
        return data
    traj = tio.read(path)  # checks the file, whatever its format, and names what is wrong
    if traj.format == "json":
        data = json.loads(Path(path).read_text(encoding="utf-8-sig"))
        if isinstance(data, dict):  # the demo's own form (with its other keys) as written
            data.setdefault("params", data.get("times"))
            return data
    return {
        "description": traj.description or f"{traj.path} ({traj.format})",
        "params": None if traj.times is None else traj.times.tolist(),
        "poses": traj.poses.tolist(),
    }


def _first_sentence(text: str) -> str | None:
    first = text.split(". ")[0].split("; ")[0].strip().rstrip(".")
    return first if 0 < len(first) <= 90 else (first[:87] + "..." if first else None)


def demo(poses_path: str | None, out: str | None, speed: bool, prog: str = PROG) -> int:
    """Interpolate the shipped poses (flange poses of a UR5e arm along a pick-and-place cycle,
    time stamps as parameters) or ``poses_path``: say what the paper's Algorithm 1
    (``method="qb"``) does with them, build the default motion, print what was checked (the
    interpolation error at the poses, the continuity of pose and twist at the joints between
    segments, the time taken, the certified quality), and draw the motion to ``out``. Returns 1
    if a check fails or the motion is not built."""
    with _warnings_as_lines(prog):
        data = load_poses(poses_path)
    poses = np.asarray(data["poses"], dtype=np.float64)
    params = np.asarray(data["params"], dtype=np.float64) if data.get("params") is not None else None
    print(f"study_kinematics {__version__}: motion design with Study's kinematic mapping")
    print(data.get("description", ""))
    print(f"{len(poses)} poses" + (f", parameters {params.tolist()}" if params is not None else ""))

    try:
        MotionSpline(poses, params, method="qb")
        print("\nthe paper's Algorithm 1 (method=\"qb\"): builds a motion on these poses")
    except StudyError as e:
        print(f"\nthe paper's Algorithm 1 (method=\"qb\"): refused, {type(e).__name__}: {e}")
    start = time.perf_counter()
    try:
        motion = MotionSpline(poses, params)
    except StudyError as e:
        print(f"cannot build the motion: {type(e).__name__}: {e}", file=sys.stderr)
        return 1
    built = time.perf_counter() - start
    method = motion.method
    shape = "quartic QB-curves" if method == "qb" else "cubic in Study coordinates"
    print(
        f"\n{motion.continuity} motion ({method} construction) on the {motion.image} image: "
        f"{len(motion.segments)} segments ({shape}), built in {built * 1e3:.2f} ms"
    )
    ok = True

    interp = float(np.max(np.abs(motion.matrices(motion.params) - poses)))
    good = interp <= INTERPOLATION_LIMIT
    ok &= good
    print(
        f"  interpolation error at the knots, max |γ(t_i) - T_i|: {interp:.2e}  "
        f"[{'ok' if good else 'FAILED'}]"
    )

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
            f"\n{'':20}right {np.round(wr, 4).tolist()}, relative jump {jump:.1e}  "
            f"[{'ok' if good else 'FAILED'}]"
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
    certified = q["speed_ratio_upper"] <= DEFAULT_MAX_SPEED_RATIO
    ok &= certified
    print(
        f"  quality: speed ratio {q['speed_ratio']:.2f}, certified at most {q['speed_ratio_upper']:.2f} "
        f"(largest speed x interval / chord; about 1-2 is smooth, the default limit is "
        f"{DEFAULT_MAX_SPEED_RATIO:g}), margin to G^u at least {q['exceptional_margin_lower']:.2f}  "
        f"[{'ok' if certified else 'FAILED'}]"
    )
    print(
        f"  the moving origin leaves the box of the poses by at most {outside:.3g} "
        f"(box diagonal {size:.3g})  "
        f"[{'ok' if tame else 'WARNING: the motion swings far away between the poses'}]"
    )

    if out is not None:
        try:
            from .plot import plot_motion
        except ImportError as e:  # matplotlib is an optional extra
            print(f"no picture: {e} (pip install 'study-kinematics[plot]')", file=sys.stderr)
            return 0 if ok else 1
        start = time.perf_counter()
        fig = plot_motion(
            motion, poses=poses, speed=speed, title=_first_sentence(str(data.get("description", "")))
        )
        fig.savefig(out, dpi=120)
        print(f"\npicture written to {out} ({time.perf_counter() - start:.1f} s)")
    if not ok:
        print("\nSOME CHECKS FAILED")
    elif not tame:
        print("\nall checks passed, but see the WARNING above")
    else:
        print("\nall checks passed")
    return 0 if ok else 1


# --------------------------------------------------------------------------------------------
# The parser


class _Formatter(argparse.HelpFormatter):
    """Wraps the paragraphs of descriptions and epilogs, but keeps a paragraph of several lines
    (the examples) as written."""

    def _fill_text(self, text: str, width: int, indent: str) -> str:
        paragraphs = []
        for para in text.split("\n\n"):
            if "\n" in para.strip():
                paragraphs.append("\n".join(indent + line for line in para.splitlines()))
            else:
                paragraphs.append(
                    textwrap.fill(
                        " ".join(para.split()),
                        width,
                        initial_indent=indent,
                        subsequent_indent=indent,
                        break_on_hyphens=False,
                    )
                )
        return "\n\n".join(paragraphs)


def _speed_limit(text: str) -> float | None:
    if text.lower() == "none":
        return None
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number > 0 or 'none', got {text!r}") from None
    if not (value > 0 and math.isfinite(value)):
        raise argparse.ArgumentTypeError(f"expected a number > 0 or 'none', got {text!r}")
    return value


def _digits(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer from 1 to 17, got {text!r}") from None
    if not 1 <= value <= 17:
        raise argparse.ArgumentTypeError(f"expected an integer from 1 to 17, got {text!r}")
    return value


def _parser(prog: str) -> argparse.ArgumentParser:
    # -v before or after the command; the commands' copy has no default, so that it does not
    # undo a -v given before the command
    top = argparse.ArgumentParser(add_help=False)
    top.add_argument(
        "-v", "--verbose", action="store_true", help="on an error, print the details (traceback)"
    )
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument(
        "-v",
        "--verbose",
        action="store_true",
        default=argparse.SUPPRESS,
        help="on an error, print the details (traceback)",
    )
    reading = argparse.ArgumentParser(add_help=False)
    reading.add_argument(
        "--input-format",
        choices=tio.FORMATS,
        help="the input's format (default: from its extension and content)",
    )
    reading.add_argument(
        "--input-times",
        metavar="FILE",
        help="the time stamps of a kitti or npy input: one time (s) a line, or a .npy",
    )
    reading.add_argument(
        "--duplicates",
        choices=("drop", "error"),
        default="drop",
        help="poses with a repeated time stamp: drop them with a warning (default) or stop with an error",
    )

    parser = argparse.ArgumentParser(
        prog=prog,
        description="Interpolate rigid-body poses with rational spline motions (Study's kinematic mapping).",
        epilog=(
            "formats: tum, kitti (+ a times file), euroc, csv (with a header), npy, json, motion\n"
            "(python -c 'import study_kinematics.io; help(study_kinematics.io)' explains them)\n\n"
            "examples:\n"
            f"  {prog} info ground_truth.txt\n"
            f"  {prog} interpolate ground_truth.txt -o resampled.txt --rate 200 --plot motion.png\n"
            f"  {prog} demo\n\n"
            "exit status: 0 ok, 1 bad data, 2 wrong command line"
        ),
        formatter_class=_Formatter,
        parents=[top],
    )
    parser.add_argument("--version", action="version", version=f"{prog} {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    p = sub.add_parser(
        "interpolate",
        parents=[common, reading],
        formatter_class=_Formatter,
        help="resample a trajectory through a spline motion",
        description=(
            "Read a trajectory, build a rational spline motion through its poses, and write the motion at "
            "the times asked for (--rate, --count or --times), in the input's format unless -o's extension "
            "or --format says otherwise. Prints the poses in and out, the interpolation error at the input "
            "poses, the peak speeds and the motion's quality."
        ),
        epilog=(
            "examples:\n"
            f"  {prog} interpolate groundtruth.txt -o groundtruth_200hz.txt --rate 200\n"
            f"  {prog} interpolate 00.txt --input-times times.txt -o 00_dense.txt --count 10000\n"
            f"  {prog} interpolate data.csv -o camera_poses.tum --times camera_stamps.txt --plot motion.png"
        ),
    )
    p.add_argument("input", metavar="IN", help="the trajectory file to read")
    p.add_argument("-o", "--output", metavar="OUT", required=True, help="the file to write")
    when = p.add_mutually_exclusive_group(required=True)
    when.add_argument(
        "--rate", type=float, metavar="HZ", help="write poses at this rate from the first time stamp"
    )
    when.add_argument("--count", type=int, metavar="N", help="write N poses evenly spaced over the time span")
    when.add_argument(
        "--times", metavar="FILE", help="write poses at these times (one a line, s, within the span)"
    )
    p.add_argument(
        "--method", choices=("cubic", "qb"), help="the construction (default: the library's, cubic)"
    )
    p.add_argument(
        "--ends",
        choices=("not-a-knot", "natural", "rest", "periodic"),
        help="the end conditions of the cubic construction",
    )
    p.add_argument(
        "--max-speed-ratio",
        type=_speed_limit,
        default=argparse.SUPPRESS,
        metavar="R",
        help=(
            "reject a motion faster than R times its chords somewhere "
            "('none': accept every motion; default: the library's)"
        ),
    )
    p.add_argument(
        "--format", choices=tio.FORMATS, help="the output's format (default: the input's, or -o's extension)"
    )
    p.add_argument(
        "--output-times",
        metavar="FILE",
        help="where a kitti or npy output's times go (default: OUT's name .times.txt)",
    )
    p.add_argument(
        "--digits",
        type=_digits,
        default=12,
        metavar="D",
        help="significant digits of the numbers written (default 12; 17: exact)",
    )
    p.add_argument(
        "--plot",
        metavar="PNG",
        help="draw the motion (positions, frames, speeds) to this picture; needs matplotlib",
    )
    p.add_argument("--overwrite-input", action="store_true", help="allow OUT to be the input file")
    p.set_defaults(run=interpolate)

    p = sub.add_parser(
        "info",
        parents=[common, reading],
        formatter_class=_Formatter,
        help="describe a trajectory file",
        description=(
            "Print what a trajectory file holds: the number of poses, the time span and rate, gaps in time, "
            "the "
            "largest rotation and translation between consecutive poses, and which kinematic image the poses "
            "fit "
            "(general, spherical or planar)."
        ),
        epilog=f"examples:\n  {prog} info groundtruth.txt\n  {prog} info 00.txt --input-times times.txt",
    )
    p.add_argument("input", metavar="IN", help="the trajectory file to read")
    p.set_defaults(run=info)

    p = sub.add_parser(
        "demo",
        parents=[common],
        formatter_class=_Formatter,
        help="interpolate the shipped poses, check the motion and draw it",
        description=(
            "Interpolate the shipped poses (flange poses of a UR5e arm along a pick-and-place cycle, time "
            "stamps as parameters, on which the paper's Algorithm 1 loops) by the default rational spline "
            "motion, print the checks (interpolation error at the poses, continuity of pose and twist at the "
            "joints, time taken, certified quality) and draw the motion. Exits with status 1 if a check fails "
            "or the motion is not built."
        ),
        epilog=(
            f"examples:\n  {prog} demo\n  {prog} demo --no-plot\n"
            f"  {prog} demo --poses my_poses.tum --out mine.png"
        ),
    )
    p.add_argument("--out", default="study_demo.png", help="the PNG to write (default: study_demo.png)")
    p.add_argument("--no-plot", action="store_true", help="only check, draw nothing")
    p.add_argument("--no-speed", action="store_true", help="leave out the speed panel")
    p.add_argument(
        "--poses",
        default=None,
        help="a trajectory file (any format of interpolate) instead of the shipped poses",
    )
    p.set_defaults(run=lambda a: demo(a.poses, None if a.no_plot else a.out, not a.no_speed, a.prog))
    return parser


def main(argv: list[str] | None = None, prog: str = PROG) -> int:
    """Run the command line with ``argv`` (default ``sys.argv[1:]``); returns the exit status."""
    parser = _parser(prog)
    try:
        args = parser.parse_args(argv)
    except SystemExit as e:  # --help, --version (0) and usage errors (2)
        return e.code if isinstance(e.code, int) else EXIT_USAGE
    args.prog = prog
    try:
        status: int = args.run(args)
        return status
    except UsageError as e:
        _fail(args, f"{prog} {args.command}: error: {e}")
        return EXIT_USAGE
    except (DataError, ValueError, OSError) as e:
        # ValueError covers the readers' TrajectoryError (a FormatError) and the library's errors
        message = str(e) if isinstance(e, (DataError, tio.TrajectoryError)) else f"{type(e).__name__}: {e}"
        if isinstance(e, OSError) and e.filename is not None:
            message = f"{e.filename}: {e.strerror or e}"
        _fail(args, f"{prog}: error: {message}")
        return EXIT_DATA
    except KeyboardInterrupt:
        print(f"\n{prog}: interrupted", file=sys.stderr)
        return 130


def _fail(args: argparse.Namespace, line: str) -> None:
    if getattr(args, "verbose", False):
        traceback.print_exc(file=sys.stderr)
    print(_one_line(line), file=sys.stderr)
