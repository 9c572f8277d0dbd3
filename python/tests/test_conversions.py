"""Conversions to and from pytransform3d's dual quaternions and scipy's Rotation, checked
against those libraries themselves."""

from __future__ import annotations

import numpy as np
import pytransform3d.transformations as ptr
from conftest import poses, projective_distance
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

import study_kinematics as sk


@given(poses())
def test_study_from_pytransform3d_dual_quaternion(T: np.ndarray) -> None:
    dq = ptr.dual_quaternion_from_transform(T)  # (pw, px, py, pz, qw, qx, qy, qz)
    a = sk.study_from_dual_quaternion(dq)
    # Normalised alike, but compared projectively: the sign choice (largest primal component
    # positive) flips at ties that round-off decides.
    assert projective_distance(a, sk.study_from_matrix(T)) < 1e-13
    # The Study point is the conjugate of the usual dual quaternion.
    assert projective_distance(a, sk.conjugate(dq)) < 1e-15


@given(poses(), st.floats(0.1, 10.0))
def test_pytransform3d_dual_quaternion_from_study(T: np.ndarray, scale: float) -> None:
    a = sk.study_from_matrix(T)
    dq = sk.dual_quaternion_from_study(-scale * a)
    ptr.check_dual_quaternion(dq, unit=True)
    np.testing.assert_allclose(ptr.transform_from_dual_quaternion(dq), T, atol=1e-12)
    assert projective_distance(dq, ptr.dual_quaternion_from_transform(T)) < 1e-13


@given(poses(), poses())
def test_composition_agrees_with_pytransform3d(T1: np.ndarray, T2: np.ndarray) -> None:
    """pytransform3d's dq1 * dq2 is T1 @ T2, whose Study point is a2 * a1."""
    dq = ptr.concatenate_dual_quaternions(ptr.dual_quaternion_from_transform(T1), ptr.dual_quaternion_from_transform(T2))
    a = sk.multiply(sk.study_from_matrix(T2), sk.study_from_matrix(T1))
    assert projective_distance(sk.study_from_dual_quaternion(dq), a) < 1e-12


@given(poses())
def test_points_agree_with_pytransform3d(T: np.ndarray) -> None:
    dq = ptr.dual_quaternion_from_transform(T)
    X = np.array([0.3, -1.0, 2.0])
    want = ptr.dq_prod_vector(dq, X)
    np.testing.assert_allclose(sk.transform_points(sk.study_from_dual_quaternion(dq), X), want, atol=1e-12)


def test_batches_of_dual_quaternions() -> None:
    rng = np.random.default_rng(3)
    Ts = [ptr.random_transform(rng) for _ in range(5)]
    dqs = np.array([ptr.dual_quaternion_from_transform(T) for T in Ts])
    a = sk.study_from_dual_quaternion(dqs)
    assert a.shape == (5, 8)
    np.testing.assert_allclose(sk.matrix_from_study(a), np.array(Ts), atol=1e-12)
    back = sk.dual_quaternion_from_study(a)
    np.testing.assert_allclose(np.array([ptr.transform_from_dual_quaternion(d) for d in back]), np.array(Ts), atol=1e-12)


@given(poses())
def test_scipy_rotation_round_trip(T: np.ndarray) -> None:
    r = Rotation.from_matrix(T[:3, :3])
    a = sk.study_from_rotation(r, T[:3, 3])
    assert projective_distance(a, sk.study_from_matrix(T)) < 1e-13
    r2, p = sk.rotation_from_study(5.0 * a)
    np.testing.assert_allclose(r2.as_matrix(), T[:3, :3], atol=1e-13)
    np.testing.assert_allclose(p, T[:3, 3], atol=1e-12)
    # The usual quaternion, scalar first with w >= 0, is scipy's canonical one reordered.
    q, _ = sk.quaternion_from_study(a)
    want = r.as_quat(canonical=True)[[3, 0, 1, 2]]
    assert projective_distance(q, want) < 1e-13
    assert q[0] >= 0


def test_scipy_stacked_rotations_and_default_translation() -> None:
    r = Rotation.random(7, rng=np.random.default_rng(5))
    a = sk.study_from_rotation(r)
    assert a.shape == (7, 8)
    np.testing.assert_allclose(a[:, 4:], 0.0, atol=1e-15)
    m = sk.matrix_from_study(a)
    np.testing.assert_allclose(m[:, :3, :3], r.as_matrix(), atol=1e-13)
    r2, p = sk.rotation_from_study(a)
    assert len(r2) == 7 and p.shape == (7, 3)
    np.testing.assert_allclose((r2.inv() * r).magnitude(), 0.0, atol=1e-7)
    # single rotation, translations for a batch: broadcast
    b = sk.study_from_rotation(Rotation.from_rotvec([0.0, 0.0, 0.5]), np.eye(3))
    assert b.shape == (3, 8)


def test_paper_euler_parameters_are_the_conjugate_of_scipys_quaternion() -> None:
    r = Rotation.from_rotvec([0.0, 0.0, 1.0])  # 1 rad about z
    a = sk.study_from_rotation(r)
    np.testing.assert_allclose(a[:4], [np.cos(0.5), 0, 0, -np.sin(0.5)], atol=1e-15)
