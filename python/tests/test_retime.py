"""Retiming (issue 14) from Python: the same poses in the same order, the limits on dense
samples, rest ends, and the duration against a fine-grid time-optimal reference computed here
with numpy alone (finite differences of the motion's matrices; no code shared with the core)."""

from __future__ import annotations

import json

import numpy as np
import pytest
from conftest import REPO

import study_kinematics as sk

CORPUS = REPO / "tests" / "data" / "corpus"
TOOL = np.array([[0.0, 0.0, 0.0], [0.0, 0.05, 0.12]])
LIMITS = {"angular_speed": 1.2, "angular_acceleration": 3.0, "speed": 0.4, "acceleration": 1.5}


def load(name: str) -> tuple[np.ndarray, np.ndarray]:
    d = json.loads((CORPUS / f"{name}.json").read_text(encoding="utf-8"))
    return np.asarray(d["poses"], dtype=float), np.asarray(d["times"], dtype=float)


def motions() -> list[tuple[str, sk.MotionSpline]]:
    out = []
    for name in ["ur5e_single_move", "pick_and_place_shipped", "coarse_8"]:
        if not (CORPUS / f"{name}.json").exists():
            continue
        poses, times = load(name)
        out.append((name, sk.MotionSpline(poses, times)))
    return out


def skew_vee(m: np.ndarray) -> np.ndarray:
    return 0.5 * np.stack([m[..., 2, 1] - m[..., 1, 2], m[..., 0, 2] - m[..., 2, 0], m[..., 1, 0] - m[..., 0, 1]], axis=-1)


def reference_duration(m: sk.MotionSpline, points: np.ndarray, n: int = 300, eps: float = 1e-5) -> float:
    """Phase-plane time-optimal duration on a fine grid: path derivatives by central
    differences inside each knot interval, u_max by bisection, forward and backward passes."""
    params = np.asarray(m.params)
    rows = []  # per node: list of (a, b, V, A) with |b| sqrt(u) <= V, |a u + b sigma| <= A
    ts = []
    for i in range(len(params) - 1):
        lo, hi = params[i], params[i + 1]
        t = np.linspace(lo, hi, n + 1)
        c = np.clip(t, lo + eps, hi - eps)
        M0, M1, M2, Mt = m.matrices(c - eps), m.matrices(c), m.matrices(c + eps), m.matrices(t)
        d1 = (M2 - M0) / (2 * eps)
        d2 = (M2 - 2 * M1 + M0) / eps**2
        d1 = d1 + d2 * (t - c)[:, None, None]
        R = Mt[:, :3, :3]
        w = skew_vee(d1[:, :3, :3] @ R.transpose(0, 2, 1))
        dw = skew_vee(d2[:, :3, :3] @ R.transpose(0, 2, 1))
        node_rows = [[(dw[j], w[j], LIMITS["angular_speed"], LIMITS["angular_acceleration"])] for j in range(n + 1)]
        for x in points:
            v = d1[:, :3, :3] @ x + d1[:, :3, 3]
            a = d2[:, :3, :3] @ x + d2[:, :3, 3]
            for j in range(n + 1):
                node_rows[j].append((a[j], v[j], LIMITS["speed"], LIMITS["acceleration"]))
        for j in range(n + 1):
            if j == 0 and i > 0:
                rows[-1].extend(node_rows[0])  # both sides at a knot
            else:
                rows.append(node_rows[j])
                ts.append(t[j])
    ts_arr = np.asarray(ts)

    def bounds(row: list, u: float) -> tuple[float, float] | None:
        lo, hi = -np.inf, np.inf
        for a, b, V, A in row:
            bb = float(b @ b)
            if bb * u > V * V:
                return None
            qa, qb, qc = bb, 2.0 * float(a @ b) * u, float(a @ a) * u * u - A * A
            disc = qb * qb - 4 * qa * qc
            if disc < 0:
                return None
            r = np.sqrt(disc)
            lo, hi = max(lo, (-qb - r) / (2 * qa)), min(hi, (-qb + r) / (2 * qa))
        return (lo, hi) if lo <= hi else None

    umax = []
    for row in rows:
        lo, hi = 0.0, 1.0
        while bounds(row, hi) is not None:
            hi *= 2
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if bounds(row, mid) is not None else (lo, mid)
        umax.append(lo)
    k = len(ts_arr)
    u = np.zeros(k)
    for i in range(1, k):
        b = bounds(rows[i - 1], u[i - 1])
        s = b[1] if b else 0.0
        u[i] = min(umax[i], max(u[i - 1] + 2 * (ts_arr[i] - ts_arr[i - 1]) * s, 0.0))
    u[-1] = 0.0
    for i in range(k - 2, -1, -1):
        b = bounds(rows[i + 1], u[i + 1])
        s = b[0] if b else 0.0
        u[i] = min(u[i], max(u[i + 1] - 2 * (ts_arr[i + 1] - ts_arr[i]) * s, 0.0))
    rate = np.sqrt(u)
    return float(np.sum(2 * np.diff(ts_arr) / (rate[:-1] + rate[1:])))


@pytest.mark.parametrize("name,m", motions())
def test_retimed_motion_meets_the_limits_and_the_reference(name: str, m: sk.MotionSpline) -> None:
    r = m.retime(points=TOOL, **LIMITS)
    assert r.duration > 0
    # The same poses in the same order, at increasing times.
    kt = r.knot_times
    assert np.all(np.diff(kt) > 0) and kt[0] == 0.0 and kt[-1] == r.duration
    np.testing.assert_allclose(r.matrices(kt), m.matrices(m.params), atol=1e-12)
    # At rest at both ends.
    np.testing.assert_array_equal(r.twists([0.0, r.duration]), np.zeros((2, 6)))
    # Dense samples within every limit (1e-9 relative).
    tau = np.linspace(0.0, r.duration, 4096 * 2 * (len(m.params) - 1))
    for x in TOOL:
        k = r.kinematics(tau, tuple(x))
        norm = lambda v: np.linalg.norm(v, axis=-1)  # noqa: E731
        assert norm(k["angular_velocity"]).max() <= LIMITS["angular_speed"] * (1 + 1e-9)
        assert norm(k["angular_acceleration"]).max() <= LIMITS["angular_acceleration"] * (1 + 1e-9)
        assert norm(k["velocity"]).max() <= LIMITS["speed"] * (1 + 1e-9)
        assert norm(k["acceleration"]).max() <= LIMITS["acceleration"] * (1 + 1e-9)
    # The point velocity from the twists agrees (v + omega x p).
    tw = r.twists(tau[::97])
    p = r.matrices(tau[::97])[:, :3, :3] @ TOOL[1] + r.matrices(tau[::97])[:, :3, 3]
    v = tw[:, 3:] + np.cross(tw[:, :3], p)
    np.testing.assert_allclose(v, r.kinematics(tau[::97], tuple(TOOL[1]))["velocity"], atol=1e-9)
    # Within 5 % of the independent time-optimal reference.
    ref = reference_duration(m, TOOL)
    assert abs(r.duration / ref - 1) < 0.05, (name, r.duration, ref)


needs_corpus = pytest.mark.skipif(not (CORPUS / "coarse_8.json").exists(), reason="needs the checkout's corpus")


@needs_corpus
def test_scaling_and_errors() -> None:
    poses, times = load("coarse_8")
    m = sk.MotionSpline(poses, times)
    speeds = {"angular_speed": 1.0, "speed": 0.3}
    d = m.retime(**speeds).duration
    d4 = m.retime(**{k: 4 * v for k, v in speeds.items()}).duration
    assert abs(d4 - d / 4) <= 1e-12 * d
    acc = {"angular_acceleration": 2.0, "acceleration": 1.0}
    d = m.retime(**acc).duration
    d4 = m.retime(**{k: 4 * v for k, v in acc.items()}).duration
    assert abs(d4 - d / 2) <= 1e-12 * d
    with pytest.raises(sk.ParameterError) as e:
        m.retime()
    assert e.value.kind == "InvalidLimits"
    with pytest.raises(ValueError):
        m.retime(speed=-1.0)
    with pytest.raises(ValueError):
        m.retime(speed=1.0, start="moving")
    with pytest.raises(sk.DegenerateError) as e2:
        m.retime(speed=1e-6, start="own-speed")
    assert e2.value.kind == "RetimeInfeasible"
    law = m.retime(speed=0.3).time_law([0.0, 0.5])
    assert law.shape == (2, 3) and law[0, 1] == 0.0


@needs_corpus
def test_reparametrize_and_plot() -> None:
    poses, times = load("coarse_8")
    m = sk.MotionSpline(poses, times)
    r = m.reparametrize("arc-length", point=(0.0, 0.0, 0.1), tolerance=1e-7)
    assert r.deviation is not None and r.deviation <= 1e-7 and r.limits is None
    tau = np.linspace(0.0, r.duration, 5001)
    speed = np.linalg.norm(r.kinematics(tau, (0.0, 0.0, 0.1))["velocity"], axis=-1)
    assert np.abs(speed - 1.0).max() < 1e-6
    np.testing.assert_allclose(r.matrices(r.knot_times), m.matrices(m.params), atol=1e-12)
    with pytest.raises(ValueError):
        m.reparametrize("curvature")
    pytest.importorskip("matplotlib")
    from study_kinematics.plot import plot_retimed

    rt = m.retime(points=TOOL, **LIMITS)
    assert rt.limits is not None and rt.limits["speed"] == LIMITS["speed"]
    fig = plot_retimed(rt)
    assert len(fig.axes) == 4
    plot_retimed(r)  # no limits: the speeds alone


@needs_corpus
def test_cell_bezier_is_the_retimed_curve() -> None:
    from math import comb

    poses, times = load("coarse_8")
    m = sk.MotionSpline(poses, times)
    r = m.retime(speed=0.3, angular_speed=1.0, acceleration=1.0)
    nodes = r.nodes
    th = np.linspace(0.0, 1.0, 7)
    basis = np.array([[comb(20, i) * (1 - x) ** (20 - i) * x**i for i in range(21)] for x in th])
    for cell in [0, 5, len(nodes) // 2, len(nodes) - 2]:
        b = r.cell_bezier(cell)
        assert b.shape == (21, 8)
        c = basis @ b
        tau = nodes[cell, 0] + th * (nodes[cell + 1, 0] - nodes[cell, 0])
        # The cubic's curve is off M6: its pose is that of the projection c - (p.d/|p|^2)(0, p).
        p, d = c[:, :4], c[:, 4:]
        on = np.concatenate([p, d - (np.sum(p * d, axis=1) / np.sum(p * p, axis=1))[:, None] * p], axis=1)
        np.testing.assert_allclose(sk.matrix_from_study(on), r.matrices(tau), atol=1e-10)
    with pytest.raises(sk.ParameterError):
        r.cell_bezier(len(nodes) - 1)


@needs_corpus
def test_certified_ratios_bound_every_cell() -> None:
    poses, times = load("coarse_8")
    r = sk.MotionSpline(poses, times).retime(speed=0.3, angular_speed=1.0, acceleration=1.0)
    nodes = r.nodes
    accept = 1.0 - 2.0**-12
    for cell in [0, 3, len(nodes) // 2, len(nodes) - 2]:
        ratios = r.certified_ratios(cell)
        assert ratios.shape == (4,)
        # The limits it was retimed to: no angular acceleration limit given, so 0 there.
        assert ratios[1] == 0.0 and np.all(ratios <= accept) and ratios[0] > 0.0
        # The same limits given explicitly; halved limits are exceeded (ratios scale).
        same = r.certified_ratios(cell, speed=0.3, angular_speed=1.0, acceleration=1.0)
        np.testing.assert_array_equal(same, ratios)
    # The certificate's bounds are above the sampled ratios (dense samples of one cell).
    cell = len(nodes) // 2
    tau = np.linspace(nodes[cell, 0], nodes[cell + 1, 0], 257)
    kin = r.kinematics(tau)
    speed = np.linalg.norm(kin["velocity"], axis=-1).max() / 0.3
    assert speed <= r.certified_ratios(cell)[2]
    with pytest.raises(sk.ParameterError):
        r.certified_ratios(len(nodes) - 1)
    back = sk.RetimedMotion.from_json(r.to_json())
    with pytest.raises(sk.ParameterError):
        back.certified_ratios(0)  # a loaded motion keeps no limits: give them
    np.testing.assert_array_equal(back.certified_ratios(cell, speed=0.3, angular_speed=1.0, acceleration=1.0), r.certified_ratios(cell))


@needs_corpus
def test_retimed_motion_saves_and_loads() -> None:
    poses, times = load("coarse_8")
    r = sk.MotionSpline(poses, times).retime(speed=0.3, angular_speed=1.0, acceleration=1.0)
    back = sk.RetimedMotion.from_json(r.to_json())
    assert back.duration == r.duration and back.limits is None
    tau = np.linspace(0.0, r.duration, 101)
    np.testing.assert_array_equal(back.matrices(tau), r.matrices(tau))
    assert json_roundtrip_is_indented(r)
    with pytest.raises(sk.FormatError):
        sk.RetimedMotion.from_json(r.to_json()[:100])


def json_roundtrip_is_indented(r: sk.RetimedMotion) -> bool:
    text = r.to_json(indent=2)
    return "\n  " in text and sk.RetimedMotion.from_json(text).duration == r.duration
