//! The settings of an analysis, validated once by [`AnalysisSettingsBuilder::build`].

use crate::basis::BasisSettings;
use crate::closure::ClosureSettings;
use crate::labels::SettingError;
use crate::math::Real;
use crate::objective::RegionSearchSettings;
use crate::planar::boundary::CoveredPoints;
use crate::planar::model::{Configuration, ModelError, PlanarModel};
use crate::planar::wrench::{ContactModel, TorqueScale};
use crate::regions::RegionRule;
use crate::synthesis::{ContactPlan, PlanError, SearchMethod, SearchSettings};
use std::time::Duration;

/// Why an analysis could not run: bad input, never "no grasp found".
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum AnalysisError {
    /// The model or the configuration.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The contact plan.
    #[error(transparent)]
    Plan(#[from] PlanError),
    /// A region-search setting (checked by [`AnalysisSettingsBuilder::build`]).
    #[error(transparent)]
    RegionSearch(#[from] crate::objective::RegionSearchError),
    /// A setting out of range: refused by [`AnalysisSettingsBuilder::build`], or by the stage
    /// that uses it when the range depends on the model (a spacing too fine for a body).
    #[error(transparent)]
    Setting(#[from] SettingError),
    /// The spatial model: its geometry, configuration or settings (docs/spatial.md).
    #[error(transparent)]
    Spatial(#[from] crate::spatial::SpatialError),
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
        let graph = crate::surface::BodyGraph::planar(model);
        self.plan_on(&graph, || ContactPlan::auto(&graph))
    }

    /// The plan on `graph`, `auto` giving the geometry's own automatic plan.
    pub fn plan_on(
        &self,
        graph: &crate::surface::BodyGraph,
        auto: impl FnOnce() -> ContactPlan,
    ) -> Result<ContactPlan, PlanError> {
        Ok(match self {
            ContactSpec::Auto => auto(),
            ContactSpec::Total(n) => ContactPlan::total(graph, *n),
            ContactSpec::PerBody(c) => ContactPlan::explicit(graph, c)?,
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
    /// ([`search_regions`](crate::objective::search_regions); `docs/regions.md`).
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
    /// `q_min = R·Q₀`, `0 < R ≤ 1` (the paper: `R = 1`). `Q₀` depends on the objective
    /// ([`FloorBase`](super::FloorBase)): for [`Objective::Regions`], the median `Q` of Algorithm
    /// 1's grasps from the seeds [`FLOOR_SEEDS`], whatever the analysis's seed
    /// (`docs/regions.md` §4.6); for [`Objective::First`] and [`Objective::Quality`], `Q` of
    /// Algorithm 1's grasp at the analysis's seed, as the paper has it.
    Ratio(Real),
    /// An absolute `q_min` (unit-free under the automatic torque scale).
    Absolute(Real),
}

/// The seeds of Algorithm 1's runs whose median `Q` is the region search's ratio floor, and whose
/// grasps join its starts, whatever the analysis's own seed (`docs/regions.md` §4.6). Ten: the
/// median of ten runs is the floor the seed-by-seed default gave half of the first ten seeds.
pub const FLOOR_SEEDS: std::ops::RangeInclusive<u64> = 1..=10;

/// Candidates the quality hill climb tries when no count is given.
pub const DEFAULT_QUALITY_CANDIDATES: usize = 300;
/// Candidates the region search evaluates when no count is given, up to dimension 6
/// ([`crate::objective::default_candidates`] for every dimension).
pub const DEFAULT_REGION_CANDIDATES: usize = crate::objective::DEFAULT_CANDIDATES;

/// Validated settings of [`analyze`](super::analyze); build them with [`AnalysisSettings::builder`].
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
    /// The finger width (`None`: [`default_finger_width`](crate::planar::boundary::default_finger_width)).
    pub(crate) finger_width: Option<Real>,
    /// The sub-polytope choice of the regions of a grasp the objective did not choose for its
    /// regions (long chains without a hull).
    pub(crate) basis: BasisSettings,
    /// The region search's settings apart from its floor and candidate count, which depend on
    /// Algorithm 1's grasp and the wrench space ([`RegionSearchSettings::around`]).
    pub(crate) region_search: RegionSearchSettings,
    /// Threads the analysis may use (0: every core).
    pub(crate) threads: usize,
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
    /// rule, the region search, `q_min = 1·Q₀` ([`QualityFloor::Ratio`]), no verification.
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
                finger_width: None,
                basis: BasisSettings::default(),
                region_search: RegionSearchSettings::builder(1.0)
                    .build()
                    .expect("the region search's defaults are valid"),
                threads: 0,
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
    /// The finger width given (`None`: the model's default,
    /// [`default_finger_width`](crate::planar::boundary::default_finger_width)).
    pub fn finger_width(&self) -> Option<Real> {
        self.finger_width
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
    /// `R` in `q_min = R·Q₀`, when the floor is a ratio ([`QualityFloor::Ratio`] says what `Q₀`
    /// is).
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
    /// Threads the analysis may use (at least 1): the setting, or every core when it is 0.
    pub fn threads(&self) -> usize {
        self.region_search.threads()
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
    /// The same settings with the closure tests' settings `closure`, the sub-polytope choice
    /// `basis` and, when no count was given, the region search's candidate count `candidates`
    /// (a spatial model's, which its geometry chooses).
    pub(crate) fn with_geometry(
        &self,
        closure: ClosureSettings,
        basis: BasisSettings,
        candidates: usize,
    ) -> AnalysisSettings {
        let mut s = self.clone();
        // The region search keeps its own copy, made when the settings were built: it must follow,
        // or a spatial search builds Qhull's hulls up to the plane's dimension (minutes in 10-D).
        s.region_search = s.region_search.with_closure(closure.clone());
        s.search.closure = closure;
        s.basis = basis;
        if s.objective == Objective::Regions && s.candidates.is_none() {
            s.candidates = Some(candidates);
        }
        s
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
    /// The boundary spacing (`None`: [`default_spacing`](crate::planar::boundary::default_spacing)).
    pub fn spacing(mut self, s: Option<Real>) -> Self {
        self.s.spacing = s;
        self
    }
    /// The finger width: contacts of a grasp stand at least this far apart, and so do the points
    /// of different regions (`docs/conventions.md` §9). `Some(0.0)` sets no limit (the paper's
    /// behaviour); `None` takes [`default_finger_width`](crate::planar::boundary::default_finger_width).
    pub fn finger_width(mut self, w: Option<Real>) -> Self {
        self.s.finger_width = w;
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
    /// `R` in `q_min = R·Q₀`, `0 < R ≤ 1` (`Q₀`: [`QualityFloor::Ratio`]); conflicts with
    /// [`Self::min_quality`].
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
    /// Threads the analysis may use: the region search's lattice phase, the floor's runs of
    /// Algorithm 1 and the climb beside them, and the candidates decided ahead (0, the default:
    /// every core). The result does not depend on it (docs/regions.md §4.4, §4.7); an
    /// experiment's runs take 1 each, as its workers already share the cores.
    pub fn threads(mut self, n: usize) -> Self {
        self.s.threads = n;
        self
    }
    /// Validates and returns the settings, with the region search's own (so that a built value
    /// never fails later for a setting's sake).
    pub fn build(self) -> Result<AnalysisSettings, AnalysisError> {
        let mut s = self.s;
        let bad = |name, value: String, reason: &str| {
            Err(AnalysisError::Setting(SettingError {
                name,
                value,
                reason: reason.to_string(),
            }))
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
        if let Some(w) = s.finger_width {
            if !(w.is_finite() && w >= 0.0) {
                return bad("finger width", w.to_string(), "must be finite and ≥ 0");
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
            .threads(s.threads)
            .build()?;
        Ok(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planar::model::bar_chain;

    #[test]
    fn a_geometry_s_closure_settings_reach_the_region_search_too() {
        let spatial = ClosureSettings::builder().max_hull_dim(8).build().unwrap();
        let s = AnalysisSettings::builder().build().unwrap();
        assert_eq!(s.region_search.closure().max_hull_dim(), 10);
        let g = s.with_geometry(spatial.clone(), BasisSettings::quick(), 500);
        assert_eq!(g.search.closure, spatial);
        assert_eq!(g.region_search.closure(), &spatial);
    }

    #[test]
    fn the_threads_reach_the_region_search_and_its_geometry_s_copy() {
        let s = AnalysisSettings::builder().threads(3).build().unwrap();
        assert_eq!((s.threads(), s.region_search.threads()), (3, 3));
        let spatial = ClosureSettings::builder().max_hull_dim(8).build().unwrap();
        let g = s.with_geometry(spatial, BasisSettings::quick(), 500);
        assert_eq!(g.region_search.threads(), 3);
        let every = AnalysisSettings::builder().build().unwrap();
        assert!(every.threads() >= 1);
    }

    #[test]
    fn a_spacing_too_fine_for_a_body_is_a_setting_error_of_the_analysis() {
        let model = bar_chain(&[0.3]).build().unwrap();
        let settings = AnalysisSettings::builder()
            .spacing(Some(1e-9))
            .build()
            .unwrap();
        let err = crate::analysis::analyze(&model, &settings).unwrap_err();
        let AnalysisError::Setting(e) = &err else {
            panic!("not a setting error: {err:?}");
        };
        assert_eq!((e.name, e.value.as_str()), ("spacing", "0.000000001"));
        assert!(
            err.to_string()
                .starts_with("spacing = 0.000000001: would give body 'base' about"),
            "{err}"
        );
    }

    #[test]
    fn the_stages_refuse_settings_with_the_builder_s_words() {
        let mu = ContactModel::point_with_friction(-1.0).unwrap_err();
        assert_eq!(mu.to_string(), "mu = -1: must be finite and ≥ 0");
        let built = AnalysisSettings::builder().mu(-1.0).build().unwrap_err();
        assert_eq!(built.to_string(), mu.to_string());
        let model = bar_chain(&[0.3]).build().unwrap();
        let posed =
            crate::planar::kinematics::PosedModel::new(&model, &Configuration::new()).unwrap();
        let lambda =
            crate::planar::wrench::WrenchSpace::new(&posed, TorqueScale::Fixed(0.0)).unwrap_err();
        let built = AnalysisSettings::builder()
            .torque_scale(TorqueScale::Fixed(0.0))
            .build()
            .unwrap_err();
        assert_eq!(
            lambda.to_string(),
            "torque scale = 0: must be positive and finite"
        );
        assert_eq!(built.to_string(), lambda.to_string());
    }
}
