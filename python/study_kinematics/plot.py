"""Pictures of spline motions in the manner of the paper's Figure 3 (needs matplotlib).

The moving frame is drawn at many positions along the motion (thin), the control poses
bold, and the paths of chosen body points as curves; optionally the angular speed and the
speed of the moving origin are plotted below, with the joints between segments marked.

Only matplotlib's object-oriented API is used (no pyplot state), so figures can be made from
any thread and saved without a display::

    from study_kinematics.plot import plot_motion
    fig = plot_motion(motion, poses=poses, speed=True)
    fig.savefig("motion.png", dpi=150)
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._core import MotionSpline, RetimedMotion

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

__all__ = ["draw_frames", "plot_motion", "plot_retimed", "plot_speed"]

_AXIS_COLOURS = ("#d62728", "#2ca02c", "#1f77b4")  # x red, y green, z blue


def draw_frames(
    ax: Any,
    matrices: ArrayLike,
    size: float,
    *,
    linewidth: float = 0.8,
    alpha: float = 0.6,
    label: str | None = None,
) -> None:
    """Draw the frames ``[[R, p], [0, 0, 0, 1]]`` (shape ``(M, 4, 4)``) on a 3D axes: the
    axes ``R e_k`` scaled by ``size`` from ``p``, x red, y green, z blue."""
    m = np.asarray(matrices, dtype=np.float64).reshape(-1, 4, 4)
    origins = m[:, :3, 3]
    for k, colour in enumerate(_AXIS_COLOURS):
        tips = origins + size * m[:, :3, k]
        segs = np.stack([origins, tips], axis=1)  # (M, 2, 3)
        xs = np.column_stack([segs[:, :, 0], np.full(len(m), np.nan)]).ravel()
        ys = np.column_stack([segs[:, :, 1], np.full(len(m), np.nan)]).ravel()
        zs = np.column_stack([segs[:, :, 2], np.full(len(m), np.nan)]).ravel()
        ax.plot(
            xs,
            ys,
            zs,
            color=colour,
            linewidth=linewidth,
            alpha=alpha,
            label=label if k == 0 else None,
        )


def _extent(points: NDArray[np.float64]) -> float:
    span = np.ptp(points, axis=0)
    return float(np.max(span)) if points.size else 1.0


def _set_equal(ax: Any, points: NDArray[np.float64]) -> None:
    lo, hi = points.min(axis=0), points.max(axis=0)
    centre, half = (lo + hi) / 2, max(float(np.max(hi - lo)) / 2, 1e-9) * 1.05
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_box_aspect((1.0, 1.0, 1.0))


def plot_speed(motion: MotionSpline, ax: Axes, *, samples: int = 600) -> None:
    """Plot the angular speed ``|ω|`` and the speed of the moving origin ``|ṗ|`` against
    ``t`` on a 2D axes (two y axes), with the joints between segments dashed."""
    t0, t1 = motion.parameter_range
    ts = np.linspace(t0, t1, samples)
    body = motion.twists(ts, frame="body")  # |R^T ω| = |ω|, |R^T ṗ| = |ṗ|
    w = np.linalg.norm(body[:, :3], axis=1)
    v = np.linalg.norm(body[:, 3:], axis=1)
    ax.plot(ts, w, color="#9467bd", label="angular speed |ω| [rad / unit t]")
    ax.set_xlabel("t")
    ax.set_ylabel("|ω|", color="#9467bd")
    ax2 = ax.twinx()
    ax2.plot(ts, v, color="#ff7f0e", label="speed of the origin |ṗ|")
    ax2.set_ylabel("|ṗ|", color="#ff7f0e")
    for seg in motion.segments[1:]:
        ax.axvline(float(seg.params[0]), color="grey", linestyle="--", linewidth=0.7)
    for t in motion.params:
        ax.plot([t], [0.0], marker="|", color="black", markersize=8)
    ax.set_xlim(t0, t1)
    ax.set_ylim(bottom=0.0)
    ax2.set_ylim(bottom=0.0)
    ax.set_title("speeds (dashed: joints between segments, ticks: parameters of the poses)", fontsize=9)


def plot_motion(
    motion: MotionSpline,
    *,
    poses: ArrayLike | None = None,
    points: ArrayLike | None = None,
    frames: int = 60,
    samples: int = 600,
    frame_size: float | None = None,
    speed: bool = False,
    title: str | None = None,
    figsize: tuple[float, float] | None = None,
) -> Figure:
    """A figure of ``motion`` like the paper's Figure 3.

    * the moving frame at ``frames`` positions, evenly spaced in ``t`` (thin);
    * the control poses bold: ``poses`` (shape ``(N, 4, 4)``) if given, else the motion at
      its parameters (the same, as the motion interpolates);
    * the paths of the body points ``points`` (shape ``(K, 3)``, moving-frame coordinates;
      default: the origin and the tips of the three frame axes), sampled at ``samples``
      parameters;
    * with ``speed=True``, a second panel with the speeds (:func:`plot_speed`).

    ``frame_size`` is the length of the drawn axes (default: 8% of the extent of the motion).
    Returns a :class:`matplotlib.figure.Figure`; save it with ``fig.savefig(path)``.
    """
    from matplotlib.figure import Figure

    t0, t1 = motion.parameter_range
    ts = np.linspace(t0, t1, samples)
    dense = motion.matrices(ts)
    control = (
        np.asarray(poses, dtype=np.float64).reshape(-1, 4, 4)
        if poses is not None
        else motion.matrices(motion.params)
    )
    positions = np.concatenate([dense[:, :3, 3], control[:, :3, 3]])
    size = frame_size if frame_size is not None else 0.08 * max(_extent(positions), 1e-9)
    body_points = (
        np.asarray(points, dtype=np.float64).reshape(-1, 3)
        if points is not None
        else np.array([[0.0, 0.0, 0.0], [size, 0.0, 0.0], [0.0, size, 0.0], [0.0, 0.0, size]])
    )

    if figsize is None:
        figsize = (8.0, 10.0) if speed else (8.0, 7.5)
    fig = Figure(figsize=figsize, layout="constrained")
    if speed:
        grid = fig.add_gridspec(2, 1, height_ratios=(3.2, 1.0))
        ax = fig.add_subplot(grid[0], projection="3d")
    else:
        ax = fig.add_subplot(projection="3d")

    paths = motion.points(ts, body_points)  # (samples, K, 3)
    path_colours = ("black", "#d62728", "#2ca02c", "#1f77b4")
    for k in range(paths.shape[1]):
        colour = path_colours[k] if points is None and k < 4 else f"C{k % 10}"
        ax.plot(
            paths[:, k, 0],
            paths[:, k, 1],
            paths[:, k, 2],
            color=colour,
            linewidth=1.2 if k == 0 else 0.7,
            alpha=0.9 if k == 0 else 0.5,
            label="path of the origin" if k == 0 and points is None else None,
        )
    frame_ts = np.linspace(t0, t1, frames)
    draw_frames(ax, motion.matrices(frame_ts), size, linewidth=0.7, alpha=0.45)
    draw_frames(ax, control, size * 1.3, linewidth=2.6, alpha=1.0)
    ax.scatter(
        control[:, 0, 3],
        control[:, 1, 3],
        control[:, 2, 3],
        color="black",
        s=18,
        depthshade=False,
        label="control poses",
    )
    for i, c in enumerate(control):
        ax.text(c[0, 3], c[1, 3], c[2, 3], f"  {i}", fontsize=8)
    _set_equal(ax, np.concatenate([positions, paths.reshape(-1, 3)]))
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_zlabel("z")
    ax.legend(loc="upper left", fontsize=8)
    ax.set_title(
        title
        or f"{len(control)} poses, {len(motion.segments)} segments, image {motion.image}, {motion.continuity}",
        fontsize=10,
    )
    if speed:
        plot_speed(motion, fig.add_subplot(grid[1]), samples=samples)
    return fig


def plot_retimed(
    retimed: RetimedMotion,
    *,
    samples: int = 2000,
    binding: float = 0.98,
    title: str | None = None,
    figsize: tuple[float, float] | None = None,
) -> Figure:
    """The speed and acceleration profiles of a retimed motion against its limits.

    Four panels over the time ``tau``: the angular speed and acceleration of the body, and the
    speed and acceleration of each limited body point (the moving frame's origin if none was
    given); a limit is drawn dashed, and where a quantity comes within ``binding`` of it the
    curve is thickened (the limit binds there). Ticks mark the times of the poses. Needs the
    limits of ``retime`` (``retimed.limits``; a reparametrization has none: its speeds are
    plotted without limits).
    """
    from matplotlib.figure import Figure

    limits = retimed.limits or {}
    points = np.asarray(limits.get("points", np.zeros((0, 3))), dtype=np.float64).reshape(-1, 3)
    if len(points) == 0:
        points = np.zeros((1, 3))
    tau = np.linspace(0.0, retimed.duration, samples)
    fig = Figure(figsize=figsize or (9.0, 6.5), layout="constrained")
    axes = fig.subplots(2, 2, sharex=True)
    panels = [
        (axes[0, 0], "angular_velocity", "angular_speed", "angular speed |ω|"),
        (axes[1, 0], "angular_acceleration", "angular_acceleration", "angular acceleration |ω̇|"),
        (axes[0, 1], "velocity", "speed", "point speed |v|"),
        (axes[1, 1], "acceleration", "acceleration", "point acceleration |a|"),
    ]
    colours = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd"]
    body = retimed.kinematics(tau)
    per_point = [retimed.kinematics(tau, (float(x[0]), float(x[1]), float(x[2]))) for x in points]
    knots = retimed.knot_times
    for ax, key, limit_key, label in panels:
        series = [body[key]] if key.startswith("angular") else [k[key] for k in per_point]
        lim = limits.get(limit_key)
        for i, v in enumerate(series):
            mag = np.linalg.norm(v, axis=-1)
            c = colours[i % len(colours)]
            xyz = ", ".join(f"{float(v):g}" for v in points[i])
            name = label if key.startswith("angular") else f"point {i} ({xyz})"
            ax.plot(tau, mag, color=c, linewidth=1.0, label=name)
            if lim is not None:
                bind = np.where(mag >= binding * lim, mag, np.nan)
                ax.plot(tau, bind, color=c, linewidth=3.0, alpha=0.6)
        if lim is not None:
            ax.axhline(lim, color="black", linestyle="--", linewidth=0.8, label=f"limit {lim:g}")
        for t in knots:
            ax.axvline(float(t), color="grey", linewidth=0.4, alpha=0.5)
        ax.set_ylabel(label)
        ax.set_ylim(bottom=0.0)
        ax.legend(fontsize=7, loc="upper right")
    for ax in axes[1]:
        ax.set_xlabel("time τ")
    fig.suptitle(
        title or f"retimed: duration {retimed.duration:.3f} (thick: within {binding:.0%} of a limit; grey: poses)",
        fontsize=10,
    )
    return fig

