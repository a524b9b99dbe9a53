#!/usr/bin/env bash
# The recipes in cluster/ run as they are: on a private single-node Slurm cluster that the Slurm
# cases start on this machine (tests/cluster/slurm_cluster.sh), and with GNU parallel. Each
# checks its images against the same images rendered in one plain phong render, byte for byte.
# Usage: cluster_test.sh PHONG SOURCE_DIR CASE
# Exits 77 (skipped) if the packages (slurm-wlm and munge, or parallel) or root are missing,
# unless CI is set: CI installs them (setup.sh), so there a missing one is a failure.
set -u
phong=$1 src=$2 case=$3
. "$src/tests/cluster/slurm_cluster.sh"

work=$(mktemp -d /tmp/phong-cluster.XXXXXX)
cluster=""
cleanup() {
  local status=$?
  if [ -n "$cluster" ]; then slurm_cluster_stop || status=1; fi
  rm -rf "$work"
  exit $status
}
trap cleanup EXIT
trap 'exit 143' TERM INT  # so that the cluster is stopped on Ctrl-C or a kill too
fail() {
  echo "FAIL: $*"
  local f
  for f in "$work"/job-logs/*; do
    [ -f "$f" ] && { echo "---- job output $(basename "$f")"; cat "$f"; }
  done
  [ -z "$cluster" ] || slurm_cluster_logs
  exit 1
}
skip_unless() {  # skip_unless WHAT_IS_MISSING (empty: nothing is)
  [ -z "$1" ] && return 0
  [ -z "${CI:-}" ] || fail "CI lacks $1 (setup.sh installs slurm-wlm, munge and parallel)"
  echo "SKIP: needs $1"
  exit 77
}
start_cluster() {
  skip_unless "$(slurm_cluster_missing)"
  cluster=$work
  slurm_cluster_start "$work" || fail "the cluster did not start"
  mkdir -p "$work/job-logs" "$work/jobs"
}
# submit ARGS...: sbatch from $work/jobs (the jobs' folder), their output in $work/job-logs;
# prints the job id.
submit() {
  local id
  id=$(cd "$work/jobs" && sbatch --parsable --output="$work/job-logs/%x-%A_%a.out" "$@") || return 1
  echo "${id%%;*}"
}
# same_images DIR_A DIR_B COUNT: the same COUNT file names in both, each pair byte-identical.
same_images() {
  local a b f
  a=$(ls -A "$1") b=$(ls -A "$2")
  [ "$a" = "$b" ] || fail "the files differ: $1: $(tr '\n' ' ' <<<"$a"); $2: $(tr '\n' ' ' <<<"$b")"
  [ "$(wc -l <<<"$a")" -eq "$3" ] || fail "$(wc -l <<<"$a") images, expected $3: $(tr '\n' ' ' <<<"$a")"
  for f in $a; do cmp "$1/$f" "$2/$f" || fail "$f: the shard's image is not the unsharded one"; done
}

# The recipes run $work/phong: phong itself, after noting its arguments in $work/calls (so that the
# test can check which shard or strip each task was given). calls_of OPTION lists the values given
# to OPTION, sorted, and starts a new list.
cat >"$work/phong" <<EOF
#!/bin/sh
echo "\$*" >>"$work/calls"
exec "$phong" "\$@"
EOF
chmod +x "$work/phong"
calls_of() { grep -o -e "$1 [^ ]*" "$work/calls" | sort; mv "$work/calls" "$work/calls.old"; }

# A batch of 6 images: 3 scenes in the order given, each at 2 sizes.
batch=("$src/scenes/01-ambient.json" "$src/scenes/05-all-terms.json" "$src/scenes/showcase.json"
  --size 64x48 --size 37x23)
render_reference() {  # the batch in one plain render, into DIR
  mkdir -p "$1"
  "$phong" render "${batch[@]}" -o "$1/{scene}-{width}x{height}.png" --threads 2 --quiet || fail "reference render: exit $?"
}

case $case in
  slurm_array_shards)
    # 4 tasks for 6 images: tasks 0 and 1 get two images each, tasks 2 and 3 one each.
    start_cluster
    render_reference "$work/reference"
    job=$(PHONG=$work/phong PHONG_OUT=$work/renders submit --array=0-3 "$src/cluster/slurm-shards.sbatch" "${batch[@]}") ||
      fail "sbatch: exit $?"
    slurm_job_wait "$job" 120 || fail "job array $job"
    same_images "$work/reference" "$work/renders" 6
    [ "$(calls_of --shard)" = "$(printf -- '--shard %s/4\n' 0 1 2 3)" ] || fail "shards: $(cat "$work/calls.old")"
    # The recipe refuses an array whose ids are not 0 … N-1 (--shard would skip images).
    job=$(PHONG=$work/phong PHONG_OUT=$work/wrong submit --array=1-2 "$src/cluster/slurm-shards.sbatch" "${batch[@]}") ||
      fail "sbatch: exit $?"
    if slurm_job_wait "$job" 120 >/dev/null 2>&1; then fail "an array 1-2 was accepted"; fi
    grep -q "the array must be 0-1, not 1-2" "$work"/job-logs/phong-shards-"$job"_1.out || fail "no message for the array 1-2"
    [ ! -e "$work/wrong" ] || fail "the array 1-2 wrote $(ls -A "$work/wrong")"
    ;;
  slurm_array_tiles)
    # 3 strips of a 160×101 image (rows 0-32, 33-66, 67-100), then the dependent merge job; the
    # merged EXR is the whole image rendered straight to EXR, byte for byte.
    start_cluster
    "$phong" render "$src/scenes/showcase.json" --size 160x101 -o "$work/whole.exr" --threads 2 --quiet ||
      fail "whole render: exit $?"
    job=$(cd "$work/jobs" && PHONG=$work/phong SBATCH_OUTPUT="$work/job-logs/%x-%A_%a.out" \
      "$src/cluster/slurm-tiles.sh" 3 "$src/scenes/showcase.json" 160x101 "$work/merged.exr") ||
      fail "slurm-tiles.sh: exit $?"
    slurm_job_wait "$job" 120 || fail "merge job $job"
    [ "$(calls_of --crop)" = "$(printf -- '--crop %s\n' 0,0,160,33 0,33,160,67 0,67,160,101)" ] ||
      fail "strips: $(cat "$work/calls.old")"
    [ "$(ls "$work/merged.exr.tiles")" = "$(printf 'strip-%s-of-3.exr\n' 0 1 2)" ] ||
      fail "strips: $(ls "$work/merged.exr.tiles")"
    cmp "$work/whole.exr" "$work/merged.exr" || fail "the merged image is not the whole render"
    # The same strips merged into a PNG are the whole image rendered straight to PNG.
    "$phong" render "$src/scenes/showcase.json" --size 160x101 -o "$work/whole.png" --threads 2 --quiet ||
      fail "whole render to PNG: exit $?"
    "$phong" merge "$work"/merged.exr.tiles/strip-{0,1,2}-of-3.exr -o "$work/merged.png" || fail "merge to PNG: exit $?"
    cmp "$work/whole.png" "$work/merged.png" || fail "the merged PNG is not the whole render"
    ;;
  slurm_failed_strip_cancels_merge)
    # A strip that fails (no such scene) leaves the merge job's dependency unsatisfiable: Slurm
    # cancels it (--kill-on-invalid-dep in slurm-merge.sbatch) rather than keeping it pending.
    start_cluster
    job=$(cd "$work/jobs" && PHONG=$work/phong SBATCH_OUTPUT="$work/job-logs/%x-%A_%a.out" \
      "$src/cluster/slurm-tiles.sh" 2 "$work/no-such-scene.json" 64x48 "$work/merged.exr") ||
      fail "slurm-tiles.sh: exit $?"
    if slurm_job_wait "$job" 120 >"$work/wait.log" 2>&1; then fail "the merge job completed"; fi
    grep -q "JobState=CANCELLED Reason=DependencyNeverSatisfied" "$work/wait.log" ||
      fail "the merge job was not cancelled for its dependency: $(cat "$work/wait.log")"
    [ ! -e "$work/merged.exr" ] || fail "merged.exr was written"
    ;;
  parallel_shards)
    skip_unless "$(command -v parallel >/dev/null || echo parallel)"
    render_reference "$work/reference"
    # 4 shards (2, 2, 1 and 1 images) and 7 (the last one gets none: it exits 0, writes nothing).
    for n in 4 7; do
      PHONG=$work/phong PHONG_OUT=$work/renders-$n PHONG_JOBS=2 "$src/cluster/parallel-shards.sh" "$n" "${batch[@]}" ||
        fail "parallel-shards.sh $n: exit $?"
      same_images "$work/reference" "$work/renders-$n" 6
      [ "$(calls_of --shard)" = "$(for i in $(seq 0 $((n - 1))); do echo "--shard $i/$n"; done)" ] ||
        fail "shards: $(cat "$work/calls.old")"
    done
    # A failing shard makes the recipe fail.
    if PHONG=$work/phong PHONG_OUT=$work/bad "$src/cluster/parallel-shards.sh" 2 "$work/no-such-scene.json" 2>/dev/null; then
      fail "a missing scene did not fail"
    fi
    ;;
  *)
    fail "unknown case $case"
    ;;
esac
