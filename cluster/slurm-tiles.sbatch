#!/usr/bin/env bash
# One large phong image on a Slurm job array: task I of N renders the horizontal strip of rows
# [I*HEIGHT/N, (I+1)*HEIGHT/N) (integer division) with phong render --crop, as an OpenEXR tile.
# cluster/slurm-merge.sbatch then joins the N tiles; cluster/slurm-tiles.sh submits both.
#
#   sbatch --array=0-7 cluster/slurm-tiles.sbatch scenes/showcase.json 7680x4320 tiles
#
# Arguments: SCENE WIDTHxHEIGHT TILE_FOLDER [phong render options (not -o, --size, --crop or
# --threads)]. Task I writes TILE_FOLDER/strip-I-of-N.exr. The array must be 0-(N-1), N at most
# HEIGHT; each task uses --cpus-per-task threads (1 unless given).
# Environment: PHONG  phong executable (default: phong, from PATH)
#SBATCH --job-name=phong-tiles
#SBATCH --output=phong-tiles-%A_%a.out
set -euo pipefail

phong=${PHONG:-phong}
[ $# -ge 3 ] || { echo "usage: sbatch --array=0-(N-1) slurm-tiles.sbatch SCENE WIDTHxHEIGHT TILE_FOLDER [phong render options]" >&2; exit 1; }
scene=$1 size=$2 tiles=$3
shift 3
[[ $size =~ ^([1-9][0-9]*)x([1-9][0-9]*)$ ]] || { echo "slurm-tiles.sbatch: size '$size' is not WIDTHxHEIGHT" >&2; exit 1; }
width=${BASH_REMATCH[1]} height=${BASH_REMATCH[2]}
[ -n "${SLURM_ARRAY_TASK_ID:-}" ] || { echo "slurm-tiles.sbatch: not a task of a job array (sbatch --array=0-(N-1))" >&2; exit 1; }
i=$SLURM_ARRAY_TASK_ID n=$SLURM_ARRAY_TASK_COUNT
if [ "$SLURM_ARRAY_TASK_MIN" -ne 0 ] || [ "$SLURM_ARRAY_TASK_MAX" -ne $((n - 1)) ]; then
  echo "slurm-tiles.sbatch: the array must be 0-$((n - 1)), not $SLURM_ARRAY_TASK_MIN-$SLURM_ARRAY_TASK_MAX with gaps or a step" >&2
  exit 1
fi
[ "$n" -le "$height" ] || { echo "slurm-tiles.sbatch: $n strips for $height rows: some would be empty" >&2; exit 1; }

y0=$((i * height / n)) y1=$(((i + 1) * height / n))
mkdir -p "$tiles"
exec "$phong" render "$scene" "$@" --size "$size" --crop "0,$y0,$width,$y1" -o "$tiles/strip-$i-of-$n.exr" \
  --threads "${SLURM_CPUS_PER_TASK:-1}"
