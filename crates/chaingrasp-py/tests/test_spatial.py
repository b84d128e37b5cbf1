"""Spatial models in Python (docs/spatial.md): `load(..., geometry=...)`, `SpatialModel`'s arrays
of shape (n, 3) and `inspect()`, and `check` on them, the same as the command line's."""

import json
import pickle

import numpy as np
import pytest
from conftest import cli_error, cli_json, report, run_cli

import chaingrasp

DOOR = "models/spatial/door-handle.urdf"
BOX = "models/spatial/box-lid.urdf"


def fc_grasp(m, tries=400):
    """A seeded random force-closure grasp: two reachable samples on each body."""
    rng = np.random.default_rng(7)
    pools = {b: np.flatnonzero(m.reachable(b)) for b in m.bodies}
    for _ in range(tries):
        grasp = [
            f"{b}:{i}" for b in m.bodies for i in rng.choice(pools[b], size=2, replace=False)
        ]
        c = chaingrasp.check(m, grasp)
        if c.force_closure:
            return grasp, c
    pytest.fail("no force-closure grasp")


def test_auto_takes_crossed_axes_into_space_and_keeps_planar_models_planar():
    door = chaingrasp.load(DOOR)
    assert isinstance(door, chaingrasp.SpatialModel)
    assert door.geometry == "spatial"
    assert door.geometry_reason.startswith("auto: not planar: joint 'handle_turn'")
    assert door.dimension == 8 and door.joints == ["leaf_hinge", "handle_turn"]
    assert isinstance(chaingrasp.load(BOX), chaingrasp.Model)
    box = chaingrasp.load(BOX, geometry="spatial")
    assert isinstance(box, chaingrasp.SpatialModel) and box.geometry_reason == "asked for"
    with pytest.raises(chaingrasp.ModelError, match="not planar"):
        chaingrasp.load(DOOR, geometry="planar")
    with pytest.raises(chaingrasp.SettingsError, match="expected one of planar, spatial, auto"):
        chaingrasp.load(DOOR, geometry="3d")
    with pytest.raises(chaingrasp.SettingsError, match="below 3"):
        chaingrasp.load(DOOR, cone_edges=2)


def test_surfaces_and_axes_are_arrays_of_rows_of_three():
    m = chaingrasp.load(DOOR, joints={"leaf_hinge": 0.5})
    total = 0
    for body in m.bodies:
        points, normals = m.surface(body)
        assert points.dtype == np.float64 and points.shape == normals.shape
        assert points.ndim == 2 and points.shape[1] == 3 and len(points) > 0
        assert np.allclose(np.linalg.norm(normals, axis=1), 1.0)
        assert m.reachable(body).shape == (len(points),)
        total += len(points)
    assert total == m.samples
    axes, anchors = m.axes
    assert axes.shape == anchors.shape == (2, 3)
    # The leaf turned by 0.5 about z turns the handle's axis with it.
    assert np.allclose(axes[1], [-np.sin(0.5), np.cos(0.5), 0.0], atol=1e-12)
    assert m.configuration["leaf_hinge"] == 0.5
    assert m.with_joints(leaf_hinge=0.0).axes[0][1].tolist() == [0.0, 1.0, 0.0]


def test_inspect_is_the_command_lines(tmp_path):
    m = chaingrasp.load(DOOR)
    assert m.inspect() == report(cli_json(tmp_path, "inspect", DOOR))
    assert m.inspect()["schema"] == "chaingrasp/report-v2"


def test_check_is_the_command_lines_and_gives_rows_of_three(tmp_path):
    m = chaingrasp.load(BOX, geometry="spatial")
    grasp, c = fc_grasp(m)
    assert isinstance(c, chaingrasp.SpatialCheck)
    assert c.method == "qhull" and c.agree and c.quality > 0
    assert c.contacts == grasp
    assert c.points.shape == c.normals.shape == c.tangents.shape == (4, 3)
    assert np.allclose(np.einsum("ij,ij->i", c.normals, c.tangents), 0.0)
    for k, text in enumerate(grasp):
        body, index = text.split(":")
        points, normals = m.surface(body)
        assert np.array_equal(c.points[k], points[int(index)])
        assert np.array_equal(c.normals[k], normals[int(index)])
    assert c.wrenches.shape == (4 * 8, 7)
    args = ["check", BOX, "--geometry", "spatial"] + [a for g in grasp for a in ("--contact", g)]
    assert c.to_json() == cli_json(tmp_path, *args)
    assert str(c) == run_cli(*args).stdout.rstrip("\n")
    assert c.to_svg().startswith("<svg") and c._repr_svg_() == c.to_svg()
    # Other friction and edges: the table is made again.
    frictionless = chaingrasp.check(m, grasp, mu=0.0)
    assert frictionless.wrenches.shape == (4, 7) and not frictionless.force_closure


def test_spatial_models_and_checks_pickle():
    m = chaingrasp.load(DOOR, joints={"leaf_hinge": 0.3}, cone_edges=6)
    again = pickle.loads(pickle.dumps(m))
    assert again.inspect() == m.inspect() and again.cone_edges == 6
    box = chaingrasp.load(BOX, geometry="spatial")
    grasp, c = fc_grasp(box)
    c2 = pickle.loads(pickle.dumps(c))
    assert c2.to_json() == c.to_json()


def test_bad_contacts_say_what_is_wrong():
    m = chaingrasp.load(DOOR)
    with pytest.raises(chaingrasp.SettingsError, match="surface samples"):
        chaingrasp.check(m, ["leaf:999999", "frame:0"])
    with pytest.raises(chaingrasp.SettingsError, match="no body 'lid'"):
        chaingrasp.check(m, ["lid:1"])
    with pytest.raises(chaingrasp.SettingsError, match="a finger reaches"):
        chaingrasp.analyze(chaingrasp.load(BOX, geometry="spatial"), contacts={"box": 2, "lid": 100000})
    assert "a finger reaches" in cli_error(
        "analyze", BOX, "--geometry", "spatial", "--contacts", "box=2,lid=100000"
    )


def test_analyze_is_the_command_lines_and_gives_patches_as_arrays(tmp_path):
    m = chaingrasp.load(BOX, geometry="spatial")
    a = chaingrasp.analyze(m, candidates=20, verify=30)
    assert isinstance(a, chaingrasp.SpatialAnalysis)
    assert a.found and a.force_closure and a.agree and a.method == "qhull"
    assert a.points.shape == a.normals.shape == (4, 3) and a.dimension == 7
    assert len(a.regions) == 4 and a.weakest is not None
    for k, r in enumerate(a.regions):
        n = len(r["indices"])
        assert r["contact"] == k and r["indices"].dtype == np.int64
        assert r["points"].shape == r["normals"].shape == r["tangents"].shape == (n, 3)
        assert r["areas"].shape == (n,) and np.isclose(r["areas"].sum(), r["area"])
        body, index = a.contacts[k].split(":")
        assert r["body"] == body and r["indices"][0] == int(index)
        assert np.array_equal(r["points"][0], a.points[k])
        # Between samples: certified samples are patch samples, one margin each.
        assert r["certified"].dtype == np.int64 and r["margins"].shape == r["certified"].shape
        assert set(r["certified"].tolist()) <= set(r["indices"].tolist())
        assert 0.0 <= r["certified_area_fraction"] <= r["area_fraction"]
    # Where to aim and what limits each patch: the report's, in the Python terms.
    report = json.loads(a.to_json())["icrs"]
    for r, p in zip(a.regions, report):
        assert r["aim"] == p["aim"]["index"] and r["aim"] in set(r["indices"].tolist())
        assert r["aim_radius"] == p["aim"]["radius"] >= p["geodesic_radius"]
        assert r["radius_limit"] == (p["radius_limit"] or {}).get("distance")
        assert r["share_limit"] == (p["share_limit"] or {}).get("area_fraction")
        assert r["share_limit"] is None or r["area_fraction"] <= r["share_limit"] < 0.01
    assert a.verification["violations"] == 0 and a.verification["samples"] == 30
    args = ["analyze", BOX, "--geometry", "spatial", "--candidates", "20", "--verify", "30"]
    ours, theirs = json.loads(a.to_json()), json.loads(cli_json(tmp_path, *args))
    ours.pop("timings_ms"), theirs.pop("timings_ms")
    assert ours == theirs
    assert a.to_svg().startswith("<svg")


def test_verify_surface_is_the_command_lines_and_refused_on_a_planar_model(tmp_path):
    m = chaingrasp.load(BOX, geometry="spatial")
    a = chaingrasp.analyze(m, objective="first", min_quality_ratio=0.5, verify_surface=40)
    v = a.surface_verification
    assert v["samples"] == 40 and v["violations"] == 0 and v["undecided"] == 0
    args = ["analyze", BOX, "--geometry", "spatial", "--objective", "first",
            "--min-quality-ratio", "0.5", "--verify-surface", "40"]
    ours, theirs = json.loads(a.to_json()), json.loads(cli_json(tmp_path, *args))
    ours.pop("timings_ms"), theirs.pop("timings_ms")
    assert ours == theirs and ours["surface_verification"]["samples"] == 40
    assert chaingrasp.analyze(m, objective="first").surface_verification is None
    with pytest.raises(chaingrasp.SettingsError, match="verify_surface"):
        chaingrasp.analyze(chaingrasp.load("models/stapler.urdf"), verify_surface=10)
