"""What the corpus test and report measure on a motion (shared by python/tests/test_corpus.py
and benches/corpus_report.py).

A *motion* here is anything with ``matrices(ts) -> (M, 4, 4)`` and ``twists(ts) -> (M, 6)``
(spatial twists ``(ω, v)``, ``Ṫ T⁻¹ = [[ω^, v], [0, 0]]``): the library's ``MotionSpline``, the
numpy reference (cubic_reference.CubicReference) and scipy's ``RotationSpline`` +
``CubicSpline`` (``ScipyMotion`` below) all fit.

Conventions of the measures:

- *size* of the data: the larger of its bounding box's longest side and its largest
  coordinate (the scale of round-off in the translations); 1 for data that do not move.
- *pose error* between matrices: ``max(|ΔR|, |Δt| / size)`` over the entries.
- *chord rates* of an interval: rotation angle / Δt and translation / Δt; the largest over the
  intervals is the reference of the speed ratios.
- *speeds*: angular ``|ω|`` and linear ``|ṗ|`` (the speed of the moving frame's origin),
  sampled densely between the poses.
- *acceleration jump* at a knot: the difference of the one-sided derivatives of the spatial
  twist (fourth-order one-sided differences, five points), relative to the largest
  derivative of the twist sampled over the motion, the angular and the linear part each on
  its own scale; the largest over the interior knots. Per knot the smallest value over steps
  of 1e-3, 1e-2 and 4e-2 of the shorter neighbouring interval: round-off (that of the twists,
  times ~10 over the step) grows as the step shrinks, truncation as it grows, a true jump
  shows at every step. A C² motion measures ~1e-9 or less, a C¹ one jumps by a visible
  fraction (Algorithm 1: 1e-4 to 1).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray

F64 = NDArray[np.float64]


class Motion(Protocol):
    def matrices(self, t: Any) -> F64: ...
    def twists(self, t: Any) -> F64: ...


def size(poses: F64) -> float:
    """The data's size (see the module's docstring)."""
    p = poses[:, :3, 3]
    s = max(float(np.ptp(p, axis=0).max()), float(np.abs(p).max()))
    return s if s > 0 else 1.0


def pose_error(a: F64, b: F64, scale: float) -> float:
    """``max(|ΔR|, |Δt| / scale)`` over matrices ``(..., 4, 4)``."""
    d = np.abs(np.asarray(a) - np.asarray(b))
    return float(max(d[..., :3, :3].max(), d[..., :3, 3].max() / scale, d[..., 3, :].max()))


def rotation_angles(Ra: F64, Rb: F64) -> F64:
    """The angles (rad, in [0, π]) of the relative rotations ``Raᵀ Rb``."""
    rel = np.swapaxes(Ra, -1, -2) @ Rb
    s = 0.5 * np.linalg.norm(
        np.stack([rel[..., 2, 1] - rel[..., 1, 2], rel[..., 0, 2] - rel[..., 2, 0], rel[..., 1, 0] - rel[..., 0, 1]], -1),
        axis=-1,
    )
    c = 0.5 * (np.trace(rel, axis1=-2, axis2=-1) - 1.0)
    out: F64 = np.arctan2(s, c)
    return out


def chord_rates(poses: F64, t: F64) -> tuple[float, float]:
    """The largest angular and linear chord rates (rad/s, m/s) over the intervals."""
    dt = np.diff(t)
    ang = rotation_angles(poses[:-1, :3, :3], poses[1:, :3, :3]) / dt
    lin = np.linalg.norm(np.diff(poses[:, :3, 3], axis=0), axis=1) / dt
    return float(ang.max()), float(lin.max())


def dense(t: F64, per_interval: int = 64) -> F64:
    """``per_interval`` evenly spread parameters in each interval (its start included) and
    the last parameter."""
    u = np.arange(per_interval) / per_interval
    return np.concatenate([(t[:-1, None] + np.diff(t)[:, None] * u).ravel(), t[-1:]])


def speeds(motion: Motion, ts: F64) -> tuple[F64, F64]:
    """Angular ``|ω|`` and linear ``|ṗ|`` speeds at ``ts`` (``ṗ = v + ω × p``)."""
    xi = motion.twists(ts)
    p = motion.matrices(ts)[:, :3, 3]
    w = xi[:, :3]
    return np.linalg.norm(w, axis=1), np.linalg.norm(xi[:, 3:] + np.cross(w, p), axis=1)


def speed_ratios(motion: Motion, poses: F64, t: F64, per_interval: int = 64) -> tuple[float, float]:
    """Peak angular and linear speed over the largest chord rates (nan where the data do
    not turn, or do not move, at all)."""
    cw, cv = chord_rates(poses, t)
    w, v = speeds(motion, dense(t, per_interval))
    return (float(w.max() / cw) if cw > 0 else float("nan"), float(v.max() / cv) if cv > 0 else float("nan"))


#: Fourth-order one-sided first-derivative weights at ``t, t ± h, ..., t ± 4h`` (times 1/h).
_ONE_SIDED = np.array([25.0, -48.0, 36.0, -16.0, 3.0]) / 12.0


def one_sided_derivative(twists: Callable[[F64], F64], t: F64, h: F64, side: int) -> F64:
    """The derivatives ``(M, 6)`` of ``twists`` at the parameters ``t`` (M,) from one side, by
    fourth-order one-sided differences with steps ``h`` (M,): from the left (``side = -1``,
    samples ``t - 4h … t``) or from the right (``side = +1``, samples ``t … t + 4h``)."""
    k = np.arange(5.0)
    samples = twists((t[:, None] + side * h[:, None] * k).ravel()).reshape(len(t), 5, 6)
    out: F64 = side * np.einsum("k,mkj->mj", -_ONE_SIDED, samples) / h[:, None]
    return out


def acceleration_scale(motion: Motion, t: F64, per_interval: int = 64) -> tuple[float, float]:
    """The largest angular and linear parts of the twist's derivative along the motion, by
    central differences on the dense samples (a few per cent, all a scale needs)."""
    ts = dense(t, per_interval)
    acc = np.gradient(motion.twists(ts), ts, axis=0)
    return float(np.linalg.norm(acc[:, :3], axis=1).max()), float(np.linalg.norm(acc[:, 3:], axis=1).max())


def relative_jumps(jump: F64, scale: tuple[float, float]) -> F64:
    """Per knot, the larger of the angular and linear parts of jumps ``(M, 6)``, each over its
    scale."""
    aw, av = scale
    rw = np.linalg.norm(jump[:, :3], axis=1) / aw if aw > 0 else np.zeros(len(jump))
    rv = np.linalg.norm(jump[:, 3:], axis=1) / av if av > 0 else np.zeros(len(jump))
    out: F64 = np.maximum(rw, rv)
    return out


#: The steps of the one-sided differences, in units of the shorter neighbouring interval.
JUMP_STEPS = (1e-3, 1e-2, 4e-2)


def jumps_at(motion: Motion, before: F64, after: F64, room: F64, scale: tuple[float, float]) -> F64:
    """Per knot, the relative jump between the derivative of the twist from the left at
    ``before`` and from the right at ``after`` (the same knot, or the two ends of a closed
    motion), ``room`` being the shorter neighbouring interval: the smallest over the steps
    ``JUMP_STEPS`` (a true jump shows at every step; round-off grows as the step shrinks and
    truncation as it grows, so the smallest is the best estimate)."""
    best = np.full(len(before), np.inf)
    for step in JUMP_STEPS:
        h = step * room
        left = one_sided_derivative(motion.twists, before, h, -1)
        right = one_sided_derivative(motion.twists, after, h, +1)
        best = np.minimum(best, relative_jumps(right - left, scale))
    return best


def acceleration_jump(motion: Motion, t: F64, per_interval: int = 64) -> float:
    """The largest relative jump of the twist's derivative at the interior knots (see the
    module's docstring); 0 for two poses."""
    if len(t) < 3:
        return 0.0
    room = np.minimum(np.diff(t)[:-1], np.diff(t)[1:])
    knots = t[1:-1]
    return float(jumps_at(motion, knots, knots, room, acceleration_scale(motion, t, per_interval)).max())


def random_frames(scale: float, seed: int) -> tuple[F64, F64]:
    """A random change of the fixed frame ``F`` (translation of about the data's size) and of
    the moving frame ``G`` (a tool offset of about half of it)."""
    rng = np.random.default_rng(seed)

    def rot() -> F64:
        q = rng.normal(size=4)
        w, x, y, z = q / np.linalg.norm(q)
        return np.array(
            [
                [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
            ]
        )

    F, G = np.eye(4), np.eye(4)
    F[:3, :3], F[:3, 3] = rot(), rng.uniform(-1.0, 1.0, 3) * scale
    G[:3, :3], G[:3, 3] = rot(), rng.uniform(-0.5, 0.5, 3) * scale
    return F, G


def frame_invariance_error(build: Callable[[F64, F64], Motion], poses: F64, t: F64, ts: F64, seed: int = 0) -> float:
    """Pose error between the motion through ``F T_i G`` and ``F γ(t) G`` at ``ts``."""
    F, G = random_frames(size(poses), seed)
    moved = F @ poses @ G
    a = build(moved, t).matrices(ts)
    b = F @ build(poses, t).matrices(ts) @ G
    return pose_error(a, b, size(moved))


class ScipyMotion:
    """scipy's ``RotationSpline`` of the rotations and ``CubicSpline`` of the positions (what
    users compare us with), with the motion interface above."""

    def __init__(self, poses: F64, t: F64) -> None:
        from scipy.interpolate import CubicSpline
        from scipy.spatial.transform import Rotation, RotationSpline

        self.rot = RotationSpline(t, Rotation.from_matrix(poses[:, :3, :3]))
        self.pos = CubicSpline(t, poses[:, :3, 3])

    def matrices(self, ts: Any) -> F64:
        ts = np.asarray(ts, dtype=np.float64)
        T = np.zeros(ts.shape + (4, 4))
        T[..., :3, :3] = self.rot(ts).as_matrix()
        T[..., :3, 3] = self.pos(ts)
        T[..., 3, 3] = 1.0
        return T

    def twists(self, ts: Any) -> F64:
        ts = np.asarray(ts, dtype=np.float64)
        R = self.rot(ts).as_matrix()
        w = np.einsum("...ij,...j->...i", R, self.rot(ts, 1))  # scipy's rate is in the body frame
        return np.concatenate([w, self.pos(ts, 1) - np.cross(w, self.pos(ts))], -1)


# --------------------------------------------------------------------------------------------
# Real trajectories (tests/data/real): keyframe prediction
# --------------------------------------------------------------------------------------------

#: The real trajectories and the keyframe spacings (in samples) they are thinned to.
REAL_KEYFRAMES = {
    "tum_fr1_xyz_groundtruth.txt": (10, 25, 50),  # 100 Hz: keyframes at 10, 4 and 2 Hz
    "tum_fr2_desk_groundtruth_70-85s.txt": (30, 75, 150),  # ~300 Hz: 10, 4 and 2 Hz
}


def load_tum(path: Any) -> tuple[F64, F64]:
    """Times (s, from the first row) and poses ``(N, 4, 4)`` of a TUM trajectory file
    (``timestamp tx ty tz qx qy qz qw``): quaternions normalised, a row whose time stamp
    repeats the previous one dropped."""
    d = np.loadtxt(path, comments="#")
    d = d[np.concatenate([[True], np.diff(d[:, 0]) > 0])]
    x, y, z, w = (d[:, 4:] / np.linalg.norm(d[:, 4:], axis=1, keepdims=True)).T
    T = np.zeros((len(d), 4, 4))
    T[:, :3, :3] = np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
            np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
            np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
        ],
        -2,
    )
    T[:, :3, 3] = d[:, 1:4]
    T[:, 3, 3] = 1.0
    return d[:, 0] - d[0, 0], T


def keyframe_prediction(build: Callable[[F64, F64], Motion], t: F64, poses: F64, every: int) -> dict[str, float]:
    """Thin ``(t, poses)`` to every ``every``-th sample, build a motion through the keyframes
    and predict the samples between them: median and largest position error (m) and
    rotation error (rad) over the held-out samples."""
    keys = np.arange(0, len(t), every)
    held = np.setdiff1d(np.arange(keys[-1] + 1), keys)
    P = build(poses[keys], t[keys]).matrices(t[held])
    ep = np.linalg.norm(P[:, :3, 3] - poses[held, :3, 3], axis=1)
    er = rotation_angles(P[:, :3, :3], poses[held, :3, :3])
    return {
        "keyframes": float(len(keys)),
        "position_median": float(np.median(ep)),
        "position_max": float(ep.max()),
        "rotation_median": float(np.median(er)),
        "rotation_max": float(er.max()),
    }
