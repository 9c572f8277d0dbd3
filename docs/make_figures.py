"""Every figure of the user guide (docs/guide.md), from the installed study_kinematics.

    python docs/make_figures.py [OUT_DIR]      # default: docs/figures

Needs matplotlib (the ``plot`` extra) and scipy (for the comparison with a frame-dependent
spline). Uses the Agg backend and matplotlib's object-oriented API only. The test
``python/tests/test_guide.py`` runs this script into a temporary folder, so a figure that no
longer builds fails the tests; the committed PNGs are its output.
"""

from __future__ import annotations

import json
import sys
import time
from collections.abc import Callable
from math import comb
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")

import numpy as np
from matplotlib.figure import Figure
from scipy.interpolate import CubicSpline
from scipy.spatial.transform import Rotation, RotationSpline

import study_kinematics as sk
from study_kinematics.plot import _set_equal as equal_3d  # the package's own equal-axes helper
from study_kinematics.plot import draw_frames, plot_motion, plot_retimed, plot_speed

ROOT = Path(__file__).resolve().parent.parent
DATA = ROOT / "tests" / "data"
DPI = 100


def load(name: str) -> tuple[np.ndarray, np.ndarray]:
    d = json.loads((DATA / name).read_text(encoding="utf-8"))
    return np.asarray(d["poses"], dtype=np.float64), np.asarray(d["params"], dtype=np.float64)


def pose(axis: Any, angle: float, p: Any) -> np.ndarray:
    """[[R, p], [0, 0, 0, 1]] with R the rotation by ``angle`` about ``axis`` (as in the guide)."""
    n = np.asarray(axis, dtype=np.float64)
    T = np.eye(4)
    T[:3, :3] = Rotation.from_rotvec(angle * n / np.linalg.norm(n)).as_matrix()
    T[:3, 3] = p
    return T


# --- the figures -------------------------------------------------------------------------


def angular_speed(matrices: Callable[[np.ndarray], np.ndarray], ts: np.ndarray) -> np.ndarray:
    """|ω| of a motion given by its matrices, by central differences (the same rule for every
    motion compared, ours and scipy's)."""
    h = 1e-5 * (ts[-1] - ts[0])
    inner = np.clip(ts, ts[0] + h, ts[-1] - h)
    Ra, Rb = matrices(inner + h)[:, :3, :3], matrices(inner - h)[:, :3, :3]
    rel = np.einsum("nji,njk->nik", Rb, Ra)
    return np.asarray(Rotation.from_matrix(rel).magnitude() / (2 * h))


def constructions() -> Figure:
    """The default (cubic) against the paper's Algorithm 1 on the pick-and-place cycle, with
    scipy's splines for reference."""
    P, t = load("pick_and_place.json")
    cubic = sk.MotionSpline(P, t)
    qb = sk.MotionSpline(P, t, method="qb", max_speed_ratio=None)
    fig = Figure(figsize=(12.0, 7.6), layout="constrained")
    grid = fig.add_gridspec(2, 2, height_ratios=(2.0, 1.0))
    ts = np.linspace(t[0], t[-1], 6000)
    for col, (m, label) in enumerate(
        ((qb, 'method="qb" (Algorithm 1), built with max_speed_ratio=None'), (cubic, "the default, method=\"cubic\""))
    ):
        ax = fig.add_subplot(grid[0, col], projection="3d")
        path = m.points(ts, [0.0, 0.0, 0.0])
        ax.plot(path[:, 0], path[:, 1], path[:, 2], color="black", linewidth=1.0, label="path of the flange origin")
        draw_frames(ax, P, 0.06, linewidth=2.0, alpha=1.0)
        ax.scatter(P[:, 0, 3], P[:, 1, 3], P[:, 2, 3], color="black", s=14, depthshade=False, label="the poses")
        equal_3d(ax, np.concatenate([path, P[:, :3, 3]]))
        ax.legend(fontsize=8, loc="upper left")
        ax.set_title(f"{label}\ncertified speed ratio ≤ {m.quality()['speed_ratio_upper']:.3g}", fontsize=10)
    rot = RotationSpline(t, Rotation.from_matrix(P[:, :3, :3]))
    pos = CubicSpline(t, P[:, :3, 3])

    def scipy_matrices(x: np.ndarray) -> np.ndarray:
        out = np.tile(np.eye(4), (len(x), 1, 1))
        out[:, :3, :3] = rot(x).as_matrix()
        out[:, :3, 3] = pos(x)
        return out

    ax = fig.add_subplot(grid[1, :])
    for f, label, style in (
        (qb.matrices, "Algorithm 1", dict(color="tab:red", linewidth=1.0)),
        (cubic.matrices, "the cubic (default)", dict(color="black", linewidth=1.6)),
        (scipy_matrices, "scipy RotationSpline + CubicSpline", dict(color="tab:blue", linewidth=1.0, linestyle="--")),
    ):
        ax.plot(ts, angular_speed(f, ts), label=label, **style)
    for ti in t:
        ax.axvline(ti, color="0.85", linewidth=0.6, zorder=0)
    ax.set_yscale("log")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("angular speed (rad/s)")
    ax.legend(fontsize=8, loc="upper right")
    fig.suptitle("A UR5e pick-and-place cycle (tests/data/pick_and_place.json): Algorithm 1 loops, the cubic does not")
    return fig


def ur5e_motion() -> Figure:
    """The C1 motion through the shipped UR5e poses, in the manner of the paper's Figure 3."""
    P, t = load("poses.json")
    m = sk.MotionSpline(P, t, method="qb")
    return plot_motion(
        m,
        poses=P,
        speed=True,
        frames=50,
        title="C1 spline motion through 9 UR5e flange poses (4 quartic segments on M6)",
        figsize=(7.0, 8.5),
    )


def c1_vs_gc1() -> Figure:
    """GC1 (the paper's plain choice) against C1 (the default), same poses and parameters."""
    P, t = load("poses.json")
    motions = [sk.MotionSpline(P, t, continuity=c, method="qb") for c in ("GC1", "C1")]
    fig = Figure(figsize=(11.0, 7.0), layout="constrained")
    grid = fig.add_gridspec(2, 2, height_ratios=(1.0, 1.1))
    joint = float(motions[0].segments[0].params[2])
    for col, m in enumerate(motions):
        ax = fig.add_subplot(grid[0, col])
        plot_speed(m, ax, samples=800)
        ax.axvspan(joint - 0.12, joint + 0.12, color="#ffdd88", alpha=0.4, zorder=0)
        ax.set_title(f"{m.continuity}: speeds over the whole motion (shaded: zoomed below)", fontsize=10)
        # Zoom at the first joint: each segment evaluated on its own side of the joint.
        z = fig.add_subplot(grid[1, col])
        left, right = m.segments[0], m.segments[1]
        tl = np.linspace(joint - 0.12, joint, 100)
        tr = np.linspace(joint, joint + 0.12, 100)
        for seg, ts, style in ((left, tl, "-"), (right, tr, "-")):
            body = seg.twists(ts, frame="body")
            z.plot(ts, np.linalg.norm(body[:, :3], axis=1), style, color="#9467bd")
            z.plot(ts, np.linalg.norm(body[:, 3:], axis=1), style, color="#ff7f0e")
        wl, wr = left.twists(joint, frame="body"), right.twists(joint, frame="body")
        for w, marker, side in ((wl, "o", "left segment"), (wr, "s", "right segment")):
            z.plot([joint], [np.linalg.norm(w[:3])], marker, color="#9467bd", mfc="none", label=f"|ω|, {side}")
            z.plot([joint], [np.linalg.norm(w[3:])], marker, color="#ff7f0e", mfc="none", label=f"|ṗ|, {side}")
        jump = float(np.linalg.norm(wl - wr) / np.linalg.norm(wl))
        z.axvline(joint, color="grey", linestyle="--", linewidth=0.7)
        z.set_xlabel("t")
        z.set_ylabel("speed")
        z.set_title(
            f"{m.continuity} at the joint t = {joint:g}: relative jump of the twist {jump:.1e}",
            fontsize=10,
        )
        z.legend(fontsize=7, loc="upper center", ncols=2)
    fig.suptitle("Same poses, same parameters: GC1 (common tangent) against C1 (continuous velocity)")
    return fig


def scipy_motion(P: np.ndarray, t: np.ndarray) -> Callable[[np.ndarray], np.ndarray]:
    """The usual frame-dependent spline: scipy's RotationSpline for R, CubicSpline for p."""
    rot = RotationSpline(t, Rotation.from_matrix(P[:, :3, :3]))
    pos = CubicSpline(t, P[:, :3, 3])

    def evaluate(ts: np.ndarray) -> np.ndarray:
        T = np.tile(np.eye(4), (len(ts), 1, 1))
        T[:, :3, :3] = rot(ts).as_matrix()
        T[:, :3, 3] = pos(ts)
        return T

    return evaluate


def frame_invariance() -> Figure:
    """Change the fixed frame (F) and the moving frame (G, a tool of length L): our motion
    through F T_i G is F γ(t) G; scipy's is not (its translation spline follows the frame's
    origin)."""
    P, t = load("poses.json")
    ts = np.linspace(t[0], t[-1], 1500)
    # The frames of the guide's section 4: a new base frame and a tool 0.3 m from the flange.
    F = pose([0.0, 0.0, 1.0], 1.0, [1.0, 2.0, 0.5])
    G = pose([0.3, -0.5, 0.2], 0.6, [0.0, 0.0, 0.3])
    ours = sk.MotionSpline(P, t, method="qb").matrices(ts)
    ours_fg = sk.MotionSpline(F @ P @ G, t, method="qb").matrices(ts)
    sp, sp_fg = scipy_motion(P, t)(ts), scipy_motion(F @ P @ G, t)(ts)

    def deviation(a: np.ndarray, b: np.ndarray) -> np.ndarray:
        return np.asarray(np.linalg.norm(a[:, :3, 3] - b[:, :3, 3], axis=1))

    floor = 1e-17
    fig = Figure(figsize=(11.0, 4.4), layout="constrained")
    ax = fig.add_subplot(1, 2, 1)
    ax.semilogy(ts, np.maximum(deviation(ours_fg, F @ ours @ G), floor), color="black", label="study_kinematics")
    ax.semilogy(ts, np.maximum(deviation(sp_fg, F @ sp @ G), floor), color="#d62728", label="scipy RotationSpline + CubicSpline")
    for tk in t:
        ax.axvline(tk, color="grey", linewidth=0.4, alpha=0.5)
    ax.set_ylim(floor * 0.5, 1e-1)
    ax.set_xlabel("t (grey: parameters of the poses)")
    ax.set_ylabel("distance of the tool points [m]")
    ax.set_title("tool point of the motion through F T_i G against that of F γ(t) G\n(tool 0.3 m from the flange, new base frame F)", fontsize=10)
    ax.legend(fontsize=8, loc="center right")

    lengths = np.geomspace(0.01, 1.0, 12)
    worst_ours, worst_scipy = [], []
    for L in lengths:
        GL = pose([0.3, -0.5, 0.2], 0.6, [0.0, 0.0, L])
        worst_ours.append(np.abs(sk.MotionSpline(F @ P @ GL, t, method="qb").matrices(ts) - F @ ours @ GL).max())
        worst_scipy.append(np.abs(scipy_motion(F @ P @ GL, t)(ts) - F @ sp @ GL).max())
    ax = fig.add_subplot(1, 2, 2)
    ax.loglog(lengths, np.maximum(worst_ours, floor), "o-", color="black", label="study_kinematics")
    ax.loglog(lengths, worst_scipy, "s-", color="#d62728", label="scipy RotationSpline + CubicSpline")
    ax.set_ylim(floor * 0.5, 1e-1)
    ax.set_xlabel("tool length L [m] (the moving frame's new origin)")
    ax.set_ylabel("largest entry of |T'(t) − F γ(t) G|")
    ax.set_title("largest deviation against the tool length\n(scipy's rotations agree; its translation spline depends on the frame)", fontsize=10)
    ax.legend(fontsize=8, loc="center right")
    fig.suptitle("Frame invariance (CTI): interpolating F T_i G gives F γ(t) G, to round-off")
    return fig


def spherical_poses() -> tuple[np.ndarray, np.ndarray]:
    """Seven rotations about the point c = (0.3, -0.2, 0.5) (the guide's section 5)."""
    c = np.array([0.3, -0.2, 0.5])
    out = []
    for i in range(7):
        T = pose([1.0, 0.4 * i, 0.3], 0.3 * i, [0.0, 0.0, 0.0])
        T[:3, 3] = c - T[:3, :3] @ c
        out.append(T)
    return np.array(out), c


def planar_poses() -> np.ndarray:
    """Seven poses in the plane z = 0 (the guide's section 5)."""
    return np.array([pose([0, 0, 1], 0.5 * i, [0.8 * i, 0.6 * np.sin(0.9 * i), 0.0]) for i in range(7)])


def sphere_and_plane() -> Figure:
    sph, c = spherical_poses()
    pla = planar_poses()
    ms, mp = sk.MotionSpline(sph, method="qb"), sk.MotionSpline(pla, method="qb")
    fig = Figure(figsize=(11.0, 5.2), layout="constrained")

    ax = fig.add_subplot(1, 2, 1, projection="3d")
    t0, t1 = ms.parameter_range
    ts = np.linspace(t0, t1, 500)
    body = np.array([[0.9, -0.2, 0.5], [0.3, 0.4, 0.5], [0.3, -0.2, 1.1]])  # moving-frame points
    paths = ms.points(ts, body)
    r = float(np.linalg.norm(body[0] - c))  # all three are 0.6 from c
    u, v = np.meshgrid(np.linspace(0, 2 * np.pi, 30), np.linspace(0, np.pi, 15))
    ax.plot_wireframe(
        c[0] + r * np.cos(u) * np.sin(v), c[1] + r * np.sin(u) * np.sin(v), c[2] + r * np.cos(v),
        color="grey", linewidth=0.2, alpha=0.35,
    )
    for k, colour in enumerate(("#d62728", "#2ca02c", "#1f77b4")):
        ax.plot(paths[:, k, 0], paths[:, k, 1], paths[:, k, 2], color=colour, linewidth=1.6)
        knots = ms.points(ms.params, body[k])
        ax.scatter(knots[:, 0], knots[:, 1], knots[:, 2], color=colour, s=14, depthshade=False)
    ax.scatter([c[0]], [c[1]], [c[2]], color="black", s=30, marker="x", label="fixed point c")
    ax.legend(fontsize=8, loc="upper left")
    equal_3d(ax, np.concatenate([paths.reshape(-1, 3), c + r * np.eye(3), c - r * np.eye(3)]))
    ax.set_title(
        f"rotations about one point: image '{ms.image}' (S^3)\npaths of three body points 0.6 from c stay on that sphere",
        fontsize=10,
    )

    ax = fig.add_subplot(1, 2, 2)
    t0, t1 = mp.parameter_range
    ts = np.linspace(t0, t1, 500)
    pts = np.array([[0.0, 0.0, 0.0], [0.4, 0.0, 0.0], [0.0, 0.4, 0.0]])
    paths = mp.points(ts, pts)
    for k, (colour, name) in enumerate((("black", "origin"), ("#d62728", "x tip"), ("#2ca02c", "y tip"))):
        ax.plot(paths[:, k, 0], paths[:, k, 1], color=colour, linewidth=1.0, label=f"path of the {name}")
    for T, width in [(T, 0.6) for T in mp.matrices(np.linspace(t0, t1, 40))] + [(T, 2.2) for T in pla]:
        o = T[:2, 3]
        for axis, colour in ((0, "#d62728"), (1, "#2ca02c")):
            tip = o + 0.4 * T[:2, axis]
            ax.plot([o[0], tip[0]], [o[1], tip[1]], color=colour, linewidth=width, alpha=0.9 if width > 1 else 0.45)
    ax.set_aspect("equal")
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.legend(fontsize=8, loc="upper right")
    ax.set_ylim(-1.1, 1.6)
    ax.set_title(f"planar poses (z = 0): image '{mp.image}' (Z^3)\nbold: the poses, thin: the motion", fontsize=10)
    fig.suptitle("Spherical and planar data, on which Study's quadric degenerates, are interpolated on S^3 and Z^3")
    return fig


def loop() -> Figure:
    """Where the relative screws change handedness Algorithm 1 builds loops."""
    fig = Figure(figsize=(11.0, 8.0), layout="constrained")
    grid = fig.add_gridspec(2, 2, height_ratios=(2.2, 1.0))
    for col, (name, label) in enumerate(
        (("poses.json", "tests/data/poses.json: one handedness"), ("pick_and_place.json", "tests/data/pick_and_place.json: handedness changes"))
    ):
        P, t = load(name)
        m = sk.MotionSpline(P, t, max_speed_ratio=None, method="qb")
        q = m.quality()
        ax = fig.add_subplot(grid[0, col], projection="3d")
        ts = np.linspace(t[0], t[-1], 4000)
        path = m.points(ts, [0.0, 0.0, 0.0])
        ax.plot(path[:, 0], path[:, 1], path[:, 2], color="black", linewidth=1.0, label="path of the flange origin")
        draw_frames(ax, P, 0.08, linewidth=2.2, alpha=1.0)
        ax.scatter(P[:, 0, 3], P[:, 1, 3], P[:, 2, 3], color="black", s=14, depthshade=False, label="the poses")
        equal_3d(ax, np.concatenate([path, P[:, :3, 3]]))
        ax.legend(fontsize=8, loc="upper left")
        verdict = "accepted" if q["speed_ratio"] <= 25 else "rejected by default (max_speed_ratio 25)"
        ax.set_title(f"{label}\nspeed ratio {q['speed_ratio']:.3g}: {verdict}", fontsize=10)
        plot_speed(m, fig.add_subplot(grid[1, col]), samples=4000)
    fig.suptitle("The loop limitation: built with max_speed_ratio=None to show what the default check rejects")
    return fig


def bernstein8(s: np.ndarray) -> np.ndarray:
    """The Bernstein polynomials of degree 8 at ``s``: shape ``(len(s), 9)``."""
    return np.array([comb(8, i) * (1 - s) ** (8 - i) * s**i for i in range(9)]).T


def rational_export() -> Figure:
    """The path of a tool point as exact rational Bézier curves of degree 8, one per segment."""
    P, t = load("poses.json")
    m = sk.MotionSpline(P, t, method="qb")
    X = np.array([0.0, 0.0, 0.1])
    fig = Figure(figsize=(11.0, 5.0), layout="constrained")
    ax = fig.add_subplot(1, 2, 1)
    s = np.linspace(0.0, 1.0, 200)
    basis = bernstein8(s)
    for k, seg in enumerate(m.segments):
        B = seg.point_path_bezier(X)  # (9, 4): (w, w x, w y, w z)
        polygon = B[:, 1:] / B[:, :1]
        h = basis @ B
        curve = h[:, 1:] / h[:, :1]
        colour = f"C{k}"
        ax.plot(curve[:, 0], curve[:, 2], color=colour, linewidth=2.0, label=f"segment {k}")
        ax.plot(polygon[:, 0], polygon[:, 2], "o--", color=colour, linewidth=0.7, markersize=3.5)
    knots = m.points(t, X)
    ax.plot(knots[:, 0], knots[:, 2], "o", color="black", markersize=5, label="the tool point at t_i")
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("z [m]")
    ax.legend(fontsize=8, loc="lower right")
    ax.set_title(
        "path of the tool point X = (0, 0, 0.1), seen along y: 4 rational Bézier\ncurves of degree 8 "
        "(solid) with their control polygons (dashed)",
        fontsize=10,
    )

    ax = fig.add_subplot(1, 2, 2)
    ts = np.linspace(t[0], t[-1], 2000)
    sampled = m.points(ts, X)
    err = np.zeros_like(ts)
    for seg in m.segments:
        a, _, b = seg.params
        inside = (ts >= a) & (ts <= b)
        h = bernstein8((ts[inside] - a) / (b - a)) @ seg.point_path_bezier(X)
        err[inside] = np.linalg.norm(h[:, 1:] / h[:, :1] - sampled[inside], axis=1)
    ax.semilogy(ts, np.maximum(err, 1e-18), color="black", linewidth=0.8)
    ax.set_ylim(1e-18, 1e-10)
    ax.set_xlabel("t")
    ax.set_ylabel("|Bézier form − MotionSpline.points|  [m]")
    ax.set_title("the exported curve is the motion's path (round-off only)", fontsize=10)
    return fig


def retimed() -> Figure:
    """The pick-and-place cycle retimed to a robot's limits: profiles against the limits."""
    P, t = load("pick_and_place.json")
    m = sk.MotionSpline(P, t)
    fast = m.retime(
        angular_speed=3.0,
        angular_acceleration=12.0,
        speed=1.0,
        acceleration=5.0,
        points=[[0.0, 0.0, 0.0], [0.0, 0.0, 0.15]],
    )
    return plot_retimed(
        fast,
        title=f"UR5e pick-and-place retimed to its limits: {t[-1] - t[0]:.2f} s recorded, "
        f"{fast.duration:.2f} s retimed (thick: a limit binds; grey: poses)",
        figsize=(11.0, 6.5),
    )


FIGURES: dict[str, Callable[[], Figure]] = {
    "constructions.png": constructions,
    "ur5e_motion.png": ur5e_motion,
    "c1_vs_gc1.png": c1_vs_gc1,
    "frame_invariance.png": frame_invariance,
    "sphere_and_plane.png": sphere_and_plane,
    "loop.png": loop,
    "rational_export.png": rational_export,
    "retimed.png": retimed,
}


def main(argv: list[str]) -> int:
    out = Path(argv[0]) if argv else Path(__file__).resolve().parent / "figures"
    out.mkdir(parents=True, exist_ok=True)
    for name, make in FIGURES.items():
        start = time.perf_counter()
        fig = make()
        fig.savefig(out / name, dpi=DPI, metadata={"Software": None})
        print(f"wrote {out / name} ({time.perf_counter() - start:.1f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
