#!/usr/bin/env bash
# Installs the Debian 12 packages zmpctl needs to build, test and plot (run as root, or
# with sudo available). Idempotent: packages already present are skipped by apt.
# Then the viewer's charting library from the npm registry, pinned by core/view/web/package-lock.json
# (`npm ci`; the build embeds it into zmpctl). chromium runs the viewer's browser tests headless.
# Not needed by the build: python3-scipy, for regenerating tests/data/reference with tools/reference/.
set -euo pipefail
packages=(
  build-essential cmake pkg-config
  libeigen3-dev libode-dev libboost-dev nlohmann-json3-dev doctest-dev
  libcli11-dev libvalijson-dev libbenchmark-dev gnuplot-nox libsimbody-dev
  libmujoco-dev libqhull-dev libgl-dev
  clang libclang-rt-14-dev clang-format
  nodejs chromium
  libopenmpi-dev openmpi-bin libboost-mpi-dev
  libzstd-dev
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
else
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  echo "install-deps: installing ${missing[*]}"
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
# Debian's nodejs comes without npm (its own package); NodeSource's nodejs carries it.
if ! command -v npm > /dev/null; then
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends npm
fi
web="$(dirname "$0")/../core/view/web"
if [ ! -f "$web/node_modules/uplot/dist/uPlot.iife.min.js" ]; then
  echo "install-deps: npm ci in core/view/web (uPlot, pinned by package-lock.json)"
  (cd "$web" && npm ci --no-audit --no-fund)
else
  echo "install-deps: uPlot present in core/view/web/node_modules"
fi
# The independent MCAP reader of the e2e tests (@mcap/core, @mcap/support's zstd decoder, a
# WebAssembly build shipped inside the npm package), pinned by tests/mcap_reader/package-lock.json.
reader="$(dirname "$0")/../tests/mcap_reader"
if [ ! -f "$reader/node_modules/@mcap/core/package.json" ] || [ ! -f "$reader/node_modules/@mcap/support/package.json" ]; then
  echo "install-deps: npm ci in tests/mcap_reader (@mcap/core, @mcap/support, pinned by package-lock.json)"
  (cd "$reader" && npm ci --no-audit --no-fund --ignore-scripts)
else
  echo "install-deps: @mcap/core present in tests/mcap_reader/node_modules"
fi
