//! The spatial report, schema `chaingrasp/report-v2` (docs/report-v2.md, designed in
//! docs/spatial.md §10): everything in world coordinates at the analysed configuration, enough
//! for an independent program to rebuild every primitive wrench and recompute the verdict and
//! `Q`. The `grasp.hull` and `grasp.lp` objects are report-v1's ([`crate::report`]).

use super::grasp::GraspDecision;
use super::model::SpatialJointKind;
use super::prepare::{PreparedSpatial, SpatialSettings};
use crate::analysis::{RadiusLimitReason, SpatialAnalysis};
use crate::closure::{
    lp_distance, lp_ray_quality, HullAnalysis, HullOverBudget, LpAnalysis, Wrenches,
};
use crate::math::{Isometry3, Point3, Real, Vector3};
use crate::report::{HullReport, LpReport, ObjectiveReport, RegionBasisReport, VerificationReport};
use crate::synthesis::SearchMethod;
use serde::Serialize;
use std::collections::BTreeMap;

/// The schema identifier.
pub const SCHEMA_V2: &str = "chaingrasp/report-v2";

/// The tangent rule's name (docs/spatial.md §3), as `settings.tangent_rule` writes it.
pub const TANGENT_RULE: &str = "body-frame-least-axis";

/// The whole report: `check` writes every part, `inspect` every part but `grasp`.
#[derive(Clone, Debug, Serialize)]
pub struct SpatialReport {
    /// [`SCHEMA_V2`].
    pub schema: &'static str,
    /// The object at its configuration.
    pub model: SpatialModelReport,
    /// The settings the wrenches were made with.
    pub settings: SpatialSettingsReport,
    /// The generalized wrench space.
    pub wrench_space: SpatialWrenchSpaceReport,
    /// The grasp and its verdicts (absent for `inspect`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub grasp: Option<SpatialGraspReport>,
    /// What the grasp was chosen for, the floor and the region search's evidence (report-v1's
    /// object; `analyze` only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub objective: Option<ObjectiveReport>,
    /// The patches, one a contact (`analyze` only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub icrs: Option<Vec<SpatialPatchReport>>,
    /// The smallest distance between samples of two different patches (`analyze`, two patches or
    /// more): at least `settings.finger_width`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub icr_separation: Option<Real>,
    /// The sampling check (when asked).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub verification: Option<VerificationReport>,
    /// The check between samples, `--verify-surface` (when asked; the front end runs it,
    /// [`crate::analysis::SpatialAnalysis::verify_surface`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub surface_verification: Option<SurfaceVerificationReport>,
    /// Stage times in milliseconds (the only part that varies between identical runs).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub timings_ms: Option<BTreeMap<&'static str, Real>>,
}

/// One patch of `icrs` (docs/spatial.md §14): its samples in the world at the configuration,
/// enough to rebuild each sample's pyramid (`normal`, `tangent`, `settings.cone_edges`).
#[derive(Clone, Debug, Serialize)]
pub struct SpatialPatchReport {
    /// The contact it belongs to (index into `grasp.contacts`).
    pub contact: usize,
    /// Body name.
    pub body: String,
    /// Indices among the body's samples, the contact's own first, in the order the patch grew.
    pub indices: Vec<usize>,
    /// Positions.
    pub points: Vec<[Real; 3]>,
    /// Inward unit normals.
    pub normals: Vec<[Real; 3]>,
    /// Each pyramid's `t̂₁` (docs/spatial.md §3).
    pub tangents: Vec<[Real; 3]>,
    /// The surface area each sample stands for.
    pub areas: Vec<Real>,
    /// Their sum, in model units squared.
    pub area: Real,
    /// The patch's share of its body's surface area.
    pub area_fraction: Real,
    /// How far a finger may slip from the contact over the surface graph and stay in the patch,
    /// in model units.
    pub geodesic_radius: Real,
    /// The same in spacings `h`.
    pub geodesic_radius_spacings: Real,
    /// Where to aim the finger (docs/spatial.md §14, "Where to aim"): the patch's sample with
    /// the largest geodesic radius in the patch, and that radius.
    pub aim: AimReport,
    /// Whether this is the weakest patch (the smallest share).
    pub weakest: bool,
    /// The share of its body's surface area that its certified samples stand for: the guarantee
    /// on the surface between samples (docs/spatial.md §14, Claim 3).
    pub certified_area_fraction: Real,
    /// The certified samples, as indices among the body's samples, in the order of `indices`:
    /// those whose every piece of surface passes the patch's rule at its corners with the
    /// transported pyramid (docs/spatial.md §14).
    pub certified: Vec<usize>,
    /// Each certified sample's margin `m_i` (docs/spatial.md §14), the a-priori bound on how far
    /// the rows of its pieces' points lie from its own, in the order of `certified`.
    pub margins: Vec<Real>,
    /// The nearest sample outside the patch, within [`RADIUS_LIMIT_SPACINGS`] spacings of its
    /// contact, that no sound patch of this grasp may hold: the patch's radius cannot exceed its
    /// distance (docs/spatial.md §14, "What limits a patch"). `null` when none lies that near.
    pub radius_limit: Option<RadiusLimitReport>,
    /// For a patch under [`SHARE_LIMIT_BELOW`] of its body: the largest share that any sound
    /// patch of this grasp around its contact may cover, when it is under that share too
    /// (docs/spatial.md §14, "What limits a patch"). `null` for a larger patch, where the
    /// grasp's single moves leave room for that share, or where the bound did not close within
    /// 48 grasps.
    pub share_limit: Option<ShareLimitReport>,
}

/// The share under which a patch's report bounds what any sound patch of its grasp may cover
/// ([`SpatialPatchReport::share_limit`]): 1 %, the share the README's spatial targets ask of the
/// weakest patch.
pub const SHARE_LIMIT_BELOW: Real = 0.01;

/// The grasps [`SpatialPatchReport::share_limit`] tests at most a patch (the number its doc
/// gives).
const SHARE_LIMIT_TESTS: usize = 48;

/// The sample of a patch to aim a finger at: every sample within its radius is in the patch.
#[derive(Clone, Debug, Serialize)]
pub struct AimReport {
    /// Its index among the body's samples.
    pub index: usize,
    /// Its position.
    pub point: [Real; 3],
    /// How far a finger aimed there may slip over the surface and stay in the patch, in model
    /// units ([`SpatialPatchReport::geodesic_radius`] measured from this sample).
    pub radius: Real,
    /// The same in spacings `h`.
    pub radius_spacings: Real,
}

/// An upper bound on the share of any sound patch of a grasp around one contact.
#[derive(Clone, Debug, Serialize)]
pub struct ShareLimitReport {
    /// The bound, a share of the body's surface area.
    pub area_fraction: Real,
    /// The samples of the component that gives it.
    pub samples: usize,
    /// The grasps tested to close the component.
    pub tests: usize,
}

/// How far [`SpatialPatchReport::radius_limit`] looks from the contact, in spacings.
pub const RADIUS_LIMIT_SPACINGS: Real = 2.0;

/// The grasps [`SpatialPatchReport::radius_limit`] tests at most a patch.
const RADIUS_LIMIT_TESTS: usize = 16;

/// A sample that bounds a patch's geodesic radius, and why.
#[derive(Clone, Debug, Serialize)]
pub struct RadiusLimitReport {
    /// Its index among the body's samples.
    pub index: usize,
    /// Its graph distance from the contact's sample, in model units: the bound on the radius.
    pub distance: Real,
    /// The same in spacings `h`.
    pub distance_spacings: Real,
    /// `covered` (no finger reaches it), `finger` (within a finger width of another contact) or
    /// `quality` (the grasp with this contact moved there alone is not force-closure, or has
    /// `Q < q_min`).
    pub reason: &'static str,
    /// The other contact, for `finger`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub other_contact: Option<usize>,
    /// That grasp's `Q`, for `quality` when it is force-closure.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub quality: Option<Real>,
}

/// `--verify-surface` (docs/spatial.md §14): grasps of random surface points on the certified
/// samples' pieces, decided with their transported pyramids.
#[derive(Clone, Debug, Serialize)]
pub struct SurfaceVerificationReport {
    /// Grasps drawn.
    pub samples: usize,
    /// Drawn grasps not force-closure with `Q ≥ q_min`.
    pub violations: usize,
    /// The lowest `Q` met (absent when no grasp was drawn).
    pub min_sampled_quality: Option<Real>,
    /// Grasps the LP's bound could neither confirm nor refute (always 0 with the hull).
    pub undecided: usize,
    /// `"hull"`, `"lp"` or `"hull and lp"`: the test that decided them.
    pub method: &'static str,
    /// Patches with no certified sample (indices into `icrs`): there the finger lands on the
    /// patch's samples themselves, drawn by area.
    pub empty_patches: Vec<usize>,
}

impl From<&super::certify::SurfaceVerification> for SurfaceVerificationReport {
    fn from(v: &super::certify::SurfaceVerification) -> Self {
        SurfaceVerificationReport {
            samples: v.samples,
            violations: v.violations,
            min_sampled_quality: (v.samples > 0).then_some(v.min_quality),
            undecided: v.undecided,
            method: v.method(),
            empty_patches: v.empty_patches.clone(),
        }
    }
}

/// The search's own settings in `settings`, as report-v1 writes them (`analyze` only).
#[derive(Clone, Debug, Serialize)]
pub struct SpatialSearchSettingsReport {
    /// Region rule.
    pub rule: &'static str,
    /// Absolute `q_min`, when a grasp was found.
    pub min_quality: Option<Real>,
    /// `R`, when the floor is a ratio of `Q`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub min_quality_ratio: Option<Real>,
    /// `first`, `quality` or `regions`.
    pub objective: &'static str,
    /// Candidate grasps the objective evaluates (absent for `first`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub candidates: Option<usize>,
    /// Seed.
    pub seed: u64,
    /// `paper` or `random`.
    pub search: &'static str,
    /// The iteration bound of Algorithm 1.
    pub max_iterations: usize,
    /// Covered samples: `exclude` or `allow` (docs/spatial.md §7).
    pub covered: &'static str,
    /// The finger width in model units (0: no limit).
    pub finger_width: Real,
}

/// A rigid motion: a translation and a unit quaternion `[w, x, y, z]` (`w ≥ 0`).
#[derive(Clone, Debug, Serialize)]
pub struct PoseReport {
    /// The translation.
    pub translation: [Real; 3],
    /// The rotation as a unit quaternion `[w, x, y, z]`, `w ≥ 0`.
    pub rotation: [Real; 4],
}

impl PoseReport {
    /// The pose of `iso`.
    pub fn of(iso: &Isometry3) -> PoseReport {
        let q = iso.rotation.quaternion();
        let s = if q.w < 0.0 { -1.0 } else { 1.0 };
        PoseReport {
            translation: v3(&iso.translation.vector),
            rotation: [s * q.w, s * q.i, s * q.j, s * q.k],
        }
    }
}

/// `model`.
#[derive(Clone, Debug, Serialize)]
pub struct SpatialModelReport {
    /// `<robot name>`.
    pub name: String,
    /// The file it came from (`<memory>` for text).
    pub source: String,
    /// `"spatial"`.
    pub geometry: &'static str,
    /// Why the model is analysed in space: asked for, or what `auto` saw.
    pub geometry_reason: String,
    /// Bodies, the root first, parents before children.
    pub bodies: Vec<SpatialBodyReport>,
    /// Moving joints, in wrench-component order.
    pub joints: Vec<SpatialJointReport>,
    /// Joint values by name.
    pub configuration: BTreeMap<String, Real>,
    /// The root body's pose `T_0`.
    pub root_pose: PoseReport,
    /// The reference point `O` of the torques: the root body's area centroid, posed.
    pub reference_point: [Real; 3],
    /// Joints of a floating base dropped at load (empty when none).
    pub floating_base: Vec<String>,
    /// What loading noticed and worked around, one line each (empty when nothing).
    pub warnings: Vec<String>,
}

/// One body.
#[derive(Clone, Debug, Serialize)]
pub struct SpatialBodyReport {
    /// Name (its topmost link).
    pub name: String,
    /// URDF links merged into it, topmost first.
    pub links: Vec<String>,
    /// Parent body name (`null` for the root).
    pub parent: Option<String>,
    /// The joint to the parent (`null` for the root).
    pub joint: Option<String>,
    /// The body frame's pose in the world.
    pub frame: PoseReport,
    /// Its surface area.
    pub surface_area: Real,
    /// Its samples of `Ω`.
    pub samples: usize,
    /// Its samples no finger reaches at the configuration (docs/spatial.md §7).
    pub covered_samples: usize,
}

/// One moving joint, at the configuration.
#[derive(Clone, Debug, Serialize)]
pub struct SpatialJointReport {
    /// Name.
    pub name: String,
    /// `revolute` or `prismatic`.
    pub kind: &'static str,
    /// Parent body.
    pub parent: String,
    /// Child body.
    pub child: String,
    /// Value (radians or model units).
    pub value: Real,
    /// `[lower, upper]`, or `null` for none.
    pub limits: Option<[Real; 2]>,
    /// The unit axis `a_j` in the world.
    pub axis: [Real; 3],
    /// The anchor `Q_j` (the joint frame's origin) in the world.
    pub anchor: [Real; 3],
}

/// `settings`.
#[derive(Clone, Debug, Serialize)]
pub struct SpatialSettingsReport {
    /// μ.
    pub mu: Real,
    /// λ: torque entries are divided by it.
    pub torque_scale: Real,
    /// Where torques are measured from.
    pub torque_reference: &'static str,
    /// `m`, the inscribed pyramid's edges (one primitive a contact when `mu` is 0).
    pub cone_edges: usize,
    /// How the pyramid is turned about each normal: [`TANGENT_RULE`].
    pub tangent_rule: &'static str,
    /// The spacing `h` of `Ω`.
    pub spacing: Real,
    /// The approach clearance of reachability.
    pub clearance: Real,
    /// Above this many facets the hull is not enumerated and the LP decides (`lp-bound`).
    pub hull_facet_budget: usize,
    /// Above this dimension the hull is not tried at all.
    pub max_hull_dimension: usize,
    /// Contacts per body (absent for `inspect`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub contacts: Option<BTreeMap<String, usize>>,
    /// Relative tolerance of both closure tests.
    pub closure_tolerance: Real,
    /// The search's settings (`analyze` only), flattened beside the others.
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub search: Option<SpatialSearchSettingsReport>,
}

/// `wrench_space`.
#[derive(Clone, Debug, Serialize)]
pub struct SpatialWrenchSpaceReport {
    /// `d = 6 + DOF`.
    pub dimension: usize,
    /// The moving joints.
    pub dof: usize,
    /// λ.
    pub torque_scale: Real,
    /// What each component is: `fx fy fz tx ty tz`, then `angle:JOINT` or `slide:JOINT`.
    pub components: Vec<String>,
}

/// One contact.
#[derive(Clone, Debug, Serialize)]
pub struct SpatialContactReport {
    /// Body name.
    pub body: String,
    /// Index among the body's samples (the same material point at every configuration).
    pub index: usize,
    /// Position.
    pub point: [Real; 3],
    /// Inward unit normal.
    pub normal: [Real; 3],
    /// The pyramid's `t̂₁` (docs/spatial.md §3).
    pub tangent: [Real; 3],
    /// The surface area the sample stands for.
    pub area: Real,
    /// The moving joints from the root to the body, root side first.
    pub path: Vec<String>,
}

/// `grasp`.
#[derive(Clone, Debug, Serialize)]
pub struct SpatialGraspReport {
    /// The verdict of the method that decided (`hull.method`).
    pub force_closure: bool,
    /// `Q` when force-closure: exact with `qhull`, a certified lower bound with `lp-bound`.
    pub quality: Option<Real>,
    /// The contacts.
    pub contacts: Vec<SpatialContactReport>,
    /// The hull test, as in report-v1.
    pub hull: HullReport,
    /// Why the hull was not enumerated, when it passed the facet budget.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hull_over_budget: Option<String>,
    /// Why `analyze` did not try the hull at all, when the grasp's dimension or its rows are above
    /// the limits every stage of the analysis takes ([`super::DEFAULT_MAX_HULL_DIM`],
    /// [`super::MAX_HULL_ROWS`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hull_not_tried: Option<String>,
    /// Grasps Algorithm 1 tried (`analyze` only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub iterations: Option<usize>,
    /// Algorithm 1's first grasp (`analyze` only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub initial_contacts: Option<Vec<SpatialContactReport>>,
    /// The hill climb on `Q`, when it ran: `tries`, `accepted`, `quality_before`,
    /// `quality_after`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub improvement: Option<BTreeMap<&'static str, Real>>,
    /// Which facets the patches were grown from (`analyze` only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub region_basis: Option<RegionBasisReport>,
    /// The LP test, as in report-v1.
    pub lp: LpReport,
}

fn v3(v: &Vector3) -> [Real; 3] {
    [v.x, v.y, v.z]
}
fn p3(p: &Point3) -> [Real; 3] {
    [p.x, p.y, p.z]
}

/// The `model` object; `geometry_reason` says why the model is spatial.
pub fn model_report(prepared: &PreparedSpatial<'_>, geometry_reason: &str) -> SpatialModelReport {
    let posed = &prepared.posed;
    let m = posed.model;
    let s = &prepared.samples;
    SpatialModelReport {
        name: m.name.clone(),
        source: m.source.display().to_string(),
        geometry: "spatial",
        geometry_reason: geometry_reason.to_string(),
        bodies: m
            .bodies
            .iter()
            .enumerate()
            .map(|(b, body)| SpatialBodyReport {
                name: body.name.clone(),
                links: body.links.clone(),
                parent: body
                    .joint
                    .map(|j| m.bodies[m.joints[j].parent].name.clone()),
                joint: body.joint.map(|j| m.joints[j].name.clone()),
                frame: PoseReport::of(&posed.body_poses[b]),
                surface_area: s.ranges[b].clone().map(|i| s.area[i]).sum(),
                samples: s.ranges[b].len(),
                covered_samples: s.ranges[b]
                    .clone()
                    .filter(|&i| !prepared.reachable[i])
                    .count(),
            })
            .collect(),
        joints: m
            .joints
            .iter()
            .enumerate()
            .map(|(j, joint)| SpatialJointReport {
                name: joint.name.clone(),
                kind: kind_label(joint.kind),
                parent: m.bodies[joint.parent].name.clone(),
                child: m.bodies[joint.child].name.clone(),
                value: posed.configuration.values[j],
                limits: joint.limits,
                axis: v3(&posed.axes[j]),
                anchor: p3(&posed.anchors[j]),
            })
            .collect(),
        configuration: m
            .joints
            .iter()
            .zip(&posed.configuration.values)
            .map(|(j, v)| (j.name.clone(), *v))
            .collect(),
        root_pose: PoseReport::of(&posed.configuration.root_pose),
        reference_point: p3(&prepared.reference),
        floating_base: m.floating_base.clone(),
        warnings: m.warnings.clone(),
    }
}

fn kind_label(kind: SpatialJointKind) -> &'static str {
    match kind {
        SpatialJointKind::Revolute => "revolute",
        SpatialJointKind::Prismatic => "prismatic",
    }
}

fn settings_report(
    prepared: &PreparedSpatial<'_>,
    settings: &SpatialSettings,
    contacts: Option<BTreeMap<String, usize>>,
) -> SpatialSettingsReport {
    SpatialSettingsReport {
        mu: settings.pyramid().mu(),
        torque_scale: prepared.torque_scale,
        torque_reference: "the root body's area centroid (model.reference_point)",
        cone_edges: settings.pyramid().edges(),
        tangent_rule: TANGENT_RULE,
        spacing: prepared.samples.spacing,
        clearance: prepared.clearance,
        hull_facet_budget: settings.max_facets(),
        max_hull_dimension: settings.closure().max_hull_dim(),
        contacts,
        closure_tolerance: settings.closure().tolerance(),
        search: None,
    }
}

fn wrench_space_report(prepared: &PreparedSpatial<'_>) -> SpatialWrenchSpaceReport {
    let m = prepared.posed.model;
    let mut components: Vec<String> = ["fx", "fy", "fz", "tx", "ty", "tz"]
        .map(String::from)
        .to_vec();
    components.extend(m.joints.iter().map(|j| match j.kind {
        SpatialJointKind::Revolute => format!("angle:{}", j.name),
        SpatialJointKind::Prismatic => format!("slide:{}", j.name),
    }));
    SpatialWrenchSpaceReport {
        dimension: m.wrench_dim(),
        dof: m.joints.len(),
        torque_scale: prepared.torque_scale,
        components,
    }
}

/// The report of `inspect`: the model, the settings and the wrench space, no grasp.
pub fn inspect_report(
    prepared: &PreparedSpatial<'_>,
    settings: &SpatialSettings,
    geometry_reason: &str,
) -> SpatialReport {
    SpatialReport {
        schema: SCHEMA_V2,
        model: model_report(prepared, geometry_reason),
        settings: settings_report(prepared, settings, None),
        wrench_space: wrench_space_report(prepared),
        grasp: None,
        objective: None,
        icrs: None,
        icr_separation: None,
        verification: None,
        surface_verification: None,
        timings_ms: None,
    }
}

/// The contacts of a grasp (global sample indices).
pub fn contacts_report(
    prepared: &PreparedSpatial<'_>,
    grasp: &[usize],
) -> Vec<SpatialContactReport> {
    let m = prepared.posed.model;
    let t = &prepared.table;
    grasp
        .iter()
        .map(|&i| {
            let (b, index) = prepared.local(i);
            SpatialContactReport {
                body: m.bodies[b].name.clone(),
                index,
                point: p3(&t.points[i]),
                normal: v3(&t.normals[i]),
                tangent: v3(&t.tangents[i]),
                area: prepared.samples.area[i],
                path: m
                    .path(b)
                    .into_iter()
                    .map(|j| m.joints[j].name.clone())
                    .collect(),
            }
        })
        .collect()
}

/// The report of `check`: the grasp `grasp` (global sample indices) and its `decision`.
pub fn check_report(
    prepared: &PreparedSpatial<'_>,
    settings: &SpatialSettings,
    grasp: &[usize],
    decision: &GraspDecision,
    geometry_reason: &str,
) -> SpatialReport {
    let rows = prepared.table.grasp_rows(grasp);
    let dim = prepared.table.dim;
    let hull = &decision.hull;
    let fc = decision.lp.verdict.is_force_closure();
    // The LP's two measures beside its verdict, as report-v1 has them: the ray quality along the
    // hull's closest facet (which equals Q), and for a grasp that is not FC its distance from
    // closure.
    let lp = LpAnalysis {
        verdict: decision.lp.clone(),
        ray_quality: match (fc, hull.closest) {
            (true, Some(k)) => lp_ray_quality(Wrenches::new(&rows, dim), &hull.facets[k].normal),
            _ => None,
        },
        distance: if fc {
            None
        } else {
            lp_distance(Wrenches::new(&rows, dim))
        },
    };
    grasp_report_of(
        prepared,
        settings,
        grasp,
        (hull, decision.over_budget.as_ref(), &lp),
        geometry_reason,
    )
}

/// The report of a grasp whose hull test, over-budget note and LP analysis are known.
fn grasp_report_of(
    prepared: &PreparedSpatial<'_>,
    settings: &SpatialSettings,
    grasp: &[usize],
    (hull, over_budget, lp): (&HullAnalysis, Option<&HullOverBudget>, &LpAnalysis),
    geometry_reason: &str,
) -> SpatialReport {
    let m = prepared.posed.model;
    let mut per_body: BTreeMap<String, usize> = BTreeMap::new();
    for &i in grasp {
        *per_body
            .entry(m.bodies[prepared.samples.body[i]].name.clone())
            .or_default() += 1;
    }
    let fc = hull.verdict.is_force_closure();
    SpatialReport {
        schema: SCHEMA_V2,
        model: model_report(prepared, geometry_reason),
        settings: settings_report(prepared, settings, Some(per_body)),
        wrench_space: wrench_space_report(prepared),
        grasp: Some(SpatialGraspReport {
            force_closure: fc,
            quality: hull.quality.filter(|_| fc),
            contacts: contacts_report(prepared, grasp),
            hull: crate::report::hull_report(hull),
            hull_over_budget: over_budget.map(|o| o.to_string()),
            hull_not_tried: None,
            iterations: None,
            initial_contacts: None,
            improvement: None,
            region_basis: None,
            lp: crate::report::lp_report(lp, hull),
        }),
        objective: None,
        icrs: None,
        icr_separation: None,
        verification: None,
        surface_verification: None,
        timings_ms: None,
    }
}

/// The patches of an analysis, in contact order, the weakest marked.
pub fn patches_report(a: &SpatialAnalysis<'_>) -> Vec<SpatialPatchReport> {
    let p = &a.prepared;
    let m = p.posed.model;
    let t = &p.table;
    let shares = a.region_shares();
    let weakest = a.weakest_region();
    let h = p.samples.spacing;
    let limits = a.radius_limits(RADIUS_LIMIT_SPACINGS * h, RADIUS_LIMIT_TESTS);
    let share_limits = a.share_limits(SHARE_LIMIT_BELOW, SHARE_LIMIT_TESTS);
    let certified_shares = a.certified_shares();
    a.outcome
        .regions
        .iter()
        .enumerate()
        .map(|(k, r)| {
            let start = p.samples.ranges[r.body].start;
            let areas: Vec<Real> = r.indices.iter().map(|&i| p.samples.area[i]).collect();
            let radius = super::surface::geodesic_radius(&p.samples, r.indices[0], &r.indices);
            let (aim, aim_radius) =
                super::surface::aim_point(&p.samples, &r.indices).unwrap_or((r.indices[0], 0.0));
            let certified: &[usize] = a
                .outcome
                .certified
                .as_ref()
                .and_then(|c| c.get(k))
                .map_or(&[], Vec::as_slice);
            SpatialPatchReport {
                contact: r.contact,
                body: m.bodies[r.body].name.clone(),
                indices: r.indices.iter().map(|&i| i - start).collect(),
                points: r.indices.iter().map(|&i| p3(&t.points[i])).collect(),
                normals: r.indices.iter().map(|&i| v3(&t.normals[i])).collect(),
                tangents: r.indices.iter().map(|&i| v3(&t.tangents[i])).collect(),
                area: areas.iter().sum(),
                areas,
                area_fraction: shares[k],
                geodesic_radius: radius,
                geodesic_radius_spacings: radius / p.samples.spacing,
                aim: AimReport {
                    index: aim - start,
                    point: p3(&t.points[aim]),
                    radius: aim_radius,
                    radius_spacings: aim_radius / h,
                },
                weakest: weakest == Some(k),
                certified_area_fraction: certified_shares.get(k).copied().unwrap_or(0.0),
                certified: certified.iter().map(|&i| i - start).collect(),
                margins: certified.iter().map(|&i| t.margins[i]).collect(),
                radius_limit: limits[k].map(|l| {
                    let (reason, other_contact, quality) = match l.reason {
                        RadiusLimitReason::Covered => ("covered", None, None),
                        RadiusLimitReason::Finger { other } => ("finger", Some(other), None),
                        RadiusLimitReason::Quality { quality } => ("quality", None, quality),
                    };
                    RadiusLimitReport {
                        index: l.sample - start,
                        distance: l.distance,
                        distance_spacings: l.distance / h,
                        reason,
                        other_contact,
                        quality,
                    }
                }),
                share_limit: share_limits[k].map(|l| ShareLimitReport {
                    area_fraction: l.area_fraction,
                    samples: l.samples,
                    tests: l.tests,
                }),
            }
        })
        .collect()
}

/// Why the analysis `a` decided its grasps without the hull, when it did: the dimension above
/// `spatial`'s hull dimension, or the grasp's rows above [`super::MAX_HULL_ROWS`].
fn hull_not_tried(a: &SpatialAnalysis<'_>, spatial: &SpatialSettings) -> Option<String> {
    let (dim, per_point) = (a.prepared.table.dim, a.prepared.table.per_point);
    if dim <= a.settings.search().closure.max_hull_dim() {
        return None;
    }
    let max_dim = spatial.closure().max_hull_dim();
    Some(if dim > max_dim {
        format!("the dimension {dim} is above the hull's limit of {max_dim}")
    } else {
        let rows = a.outcome.search.grasp.len() * per_point;
        format!(
            "the grasp's {rows} rows, {per_point} a contact, are above the analysis's limit of {}",
            super::MAX_HULL_ROWS
        )
    })
}

/// The report of `analyze` on a spatial model: the grasp the objective settled on, reported as
/// `check` reports a grasp, with the search's settings, Algorithm 1's first grasp and iteration
/// count, the objective's evidence, the patches, the sampling check and (with `with_timings`)
/// the stage times. `spatial` are the settings `a.prepared` was made with; the search's are those
/// the stages ran with (`a.settings`).
pub fn analysis_report(
    a: &SpatialAnalysis<'_>,
    spatial: &SpatialSettings,
    geometry_reason: &str,
    with_timings: bool,
) -> SpatialReport {
    let o = &a.outcome;
    let settings = &a.settings;
    // The analysis already holds the LP's measures beside its verdict (`lp_beside_hull`).
    let mut r = grasp_report_of(
        &a.prepared,
        spatial,
        &o.search.grasp,
        (&o.search.hull, None, &o.lp),
        geometry_reason,
    );
    let m = a.prepared.posed.model;
    // Every body of the plan, those with no contact too, as report-v1 lists them.
    r.settings.contacts = Some(
        m.bodies
            .iter()
            .zip(o.plan.per_body())
            .map(|(b, &k)| (b.name.clone(), k))
            .collect(),
    );
    r.settings.search = Some(SpatialSearchSettingsReport {
        rule: settings.rule().label(),
        min_quality: o.min_quality,
        min_quality_ratio: settings.min_quality_ratio(),
        objective: settings.objective().label(),
        candidates: (settings.candidates() > 0)
            .then(|| settings.candidates_for(a.prepared.table.dim)),
        seed: settings.search().seed(),
        search: match settings.search().method() {
            SearchMethod::Paper => "paper",
            SearchMethod::Random => "random",
        },
        max_iterations: settings.search().max_iterations(),
        covered: settings.covered().label(),
        finger_width: a.finger_width,
    });
    if let Some(g) = r.grasp.as_mut() {
        g.hull_not_tried = hull_not_tried(a, spatial);
        g.iterations = Some(o.search.iterations);
        g.initial_contacts = Some(contacts_report(&a.prepared, &o.search.initial));
        g.improvement = o.improvement.as_ref().map(|im| {
            BTreeMap::from([
                ("tries", im.tries as Real),
                ("accepted", im.accepted as Real),
                ("quality_before", im.quality_before),
                ("quality_after", im.quality_after),
            ])
        });
        g.region_basis = Some(crate::report::region_basis_report(&o.region_basis));
    }
    let patches = patches_report(a);
    let weakest = patches
        .iter()
        .find(|p| p.weakest)
        .map_or(0.0, |p| p.area_fraction);
    r.objective = Some(crate::report::objective_report_of(
        crate::report::ObjectiveParts {
            min_quality: o.min_quality,
            floor_base: o.floor_base,
            floor_starts: o.floor_starts.as_ref(),
            algorithm1_quality: o.algorithm1_quality,
            region_search: o.region_search.as_ref(),
            weakest,
        },
        settings,
        &|b| m.bodies[b].name.clone(),
    ));
    r.icrs = Some(patches);
    let surface = a.surface();
    r.icr_separation =
        crate::regions::closest_between_regions(&surface, &o.regions).map(|(d, _, _)| d);
    r.verification = o
        .verification
        .as_ref()
        .map(crate::report::verification_report);
    r.timings_ms = with_timings.then(|| crate::report::timings_ms(&o.timings));
    r
}
