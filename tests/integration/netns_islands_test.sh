#!/usr/bin/env bash
# Several hosts, simulated (issue 5): two network namespaces joined by a veth pair, a Fast DDS
# discovery server, the planner (+ kinematics + the client) in namespace "a", two island workers in
# namespace "b", every participant on UDPv4 only (deploy/qos/delta_qos.xml profile
# delta.participant.udp: useBuiltinTransports=false + a UDPv4 transport, so no shared memory) and
# discovering through the server (ROS_DISCOVERY_SERVER). The plan must use the workers and be
# bit-identical to the same plan in-process. Everything created here is removed on exit.
#
#   netns_islands_test.sh <repo> <deltactl> <delta-planner> <delta-kinematics> <delta-worker>
#
# Exits 77 (ctest: skipped) with a message when not root or when `ip netns` is unavailable.
set -uo pipefail
repo="$1"; deltactl="$2"; planner="$3"; kinematics="$4"; worker="$5"

skip() { echo "SKIPPED: $*"; exit 77; }
[ "$(id -u)" -eq 0 ] || skip "needs root to create network namespaces and veth pairs (run as root)"
command -v ip > /dev/null || skip "the ip command (iproute2) is not installed"
command -v fastdds > /dev/null || skip "the fastdds CLI (Debian fastdds-tools) is not installed"
command -v python3 > /dev/null || skip "python3 is needed to compare the JSON plans"

tag="d$$"                      # unique per run: namespaces and links carry it
ns_a="delta-$tag-a"; ns_b="delta-$tag-b"
veth_a="va$tag"; veth_b="vb$tag"
ip_a=10.231.0.1; ip_b=10.231.0.2
domain=$(( 1 + ($$ % 200) ))
dir="$(mktemp -d /tmp/delta-netns-XXXXXX)"
pids=()
server_pid=""

cleanup() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2> /dev/null; done
  [ -n "$server_pid" ] && kill -INT "$server_pid" 2> /dev/null  # the 2.9 server stops on SIGINT only
  for _ in $(seq 50); do
    alive=0
    for p in "${pids[@]}" $server_pid; do kill -0 "$p" 2> /dev/null && alive=1; done
    [ $alive -eq 0 ] && break
    sleep 0.1
  done
  for p in "${pids[@]}" $server_pid; do kill -KILL "$p" 2> /dev/null; done
  wait 2> /dev/null
  ip netns del "$ns_a" 2> /dev/null   # removes veth_a and, with it, its peer
  ip netns del "$ns_b" 2> /dev/null
  if [ "${keep_logs:-0}" -eq 1 ]; then echo "logs kept in $dir"; else rm -rf "$dir"; fi
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*" >&2
  keep_logs=1
  for f in "$dir"/*.log; do echo "---- $f"; cat "$f"; done >&2
  exit 1
}

ip netns add "$ns_a" 2> "$dir/ip.err" || skip "ip netns add failed: $(cat "$dir/ip.err")"
ip netns add "$ns_b" || fail "ip netns add $ns_b"
ip link add "$veth_a" type veth peer name "$veth_b" || fail "ip link add veth"
ip link set "$veth_a" netns "$ns_a" && ip link set "$veth_b" netns "$ns_b" || fail "moving the veth ends"
ip -n "$ns_a" addr add "$ip_a/24" dev "$veth_a" && ip -n "$ns_b" addr add "$ip_b/24" dev "$veth_b" || fail "addresses"
for ns in "$ns_a" "$ns_b"; do ip -n "$ns" link set lo up || fail "lo up in $ns"; done
ip -n "$ns_a" link set "$veth_a" up && ip -n "$ns_b" link set "$veth_b" up || fail "veth up"

# Same environment for every participant: UDP only, clients of the discovery server.
export DELTA_DDS_PROFILE=delta.participant.udp
export ROS_DISCOVERY_SERVER="$ip_a:11811"
export DELTA_QOS_FILE="$repo/deploy/qos/delta_qos.xml"

in_ns() { local ns="$1"; shift; ip netns exec "$ns" "$@"; }
start() {  # start <ns> <log> <cmd...>: in the background; `ip netns exec` execs, so $! is its pid
  local ns="$1" log="$2"; shift 2
  ip netns exec "$ns" "$@" > "$dir/$log" 2>&1 &
  pids+=($!)
}

# The discovery server: `fastdds discovery` is a Python wrapper around fast-discovery-server; run
# the binary itself so that the pid we signal is the server's.
server_bin="$(command -v fast-discovery-server || true)"
if [ -n "$server_bin" ]; then
  ip netns exec "$ns_a" "$server_bin" -i 0 -l "$ip_a" -p 11811 > "$dir/discovery.log" 2>&1 &
else
  ip netns exec "$ns_a" fastdds discovery -i 0 -l "$ip_a" -p 11811 > "$dir/discovery.log" 2>&1 &
fi
server_pid=$!
start "$ns_a" kinematics.log "$kinematics" --domain "$domain"
start "$ns_a" planner.log "$planner" --domain "$domain" --worker-wait 30
start "$ns_b" worker-1.log "$worker" --domain "$domain" --id "$tag-w1"
start "$ns_b" worker-2.log "$worker" --domain "$domain" --id "$tag-w2"
planner_pid="${pids[1]}"; worker_pid="${pids[2]}"

# The planner sees both workers (discovery through the server, across the veth pair).
for _ in $(seq 600); do
  [ "$(grep -c "worker $tag-w[12] .* ready" "$dir/planner.log")" -ge 2 ] && break
  sleep 0.1
done
[ "$(grep -c "worker $tag-w[12] .* ready" "$dir/planner.log")" -ge 2 ] || fail "the planner never saw both workers"

cfg="$repo/deploy/config/paper.yaml"
args=(--config "$cfg" --population 24 --iterations 20 --islands 4 --migration-interval 4 --json --quiet)
# Bytes through the workers' end of the veth pair: "rx tx".
veth_bytes() {
  ip -n "$ns_b" -s -j link show "$veth_b" |
    python3 -c "import json,sys; s = json.load(sys.stdin)[0]['stats64']; print(s['rx']['bytes'], s['tx']['bytes'])"
}
read -r rx0 tx0 < <(veth_bytes)
in_ns "$ns_a" "$deltactl" plan "${args[@]}" --max-workers 2 --domain "$domain" --timeout 300 > "$dir/remote.json" 2> "$dir/client.log" \
  || fail "remote plan failed: $(cat "$dir/remote.json")"
env -u ROS_DISCOVERY_SERVER "$deltactl" plan "${args[@]}" --local > "$dir/local.json" 2> "$dir/local.log" || fail "local plan failed"

python3 - "$dir/remote.json" "$dir/local.json" <<'EOF' || fail "the plans differ"
import json, sys
r = json.load(open(sys.argv[1])); l = json.load(open(sys.argv[2]))
print("remote: status %s, islands %s, workers_used %s, faults %s, objective %r" %
      (r["status"], r["islands"], r["workers_used"], len(r["faults"]), r["objective_value"]))
assert r["status"] == "ok", r["message"]
assert r["islands"] == 4 and r["workers_used"] >= 1, (r["islands"], r["workers_used"], r["faults"])
assert r["verification"]["performed"] and r["verification"]["feasible"], r["verification"]
for key in ("decision", "objective_value", "evaluations", "time_intervals_s"):
    assert r[key] == l[key], (key, r[key], l[key])
print("bit-identical to the in-process plan (%d decision values)" % len(r["decision"]))
EOF

# Each process runs where it should ...
[ "$(ip netns identify "$planner_pid")" = "$ns_a" ] || fail "the planner is not in $ns_a"
[ "$(ip netns identify "$worker_pid")" = "$ns_b" ] || fail "the worker is not in $ns_b"
# ... on UDP only: none of our processes maps a Fast DDS shared-memory segment ...
for p in "${pids[@]}"; do
  [ -r "/proc/$p/maps" ] || fail "process $p is gone"
  # (the shared-memory profile maps /dev/shm/fastrtps_* segments; the UDP-only ones must map none)
  ! grep -q "/dev/shm/" "/proc/$p/maps" || fail "process $p maps Fast DDS shared memory"
done
# ... and the islands really crossed the veth pair during the plan: 20 island tasks in (the first
# epoch's whole, the others resident: counters and a migrant) and 20 results out (summaries),
# each well over 400 bytes, beside the discovery traffic.
read -r rx1 tx1 < <(veth_bytes)
rx=$((rx1 - rx0))
tx=$((tx1 - tx0))
echo "veth in the workers' namespace during the plan: rx $rx bytes, tx $tx bytes"
[ "$rx" -gt 8000 ] && [ "$tx" -gt 8000 ] || fail "too little traffic over the veth pair"
grep -q "island" "$dir/worker-1.log" || grep -q "island" "$dir/worker-2.log" || fail "no worker ran an island"
echo "PASS: planner in $ns_a, 2 workers in $ns_b, UDP only through the discovery server"
