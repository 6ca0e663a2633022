#!/bin/sh
# run_check.sh ZMPCTL CHECKER SCENARIO OUT [--set K=V]...: run the scenario, then check its
# settled state.
set -eu
zmpctl=$1 checker=$2 scenario=$3 out=$4
shift 4
"$zmpctl" run "$scenario" --out "$out" "$@"
"$checker" "$out"
