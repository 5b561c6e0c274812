#!/usr/bin/env bash
# Installs the Debian packages this project needs. Idempotent: safe to run any number of times.
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  libeigen3-dev libyaml-cpp-dev libgtest-dev libgmock-dev libbenchmark-dev
  libnlopt-cxx-dev libpagmo-dev gnuplot-nox iproute2 procps python3
  openssl
  cyclonedds-dev cyclonedds-tools clang
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
