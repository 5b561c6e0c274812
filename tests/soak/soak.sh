#!/usr/bin/env bash
# Mixed-load soak of the services (not a test: not in CI; the figures go to docs/dds.md).
#
#   tests/soak/soak.sh [--minutes N] [--build DIR] [--domain D] [--out DIR]
#
# Copies the binaries of <build> (default <repo>/build) into the output folder (a rebuild during
# the run cannot swap them), starts kinematics, planner, executor, simrobot and two island workers
# with deploy/run-local.sh, and runs for N minutes (default 30) a mixed load of short-lived deltactl
# clients: IK calls, dense verifications, small plans (two islands on the workers), plans
# interrupted by SIGINT (a cancel at the planner), executions on the simulated robot. Every 30 s it
# samples each service's RSS (VmRSS) and open fds into <out>/samples.csv. At the end it stops the
# services and checks:
#   - RSS at the end within 10 % of RSS at 5 minutes (the first sample at or after 5 min), each
#     service;
#   - open fds at the end not above their count at 5 minutes, each service;
#   - no /dev/shm file that any of the services had mapped or open is left after the stop (files
#     that were there before the start, left by crashed processes of earlier runs, are listed but
#     not counted: `fastdds shm clean` first removes those whose lock is free).
# Exits 0 if all hold, 1 otherwise; prints a table and the clients' exit codes (a figure, not a
# criterion: on a starved machine a 1.5 s liveliness lease can lapse). Run it at low priority on a shared machine:
#   nice -n 19 tests/soak/soak.sh
set -uo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
minutes=30
build="$repo/build"
domain=155
out=""
while [ $# -gt 0 ]; do
  case "$1" in
    --minutes) minutes="$2"; shift 2 ;;
    --build) build="$2"; shift 2 ;;
    --domain) domain="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    *) echo "soak: unknown option '$1'" >&2; exit 2 ;;
  esac
done
[ -n "$out" ] || out="$(mktemp -d /tmp/delta-soak-XXXXXX)"
mkdir -p "$out"
bin="$out/bin"
for s in kinematics planner executor simrobot worker; do
  mkdir -p "$bin/services/$s"
  cp "$build/services/$s/delta-$s" "$bin/services/$s/" || { echo "soak: no delta-$s in $build" >&2; exit 2; }
done
mkdir -p "$bin/services/deltactl"
cp "$build/services/deltactl/deltactl" "$bin/services/deltactl/"
ctl="$bin/services/deltactl/deltactl"
rl="$repo/deploy/run-local.sh"
run="$out/run"
cfg="$repo/deploy/config/paper.yaml"
load_pids=()

stop_all() {
  for p in "${load_pids[@]}"; do kill -TERM "$p" 2> /dev/null; done
  wait "${load_pids[@]}" 2> /dev/null
  load_pids=()
  "$rl" stop --run-dir "$run" > "$out/stop.log" 2>&1
}
trap stop_all EXIT

command -v fastdds > /dev/null && fastdds shm clean > /dev/null 2>&1
ls /dev/shm | sed 's|^|/dev/shm/|' | sort > "$out/shm_before.txt"
"$rl" start --domain "$domain" --build-dir "$bin" --run-dir "$run" --workers 2 \
  --services kinematics,planner,executor,simrobot > "$out/start.log" 2>&1 || { cat "$out/start.log"; exit 1; }
services=()
for f in "$run"/pids/*.pid; do services+=("$(basename "$f" .pid)"); done
"$ctl" plan --config "$cfg" --population 10 --iterations 3 --domain "$domain" --local --out "$out/plan" \
  --force --quiet > /dev/null 2>&1 || { echo "soak: local plan failed" >&2; exit 1; }

end_at=$(( $(date +%s) + minutes * 60 ))
# The load: each loop runs until end_at; every call's exit code is counted in <out>/calls.log.
loop() {  # loop <name> <pause s> <cmd...>
  local name="$1" pause="$2"
  shift 2
  while [ "$(date +%s)" -lt "$end_at" ]; do
    "$@" > /dev/null 2>> "$out/$name.err"
    echo "$name $?" >> "$out/calls.log"
    sleep "$pause"
  done
}
interrupted_plan() {  # a long plan, SIGINT after 2 s: exit 130 and a cancel at the planner
  "$ctl" plan --config "$cfg" --population 40 --iterations 100000 --domain "$domain" --timeout 600 \
    --quiet > /dev/null 2>> "$out/interrupt.err" &
  local p=$!
  sleep 2
  # A background job of a script starts with SIGINT ignored, and deltactl takes it over only
  # once it runs: on a starved machine a signal sent before that is lost. Resend until it exits.
  for _ in $(seq 1 20); do
    kill -INT "$p" 2> /dev/null || break
    sleep 1
  done
  wait "$p"
}
loop ik 0.2 "$ctl" ik --remote --point 0 0 -0.9 --domain "$domain" --timeout 30 &
load_pids+=($!)
loop verify 1 "$ctl" verify --remote --trajectory "$out/plan" --domain "$domain" --timeout 60 &
load_pids+=($!)
loop plan 2 "$ctl" plan --config "$cfg" --population 12 --iterations 6 --islands 2 --max-workers 2 \
  --migration-interval 3 --domain "$domain" --timeout 120 --quiet &
load_pids+=($!)
loop interrupt 10 interrupted_plan &
load_pids+=($!)
loop execute 3 "$ctl" execute --plan "$out/plan" --time-scale 0.5 --domain "$domain" --timeout 120 &
load_pids+=($!)

# Samples: elapsed_s, service, rss_kb, fds; and every /dev/shm path a service maps or holds open.
echo "elapsed_s,service,rss_kb,fds" > "$out/samples.csv"
: > "$out/shm_seen.txt"
start=$(date +%s)
sample() {
  local el=$(( $(date +%s) - start ))
  for s in "${services[@]}"; do
    local p
    p="$(cat "$run/pids/$s.pid" 2> /dev/null)"
    [ -r "/proc/$p/status" ] || { echo "$el,$s,dead,dead" >> "$out/samples.csv"; continue; }
    local rss fds
    rss=$(awk '/^VmRSS:/ {print $2}' "/proc/$p/status")
    fds=$(ls "/proc/$p/fd" 2> /dev/null | wc -l)
    echo "$el,$s,$rss,$fds" >> "$out/samples.csv"
    { grep -o '/dev/shm/[^ ]*' "/proc/$p/maps" 2> /dev/null
      for f in /proc/"$p"/fd/*; do readlink "$f" 2> /dev/null; done | grep '^/dev/shm/'
    } | sed 's/ (deleted)$//' >> "$out/shm_seen.txt"
  done
}
while [ "$(date +%s)" -lt "$end_at" ]; do
  sample
  sleep 30
done
sample
for p in "${load_pids[@]}"; do wait "$p" 2> /dev/null; done
load_pids=()
sort -u "$out/shm_seen.txt" -o "$out/shm_seen.txt"
stop_all
trap - EXIT
sleep 1

# The verdict.
python3 - "$out" <<'PY'
import collections, csv, os, sys
out = sys.argv[1]
rows = list(csv.DictReader(open(os.path.join(out, "samples.csv"))))
by = collections.defaultdict(list)
for r in rows:
    by[r["service"]].append(r)
ok = True
print("| service | RSS at 5 min (kB) | RSS at end (kB) | change | fds at 5 min | fds at end | max fds |")
print("|---|---|---|---|---|---|---|")
for s, rs in sorted(by.items()):
    if any(r["rss_kb"] == "dead" for r in rs):
        print(f"| {s} | died during the soak | | | | | |"); ok = False; continue
    at5 = next((r for r in rs if int(r["elapsed_s"]) >= 300), rs[0])
    end = rs[-1]
    r5, re_ = int(at5["rss_kb"]), int(end["rss_kb"])
    f5, fe = int(at5["fds"]), int(end["fds"])
    fmax = max(int(r["fds"]) for r in rs)
    change = (re_ - r5) / r5 * 100.0
    good = abs(change) <= 10.0 and fe <= f5
    ok &= good
    print(f"| {s} | {r5} | {re_} | {change:+.1f} % | {f5} | {fe} | {fmax} |" + ("" if good else " FAIL"))
before = {p.strip() for p in open(os.path.join(out, "shm_before.txt")) if p.strip()}
seen = [p.strip() for p in open(os.path.join(out, "shm_seen.txt")) if p.strip()]
left = [p for p in seen if os.path.exists(p) and p not in before]
stale = [p for p in seen if os.path.exists(p) and p in before]
print(f"/dev/shm: {len(seen)} files mapped or open by the services during the soak, {len(left)} of "
      f"them created by the run and left after the stop")
for p in left:
    print("  left:", p)
for p in stale:
    print("  there before the start (an earlier run's), reused and left as found:", p)
ok &= not left
calls = collections.Counter()
for line in open(os.path.join(out, "calls.log")):
    name, rc = line.split()
    calls[(name, rc)] += 1
print("calls (name: exit code x count):", ", ".join(f"{n}: {rc} x {c}" for (n, rc), c in sorted(calls.items())))
expected = {"interrupt": "130"}
bad = {k: c for k, c in calls.items() if k[1] != expected.get(k[0], "0")}
total = sum(calls.values())
print(f"calls: {total}, of which with another exit code than expected: {sum(bad.values())}",
      "(" + ", ".join(f"{n} exit {rc}: {c}" for (n, rc), c in sorted(bad.items())) + ")" if bad else "")
print("soak:", "ok" if ok else "FAILED", f"(folder {out})")
sys.exit(0 if ok else 1)
PY
