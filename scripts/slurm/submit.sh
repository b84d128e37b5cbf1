#!/usr/bin/env bash
# Runs a chaingrasp experiment on a Slurm cluster: a job array of SHARDS tasks, one shard each,
# then a merge job that starts when every task has succeeded.
#
#   submit.sh EXP.yaml OUT SHARDS [sbatch options...]
#
# Task K runs `chaingrasp experiment EXP.yaml --out OUT/shards/K --shard K/SHARDS --resume
# --jobs $SLURM_CPUS_PER_TASK`; the merge job runs `chaingrasp merge OUT/shards/* --out
# OUT/merged`. Logs go to OUT/logs/. The sbatch options (--partition, --time, --cpus-per-task,
# --account, ...) are given to both jobs; the merge job takes one CPU.
#
# Prints the array job's id, then the merge job's id, one per line on stdout (what they are on
# stderr), so `merge=$(submit.sh ... | tail -n 1)` is the job to wait for.
#
# chaingrasp is taken from PATH, or from $CHAINGRASP when it is set. Tasks are requeued when their
# node fails and append to their log; --resume makes a requeued task skip the runs it finished.
# A task that fails (exit 2: bad input; exit 1: a run broke the region guarantee or hull and LP
# disagreed) cancels the merge job; the shards that finished can still be merged by hand.
set -euo pipefail

prog=submit.sh
die() {
  echo "$prog: $*" >&2
  exit 2
}

(($# >= 3)) || die "usage: $prog EXP.yaml OUT SHARDS [sbatch options...]"
exp=$1 out=$2 shards=$3
shift 3
[[ $shards =~ ^[1-9][0-9]*$ ]] || die "SHARDS '$shards': expected a positive whole number"
[[ -f $exp ]] || die "$exp: no such experiment file"
bin=${CHAINGRASP:-chaingrasp}
bin_path=$(command -v -- "$bin") || die "'$bin' not found: put chaingrasp on PATH or set CHAINGRASP"
command -v sbatch >/dev/null || die "sbatch not found: not a Slurm host (for a local one: local-cluster.sh start)"

# Absolute paths, so the jobs do not depend on the folder they start in.
abs() {
  local dir
  dir=$(cd -- "$(dirname -- "$1")" && pwd) && printf '%s/%s\n' "$dir" "$(basename -- "$1")"
}
[[ $bin_path == /* ]] || bin_path=$(abs "$bin_path")
exp=$(abs "$exp")
mkdir -p -- "$out/shards" "$out/logs" || die "$out: cannot create"
out=$(cd -- "$out" && pwd)
name=chaingrasp-$(basename -- "$exp" .yaml)

array_script=$(
  cat <<EOF
#!/bin/bash
set -eu
k=\$SLURM_ARRAY_TASK_ID
exec $(printf '%q' "$bin_path") experiment $(printf '%q' "$exp") \\
  --out $(printf '%q' "$out")/shards/"\$k" --shard "\$k/$shards" --resume --jobs "\${SLURM_CPUS_PER_TASK:-1}"
EOF
)
merge_script=$(
  cat <<EOF
#!/bin/bash
set -eu
exec $(printf '%q' "$bin_path") merge $(printf '%q' "$out")/shards/* --out $(printf '%q' "$out")/merged
EOF
)

# --parsable prints "id" or "id;cluster".
array_id=$(sbatch --parsable --job-name="$name" --array="1-$shards" --chdir="$PWD" \
  --requeue --open-mode=append --output="$out/logs/shard-%a.out" "$@" <<<"$array_script")
array_id=${array_id%%;*}
merge_id=$(sbatch --parsable --job-name="$name-merge" --chdir="$PWD" \
  --requeue --open-mode=append --output="$out/logs/merge.out" "$@" --cpus-per-task=1 \
  --dependency="afterok:$array_id" --kill-on-invalid-dep=yes <<<"$merge_script") || {
  echo "$prog: array job $array_id is submitted but the merge job is not; merge by hand, or scancel $array_id" >&2
  exit 1
}
merge_id=${merge_id%%;*}

echo "$prog: array job $array_id ($shards tasks) writes $out/shards/; logs in $out/logs/" >&2
echo "$prog: merge job $merge_id writes $out/merged/ when every task has succeeded" >&2
echo "$array_id"
echo "$merge_id"
