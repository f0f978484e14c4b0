#!/usr/bin/env bash
# The README's test command: installs what is missing, builds, runs every test; then the same suite
# under AddressSanitizer + UndefinedBehaviorSanitizer (skip that part with BOTLAB_SKIP_SANITIZE=1).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh build
ctest --test-dir build --output-on-failure -j "$(nproc)"
if [ "${BOTLAB_SKIP_SANITIZE:-0}" != 1 ]; then
  BOTLAB_SANITIZE=1 bash scripts/build.sh build-sanitize
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build-sanitize --output-on-failure -j "$(nproc)" -LE no-sanitize
fi
# CI: a short libFuzzer run of every fuzz target (FUZZ_SECONDS each, default 10; crashes are kept under
# test/fuzz/crashes/ and replayed by the fuzz_replay_* tests above from then on).
if [ "${CI:-}" = true ]; then
  bash scripts/fuzz.sh
fi
