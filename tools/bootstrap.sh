#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
#
# Sets up a fresh Debian 12 machine for irt and runs one job:
#   bash tools/bootstrap.sh render   install what is missing, build, open irt-studio on the
#                                    museum (without a display: render its walkthrough)
#   bash tools/bootstrap.sh test     install what is missing, build, run the whole test suite
# The README's two set-up commands are exactly these; .ci/run calls the second.
set -euo pipefail

job=${1:-render}
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"

bash tools/install-deps.sh

jobs=$(nproc)
cmake --preset release >/dev/null
cmake --build --preset release -j "$jobs"

# One gtest shard of the unit suite under sanitizer preset $1, shard $2 of $jobs; output in
# build/$1/unit-shard-$2.log and .json.
run_shard() {
    rm -f "build/$1/unit-shard-$2.json" # lsan_tracer_crashed must not read an older run's
    IRT_PROPERTY_TRIALS=100000 GTEST_TOTAL_SHARDS=$jobs GTEST_SHARD_INDEX=$2 \
        ASAN_OPTIONS=halt_on_error=1 LSAN_OPTIONS="suppressions=$root/tests/lsan.supp" \
        UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
        TSAN_OPTIONS="suppressions=$root/tests/tsan.supp history_size=7 halt_on_error=1 suppress_equal_addresses=0" \
        "build/$1/tests/irt_unit_tests" --gtest_brief=1 \
        --gtest_output="json:build/$1/unit-shard-$2.json" \
        >"build/$1/unit-shard-$2.log" 2>&1
}

# Whether shard $2 of preset $1 failed only because LeakSanitizer's stop-the-world tracer
# crashed at exit ("Tracer caught signal 11", a known intermittent fault of the sanitizer
# runtime, google/sanitizers#1353), after gtest had written that every test passed. A leak
# report, a test failure or any other error does not match, and fails the run as before.
lsan_tracer_crashed() {
    local log="build/$1/unit-shard-$2.log" json="build/$1/unit-shard-$2.json"
    grep -q '^Tracer caught signal' "$log" &&
        grep -q 'LeakSanitizer has encountered a fatal error' "$log" &&
        ! grep -q 'ERROR: LeakSanitizer: detected memory leaks' "$log" &&
        ! grep -q 'ERROR: AddressSanitizer\|runtime error:' "$log" &&
        python3 -c 'import json, sys
d = json.load(open(sys.argv[1]))
sys.exit(0 if d["tests"] > 0 and d["failures"] == 0 and d.get("errors", 0) == 0 else 1)' "$json"
}

case "$job" in
render)
    if [[ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]]; then
        echo "irt: opening irt-studio on the museum"
        exec ./build/release/app/irt-studio scenes/museum.json
    fi
    echo "irt: no display (DISPLAY and WAYLAND_DISPLAY are unset), so no studio: rendering" \
        "the museum walkthrough headless with irt instead"
    mkdir -p out/walk
    ./build/release/app/irt walk scenes/museum.json --path walk --out-dir out/walk \
        --stats out/walk-stats.json
    echo "irt: the walkthrough's frames are in out/walk/ (statistics in out/walk-stats.json)"
    ;;
test)
    ctest --preset release -j "$jobs"
    # The unit suite again under AddressSanitizer + UBSan and under ThreadSanitizer
    # (docs/architecture.md, "Threads"). Starting ~400 sanitized processes would cost more
    # than the tests, so the suite runs as one gtest shard per core: the tests are
    # single-threaded but for a few, so the shards share the cores without waiting. Each
    # shard writes its per-test times to build/<preset>/unit-shard-<i>.json. The property
    # tests' 10^6 trials per operation ran above; sanitized, 10^5 keep the run short.
    # suppress_equal_addresses=0: TSan otherwise keeps every address of a suppressed race
    # (Embree's, Mesa's) in a list it scans linearly for each new one, which made the TSan
    # suite take an hour, and drops without a word a later race on an address in that list;
    # 0 is the stricter setting too.
    if [[ "${IRT_SKIP_SANITIZERS:-0}" != 1 ]]; then
        for preset in asan tsan; do
            cmake --preset "$preset" >/dev/null
            cmake --build --preset "$preset" -j "$jobs" --target irt_unit_tests
            echo "irt: unit tests under $preset, $jobs shards"
            pids=()
            # An interrupted run takes its shards with it.
            trap 'kill "${pids[@]}" 2>/dev/null || true' EXIT INT TERM
            for ((shard = 0; shard < jobs; ++shard)); do
                run_shard "$preset" "$shard" &
                pids+=($!)
            done
            failed=0
            for ((shard = 0; shard < jobs; ++shard)); do
                rc=0
                wait "${pids[shard]}" || rc=$?
                echo "irt: $preset shard $shard of $jobs (exit status $rc):"
                cat "build/$preset/unit-shard-$shard.log"
                if [[ $rc != 0 ]] && lsan_tracer_crashed "$preset" "$shard"; then
                    echo "irt: every test of $preset shard $shard passed, then LeakSanitizer's" \
                        "own tracer crashed at exit (no leak report): running the shard again"
                    rc=0
                    run_shard "$preset" "$shard" || rc=$?
                    echo "irt: $preset shard $shard of $jobs, second run (exit status $rc):"
                    cat "build/$preset/unit-shard-$shard.log"
                fi
                [[ $rc == 0 ]] || failed=1
            done
            trap - EXIT INT TERM
            [[ $failed == 0 ]] || exit 1
            # The studio's tests too, under AddressSanitizer + UBSan: the viewport's render
            # thread, the docks and the files (about a minute). Not under ThreadSanitizer:
            # Qt's libraries are not instrumented, so TSan cannot see their locks and queued
            # signals order what crosses threads, and would report those hand-overs.
            if [[ $preset == asan ]]; then
                cmake --build --preset asan -j "$jobs" --target irt_ui_tests
                echo "irt: studio tests under asan"
                ctest --preset asan -L ui -j "$jobs"
            fi
        done
    fi
    ;;
*)
    echo "usage: bash tools/bootstrap.sh render|test" >&2
    exit 2
    ;;
esac
