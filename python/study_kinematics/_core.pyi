"""Type stubs of the extension module ``study_kinematics._core`` (built from crates/study-py)."""

from collections.abc import Callable, Mapping
from typing import Any, Literal, final

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "__version__",
    "StudyError",
    "PoseError",
    "StudyPointError",
    "ParameterError",
    "DegenerateError",
    "ImageError",
    "FormatError",
    "study_from_matrix",
    "matrix_from_study",
    "normalize",
    "quadric_residual",
    "bilinear",
    "multiply",
    "conjugate",
    "e_conjugate",
    "transform_points",
    "change_frames",
    "is_conjugate",
    "study_from_quaternion",
    "quaternion_from_study",
    "study_from_dual_quaternion",
    "dual_quaternion_from_study",
    "MotionSpline",
    "Segment",
    "RetimedMotion",
    "retime",
    "reparametrize",
]

__version__: str

_F64 = NDArray[np.float64]

class StudyError(ValueError):
    """Base class of the errors of study_kinematics (a ValueError)."""

    kind: str | None
    """The core's name of the error, e.g. ``"NotOrthonormal"``."""
    index: int | None
    """The pose, parameter, joint, segment or batch item the error is about, if any."""
    other_index: int | None
    """The second pose an error names (the other of two conjugate poses), if any."""

class PoseError(StudyError): ...
class StudyPointError(StudyError): ...
class ParameterError(StudyError): ...
class DegenerateError(StudyError): ...
class ImageError(StudyError): ...
class FormatError(StudyError): ...

def study_from_matrix(T: ArrayLike, *, tol: float | None = None) -> _F64: ...
def matrix_from_study(a: ArrayLike) -> _F64: ...
def normalize(a: ArrayLike) -> _F64: ...
def quadric_residual(a: ArrayLike) -> float | _F64: ...
def conjugate(a: ArrayLike) -> _F64: ...
def e_conjugate(a: ArrayLike) -> _F64: ...
def bilinear(a: ArrayLike, b: ArrayLike) -> float | _F64: ...
def multiply(a: ArrayLike, b: ArrayLike) -> _F64: ...
def transform_points(a: ArrayLike, X: ArrayLike) -> _F64: ...
def change_frames(
    a: ArrayLike, *, fixed: ArrayLike | None = None, moving: ArrayLike | None = None
) -> _F64: ...
def is_conjugate(a: ArrayLike, b: ArrayLike, *, tol: float = 1e-9) -> bool | NDArray[np.bool_]: ...
def study_from_quaternion(q: ArrayLike, p: ArrayLike | None = None) -> _F64: ...
def quaternion_from_study(a: ArrayLike) -> tuple[_F64, _F64]: ...
def study_from_dual_quaternion(dq: ArrayLike) -> _F64: ...
def dual_quaternion_from_study(a: ArrayLike) -> _F64: ...

_End = Literal["not-a-knot", "natural", "rest", "periodic"]

@final
class Segment:
    """One segment of a MotionSpline: the cubic over ``[t_i, t_i+1]`` (method "cubic") or the
    quartic QB-curve over ``[t_2i, t_2i+2]`` (method "qb")."""

    @property
    def index(self) -> int: ...
    @property
    def params(self) -> _F64: ...
    @property
    def method(self) -> Literal["cubic", "qb"]: ...
    @property
    def control_points(self) -> _F64: ...
    @property
    def bezier_points(self) -> _F64: ...
    def curve_on_quadric(self) -> _F64: ...
    def point_path_bezier(self, X: ArrayLike) -> _F64: ...
    def matrices(self, t: ArrayLike) -> _F64: ...
    def study(self, t: ArrayLike) -> _F64: ...
    def twists(self, t: ArrayLike, frame: Literal["spatial", "body"] = "spatial") -> _F64: ...

@final
class MotionSpline:
    """A rational spline motion through given poses: the C2 cubic spline in Study's image space
    (method "cubic", the default) or the paper's Algorithm 1 (method "qb")."""

    def __new__(
        cls,
        poses: ArrayLike,
        params: ArrayLike | Literal["uniform", "chord"] | None = None,
        *,
        method: Literal["cubic", "qb"] = "cubic",
        ends: _End | tuple[_End | ArrayLike, _End | ArrayLike] | None = None,
        closure_tolerance: float | None = None,
        continuity: Literal["C1", "GC1"] | None = None,
        design_parameters: ArrayLike | None = None,
        end_poses: ArrayLike | None = None,
        image: Literal["auto", "study", "sphere", "cylinder"] | None = None,
        length_scale: float = 1.0,
        tolerance: float | None = None,
        image_tolerance: float | None = None,
        rigidity_tolerance: float | None = None,
        max_speed_ratio: float | None = 25.0,
    ) -> MotionSpline: ...
    @property
    def poses(self) -> _F64: ...
    def quality(self, samples: int = 16) -> dict[str, float]: ...
    def to_json(self, *, indent: int | None = None) -> str: ...
    @classmethod
    def from_json(cls, s: str) -> MotionSpline: ...
    def to_dict(self) -> dict[str, Any]: ...
    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> MotionSpline: ...
    def __reduce__(self) -> tuple[Callable[[str], MotionSpline], tuple[str]]: ...
    @property
    def params(self) -> _F64: ...
    @property
    def image(self) -> Literal["study", "sphere", "cylinder"]: ...
    @property
    def method(self) -> Literal["cubic", "qb"]: ...
    @property
    def continuity(self) -> Literal["C2", "C1", "GC1"]: ...
    @property
    def ends(self) -> tuple[_End | _F64, _End | _F64] | None: ...
    @property
    def parameter_range(self) -> tuple[float, float]: ...
    @property
    def segments(self) -> tuple[Segment, ...]: ...
    def matrices(self, t: ArrayLike, *, out: _F64 | None = None) -> _F64: ...
    def study(self, t: ArrayLike, *, out: _F64 | None = None) -> _F64: ...
    def twists(self, t: ArrayLike, frame: Literal["spatial", "body"] = "spatial") -> _F64: ...
    def points(self, t: ArrayLike, X: ArrayLike, *, out: _F64 | None = None) -> _F64: ...
    def __len__(self) -> int: ...
    def retime(
        self,
        *,
        angular_speed: float | None = None,
        angular_acceleration: float | None = None,
        speed: float | None = None,
        acceleration: float | None = None,
        points: ArrayLike | None = None,
        start: Literal["rest", "own-speed"] = "rest",
        end: Literal["rest", "own-speed"] = "rest",
        cells_per_piece: int = 0,
    ) -> RetimedMotion:
        """This motion run as fast as the limits allow (``retime``)."""
    def reparametrize(
        self,
        kind: Literal["arc-length", "angle"] = "arc-length",
        *,
        point: tuple[float, float, float] | None = None,
        tolerance: float = 1e-6,
    ) -> RetimedMotion:
        """This motion at constant speed (``reparametrize``)."""

@final
class RetimedMotion:
    """A motion retimed to limits: the pose at time ``tau`` is the motion's pose at
    ``t = s(tau)``, a C2 piecewise-quintic time law."""

    @property
    def limits(self) -> dict[str, Any] | None: ...
    @property
    def deviation(self) -> float | None: ...
    @property
    def duration(self) -> float: ...
    @property
    def knot_times(self) -> _F64: ...
    @property
    def nodes(self) -> _F64: ...
    def time_law(self, tau: ArrayLike) -> _F64: ...
    def matrices(self, tau: ArrayLike) -> _F64: ...
    def twists(self, tau: ArrayLike, frame: Literal["spatial", "body"] = "spatial") -> _F64: ...
    def kinematics(self, tau: ArrayLike, point: tuple[float, float, float] | ArrayLike | None = None) -> dict[str, _F64]: ...
    def cell_bezier(self, cell: int) -> _F64: ...
    def certified_ratios(
        self,
        cell: int,
        *,
        angular_speed: float | None = None,
        angular_acceleration: float | None = None,
        speed: float | None = None,
        acceleration: float | None = None,
        points: ArrayLike | None = None,
    ) -> _F64: ...
    def to_json(self, indent: int | None = None) -> str: ...
    @staticmethod
    def from_json(s: str) -> RetimedMotion: ...

def retime(
    motion: MotionSpline,
    *,
    angular_speed: float | None = None,
    angular_acceleration: float | None = None,
    speed: float | None = None,
    acceleration: float | None = None,
    points: ArrayLike | None = None,
    start: Literal["rest", "own-speed"] = "rest",
    end: Literal["rest", "own-speed"] = "rest",
    cells_per_piece: int = 0,
) -> RetimedMotion: ...
def reparametrize(
    motion: MotionSpline,
    kind: Literal["arc-length", "angle"] = "arc-length",
    *,
    point: tuple[float, float, float] | None = None,
    tolerance: float = 1e-6,
) -> RetimedMotion: ...
