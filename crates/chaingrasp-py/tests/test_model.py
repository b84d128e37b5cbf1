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


def signed_area(loop):
    x, y = loop[:, 0], loop[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def distance_to_loops(p, loops):
    """The distance from point p to the nearest edge of any closed loop."""
    best = math.inf
    for loop in loops:
        a, b = loop, np.roll(loop, -1, axis=0)
        ab = b - a
        t = np.clip(np.einsum("ij,ij->i", p - a, ab) / np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-300), 0, 1)
        best = min(best, float(np.min(np.linalg.norm(a + t[:, None] * ab - p, axis=1))))
    return best


@pytest.mark.parametrize("model_path", MODELS, ids=lambda p: p.stem)
def test_outline_loops_are_the_boundary_of_the_union(model_path):
    m = chaingrasp.load(rel(model_path))
    for body in m.bodies:
        loops = m.outline(body)
        assert loops, body
        for loop in loops:
            assert loop.dtype == np.float64 and loop.ndim == 2 and loop.shape[1] == 2
            assert len(loop) >= 3 and not np.array_equal(loop[0], loop[-1])
        areas = [signed_area(l) for l in loops]
        # Outer loops counter-clockwise, holes clockwise: the enclosed area is positive.
        assert max(areas) > 0 and sum(areas) > 0
        # Every sampled boundary point lies on the outline (discs are 256-gons: within 1e-4 of
        # the size), so the loops draw the boundary Ω was sampled on, without chords.
        points, _ = m.boundary(body)
        size = float(np.ptp(points, axis=0).max())
        for p in points[:: max(1, len(points) // 40)]:
            assert distance_to_loops(p, loops) < 1e-4 * size, (body, p)
        # The perimeter is the loops' length.
        length = sum(np.linalg.norm(np.roll(l, -1, axis=0) - l, axis=1).sum() for l in loops)
        assert math.isclose(m.perimeter(body), length, rel_tol=1e-9)


def test_outline_of_the_scissors_draws_no_chord():
    m = chaingrasp.load("models/scissors.urdf")
    points, _ = m.boundary("blade_a")
    # Each edge of the outline runs along the boundary, never across the blade: its midpoint
    # is within a spacing of a sampled point.
    for loop in m.outline("blade_a"):
        mids = 0.5 * (loop + np.roll(loop, -1, axis=0))
        for mid in mids:
            assert np.min(np.linalg.norm(points - mid, axis=1)) < 1.5 * m.spacing


def test_the_outline_moves_with_the_joints():
    m = chaingrasp.load("models/scissors.urdf")
    opened = m.with_joints(pivot=0.4)
    for a, b in zip(m.outline("blade_a"), opened.outline("blade_a")):
        assert np.allclose(a, b)
    moved = [np.array_equal(a, b) for a, b in zip(m.outline("blade_b"), opened.outline("blade_b"))]
    assert not any(moved)
    assert math.isclose(m.perimeter("blade_b"), opened.perimeter("blade_b"), rel_tol=1e-12)


def test_shares_are_arc_length_over_the_boundary_length(tmp_path):
    m = chaingrasp.load("models/scissors.urdf")
    a = chaingrasp.analyze(m, objective="regions", candidates=100)
    r = report(cli_json(tmp_path, "analyze", "models/scissors.urdf", "--quiet",
                        "--objective", "regions", "--candidates", 100))
    for reg, rr in zip(a.regions, r["icrs"]):
        assert reg.boundary_fraction == rr["boundary_fraction"]
        assert reg.weakest == rr["weakest"]
        if len(reg) > 1:
            # The share's denominator is the sampled boundary's length, a little shorter than
            # the outline's perimeter (chords cut the corners).
            assert math.isclose(
                reg.boundary_fraction, reg.arc_length / m.boundary_length(reg.body), rel_tol=1e-12
            )
    for body in m.bodies:
        assert 0.95 * m.perimeter(body) < m.boundary_length(body) <= m.perimeter(body) * (1 + 1e-9)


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
