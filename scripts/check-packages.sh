#!/usr/bin/env bash
# The published packages are complete: what users get from `cargo add study-core` and
# `pip install study-kinematics` builds from its own archive, not only from this clone.
#
#   crate  cargo package and cargo publish --dry-run -p study-core (both build the archive;
#          nothing is uploaded); the archive holds every file its sources, tests and examples need
#          (scripts/package_contents.py) and nothing large; unpacked in a clean directory, its
#          tests pass and it builds for thumbv7em-none-eabihf without std.
#   sdist  maturin sdist; it holds the licenses, the README, the Rust and Python sources, the
#          stubs and py.typed; unpacked in a clean directory it builds the wheel
#          (maturin build --release: abi3, cp311-abi3) and installs with `pip install DIR` into
#          a fresh venv that has nothing but pip, where a smoke test runs (import, build a
#          motion, evaluate, the version, the commands of [project.scripts] if declared).
#   wheel  the wheel holds the package, the extension, the stubs, py.typed and the licenses,
#          installs and passes the same smoke test; twine check passes on sdist and wheel.
#
# A missing file fails with its name. Builds are incremental: CARGO_TARGET_DIR (default
# ./target) is shared with the other tests (the Python extension from the sdist builds in a
# folder of its own under it, see PY_TARGET); the tools (maturin, twine) live in a venv under
# it. The archives and the unpacked packages go to a clean directory ($CHECK_PACKAGES_DIR,
# default a fixed folder under $TMPDIR, emptied on every run). Needs the registries (crates.io
# index, PyPI) for the dry run and the venvs. Sizes are printed at the end.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
PYTHON="${PYTHON:-python3}"
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$ROOT/target}"
# One fixed folder per checkout, outside it (cargo refuses a package inside a foreign
# workspace), so that the unpacked packages keep their paths and their builds stay warm.
WORK="${CHECK_PACKAGES_DIR:-${TMPDIR:-/tmp}/study-check-packages-$(printf %s "$ROOT" | cksum | cut -d' ' -f1)}"
TOOLS="$CARGO_TARGET_DIR/package-check/tools"
# The extension built from the unpacked sdist gets a target directory of its own: the sdist's
# crates sit at the same paths relative to its workspace root as the checkout's, so cargo would
# give both the same artifacts and, judging freshness by modification times, could take one
# tree's build for the other's (the checkout's sources edited while this runs).
PY_TARGET="$CARGO_TARGET_DIR/package-check/cargo"
CONTENTS=("$PYTHON" "$ROOT/scripts/package_contents.py")
START=$SECONDS
LAST=$SECONDS
step() {
    printf '\n(%d s)\n==> %s\n' "$((SECONDS - LAST))" "$*"
    LAST=$SECONDS
}
fail() { printf 'check-packages: %s\n' "$*" >&2; exit 1; }

VERSION=$(cargo metadata --no-deps --format-version 1 --offline |
    "$PYTHON" -c 'import json, sys; print(next(p["version"] for p in json.load(sys.stdin)["packages"] if p["name"] == "study-core"))')
mkdir -p "$(dirname "$WORK")"
exec 9>"$WORK.lock"
flock 9 2>/dev/null || true  # one run at a time per checkout
rm -rf "$WORK"
mkdir -p "$WORK/dist"

step "README links are absolute (they render on PyPI and crates.io); CHANGELOG.md has $VERSION"
"${CONTENTS[@]}" readme
grep -q "^## \[$VERSION\]" CHANGELOG.md || fail "CHANGELOG.md has no entry '## [$VERSION]' for the version in Cargo.toml"

step "crate: cargo package and cargo publish --dry-run -p study-core (build the archive; no upload)"
# --allow-dirty: check the working tree as it is (a release is published from a clean one).
# The archive is built once: `cargo package` without its own verification build, which the
# dry run makes.
cargo package -p study-core --allow-dirty --no-verify --quiet
if ! out=$(cargo publish --dry-run -p study-core --allow-dirty --quiet 2>&1); then
    printf '%s\n' "$out" >&2
    fail "cargo publish --dry-run -p study-core failed"
fi
CRATE="$CARGO_TARGET_DIR/package/study-core-$VERSION.crate"
[ -f "$CRATE" ] || fail "no $CRATE after cargo package"
"${CONTENTS[@]}" crate "$CRATE"

step "crate: the unpacked archive's tests, optimised: the integration tests' optimised run (few proptest cases: the laws ran already)"
# --touch: fresh modification times, so that cargo rebuilds the unpacked sources (the
# archive's are fixed); the dependencies come from the shared target directory. --release:
# the numeric tests run 20x faster optimised, which more than pays for the optimised build.
tar -xzf "$CRATE" -C "$WORK" --touch
(cd "$WORK/study-core-$VERSION" && PROPTEST_CASES="${CHECK_PACKAGES_PROPTEST_CASES:-16}" \
    cargo test --release --locked --features serde --quiet)

step "crate: the unpacked archive builds for thumbv7em-none-eabihf (no_std, libm)"
rustup target add thumbv7em-none-eabihf >/dev/null 2>&1 || true
(cd "$WORK/study-core-$VERSION" &&
    cargo build --locked --no-default-features --features libm --target thumbv7em-none-eabihf --quiet)

step "python: maturin and twine (in $TOOLS)"
MATURIN_REQ=$("${CONTENTS[@]}" maturin)
if ! "$TOOLS/bin/python" -c "import sys; from importlib.metadata import version; \
from packaging.requirements import Requirement; import twine; \
sys.exit(not Requirement(sys.argv[1]).specifier.contains(version('maturin')))" "$MATURIN_REQ" 2>/dev/null; then
    "$PYTHON" -m venv "$TOOLS"
    "$TOOLS/bin/python" -m pip install --quiet --upgrade pip
    "$TOOLS/bin/python" -m pip install --quiet "$MATURIN_REQ" twine packaging
fi

step "sdist: maturin sdist"
"$TOOLS/bin/maturin" sdist --out "$WORK/dist"
SDIST="$WORK/dist/study_kinematics-$VERSION.tar.gz"
[ -f "$SDIST" ] || fail "no $SDIST after maturin sdist"
"${CONTENTS[@]}" sdist "$SDIST"
tar -xzf "$SDIST" -C "$WORK" --touch
SRC="$WORK/study_kinematics-$VERSION"

step "venv with nothing but pip"
"$PYTHON" -m venv "$WORK/venv"
VPY="$WORK/venv/bin/python"
"$VPY" -m pip uninstall --quiet --yes setuptools >/dev/null 2>&1 || true
"$VPY" -m pip list --format=freeze 2>/dev/null | grep -v '^pip==' && fail "the venv holds more than pip"

step "wheel: maturin build --release from the unpacked sdist"
(cd "$SRC" && CARGO_TARGET_DIR="$PY_TARGET" "$TOOLS/bin/maturin" build --release --interpreter "$VPY" --out "$WORK/dist" --quiet)
WHEELS=("$WORK"/dist/study_kinematics-"$VERSION"-*.whl)
[ -f "${WHEELS[0]}" ] || fail "no wheel in $WORK/dist after maturin build"
WHEEL=${WHEELS[0]}
"${CONTENTS[@]}" wheel "$WHEEL"

step "twine check (sdist and wheel; the long description renders)"
"$TOOLS/bin/twine" check --strict "$SDIST" "$WHEEL"

smoke() {
    (cd "$WORK" && "$VPY" - "$VERSION" <<'EOF'
import sys
from pathlib import Path

import numpy as np
import study_kinematics as sk

version = sys.argv[1]
assert sk.__version__ == version, (sk.__version__, version)
here = Path(sk.__file__).parent
assert Path(sys.prefix) in here.parents, f"imported {here}, not the venv's installed package"
for name in ("py.typed", "_core.pyi"):
    assert (here / name).is_file(), f"installed package is missing {name}"
poses = np.array([np.eye(4)] * 5)
for i in range(5):
    c, s = np.cos(0.4 * i), np.sin(0.4 * i)
    poses[i, :3, :3] = [[c, -s, 0], [s, c, 0], [0, 0, 1]]
    poses[i, :3, 3] = [i, 0.2 * i * i, 0.3 * i]
m = sk.MotionSpline(poses)
assert np.allclose(m.matrices(m.params), poses, atol=1e-9)
T = m.matrices(np.linspace(*m.parameter_range, 101))
assert T.shape == (101, 4, 4) and np.isfinite(T).all()
assert sk.MotionSpline.from_json(m.to_json()).to_json() == m.to_json()
print(f"smoke test: study_kinematics {sk.__version__} from {here}")
EOF
    )
    local name
    for name in $("${CONTENTS[@]}" scripts); do
        "$WORK/venv/bin/$name" --help >/dev/null || fail "$name --help failed"
        "$WORK/venv/bin/$name" --version | grep -qF "$VERSION" ||
            fail "$name --version does not report $VERSION"
        echo "smoke test: $name --help and --version ($VERSION)"
    done
}

step "sdist: pip install DIR (the unpacked sdist) into the venv, smoke test"
CARGO_TARGET_DIR="$PY_TARGET" "$VPY" -m pip install --quiet "$SRC"
smoke

step "wheel: pip install the wheel into the venv, smoke test"
"$VPY" -m pip install --quiet --force-reinstall --no-deps "$WHEEL"
smoke

step "sizes"
for f in "$CRATE" "$SDIST" "$WHEEL"; do
    printf '%-60s %6s KiB\n' "$(basename "$f")" "$(( ($(stat -c %s "$f") + 512) / 1024 ))"
done
echo "package checks passed in $((SECONDS - START)) s"
