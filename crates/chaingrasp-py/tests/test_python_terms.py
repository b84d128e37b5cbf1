"""Errors in Python's terms: every argument named in its message, contacts and joint values in
every form the command line and Python users write them, a missing file as FileNotFoundError,
empty grasps refused."""

import math
import re
import warnings

import pytest
from conftest import cli_error

import chaingrasp

STAPLER = "models/stapler.urdf"


@pytest.fixture(scope="module")
def m():
    return chaingrasp.load(STAPLER)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        (dict(mu="0.5"), "mu: expected a number, got str '0.5'"),
        (dict(mu=True), "mu: expected a number, got bool True"),
        (dict(min_quality_ratio="half"), "min_quality_ratio: expected a number, got str 'half'"),
        (dict(min_quality=[0.1]), "min_quality: expected a number, got list [0.1]"),
        (dict(verify=1.5), "verify: expected an integer, got float 1.5"),
        (dict(max_iterations="10"), "max_iterations: expected an integer, got str '10'"),
        (dict(candidates=None, budget_ms="5"), "budget_ms: expected an integer, got str '5'"),
        (dict(rule=3), "rule: expected a string, got int 3"),
        (dict(objective=None, search=b"paper"), "search: expected a string, got bytes b'paper'"),
        (dict(seed=1.0), "seed: expected an integer from 0 to 2**64 - 1, got float 1.0"),
        (dict(improve=10, objective="quality"), "improve: excludes objective and candidates"),
    ],
)
def test_every_argument_is_named(m, kwargs, message):
    with pytest.raises(chaingrasp.SettingsError) as e:
        chaingrasp.analyze(m, **kwargs)
    assert str(e.value).startswith(message), str(e.value)


def test_improve_is_the_cli_improve(tmp_path):
    from conftest import cli_json, without_timings

    expected = cli_json(tmp_path, "analyze", STAPLER, "--quiet", "--improve", 50)
    a = chaingrasp.analyze(chaingrasp.load(STAPLER), improve=50)
    assert without_timings(a.to_json()) == without_timings(expected)
    assert a.improvement["tries"] == 50


def test_load_arguments_are_named(tmp_path):
    with pytest.raises(chaingrasp.SettingsError, match=re.escape("path: expected a path")):
        chaingrasp.load(3)
    with pytest.raises(chaingrasp.SettingsError, match=re.escape("spacing: expected a number, got str")):
        chaingrasp.load(STAPLER, spacing="0.01")
    with pytest.raises(chaingrasp.SettingsError, match=re.escape("joints: expected a mapping, got list")):
        chaingrasp.load(STAPLER, joints=[("hinge", 0.1)])
    with pytest.raises(chaingrasp.SettingsError, match=re.escape("package_paths: expected a mapping")):
        chaingrasp.load(STAPLER, package_paths="pkg=/x")


def test_joint_values_take_the_cli_forms(tmp_path):
    from conftest import cli_json, without_timings

    expected = cli_json(tmp_path, "analyze", STAPLER, "--quiet", "--joint", "hinge=30deg")
    m = chaingrasp.load(STAPLER, joints={"hinge": "30deg"})
    assert math.isclose(m.configuration["hinge"], math.radians(30), rel_tol=1e-15)
    assert without_timings(chaingrasp.analyze(m).to_json()) == without_timings(expected)
    assert chaingrasp.load(STAPLER, joints={"hinge": "0.2"}).configuration["hinge"] == 0.2
    cli = cli_error("analyze", STAPLER, "--joint", "hinge=30dg")
    assert cli.endswith("'30dg' is not a finite angle (radians, or degrees with 'deg')")
    with pytest.raises(chaingrasp.SettingsError) as e:
        chaingrasp.load(STAPLER, joints={"hinge": "30dg"})
    assert str(e.value) == "joints['hinge']: '30dg' is not a finite angle (radians, or degrees with 'deg')"


def test_a_missing_file_is_file_not_found(tmp_path):
    missing = tmp_path / "missing.urdf"
    expected = cli_error("analyze", missing)
    with pytest.raises(FileNotFoundError) as e:
        chaingrasp.load(missing)
    assert isinstance(e.value, chaingrasp.ModelError)
    assert isinstance(e.value, chaingrasp.ModelFileNotFoundError)
    assert str(e.value) == expected
    # A file that exists but is not URDF stays a plain ModelError.
    bad = tmp_path / "bad.urdf"
    bad.write_text("not xml")
    with pytest.raises(chaingrasp.ModelError) as e:
        chaingrasp.load(bad)
    assert not isinstance(e.value, FileNotFoundError)


def test_contacts_in_every_form(m):
    a = chaingrasp.analyze(m)
    texts = [str(c) for c in a.contacts]
    pairs = [(c.body, c.index) for c in a.contacts]
    numbered = [(m.bodies.index(c.body), c.index) for c in a.contacts]
    mixed = [texts[0], pairs[1], a.contacts[2], numbered[3]]
    reference = chaingrasp.check(m, texts).to_json()
    for grasp in (pairs, numbered, a.contacts, mixed, tuple(texts)):
        assert chaingrasp.check(m, grasp).to_json() == reference


@pytest.mark.parametrize(
    "contacts, message",
    [
        ("base:3", "contacts: expected a list of contacts ('BODY:INDEX', (body, index) or Contact), got str 'base:3'; wrap one contact in a list"),
        ([], "contacts: an empty grasp: give at least one contact"),
        (5, "contacts: expected a list of contacts ('BODY:INDEX', (body, index) or Contact), got int 5"),
        (["base:3", 7], "contacts[1]: expected 'BODY:INDEX', (body, index) or a Contact, got int 7"),
        ([("base", "3")], "contacts[0] index: expected an integer, got str '3'"),
        ([("base", 3, 4)], "contacts[0]: expected 'BODY:INDEX', (body, index) or a Contact, got tuple"),
        (["base:3", ("arm", 9999)], "contact 'arm:9999': body 'arm' has"),
    ],
)
def test_malformed_grasps_raise_settings_error(m, contacts, message):
    with pytest.raises(chaingrasp.SettingsError) as e:
        chaingrasp.check(m, contacts)
    assert str(e.value).startswith(message), str(e.value)


def test_out_of_range_indices_read_as_python_ranges(m):
    n = len(m.boundary("arm")[0])
    with pytest.raises(chaingrasp.SettingsError) as e:
        chaingrasp.check(m, [f"arm:{n}"])
    assert str(e.value) == f"contact 'arm:{n}': body 'arm' has {n} boundary points (indices 0 to {n - 1})"


def test_qp_distance_and_the_deprecated_alias(m):
    c = chaingrasp.check(m, ["base:0", "base:100", "arm:0", "arm:100"])
    assert c.qp_distance is not None and c.qp_distance > 0
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        assert c.lp_distance == c.qp_distance
    assert any(issubclass(x.category, DeprecationWarning) and "qp_distance" in str(x.message) for x in w)


def test_plurals_in_messages(tmp_path):
    from conftest import REPO

    two = tmp_path / "two.urdf"
    two.write_text((REPO / "crates/chaingrasp-cli/tests/bad_inputs/cli-too-few-contacts.case").read_text().split("---\n", 1)[1])
    expected = cli_error("analyze", two, "--contacts", "1")
    assert expected.startswith("contacts: 1 contact gives 2 primitive wrenches")
    with pytest.raises(chaingrasp.SettingsError) as e:
        chaingrasp.analyze(chaingrasp.load(two), contacts=1)
    assert str(e.value) == expected
    a = chaingrasp.analyze(chaingrasp.load("models/toy-truck.urdf"), max_iterations=1)
    assert repr(a).endswith("in 1 iteration>")
    assert "within 1 iteration (" in str(a)
