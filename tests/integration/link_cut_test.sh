#!/usr/bin/env bash
# A link cut between two network namespaces while a request is in flight. The services
# (kinematics, planner, executor, simrobot) run in namespace "s", deltactl in namespace "c"; a veth
# pair joins them (the client talks UDP to them, simple discovery by multicast over the veth). For
# a plan and for an execution in turn: the client's request is in flight, the link goes down
# (`ip link set down`) for 4 s, longer than the servers' 1.5 s liveliness lease and the 2 s
# participant lease, and comes back. Then:
#   - the in-flight call either completed (exit 0) or failed clearly: exit 3 and a message naming
#     the service that went away; never another exit code, never a hang;
#   - the services rediscover the client: a new call from the same namespace is answered;
#   - nothing ran twice: the planner started exactly one plan per request, the executor finished
#     exactly one execution per request.
# The figures (time from the cut to the client's exit, time to the first answer after the link is
# back) are printed.
#
#   link_cut_test.sh <repo> <build>
#
# Exits 77 (ctest: skipped) when not root or when network namespaces cannot be created.
set -uo pipefail
repo="$1"
build="$2"

skip() { echo "SKIPPED: $*"; exit 77; }
[ "$(id -u)" -eq 0 ] || skip "needs root to create network namespaces and veth pairs"
command -v ip > /dev/null || skip "the ip command (iproute2) is not installed"

tag="15x$$"
ns_s="delta15-$$-s"; ns_c="delta15-$$-c"
veth_s="s$tag"; veth_c="c$tag"   # at most 15 characters
ip_s=10.215.0.1; ip_c=10.215.0.2
domain=$(( 1 + ($$ % 200) ))
run="$(mktemp -d /tmp/delta-linkcut-XXXXXX)"
rl="$repo/deploy/run-local.sh"
ctl="$build/services/deltactl/deltactl"
client_pid=""

cleanup() {
  [ -n "$client_pid" ] && kill -KILL "$client_pid" 2> /dev/null
  "$rl" stop --run-dir "$run" > /dev/null 2>&1
  ip netns del "$ns_s" 2> /dev/null   # removes veth_s and, with it, its peer
  ip netns del "$ns_c" 2> /dev/null
  if [ "${keep:-0}" -eq 1 ]; then echo "logs kept in $run"; else rm -rf "$run"; fi
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*" >&2
  keep=1
  for f in "$run"/logs/*.log "$run"/*.err; do [ -f "$f" ] && { echo "---- $f"; tail -n 30 "$f"; }; done >&2
  exit 1
}
ms() { echo $(( $(date +%s%N) / 1000000 )); }

ip netns add "$ns_s" 2> "$run/ip.err" || skip "ip netns add failed: $(cat "$run/ip.err")"
ip netns add "$ns_c" || fail "ip netns add $ns_c"
ip link add "$veth_s" type veth peer name "$veth_c" || fail "ip link add veth"
ip link set "$veth_s" netns "$ns_s" && ip link set "$veth_c" netns "$ns_c" || fail "moving the veth ends"
ip -n "$ns_s" addr add "$ip_s/24" dev "$veth_s" && ip -n "$ns_c" addr add "$ip_c/24" dev "$veth_c" || fail "addresses"
link_up() {
  ip -n "$ns_s" link set "$veth_s" up && ip -n "$ns_c" link set "$veth_c" up || fail "veth up"
  # Discovery is multicast: route it over the veth (a link that goes down loses its routes).
  ip -n "$ns_s" route replace 224.0.0.0/4 dev "$veth_s" && ip -n "$ns_c" route replace 224.0.0.0/4 dev "$veth_c" ||
    fail "multicast routes"
}
for ns in "$ns_s" "$ns_c"; do ip -n "$ns" link set lo up || fail "lo up in $ns"; done
link_up

# The services in "s" (run-local.sh's processes inherit the namespace; stop signals them by pid).
ip netns exec "$ns_s" "$rl" start --domain "$domain" --build-dir "$build" --run-dir "$run" \
  --services kinematics,planner,simrobot,executor > /dev/null || fail "start"
in_c() { ip netns exec "$ns_c" "$@"; }
count() { grep -c -- "$2" "$run/logs/$1.log" 2> /dev/null || true; }
wait_log() {  # wait (bounded, 30 s) until the service log has more than $3 lines with the pattern $2
  for _ in $(seq 1 300); do [ "$(count "$1" "$2")" -gt "$3" ] && return 0; sleep 0.1; done
  fail "no new '$2' in $1.log"
}
# The link down for 4 s (longer than every lease) with the call of pid $1 in flight, then up
# again; waits for that call to end (at most 60 s after the link is back). Sets rc (its exit code),
# took (ms from the cut to its exit), up_at (ms clock when the link was back).
cut_during() {
  local p=$1 hold_ms=$(( ${LINK_CUT_HOLD_S:-4} * 1000 )) cut_at ended=""
  ip -n "$ns_c" link set "$veth_c" down || fail "link down"
  cut_at=$(ms)
  while [ $(( $(ms) - cut_at )) -lt "$hold_ms" ]; do
    if [ -z "$ended" ] && ! kill -0 "$p" 2> /dev/null; then ended=$(ms); fi
    sleep 0.05
  done
  link_up
  up_at=$(ms)
  for _ in $(seq 1 1200); do
    [ -n "$ended" ] && break
    kill -0 "$p" 2> /dev/null || { ended=$(ms); break; }
    sleep 0.05
  done
  [ -n "$ended" ] || fail "deltactl still waiting 60 s after the link came back"
  took=$(( ended - cut_at ))
  wait "$p"
  rc=$?
  client_pid=""
}
# The outcome of the in-flight call: completed, or exit 3 naming the service.
judge() {  # judge <what> <service> <stderr file>
  case "$rc" in
    0) echo "$1: the in-flight call completed (exit 0), $took ms after the cut" ;;
    3) grep -q "$2 service went away" "$3" || fail "$1: exit 3 without naming the $2: $(cat "$3")"
       echo "$1: the in-flight call failed clearly after $took ms: exit 3, '$(grep -o "$2 service went away[^(]*" "$3" | head -n 1)'" ;;
    *) fail "$1: exit $rc (expected 0 or 3): $(cat "$3")" ;;
  esac
}
cfg="$repo/deploy/config/paper.yaml"
small_plan() {  # a quick plan from "c" after the link is back (bounded: the first may rediscover)
  in_c "$ctl" plan --config "$cfg" --population 10 --iterations 3 --domain "$domain" --timeout 60 \
    --quiet "$@"
}

# Both sides see each other before anything is cut.
t=$(ms)
small_plan > /dev/null 2> "$run/first.err" || fail "first plan across the veth failed: $(cat "$run/first.err")"
echo "first plan across the veth: answered after $(( $(ms) - t )) ms (discovery included)"

# 1. A plan in flight (at most 8 s of planning: --time-limit).
plans0=$(count planner "planning: ")
in_c "$ctl" plan --config "$cfg" --population 40 --iterations 100000 --time-limit 8 \
  --domain "$domain" --timeout 600 --quiet > "$run/plan.out" 2> "$run/plan.err" &
client_pid=$!
wait_log planner "planning: " "$plans0"
sleep 0.5
cut_during "$client_pid"
judge "plan" planner "$run/plan.err"
t=$(ms)
small_plan > /dev/null 2> "$run/after-plan.err" || fail "plan after the link came back failed: $(cat "$run/after-plan.err")"
echo "plan after the link came back: answered $(( $(ms) - up_at )) ms after the link was up"
plans=$(( $(count planner "planning: ") - plans0 ))
[ "$plans" -eq 2 ] || fail "the planner started $plans plans for 2 requests"
echo "planner: one plan per request (2 requests, 2 plans)"

# 2. An execution in flight: the robot must never move twice for one request.
small_plan --out "$run/p" --force > /dev/null 2> "$run/p.err" || fail "plan for the execution: $(cat "$run/p.err")"
ends0=$(count executor "executor: .* \(done\|stopped\|failed\):")
in_c "$ctl" execute --plan "$run/p" --time-scale 3 --domain "$domain" --timeout 600 \
  > "$run/exec.out" 2> "$run/exec.err" &
client_pid=$!
sleep 1.5
cut_during "$client_pid"
judge "execute" executor "$run/exec.err"
# The execution goes on at the robot (the executor and the drives are on the same side): wait for
# its end, then ask for a new one over the restored link.
wait_log executor "executor: .* \(done\|stopped\|failed\):" "$ends0"
t=$(ms)
in_c "$ctl" execute --plan "$run/p" --time-scale 0.5 --domain "$domain" --timeout 120 \
  > "$run/exec2.out" 2> "$run/exec2.err" || fail "execute after the link came back: $(cat "$run/exec2.err")"
echo "execute after the link came back: done $(( $(ms) - t )) ms after it was asked"
sleep 0.5
ends=$(( $(count executor "executor: .* \(done\|stopped\|failed\):") - ends0 ))
[ "$ends" -eq 2 ] || fail "the executor ended $ends executions for 2 requests"
echo "executor: one execution per request (2 requests, 2 executions)"
echo "link cut: ok"
