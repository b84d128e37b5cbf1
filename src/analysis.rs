//! The whole pipeline in one call: pose, sample `Ω`, tabulate wrenches, find an FC grasp
//! (Algorithm 1), compute its ICRs (Algorithm 2) and check them by sampling.

use crate::closure::{hull_analysis, lp_analysis, ClosureSettings, HullAnalysis, LpAnalysis};
use crate::kinematics::PosedModel;
use crate::math::Real;
use crate::model::{
    default_spacing, sample_boundary, Boundary, Configuration, ModelError, PlanarModel,
};
use crate::regions::{
    contact_regions, verify_regions_observed, ContactRegion, RegionRule, Verification,
};
use crate::synthesis::{
    find_grasp, improve_grasp, ContactPlan, Improvement, PlanError, SearchMethod, SearchOutcome,
    SearchSettings,
};
use crate::wrench::{TorqueScale, WrenchSpace, WrenchTable};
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

/// Validated settings of [`analyze`]; build them with [`AnalysisSettings::builder`].
#[derive(Clone, Debug)]
pub struct AnalysisSettings {
    pub(crate) configuration: Configuration,
    pub(crate) mu: Real,
    pub(crate) torque_scale: TorqueScale,
    pub(crate) spacing: Option<Real>,
    pub(crate) contacts: ContactSpec,
    pub(crate) search: SearchSettings,
    pub(crate) rule: RegionRule,
    pub(crate) min_quality_ratio: Real,
    pub(crate) verify: usize,
    pub(crate) improve: usize,
}

impl AnalysisSettings {
    /// A builder with the defaults: μ = 0.5 (the paper's), automatic torque scale and spacing,
    /// automatic contacts, Algorithm 1 with seed 1 and at most 20 000 iterations, the `primitive`
    /// rule, `q_min = Q`, no verification.
    pub fn builder() -> AnalysisSettingsBuilder {
        AnalysisSettingsBuilder {
            s: AnalysisSettings {
                configuration: Configuration::new(),
                mu: 0.5,
                torque_scale: TorqueScale::Auto,
                spacing: None,
                contacts: ContactSpec::Auto,
                search: SearchSettings::default(),
                rule: RegionRule::Primitive,
                min_quality_ratio: 1.0,
                verify: 0,
                improve: 0,
            },
        }
    }
    /// The friction coefficient.
    pub fn mu(&self) -> Real {
        self.mu
    }
    /// The region rule.
    pub fn rule(&self) -> RegionRule {
        self.rule
    }
    /// `R` in `q_min = R·Q`.
    pub fn min_quality_ratio(&self) -> Real {
        self.min_quality_ratio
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
    /// Tries of the quality improvement (0 = off).
    pub fn improve(&self) -> usize {
        self.improve
    }
}

/// Builder for [`AnalysisSettings`]; [`AnalysisSettingsBuilder::build`] validates every value.
#[derive(Clone, Debug)]
pub struct AnalysisSettingsBuilder {
    s: AnalysisSettings,
}

impl AnalysisSettingsBuilder {
    /// Joint values.
    pub fn configuration(mut self, c: Configuration) -> Self {
        self.s.configuration = c;
        self
    }
    /// The friction coefficient μ ≥ 0.
    pub fn mu(mut self, mu: Real) -> Self {
        self.s.mu = mu;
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
    /// `R` in `q_min = R·Q`, `0 < R ≤ 1`.
    pub fn min_quality_ratio(mut self, r: Real) -> Self {
        self.s.min_quality_ratio = r;
        self
    }
    /// Tries of [`crate::synthesis::improve_grasp`] between Algorithms 1 and 2 (0 = off, the
    /// paper's pipeline).
    pub fn improve(mut self, tries: usize) -> Self {
        self.s.improve = tries;
        self
    }
    /// Grasps to sample from the regions to check the guarantee (0 = off).
    pub fn verify(mut self, n: usize) -> Self {
        self.s.verify = n;
        self
    }
    /// Validates and returns the settings.
    pub fn build(self) -> Result<AnalysisSettings, AnalysisError> {
        let s = self.s;
        let bad = |name, value: String, reason| {
            Err(AnalysisError::Setting {
                name,
                value,
                reason,
            })
        };
        if !(s.mu.is_finite() && s.mu >= 0.0) {
            return bad("mu", s.mu.to_string(), "must be finite and ≥ 0");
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
        let r = s.min_quality_ratio;
        if !(r > 0.0 && r <= 1.0) {
            return bad("min quality ratio", r.to_string(), "must lie in (0, 1]");
        }
        if s.search.max_iterations == 0 {
            return bad("max iterations", "0".into(), "must be at least 1");
        }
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
    /// `q_min`, when a grasp was found.
    pub min_quality: Option<Real>,
    /// The ICRs (empty when no grasp was found).
    pub regions: Vec<ContactRegion>,
    /// The sampling check, when asked and a grasp was found.
    pub verification: Option<Verification>,
    /// Stage timings.
    pub timings: Timings,
}

/// Poses the model and builds `Ω`, the wrench map and the wrench table.
pub fn prepare<'m>(
    model: &'m PlanarModel,
    settings: &AnalysisSettings,
) -> Result<(PosedModel<'m>, Boundary, WrenchSpace, WrenchTable), AnalysisError> {
    let posed = model.pose(&settings.configuration)?;
    let spacing = settings.spacing.unwrap_or_else(|| default_spacing(model));
    let boundary = sample_boundary(&posed, spacing)?;
    let space = WrenchSpace::new(&posed, settings.torque_scale)?;
    let table = WrenchTable::new(&space, &boundary, settings.mu)?;
    Ok((posed, boundary, space, table))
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
    #[error("'{text}': body '{body}' has {count} boundary points (indices 0..{count})")]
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
    let w = table.grasp_primitives(grasp);
    let hull = hull_analysis(&w, table.dim(), closure);
    let direction = hull.closest.map(|k| hull.facets[k].normal.clone());
    let lp = lp_analysis(&w, table.dim(), direction.as_deref(), closure);
    GraspCheck { hull, lp }
}

/// A long stage of [`analyze_observed`] reporting how far it has come.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Progress {
    /// The sampling check: `done` of `total` grasps decided.
    Verify {
        /// Grasps decided so far.
        done: usize,
        /// Grasps to decide.
        total: usize,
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
    let (posed, boundary, space, table) = prepare(model, settings)?;
    let plan = settings.contacts.plan(model)?;
    plan.validate(model, &boundary, table.primitives_per_point())?;
    let t1 = Instant::now();
    let mut search = find_grasp(&table, &boundary, &plan, &settings.search);
    let improvement = (settings.improve > 0 && search.found).then(|| {
        let (grasp, hull, report) = improve_grasp(
            &table,
            &boundary,
            &search.grasp,
            &search.hull,
            settings.improve,
            settings.search.seed,
            &settings.search.closure,
        );
        search.grasp = grasp;
        search.hull = hull;
        report
    });
    let t2 = Instant::now();
    let closure = &settings.search.closure;
    let initial_hull = hull_analysis(
        &table.grasp_primitives(&search.initial),
        table.dim(),
        closure,
    );
    let (min_quality, regions) = match (search.found, search.hull.quality) {
        (true, Some(q)) => {
            let q_min = settings.min_quality_ratio * q;
            let r = contact_regions(
                &table,
                &boundary,
                &search.grasp,
                &search.hull,
                settings.rule,
                q_min,
            );
            (Some(q_min), r)
        }
        _ => (None, vec![]),
    };
    let t3 = Instant::now();
    let direction = search
        .hull
        .closest
        .map(|k| search.hull.facets[k].normal.clone());
    let lp = lp_analysis(
        &table.grasp_primitives(&search.grasp),
        table.dim(),
        direction.as_deref(),
        closure,
    );
    let t4 = Instant::now();
    let verification = match (settings.verify, min_quality) {
        (n, Some(q)) if n > 0 => Some(verify_regions_observed(
            &table,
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
    Ok(Analysis {
        posed,
        boundary,
        space,
        table,
        plan,
        search,
        improvement,
        initial_hull,
        lp,
        min_quality,
        regions,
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

impl Analysis<'_> {
    /// The picture of the paper's Figs. 6–9: the initial grasp beside the final grasp and its
    /// regions (just the final panel when the search started from an FC grasp).
    pub fn picture(&self, mu: Real) -> crate::render::Picture {
        use crate::render::{Panel, Picture, PictureBody, PictureContact};
        let model = self.posed.model();
        let bodies: Vec<PictureBody> = model
            .bodies()
            .iter()
            .enumerate()
            .map(|(b, body)| PictureBody {
                name: body.name.clone(),
                shapes: body
                    .shapes
                    .iter()
                    .map(|s| s.transformed(self.posed.pose(b)))
                    .collect(),
            })
            .collect();
        let joints: Vec<_> = model
            .joints()
            .iter()
            .map(|j| self.posed.pose(j.child) * j.anchor)
            .collect();
        let contacts = |grasp: &[usize]| -> Vec<PictureContact> {
            grasp
                .iter()
                .enumerate()
                .map(|(k, &i)| {
                    let p = &self.boundary.points()[i];
                    PictureContact {
                        point: p.position,
                        normal: p.normal,
                        mu,
                        label: format!("c{} ({})", k + 1, model.bodies()[p.body].name),
                    }
                })
                .collect()
        };
        let mut panels = Vec::new();
        if self.search.initial != self.search.grasp {
            panels.push(Panel {
                caption: format!(
                    "a) initial grasp ({})",
                    if self.initial_hull.verdict.is_force_closure() {
                        "FC"
                    } else {
                        "not FC"
                    }
                ),
                bodies: bodies.clone(),
                joints: joints.clone(),
                contacts: contacts(&self.search.initial),
                regions: vec![],
            });
        }
        let caption = if self.search.found {
            format!(
                "{}FC grasp after {} iteration{} and its ICRs",
                if panels.is_empty() { "" } else { "b) " },
                self.search.iterations,
                if self.search.iterations == 1 { "" } else { "s" }
            )
        } else {
            format!("no FC grasp within {} iterations", self.search.iterations)
        };
        panels.push(Panel {
            caption,
            bodies,
            joints,
            contacts: contacts(&self.search.grasp),
            regions: self
                .regions
                .iter()
                .map(|r| region_runs(&self.boundary, &r.indices))
                .collect(),
        });
        let title = match (
            self.search.found,
            self.search.hull.quality,
            self.min_quality,
        ) {
            (true, Some(q), Some(qm)) => {
                format!("{}: Q = {q:.4}, q_min = {qm:.4}, mu = {mu}", model.name())
            }
            _ => format!("{}: mu = {mu}", model.name()),
        };
        Picture { title, panels }
    }
}

/// A region as runs of consecutive boundary points, each run followed along the `next` links.
fn region_runs(boundary: &Boundary, indices: &[usize]) -> Vec<Vec<crate::math::Point2>> {
    let inside: std::collections::HashSet<usize> = indices.iter().copied().collect();
    let pts = boundary.points();
    let mut done = std::collections::HashSet::new();
    let mut runs = Vec::new();
    // Starts: points whose predecessor is outside; then any left (a region that is a whole loop).
    let mut starts: Vec<usize> = indices
        .iter()
        .copied()
        .filter(|&i| pts[i].neighbors[0].is_none_or(|p| !inside.contains(&p)))
        .collect();
    starts.extend(indices.iter().copied());
    for s in starts {
        if done.contains(&s) {
            continue;
        }
        let mut run = Vec::new();
        let mut k = s;
        loop {
            done.insert(k);
            run.push(pts[k].position);
            match pts[k].neighbors[1] {
                Some(n) if inside.contains(&n) && !done.contains(&n) => k = n,
                Some(n) if n == s && run.len() > 2 => {
                    run.push(pts[n].position);
                    break;
                }
                _ => break,
            }
        }
        runs.push(run);
    }
    runs
}
