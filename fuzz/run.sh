#!/usr/bin/env bash
# Runs the fuzz targets for a time budget each (default 600 s), seeded with the shared URDF
# fixtures, the shipped models and the example experiments. Needs `cargo install cargo-fuzz`;
# cargo-fuzz needs nightly compiler flags, which RUSTC_BOOTSTRAP=1 enables on a stable toolchain.
# Usage: fuzz/run.sh [SECONDS] [TARGET...]
set -euo pipefail
cd "$(dirname "$0")"
budget=${1:-600}
shift || true
targets=${*:-urdf experiment}
mkdir -p corpus/urdf corpus/experiment
cp ../models/*.urdf corpus/urdf/ 2>/dev/null || true
cp ../../shared/fixtures/urdf/*.urdf corpus/urdf/ 2>/dev/null || true
for c in ../tests/bad_inputs/urdf-*.case; do sed '1,/^---$/d' "$c" > "corpus/urdf/$(basename "$c" .case).urdf"; done
cp ../models/experiments/*.yaml corpus/experiment/
for t in $targets; do
  RUSTC_BOOTSTRAP=1 cargo fuzz run "$t" "corpus/$t" -- -max_total_time="$budget" -rss_limit_mb=4096 -max_len=65536
done
