"""The cross-language test vectors tests/vectors/reference.json (from an independent NumPy
implementation of the paper), with the tolerances of the Rust suite
(crates/study-core/tests/reference_vectors.rs)."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from conftest import projective_distance

import study_kinematics as sk


def test_mapping_vectors(reference: dict[str, Any]) -> None:
    cases = reference["mapping"]
    assert len(cases) >= 10
    for i, case in enumerate(cases):
        T, want = np.array(case["pose"]), np.array(case["study"])
        scale = 1.0 + np.abs(want).max()
        a = sk.study_from_matrix(T)
        assert np.abs(a - want).max() <= 1e-13 * scale, f"mapping case {i}"
        assert np.abs(sk.matrix_from_study(want) - T).max() <= 1e-13 * scale, f"inverse case {i}"


def test_all_mapping_vectors_at_once(reference: dict[str, Any]) -> None:
    T = np.array([c["pose"] for c in reference["mapping"]])
    want = np.array([c["study"] for c in reference["mapping"]])
    np.testing.assert_allclose(sk.study_from_matrix(T), want, atol=1e-13 * (1 + np.abs(want).max()))


SPLINES = [0, 1, 2, 3, 4]


@pytest.mark.parametrize("k", SPLINES)
def test_spline_vectors(reference: dict[str, Any], k: int) -> None:
    case = reference["splines"][k]
    name = case["name"]
    poses, params = np.array(case["poses"]), np.array(case["params"])
    # The vectors reproduce the paper's construction whatever its quality (the seven-pose
    # splines loop, which the default quality check rejects: see below), as in Rust.
    auto = sk.MotionSpline(poses, params, continuity=case["continuity"], max_speed_ratio=None, method="qb")
    assert auto.image == case["image"], f"{name}: automatic image"
    m = sk.MotionSpline(poses, params, continuity=case["continuity"], image=case["image"], max_speed_ratio=None, method="qb")
    assert m.continuity == case["continuity"].upper()
    scale = 1.0 + np.abs(poses[:, :3, 3]).max()
    ts = np.array(case["t"])
    worst_m = np.abs(m.matrices(ts) - np.array(case["matrices"])).max() / scale
    assert worst_m <= 1e-10, f"{name}: matrices differ by {worst_m:e}"
    want_w = np.array(case["twists"])
    tscale = 1.0 + np.abs(want_w).max(axis=1, keepdims=True)
    worst_w = (np.abs(m.twists(ts) - want_w) / tscale).max()
    assert worst_w <= 1e-9, f"{name}: twists differ by {worst_w:e}"
    # The same motion from the automatic choice.
    np.testing.assert_allclose(auto.matrices(ts), m.matrices(ts), atol=1e-12 * scale)
    segs = case["segment_control_points"]
    assert len(segs) == len(m.segments), f"{name}: segment count"
    for i, (seg, want) in enumerate(zip(m.segments, segs)):
        for j in range(5):
            d = projective_distance(seg.control_points[j], np.array(want[j]))
            assert d <= 1e-10, f"{name}: control point A_({i},{j}) differs by {d:e}"


@pytest.mark.parametrize("k", SPLINES)
def test_default_quality_check_on_the_vectors(reference: dict[str, Any], k: int) -> None:
    """The seven-pose splines loop (their relative screws change handedness): the default
    max_speed_ratio rejects them, naming the segment; the others are accepted."""
    case = reference["splines"][k]
    poses, params = np.array(case["poses"]), np.array(case["params"])
    if case["name"].startswith("seven poses"):
        with pytest.raises(sk.DegenerateError, match="swings away between the poses") as info:
            sk.MotionSpline(poses, params, continuity=case["continuity"], method="qb")
        assert info.value.kind == "MotionSwings" and info.value.index is not None
        assert "change handedness" in str(info.value)
        m = sk.MotionSpline(poses, params, continuity=case["continuity"], max_speed_ratio=None, method="qb")
        assert m.quality()["speed_ratio"] > 25.0
    else:
        m = sk.MotionSpline(poses, params, continuity=case["continuity"], method="qb")
        assert m.quality()["speed_ratio"] <= 25.0
