"""Independent contact regions for immobilizing planar articulated objects.

The Rust core of the ``chaingrasp`` command line, for Python::

    import chaingrasp
    model = chaingrasp.load("models/stapler.urdf")
    a = chaingrasp.analyze(model, mu=0.5, verify=1000)
    a.quality, [str(c) for c in a.contacts], [len(r) for r in a.regions]

* ``load(path, ...)`` -> ``Model``: bodies, joints, wrench-space dimension, ``boundary(body)``
  as numpy arrays.
* ``analyze(model, ...)`` -> ``Analysis``: a force-closure grasp (Algorithm 1), its independent
  contact regions (Algorithm 2), ``to_json()`` (the report of ``chaingrasp analyze --json``) and
  ``to_svg()``.
* ``check(model, ["BODY:INDEX", ...])`` -> ``Check``: a given grasp decided by hull and by LP.
* ``run_experiment(path, out=None, jobs=None)``: a YAML experiment's rows.

Options and results carry the command line's and the report's names. Bad models raise
``ModelError``, bad options ``SettingsError`` (both ``ValueError``). The work runs with the
interpreter released, so threads analyse in parallel.
"""

from ._chaingrasp import (
    Analysis,
    Check,
    Contact,
    ExperimentError,
    InternalError,
    Model,
    ModelError,
    Region,
    SettingsError,
    Verification,
    __version__,
    analyze,
    check,
    load,
    run_experiment,
)

__all__ = [
    "Analysis",
    "Check",
    "Contact",
    "ExperimentError",
    "InternalError",
    "Model",
    "ModelError",
    "Region",
    "SettingsError",
    "Verification",
    "__version__",
    "analyze",
    "check",
    "load",
    "run_experiment",
]
