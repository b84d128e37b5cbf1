#!/usr/bin/env bash
# The page of `chaingrasp view`, and the spatial page of `--html` (WebGL through SwiftShader), in
# a real browser: installs Debian's chromium and chromium-driver with apt-get when they are
# missing (as root), makes a fresh virtual
# environment with selenium and pytest, builds the release binary and runs
# crates/chaingrasp-cli/tests/browser/ against it; each test starts its own server on a free
# loopback port. Screenshots of every state go to target/browser-screenshots/ (or
# $SCREENSHOTS), which the script prints. Extra arguments go to pytest. Exits non-zero on a
# failure and when pytest collects no test (its exit code 5).
set -euo pipefail
cd "$(dirname "$0")/.."

if [ ! -x /usr/bin/chromium ] || [ ! -x /usr/bin/chromedriver ]; then
  if [ "$(id -u)" != 0 ]; then
    echo "browser-tests: needs /usr/bin/chromium and /usr/bin/chromedriver (apt-get install chromium chromium-driver, as root)" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq chromium chromium-driver >/dev/null
fi
/usr/bin/chromium --version 2>/dev/null || true

python=${PYTHON:-python3}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$python" -m venv "$work/venv"
"$work/venv/bin/python" -m pip install -q --upgrade pip
"$work/venv/bin/python" -m pip install -q selenium pytest

cargo build --release --locked -q --bin chaingrasp
export CHAINGRASP_CLI="$PWD/target/release/chaingrasp"
export SCREENSHOTS=${SCREENSHOTS:-$PWD/target/browser-screenshots}
rm -rf "$SCREENSHOTS"
mkdir -p "$SCREENSHOTS"
echo "browser-tests: screenshots in $SCREENSHOTS"

status=0
"$work/venv/bin/python" -m pytest -q -p no:cacheprovider crates/chaingrasp-cli/tests/browser "$@" \
  || status=$?
if [ "$status" -eq 5 ]; then
  echo "browser-tests: pytest collected no tests" >&2
  exit 1
fi
ls "$SCREENSHOTS"
exit "$status"
