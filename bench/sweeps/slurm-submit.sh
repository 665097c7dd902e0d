#!/bin/sh
# Submits the job array of bench/sweeps/slurm.sbatch and a merge that runs
# once every task has succeeded.
set -eu
mkdir -p bench-full
array=$(sbatch --parsable bench/sweeps/slurm.sbatch)
sbatch --dependency="afterok:${array}" --job-name=shadelab-merge --output=bench-full/merge.log \
  --wrap="shadelab bench merge bench-full/shard-* --out bench-full/merged"
echo "submitted array ${array} and its merge"
