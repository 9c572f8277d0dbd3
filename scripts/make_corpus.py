#!/usr/bin/env python3
"""Generate the corpus of realistic motions of issue 11 into tests/data/corpus/.

Each case is one JSON file ``tests/data/corpus/<name>.json`` with

- ``name``, ``kind`` (what sort of motion), ``description`` (how it was made);
- ``times``: the time stamps in seconds, shape ``(N,)``, strictly increasing;
- ``poses``: the poses ``[[R, p], [0, 0, 0, 1]]`` (metres, column vectors), shape ``(N, 4, 4)``,
  as nested lists of floats in their full ``repr`` (exactly rigid to round-off);
- ``closed``: whether the last pose repeats the first (a cycle: the periodic end condition
  applies), and ``quaternion_loop``: for a closed case, whether the rotation path winds once
  about an axis, so that sign-aligned Study points come back as ``-a_0`` instead of ``a_0``.

Kinds: ``smooth`` (rotation vector and position as sums of a few sinusoids), ``arm`` (UR5e
moves in joint space with rest-to-rest profiles), ``pick_and_place`` (UR5e cycles with
reversals), ``scara``, ``camera`` (orbit around a moving target; a dolly along a line while
turning to look at a point), ``vehicle`` (planar, SE(2)), ``wrist`` (pure rotations about a
fixed point), ``coarse`` (45-90 degree rotation steps) and ``long`` (10,000 poses).

Cases of more than 1,000 poses (the 2,001-pose motion and the 10,000-pose run) are not stored:
to keep git small their files hold how they are made and a few of their poses as a check, and
``load_case`` (what the tests and the report use) makes them again. Everything is
deterministic (fixed seeds, no clock). Needs numpy only; run from the repository root:

    .venv/bin/python scripts/make_corpus.py            # rewrite tests/data/corpus/
    .venv/bin/python scripts/make_corpus.py --check    # regenerate in memory, compare
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

REPO = Path(__file__).resolve().parents[1]
CORPUS = REPO / "tests" / "data" / "corpus"
PICK_AND_PLACE = REPO / "tests" / "data" / "pick_and_place.json"

# --------------------------------------------------------------------------------------------
# Rigid-body helpers (numpy, no scipy: the generator must not depend on what it is compared to)
# --------------------------------------------------------------------------------------------


def hat(w: np.ndarray) -> np.ndarray:
    """The skew matrices ``[w]x`` of vectors ``(..., 3)``."""
    w = np.asarray(w, dtype=np.float64)
    z = np.zeros(w.shape[:-1])
    return np.stack(
        [
            np.stack([z, -w[..., 2], w[..., 1]], -1),
            np.stack([w[..., 2], z, -w[..., 0]], -1),
            np.stack([-w[..., 1], w[..., 0], z], -1),
        ],
        -2,
    )


def exp_so3(r: np.ndarray) -> np.ndarray:
    """Rotation matrices ``exp([r]x)`` of rotation vectors ``(..., 3)`` (Rodrigues)."""
    r = np.asarray(r, dtype=np.float64)
    theta = np.linalg.norm(r, axis=-1)[..., None, None]
    k = hat(r)
    small = theta < 1e-8
    safe = np.where(small, 1.0, theta)
    a = np.where(small, 1.0 - theta**2 / 6.0, np.sin(safe) / safe)
    b = np.where(small, 0.5 - theta**2 / 24.0, (1.0 - np.cos(safe)) / safe**2)
    out: np.ndarray = np.eye(3) + a * k + b * (k @ k)
    return out


def rot_z(phi: np.ndarray | float) -> np.ndarray:
    """Rotations about the z axis by ``phi`` (radians), shape ``(..., 3, 3)``."""
    phi = np.asarray(phi, dtype=np.float64)
    c, s = np.cos(phi), np.sin(phi)
    o, z = np.ones_like(phi), np.zeros_like(phi)
    return np.stack(
        [np.stack([c, -s, z], -1), np.stack([s, c, z], -1), np.stack([z, z, o], -1)], -2
    )


def rigid(R: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Pose matrices ``[[R, p], [0, 0, 0, 1]]`` from ``(..., 3, 3)`` and ``(..., 3)``."""
    R = np.asarray(R, dtype=np.float64)
    p = np.asarray(p, dtype=np.float64)
    shape = np.broadcast_shapes(R.shape[:-2], p.shape[:-1])
    T = np.zeros(shape + (4, 4))
    T[..., :3, :3] = R
    T[..., :3, 3] = p
    T[..., 3, 3] = 1.0
    return T


def orthonormalize(R: np.ndarray) -> np.ndarray:
    """The nearest rotations (polar factor through the SVD) of ``(..., 3, 3)`` matrices."""
    u, _, vt = np.linalg.svd(R)
    d = np.sign(np.linalg.det(u @ vt))
    u[..., :, 2] *= d[..., None]
    out: np.ndarray = u @ vt
    return out


def look_at(eye: np.ndarray, target: np.ndarray, up: Sequence[float] = (0.0, 0.0, 1.0)) -> np.ndarray:
    """Camera poses (OpenCV convention: z forward, x right, y down) at ``eye`` looking at
    ``target``, both ``(N, 3)``."""
    f = target - eye
    f = f / np.linalg.norm(f, axis=-1, keepdims=True)
    x = np.cross(f, np.asarray(up, dtype=np.float64))
    x = x / np.linalg.norm(x, axis=-1, keepdims=True)
    y = np.cross(f, x)
    return rigid(np.stack([x, y, f], -1), eye)


def rest_to_rest(s: np.ndarray) -> np.ndarray:
    """The quintic rest-to-rest profile ``10 s^3 - 15 s^4 + 6 s^5`` on ``[0, 1]`` (zero velocity
    and acceleration at both ends), what point-to-point planners use."""
    s = np.clip(s, 0.0, 1.0)
    out: np.ndarray = s**3 * (10.0 - 15.0 * s + 6.0 * s * s)
    return out


def joint_moves(waypoints: np.ndarray, durations: Sequence[float], rate: float, dwell: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Joint positions sampled at ``rate`` Hz along rest-to-rest moves between waypoints.

    Move ``k`` goes from ``waypoints[k]`` to ``waypoints[k+1]`` in ``durations[k]`` seconds
    with the quintic profile; after each move but the last the arm dwells ``dwell`` seconds.
    Returns ``(times, joints)`` with joints of shape ``(N, dof)``.
    """
    waypoints = np.asarray(waypoints, dtype=np.float64)
    starts, t = [], 0.0
    for k, d in enumerate(durations):
        starts.append(t)
        t += d + (dwell if k < len(durations) - 1 else 0.0)
    total = t
    if abs(total * rate - round(total * rate)) > 1e-9:
        raise ValueError("the moves must last a whole number of sample periods")
    n = int(round(total * rate)) + 1
    times = np.arange(n) / rate
    q = np.empty((n, waypoints.shape[1]))
    for i, ti in enumerate(times):
        k = max(j for j, s0 in enumerate(starts) if s0 <= ti + 1e-12)
        s = (ti - starts[k]) / durations[k]
        if s >= 1.0 - 1e-9:  # at rest on the waypoint: exactly it (closed cycles end on their start)
            q[i] = waypoints[k + 1]
        else:
            q[i] = waypoints[k] + rest_to_rest(np.array(s)) * (waypoints[k + 1] - waypoints[k])
    return times, q


# --------------------------------------------------------------------------------------------
# Robots
# --------------------------------------------------------------------------------------------

# UR5e nominal DH parameters (standard convention), copied from scripts/make_poses.py (which
# writes its files when imported, so it is not imported here).
UR5E_D = [0.1625, 0.0, 0.0, 0.1333, 0.0997, 0.0996]
UR5E_A = [0.0, -0.425, -0.3922, 0.0, 0.0, 0.0]
UR5E_ALPHA = [math.pi / 2, 0.0, 0.0, math.pi / 2, -math.pi / 2, 0.0]


def dh(theta: np.ndarray, d: float, a: float, alpha: float) -> np.ndarray:
    """Standard DH link transforms for joint angles ``theta`` (N,), shape ``(N, 4, 4)``."""
    ct, st = np.cos(theta), np.sin(theta)
    ca, sa = math.cos(alpha), math.sin(alpha)
    T = np.zeros(theta.shape + (4, 4))
    T[..., 0, :] = np.stack([ct, -st * ca, st * sa, a * ct], -1)
    T[..., 1, :] = np.stack([st, ct * ca, -ct * sa, a * st], -1)
    T[..., 2, 1], T[..., 2, 2], T[..., 2, 3] = sa, ca, d
    T[..., 3, 3] = 1.0
    return T


def ur5e_forward(q_deg: np.ndarray) -> np.ndarray:
    """Flange poses of the UR5e at joint angles ``(N, 6)`` in degrees."""
    q = np.radians(np.asarray(q_deg, dtype=np.float64))
    T = np.broadcast_to(np.eye(4), q.shape[:1] + (4, 4)).copy()
    for k in range(6):
        T = T @ dh(q[:, k], UR5E_D[k], UR5E_A[k], UR5E_ALPHA[k])
    return clean(T)


def scara_forward(q: np.ndarray, l1: float = 0.325, l2: float = 0.275, z0: float = 0.40) -> np.ndarray:
    """Tool poses of a SCARA (joints: shoulder, elbow [rad], quill stroke [m], tool roll [rad]):
    every pose turns about the vertical only (a Schoenflies motion)."""
    q = np.asarray(q, dtype=np.float64)
    a1, a2 = q[:, 0], q[:, 0] + q[:, 1]
    x = l1 * np.cos(a1) + l2 * np.cos(a2)
    y = l1 * np.sin(a1) + l2 * np.sin(a2)
    z = z0 - q[:, 2]
    # The tool points down: a half turn about x, then the roll about the (vertical) tool axis.
    down = np.diag([1.0, -1.0, -1.0])
    R = rot_z(a2 + q[:, 3]) @ down
    return rigid(R, np.stack([x, y, z], -1))


def clean(T: np.ndarray) -> np.ndarray:
    """Poses with their rotation blocks re-orthonormalised and the last row exactly
    ``(0, 0, 0, 1)`` (products of many matrices drift by a few ulps)."""
    T = np.array(T, dtype=np.float64)
    T[..., :3, :3] = orthonormalize(T[..., :3, :3])
    T[..., 3, :] = (0.0, 0.0, 0.0, 1.0)
    return T


# --------------------------------------------------------------------------------------------
# The cases
# --------------------------------------------------------------------------------------------


def smooth(n: int, rate: float, seed: int, harmonics: int = 3, angle: float = 1.0, reach: float = 0.5) -> tuple[np.ndarray, np.ndarray]:
    """A smooth random motion: rotation vector and position, each a sum of ``harmonics``
    sinusoids of random frequency (0.05-0.4 Hz), amplitude and phase, sampled at ``rate`` Hz.
    ``angle`` (rad) and ``reach`` (m) scale the amplitudes."""
    rng = np.random.default_rng(seed)
    t = np.arange(n) / rate
    freq = rng.uniform(0.05, 0.4, (2, harmonics, 3))
    amp = rng.uniform(0.3, 1.0, (2, harmonics, 3)) / harmonics
    phase = rng.uniform(0.0, 2.0 * math.pi, (2, harmonics, 3))
    wave = np.sin(2.0 * math.pi * freq[:, None] * t[None, :, None, None] + phase[:, None])
    curves = np.sum(amp[:, None] * wave, axis=2)  # (2, n, 3)
    offset = rng.uniform(-1.0, 1.0, 3) * reach
    return t, rigid(exp_so3(angle * curves[0]), offset + reach * curves[1])


def long_run(n: int = 10_000, rate: float = 100.0) -> tuple[np.ndarray, np.ndarray]:
    """The 10,000-pose run: 100 s of a smooth random motion at 100 Hz (seed 10000), made at
    test time instead of being stored."""
    return smooth(n, rate, seed=10_000, harmonics=4, angle=1.2, reach=0.8)


def ur5e_moves(waypoints_deg: Sequence[Sequence[float]], durations: Sequence[float], rate: float, dwell: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """UR5e flange poses along rest-to-rest joint moves (see ``joint_moves``)."""
    t, q = joint_moves(np.asarray(waypoints_deg), durations, rate, dwell)
    return t, ur5e_forward(q)


def pick_and_place_shipped() -> tuple[np.ndarray, np.ndarray]:
    """The shipped nine-pose pick-and-place cycle, tests/data/pick_and_place.json."""
    data = json.loads(PICK_AND_PLACE.read_text())
    return np.array(data["params"], dtype=np.float64), clean(np.array(data["poses"]))


def pick_and_place_joints() -> list[list[float]]:
    """The joint configurations (degrees) of the shipped pick-and-place cycle."""
    data = json.loads(PICK_AND_PLACE.read_text())
    return [list(map(float, q)) for q in data["joints_deg"]]


def scara_cycle(rate: float, closed: bool) -> tuple[np.ndarray, np.ndarray]:
    """A SCARA pick-and-place: over the part, down, up, over the tray, down, up (and home)."""
    down = 0.12
    wp = [
        [0.0, 0.0, 0.0, 0.0],
        [0.6, 0.9, 0.0, -0.4],
        [0.6, 0.9, down, -0.4],
        [0.6, 0.9, 0.0, -0.4],
        [-0.8, 1.3, 0.0, 1.2],
        [-0.8, 1.3, down, 1.2],
        [-0.8, 1.3, 0.0, 1.2],
    ]
    durations = [0.8, 0.3, 0.3, 0.9, 0.3, 0.3]
    if closed:
        wp.append(wp[0])
        durations.append(0.8)
    t, q = joint_moves(np.array(wp), durations, rate, dwell=0.1)
    return t, scara_forward(q)


def camera_orbit(n: int, duration: float, turns: float, moving_target: bool) -> tuple[np.ndarray, np.ndarray]:
    """A camera circling a target (radius 2 m, 1.2 m above it, the height bobbing by 0.2 m)
    while looking at it; the target walks along a slow curve if ``moving_target``."""
    t = np.linspace(0.0, duration, n)
    phi = 2.0 * math.pi * turns * t / duration
    if moving_target:
        target = np.stack([0.4 * t / duration * 3, 0.3 * np.sin(0.5 * t), 0.9 + 0.0 * t], -1)
    else:
        target = np.tile([0.0, 0.0, 0.9], (n, 1))
    bob = 0.2 * np.sin(2.0 * phi)
    eye = target + np.stack([2.0 * np.cos(phi), 2.0 * np.sin(phi), 1.2 + bob], -1)
    T = look_at(eye, target)
    if not moving_target and abs(turns - round(turns)) < 1e-12:
        T[-1] = T[0]  # closed exactly, not only to round-off
    return t, T


def camera_dolly(n: int = 20) -> tuple[np.ndarray, np.ndarray]:
    """A camera on a dolly moving along a straight rail (x from -3 m to 3 m at a constant
    1 m/s, 1.5 m high) while it turns to keep looking at a point 1.5 m beside the rail."""
    t = np.linspace(0.0, 6.0, n)
    eye = np.stack([-3.0 + t, np.zeros(n), np.full(n, 1.5)], -1)
    target = np.tile([0.5, 1.5, 1.0], (n, 1))
    return t, look_at(eye, target)


def vehicle(n: int, rate: float, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """A ground vehicle (kinematic bicycle, 2.7 m wheelbase) driving with a smooth random
    speed (2-12 m/s) and steering profile; the poses are planar (SE(2) in the xy plane, the
    body frame 0.5 m above the ground)."""
    rng = np.random.default_rng(seed)
    dt_fine = 0.001
    steps_per = int(round(1.0 / (rate * dt_fine)))
    m = (n - 1) * steps_per + 1
    tf = np.arange(m) * dt_fine
    f = rng.uniform(0.03, 0.15, (2, 3))
    ph = rng.uniform(0.0, 2.0 * math.pi, (2, 3))
    a = rng.uniform(0.3, 1.0, (2, 3))
    speed = 7.0 + 5.0 * np.sum(a[0] * np.sin(2 * math.pi * f[0] * tf[:, None] + ph[0]), 1) / a[0].sum()
    steer = 0.35 * np.sum(a[1] * np.sin(2 * math.pi * f[1] * tf[:, None] + ph[1]), 1) / a[1].sum()
    heading = np.concatenate([[0.0], np.cumsum(speed[:-1] * np.tan(steer[:-1]) / 2.7 * dt_fine)])
    x = np.concatenate([[0.0], np.cumsum(speed[:-1] * np.cos(heading[:-1]) * dt_fine)])
    y = np.concatenate([[0.0], np.cumsum(speed[:-1] * np.sin(heading[:-1]) * dt_fine)])
    k = np.arange(n) * steps_per
    return np.arange(n) / rate, rigid(rot_z(heading[k]), np.stack([x[k], y[k], np.full(n, 0.5)], -1))


def vehicle_parking(rate: float = 5.0) -> tuple[np.ndarray, np.ndarray]:
    """A vehicle (kinematic bicycle, 2.7 m wheelbase) parking in three moves, each at a fixed
    steering angle with a rest-to-rest speed profile: forward 6 m, reverse 5 m at full lock
    into the bay, forward 1.5 m to straighten, 0.6 s stops between (reversals of the direction
    of travel). Planar."""
    moves = [(6.0, 0.05, 3.0), (-5.0, -0.55, 4.0), (1.5, 0.35, 2.0)]  # distance, steer, seconds
    dwell, dt_fine = 0.6, 0.001
    x = y = heading = 0.0
    samples, t_abs = [], 0.0
    step_out = int(round(1.0 / (rate * dt_fine)))
    k = 0
    for j, (dist, steer, dur) in enumerate(moves):
        m = int(round(dur / dt_fine))
        s = np.arange(m + 1) / m
        travelled = dist * rest_to_rest(s)
        for i in range(m + (1 if j == len(moves) - 1 else 0)):
            if k % step_out == 0:
                samples.append((t_abs, x, y, heading))
            if i < m:
                ds = travelled[i + 1] - travelled[i]
                heading_mid = heading + 0.5 * ds * math.tan(steer) / 2.7
                x += ds * math.cos(heading_mid)
                y += ds * math.sin(heading_mid)
                heading += ds * math.tan(steer) / 2.7
            t_abs += dt_fine
            k += 1
        if j < len(moves) - 1:
            for _ in range(int(round(dwell / dt_fine))):
                if k % step_out == 0:
                    samples.append((t_abs, x, y, heading))
                t_abs += dt_fine
                k += 1
    a = np.array(samples)
    t = np.round(a[:, 0] * rate) / rate
    return t, rigid(rot_z(a[:, 3]), np.stack([a[:, 1], a[:, 2], np.full(len(a), 0.5)], -1))


#: The wrist's fixed centre (base frame) and the flange origin's offset from it (flange frame):
#: the flange point ``-WRIST_OFFSET`` stays at ``WRIST_CENTRE``.
WRIST_CENTRE = np.array([0.45, 0.1, 0.6])
WRIST_OFFSET = np.array([0.0, 0.0, 0.1])


def wrist(rate: float, seed: int, moves: int = 4) -> tuple[np.ndarray, np.ndarray]:
    """A spherical wrist (roll-pitch-roll about a fixed centre at (0.45, 0.1, 0.6) m) moving by
    rest-to-rest joint moves between random configurations; the flange origin is 0.1 m from
    the centre, so the poses are pure rotations about that fixed point."""
    rng = np.random.default_rng(seed)
    wp = rng.uniform([-2.0, -1.2, -2.0], [2.0, 1.2, 2.0], (moves + 1, 3))
    durations = np.round(rng.uniform(1.0, 2.0, moves) * rate) / rate  # whole sample periods
    t, q = joint_moves(wp, durations.tolist(), rate)
    ex, ez = np.array([1.0, 0.0, 0.0]), np.array([0.0, 0.0, 1.0])
    R = exp_so3(q[:, 0:1] * ez) @ exp_so3(q[:, 1:2] * ex) @ exp_so3(q[:, 2:3] * ez)
    return t, rigid(R, WRIST_CENTRE + R @ WRIST_OFFSET)


def coarse(n: int, seed: int, dt: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """Coarse keyframes: each step turns by 45-90 degrees about a random axis (in the body
    frame) and moves 0.2-0.6 m in a random direction; one keyframe every ``dt`` seconds."""
    rng = np.random.default_rng(seed)
    T = [np.eye(4)]
    for _ in range(n - 1):
        axis = rng.normal(size=3)
        axis /= np.linalg.norm(axis)
        ang = math.radians(rng.uniform(45.0, 90.0))
        step = rng.normal(size=3)
        step *= rng.uniform(0.2, 0.6) / np.linalg.norm(step)
        T.append(T[-1] @ rigid(exp_so3(ang * axis), np.zeros(3)))
        T[-1][:3, 3] += step
    return np.arange(n) * dt, clean(np.array(T))


# --------------------------------------------------------------------------------------------
# The list of cases
# --------------------------------------------------------------------------------------------

UR5E_HOME = [0.0, -90.0, 90.0, -90.0, -90.0, 0.0]

#: name -> (kind, description, generator, closed, quaternion_loop)
Case = tuple[str, str, Callable[[], tuple[np.ndarray, np.ndarray]], bool, bool]

CASES: dict[str, Case] = {
    "smooth_25_a": ("smooth", "Smooth random motion, 25 poses at 5 Hz (seed 25).", lambda: smooth(25, 5.0, 25), False, False),
    "smooth_25_b": ("smooth", "Smooth random motion, 25 poses at 2 Hz, larger angles (seed 26).", lambda: smooth(25, 2.0, 26, angle=1.6, reach=1.0), False, False),
    "smooth_31": ("smooth", "Smooth random motion, 31 poses at 10 Hz (seed 31).", lambda: smooth(31, 10.0, 31, harmonics=2), False, False),
    "smooth_200_a": ("smooth", "Smooth random motion, 200 poses at 20 Hz (seed 200).", lambda: smooth(200, 20.0, 200), False, False),
    "smooth_200_b": ("smooth", "Smooth random motion, 200 poses at 4 Hz, four harmonics (seed 201).", lambda: smooth(200, 4.0, 201, harmonics=4, angle=1.4), False, False),
    "smooth_2001": ("smooth", "Smooth random motion, 2,001 poses at 100 Hz (seed 2001).", lambda: smooth(2001, 100.0, 2001, harmonics=4), False, False),
    "ur5e_single_move": (
        "arm",
        "UR5e: one rest-to-rest joint move (quintic profile, 2.5 s) from home to a reach pose, sampled at 10 Hz.",
        lambda: ur5e_moves([UR5E_HOME, [60.0, -60.0, 70.0, -120.0, -60.0, 45.0]], [2.5], 10.0),
        False,
        False,
    ),
    "ur5e_three_moves": (
        "arm",
        "UR5e: three rest-to-rest joint moves with 0.4 s dwells (the arm holds still: repeated poses), sampled at 10 Hz.",
        lambda: ur5e_moves(
            [UR5E_HOME, [-40.0, -110.0, 100.0, -80.0, -90.0, 30.0], [35.0, -70.0, 60.0, -110.0, -70.0, -40.0], [10.0, -95.0, 120.0, -100.0, -100.0, 90.0]],
            [1.8, 2.2, 1.5],
            10.0,
            dwell=0.4,
        ),
        False,
        False,
    ),
    "ur5e_sweep_25hz": (
        "arm",
        "UR5e: two rest-to-rest moves of all six joints, sampled at 25 Hz (no dwell).",
        lambda: ur5e_moves([[-20.0, -80.0, 80.0, -90.0, -90.0, -30.0], [50.0, -120.0, 40.0, -60.0, -45.0, 60.0], [0.0, -100.0, 100.0, -120.0, -120.0, 0.0]], [2.0, 2.4], 25.0),
        False,
        False,
    ),
    "pick_and_place_shipped": (
        "pick_and_place",
        "UR5e pick-and-place cycle with reversals: the nine poses of tests/data/pick_and_place.json (scripts/make_poses.py).",
        pick_and_place_shipped,
        False,
        False,
    ),
    "pick_and_place_5hz": (
        "pick_and_place",
        "The same UR5e cycle through the joint configurations of tests/data/pick_and_place.json, as rest-to-rest joint moves (0.8-1.2 s each, 0.2 s dwells), sampled at 5 Hz.",
        lambda: ur5e_moves(pick_and_place_joints(), [1.0, 0.8, 0.9, 1.2, 1.1, 0.8, 1.0, 1.2], 5.0, dwell=0.2),
        False,
        False,
    ),
    "pick_and_place_closed": (
        "pick_and_place",
        "A closed UR5e pick-and-place cycle (home, approach, grasp, lift, transfer, place, retreat, home) as rest-to-rest joint moves sampled at 4 Hz; the last pose is the first.",
        lambda: ur5e_moves(pick_and_place_joints()[:7] + [UR5E_HOME], [1.0, 0.8, 1.0, 1.2, 1.0, 0.8, 1.2], 4.0),
        True,
        False,
    ),
    "scara_cycle": ("scara", "SCARA pick-and-place (down, up, transfer, down, up; 0.1 s dwells), sampled at 10 Hz.", lambda: scara_cycle(10.0, False), False, False),
    "scara_closed": ("scara", "SCARA pick-and-place cycle back to home, sampled at 20 Hz; the last pose is the first.", lambda: scara_cycle(20.0, True), True, False),
    "camera_orbit_moving_target": (
        "camera",
        "Camera orbiting (radius 2 m, 1.2 m above, bobbing) a target that walks slowly, looking at it; 1.5 turns in 12 s, 61 poses.",
        lambda: camera_orbit(61, 12.0, 1.5, True),
        False,
        False,
    ),
    "camera_orbit_closed": (
        "camera",
        "Camera making one full orbit around a still target while looking at it, 10 s, 41 poses; the last pose is the first (the rotation turns once about the vertical: the sign-aligned Study points come back negated).",
        lambda: camera_orbit(41, 10.0, 1.0, False),
        True,
        True,
    ),
    "camera_dolly": ("camera", "Camera on a dolly along a straight 6 m rail at 1 m/s, turning to look at a point 1.5 m beside the rail; 20 poses.", camera_dolly, False, False),
    "vehicle_drive": ("vehicle", "Ground vehicle (bicycle model) driving 30 s with varying speed and steering, planar, 10 Hz.", lambda: vehicle(301, 10.0, 7), False, False),
    "vehicle_drive_1hz": ("vehicle", "Ground vehicle (bicycle model), 60 s, planar, keyframes at 1 Hz.", lambda: vehicle(61, 1.0, 8), False, False),
    "vehicle_parking": ("vehicle", "Vehicle parking in three rest-to-rest moves (forward, reverse into the bay, forward), planar, 5 Hz.", vehicle_parking, False, False),
    "wrist_10hz": ("wrist", "Spherical wrist: four rest-to-rest moves of a roll-pitch-roll wrist about a fixed centre, flange 0.1 m off the centre, 10 Hz.", lambda: wrist(10.0, 11), False, False),
    "wrist_4hz": ("wrist", "Spherical wrist: six rest-to-rest moves about a fixed centre, 4 Hz.", lambda: wrist(4.0, 12, moves=6), False, False),
    "coarse_8": ("coarse", "Coarse keyframes: 8 poses, 45-90 degree rotation steps, 1 s apart (seed 8).", lambda: coarse(8, 8), False, False),
    "coarse_12": ("coarse", "Coarse keyframes: 12 poses, 45-90 degree rotation steps, 0.5 s apart (seed 12).", lambda: coarse(12, 12, dt=0.5), False, False),
    "coarse_5": ("coarse", "Coarse keyframes: 5 poses, 45-90 degree rotation steps, 2 s apart (seed 5).", lambda: coarse(5, 5, dt=2.0), False, False),
}

#: The 10,000-pose run (kind "long": the tests build it and check it sparsely).
LONG_NAME = "long_10000"
CASES[LONG_NAME] = ("long", "10,000 poses of a smooth random motion at 100 Hz (100 s, seed 10000).", long_run, False, False)

#: Cases with more poses than this are not stored: their file says how to make them and keeps
#: a few poses as a check (git stays small; the JSON of 2,001 poses alone would be 0.5 MB).
STORE_LIMIT = 1_000


def make_case(name: str) -> tuple[np.ndarray, np.ndarray]:
    """The times and poses of a case, made by its generator."""
    return CASES[name][2]()


def case_record(name: str) -> dict[str, Any]:
    """The JSON record of one case: its poses, or for a large case how to make it and a check."""
    kind, description, _, closed, qloop = CASES[name]
    t, T = make_case(name)
    check_case(name, t, T, closed)
    rec: dict[str, Any] = {
        "name": name,
        "kind": kind,
        "description": description,
        "closed": closed,
        "quaternion_loop": qloop,
    }
    if len(t) <= STORE_LIMIT:
        rec["times"] = [float(x) for x in t]
        rec["poses"] = np.asarray(T, dtype=np.float64).tolist()
        return rec
    idx = sorted({0, 1, len(t) // 2, len(t) - 2, len(t) - 1})
    rec["generated"] = f"scripts/make_corpus.py: make_case({name!r})"
    rec["count"] = len(t)
    rec["check_indices"] = idx
    rec["check_times"] = [float(t[i]) for i in idx]
    rec["check_poses"] = [T[i].tolist() for i in idx]
    return rec


def check_case(name: str, t: np.ndarray, T: np.ndarray, closed: bool) -> None:
    """Raise if a case is not proper data: increasing times, rigid poses, closed if said so."""
    if len(t) != len(T) or len(t) < 2 or not np.all(np.diff(t) > 0):
        raise ValueError(f"{name}: times must increase, one per pose")
    R = T[:, :3, :3]
    err = np.abs(R @ np.swapaxes(R, 1, 2) - np.eye(3)).max()
    if err > 1e-13 or np.any(np.linalg.det(R) < 0) or np.any(T[:, 3] != [0.0, 0.0, 0.0, 1.0]):
        raise ValueError(f"{name}: not rigid (orthonormality error {err:.1e})")
    if closed and not np.array_equal(T[0], T[-1]):
        raise ValueError(f"{name}: marked closed but the last pose is not the first")


def load_case(path: Path) -> dict[str, Any]:
    """A corpus file as arrays (``times`` (N,), ``poses`` (N, 4, 4)); a generated case is
    made here and checked against its stored poses."""
    rec: dict[str, Any] = json.loads(Path(path).read_text())
    if "generated" in rec:
        t, T = make_case(rec["name"])
        idx = rec["check_indices"]
        want = np.array(rec["check_poses"])
        if len(t) != rec["count"] or np.abs(T[idx] - want).max() > 1e-12 or np.abs(t[idx] - rec["check_times"]).max() > 1e-12:
            raise ValueError(f"{path}: the generated poses differ from the stored check")
        rec["times"], rec["poses"] = t, T
    else:
        rec["times"] = np.array(rec["times"], dtype=np.float64)
        rec["poses"] = np.array(rec["poses"], dtype=np.float64)
    return rec


def load_corpus(folder: Path = CORPUS) -> list[dict[str, Any]]:
    """Every case of the corpus, sorted by name."""
    return [load_case(p) for p in sorted(Path(folder).glob("*.json"))]


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--check", action="store_true", help="compare with the stored files, write nothing")
    args = ap.parse_args(argv)
    records = {name: case_record(name) for name in CASES}
    if args.check:
        bad = [n for n, r in records.items() if json.loads((CORPUS / f"{n}.json").read_text()) != r]
        stale = sorted({p.stem for p in CORPUS.glob("*.json")} - set(records))
        for n in bad + stale:
            print(f"differs or stale: {n}", file=sys.stderr)
        return 1 if bad or stale else 0
    CORPUS.mkdir(parents=True, exist_ok=True)
    for name, rec in records.items():
        path = CORPUS / f"{name}.json"
        path.write_text(json.dumps(rec, separators=(",", ":")) + "\n")
        n = rec.get("count", len(rec.get("times", [])))
        how = "made at load, a check stored" if "generated" in rec else "stored"
        print(f"{path.relative_to(REPO)}: {n} poses ({how}), {path.stat().st_size / 1024:.0f} KB")
    return 0


if __name__ == "__main__":
    sys.exit(main())
