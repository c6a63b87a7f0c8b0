#!/usr/bin/env bash
# The AddressSanitizer + UndefinedBehaviorSanitizer check: builds build-sanitize/ with
# -DSET_SANITIZE=ON (no benchmarks, no e2e tests) and runs the unit and integration labels there.
# A sanitizer report fails the test that made it: ASan and UBSan stop the process, LeakSanitizer
# fails it at exit. Leaks inside system libraries this project does not build are listed in
# tests/sanitize/lsan.supp. Run after scripts/setup.sh (or scripts/test.sh); .ci/run runs it after test.sh.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${SANITIZE_BUILD_DIR:-$ROOT/build-sanitize}"
JOBS="$(nproc 2>/dev/null || echo 2)"

export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:strict_string_checks=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$ROOT/tests/sanitize/lsan.supp:print_suppressions=0"

cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DSET_SANITIZE=ON >/dev/null
cmake --build "$BUILD" -j"$JOBS"
cd "$BUILD"
# SetGolden.* pin the exact output bits of the release build; instrumented code lays out memory
# differently and Eigen's alignment-dependent loops round differently, so those run in build/ only.
ctest --output-on-failure -j"$JOBS" -L 'unit|integration' -E '^SetGolden[.]'
