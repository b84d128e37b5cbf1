"""Independent contact regions for immobilizing planar articulated objects.

The Rust core of the ``chaingrasp`` command line, for Python::

    import chaingrasp
    model = chaingrasp.load("models/stapler.urdf")
    a = chaingrasp.analyze(model, mu=0.5, verify=1000)
    a.quality, [str(c) for c in a.contacts], [len(r) for r in a.regions]

* ``load(path, ...)`` -> ``Model``: bodies, joints, limits, parents, wrench-space dimension,
  ``boundary(body)`` and ``outline(body)`` as numpy arrays, ``inspect()``, and
  ``with_joints(...)`` for the model at other joint values. A model whose moving axes do not
  fit one plane (or ``geometry="spatial"``) loads as a ``SpatialModel``: ``surface(body)`` gives
  arrays of shape (n, 3), ``check`` on it gives a ``SpatialCheck`` and ``analyze`` a
  ``SpatialAnalysis`` (the grasp and one patch a contact, as numpy arrays).
* ``analyze(model, ...)`` -> ``Analysis``: a force-closure grasp (Algorithm 1), its independent
  contact regions (Algorithm 2) with the weakest marked, the settings and the search's
  statistics; ``str(analysis)`` is the command line's summary, ``to_json()`` its report and
  ``to_svg()`` its picture (Jupyter draws both models and analyses inline).
* ``check(model, ["BODY:INDEX", ...])`` -> ``Check``: a given grasp decided by hull and by LP;
  ``check_many(model, grasps)`` decides thousands by the hull at once.
* ``run_experiment(path, out=None, jobs=None)`` -> ``ExperimentResult``: a YAML experiment's
  rows, summary and violations.

Options and results carry the command line's and the report's names. Bad models raise
``ModelError`` (``ModelFileNotFoundError`` for a missing file), bad options ``SettingsError``
(both ``ValueError``); an option of the wrong type raises ``SettingsTypeError``, a
``SettingsError`` that is also a ``TypeError``. The work runs with the interpreter released, so
threads analyse in parallel. Models, analyses and checks pickle; a pickle carries the model's
URDF text and an analysis's results, so it unpickles in any folder without computing again.
"""

from ._chaingrasp import (
    Analysis,
    Check,
    Contact,
    ExperimentError,
    ExperimentResult,
    InternalError,
    Model,
    ModelError,
    ModelFileNotFoundError,
    Region,
    SettingsError,
    SettingsTypeError,
    SpatialAnalysis,
    SpatialCheck,
    SpatialModel,
    Verification,
    __version__,
    analyze,
    check,
    check_many,
    load,
    run_experiment,
)

__all__ = [
    "Analysis",
    "Check",
    "Contact",
    "ExperimentError",
    "ExperimentResult",
    "InternalError",
    "Model",
    "ModelError",
    "ModelFileNotFoundError",
    "Region",
    "SettingsError",
    "SettingsTypeError",
    "SpatialAnalysis",
    "SpatialCheck",
    "SpatialModel",
    "Verification",
    "__version__",
    "analyze",
    "check",
    "check_many",
    "load",
    "run_experiment",
]
