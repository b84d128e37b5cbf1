#!/usr/bin/env bash
# The Slurm path tested on a real Slurm: starts a one-node cluster (local-cluster.sh), submits the
# scissors sweep through submit.sh as a 4-task array and its merge, waits (bounded) until the
# queue is empty, and checks that the merged results.csv holds the rows of an unsharded local run,
# timing columns apart. Always stops the daemons. Needs root (as CI is); run by .ci/run.
#
#   scripts/slurm/test.sh            builds the release binary with cargo
#   CHAINGRASP=BIN scripts/slurm/test.sh   uses BIN instead
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
exp=$root/models/experiments/scissors-sweep.yaml
shards=4
wait_limit=${SLURM_TEST_TIMEOUT:-600}

work=$(mktemp -d "${TMPDIR:-/tmp}/chaingrasp-slurm-test.XXXXXX")
# munged, running as user munge, must reach its key and socket under $state.
chmod 755 "$work"
state=$work/cluster
started=no
cleanup() {
  if [[ $started == yes ]]; then
    "$here/local-cluster.sh" stop "$state" >/dev/null 2>&1 || true
  fi
  rm -rf "$work"
}
trap cleanup EXIT

fail() {
  echo "slurm test: FAIL: $*"
  for log in "$state"/slurmctld.log "$state"/slurmd.log "$work"/out/logs/*; do
    [[ -f $log ]] && { echo "--- $log (last lines)"; tail -n 15 "$log"; }
  done
  exit 1
}

if [[ -z ${CHAINGRASP:-} ]]; then
  (cd "$root" && cargo build --release --locked -q) || fail "cargo build --release failed"
  CHAINGRASP=$(cd "$root" && cargo metadata --format-version 1 --no-deps |
    sed -n 's/.*"target_directory":"\([^"]*\)".*/\1/p')/release/chaingrasp
fi
[[ -x $CHAINGRASP ]] || fail "$CHAINGRASP: not an executable"
export CHAINGRASP

mkdir -p "$state"
started=yes
"$here/local-cluster.sh" start "$state" || fail "the local cluster did not start"
export SLURM_CONF=$state/slurm.conf

t0=$(date +%s)
ids=$("$here/submit.sh" "$exp" "$work/out" "$shards") || fail "submit.sh failed"
array_id=$(head -n 1 <<<"$ids")
merge_id=$(tail -n 1 <<<"$ids")
[[ $(wc -l <<<"$ids") -eq 2 && $array_id =~ ^[0-9]+$ && $merge_id =~ ^[0-9]+$ && $merge_id != "$array_id" ]] ||
  fail "submit.sh printed '$ids', not two job ids"
# (Captured first: `scontrol | grep -q` under pipefail could fail on a closed pipe.)
merge_job=$(scontrol -o show job "$merge_id")
[[ $merge_job == *"JobName=chaingrasp-scissors-sweep-merge "* ]] ||
  fail "job $merge_id, printed last, is not the merge job: $merge_job"
# While it waits, it waits for the array (once the array is done Slurm forgets the dependency).
if [[ $merge_job == *"JobState=PENDING "* && $merge_job != *"Dependency=afterok:${array_id}_"* ]]; then
  fail "merge job $merge_id does not wait for array $array_id: $merge_job"
fi

# The unsharded run, on this machine, while the cluster works.
"$CHAINGRASP" experiment "$exp" --out "$work/local" --jobs 1 >/dev/null || fail "the local run failed"

for ((t = 0; ; t++)); do
  [[ -z $(squeue -h -j "$array_id,$merge_id" 2>/dev/null) ]] && break
  ((t < wait_limit)) || fail "jobs still queued after $wait_limit s: $(squeue -h -j "$array_id,$merge_id")"
  sleep 1
done
elapsed=$(($(date +%s) - t0))

states=$(scontrol -o show job "$array_id" | grep -o 'JobState=[A-Z_]*' | sort | uniq -c | tr -s ' ')
[[ $states == " $shards JobState=COMPLETED" ]] || fail "array tasks ended as:$states"
merge_job=$(scontrol -o show job "$merge_id")
[[ $merge_job == *"JobState=COMPLETED "*"ExitCode=0:0"* ]] || fail "merge job $merge_id did not succeed: $merge_job"

# The rows without the timing columns (*_ms), sorted by run. Fields are split by hand so that
# quoted fields with commas (contact plans, error messages) stay whole.
rows() {
  awk '
    function split_csv(line, f,    n, i, c, q, cur) {
      n = 0; q = 0; cur = ""
      for (i = 1; i <= length(line); i++) {
        c = substr(line, i, 1)
        if (q) { if (c == "\"") q = 0; cur = cur c }
        else if (c == "\"") { q = 1; cur = cur c }
        else if (c == ",") { f[++n] = cur; cur = "" }
        else cur = cur c
      }
      f[++n] = cur
      return n
    }
    NR == 1 { n = split_csv($0, h); next }
    {
      m = split_csv($0, f)
      if (m != n) { print "bad row " NR ": " m " fields for " n " columns"; next }
      out = ""
      for (i = 1; i <= n; i++) if (h[i] !~ /_ms$/) out = out (out == "" ? "" : ",") h[i] "=" f[i]
      print out
    }' "$1" | sort -t, -k1.5n
}
merged=$work/out/merged/results.csv
[[ -s $merged ]] || fail "$merged: missing or empty"
local_rows=$(rows "$work/local/results.csv")
merged_rows=$(rows "$merged")
runs=$(wc -l <<<"$local_rows")
((runs == 40)) || fail "the local run has $runs rows, not 40"
if [[ $merged_rows != "$local_rows" ]]; then
  diff <(echo "$local_rows") <(echo "$merged_rows") | head -n 20
  fail "merged rows differ from the unsharded run (local <, merged >)"
fi
[[ -s $work/out/merged/summary.svg ]] || fail "the merge wrote no summary.svg"
for k in $(seq 1 "$shards"); do
  [[ -s $work/out/shards/$k/results.csv ]] || fail "shard $k wrote no results"
done

echo "slurm test: PASS ($shards-task array $array_id and merge $merge_id in ${elapsed} s; $runs rows equal the unsharded run, timings apart)"
