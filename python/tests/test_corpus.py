"""The realistic corpus of issue 11 (tests/data/corpus, scripts/make_corpus.py) through the
default construction, ``MotionSpline(poses, t)`` = ``method="cubic"``, ``ends="not-a-knot"``.

What every case must show (issue 11, "What it must show"):

- it builds; it passes through the poses to 1e-12 relative to the data's size;
- its peak angular and linear speeds (64 samples per interval) are each at most
  ``max(2.5 × scipy's, 3)`` times the largest chord rate, scipy's being ``RotationSpline`` +
  ``CubicSpline`` on the same data;
- it is frame invariant: the motion through ``F T_i G`` is ``F γ(t) G`` to 1e-12;
- it is C²: the twist's derivative does not jump at the knots;
- it agrees with the independent numpy reference (cubic_reference.py) to 1e-12.

Then the other end conditions against the reference ("natural", "rest", "periodic", given end
twists), rest-to-rest motions at rest at both ends, periodic motions C² across the seam, what
Algorithm 1 (``method="qb"``) does on each case, and the keyframe prediction on the real
trajectories of tests/data/real against scipy's.

The measures are defined in corpus_metrics.py.
"""

from __future__ import annotations

import importlib.util
import sys
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from conftest import REPO

import corpus_metrics as cm
import cubic_reference as cr
import study_kinematics as sk

CORPUS = REPO / "tests" / "data" / "corpus"
REAL = REPO / "tests" / "data" / "real"


def _load_generator() -> Any:
    """scripts/make_corpus.py as a module (it is a script, not a package)."""
    spec = importlib.util.spec_from_file_location("make_corpus", REPO / "scripts" / "make_corpus.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules.setdefault("make_corpus", module)
    spec.loader.exec_module(module)
    return module


make_corpus = _load_generator()
NAMES = sorted(p.stem for p in CORPUS.glob("*.json"))
LONG = make_corpus.LONG_NAME
DENSE = [n for n in NAMES if n != LONG]  # the cases sampled densely (all but the 10,000 poses)


@lru_cache(maxsize=None)
def case(name: str) -> tuple[np.ndarray, np.ndarray, dict[str, Any]]:
    """``(times, poses, record)`` of a corpus case (read once)."""
    rec = make_corpus.load_case(CORPUS / f"{name}.json")
    return rec["times"], rec["poses"], rec


def cubic(poses: np.ndarray, t: np.ndarray, **kwargs: Any) -> Any:
    """The construction under test, with its options named (the defaults must be these)."""
    return sk.MotionSpline(poses, t, method="cubic", **kwargs)


@lru_cache(maxsize=None)
def default_motion(name: str) -> Any:
    """The default construction ``MotionSpline(poses, t)`` of a case (built once)."""
    t, T, _ = case(name)
    return sk.MotionSpline(T, t)


@lru_cache(maxsize=None)
def scipy_ratios(name: str) -> tuple[float, float]:
    t, T, _ = case(name)
    return cm.speed_ratios(cm.ScipyMotion(T, t), T, t)


# --------------------------------------------------------------------------------------------
# The corpus itself and the reference (these need only what the library has always had)
# --------------------------------------------------------------------------------------------


def test_corpus_has_every_kind_and_matches_its_generator() -> None:
    kinds = {case(n)[2]["kind"] for n in NAMES}
    assert kinds >= {"smooth", "arm", "pick_and_place", "scara", "camera", "vehicle", "wrist", "coarse", "long"}
    assert set(NAMES) == set(make_corpus.CASES), "tests/data/corpus and scripts/make_corpus.py disagree"
    for name in make_corpus.CASES:
        t, T, rec = case(name)
        want = make_corpus.case_record(name)
        assert {k: want[k] for k in ("kind", "closed", "quaternion_loop")} == {k: rec[k] for k in ("kind", "closed", "quaternion_loop")}
        if "generated" in want:  # made at load: load_case compared it with the stored check
            assert "generated" in rec and len(t) == want["count"] > make_corpus.STORE_LIMIT
            continue
        assert np.array_equal(np.array(want["times"]), t), f"{name}: times differ from the generator's"
        # Bit for bit where the platform's libm agrees; to round-off anywhere.
        assert np.abs(np.array(want["poses"]) - T).max() <= 1e-13 * cm.size(T), f"{name}: poses differ"
    t, T, _ = case(LONG)
    assert len(t) == 10_000 and np.all(np.diff(t) > 0)
    assert len(case("smooth_2001")[0]) == 2001


@pytest.mark.parametrize("name", NAMES)
def test_corpus_case_is_proper_data(name: str) -> None:
    t, T, rec = case(name)
    assert len(t) == len(T) >= 5 and np.all(np.diff(t) > 0)
    R = T[:, :3, :3]
    assert np.abs(R @ np.swapaxes(R, 1, 2) - np.eye(3)).max() < 1e-13
    assert np.all(np.linalg.det(R) > 0)
    assert np.array_equal(T[:, 3], np.tile([0.0, 0.0, 0.0, 1.0], (len(T), 1)))
    if rec["closed"]:
        assert np.array_equal(T[0], T[-1])
        a = cr.lift(T)
        assert (a[-1, :4] @ a[0, :4] < 0) == rec["quaternion_loop"], "quaternion_loop flag is wrong"


def test_corpus_reference_study_points_match_the_library() -> None:
    """The reference's eqs. (4), (5), (7) against study_from_matrix / matrix_from_study."""
    rng = np.random.default_rng(7)
    n = 500
    axis = rng.normal(size=(n, 3))
    axis /= np.linalg.norm(axis, axis=1, keepdims=True)
    angle = rng.uniform(0.0, np.pi, n)
    angle[:5] = [0.0, np.pi, np.pi - 1e-9, 1e-9, np.pi / 2]  # the edges of eq. (4)'s pivoting
    T = make_corpus.rigid(make_corpus.exp_so3(angle[:, None] * axis), rng.normal(size=(n, 3)) * 3.0)
    a = cr.study_point(T)
    b = sk.study_from_matrix(T)
    sign = np.sign(np.sum(a * b, axis=1))[:, None]
    assert np.abs(a - sign * b).max() < 1e-14
    # The reference's convention, literally: p = (cos θ/2, −sin θ/2·n), d = −½ p·(0, t).
    want_p = np.concatenate([np.cos(angle / 2)[:, None], -np.sin(angle / 2)[:, None] * axis], 1)
    s = np.sign(np.sum(a[:, :4] * want_p, axis=1))[:, None]
    assert np.abs(a[:, :4] - s * want_p).max() < 1e-14
    # Eq. (7) on the quadric, and off it (the projection from G^u), against the library.
    assert cm.pose_error(cr.pose(a), T, 3.0) < 1e-14
    x = rng.normal(size=(n, 8))
    assert np.abs(cr.pose(x) - sk.matrix_from_study(x)).max() < 1e-13
    # With the printed m31 of eq. (7) the rotation block would not be orthogonal.
    H = cr.paper_matrix(a)
    assert np.abs(H[:, 3, 1] - 2 * (a[:, 2] * a[:, 3] - a[:, 0] * a[:, 1])).max() > 0.1


def test_corpus_reference_twists_and_end_conditions() -> None:
    """The reference is what it says: twists are Ṫ T⁻¹, rest ends are at rest, given end
    twists are met, periodic curves close C² (also when the aligned points come back as -a_0)."""
    t, T, _ = case("camera_dolly")
    ref = cr.CubicReference(T, t)
    ts = np.linspace(t[0] + 0.05, t[-1] - 0.05, 40)
    h = 1e-6
    dT = (ref.matrices(ts + h) - ref.matrices(ts - h)) / (2 * h)
    X = dT @ np.linalg.inv(ref.matrices(ts))
    fd = np.concatenate([np.stack([X[:, 2, 1], X[:, 0, 2], X[:, 1, 0]], -1), X[:, :3, 3]], -1)
    assert np.abs(ref.twists(ts) - fd).max() < 1e-7
    assert np.abs(cr.CubicReference(T, t, "rest").twists(t[[0, -1]])).max() < 1e-14
    ends = (np.array([0.1, 0.2, -0.3, 0.5, 0.0, 0.2]), np.array([0.0, 0.0, 0.4, -0.2, 0.1, 0.0]))
    got = cr.CubicReference(T, t, ends).twists(t[[0, -1]])
    assert np.abs(got - np.array(ends)).max() < 1e-14
    for name, anti in (("camera_orbit_closed", True), ("pick_and_place_closed", False)):
        t, T, _ = case(name)
        ref = cr.CubicReference(T, t, "periodic")
        assert ref.antiperiodic == anti
        c0, c1 = ref.study([t[0]]), ref.study([t[-1]])
        sign = -1.0 if anti else 1.0
        for k in range(3):
            assert np.abs(ref.spline(t[-1], k) - sign * ref.spline(t[0], k)).max() < 1e-12
        assert np.abs(c1 - sign * c0).max() < 1e-14
        assert cm.pose_error(ref.matrices(t), T, cm.size(T)) < 1e-14


# --------------------------------------------------------------------------------------------
# The default construction over the corpus
# --------------------------------------------------------------------------------------------


def test_corpus_default_is_the_cubic_not_a_knot_construction() -> None:
    t, T, _ = case("coarse_8")
    m = sk.MotionSpline(T, t)
    assert m.method == "cubic"
    ts = cm.dense(t, 16)
    np.testing.assert_array_equal(m.matrices(ts), cubic(T, t, ends="not-a-knot").matrices(ts))


@pytest.mark.parametrize("name", NAMES)
def test_corpus_builds_and_interpolates(name: str) -> None:
    t, T, _ = case(name)
    m = default_motion(name)
    err = cm.pose_error(m.matrices(t), T, cm.size(T))
    assert err <= 1e-12, f"{name}: interpolation error {err:.1e} relative to the data's size"


@pytest.mark.parametrize("name", DENSE)
def test_corpus_peak_speeds_against_scipy(name: str) -> None:
    t, T, _ = case(name)
    ours_w, ours_v = cm.speed_ratios(default_motion(name), T, t)
    sci_w, sci_v = scipy_ratios(name)
    assert ours_w <= max(2.5 * sci_w, 3.0), f"{name}: angular peak {ours_w:.2f} x chord (scipy {sci_w:.2f})"
    assert ours_v <= max(2.5 * sci_v, 3.0), f"{name}: linear peak {ours_v:.2f} x chord (scipy {sci_v:.2f})"


@pytest.mark.parametrize("name", NAMES)
def test_corpus_frame_invariance(name: str) -> None:
    t, T, _ = case(name)
    ts = cm.dense(t, 8) if name != LONG else np.linspace(t[0], t[-1], 997)
    for seed in (1, 2):
        err = cm.frame_invariance_error(lambda P, s: sk.MotionSpline(P, s), T, t, ts, seed=seed)
        assert err <= 1e-12, f"{name}: motion through F T G differs from F γ G by {err:.1e}"


@pytest.mark.parametrize("name", DENSE)
def test_corpus_acceleration_is_continuous(name: str) -> None:
    t, T, _ = case(name)
    jump = cm.acceleration_jump(default_motion(name), t)
    # The one-sided differences are good to ~1e-9 of the acceleration's scale (corpus_metrics.py);
    # a C¹ motion jumps by 1e-4 to 1 of it.
    assert jump <= 1e-6, f"{name}: the twist's derivative jumps by {jump:.1e} of its scale at a knot"


@pytest.mark.parametrize("name", ["camera_dolly", "smooth_31", "wrist_10hz"])
def test_corpus_jump_measure_tells_c1_from_c2(name: str) -> None:
    """The measure is not blind: Algorithm 1's joints are C¹ only and show, scipy's spline
    and the numpy reference are C² and do not."""
    t, T, _ = case(name)
    assert cm.acceleration_jump(sk.MotionSpline(T, t, method="qb", max_speed_ratio=None), t) >= 1e-5
    assert cm.acceleration_jump(cm.ScipyMotion(T, t), t) <= 1e-9
    assert cm.acceleration_jump(cr.CubicReference(T, t), t) <= 1e-9


@pytest.mark.parametrize("name", NAMES)
def test_corpus_agrees_with_the_numpy_reference(name: str) -> None:
    t, T, _ = case(name)
    m = default_motion(name)
    ref = cr.CubicReference(T, t)
    if name == LONG:
        ts = np.sort(np.random.default_rng(3).uniform(t[0], t[-1], 2000))
    else:
        ts = cm.dense(t, 16)
    scale = cm.size(T)
    err = cm.pose_error(m.matrices(ts), ref.matrices(ts), scale)
    assert err <= 1e-12, f"{name}: matrices differ from the reference by {err:.1e}"
    cw, cv = cm.chord_rates(T, t)
    dxi = np.abs(m.twists(ts) - ref.twists(ts))
    assert dxi[:, :3].max() <= 1e-9 * max(cw, 1e-300), f"{name}: angular velocities differ"
    assert dxi[:, 3:].max() <= 1e-9 * max(cv + cw * scale, 1e-300), f"{name}: linear velocities differ"


@pytest.mark.parametrize("name", [n for n in DENSE if case(n)[2]["kind"] in ("wrist", "vehicle", "scara")])
def test_corpus_spherical_and_planar_data_keep_their_kind(name: str) -> None:
    """A wrist's motion keeps its centre fixed, a vehicle's stays in its plane, a SCARA's
    turns about the vertical only, between the poses too."""
    t, T, rec = case(name)
    M = default_motion(name).matrices(cm.dense(t, 16))
    scale = cm.size(T)
    if rec["kind"] == "wrist":
        centre = M[:, :3, :3] @ -make_corpus.WRIST_OFFSET + M[:, :3, 3]
        assert np.abs(centre - make_corpus.WRIST_CENTRE).max() <= 1e-12 * scale
    else:
        axis = M[:, 2, :3]  # the image of the body's z axis, row 3 of R: (0, 0, ±1) throughout
        assert np.abs(np.abs(axis) - [0.0, 0.0, 1.0]).max() <= 1e-12
        if rec["kind"] == "vehicle":
            assert np.abs(M[:, 2, 3] - T[0, 2, 3]).max() <= 1e-12 * scale


# --------------------------------------------------------------------------------------------
# End conditions
# --------------------------------------------------------------------------------------------

END_CASES = ["ur5e_single_move", "coarse_8", "camera_dolly", "wrist_4hz", "vehicle_drive_1hz", "smooth_25_b"]


@pytest.mark.parametrize("ends", ["natural", "rest"])
@pytest.mark.parametrize("name", END_CASES)
def test_corpus_end_conditions_agree_with_the_reference(name: str, ends: str) -> None:
    t, T, _ = case(name)
    m = cubic(T, t, ends=ends)
    ref = cr.CubicReference(T, t, ends)
    ts = cm.dense(t, 16)
    assert cm.pose_error(m.matrices(ts), ref.matrices(ts), cm.size(T)) <= 1e-12
    assert cm.pose_error(m.matrices(t), T, cm.size(T)) <= 1e-12
    assert cm.acceleration_jump(m, t) <= 1e-6


@pytest.mark.parametrize("ends", ["not-a-knot", "natural", "rest"])
@pytest.mark.parametrize("count", [2, 3, 4])
def test_corpus_few_poses_agree_with_the_reference(count: int, ends: str) -> None:
    """Two poses (the straight segment for not-a-knot), three (the parabola) and four, as
    scipy's CubicSpline makes them, on coarse data."""
    t, T, _ = case("coarse_8")
    t, T = t[:count], T[:count]
    m = cubic(T, t, ends=ends)
    ref = cr.CubicReference(T, t, ends)
    ts = cm.dense(t, 32)
    assert cm.pose_error(m.matrices(ts), ref.matrices(ts), cm.size(T)) <= 1e-12
    if count == 2 and ends == "not-a-knot":  # a straight segment in the image space
        a = ref.study(ts)
        u = ((ts - t[0]) / (t[1] - t[0]))[:, None]
        assert np.abs(a - ((1 - u) * ref.points[0] + u * ref.points[1])).max() < 1e-14


@pytest.mark.parametrize("name", [n for n in DENSE if case(n)[2]["kind"] in ("arm", "pick_and_place", "scara", "wrist")])
def test_corpus_rest_ends_are_at_rest(name: str) -> None:
    t, T, _ = case(name)
    m = cubic(T, t, ends="rest")
    cw, cv = cm.chord_rates(T, t)
    for frame in ("spatial", "body"):
        xi = m.twists(t[[0, -1]], frame=frame)
        assert np.abs(xi[:, :3]).max() <= 1e-12 * cw, f"{name}: angular velocity at the ends ({frame})"
        assert np.abs(xi[:, 3:]).max() <= 1e-12 * (cv + cw * cm.size(T)), f"{name}: linear velocity at the ends"


def test_corpus_given_end_twists() -> None:
    t, T, _ = case("ur5e_three_moves")
    w0 = np.array([0.2, -0.1, 0.3, 0.05, 0.1, -0.02])  # spatial (ω, v), the user's frame
    w1 = np.array([-0.1, 0.0, 0.2, 0.0, -0.05, 0.1])
    m = cubic(T, t, ends=(w0, w1))
    got = m.twists(t[[0, -1]])
    assert np.abs(got - np.array([w0, w1])).max() <= 1e-12
    assert cm.pose_error(m.matrices(t), T, cm.size(T)) <= 1e-12
    ref = cr.CubicReference(T, t, (w0, w1))
    ts = cm.dense(t, 8)
    assert cm.pose_error(m.matrices(ts), ref.matrices(ts), cm.size(T)) <= 1e-12


def adjoint(F: np.ndarray, xi: np.ndarray) -> np.ndarray:
    """The spatial twist ``(ω, v)`` seen from the new fixed frame ``F``: ``Ad_F ξ``."""
    R, p = F[:3, :3], F[:3, 3]
    w = R @ xi[:3]
    return np.concatenate([w, R @ xi[3:] + np.cross(p, w)])


@pytest.mark.parametrize("ends", ["natural", "rest", "periodic", "twists"])
def test_corpus_other_end_conditions_are_frame_invariant(ends: str) -> None:
    name = "pick_and_place_closed" if ends == "periodic" else "wrist_4hz"
    t, T, _ = case(name)
    w0 = np.array([0.3, -0.2, 0.1, 0.02, 0.0, -0.05])
    w1 = np.array([0.0, 0.4, -0.2, 0.1, 0.05, 0.0])
    ts = cm.dense(t, 8)
    for seed in (3, 4):
        F, G = cm.random_frames(cm.size(T), seed)
        if ends == "twists":  # given spatial twists move with the fixed frame, not the tool's
            a = cubic(F @ T @ G, t, ends=(adjoint(F, w0), adjoint(F, w1)))
            b = cubic(T, t, ends=(w0, w1))
        else:
            a, b = cubic(F @ T @ G, t, ends=ends), cubic(T, t, ends=ends)
        err = cm.pose_error(a.matrices(ts), F @ b.matrices(ts) @ G, cm.size(F @ T @ G))
        assert err <= 1e-12, f"ends={ends}: motion through F T G differs from F γ G by {err:.1e}"


CLOSED = [n for n in DENSE if case(n)[2]["closed"]]


@pytest.mark.parametrize("name", CLOSED)
def test_corpus_periodic_is_c2_across_the_seam(name: str) -> None:
    t, T, rec = case(name)
    m = cubic(T, t, ends="periodic")
    ref = cr.CubicReference(T, t, "periodic")
    ts = cm.dense(t, 16)
    assert cm.pose_error(m.matrices(ts), ref.matrices(ts), cm.size(T)) <= 1e-12, f"{name}: differs from the reference"
    # Across the seam: the motion after t_n continues as the motion after t_0.
    assert cm.pose_error(m.matrices(t[[-1]]), m.matrices(t[[0]]), cm.size(T)) <= 1e-14
    xi0, xi1 = m.twists(t[[0, -1]])
    cw, cv = cm.chord_rates(T, t)
    assert np.abs(xi0 - xi1).max() <= 1e-10 * (cw + cv + cw * cm.size(T)), f"{name}: twist jumps at the seam"
    room = np.array([min(t[1] - t[0], t[-1] - t[-2])])
    jump = cm.jumps_at(m, t[-1:], t[:1], room, cm.acceleration_scale(m, t))[0]  # t_n- against t_0+
    assert jump <= 1e-6, f"{name}: the acceleration jumps by {jump:.1e} of its scale at the seam"


def test_corpus_periodic_needs_a_closed_motion() -> None:
    t, T, _ = case("camera_dolly")
    with pytest.raises(sk.StudyError):
        cubic(T, t, ends="periodic")


# --------------------------------------------------------------------------------------------
# Algorithm 1 (method="qb") on the corpus: what it does (expected to fail on most)
# --------------------------------------------------------------------------------------------


def qb_outcome(name: str) -> str:
    """``"built"`` or the error's kind of ``MotionSpline(poses, t, method="qb")``."""
    t, T, _ = case(name)
    try:
        m = sk.MotionSpline(T, t, method="qb")
    except sk.StudyError as e:
        assert e.kind, f"{name}: an error without a kind: {e}"
        return str(e.kind)
    err = cm.pose_error(m.matrices(t), T, cm.size(T))
    assert err <= 1e-9, f"{name}: qb built a motion that misses the poses by {err:.1e}"
    assert m.quality()["speed_ratio"] <= 25.0, f"{name}: qb built a motion beyond its own quality limit"
    return "built"


def test_corpus_qb_builds_or_reports_an_error_kind() -> None:
    outcomes = {name: qb_outcome(name) for name in NAMES}
    print("\nmethod='qb' on the corpus:")
    for name, what in outcomes.items():
        print(f"  {name:30s} {what}")
    assert set(outcomes) == set(NAMES)


# --------------------------------------------------------------------------------------------
# Real trajectories: keyframe prediction against scipy
# --------------------------------------------------------------------------------------------

REAL_RUNS = [(f, k) for f, ks in cm.REAL_KEYFRAMES.items() for k in ks]


@pytest.mark.parametrize(("filename", "every"), REAL_RUNS)
def test_corpus_real_keyframes(filename: str, every: int) -> None:
    """Motion-capture ground truth thinned to keyframes: the default predicts the samples in
    between as well as scipy (median within 20 %, worst within 50 % of scipy's errors)."""
    t, T = cm.load_tum(REAL / filename)
    ours = cm.keyframe_prediction(lambda P, s: sk.MotionSpline(P, s), t, T, every)
    theirs = cm.keyframe_prediction(cm.ScipyMotion, t, T, every)
    for what in ("position", "rotation"):
        assert ours[f"{what}_median"] <= 1.2 * theirs[f"{what}_median"], (what, ours, theirs)
        assert ours[f"{what}_max"] <= 1.5 * theirs[f"{what}_max"], (what, ours, theirs)


def test_corpus_real_data_are_real_and_documented() -> None:
    readme = (REAL / "README.md").read_text()
    for filename in cm.REAL_KEYFRAMES:
        assert filename in readme
        t, T = cm.load_tum(REAL / filename)
        assert len(t) > 1000 and np.all(np.diff(t) > 0)
    assert "CC BY 4.0" in readme and "Sturm" in readme


# --------------------------------------------------------------------------------------------
# The report (benches/corpus_report.py)
# --------------------------------------------------------------------------------------------


def _report_module() -> Any:
    spec = importlib.util.spec_from_file_location("corpus_report", REPO / "benches" / "corpus_report.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_corpus_report_rows_and_its_section_of_benchmarks(tmp_path: Path) -> None:
    report = _report_module()
    rec = make_corpus.load_case(CORPUS / "pick_and_place_shipped.json")
    row = report.measure(rec)
    assert row["cubic"] == "built" and row["cubic_interp"] <= 1e-12 and row["cubic_fi"] <= 1e-12
    assert row["qb"] != "built" and row["scipy_fi"] > 1e-3  # Algorithm 1 loops; scipy is not CTI
    md = report.report([row], [], 1.0)
    assert "| pick_and_place_shipped | 9 | built |" in md
    # --write replaces its marked section only, adding it at the end the first time.
    bench = tmp_path / "BENCHMARKS.md"
    original = (REPO / "BENCHMARKS.md").read_text()
    head = original.split("\n" + report.SECTION + "\n")[0].rstrip("\n")  # the file without the section
    bench.write_text(head + "\n")
    report.write_section("a first table", bench)
    report.write_section("second\ntable", bench)
    text = bench.read_text()
    assert text.startswith(head) and text.count(report.BEGIN) == 1 and text.count(report.SECTION) == 1
    assert text.endswith(f"{report.BEGIN}\nsecond\ntable\n{report.END}\n") and "a first table" not in text
