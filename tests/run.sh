#!/usr/bin/env bash
# Sets up a machine, builds everything and runs every test through ctest.
#
#   tests/run.sh          (build folder: $DELTA_BUILD_DIR, default <repo>/build)
#
# Unit tests (GoogleTest), deltactl smoke tests and, when built with DDS, the integration tests
# that start the real services on loopback; then, when clang is installed, a 30 s smoke of the
# libFuzzer harnesses (tests/fuzz/run.sh: 4 harnesses x 7 s, in their own build folder). Benchmarks are built but not run (they are not
# tests): see README.md, "Figures".
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${DELTA_BUILD_DIR:-$repo/build}"
export DELTA_BUILD_DIR="$build_dir"

bash "$repo/deploy/build.sh"
cd "$repo"
ctest --test-dir "$build_dir" --output-on-failure --timeout 600
if command -v clang++ > /dev/null; then
  rc=0
  bash "$repo/tests/fuzz/run.sh" --seconds 7 || rc=$?
  [ "$rc" -eq 0 ] || [ "$rc" -eq 77 ] || exit "$rc"
fi
