"""What a new user hit in Python (issue 30): pickles that needed the model file and ran the
analysis again, a notebook that looped forever outside the repository, regions that zigzag, the
command line's advice in `str(analysis)`, wrong types as ValueError, and a contact index whose
message did not name the valid range.

The pickle and notebook tests run in a temporary folder outside the repository."""

import json
import os
import pickle
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import chaingrasp

REPO = Path(__file__).resolve().parents[3]
NOTEBOOK = REPO / "examples" / "python" / "tour.ipynb"


def _unpickle_elsewhere(tmp_path, data: bytes, code: str) -> str:
    """Unpickles `data` in a fresh interpreter whose folder is `tmp_path` (outside the
    repository, so no relative path of the first load means anything there) and prints `code`'s
    value."""
    (tmp_path / "x.pickle").write_bytes(data)
    p = subprocess.run(
        [sys.executable, "-c", f"import pickle; x = pickle.load(open('x.pickle', 'rb')); print({code})"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert p.returncode == 0, p.stderr
    return p.stdout


@pytest.mark.parametrize("name", ["stapler", "folding-ruler"])
def test_an_analysis_pickle_carries_the_model_and_the_results(tmp_path, monkeypatch, name):
    a = chaingrasp.analyze(chaingrasp.load(f"models/{name}.urdf"), verify=100)
    data = pickle.dumps(a)
    # The URDF text travels, so the file is not needed.
    assert (REPO / f"models/{name}.urdf").read_text().encode() in data
    monkeypatch.chdir(tmp_path)
    assert not Path(f"models/{name}.urdf").exists()
    b = pickle.loads(data)
    # The same report, timings included: nothing was computed again.
    assert b.to_json() == a.to_json()
    assert b.timings == a.timings and b.timings["total"] > 0
    assert str(b) == str(a)
    assert b.to_svg() == a.to_svg()
    assert b._repr_html_() == a._repr_html_()
    assert b.regions == a.regions and b.contacts == a.contacts
    assert [r.contact_row for r in b.regions] == [r.contact_row for r in a.regions]
    assert b.settings == a.settings and b.search == a.search
    assert (b.quality, b.min_quality, repr(b.verification)) == (a.quality, a.min_quality, repr(a.verification))
    # The model comes back whole, named as it was loaded, and analyses as the original did.
    assert b.model.source == Path(f"models/{name}.urdf")
    assert b.model.inspect() == a.model.inspect()
    again = chaingrasp.analyze(b.model, verify=100)
    assert json.loads(again.to_json())["grasp"] == json.loads(a.to_json())["grasp"]
    # And in another process.
    assert _unpickle_elsewhere(tmp_path, data, "x.to_json()") == a.to_json() + "\n"


def test_a_model_pickle_needs_no_urdf_file(tmp_path, monkeypatch):
    m = chaingrasp.load("models/paper-2link.urdf", joints={"joint1": "10deg"}, spacing=0.01)
    assert m.outline_file is not None  # the sidecar outline file
    data = pickle.dumps(m)
    monkeypatch.chdir(tmp_path)
    back = pickle.loads(data)
    assert back.inspect() == m.inspect()
    assert (back.source, back.outline_file, back.spacing) == (m.source, m.outline_file, m.spacing)
    assert dict(back.configuration) == dict(m.configuration)
    assert _unpickle_elsewhere(tmp_path, data, "x.inspect()") == f"{m.inspect()}\n"


def test_a_pickle_of_another_format_is_refused_in_one_line():
    with pytest.raises(ValueError, match="format 'chaingrasp.Model/0'"):
        chaingrasp._chaingrasp._model_from({"format": "chaingrasp.Model/0"})


def test_regions_run_along_the_boundary_and_name_the_contact():
    m = chaingrasp.load("models/stapler.urdf")
    a = chaingrasp.analyze(m)
    report = json.loads(a.to_json())
    for r, (c, written) in zip(a.regions, zip(a.contacts, report["icrs"])):
        # The same points as the report, in boundary order: every step is one boundary step.
        assert sorted(r.indices.tolist()) == sorted(written["indices"])
        steps = np.linalg.norm(np.diff(r.points, axis=0), axis=1)
        assert steps.max() < 2 * m.spacing, (r, steps.max(), m.spacing)
        assert r.indices[r.contact_row] == c.index == written["indices"][0]
        assert np.array_equal(r.points[r.contact_row], c.point)
        points, normals = m.boundary(r.body)
        assert np.array_equal(points[r.indices], r.points)
        assert np.array_equal(normals[r.indices], r.normals)


def test_the_summary_advises_in_python_terms():
    m = chaingrasp.load("models/stapler.urdf")
    few = chaingrasp.analyze(m, candidates=40)
    text = str(few)
    assert "--" not in text, text
    assert "set it with min_quality_ratio= or min_quality=" in text
    if "still improving" in text:
        assert "candidates=" in text


def test_a_value_of_the_wrong_type_is_a_type_error():
    m = chaingrasp.load("models/stapler.urdf")
    with pytest.raises(TypeError, match=r"^mu: expected a number, got str '0.5'$") as e:
        chaingrasp.analyze(m, mu="0.5")
    assert isinstance(e.value, chaingrasp.SettingsError)
    assert isinstance(e.value, chaingrasp.SettingsTypeError)
    for bad in (dict(seed=1.5), dict(verify="3"), dict(contacts=2.5), dict(torque_scale=[1])):
        with pytest.raises(TypeError):
            chaingrasp.analyze(m, **bad)
    with pytest.raises(TypeError):
        chaingrasp.check(m, "base:0")
    # A value of the right type out of range stays a ValueError only.
    for bad in (dict(mu=-1.0), dict(seed=-1), dict(verify=-1)):
        with pytest.raises(chaingrasp.SettingsError) as e:
            chaingrasp.analyze(m, **bad)
        assert not isinstance(e.value, TypeError), (bad, e.value)


def test_a_negative_contact_index_names_the_valid_range():
    m = chaingrasp.load("models/stapler.urdf")
    n = len(m.boundary("base")[0])
    with pytest.raises(chaingrasp.SettingsError) as e:
        chaingrasp.check(m, [("base", -1), ("arm", 3)])
    assert str(e.value) == (
        f"contact 'base:-1': index '-1' is not a boundary point of body 'base', which has {n} "
        f"boundary points (indices 0 to {n - 1})"
    )


def _first_cell(tmp_path) -> Path:
    nb = json.loads(NOTEBOOK.read_text())
    code = [c for c in nb["cells"] if c["cell_type"] == "code"]
    script = tmp_path / "first_cell.py"
    script.write_text("import matplotlib\nmatplotlib.use('Agg')\n" + "".join(code[0]["source"]))
    return script


def test_the_notebook_outside_the_repository_ends_with_a_clear_error(tmp_path):
    script = _first_cell(tmp_path)
    env = {k: v for k, v in os.environ.items() if k != "CHAINGRASP_MODELS"}
    p = subprocess.run(
        [sys.executable, str(script)], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=60
    )
    assert p.returncode != 0
    last = p.stderr.strip().splitlines()[-1]
    assert last.startswith("FileNotFoundError: no models/scissors.urdf in "), p.stderr
    assert "CHAINGRASP_MODELS" in last


def test_the_notebook_outside_the_repository_finds_the_models_it_is_given(tmp_path):
    script = _first_cell(tmp_path)
    env = dict(os.environ, CHAINGRASP_MODELS=str(REPO / "models"))
    p = subprocess.run(
        [sys.executable, str(script)], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=60
    )
    assert p.returncode == 0, p.stderr


def test_the_notebook_uses_the_defaults_and_plots_no_contact_across_angles():
    source = "".join("".join(c["source"]) for c in json.loads(NOTEBOOK.read_text())["cells"])
    assert "candidates=" not in source
    assert 'label=f"c{k + 1}")' not in source


MESH_URDF = """<robot name="meshy">
  <link name="a"><collision><geometry><mesh filename="meshes/tetra.obj" scale="0.1 0.1 0.1"/></geometry></collision></link>
  <link name="b"><collision><origin xyz="0.15 0 0"/><geometry><box size="0.1 0.04 0.01"/></geometry></collision></link>
  <joint name="j" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0.1 0 0"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1"/></joint>
</robot>
"""
TETRA = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\nf 1 3 4\nf 2 3 4\n"


def test_a_mesh_model_unpickles_in_another_folder_with_its_meshes_where_they_were(tmp_path, monkeypatch):
    (tmp_path / "robot" / "meshes").mkdir(parents=True)
    (tmp_path / "robot" / "meshy.urdf").write_text(MESH_URDF)
    (tmp_path / "robot" / "meshes" / "tetra.obj").write_text(TETRA)
    (tmp_path / "elsewhere").mkdir()
    monkeypatch.chdir(tmp_path / "robot")
    m = chaingrasp.load("meshy.urdf")
    data = pickle.dumps(m)
    monkeypatch.chdir(tmp_path / "elsewhere")
    back = pickle.loads(data)
    assert back.inspect() == m.inspect() and back.source == Path("meshy.urdf")
    # The mesh is read again where the first load found it: gone, the one-line error names it.
    (tmp_path / "robot" / "meshes" / "tetra.obj").unlink()
    with pytest.raises(chaingrasp.ModelError, match="tetra.obj"):
        pickle.loads(data)
