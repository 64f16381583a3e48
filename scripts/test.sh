#!/usr/bin/env bash
# Runs the whole test suite: the Release build, then the same tests built with
# AddressSanitizer + UndefinedBehaviorSanitizer (LeakSanitizer included).
# Usage: scripts/test.sh [--release-only] [extra ctest arguments, e.g. -L stability]
set -euo pipefail
cd "$(dirname "$0")/.."
sanitize=1
if [ "${1:-}" = "--release-only" ]; then sanitize=0; shift; fi
jobs=$(nproc)
scripts/build.sh release
(cd build && ctest --output-on-failure --parallel "$jobs" "$@")
if [ $sanitize -eq 1 ]; then
  scripts/build.sh sanitize
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  (cd build-asan && ctest --output-on-failure --parallel "$jobs" "$@")
fi
