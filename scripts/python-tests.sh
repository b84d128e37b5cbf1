#!/usr/bin/env bash
# The Python package's tests: builds the release binary (the tests compare against it), installs
# the package with `pip install .` into a fresh virtual environment, runs pytest there, then
# executes the tour notebook headless (nbclient with an ipykernel kernel of that environment).
# Extra arguments go to pytest (e.g. `-k check -x`; the notebook then is skipped). Exits non-zero
# on a failure, when pytest collects no test (its exit code 5) and when a notebook cell raises.
set -euo pipefail
cd "$(dirname "$0")/.."

python=${PYTHON:-python3}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
venv="$work/venv"

"$python" -m venv "$venv"
"$venv/bin/python" -m pip install -q --upgrade pip
cargo build --release --locked -q --bin chaingrasp
"$venv/bin/python" -m pip install -q . pytest numpy matplotlib pandas nbclient ipykernel
"$venv/bin/python" -c 'import chaingrasp; print("installed chaingrasp", chaingrasp.__version__)'

export CHAINGRASP_CLI="$PWD/target/release/chaingrasp"
status=0
"$venv/bin/python" -m pytest -q -p no:cacheprovider crates/chaingrasp-py/tests "$@" || status=$?
if [ "$status" -eq 5 ]; then
  echo "python-tests: pytest collected no tests" >&2
  exit 1
fi
if [ "$status" -eq 0 ] && [ "$#" -eq 0 ]; then
  "$venv/bin/python" -m ipykernel install --prefix "$venv" --name python3 >/dev/null
  JUPYTER_PATH="$venv/share/jupyter" "$venv/bin/python" - <<'PY' || status=$?
import nbclient
import nbformat

path = "examples/python/tour.ipynb"
nb = nbformat.read(path, as_version=4)
nbclient.NotebookClient(nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": "."}}).execute()
errors = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", []) if o.get("output_type") == "error"]
assert not errors, errors
print(f"python-tests: {path}: {sum(c.cell_type == 'code' for c in nb.cells)} cells ran without errors")
PY
fi
exit "$status"
