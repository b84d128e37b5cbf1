//! The JSON report, schema `chaingrasp/report-v1` (documented in `docs/report-v1.md`).
//!
//! All coordinates are plane coordinates; normals are inward unit normals; `reference` is the
//! world position of a body's proximal joint (for the root: its torque reference point). Maps are
//! ordered, so the same inputs give byte-identical reports apart from `timings_ms`.

use crate::analysis::RegionBasisInfo;
use crate::analysis::{Analysis, AnalysisSettings, FloorBase, QualityFloor};
use crate::closure::{HullAnalysis, LpAnalysis};
use crate::math::{Point2, Real, Vector2};
use crate::planar::boundary::Boundary;
use crate::planar::kinematics::PosedModel;
use crate::planar::model::{JointKind, LoopKind};
use crate::planar::wrench::WrenchSpace;
use crate::regions::{boundary_fraction, region_arc_length, ContactRegion, Verification};
use crate::synthesis::SearchMethod;
use serde::Serialize;
use std::collections::BTreeMap;

/// The schema identifier.
pub const SCHEMA: &str = "chaingrasp/report-v1";

/// `model`: the object at its configuration.
#[derive(Clone, Debug, Serialize)]
pub struct ModelReport {
    /// `<robot name>`.
    pub name: String,
    /// The file it came from.
    pub source: Option<String>,
    /// The outline file that replaced URDF geometry of some links, if any.
    pub outline_file: Option<String>,
    /// The plane normal in URDF coordinates.
    pub plane_normal: [Real; 3],
    /// The plane's axes `u`, `v` in URDF coordinates.
    pub plane_axes: [[Real; 3]; 2],
    /// Bodies, parents first.
    pub bodies: Vec<BodyReport>,
    /// Moving joints.
    pub joints: Vec<JointReport>,
    /// Joint values by name.
    pub configuration: BTreeMap<String, Real>,
    /// The boundary spacing of `Ω`.
    pub spacing: Real,
    /// The joints of a planar floating base that loading dropped (empty when none).
    pub floating_base: Vec<String>,
    /// What loading noticed and worked around, one line each (empty when nothing).
    pub warnings: Vec<String>,
    /// The loop joints of a closed chain at the configuration (absent for a tree).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub loops: Vec<LoopReport>,
    /// How the loops were closed (absent for a tree).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub loop_closure: Option<ClosureReport>,
}

/// One body.
#[derive(Clone, Debug, Serialize)]
pub struct BodyReport {
    /// Name (its first link).
    pub name: String,
    /// URDF links merged into it.
    pub links: Vec<String>,
    /// Parent body name.
    pub parent: Option<String>,
    /// Joint to the parent.
    pub joint: Option<String>,
    /// `Q_m` in plane coordinates.
    pub reference: [Real; 2],
    /// Points of `Ω` on this body.
    pub boundary_points: usize,
    /// Number of shapes (pieces) whose union is its outline.
    pub shapes: usize,
    /// Outline length: the perimeter of the union of its shapes ([`PlanarModel::perimeter`]).
    ///
    /// [`PlanarModel::perimeter`]: crate::planar::model::PlanarModel::perimeter
    pub outline_length: Real,
    /// Its points of `Ω` inside another body's outline at the configuration, which no finger
    /// reaches (`docs/conventions.md` §7).
    pub covered_points: usize,
    /// Its outline at the configuration, in plane coordinates: loops of `[x, y]`, outer loops
    /// counter-clockwise, holes clockwise ([`PosedModel::outline`]).
    pub outline: Vec<Vec<[Real; 2]>>,
}

/// One moving joint.
#[derive(Clone, Debug, Serialize)]
pub struct JointReport {
    /// Name.
    pub name: String,
    /// `revolute` or `prismatic`.
    pub kind: &'static str,
    /// Parent body (`null`: a geometry-less world).
    pub parent: Option<String>,
    /// Child body.
    pub child: String,
    /// Value at the configuration.
    pub value: Real,
    /// `[lower, upper]`, or `null` for none.
    pub limits: Option<[Real; 2]>,
    /// Position at the configuration, plane coordinates.
    pub position: [Real; 2],
    /// `true` when the value was solved to close the loops (absent for a tree).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub solved: Option<bool>,
}

/// One entry of the report's `model.loops` (`docs/report-v1.md`).
#[derive(Clone, Debug, Serialize)]
pub struct LoopReport {
    /// The `<loop_joint>` name.
    pub name: String,
    /// `revolute` or `prismatic`.
    pub kind: &'static str,
    /// The two bodies, `link1`'s first.
    pub bodies: [String; 2],
    /// The joint point at the configuration, plane coordinates: a hinge's pin, a slider's frame
    /// origin on the second body.
    pub position: [Real; 2],
    /// A slider's unit direction at the configuration; absent for a hinge.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub axis: Option<[Real; 2]>,
    /// The assembly branch ([`LoopClosure::branches`](crate::planar::kinematics::LoopClosure::branches)).
    pub branch: i8,
}

/// The report's `model.loop_closure`: how the loops were closed.
#[derive(Clone, Debug, Serialize)]
pub struct ClosureReport {
    /// The joints solved for, by name.
    pub solved: Vec<String>,
    /// The largest residual of the loop equations, in model units.
    pub residual: Real,
    /// The degrees of freedom by the constraint rank.
    pub dof: usize,
    /// Grübler's count.
    pub grubler_dof: i64,
}

/// `wrench_space`.
#[derive(Clone, Debug, Serialize)]
pub struct WrenchSpaceReport {
    /// `n + 2`; `3 + DOF` for a closed chain.
    pub dimension: usize,
    /// λ.
    pub torque_scale: Real,
    /// What each component is: `fx`, `fy`, then `angle:BODY` or `slide:BODY`. For a closed chain
    /// these are the tree's components, the rows of `feasible_motions`.
    pub components: Vec<String>,
    /// The mechanism's degrees of freedom: `dimension − 3`.
    pub dof: usize,
    /// A closed chain's orthonormal feasible-motion basis `N`, one row per tree component and one
    /// column per wrench coordinate: a wrench is `Nᵀ` times the tree's (conventions §8).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub feasible_motions: Option<Vec<Vec<Real>>>,
}

/// One contact.
#[derive(Clone, Debug, Serialize)]
pub struct ContactReport {
    /// Body name.
    pub body: String,
    /// Index among the body's boundary points (stable across configurations).
    pub index: usize,
    /// Position.
    pub point: [Real; 2],
    /// Inward unit normal.
    pub normal: [Real; 2],
}

/// The hull test's answer.
#[derive(Clone, Debug, Serialize)]
pub struct HullReport {
    /// `qhull` (the hull, exact `Q`), or `lp-bound` (above the hull's dimension limit: the verdict
    /// LP, and `quality` a certified lower bound on `Q`).
    pub method: &'static str,
    /// `fc`, `not_fc`, `undecided`.
    pub verdict: &'static str,
    /// In words.
    pub detail: String,
    /// Linear rank of `W_p`.
    pub rank: usize,
    /// Distance to the closest facet (`Q` when FC; ≤ 0 otherwise).
    pub quality: Option<Real>,
    /// Number of facets.
    pub facets: usize,
    /// Unit normal of `F_Q`.
    pub closest_facet_normal: Option<Vec<Real>>,
    /// Present when Qhull failed on the wrenches as given and built the hull of a seeded
    /// perturbation of them: the largest coordinate change (`quality` is lowered to match).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub joggle: Option<Real>,
}

/// The LP test's answer.
#[derive(Clone, Debug, Serialize)]
pub struct LpReport {
    /// `fc`, `not_fc`, `undecided`.
    pub verdict: &'static str,
    /// The solver status.
    pub status: crate::closure::LpStatus,
    /// `t*` of the verdict LP.
    pub margin: Option<Real>,
    /// Ray quality along the normal of `F_Q` (equals `Q` for FC grasps).
    pub ray_quality: Option<Real>,
    /// QP distance from closure (for grasps that are not FC).
    pub distance: Option<Real>,
    /// Whether hull and LP verdicts agree.
    pub agrees_with_hull: bool,
}

/// `grasp`.
#[derive(Clone, Debug, Serialize)]
pub struct GraspReport {
    /// Hull verdict is FC.
    pub force_closure: bool,
    /// `Q` (hull), when FC.
    pub quality: Option<Real>,
    /// Grasps tried by the search (absent for `check`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub iterations: Option<usize>,
    /// The contacts.
    pub contacts: Vec<ContactReport>,
    /// The quality improvement between Algorithms 1 and 2, when it ran: `tries`, `accepted`,
    /// `quality_before`, `quality_after`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub improvement: Option<BTreeMap<&'static str, Real>>,
    /// The search's first grasp (absent for `check`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub initial_contacts: Option<Vec<ContactReport>>,
    /// Which facets the regions were computed from (absent for `check`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub region_basis: Option<RegionBasisReport>,
    /// What the region search did (`--objective regions` only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub region_search: Option<RegionSearchJson>,
    /// Hull test.
    pub hull: HullReport,
    /// LP test.
    pub lp: LpReport,
}

/// `grasp.region_basis`.
#[derive(Clone, Debug, Serialize)]
pub struct RegionBasisReport {
    /// `none`, `full_hull`, `sub_polytope` or `balls`.
    pub kind: &'static str,
    /// Primitive wrenches in the sub-polytope.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rows: Option<usize>,
    /// Primitive wrenches of the grasp.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub of: Option<usize>,
    /// Facets of the sub-polytope.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub facets: Option<usize>,
}

/// `grasp.region_search`.
#[derive(Clone, Debug, Serialize)]
pub struct RegionSearchJson {
    /// Candidate grasps evaluated.
    pub candidates: usize,
    /// Moves kept.
    pub accepted: usize,
    /// The weakest region's share of its body's boundary for the best start grasp (Algorithm
    /// 1's, or the same after the hill climb on `Q`), at the floor.
    pub start_weakest_fraction: Real,
    /// Whether the wall-time budget stopped the search before the candidate count.
    pub stopped_by_time: bool,
}

/// `objective`: what the grasp was chosen for and the floor every region keeps.
#[derive(Clone, Debug, Serialize)]
pub struct ObjectiveReport {
    /// `first`, `quality` or `regions`.
    pub name: &'static str,
    /// `q_min`, when a grasp was found.
    pub floor: Option<Real>,
    /// Where the floor came from: `ratio` (`R·Q₀`, `Q₀` as `floor_base` says) or `absolute`
    /// (`--min-quality`).
    pub floor_source: &'static str,
    /// `R`, for a ratio floor.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub floor_ratio: Option<Real>,
    /// What a ratio floor multiplies, when a grasp was found: `algorithm1` (`Q` of Algorithm 1's
    /// grasp at this seed: objectives `first` and `quality`) or `starts_median` (the median `Q`
    /// of Algorithm 1's grasps from the seeds of `floor_starts`: objective `regions`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub floor_base: Option<&'static str>,
    /// Algorithm 1 from fixed seeds, whatever `--seed` (objective `regions`): the median of their
    /// `Q` is the ratio floor's base, and their grasps are among the search's starts.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub floor_starts: Option<FloorStartsReport>,
    /// `Q` of Algorithm 1's grasp, before the objective changed it.
    pub algorithm1_quality: Option<Real>,
    /// The region search's evidence, for `regions`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub search: Option<SearchEvidenceReport>,
}

/// `objective.floor_starts`: Algorithm 1 from the fixed seeds of the region search's floor.
#[derive(Clone, Debug, Serialize)]
pub struct FloorStartsReport {
    /// The seeds, in order.
    pub seeds: Vec<u64>,
    /// `Q` of each seed's grasp (its certified lower bound without a hull), `null` where
    /// Algorithm 1 found no force-closure grasp within its iteration bound.
    pub qualities: Vec<Option<Real>>,
    /// Their median over the seeds that found a grasp.
    pub median_quality: Option<Real>,
}

/// `objective.search`: what the region search did and how close to the optimum it got.
#[derive(Clone, Debug, Serialize)]
pub struct SearchEvidenceReport {
    /// Candidate grasps evaluated (the deterministic count, unless time stopped it first).
    pub candidates: usize,
    /// The candidate budget (`--candidates`).
    pub budget: usize,
    /// Candidates a witness direction refused without a hull.
    pub refused_without_hull: usize,
    /// Hulls built for the floor test.
    pub hulls: usize,
    /// Candidates whose regions were computed.
    pub scored: usize,
    /// Candidates refused because two contacts stood closer than the finger width.
    pub too_close: usize,
    /// The weakest region's share for the best start grasp.
    pub start_weakest_fraction: Real,
    /// The final grasp's weakest region's share.
    pub weakest_fraction: Real,
    /// The lattice phase, when the plan allowed one.
    pub lattice: Option<LatticeReport>,
    /// The refinement, when it ran: a finer lattice and climbs from its best grasps, on top of
    /// the budget (`docs/regions.md` §4.1).
    pub refinement: Option<RefinementReport>,
    /// An upper bound on the weakest region's share of every ICR set of this contact plan at
    /// this floor (the lattice's box bound), when computed.
    pub bound_fraction: Option<Real>,
    /// `weakest_fraction / bound_fraction`: the search reached at least this share of the
    /// optimum.
    pub of_bound: Option<Real>,
    /// Whether the best grasp came in the last tenth of the budget, so more candidates would
    /// likely help.
    pub still_improving: bool,
    /// Whether the wall-time budget stopped the search.
    pub stopped_by_time: bool,
}

/// `objective.search.refinement`: the finer lattice and its climbs after the first climbs.
#[derive(Clone, Debug, Serialize)]
pub struct RefinementReport {
    /// The finer lattice, as `objective.search.lattice` reports the first.
    pub lattice: LatticeReport,
    /// Candidates it added to the budget (its lattice grasps and its climbs' moves).
    pub candidates: usize,
    /// Whether its grasp replaced the first climbs' (it is kept only when better).
    pub improved: bool,
}

/// `objective.search.lattice`: the coarse lattice every grasp of which was tested.
#[derive(Clone, Debug, Serialize)]
pub struct LatticeReport {
    /// Per body of the plan: lattice points and the largest gap between them, in boundary points.
    pub bodies: BTreeMap<String, LatticeBodyReport>,
    /// Grasps of the plan on the lattice.
    pub grasps: usize,
    /// Of them, tested against the floor.
    pub tested: usize,
    /// Of them, shown below the floor.
    pub refuted: usize,
    /// Lattice grasps whose regions were computed at full resolution.
    pub scored: usize,
    /// Whether `optimum_weakest_fraction` is proven the best over all lattice grasps.
    pub exhaustive: bool,
    /// The best lattice grasp's weakest region's share (at full resolution).
    pub optimum_weakest_fraction: Option<Real>,
}

/// One body's lattice.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct LatticeBodyReport {
    /// Lattice points.
    pub points: usize,
    /// Boundary points from one lattice point to the next, at most.
    pub gap: usize,
}

fn objective_report(a: &Analysis<'_>, settings: &AnalysisSettings) -> ObjectiveReport {
    let weakest = a
        .weakest_region()
        .map_or(0.0, |k| boundary_fraction(&a.boundary, &a.regions[k]));
    let bodies = a.posed.model().bodies();
    objective_report_of(
        ObjectiveParts {
            min_quality: a.min_quality,
            floor_base: a.floor_base,
            floor_starts: a.floor_starts.as_ref(),
            algorithm1_quality: a.algorithm1_quality,
            region_search: a.region_search.as_ref(),
            weakest,
        },
        settings,
        &|b| bodies[b].name.clone(),
    )
}

/// What [`objective_report_of`] reads of an analysis of either geometry.
pub(crate) struct ObjectiveParts<'a> {
    pub(crate) min_quality: Option<Real>,
    pub(crate) floor_base: Option<FloorBase>,
    pub(crate) floor_starts: Option<&'a crate::analysis::FloorStarts>,
    pub(crate) algorithm1_quality: Option<Real>,
    pub(crate) region_search: Option<&'a crate::analysis::RegionSearchReport>,
    /// The weakest region's share (0 without regions).
    pub(crate) weakest: Real,
}

/// The `objective` object of an analysis of either geometry; `body_name` names body `b`.
pub(crate) fn objective_report_of(
    a: ObjectiveParts<'_>,
    settings: &AnalysisSettings,
    body_name: &dyn Fn(usize) -> String,
) -> ObjectiveReport {
    let (floor_source, floor_ratio) = match settings.floor() {
        QualityFloor::Ratio(r) => ("ratio", Some(r)),
        QualityFloor::Absolute(_) => ("absolute", None),
    };
    let weakest = a.weakest;
    ObjectiveReport {
        name: settings.objective().label(),
        floor: a.min_quality,
        floor_source,
        floor_ratio,
        floor_base: a.floor_base.map(|b| match b {
            FloorBase::Algorithm1 => "algorithm1",
            FloorBase::StartsMedian => "starts_median",
        }),
        floor_starts: a.floor_starts.map(|f| FloorStartsReport {
            seeds: f.runs.iter().map(|r| r.seed).collect(),
            qualities: f
                .runs
                .iter()
                .map(|r| r.found.as_ref().map(|&(_, q)| q))
                .collect(),
            median_quality: f.median(),
        }),
        algorithm1_quality: a.algorithm1_quality,
        search: a.region_search.map(|r| {
            let bound = r.lattice.as_ref().map(|l| l.bound);
            SearchEvidenceReport {
                candidates: r.candidates,
                budget: r.budget,
                refused_without_hull: r.counts.refused_without_hull,
                hulls: r.counts.hulls,
                scored: r.counts.scored,
                too_close: r.counts.too_close,
                start_weakest_fraction: r.start_weakest,
                weakest_fraction: weakest,
                lattice: r.lattice.as_ref().map(|l| lattice_report(l, body_name)),
                refinement: r.refinement.as_ref().map(|f| RefinementReport {
                    lattice: lattice_report(&f.lattice, body_name),
                    candidates: f.candidates,
                    improved: f.improved,
                }),
                bound_fraction: bound,
                of_bound: bound.filter(|&b| b > 0.0).map(|b| (weakest / b).min(1.0)),
                still_improving: r.still_improving,
                stopped_by_time: r.stopped_by_time,
            }
        }),
    }
}

/// The report of a lattice phase; `body_name` names body `b`.
fn lattice_report(
    l: &crate::objective::LatticeEvidence,
    body_name: &dyn Fn(usize) -> String,
) -> LatticeReport {
    LatticeReport {
        bodies: l
            .bodies
            .iter()
            .map(|b| {
                (
                    body_name(b.body),
                    LatticeBodyReport {
                        points: b.points,
                        gap: b.gap,
                    },
                )
            })
            .collect(),
        grasps: l.grasps,
        tested: l.tested,
        refuted: l.refuted,
        scored: l.scored,
        exhaustive: l.exhaustive,
        optimum_weakest_fraction: l.optimum.map(|o| o.weakest),
    }
}

pub(crate) fn region_basis_report(b: &RegionBasisInfo) -> RegionBasisReport {
    let (kind, rows, of, facets) = match *b {
        RegionBasisInfo::FullHull => ("full_hull", None, None, None),
        RegionBasisInfo::SubPolytope { rows, of, facets } => {
            ("sub_polytope", Some(rows), Some(of), Some(facets))
        }
        RegionBasisInfo::Balls => ("balls", None, None, None),
        _ => ("none", None, None, None),
    };
    RegionBasisReport {
        kind,
        rows,
        of,
        facets,
    }
}

/// One ICR.
#[derive(Clone, Debug, Serialize)]
pub struct RegionReport {
    /// The contact it belongs to (index into `grasp.contacts`).
    pub contact: usize,
    /// Body name.
    pub body: String,
    /// Indices among the body's boundary points, the contact's own first.
    pub indices: Vec<usize>,
    /// Positions.
    pub points: Vec<[Real; 2]>,
    /// Inward unit normals.
    pub normals: Vec<[Real; 2]>,
    /// Arc length along the boundary, in model units.
    pub arc_length: Real,
    /// The region's share of its body's boundary length (0 for the contact point alone).
    pub boundary_fraction: Real,
    /// Whether this is the weakest region (the smallest share; it sets the grasp's tolerance).
    pub weakest: bool,
}

/// `settings`.
#[derive(Clone, Debug, Serialize)]
pub struct SettingsReport {
    /// μ.
    pub mu: Real,
    /// λ.
    pub torque_scale: Real,
    /// Where torques are measured from.
    pub torque_reference: &'static str,
    /// Region rule.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rule: Option<&'static str>,
    /// Absolute `q_min`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub min_quality: Option<Real>,
    /// `R`, when the floor is a ratio of `Q` (absent with an absolute `--min-quality`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub min_quality_ratio: Option<Real>,
    /// `first`, `quality` or `regions`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub objective: Option<&'static str>,
    /// Candidate grasps the objective evaluates (absent for `first`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub candidates: Option<usize>,
    /// Seed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
    /// Contacts per body.
    pub contacts: BTreeMap<String, usize>,
    /// `paper` or `random`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub search: Option<&'static str>,
    /// The iteration bound.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_iterations: Option<usize>,
    /// Covered boundary points: `exclude` or `allow` (`docs/conventions.md` §7).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub covered: Option<&'static str>,
    /// The finger width in model units (0: no limit), `docs/conventions.md` §9.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub finger_width: Option<Real>,
    /// Relative closure tolerance.
    pub closure_tolerance: Real,
}

/// `verification`.
#[derive(Clone, Debug, Serialize)]
pub struct VerificationReport {
    /// Grasps sampled.
    pub samples: usize,
    /// Sampled grasps not FC with quality ≥ `min_quality`.
    pub violations: usize,
    /// The lowest quality seen.
    pub min_sampled_quality: Real,
    /// Samples the hull-free test could neither confirm nor refute (always 0 with the hull).
    pub undecided: usize,
}

/// The whole report.
#[derive(Clone, Debug, Serialize)]
pub struct Report {
    /// [`SCHEMA`].
    pub schema: &'static str,
    /// The model.
    pub model: ModelReport,
    /// Settings.
    pub settings: SettingsReport,
    /// The wrench space.
    pub wrench_space: WrenchSpaceReport,
    /// The grasp.
    pub grasp: GraspReport,
    /// What the grasp was chosen for, the floor and where it came from, and the region
    /// search's evidence (analyze only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub objective: Option<ObjectiveReport>,
    /// The ICRs (analyze only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub icrs: Option<Vec<RegionReport>>,
    /// The smallest distance between points of two different regions (analyze only, with two
    /// regions or more): at least `settings.finger_width`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub icr_separation: Option<Real>,
    /// The sampling check (when asked).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub verification: Option<VerificationReport>,
    /// Stage times in milliseconds (the only part that varies between identical runs).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub timings_ms: Option<BTreeMap<&'static str, Real>>,
}

/// The text of a report file: pretty-printed JSON with a final newline, as `chaingrasp` writes
/// `--json` files (and the Python package's `to_json()` returns).
pub fn to_json(value: &impl Serialize) -> String {
    let mut s = serde_json::to_string_pretty(value).expect("reports serialize");
    s.push('\n');
    s
}

/// A number as a person reads it: round-off around zero (`−0`, `4e-16`) printed as `0`.
/// Plane axes are unit vectors and limits are radians or model units, so `1e-12` is noise.
fn tidy(x: Real) -> Real {
    if x.abs() < 1e-12 {
        0.0
    } else {
        x
    }
}

fn p2(p: &Point2) -> [Real; 2] {
    [p.x, p.y]
}
fn v2(v: &Vector2) -> [Real; 2] {
    [v.x, v.y]
}

/// The `model` object.
pub fn model_report(posed: &PosedModel<'_>, boundary: &Boundary) -> ModelReport {
    let m = posed.model();
    let name = |b: usize| m.bodies()[b].name.clone();
    let plane = m.plane();
    ModelReport {
        name: m.name().to_string(),
        source: m.source().map(|p| p.display().to_string()),
        outline_file: m.outline_file().map(|p| p.display().to_string()),
        plane_normal: [plane.normal.x, plane.normal.y, plane.normal.z].map(tidy),
        plane_axes: [
            [plane.u.x, plane.u.y, plane.u.z].map(tidy),
            [plane.v.x, plane.v.y, plane.v.z].map(tidy),
        ],
        bodies: m
            .bodies()
            .iter()
            .enumerate()
            .map(|(b, body)| BodyReport {
                name: body.name.clone(),
                links: body.links.clone(),
                parent: body.parent.map(name),
                joint: body.joint.map(|j| m.joints()[j].name.clone()),
                reference: p2(&posed.reference(b)),
                boundary_points: boundary.body_range(b).len(),
                shapes: body.shapes.len(),
                outline_length: m.perimeter(b),
                covered_points: boundary.covered_count(b),
                outline: posed
                    .outline(b)
                    .iter()
                    .map(|l| l.iter().map(p2).collect())
                    .collect(),
            })
            .collect(),
        joints: m
            .joints()
            .iter()
            .enumerate()
            .map(|(j, joint)| JointReport {
                name: joint.name.clone(),
                kind: match joint.kind {
                    JointKind::Revolute { .. } => "revolute",
                    JointKind::Prismatic { .. } => "prismatic",
                },
                parent: joint.parent.map(name),
                child: name(joint.child),
                value: posed.joint_values()[j],
                limits: joint.limits.map(|(a, b)| [tidy(a), tidy(b)]),
                position: p2(&(posed.pose(joint.child) * joint.anchor)),
                solved: posed.loop_closure().map(|c| c.solved.contains(&j)),
            })
            .collect(),
        configuration: posed
            .configuration()
            .iter()
            .map(|(k, v)| (k.to_string(), v))
            .collect(),
        spacing: boundary.spacing(),
        floating_base: m.floating_base().to_vec(),
        warnings: m.warnings().to_vec(),
        loops: loop_reports(posed),
        loop_closure: closure_report(posed),
    }
}

/// `model.loops` of a posed model (empty for a tree).
pub fn loop_reports(posed: &PosedModel) -> Vec<LoopReport> {
    let m = posed.model();
    let branches = posed.loop_closure().map(|c| c.branches.clone());
    m.loops()
        .iter()
        .enumerate()
        .map(|(k, l)| {
            let [a, b] = l.bodies;
            let p = match l.kind {
                LoopKind::Revolute => posed.pose(a) * l.points[0],
                _ => posed.pose(b) * l.points[1],
            };
            LoopReport {
                name: l.name.clone(),
                kind: l.kind_name(),
                bodies: [m.bodies()[a].name.clone(), m.bodies()[b].name.clone()],
                position: [p.x, p.y],
                axis: match &l.kind {
                    LoopKind::Prismatic { direction, .. } => {
                        let d = posed.pose(a).rotation * direction;
                        Some([d.x, d.y])
                    }
                    LoopKind::Revolute => None,
                },
                branch: branches.as_ref().map_or(0, |v| v[k]),
            }
        })
        .collect()
}

/// `model.loop_closure` of a posed model (`None` for a tree).
pub fn closure_report(posed: &PosedModel) -> Option<ClosureReport> {
    let c = posed.loop_closure()?;
    let m = posed.model();
    Some(ClosureReport {
        solved: c
            .solved
            .iter()
            .map(|&j| m.joints()[j].name.clone())
            .collect(),
        residual: c.residual,
        dof: c.dof,
        grubler_dof: c.grubler_dof,
    })
}

/// The `wrench_space` object.
pub(crate) fn wrench_space_report(
    posed: &PosedModel<'_>,
    space: &WrenchSpace,
) -> WrenchSpaceReport {
    let m = posed.model();
    let mut components = vec!["fx".to_string(), "fy".to_string()];
    for (b, body) in m.bodies().iter().enumerate() {
        let kind = if posed.owns_angle(b) {
            "angle"
        } else {
            "slide"
        };
        components.push(format!("{kind}:{}", body.name));
    }
    WrenchSpaceReport {
        dimension: space.dim(),
        torque_scale: space.torque_scale(),
        components,
        dof: space.dim().saturating_sub(3),
        feasible_motions: space.feasible_motions().map(|n| {
            (0..n.nrows())
                .map(|r| n.row(r).iter().copied().collect())
                .collect()
        }),
    }
}

/// The contacts of a grasp (global indices into `Ω`).
pub fn contacts_report(
    posed: &PosedModel<'_>,
    boundary: &Boundary,
    grasp: &[usize],
) -> Vec<ContactReport> {
    grasp
        .iter()
        .map(|&i| {
            let p = &boundary.points()[i];
            ContactReport {
                body: posed.model().bodies()[p.body].name.clone(),
                index: p.local,
                point: p2(&p.position),
                normal: v2(&p.normal),
            }
        })
        .collect()
}

/// The hull object.
pub(crate) fn hull_report(h: &HullAnalysis) -> HullReport {
    HullReport {
        method: h.method.label(),
        verdict: h.verdict.label(),
        detail: h.verdict.to_string(),
        rank: h.rank,
        quality: h.quality,
        facets: h.facets.len(),
        closest_facet_normal: h.closest.map(|k| h.facets[k].normal.clone()),
        joggle: (h.joggle > 0.0).then_some(h.joggle),
    }
}

/// The LP object.
pub(crate) fn lp_report(lp: &LpAnalysis, hull: &HullAnalysis) -> LpReport {
    LpReport {
        verdict: lp.verdict.verdict.label(),
        status: lp.verdict.status,
        margin: lp.verdict.margin,
        ray_quality: lp.ray_quality,
        distance: lp.distance,
        agrees_with_hull: lp.verdict.verdict.label() == hull.verdict.label(),
    }
}

/// The region objects.
pub(crate) fn regions_report(
    posed: &PosedModel<'_>,
    boundary: &Boundary,
    regions: &[ContactRegion],
) -> Vec<RegionReport> {
    regions
        .iter()
        .map(|r| {
            let pts: Vec<_> = r.indices.iter().map(|&i| &boundary.points()[i]).collect();
            RegionReport {
                contact: r.contact,
                body: posed.model().bodies()[r.body].name.clone(),
                indices: pts.iter().map(|p| p.local).collect(),
                points: pts.iter().map(|p| p2(&p.position)).collect(),
                normals: pts.iter().map(|p| v2(&p.normal)).collect(),
                arc_length: region_arc_length(boundary, r),
                boundary_fraction: boundary_fraction(boundary, r),
                weakest: false,
            }
        })
        .collect()
}

fn contacts_by_body(posed: &PosedModel<'_>, per_body: &[usize]) -> BTreeMap<String, usize> {
    posed
        .model()
        .bodies()
        .iter()
        .zip(per_body)
        .map(|(b, &k)| (b.name.clone(), k))
        .collect()
}

/// The full report of an analysis.
pub fn analysis_report(
    a: &Analysis<'_>,
    settings: &AnalysisSettings,
    with_timings: bool,
) -> Report {
    let timings = with_timings.then(|| timings_ms(&a.timings));
    Report {
        schema: SCHEMA,
        model: model_report(&a.posed, &a.boundary),
        settings: SettingsReport {
            mu: settings.mu(),
            torque_scale: a.space.torque_scale(),
            torque_reference: "proximal joint of each body; the root's reference point",
            rule: Some(settings.rule().label()),
            min_quality: a.min_quality,
            min_quality_ratio: settings.min_quality_ratio(),
            objective: Some(settings.objective().label()),
            candidates: (settings.candidates() > 0).then(|| settings.candidates_for(a.space.dim())),
            seed: Some(settings.search().seed()),
            contacts: contacts_by_body(&a.posed, a.plan.per_body()),
            search: Some(match settings.search().method() {
                SearchMethod::Paper => "paper",
                SearchMethod::Random => "random",
            }),
            max_iterations: Some(settings.search().max_iterations()),
            covered: Some(settings.covered().label()),
            finger_width: Some(a.boundary.finger_width()),
            closure_tolerance: settings.search().closure().tolerance(),
        },
        wrench_space: wrench_space_report(&a.posed, &a.space),
        grasp: GraspReport {
            force_closure: a.search.hull.verdict.is_force_closure(),
            quality: a
                .search
                .hull
                .verdict
                .is_force_closure()
                .then_some(a.search.hull.quality)
                .flatten(),
            iterations: Some(a.search.iterations),
            improvement: a.improvement.as_ref().map(|im| {
                BTreeMap::from([
                    ("tries", im.tries as Real),
                    ("accepted", im.accepted as Real),
                    ("quality_before", im.quality_before),
                    ("quality_after", im.quality_after),
                ])
            }),
            contacts: contacts_report(&a.posed, &a.boundary, &a.search.grasp),
            initial_contacts: Some(contacts_report(&a.posed, &a.boundary, &a.search.initial)),
            region_basis: Some(region_basis_report(&a.region_basis)),
            region_search: a.region_search.as_ref().map(|r| RegionSearchJson {
                candidates: r.candidates,
                accepted: r.accepted,
                start_weakest_fraction: r.start_weakest,
                stopped_by_time: r.stopped_by_time,
            }),
            hull: hull_report(&a.search.hull),
            lp: lp_report(&a.lp, &a.search.hull),
        },
        objective: Some(objective_report(a, settings)),
        icrs: Some({
            let mut icrs = regions_report(&a.posed, &a.boundary, &a.regions);
            if let Some(k) = a.weakest_region() {
                icrs[k].weakest = true;
            }
            icrs
        }),
        icr_separation: crate::regions::closest_between_regions(&a.boundary, &a.regions)
            .map(|(d, _, _)| d),
        verification: a.verification.as_ref().map(verification_report),
        timings_ms: timings,
    }
}

/// The `timings_ms` object: each stage's wall time and their total, in milliseconds.
pub(crate) fn timings_ms(t: &crate::analysis::Timings) -> BTreeMap<&'static str, Real> {
    let ms = |d: std::time::Duration| d.as_secs_f64() * 1e3;
    BTreeMap::from([
        ("load", ms(t.setup)),
        ("synthesis", ms(t.synthesis)),
        ("objective", ms(t.objective)),
        ("icr", ms(t.icr)),
        ("lp", ms(t.lp)),
        ("verify", ms(t.verify)),
        (
            "total",
            ms(t.setup + t.synthesis + t.objective + t.icr + t.lp + t.verify),
        ),
    ])
}

/// The verification object.
pub(crate) fn verification_report(v: &Verification) -> VerificationReport {
    VerificationReport {
        samples: v.samples,
        violations: v.violations,
        min_sampled_quality: v.min_quality,
        undecided: v.undecided,
    }
}

/// The report of `chaingrasp check`: one given grasp, no search and no regions.
#[allow(clippy::too_many_arguments)]
pub fn check_report(
    posed: &PosedModel<'_>,
    boundary: &Boundary,
    space: &WrenchSpace,
    mu: Real,
    grasp: &[usize],
    hull: &HullAnalysis,
    lp: &LpAnalysis,
    closure_tolerance: Real,
) -> Report {
    let mut per_body = vec![0; posed.model().body_count()];
    for &i in grasp {
        per_body[boundary.points()[i].body] += 1;
    }
    Report {
        schema: SCHEMA,
        model: model_report(posed, boundary),
        settings: SettingsReport {
            mu,
            torque_scale: space.torque_scale(),
            torque_reference: "proximal joint of each body; the root's reference point",
            rule: None,
            min_quality: None,
            min_quality_ratio: None,
            objective: None,
            candidates: None,
            seed: None,
            contacts: contacts_by_body(posed, &per_body),
            search: None,
            max_iterations: None,
            covered: None,
            finger_width: None,
            closure_tolerance,
        },
        wrench_space: wrench_space_report(posed, space),
        grasp: GraspReport {
            force_closure: hull.verdict.is_force_closure(),
            quality: hull
                .verdict
                .is_force_closure()
                .then_some(hull.quality)
                .flatten(),
            iterations: None,
            improvement: None,
            contacts: contacts_report(posed, boundary, grasp),
            initial_contacts: None,
            region_basis: None,
            region_search: None,
            hull: hull_report(hull),
            lp: lp_report(lp, hull),
        },
        objective: None,
        icrs: None,
        icr_separation: None,
        verification: None,
        timings_ms: None,
    }
}
