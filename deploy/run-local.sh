#!/usr/bin/env bash
# Starts, stops and reports the Delta services on this machine.
#
#   deploy/run-local.sh start|stop|status|restart [options]
#
# Options (each also from the environment):
#   --domain N        DDS domain id (DELTA_DOMAIN, default 0)
#   --run-dir DIR     run folder with logs/ and pids/ (DELTA_RUN_DIR, default <repo>/run/local)
#   --build-dir DIR   where the binaries are (DELTA_BUILD_DIR, default: the first of build,
#                     build-dds, build-release under the repo that has delta-planner)
#   --services LIST   comma-separated subset of: kinematics,planner,worker,executor,simrobot
#                     (DELTA_SERVICES, default: every one whose binary exists, workers excluded)
#   --workers N       also start N island workers (DELTA_WORKERS, default 0)
#   --profile NAME    DDS participant profile (DELTA_DDS_PROFILE, e.g. delta.participant.udp)
#   --security DIR    DDS-Security keystore (DELTA_SECURITY; deploy/security/make-keystore.sh);
#                     each service uses its own role's identity (docs/security.md)
#   --security-protection encrypt|sign   payload protection (DELTA_SECURITY_PROTECTION, encrypt)
#
# A service is started only if it is not already running from this run folder; stop sends SIGTERM,
# waits up to 10 s, then SIGKILL, and only ever signals the pid it started (the pid file's process
# must still run the expected binary). status exits 0 if every started service runs, 3 otherwise.
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
action="${1:-}"
[ $# -gt 0 ] && shift

domain="${DELTA_DOMAIN:-0}"
run_dir="${DELTA_RUN_DIR:-$repo/run/local}"
build_dir="${DELTA_BUILD_DIR:-}"
services="${DELTA_SERVICES:-}"
workers="${DELTA_WORKERS:-0}"
profile="${DELTA_DDS_PROFILE:-}"
security="${DELTA_SECURITY:-}"
protection="${DELTA_SECURITY_PROTECTION:-}"

die() { echo "run-local: $*" >&2; exit 2; }

while [ $# -gt 0 ]; do
  case "$1" in
    --domain) domain="${2:?--domain needs a value}"; shift 2 ;;
    --run-dir) run_dir="${2:?--run-dir needs a value}"; shift 2 ;;
    --build-dir) build_dir="${2:?--build-dir needs a value}"; shift 2 ;;
    --services) services="${2:?--services needs a value}"; shift 2 ;;
    --workers) workers="${2:?--workers needs a value}"; shift 2 ;;
    --profile) profile="${2:?--profile needs a value}"; shift 2 ;;
    --security) security="${2:?--security needs a value}"; shift 2 ;;
    --security-protection) protection="${2:?--security-protection needs a value}"; shift 2 ;;
    -h|--help) sed -n '2,23p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) die "unknown option '$1' (see --help)" ;;
  esac
done

[[ "$domain" =~ ^[0-9]+$ ]] && [ "$domain" -le 232 ] || die "--domain = '$domain': expected an integer in [0, 232]"
[[ "$workers" =~ ^[0-9]+$ ]] && [ "$workers" -le 64 ] || die "--workers = '$workers': expected an integer in [0, 64]"
if [ -n "$security" ]; then
  [ -d "$security" ] || die "--security = '$security': no such keystore folder (deploy/security/make-keystore.sh creates one)"
  security="$(cd "$security" && pwd)"
fi
case "$protection" in ""|encrypt|sign) ;; *) die "--security-protection = '$protection': expected encrypt or sign" ;; esac

if [ -n "$build_dir" ]; then
  build_dir="$(cd "$build_dir" 2>/dev/null && pwd)" || die "--build-dir: no such folder"
else
  for d in build build-dds build-release; do
    if [ -x "$repo/$d/services/planner/delta-planner" ]; then build_dir="$repo/$d"; break; fi
  done
fi

binary() {  # service name -> binary path
  echo "$build_dir/services/$1/delta-$1"
}

all_services=(kinematics planner worker executor simrobot)
if [ -z "$services" ]; then
  selected=()
  for s in kinematics planner executor simrobot; do
    [ -n "$build_dir" ] && [ -x "$(binary "$s")" ] && selected+=("$s")
  done
else
  IFS=',' read -r -a selected <<< "$services"
  for s in "${selected[@]}"; do
    [[ " ${all_services[*]} " == *" $s "* ]] || die "--services: unknown service '$s' (known: ${all_services[*]})"
  done
fi
if [ "$workers" -gt 0 ]; then
  for ((i = 1; i <= workers; i++)); do selected+=("worker@$i"); done
fi
# Workers named in --services count as worker@1.
for i in "${!selected[@]}"; do [ "${selected[$i]}" = worker ] && selected[$i]="worker@1"; done

logs="$run_dir/logs"
pids="$run_dir/pids"

pid_of() {  # instance -> pid if that pid runs the instance's binary, else empty
  local f="$pids/$1.pid" pid exe
  [ -f "$f" ] || return 0
  pid="$(cat "$f")"
  [[ "$pid" =~ ^[0-9]+$ ]] || return 0
  exe="$(readlink "/proc/$pid/exe" 2>/dev/null || true)"
  case "$exe" in */delta-"${1%@*}"|*/delta-"${1%@*}"" (deleted)") echo "$pid" ;; esac
}

start_one() {
  local inst="$1" svc="${1%@*}" bin pid
  bin="$(binary "$svc")"
  [ -x "$bin" ] || die "no binary for $svc at $bin (build it: cmake --build <build> --target delta-$svc, or pass --build-dir)"
  pid="$(pid_of "$inst")"
  if [ -n "$pid" ]; then echo "  $inst: already running (pid $pid)"; return 0; fi
  local args=(--domain "$domain")
  [ "$svc" = worker ] && args+=(--id "worker-$(hostname)-${inst#*@}")
  (
    [ -n "$profile" ] && export DELTA_DDS_PROFILE="$profile"
    if [ -n "$security" ]; then
      export DELTA_SECURITY="$security" DELTA_SECURITY_ROLE="$svc"
      [ -n "$protection" ] && export DELTA_SECURITY_PROTECTION="$protection"
    else
      unset DELTA_SECURITY DELTA_SECURITY_ROLE
    fi
    exec "$bin" "${args[@]}" >> "$logs/$inst.log" 2>&1 < /dev/null
  ) &
  echo $! > "$pids/$inst.pid"
  echo "  $inst: started (pid $!), log $logs/$inst.log"
}

stop_one() {
  local inst="$1" pid
  pid="$(pid_of "$inst")"
  if [ -z "$pid" ]; then rm -f "$pids/$inst.pid"; return 0; fi
  kill -TERM "$pid" 2>/dev/null || true
  for _ in $(seq 1 100); do
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.1
  done
  if kill -0 "$pid" 2>/dev/null; then
    echo "  $inst: did not stop in 10 s, SIGKILL (pid $pid)"
    kill -KILL "$pid" 2>/dev/null || true
  else
    echo "  $inst: stopped (pid $pid)"
  fi
  rm -f "$pids/$inst.pid"
}

instances_on_record() {  # every instance with a pid file
  [ -d "$pids" ] || return 0
  for f in "$pids"/*.pid; do
    if [ -e "$f" ]; then basename "$f" .pid; fi
  done
  return 0
}

case "$action" in
  start)
    [ -n "$build_dir" ] || die "no build with delta-planner found under $repo (build first, or pass --build-dir)"
    [ "${#selected[@]}" -gt 0 ] || die "no services selected"
    mkdir -p "$logs" "$pids"
    echo "$domain" > "$run_dir/domain"
    echo "run-local: starting on DDS domain $domain (run folder $run_dir, binaries $build_dir)"
    # Order matters only for readability of the logs: every client waits for its service.
    for s in "${selected[@]}"; do start_one "$s"; done
    sleep 0.5
    failed=0
    for s in "${selected[@]}"; do
      if [ -z "$(pid_of "$s")" ]; then
        echo "  $s: exited at once; last lines of $logs/$s.log:" >&2
        tail -n 5 "$logs/$s.log" >&2 || true
        failed=1
      fi
    done
    [ "$failed" -eq 0 ] || exit 1
    echo "run-local: running; stop with: deploy/run-local.sh stop --run-dir $run_dir"
    ;;
  stop)
    echo "run-local: stopping (run folder $run_dir)"
    for s in $(instances_on_record); do stop_one "$s"; done
    # A service that had to be SIGKILLed (or crashed earlier) leaves its shared-memory port and
    # segment files; `fastdds shm clean` removes only those whose lock is free (no live process).
    if command -v fastdds > /dev/null 2>&1; then fastdds shm clean > /dev/null 2>&1 || true; fi
    ;;
  restart)
    "$0" stop --run-dir "$run_dir"
    exec "$0" start --domain "$domain" --run-dir "$run_dir" ${build_dir:+--build-dir "$build_dir"} \
      ${services:+--services "$services"} --workers "$workers" ${profile:+--profile "$profile"} \
      ${security:+--security "$security"} ${protection:+--security-protection "$protection"}
    ;;
  status)
    recorded="$(instances_on_record)"
    if [ -z "$recorded" ]; then echo "run-local: nothing started from $run_dir"; exit 3; fi
    echo "run-local: DDS domain $(cat "$run_dir/domain" 2>/dev/null || echo '?'), run folder $run_dir"
    rc=0
    for s in $recorded; do
      pid="$(pid_of "$s")"
      if [ -n "$pid" ]; then
        echo "  $s: running (pid $pid)"
      else
        echo "  $s: NOT running (stale pid file; see $logs/$s.log)"
        rc=3
      fi
    done
    exit "$rc"
    ;;
  *)
    echo "usage: deploy/run-local.sh start|stop|status|restart [--domain N] [--run-dir DIR] [--build-dir DIR] [--services LIST] [--workers N] [--profile NAME] [--security DIR] [--security-protection encrypt|sign]" >&2
    exit 2
    ;;
esac
