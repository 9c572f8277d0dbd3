"""Study's mapping and the biquaternion algebra: laws, shapes, dtypes and strides."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import pose, poses, projective_distance
from hypothesis import given
from hypothesis import strategies as st

import study_kinematics as sk

scales = st.floats(1e-3, 1e3).flatmap(lambda s: st.sampled_from([s, -s]))


@given(poses())
def test_round_trip_matrix_study_matrix(T: np.ndarray) -> None:
    a = sk.study_from_matrix(T)
    assert a.shape == (8,) and a.dtype == np.float64
    np.testing.assert_allclose(sk.matrix_from_study(a), T, atol=1e-13)


@given(poses())
def test_study_points_lie_on_the_quadric_and_are_normalised(T: np.ndarray) -> None:
    a = sk.study_from_matrix(T)
    assert abs(sk.bilinear(a, a)) < 1e-14  # eq. (6)
    assert abs(np.linalg.norm(a[:4]) - 1.0) < 1e-14
    assert a[np.argmax(np.abs(a[:4]))] > 0
    assert abs(sk.quadric_residual(a)) < 1e-15
    np.testing.assert_allclose(sk.normalize(a), a, atol=1e-15)


@given(poses(), scales)
def test_any_representative_gives_the_same_pose(T: np.ndarray, s: float) -> None:
    a = sk.study_from_matrix(T)
    np.testing.assert_allclose(sk.matrix_from_study(s * a), T, atol=1e-12)
    n = sk.normalize(s * a)
    assert abs(np.linalg.norm(n[:4]) - 1.0) < 1e-14
    assert projective_distance(n, a) < 1e-13  # the sign may flip at a tie of |a_i|


@given(poses(), poses())
def test_composition_is_reversed(Ta: np.ndarray, Tb: np.ndarray) -> None:
    """'First a, then b' (T_b @ T_a) has the Study point a * b."""
    a, b = sk.study_from_matrix(Ta), sk.study_from_matrix(Tb)
    assert projective_distance(sk.multiply(a, b), sk.study_from_matrix(Tb @ Ta)) < 1e-12


@given(poses())
def test_conjugate_is_the_inverse_pose(T: np.ndarray) -> None:
    a = sk.study_from_matrix(T)
    np.testing.assert_allclose(sk.matrix_from_study(sk.conjugate(a)), np.linalg.inv(T), atol=1e-12)
    one = sk.multiply(a, sk.conjugate(a))
    np.testing.assert_allclose(one / one[0], np.eye(1, 8)[0], atol=1e-14)


def test_conjugates_by_their_definitions() -> None:
    a = np.arange(1.0, 9.0)
    np.testing.assert_array_equal(sk.conjugate(a), [1, -2, -3, -4, 5, -6, -7, -8])
    np.testing.assert_array_equal(sk.e_conjugate(a), [1, 2, 3, 4, -5, -6, -7, -8])
    np.testing.assert_array_equal(sk.conjugate(np.stack([a, 2 * a])), [[1, -2, -3, -4, 5, -6, -7, -8], [2, -4, -6, -8, 10, -12, -14, -16]])


def test_bilinear_by_its_definition() -> None:
    x, y = np.arange(8.0), np.arange(8.0)[::-1]
    want = 0.5 * sum(x[i] * y[i + 4] + x[i + 4] * y[i] for i in range(4))
    assert sk.bilinear(x, y) == pytest.approx(want)
    assert isinstance(sk.bilinear(x, y), float)


@given(poses(), st.lists(st.tuples(st.floats(-5, 5), st.floats(-5, 5), st.floats(-5, 5)), min_size=1, max_size=6))
def test_transform_points_is_eq_8(T: np.ndarray, pts: list[tuple[float, float, float]]) -> None:
    X = np.array(pts)
    a = sk.study_from_matrix(T)
    want = X @ T[:3, :3].T + T[:3, 3]
    np.testing.assert_allclose(sk.transform_points(a, X), want, atol=1e-12)
    np.testing.assert_allclose(sk.transform_points(-3.0 * a, X[0]), want[0], atol=1e-12)


@given(poses(), poses(), poses())
def test_change_frames_is_F_T_G(T: np.ndarray, F: np.ndarray, G: np.ndarray) -> None:
    a = sk.study_from_matrix(T)
    got = sk.change_frames(a, fixed=F, moving=G)
    assert projective_distance(got, sk.study_from_matrix(F @ T @ G)) < 1e-12
    assert projective_distance(sk.change_frames(a, fixed=F), sk.study_from_matrix(F @ T)) < 1e-12
    assert projective_distance(sk.change_frames(a, moving=G), sk.study_from_matrix(T @ G)) < 1e-12
    np.testing.assert_array_equal(sk.change_frames(a), a)


@given(poses(), poses(), st.floats(0.1, 3.0), st.floats(-3, 3))
def test_is_conjugate_is_theorem_2a(T: np.ndarray, C: np.ndarray, angle: float, shift: float) -> None:
    """Two poses are conjugate iff they differ by a pure rotation or a pure translation."""
    a = sk.study_from_matrix(T)
    rotation = C @ pose(np.array([0.0, 0.0, angle]), np.zeros(3)) @ np.linalg.inv(C)
    translation = pose(np.zeros(3), np.array([shift, 1.0, -2.0]))
    screw = C @ pose(np.array([0.0, 0.0, angle]), np.array([0.0, 0.0, 1.0])) @ np.linalg.inv(C)
    assert sk.is_conjugate(a, sk.study_from_matrix(T @ rotation))
    assert sk.is_conjugate(a, sk.study_from_matrix(T @ translation))
    assert not sk.is_conjugate(a, sk.study_from_matrix(T @ screw))


def test_broadcasting_of_leading_axes() -> None:
    rng = np.random.default_rng(1)
    a = rng.normal(size=(3, 1, 8))
    b = rng.normal(size=(4, 8))
    assert sk.multiply(a, b).shape == (3, 4, 8)
    np.testing.assert_allclose(sk.multiply(a, b)[2, 1], sk.multiply(a[2, 0], b[1]))
    assert sk.bilinear(a, b).shape == (3, 4)
    assert sk.is_conjugate(a, b).shape == (3, 4)
    assert sk.is_conjugate(a, b).dtype == np.bool_
    assert isinstance(sk.is_conjugate(a[0, 0], b[0]), bool)
    q = sk.study_from_matrix(np.eye(4))
    assert sk.transform_points(q, rng.normal(size=(5, 3))).shape == (5, 3)
    assert sk.transform_points(np.stack([q, q]), rng.normal(size=(2, 3))).shape == (2, 3)
    assert sk.transform_points(np.stack([q, q])[:, None], rng.normal(size=(5, 3))).shape == (2, 5, 3)
    F = np.stack([np.eye(4)] * 3)
    assert sk.change_frames(q, fixed=F).shape == (3, 8)
    assert sk.change_frames(np.stack([q] * 2)[:, None], moving=F).shape == (2, 3, 8)


def test_ranks_are_kept() -> None:
    T = pose(np.array([0.1, 0.2, 0.3]), np.array([1.0, 2.0, 3.0]))
    batch = np.stack([T, T @ T, np.eye(4)])
    assert sk.study_from_matrix(T).shape == (8,)
    assert sk.study_from_matrix(batch).shape == (3, 8)
    assert sk.study_from_matrix(batch.reshape(1, 3, 4, 4)).shape == (1, 3, 8)
    assert sk.study_from_matrix(batch[:0]).shape == (0, 8)
    assert sk.matrix_from_study(sk.study_from_matrix(batch)).shape == (3, 4, 4)
    assert sk.matrix_from_study(np.zeros((0, 8))).shape == (0, 4, 4)
    q, p = sk.quaternion_from_study(sk.study_from_matrix(batch))
    assert q.shape == (3, 4) and p.shape == (3, 3)


def test_dtypes_strides_and_lists_give_the_same_result() -> None:
    rng = np.random.default_rng(7)
    batch = np.stack([pose(rng.normal(size=3), rng.normal(size=3)) for _ in range(6)])
    want = sk.study_from_matrix(batch)
    fortran = np.asfortranarray(batch)
    strided = np.stack([batch, batch], axis=1)[:, 0]  # non-contiguous view
    transposed = np.ascontiguousarray(batch.transpose(0, 2, 1)).transpose(0, 2, 1)
    big_endian = batch.astype(">f8")
    for variant in (fortran, strided, transposed, big_endian, batch.tolist()):
        np.testing.assert_array_equal(sk.study_from_matrix(variant), want)
    every_other = np.repeat(batch, 2, axis=0)[::2]
    np.testing.assert_array_equal(sk.study_from_matrix(every_other), want)
    # float32 input: computed in float64 from the float32 values
    got32 = sk.study_from_matrix(batch.astype(np.float32))
    assert got32.dtype == np.float64
    np.testing.assert_allclose(got32, want, atol=1e-6)
    # integers
    np.testing.assert_array_equal(sk.study_from_matrix(np.eye(4, dtype=np.int64)), [1, 0, 0, 0, 0, 0, 0, 0])
    a = sk.study_from_matrix(batch)
    np.testing.assert_array_equal(sk.matrix_from_study(a[:, ::-1][:, ::-1]), sk.matrix_from_study(a))


def test_input_is_not_modified_and_output_is_fresh() -> None:
    T = pose(np.array([0.3, 0.0, 0.1]), np.array([1.0, 0.0, 0.0]))
    before = T.copy()
    a = sk.study_from_matrix(T)
    np.testing.assert_array_equal(T, before)
    assert a.flags.writeable and a.flags.c_contiguous
    a[0] = 99.0  # writable, and does not alias anything of ours
    np.testing.assert_array_equal(sk.study_from_matrix(T)[1:], a[1:])


def test_tolerance_of_the_rigidity_check() -> None:
    T = np.eye(4)
    T[0, 1] = 1e-5  # slightly sheared
    with pytest.raises(sk.PoseError):
        sk.study_from_matrix(T)
    a = sk.study_from_matrix(T, tol=1e-4)  # accepted, projected onto SO(3)
    R = sk.matrix_from_study(a)[:3, :3]
    np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-15)
