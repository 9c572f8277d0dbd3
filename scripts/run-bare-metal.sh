#!/usr/bin/env bash
# Run the bare-metal example (examples/bare-metal: no_std, no_main, no allocator, f32) on an
# emulated Cortex-M4F: QEMU's mps2-an386 board, results printed by semihosting. The program
# builds the UR5e motion with both constructions, evaluates them and a motion stored as flat
# segments, prints the largest error at the poses and exits non-zero unless all are below 1e-5.
#
# Installs qemu-system-arm with apt-get when it is missing (system-wide: as root, or with sudo),
# and the thumbv7em target with rustup. Where neither qemu nor apt-get is available, or apt-get
# cannot install it, the emulator run is skipped with a message saying so (the program is still
# built); STUDY_REQUIRE_QEMU=1 makes that an error (CI sets it).
set -euo pipefail
cd "$(dirname "$0")/.."

rustup target add thumbv7em-none-eabihf >/dev/null 2>&1 || true
bin=target/bare-metal/thumbv7em-none-eabihf/release/study-bare-metal
(cd examples/bare-metal &&
    CARGO_TARGET_DIR=../../target/bare-metal cargo build --release --target thumbv7em-none-eabihf --features qemu --quiet)

skip() {
    if [ "${STUDY_REQUIRE_QEMU:-0}" = 1 ]; then
        echo "error: $1 (STUDY_REQUIRE_QEMU=1)" >&2
        exit 1
    fi
    echo "skipped the emulator run: $1; the bare-metal program was built, not run"
    exit 0
}
if ! command -v qemu-system-arm >/dev/null 2>&1; then
    command -v apt-get >/dev/null 2>&1 || skip "qemu-system-arm is missing and there is no apt-get to install it"
    if [ "$(id -u)" = 0 ]; then SUDO=""; elif command -v sudo >/dev/null 2>&1; then SUDO="sudo"; else
        skip "qemu-system-arm is missing and installing it needs root"
    fi
    echo "installing qemu-system-arm system-wide with apt-get"
    { $SUDO apt-get update -q >/dev/null && $SUDO apt-get install -y -q qemu-system-arm >/dev/null; } ||
        skip "apt-get could not install qemu-system-arm"
fi
# The program ends the emulation itself; the timeout only guards against a hang.
timeout 120 qemu-system-arm -machine mps2-an386 -nographic -monitor none -serial none \
    -semihosting-config enable=on,target=native -kernel "$bin"
