"""numpy arrays with the right dtypes and shapes, and the model's fields."""

import numpy as np
import pytest
from conftest import MODELS

import chaingrasp


@pytest.mark.parametrize("model_path", MODELS, ids=lambda p: p.stem)
def test_boundary_arrays(model_path):
    m = chaingrasp.load(model_path)
    total = 0
    for k, name in enumerate(m.bodies):
        points, normals = m.boundary(name)
        for a in (points, normals):
            assert isinstance(a, np.ndarray)
            assert a.dtype == np.float64
            assert a.ndim == 2 and a.shape[1] == 2 and a.shape[0] > 0
        assert points.shape == normals.shape
        assert np.allclose(np.linalg.norm(normals, axis=1), 1.0)
        # By number too.
        p2, _ = m.boundary(k)
        assert np.array_equal(p2, points)
        total += len(points)
    assert total == m.boundary_points
    if "<loop_joint" in model_path.read_text():
        # A closed chain's wrench space is 3 + its degrees of freedom (docs/conventions.md §8),
        # fewer than a tree of as many bodies.
        assert 3 < m.dimension < len(m.bodies) + 2
    else:
        assert m.dimension == len(m.bodies) + 2


def test_result_arrays():
    m = chaingrasp.load("models/stapler.urdf")
    a = chaingrasp.analyze(m)
    for c in a.contacts:
        assert c.point.dtype == np.float64 and c.point.shape == (2,)
        assert c.normal.dtype == np.float64 and c.normal.shape == (2,)
        points, normals = m.boundary(c.body)
        assert np.array_equal(points[c.index], c.point)
        assert np.array_equal(normals[c.index], c.normal)
    assert len(a.regions) == len(a.contacts) == 4
    for k, r in enumerate(a.regions):
        assert r.contact == k
        assert r.indices.dtype == np.int64 and r.indices.ndim == 1
        assert r.points.dtype == np.float64 and r.points.shape == (len(r.indices), 2)
        assert r.normals.dtype == np.float64 and r.normals.shape == (len(r.indices), 2)
        assert r.indices[r.contact_row] == a.contacts[k].index  # the contact's own point
        assert len(set(r.indices.tolist())) == len(r)
    # Arrays are copies: changing one changes nothing inside.
    r = a.regions[0]
    r.points[:] = 0
    assert not np.all(a.regions[0].points == 0)


def test_model_fields():
    m = chaingrasp.load("models/scissors.urdf", joints={"pivot": 0.25})
    assert m.name == "scissors"
    assert m.joints == ["pivot"]
    assert m.configuration == {"pivot": 0.25}
    assert m.joints == list(m.limits) and m.parents == {"blade_a": None, "blade_b": "blade_a"}
    assert str(m.source) == "models/scissors.urdf"
    assert m.outline_file is None
    assert chaingrasp.load("models/paper-2link.urdf").outline_file.name == (
        "paper-2link.outlines.yaml"
    )
    assert "scissors" in repr(m) and "dimension 4" in repr(m)
    coarse = chaingrasp.load("models/scissors.urdf", spacing=0.01)
    assert coarse.spacing == 0.01 and coarse.boundary_points < m.boundary_points


def test_docstrings_and_stubs_ship():
    import importlib.resources as resources

    files = resources.files("chaingrasp")
    assert (files / "__init__.pyi").is_file()
    assert (files / "py.typed").is_file()
    for f in (chaingrasp.load, chaingrasp.analyze, chaingrasp.check, chaingrasp.run_experiment):
        assert f.__doc__ and len(f.__doc__) > 80, f
    # Defaults are the library's: the signature leaves them to it.
    assert "objective=None" in chaingrasp.analyze.__text_signature__
    assert chaingrasp.Analysis.to_json.__doc__
    assert chaingrasp.Region.indices.__doc__
    assert issubclass(chaingrasp.ModelError, ValueError)
    assert issubclass(chaingrasp.SettingsError, ValueError)
    assert issubclass(chaingrasp.ModelFileNotFoundError, chaingrasp.ModelError)
    assert issubclass(chaingrasp.ModelFileNotFoundError, FileNotFoundError)
    assert chaingrasp.ModelFileNotFoundError.__module__ == "chaingrasp"
