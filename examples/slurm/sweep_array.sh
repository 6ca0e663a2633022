#!/usr/bin/env bash
# A zmpctl sweep as a Slurm job array: task i of N runs `zmpctl sweep --shard i/N`, the runs whose
# index is i modulo N (the run ids and indices are deterministic: every task expands the same
# plan); a last job, dependent on the array, merges the shards (docs/sweep_shards.md).
#
#   sbatch --export=ALL,SPEC=configs/sweeps/stepping_robustness.json examples/slurm/sweep_array.sh
#   sbatch --dependency=afterok:<array job id> --wrap \
#     "zmpctl sweep-merge out/shards/$(basename "$SPEC" .json)/shard-* --out out/sweep-$(basename "$SPEC" .json)"
#
# N is the array's size: keep --array=0-(N-1) and SHARDS=N in step. A task that was cut short
# goes on where it stopped with the same command and --resume.
#SBATCH --job-name=zmpctl-sweep
#SBATCH --array=0-7
#SBATCH --cpus-per-task=4
#SBATCH --time=02:00:00
#SBATCH --output=zmpctl-sweep-%A_%a.out
set -euo pipefail
SPEC="${SPEC:?set SPEC to the sweep spec}"
SHARDS="${SHARDS:-8}"
name="$(basename "$SPEC" .json)"
out="out/shards/$name/shard-$SLURM_ARRAY_TASK_ID"
resume=()
if [ -f "$out/results.csv" ]; then resume=(--resume); fi
exec zmpctl sweep "$SPEC" --shard "$SLURM_ARRAY_TASK_ID/$SHARDS" --jobs "${SLURM_CPUS_PER_TASK:-1}" \
  --out "$out" "${resume[@]}"
