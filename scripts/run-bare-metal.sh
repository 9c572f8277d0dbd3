#!/usr/bin/env bash
# Run the bare-metal example (examples/bare-metal: no_std, no_main, no allocator, f32) on an
# emulated Cortex-M4F: QEMU's mps2-an386 board, results printed by semihosting. The program
# builds the UR5e motion, evaluates it and a motion stored as flat segments, prints the largest
# error at the poses and exits non-zero unless both are below 1e-5.
#
# Installs qemu-system-arm with apt-get when it is missing (as root), and the thumbv7em target
# with rustup.
set -euo pipefail
cd "$(dirname "$0")/.."

if ! command -v qemu-system-arm >/dev/null 2>&1; then
    echo "installing qemu-system-arm"
    if [ "$(id -u)" = 0 ]; then SUDO=""; else SUDO="sudo"; fi
    $SUDO apt-get update -q >/dev/null
    $SUDO apt-get install -y -q qemu-system-arm >/dev/null
fi
rustup target add thumbv7em-none-eabihf >/dev/null 2>&1 || true

bin=target/bare-metal/thumbv7em-none-eabihf/release/study-bare-metal
(cd examples/bare-metal &&
    CARGO_TARGET_DIR=../../target/bare-metal cargo build --release --target thumbv7em-none-eabihf --features qemu --quiet)
# The program ends the emulation itself; the timeout only guards against a hang.
timeout 120 qemu-system-arm -machine mps2-an386 -nographic -monitor none -serial none \
    -semihosting-config enable=on,target=native -kernel "$bin"
