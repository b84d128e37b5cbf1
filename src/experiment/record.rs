//! One run of an experiment, its result row, and the summary over rows.

use super::RunSpec;
use crate::analysis::{
    analyze_shared, analyze_spatial_prepared, prepare, AnalysisError, AnalysisSettings, Outcome,
    Prepared,
};
use crate::math::Real;
use crate::planar::model::{Configuration, LoadOptions, PlanarModel};
use crate::planar::wrench::TorqueScale;
use crate::regions::boundary_fraction;
use crate::report::analysis_report;
use crate::spatial::{
    load_in_geometry, prepare_spatial, GeometryChoice, LoadedModel, PreparedSpatial, SpatialModel,
    SpatialSettings,
};
use serde::{Deserialize, Serialize};
use std::collections::{BTreeMap, HashMap};
use std::path::PathBuf;
use std::sync::{Arc, Mutex};

/// How a run ended, the `status` column: `fc`, `no_fc` or `error`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RunStatus {
    /// A force-closure grasp was found.
    ForceClosure,
    /// No force-closure grasp within the iteration bound.
    NoForceClosure,
    /// The run failed (a model that does not load, a bad contact plan); `error` says why.
    Error,
}

crate::labels::labelled_enum!(RunStatus, "status", {
    ForceClosure => "fc",
    NoForceClosure => "no_fc",
    Error => "error",
});

/// One row of `results.csv` / `results.jsonl`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunRow {
    /// The run's index in the experiment's run list.
    pub run: usize,
    /// The model as written in the experiment file.
    pub model: String,
    /// Joint values, `name=value` separated by `;` (empty: all zero).
    pub joints: String,
    /// μ.
    pub mu: Real,
    /// Seed.
    pub seed: u64,
    /// Contact plan.
    pub contacts: String,
    /// Region rule.
    pub rule: String,
    /// `R`.
    pub min_quality_ratio: Real,
    /// Grasp search.
    pub search: String,
    /// Tries of the quality improvement (0: off).
    #[serde(default)]
    pub improve: usize,
    /// `first`, `quality` or `regions`.
    #[serde(default)]
    pub objective: String,
    /// Covered boundary points: `exclude` or `allow` (`docs/conventions.md` §7).
    #[serde(default)]
    pub covered: String,
    /// The absolute quality floor asked for (empty when the floor is `min_quality_ratio`).
    #[serde(default)]
    pub min_quality: Option<Real>,
    /// Whether the run found a force-closure grasp, or failed.
    pub status: RunStatus,
    /// The floor `q_min` the regions guarantee: `R·Q`, or `min_quality`.
    #[serde(default)]
    pub q_min: Option<Real>,
    /// Grasps tried.
    pub iterations: Option<usize>,
    /// `Q` of the final grasp when FC.
    pub quality: Option<Real>,
    /// Algorithm 1 time.
    pub synthesis_ms: Option<Real>,
    /// Algorithm 2 time.
    pub icr_ms: Option<Real>,
    /// Points in all regions.
    pub icr_points: Option<usize>,
    /// Points in the smallest region.
    pub icr_min_points: Option<usize>,
    /// The weakest region's share of its body's boundary (it sets the grasp's tolerance).
    #[serde(default)]
    pub icr_min_fraction: Option<Real>,
    /// Grasps sampled from the regions.
    pub verify_samples: Option<usize>,
    /// Sampled grasps that broke the guarantee.
    pub verify_violations: Option<usize>,
    /// Sampled grasps the hull-free test could not decide (long chains only).
    #[serde(default)]
    pub verify_undecided: Option<usize>,
    /// Hull verdict of the final grasp.
    pub hull_fc: Option<bool>,
    /// LP verdict of the final grasp.
    pub lp_fc: Option<bool>,
    /// Whether they agree.
    pub agree: Option<bool>,
    /// The error message of a failed run.
    pub error: String,
}

/// Loads each model file named by `runs` once, with default load options (as experiments load
/// them), in the runs' geometry ([`load_in_geometry`]; an experiment has one). A file that does
/// not load is kept as its error message, so that its runs become `error` rows of [`run_one`]
/// while the others go on.
pub fn load_models(runs: &[RunSpec]) -> BTreeMap<PathBuf, Result<GeometryChoice, String>> {
    let mut models = BTreeMap::new();
    for r in runs {
        models
            .entry(r.model_path.clone())
            .or_insert_with(|| load_model(r));
    }
    models
}

/// The model file of `spec`, loaded in its geometry with default load options, or the message
/// of the error loading it.
pub fn load_model(spec: &RunSpec) -> Result<GeometryChoice, String> {
    load_in_geometry(&spec.model_path, &LoadOptions::default(), spec.geometry)
        .map_err(|e| e.to_string())
}

/// The rows as the text of `results.csv`: one line per row in field order, after a header line
/// of the column names when `header` is set (leave it off to append to an existing file).
pub fn rows_csv(rows: &[RunRow], header: bool) -> String {
    let mut w = csv::WriterBuilder::new()
        .has_headers(header)
        .from_writer(vec![]);
    for r in rows {
        w.serialize(r).expect("rows serialize");
    }
    String::from_utf8(w.into_inner().expect("writing to memory cannot fail"))
        .expect("rows are UTF-8")
}

/// The rows as the text of `results.jsonl`: one JSON object per line, each line ending in `\n`.
pub fn rows_jsonl(rows: &[RunRow]) -> String {
    rows.iter()
        .map(|r| serde_json::to_string(r).expect("rows serialize") + "\n")
        .collect()
}

/// A finished run: its row and, when asked, its report and picture.
#[derive(Clone, Debug)]
pub struct RunOutcome {
    /// The row.
    pub row: RunRow,
    /// The JSON report.
    pub report: Option<String>,
    /// The SVG picture.
    pub svg: Option<String>,
}

fn joints_text(j: &BTreeMap<String, Real>) -> String {
    j.iter()
        .map(|(k, v)| format!("{k}={v}"))
        .collect::<Vec<_>>()
        .join(";")
}

/// Which per-run files [`run_one`] renders besides the row, and the threads its analysis may
/// use.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RunOutputs {
    /// The JSON report.
    pub report: bool,
    /// The SVG picture.
    pub svg: bool,
    /// Threads one run's analysis may use ([`AnalysisSettings::threads`]; 0: every core). A
    /// pool of workers that runs several at once gives each 1: the runs already share the
    /// cores, and the rows do not depend on it.
    pub threads: usize,
}

/// Prepared models ([`prepare`]: posed model, `Ω`, wrench map and table) shared by the runs that
/// have the same model file, joint values, spacing, friction coefficient and torque scale, so
/// that seeds, rules and ratios of one configuration sample and tabulate once. Safe to share
/// between threads; it keeps the most recent [`PreparedCache::CAPACITY`] configurations (runs
/// are expanded configuration by configuration, so a sweep over many joint values does not
/// keep them all).
pub struct PreparedCache<'m> {
    map: Mutex<HashMap<String, Arc<Result<Prepared<'m>, String>>>>,
    spatial: Mutex<HashMap<String, Arc<Result<PreparedSpatial<'m>, String>>>>,
}

impl Default for PreparedCache<'_> {
    fn default() -> Self {
        PreparedCache {
            map: Mutex::new(HashMap::new()),
            spatial: Mutex::new(HashMap::new()),
        }
    }
}

/// The key of a run's configuration: the runs that share it share one preparation (a spatial
/// one holds the pyramid's rows, so its edges are part of it).
fn configuration_key(spec: &RunSpec) -> String {
    format!(
        "{}|{:?}|{:?}|{:?}|{:?}|{}",
        spec.model_path.display(),
        spec.joints,
        spec.spacing,
        spec.mu,
        spec.torque_scale,
        spec.cone_edges
    )
}

/// The value of `key` in `map`, made by `make` (outside the lock) when absent; a map at
/// [`PreparedCache::CAPACITY`] starts afresh. A worker that panicked while holding the lock left
/// the map whole (entries are inserted complete), so a poisoned lock is taken over.
fn cached<T>(
    map: &Mutex<HashMap<String, Arc<T>>>,
    key: String,
    make: impl FnOnce() -> T,
) -> Arc<T> {
    let lock = || map.lock().unwrap_or_else(|e| e.into_inner());
    if let Some(p) = lock().get(&key) {
        return Arc::clone(p);
    }
    // Made outside the lock: another thread may make the same one meanwhile, and the first to
    // finish is kept; both are the same.
    let p = Arc::new(make());
    let mut map = lock();
    if map.len() >= PreparedCache::CAPACITY {
        map.clear();
    }
    Arc::clone(map.entry(key).or_insert(p))
}

impl<'m> PreparedCache<'m> {
    /// Configurations kept at once; when full, the cache starts afresh.
    pub const CAPACITY: usize = 64;

    /// An empty cache.
    pub fn new() -> Self {
        PreparedCache::default()
    }

    /// The prepared model of `spec`'s configuration, prepared now if no run had it yet (or the
    /// message of the error preparing it).
    fn get(
        &self,
        spec: &RunSpec,
        model: &'m PlanarModel,
        settings: &AnalysisSettings,
    ) -> Arc<Result<Prepared<'m>, String>> {
        cached(&self.map, configuration_key(spec), || {
            prepare(model, settings).map_err(|e| e.to_string())
        })
    }

    /// [`PreparedCache::get`] for a spatial model.
    fn get_spatial(
        &self,
        spec: &RunSpec,
        model: &'m SpatialModel,
        spatial: &SpatialSettings,
    ) -> Arc<Result<PreparedSpatial<'m>, String>> {
        cached(&self.spatial, configuration_key(spec), || {
            prepare_spatial(model, spatial).map_err(|e| e.to_string())
        })
    }
}

/// Runs one point of the experiment on an already loaded model (or the error of loading it),
/// planar or spatial as it was loaded. Never panics on bad settings: they become an `error` row.
pub fn run_one(
    spec: &RunSpec,
    model: Result<&GeometryChoice, &str>,
    outputs: RunOutputs,
) -> RunOutcome {
    run_one_cached(spec, model, &PreparedCache::new(), outputs)
}

/// An `error` row: the row with its message on one line.
fn failed(mut row: RunRow, e: String) -> RunOutcome {
    row.error = e.split_whitespace().collect::<Vec<_>>().join(" ");
    RunOutcome {
        row,
        report: None,
        svg: None,
    }
}

/// [`run_one`], with the prepared model taken from (or put into) `cache`: the same row.
pub fn run_one_cached<'m>(
    spec: &RunSpec,
    model: Result<&'m GeometryChoice, &str>,
    cache: &PreparedCache<'m>,
    outputs: RunOutputs,
) -> RunOutcome {
    let row = settings_row(spec);
    let choice = match model {
        Ok(m) => m,
        Err(e) => return failed(row, e.to_string()),
    };
    let settings = match run_settings(spec, outputs.threads) {
        Ok(s) => s,
        Err(e) => return failed(row, e.to_string()),
    };
    match &choice.model {
        LoadedModel::Planar(model) => run_planar(spec, model, settings, cache, outputs, row),
        LoadedModel::Spatial(model) => {
            run_spatial(spec, model, &choice.reason, settings, cache, outputs, row)
        }
    }
}

/// A planar run (report-v1, the planar picture).
fn run_planar<'m>(
    spec: &RunSpec,
    model: &'m PlanarModel,
    settings: AnalysisSettings,
    cache: &PreparedCache<'m>,
    outputs: RunOutputs,
    mut row: RunRow,
) -> RunOutcome {
    let shared = cache.get(spec, model, &settings);
    let prepared = match shared.as_ref() {
        Ok(p) => p,
        Err(e) => return failed(row, e.clone()),
    };
    // The prepared model is borrowed by the run; only a report or a picture, which take a whole
    // analysis, copy it.
    let o = match analyze_shared(model, prepared, &settings) {
        Ok(o) => o,
        Err(e) => return failed(row, e.to_string()),
    };
    let shares: Vec<Real> = o
        .regions
        .iter()
        .map(|r| boundary_fraction(&prepared.boundary, r))
        .collect();
    record_analysis(&mut row, &o, &shares);
    if !(outputs.report || outputs.svg) {
        return RunOutcome {
            row,
            report: None,
            svg: None,
        };
    }
    let a = o.into_analysis(prepared.clone(), &settings.search.closure);
    let report = outputs
        .report
        .then(|| crate::report::to_json(&analysis_report(&a, &settings, true)));
    let svg = outputs
        .svg
        .then(|| crate::planar::render::render_svg(&crate::planar::render::analysis_picture(&a)));
    RunOutcome { row, report, svg }
}

/// A spatial run (docs/spatial.md §15: the same stages; report-v2, the four-view picture).
fn run_spatial<'m>(
    spec: &RunSpec,
    model: &'m SpatialModel,
    reason: &str,
    settings: AnalysisSettings,
    cache: &PreparedCache<'m>,
    outputs: RunOutputs,
    mut row: RunRow,
) -> RunOutcome {
    let spatial = match spatial_run_settings(spec) {
        Ok(s) => s,
        Err(e) => return failed(row, e),
    };
    let shared = cache.get_spatial(spec, model, &spatial);
    let prepared = match shared.as_ref() {
        Ok(p) => p,
        Err(e) => return failed(row, e.clone()),
    };
    let a = match analyze_spatial_prepared(prepared.clone(), &settings) {
        Ok(a) => a,
        Err(e) => return failed(row, e.to_string()),
    };
    record_analysis(&mut row, &a.outcome, &a.region_shares());
    let report = (outputs.report || outputs.svg)
        .then(|| crate::spatial::analysis_report(&a, &spatial, reason, true));
    let svg = match (&report, outputs.svg) {
        (Some(r), true) => Some(crate::spatial::render_spatial_svg(
            &crate::spatial::analysis_picture(&a.prepared, &a.outcome.search.grasp, r),
        )),
        _ => None,
    };
    let report = report
        .filter(|_| outputs.report)
        .map(|r| crate::report::to_json(&r));
    RunOutcome { row, report, svg }
}

/// The spatial preparation's settings of a run: its joint values, spacing, friction and a fixed
/// torque scale (`auto`: the model's, docs/spatial.md §2), its pyramid's edges.
fn spatial_run_settings(spec: &RunSpec) -> Result<SpatialSettings, String> {
    let mut config = Configuration::new();
    for (k, v) in &spec.joints {
        config.set(k.clone(), *v);
    }
    SpatialSettings::builder()
        .joints(config)
        .spacing(spec.spacing)
        .mu(spec.mu)
        .cone_edges(spec.cone_edges)
        .torque_scale(match spec.torque_scale {
            TorqueScale::Fixed(v) => Some(v),
            _ => None,
        })
        .build()
        .map_err(|e| e.to_string())
}

/// A row with the run's settings filled in and every outcome column empty.
fn settings_row(spec: &RunSpec) -> RunRow {
    RunRow {
        run: spec.run,
        model: spec.model.clone(),
        joints: joints_text(&spec.joints),
        mu: spec.mu,
        seed: spec.seed,
        contacts: spec.contacts.to_string(),
        rule: spec.rule.to_string(),
        min_quality_ratio: spec.min_quality_ratio,
        search: spec.search.to_string(),
        improve: spec.improve,
        objective: spec.objective.to_string(),
        covered: spec.covered.to_string(),
        min_quality: spec.min_quality,
        status: RunStatus::Error,
        q_min: None,
        iterations: None,
        quality: None,
        synthesis_ms: None,
        icr_ms: None,
        icr_points: None,
        icr_min_points: None,
        icr_min_fraction: None,
        verify_samples: None,
        verify_violations: None,
        verify_undecided: None,
        hull_fc: None,
        lp_fc: None,
        agree: None,
        error: String::new(),
    }
}

/// The analysis settings of a run (validated again by the builder, which the experiment file's
/// checks mirror).
fn run_settings(spec: &RunSpec, threads: usize) -> Result<AnalysisSettings, AnalysisError> {
    let mut config = Configuration::new();
    for (k, v) in &spec.joints {
        config.set(k.clone(), *v);
    }
    let settings = AnalysisSettings::builder()
        .configuration(config)
        .mu(spec.mu)
        .seed(spec.seed)
        .contacts(spec.contacts.clone())
        .rule(spec.rule)
        .min_quality(spec.min_quality)
        .objective(spec.effective_objective())
        .covered(spec.covered)
        .candidates(spec.effective_candidates())
        .search_method(spec.search)
        .torque_scale(spec.torque_scale)
        .max_iterations(spec.max_iterations)
        .spacing(spec.spacing)
        .finger_width(spec.finger_width)
        .verify(spec.verify)
        .threads(threads);
    match spec.min_quality {
        Some(_) => settings,
        None => settings.min_quality_ratio(spec.min_quality_ratio),
    }
    .build()
}

/// Fills the outcome columns of a row from its analysis, whose regions have the shares `shares`
/// of their bodies (arc length in the plane, area in space).
fn record_analysis(row: &mut RunRow, a: &Outcome, shares: &[Real]) {
    let ms = |d: std::time::Duration| d.as_secs_f64() * 1e3;
    row.status = if a.search.found {
        RunStatus::ForceClosure
    } else {
        RunStatus::NoForceClosure
    };
    row.iterations = Some(a.search.iterations);
    row.quality = a.search.found.then_some(a.search.hull.quality).flatten();
    // The column has always counted Algorithm 1 and the objective together.
    row.synthesis_ms = Some(ms(a.timings.synthesis + a.timings.objective));
    row.icr_ms = Some(ms(a.timings.icr));
    if a.search.found {
        row.icr_points = Some(a.regions.iter().map(|r| r.indices.len()).sum());
        row.icr_min_points = a.regions.iter().map(|r| r.indices.len()).min();
        row.icr_min_fraction = shares.iter().copied().reduce(Real::min);
    }
    row.q_min = a.min_quality;
    if let Some(v) = &a.verification {
        row.verify_samples = Some(v.samples);
        row.verify_violations = Some(v.violations);
        row.verify_undecided = Some(v.undecided);
    }
    let hull_fc = a.search.hull.verdict.is_force_closure();
    let lp_fc = a.lp.verdict.verdict.is_force_closure();
    row.hull_fc = Some(hull_fc);
    row.lp_fc = Some(lp_fc);
    row.agree = Some(hull_fc == lp_fc);
}

/// One line of the summary: the runs of one model and rule.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SummaryLine {
    /// Model.
    pub model: String,
    /// Rule.
    pub rule: String,
    /// Runs.
    pub runs: usize,
    /// Runs that found an FC grasp.
    pub fc: usize,
    /// Runs that failed with an error.
    pub errors: usize,
    /// Medians over FC runs.
    pub median_iterations: Option<Real>,
    /// Median Algorithm 1 time.
    pub median_synthesis_ms: Option<Real>,
    /// Median Algorithm 2 time.
    pub median_icr_ms: Option<Real>,
    /// Median `Q`.
    pub median_quality: Option<Real>,
    /// Median region points (all regions of a run).
    pub median_icr_points: Option<Real>,
    /// Hull–LP disagreements.
    pub disagreements: usize,
    /// Guarantee violations (sampled grasps).
    pub violations: usize,
}

/// The summary over all rows.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    /// Runs in all.
    pub runs: usize,
    /// FC runs.
    pub fc: usize,
    /// Error runs.
    pub errors: usize,
    /// Hull–LP disagreements.
    pub disagreements: usize,
    /// Guarantee violations.
    pub violations: usize,
    /// Per model and rule.
    pub lines: Vec<SummaryLine>,
}

fn median(mut v: Vec<Real>) -> Option<Real> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(Real::total_cmp);
    let n = v.len();
    Some(if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    })
}

/// The summary built row by row, so that an experiment of any size is summarized while its rows
/// are read from disk: per model and rule, counts and the few values whose medians it reports.
#[derive(Clone, Debug, Default)]
pub struct SummaryBuilder {
    groups: BTreeMap<(String, String), Group>,
    runs: usize,
    fc: usize,
    errors: usize,
    disagreements: usize,
    violations: usize,
}

/// One model and rule: counts, and per FC run the values of the medians.
#[derive(Clone, Debug, Default)]
struct Group {
    runs: usize,
    fc: usize,
    errors: usize,
    disagreements: usize,
    violations: usize,
    iterations: Vec<Real>,
    synthesis_ms: Vec<Real>,
    icr_ms: Vec<Real>,
    quality: Vec<Real>,
    icr_points: Vec<Real>,
}

impl SummaryBuilder {
    /// An empty summary.
    pub fn new() -> Self {
        SummaryBuilder::default()
    }

    /// Counts one row.
    pub fn add(&mut self, r: &RunRow) {
        let g = self
            .groups
            .entry((r.model.clone(), r.rule.clone()))
            .or_default();
        let (fc, error) = (
            r.status == RunStatus::ForceClosure,
            r.status == RunStatus::Error,
        );
        let disagrees = r.agree == Some(false);
        let violations = r.verify_violations.unwrap_or(0);
        g.runs += 1;
        g.fc += usize::from(fc);
        g.errors += usize::from(error);
        g.disagreements += usize::from(disagrees);
        g.violations += violations;
        if fc {
            let keep = |v: &mut Vec<Real>, x: Option<Real>| v.extend(x);
            keep(&mut g.iterations, r.iterations.map(|i| i as Real));
            keep(&mut g.synthesis_ms, r.synthesis_ms);
            keep(&mut g.icr_ms, r.icr_ms);
            keep(&mut g.quality, r.quality);
            keep(&mut g.icr_points, r.icr_points.map(|i| i as Real));
        }
        self.runs += 1;
        self.fc += usize::from(fc);
        self.errors += usize::from(error);
        self.disagreements += usize::from(disagrees);
        self.violations += violations;
    }

    /// The summary of the rows added.
    pub fn finish(self) -> Summary {
        let lines = self
            .groups
            .into_iter()
            .map(|((model, rule), g)| SummaryLine {
                model,
                rule,
                runs: g.runs,
                fc: g.fc,
                errors: g.errors,
                median_iterations: median(g.iterations),
                median_synthesis_ms: median(g.synthesis_ms),
                median_icr_ms: median(g.icr_ms),
                median_quality: median(g.quality),
                median_icr_points: median(g.icr_points),
                disagreements: g.disagreements,
                violations: g.violations,
            })
            .collect();
        Summary {
            runs: self.runs,
            fc: self.fc,
            errors: self.errors,
            disagreements: self.disagreements,
            violations: self.violations,
            lines,
        }
    }
}

/// Summarizes rows: runs, FC rate, medians of iterations, times, quality and region sizes per
/// model and rule, disagreements and violations ([`SummaryBuilder`] over the rows).
pub fn summarize(rows: &[RunRow]) -> Summary {
    let mut b = SummaryBuilder::new();
    for r in rows {
        b.add(r);
    }
    b.finish()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::Experiment;
    use std::path::Path;

    /// A run's row does not depend on the threads its analysis may use (timings apart): a pool
    /// gives each run one, and an 8-D model decides candidates ahead on two.
    #[test]
    fn a_run_s_row_does_not_depend_on_its_threads() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let yaml = "name: threads\nmodels:\n  - path: models/folding-ruler.urdf\n\
                    seeds: [1]\ncandidates: 80\nverify: 20\n";
        let exp = Experiment::from_yaml(yaml, Path::new("threads.yaml"), root).unwrap();
        let spec = exp.runs.first().cloned().unwrap();
        let model = load_model(&spec);
        let row = |threads| {
            let outputs = RunOutputs {
                threads,
                ..RunOutputs::default()
            };
            let mut row = run_one(&spec, model.as_ref().map_err(|e| e.as_str()), outputs).row;
            assert!(row.error.is_empty(), "{}", row.error);
            (row.synthesis_ms, row.icr_ms) = (None, None);
            row
        };
        assert_eq!(row(1), row(2));
    }
}
