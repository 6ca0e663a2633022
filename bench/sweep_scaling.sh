#!/usr/bin/env bash
# Sweep throughput on this machine (a benchmark, not a test: docs/results.md "Sweep throughput" quotes its output).
#   bash bench/sweep_scaling.sh [BUILD_DIR] [RUNS] [DURATION_S]
# 1. RUNS runs of balance.json (DURATION_S simulated seconds each, ODE) with --jobs 1 and --jobs 2:
#    throughput (runs/s) and the ratio.
# 2. The same under `mpirun -np 2 zmpctl-sweep-mpi`, against --jobs 2 (skipped without the MPI build).
# 3. The fixed cost of one run (process start, plugin loading, model build, outputs): RUNS runs of
#    0.01 s, --jobs 1, wall time per run.
# 4. The master's hand-out rate: zmpctl-sweep-mpi --handout-benchmark N, runs that do nothing, so
#    the time is rank 0's hand-out, gathering and row formatting alone.
# The machine's other load is not controlled: run it on an idle machine, and more than once.
set -euo pipefail
BUILD=${1:-build}
RUNS=${2:-16}
DUR=${3:-1.0}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
ZMPCTL=$BUILD/bin/zmpctl
MPI_BIN=$BUILD/bin/zmpctl-sweep-mpi
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
spec() {  # spec(file, duration_s, runs)
  cat >"$1" <<JSON
{"description": "bench/sweep_scaling.sh", "scenario": "$ROOT/configs/scenarios/balance.json", "backends": ["ode"],
 "set": {"run.duration_s": $2},
 "grid": {"environment.slope_rad": {"from": -0.1, "to": 0.1, "n": $3}}, "seed": 1}
JSON
}
timed() {  # timed(label, command...): prints the wall time in seconds
  local t0 t1
  t0=$(date +%s.%N)
  "${@:2}" >"$TMP/$1.log" 2>&1 || { echo "bench: $1 failed, see below"; cat "$TMP/$1.log"; exit 1; }
  t1=$(date +%s.%N)
  echo "$t1 - $t0" | bc -l
}
spec "$TMP/load.json" "$DUR" "$RUNS"
spec "$TMP/fixed.json" 0.01 "$RUNS"
echo "sweep_scaling: $RUNS runs of balance.json, ${DUR} s simulated each, ODE; $(nproc) cores"
t1=$(timed jobs1 "$ZMPCTL" sweep "$TMP/load.json" --jobs 1 --out "$TMP/j1")
t2=$(timed jobs2 "$ZMPCTL" sweep "$TMP/load.json" --jobs 2 --out "$TMP/j2")
printf '  --jobs 1: %.2f s, %.3f runs/s\n' "$t1" "$(echo "$RUNS / $t1" | bc -l)"
printf '  --jobs 2: %.2f s, %.3f runs/s, speed-up %.2fx\n' "$t2" "$(echo "$RUNS / $t2" | bc -l)" "$(echo "$t1 / $t2" | bc -l)"
if [ -x "$MPI_BIN" ] && command -v mpirun >/dev/null; then
  tm=$(OMPI_MCA_btl_vader_single_copy_mechanism=none timed mpi2 mpirun --oversubscribe --allow-run-as-root -np 2 "$MPI_BIN" "$TMP/load.json" --out "$TMP/m2")
  printf '  mpirun -np 2: %.2f s, %.3f runs/s, %.1f %% of --jobs 2 throughput\n' "$tm" "$(echo "$RUNS / $tm" | bc -l)" "$(echo "100 * $t2 / $tm" | bc -l)"
else
  echo "  mpirun -np 2: skipped (no $MPI_BIN or no mpirun)"
fi
tf=$(timed fixed "$ZMPCTL" sweep "$TMP/fixed.json" --jobs 1 --out "$TMP/f1")
printf '  fixed cost of one run (0.01 s scenario, --jobs 1): %.1f ms per run\n' "$(echo "1000 * $tf / $RUNS" | bc -l)"
if [ -x "$MPI_BIN" ] && command -v mpirun >/dev/null; then
  OMPI_MCA_btl_vader_single_copy_mechanism=none mpirun --oversubscribe --allow-run-as-root -np 2 "$MPI_BIN" \
    "$TMP/fixed.json" --handout-benchmark 20000 2>&1 | sed 's/^/  /'
fi
