"""Rational motion design with Study's kinematic mapping.

After A. Gfrerrer, *Study's kinematic mapping – a tool for motion design*: rigid-body poses
become points of Study's quadric ``M6`` in ``P^7``, and a motion through given poses becomes a
rational curve on the quadric, built from conics and quartic QB-curves (Algorithm 1). The
computations are done by the Rust crate ``study-core``; this package converts numpy arrays.

Conventions
-----------
* Poses are the usual robotics matrices ``T = [[R, p], [0, 0, 0, 1]]`` acting on column
  vectors, shape ``(4, 4)`` or ``(N, 4, 4)``.
* Study points are in the paper's order ``a = (a0, ..., a7)``, scalar first: the
  biquaternion ``p + d e`` with ``p = (a0, a1, a2, a3)`` and ``d = (a4, a5, a6, a7)``, shape
  ``(8,)`` or ``(N, 8)``. They are projective: any nonzero multiple is the same point.
* ``p`` is the *conjugate* of the usual rotation quaternion ``q`` (``R v = q v q̄``), and
  ``a`` is the conjugate of the usual unit dual quaternion ``q + ½ ε t q`` (pytransform3d's
  ``(pw, px, py, pz, qw, qx, qy, qz)``).
* Composition reverses: the pose ``T_b @ T_a`` ("first a, then b") has the Study point
  ``multiply(a, b)``.
* Results are float64; inputs may be float32 or float64 arrays of any strides, or lists.

Example
-------
>>> import numpy as np, study_kinematics as sk
>>> poses = np.array([np.eye(4)] * 5)
>>> for i in range(5):
...     c, s = np.cos(0.4 * i), np.sin(0.4 * i)
...     poses[i, :3, :3] = [[c, -s, 0], [s, c, 0], [0, 0, 1]]
...     poses[i, :3, 3] = [i, 0.2 * i * i, 0.3 * i]
>>> m = sk.MotionSpline(poses)
>>> bool(np.allclose(m.matrices(m.params), poses))
True
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._core import (
    DegenerateError,
    FormatError,
    ImageError,
    MotionSpline,
    ParameterError,
    PoseError,
    RetimedMotion,
    Segment,
    StudyError,
    StudyPointError,
    __version__,
    bilinear,
    change_frames,
    conjugate,
    dual_quaternion_from_study,
    e_conjugate,
    is_conjugate,
    matrix_from_study,
    multiply,
    normalize,
    quadric_residual,
    quaternion_from_study,
    reparametrize,
    retime,
    study_from_dual_quaternion,
    study_from_matrix,
    study_from_quaternion,
    transform_points,
)

if TYPE_CHECKING:
    from scipy.spatial.transform import Rotation

__all__ = [
    "DegenerateError",
    "FormatError",
    "ImageError",
    "MotionSpline",
    "ParameterError",
    "PoseError",
    "RetimedMotion",
    "Segment",
    "StudyError",
    "StudyPointError",
    "__version__",
    "bilinear",
    "change_frames",
    "conjugate",
    "dual_quaternion_from_study",
    "e_conjugate",
    "example_poses",
    "is_conjugate",
    "matrix_from_study",
    "multiply",
    "normalize",
    "quadric_residual",
    "quaternion_from_study",
    "reparametrize",
    "retime",
    "rotation_from_study",
    "study_from_dual_quaternion",
    "study_from_matrix",
    "study_from_quaternion",
    "study_from_rotation",
    "transform_points",
]


def _retime(self: MotionSpline, **limits: Any) -> RetimedMotion:
    """This motion run as fast as the limits allow: see ``retime``."""
    return retime(self, **limits)


def _reparametrize(self: MotionSpline, kind: str = "arc-length", **options: Any) -> RetimedMotion:
    """This motion at constant speed: see ``reparametrize``."""
    return reparametrize(self, kind, **options)  # type: ignore[arg-type]


EXAMPLES = {
    "pick_and_place": "data/pick_and_place.json",
    "ur5e_sweep": "data/poses.json",
}
"""The example data shipped with the package (copies of ``tests/data``)."""


def example_poses(name: str = "pick_and_place") -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The poses ``(N, 4, 4)`` and time stamps ``(N,)`` of an example shipped with the package,
    readable from any folder: ``"pick_and_place"`` (flange poses of a UR5e arm along a
    pick-and-place cycle, on which the paper's Algorithm 1 loops; the demo's data) or
    ``"ur5e_sweep"`` (a smooth sweep of all six joints).

    >>> P, t = example_poses("ur5e_sweep")
    >>> P.shape, t.shape
    ((9, 4, 4), (9,))
    """
    import json
    from importlib import resources

    if name not in EXAMPLES:
        raise ValueError(f"example must be one of {', '.join(map(repr, EXAMPLES))}, got {name!r}")
    text = resources.files("study_kinematics").joinpath(EXAMPLES[name]).read_text(encoding="utf-8")
    data = json.loads(text)
    return np.asarray(data["poses"], dtype=np.float64), np.asarray(data["params"], dtype=np.float64)


# Thin methods over the extension's functions (the class is defined in Rust).
MotionSpline.retime = _retime  # type: ignore[method-assign]
MotionSpline.reparametrize = _reparametrize  # type: ignore[method-assign]


def study_from_rotation(rotation: Rotation, translation: ArrayLike | None = None) -> NDArray[np.float64]:
    """The Study points of a scipy ``Rotation`` (single or stacked) and translations.

    ``translation`` has shape ``(3,)`` or ``(N, 3)`` (default zero); the result ``(8,)`` or
    ``(N, 8)``, normalised like ``study_from_matrix``. Only reorders scipy's scalar-last
    quaternion ``(x, y, z, w)`` to scalar first and calls ``study_from_quaternion``.
    """
    q = np.asarray(rotation.as_quat(), dtype=np.float64)
    return study_from_quaternion(q[..., [3, 0, 1, 2]], translation)


def rotation_from_study(a: ArrayLike) -> tuple[Rotation, NDArray[np.float64]]:
    """The scipy ``Rotation`` and the translation of each Study point.

    ``a`` has shape ``(8,)`` or ``(N, 8)`` (any nonzero representative); returns a single or
    stacked ``Rotation`` and translations of shape ``(3,)`` or ``(N, 3)``. Only reorders the
    quaternion of ``quaternion_from_study`` to scipy's scalar-last order. Needs scipy.
    """
    from scipy.spatial.transform import Rotation

    q, p = quaternion_from_study(a)
    return Rotation.from_quat(q[..., [1, 2, 3, 0]]), p
