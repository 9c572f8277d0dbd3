"""An independent numpy/scipy reference of the cubic construction of issue 11.

Nothing here calls study_kinematics: the Study points, eq. (7), the spline and the twists are
written out again from the paper and shared/ERRATA.md, so that the tests can compare the
library with it.

- Study point of a pose (eqs. (4), (5), ERRATA section 0): for a rotation by ``θ`` about the
  unit axis ``n``, ``p = (cos θ/2, −sin θ/2·n)`` (the conjugate of the usual quaternion ``q``
  with ``R v = q v q̄``), and ``d = −½ p·τ`` (Hamilton product) with ``τ = (0, translation)``.
  The rotation quaternion is taken from the matrix with the pivoted form of eq. (4) (the row
  of ``4 p pᵀ`` with the largest diagonal entry).
- The lifted points are scaled to ``|p| = 1`` and their signs aligned so that consecutive
  primal parts have a positive dot product.
- ``scipy.interpolate.CubicSpline`` of the 8 coordinates over the parameters, with the end
  conditions ``"not-a-knot"``, ``"natural"``, ``"rest"`` (scipy's ``"clamped"``: zero first
  derivative), ``"periodic"`` (closed data; when the aligned points come back as ``−a_0`` the
  curve is antiperiodic and is made as the periodic spline of the doubled data), or given end
  twists (the derivative ``ȧ = −½ a·(ω + v e)`` of the lifted point under the spatial twist
  ``(ω, v)``).
- Eq. (7) with ``m31`` corrected (ERRATA E1), applied to any point with ``p ≠ 0``: this is the
  projection onto Study's quadric from ``G^u`` (ERRATA section 4).
- The spatial twist ``(ω, v)``, ``Ṫ T⁻¹ = [[ω^, v], [0, 0]]``, from the derivative of the
  spline: eq. (7) is quadratic, so ``Ḣ = ½ (H(c + ċ) − H(c − ċ))`` exactly.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.interpolate import CubicSpline

F64 = NDArray[np.float64]

END_CONDITIONS = ("not-a-knot", "natural", "rest", "periodic")


# --------------------------------------------------------------------------------------------
# Quaternions (scalar first, Hamilton's product i j = k)
# --------------------------------------------------------------------------------------------


def qmul(a: ArrayLike, b: ArrayLike) -> F64:
    """Hamilton products of quaternions ``(..., 4)``, scalar first."""
    a = np.asarray(a, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64)
    w1, x1, y1, z1 = np.moveaxis(a, -1, 0)
    w2, x2, y2, z2 = np.moveaxis(b, -1, 0)
    return np.stack(
        [
            w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
            w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
        ],
        -1,
    )


def qconj(a: ArrayLike) -> F64:
    """Conjugate quaternions ``(w, −x, −y, −z)``."""
    a = np.array(a, dtype=np.float64)
    a[..., 1:] *= -1.0
    return a


def pure(v: ArrayLike) -> F64:
    """The pure quaternions ``(0, v)`` of vectors ``(..., 3)``."""
    v = np.asarray(v, dtype=np.float64)
    return np.concatenate([np.zeros(v.shape[:-1] + (1,)), v], -1)


def study_mul(a: ArrayLike, b: ArrayLike) -> F64:
    """Biquaternion products ``(p1 + d1 e)(p2 + d2 e) = p1 p2 + (p1 d2 + d1 p2) e``, ``(..., 8)``."""
    a = np.asarray(a, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64)
    p1, d1, p2, d2 = a[..., :4], a[..., 4:], b[..., :4], b[..., 4:]
    return np.concatenate([qmul(p1, p2), qmul(p1, d2) + qmul(d1, p2)], -1)


# --------------------------------------------------------------------------------------------
# Eqs. (4), (5) and (7)
# --------------------------------------------------------------------------------------------


def study_point(T: ArrayLike) -> F64:
    """Study points ``(..., 8)`` (|p| = 1, ``a0 >= 0`` where it is not zero) of poses
    ``(..., 4, 4)`` ``[[R, t], [0, 0, 0, 1]]``, by eqs. (4) and (5)."""
    T = np.asarray(T, dtype=np.float64)
    M = T[..., :3, :3]  # the paper's rotation block m_ij, i, j = 1..3
    m11, m12, m13 = M[..., 0, 0], M[..., 0, 1], M[..., 0, 2]
    m21, m22, m23 = M[..., 1, 0], M[..., 1, 1], M[..., 1, 2]
    m31, m32, m33 = M[..., 2, 0], M[..., 2, 1], M[..., 2, 2]
    # Eq. (4): the rows of 4 p p^T (with m00 = 1).
    rows = np.stack(
        [
            np.stack([1 + m11 + m22 + m33, m32 - m23, m13 - m31, m21 - m12], -1),
            np.stack([m32 - m23, 1 + m11 - m22 - m33, m12 + m21, m31 + m13], -1),
            np.stack([m13 - m31, m12 + m21, 1 - m11 + m22 - m33, m23 + m32], -1),
            np.stack([m21 - m12, m31 + m13, m23 + m32, 1 - m11 - m22 + m33], -1),
        ],
        -2,
    )
    k = np.argmax(np.stack([rows[..., i, i] for i in range(4)], -1), axis=-1)
    q = np.take_along_axis(rows, k[..., None, None], axis=-2)[..., 0, :]
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)  # the usual quaternion: R v = q v q̄
    q = np.where(q[..., :1] < 0, -q, q)
    p = qconj(q)
    d = -0.5 * qmul(p, pure(T[..., :3, 3]))  # eq. (5)
    return np.concatenate([p, d], -1)


def paper_matrix(a: ArrayLike) -> F64:
    """Eq. (7) with ``m31`` corrected: the 4x4 matrices ``H(a)`` (homogeneous coordinate
    first, ``m_ij`` row ``i``, column ``j``) of points ``(..., 8)``; quadratic in ``a``."""
    a = np.asarray(a, dtype=np.float64)
    a0, a1, a2, a3, a4, a5, a6, a7 = np.moveaxis(a, -1, 0)
    z = np.zeros_like(a0)
    m00 = a0 * a0 + a1 * a1 + a2 * a2 + a3 * a3
    m10 = 2 * (-a0 * a5 + a1 * a4 + a2 * a7 - a3 * a6)
    m20 = 2 * (-a0 * a6 - a1 * a7 + a2 * a4 + a3 * a5)
    m30 = 2 * (-a0 * a7 + a1 * a6 - a2 * a5 + a3 * a4)
    m11 = a0 * a0 + a1 * a1 - a2 * a2 - a3 * a3
    m12 = 2 * (a1 * a2 + a0 * a3)
    m13 = 2 * (a1 * a3 - a0 * a2)
    m21 = 2 * (a1 * a2 - a0 * a3)
    m22 = a0 * a0 - a1 * a1 + a2 * a2 - a3 * a3
    m23 = 2 * (a2 * a3 + a0 * a1)
    m31 = 2 * (a3 * a1 + a0 * a2)  # ERRATA E1 (printed: 2 (a2 a3 - a0 a1), a copy of m32)
    m32 = 2 * (a2 * a3 - a0 * a1)
    m33 = a0 * a0 - a1 * a1 - a2 * a2 + a3 * a3
    return np.stack(
        [
            np.stack([m00, z, z, z], -1),
            np.stack([m10, m11, m12, m13], -1),
            np.stack([m20, m21, m22, m23], -1),
            np.stack([m30, m31, m32, m33], -1),
        ],
        -2,
    )


def pose_of_paper_matrix(H: ArrayLike) -> F64:
    """Robotics poses ``[[R, t], [0, 0, 0, 1]]`` of eq. (7)'s matrices (divided by ``m00``)."""
    H = np.asarray(H, dtype=np.float64)
    T = np.zeros(H.shape)
    m00 = H[..., 0, 0][..., None, None]
    T[..., :3, :3] = H[..., 1:, 1:] / m00
    T[..., :3, 3] = H[..., 1:, 0] / m00[..., 0]
    T[..., 3, 3] = 1.0
    return T


def pose(a: ArrayLike) -> F64:
    """The poses of points ``(..., 8)`` with ``p ≠ 0`` by eq. (7): on Study's quadric the
    pose of the point, off it the pose of its projection from ``G^u``."""
    return pose_of_paper_matrix(paper_matrix(a))


def lift(poses: ArrayLike) -> F64:
    """The aligned lift: Study points with ``|p| = 1`` whose consecutive primal parts have a
    positive dot product (the first one with ``a0 >= 0``)."""
    a = study_point(poses)
    for i in range(1, len(a)):
        if a[i, :4] @ a[i - 1, :4] < 0:
            a[i] = -a[i]
    return a


def point_derivative(a: ArrayLike, twist: ArrayLike) -> F64:
    """The derivative ``ȧ = −½ a·(ω + v e)`` of a Study point moving with the spatial twist
    ``(ω, v)`` (Ṫ = [[ω^, v], [0, 0]] T; composition reverses in Study's mapping)."""
    w = np.asarray(twist, dtype=np.float64)
    sigma = np.concatenate([pure(w[..., :3]), pure(w[..., 3:])], -1)
    return -0.5 * study_mul(a, sigma)


# --------------------------------------------------------------------------------------------
# The motion
# --------------------------------------------------------------------------------------------


class CubicReference:
    """The cubic construction: C² cubic spline of the aligned lift, then eq. (7).

    ``ends`` is one of ``END_CONDITIONS`` or a pair of spatial twists ``(ξ_0, ξ_n)`` (each
    ``(ω, v)``, shape ``(6,)``). ``"periodic"`` needs the last pose equal to the first.
    """

    def __init__(self, poses: ArrayLike, params: ArrayLike, ends: Any = "not-a-knot") -> None:
        poses = np.asarray(poses, dtype=np.float64)
        t = np.asarray(params, dtype=np.float64)
        a = lift(poses)
        self.params = t
        self.points = a
        self.antiperiodic = False
        if isinstance(ends, str):
            if ends not in END_CONDITIONS:
                raise ValueError(f"unknown end condition {ends!r}")
            # scipy's not-a-knot through 2 (3) points is the line (the parabola).
            bc: Any = {"rest": "clamped"}.get(ends, ends)
            if ends == "periodic":
                if np.abs(poses[-1] - poses[0]).max() > 1e-12 * (1 + np.abs(poses[0]).max()):
                    raise ValueError("periodic ends need the last pose equal to the first")
                if a[-1, :4] @ a[0, :4] < 0:
                    # The rotation winds once: the curve must come back as -a_0. The
                    # antiperiodic spline is the periodic spline of the doubled data.
                    self.antiperiodic = True
                    period = t[-1] - t[0]
                    tt = np.concatenate([t, t[1:] + period])
                    aa = np.concatenate([a[:-1], -a[:-1], a[:1]])
                    self.spline = CubicSpline(tt, aa, bc_type="periodic")
                    return
                a = a.copy()
                a[-1] = a[0]  # the same representative at both ends, exactly
        else:
            w0, w1 = (np.asarray(w, dtype=np.float64) for w in ends)
            bc = ((1, point_derivative(a[0], w0)), (1, point_derivative(a[-1], w1)))
        self.spline = CubicSpline(t, a, bc_type=bc)

    def study(self, ts: ArrayLike) -> F64:
        """The spline's points ``(M, 8)`` (off the quadric in general)."""
        return np.asarray(self.spline(np.asarray(ts, dtype=np.float64)))

    def matrices(self, ts: ArrayLike) -> F64:
        """The poses ``(M, 4, 4)`` at the parameters ``ts``."""
        return pose(self.study(ts))

    def twists(self, ts: ArrayLike) -> F64:
        """The spatial twists ``(M, 6)`` = ``(ω, v)`` with ``Ṫ T⁻¹ = [[ω^, v], [0, 0]]``."""
        ts = np.asarray(ts, dtype=np.float64)
        c = self.spline(ts)
        dc = self.spline(ts, 1)
        H = paper_matrix(c)
        dH = 0.5 * (paper_matrix(c + dc) - paper_matrix(c - dc))  # exact: H is quadratic
        m00 = H[..., 0, 0][..., None, None]
        dm00 = dH[..., 0, 0][..., None, None]
        R, dR = H[..., 1:, 1:] / m00, (dH[..., 1:, 1:] * m00 - H[..., 1:, 1:] * dm00) / m00**2
        p = H[..., 1:, 0] / m00[..., 0]
        dp = (dH[..., 1:, 0] * m00[..., 0] - H[..., 1:, 0] * dm00[..., 0]) / m00[..., 0] ** 2
        W = dR @ np.swapaxes(R, -1, -2)
        w = 0.5 * np.stack([W[..., 2, 1] - W[..., 1, 2], W[..., 0, 2] - W[..., 2, 0], W[..., 1, 0] - W[..., 0, 1]], -1)
        v = dp - np.cross(w, p)
        return np.concatenate([w, v], -1)
