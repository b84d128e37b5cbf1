"""The model as Python sees it: outlines, perimeters, limits, parents, `inspect()`, re-posing,
read-only joint values, pickling and the inline picture."""

import math
import pickle
import types

import numpy as np
import pytest
from conftest import MODELS, cli_json, report

import chaingrasp


def rel(path):
    return str(path.relative_to(path.parents[1]))


@pytest.mark.parametrize("model_path", MODELS, ids=lambda p: p.stem)
def test_outline_loops_are_closed_chains_of_neighbours(model_path):
    m = chaingrasp.load(rel(model_path))
    for body in m.bodies:
        loops = m.outline(body)
        points, _ = m.boundary(body)
        assert loops, body
        rows = np.concatenate(loops)
        # Every boundary point once, in some loop.
        assert len(rows) == len(points)
        assert sorted(map(tuple, rows.tolist())) == sorted(map(tuple, points.tolist()))
        for loop in loops:
            assert loop.dtype == np.float64 and loop.ndim == 2 and loop.shape[1] == 2
            closed = np.vstack([loop, loop[:1]])
            steps = np.linalg.norm(np.diff(closed, axis=0), axis=1)
            # No chord: consecutive rows (the closing one too) are neighbours, about one
            # spacing apart, never across the body.
            assert steps.max() < 3.0 * m.spacing, (body, steps.max(), m.spacing)
        # The perimeter is the loops' length: what a region's share divides by.
        length = sum(
            np.linalg.norm(np.diff(np.vstack([l, l[:1]]), axis=0), axis=1).sum() for l in loops
        )
        assert math.isclose(m.perimeter(body), length, rel_tol=1e-9)


def test_outline_of_the_scissors_draws_no_chord_where_boundary_rows_do():
    m = chaingrasp.load("models/scissors.urdf")
    points, _ = m.boundary("blade_a")
    jumps = np.linalg.norm(np.diff(points, axis=0), axis=1)
    assert jumps.max() > 10 * m.spacing  # the rows of boundary() jump across the blade
    for loop in m.outline("blade_a"):
        closed = np.vstack([loop, loop[:1]])
        assert np.linalg.norm(np.diff(closed, axis=0), axis=1).max() < 3 * m.spacing


def test_shares_are_arc_length_over_perimeter(tmp_path):
    m = chaingrasp.load("models/scissors.urdf")
    a = chaingrasp.analyze(m, objective="regions", candidates=100)
    r = report(cli_json(tmp_path, "analyze", "models/scissors.urdf", "--quiet",
                        "--objective", "regions", "--candidates", 100))
    for reg, rr in zip(a.regions, r["icrs"]):
        assert reg.boundary_fraction == rr["boundary_fraction"]
        assert reg.weakest == rr["weakest"]
        if len(reg) > 1:
            assert math.isclose(
                reg.boundary_fraction, reg.arc_length / m.perimeter(reg.body), rel_tol=1e-12
            )


def test_inspect_is_the_cli_inspect(tmp_path):
    for path, joints, args in [
        ("models/scissors.urdf", {"pivot": 0.3}, ["--joint", "pivot=0.3"]),
        ("models/stapler.urdf", {}, []),
        ("models/paper-2link.urdf", {}, []),
    ]:
        expected = report(cli_json(tmp_path, "inspect", path, *args))
        m = chaingrasp.load(path, joints=joints)
        assert m.inspect() == expected
        assert m.parents == {b["name"]: b["parent"] for b in expected["bodies"]}
        assert m.limits == {
            j["name"]: None if j["limits"] is None else tuple(j["limits"])
            for j in expected["joints"]
        }


def test_with_joints_reposes_and_configuration_is_read_only(tmp_path):
    m = chaingrasp.load("models/scissors.urdf")
    assert isinstance(m.configuration, types.MappingProxyType)
    with pytest.raises(TypeError):
        m.configuration["pivot"] = 0.3
    opened = m.with_joints(pivot=0.3)
    assert opened.configuration == {"pivot": 0.3}
    assert m.configuration == {"pivot": 0.0}  # the original is unchanged
    assert m.posed({"pivot": 0.3}).configuration == {"pivot": 0.3}
    assert math.isclose(m.with_joints(pivot="30deg").configuration["pivot"], math.pi / 6)
    # The re-posed model is the model loaded at that configuration: same report as the CLI's.
    expected = cli_json(tmp_path, "analyze", "models/scissors.urdf", "--quiet",
                        "--joint", "pivot=0.3")
    from conftest import without_timings

    assert without_timings(chaingrasp.analyze(opened).to_json()) == without_timings(expected)
    assert not np.array_equal(opened.boundary("blade_b")[0], m.boundary("blade_b")[0])
    assert np.array_equal(opened.boundary("blade_a")[0], m.boundary("blade_a")[0])
    with pytest.raises(chaingrasp.ModelError):
        m.with_joints(pivot=5.0)  # outside the joint's limits
    with pytest.raises(chaingrasp.SettingsError, match=r"joints\['pivot'\]: expected a number"):
        m.with_joints(pivot=[1])


def test_models_pickle():
    m = chaingrasp.load("models/scissors.urdf", joints={"pivot": 0.2}, spacing=0.004)
    back = pickle.loads(pickle.dumps(m))
    assert back.configuration == m.configuration
    assert back.spacing == m.spacing and back.boundary_points == m.boundary_points
    assert np.array_equal(back.boundary("blade_b")[0], m.boundary("blade_b")[0])
    assert repr(back) == repr(m)


def test_model_draws_inline():
    m = chaingrasp.load("models/stapler.urdf")
    svg = m._repr_svg_()
    assert svg.startswith("<svg") and "</svg>" in svg
    html = m._repr_html_()
    assert "<svg" in html and "<table>" in html and "base" in html and "arm" in html
    assert "1 moving joint," in repr(m) and "2 bodies" in repr(m)
