#!/usr/bin/env bash
# Wall time of one batch of bundled scenes rendered whole and in shards, directly, with GNU
# parallel (cluster/parallel-shards.sh) and on a private single-node Slurm cluster
# (cluster/slurm-shards.sbatch on tests/cluster/slurm_cluster.sh), and Slurm's own time for a
# trivial job. Median of RUNS runs each (wall and span separately); the figures are in
# docs/cluster.md.
# Usage: bench/cluster_scaling.sh PHONG [RUNS] [SIZE]   (as root, with slurm-wlm, munge, parallel)
set -euo pipefail
phong=$(realpath "$1") runs=${2:-3} size=${3:-640x480}
src=$(cd "$(dirname "$0")/.." && pwd)
. "$src/tests/cluster/slurm_cluster.sh"
lacking=$(slurm_cluster_missing)
[ -z "$lacking" ] || { echo "needs $lacking" >&2; exit 1; }

work=$(mktemp -d /tmp/phong-cluster-bench.XXXXXX)
trap 'st=$?; slurm_cluster_stop || st=1; rm -rf "$work"; exit $st' EXIT
slurm_cluster_start "$work"
mkdir "$work/jobs"

scenes=()
for s in 01-ambient 02-diffuse 03-ambient-diffuse 04-specular 05-all-terms 07-several-lights \
  08-cylinder-cone-disc showcase; do scenes+=("$src/scenes/$s.json"); done
batch=("${scenes[@]}" --size "$size" --quiet)

now() { date +%s.%N; }
# median CMD...: runs CMD RUNS times (a fresh output folder each time), prints the median seconds.
median() {
  local i t0 times=()
  for ((i = 0; i < runs; i++)); do
    rm -rf "$work/out"
    mkdir "$work/out"
    t0=$(now)
    "$@" >/dev/null
    times+=("$(echo "$(now) - $t0" | bc)")
  done
  printf '%s\n' "${times[@]}" | sort -n | sed -n "$(((runs + 1) / 2))p"
}
direct() { "$phong" render "${batch[@]}" -o "$work/out/{scene}.png" --threads "$1"; }
gnu_parallel() { PHONG=$phong PHONG_OUT=$work/out PHONG_PATTERN='{scene}.png' "$src/cluster/parallel-shards.sh" 2 "${batch[@]}"; }
# slurm_wall SBATCH_ARGS...: from sbatch to every task seen finished (squeue polled every 0.2 s).
slurm_wall() {
  local job
  job=$(cd "$work/jobs" && sbatch --parsable --output=/dev/null "$@")
  slurm_job_wait "${job%%;*}" 600
}
# The Slurm tasks run $work/phong-timed, which notes when each phong process starts and ends, so
# that the time from the first start to the last end (the render's span) can be told apart from
# Slurm's own time before, between and after.
cat >"$work/phong-timed" <<EOF
#!/bin/sh
start=\$(date +%s.%N)
"$phong" "\$@"
status=\$?
echo "\$start \$(date +%s.%N)" >>"$work/spans"
exit \$status
EOF
chmod +x "$work/phong-timed"
slurm_shards() {
  PHONG=$work/phong-timed PHONG_OUT=$work/out PHONG_PATTERN='{scene}.png' \
    slurm_wall "$@" "$src/cluster/slurm-shards.sbatch" "${batch[@]}"
}
# median_span SBATCH_ARGS...: like median slurm_shards, and also prints the median span.
median_span() {
  local wall
  rm -f "$work/spans.all"
  wall=$(median slurm_shards_span "$@")
  sort -n "$work/spans.all" | sed -n "$(((runs + 1) / 2))p" | sed "s/^/$wall /"
}
slurm_shards_span() {
  rm -f "$work/spans"
  slurm_shards "$@"
  awk 'NR == 1 || $1 < s { s = $1 } NR == 1 || $2 > e { e = $2 } END { print e - s }' "$work/spans" >>"$work/spans.all"
}

echo "load before: $(cut -d ' ' -f 1-3 /proc/loadavg); $(nproc) CPUs; ${#scenes[@]} scenes at $size; median of $runs"
t1=$(median direct 1)
printf '%-52s %7.2f s\n' "one process, --threads 1" "$t1"
t2=$(median direct 2)
printf '%-52s %7.2f s  (%.2f x)\n' "one process, --threads 2" "$t2" "$(echo "$t1 / $t2" | bc -l)"
tp=$(median gnu_parallel)
printf '%-52s %7.2f s  (%.2f x)\n' "GNU parallel, 2 shards x --threads 1" "$tp" "$(echo "$t1 / $tp" | bc -l)"
# Slurm: submit to done (wall), and the span of the phong processes in it.
read -r ts1 sp1 < <(median_span --array=0-0 --cpus-per-task=2)
printf '%-52s %7.2f s  (%.2f x); phong itself %.2f s (%.2f x)\n' "Slurm, 1 task, --cpus-per-task=2 (--threads 2)" \
  "$ts1" "$(echo "$t1 / $ts1" | bc -l)" "$sp1" "$(echo "$t1 / $sp1" | bc -l)"
read -r ts2 sp2 < <(median_span --array=0-1)
printf '%-52s %7.2f s  (%.2f x); phong itself %.2f s (%.2f x)\n' "Slurm, array of 2 tasks x --threads 1" \
  "$ts2" "$(echo "$t1 / $ts2" | bc -l)" "$sp2" "$(echo "$t1 / $sp2" | bc -l)"
tt=$(median slurm_wall --wrap true)
printf '%-52s %7.2f s\n' "Slurm, one trivial job (true), submit to done" "$tt"
ta=$(median slurm_wall --array=0-1 --wrap true)
printf '%-52s %7.2f s\n' "Slurm, array of 2 trivial tasks, submit to done" "$ta"
echo "load after: $(cut -d ' ' -f 1-3 /proc/loadavg)"
