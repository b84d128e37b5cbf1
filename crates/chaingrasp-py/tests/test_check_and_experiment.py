"""`check` and `run_experiment` against `chaingrasp check` and `chaingrasp experiment`."""

import csv
import io
import json

import numpy as np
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
        assert c.qp_distance == g["lp"]["distance"]
        assert c.agree == g["lp"]["agrees_with_hull"]
        assert c.rank == g["hull"]["rank"]
        assert [str(x) for x in c.contacts] == grasp
    # With the default mu, the analysis's own verdict; Contact objects are accepted as well.
    c = chaingrasp.check(m, a.contacts)
    assert c.hull_force_closure
    if m.dimension <= 10:
        assert c.quality == a.quality
        assert c.lp_ray_quality == a.lp_ray_quality
    else:
        # Above dimension 10 check gives the certified lower bound on Q and no closest facet to
        # measure the LP along (no hull), while the region search's final hull is the whole hull
        # when its facet budget allows.
        assert c.quality <= a.quality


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
    result = chaingrasp.run_experiment(exp, out=tmp_path / "py", jobs=2)
    rows = result.rows
    assert len(result) == len(rows) == (2 + 1 + 1) * 2 * 2 * 2  # (2 scissors angles, stapler, broken) x mu x seeds x improve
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
    # The command line's other files, the same apart from timings.
    for name in ("experiment.json", "summary.json"):
        cli_file = json.loads((tmp_path / "cli" / name).read_text())
        py_file = json.loads((tmp_path / "py" / name).read_text())
        if name == "summary.json":
            for d in [cli_file, py_file, result.summary]:
                for line in d["lines"]:
                    for k in ("median_synthesis_ms", "median_icr_ms"):
                        line.pop(k)
            assert result.summary == py_file
        assert py_file == cli_file, name
    assert result.violations == 0 and not result.failed
    assert result.disagreements == cli_file["disagreements"]
    # The rows: the CLI's, with the model's name beside its path, a numeric column per joint
    # and None for what is absent.
    header = py_csv.splitlines()[0].split(",")
    columns = [k for k in header if k not in TIMING_COLUMNS]
    at = columns.index("joints")
    columns[at : at + 1] = ["pivot"]
    columns.insert(columns.index("model") + 1, "model_path")
    assert list(rows[0]) == columns
    names = {"scissors.urdf": "scissors", "stapler.urdf": "stapler", "broken.urdf": None}
    for row, cli in zip(rows, cli_rows):
        assert row["model_path"] == cli["model"]
        assert row["model"] == names[cli["model"].rsplit("/", 1)[-1]]
        joints = dict(p.split("=") for p in cli["joints"].split(";") if p)
        assert row["pivot"] == (float(joints["pivot"]) if joints else None)
        assert row["error"] == (cli["error"] or None)
        for k in set(cli) - {"model", "joints", "error"}:
            assert row[k] == cli[k], k
    statuses = {r["status"] for r in rows}
    assert statuses <= {"fc", "no_fc", "error"} and "error" in statuses and "fc" in statuses
    broken = [r for r in rows if r["status"] == "error"]
    assert len(broken) == 8 and all("broken.urdf" in r["error"] for r in broken)
    assert all(r["verify_violations"] == 0 for r in rows if r["status"] == "fc")
    assert [r["run"] for r in result] == list(range(len(rows))) and result[0] == rows[0]


def test_experiment_result_to_pandas():
    pandas = pytest.importorskip("pandas")
    result = chaingrasp.run_experiment(REPO / "models/experiments/scissors-sweep.yaml", jobs=1)
    df = result.to_pandas()
    assert isinstance(df, pandas.DataFrame)
    assert list(df.columns) == result.columns and len(df) == len(result)
    assert df["pivot"].dtype.kind == "f"
    assert set(df["model"]) == {"scissors"}


def test_run_experiment_rows_do_not_depend_on_jobs(tmp_path):
    exp = REPO / "models/experiments/scissors-sweep.yaml"
    one = chaingrasp.run_experiment(exp, jobs=1).rows
    two = chaingrasp.run_experiment(exp, jobs=2).rows
    assert len(one) == 40
    for r in one + two:
        for k in TIMING_COLUMNS:
            r.pop(k)
    assert one == two
    assert not (tmp_path / "results.csv").exists()


def test_check_reuses_the_models_table_and_check_many_agrees():
    m = chaingrasp.load("models/scissors.urdf")
    a = chaingrasp.analyze(m)
    bodies = m.bodies
    sizes = [len(m.boundary(b)[0]) for b in bodies]
    import random

    rng = random.Random(4)
    grasps = [list(a.contacts)]
    for _ in range(60):
        grasps.append([(b, rng.randrange(sizes[k])) for k, b in enumerate(bodies) for _ in range(2)])
    for mu in (None, 0.3):
        kw = {} if mu is None else {"mu": mu}
        many = chaingrasp.check_many(m, grasps, **kw)
        assert set(many) == {"force_closure", "quality"}
        assert many["force_closure"].dtype == bool and many["quality"].dtype == np.float64
        assert len(many["quality"]) == len(grasps)
        for k, g in enumerate(grasps):
            c = chaingrasp.check(m, g, **kw)
            assert many["force_closure"][k] == c.hull_force_closure
            # check_many takes the small hull's Q where it serves: Qhull's to a relative 1e-9.
            assert (np.isnan(many["quality"][k]) and c.quality is None) or abs(
                many["quality"][k] - c.quality
            ) <= 1e-9 * c.quality
        assert many["force_closure"][0]
        # Both answers occur, so the separation shortcut and the hull are both exercised.
        assert 0 < many["force_closure"].sum() < len(grasps)
        single = chaingrasp.check_many(m, grasps, jobs=1, **kw)
        for key in many:
            assert np.array_equal(single[key], many[key], equal_nan=True)
    with pytest.raises(chaingrasp.SettingsError, match=r"grasps\[1\]: contacts: an empty grasp|grasps\[1\]: an empty grasp"):
        chaingrasp.check_many(m, [grasps[0], []])
    with pytest.raises(chaingrasp.SettingsError, match=r"grasps\[0\]: contact 'blade_a:99999'"):
        chaingrasp.check_many(m, [["blade_a:99999", "blade_b:1"]])


def test_check_many_in_chunks_on_threads():
    """check_many parses while its threads decide, a chunk of grasps at a time: many chunks, the
    forms mixed, give check's answers whatever the thread count, and a grasp in error far down the
    list is named."""
    m = chaingrasp.load("models/paper-2link.urdf")
    sizes = {b: len(m.boundary(b)[0]) for b in m.bodies}
    rng = np.random.default_rng(11)
    grasps = []
    for k in range(1000):
        picks = [(b, int(i)) for b in m.bodies for i in rng.choice(sizes[b], 2, replace=False)]
        # Mostly "BODY:INDEX" lists (the quick path), some tuples of pairs and mixed lists.
        if k % 7 == 3:
            grasps.append(tuple(picks))
        elif k % 7 == 5:
            grasps.append([picks[0], *(f"{b}:{i}" for b, i in picks[1:])])
        else:
            grasps.append([f"{b}:{i}" for b, i in picks])
    answers = [chaingrasp.check_many(m, grasps, jobs=j) for j in (1, 2, 3)]
    for other in answers[1:]:
        for key in other:
            assert np.array_equal(answers[0][key], other[key], equal_nan=True)
    fc = answers[0]["force_closure"]
    assert 0 < fc.sum() < len(grasps)
    for k in range(0, len(grasps), 37):
        c = chaingrasp.check(m, list(grasps[k]))
        assert fc[k] == c.hull_force_closure
        assert (c.quality is None) == np.isnan(answers[0]["quality"][k])
    bad = list(grasps)
    first = bad[700][0] if isinstance(bad[700][0], str) else "{}:{}".format(*bad[700][0])
    bad[700] = [first, first]
    with pytest.raises(chaingrasp.SettingsError, match=r"grasps\[700\]: contact .*the same point as contact 1"):
        chaingrasp.check_many(m, bad)
    bad[700] = ["no_such_body:1"]
    with pytest.raises(chaingrasp.SettingsError, match=r"grasps\[700\]: contact 'no_such_body:1'"):
        chaingrasp.check_many(m, bad, jobs=2)


def test_checks_shortcut_is_the_hulls_verdict():
    """A grasp decided without its hull (a separating hyperplane) gets the answer its hull gives
    when asked for."""
    m = chaingrasp.load("models/paper-3link.urdf")
    sizes = {b: len(m.boundary(b)[0]) for b in m.bodies}
    rng = np.random.default_rng(3)
    seen = set()
    for _ in range(150):
        # Two different points a body: a point given twice is refused, not decided.
        grasp = [(b, int(i)) for b in m.bodies for i in rng.choice(sizes[b], 2, replace=False)]
        fast = chaingrasp.check(m, grasp)
        fc, q = fast.hull_force_closure, fast.quality
        assert fc == (fast.hull_verdict == "fc")
        assert q == (fast.hull_quality if fc else None)
        assert fast.agree == (fast.lp_force_closure == fc)
        seen.add(fc)
    assert seen == {True, False}


SAVING_EXPERIMENT = """\
name: python-files
models:
  - path: {scissors}
    joints:
      pivot: [0.0, 0.3]
mu: 0.5
seeds: [1, 2]
verify: 20
save: {{json: true, svg: true}}
"""


def test_run_experiment_out_writes_every_file_the_cli_writes(tmp_path):
    exp = tmp_path / "exp.yaml"
    exp.write_text(SAVING_EXPERIMENT.format(scissors=REPO / "models/scissors.urdf"))
    run_cli("experiment", exp, "--out", tmp_path / "cli", "--jobs", 1)
    chaingrasp.run_experiment(exp, out=tmp_path / "py", jobs=2)
    files = lambda d: sorted(str(p.relative_to(d)) for p in d.rglob("*") if p.is_file())
    written = files(tmp_path / "cli")
    assert {"experiment.json", "results.csv", "results.jsonl", "summary.json", "summary.svg",
            "runs/run-000000.json", "runs/run-000000.svg"} <= set(written)
    assert files(tmp_path / "py") == written
    # The pictures equal the command line's byte for byte; the reports apart from timings.
    for name in [n for n in written if n.endswith(".svg")]:
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    for name in [n for n in written if n.startswith("runs/") and n.endswith(".json")]:
        cli, py = (json.loads((tmp_path / d / name).read_text()) for d in ("cli", "py"))
        cli.pop("timings_ms"), py.pop("timings_ms")
        assert py == cli, name


def test_run_experiment_summary_svg_is_the_cli_summary_of_a_shipped_experiment(tmp_path):
    exp = REPO / "models/experiments/scissors-sweep.yaml"
    run_cli("experiment", exp, "--out", tmp_path / "cli", "--jobs", 2)
    chaingrasp.run_experiment(exp, out=tmp_path / "py", jobs=2)
    svg = (tmp_path / "py/summary.svg").read_bytes()
    assert svg.startswith(b"<svg") and svg == (tmp_path / "cli/summary.svg").read_bytes()


def test_run_experiment_sweeps_spatial_models_as_the_cli_does(tmp_path):
    exp = tmp_path / "spatial.yaml"
    exp.write_text(
        f"name: spatial\nmodels:\n  - path: {REPO / 'models/spatial/laptop.urdf'}\n"
        "    joints:\n      hinge: [0, 0.5]\n  - path: " + str(REPO / "models/spatial/drawer.urdf") +
        "\ngeometry: spatial\nobjective: first\nseeds: [1]\nverify: 40\nsave: {json: true}\n"
    )
    run_cli("experiment", exp, "--out", tmp_path / "cli", "--jobs", 2)
    result = chaingrasp.run_experiment(exp, out=tmp_path / "py", jobs=2)
    assert without_timing_columns((tmp_path / "py/results.csv").read_text()) == without_timing_columns(
        (tmp_path / "cli/results.csv").read_text()
    )
    assert len(result) == 3 and result.violations == 0 and result.disagreements == 0
    assert {r["model"] for r in result} == {"laptop", "drawer"}
    assert all(r["status"] == "fc" and r["verify_violations"] == 0 for r in result)
    assert all(0 < r["icr_min_fraction"] <= 1 for r in result)
    for k in range(3):
        name = f"runs/run-{k:06}.json"
        cli, py = (json.loads((tmp_path / d / name).read_text()) for d in ("cli", "py"))
        assert cli["schema"] == "chaingrasp/report-v2"
        cli.pop("timings_ms"), py.pop("timings_ms")
        assert py == cli, name
