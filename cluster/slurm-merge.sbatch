#!/usr/bin/env bash
# Joins the N strips that cluster/slurm-tiles.sbatch rendered into one image (phong merge, which
# fails on a missing, overlapping or mismatched tile). Submit it to run after the array:
#
#   sbatch --dependency=afterok:ARRAY_JOB_ID cluster/slurm-merge.sbatch tiles 8 huge.png
#
# Arguments: TILE_FOLDER N OUT (any image format phong writes, by extension; .exr and .png are
# byte for byte what rendering the whole image straight to that file gives). If a task of the
# array fails, Slurm cancels this job (--kill-on-invalid-dep) instead of leaving it pending.
# Environment: PHONG  phong executable (default: phong, from PATH)
#SBATCH --job-name=phong-merge
#SBATCH --output=phong-merge-%j.out
#SBATCH --kill-on-invalid-dep=yes
set -euo pipefail

phong=${PHONG:-phong}
[ $# -eq 3 ] || { echo "usage: sbatch --dependency=afterok:JOB slurm-merge.sbatch TILE_FOLDER N OUT" >&2; exit 1; }
tiles=$1 n=$2 out=$3
[[ $n =~ ^[1-9][0-9]*$ ]] || { echo "slurm-merge.sbatch: N '$n' is not a positive number" >&2; exit 1; }
strips=()
for ((i = 0; i < n; i++)); do strips+=("$tiles/strip-$i-of-$n.exr"); done
exec "$phong" merge "${strips[@]}" -o "$out"
