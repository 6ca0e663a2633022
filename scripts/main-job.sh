#!/usr/bin/env bash
# The main job: install dependencies, build, and run the paper's scenarios on the default
# ODE backend, writing logs, summaries and figures under out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
zmpctl=build/bin/zmpctl
status=0
# Sec. II static balance: flat ground and a 0.2 rad slope, the same file.
$zmpctl run configs/scenarios/balance.json --out out/balance_flat || status=$?
$zmpctl run configs/scenarios/balance.json --set environment.slope_rad=0.2 --out out/balance_slope0.2 || status=$?
echo "main job: outputs under out/ (log.csv, summary.json, config.resolved.json per run)"
exit $status
