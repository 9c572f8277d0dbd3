"""The demo (python -m study_kinematics demo) and the plot module."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from conftest import POSES

import study_kinematics as sk
from study_kinematics.__main__ import load_poses, main
from study_kinematics.plot import plot_motion

PNG = b"\x89PNG\r\n\x1a\n"


def test_shipped_poses_are_the_repository_poses() -> None:
    if not POSES.exists():
        pytest.skip("not a checkout")
    shipped = POSES.parent / "pick_and_place.json"
    assert load_poses(None) == load_poses(str(shipped)), "copy tests/data/pick_and_place.json to python/study_kinematics/data/"


def test_demo_checks_and_draws(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "demo.png"
    assert main(["demo", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "interpolation error at the knots" in text
    assert "Algorithm 1 (method=\"qb\"): refused, DegenerateError" in text  # it loops on these poses
    assert "cubic construction" in text and "certified at most" in text
    assert text.count("joint at t =") == len(sk.MotionSpline(np.asarray(load_poses(None)["poses"])).segments) - 1
    assert "[ok]" in text and "FAILED" not in text
    assert out.read_bytes().startswith(PNG)


def test_demo_as_a_module(tmp_path: Path) -> None:
    r = subprocess.run(
        [sys.executable, "-m", "study_kinematics", "demo", "--no-plot"],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=tmp_path,
    )
    assert r.returncode == 0, r.stderr
    assert "all checks passed" in r.stdout


def test_demo_reports_a_bad_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "bad.json"
    bad.write_text('{"poses": [[[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]]}')
    assert main(["demo", "--poses", str(bad), "--no-plot"]) == 1
    assert "too few poses" in capsys.readouterr().err


def test_plot_with_points_and_speed(tmp_path: Path) -> None:
    P = np.array([np.eye(4)] * 5)
    for i in range(5):
        c, s = np.cos(0.4 * i), np.sin(0.4 * i)
        P[i, :3, :3] = [[c, -s, 0], [s, c, 0], [0, 0, 1]]
        P[i, :3, 3] = [i, 0.2 * i * i, 0.3 * i]
    m = sk.MotionSpline(P)
    fig = plot_motion(m, points=[[0.5, 0.0, 0.0], [0.0, 0.5, 0.2]], speed=True, frames=10, samples=50)
    assert len(fig.axes) == 3  # 3D view, speed panel and its twin axis
    fig.savefig(tmp_path / "p.png")
    assert (tmp_path / "p.png").read_bytes().startswith(PNG)
    fig = plot_motion(m)
    assert len(fig.axes) == 1
