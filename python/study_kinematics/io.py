"""Reading and writing trajectories in the file formats robotics people keep poses in.

``read(path)`` gives a :class:`Trajectory` (poses ``(N, 4, 4)``, time stamps ``(N,)`` or
``None``); ``write(path, poses, times)`` writes one. The format is guessed from the file's
extension and content where that is unambiguous; otherwise pass ``format=``.

Formats
-------
``tum``
    One pose a line, ``timestamp tx ty tz qx qy qz qw``, separated by spaces; lines starting
    with ``#`` are comments (the TUM RGB-D benchmark's and ``evo``'s format). The quaternion is
    **scalar last**, like scipy's ``Rotation.as_quat()``.
``kitti``
    One pose a line, the 12 numbers of the 3x4 matrix ``[R | t]`` row by row (KITTI odometry).
    No time stamps in the file: pass ``times=`` (an array or a *times file*, below).
``euroc``
    EuRoC / ASL CSV: a header line starting with ``#``, then
    ``timestamp [ns], p_x, p_y, p_z, q_w, q_x, q_y, q_z`` separated by commas; the time stamps
    are integer nanoseconds and the quaternion is **scalar first**. Further columns (the
    velocities and biases of the ground-truth files) are ignored.
``csv``
    Comma (or tab, semicolon, space) separated values under a header that names the columns, in
    any order; columns with other names are ignored. The names are matched after lowercasing,
    dropping a leading ``#`` or ``%`` and a unit in brackets (``[m]``, ``(s)``), and turning
    other punctuation into ``_``:

    * time (optional): ``t``, ``time``, ``times``, ``timestamp``, ``stamp``, in seconds, or in
      the unit given as a suffix (``time_ns``, ``t_ms``) or in brackets (``timestamp [ns]``);
      units ``s``, ``ms``, ``us``, ``ns``;
    * position: ``x``, ``y``, ``z``, ``tx`` .. ``tz``, ``px`` .. ``pz``, or ``<word>_x`` .. with
      the word ``t``, ``p``, ``pos``, ``position``, ``trans`` or ``translation`` (also as the last
      word of a longer prefix, e.g. ``field.pose.position.x``);
    * orientation: ``qx``, ``qy``, ``qz``, ``qw``, or ``<word>_x`` .. ``<word>_w`` with the word
      ``q``, ``quat``, ``quaternion`` or ``orientation``.

    ``write`` writes the header ``t,x,y,z,qx,qy,qz,qw`` (no ``t`` without times).
``npy``
    A numpy ``.npy`` array of shape ``(N, 4, 4)`` (or ``(N, 3, 4)``); no time stamps: pass
    ``times=`` as for ``kitti``.
``json``
    ``{"times": [...], "poses": [[4x4], ...], "description": "..."}`` (``params`` is accepted
    for ``times``: the demo's data file ``tests/data/poses.json``), or a plain list of 4x4
    matrices.
``motion``
    A saved motion (``MotionSpline.to_json()``, docs/motion-format.md): its poses and
    parameters, and the motion itself as :attr:`Trajectory.motion`.

A *times file* (for ``kitti`` and ``npy``, and the command line's ``--times``) holds one time
in seconds a line (``#`` comments allowed, KITTI's ``times.txt``) or is a ``.npy`` of shape
``(N,)``. ``write`` writes the times of a ``kitti`` or ``npy`` trajectory to one, by default
beside the output as ``<name>.times.txt``; ``read`` reads them only when asked (``times=``).

Conventions
-----------
* A pose is the matrix ``T = [[R, t], [0, 0, 0, 1]]`` mapping coordinates in the moving frame
  (the body, camera, sensor) to the fixed frame (world): ``x_world = R x_body + t``. That is
  the meaning of all the formats above (TUM, KITTI and EuRoC store ``T_world_body``).
* Quaternions are Hamilton's (``i j = k``) and act as ``R v = q v q̄``: the same as scipy's
  ``Rotation.from_quat`` on ``(x, y, z, w)`` and ``Rotation.from_quat(..., scalar_first=True)``
  on ``(w, x, y, z)``, and Eigen's. ``write`` writes unit quaternions with ``w >= 0``.
* Times are float64 seconds. EuRoC's integer nanoseconds are converted (``ns * 1e-9``); at
  today's Unix times (1.7e9 s) a float64 resolves about 0.24 µs, so nanoseconds survive a
  round trip through seconds to within that.
* Numbers are written with ``digits`` significant digits (default 12; 17 round-trips every
  float64 exactly), times in shortest round-trip form.

Bad data
--------
A file that cannot be read raises :class:`TrajectoryError` (a ``FormatError``, hence a
``ValueError``) naming the file, the line (or the pose) and what is wrong. Data that can be
repaired is repaired with a warning (:class:`TrajectoryWarning` and its subclasses):

* a quaternion whose norm differs from 1 by more than ``tolerance`` is normalised
  (:class:`QuaternionNormalizedWarning`; within ``tolerance`` silently);
* a rotation block that is not orthonormal within ``tolerance`` (``max |RᵀR - I|``) is replaced
  by the nearest rotation (SVD, :class:`RotationOrthonormalizedWarning`; within ``tolerance``
  silently); a reflection or a singular block is an error;
* repeated time stamps: the later poses are dropped with a :class:`DuplicateTimeWarning`
  (``duplicates="drop"``, the default) or are an error (``duplicates="error"``); time stamps
  that decrease are always an error.

Writing is atomic: the data goes to a temporary file in the output's directory that is renamed
over the output only when complete, so a failed write leaves the old file (or none).
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import re
import tempfile
import warnings
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._core import FormatError, MotionSpline, StudyError

__all__ = [
    "FORMATS",
    "DuplicateTimeWarning",
    "QuaternionNormalizedWarning",
    "RotationOrthonormalizedWarning",
    "Trajectory",
    "TrajectoryError",
    "TrajectoryWarning",
    "UnknownFormatError",
    "guess_format",
    "read",
    "read_times",
    "times_path_for",
    "write",
    "write_times",
]

FORMATS = ("tum", "kitti", "euroc", "csv", "npy", "json", "motion")
"""The formats :func:`read` and :func:`write` know."""

Progress = Callable[[int, int], None]
"""A progress callback, called as ``progress(done, total)`` during long reads and writes."""

_EXTENSIONS: dict[str, tuple[str, ...]] = {
    ".tum": ("tum",),
    ".kitti": ("kitti",),
    ".txt": ("tum", "kitti"),
    ".csv": ("csv", "euroc"),
    ".npy": ("npy",),
    ".json": ("json", "motion"),
}
"""The formats each extension may hold; for writing, the first is the default where the
extension alone decides (``.csv`` -> ``csv``, ``.json`` -> ``json``), except ``.txt``."""

_TUM_COLUMNS = "timestamp tx ty tz qx qy qz qw"
_KITTI_COLUMNS = "r11 r12 r13 tx r21 r22 r23 ty r31 r32 r33 tz"
_EUROC_HEADER = (
    "#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w [],q_RS_x [],q_RS_y [],q_RS_z []"
)
_CHUNK = 20_000
"""Lines per progress report and per formatted block when writing."""


class TrajectoryError(FormatError):
    """A trajectory file that cannot be read or written, or data that cannot be saved.

    The message starts with the file and the line (or the pose) it is about; the attributes
    ``path``, ``line`` (1-based, ``None`` if not a line of a text file), ``index`` (the pose,
    0-based in the file's order, if known) and ``reason`` (the message without the place) give
    them separately.
    """

    path: str | None
    line: int | None
    reason: str

    def __init__(
        self,
        path: str | os.PathLike[str] | None,
        reason: str,
        line: int | None = None,
        index: int | None = None,
    ):
        self.path = None if path is None else os.fspath(path)
        self.line = line
        self.index = index
        self.reason = reason
        where = self.path if self.path is not None else "<data>"
        if line is not None:
            where += f", line {line}"
        elif index is not None:
            where += f", pose {index}"
        super().__init__(f"{where}: {reason}")

    def __reduce__(self) -> tuple[Any, ...]:
        return (type(self), (self.path, self.reason, self.line, self.index))


class UnknownFormatError(TrajectoryError):
    """The format cannot be told from the extension and the content: pass ``format=``."""


class TrajectoryWarning(UserWarning):
    """Data in a trajectory file was repaired (the message says where and how)."""


class QuaternionNormalizedWarning(TrajectoryWarning):
    """Quaternions whose norm was further from 1 than the tolerance were normalised."""


class RotationOrthonormalizedWarning(TrajectoryWarning):
    """Rotation blocks further from orthonormal than the tolerance were replaced by the nearest
    rotation."""


class DuplicateTimeWarning(TrajectoryWarning):
    """Poses with a repeated time stamp were dropped (the first of each run is kept)."""


@dataclass(frozen=True, eq=False)
class Trajectory:
    """Poses read from a file, with their time stamps.

    ``poses`` has shape ``(N, 4, 4)`` (rotation blocks exactly orthonormal), ``times`` shape
    ``(N,)``, strictly increasing, in seconds, or ``None`` if the file has none. ``lines`` are
    the 1-based lines of the poses in a text file (``None`` for ``npy``, ``json`` and
    ``motion``), so that a later error about pose ``i`` can name ``where(i)``. ``motion`` is the
    loaded motion of a ``motion`` file.
    """

    poses: NDArray[np.float64]
    times: NDArray[np.float64] | None
    format: str
    path: Path | None = None
    lines: NDArray[np.int64] | None = None
    times_path: Path | None = None
    description: str | None = None
    motion: MotionSpline | None = None

    def __len__(self) -> int:
        return len(self.poses)

    def where(self, i: int) -> str:
        """Where pose ``i`` is in the file: ``"line 12"`` or ``"pose 12"``."""
        return f"line {int(self.lines[i])}" if self.lines is not None else f"pose {i}"


# --------------------------------------------------------------------------------------------
# Rotations and quaternions


def _matrices(R: NDArray[np.float64], t: NDArray[np.float64]) -> NDArray[np.float64]:
    T = np.zeros((len(R), 4, 4))
    T[:, :3, :3] = R
    T[:, :3, 3] = t
    T[:, 3, 3] = 1.0
    return T


def _rotations_from_quaternions(q: NDArray[np.float64]) -> NDArray[np.float64]:
    """The rotation matrices of unit quaternions ``(w, x, y, z)``, shape ``(N, 3, 3)``."""
    w, x, y, z = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], axis=-1),
            np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], axis=-1),
            np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], axis=-1),
        ],
        axis=-2,
    )


def _components(R: NDArray[np.float64]) -> NDArray[np.float64]:
    """``R`` ``(N, 3, 3)`` as ``(3, 3, N)``, contiguous: each entry's values side by side, so
    that the elementwise arithmetic below runs on contiguous memory (several times faster for
    many small matrices than strided views or stacked matrix products)."""
    return np.ascontiguousarray(np.moveaxis(R, 0, -1))


def _quaternions_from_rotations(R: NDArray[np.float64]) -> NDArray[np.float64]:
    """The unit quaternions ``(w, x, y, z)``, ``w >= 0``, of rotation matrices ``(N, 3, 3)``.

    Shepperd's method: of ``4w², 4x², 4y², 4z²`` (from the diagonal) the largest, ``4 q_j²``,
    and the off-diagonal sums and differences give ``4 q_j (w, x, y, z)``, which is normalised;
    no component is found from a small difference of squares or by dividing by a small number.
    """
    m = _components(R)
    m00, m11, m22 = m[0, 0], m[1, 1], m[2, 2]
    squares = np.stack([1 + m00 + m11 + m22, 1 + m00 - m11 - m22, 1 - m00 + m11 - m22, 1 - m00 - m11 + m22])
    k = np.argmax(squares, axis=0)
    zy_yz, xz_zx, yx_xy = m[2, 1] - m[1, 2], m[0, 2] - m[2, 0], m[1, 0] - m[0, 1]
    xy, xz, yz = m[0, 1] + m[1, 0], m[0, 2] + m[2, 0], m[1, 2] + m[2, 1]
    cases = (
        (squares[0], zy_yz, xz_zx, yx_xy),  # 4w (w, x, y, z)
        (zy_yz, squares[1], xy, xz),  # 4x (w, x, y, z)
        (xz_zx, xy, squares[2], yz),  # 4y (w, x, y, z)
        (yx_xy, xz, yz, squares[3]),  # 4z (w, x, y, z)
    )
    q = np.empty((4, len(R)))
    for j, case in enumerate(cases):
        rows = k == j
        for c in range(4):
            q[c, rows] = case[c][rows]
    q *= np.where(q[0] < 0, -1.0, 1.0) / np.sqrt(q[0] ** 2 + q[1] ** 2 + q[2] ** 2 + q[3] ** 2)
    out: NDArray[np.float64] = q.T
    return out


@dataclass
class _Notes:
    """What a reader repaired, to be warned about once the file is read."""

    items: list[tuple[type[TrajectoryWarning], str]]

    def add(self, category: type[TrajectoryWarning], message: str) -> None:
        self.items.append((category, message))


def _places(where: Callable[[int], str], idx: NDArray[np.intp], limit: int = 3) -> str:
    shown = ", ".join(where(int(i)) for i in idx[:limit])
    return shown + (f" and {len(idx) - limit} more" if len(idx) > limit else "")


def _unit_quaternions(
    path: str,
    q: NDArray[np.float64],
    where: Callable[[int], str],
    line_of: Callable[[int], int | None],
    tolerance: float,
    notes: _Notes,
) -> NDArray[np.float64]:
    """``q`` (scalar first) normalised; zero quaternions are an error, norms further from 1
    than ``tolerance`` a warning."""
    norm = np.linalg.norm(q, axis=1)
    zero = np.flatnonzero(norm < 1e-9)
    if zero.size:
        i = int(zero[0])
        raise TrajectoryError(path, "the quaternion is zero; it gives no rotation", line=line_of(i), index=i)
    off = np.abs(norm - 1.0)
    far = np.flatnonzero(off > tolerance)
    if far.size:
        worst = int(far[np.argmax(off[far])])
        notes.add(
            QuaternionNormalizedWarning,
            f"{path}: {far.size} quaternion(s) of norm further from 1 than {tolerance:g} normalised "
            f"({_places(where, far)}; largest |norm - 1| = {off[worst]:.3g} at {where(worst)})",
        )
    unit: NDArray[np.float64] = q / norm[:, None]
    return unit


def _gram_deviation(R: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """``max |RᵀR - I|`` and ``det R`` of each block of ``R`` ``(N, 3, 3)``, from the columns."""
    m = _components(R)
    c0, c1, c2 = m[:, 0], m[:, 1], m[:, 2]  # the columns, (3, N) each

    def dot(a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
        d: NDArray[np.float64] = a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
        return d

    dev = np.abs(dot(c0, c0) - 1.0)
    for d in (
        np.abs(dot(c1, c1) - 1.0),
        np.abs(dot(c2, c2) - 1.0),
        np.abs(dot(c0, c1)),
        np.abs(dot(c0, c2)),
        np.abs(dot(c1, c2)),
    ):
        np.maximum(dev, d, out=dev)
    cross = np.stack(
        [c1[1] * c2[2] - c1[2] * c2[1], c1[2] * c2[0] - c1[0] * c2[2], c1[0] * c2[1] - c1[1] * c2[0]]
    )
    return dev, dot(c0, cross)


def _nearest_rotations(
    path: str,
    R: NDArray[np.float64],
    where: Callable[[int], str],
    line_of: Callable[[int], int | None],
    tolerance: float,
    notes: _Notes,
) -> NDArray[np.float64]:
    """``R`` ``(N, 3, 3)`` with every block replaced by the nearest rotation (SVD, ``U Vᵀ``)
    unless already orthonormal to round-off; further than ``tolerance`` a warning; a
    reflection or a singular block is an error."""
    dev, det = _gram_deviation(R)
    todo = np.flatnonzero(dev > 1e-12)
    bad = np.flatnonzero(~(det > 0))
    if bad.size:
        i = int(bad[0])
        what = "a reflection (determinant < 0)" if det[i] < 0 else "singular (determinant 0)"
        raise TrajectoryError(path, f"the rotation block is {what}, not a rotation", line=line_of(i), index=i)
    if todo.size == 0:
        return R
    u, s, vt = np.linalg.svd(R[todo])
    small = np.flatnonzero(s[:, -1] < 1e-6 * np.maximum(s[:, 0], 1e-300))
    if small.size:
        i = int(todo[small[0]])
        raise TrajectoryError(
            path, "the rotation block is singular, not a rotation", line=line_of(i), index=i
        )
    R = R.copy()
    R[todo] = u @ vt
    far = todo[dev[todo] > tolerance]
    if far.size:
        worst = int(far[np.argmax(dev[far])])
        notes.add(
            RotationOrthonormalizedWarning,
            f"{path}: {far.size} rotation block(s) further from orthonormal than {tolerance:g} replaced by "
            f"the nearest rotation ({_places(where, far)}; largest max|RᵀR - I| = {dev[worst]:.3g} at "
            f"{where(worst)})",
        )
    return R


# --------------------------------------------------------------------------------------------
# Text parsing


@dataclass
class _Table:
    """The data lines of a text file: their fields and 1-based line numbers."""

    rows: list[list[str]]
    lines: list[int]


def _text(path: Path) -> str:
    try:
        return path.read_text(encoding="utf-8-sig")
    except UnicodeDecodeError as e:
        raise TrajectoryError(path, f"not a text file (byte {e.start} is not UTF-8)") from None


def _fast_numbers(
    text: str,
    *,
    sep: str | None,
    columns: int,
    start: int = 0,
    usecols: Sequence[int] | None = None,
    dtype: type = np.float64,
    at_least: bool = False,
    progress: Progress | None = None,
) -> tuple[NDArray[Any], list[int]] | None:
    """The numbers of the data lines (after the first ``start`` lines; blank lines and lines
    starting with ``#`` skipped) by numpy's C parser, with the lines' 1-based numbers, if every
    line has ``columns`` fields (at least, with ``at_least``) of finite numbers in ``usecols``;
    else ``None``, and the slow path (:func:`_data_lines`, :func:`_numbers`) names the line."""
    lines = text.splitlines()
    numbers = [no for no in range(start, len(lines)) if (s := lines[no].lstrip()) and s[0] != "#"]
    data = [lines[no] for no in numbers]
    if sep is not None:
        counts = {line.rstrip().rstrip(sep).count(sep) + 1 for line in data}
        if counts and (min(counts) < columns if at_least else counts != {columns}):
            return None
    width = len(usecols) if usecols is not None else columns
    blocks: list[NDArray[Any]] = [np.zeros((0, width), dtype=dtype)]
    try:
        for a in range(0, len(data), 5 * _CHUNK):
            block: NDArray[Any] = np.loadtxt(
                data[a : a + 5 * _CHUNK], delimiter=sep, usecols=usecols, dtype=dtype, comments=None, ndmin=2
            )
            if block.shape[1] != width:
                return None
            blocks.append(block)
            if progress is not None:
                progress(a + len(block), len(data))
    except ValueError:
        return None
    values = np.concatenate(blocks)
    if values.dtype.kind == "f" and not np.isfinite(values).all():
        return None
    return values, [no + 1 for no in numbers]


def _data_lines(text: str, sep: str | None, start: int = 0, progress: Progress | None = None) -> _Table:
    """Split the lines after the first ``start`` lines into fields; blank lines and lines
    starting with ``#`` are skipped."""
    rows: list[list[str]] = []
    numbers: list[int] = []
    all_lines = text.splitlines()
    total = len(all_lines)
    for no in range(start, total):
        s = all_lines[no].strip()
        if not s or s[0] == "#":
            continue
        rows.append(s.split(sep) if sep is None else [f.strip() for f in s.rstrip(sep).split(sep)])
        numbers.append(no + 1)
        if progress is not None and no % _CHUNK == 0:
            progress(no, total)
    return _Table(rows, numbers)


def _values(n: int) -> str:
    return "1 value" if n == 1 else f"{n} values"


def _numbers(path: str, table: _Table, count: int, columns: str, fmt: str) -> NDArray[np.float64]:
    """The fields as an ``(N, count)`` float array; a line with another number of fields, a
    field that is not a number and a number that is not finite are errors naming the line."""
    for fields, no in zip(table.rows, table.lines):
        if len(fields) != count:
            raise TrajectoryError(
                path, f"{_values(len(fields))}, a {fmt} line has {count} ({columns})", line=no
            )
    if not table.rows:
        return np.zeros((0, count))
    try:
        values = np.array(table.rows, dtype=np.float64)
    except ValueError:
        for fields, no in zip(table.rows, table.lines):
            for k, f in enumerate(fields):
                try:
                    float(f)
                except ValueError:
                    name = columns.split()[k] if len(columns.split()) == count else f"column {k + 1}"
                    raise TrajectoryError(path, f"{f!r} is not a number ({name})", line=no) from None
        raise  # pragma: no cover - np.array and float() agree on what a number is
    bad = ~np.isfinite(values)
    if bad.any():
        r, k = np.argwhere(bad)[0]
        name = columns.split()[k] if len(columns.split()) == count else f"column {k + 1}"
        raise TrajectoryError(
            path, f"{table.rows[r][k]!r} is not a finite number ({name})", line=table.lines[r]
        )
    return values


def _check_times(
    path: str,
    times: NDArray[np.float64],
    where: Callable[[int], str],
    line_of: Callable[[int], int | None],
    duplicates: str,
    notes: _Notes,
) -> NDArray[np.bool_]:
    """Which poses to keep: time stamps must increase; repeated ones are dropped with a warning
    or are an error, as ``duplicates`` says."""
    bad = np.flatnonzero(~np.isfinite(times))
    if bad.size:
        i = int(bad[0])
        raise TrajectoryError(
            path, f"the time stamp {times[i]} is not a finite number", line=line_of(i), index=i
        )
    step = np.diff(times)
    back = np.flatnonzero(step < 0)
    if back.size:
        i = int(back[0]) + 1
        raise TrajectoryError(
            path,
            f"time stamps must increase: {float(times[i])!r} follows {float(times[i - 1])!r} "
            f"({where(i - 1)})",
            line=line_of(i),
            index=i,
        )
    same = np.flatnonzero(step == 0) + 1
    keep = np.ones(len(times), dtype=bool)
    if same.size:
        if duplicates == "error":
            i = int(same[0])
            raise TrajectoryError(
                path,
                f"the time stamp {float(times[i])!r} repeats that of {where(i - 1)} (duplicates='drop' drops "
                "such poses)",
                line=line_of(i),
                index=i,
            )
        keep[same] = False
        notes.add(
            DuplicateTimeWarning,
            f"{path}: {same.size} pose(s) with a repeated time stamp dropped ({_places(where, same)}; the "
            "first pose of each time is kept)",
        )
    return keep


# --------------------------------------------------------------------------------------------
# Guessing the format


def _first_data_line(text: str) -> tuple[str | None, str | None]:
    """The first non-blank line and the first non-blank line that is not a comment."""
    first = data = None
    for line in text.splitlines():
        s = line.strip()
        if not s:
            continue
        if first is None:
            first = s
        if s[0] != "#":
            data = s
            break
    return first, data


def _is_number(s: str) -> bool:
    try:
        float(s)
    except ValueError:
        return False
    return True


def _looks_like_euroc(header: str) -> bool:
    h = header.lower().replace(" ", "")
    return "p_rs_r_x" in h or ("q_rs_w" in h) or h.startswith("#timestamp[ns],")


def _guess_text(text: str) -> str | None:
    """The text format the content shows, or ``None`` if it does not decide."""
    first, data = _first_data_line(text)
    if first is None:
        return None
    if _looks_like_euroc(first):
        return "euroc"
    if data is None:
        return None
    separated = re.search(r"[,;]", data) is not None
    fields = [f.strip() for f in re.split(r"[,;]", data)] if separated else data.split()
    if not all(_is_number(f) for f in fields if f):
        return "csv"  # a header of names before the numbers
    if separated:
        return None  # numbers separated by commas without a header: EuRoC's or someone's own
    return {8: "tum", 12: "kitti"}.get(len(fields))  # spaces or tabs


def guess_format(
    path: str | os.PathLike[str], *, for_writing: bool = False, preferred: str | None = None
) -> str:
    """The format of ``path``, from its extension and (for reading) its content.

    For reading, the content decides where it can (an ``.npy`` header, JSON and a saved
    motion's ``"format"`` key, an EuRoC header, a header of column names, lines of 8 or 12
    numbers), else an extension that allows one format only (``.tum``, ``.kitti``, ``.npy``).
    For writing only the extension is known: ``preferred`` (the input's format, say) is used if
    the extension allows it (or is not one of ours), else the extension's first format
    (``.csv``: csv, ``.json``: json; ``.txt``, TUM or KITTI, needs ``preferred``). Raises
    :class:`UnknownFormatError` (asking for ``format=``) where that does not decide.
    """
    p = Path(path)
    allowed = _EXTENSIONS.get(p.suffix.lower())
    if for_writing:
        if preferred is not None and (allowed is None or preferred in allowed):
            return preferred
        if allowed is not None and p.suffix.lower() != ".txt":
            return allowed[0]
        raise UnknownFormatError(
            p,
            f"cannot tell the output format from the extension {p.suffix or '(none)'!r}; give format= "
            f"(one of {', '.join(FORMATS)})",
        )
    with open(p, "rb") as f:
        head = f.read(6)
    if head == b"\x93NUMPY":
        found: str | None = "npy"
    else:
        text = _text(p)
        stripped = text.lstrip()
        if stripped[:1] in ("{", "["):
            found = "json"
            try:
                data = json.loads(text)
                if isinstance(data, dict) and data.get("format") == "study-motion":
                    found = "motion"
            except ValueError:
                pass  # the json reader reports it with the line
        else:
            found = _guess_text(text)
    if found is not None:
        return found
    if allowed is not None and len(allowed) == 1:
        return allowed[0]
    raise UnknownFormatError(
        p,
        f"cannot tell the format from the content or the extension {p.suffix or '(none)'!r}; "
        f"give format= (one of {', '.join(FORMATS)})",
    )


# --------------------------------------------------------------------------------------------
# Readers


def _pose_rows(
    path: str,
    t: NDArray[np.float64] | None,
    position: NDArray[np.float64],
    q_wxyz: NDArray[np.float64],
    lines: Sequence[int],
    tolerance: float,
    duplicates: str,
    notes: _Notes,
    fmt: str,
) -> Trajectory:
    line_arr = np.asarray(lines, dtype=np.int64)

    def where(i: int) -> str:
        return f"line {int(line_arr[i])}"

    def line_of(i: int) -> int | None:
        return int(line_arr[i])

    q = _unit_quaternions(path, q_wxyz, where, line_of, tolerance, notes)
    poses = _matrices(_rotations_from_quaternions(q), position)
    if t is not None:
        keep = _check_times(path, t, where, line_of, duplicates, notes)
        poses, t, line_arr = poses[keep], t[keep], line_arr[keep]
    return Trajectory(poses, t, fmt, Path(path), line_arr)


def _read_tum(
    path: str, text: str, tolerance: float, duplicates: str, notes: _Notes, progress: Progress | None
) -> Trajectory:
    fast = _fast_numbers(text, sep=None, columns=8, progress=progress)
    if fast is None:
        table = _data_lines(text, None, progress=progress)
        fast = _numbers(path, table, 8, _TUM_COLUMNS, "TUM"), table.lines
    v, lines = fast
    return _pose_rows(
        path, v[:, 0], v[:, 1:4], v[:, [7, 4, 5, 6]], lines, tolerance, duplicates, notes, "tum"
    )


def _read_euroc(
    path: str, text: str, tolerance: float, duplicates: str, notes: _Notes, progress: Progress | None
) -> Trajectory:
    fast = _fast_numbers(text, sep=",", columns=8, usecols=range(1, 8), at_least=True, progress=progress)
    stamps = (
        _fast_numbers(text, sep=",", columns=8, usecols=[0], dtype=np.int64, at_least=True) if fast else None
    )
    if fast is not None and stamps is not None:
        ns, v, lines = stamps[0][:, 0], fast[0], fast[1]
    else:  # the line-by-line reading, which names the line that the fast one refused
        table = _data_lines(text, ",", progress=progress)
        columns = "timestamp[ns] p_x p_y p_z q_w q_x q_y q_z"
        for fields, no in zip(table.rows, table.lines):
            if len(fields) < 8:
                raise TrajectoryError(
                    path,
                    f"{_values(len(fields))}, an EuRoC line has at least 8 ({columns.replace(' ', ', ')})",
                    line=no,
                )
        ns = np.zeros(len(table.rows), dtype=np.int64)
        for r, (fields, no) in enumerate(zip(table.rows, table.lines)):
            try:
                ns[r] = int(fields[0])
            except ValueError:
                raise TrajectoryError(
                    path, f"{fields[0]!r} is not a time stamp in integer nanoseconds", line=no
                ) from None
        head = _Table([r[1:8] for r in table.rows], table.lines)
        v, lines = _numbers(path, head, 7, columns.split(" ", 1)[1], "EuRoC"), table.lines
    t = ns.astype(np.float64) * 1e-9
    return _pose_rows(path, t, v[:, 0:3], v[:, 3:7], lines, tolerance, duplicates, notes, "euroc")


_TIME_WORDS = {"t", "time", "times", "timestamp", "timestamps", "stamp"}
_TIME_UNITS = {"s": 1.0, "sec": 1.0, "ms": 1e-3, "us": 1e-6, "µs": 1e-6, "ns": 1e-9, "nsec": 1e-9}
_POSITION_WORDS = {"t", "p", "pos", "position", "trans", "translation"}
_QUATERNION_WORDS = {"q", "quat", "quaternion", "orientation"}


def _column_role(name: str) -> tuple[str | None, float]:
    """What a csv header name means: ``("t", seconds per unit)``, ``("x", 1)`` .. ``("qw", 1)``,
    or ``(None, 1)`` for a column to ignore. Raises ``ValueError`` for a time column with an
    unknown unit."""
    raw = name.strip().lstrip("#%").strip()
    unit: str | None = None
    m = re.search(r"[\[(]\s*([^\])]*?)\s*[\])]\s*$", raw)
    if m:
        unit = m.group(1).lower()
        raw = raw[: m.start()]
    key = re.sub(r"[^0-9a-zµ]+", "_", raw.lower()).strip("_")
    tokens = key.split("_") if key else []
    if not tokens:
        return None, 1.0
    if key in _TIME_WORDS or (len(tokens) == 2 and tokens[0] in _TIME_WORDS and tokens[1] in _TIME_UNITS):
        u = tokens[1] if len(tokens) == 2 else (unit or "s")
        if u not in _TIME_UNITS:
            raise ValueError(
                f"the time column {name.strip()!r} has the unit {u!r}; known units: s, ms, us, ns"
            )
        return "t", _TIME_UNITS[u]
    if len(tokens) == 1 and len(key) == 2 and key[1] in "xyzw":
        tokens = [key[0], key[1]]  # tx, px, qx, qw
    last, prefix = tokens[-1], tokens[:-1]
    if last in "xyz" and len(last) == 1 and (not prefix or prefix[-1] in _POSITION_WORDS):
        return last, 1.0
    if last in "xyzw" and len(last) == 1 and prefix and prefix[-1] in _QUATERNION_WORDS:
        return "q" + last, 1.0
    return None, 1.0


def _split_header(header: str) -> tuple[str | None, list[str]]:
    for sep in (",", "\t", ";"):
        if sep in header:
            return sep, [f.strip() for f in header.rstrip(sep).split(sep)]
    return None, header.split()


def _read_csv(
    path: str, text: str, tolerance: float, duplicates: str, notes: _Notes, progress: Progress | None
) -> Trajectory:
    lines = text.splitlines()
    # The header is the first line naming at least three known columns; lines before it are
    # comments (it may itself start with "#" or "%", as EuRoC's and ROS's do).
    header_no = None
    for no, line in enumerate(lines):
        s = line.strip()
        if not s:
            continue
        fields = _split_header(s)[1]
        if all(_is_number(f) for f in fields):
            break  # data before any header
        known = 0
        for f in fields:
            try:
                known += _column_role(f)[0] is not None
            except ValueError:
                known += 1  # a time column with an unknown unit: reported below
        if known >= 3:
            header_no = no
            break
    if header_no is None:
        raise TrajectoryError(
            path,
            "no header line naming the columns (x, y, z, qx, qy, qz, qw and t; see study_kinematics.io)",
            line=1,
        )
    sep, names = _split_header(lines[header_no].strip())
    roles: dict[str, int] = {}
    scale = 1.0
    for k, name in enumerate(names):
        try:
            role, unit = _column_role(name)
        except ValueError as e:
            raise TrajectoryError(path, str(e), line=header_no + 1) from None
        if role is None:
            continue
        if role in roles:
            raise TrajectoryError(
                path, f"the columns {names[roles[role]]!r} and {name!r} both name {role}", line=header_no + 1
            )
        roles[role] = k
        if role == "t":
            scale = unit
    missing = [r for r in ("x", "y", "z", "qx", "qy", "qz", "qw") if r not in roles]
    if missing:
        raise TrajectoryError(
            path,
            f"the header names no column for {', '.join(missing)} (found: "
            f"{', '.join(repr(n) for n in names)}; "
            "see study_kinematics.io for the accepted names)",
            line=header_no + 1,
        )
    wanted = [roles[r] for r in ("t", "x", "y", "z", "qw", "qx", "qy", "qz") if r in roles]
    fast = _fast_numbers(
        text, sep=sep, columns=len(names), start=header_no + 1, usecols=wanted, progress=progress
    )
    if fast is None:
        table = _data_lines(text, sep, start=header_no + 1, progress=progress)
        for fields, no in zip(table.rows, table.lines):
            if len(fields) != len(names):
                raise TrajectoryError(
                    path, f"{_values(len(fields))} under a header of {len(names)} columns", line=no
                )
        picked = _Table([[f[k] for k in wanted] for f in table.rows], table.lines)
        cols = " ".join(names[k] for k in wanted)
        fast = _numbers(path, picked, len(wanted), cols, "csv"), table.lines
    v, lines_of_rows = fast
    t = v[:, 0] * scale if "t" in roles else None
    rest = v[:, 1:] if t is not None else v
    return _pose_rows(path, t, rest[:, 0:3], rest[:, 3:7], lines_of_rows, tolerance, duplicates, notes, "csv")


def _rigid_matrices(
    path: str,
    M: NDArray[np.float64],
    where: Callable[[int], str],
    line_of: Callable[[int], int | None],
    tolerance: float,
    notes: _Notes,
) -> NDArray[np.float64]:
    """``(N, 3, 4)`` or ``(N, 4, 4)`` matrices as poses ``(N, 4, 4)``: finite, last row
    ``[0, 0, 0, 1]``, rotation blocks made orthonormal."""
    bad = np.flatnonzero(~np.isfinite(M).all(axis=(1, 2)))
    if bad.size:
        i = int(bad[0])
        raise TrajectoryError(
            path, "the matrix has a value that is not a finite number", line=line_of(i), index=i
        )
    if M.shape[1] == 4:
        off = np.flatnonzero(np.max(np.abs(M[:, 3] - [0.0, 0.0, 0.0, 1.0]), axis=1) > 1e-9)
        if off.size:
            i = int(off[0])
            raise TrajectoryError(
                path, f"the last row is {M[i, 3].tolist()}, not [0, 0, 0, 1]", line=line_of(i), index=i
            )
    R = _nearest_rotations(path, np.ascontiguousarray(M[:, :3, :3]), where, line_of, tolerance, notes)
    return _matrices(R, M[:, :3, 3])


def _times_with_lines(path: Path) -> tuple[NDArray[np.float64], NDArray[np.int64] | None]:
    """The times of a times file and their lines (``None`` for a ``.npy``)."""
    with open(path, "rb") as f:
        npy = f.read(6) == b"\x93NUMPY"
    if npy:
        try:
            a = np.load(path, allow_pickle=False)
        except ValueError as e:
            raise TrajectoryError(path, f"not a readable .npy file ({e})") from None
        if a.ndim != 1 or not np.issubdtype(a.dtype, np.number) or np.iscomplexobj(a):
            raise TrajectoryError(
                path, f"a times .npy must hold real numbers of shape (N,), not {a.dtype} of shape {a.shape}"
            )
        a = a.astype(np.float64)
        bad = np.flatnonzero(~np.isfinite(a))
        if bad.size:
            raise TrajectoryError(path, f"the time {a[bad[0]]} is not a finite number", index=int(bad[0]))
        return a, None
    text = _text(path)
    fast = _fast_numbers(text, sep=None, columns=1)
    if fast is None:
        table = _data_lines(text, None)
        fast = _numbers(str(path), table, 1, "time", "times-file"), table.lines
    return fast[0][:, 0], np.asarray(fast[1], dtype=np.int64)


def read_times(path: str | os.PathLike[str]) -> NDArray[np.float64]:
    """The times of a *times file*: one number (seconds) a line, ``#`` comments and blank
    lines skipped, or a ``.npy`` of shape ``(N,)``. Not checked for order (the caller knows
    what they are for); a line that is not one finite number is a :class:`TrajectoryError`."""
    return _times_with_lines(Path(path))[0]


def _with_times(
    traj: Trajectory, times: ArrayLike | str | os.PathLike[str] | None, duplicates: str, notes: _Notes
) -> Trajectory:
    """``traj`` (from a format without time stamps) with the times given by the user: an
    array, or a times file whose lines the errors name."""
    if times is None:
        return traj
    n = len(traj)
    lines: NDArray[np.int64] | None
    if isinstance(times, (str, os.PathLike)):
        tp: Path | None = Path(times)
        t, lines = _times_with_lines(Path(times))
        if len(t) != n:
            raise TrajectoryError(tp, f"{len(t)} times for the {n} poses of {traj.path}")
        src = str(tp)
    else:
        tp, lines, src = None, None, str(traj.path)
        t = np.asarray(times, dtype=np.float64)
        if t.shape != (n,):
            raise TrajectoryError(traj.path, f"times of shape {t.shape} given for {n} poses; expected ({n},)")

    def line_of(i: int) -> int | None:
        return None if lines is None else int(lines[i])

    def where(i: int) -> str:
        return f"line {int(lines[i])}" if lines is not None else f"time {i}"

    keep = _check_times(src, t, where, line_of, duplicates, notes)
    kept_lines = traj.lines[keep] if traj.lines is not None else None
    return Trajectory(traj.poses[keep], t[keep], traj.format, traj.path, kept_lines, tp)


def _read_kitti(
    path: str, text: str, tolerance: float, notes: _Notes, progress: Progress | None
) -> Trajectory:
    fast = _fast_numbers(text, sep=None, columns=12, progress=progress)
    if fast is None:
        table = _data_lines(text, None, progress=progress)
        fast = _numbers(path, table, 12, _KITTI_COLUMNS, "KITTI"), table.lines
    v = fast[0]
    lines = np.asarray(fast[1], dtype=np.int64)
    poses = _rigid_matrices(
        path,
        v.reshape(-1, 3, 4),
        lambda i: f"line {int(lines[i])}",
        lambda i: int(lines[i]),
        tolerance,
        notes,
    )
    return Trajectory(poses, None, "kitti", Path(path), lines)


def _read_npy(path: str, tolerance: float, notes: _Notes) -> Trajectory:
    try:
        a = np.load(path, allow_pickle=False)
    except ValueError as e:
        raise TrajectoryError(path, f"not a readable .npy file ({e})") from None
    if (
        a.ndim != 3
        or a.shape[1:] not in ((4, 4), (3, 4))
        or not np.issubdtype(a.dtype, np.number)
        or np.iscomplexobj(a)
    ):
        raise TrajectoryError(
            path, f"expected real poses of shape (N, 4, 4) or (N, 3, 4), got {a.dtype} of shape {a.shape}"
        )
    poses = _rigid_matrices(
        path, a.astype(np.float64), lambda i: f"pose {i}", lambda i: None, tolerance, notes
    )
    return Trajectory(poses, None, "npy", Path(path))


def _read_json(path: str, text: str, tolerance: float, duplicates: str, notes: _Notes) -> Trajectory:
    try:
        data = json.loads(text)
    except json.JSONDecodeError as e:
        raise TrajectoryError(path, f"not JSON: {e.msg} (column {e.colno})", line=e.lineno) from None
    description = None
    times: Any = None
    if isinstance(data, dict):
        if "poses" not in data:
            raise TrajectoryError(
                path, f"a JSON object with the key 'poses' expected, found the keys {sorted(data)}"
            )
        if "times" in data and "params" in data:
            raise TrajectoryError(path, "both 'times' and 'params' given; give one")
        times = data.get("times", data.get("params"))
        description = data.get("description")
        description = str(description) if description is not None else None
        data = data["poses"]
    try:
        a = np.array(data, dtype=np.float64)
    except (ValueError, TypeError):
        raise TrajectoryError(path, "'poses' is not a list of 4x4 matrices of numbers") from None
    if a.ndim != 3 or a.shape[1:] not in ((4, 4), (3, 4)):
        raise TrajectoryError(
            path, f"'poses' must be N matrices 4x4 (or 3x4), got an array of shape {a.shape}"
        )
    poses = _rigid_matrices(path, a, lambda i: f"pose {i}", lambda i: None, tolerance, notes)
    t = None
    if times is not None:
        try:
            t = np.array(times, dtype=np.float64)
        except (ValueError, TypeError):
            raise TrajectoryError(path, "the times are not a list of numbers") from None
        if t.shape != (len(poses),):
            raise TrajectoryError(path, f"{t.size} times for {len(poses)} poses")
        keep = _check_times(path, t, lambda i: f"pose {i}", lambda i: None, duplicates, notes)
        poses, t = poses[keep], t[keep]
    return Trajectory(poses, t, "json", Path(path), description=description)


def _read_motion(path: str, text: str) -> Trajectory:
    try:
        motion = MotionSpline.from_json(text)
    except StudyError as e:
        raise TrajectoryError(path, f"not a saved motion that loads: {e}") from e
    return Trajectory(motion.poses, motion.params, "motion", Path(path), motion=motion)


def read(
    path: str | os.PathLike[str],
    format: str | None = None,
    *,
    times: ArrayLike | str | os.PathLike[str] | None = None,
    duplicates: Literal["drop", "error"] = "drop",
    tolerance: float = 1e-3,
    progress: Progress | None = None,
) -> Trajectory:
    """Read a trajectory file (see the module's documentation for the formats).

    ``format`` is one of :data:`FORMATS`, or ``None`` to guess it from the extension and the
    content (:func:`guess_format`). ``times`` gives the time stamps of a ``kitti`` or ``npy``
    file: an array of shape ``(N,)`` or the path of a times file. ``duplicates`` says what a
    repeated time stamp does (``"drop"``: the later poses are dropped with a
    :class:`DuplicateTimeWarning`; ``"error"``: a :class:`TrajectoryError`). ``tolerance`` is
    how far a quaternion's norm may be from 1, and a rotation block from orthonormal, before
    the repair is warned about. ``progress(done, total)`` is called during long reads.

    Raises :class:`TrajectoryError` for a file that cannot be read (naming the file and the
    line or pose), ``OSError`` for a file that cannot be opened.
    """
    if duplicates not in ("drop", "error"):
        raise ValueError(f"duplicates must be 'drop' or 'error', got {duplicates!r}")
    if not (tolerance >= 0 and math.isfinite(tolerance)):
        raise ValueError(f"tolerance must be a finite number >= 0, got {tolerance!r}")
    p = Path(path)
    fmt = guess_format(p) if format is None else format.lower()
    if fmt not in FORMATS:
        raise ValueError(f"format must be one of {', '.join(FORMATS)}, got {format!r}")
    if times is not None and fmt not in ("kitti", "npy"):
        raise ValueError(f"times= is for the formats without time stamps (kitti, npy), not {fmt}")
    notes = _Notes([])
    name = str(p)
    if fmt == "npy":
        traj = _read_npy(name, tolerance, notes)
    else:
        text = _text(p)
        if fmt == "tum":
            traj = _read_tum(name, text, tolerance, duplicates, notes, progress)
        elif fmt == "kitti":
            traj = _read_kitti(name, text, tolerance, notes, progress)
        elif fmt == "euroc":
            traj = _read_euroc(name, text, tolerance, duplicates, notes, progress)
        elif fmt == "csv":
            traj = _read_csv(name, text, tolerance, duplicates, notes, progress)
        elif fmt == "json":
            traj = _read_json(name, text, tolerance, duplicates, notes)
        else:
            traj = _read_motion(name, text)
    if fmt in ("kitti", "npy"):
        traj = _with_times(traj, times, duplicates, notes)
    for category, message in notes.items:
        warnings.warn(message, category, stacklevel=2)
    return traj


# --------------------------------------------------------------------------------------------
# Writers


def times_path_for(path: str | os.PathLike[str]) -> Path:
    """Where :func:`write` puts the times of a ``kitti`` or ``npy`` file by default:
    ``<name>.times.txt`` beside it (``00.txt`` -> ``00.times.txt``)."""
    p = Path(path)
    return p.with_name(p.stem + ".times.txt")


def _file_mode(path: Path) -> int:
    """The permissions a new file would get (those of the file replaced, if there is one)."""
    try:
        return os.stat(path).st_mode & 0o7777
    except FileNotFoundError:
        umask = os.umask(0)
        os.umask(umask)
        return 0o666 & ~umask


@contextlib.contextmanager
def _atomic_files(paths: Sequence[Path]) -> Iterator[list[IO[bytes]]]:
    """Open a temporary file beside each of ``paths`` (binary) for the body of the ``with``;
    when it completes, they are flushed to disk and renamed over ``paths`` (``os.replace``);
    when it fails, they are removed and the files at ``paths`` are left as they were."""
    temps: list[tuple[IO[bytes], str]] = []
    try:
        for p in paths:
            fd, tmp = tempfile.mkstemp(dir=p.parent, prefix=f".{p.name}.", suffix=".tmp")
            temps.append((os.fdopen(fd, "wb"), tmp))
        yield [f for f, _ in temps]
        for (f, tmp), p in zip(temps, paths):
            f.flush()
            os.fsync(f.fileno())
            f.close()
            os.chmod(tmp, _file_mode(p))
        for (_, tmp), p in zip(temps, paths):
            os.replace(tmp, p)
    except BaseException:
        for f, tmp in temps:
            f.close()
            with contextlib.suppress(FileNotFoundError):
                os.unlink(tmp)
        raise


def _write_rows(
    f: IO[bytes], values: NDArray[Any], line: str, progress: Progress | None, done: int = 0, total: int = 0
) -> None:
    """Write ``values`` (N, k) with the %-format ``line`` (one row, ending in a newline), in
    blocks of ``_CHUNK`` rows."""
    n = len(values)
    total = total or n
    for start in range(0, n, _CHUNK):
        block = values[start : start + _CHUNK]
        f.write(((line * len(block)) % tuple(block.ravel().tolist())).encode())
        if progress is not None:
            progress(done + start + len(block), total)


def _validated(
    poses: ArrayLike, times: ArrayLike | None
) -> tuple[NDArray[np.float64], NDArray[np.float64] | None]:
    T = np.asarray(poses, dtype=np.float64)
    if T.ndim != 3 or T.shape[1:] != (4, 4):
        raise ValueError(f"expected poses of shape (N, 4, 4), got {T.shape}")
    bad = np.flatnonzero(~np.isfinite(T).all(axis=(1, 2)))
    if bad.size:
        raise TrajectoryError(None, "the pose has a value that is not a finite number", index=int(bad[0]))
    dev, det = _gram_deviation(T[:, :3, :3])
    bad = np.flatnonzero((dev > 1e-6) | (det < 0))
    if bad.size:
        raise TrajectoryError(
            None,
            "the rotation block is not a rotation (max|RᵀR - I| > 1e-6 or a reflection)",
            index=int(bad[0]),
        )
    t = None
    if times is not None:
        t = np.asarray(times, dtype=np.float64)
        if t.shape != (len(T),):
            raise ValueError(f"expected times of shape ({len(T)},), got {t.shape}")
        bad = np.flatnonzero(~np.isfinite(t))
        if bad.size:
            raise TrajectoryError(None, f"the time {t[bad[0]]} is not a finite number", index=int(bad[0]))
    return T, t


def write(
    path: str | os.PathLike[str],
    poses: ArrayLike | MotionSpline,
    times: ArrayLike | None = None,
    format: str | None = None,
    *,
    times_path: str | os.PathLike[str] | None = None,
    description: str | None = None,
    digits: int = 12,
    progress: Progress | None = None,
) -> list[Path]:
    """Write a trajectory (see the module's documentation for the formats); returns the files
    written.

    ``poses`` has shape ``(N, 4, 4)``; for the ``motion`` format it is a :class:`MotionSpline`
    (and a motion given without ``format`` is written as ``motion``). ``times`` (shape ``(N,)``,
    seconds) are required by ``tum`` and ``euroc``; for ``kitti`` and ``npy`` they go to a times
    file, ``times_path`` or by default :func:`times_path_for`. ``format`` is guessed from the
    extension if ``None`` (``.txt`` needs it). ``description`` is kept by ``json``. Pose numbers
    are written with ``digits`` significant digits (17 for an exact float64 round trip).

    The write is atomic: every file is written to a temporary file beside it and renamed into
    place only when all are complete. An existing file is replaced (the command line refuses
    to replace its input unless asked).
    """
    p = Path(path)
    if isinstance(poses, MotionSpline):
        fmt = "motion" if format is None else format.lower()
        if fmt != "motion":
            raise ValueError(
                f"a MotionSpline is written in the format 'motion', not {fmt!r}; write motion.poses for "
                "others"
            )
        if times is not None:
            raise ValueError("a motion carries its parameters; times= is not used for format 'motion'")
        with _atomic_files([p]) as (f,):
            f.write(poses.to_json().encode())
        return [p]
    fmt = guess_format(p, for_writing=True) if format is None else format.lower()
    if fmt not in FORMATS:
        raise ValueError(f"format must be one of {', '.join(FORMATS)}, got {format!r}")
    if fmt == "motion":
        raise ValueError("the format 'motion' saves a MotionSpline: pass the motion, not poses")
    if not (isinstance(digits, int) and 1 <= digits <= 17):
        raise ValueError(f"digits must be an integer from 1 to 17, got {digits!r}")
    T, t = _validated(poses, times)
    if t is None and fmt in ("tum", "euroc"):
        raise ValueError(f"the {fmt} format needs time stamps: pass times=")
    g = f"%.{digits}g"
    n = len(T)
    if fmt in ("tum", "euroc", "csv"):
        q = _quaternions_from_rotations(T[:, :3, :3]) if n else np.zeros((0, 4))
        pos = T[:, :3, 3]
    if fmt in ("kitti", "npy"):
        files = [p] + ([Path(times_path or times_path_for(p))] if t is not None else [])
        with _atomic_files(files) as handles:
            if fmt == "npy":
                np.save(handles[0], T)
            else:
                _write_rows(handles[0], T[:, :3, :].reshape(n, 12), " ".join([g] * 12) + "\n", progress)
            if t is not None:
                _write_rows(handles[1], t[:, None], "%r\n", None)
        return files
    if times_path is not None:
        raise ValueError(f"times_path= is for kitti and npy; {fmt} keeps the times in the file")
    with _atomic_files([p]) as (f,):
        if fmt == "tum":
            f.write(f"# {_TUM_COLUMNS}\n".encode())
            assert t is not None
            rows = np.column_stack([t, pos, q[:, [1, 2, 3, 0]]])
            _write_rows(f, rows, "%r " + " ".join([g] * 7) + "\n", progress)
        elif fmt == "euroc":
            assert t is not None
            f.write(f"{_EUROC_HEADER}\n".encode())
            # Nanoseconds as whole floats: "%d" writes a whole float's exact integer value (at
            # 1e18 ns a float64 is an integer, the nearest to t * 1e9)
            rows = np.column_stack([np.round(t * 1e9), pos, q])
            _write_rows(f, rows, "%d," + ",".join([g] * 7) + "\n", progress)
        elif fmt == "csv":
            f.write((("t," if t is not None else "") + "x,y,z,qx,qy,qz,qw\n").encode())
            cols = [pos, q[:, [1, 2, 3, 0]]]
            rows = np.column_stack(([t] if t is not None else []) + cols)
            _write_rows(f, rows, ("%r," if t is not None else "") + ",".join([g] * 7) + "\n", progress)
        else:  # json
            data: dict[str, Any] = {}
            if description is not None:
                data["description"] = description
            if t is not None:
                data["times"] = t.tolist()
            data["poses"] = T.tolist()
            f.write(json.dumps(data, indent=1).encode())
    return [p]


def write_times(path: str | os.PathLike[str], times: ArrayLike) -> Path:
    """Write a times file (one time in seconds a line, shortest round-trip form), atomically."""
    p = Path(path)
    t = np.asarray(times, dtype=np.float64).reshape(-1)
    with _atomic_files([p]) as (f,):
        _write_rows(f, t[:, None], "%r\n", None)
    return p
