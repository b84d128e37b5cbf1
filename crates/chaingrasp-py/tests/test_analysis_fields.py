"""What the command line prints, as attributes: the weakest region, the search's statistics, the
settings with the floor's source, the text summary; equality, hashing, pickling and the
notebook display."""

import pickle
import re

import pytest
from conftest import cli_json, report, run_cli, without_timings

import chaingrasp

SCISSORS = "models/scissors.urdf"


def masked(text):
    """The summary without what varies between runs: times."""
    text = re.sub(r"[\d.]+ ms", "T ms", text)
    return text


LABELS = "first|quality|regions|exclude|allow|primitive|paper|random|auto|none"


def in_python_terms(text):
    """The command line's summary with its advice as `analyze`'s keywords: `--candidates 600`
    is `candidates=600`, `--objective regions` is `objective='regions'`, `--min-quality` is
    `min_quality=`."""

    def keyword(m):
        name, value = m.group(1).replace("-", "_"), m.group(2)
        if value is None:
            return f"{name}="
        return f"{name}={value}" if value[0].isdigit() else f"{name}='{value}'"

    return re.sub(rf"(?<![^\s(])--([a-z][a-z-]*[a-z])(?: (\d[\d.]*|{LABELS})(?![\w.-]))?", keyword, text)


@pytest.mark.parametrize(
    "path, kwargs, args",
    [
        (SCISSORS, dict(objective="regions", candidates=150, verify=100),
         ["--objective", "regions", "--candidates", 150, "--verify", 100]),
        ("models/stapler.urdf", dict(objective="quality", seed=2), ["--improve", 300, "--seed", 2]),
        ("models/stapler.urdf", dict(objective="first", min_quality_ratio=0.5),
         ["--objective", "first", "--min-quality-ratio", 0.5]),
        ("models/toy-truck.urdf", dict(max_iterations=1), ["--max-iterations", 1]),
        ("models/stapler.urdf", dict(objective="first", min_quality=0.5),
         ["--objective", "first", "--min-quality", 0.5]),
    ],
)
def test_str_is_the_cli_summary(path, kwargs, args):
    printed = run_cli("analyze", path, *args, expect=(0, 1)).stdout
    a = chaingrasp.analyze(chaingrasp.load(path), **kwargs)
    assert masked(str(a)) == masked(in_python_terms(printed))
    assert "--" not in str(a)
    assert str(a) != repr(a)


def test_weakest_search_and_settings_are_the_report_values(tmp_path):
    args = ["--objective", "regions", "--candidates", 150, "--min-quality-ratio", 0.8]
    r = report(cli_json(tmp_path, "analyze", SCISSORS, "--quiet", *args))
    a = chaingrasp.analyze(
        chaingrasp.load(SCISSORS), objective="regions", candidates=150, min_quality_ratio=0.8
    )
    weakest = [k for k, reg in enumerate(r["icrs"]) if reg["weakest"]]
    assert len(weakest) == 1
    assert a.weakest == a.regions[weakest[0]]
    assert a.weakest.weakest and sum(reg.weakest for reg in a.regions) == 1
    assert a.weakest.boundary_fraction == min(reg.boundary_fraction for reg in a.regions)
    rs = r["grasp"]["region_search"]
    s = a.search
    for k in ("candidates", "accepted", "stopped_by_time", "start_weakest_fraction"):
        assert s[k] == rs[k], k
    assert s["iterations"] == r["grasp"]["iterations"]
    assert s["region_basis"] == r["grasp"]["region_basis"]["kind"]
    assert s["weakest_fraction"] == a.weakest.boundary_fraction
    assert s["candidates_per_second"] > 0
    settings = a.settings
    floor = settings.pop("floor")
    assert floor == {"kind": "ratio", "value": 0.8, "source": "min_quality_ratio"}
    assert settings.pop("verify") == 0
    assert settings == r["settings"]
    # Where the floor came from: the library's default, or an absolute floor.
    m = chaingrasp.load("models/stapler.urdf")
    assert chaingrasp.analyze(m, objective="first").settings["floor"]["source"] == "default"
    absolute = chaingrasp.analyze(m, objective="first", min_quality=0.01).settings["floor"]
    assert absolute == {"kind": "absolute", "value": 0.01, "source": "min_quality"}
    # The first objective has no region search statistics, but its iterations and basis.
    first = chaingrasp.analyze(m, objective="first").search
    assert set(first) == {"iterations", "region_basis"}


def test_defaults_are_the_librarys(tmp_path):
    """No option given: the command line's answer with no option given, whatever its default
    objective."""
    expected = cli_json(tmp_path, "analyze", "models/stapler.urdf", "--quiet")
    a = chaingrasp.analyze(chaingrasp.load("models/stapler.urdf"))
    assert without_timings(a.to_json()) == without_timings(expected)


def test_equality_and_hashing():
    m = chaingrasp.load("models/stapler.urdf")
    a, b = chaingrasp.analyze(m), chaingrasp.analyze(m)
    assert a.contacts == b.contacts and a.regions == b.regions
    assert len({*a.contacts, *b.contacts}) == len(a.contacts)
    assert len({*a.regions, *b.regions}) == len(a.regions)
    assert a.contacts[0] != a.contacts[1] and a.regions[0] != a.regions[1]
    assert a.contacts[0] != str(a.contacts[0])
    c = a.contacts[0]
    assert chaingrasp.Contact(c.body, c.index, tuple(c.point), tuple(c.normal)) == c
    assert pickle.loads(pickle.dumps(c)) == c


def test_analysis_and_check_pickle():
    m = chaingrasp.load(SCISSORS, joints={"pivot": 0.2})
    a = chaingrasp.analyze(m, objective="regions", candidates=100, mu=0.4, verify=50)
    back = pickle.loads(pickle.dumps(a))
    assert without_timings(back.to_json()) == without_timings(a.to_json())
    assert back.model.configuration == {"pivot": 0.2}
    c = chaingrasp.check(m, a.contacts, mu=0.4)
    c2 = pickle.loads(pickle.dumps(c))
    assert c2.to_json() == c.to_json()
    # Through a process pool, as joblib and concurrent.futures send them.
    from concurrent.futures import ProcessPoolExecutor

    with ProcessPoolExecutor(1) as pool:
        q = pool.submit(_quality, m).result()
    assert q == chaingrasp.analyze(m).quality


def _quality(model):
    return chaingrasp.analyze(model).quality


def test_analysis_draws_inline():
    a = chaingrasp.analyze(chaingrasp.load("models/stapler.urdf"))
    assert a._repr_svg_() == a.to_svg()
    html = a._repr_html_()
    assert "<svg" in html and "<table>" in html
    assert html.count("<tr>") == 1 + len(a.regions)
    assert f"{100 * a.weakest.boundary_fraction:.2f}%" in html
