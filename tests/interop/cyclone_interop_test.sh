#!/usr/bin/env bash
# The Cyclone DDS client (tests/interop/cyclone_client.c) against the real kinematics and planner
# services: IK of one point, then a small plan of the paper's task verified by the kinematics
# service. Both vendors on loopback UDP: the services use the loopback participant profile, and
# Cyclone is bound to lo (shared memory is Fast DDS's own and not spoken across vendors).
set -euo pipefail
repo="$1"
build="$2"
domain=$(( 1 + ($$ % 200) ))
run="$(mktemp -d /tmp/delta-interop-XXXXXX)"
rl="$repo/deploy/run-local.sh"
cleanup() {
  "$rl" stop --run-dir "$run" > /dev/null 2>&1 || true
  rm -rf "$run"
}
trap cleanup EXIT
"$rl" start --domain "$domain" --build-dir "$build" --run-dir "$run" --services kinematics,planner \
  --profile delta.participant.loopback > /dev/null
export CYCLONEDDS_URI='<CycloneDDS><Domain><General><Interfaces><NetworkInterface name="lo" multicast="true"/></Interfaces></General></Domain></CycloneDDS>'
if ! "$build/tests/interop/cyclone_client" "$domain"; then
  rc=$?
  for f in "$run"/logs/*.log; do echo "---- $f" >&2; tail -n 20 "$f" >&2; done
  exit "$rc"
fi
