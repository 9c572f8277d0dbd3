"""The default construction from Python: ``MotionSpline(poses)`` is the C² cubic spline in
Study's image space; its options, properties, errors, exact exports and laws (hypothesis)."""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np
import pytest
from conftest import REPO, pose_sequences
from conftest import poses as one_pose
from hypothesis import given, settings
from hypothesis import strategies as st

import study_kinematics as sk


def tool_path(n: int) -> np.ndarray:
    """A tool moving along a curve while turning about a slowly changing axis."""
    out = np.zeros((n, 4, 4))
    for i in range(n):
        s = float(i)
        axis = np.array([0.3 * np.cos(0.4 * s), 1.0, 0.2 * s])
        axis /= np.linalg.norm(axis)
        angle = 0.35 * s
        k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
        out[i, :3, :3] = np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k @ k
        out[i, :3, 3] = [s, np.sin(0.5 * s), 0.1 * s * s]
        out[i, 3, 3] = 1.0
    return out


def test_the_default_is_the_cubic() -> None:
    P = tool_path(7)
    m = sk.MotionSpline(P)
    assert m.method == "cubic" and m.continuity == "C2" and m.ends == ("not-a-knot", "not-a-knot")
    assert len(m.segments) == 6 and all(s.method == "cubic" for s in m.segments)
    np.testing.assert_allclose(m.matrices(m.params), P, atol=1e-13)
    assert "method='cubic'" in repr(m) or 'method="cubic"' in repr(m)
    paper = sk.MotionSpline(P, method="qb")
    assert paper.method == "qb" and paper.continuity == "C1" and paper.ends is None
    assert len(paper.segments) == 3


def test_end_conditions() -> None:
    P = tool_path(6)
    rest = sk.MotionSpline(P, ends="rest")
    np.testing.assert_allclose(rest.twists([0.0, 5.0]), 0.0, atol=1e-14)
    xi0 = np.array([0.1, -0.3, 0.2, 0.5, 0.0, -0.25])
    m = sk.MotionSpline(P, ends=(xi0, "natural"))
    np.testing.assert_allclose(m.twists(0.0), xi0, atol=1e-12)
    start, end = m.ends
    np.testing.assert_array_equal(start, xi0)
    assert end == "natural"
    # Rest to rest with two poses: a cubic, not a straight segment.
    two = sk.MotionSpline(P[:2], ends="rest")
    assert len(two.segments) == 1
    np.testing.assert_allclose(two.twists([0.0, 1.0]), 0.0, atol=1e-14)


def test_periodic_motions_close() -> None:
    n = 10
    P = np.zeros((n + 1, 4, 4))
    for i in range(n + 1):
        a = 2 * np.pi * (i % n) / n
        c, s = np.cos(a), np.sin(a)
        P[i] = [[c, -s, 0, 2 * c], [s, c, 0, 2 * s], [0, 0, 1, 0.3 * np.sin(2 * a)], [0, 0, 0, 1]]
    m = sk.MotionSpline(P, ends="periodic")
    np.testing.assert_allclose(m.twists(0.0), m.twists(float(n)), atol=1e-12)
    with pytest.raises(sk.PoseError) as info:
        sk.MotionSpline(P[:-1], ends="periodic")
    assert info.value.kind == "NotClosed"
    assert "last pose equal to the first" in str(info.value)


def test_options_of_the_other_construction_are_errors() -> None:
    P = tool_path(5)
    with pytest.raises(ValueError, match='continuity is an option of method="qb"'):
        sk.MotionSpline(P, continuity="GC1")
    with pytest.raises(ValueError, match='design_parameters, image are options of method="qb"'):
        sk.MotionSpline(P, design_parameters=[[1.5, 2.5]], image="study")
    with pytest.raises(ValueError, match='ends is an option of method="cubic"'):
        sk.MotionSpline(P, method="qb", ends="rest")
    with pytest.raises(ValueError, match="method must be"):
        sk.MotionSpline(P, method="bspline")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="end condition"):
        sk.MotionSpline(P, ends="clamped")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="twist end condition"):
        sk.MotionSpline(P, ends=("rest", [1.0, 2.0]))
    with pytest.raises(ValueError, match="both ends"):
        sk.MotionSpline(P, ends=("periodic", "rest"))
    with pytest.raises(sk.PoseError):
        sk.MotionSpline(P[:1])


def test_the_pick_and_place_cycle_builds_where_algorithm_1_loops() -> None:
    data: dict[str, Any] = json.loads((REPO / "tests" / "data" / "pick_and_place.json").read_text(encoding="utf-8"))
    T, t = np.asarray(data["poses"]), np.asarray(data["params"])
    with pytest.raises(sk.DegenerateError):
        sk.MotionSpline(T, t, method="qb")
    m = sk.MotionSpline(T, t)
    np.testing.assert_allclose(m.matrices(t), T, atol=1e-12)
    q = m.quality()
    assert q["speed_ratio_upper"] <= 25.0


def test_exact_rational_forms() -> None:
    m = sk.MotionSpline(tool_path(5))
    s = m.segments[1]
    curve, path = s.curve_on_quadric(), s.point_path_bezier([0.2, -0.5, 1.0])
    assert curve.shape == (10, 8) and path.shape == (7, 4) and s.control_points.shape == (4, 8)
    assert s.point_path_bezier(np.zeros((3, 2, 3))).shape == (3, 2, 7, 4)
    t0, _, t1 = s.params
    u = np.linspace(0, 1, 17)
    n = 9
    bern = np.array([[math.comb(n, k) * (1 - x) ** (n - k) * x**k for k in range(n + 1)] for x in u])
    c = bern @ curve
    np.testing.assert_allclose(sk.quadric_residual(c), 0.0, atol=1e-13)
    np.testing.assert_allclose(sk.matrix_from_study(c), m.matrices(t0 + (t1 - t0) * u), atol=1e-12)
    bern6 = np.array([[math.comb(6, k) * (1 - x) ** (6 - k) * x**k for k in range(7)] for x in u])
    h = bern6 @ path
    np.testing.assert_allclose(h[:, 1:] / h[:, :1], m.points(t0 + (t1 - t0) * u, [0.2, -0.5, 1.0]), atol=1e-12)


def test_saved_cubic_motions_round_trip() -> None:
    m = sk.MotionSpline(tool_path(6), ends=("rest", [0.0, 0.0, 0.1, 0.05, 0.0, 0.0]))
    back = sk.MotionSpline.from_json(m.to_json())
    assert back.method == "cubic" and back.to_json() == m.to_json()
    np.testing.assert_array_equal(back.matrices(np.linspace(0, 5, 51)), m.matrices(np.linspace(0, 5, 51)))


@settings(max_examples=25, deadline=None)
@given(
    poses=pose_sequences(min_size=2, max_size=9),
    ends=st.sampled_from(["not-a-knot", "natural", "rest"]),
    F=one_pose(),
    G=one_pose(),
)
def test_laws_interpolation_quadric_and_frame_invariance(
    poses: np.ndarray, ends: str, F: np.ndarray, G: np.ndarray
) -> None:
    """Through every pose, on the quadric, and exactly frame invariant (CTI), for random data."""
    try:
        m = sk.MotionSpline(poses, ends=ends, max_speed_ratio=None)  # type: ignore[arg-type]
    except sk.DegenerateError:
        return  # a curve through G^u (steps near a half turn): not this law's concern
    np.testing.assert_allclose(m.matrices(m.params), poses, atol=1e-10)
    moved = sk.MotionSpline(F @ poses @ G, ends=ends, max_speed_ratio=None)  # type: ignore[arg-type]
    t = np.linspace(*m.parameter_range, 41)
    scale = 1.0 + np.abs(poses[:, :3, 3]).max() + np.abs(F[:3, 3]).max() + np.abs(G[:3, 3]).max()
    np.testing.assert_allclose(moved.matrices(t), F @ m.matrices(t) @ G, atol=1e-10 * scale)
    a = m.study(t)
    assert np.all(np.abs(sk.quadric_residual(a)) <= 1e-12)


def test_float32_input() -> None:
    P = tool_path(8).astype(np.float32)
    m = sk.MotionSpline(P, np.arange(len(P), dtype=np.float32))
    np.testing.assert_allclose(m.matrices(m.params), P, atol=1e-5)
