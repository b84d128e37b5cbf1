"""`check` and `run_experiment` against `chaingrasp check` and `chaingrasp experiment`."""

import csv
import io
import json

import pytest
from conftest import MODELS, REPO, cli_json, report, run_cli

import chaingrasp


def rel(path):
    return str(path.relative_to(REPO))


@pytest.mark.parametrize("model_path", MODELS, ids=lambda p: p.stem)
def test_check_is_the_cli_check(tmp_path, model_path):
    path = rel(model_path)
    m = chaingrasp.load(path)
    a = chaingrasp.analyze(m)
    # The analysis's grasp (force-closure) and one that is not: the first points of each body.
    grasps = [[str(c) for c in a.contacts], [f"{b}:{k}" for b in m.bodies for k in (0, 1)]]
    for grasp in grasps:
        args = [x for c in grasp for x in ("--contact", c)]
        expected = cli_json(tmp_path, "check", path, "--mu", 0.4, *args)
        c = chaingrasp.check(m, grasp, mu=0.4)
        assert c.to_json() == expected
        g = report(expected)["grasp"]
        assert c.hull_force_closure == g["force_closure"] == (g["hull"]["verdict"] == "fc")
        assert c.lp_force_closure == (g["lp"]["verdict"] == "fc")
        assert c.quality == g["quality"]
        assert c.hull_quality == g["hull"]["quality"]
        assert c.lp_margin == g["lp"]["margin"]
        assert c.lp_ray_quality == g["lp"]["ray_quality"]
        assert c.lp_distance == g["lp"]["distance"]
        assert c.agree == g["lp"]["agrees_with_hull"]
        assert c.rank == g["hull"]["rank"]
        assert [str(x) for x in c.contacts] == grasp
    # With the default mu, the analysis's own verdict; Contact objects are accepted as well.
    c = chaingrasp.check(m, a.contacts)
    assert c.hull_force_closure and c.quality == a.quality
    assert c.lp_ray_quality == a.lp_ray_quality


def test_check_by_body_number_and_torque_scale(tmp_path):
    expected = cli_json(
        tmp_path, "check", "models/stapler.urdf", "--torque-scale", 1,
        "--contact", "0:118", "--contact", "base:86", "--contact", "1:105", "--contact", "arm:16",
    )
    m = chaingrasp.load("models/stapler.urdf")
    c = chaingrasp.check(m, ["0:118", "base:86", "1:105", "arm:16"], torque_scale=1)
    assert c.to_json() == expected


EXPERIMENT = """\
name: python-parity
models:
  - path: {scissors}
    joints:
      pivot: [0.0, 0.3]
  - path: {stapler}
  - path: broken.urdf
mu: [0.3, 0.5]
seeds: {{count: 2}}
verify: 30
improve: [0, 20]
crosscheck: true
"""

TIMING_COLUMNS = ("synthesis_ms", "icr_ms")


def without_timing_columns(text):
    rows = list(csv.DictReader(io.StringIO(text)))
    for r in rows:
        for k in TIMING_COLUMNS:
            r.pop(k)
    return rows


def test_run_experiment_is_the_cli_experiment(tmp_path):
    (tmp_path / "broken.urdf").write_text("<robot name='b'><link name='a'/></robot>")
    exp = tmp_path / "exp.yaml"
    exp.write_text(
        EXPERIMENT.format(
            scissors=REPO / "models/scissors.urdf", stapler=REPO / "models/stapler.urdf"
        )
    )
    run_cli("experiment", exp, "--out", tmp_path / "cli", "--jobs", 2)
    rows = chaingrasp.run_experiment(exp, out=tmp_path / "py", jobs=2)
    assert len(rows) == (2 + 1 + 1) * 2 * 2 * 2  # (2 scissors angles, stapler, broken) x mu x seeds x improve
    cli_csv = (tmp_path / "cli/results.csv").read_text()
    py_csv = (tmp_path / "py/results.csv").read_text()
    assert cli_csv.splitlines()[0] == py_csv.splitlines()[0]
    assert without_timing_columns(py_csv) == without_timing_columns(cli_csv)
    cli_rows = [json.loads(line) for line in (tmp_path / "cli/results.jsonl").read_text().splitlines()]
    py_rows = [json.loads(line) for line in (tmp_path / "py/results.jsonl").read_text().splitlines()]
    for r in cli_rows + py_rows + rows:
        for k in TIMING_COLUMNS:
            r.pop(k)
    assert py_rows == cli_rows
    # The returned dicts are the rows, with the columns of results.csv in their order.
    assert rows == cli_rows
    header = py_csv.splitlines()[0].split(",")
    assert [k for k in header if k not in TIMING_COLUMNS] == list(rows[0])
    statuses = {r["status"] for r in rows}
    assert statuses <= {"fc", "no_fc", "error"} and "error" in statuses and "fc" in statuses
    broken = [r for r in rows if r["status"] == "error"]
    assert len(broken) == 8 and all("broken.urdf" in r["error"] for r in broken)
    assert all(r["verify_violations"] == 0 for r in rows if r["status"] == "fc")


def test_run_experiment_rows_do_not_depend_on_jobs(tmp_path):
    exp = REPO / "models/experiments/scissors-sweep.yaml"
    one = chaingrasp.run_experiment(exp, jobs=1)
    two = chaingrasp.run_experiment(exp, jobs=2)
    assert len(one) == 40
    for r in one + two:
        for k in TIMING_COLUMNS:
            r.pop(k)
    assert one == two
    assert not (tmp_path / "results.csv").exists()
