"""The README's Python example runs as written and prints what the README shows."""

import re
import subprocess
import sys

from conftest import REPO


def test_readme_example_prints_its_output():
    text = (REPO / "README.md").read_text()
    section = text[text.index("\n## Python\n") :]
    code = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    shown = re.search(r"prints.*?```text\n(.*?)```", section, re.S).group(1)
    out = subprocess.run(
        [sys.executable, "-c", code], cwd=REPO, capture_output=True, text=True, check=True
    )
    assert out.stdout == shown


def test_examples_run(tmp_path):
    out = subprocess.run(
        [sys.executable, str(REPO / "examples/python/sweep_joint.py")],
        cwd=tmp_path, capture_output=True, text=True, check=True,
    )
    lines = out.stdout.splitlines()
    assert lines[0].split()[:2] == ["pivot", "Q"] and len(lines) == 10
    plot = subprocess.run(
        [sys.executable, str(REPO / "examples/python/plot_regions.py")],
        cwd=tmp_path, capture_output=True, text=True,
    )
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        assert plot.returncode != 0 and "pip install matplotlib" in plot.stderr
    else:
        assert plot.returncode == 0, plot.stderr
        assert (tmp_path / "stapler-regions.png").stat().st_size > 10_000


def test_the_tour_notebook_reads_attributes_not_json():
    """The tour (executed by scripts/python-tests.sh) gets every figure it shows from attributes:
    no JSON report is parsed."""
    import json

    nb = json.loads((REPO / "examples/python/tour.ipynb").read_text())
    code = "\n".join("".join(c["source"]) for c in nb["cells"] if c["cell_type"] == "code")
    assert "to_json" not in code and "json" not in code
    for used in ("chaingrasp.load", "chaingrasp.analyze", "with_joints", ".outline(",
                 ".weakest", "boundary_fraction", "print(a)", "check_many"):
        assert used in code, used
    assert all(not c.get("outputs") for c in nb["cells"] if c["cell_type"] == "code")
