"""Independent contact regions for immobilizing planar articulated objects (type stubs)."""

import os
import pathlib
from typing import (
    Any,
    Dict,
    Iterator,
    List,
    Literal,
    Mapping,
    Optional,
    Sequence,
    Tuple,
    Union,
    final,
)

import numpy as np
import numpy.typing as npt

__version__: str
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

_Path = Union[str, "os.PathLike[str]"]
_Floats = npt.NDArray[np.float64]
_Ints = npt.NDArray[np.int64]
_Bools = npt.NDArray[np.bool_]
_Joint = Union[float, str]
_ContactArg = Union[str, Tuple[Union[str, int], int], "Contact"]

class ModelError(ValueError):
    """A model file that cannot be loaded, configured or sampled; the message is the command
    line's one line, naming the file and the element."""

class ModelFileNotFoundError(ModelError, FileNotFoundError):
    """A model file that does not exist: a ModelError and a FileNotFoundError."""

class SettingsError(ValueError):
    """An option out of range or of the wrong form (what the command line refuses); one of the
    wrong type raises SettingsTypeError."""

class SettingsTypeError(SettingsError, TypeError):
    """An option of the wrong type (a str where a number belongs, ...): a SettingsError and a
    TypeError, its message naming the parameter."""

class ExperimentError(ValueError):
    """An experiment file that cannot be read: FILE:LINE:COLUMN: what is wrong."""

class InternalError(RuntimeError):
    """A bug in chaingrasp (a Rust panic), with its message; please report it."""

@final
class Model:
    """A planar articulated object loaded from URDF, posed at its joint values, with its
    sampled boundary Ω. Made by `load`; pass it to `analyze` and `check`. Pickles with its
    URDF text, so it unpickles in any folder without the file; mesh and outline files are read
    again where the first load found them."""

    @property
    def name(self) -> str:
        """The `<robot name>`."""
    @property
    def source(self) -> Optional["pathlib.Path"]:
        """The URDF file it was loaded from."""
    @property
    def outline_file(self) -> Optional["pathlib.Path"]:
        """The outline file that replaced the URDF geometry of some links, if any."""
    @property
    def bodies(self) -> List[str]:
        """Body names, parents first (a body is the links merged by fixed joints, named by its
        first link)."""
    @property
    def joints(self) -> List[str]:
        """Names of the moving joints (hinges and in-plane sliders), in body order."""
    @property
    def configuration(self) -> Mapping[str, float]:
        """Every moving joint's value, name -> radians (model units for a slider); read-only
        (a mapping proxy): `with_joints` returns the model at other values."""
    @property
    def limits(self) -> Dict[str, Optional[Tuple[float, float]]]:
        """Joint ranges, name -> (lower, upper), or None for a joint without limits."""
    @property
    def parents(self) -> Dict[str, Optional[str]]:
        """Each body's parent body (None for the root)."""
    @property
    def dimension(self) -> int:
        """The dimension of the generalized wrench space, n + 2 for n bodies."""
    @property
    def spacing(self) -> float:
        """The boundary spacing of Ω in model units."""
    @property
    def boundary_points(self) -> int:
        """Points of Ω over all bodies."""
    def boundary(self, body: Union[str, int]) -> Tuple[_Floats, _Floats]:
        """The sampled boundary of one body (name or number): `(points, normals)`, two float64
        arrays of shape (k, 2) in plane coordinates, inward unit normals. Row i is the point
        `BODY:i` of `check` and of the report."""
    def outline(self, body: Union[str, int]) -> List[_Floats]:
        """The body's outline as closed loops, each a float64 array of shape (k, 2) in plane
        coordinates whose last row joins its first: plot each loop closed, with no chords."""
    def perimeter(self, body: Union[str, int]) -> float:
        """The length of the body's outline (the union of its shapes, holes included)."""
    def boundary_length(self, body: Union[str, int]) -> float:
        """The length of the body's sampled boundary: what a region's boundary_fraction is a
        share of."""
    def inspect(self) -> Dict[str, Any]:
        """What `chaingrasp inspect --json` writes for this model at its configuration."""
    def with_joints(self, **joints: _Joint) -> "Model":
        """The same model at other joint values (`"30deg"` as on the command line)."""
    def posed(self, joints: Mapping[str, _Joint]) -> "Model":
        """The same model at the joint values of a mapping."""
    def _repr_svg_(self) -> str: ...
    def _repr_html_(self) -> str: ...

@final
class Contact:
    """One contact of a grasp. `str(contact)` is `"BODY:INDEX"`, as `check` takes it. Equal
    contacts (same body, index, point and normal) compare equal and hash alike."""

    def __init__(
        self, body: str, index: int, point: Tuple[float, float], normal: Tuple[float, float]
    ) -> None: ...

    @property
    def body(self) -> str:
        """The body's name."""
    @property
    def index(self) -> int:
        """Index among the body's boundary points: the INDEX of `BODY:INDEX`."""
    @property
    def point(self) -> _Floats:
        """Position, float64 array of shape (2,)."""
    @property
    def normal(self) -> _Floats:
        """Inward unit normal, float64 array of shape (2,)."""

@final
class Region:
    """One independent contact region: any choice of one point in every region is force-closure
    with quality at least `Analysis.min_quality`. `len(region)` is its number of points."""

    @property
    def contact(self) -> int:
        """The contact it belongs to (index into `Analysis.contacts`)."""
    @property
    def body(self) -> str:
        """The body's name."""
    @property
    def indices(self) -> _Ints:
        """Indices among the body's boundary points (int64) in boundary order, from one end of
        the stretch to the other, so `points` draws as a line; the contact is row `contact_row`
        (the JSON report lists it first and the rest outward)."""
    @property
    def contact_row(self) -> int:
        """The row of `indices`, `points` and `normals` that is the contact's own point."""
    @property
    def points(self) -> _Floats:
        """Positions in boundary order (rows as `indices`), float64 array of shape (k, 2)."""
    @property
    def normals(self) -> _Floats:
        """Inward unit normals (rows as `indices`), float64 array of shape (k, 2)."""
    @property
    def arc_length(self) -> float:
        """Arc length along the boundary, model units."""
    @property
    def boundary_fraction(self) -> float:
        """Share of its body's boundary length (the summary's "share"), 0 for a point alone."""
    @property
    def weakest(self) -> bool:
        """Whether this is the weakest region (the smallest share)."""
    def __len__(self) -> int: ...

@final
class Verification:
    """The sampling check of the regions (`verify=N`)."""

    @property
    def samples(self) -> int:
        """Grasps sampled, one point from every region."""
    @property
    def violations(self) -> int:
        """Sampled grasps that were not force-closure with quality >= min_quality (must be 0)."""
    @property
    def undecided(self) -> int:
        """Samples the hull-free test (9 or more bodies) could neither confirm nor refute."""
    @property
    def min_sampled_quality(self) -> float:
        """The lowest quality seen over the samples."""

@final
class Analysis:
    """What `analyze` found; the fields carry the names of the JSON report (`to_json()`);
    `str(analysis)` is the command line's text summary, its advice in Python's terms
    (`candidates=600`). Pickles with its model and its results: unpickling, in any folder,
    computes nothing and gives the same report, summary and picture."""

    @property
    def force_closure(self) -> bool:
        """Whether the final grasp is force-closure (hull test)."""
    @property
    def quality(self) -> Optional[float]:
        """Q of the final grasp, or None without a force-closure grasp."""
    @property
    def iterations(self) -> Optional[int]:
        """Grasps tried by the search."""
    @property
    def contacts(self) -> List[Contact]:
        """The final grasp's contacts."""
    @property
    def initial_contacts(self) -> List[Contact]:
        """The search's first grasp."""
    @property
    def regions(self) -> List[Region]:
        """The independent contact regions, one per contact (empty without a grasp)."""
    @property
    def weakest(self) -> Optional[Region]:
        """The weakest region (the smallest share of its body's boundary)."""
    @property
    def search(self) -> Dict[str, Any]:
        """iterations, region_basis and, under objective="regions", the region search's
        candidates, accepted, stopped_by_time, start_weakest_fraction, weakest_fraction and
        candidates_per_second."""
    @property
    def settings(self) -> Dict[str, Any]:
        """The report's settings plus verify and floor: {"kind", "value", "source"}."""
    @property
    def model(self) -> Model:
        """The model it analysed."""
    @property
    def min_quality(self) -> Optional[float]:
        """q_min, the quality every choice of one point per region keeps."""
    @property
    def verification(self) -> Optional[Verification]:
        """The sampling check (`verify=N`), or None."""
    @property
    def improvement(self) -> Optional[Dict[str, float]]:
        """`objective="quality"`: tries, accepted, quality_before, quality_after; else None."""
    @property
    def lp_force_closure(self) -> bool:
        """Whether the LP test also finds the final grasp force-closure."""
    @property
    def lp_margin(self) -> Optional[float]:
        """t* of the LP verdict."""
    @property
    def lp_ray_quality(self) -> Optional[float]:
        """The LP ray quality along the closest facet's normal (equals Q when FC)."""
    @property
    def timings(self) -> Dict[str, float]:
        """Stage times in milliseconds: load, synthesis (Algorithm 1), objective (the climb on Q
        or the region search), icr (Algorithm 2), lp, verify, total."""
    def to_json(self) -> str:
        """The JSON report (schema chaingrasp/report-v1) that `chaingrasp analyze --json`
        writes for the same model and options, timings apart."""
    def to_svg(self) -> str:
        """The SVG picture that `chaingrasp analyze --svg` draws."""
    def _repr_svg_(self) -> str: ...
    def _repr_html_(self) -> str: ...

@final
class SpatialModel:
    """A spatial articulated object loaded from URDF (docs/spatial.md): bodies in space, joints
    with any axes, each body's surface sampled evenly by area. `load` returns one for a model
    whose moving axes do not fit one plane (or with geometry="spatial"); pass it to `check`.
    Immutable; pickles with its URDF text."""

    @property
    def name(self) -> str:
        """The `<robot name>`."""
    @property
    def source(self) -> "pathlib.Path":
        """The URDF file it was loaded from."""
    @property
    def geometry(self) -> Literal["spatial"]:
        """Always "spatial"."""
    @property
    def geometry_reason(self) -> str:
        """Why the model is analysed in space: "asked for", or what geometry="auto" saw."""
    @property
    def bodies(self) -> List[str]:
        """Body names, the root first."""
    @property
    def joints(self) -> List[str]:
        """Names of the moving joints, in wrench-component order."""
    @property
    def configuration(self) -> Mapping[str, float]:
        """Every moving joint's value; read-only."""
    @property
    def limits(self) -> Dict[str, Optional[Tuple[float, float]]]:
        """Joint ranges, or None for a joint without limits."""
    @property
    def parents(self) -> Dict[str, Optional[str]]:
        """Each body's parent body (None for the root)."""
    @property
    def dimension(self) -> int:
        """The wrench space's dimension, 6 + the moving joints."""
    @property
    def spacing(self) -> float:
        """The spacing of Ω in model units."""
    @property
    def cone_edges(self) -> int:
        """The edges of the pyramid inscribed in each friction cone."""
    @property
    def samples(self) -> int:
        """Samples of Ω in all."""
    @property
    def axes(self) -> Tuple[_Floats, _Floats]:
        """The joints' unit axes and anchors in the world, two arrays of shape (k, 3)."""
    def surface(self, body: Union[str, int]) -> Tuple[_Floats, _Floats]:
        """One body's samples: (points, normals), arrays of shape (k, 3) in the world frame,
        inward unit normals; row i is the sample BODY:i."""
    def reachable(self, body: Union[str, int]) -> _Bools:
        """Which of one body's samples a finger reaches, shape (k,)."""
    def inspect(self) -> Dict[str, Any]:
        """What `chaingrasp inspect --json` writes (report-v2 without a grasp)."""
    def with_joints(self, **joints: _Joint) -> "SpatialModel":
        """The same model at other joint values."""
    def posed(self, joints: Mapping[str, _Joint]) -> "SpatialModel":
        """The same model at the joint values of a mapping."""
    def to_svg(self) -> str:
        """Three orthographic views and an isometric one, as SVG."""
    def _repr_svg_(self) -> str: ...

@final
class SpatialCheck:
    """A given grasp on a spatial model decided by the hull (or past its facet budget the LP)
    and by the LP (`chaingrasp check`, report-v2); `str(check)` is the command line's text."""

    @property
    def force_closure(self) -> bool:
        """The verdict of the method that decided."""
    @property
    def quality(self) -> Optional[float]:
        """Q when force-closure (a certified lower bound with method "lp-bound"), else None."""
    @property
    def method(self) -> Literal["qhull", "lp-bound"]:
        """Which test gave the verdict and Q."""
    @property
    def hull_verdict(self) -> Literal["fc", "not_fc", "undecided"]: ...
    @property
    def lp_verdict(self) -> Literal["fc", "not_fc", "undecided"]: ...
    @property
    def lp_margin(self) -> Optional[float]: ...
    @property
    def agree(self) -> bool: ...
    @property
    def rank(self) -> int: ...
    @property
    def dimension(self) -> int: ...
    @property
    def contacts(self) -> List[str]:
        """The contacts as "BODY:INDEX"."""
    @property
    def points(self) -> _Floats:
        """The contact points, shape (n, 3)."""
    @property
    def normals(self) -> _Floats:
        """The inward unit normals, shape (n, 3)."""
    @property
    def tangents(self) -> _Floats:
        """Each pyramid's first tangent, shape (n, 3)."""
    @property
    def wrenches(self) -> _Floats:
        """The primitive wrenches, shape (m, dimension)."""
    def to_json(self) -> str:
        """The report `chaingrasp check --json` writes (report-v2)."""
    def to_svg(self) -> str:
        """The picture `chaingrasp check --svg` writes."""
    def _repr_svg_(self) -> str: ...

@final
class SpatialAnalysis:
    """What `analyze` found on a spatial model (`chaingrasp analyze`, report-v2): the grasp, its
    verdicts, the floor and one patch a contact; `str(analysis)` is the command line's text."""

    @property
    def found(self) -> bool:
        """Whether a force-closure grasp was found."""
    @property
    def force_closure(self) -> bool: ...
    @property
    def quality(self) -> Optional[float]:
        """Q when force-closure (a certified lower bound with method "lp-bound"), else None."""
    @property
    def method(self) -> Literal["qhull", "lp-bound"]: ...
    @property
    def agree(self) -> bool:
        """Whether hull and LP agree."""
    @property
    def floor(self) -> Optional[float]:
        """q_min: every grasp of one sample a patch keeps Q >= q_min."""
    @property
    def dimension(self) -> int: ...
    @property
    def contacts(self) -> List[str]:
        """The contacts as "BODY:INDEX" (`check` takes them back)."""
    @property
    def points(self) -> _Floats:
        """The contact points, shape (n, 3)."""
    @property
    def normals(self) -> _Floats:
        """The inward unit normals, shape (n, 3)."""
    @property
    def regions(self) -> List[Dict[str, Any]]:
        """One patch a contact: contact, body, indices (int64 array), points, normals,
        tangents ((k, 3) arrays), areas ((k,) array), area, area_fraction, geodesic_radius,
        weakest; and between samples (docs/spatial.md §14): certified (int64 array of the
        body's sample indices that keep the guarantee with their margin), margins (their
        margins, float64 array) and certified_area_fraction; where to aim (aim, the body's
        sample index with the largest geodesic radius in the patch, and aim_radius); what
        limits the patch
        (docs/spatial.md §14): radius_limit (the distance no sound patch's radius may exceed,
        or None) and share_limit (for a patch under 1 % of its body, the share no sound patch
        of the grasp around its contact may exceed, or None)."""
    @property
    def weakest(self) -> Optional[int]:
        """The weakest patch's index."""
    @property
    def weakest_fraction(self) -> float:
        """The weakest patch's share of its body's surface area."""
    @property
    def verification(self) -> Optional[Dict[str, float]]:
        """The sampling check of `verify=N`."""
    @property
    def surface_verification(self) -> Optional[Dict[str, Any]]:
        """The check between samples of `verify_surface=N` (docs/spatial.md §14): samples,
        violations, min_sampled_quality, undecided, method, empty_patches; or None."""
    def summary(self) -> str:
        """The text `chaingrasp analyze` prints."""
    def to_json(self) -> str:
        """The report `chaingrasp analyze --json` writes (report-v2)."""
    def to_svg(self) -> str:
        """The picture `chaingrasp analyze --svg` writes."""
    def _repr_svg_(self) -> str: ...

@final
class Check:
    """The verdicts on one given grasp, hull and LP side by side (`chaingrasp check`)."""

    @property
    def hull_force_closure(self) -> bool:
        """Whether the hull test finds the grasp force-closure."""
    @property
    def lp_force_closure(self) -> bool:
        """Whether the LP test finds it force-closure."""
    @property
    def quality(self) -> Optional[float]:
        """Q when force-closure, else None."""
    @property
    def hull_quality(self) -> Optional[float]:
        """Signed distance from the origin to the closest hull facet (Q when FC, <= 0 else)."""
    @property
    def hull_verdict(self) -> Literal["fc", "not_fc", "undecided"]:
        """The hull verdict."""
    @property
    def lp_verdict(self) -> Literal["fc", "not_fc", "undecided"]:
        """The LP verdict."""
    @property
    def lp_margin(self) -> Optional[float]:
        """t* of the verdict LP (positive iff force-closure)."""
    @property
    def lp_ray_quality(self) -> Optional[float]:
        """The LP ray quality along the closest facet's normal (equals Q when FC)."""
    @property
    def qp_distance(self) -> Optional[float]:
        """The QP distance of the wrench hull from the origin (grasps that are not FC)."""
    @property
    def lp_distance(self) -> Optional[float]:
        """Deprecated name of qp_distance (a DeprecationWarning), kept for one release."""
    @property
    def agree(self) -> bool:
        """Whether the hull and LP verdicts agree."""
    @property
    def rank(self) -> int:
        """The linear rank of the primitive wrenches."""
    @property
    def contacts(self) -> List[Contact]:
        """The grasp's contacts."""
    @property
    def wrenches(self) -> _Floats:
        """The primitive wrenches whose convex hull decides, shape (m, dimension): two rows per
        contact (the edges of its friction cone; one with mu = 0)."""
    def to_json(self) -> str:
        """The JSON report that `chaingrasp check --json` writes for the same grasp."""

@final
class ExperimentResult:
    """What run_experiment returns; iterating, len() and indexing go over the rows."""

    @property
    def rows(self) -> List[Dict[str, Any]]:
        """One dict per run, in run order: the results.csv columns, with model (its name) and
        model_path, one numeric column per joint, and None for absent values."""
    @property
    def summary(self) -> Dict[str, Any]:
        """summary.json: counts and one line per model and rule with medians."""
    @property
    def violations(self) -> int:
        """Sampled grasps that broke the region guarantee, over all runs (must be 0)."""
    @property
    def disagreements(self) -> int:
        """Runs whose hull and LP verdicts disagree."""
    @property
    def failed(self) -> bool:
        """Whether the command line would exit 1 on this result."""
    @property
    def columns(self) -> List[str]:
        """The rows' column names, in order."""
    def to_pandas(self) -> Any:
        """The rows as a pandas DataFrame (needs pandas, not a dependency)."""
    def __len__(self) -> int: ...
    def __getitem__(self, k: int) -> Dict[str, Any]: ...
    def __iter__(self) -> Iterator[Dict[str, Any]]: ...

def load(
    path: _Path,
    joints: Optional[Mapping[str, _Joint]] = None,
    package_paths: Optional[Mapping[str, _Path]] = None,
    outlines: Optional[_Path] = None,
    spacing: Optional[float] = None,
    geometry: Optional[Literal["planar", "spatial", "auto"]] = None,
    cone_edges: Optional[int] = None,
) -> Union[Model, SpatialModel]:
    """Loads a URDF file as a planar model (Model) or a spatial one (SpatialModel).

    joints: name -> radians (model units for a slider) or text as on the command line
    ("30deg"); others are 0. package_paths: where `package://NAME/` mesh URIs point, NAME ->
    folder. outlines: an outline file (default: NAME.outlines.yaml beside NAME.urdf, when it
    exists; planar models only). spacing: spacing of Ω (default: median body perimeter / 300).
    geometry: "planar", "spatial" or "auto" (default: planar when every moving axis fits one
    plane). cone_edges: spatial models, the friction pyramid's edges (default 8, at least 3).
    Raises ModelFileNotFoundError, ModelError or SettingsError."""

def analyze(
    model: Union[Model, SpatialModel],
    mu: Optional[float] = None,
    seed: Optional[int] = None,
    contacts: Union[None, str, int, Mapping[str, int]] = None,
    rule: Optional[Literal["primitive", "paper"]] = None,
    min_quality_ratio: Optional[float] = None,
    min_quality: Optional[float] = None,
    objective: Optional[Literal["first", "quality", "regions"]] = None,
    search: Optional[Literal["paper", "random"]] = None,
    verify: Optional[int] = None,
    torque_scale: Union[None, Literal["auto"], float] = None,
    max_iterations: Optional[int] = None,
    candidates: Optional[int] = None,
    budget_ms: Optional[int] = None,
    improve: Optional[int] = None,
    covered: Optional[Literal["exclude", "allow"]] = None,
    finger_width: Optional[float] = None,
    verify_surface: Optional[int] = None,
    threads: Optional[int] = None,
) -> Union[Analysis, SpatialAnalysis]:
    """Finds a force-closure grasp (Algorithm 1) and its independent contact regions
    (Algorithm 2; patches on a spatial model, as a SpatialAnalysis), with the command line's
    options; None takes the library's default (the command line's). verify_surface: spatial
    models only, grasps of random surface points on the patches' certified pieces (SettingsError
    on a planar model). threads: the threads one analysis may use (default: every core; the
    result does not depend on it). Raises SettingsError naming the option for a bad value,
    SettingsTypeError (also a TypeError) for a value of the wrong type."""

def check(
    model: Union[Model, SpatialModel],
    contacts: Sequence[_ContactArg],
    mu: Optional[float] = None,
    torque_scale: Union[None, Literal["auto"], float] = None,
) -> Union[Check, SpatialCheck]:
    """Decides a given grasp by the convex hull and by linear programming (`chaingrasp
    check`), on the wrench table the model keeps per mu and torque scale. Raises SettingsError
    for an empty grasp or a contact that names no boundary point."""

def check_many(
    model: Model,
    grasps: Sequence[Sequence[_ContactArg]],
    mu: Optional[float] = None,
    torque_scale: Union[None, Literal["auto"], float] = None,
    jobs: Optional[int] = None,
) -> Dict[str, Union[_Bools, _Floats]]:
    """The hull test of many grasps at once, on worker threads: force_closure and quality (NaN
    when not FC) arrays, one entry per grasp, as check's hull_force_closure and quality (Q from
    the small hull where it serves, check's to a relative 1e-9; grasps refuted without a hull
    where a separating direction proves the hull's verdict). mu and torque_scale as for check;
    jobs: worker threads (default: all cores); the answers do not depend on it."""

def run_experiment(
    path: _Path,
    out: Optional[_Path] = None,
    jobs: Optional[int] = None,
) -> ExperimentResult:
    """Runs a YAML experiment (the format of `chaingrasp experiment`); with out, writes the
    command line's experiment.json, results.csv, results.jsonl, summary.json, summary.svg (and
    runs/ when the file's save: asks for them) there. Raises
    ExperimentError for a file that cannot be read or parsed."""
