#!/usr/bin/env bash
# Submits one large phong image as N strips (cluster/slurm-tiles.sbatch, a job array) and the
# merge that runs once every strip is done (cluster/slurm-merge.sbatch, afterok). Prints the
# merge job's id on standard output.
#
#   cluster/slurm-tiles.sh 8 scenes/showcase.json 7680x4320 huge.png [phong render options]
#
# The strips go to OUT.tiles/ (an existing one is reused: its strips are overwritten). sbatch
# options for both jobs can be given in its SBATCH_* environment variables (SBATCH_PARTITION,
# SBATCH_ACCOUNT, ...); PHONG names the phong executable (default: phong, from PATH).
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
[ $# -ge 4 ] || { echo "usage: $0 N SCENE WIDTHxHEIGHT OUT [phong render options]" >&2; exit 1; }
n=$1 scene=$2 size=$3 out=$4
shift 4
[[ $n =~ ^[1-9][0-9]*$ ]] || { echo "$0: N '$n' is not a positive number" >&2; exit 1; }

array=$(sbatch --parsable --array="0-$((n - 1))" "$here/slurm-tiles.sbatch" "$scene" "$size" "$out.tiles" "$@")
array=${array%%;*}  # --parsable prints JOBID or JOBID;CLUSTER
merge=$(sbatch --parsable --dependency="afterok:$array" "$here/slurm-merge.sbatch" "$out.tiles" "$n" "$out")
merge=${merge%%;*}
echo "strips: job array $array ($n tasks); merge: job $merge" >&2
echo "$merge"
