#!/usr/bin/env bash
# A batch of phong images as N shards run by GNU parallel on this machine: shard I renders the
# images k of the batch with k % N == I (phong render --shard I/N), all into one output folder.
#
#   cluster/parallel-shards.sh 4 scenes/*.json --size 640x480 --size 1920x1080
#
# Arguments: N, then phong render's scenes and options (not -o, --shard or --threads).
# Environment:
#   PHONG          phong executable (default: phong, from PATH)
#   PHONG_OUT      output folder (default: renders)
#   PHONG_PATTERN  file name pattern (default: {scene}-{width}x{height}.png)
#   PHONG_THREADS  render threads of each shard (default: 1)
#   PHONG_JOBS     shards run at once (default: the number of CPUs)
# The first shard that fails stops the others (parallel --halt now,fail=1) and the exit status is
# not 0. GNU parallel replaces {}, {.}, {/} and the like in every argument: scene paths and the
# pattern must not contain them ({scene}, {width}, {height} and {samples} are left alone).
set -euo pipefail

[ $# -ge 2 ] || { echo "usage: $0 N SCENE... [phong render options]" >&2; exit 1; }
n=$1
shift
[[ $n =~ ^[1-9][0-9]*$ ]] || { echo "$0: N '$n' is not a positive number" >&2; exit 1; }
phong=${PHONG:-phong}
out=${PHONG_OUT:-renders}
pattern=${PHONG_PATTERN:-'{scene}-{width}x{height}.png'}
mkdir -p "$out"
parallel --halt now,fail=1 --jobs "${PHONG_JOBS:-$(nproc)}" -q \
  "$phong" render "$@" -o "$out/$pattern" --shard "{}/$n" --threads "${PHONG_THREADS:-1}" ::: $(seq 0 $((n - 1)))
