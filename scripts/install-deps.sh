#!/usr/bin/env bash
# Installs the Debian 12 packages zmpctl needs to build, test and plot (run as root, or
# with sudo available). Idempotent: packages already present are skipped by apt.
# Not needed by the build: python3-scipy, for regenerating tests/data/reference with tools/reference/.
set -euo pipefail
packages=(
  build-essential cmake pkg-config
  libeigen3-dev libode-dev libboost-dev nlohmann-json3-dev doctest-dev
  libcli11-dev libvalijson-dev libbenchmark-dev gnuplot-nox libsimbody-dev
  libmujoco-dev libqhull-dev libgl-dev
  clang libclang-rt-14-dev clang-format
  libopenmpi-dev openmpi-bin libboost-mpi-dev
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -q
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
