#!/usr/bin/env bash
# Every test of the project, Rust and Python, as CI runs it (.ci/run calls this script).
# Works on a fresh machine with rustup and python3: it installs what it needs itself.
set -euo pipefail
cd "$(dirname "$0")/.."
# Each step prints how long the one before it took (and the end, the total), so that a slow
# step shows in CI's log.
START=$SECONDS
LAST=$SECONDS
step() {
    printf '\n(%d s)\n==> %s\n' "$((SECONDS - LAST))" "$*"
    LAST=$SECONDS
}

step "toolchain components and the bare-metal target"
rustup component add rustfmt clippy >/dev/null 2>&1 || true
rustup target add thumbv7em-none-eabihf >/dev/null

step "cargo fmt --check"
cargo fmt --all --check
(cd examples/bare-metal && cargo fmt --check)

step "cargo clippy (all targets, warnings are errors)"
cargo clippy --workspace --all-targets --features study-core/serde -- -D warnings

step "cargo doc (warnings are errors)"
RUSTDOCFLAGS="-D warnings" cargo doc --no-deps -p study-core --features serde --quiet
# (The private items too: the links in the documentation of the internals are checked.)
RUSTDOCFLAGS="-D warnings" cargo doc --no-deps -p study-core --features serde --quiet \
    --document-private-items --target-dir target/doc-private

step "cargo test: unit tests, proptest laws, test vectors, doc-tests, benchmarks once"
cargo test --workspace --exclude study-py --features study-core/serde
cargo test -p study-benches --benches

step "no_std: the core for thumbv7em-none-eabihf (no std; with and without alloc)"
cargo build -p study-core --no-default-features --features libm --target thumbv7em-none-eabihf --quiet
cargo build -p study-core --no-default-features --features libm,alloc --target thumbv7em-none-eabihf --quiet
cargo build -p study-core --no-default-features --features libm,serde --target thumbv7em-none-eabihf --quiet

step "bare metal: a no_main binary with no global allocator links"
(cd examples/bare-metal && CARGO_TARGET_DIR=../../target/bare-metal cargo build --release --target thumbv7em-none-eabihf --quiet)
(cd examples/bare-metal && CARGO_TARGET_DIR=../../target/bare-metal cargo clippy --release --target thumbv7em-none-eabihf --quiet -- -D warnings)
(cd examples/bare-metal && CARGO_TARGET_DIR=../../target/bare-metal cargo clippy --release --target thumbv7em-none-eabihf --features qemu --quiet -- -D warnings)

step "bare metal: the same program run on an emulated Cortex-M4F (QEMU mps2-an386)"
bash scripts/run-bare-metal.sh

if [ -f scripts/test-python.sh ]; then
    step "Python: build the wheel, pytest, stubtest"
    bash scripts/test-python.sh
fi

# The optimised run of the integration tests is the package check's: the crate's archive,
# unpacked, runs them with --release (optimised code is what users run; an LLVM miscompile of
# the batch path in rustc 1.95 showed in release builds only, branch repro/slp-miscompile, and
# the bit-for-bit batch and pipeline tests catch that class of error; the heaviest tests run
# in optimised builds only). One release build serves both purposes.
step "packages: the crate, the sdist and the wheel build and pass from their own archives; the integration tests optimised"
bash scripts/check-packages.sh
printf '\n(%d s)\nall tests passed in %d s\n' "$((SECONDS - LAST))" "$((SECONDS - START))"
