#!/usr/bin/env bash
# The Python package's tests: builds the release binary (the tests compare against it), installs
# the package with `pip install .` into a fresh virtual environment, and runs pytest there.
# Extra arguments go to pytest (e.g. `-k check -x`). Exits non-zero on a failure and when pytest
# collects no test (its exit code 5).
set -euo pipefail
cd "$(dirname "$0")/.."

python=${PYTHON:-python3}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
venv="$work/venv"

"$python" -m venv "$venv"
"$venv/bin/python" -m pip install -q --upgrade pip
cargo build --release --locked -q --bin chaingrasp
"$venv/bin/python" -m pip install -q . pytest numpy
"$venv/bin/python" -c 'import chaingrasp; print("installed chaingrasp", chaingrasp.__version__)'

export CHAINGRASP_CLI="$PWD/target/release/chaingrasp"
status=0
"$venv/bin/python" -m pytest -q -p no:cacheprovider crates/chaingrasp-py/tests "$@" || status=$?
if [ "$status" -eq 5 ]; then
  echo "python-tests: pytest collected no tests" >&2
  exit 1
fi
exit "$status"
