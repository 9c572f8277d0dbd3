"""Shared helpers and hypothesis strategies of the Python tests."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

REPO = Path(__file__).resolve().parents[2]
VECTORS = REPO / "tests" / "vectors" / "reference.json"
POSES = REPO / "tests" / "data" / "poses.json"

settings.register_profile(
    "default",
    max_examples=40,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.register_profile("ci", max_examples=40, deadline=None, derandomize=True)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "default"))


def pose(rotvec: np.ndarray, p: np.ndarray) -> np.ndarray:
    """The matrix [[R, p], [0, 0, 0, 1]] with R = exp(rotvec)."""
    t = np.eye(4)
    t[:3, :3] = Rotation.from_rotvec(rotvec).as_matrix()
    t[:3, 3] = p
    return t


def projective_distance(a: np.ndarray, b: np.ndarray) -> float:
    """max |a/|a| -+ b/|b|| over the better sign: zero iff a and b are the same projective point."""
    a = np.asarray(a, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64)
    a = a / np.linalg.norm(a, axis=-1, keepdims=True)
    b = b / np.linalg.norm(b, axis=-1, keepdims=True)
    plus = np.max(np.abs(a - b), axis=-1)
    minus = np.max(np.abs(a + b), axis=-1)
    return float(np.max(np.minimum(plus, minus)))


finite = st.floats(-1.0, 1.0, allow_nan=False, allow_infinity=False)
vec3 = st.tuples(finite, finite, finite).map(np.array)


@st.composite
def poses(draw: st.DrawFn, scale: float = 3.0) -> np.ndarray:
    """A random rigid pose: rotation vector of length < pi, translation in [-scale, scale]^3."""
    axis = draw(vec3)
    n = np.linalg.norm(axis)
    angle = draw(st.floats(0.0, 3.0))
    rotvec = axis / n * angle if n > 1e-3 else np.zeros(3)
    return pose(rotvec, draw(vec3) * scale)


@st.composite
def pose_sequences(draw: st.DrawFn, min_size: int = 3, max_size: int = 9) -> np.ndarray:
    """A sequence of poses like a tool path: each step turns by 0.2 to 0.8 rad about a random
    axis and moves by about one length unit (admissible data; the rare exactly degenerate
    draw is rejected where the spline is built)."""
    n = draw(st.integers(min_size, max_size))
    out = [draw(poses())]
    for _ in range(n - 1):
        axis = draw(vec3) + np.array([0.3, -0.2, 1.2])
        angle = draw(st.floats(0.2, 0.8))
        step = pose(axis / np.linalg.norm(axis) * angle, draw(vec3) + np.array([0.5, 0.2, 0.1]))
        out.append(out[-1] @ step)
    return np.array(out)


@st.composite
def increasing_params(draw: st.DrawFn, n: int) -> np.ndarray:
    """n strictly increasing parameters with gaps in [0.3, 2]."""
    t0 = draw(st.floats(-5.0, 5.0))
    gaps = draw(st.lists(st.floats(0.3, 2.0), min_size=n - 1, max_size=n - 1))
    return np.concatenate([[t0], t0 + np.cumsum(gaps)])


def build(poses: np.ndarray, params: Any = None, **kwargs: Any) -> Any:
    """MotionSpline(..., method="qb") unless another method is asked for, rejecting
    (hypothesis) the rare draw that is exactly degenerate.

    The laws hold for every motion Algorithm 1 builds, so the quality limit is off unless
    asked for (random screws change handedness often, and then the motion loops)."""
    from hypothesis import reject

    import study_kinematics as sk

    kwargs.setdefault("max_speed_ratio", None)
    kwargs.setdefault("method", "qb")
    try:
        return sk.MotionSpline(poses, params, **kwargs)
    except sk.DegenerateError:
        reject()


@pytest.fixture(scope="session")
def reference() -> dict[str, object]:
    import json

    return json.loads(VECTORS.read_text(encoding="utf-8"))  # type: ignore[no-any-return]


@pytest.fixture(scope="session")
def ur5_poses() -> dict[str, object]:
    import json

    from study_kinematics.__main__ import load_poses

    return load_poses(str(POSES)) if POSES.exists() else load_poses(None)
