#!/bin/sh
# run_check.sh ZMPCTL CHECKER SCENARIO OUT: run the scenario, then check its settled state.
set -eu
"$1" run "$3" --out "$4"
"$2" "$4"
