"""Independent contact regions for immobilizing planar articulated objects (type stubs)."""

import os
import pathlib
from typing import Dict, List, Literal, Mapping, Optional, Sequence, Tuple, Union, final

import numpy as np
import numpy.typing as npt

__version__: str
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

_Path = Union[str, "os.PathLike[str]"]
_Floats = npt.NDArray[np.float64]
_Ints = npt.NDArray[np.int64]

class ModelError(ValueError):
    """A model file that cannot be loaded, configured or sampled; the message is the command
    line's one line, naming the file and the element."""

class SettingsError(ValueError):
    """An option out of range or of the wrong form (what the command line refuses)."""

class ExperimentError(ValueError):
    """An experiment file that cannot be read: FILE:LINE:COLUMN: what is wrong."""

class InternalError(RuntimeError):
    """A bug in chaingrasp (a Rust panic), with its message; please report it."""

@final
class Model:
    """A planar articulated object loaded from URDF, posed at its joint values, with its
    sampled boundary Ω. Made by `load`; pass it to `analyze` and `check`."""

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
    def configuration(self) -> Dict[str, float]:
        """Every moving joint's value, name -> radians (model units for a slider)."""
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

@final
class Contact:
    """One contact of a grasp. `str(contact)` is `"BODY:INDEX"`, as `check` takes it."""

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
        """Indices among the body's boundary points (int64), the contact's own first."""
    @property
    def points(self) -> _Floats:
        """Positions, float64 array of shape (k, 2)."""
    @property
    def normals(self) -> _Floats:
        """Inward unit normals, float64 array of shape (k, 2)."""
    @property
    def arc_length(self) -> float:
        """Arc length along the boundary, model units."""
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
    """What `analyze` found; the fields carry the names of the JSON report (`to_json()`)."""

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
        """Stage times in milliseconds: load, synthesis, icr, lp, verify, total."""
    def to_json(self) -> str:
        """The JSON report (schema chaingrasp/report-v1) that `chaingrasp analyze --json`
        writes for the same model and options, timings apart."""
    def to_svg(self) -> str:
        """The SVG picture that `chaingrasp analyze --svg` draws."""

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
    def lp_distance(self) -> Optional[float]:
        """The QP distance of the wrench hull from the origin (grasps that are not FC)."""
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

def load(
    path: _Path,
    joints: Optional[Mapping[str, float]] = None,
    package_paths: Optional[Mapping[str, _Path]] = None,
    outlines: Optional[_Path] = None,
    spacing: Optional[float] = None,
) -> Model:
    """Loads a URDF file as a planar model.

    joints: name -> radians (model units for a slider); others are 0. package_paths: where
    `package://NAME/` mesh URIs point, NAME -> folder. outlines: an outline file (default:
    NAME.outlines.yaml beside NAME.urdf, when it exists). spacing: boundary spacing of Ω
    (default: median body perimeter / 300). Raises ModelError or SettingsError."""

def analyze(
    model: Model,
    mu: float = 0.5,
    seed: int = 1,
    contacts: Union[str, int, Mapping[str, int]] = "auto",
    rule: Literal["primitive", "paper"] = "primitive",
    min_quality_ratio: Optional[float] = None,
    min_quality: Optional[float] = None,
    objective: Literal["first", "quality", "regions"] = "first",
    search: Literal["paper", "random"] = "paper",
    verify: int = 0,
    torque_scale: Union[Literal["auto"], float] = "auto",
    max_iterations: int = 20000,
    candidates: Optional[int] = None,
    budget_ms: Optional[int] = None,
) -> Analysis:
    """Finds a force-closure grasp (Algorithm 1) and its independent contact regions
    (Algorithm 2), with the command line's options and defaults.

    contacts: "auto", a total N, "BODY=K,..." or a dict body -> count. min_quality_ratio: R in
    q_min = R·Q, 0 < R <= 1 (default 1). min_quality: an absolute q_min (excludes
    min_quality_ratio). objective: "first" (the paper's pipeline), "quality" (a seeded hill climb
    raising Q before the regions; the command line's --improve 300) or "regions" (the grasp whose
    weakest region is largest at the floor). verify: grasps sampled from the regions and checked.
    candidates: the objective's candidate count (300 moves for "quality", 600 grasps for
    "regions"). budget_ms: a wall-time cap on the region search. No grasp within max_iterations is an answer
    (force_closure False). Raises SettingsError for bad options."""

def check(
    model: Model,
    contacts: Sequence[Union[str, Contact]],
    mu: float = 0.5,
    torque_scale: Union[Literal["auto"], float] = "auto",
) -> Check:
    """Decides a given grasp, contacts as "BODY:INDEX" (or Contact objects), by the convex hull
    and by linear programming (`chaingrasp check`). Raises SettingsError for a contact that
    names no boundary point."""

def run_experiment(
    path: _Path,
    out: Optional[_Path] = None,
    jobs: Optional[int] = None,
) -> List[Dict[str, Union[str, int, float, bool, None]]]:
    """Runs a YAML experiment (the format of `chaingrasp experiment`) and returns one dict per
    run, in run order, with the columns of results.csv. out: a folder to write results.csv and
    results.jsonl to, in the command line's format. jobs: worker threads (default: all
    cores). Raises ExperimentError for a file that cannot be read or parsed."""
