#!/bin/sh
# The whole `bench --preset full` sweep fanned out with GNU parallel over the
# hosts of a --sshlogin file (or this machine's cores), then merged.
#   N      number of shards (default 8)
#   HOSTS  a GNU parallel --sshloginfile ("" = run locally, one shard at a time)
#   OUT    results folder shared by the hosts (default bench-full)
#   GRID   the bench flags of the sweep (default: --preset full --threads 1)
# Every host needs the same shadelab build on its PATH and OUT on a shared
# file system (or collect the shard folders with rsync before merging).
set -eu
N=${N:-8}
OUT=${OUT:-bench-full}
GRID=${GRID:---preset full --threads 1}
mkdir -p "$OUT"
if [ -n "${HOSTS:-}" ]; then
  where="--sshloginfile $HOSTS --workdir $PWD"
else
  where="-j1"  # one shard at a time: shards running side by side on one machine time each other's load
fi
# shellcheck disable=SC2086
seq 1 "$N" | parallel $where --halt now,fail=1 --joblog "$OUT/joblog" \
  shadelab bench $GRID --quiet --shard {}/"$N" --out "$OUT/shard-{}"
shadelab bench merge "$OUT"/shard-* --out "$OUT/merged"
