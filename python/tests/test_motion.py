"""MotionSpline: the laws of the Rust core seen from Python (interpolation, continuity at the
joints, coordinate-transformation invariance, twists, point paths) and the API's shapes."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import build, increasing_params, pose, pose_sequences, poses, projective_distance
from hypothesis import given
from hypothesis import strategies as st

import study_kinematics as sk


def interior(m: sk.MotionSpline, k: int = 25) -> np.ndarray:
    t0, t1 = m.parameter_range
    return np.linspace(t0, t1, k + 2)[1:-1]


@given(pose_sequences(), st.sampled_from(["C1", "GC1"]), st.booleans(), st.data())
def test_interpolates_every_pose(P: np.ndarray, continuity: str, uniform: bool, data: st.DataObject) -> None:
    t = None if uniform else data.draw(increasing_params(len(P)))
    m = build(P, t, continuity=continuity)
    want_t = np.arange(len(P), dtype=float) if uniform else t
    np.testing.assert_array_equal(m.params, want_t)
    assert len(m.segments) == len(P) // 2
    np.testing.assert_allclose(m.matrices(m.params), P, atol=1e-9)


@given(pose_sequences(min_size=5), st.data())
def test_c1_twists_are_continuous_at_the_joints(P: np.ndarray, data: st.DataObject) -> None:
    m = build(P, data.draw(increasing_params(len(P))))
    for left, right in zip(m.segments[:-1], m.segments[1:]):
        t = left.params[2]
        assert t == right.params[0]
        np.testing.assert_allclose(left.matrices(t), right.matrices(t), atol=1e-9)
        for frame in ("spatial", "body"):
            wl, wr = left.twists(t, frame=frame), right.twists(t, frame=frame)
            assert np.linalg.norm(wl - wr) <= 1e-7 * max(np.linalg.norm(wl), 1.0)


@given(pose_sequences(min_size=5), st.data())
def test_gc1_twists_are_parallel_at_the_joints(P: np.ndarray, data: st.DataObject) -> None:
    m = build(P, data.draw(increasing_params(len(P))), continuity="GC1")
    for left, right in zip(m.segments[:-1], m.segments[1:]):
        t = left.params[2]
        wl, wr = left.twists(t), right.twists(t)
        cos = wl @ wr / (np.linalg.norm(wl) * np.linalg.norm(wr))
        assert cos == pytest.approx(1.0, abs=1e-9)  # same direction, ratio lambda > 0


@given(pose_sequences(), poses(), poses())
def test_coordinate_transformation_invariance(P: np.ndarray, F: np.ndarray, G: np.ndarray) -> None:
    """CTI: the spline through F T_i G is F gamma(t) G."""
    m = build(P, image="study")
    m2 = build(F @ P @ G, image="study")
    ts = interior(m)
    np.testing.assert_allclose(m2.matrices(ts), F @ m.matrices(ts) @ G, atol=1e-8)


@given(pose_sequences(max_size=7))
def test_twists_are_derivatives(P: np.ndarray) -> None:
    m = build(P)
    ts = interior(m, 7)
    h = 1e-6
    T = m.matrices(ts)
    dT = (m.matrices(ts + h) - m.matrices(ts - h)) / (2 * h)
    spatial = dT @ np.linalg.inv(T)
    body = np.linalg.inv(T) @ dT
    for got, hat in ((m.twists(ts), spatial), (m.twists(ts, frame="body"), body)):
        omega = np.stack([hat[:, 2, 1], hat[:, 0, 2], hat[:, 1, 0]], axis=1)
        v = hat[:, :3, 3]
        scale = 1.0 + np.abs(got).max()
        np.testing.assert_allclose(got, np.hstack([omega, v]), atol=1e-5 * scale)


@given(pose_sequences(max_size=7))
def test_points_study_and_matrices_agree(P: np.ndarray) -> None:
    m = build(P)
    ts = interior(m, 9)
    T = m.matrices(ts)
    X = np.array([[0.0, 0.0, 0.0], [1.0, -2.0, 0.5]])
    want = np.einsum("mij,kj->mki", T[:, :3, :3], X) + T[:, None, :3, 3]
    np.testing.assert_allclose(m.points(ts, X), want, atol=1e-10)
    c = m.study(ts)
    np.testing.assert_allclose(sk.matrix_from_study(c), T, atol=1e-10)
    assert np.all(np.abs(sk.quadric_residual(c)) < 1e-12)


@given(pose_sequences(min_size=5))
def test_segments_carry_the_poses_as_control_points(P: np.ndarray) -> None:
    m = build(P)
    a = sk.study_from_matrix(P)
    n = len(P) - 1 if len(P) % 2 == 1 else None  # even count: a pose is inserted at the end
    for i, s in enumerate(m.segments):
        assert s.index == i
        np.testing.assert_array_equal(s.params, m.params[2 * i : 2 * i + 3] if n or i < len(m.segments) - 1 else s.params)
        cp = s.control_points
        assert cp.shape == (5, 8)
        assert projective_distance(cp[0], a[2 * i]) < 1e-9
        if n or i < len(m.segments) - 1:
            assert projective_distance(cp[2], a[2 * i + 1]) < 1e-9
            assert projective_distance(cp[4], a[2 * i + 2]) < 1e-9
        b = s.bezier_points
        assert projective_distance(b[0], s.study(s.params[0])) < 1e-9
        assert projective_distance(b[4], s.study(s.params[2])) < 1e-9
        path = s.point_path_bezier([0.5, 0.0, 0.0])
        assert path.shape == (9, 4)
        start = s.matrices(s.params[0]) @ [0.5, 0.0, 0.0, 1.0]
        np.testing.assert_allclose(path[0, 1:] / path[0, 0], start[:3], atol=1e-9)
        assert s.point_path_bezier(np.zeros((2, 3))).shape == (2, 9, 4)


def test_shapes_of_evaluation() -> None:
    P = np.array([pose(np.array([0.1, 0.2, 0.3]) * i, np.array([i, i * i * 0.2, 0.1])) for i in range(5)])
    m = sk.MotionSpline(P, method="qb")
    assert m.matrices(1.5).shape == (4, 4)
    assert m.matrices([1.5]).shape == (1, 4, 4)
    assert m.matrices(np.zeros((2, 3))).shape == (2, 3, 4, 4)
    assert m.matrices(np.zeros(0)).shape == (0, 4, 4)
    assert m.study(np.linspace(0, 4, 7)).shape == (7, 8)
    assert m.twists(np.linspace(0, 4, 7)).shape == (7, 6)
    assert m.twists(2.0, frame="body").shape == (6,)
    assert m.points(np.linspace(0, 4, 7), np.zeros((3, 3))).shape == (7, 3, 3)
    assert m.points(2.0, [1.0, 2.0, 3.0]).shape == (3,)
    assert m.points(np.linspace(0, 4, 7), [1.0, 2.0, 3.0]).shape == (7, 3)
    assert m.parameter_range == (0.0, 4.0)
    assert len(m) == 2 and len(m.segments) == 2
    assert m.image == "study" and m.continuity == "C1"
    assert "MotionSpline(5 poses, 2 segments" in repr(m)
    assert repr(m.segments[0]).startswith("Segment(index=0")
    # float32 poses and parameters
    m32 = sk.MotionSpline(P.astype(np.float32), np.arange(5, dtype=np.float32), method="qb")
    np.testing.assert_allclose(m32.matrices(m.params), P, atol=1e-6)


def test_explicit_design_parameters_equal_the_defaults() -> None:
    P = np.array([pose(np.array([0.3, 0.1, 0.5]) * i, np.array([i, np.sin(i), 0.2 * i])) for i in range(7)])
    m = sk.MotionSpline(P, method="qb")
    # Uniform parameters: s_{i,3} = t_{2i+1.5}, and its C1 partner s_{i+1,1} = t_{2i+2.5}.
    m2 = sk.MotionSpline(P, design_parameters=[[1.5, 2.5], [3.5, 4.5]], method="qb")
    ts = np.linspace(0, 6, 50)
    np.testing.assert_allclose(m2.matrices(ts), m.matrices(ts), atol=1e-13)
    g = sk.MotionSpline(P, continuity="GC1", design_parameters=[[1.5, 2.5], [3.5, 4.5]], method="qb")
    np.testing.assert_allclose(g.matrices(ts), m.matrices(ts), atol=1e-13)
    other = sk.MotionSpline(P, design_parameters=[[1.2, 2.9], [3.7, 4.1]], method="qb")
    np.testing.assert_allclose(other.matrices(other.params), P, atol=1e-10)
    assert np.abs(other.matrices(ts) - m.matrices(ts)).max() > 1e-3


def test_end_poses_shape_the_ends_only() -> None:
    P = np.array([pose(np.array([0.3, 0.1, 0.5]) * i, np.array([i, np.sin(i), 0.2 * i])) for i in range(7)])
    m = sk.MotionSpline(P, method="qb")
    ends = np.stack([pose(np.array([0.1, 0.05, 0.25]), np.array([0.4, 0.6, 0.1])), pose(np.array([1.6, 0.5, 2.6]), np.array([5.5, -0.5, 1.1]))])
    e = sk.MotionSpline(P, end_poses=ends, method="qb")
    np.testing.assert_allclose(e.matrices(e.params), P, atol=1e-10)
    ts = np.linspace(2.0, 4.0, 9)  # the middle segment does not change
    np.testing.assert_allclose(e.matrices(ts), m.matrices(ts), atol=1e-12)
    assert np.abs(e.matrices(0.5) - m.matrices(0.5)).max() > 1e-6


def test_parameter_rules() -> None:
    P = np.array([pose(np.array([0.0, 0.0, 0.4]) * i, np.array([2.0 * i, 0.3 * i * i, 0.2 * i])) for i in range(5)])
    np.testing.assert_array_equal(sk.MotionSpline(P, "uniform", method="qb").params, np.arange(5.0))
    chord = sk.MotionSpline(P, "chord", length_scale=2.0, method="qb")
    t = chord.params
    assert t[0] == 0.0 and np.all(np.diff(t) > 0)
    steps = [np.hypot(0.4, np.linalg.norm(P[i + 1, :3, 3] - P[i, :3, 3]) / 2.0) for i in range(4)]
    np.testing.assert_allclose(np.diff(t), steps, rtol=1e-12)
    np.testing.assert_allclose(chord.matrices(t), P, atol=1e-10)


def test_the_kinematic_image_is_chosen_from_the_data() -> None:
    rng = np.random.default_rng(11)
    centre = np.array([1.0, -2.0, 0.5])
    spherical = []
    for i in range(7):
        R = pose(rng.normal(size=3) * 0.4 + 0.3 * i, np.zeros(3))[:3, :3]
        T = np.eye(4)
        T[:3, :3], T[:3, 3] = R, centre - R @ centre  # turns about the centre
        spherical.append(T)
    m = sk.MotionSpline(np.array(spherical), method="qb")
    assert m.image == "sphere"
    np.testing.assert_allclose(m.matrices(m.params), spherical, atol=1e-10)
    # every pose keeps the centre fixed, and so does the motion
    np.testing.assert_allclose(m.points(np.linspace(0, 6, 13), centre), np.tile(centre, (13, 1)), atol=1e-10)
    planar = np.array([pose(np.array([0, 0, 0.5 * i + 0.1 * i * i]), np.array([i, np.cos(i), 0.0])) for i in range(7)])
    mp = sk.MotionSpline(planar, method="qb")
    assert mp.image == "cylinder"
    path = mp.points(np.linspace(0, 6, 13), [[0.3, 0.2, 0.0], [0.0, 0.0, 1.0]])
    np.testing.assert_allclose(path[:, 0, 2], 0.0, atol=1e-12)  # stays in its plane
    np.testing.assert_allclose(path[:, 1, 2], 1.0, atol=1e-12)
    with pytest.raises(sk.DegenerateError):
        sk.MotionSpline(planar, image="study", method="qb")


def test_shipped_poses(ur5_poses: dict[str, object]) -> None:
    P = np.asarray(ur5_poses["poses"])
    t = np.asarray(ur5_poses["params"])
    m = sk.MotionSpline(P, t, method="qb")
    np.testing.assert_allclose(m.matrices(t), P, atol=1e-12)
    for left, right in zip(m.segments[:-1], m.segments[1:]):
        tj = left.params[2]
        np.testing.assert_allclose(left.twists(tj), right.twists(tj), rtol=1e-9, atol=1e-9)


def test_poses_quality_and_pickling(ur5_poses: dict[str, object]) -> None:
    import pickle

    P = np.asarray(ur5_poses["poses"])
    t = np.asarray(ur5_poses["params"])
    m = sk.MotionSpline(P, t, continuity="GC1", design_parameters=None, method="qb")
    np.testing.assert_allclose(m.poses, P, atol=1e-12)
    q = m.quality()
    assert set(q) == {
        "exceptional_margin", "speed_ratio", "worst_parameter", "speed_ratio_upper", "exceptional_margin_lower",
    }
    assert 0 < q["exceptional_margin"] <= 1.0 + 1e-12 and 0 < q["speed_ratio"] <= 25.0
    # Certified: the bounds enclose the values found at points, within 1% when refined.
    assert q["speed_ratio"] <= q["speed_ratio_upper"] <= 1.01 * q["speed_ratio"] + 1e-12
    assert 0 < q["exceptional_margin_lower"] <= q["exceptional_margin"]
    assert m.quality(samples=256)["speed_ratio_upper"] >= m.quality(samples=4)["speed_ratio"]
    assert t[0] <= q["worst_parameter"] <= t[-1]
    back = pickle.loads(pickle.dumps(m))
    assert back.continuity == "GC1" and back.image == m.image
    ts = np.linspace(t[0], t[-1], 77)
    np.testing.assert_array_equal(back.matrices(ts), m.matrices(ts))
    ends = m.matrices([0.3, t[-1] - 0.3])
    e = sk.MotionSpline(P, t, design_parameters=[[1.0, 1.5], [2.2, 3.0], [3.7, 4.3]], end_poses=ends, image="study", max_speed_ratio=None, method="qb")
    back = pickle.loads(pickle.dumps(e))
    np.testing.assert_array_equal(back.matrices(ts), e.matrices(ts))
