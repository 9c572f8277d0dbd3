#!/usr/bin/env bash
# Run every cargo-fuzz target of fuzz/ for a bounded time: scripts/fuzz.sh [SECONDS] (default
# 60 s per target; FUZZ_TARGETS="spline" to pick targets). Works on a fresh machine with
# rustup: installs the nightly toolchain and cargo-fuzz if they are missing.
#
# Each target starts from its corpus (fuzz/corpus/<target>, kept between runs, not in git) and
# the inputs that once found bugs (fuzz/regressions/<target>). A crash or a lie (see
# crates/study-core/tests/fuzz_common/mod.rs) leaves its input in fuzz/artifacts/<target>/;
# the script goes on with the other targets and exits non-zero at the end. It minimises
# nothing; to minimise a crash: cd fuzz && cargo +nightly fuzz tmin -a <target> <file>.
set -euo pipefail
cd "$(dirname "$0")/.."

duration="${1:-60}"
targets=(${FUZZ_TARGETS:-pose_validation study_mapping spline certificate retime})

if ! rustup run nightly rustc --version >/dev/null 2>&1; then
    rustup toolchain install nightly --profile minimal
fi
if ! cargo +nightly fuzz --version >/dev/null 2>&1; then
    cargo install cargo-fuzz --locked
fi

cd fuzz
# -a: debug assertions and overflow checks on, as in a debug build.
cargo +nightly fuzz build -a

status=0
summary=()
for t in "${targets[@]}"; do
    mkdir -p "corpus/$t" "regressions/$t"
    log="$(mktemp)"
    echo "==> $t for ${duration} s"
    if cargo +nightly fuzz run -a "$t" "corpus/$t" "regressions/$t" -- \
        -max_total_time="$duration" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
        2>&1 | tee "$log" | grep -E '^(Done|stat::number_of_executed_units)|panicked|lie found|ERROR|SUMMARY'; then :; fi
    runs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)"
    if grep -qE 'panicked|lie found|ERROR: libFuzzer|SUMMARY: libFuzzer' "$log"; then
        status=1
        summary+=("$t: FAILED after ${runs:-?} executions, input in fuzz/artifacts/$t/")
        sed -n '/panicked at/,/^stack backtrace/p' "$log" | head -40
    else
        summary+=("$t: ok, ${runs:-?} executions in ${duration} s")
    fi
    rm -f "$log"
done

echo
printf '%s\n' "${summary[@]}"
exit "$status"
