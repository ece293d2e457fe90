#!/usr/bin/env bash
# Installs slipguard's build, test and plot dependencies from Debian (idempotent: apt-get runs
# only when a package is missing). Needs root or sudo. gpsbabel is the independent reader the
# tests check `slipguard export` (KML, GPX, NMEA) against; slurm-wlm and munge run the one-node
# cluster of the campaign tests (the test starts and stops the daemons itself).
set -euo pipefail

PACKAGES=(
  build-essential cmake g++ clang libclang-rt-14-dev
  libceres-dev libeigen3-dev libsuitesparse-dev libgeographiclib-dev
  libyaml-cpp-dev libcli11-dev libgtest-dev libbenchmark-dev libarchive-dev
  rtklib gpsbabel python3 python3-numpy python3-matplotlib
  slurm-wlm munge
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
