"""One vocabulary: every option of the command line (read from its own `--help`, so options added
later are walked too) has a Python counterpart of the same name, and the README's table maps
each command and option to its Python form."""

import inspect
import re

import pytest
from conftest import REPO, run_cli

import chaingrasp

# Command -> the Python callables whose parameters stand for its options.
PYTHON_FORM = {
    "inspect": [chaingrasp.load],
    "check": [chaingrasp.load, chaingrasp.check],
    "analyze": [chaingrasp.load, chaingrasp.analyze],
    "experiment": [chaingrasp.run_experiment],
}

# Commands with no Python counterpart: they work on files the command line writes.
CLI_ONLY_COMMANDS = {
    "merge",  # joins experiment output folders of shards run on several machines
    "plot",  # draws results.csv columns; in Python, ExperimentResult.to_pandas() and matplotlib
    "crosscheck",  # a diagnostic of the hull and LP tests over random grasps
    "generate",  # writes generated URDF files
    "view",  # a local web server and page; in notebooks, models and analyses draw inline
}

# Options of the command line alone, with the Python form that replaces each.
CLI_ONLY_OPTIONS = {
    "quiet",  # Python prints nothing; str(analysis) is the summary
    "json",  # Analysis.to_json(), Check.to_json(), Model.inspect()
    "svg",  # Analysis.to_svg(), and Jupyter's inline display (_repr_svg_)
    "html",  # Analysis._repr_html_() (Jupyter's rich display)
    "shard",  # splits a run list over machines; merged by `chaingrasp merge`
    "resume",  # continues a run in its output folder
    # check's --covered only decides whether a covered contact is warned about on stderr;
    # Python's check warns of nothing. For analyze it is the setting `covered=`.
    "covered",
    # Likewise check's --finger-width only decides which contacts are warned of as closer than a
    # finger's width; for analyze it is the setting `finger_width=`.
    "finger-width",
    "help",
    "version",
}

# A repeatable option takes a collection in Python, named in the plural.
RENAMED = {"joint": "joints", "package-path": "package_paths", "contact": "contacts"}


def cli_commands():
    text = run_cli("--help").stdout
    block = text.split("Commands:", 1)[1].split("Options:", 1)[0]
    return [m.group(1) for m in re.finditer(r"^  ([a-z][a-z-]*)\s", block, re.M) if m.group(1) != "help"]


def cli_options(command):
    text = run_cli(command, "--help").stdout
    return sorted(set(re.findall(r"^\s+(?:-\w, )?--([a-z][a-z-]*)", text, re.M)))


def python_name(option):
    return RENAMED.get(option, option.replace("-", "_"))


def test_every_command_has_a_python_form_or_is_listed():
    commands = cli_commands()
    assert {"analyze", "check", "inspect", "experiment"} <= set(commands)
    for c in commands:
        assert c in PYTHON_FORM or c in CLI_ONLY_COMMANDS, f"`chaingrasp {c}`: no Python form"


@pytest.mark.parametrize("command", sorted(PYTHON_FORM))
def test_every_option_has_a_python_counterpart_of_the_same_name(command):
    options = cli_options(command)
    assert options, command
    params = {
        p for f in PYTHON_FORM[command] for p in inspect.signature(f).parameters
    }
    missing = [
        o for o in options if o not in CLI_ONLY_OPTIONS and python_name(o) not in params
    ]
    assert not missing, (
        f"`chaingrasp {command}` options without a Python parameter of the same name: "
        + ", ".join(f"--{o} (expected `{python_name(o)}`)" for o in missing)
    )


def test_the_readme_table_maps_every_option():
    text = (REPO / "README.md").read_text()
    section = text[text.index("\n## Python\n") :]
    table = section[section.index("| command line |") :].split("\n\n", 1)[0]
    for command in cli_commands():
        assert f"`chaingrasp {command}" in table, command
    for command in PYTHON_FORM:
        for o in cli_options(command):
            if o in ("help", "version"):
                continue
            assert f"`--{o}" in table, f"--{o} of {command} is not in the README's table"


def test_help_and_stubs_use_the_same_names():
    stubs = (REPO / "crates/chaingrasp-py/python/chaingrasp/__init__.pyi").read_text()
    for f in (chaingrasp.load, chaingrasp.analyze, chaingrasp.check, chaingrasp.check_many,
              chaingrasp.run_experiment):
        params = list(inspect.signature(f).parameters)
        stub = re.search(rf"def {f.__name__}\((.*?)\) ->", stubs, re.S).group(1)
        stub_params = re.findall(r"^\s*(\w+):", stub, re.M)
        assert stub_params == params, f.__name__
        for p in params[1:]:
            assert p in (f.__doc__ or ""), (f.__name__, p)
