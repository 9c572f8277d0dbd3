"""Smoke test of benches/compare_python.py: every measuring function on tiny sizes, so the
comparison script cannot rot. Peers that are not installed are skipped. Numbers mean nothing.
"""

from __future__ import annotations

import argparse
import importlib.util
import sys
from pathlib import Path
from types import ModuleType

import numpy as np
import pytest

SCRIPT = Path(__file__).resolve().parents[2] / "benches" / "compare_python.py"


def _load() -> ModuleType:
    spec = importlib.util.spec_from_file_location("compare_python", SCRIPT)
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    sys.modules["compare_python"] = mod  # dataclasses look the module up
    spec.loader.exec_module(mod)
    return mod


cp = _load()
PEERS = {p.key: p for p in cp.peers()}


def _peer(key: str) -> object:
    p = PEERS[key]
    if not p.available():
        pytest.skip(f"{p.module} is not installed")
    return p


def test_the_walk_is_the_rust_benchmarks_walk() -> None:
    """The same data as benches/lib.rs::pose_walk (values printed by the Rust code)."""
    w = cp.pose_walk(1001)
    want = [-0.7687002020640605, 0.750970663358942, -0.35170111766764045]
    assert np.allclose(w[1000, :3, 3], want, atol=1e-12, rtol=0)
    assert w[1, 0, 3] == pytest.approx(0.03671077120508373, abs=1e-15)
    r = w[:, :3, :3]
    assert np.abs(r @ r.transpose(0, 2, 1) - np.eye(3)).max() < 1e-12


@pytest.mark.parametrize("key", [k for k, p in PEERS.items() if p.motion])
def test_each_peer_interpolates_the_poses(key: str) -> None:
    p = _peer(key)
    c = cp.check(p, n=11, samples=21)  # half-integers: between the poses
    assert c["knot_error"] < 1e-9
    if key == "scipy":
        assert c["frame_deviation"] > 1e-6  # not invariant under a change of the moving frame
    else:
        assert c["frame_deviation"] < 1e-9


def test_measuring_functions_and_report(tmp_path: Path) -> None:
    use = [p for p in PEERS.values() if p.available()]
    assert use[0].key == "ours"
    poses = cp.pose_walk(11)
    t = np.arange(11.0)
    ts = cp.parameters(0.0, 10.0, 40)
    seen: list[int] = []
    ev = cp.measure_evaluation(use, poses, t, ts, rounds=2, between=seen.append, min_time=0.0)
    assert seen == [0, 1]
    assert "ours_unchecked" not in ev
    for p in (p for p in use if p.evaluated):
        assert ev[p.key]["s_per_pose"] > 0
        assert ev[p.key]["params"] == min(40, p.max_params or 40)
    sizes = [11, 21]
    co = cp.measure_construction(use, sizes, rounds=1)
    assert all(co[(p.key, n)] > 0 for p in use if p.construct for n in sizes)
    assert ("ours_out", 11) not in co
    checks = {p.key: cp.check(p, n=11, samples=5) for p in use if p.motion}
    rust_text = (
        "| path | ns/pose | M poses/s | / floor | ScLERP / this |\n| --- | ---: |\n"
        "| study-core matrices_into f64, sorted | 30.9 | 32.3 | 1.19 | 3.25 |\n"
        "| floor: Horner R^8 + eq. (7), f64 | 26.0 | 38.4 | 1.00 | 3.86 |\n"
    )
    rust = [cp.parse_rust_summary(rust_text)]
    assert rust[0]["study-core matrices_into f64, sorted"] == 30.9
    args = argparse.Namespace(poses=11, params=40, rounds=2)
    missing = [p for p in PEERS.values() if not p.available()]
    md = cp.report(use, missing, ev, co, sizes, checks, rust, args, 1.0)
    assert "### Evaluation" in md and "Rust batch" in md and "Targets (issue 11" in md
    doc = tmp_path / "BENCHMARKS.md"
    doc.write_text("# B\n\n## Python comparison\n\nplaceholder\n\n## Later\n\nkept\n")
    cp.write_section(md, doc)
    text = doc.read_text()
    assert "placeholder" not in text and "### Evaluation" in text
    assert text.endswith("## Later\n\nkept\n")
    cp.write_section(md, doc)  # idempotent
    assert doc.read_text() == text
