"""The package gives the command line's answers: on every shipped model, the report of
`chaingrasp analyze --json` equals `Analysis.to_json()` byte for byte (timings apart), and the
Analysis fields are the report's values."""

import math

import numpy as np
import pytest
from conftest import MODELS, cli_json, report, run_cli, without_timings

import chaingrasp

# (Python keyword arguments, the same options on the command line)
OPTION_SETS = [
    ({}, []),
    (
        dict(mu=0.3, seed=3, rule="paper", min_quality_ratio=0.5, verify=100),
        ["--mu", 0.3, "--seed", 3, "--rule", "paper", "--min-quality-ratio", 0.5, "--verify", 100],
    ),
    (dict(objective="quality", seed=2), ["--improve", 300, "--seed", 2]),
    (
        dict(objective="regions", min_quality=0.005, verify=50, candidates=200),
        ["--objective", "regions", "--min-quality", 0.005, "--verify", 50, "--candidates", 200],
    ),
    (
        dict(search="random", torque_scale=1.0, max_iterations=500),
        ["--search", "random", "--torque-scale", 1, "--max-iterations", 500],
    ),
]


def rel(path):
    return str(path.relative_to(path.parents[1]))


@pytest.mark.parametrize("model_path", MODELS, ids=lambda p: p.stem)
@pytest.mark.parametrize("options", range(len(OPTION_SETS)))
def test_report_is_the_cli_report(tmp_path, model_path, options):
    kwargs, args = OPTION_SETS[options]
    path = rel(model_path)  # the same text as the command line's, so `model.source` matches
    expected = cli_json(tmp_path, "analyze", path, "--quiet", *args)
    a = chaingrasp.analyze(chaingrasp.load(path), **kwargs)
    assert without_timings(a.to_json()) == without_timings(expected)


@pytest.mark.parametrize("model_path", MODELS, ids=lambda p: p.stem)
def test_fields_are_the_report_values(tmp_path, model_path):
    path = rel(model_path)
    r = report(cli_json(tmp_path, "analyze", path, "--quiet", "--verify", 50))
    m = chaingrasp.load(path)
    a = chaingrasp.analyze(m, verify=50)
    g = r["grasp"]
    assert a.force_closure == g["force_closure"]
    assert a.quality == g["quality"]
    assert a.iterations == g["iterations"]
    assert a.min_quality == r["settings"]["min_quality"]
    assert a.lp_force_closure == (g["lp"]["verdict"] == "fc")
    assert a.lp_margin == g["lp"]["margin"]
    assert a.lp_ray_quality == g["lp"]["ray_quality"]
    assert [(c.body, c.index) for c in a.contacts] == [
        (c["body"], c["index"]) for c in g["contacts"]
    ]
    assert [str(c) for c in a.initial_contacts] == [
        f'{c["body"]}:{c["index"]}' for c in g["initial_contacts"]
    ]
    for c, rc in zip(a.contacts, g["contacts"]):
        assert c.point.tolist() == rc["point"]
        assert c.normal.tolist() == rc["normal"]
    assert len(a.regions) == len(r["icrs"])
    for reg, rr in zip(a.regions, r["icrs"]):
        assert (reg.contact, reg.body) == (rr["contact"], rr["body"])
        # The report's points, in boundary order (the report lists them outward from the
        # contact, whose row is contact_row).
        assert sorted(reg.indices.tolist()) == sorted(rr["indices"])
        written = {i: (p, n) for i, p, n in zip(rr["indices"], rr["points"], rr["normals"])}
        assert [written[i] for i in reg.indices.tolist()] == list(
            zip(reg.points.tolist(), reg.normals.tolist())
        )
        assert reg.indices[reg.contact_row] == rr["indices"][0]
        assert reg.arc_length == rr["arc_length"]
        assert len(reg) == len(rr["indices"])
    v, rv = a.verification, r["verification"]
    assert (v.samples, v.violations, v.undecided, v.min_sampled_quality) == (
        rv["samples"],
        rv["violations"],
        rv["undecided"],
        rv["min_sampled_quality"],
    )
    assert v.violations == 0
    # The model: names, dimension, boundary as the report counts it.
    assert m.bodies == [b["name"] for b in r["model"]["bodies"]]
    assert m.joints == [j["name"] for j in r["model"]["joints"]]
    assert m.configuration == r["model"]["configuration"]
    assert m.dimension == r["wrench_space"]["dimension"]
    assert m.spacing == r["model"]["spacing"]
    for b in r["model"]["bodies"]:
        assert len(m.boundary(b["name"])[0]) == b["boundary_points"]
    # A region's points are its body's boundary rows at its indices.
    for reg in a.regions:
        points, normals = m.boundary(reg.body)
        assert np.array_equal(points[reg.indices], reg.points)
        assert np.array_equal(normals[reg.indices], reg.normals)
    # Timings: the report's stages, in milliseconds.
    assert set(a.timings) == {"load", "synthesis", "objective", "icr", "lp", "verify", "total"}
    assert all(t >= 0 for t in a.timings.values())
    assert math.isclose(
        a.timings["total"],
        sum(t for k, t in a.timings.items() if k != "total"),
        rel_tol=1e-6,
        abs_tol=1e-6,
    )


def test_joints_contacts_and_spacing_as_on_the_command_line(tmp_path):
    cases = [
        (
            "models/scissors.urdf",
            dict(joints={"pivot": 0.3}, spacing=0.002),
            dict(contacts=5),
            ["--joint", "pivot=0.3", "--spacing", 0.002, "--contacts", 5],
        ),
        (
            "models/stapler.urdf",
            dict(joints={"hinge": -0.1}),
            dict(contacts="base=2,arm=3"),
            ["--joint", "hinge=-0.1", "--contacts", "base=2,arm=3"],
        ),
        (
            "models/stapler.urdf",
            {},
            dict(contacts={"base": 3, "arm": 2}),
            ["--contacts", "base=3,arm=2"],
        ),
        (
            "models/paper-2link.urdf",
            dict(outlines="models/paper-2link.outlines.yaml"),
            {},
            ["--outlines", "models/paper-2link.outlines.yaml"],
        ),
    ]
    for path, load_kwargs, kwargs, args in cases:
        expected = cli_json(tmp_path, "analyze", path, "--quiet", *args)
        a = chaingrasp.analyze(chaingrasp.load(path, **load_kwargs), **kwargs)
        assert without_timings(a.to_json()) == without_timings(expected), (path, args)


def test_no_grasp_is_an_answer(tmp_path):
    expected = cli_json(
        tmp_path, "analyze", "models/toy-truck.urdf", "--quiet", "--max-iterations", 1, expect=(1,)
    )
    a = chaingrasp.analyze(chaingrasp.load("models/toy-truck.urdf"), max_iterations=1)
    assert not a.force_closure
    assert a.quality is None and a.min_quality is None
    assert a.regions == [] and a.verification is None
    assert without_timings(a.to_json()) == without_timings(expected)


@pytest.mark.parametrize("name", ["stapler", "scissors", "toy-truck"])
def test_svg_is_the_cli_picture(tmp_path, name):
    out = tmp_path / "cli.svg"
    run_cli("analyze", f"models/{name}.urdf", "--quiet", "--svg", out)
    a = chaingrasp.analyze(chaingrasp.load(f"models/{name}.urdf"))
    assert a.to_svg() == out.read_text()


def test_quality_objective_raises_q():
    m = chaingrasp.load("models/toy-truck.urdf")
    first = chaingrasp.analyze(m, objective="first")
    better = chaingrasp.analyze(m, objective="quality")
    assert first.improvement is None
    im = better.improvement
    assert im["tries"] == 300 and im["quality_before"] == first.quality
    assert better.quality == im["quality_after"] > first.quality
