#!/usr/bin/env bash
# The main job on a fresh machine: the paper's task end to end over DDS on this machine.
#
#   deploy/demo.sh [--secure]   (output: <repo>/run/demo; build folder: $DELTA_BUILD_DIR, default build)
#
# --secure: the same with DDS-Security on every participant (docs/security.md): the keystore
# run/keystore is made once with deploy/security/make-keystore.sh (kept and reused afterwards;
# $DELTA_KEYSTORE elsewhere), each service joins with its own role, deltactl as the operator, and
# plans and execution are encrypted.
#
# 1. installs the Debian packages and builds (deploy/build.sh);
# 2. starts every service on its own DDS domain (deploy/run-local.sh: kinematics, planner, two
#    island workers, executor, simulated robot);
# 3. plans the paper's task (deploy/config/paper.yaml: IBOA, population 50, 50 iterations) with
#    deltactl over DDS, in two islands on the two workers; the planner has the kinematics
#    service verify the answer before it replies;
#    then plans the same task with the defaults (deploy/config/pick.yaml: shape-scale, iboa+);
# 4. executes the baseline and the optimized trajectory on the simulated robot (real time);
# 5. draws the paper's figures and a one-page report (deltactl report);
# 6. runs 30 s of picks from a moving belt (deltactl pick-stream: its own delta-belt, each object
#    planned warm-started by the planner and executed back to back as one chain; picks/min, the
#    objects picked and missed, planning latency and tracking error; run/demo-pick-stream);
# 7. prints baseline against optimized and stops the services (also on error or Ctrl-C).
#
# Safe to run again: the build is incremental and run/demo is overwritten.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
secure=0
for a in "$@"; do
  case "$a" in
    --secure) secure=1 ;;
    -h|--help) sed -n '2,26p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "demo: unknown option '$a' (see --help)" >&2; exit 2 ;;
  esac
done
build_dir="${DELTA_BUILD_DIR:-$repo/build}"
export DELTA_BUILD_DIR="$build_dir"
out="$repo/run/demo"
services_dir="$repo/run/demo-services"
domain="${DELTA_DOMAIN:-37}"
export DELTA_DOMAIN="$domain"

bash "$repo/deploy/build.sh" deltactl delta-planner delta-kinematics delta-worker delta-executor \
  delta-simrobot delta-belt
deltactl="$build_dir/services/deltactl/deltactl"
cd "$repo"

security_args=()
if [ "$secure" -eq 1 ]; then
  keystore="${DELTA_KEYSTORE:-$repo/run/keystore}"
  echo
  echo "== deploy/security/make-keystore.sh $keystore"
  bash "$repo/deploy/security/make-keystore.sh" "$keystore"
  security_args=(--security "$keystore")
  export DELTA_SECURITY="$keystore"  # deltactl's participants (role operator)
  unset DELTA_SECURITY_ROLE
fi

stop_services() {
  bash "$repo/deploy/run-local.sh" stop --run-dir "$services_dir" > /dev/null 2>&1 || true
}
trap stop_services EXIT
trap 'exit 130' INT TERM

# A previous run interrupted hard may have left its services: stop those first.
stop_services
rm -rf "$out" "$out-standard-cycle" "$out-default" "$out-pick-stream" "$out-pick-stream.log"
mkdir -p "$out"

echo
echo "== deploy/run-local.sh start --domain $domain --workers 2 ${security_args[*]}"
bash "$repo/deploy/run-local.sh" start --domain "$domain" --run-dir "$services_dir" \
  --build-dir "$build_dir" --workers 2 "${security_args[@]}"

echo
echo "== deltactl plan --config deploy/config/paper.yaml --islands 2 --max-workers 2 --out run/demo --force"
"$deltactl" plan --config deploy/config/paper.yaml --islands 2 --max-workers 2 \
  --domain "$domain" --out "$out" --force

echo
# The pick plans go beside run/demo, not in it: an output folder is replaced whole and holds
# only its own entries (README, "Output folders").
echo "== deltactl plan --task standard-cycle --out run/demo-standard-cycle   (25/305/25 mm pick request)"
"$deltactl" plan --task standard-cycle --domain "$domain" --quiet --out "$out-standard-cycle" --force | grep -E "cycle|path constraints|verification"
echo "== deltactl plan --config deploy/config/pick.yaml --out run/demo-default   (the defaults:"
echo "   shape-scale, iboa+, 50 x 22; the planning service's default algorithm)"
"$deltactl" plan --config deploy/config/pick.yaml --domain "$domain" --out "$out-default" --force

echo
echo "== deltactl execute --plan run/demo --which both --out run/demo --force   (simulated robot, real time)"
"$deltactl" execute --plan "$out" --which both --domain "$domain" --out "$out" --force

echo
echo "== deltactl report run/demo --out run/demo/report --force"
"$deltactl" report "$out" --out "$out/report" --force

echo
echo "== deltactl pick-stream --belt-speed 0.2 --rate 0.3 --duration 30 --report run/demo-pick-stream"
echo "   (30 s of picks from a moving belt: its own delta-belt, warm-started plans, one chain)"
"$deltactl" pick-stream --belt-speed 0.2 --rate 0.3 --duration 30 --domain "$domain" \
  --report "$out-pick-stream" --force 2> "$out-pick-stream.log" || {
  cat "$out-pick-stream.log" >&2
  exit 1
}

echo
echo "== deploy/run-local.sh stop"
stop_services
trap - EXIT

echo
# The comparison table of the report: baseline against optimized, with the execution's vibration.
awk '/^## Baseline against optimized/ {on = 1; next} on && /^\|/ {print; seen = 1; next} seen {exit}' \
  "$out/report/report.md"
echo
# Both plans of the paper's task: the paper's formulation and IBOA, and the defaults.
for d in "$out" "$out-default"; do
  python3 - "$d/plan.json" <<'PY'
import json, sys
p = json.load(open(sys.argv[1]))
print("demo: %-8s %-6s duration %.4f s, kappa2 %.1f deg/s^3, f %.5f, %d evaluations" % (
    p["algorithm"], p["objective"], p["duration_s"], p["jerk_rms_sum_deg_s3"],
    p["objective_value"], p["evaluations"]))
PY
done
echo "demo: plan, trajectories (CSV) and execution logs in run/demo"
echo "demo: report with the paper's figures: run/demo/report/report.md"
echo "demo: pick stream (timeline, tracking error): run/demo-pick-stream/report/report.md"
echo "demo: service logs in run/demo-services/logs"
if [ "$secure" -eq 1 ]; then
  echo "demo: DDS-Security on (keystore $keystore); rejected participants, if any:"
  grep -h "rejected participant" "$services_dir"/logs/*.log 2> /dev/null || echo "  none"
fi
