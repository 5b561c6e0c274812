#!/usr/bin/env bash
# Client churn: 500 short-lived `deltactl ik --remote` clients in bursts of 8 against one
# kinematics service; every one must get its answer, and a fresh client afterwards must still be
# answered within 1 s (--timeout 1: discovery and reply). Guards the Fast DDS 2.9.1 shared-memory
# port race (docs/dds.md, "Client churn"). CHURN_CLIENTS overrides the count (default 500).
set -euo pipefail
repo="$1"
build="$2"
clients="${CHURN_CLIENTS:-500}"
domain=$(( 1 + ($$ % 200) ))
run="$(mktemp -d /tmp/delta-churn-XXXXXX)"
rl="$repo/deploy/run-local.sh"
ctl="$build/services/deltactl/deltactl"
cleanup() {
  "$rl" stop --run-dir "$run" > /dev/null 2>&1 || true
  rm -rf "$run"
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*" >&2
  for f in "$run"/logs/*.log; do echo "---- $f" >&2; tail -n 20 "$f" >&2; done
  exit 1
}

"$rl" start --domain "$domain" --build-dir "$build" --run-dir "$run" --services kinematics > /dev/null
# The service is up and discoverable before the churn starts.
"$ctl" ik --remote --point 0 0 -0.8 --domain "$domain" --timeout 30 > /dev/null || fail "first ik failed"

start=$(date +%s)
failures=0
done_count=0
while [ "$done_count" -lt "$clients" ]; do
  pids=()
  for _ in 1 2 3 4 5 6 7 8; do
    [ "$done_count" -lt "$clients" ] || break
    "$ctl" ik --remote --point 0 0 -0.8 --domain "$domain" --timeout 30 > /dev/null 2>> "$run/errors" &
    pids+=("$!")
    done_count=$((done_count + 1))
  done
  for p in "${pids[@]}"; do wait "$p" || failures=$((failures + 1)); done
done
echo "churn: $clients clients in bursts of 8, $failures failed, $(( $(date +%s) - start )) s"
[ "$failures" -eq 0 ] || { sort "$run/errors" | uniq -c | head >&2; fail "$failures of $clients clients failed"; }

# A fresh client afterwards: answered within 1 s (participant, discovery and reply).
t0=$(date +%s%N)
out="$("$ctl" ik --remote --point 0 0 -0.8 --domain "$domain" --timeout 1 2>&1)" || fail "fresh client after the churn: $out"
echo "churn: a fresh client afterwards answered in $(( ($(date +%s%N) - t0) / 1000000 )) ms"
