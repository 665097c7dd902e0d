#!/bin/bash
# The whole `bench --preset full` sweep as a Slurm job array: task K runs
# shard K of N on its own node. Submit both steps with bench/sweeps/slurm-submit.sh
# (the merge waits for every task: --dependency=afterok).
#SBATCH --job-name=shadelab-bench
#SBATCH --array=1-8
#SBATCH --nodes=1
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --exclusive
#SBATCH --time=02:00:00
#SBATCH --output=bench-full/slurm-%A_%a.log
set -euo pipefail
N=${SLURM_ARRAY_TASK_COUNT:-8}
shadelab bench --preset full --threads 1 --quiet \
  --shard "${SLURM_ARRAY_TASK_ID}/${N}" --out "bench-full/shard-${SLURM_ARRAY_TASK_ID}"
