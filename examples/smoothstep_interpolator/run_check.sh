#!/bin/sh
# run_check.sh ZMPCTL CHECKER SCENARIO OUT: the weight shift with its CoP reference drawn by
# smoothstep (to 50 mm in 5 s after 1 s), 8 s of it, then the check of the logged reference.
set -eu
ref=/phases/shift/laws/shift/references/cop
"$1" run "$3" --out "$4" --set run.duration_s=8 --set run.log_every=10 \
  --set "phases.shift.laws.shift.references.cop.plugin=smoothstep" \
  --set 'phases.shift.laws.shift.references.cop.params={"to": 0.05, "duration_s": 5.0, "delay_s": 1.0}'
"$2" "$4" 0.05 5.0 1.0
