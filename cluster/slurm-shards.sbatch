#!/usr/bin/env bash
# A batch of phong images on a Slurm job array: task I of N renders the images k of the batch
# with k % N == I (phong render --shard I/N), each into the same output folder.
#
#   sbatch --array=0-3 cluster/slurm-shards.sbatch scenes/*.json --size 640x480 --size 1920x1080
#
# The arguments are phong render's scenes and options (not -o, --shard or --threads). The array
# must be 0-(N-1) (any %limit is fine); each task uses --cpus-per-task threads (1 unless given).
# Environment (sbatch passes the submitter's on):
#   PHONG          phong executable (default: phong, from PATH)
#   PHONG_OUT      output folder, relative to the folder sbatch ran in (default: renders)
#   PHONG_PATTERN  file name pattern (default: {scene}-{width}x{height}.png)
#SBATCH --job-name=phong-shards
#SBATCH --output=phong-shards-%A_%a.out
set -euo pipefail

phong=${PHONG:-phong}
out=${PHONG_OUT:-renders}
pattern=${PHONG_PATTERN:-'{scene}-{width}x{height}.png'}
[ $# -gt 0 ] || { echo "usage: sbatch --array=0-(N-1) slurm-shards.sbatch SCENE... [phong render options]" >&2; exit 1; }
[ -n "${SLURM_ARRAY_TASK_ID:-}" ] || { echo "slurm-shards.sbatch: not a task of a job array (sbatch --array=0-(N-1))" >&2; exit 1; }
# --shard I/N needs the task ids to be exactly 0 … N-1.
if [ "$SLURM_ARRAY_TASK_MIN" -ne 0 ] || [ "$SLURM_ARRAY_TASK_MAX" -ne $((SLURM_ARRAY_TASK_COUNT - 1)) ]; then
  echo "slurm-shards.sbatch: the array must be 0-$((SLURM_ARRAY_TASK_COUNT - 1)), not $SLURM_ARRAY_TASK_MIN-$SLURM_ARRAY_TASK_MAX with gaps or a step" >&2
  exit 1
fi

mkdir -p "$out"
exec "$phong" render "$@" -o "$out/$pattern" --shard "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT" \
  --threads "${SLURM_CPUS_PER_TASK:-1}"
