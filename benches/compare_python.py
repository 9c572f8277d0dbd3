#!/usr/bin/env python3
"""Side-by-side speed of study_kinematics and the Python peers, in one run on one machine.

The same motion data (the "rifled" random walk of ``benches/lib.rs``, reproduced here: 1,001
poses at the parameters ``0, 1, ..., 1000``) is interpolated and evaluated at the same
parameters (1,000,000 spread evenly over ``[0, 1000]``, sorted) to ``(M, 4, 4)`` matrices by

- this wheel: ``study_kinematics.MotionSpline(poses, t).matrices(ts)``;
- scipy: ``RotationSpline`` for the rotations plus ``CubicSpline`` for the translations;
- pytransform3d: its batch ScLERP (``trajectories.dual_quaternions_sclerp``) between
  consecutive poses, then ``transforms_from_dual_quaternions``;
- rational_linkages: its interpolation builds one rational curve through 2 to 4 poses only
  (``MotionInterpolation.interpolate``), so the motion through all poses is a chain of its
  conics through consecutive triples (``MotionInterpolation.interpolate_quadratic_numerically``),
  evaluated once with its own ``RationalCurve.evaluate_as_matrix`` (sympy; a few hundred
  parameters only) and once with the same coefficients in a numpy Horner loop written here.

It times construction (per pose, at 1,001 and 100,001 poses) and evaluation (poses/s), with
every measurement interleaved round by round and the median taken, and, unless ``--no-rust``,
runs the Rust summary (``cargo bench -p study-benches --bench evaluation`` with
``STUDY_BENCH_SUMMARY_ONLY=1``) between the rounds, so that the ratio of the Python batch to
the Rust batch comes from the same run.

    .venv/bin/python benches/compare_python.py                 # prints the markdown tables
    .venv/bin/python benches/compare_python.py --write         # and puts them in BENCHMARKS.md

The peers are needed for the benchmark only: ``pip install '.[bench]'``. A peer that is not
installed is left out of the table (and said so).
"""

from __future__ import annotations

import argparse
import math
import os
import platform
import re
import statistics
import subprocess
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

REPO = Path(__file__).resolve().parents[1]
BENCHMARKS = REPO / "BENCHMARKS.md"

#: The seed of benches/lib.rs.
SEED = 0x5EED_2026_0005
_MASK = (1 << 64) - 1

F64 = np.ndarray  # (..., 4, 4) float64 arrays; kept loose on purpose (no numpy.typing here)


# --------------------------------------------------------------------------------------------
# Data: the random walk of benches/lib.rs, step for step.
# --------------------------------------------------------------------------------------------


class SplitMix64:
    """The generator of benches/lib.rs (SplitMix64), on Python integers."""

    def __init__(self, seed: int) -> None:
        self.state = seed & _MASK

    def next_u64(self) -> int:
        self.state = (self.state + 0x9E37_79B9_7F4A_7C15) & _MASK
        z = self.state
        z = ((z ^ (z >> 30)) * 0xBF58_476D_1CE4_E5B9) & _MASK
        z = ((z ^ (z >> 27)) * 0x94D0_49BB_1331_11EB) & _MASK
        return z ^ (z >> 31)

    def unit(self) -> float:
        return float(self.next_u64() >> 11) * (1.0 / float(1 << 53))

    def uniform(self, lo: float, hi: float) -> float:
        return lo + (hi - lo) * self.unit()


def _qmul(a: Sequence[float], b: Sequence[float]) -> list[float]:
    return [
        a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
        a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
        a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
        a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
    ]


def _qrot(q: Sequence[float], v: Sequence[float]) -> list[float]:
    r = _qmul(_qmul(q, [0.0, v[0], v[1], v[2]]), [q[0], -q[1], -q[2], -q[3]])
    return [r[1], r[2], r[3]]


def pose_walk(n: int, seed: int = SEED) -> F64:
    """``n`` poses ``(n, 4, 4)`` of the walk of ``benches/lib.rs::pose_walk``.

    The body travels along its x axis (2-5 cm a step) and spins about it (0.15-0.3 rad a step)
    while its heading turns slowly, steered back into the unit ball: every step is a screw of
    positive pitch, so the default quality check of the motion accepts it, and consecutive
    rotations are far from 180 degrees apart (as ScLERP needs).
    """
    rng = SplitMix64(seed)
    q = [1.0, 0.0, 0.0, 0.0]
    p = [0.0, 0.0, 0.0]
    spin, speed, turn = 0.2, 0.035, [0.0, 0.0]
    qs = np.empty((n, 4))
    ps = np.empty((n, 3))
    for k in range(n):
        qs[k], ps[k] = q, p
        spin = min(max(0.9 * spin + 0.1 * rng.uniform(0.1, 0.35), 0.15), 0.3)
        speed = min(max(0.9 * speed + 0.1 * rng.uniform(0.01, 0.06), 0.02), 0.05)
        turn = [0.9 * x + 0.1 * rng.uniform(-0.03, 0.03) for x in turn]
        r = math.sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2])
        steer = [0.0, 0.0]
        if r > 1.0:
            g = _qrot([q[0], -q[1], -q[2], -q[3]], [-p[0] / r, -p[1] / r, -p[2] / r])
            kk = 0.08 * min(r - 1.0, 1.0)
            steer = [-kk * g[2], kk * g[1]]
        w = [spin, turn[0] + steer[0], turn[1] + steer[1]]
        angle = math.sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2])
        s, c = math.sin(0.5 * angle), math.cos(0.5 * angle)
        step = [c, w[0] / angle * s, w[1] / angle * s, w[2] / angle * s]
        dp = _qrot(q, [speed, 0.0, 0.0])
        p = [p[0] + dp[0], p[1] + dp[1], p[2] + dp[2]]
        q = _qmul(q, step)
        nq = math.sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3])
        q = [x / nq for x in q]
    qw, x, y, z = qs.T
    out = np.zeros((n, 4, 4))
    out[:, 0, 0] = 1 - 2 * (y * y + z * z)
    out[:, 0, 1] = 2 * (x * y - qw * z)
    out[:, 0, 2] = 2 * (x * z + qw * y)
    out[:, 1, 0] = 2 * (x * y + qw * z)
    out[:, 1, 1] = 1 - 2 * (x * x + z * z)
    out[:, 1, 2] = 2 * (y * z - qw * x)
    out[:, 2, 0] = 2 * (x * z - qw * y)
    out[:, 2, 1] = 2 * (y * z + qw * x)
    out[:, 2, 2] = 1 - 2 * (x * x + y * y)
    out[:, :3, 3] = ps
    out[:, 3, 3] = 1.0
    return out


def parameters(lo: float, hi: float, count: int) -> F64:
    """``count`` sorted parameters spread evenly over ``[lo, hi]`` (as benches/lib.rs)."""
    return lo + (hi - lo) * np.arange(count, dtype=np.float64) / max(count - 1, 1)


def _segment_of(knots: F64, ts: F64) -> F64:
    """For each parameter, the index ``i`` of the interval ``[knots[i], knots[i+1]]``."""
    return np.clip(np.searchsorted(knots, ts, side="right") - 1, 0, len(knots) - 2)


# --------------------------------------------------------------------------------------------
# The peers: each builds a motion through (poses, t) and evaluates it to (M, 4, 4).
# --------------------------------------------------------------------------------------------


@dataclass
class Peer:
    """One way of building and evaluating a motion through given poses."""

    key: str
    label: str
    module: str  # what must be importable
    note: str  # what its motion is
    build: Callable[[F64, F64], Any]
    evaluate: Callable[[Any, F64], F64]
    #: Evaluate on at most this many parameters (for very slow peers); None: all.
    max_params: int | None = None
    #: Construct at these numbers of poses at most (for slow constructions); None: all.
    max_poses: int | None = None
    #: Whether its construction is timed (not for a second way of evaluating one motion).
    construct: bool = True
    #: False for a reference row that builds no motion (nothing to check).
    motion: bool = True
    #: Whether its evaluation is timed (not for a second way of building one motion).
    evaluated: bool = True

    def available(self) -> bool:
        try:
            __import__(self.module)
        except ImportError:
            return False
        return True


# --- this wheel ------------------------------------------------------------------------------


def build_ours(poses: F64, t: F64) -> Any:
    import study_kinematics as sk

    return sk.MotionSpline(poses, t)


def build_ours_unchecked(poses: F64, t: F64) -> Any:
    """Without the default quality check (``max_speed_ratio=None``): what the check costs."""
    import study_kinematics as sk

    return sk.MotionSpline(poses, t, max_speed_ratio=None)


def evaluate_ours(m: Any, ts: F64) -> F64:
    out: F64 = m.matrices(ts)
    return out


def build_ours_out(poses: F64, t: F64) -> Any:
    return build_ours(poses, t), {}


def evaluate_ours_out(model: Any, ts: F64) -> F64:
    """Into one buffer reused over the calls (``out=``), as the Rust batch is timed."""
    m, buffers = model
    buf = buffers.get(ts.shape)
    if buf is None:
        buf = buffers[ts.shape] = np.zeros(ts.shape + (4, 4))
    out: F64 = m.matrices(ts, out=buf)
    return out


# --- the cost of a fresh result alone ----------------------------------------------------------


def build_fresh(poses: F64, t: F64) -> Any:
    return None


def evaluate_fresh(model: Any, ts: F64) -> F64:
    """No motion: a new ``(M, 4, 4)`` array, zeroed and written once, what any API that
    returns a new result pays to the OS for its memory."""
    out = np.zeros(ts.shape + (4, 4))
    out.fill(1.0)
    return out


# --- scipy ------------------------------------------------------------------------------------


def build_scipy(poses: F64, t: F64) -> Any:
    from scipy.interpolate import CubicSpline
    from scipy.spatial.transform import Rotation, RotationSpline

    return RotationSpline(t, Rotation.from_matrix(poses[:, :3, :3])), CubicSpline(
        t, poses[:, :3, 3]
    )


def evaluate_scipy(m: Any, ts: F64) -> F64:
    rot, pos = m
    out = np.empty((len(ts), 4, 4))
    out[:, :3, :3] = rot(ts).as_matrix()
    out[:, :3, 3] = pos(ts)
    out[:, 3, :3] = 0.0
    out[:, 3, 3] = 1.0
    return out


# --- pytransform3d ----------------------------------------------------------------------------


def build_pytransform3d(poses: F64, t: F64) -> Any:
    from pytransform3d.trajectories import dual_quaternions_from_transforms

    dq = dual_quaternions_from_transforms(poses)
    # ScLERP takes the short way only if consecutive dual quaternions lie in one hemisphere.
    flip = np.einsum("ij,ij->i", dq[1:, :4], dq[:-1, :4]) < 0
    sign = np.concatenate(([1.0], np.cumprod(np.where(flip, -1.0, 1.0))))
    return np.asarray(t, dtype=np.float64), dq * sign[:, None]


def evaluate_pytransform3d(m: Any, ts: F64) -> F64:
    from pytransform3d.trajectories import (
        dual_quaternions_sclerp,
        transforms_from_dual_quaternions,
    )

    knots, dq = m
    i = _segment_of(knots, ts)
    s = (ts - knots[i]) / (knots[i + 1] - knots[i])
    out: F64 = transforms_from_dual_quaternions(dual_quaternions_sclerp(dq[i], dq[i + 1], s))
    return out


# --- rational_linkages ------------------------------------------------------------------------


@dataclass
class ConicChain:
    """rational_linkages' conics through the triples ``(P_2k, P_2k+1, P_2k+2)``.

    ``coeffs[k]`` (shape ``(8, 3)``, highest power first, rational_linkages' order) is the
    conic of segment ``k`` in the local parameter ``u`` in ``[0, 1]`` over
    ``[t_2k, t_2k+2]``; ``curves`` holds its ``RationalCurve`` objects, made when first used.
    """

    starts: F64
    inv_spans: F64
    coeffs: F64
    curves: dict[int, Any]


def build_rational_linkages(poses: F64, t: F64) -> ConicChain:
    from rational_linkages import DualQuaternion, MotionInterpolation, TransfMatrix

    n = len(poses)
    if n % 2 != 1:
        raise ValueError("the chain of conics needs an odd number of poses")
    dqs = [DualQuaternion(TransfMatrix.from_standard(m).matrix2dq()) for m in poses]
    t = np.asarray(t, dtype=np.float64)
    segs = (n - 1) // 2
    coeffs = np.empty((segs, 8, 3))
    for k in range(segs):
        # c(x) = c2 x^2 + c1 x + c0 with c(inf) ~ P_2k, c(1) ~ P_2k+1, c(0) ~ P_2k+2.
        c = MotionInterpolation.interpolate_quadratic_numerically(dqs[2 * k : 2 * k + 3])
        c2, c1, c0 = c[:, 0], c[:, 1], c[:, 2]
        # x = lam (1 - u) / u puts P_2k at u = 0, P_2k+1 at u = h, P_2k+2 at u = 1;
        # u^2 c(x) = lam^2 c2 (1-u)^2 + lam c1 (1-u) u + c0 u^2, a quadratic in u.
        h = (t[2 * k + 1] - t[2 * k]) / (t[2 * k + 2] - t[2 * k])
        lam = h / (1.0 - h)
        a, b = lam * lam * c2, lam * c1
        coeffs[k, :, 0] = a - b + c0  # u^2
        coeffs[k, :, 1] = b - 2.0 * a  # u
        coeffs[k, :, 2] = a  # 1
    starts = t[0:-1:2]
    return ConicChain(starts, 1.0 / (t[2::2] - starts), coeffs, {})


def _chain_local(chain: ConicChain, ts: F64) -> tuple[F64, F64]:
    knots = np.append(chain.starts, chain.starts[-1] + 1.0 / chain.inv_spans[-1])
    k = _segment_of(knots, ts)
    return k, (ts - chain.starts[k]) * chain.inv_spans[k]


def evaluate_rational_linkages(chain: ConicChain, ts: F64) -> F64:
    """rational_linkages' own evaluation: ``RationalCurve.evaluate_as_matrix`` per parameter."""
    from rational_linkages import RationalCurve

    ks, us = _chain_local(chain, ts)
    out = np.empty((len(ts), 4, 4))
    for j, (k, u) in enumerate(zip(ks.tolist(), us.tolist())):
        curve = chain.curves.get(k)
        if curve is None:
            curve = chain.curves[k] = RationalCurve.from_coeffs(chain.coeffs[k])
        m = curve.evaluate_as_matrix(u)  # [[1, 0], [p, R]]: the homogeneous coordinate first
        out[j, :3, :3] = m[1:, 1:]
        out[j, :3, 3] = m[1:, 0]
        out[j, 3] = (0.0, 0.0, 0.0, 1.0)
    return out


def evaluate_rational_linkages_numpy(chain: ConicChain, ts: F64) -> F64:
    """The same conics, their coefficients evaluated by a numpy Horner loop written here, then
    rational_linkages' ``DualQuaternion.dq2matrix`` formulas, vectorised."""
    ks, us = _chain_local(chain, ts)
    c = chain.coeffs[ks]  # (M, 8, 3)
    u = us[:, None]
    a = (c[:, :, 0] * u + c[:, :, 1]) * u + c[:, :, 2]
    p0, p1, p2, p3, d0, d1, d2, d3 = a.T
    w = 1.0 / (p0 * p0 + p1 * p1 + p2 * p2 + p3 * p3)
    w2 = 2.0 * w
    out = np.empty((len(ts), 4, 4))
    out[:, 0, 0] = (p0 * p0 + p1 * p1 - p2 * p2 - p3 * p3) * w
    out[:, 1, 1] = (p0 * p0 - p1 * p1 + p2 * p2 - p3 * p3) * w
    out[:, 2, 2] = (p0 * p0 - p1 * p1 - p2 * p2 + p3 * p3) * w
    out[:, 0, 1] = (p1 * p2 - p0 * p3) * w2
    out[:, 0, 2] = (p1 * p3 + p0 * p2) * w2
    out[:, 1, 0] = (p1 * p2 + p0 * p3) * w2
    out[:, 1, 2] = (p2 * p3 - p0 * p1) * w2
    out[:, 2, 0] = (p1 * p3 - p0 * p2) * w2
    out[:, 2, 1] = (p2 * p3 + p0 * p1) * w2
    out[:, 0, 3] = (-p0 * d1 + p1 * d0 - p2 * d3 + p3 * d2) * w2
    out[:, 1, 3] = (-p0 * d2 + p1 * d3 + p2 * d0 - p3 * d1) * w2
    out[:, 2, 3] = (-p0 * d3 - p1 * d2 + p2 * d1 + p3 * d0) * w2
    out[:, 3, :3] = 0.0
    out[:, 3, 3] = 1.0
    return out


def peers() -> list[Peer]:
    """Every peer, ours first."""
    conic_note = (
        "C0 chain of rational_linkages' conics through consecutive triples of poses "
        "(its `interpolate` builds one curve through 2-4 poses only): rational (quadratic in "
        "Study coordinates), velocity jumps every second pose; frame invariant"
    )
    return [
        Peer(
            "ours",
            "study_kinematics `MotionSpline.matrices`",
            "study_kinematics",
            "C2, rational (the default cubic in Study coordinates projected by eq. (7), "
            "degree-6 point paths), frame invariant (F γ G)",
            build_ours,
            evaluate_ours,
        ),
        Peer(
            "ours_out",
            "study_kinematics `MotionSpline.matrices(ts, out=buf)`, one buffer reused",
            "study_kinematics",
            "the same motion, written into the caller's array: no fresh 128 MB result per call",
            build_ours_out,
            evaluate_ours_out,
            construct=False,
        ),
        Peer(
            "ours_unchecked",
            "study_kinematics `MotionSpline(poses, t, max_speed_ratio=None)`",
            "study_kinematics",
            "the same motion, built without the quality check",
            build_ours_unchecked,
            evaluate_ours,
            evaluated=False,
        ),
        Peer(
            "fresh",
            "reference: a new `(M, 4, 4)` array, `np.zeros` + `fill` (no motion)",
            "numpy",
            "not a motion: the memory cost of returning a new result (fresh pages from the OS)",
            build_fresh,
            evaluate_fresh,
            construct=False,
            motion=False,
        ),
        Peer(
            "scipy",
            "scipy `RotationSpline` + `CubicSpline`",
            "scipy",
            "C2 rotations and C2 translations, splined separately: not rational, not "
            "invariant under a change of the moving frame (a tool offset changes the motion)",
            build_scipy,
            evaluate_scipy,
        ),
        Peer(
            "pytransform3d",
            "pytransform3d `dual_quaternions_sclerp` (piecewise)",
            "pytransform3d",
            "C0 (the velocity jumps at every pose), piecewise screw motions: not rational "
            "(trigonometric), frame invariant",
            build_pytransform3d,
            evaluate_pytransform3d,
        ),
        Peer(
            "rl_numpy",
            "rational_linkages conics, numpy Horner on its coefficients",
            "rational_linkages",
            conic_note + "; evaluated by a numpy loop written for this benchmark",
            build_rational_linkages,
            evaluate_rational_linkages_numpy,
            max_poses=1_001,
        ),
        Peer(
            "rl",
            "rational_linkages conics, `RationalCurve.evaluate_as_matrix`",
            "rational_linkages",
            conic_note + "; its own evaluation (sympy, one parameter at a time)",
            build_rational_linkages,
            evaluate_rational_linkages,
            max_params=200,
            max_poses=1_001,
        ),
    ]


# --------------------------------------------------------------------------------------------
# Checks: each peer interpolates, and how frame invariant it is.
# --------------------------------------------------------------------------------------------


def _random_pose(rng: np.random.Generator, offset: float) -> F64:
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    w, x, y, z = q
    m = np.eye(4)
    m[:3, :3] = [
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ]
    m[:3, 3] = rng.normal(size=3) * offset
    return m


def check(peer: Peer, n: int = 101, samples: int = 1001) -> dict[str, float]:
    """Interpolation error at the knots, and the largest deviation of the motion through
    ``F P_i G`` from ``F γ(t) G`` (a new base frame, a 0.3 m tool), over ``samples`` parameters
    (at most ``peer.max_params``)."""
    poses = pose_walk(n)
    t = np.arange(n, dtype=np.float64)
    m = peer.build(poses, t)
    knots = t if peer.max_params is None else t[:: max(1, n // peer.max_params)]
    at_knots = peer.evaluate(m, knots)
    idx = knots.astype(int)
    err = float(np.abs(at_knots - poses[idx]).max())
    rng = np.random.default_rng(5)
    f, g = _random_pose(rng, 1.0), _random_pose(rng, 0.3)
    count = samples if peer.max_params is None else min(samples, peer.max_params)
    ts = parameters(0.0, n - 1.0, count)
    moved = peer.evaluate(peer.build(f @ poses @ g, t), ts)
    dev = float(np.abs(moved - f @ peer.evaluate(m, ts) @ g).max())
    return {"knot_error": err, "frame_deviation": dev}


# --------------------------------------------------------------------------------------------
# Timing
# --------------------------------------------------------------------------------------------


def timed(f: Callable[[], Any]) -> float:
    """Seconds taken by one call of ``f``."""
    start = time.perf_counter()
    f()
    return time.perf_counter() - start


def _timed_evaluation(peer: Peer, model: Any, ts: F64) -> float:
    """Seconds of one evaluation; the result is freed after the clock stops."""
    start = time.perf_counter()
    result = peer.evaluate(model, ts)
    elapsed = time.perf_counter() - start
    del result
    return elapsed


def measure_evaluation(
    use: Sequence[Peer],
    poses: F64,
    t: F64,
    ts: F64,
    rounds: int,
    between: Callable[[int], None] | None = None,
    min_time: float = 0.2,
) -> dict[str, dict[str, Any]]:
    """Seconds per pose of each peer's evaluation of ``ts`` (or of its first
    ``peer.max_params`` parameters spread over the range), median over interleaved rounds.

    In each round every peer is timed once, a fast one several times (until ``min_time``),
    in an order rotated from round to round; ``between(r)`` runs after round ``r``.
    """
    use = [p for p in use if p.evaluated]
    models = {p.key: p.build(poses, t) for p in use}
    params: dict[str, F64] = {}
    reps: dict[str, int] = {}
    for p in use:
        x = ts
        if p.max_params is not None and p.max_params < len(ts):
            x = ts[:: len(ts) // p.max_params][: p.max_params]  # spread over the range
        params[p.key] = x
        # Warm-up (the first call of a fresh 128 MB result can take 10x longer).
        first = min(_timed_evaluation(p, models[p.key], x) for _ in range(2))
        reps[p.key] = max(1, min(9, int(min_time / max(first, 1e-9))))
    samples: dict[str, list[float]] = {p.key: [] for p in use}
    for r in range(rounds):
        order = list(use[r % len(use) :]) + list(use[: r % len(use)])
        for p in order:
            x = params[p.key]
            for _ in range(reps[p.key]):
                samples[p.key].append(_timed_evaluation(p, models[p.key], x) / len(x))
        if between is not None:
            between(r)
    return {
        p.key: {
            "s_per_pose": statistics.median(samples[p.key]),
            "params": len(params[p.key]),
            "samples": len(samples[p.key]),
        }
        for p in use
    }


def measure_construction(
    use: Sequence[Peer],
    sizes: Sequence[int],
    rounds: int,
    between: Callable[[int], None] | None = None,
) -> dict[tuple[str, int], float]:
    """Seconds per pose of each peer's construction at each size (median of interleaved
    rounds; sizes above a peer's ``max_poses`` are skipped); ``between(r)`` runs after round
    ``r``."""
    data = {n: (pose_walk(n), np.arange(n, dtype=np.float64)) for n in sizes}
    jobs = [
        (p, n)
        for n in sizes
        for p in use
        if p.construct and (p.max_poses is None or n <= p.max_poses)
    ]
    # One build per (build function, size): the two rational_linkages rows share theirs.
    seen: dict[tuple[Callable[..., Any], int], tuple[str, int]] = {}
    unique = []
    for p, n in jobs:
        if (p.build, n) not in seen:
            seen[(p.build, n)] = (p.key, n)
            unique.append((p, n))
    for p, n in unique:
        p.build(*data[n])  # warm-up
    samples: dict[tuple[str, int], list[float]] = {(p.key, n): [] for p, n in unique}
    for r in range(rounds):
        order = unique[r % len(unique) :] + unique[: r % len(unique)]
        for p, n in order:
            poses, t = data[n]
            samples[(p.key, n)].append(timed(lambda: p.build(poses, t)) / n)
        if between is not None:
            between(r)
    out = {k: statistics.median(v) for k, v in samples.items()}
    for p, n in jobs:
        out[(p.key, n)] = out[seen[(p.build, n)]]
    return out


# --------------------------------------------------------------------------------------------
# The Rust batch, from the same run
# --------------------------------------------------------------------------------------------

RUST_ROW = re.compile(r"^\|\s*(?P<name>[^|]+?)\s*\|\s*(?P<ns>[0-9.]+)\s*\|", re.M)


def parse_rust_summary(text: str) -> dict[str, float]:
    """ns/pose per row of the evaluation summary's table (``| name | ns/pose | ...``)."""
    return {m["name"]: float(m["ns"]) for m in RUST_ROW.finditer(text)}


RUST_CMD = ["cargo", "bench", "-p", "study-benches", "--bench"]
RUST_BATCH = "study-core matrices_into f64, sorted"
RUST_FLOOR = "floor: Horner R^8 + eq. (7), f64"
RUST_THREADS = "study-core matrices_into_threads f64, sorted (all cores)"


def build_rust() -> None:
    for bench in ("evaluation", "construction"):
        subprocess.run([*RUST_CMD, bench, "--no-run"], cwd=REPO, check=True, capture_output=True)


def run_rust(bench: str, want: str) -> dict[str, float]:
    """The rows of the summary of the Rust benchmark ``bench`` (criterion skipped)."""
    env = dict(os.environ, STUDY_BENCH_SUMMARY_ONLY="1")
    out = subprocess.run(
        [*RUST_CMD, bench], cwd=REPO, env=env, check=True, capture_output=True, text=True
    )
    rows = parse_rust_summary(out.stdout)
    if want not in rows:
        raise RuntimeError(f"no row {want!r} in the Rust summary:\n" + out.stdout)
    return rows


# --------------------------------------------------------------------------------------------
# Report
# --------------------------------------------------------------------------------------------


def _machine() -> str:
    cpu = platform.processor() or "?"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    load = ""
    if hasattr(os, "getloadavg"):
        load = ", load average %.1f" % os.getloadavg()[0]
    return f"{cpu}, {os.cpu_count()} logical CPUs{load}, Python {platform.python_version()}"


def _versions(use: Sequence[Peer]) -> str:
    from importlib.metadata import PackageNotFoundError, version

    names = ["study-kinematics", "numpy", "scipy", "pytransform3d", "rational_linkages"]
    parts = []
    for name in names:
        try:
            parts.append(f"{name} {version(name)}")
        except PackageNotFoundError:
            pass
    return ", ".join(parts)


def _commit() -> str:
    try:
        head = subprocess.run(
            ["git", "rev-parse", "--short", "HEAD"], cwd=REPO, capture_output=True, text=True
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "status", "--porcelain", "--untracked-files=no"],
            cwd=REPO,
            capture_output=True,
            text=True,
        ).stdout.strip()
    except OSError:
        return "?"
    return head + (" (with uncommitted changes)" if dirty else "")


def _goal(ok: bool) -> str:
    return "met" if ok else "**NOT met**"


def report(
    use: Sequence[Peer],
    missing: Sequence[Peer],
    evaluation: dict[str, dict[str, Any]],
    construction: dict[tuple[str, int], float],
    sizes: Sequence[int],
    checks: dict[str, dict[str, float]],
    rust: list[dict[str, float]],
    args: argparse.Namespace,
    seconds: float,
    rust_construction: dict[str, float] | None = None,
    commit: str | None = None,
) -> str:
    """The markdown of the comparison."""
    lines: list[str] = []
    add = lines.append
    ours = evaluation["ours"]["s_per_pose"]
    add(
        f"Motion through {args.poses:,} poses of the walk of `benches/lib.rs` (parameters "
        f"`0 … {args.poses - 1}`), evaluated to `(M, 4, 4)` float64 matrices at {args.params:,} "
        f"sorted parameters spread over the range (fewer where the table says so); every "
        f"number the median of {args.rounds} interleaved rounds, in one run of "
        f"{seconds:.0f} s."
    )
    add("")
    add(f"Machine: {_machine()}; {_versions(use)}; commit {commit or _commit()}.")
    add("")
    add("### Evaluation")
    add("")
    add("| peer | parameters | ns/pose | M poses/s | ours faster by | its motion |")
    add("| --- | ---: | ---: | ---: | ---: | --- |")
    for p in use:
        if p.key not in evaluation:
            continue
        e = evaluation[p.key]
        s = e["s_per_pose"]
        add(
            f"| {p.label} | {e['params']:,} | {s * 1e9:,.1f} | {1e-6 / s:,.3g} | "
            f"{s / ours:,.3g}x | {p.note} |"
        )
    add("")
    add(
        "\"ours faster by\" is the row's time over that of `matrices(ts)`. The wheel writes the "
        "result straight into the numpy array it returns (no copy, the GIL released, batches "
        "of 65,536 parameters and more split over all cores); a new "
        "array of 1M poses is 128 MB of fresh pages that the OS must hand out zeroed, which "
        "the reference row times alone, without a motion. `matrices(ts, out=buf)` writes "
        "into one buffer reused over the calls, which is how the Rust batch below is timed."
    )
    add("")
    rust_ns = None
    if rust:
        rust_ns = statistics.median(r[RUST_BATCH] for r in rust)
        floor_ns = statistics.median(r.get(RUST_FLOOR, math.nan) for r in rust)
        add(
            f"Rust batch in the same run (`STUDY_BENCH_SUMMARY_ONLY=1 cargo bench -p "
            f"study-benches --bench evaluation`, {len(rust)} run(s) between the Python rounds, "
            f"median): `matrices_into` f64 sorted {rust_ns:.1f} ns/pose into a preallocated, "
            f"touched buffer (floor loop {floor_ns:.1f} ns/pose); each run's value: "
            + ", ".join(f"{r[RUST_BATCH]:.1f}" for r in rust)
            + "."
        )
        threads_ns = statistics.median(r.get(RUST_THREADS, math.nan) for r in rust)
        add("")
        add(
            f"The same batch split over all cores (`matrices_into_threads`, what the wheel "
            f"calls): {threads_ns:.1f} ns/pose; Python `matrices(ts, out=buf)` / this: "
            + (
                f"{evaluation['ours_out']['s_per_pose'] * 1e9 / threads_ns:.2f}."
                if "ours_out" in evaluation
                else "–."
            )
        )
        add("")
    add("### Construction (per pose)")
    add("")
    header = "| peer | " + " | ".join(f"{n:,} poses (µs/pose)" for n in sizes) + " | / ours |"
    add(header)
    add("| --- | " + " | ".join("---:" for _ in sizes) + " | --- |")
    done = set()
    for p in use:
        if p.build in done or not p.construct:
            continue
        done.add(p.build)
        cells, ratios = [], []
        for n in sizes:
            v = construction.get((p.key, n))
            cells.append("–" if v is None else f"{v * 1e6:,.2f}")
            o = construction.get(("ours", n))
            if v is not None and o:
                ratios.append(f"{v / o:,.3g}x at {n:,}")
        label = p.label.split(",")[0] if p.key.startswith("rl") else p.label
        if p.key == "ours":
            label = "study_kinematics `MotionSpline(poses, t)`"
        elif p.key == "ours_unchecked":
            label = "study_kinematics, without the quality check (`max_speed_ratio=None`)"
        elif p.key == "pytransform3d":
            label = "pytransform3d `dual_quaternions_from_transforms` (+ hemisphere fix)"
        elif p.key == "scipy":
            label = "scipy `RotationSpline` + `CubicSpline`"
        elif p.key.startswith("rl"):
            label = (
                "rational_linkages: `TransfMatrix.matrix2dq` per pose, "
                "`interpolate_quadratic_numerically` per triple"
            )
        add(f"| {label} | " + " | ".join(cells) + " | " + ", ".join(ratios) + " |")
    if rust_construction:
        cells = [
            f"{rust_construction[str(n)]:,.2f}" if str(n) in rust_construction else "–"
            for n in sizes
        ]
        add(
            "| Rust, same run: study-core `MotionSpline::new` f64 from `Displacement`s "
            "(`--bench construction` summary, best of 5) | " + " | ".join(cells) + " | |"
        )
    add("")
    add(
        "Construction with the default options, which include the quality check "
        "(`max_speed_ratio`). The Python construction and the Rust core's "
        "`MotionSpline::new` cost about the same per pose: the binding's own work (reading "
        "the matrices, one conversion to a Study point per pose) is a small part of it."
    )
    add("")
    add("### Checks (motion through 101 poses)")
    add("")
    add("| peer | error at the poses | deviation from F γ G (base frame F, 0.3 m tool G) |")
    add("| --- | ---: | ---: |")
    for p in use:
        if p.key not in checks:
            continue
        c = checks[p.key]
        add(f"| {p.label} | {c['knot_error']:.1e} | {c['frame_deviation']:.1e} |")
    add("")
    add("### Targets (issue 11: the default cubic construction; issue 5 before it)")
    add("")
    if rust_ns is not None:
        r = ours * 1e9 / rust_ns
        add(
            f"- Python `matrices(ts)` on {args.params:,} parameters (a new array per call) / "
            f"Rust batch: {r:.2f} (goal ≤ 2: {_goal(r <= 2.0)})."
        )
        if "ours_out" in evaluation:
            r = evaluation["ours_out"]["s_per_pose"] * 1e9 / rust_ns
            add(
                f"- Python `matrices(ts, out=buf)` (one buffer, as the Rust batch is timed) / "
                f"Rust batch: {r:.2f} (goal ≤ 2: {_goal(r <= 2.0)})."
            )
    for key, goal in (("scipy", 30.0), ("pytransform3d", 100.0)):
        if key in evaluation:
            r = evaluation[key]["s_per_pose"] / ours
            line = f"- faster than {key}: {r:.2f}x (goal ≥ {goal:g}: {_goal(r >= goal)})"
            if "ours_out" in evaluation:
                r = evaluation[key]["s_per_pose"] / evaluation["ours_out"]["s_per_pose"]
                line += f"; with `out=`: {r:.2f}x ({_goal(r >= goal)})"
            add(line + ".")
    for n in sizes:
        if ("scipy", n) in construction and ("ours", n) in construction:
            r = construction[("scipy", n)] / construction[("ours", n)]
            add(
                f"- construction at {n:,} poses, scipy per pose / ours per pose: {r:.2f} "
                f"(goal ≥ 20 at 1,001 poses: {_goal(r >= 20.0) if n == 1001 else 'no goal'})."
            )
    if missing:
        add("")
        add("Not installed, left out: " + ", ".join(p.label for p in missing) + ".")
    return "\n".join(lines)


def write_section(markdown: str, path: Path = BENCHMARKS) -> None:
    """Replace the body of the "## Python comparison" section of BENCHMARKS.md."""
    text = path.read_text()
    head = "## Python comparison\n"
    start = text.index(head) + len(head)
    nxt = text.find("\n## ", start)
    end = len(text) if nxt < 0 else nxt + 1
    body = (
        "\nProduced by `benches/compare_python.py`, which also writes this section:\n\n"
        "```sh\n"
        ".venv/bin/pip install '.[bench]'    # the wheel and the peers (scipy, pytransform3d, "
        "rational_linkages)\n"
        ".venv/bin/python benches/compare_python.py --write   # about 2 minutes; --no-rust "
        "skips the Rust runs\n"
        "```\n\n" + markdown.strip() + "\n"
    )
    if nxt >= 0:
        body += "\n"
    path.write_text(text[:start] + body + text[end:])


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--poses", type=int, default=1_001, help="poses of the evaluated motion (odd)")
    ap.add_argument("--params", type=int, default=1_000_000, help="parameters of the batch")
    ap.add_argument("--rounds", type=int, default=7, help="interleaved rounds")
    ap.add_argument(
        "--sizes", type=int, nargs="+", default=[1_001, 100_001], help="poses for the construction"
    )
    ap.add_argument("--rust-runs", type=int, default=3, help="Rust summaries between the rounds")
    ap.add_argument("--no-rust", action="store_true", help="do not run the Rust summary")
    ap.add_argument("--write", action="store_true", help="write the tables into BENCHMARKS.md")
    args = ap.parse_args(argv)

    started = time.perf_counter()
    commit = _commit()  # of the tree the wheel and the Rust benchmark were built from
    every = peers()
    use = [p for p in every if p.available()]
    missing = [p for p in every if not p.available()]
    if not use or use[0].key != "ours":
        print("study_kinematics is not installed", file=sys.stderr)
        return 1

    def say(msg: str) -> None:
        print(msg, file=sys.stderr, flush=True)

    say("checks ...")
    checks = {p.key: check(p) for p in use if p.motion}
    rust: list[dict[str, float]] = []
    runs_after: set[int] = set()
    if not args.no_rust and args.rust_runs > 0:
        say("building the Rust benchmark ...")
        build_rust()
        k = min(args.rust_runs, args.rounds)
        runs_after = {round((j + 0.5) * args.rounds / k - 0.5) for j in range(k)}

    def between(r: int) -> None:
        say(f"evaluation round {r + 1}/{args.rounds} done")
        if r in runs_after:
            say("  Rust evaluation summary ...")
            rust.append(run_rust("evaluation", RUST_BATCH))

    rust_construction: dict[str, float] = {}

    def between_construction(r: int) -> None:
        say(f"construction round {r + 1}/{args.rounds} done")
        if runs_after and r == args.rounds // 2:
            say("  Rust construction summary ...")
            rust_construction.update(run_rust("construction", str(args.sizes[0])))

    poses = pose_walk(args.poses)
    t = np.arange(args.poses, dtype=np.float64)
    ts = parameters(0.0, args.poses - 1.0, args.params)
    evaluation = measure_evaluation(use, poses, t, ts, args.rounds, between)
    say("construction ...")
    construction = measure_construction(use, args.sizes, args.rounds, between_construction)
    md = report(
        use,
        missing,
        evaluation,
        construction,
        args.sizes,
        checks,
        rust,
        args,
        time.perf_counter() - started,
        rust_construction,
        commit,
    )
    print(md)
    if args.write:
        write_section(md)
        say(f"written to {BENCHMARKS}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
