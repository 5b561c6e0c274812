#!/usr/bin/env bash
# deltactl against services that go away or are interrupted: the planner SIGKILLed mid-plan ends
# `deltactl plan` with exit 3 naming the planner; SIGINT and SIGTERM cancel the plan at the planner
# and exit 130; the executor SIGKILLed mid-execution ends `deltactl execute` with exit 3 naming the
# executor; the kinematics service SIGKILLed while it holds a `deltactl ik --remote` request
# (its test-only flag --inject-delay-ms) ends the call with exit 3 naming the kinematics service. The waits are bounded generously (the measured figures are printed: about 1 s).
set -uo pipefail
repo="$1"
build="$2"
domain=$(( 1 + ($$ % 200) ))
run="$(mktemp -d /tmp/delta-presence-XXXXXX)"
rl="$repo/deploy/run-local.sh"
ctl="$build/services/deltactl/deltactl"
kin_pid=""
cleanup() {
  [ -n "$kin_pid" ] && kill -KILL "$kin_pid" 2> /dev/null
  "$rl" stop --run-dir "$run" > /dev/null 2>&1 || true
  rm -rf "$run"
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*" >&2
  for f in "$run"/logs/*.log; do echo "---- $f" >&2; tail -n 20 "$f" >&2; done
  exit 1
}
ms() { echo $(( $(date +%s%N) / 1000000 )); }
long_plan() {  # sets pid
  "$ctl" plan --config "$repo/deploy/config/paper.yaml" --population 40 --iterations 100000 \
    --domain "$domain" --timeout 600 --quiet > "$run/plan.out" 2> "$run/plan.err" &
  pid=$!
}
count() { grep -c -- "$2" "$run/logs/$1.log" 2> /dev/null || true; }
wait_log() {  # wait (bounded) until the service log has more than $3 lines with the pattern $2
  for _ in $(seq 1 300); do [ "$(count "$1" "$2")" -gt "$3" ] && return 0; sleep 0.1; done
  fail "no new '$2' in $1.log"
}
# Waits for pid $1 (at most $2 s); sets rc (its exit code) and took (milliseconds since $3).
wait_exit() {
  local p=$1 limit=$2 since=$3
  for _ in $(seq 1 $((limit * 20))); do
    kill -0 "$p" 2> /dev/null || break
    sleep 0.05
  done
  kill -0 "$p" 2> /dev/null && { kill -9 "$p"; fail "deltactl still waiting after ${limit} s"; }
  took=$(( $(ms) - since ))
  wait "$p"
  rc=$?
}

"$rl" start --domain "$domain" --build-dir "$build" --run-dir "$run" \
  --services kinematics,planner,simrobot,executor > /dev/null || fail "start"

# 1. SIGINT and SIGTERM cancel the plan at the planner and exit 130.
for sig in INT TERM; do
  n_before=$(count planner "cancel ")
  n_plans=$(count planner "planning: ")
  long_plan
  wait_log planner "planning: " "$n_plans"
  sleep 0.5
  t=$(ms)
  kill -s "$sig" "$pid"
  wait_exit "$pid" 10 "$t"
  echo "SIG$sig: deltactl plan exited $rc after $took ms"
  [ "$rc" -eq 130 ] || fail "SIG$sig: exit $rc, expected 130: $(cat "$run/plan.err")"
  for _ in $(seq 1 50); do
    [ "$(grep -c "cancel " "$run/logs/planner.log")" -gt "$n_before" ] && break
    sleep 0.1
  done
  [ "$(grep -c "cancel " "$run/logs/planner.log")" -gt "$n_before" ] || fail "SIG$sig: the planner saw no cancel"
  # the planner is free again: the cancelled plan stopped
  "$ctl" plan --config "$repo/deploy/config/paper.yaml" --population 10 --iterations 3 \
    --domain "$domain" --timeout 120 --quiet > /dev/null 2>&1 || fail "SIG$sig: next plan failed"
done

# 2. The planner SIGKILLed 2 s into a plan: exit 3 naming the planner.
n_plans=$(count planner "planning: ")
long_plan
wait_log planner "planning: " "$n_plans"
sleep 2
t=$(ms)
kill -9 "$(cat "$run/pids/planner.pid")"
wait_exit "$pid" 15 "$t"
echo "planner killed: deltactl plan exited $rc after $took ms"
[ "$rc" -eq 3 ] || fail "planner killed: exit $rc, expected 3"
grep -q "planner service went away" "$run/plan.err" || fail "planner killed: message: $(cat "$run/plan.err")"

# 3. The executor SIGKILLed mid-execution: exit 3 naming the executor.
"$ctl" plan --config "$repo/deploy/config/paper.yaml" --population 10 --iterations 3 --domain "$domain" \
  --local --out "$run/p" > /dev/null 2>&1 || fail "local plan"
"$ctl" execute --plan "$run/p" --time-scale 20 --domain "$domain" > "$run/exec.out" 2> "$run/exec.err" &
pid=$!
sleep 2
sleep 1
t=$(ms)
kill -9 "$(cat "$run/pids/executor.pid")"
wait_exit "$pid" 15 "$t"
echo "executor killed: deltactl execute exited $rc after $took ms"
[ "$rc" -eq 3 ] || fail "executor killed: exit $rc, expected 3: $(cat "$run/exec.err")"
grep -q "executor service went away" "$run/exec.err" || fail "executor killed: message: $(cat "$run/exec.err")"
# 4. The kinematics service SIGKILLed while it holds the request of `deltactl ik --remote`: exit 3
# naming it. A kinematics service of its own, which holds every request 60 s before computing it,
# replaces the one run-local.sh started (so that the request is pending when the process dies).
kill -TERM "$(cat "$run/pids/kinematics.pid")"
for _ in $(seq 1 100); do kill -0 "$(cat "$run/pids/kinematics.pid")" 2> /dev/null || break; sleep 0.1; done
"$build/services/kinematics/delta-kinematics" --domain "$domain" --inject-delay-ms 60000 \
  > "$run/logs/kinematics-held.log" 2>&1 &
kin_pid=$!
"$ctl" ik --remote --point 0 0 -0.9 --domain "$domain" --timeout 120 > "$run/ik.out" 2> "$run/ik.err" &
pid=$!
wait_log kinematics-held "held 60000 ms" 0
t=$(ms)
kill -9 "$kin_pid"
wait_exit "$pid" 15 "$t"
echo "kinematics killed: deltactl ik --remote exited $rc after $took ms"
[ "$rc" -eq 3 ] || fail "kinematics killed: exit $rc, expected 3: $(cat "$run/ik.err")"
grep -q "kinematics service went away" "$run/ik.err" || fail "kinematics killed: message: $(cat "$run/ik.err")"
echo "cli presence: ok"
