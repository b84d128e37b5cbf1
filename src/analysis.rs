//! The whole pipeline in one call: pose, sample `Ω`, tabulate wrenches, find an FC grasp
//! (Algorithm 1), compute its ICRs (Algorithm 2) and check them by sampling.

use crate::basis::BasisSettings;
use crate::boundary::{default_spacing, sample_boundary, Boundary, CoveredPoints};
use crate::closure::HullMethod;
use crate::closure::{hull_analysis, lp_analysis, ClosureSettings, HullAnalysis, LpAnalysis};
use crate::kinematics::PosedModel;
use crate::math::Real;
use crate::model::{Configuration, ModelError, PlanarModel};
use crate::objective::{region_outcome, search_regions, search_starts, RegionSearchSettings};
use crate::regions::{
    ball_regions, boundary_fraction, contact_regions, subpolytope_regions, verify_regions_observed,
    ContactRegion, RegionRule, Verification,
};
use crate::synthesis::{
    find_grasp, improve_grasp, ContactPlan, Improvement, PlanError, SearchMethod, SearchOutcome,
    SearchSettings,
};
use crate::wrench::{ContactModel, TorqueScale, WrenchSpace, WrenchTable};
use std::time::{Duration, Instant};

/// Why an analysis could not run: bad input, never "no grasp found".
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum AnalysisError {
    /// The model, configuration or a sampling setting.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The contact plan.
    #[error(transparent)]
    Plan(#[from] PlanError),
    /// A region-search setting (checked by [`AnalysisSettingsBuilder::build`]).
    #[error(transparent)]
    RegionSearch(#[from] crate::objective::RegionSearchError),
    /// A setting out of range.
    #[error("{name} = {value}: {reason}")]
    Setting {
        /// The setting.
        name: &'static str,
        /// Its value.
        value: String,
        /// The accepted range.
        reason: &'static str,
    },
    /// Both an absolute floor and a ratio floor were given.
    #[error("min quality and min quality ratio: give one of the two floors, not both")]
    TwoFloors,
}

/// How the contacts are allotted to bodies.
#[derive(Clone, Debug, PartialEq)]
pub enum ContactSpec {
    /// [`ContactPlan::auto`].
    Auto,
    /// A total, spread by [`ContactPlan::total`].
    Total(usize),
    /// Explicit counts by body name.
    PerBody(Vec<(String, usize)>),
}

impl ContactSpec {
    /// Parses `auto`, a total `N`, or `BODY=K,BODY=K`.
    pub fn parse(text: &str) -> Result<ContactSpec, PlanError> {
        let t = text.trim();
        if t == "auto" {
            return Ok(ContactSpec::Auto);
        }
        if let Ok(n) = t.parse::<usize>() {
            return Ok(ContactSpec::Total(n));
        }
        let syntax = || PlanError::Syntax {
            text: t.to_string(),
        };
        let mut counts = Vec::new();
        for part in t.split(',') {
            let (name, k) = part.split_once('=').ok_or_else(syntax)?;
            let k: usize = k.trim().parse().map_err(|_| syntax())?;
            counts.push((name.trim().to_string(), k));
        }
        Ok(ContactSpec::PerBody(counts))
    }

    /// The plan for a model.
    pub fn plan(&self, model: &PlanarModel) -> Result<ContactPlan, PlanError> {
        Ok(match self {
            ContactSpec::Auto => ContactPlan::auto(model),
            ContactSpec::Total(n) => ContactPlan::total(model, *n),
            ContactSpec::PerBody(c) => ContactPlan::explicit(model, c)?,
        })
    }
}

impl std::str::FromStr for ContactSpec {
    type Err = PlanError;
    fn from_str(text: &str) -> Result<ContactSpec, PlanError> {
        ContactSpec::parse(text)
    }
}

impl std::fmt::Display for ContactSpec {
    /// The text [`ContactSpec::parse`] reads back: `auto`, `N` or `BODY=K,BODY=K`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ContactSpec::Auto => f.write_str("auto"),
            ContactSpec::Total(n) => write!(f, "{n}"),
            ContactSpec::PerBody(counts) => {
                for (k, (name, n)) in counts.iter().enumerate() {
                    write!(f, "{}{name}={n}", if k == 0 { "" } else { "," })?;
                }
                Ok(())
            }
        }
    }
}

crate::labels::serde_as_text!(ContactSpec);

/// What the grasp handed to the regions is chosen for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Objective {
    /// The paper's pipeline: Algorithm 1's first force-closure grasp.
    First,
    /// Algorithm 1's grasp, then a seeded hill climb on `Q` (`improve_grasp`).
    Quality,
    /// A seeded search for the grasp whose weakest region is largest at the quality floor
    /// ([`search_regions`]; `docs/regions.md`).
    Regions,
}

crate::labels::labelled_enum!(Objective, "objective", {
    First => "first",
    Quality => "quality",
    Regions => "regions",
});

/// The quality every grasp chosen from the regions keeps: `q_min`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum QualityFloor {
    /// `q_min = R·Q` of Algorithm 1's grasp, `0 < R ≤ 1` (the paper: `R = 1`).
    Ratio(Real),
    /// An absolute `q_min` (unit-free under the automatic torque scale).
    Absolute(Real),
}

/// Candidates the quality hill climb tries when no count is given.
pub const DEFAULT_QUALITY_CANDIDATES: usize = 300;
/// Candidates the region search evaluates when no count is given, up to dimension 6
/// ([`crate::objective::default_candidates`] for every dimension).
pub const DEFAULT_REGION_CANDIDATES: usize = crate::objective::DEFAULT_CANDIDATES;

/// Validated settings of [`analyze`]; build them with [`AnalysisSettings::builder`].
#[derive(Clone, Debug)]
pub struct AnalysisSettings {
    pub(crate) configuration: Configuration,
    pub(crate) contact: ContactModel,
    pub(crate) torque_scale: TorqueScale,
    pub(crate) spacing: Option<Real>,
    pub(crate) contacts: ContactSpec,
    pub(crate) search: SearchSettings,
    pub(crate) rule: RegionRule,
    pub(crate) floor: QualityFloor,
    pub(crate) verify: usize,
    pub(crate) objective: Objective,
    pub(crate) candidates: Option<usize>,
    pub(crate) budget: Option<Duration>,
    pub(crate) covered: CoveredPoints,
    /// The sub-polytope choice of the regions of a grasp the objective did not choose for its
    /// regions (long chains without a hull).
    pub(crate) basis: BasisSettings,
    /// The region search's settings apart from its floor and candidate count, which depend on
    /// Algorithm 1's grasp and the wrench space ([`RegionSearchSettings::around`]).
    pub(crate) region_search: RegionSearchSettings,
}

impl Default for AnalysisSettings {
    /// The defaults of [`AnalysisSettings::builder`], which are valid.
    fn default() -> AnalysisSettings {
        AnalysisSettings::builder().s
    }
}

impl AnalysisSettings {
    /// A builder with the defaults: μ = 0.5 (the paper's), automatic torque scale and spacing,
    /// automatic contacts, Algorithm 1 with seed 1 and at most 20 000 iterations, the `primitive`
    /// rule, `q_min = Q`, no verification.
    pub fn builder() -> AnalysisSettingsBuilder {
        AnalysisSettingsBuilder {
            s: AnalysisSettings {
                configuration: Configuration::new(),
                contact: ContactModel::PointWithFriction { mu: 0.5 },
                torque_scale: TorqueScale::Auto,
                spacing: None,
                contacts: ContactSpec::Auto,
                search: SearchSettings::default(),
                rule: RegionRule::Primitive,
                floor: QualityFloor::Ratio(1.0),
                verify: 0,
                objective: Objective::Regions,
                candidates: None,
                budget: None,
                covered: CoveredPoints::Exclude,
                basis: BasisSettings::default(),
                region_search: RegionSearchSettings::builder(1.0)
                    .build()
                    .expect("the region search's defaults are valid"),
            },
            ratio_set: false,
            absolute_set: false,
        }
    }
    /// What covered boundary points are: unreachable (the default) or kept as any other point
    /// (`docs/conventions.md` §7).
    pub fn covered(&self) -> CoveredPoints {
        self.covered
    }
    /// The friction coefficient.
    pub fn mu(&self) -> Real {
        self.contact.friction()
    }
    /// The contact model.
    pub fn contact_model(&self) -> &ContactModel {
        &self.contact
    }
    /// The region rule.
    pub fn rule(&self) -> RegionRule {
        self.rule
    }
    /// `R` in `q_min = R·Q`, when the floor is a ratio.
    pub fn min_quality_ratio(&self) -> Option<Real> {
        match self.floor {
            QualityFloor::Ratio(r) => Some(r),
            QualityFloor::Absolute(_) => None,
        }
    }
    /// The quality floor.
    pub fn floor(&self) -> QualityFloor {
        self.floor
    }
    /// What the grasp is chosen for.
    pub fn objective(&self) -> Objective {
        self.objective
    }
    /// Candidate grasps the objective evaluates in a wrench space of dimension `dim`: the count
    /// given, else the objective's default (0 for [`Objective::First`]).
    pub fn candidates_for(&self, dim: usize) -> usize {
        match (self.objective, self.candidates) {
            (Objective::Regions, None) => crate::objective::default_candidates(dim),
            _ => self.candidates(),
        }
    }
    /// Candidate grasps the objective evaluates (0 for [`Objective::First`]; for
    /// [`Objective::Regions`] without a count, the default up to dimension 6: see
    /// [`AnalysisSettings::candidates_for`]).
    pub fn candidates(&self) -> usize {
        match self.objective {
            Objective::First => 0,
            Objective::Quality => self.candidates.unwrap_or(DEFAULT_QUALITY_CANDIDATES),
            Objective::Regions => self.candidates.unwrap_or(DEFAULT_REGION_CANDIDATES),
        }
    }
    /// The wall-time cap of the objective's search, if any.
    pub fn budget(&self) -> Option<Duration> {
        self.budget
    }
    /// The search settings.
    pub fn search(&self) -> &SearchSettings {
        &self.search
    }
    /// The configuration.
    pub fn configuration(&self) -> &Configuration {
        &self.configuration
    }
    /// Samples for the guarantee check (0 = off).
    pub fn verify(&self) -> usize {
        self.verify
    }
}

/// Builder for [`AnalysisSettings`]; [`AnalysisSettingsBuilder::build`] validates every value.
#[derive(Clone, Debug)]
pub struct AnalysisSettingsBuilder {
    s: AnalysisSettings,
    ratio_set: bool,
    absolute_set: bool,
}

impl AnalysisSettingsBuilder {
    /// Joint values.
    pub fn configuration(mut self, c: Configuration) -> Self {
        self.s.configuration = c;
        self
    }
    /// What covered boundary points are ([`CoveredPoints`]; default `Exclude`).
    pub fn covered(mut self, c: CoveredPoints) -> Self {
        self.s.covered = c;
        self
    }
    /// The friction coefficient μ ≥ 0.
    pub fn mu(mut self, mu: Real) -> Self {
        self.s.contact = ContactModel::PointWithFriction { mu };
        self
    }
    /// The contact model (instead of [`Self::mu`]).
    pub fn contact_model(mut self, c: ContactModel) -> Self {
        self.s.contact = c;
        self
    }
    /// The torque scale λ.
    pub fn torque_scale(mut self, t: TorqueScale) -> Self {
        self.s.torque_scale = t;
        self
    }
    /// The boundary spacing (`None`: [`default_spacing`]).
    pub fn spacing(mut self, s: Option<Real>) -> Self {
        self.s.spacing = s;
        self
    }
    /// The contact allotment.
    pub fn contacts(mut self, c: ContactSpec) -> Self {
        self.s.contacts = c;
        self
    }
    /// Algorithm 1 or the random baseline.
    pub fn search_method(mut self, m: SearchMethod) -> Self {
        self.s.search.method = m;
        self
    }
    /// The seed.
    pub fn seed(mut self, seed: u64) -> Self {
        self.s.search.seed = seed;
        self
    }
    /// The iteration bound of the search.
    pub fn max_iterations(mut self, n: usize) -> Self {
        self.s.search.max_iterations = n;
        self
    }
    /// Closure tolerances.
    pub fn closure(mut self, c: ClosureSettings) -> Self {
        self.s.search.closure = c;
        self
    }
    /// The region rule.
    pub fn rule(mut self, r: RegionRule) -> Self {
        self.s.rule = r;
        self
    }
    /// `R` in `q_min = R·Q`, `0 < R ≤ 1`; conflicts with [`Self::min_quality`].
    pub fn min_quality_ratio(mut self, r: Real) -> Self {
        self.s.floor = QualityFloor::Ratio(r);
        self.ratio_set = true;
        self
    }
    /// An absolute quality floor `q_min > 0` (`None`: the ratio); conflicts with
    /// [`Self::min_quality_ratio`].
    pub fn min_quality(mut self, q: Option<Real>) -> Self {
        if let Some(q) = q {
            self.s.floor = QualityFloor::Absolute(q);
            self.absolute_set = true;
        }
        self
    }
    /// What the grasp is chosen for.
    pub fn objective(mut self, o: Objective) -> Self {
        self.s.objective = o;
        self
    }
    /// Candidate grasps the objective evaluates (`None`: its default). The count, not time, bounds
    /// the search, so one seed gives one result on every machine.
    pub fn candidates(mut self, n: Option<usize>) -> Self {
        self.s.candidates = n;
        self
    }
    /// A wall-time cap on the objective's search, on top of the candidate count.
    pub fn budget(mut self, t: Option<Duration>) -> Self {
        self.s.budget = t;
        self
    }
    /// Grasps to sample from the regions to check the guarantee (0 = off).
    pub fn verify(mut self, n: usize) -> Self {
        self.s.verify = n;
        self
    }
    /// Validates and returns the settings, with the region search's own (so that a built value
    /// never fails later for a setting's sake).
    pub fn build(self) -> Result<AnalysisSettings, AnalysisError> {
        let mut s = self.s;
        let bad = |name, value: String, reason| {
            Err(AnalysisError::Setting {
                name,
                value,
                reason,
            })
        };
        let mu = s.contact.friction();
        if !(mu.is_finite() && mu >= 0.0) {
            return bad("mu", mu.to_string(), "must be finite and ≥ 0");
        }
        if let TorqueScale::Fixed(v) = s.torque_scale {
            if !(v.is_finite() && v > 0.0) {
                return bad("torque scale", v.to_string(), "must be positive and finite");
            }
        }
        if let Some(sp) = s.spacing {
            if !(sp.is_finite() && sp > 0.0) {
                return bad("spacing", sp.to_string(), "must be positive and finite");
            }
        }
        if self.ratio_set && self.absolute_set {
            return Err(AnalysisError::TwoFloors);
        }
        match s.floor {
            QualityFloor::Ratio(r) if !(r > 0.0 && r <= 1.0) => {
                return bad("min quality ratio", r.to_string(), "must lie in (0, 1]");
            }
            QualityFloor::Absolute(q) if !(q.is_finite() && q > 0.0) => {
                return bad("min quality", q.to_string(), "must be positive and finite");
            }
            _ => {}
        }
        if s.candidates == Some(0) {
            return bad("candidates", "0".into(), "must be at least 1");
        }
        if s.budget.is_some_and(|b| b.is_zero()) {
            return bad("budget", "0 ms".into(), "must be positive");
        }
        if s.search.max_iterations == 0 {
            return bad("max iterations", "0".into(), "must be at least 1");
        }
        // The floor and the candidate count are set per analysis; both are valid there (a
        // force-closure grasp's `Q` is positive, and so is every default count).
        s.region_search = RegionSearchSettings::builder(1.0)
            .candidates(s.candidates.unwrap_or(DEFAULT_REGION_CANDIDATES))
            .time_budget(s.budget)
            .seed(s.search.seed)
            .rule(s.rule)
            .closure(s.search.closure.clone())
            .build()?;
        Ok(s)
    }
}

/// Wall-clock time of each stage.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Timings {
    /// Posing, sampling and tabulating wrenches.
    pub setup: Duration,
    /// Algorithm 1.
    pub synthesis: Duration,
    /// Algorithm 2.
    pub icr: Duration,
    /// The LP cross-check of the final grasp.
    pub lp: Duration,
    /// The sampling check.
    pub verify: Duration,
}

/// Everything [`analyze`] found.
#[derive(Clone, Debug)]
pub struct Analysis<'m> {
    /// The posed model.
    pub posed: PosedModel<'m>,
    /// `Ω`.
    pub boundary: Boundary,
    /// The wrench map.
    pub space: WrenchSpace,
    /// The tabulated wrenches.
    pub table: WrenchTable,
    /// The contact plan used.
    pub plan: ContactPlan,
    /// The search outcome (check `search.found`); its grasp and hull are the improved ones when
    /// an improvement ran.
    pub search: SearchOutcome,
    /// What the quality improvement did, when it ran.
    pub improvement: Option<Improvement>,
    /// The hull analysis of the initial grasp.
    pub initial_hull: HullAnalysis,
    /// The LP analysis of the final grasp.
    pub lp: LpAnalysis,
    /// `q_min` (the floor), when a grasp was found.
    pub min_quality: Option<Real>,
    /// `Q` of Algorithm 1's grasp (before the objective replaced it), when one was found.
    pub algorithm1_quality: Option<Real>,
    /// Where `min_quality` came from: a ratio of `algorithm1_quality` or an absolute value.
    pub floor: QualityFloor,
    /// The ICRs: empty when no grasp was found, or when the grasp's `Q` is below an absolute
    /// floor (see [`Analysis::below_floor`]).
    pub regions: Vec<ContactRegion>,
    /// Which facets the regions were computed from.
    pub region_basis: RegionBasisInfo,
    /// What the region search did, for [`Objective::Regions`].
    pub region_search: Option<RegionSearchReport>,
    /// The sampling check, when asked and a grasp was found.
    pub verification: Option<Verification>,
    /// Stage timings.
    pub timings: Timings,
}

/// The facets the regions of a grasp were computed from (`docs/regions.md`).
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum RegionBasisInfo {
    /// No regions.
    None,
    /// The whole hull of the grasp's primitive wrenches (Algorithm 2).
    FullHull,
    /// The hull of a subset of `rows` of the grasp's `of` primitive wrenches, with `facets`
    /// facets (`docs/regions.md` §3); primitives outside it are unconstrained.
    SubPolytope {
        /// Primitive wrenches in the subset.
        rows: usize,
        /// Primitive wrenches of the grasp.
        of: usize,
        /// Facets of the subset's hull.
        facets: usize,
    },
    /// No facets at all: balls of radius `Q_lb − q_min` around each primitive (long chains when
    /// no sub-polytope reaches the floor).
    Balls,
}

/// What the region search did, and its evidence (`docs/regions.md` §4).
#[derive(Clone, Debug, PartialEq)]
pub struct RegionSearchReport {
    /// Candidate grasps evaluated (the deterministic count, unless time stopped it first).
    pub candidates: usize,
    /// The candidate budget.
    pub budget: usize,
    /// Work done: refused without a hull, hulls built, regions computed.
    pub counts: crate::objective::SearchCounts,
    /// The lattice phase: its resolution, the lattice optimum and the box bound.
    pub lattice: Option<crate::objective::LatticeEvidence>,
    /// Whether the best grasp came late enough that more candidates would likely help.
    pub still_improving: bool,
    /// Moves kept.
    pub accepted: usize,
    /// The weakest region's share of its body's boundary for the best start grasp (Algorithm 1's,
    /// or the same after the hill climb on `Q`), at the floor.
    pub start_weakest: Real,
    /// Whether the wall-time budget stopped the search.
    pub stopped_by_time: bool,
    /// Candidates evaluated per second.
    pub rate: Real,
}

fn basis_info(
    basis: &crate::regions::RegionBasis,
    full: bool,
    table: &WrenchTable,
    grasp: &[usize],
) -> RegionBasisInfo {
    if full {
        RegionBasisInfo::FullHull
    } else {
        RegionBasisInfo::SubPolytope {
            rows: basis.rows.len(),
            of: grasp.len() * table.primitives_per_point(),
            facets: basis.facet_count(),
        }
    }
}

/// The regions of the grasp the search settled on, for the objectives that do not choose the
/// grasp for its regions: Algorithm 2 on the whole hull when it was built; on long chains
/// (no hull) the best sub-polytope (`docs/regions.md` §3), falling back to balls.
fn regions_of_grasp(
    table: &WrenchTable,
    boundary: &Boundary,
    search: &SearchOutcome,
    rule: RegionRule,
    floor: Real,
    basis: &BasisSettings,
    closure: &ClosureSettings,
) -> (Vec<ContactRegion>, RegionBasisInfo) {
    if search.hull.method == HullMethod::Qhull {
        let r = contact_regions(table, boundary, &search.grasp, &search.hull, rule, floor);
        return (r, RegionBasisInfo::FullHull);
    }
    // The sub-polytope is chosen once, for the primitive rule, and the asked rule is applied on
    // it: the paper rule then admits a subset of the primitive rule's points, contact by contact,
    // as it does on the whole hull.
    let outcome = region_outcome(
        table,
        boundary,
        &search.grasp,
        floor,
        RegionRule::Primitive,
        basis,
        closure,
    );
    match outcome {
        Some(o) => {
            let info = basis_info(&o.basis, o.full, table, &search.grasp);
            let regions = match rule {
                RegionRule::Primitive => o.regions,
                _ => subpolytope_regions(table, boundary, &search.grasp, &o.basis, rule, floor)
                    .unwrap_or(o.regions),
            };
            (regions, info)
        }
        None => {
            let q = search.hull.quality.unwrap_or(0.0);
            (
                ball_regions(table, boundary, &search.grasp, q, floor),
                RegionBasisInfo::Balls,
            )
        }
    }
}

impl Analysis<'_> {
    /// Each region's share of its body's boundary, in contact order.
    pub fn region_fractions(&self) -> Vec<Real> {
        self.regions
            .iter()
            .map(|r| boundary_fraction(&self.boundary, r))
            .collect()
    }

    /// The weakest region: the smallest share of its body's boundary (fewest points on a tie),
    /// which sets how far a finger may land off target.
    pub fn weakest_region(&self) -> Option<usize> {
        let f = self.region_fractions();
        (0..self.regions.len()).min_by(|&a, &b| {
            f[a].total_cmp(&f[b]).then(
                self.regions[a]
                    .indices
                    .len()
                    .cmp(&self.regions[b].indices.len()),
            )
        })
    }

    /// `Some(Q)` when the grasp is force-closure but its quality is below an absolute floor, so
    /// that no region can carry the guarantee; `--objective regions` or `quality` may reach it.
    pub fn below_floor(&self) -> Option<Real> {
        let q = self.search.hull.quality?;
        let floor = self.min_quality?;
        (self.search.found && self.regions.is_empty() && q < floor).then_some(q)
    }
}

/// The posed model, `Ω`, the wrench map and the wrench table: what every stage after the model
/// reads.
#[derive(Clone, Debug)]
pub struct Prepared<'m> {
    /// The model at the configuration.
    pub posed: PosedModel<'m>,
    /// `Ω`.
    pub boundary: Boundary,
    /// The wrench map (paper eqs. 1–4).
    pub space: WrenchSpace,
    /// The wrenches of every point of `Ω`.
    pub table: WrenchTable,
}

/// Poses the model and builds `Ω`, the wrench map and the wrench table.
pub fn prepare<'m>(
    model: &'m PlanarModel,
    settings: &AnalysisSettings,
) -> Result<Prepared<'m>, AnalysisError> {
    let posed = PosedModel::new(model, &settings.configuration)?;
    let spacing = settings.spacing.unwrap_or_else(|| default_spacing(model));
    let boundary = sample_boundary(&posed, spacing)?.with_covered(settings.covered);
    let space = WrenchSpace::new(&posed, settings.torque_scale)?;
    let table = WrenchTable::new(&space, &boundary, &settings.contact)?;
    Ok(Prepared {
        posed,
        boundary,
        space,
        table,
    })
}

/// What the objective did to Algorithm 1's grasp (which it replaces in place).
#[derive(Default)]
struct ObjectiveOutcome {
    improvement: Option<Improvement>,
    region_search: Option<RegionSearchReport>,
    /// Regions the objective already computed with its grasp (the region search).
    regions: Option<(Vec<ContactRegion>, RegionBasisInfo)>,
}

/// Runs the objective on Algorithm 1's grasp at the quality floor: nothing for
/// [`Objective::First`], the hill climb on `Q`, or the region search.
fn apply_objective(
    p: &Prepared<'_>,
    search: &mut SearchOutcome,
    settings: &AnalysisSettings,
    floor: Real,
    observe: &mut dyn FnMut(Progress),
) -> ObjectiveOutcome {
    let closure = &settings.search.closure;
    let (table, boundary) = (&p.table, &p.boundary);
    let mut out = ObjectiveOutcome::default();
    match settings.objective {
        Objective::First => {}
        Objective::Quality => {
            let (grasp, hull, report) = improve_grasp(
                table,
                boundary,
                &search.grasp,
                &search.hull,
                settings.candidates(),
                settings.search.seed,
                closure,
            );
            search.grasp = grasp;
            search.hull = hull;
            out.improvement = Some(report);
        }
        Objective::Regions => {
            let rs = settings
                .region_search
                .around(floor, settings.candidates_for(table.dim()));
            let starts = search_starts(
                table,
                boundary,
                &search.grasp,
                &search.hull,
                settings.search.seed,
                closure,
            );
            let found = search_regions(table, boundary, &starts, &rs, &mut |p| {
                observe(Progress::RegionSearch {
                    done: p.done,
                    total: p.total,
                    best_weakest: p.best_weakest,
                })
            });
            if let Some(found) = found {
                search.grasp = found.grasp.clone();
                search.hull = found.outcome.hull.clone();
                out.region_search = Some(RegionSearchReport {
                    candidates: found.candidates,
                    budget: settings.candidates_for(table.dim()),
                    accepted: found.accepted,
                    start_weakest: found.start_score.weakest,
                    stopped_by_time: found.stopped_by_time,
                    rate: found.rate(),
                    counts: found.counts,
                    lattice: found.lattice.clone(),
                    still_improving: found.still_improving(),
                });
                let info = basis_info(
                    &found.outcome.basis,
                    found.outcome.full,
                    table,
                    &search.grasp,
                );
                out.regions = Some((found.outcome.regions, info));
            }
        }
    }
    out
}

/// The floor, the regions and where they came from: none when no grasp was found or its `Q` is
/// below an absolute floor.
fn final_regions(
    p: &Prepared<'_>,
    search: &SearchOutcome,
    settings: &AnalysisSettings,
    floor: Option<Real>,
    chosen: Option<(Vec<ContactRegion>, RegionBasisInfo)>,
) -> (Option<Real>, Vec<ContactRegion>, RegionBasisInfo) {
    match (search.found, search.hull.quality, floor) {
        (true, Some(q), Some(floor)) if q >= floor * (1.0 - 1e-12) => {
            let (regions, basis) = chosen.unwrap_or_else(|| {
                regions_of_grasp(
                    &p.table,
                    &p.boundary,
                    search,
                    settings.rule,
                    floor,
                    &settings.basis,
                    &settings.search.closure,
                )
            });
            (Some(floor), regions, basis)
        }
        _ => (
            floor.filter(|_| search.found),
            vec![],
            RegionBasisInfo::None,
        ),
    }
}

/// Why a contact written `BODY:INDEX` names no boundary point. The message starts with the text
/// in quotes, so a front end can put the option's name before it (`--contact 'a:9': ...`).
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum ContactError {
    /// Not of the form `BODY:INDEX`.
    #[error("'{text}': expected BODY:INDEX")]
    Syntax {
        /// The text.
        text: String,
    },
    /// No body of that name or number.
    #[error("'{text}': no body '{body}'")]
    UnknownBody {
        /// The text.
        text: String,
        /// The body part.
        body: String,
    },
    /// The index is not a number.
    #[error("'{text}': index '{index}' is not a number")]
    BadIndex {
        /// The text.
        text: String,
        /// The index part.
        index: String,
    },
    /// The index is past the body's boundary points.
    #[error(
        "'{text}': body '{body}' has {} (indices 0 to {})",
        crate::summary::count(*.count, "boundary point", "boundary points"),
        .count.saturating_sub(1)
    )]
    OutOfRange {
        /// The text.
        text: String,
        /// The body's name.
        body: String,
        /// Its number of boundary points.
        count: usize,
    },
}

/// The global index into `Ω` of a contact written `BODY:INDEX`: a body name (or number) and an
/// index among that body's boundary points, as `chaingrasp check --contact` and the report's
/// contacts (`body`, `index`) write it.
pub fn parse_contact(
    model: &PlanarModel,
    boundary: &Boundary,
    text: &str,
) -> Result<usize, ContactError> {
    let (body, index) = text.rsplit_once(':').ok_or_else(|| ContactError::Syntax {
        text: text.to_string(),
    })?;
    let b = model
        .body_index(body)
        .or_else(|| {
            body.parse::<usize>()
                .ok()
                .filter(|&b| b < model.body_count())
        })
        .ok_or_else(|| ContactError::UnknownBody {
            text: text.to_string(),
            body: body.to_string(),
        })?;
    let k: usize = index.parse().map_err(|_| ContactError::BadIndex {
        text: text.to_string(),
        index: index.to_string(),
    })?;
    boundary
        .global_index(b, k)
        .ok_or_else(|| ContactError::OutOfRange {
            text: text.to_string(),
            body: model.bodies()[b].name.clone(),
            count: boundary.body_range(b).len(),
        })
}

/// A given grasp decided two ways, side by side: what `chaingrasp check` reports (with
/// [`crate::report::check_report`]).
#[derive(Clone, Debug)]
pub struct GraspCheck {
    /// The hull test (verdict, `Q`, facets).
    pub hull: HullAnalysis,
    /// The LP test; its ray quality is measured along the normal of the hull's closest facet.
    pub lp: LpAnalysis,
}

/// Decides the grasp `grasp` (global indices into `Ω`) by the hull and by LP.
pub fn check_grasp(table: &WrenchTable, grasp: &[usize], closure: &ClosureSettings) -> GraspCheck {
    let hull = hull_analysis(&table.grasp_primitives(grasp), table.dim(), closure);
    let lp = lp_beside_hull(table, grasp, &hull, closure);
    GraspCheck { hull, lp }
}

/// The LP test of a grasp whose hull analysis is `hull`, with the ray quality measured along the
/// normal of the hull's closest facet: the LP half of [`check_grasp`], and what [`analyze`]
/// reports beside the final grasp's hull.
fn lp_beside_hull(
    table: &WrenchTable,
    grasp: &[usize],
    hull: &HullAnalysis,
    closure: &ClosureSettings,
) -> LpAnalysis {
    let direction = hull.closest.map(|k| hull.facets[k].normal.as_slice());
    lp_analysis(
        &table.grasp_primitives(grasp),
        table.dim(),
        direction,
        closure,
    )
}

/// A long stage of [`analyze_observed`] reporting how far it has come.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum Progress {
    /// The sampling check: `done` of `total` grasps decided.
    Verify {
        /// Grasps decided so far.
        done: usize,
        /// Grasps to decide.
        total: usize,
    },
    /// The region search: `done` of `total` candidate grasps evaluated.
    RegionSearch {
        /// Candidates evaluated so far.
        done: usize,
        /// The candidate budget.
        total: usize,
        /// The best weakest region's share so far.
        best_weakest: Option<Real>,
    },
}

/// Runs the pipeline. "No FC grasp within the iteration bound" is an outcome
/// (`search.found == false`), not an error.
pub fn analyze<'m>(
    model: &'m PlanarModel,
    settings: &AnalysisSettings,
) -> Result<Analysis<'m>, AnalysisError> {
    analyze_observed(model, settings, &mut |_| {})
}

/// [`analyze`], reporting the progress of its long stages to `observe`, so that a front end can
/// draw a progress bar.
pub fn analyze_observed<'m>(
    model: &'m PlanarModel,
    settings: &AnalysisSettings,
    observe: &mut dyn FnMut(Progress),
) -> Result<Analysis<'m>, AnalysisError> {
    let t0 = Instant::now();
    let p = prepare(model, settings)?;
    analyze_from(model, p, settings, observe, t0)
}

/// [`analyze`] on a model already prepared for these settings ([`prepare`] with the same
/// configuration, spacing, contact model and torque scale), so that runs sharing them (an
/// experiment's seeds, rules and ratios) pose, sample and tabulate once: the same analysis, with
/// `timings.setup` counting only the contact plan's checks.
pub fn analyze_prepared<'m>(
    model: &'m PlanarModel,
    prepared: Prepared<'m>,
    settings: &AnalysisSettings,
) -> Result<Analysis<'m>, AnalysisError> {
    analyze_from(model, prepared, settings, &mut |_| {}, Instant::now())
}

/// The stages after [`prepare`], timed from `t0`.
fn analyze_from<'m>(
    model: &'m PlanarModel,
    p: Prepared<'m>,
    settings: &AnalysisSettings,
    observe: &mut dyn FnMut(Progress),
    t0: Instant,
) -> Result<Analysis<'m>, AnalysisError> {
    let plan = settings.contacts.plan(model)?;
    plan.validate(model, &p.boundary, p.table.primitives_per_point())?;
    let t1 = Instant::now();
    let mut search = find_grasp(&p.table, &p.boundary, &plan, &settings.search);
    let closure = &settings.search.closure;
    let floor = match (settings.floor, search.found, search.hull.quality) {
        (QualityFloor::Absolute(q), _, _) => Some(q),
        (QualityFloor::Ratio(r), true, Some(q)) => Some(r * q),
        _ => None,
    };
    let algorithm1_quality = search.hull.quality.filter(|_| search.found);
    let objective = match (search.found, floor) {
        (true, Some(floor)) => apply_objective(&p, &mut search, settings, floor, observe),
        _ => ObjectiveOutcome::default(),
    };
    let t2 = Instant::now();
    // The search hands on the first grasp's hull when it built it.
    let initial_hull = search.initial_hull.clone().unwrap_or_else(|| {
        hull_analysis(
            &p.table.grasp_primitives(&search.initial),
            p.table.dim(),
            closure,
        )
    });
    let (min_quality, regions, region_basis) =
        final_regions(&p, &search, settings, floor, objective.regions);
    let t3 = Instant::now();
    let lp = lp_beside_hull(&p.table, &search.grasp, &search.hull, closure);
    let t4 = Instant::now();
    let verification = match (settings.verify, min_quality) {
        (n, Some(q)) if n > 0 && !regions.is_empty() => Some(verify_regions_observed(
            &p.table,
            &regions,
            q,
            n,
            settings.search.seed,
            closure,
            &mut |done| observe(Progress::Verify { done, total: n }),
        )),
        _ => None,
    };
    let t5 = Instant::now();
    let Prepared {
        posed,
        boundary,
        space,
        table,
    } = p;
    Ok(Analysis {
        posed,
        boundary,
        space,
        table,
        plan,
        search,
        improvement: objective.improvement,
        initial_hull,
        lp,
        min_quality,
        algorithm1_quality,
        floor: settings.floor,
        regions,
        region_basis,
        region_search: objective.region_search,
        verification,
        timings: Timings {
            setup: t1 - t0,
            synthesis: t2 - t1,
            icr: t3 - t2,
            lp: t4 - t3,
            verify: t5 - t4,
        },
    })
}
