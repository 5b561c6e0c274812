#!/usr/bin/env bash
# Builds the libFuzzer harnesses (clang, ASan + UBSan) in their own folder and runs each one.
#
#   tests/fuzz/run.sh [--seconds N] [HARNESS...]
#
# Harnesses: fuzz_requests (the decoding of every request type), fuzz_config (task YAML),
# fuzz_plan_file (plan.yaml), fuzz_csv (trajectory CSV). Default: all, 30 s each. The build folder
# is $DELTA_FUZZ_BUILD_DIR (default <repo>/build-fuzz); the corpora grow in <build>/corpus/<name>
# (seeded by fuzz_seeds), findings land in <build>/findings/<name>. Exits 1 on a finding (the
# crashing input's path is printed), 77 when clang or libFuzzer is missing.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${DELTA_FUZZ_BUILD_DIR:-$repo/build-fuzz}"
seconds=30
names=()
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) seconds="$2"; shift 2 ;;
    *) names+=("$1"); shift ;;
  esac
done
[ ${#names[@]} -gt 0 ] || names=(fuzz_requests fuzz_config fuzz_plan_file fuzz_csv)

command -v clang++ > /dev/null || { echo "SKIPPED: clang++ is not installed (deploy/install-deps.sh)"; exit 77; }
if ! echo 'extern "C" int LLVMFuzzerTestOneInput(const char*, unsigned long) { return 0; }' |
     clang++ -x c++ -fsanitize=fuzzer - -o /dev/null 2> /dev/null; then
  echo "SKIPPED: clang++ cannot link -fsanitize=fuzzer (libFuzzer missing)"
  exit 77
fi

# shellcheck disable=SC2086  # DELTA_CMAKE_ARGS is a list of words (e.g. the ccache launcher)
cmake -S "$repo" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DDELTA_FUZZ=ON -DDELTA_WITH_BENCH=OFF -DDELTA_WITH_PAGMO=OFF ${DELTA_CMAKE_ARGS:-} > /dev/null
cmake --build "$build" -j2 --target "${names[@]}" fuzz_seeds
"$build/tests/fuzz/fuzz_seeds" "$build/seeds" "$repo" > /dev/null

declare -A seed_of=([fuzz_requests]=requests [fuzz_config]=config [fuzz_plan_file]=plan_file [fuzz_csv]=csv)
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
status=0
for n in "${names[@]}"; do
  corpus="$build/corpus/$n"
  findings="$build/findings/$n"
  mkdir -p "$corpus" "$findings"
  log="$build/findings/$n.log"
  echo "fuzz: $n for $seconds s (corpus $corpus)"
  # -timeout: one input may take at most 10 s (a dense verification is bounded by the admission
  # limits); -rss_limit_mb: the default 2 GB.
  if "$build/tests/fuzz/$n" -max_total_time="$seconds" -timeout=10 -max_len=65536 \
       -artifact_prefix="$findings/" -print_final_stats=1 "$corpus" "$build/seeds/${seed_of[$n]}" \
       > "$log" 2>&1; then
    grep -E "^stat::number_of_executed_units|^#[0-9]+.*DONE" "$log" | tr '\n' ' '
    echo
  else
    echo "FINDING in $n (log $log):"
    tail -n 40 "$log"
    ls "$findings"
    status=1
  fi
done
exit $status
