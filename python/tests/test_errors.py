"""Every error path: wrong shapes and dtypes (ValueError, TypeError), every core error that
Python can reach (a StudyError subclass with the core's message naming the index), and no
input that crashes the interpreter or lets a Rust panic through."""

from __future__ import annotations

import re

import numpy as np
import pytest
from conftest import pose
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import study_kinematics as sk


def general_poses(n: int = 5) -> np.ndarray:
    return np.array([pose(np.array([0.3, 0.1, 0.5]) * i, np.array([i, np.sin(i), 0.2 * i])) for i in range(n)])


def test_hierarchy() -> None:
    assert issubclass(sk.StudyError, ValueError)
    for cls in (sk.PoseError, sk.StudyPointError, sk.ParameterError, sk.DegenerateError, sk.ImageError):
        assert issubclass(cls, sk.StudyError)
    assert sk.StudyError.kind is None and sk.StudyError.index is None


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: sk.MotionSpline(np.zeros((3, 4)), method="qb"), "expected poses of shape (N, 4, 4), got (3, 4)"),
        (lambda: sk.MotionSpline(np.zeros((3, 3, 3)), method="qb"), "expected poses of shape (N, 4, 4), got (3, 3, 3)"),
        (lambda: sk.MotionSpline(general_poses(), np.zeros((5, 1)), method="qb"), "expected params of shape (N,), got (5, 1)"),
        (lambda: sk.MotionSpline(general_poses(), design_parameters=np.zeros(2), method="qb"), "expected design_parameters of shape (N_joints, 2), got (2,)"),
        (lambda: sk.MotionSpline(general_poses(), end_poses=np.zeros((3, 4, 4)), method="qb"), "expected end_poses of shape (2, 4, 4), got (3, 4, 4)"),
        (lambda: sk.study_from_matrix(np.eye(3)), "expected T of shape (..., 4, 4), got (3, 3)"),
        (lambda: sk.matrix_from_study(np.zeros(7)), "expected a of shape (..., 8), got (7,)"),
        (lambda: sk.matrix_from_study(1.0), "expected a of shape (..., 8), got ()"),
        (lambda: sk.transform_points(np.eye(1, 8)[0], np.zeros((4, 2))), "expected X of shape (..., 3), got (4, 2)"),
        (lambda: sk.multiply(np.zeros((3, 8)), np.zeros((4, 8))), "leading axes do not broadcast together: a (3,), b (4,)"),
        (lambda: sk.change_frames(np.eye(1, 8)[0], fixed=np.eye(3)), "expected fixed of shape (..., 4, 4), got (3, 3)"),
        (lambda: sk.study_from_quaternion([1.0, 0.0, 0.0]), "expected q of shape (..., 4), got (3,)"),
        (lambda: sk.MotionSpline(general_poses(), method="qb").points(1.0, [1.0, 2.0]), "expected X of shape (..., 3), got (2,)"),
    ],
)
def test_wrong_shapes_are_value_errors(call: object, message: str) -> None:
    with pytest.raises(ValueError) as info:
        call()  # type: ignore[operator]
    assert not isinstance(info.value, sk.StudyError)
    assert str(info.value) == message


@pytest.mark.parametrize(
    "bad",
    [np.eye(4, dtype=complex), np.full((4, 4), "x"), np.array([[object()] * 4] * 4), "abcd", True],
)
def test_wrong_dtypes_are_type_errors(bad: object) -> None:
    with pytest.raises(TypeError):
        sk.study_from_matrix(bad)


def test_ragged_input_is_a_value_error() -> None:
    with pytest.raises(ValueError, match="could not read T as an array"):
        sk.study_from_matrix([[1, 0, 0, 0], [0, 1, 0]])


def test_bad_options_are_value_errors() -> None:
    P = general_poses()
    for kwargs, text in [
        ({"continuity": "C2"}, 'continuity must be "C1" or "GC1"'),
        ({"image": "torus"}, "image must be"),
        ({"params": "random"}, "params must be an array"),
        ({"params": "chord", "length_scale": -1.0}, "length_scale must be"),
        ({"tolerance": -1.0}, "tolerance must be"),
        ({"image_tolerance": float("nan")}, "image_tolerance must be"),
        ({"rigidity_tolerance": -1.0}, "tol must be"),
        ({"max_speed_ratio": 0.0}, "max_speed_ratio must be a number > 0 or None"),
    ]:
        with pytest.raises(ValueError, match=re.escape(text)) as info:
            sk.MotionSpline(P, **kwargs, method="qb")  # type: ignore[arg-type]
        assert not isinstance(info.value, sk.StudyError)
    m = sk.MotionSpline(P, method="qb")
    with pytest.raises(ValueError, match='frame must be "spatial" or "body"'):
        m.twists(1.0, frame="world")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="tol must be"):
        sk.is_conjugate(np.ones(8), np.ones(8), tol=-1.0)
    with pytest.raises(TypeError):
        sk.MotionSpline(P, continuity=1, method="qb")  # type: ignore[arg-type]


def bad_pose(kind: str) -> np.ndarray:
    T = pose(np.array([0.1, 0.2, 0.3]), np.array([1.0, 2.0, 3.0]))
    if kind == "NonFinitePose":
        T[1, 3] = np.nan
    elif kind == "NotAffine":
        T[3, 0] = 0.5
    elif kind == "NotOrthonormal":
        T[:3, :3] *= 2.0
    elif kind == "sheared":
        T[0, 1] += 0.1
    elif kind == "Mirrored":
        T[:3, 2] *= -1.0
    return T


@pytest.mark.parametrize(
    ("kind", "text"),
    [
        ("NonFinitePose", "pose 2 has a NaN or infinite entry"),
        ("NotAffine", "pose 2: the last row is not (0, 0, 0, 1)"),
        ("NotOrthonormal", "pose 2: the rotation block is not orthonormal"),
        ("sheared", "pose 2: the rotation block is not orthonormal"),
        ("Mirrored", "pose 2: the rotation block has determinant -1"),
    ],
)
def test_bad_poses_are_pose_errors_naming_the_index(kind: str, text: str) -> None:
    P = general_poses()
    P[2] = bad_pose(kind)
    for call in (lambda: sk.study_from_matrix(P), lambda: sk.MotionSpline(P, method="qb")):
        with pytest.raises(sk.PoseError) as info:
            call()
        assert str(info.value).startswith(text)
        assert info.value.index == 2
        assert info.value.kind == ("NotOrthonormal" if kind == "sheared" else kind)
    with pytest.raises(sk.PoseError, match=re.escape("end_poses: pose 1")):
        sk.MotionSpline(general_poses(), end_poses=np.stack([np.eye(4), bad_pose(kind)]), method="qb")
    with pytest.raises(sk.PoseError, match=re.escape("fixed: pose 0")):
        sk.change_frames(np.eye(1, 8)[0], fixed=bad_pose(kind))


def test_study_point_errors() -> None:
    cases = [
        (np.zeros(8), "InvalidStudyPoint", "Study coordinates are NaN, infinite or all zero"),
        (np.full(8, np.nan), "InvalidStudyPoint", "Study coordinates are NaN, infinite or all zero"),
        (np.array([0, 0, 0, 0, 1.0, 2, 3, 4]), "OnExceptionalSpace", "the point lies on the exceptional 3-space G^u"),
    ]
    for a, kind, text in cases:
        for f in (sk.matrix_from_study, sk.normalize, sk.dual_quaternion_from_study, sk.quaternion_from_study):
            with pytest.raises(sk.StudyPointError) as info:
                f(a)
            assert str(info.value).startswith(text) and info.value.kind == kind
        # in a batch the message names the item
        batch = np.stack([np.eye(1, 8)[0], np.eye(1, 8)[0], a])
        with pytest.raises(sk.StudyPointError) as info:
            sk.matrix_from_study(batch)
        assert str(info.value).startswith(f"a[2]: {text}") and info.value.index == 2
    with pytest.raises(sk.StudyPointError, match="exceptional"):
        sk.transform_points(np.array([0, 0, 0, 0, 1.0, 2, 3, 4]), np.zeros(3))
    with pytest.raises(sk.StudyPointError):
        sk.study_from_dual_quaternion(np.zeros(8))


def test_invalid_rotation() -> None:
    with pytest.raises(sk.PoseError, match="rotation axis or quaternion is zero or not finite") as info:
        sk.study_from_quaternion(np.zeros(4))
    assert info.value.kind == "InvalidRotation"


def test_too_few_poses() -> None:
    with pytest.raises(sk.PoseError, match=re.escape("too few poses: got 2, need at least 3")) as info:
        sk.MotionSpline(general_poses(2), method="qb")
    assert info.value.kind == "TooFewPoses"
    with pytest.raises(sk.PoseError, match="got 0"):
        sk.MotionSpline(np.zeros((0, 4, 4)), method="qb")


def test_parameter_errors_name_the_index() -> None:
    P = general_poses()
    with pytest.raises(sk.ParameterError, match=re.escape("length mismatch: expected 5, got 4")):
        sk.MotionSpline(P, [0.0, 1.0, 2.0, 3.0], method="qb")
    with pytest.raises(sk.ParameterError, match=re.escape("parameter 3 is NaN or infinite")) as info:
        sk.MotionSpline(P, [0.0, 1.0, 2.0, np.nan, 4.0], method="qb")
    assert info.value.index == 3 and info.value.kind == "NonFiniteParameter"
    with pytest.raises(sk.ParameterError, match=re.escape("parameters must increase strictly: t[2] <= t[1]")) as info:
        sk.MotionSpline(P, [0.0, 1.0, 1.0, 3.0, 4.0], method="qb")
    assert info.value.index == 2
    with pytest.raises(sk.ParameterError, match=re.escape("design parameter s_(0,3) = 2.5 at joint 0 must lie strictly between t[1] and t[2]")):
        sk.MotionSpline(P, design_parameters=[[2.5, 2.5]], method="qb")
    with pytest.raises(sk.ParameterError, match=re.escape("design parameter s_(1,1) = 3.5 at joint 0")):
        sk.MotionSpline(P, design_parameters=[[1.5, 3.5]], method="qb")
    with pytest.raises(sk.ParameterError, match=re.escape("length mismatch: expected 1, got 2")):
        sk.MotionSpline(P, design_parameters=[[1.5, 2.5], [1.5, 2.5]], method="qb")


def test_evaluation_outside_the_range() -> None:
    m = sk.MotionSpline(general_poses(), method="qb")
    with pytest.raises(sk.ParameterError, match=re.escape("evaluation parameter 5 is outside")):
        m.matrices(5.0)
    for f in (m.matrices, m.study, m.twists, lambda t: m.points(t, np.zeros(3))):
        with pytest.raises(sk.ParameterError) as info:
            f([0.0, 1.0, -1.0, 9.0])
        assert str(info.value).startswith("t[2]: evaluation parameter -1 is outside")
        assert info.value.index == 2 and info.value.kind == "ParameterOutOfRange"
    with pytest.raises(sk.ParameterError, match=re.escape("t[1]: evaluation parameter NaN")):
        m.matrices([0.0, np.nan])
    with pytest.raises(sk.ParameterError):
        m.segments[0].matrices(3.0)  # segment 0 covers [0, 2] only
    np.testing.assert_allclose(m.segments[0].matrices(2.0), m.segments[1].matrices(2.0), atol=1e-12)


def test_degenerate_configurations() -> None:
    # Poses 0 and 2 differ by a pure rotation: <a_0, a_2> = 0, condition (17) fails.
    P = general_poses()
    T0 = P[0]
    axis_point = np.array([1.0, 0.0, 0.0])
    R = pose(np.array([0.0, 0.0, 1.1]), np.zeros(3))
    R[:3, 3] = axis_point - R[:3, :3] @ axis_point
    P[2] = T0 @ R
    with pytest.raises(sk.DegenerateError) as info:
        sk.MotionSpline(P, method="qb")
    assert info.value.kind == "Conjugate"
    assert (info.value.index, info.value.other_index) == (0, 2)  # both poses it names
    assert "pose 0 and pose 2 are conjugate on the quadric" in str(info.value)
    assert "pure rotation" in str(info.value)
    # All poses with one orientation.
    shifts = np.array([pose(np.zeros(3), np.array([i, i * i, 0.5 * i])) for i in range(5)])
    with pytest.raises(sk.DegenerateError) as info:
        sk.MotionSpline(shifts, method="qb")
    assert info.value.kind == "PureTranslations"
    assert info.value.other_index is None


def test_image_mismatch() -> None:
    with pytest.raises(sk.ImageError, match="the poses do not fit the sphere S\\^3") as info:
        sk.MotionSpline(general_poses(), image="sphere", method="qb")
    assert info.value.kind == "ImageMismatch" and info.value.index is not None
    with pytest.raises(sk.ImageError, match="hypercylinder"):
        sk.MotionSpline(general_poses(), image="cylinder", method="qb")


@given(hnp.arrays(np.float64, hnp.array_shapes(min_dims=0, max_dims=4, min_side=0, max_side=9)), hnp.arrays(np.float64, hnp.array_shapes(min_dims=0, max_dims=3, min_side=0, max_side=9)))
def test_no_input_crashes(x: np.ndarray, y: np.ndarray) -> None:
    """Any shapes and values (NaN, inf, huge): a result or a ValueError/TypeError, never a
    panic (pyo3's PanicException is a BaseException and would escape this test)."""
    unary = (
        sk.study_from_matrix,
        sk.matrix_from_study,
        sk.normalize,
        sk.quadric_residual,
        sk.conjugate,
        sk.e_conjugate,
        sk.quaternion_from_study,
        sk.study_from_dual_quaternion,
        sk.dual_quaternion_from_study,
        sk.study_from_quaternion,
        sk.MotionSpline,
    )
    binary = (sk.bilinear, sk.multiply, sk.transform_points, sk.is_conjugate, sk.study_from_quaternion)
    for f in unary:
        try:
            f(x)
        except (ValueError, TypeError):
            pass
    for g in binary:
        try:
            g(x, y)
        except (ValueError, TypeError):
            pass
    try:
        sk.change_frames(y, fixed=x, moving=x)
    except (ValueError, TypeError):
        pass


@given(st.lists(st.floats(allow_nan=True, allow_infinity=True), min_size=0, max_size=6))
def test_no_evaluation_parameter_crashes(ts: list[float]) -> None:
    m = sk.MotionSpline(general_poses(), method="qb")
    for f in (m.matrices, m.study, m.twists, lambda t: m.points(t, np.zeros((2, 3)))):
        try:
            f(ts)
        except sk.ParameterError:
            pass


def test_huge_results_are_memory_errors_not_crashes() -> None:
    """Broadcasting small inputs to a result too large to allocate raises MemoryError."""
    a = np.zeros((200_000, 1, 8))
    b = np.zeros((1, 200_000, 8))
    with pytest.raises(MemoryError):
        sk.multiply(a, b)
    with pytest.raises(MemoryError):
        sk.change_frames(a[:, :, :8], moving=np.zeros((1, 200_000, 4, 4)) + np.eye(4))
    m = sk.MotionSpline(general_poses(), method="qb")
    with pytest.raises(MemoryError):
        m.points(np.zeros(400_000), np.zeros((400_000, 3)))
