#!/usr/bin/env bash
# The Python side of the tests: build and install the wheel with its test extra into .venv,
# then run pytest (hypothesis properties, reference vectors, threads, stubtest, mypy, demo).
#
# Works from a fresh checkout with python3 >= 3.11 and a Rust toolchain: it creates .venv if
# needed and installs what it needs itself. Extra arguments go to pytest.
#
#   PYTHON=python3.12 scripts/test-python.sh      # another interpreter for the venv
#   CARGO_TARGET_DIR=target-py scripts/test-python.sh -k motion
set -euo pipefail
cd "$(dirname "$0")/.."

PYTHON="${PYTHON:-python3}"
VENV=.venv
step() { printf '\n==> %s\n' "$*"; }

if [ ! -x "$VENV/bin/python" ]; then
    step "create $VENV"
    "$PYTHON" -m venv "$VENV"
fi
PY="$VENV/bin/python"

step "install study-kinematics[test] (builds the extension with maturin, release)"
# Not editable: the tests import the installed wheel, as a user would. pip reinstalls it
# because the version is the same; cargo's incremental build keeps that fast.
"$PY" -m pip install --quiet --upgrade pip
"$PY" -m pip install --quiet --force-reinstall --no-deps .
"$PY" -m pip install --quiet "study-kinematics[test]"  # the test extra of what was just installed

step "cargo test -p study-py (the binding's Rust unit tests; they link the venv's libpython)"
PYO3_PYTHON="$PWD/$PY" cargo test -p study-py --release --quiet

step "pytest (with mypy stubtest)"
# Run from the tests' folder so that `import study_kinematics` is the installed package, not
# the source folder python/ (which has no compiled _core unless `maturin develop` put one
# there).
cd python/tests
HYPOTHESIS_PROFILE="${HYPOTHESIS_PROFILE:-ci}" "../../$PY" -m pytest -q -p no:cacheprovider "$@"
