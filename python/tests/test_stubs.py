"""The stubs describe the built module (mypy's stubtest), and the package type-checks."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from conftest import REPO

import study_kinematics

PACKAGE = Path(study_kinematics.__file__).parent


def run(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", *args], capture_output=True, text=True, timeout=300)


def test_stubtest() -> None:
    r = run("mypy.stubtest", "study_kinematics._core")
    assert r.returncode == 0, r.stdout + r.stderr


def test_stub_names_the_public_api() -> None:
    import study_kinematics._core as core

    stub = (PACKAGE / "_core.pyi").read_text(encoding="utf-8")
    for name in core.__all__:
        assert name in stub
    assert (PACKAGE / "py.typed").exists()


@pytest.mark.skipif(not (REPO / "pyproject.toml").exists(), reason="needs the checkout")
def test_package_passes_mypy_strict() -> None:
    """The package's sources (with the stub of _core) under mypy --strict (pyproject.toml)."""
    root = REPO
    r = subprocess.run(
        [sys.executable, "-m", "mypy", "--config-file", str(root / "pyproject.toml"), str(root / "python" / "study_kinematics")],
        capture_output=True,
        text=True,
        timeout=300,
        cwd=root,
    )
    assert r.returncode == 0, r.stdout + r.stderr


def test_docstrings_and_the_package_example() -> None:
    import doctest

    import study_kinematics as sk

    assert doctest.testmod(sk).failed == 0
    for name in sk.__all__:
        obj = getattr(sk, name)
        if callable(obj):
            assert obj.__doc__ and len(obj.__doc__) > 40, name
    for name in ("study_from_matrix", "matrix_from_study", "bilinear", "transform_points", "change_frames", "is_conjugate"):
        assert "eq" in getattr(sk, name).__doc__ or "Theorem" in getattr(sk, name).__doc__, name
