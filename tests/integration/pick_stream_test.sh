#!/usr/bin/env bash
# deltactl pick-stream with the real processes, as a user runs it: start the planner, the executor
# and the simulated robot (run-local.sh, own DDS domain), run a short stream of its own belt, and
# check that every object the belt reported is accounted for (picked, missed, too late or failed),
# that picks were made and tracked, that the report was drawn, and that the belt process is gone.
# Latency and tracking figures are measured, not tested here (README, "Pick streams").
set -euo pipefail
repo="$1"
build="$2"
domain=$(( 1 + ($$ % 200) ))
run="$(mktemp -d /tmp/delta-pick-stream-XXXXXX)"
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
num() { sed -n "s/.*\"$1\":\([-0-9.e+]*\).*/\1/p" <<< "$2"; }

"$rl" start --domain "$domain" --build-dir "$build" --run-dir "$run" --services planner,simrobot,executor

out="$("$ctl" pick-stream --belt-speed 0.2 --rate 0.5 --duration 4 --seed 3 --domain "$domain" \
       --timeout 60 --report "$run/stream" --json)" || fail "pick-stream exited $?: $out"
objects=$(num objects "$out")
picked=$(num picked "$out")
sum=$(( $(num picked "$out") + $(num missed "$out") + $(num too_late "$out") + $(num failed "$out") ))
[ "$objects" -eq 2 ] || fail "expected the belt's 2 objects (0.5/s for 4 s): $out"
[ "$sum" -eq "$objects" ] || fail "objects not accounted for: $out"
[ "$picked" -ge 1 ] || fail "nothing picked: $out"
awk -v m="$(num tracking_max_m "$out")" 'BEGIN { exit !(m > 0 && m < 1) }' \
  || fail "no tracking error measured: $out"
for f in picks.csv stream.json report/report.md report/pick_timeline.png report/pick_tracking.png; do
  [ -s "$run/stream/$f" ] || fail "$f missing"
done
[ "$(wc -l < "$run/stream/picks.csv")" -eq 3 ] || fail "picks.csv: one row per object expected"
pgrep -f "delta-belt --domain $domain " > /dev/null && fail "the stream's belt is still running"

# A bad flag names itself, and nothing is started.
set +e
bad="$("$ctl" pick-stream --belt-speed 3 --domain "$domain" --json)"
rc=$?
set -e
[ "$rc" -eq 2 ] || fail "--belt-speed 3: exit $rc, expected 2: $bad"
grep -q -- '--belt-speed = 3' <<< "$bad" || fail "the error does not name the flag: $bad"
echo "pick stream: $out"
