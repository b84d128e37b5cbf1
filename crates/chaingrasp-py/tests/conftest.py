"""Shared fixtures: the repository, the command line binary and a way to run it.

The tests compare the installed package with the release binary. `scripts/python-tests.sh` builds
both; run alone, the binary is `CHAINGRASP_CLI` or `target/release/chaingrasp`, built with cargo
when it is missing.
"""

import json
import os
import re
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[3]
MODELS = sorted((REPO / "models").glob("*.urdf"))


def _cli_binary() -> Path:
    given = os.environ.get("CHAINGRASP_CLI")
    if given:
        return Path(given)
    path = REPO / "target" / "release" / "chaingrasp"
    if not path.exists():
        subprocess.run(
            ["cargo", "build", "--release", "--locked", "--bin", "chaingrasp"],
            cwd=REPO,
            check=True,
        )
    return path


CLI = _cli_binary()


def run_cli(*args, expect=(0,)):
    """Runs the binary; returns the completed process, whose exit code must be in `expect`."""
    p = subprocess.run(
        [str(CLI), *map(str, args)], cwd=REPO, capture_output=True, text=True
    )
    assert p.returncode in expect, f"{args}: exit {p.returncode}\n{p.stderr}"
    return p


def cli_error(*args) -> str:
    """The one-line message of a refused command line, without the `chaingrasp: ` prefix."""
    p = run_cli(*args, expect=(2,))
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1, p.stderr
    assert lines[0].startswith("chaingrasp: ")
    return lines[0][len("chaingrasp: ") :]


def without_timings(report_text: str) -> str:
    """A report's text with its `timings_ms` object (the only varying part) cut out."""
    cut = re.sub(r',\n  "timings_ms": \{[^}]*\}', "", report_text)
    assert '"timings_ms"' not in cut
    return cut


def cli_json(tmp_path, *args, expect=(0, 1)) -> str:
    """Runs the binary with `--json FILE` and returns the file's text."""
    out = tmp_path / f"cli-{len(list(tmp_path.iterdir()))}.json"
    run_cli(*args, "--json", out, expect=expect)
    return out.read_text()


def report(text: str) -> dict:
    return json.loads(text)


@pytest.fixture(scope="session")
def repo() -> Path:
    return REPO


@pytest.fixture(autouse=True)
def _at_repo_root(monkeypatch):
    """Relative paths mean the same to the package and to the command line (run at the root)."""
    monkeypatch.chdir(REPO)
