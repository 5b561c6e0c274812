#!/usr/bin/env bash
# End to end with the real processes and the real CLI, as a user runs it: start the services
# (run-local.sh, own DDS domain), plan the paper's task (small budget) over DDS, verify the plan
# with the kinematics service, execute it on the simulated robot (time-scaled), check that an
# invalid request gets its error and the services keep serving, and stop everything.
set -euo pipefail
repo="$1"
build="$2"
domain=$(( 1 + ($$ % 200) ))
run="$(mktemp -d /tmp/delta-e2e-XXXXXX)"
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
has() { grep -q -- "$2" <<< "$1" || fail "expected '$2' in: $1"; }

"$rl" start --domain "$domain" --build-dir "$build" --run-dir "$run" --services kinematics,planner,simrobot,executor

# 1. plan over DDS (the default mode), files written like --local
plan="$("$ctl" plan --config "$repo/deploy/config/paper.yaml" --population 10 --iterations 5 \
        --domain "$domain" --timeout 120 --out "$run/plan" --json)" || fail "plan exited $?: $plan"
has "$plan" '"status":"ok"'
has "$plan" '"transport":"dds"'
has "$plan" '"verification":{"performed":true,"feasible":true'
[ -f "$run/plan/plan.yaml" ] && [ -f "$run/plan/trajectory.csv" ] || fail "plan files missing"

# 2. the kinematics service verifies the written plan
verify="$("$ctl" verify --trajectory "$run/plan" --remote --domain "$domain" --json)" || fail "verify exited $?: $verify"
has "$verify" '"status":"ok"'
has "$verify" '"feasible":true'

# 3. the executor runs it on the simulated robot (time-scaled 0.2: five times faster than real
# time), its trace written into the plan folder: the plan stays byte-identical, the older report
# (drawn without the execution) goes, in one swap of the folder
mkdir -p "$run/plan/report" && echo old > "$run/plan/report/report.md"
cp -a "$run/plan" "$run/plan.before"
exec_out="$("$ctl" execute --plan "$run/plan" --time-scale 0.2 --domain "$domain" --out "$run/plan" --json)" \
  || fail "execute exited $?: $exec_out"
has "$exec_out" '"status":"ok"'
for f in plan.yaml plan.json trajectory.csv baseline.csv convergence.csv; do
  cmp -s "$run/plan.before/$f" "$run/plan/$f" || fail "execute --out changed the plan's $f"
done
[ -s "$run/plan/execution.csv" ] || fail "execution.csv missing"
[ -e "$run/plan/report" ] && fail "the older report survived the execution"
ls -a "$run" "$run/plan" | grep -q '\.tmp-' && fail "a staging folder was left"

# 4. an invalid request gets its error (naming the flag), and the services keep serving
set +e
bad="$("$ctl" plan --config "$repo/deploy/config/paper.yaml" --population 10 --iterations 5 \
       --islands 11 --domain "$domain" --timeout 60 --json)"
rc=$?
set -e
[ "$rc" -eq 2 ] || fail "invalid plan exited $rc, expected 2: $bad"
has "$bad" '--islands: got 11'  # deltactl checks the flags through the request's range table first
again="$("$ctl" plan --config "$repo/deploy/config/paper.yaml" --population 10 --iterations 5 --seed 3 \
         --domain "$domain" --timeout 120 --json)" || fail "plan after the invalid one exited $?"
has "$again" '"status":"ok"'
ik="$("$ctl" ik --point 0 0 -1.2 --remote --domain "$domain" --json)" || fail "ik --remote exited $?"
has "$ik" '"status":"ok"'

"$rl" status --run-dir "$run" || fail "a service died"
"$rl" stop --run-dir "$run"
echo "end-to-end test passed"
