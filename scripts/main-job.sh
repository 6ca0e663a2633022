#!/usr/bin/env bash
# The main job: install dependencies, build, and run the paper's scenarios on the default
# ODE backend, writing logs, summaries and figures under out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
zmpctl=build/bin/zmpctl
status=0
# Sec. IV in-place lateral stepping: flat ground and a 0.2 rad slope, the same file.
$zmpctl run configs/scenarios/stepping.json --out out/stepping_flat || status=$?
$zmpctl run configs/scenarios/stepping.json --set environment.slope_rad=0.2 --out out/stepping_slope0.2 || status=$?
# Fig. 4 (a)(b)(c) and Fig. 6 (c): CoP with reference and single support shaded, CoM x, phi.
$zmpctl plot out/stepping_flat out/stepping_slope0.2 --out out/figures --title "in-place lateral stepping" || status=$?
# The same two runs in one self-contained page: the robots animated (flat and tilted), the plots synchronised.
$zmpctl view out/stepping_flat out/stepping_slope0.2 --out out/view.html || status=$?
# Sec. II static balance on one foot: flat ground and a 0.2 rad slope.
$zmpctl run configs/scenarios/balance.json --out out/balance_flat || status=$?
$zmpctl run configs/scenarios/balance.json --set environment.slope_rad=0.2 --out out/balance_slope0.2 || status=$?
$zmpctl plot out/balance_flat out/balance_slope0.2 --out out/figures/balance --title "static balance" || status=$?
echo "main job: logs, summaries and resolved configs under out/<run>/, figures under out/figures/, the viewer in out/view.html"
exit $status
