#!/usr/bin/env bash
# DDS-Security over the real processes (docs/security.md, "Tests").
#
#   security_test.sh setup|cleanup|CASE REPO BUILD PROBE KEYSTORES
#
# setup makes the keystores once with deploy/security/make-keystore.sh (ctest fixture):
#   ks/        the system's keystore
#   rogue/     another keystore: same subject names, its own identity and permissions CAs
#   expired/   ks with the operator's certificate reissued for January 2020
#   tampered/  ks with the worker's permissions edited to allow every topic (signature now wrong)
#   resigned/  the same edit re-signed by rogue's permissions CA, which this copy trusts locally
# Each CASE starts the services with --security ks on its own DDS domain (deploy/run-local.sh):
#   happy_path            plan over workers, execute, and stop an execution, all with security on
#   intruder_open         an open participant (no certificates)
#   other_ca              an identity from another CA
#   not_permitted         a valid identity (worker) whose permissions do not allow the execute topic
#   tampered_permissions  a permissions file edited (not re-signed, and re-signed by another CA)
#   expired_certificate   an expired certificate
#   keystore_script       the script: key modes, chains, signatures, idempotence, refusal, --force
# In every intruder case: nothing matches, the executor never receives the intruder's request, the
# intruder reads no plan, the services keep serving (a legitimate plan and execution succeed), and
# each service logs each rejected participant once, with its subject name.
set -euo pipefail
case="$1"
repo="$2"
build="$3"
probe="$4"
ksroot="$5"
mk="$repo/deploy/security/make-keystore.sh"
ctl="$build/services/deltactl/deltactl"
rl="$repo/deploy/run-local.sh"
cfg="$repo/deploy/config/paper.yaml"

case "$case" in
  setup)
    rm -rf "$ksroot"
    mkdir -p "$ksroot"
    "$mk" "$ksroot/ks" > /dev/null
    "$mk" "$ksroot/rogue" > /dev/null
    cp -a "$ksroot/ks" "$ksroot/expired"
    "$mk" --reissue operator --not-before 20200101000000Z --not-after 20200201000000Z "$ksroot/expired" > /dev/null
    # The worker's permissions widened to every topic: publish (results -> *) and subscribe (tasks -> *).
    widen() { sed -e 's|<topic>delta/optim/result</topic>|<topic>*</topic>|' -e 's|<topic>delta/optim/task</topic>|<topic>*</topic>|' "$1"; }
    cp -a "$ksroot/ks" "$ksroot/tampered"
    widen "$ksroot/ks/worker/permissions.p7s" > "$ksroot/tampered/worker/permissions.p7s"
    cp -a "$ksroot/ks" "$ksroot/resigned"
    widen "$ksroot/ks/worker/permissions.xml" > "$ksroot/resigned/worker/permissions.xml"
    openssl smime -sign -in "$ksroot/resigned/worker/permissions.xml" -text \
      -out "$ksroot/resigned/worker/permissions.p7s" -signer "$ksroot/rogue/ca/permissions_ca.pem" \
      -inkey "$ksroot/rogue/ca/permissions_ca.key"
    # The attacker trusts its own permissions CA, so its governance must be signed by it as well.
    for g in governance governance-sign; do
      openssl smime -sign -in "$ksroot/ks/$g.xml" -text -out "$ksroot/resigned/$g.p7s" \
        -signer "$ksroot/rogue/ca/permissions_ca.pem" -inkey "$ksroot/rogue/ca/permissions_ca.key"
    done
    cp "$ksroot/rogue/ca/permissions_ca.pem" "$ksroot/resigned/ca/permissions_ca.pem"
    grep -q '<topic>\*</topic>' "$ksroot/tampered/worker/permissions.p7s"
    echo "keystores made in $ksroot"
    exit 0
    ;;
  cleanup)
    rm -rf "$ksroot"
    exit 0
    ;;
esac

ks="$ksroot/ks"
[ -d "$ks" ] || { echo "FAIL: no keystore at $ks (the setup test makes it)" >&2; exit 1; }

if [ "$case" = keystore_script ]; then
  # The script itself: modes, chains and signatures, idempotence, refusal, --force.
  tmp="$(mktemp -d /tmp/delta-ks-XXXXXX)"
  trap 'rm -rf "$tmp"' EXIT
  die() { echo "FAIL (keystore_script): $*" >&2; exit 1; }
  for r in planner kinematics executor simrobot worker operator monitor; do
    [ "$(stat -c %a "$ks/$r/key.pem")" = 600 ] || die "$r/key.pem is not mode 0600"
    openssl verify -CAfile "$ks/ca/identity_ca.pem" "$ks/$r/cert.pem" > /dev/null || die "$r/cert.pem does not verify"
    openssl smime -verify -in "$ks/$r/permissions.p7s" -CAfile "$ks/ca/permissions_ca.pem" -text \
      -out /dev/null 2> /dev/null || die "$r/permissions.p7s does not verify"
    ! openssl smime -verify -in "$ks/$r/permissions.p7s" -CAfile "$ks/ca/identity_ca.pem" -text \
      -out /dev/null 2> /dev/null || die "$r/permissions.p7s verifies against the identity CA"
    grep -q "<subject_name>CN=$r,O=Delta</subject_name>" "$ks/$r/permissions.xml" || die "$r: subject name"
  done
  for k in identity_ca permissions_ca; do [ "$(stat -c %a "$ks/ca/$k.key")" = 600 ] || die "ca/$k.key mode"; done
  ! grep -q "<publish>" "$ks/monitor/permissions.xml" || die "the monitor may publish"
  grep -c "<topic>delta/exec/request</topic>" "$ks"/*/permissions.xml | grep -v ":0$" | sort > "$tmp/exec"
  [ "$(cut -d: -f1 "$tmp/exec" | xargs -n1 dirname | xargs -n1 basename | tr '\n' ' ')" = "executor monitor operator " ] \
    || die "delta/exec/request in: $(cat "$tmp/exec")"
  cp -a "$ks" "$tmp/ks"
  before="$(cd "$tmp/ks" && find . -type f -exec sha256sum {} + | sort)"
  out="$("$mk" "$tmp/ks")" || die "second run failed"
  grep -q "nothing to do" <<< "$out" || die "second run: $out"
  [ "$before" = "$(cd "$tmp/ks" && find . -type f -exec sha256sum {} + | sort)" ] || die "second run changed files"
  mkdir "$tmp/other" && echo keep > "$tmp/other/notes.txt"
  rc=0; "$mk" "$tmp/other" 2> "$tmp/err" || rc=$?
  [ "$rc" -eq 2 ] && grep -q "refusing" "$tmp/err" && [ "$(cat "$tmp/other/notes.txt")" = keep ] || die "foreign folder: rc $rc $(cat "$tmp/err")"
  rm "$tmp/ks/operator/key.pem"
  rc=0; "$mk" "$tmp/ks" 2> "$tmp/err" || rc=$?
  [ "$rc" -eq 2 ] || die "partial keystore not refused (rc $rc)"
  "$mk" --force "$tmp/ks" > /dev/null || die "--force failed"
  [ "$(stat -c %a "$tmp/ks/operator/key.pem")" = 600 ] || die "--force: key mode"
  ! cmp -s "$ks/ca/identity_ca.pem" "$tmp/ks/ca/identity_ca.pem" || die "--force kept the old CA"
  rc=0; "$mk" --reissue nobody "$tmp/ks" 2> /dev/null || rc=$?
  [ "$rc" -eq 2 ] || die "unknown role accepted"
  echo "security test keystore_script passed"
  exit 0
fi
domain=$(( 1 + ($$ % 200) ))
run="$(mktemp -d /tmp/delta-sec-XXXXXX)"
probe_pid="" intruder_pid=""
cleanup() {
  for p in $probe_pid $intruder_pid; do kill "$p" 2> /dev/null || true; done
  wait 2> /dev/null || true
  "$rl" stop --run-dir "$run" > /dev/null 2>&1 || true
  rm -rf "$run"
}
trap cleanup EXIT
fail() {
  echo "FAIL ($case): $*" >&2
  for f in "$run"/logs/*.log "$run"/*.out; do [ -f "$f" ] && { echo "---- $f" >&2; tail -n 30 "$f" >&2; }; done
  exit 1
}
has() { grep -q -- "$2" <<< "$1" || fail "expected '$2' in: $1"; }

start_services() {  # services [workers]
  "$rl" start --domain "$domain" --build-dir "$build" --run-dir "$run" --security "$ks" \
    --services "$1" --workers "${2:-0}" > "$run/run-local.out" || fail "services did not start"
}

legit_plan() {  # out-dir [extra plan flags...]
  local out="$1"
  shift
  local j rc=0
  j="$("$ctl" plan --config "$cfg" --population 10 --iterations 5 --domain "$domain" --timeout 120 \
       --security "$ks" --out "$out" --json "$@")" || rc=$?
  if [ "$rc" -eq 3 ]; then  # see retry_note
    retry_note plan "$j"
    rc=0
    j="$("$ctl" plan --config "$cfg" --population 10 --iterations 5 --domain "$domain" --timeout 120 \
         --security "$ks" --out "$out" --json "$@")" || rc=$?
  fi
  [ "$rc" -eq 0 ] || fail "legitimate plan exited $rc: $j"
  has "$j" '"status":"ok"'
  has "$j" '"transport":"dds"'
  echo "$j"
}

# A legitimate client that found no service (exit 3) is retried once: on a loaded machine Fast DDS
# 2.9.1 has been seen to leave one handshake between two legitimate participants unfinished
# (both sides log the other as not authorized). The retry is logged; a second failure fails.
retry_note() { echo "note: legitimate $1 found no service, retried once: $2" >&2; }

legit_execute() {
  local j rc=0
  j="$("$ctl" execute --plan "$1" --time-scale 0.2 --domain "$domain" --security "$ks" --json)" || rc=$?
  if [ "$rc" -eq 3 ]; then
    retry_note execute "$j"
    rc=0
    j="$("$ctl" execute --plan "$1" --time-scale 0.2 --domain "$domain" --security "$ks" --json)" || rc=$?
  fi
  [ "$rc" -eq 0 ] || fail "legitimate execute exited $rc: $j"
  has "$j" '"status":"ok"'
}

# The intruder: the probe (listens on plans and execution, writes stop, execute and plan requests)
# in the background, and deltactl execute with the same credentials.
start_probe() {  # seconds [probe security flags...]
  local s="$1"
  shift
  "$probe" --domain "$domain" --seconds "$s" "$@" > "$run/probe.out" 2>&1 &
  probe_pid=$!
}
wait_probe() {  # not in a subshell: only this shell can wait for its child
  wait "$probe_pid" || true
  probe_pid=""
}
intruder_execute_start() {  # deltactl security flags...: in the background
  ( rc=0
    "$ctl" execute --plan "$run/plan" --time-scale 0.2 --domain "$domain" --timeout 20 --json "$@" \
      > "$run/intruder-execute.out" 2>&1 || rc=$?
    echo "$rc" > "$run/intruder-execute.rc" ) &
  intruder_pid=$!
}
intruder_execute_wait() {  # expected exit codes (regex)
  wait "$intruder_pid" || true
  local rc
  rc="$(cat "$run/intruder-execute.rc")"
  [[ "$rc" =~ ^($1)$ ]] || fail "intruder execute exited $rc, expected $1"
}

# Nothing of the intruder reached the executor: only the legitimate executions are in its log.
executor_saw_only() {  # number of legitimate executions
  local log="$run/logs/executor.log" n
  grep -q "intruder" "$log" && fail "the executor received a request of the intruder probe"
  n="$(grep -c "^executor: deltactl-" "$log" || true)"
  [ "$n" -eq "$1" ] || fail "the executor logged $n executions, expected $1 (the legitimate ones)"
}

# The probe matched nothing and received nothing.
probe_saw_nothing() {
  local out="$1"
  if grep -q "participant refused" <<< "$out"; then return 0; fi
  has "$out" "participant=ok matched=0 received=0"
}

# Each service logged each rejected participant once, and at least one with `pattern`.
rejected_logged() {  # pattern services...
  local pattern="$1" s log dup
  shift
  for s in "$@"; do
    log="$run/logs/$s.log"
    grep -q "rejected participant .*$pattern" "$log" || fail "$s did not log a rejected participant matching '$pattern'"
    dup="$(grep -o 'rejected participant [0-9a-f.]*' "$log" | sort | uniq -d)"
    [ -z "$dup" ] || fail "$s logged a rejected participant more than once: $dup"
  done
}

services_alive() { "$rl" status --run-dir "$run" > /dev/null || fail "a service died"; }

# The intruder cases share one shape: the services, a legitimate plan (so that a plan exists to
# execute), the intruder listening while a second plan and an execution run, the intruder trying
# to execute, then the services still serving.
intruder_case() {  # expected-intruder-execute-exit, probe/deltactl security flags...
  local want="$1"
  shift
  start_services kinematics,planner,executor,simrobot
  legit_plan "$run/plan" > /dev/null
  start_probe 8 "$@"
  intruder_execute_start "$@"
  legit_plan "$run/plan2" --seed 3 > /dev/null
  legit_execute "$run/plan2"
  intruder_execute_wait "$want"
  wait_probe
  local out
  out="$(cat "$run/probe.out")"
  probe_saw_nothing "$out"
  legit_execute "$run/plan"
  executor_saw_only 2
  services_alive
  echo "$out"
}

case "$case" in
  happy_path)
    start_services kinematics,planner,executor,simrobot 2
    # Both workers authenticated and ready at the planner before the plan that must use both
    # (its first epoch waits only 2 s for them, and a handshake can take longer on a busy machine).
    for _ in $(seq 1 300); do
      [ "$(grep -c "worker .* ready" "$run/logs/planner.log" 2> /dev/null)" -ge 2 ] && break
      sleep 0.1
    done
    [ "$(grep -c "worker .* ready" "$run/logs/planner.log")" -ge 2 ] || fail "the planner never saw both workers ready"
    j="$(legit_plan "$run/plan" --islands 2 --migration-interval 2 --max-workers 2)"
    has "$j" '"verification":{"performed":true,"feasible":true'
    has "$j" '"workers_used":2'
    legit_execute "$run/plan"
    # Stop: a slow execution, interrupted once it runs (deltactl sends the StopRequest).
    "$ctl" execute --plan "$run/plan" --time-scale 4 --domain "$domain" --security "$ks" \
      > "$run/stop.out" 2> "$run/stop.err" &
    pid=$!
    for _ in $(seq 1 300); do grep -q "% of" "$run/stop.err" && break; sleep 0.1; done
    grep -q "% of" "$run/stop.err" || { kill "$pid"; fail "the slow execution did not start"; }
    kill -INT "$pid"
    rc=0
    wait "$pid" || rc=$?
    [ "$rc" -eq 130 ] || fail "stopped execute exited $rc, expected 130"
    grep -q "stop from deltactl-.*stop accepted" "$run/logs/executor.log" || fail "the executor did not accept the stop"
    # deltactl exits 130 as soon as the stop is sent; the execution then brakes along its path
    # and the executor logs its end: wait for it (bounded).
    for _ in $(seq 1 100); do
      grep -q "^executor: deltactl-.* stopped: stop requested" "$run/logs/executor.log" && break
      sleep 0.1
    done
    grep -q "^executor: deltactl-.* stopped: stop requested" "$run/logs/executor.log" || fail "the executor did not report the stopped execution"
    executor_saw_only 2
    ! grep -q "rejected participant.*\(authentication failed\|no DDS-Security\)" "$run"/logs/*.log \
      || fail "a legitimate participant was rejected"
    services_alive
    ;;
  intruder_open)
    intruder_case 3
    rejected_logged "subject '(none)' name 'delta-secure-probe': no DDS-Security identity" planner executor simrobot kinematics
    rejected_logged "name 'deltactl-execute': no DDS-Security identity" executor
    ;;
  other_ca)
    intruder_case 3 --security "$ksroot/rogue"
    # Depending on which side of the handshake fails first, a service sees the failure or only
    # that the participant never becomes authorized.
    rejected_logged "subject 'CN=operator,O=Delta' name 'delta-secure-probe': \(authentication failed\|not authorized\)" planner executor simrobot kinematics
    rejected_logged "subject 'CN=operator,O=Delta' name 'deltactl-execute': \(authentication failed\|not authorized\)" executor
    ;;
  not_permitted)
    # The worker's own permissions refuse the execute, stop and plan topics: its writers and its
    # readers of plans are never created, and the others never match them.
    out="$(intruder_case 5 --security "$ks" --security-role worker)"
    has "$out" "denied delta/exec/request"
    has "$out" "denied delta/exec/stop"
    has "$out" "denied delta/plan/reply"
    has "$out" "denied=7"
    grep -q "cannot create writer on delta/exec/request" "$run/intruder-execute.out" || fail "deltactl as worker: $(cat "$run/intruder-execute.out")"
    ;;
  tampered_permissions)
    # Edited and not re-signed: refused at start (the probe's participant and deltactl's).
    out="$("$probe" --domain "$domain" --seconds 1 --security "$ksroot/tampered" --security-role worker || true)"
    has "$out" "participant refused"
    rc=0
    "$ctl" ik --point 0 0 -1.2 --remote --domain "$domain" --timeout 5 --json \
      --security "$ksroot/tampered" --security-role worker > "$run/tampered-ik.out" 2>&1 || rc=$?
    [ "$rc" -eq 5 ] || fail "deltactl with unsigned tampered permissions exited $rc: $(cat "$run/tampered-ik.out")"
    grep -q "Fast DDS refused its files" "$run/tampered-ik.out" || fail "no clear error: $(cat "$run/tampered-ik.out")"
    # Re-signed by another permissions CA: accepted locally, refused by every service.
    intruder_case 3 --security "$ksroot/resigned" --security-role worker
    rejected_logged "subject 'CN=worker,O=Delta' name 'delta-secure-probe': not authorized" planner executor simrobot kinematics
    ;;
  expired_certificate)
    out="$(intruder_case '3|5' --security "$ksroot/expired")"
    # Fast DDS 2.9.1 refuses an expired certificate of its own at start.
    has "$out" "participant refused"
    grep -q "Fast DDS refused its files" "$run/intruder-execute.out" || fail "no clear error: $(cat "$run/intruder-execute.out")"
    ;;
  *)
    echo "security_test.sh: unknown case '$case'" >&2
    exit 2
    ;;
esac
echo "security test $case passed"
