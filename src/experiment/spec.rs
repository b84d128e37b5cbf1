//! The YAML experiment file and the run list it expands to.

use super::error::{yaml_error, ExperimentError};
use crate::analysis::{
    AnalysisError, AnalysisSettings, AnalysisSettingsBuilder, ContactSpec, Objective,
};
use crate::labels::SettingError;
use crate::math::Real;
use crate::planar::boundary::CoveredPoints;
use crate::planar::model::parse_angle;
use crate::planar::wrench::TorqueScale;
use crate::regions::RegionRule;
use crate::spatial::{FrictionPyramid, Geometry, DEFAULT_CONE_EDGES};
use crate::synthesis::SearchMethod;
use serde::{Deserialize, Serialize};
use serde_saphyr::Spanned;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// One value or a list of values.
#[derive(Clone, Debug, Deserialize)]
#[serde(untagged)]
enum OneOrMany<T> {
    Many(Vec<T>),
    One(T),
}

impl<T: Clone> OneOrMany<T> {
    fn into_vec(self) -> Vec<T> {
        match self {
            OneOrMany::Many(v) => v,
            OneOrMany::One(x) => vec![x],
        }
    }
}

/// A number, or a string such as `30deg` or `auto`.
#[derive(Clone, Debug, Deserialize)]
#[serde(untagged)]
enum NumOrText {
    Num(Real),
    Text(String),
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RangeSpec {
    from: NumOrText,
    to: NumOrText,
    steps: usize,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(untagged)]
enum JointValues {
    // Lists first: serde lets a struct deserialize from a sequence, so `[0, 0.5, 5]` would
    // otherwise read as a range.
    Many(Vec<NumOrText>),
    Range(RangeSpec),
    One(NumOrText),
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ModelEntry {
    path: Spanned<String>,
    #[serde(default)]
    joints: BTreeMap<String, Spanned<JointValues>>,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SeedCount {
    count: u64,
    #[serde(default)]
    start: u64,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(untagged)]
enum Seeds {
    // A list first, for the same reason as [`JointValues`].
    Many(Vec<u64>),
    Count(SeedCount),
    One(u64),
}

#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct Save {
    #[serde(default)]
    json: bool,
    #[serde(default)]
    svg: bool,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ExperimentFile {
    name: String,
    #[serde(default)]
    output: Option<String>,
    models: Spanned<Vec<ModelEntry>>,
    #[serde(default)]
    mu: Option<Spanned<OneOrMany<Real>>>,
    #[serde(default)]
    seeds: Option<Spanned<Seeds>>,
    #[serde(default)]
    contacts: Option<Spanned<OneOrMany<NumOrText>>>,
    #[serde(default)]
    rule: Option<Spanned<OneOrMany<String>>>,
    #[serde(default)]
    min_quality_ratio: Option<Spanned<OneOrMany<Real>>>,
    #[serde(default)]
    search: Option<Spanned<OneOrMany<String>>>,
    #[serde(default)]
    torque_scale: Option<Spanned<OneOrMany<NumOrText>>>,
    #[serde(default)]
    max_iterations: Option<Spanned<usize>>,
    #[serde(default)]
    spacing: Option<Spanned<Real>>,
    #[serde(default)]
    verify: usize,
    #[serde(default)]
    improve: Option<Spanned<OneOrMany<usize>>>,
    #[serde(default)]
    crosscheck: bool,
    #[serde(default)]
    save: Save,
    #[serde(default)]
    max_runs: Option<Spanned<usize>>,
    #[serde(default)]
    objective: Option<Spanned<OneOrMany<String>>>,
    #[serde(default)]
    min_quality: Option<Spanned<OneOrMany<Real>>>,
    #[serde(default)]
    candidates: Option<Spanned<usize>>,
    #[serde(default)]
    covered: Option<Spanned<String>>,
    #[serde(default)]
    finger_width: Option<Spanned<Real>>,
    #[serde(default)]
    geometry: Option<Spanned<String>>,
    #[serde(default)]
    cone_edges: Option<Spanned<usize>>,
}

/// The most runs an experiment may expand to unless its file raises the bound with `max_runs:`.
/// An expanded run list ([`Experiment`]) takes a few hundred bytes a run and even a
/// [`RunGrid`], which builds them one at a time, takes their time, so this refuses a grid written
/// by mistake (a million steps times a million seeds) before it starts.
pub const DEFAULT_MAX_RUNS: usize = 100_000;

/// One run of an experiment: a point of the cartesian product, fully resolved.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunSpec {
    /// Position in the run list (0-based); shards and resumes are keyed by it.
    pub run: usize,
    /// The model file, resolved against the experiment file's folder.
    pub model_path: PathBuf,
    /// The model as written in the experiment file.
    pub model: String,
    /// Joint values.
    pub joints: BTreeMap<String, Real>,
    /// Friction coefficient.
    pub mu: Real,
    /// Seed.
    pub seed: u64,
    /// Contact plan (`auto`, `N`, `BODY=K,...`).
    pub contacts: ContactSpec,
    /// Region rule.
    pub rule: RegionRule,
    /// `R`.
    pub min_quality_ratio: Real,
    /// Grasp search.
    pub search: SearchMethod,
    /// Torque scale.
    pub torque_scale: TorqueScale,
    /// Iteration bound.
    pub max_iterations: usize,
    /// Boundary spacing, if set.
    pub spacing: Option<Real>,
    /// Grasps sampled from the regions (0: off).
    pub verify: usize,
    /// Tries of the quality improvement before Algorithm 2 (0: off).
    #[serde(default)]
    pub improve: usize,
    /// What the grasp is chosen for. Left out of the fingerprint when `first`, so experiments
    /// written before the key existed keep theirs.
    #[serde(default = "first", skip_serializing_if = "is_first")]
    pub objective: Objective,
    /// An absolute quality floor, instead of `min_quality_ratio`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min_quality: Option<Real>,
    /// Candidate grasps the objective evaluates (`None`: its default).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub candidates: Option<usize>,
    /// Covered boundary points (`covered: exclude|allow`). Left out of the fingerprint when
    /// `exclude`, the default.
    #[serde(default, skip_serializing_if = "is_exclude")]
    pub covered: CoveredPoints,
    /// The finger width (`finger_width: W`; `None`: the model's default). Left out of the
    /// fingerprint when not set.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub finger_width: Option<Real>,
    /// The geometry the model is analysed in (`geometry: auto|planar|spatial`; docs/spatial.md
    /// §1): `auto` keeps every model the planar loader takes planar. Left out of the fingerprint
    /// when `auto`, the default.
    #[serde(default, skip_serializing_if = "is_auto")]
    pub geometry: Geometry,
    /// Spatial runs: the edges of the pyramid inscribed in each friction cone (`cone_edges: M`,
    /// at least 3; `analyze --cone-edges`); planar runs have no pyramid. Left out of the
    /// fingerprint at the default, [`DEFAULT_CONE_EDGES`].
    #[serde(
        default = "default_cone_edges",
        skip_serializing_if = "is_default_cone_edges"
    )]
    pub cone_edges: usize,
}

impl RunSpec {
    /// The objective the run uses: with `improve > 0`, the hill climb on `Q` whatever
    /// `objective` says (`improve: N` is `objective: quality` with `candidates: N`).
    pub fn effective_objective(&self) -> Objective {
        match self.improve {
            0 => self.objective,
            _ => Objective::Quality,
        }
    }

    /// The candidate count the run uses: `improve` when it is set, else `candidates`.
    pub fn effective_candidates(&self) -> Option<usize> {
        match self.improve {
            0 => self.candidates,
            n => Some(n),
        }
    }
}

fn default_cone_edges() -> usize {
    DEFAULT_CONE_EDGES
}

fn is_default_cone_edges(m: &usize) -> bool {
    *m == DEFAULT_CONE_EDGES
}

fn is_auto(g: &Geometry) -> bool {
    *g == Geometry::Auto
}

fn is_exclude(c: &CoveredPoints) -> bool {
    *c == CoveredPoints::Exclude
}

fn first() -> Objective {
    Objective::First
}

fn is_first(o: &Objective) -> bool {
    *o == Objective::First
}

/// A parsed experiment: its name, output folder, per-run outputs and run list.
#[derive(Clone, Debug)]
pub struct Experiment {
    /// The experiment's name.
    pub name: String,
    /// The output folder (resolved against the experiment file's folder), if the file names one.
    pub output: Option<PathBuf>,
    /// Whether the final grasps are also decided by LP and compared (always computed; this asks for
    /// the comparison to count in the summary).
    pub crosscheck: bool,
    /// Write each run's JSON report.
    pub save_json: bool,
    /// Write each run's SVG picture.
    pub save_svg: bool,
    /// The runs, in order.
    pub runs: Vec<RunSpec>,
}

struct Ctx<'a> {
    file: &'a Path,
}

impl Ctx<'_> {
    fn err<T>(
        &self,
        at: &serde_saphyr::Location,
        reason: impl Into<String>,
    ) -> Result<T, ExperimentError> {
        Err(ExperimentError::Value {
            file: self.file.to_path_buf(),
            line: at.line(),
            column: at.column(),
            reason: reason.into(),
        })
    }
    fn nonempty<T>(
        &self,
        v: Vec<T>,
        what: &str,
        at: &serde_saphyr::Location,
    ) -> Result<Vec<T>, ExperimentError> {
        if v.is_empty() {
            self.err(
                at,
                format!("'{what}' is an empty list: the grid would have no runs"),
            )
        } else {
            Ok(v)
        }
    }
}

impl Ctx<'_> {
    /// Refuses, before anything is expanded, an experiment whose grid has more runs than its
    /// bound: the product of every list's length, with joint ranges and seed counts taken from
    /// their `steps` and `count` without building them.
    fn check_run_count(&self, f: &ExperimentFile) -> Result<(), ExperimentError> {
        fn len<T>(s: &Option<Spanned<OneOrMany<T>>>) -> u128 {
            s.as_ref().map_or(1, |sp| match &sp.value {
                OneOrMany::Many(v) => v.len() as u128,
                OneOrMany::One(_) => 1,
            })
        }
        let seeds: u128 = f.seeds.as_ref().map_or(1, |sp| match &sp.value {
            Seeds::Count(c) => u128::from(c.count),
            Seeds::Many(v) => v.len() as u128,
            Seeds::One(_) => 1,
        });
        let per_model = [
            len(&f.mu),
            len(&f.contacts),
            len(&f.rule),
            len(&f.min_quality_ratio),
            len(&f.search),
            len(&f.torque_scale),
            len(&f.improve),
            len(&f.objective),
            len(&f.min_quality),
            seeds,
        ]
        .iter()
        .fold(1u128, |a, &b| a.saturating_mul(b));
        let total = f.models.value.iter().fold(0u128, |sum, entry| {
            let grid = entry.joints.values().fold(1u128, |a, v| {
                a.saturating_mul(match &v.value {
                    JointValues::Range(r) => r.steps as u128,
                    JointValues::Many(v) => v.len() as u128,
                    JointValues::One(_) => 1,
                })
            });
            sum.saturating_add(grid.saturating_mul(per_model))
        });
        let (limit, at) = match &f.max_runs {
            Some(sp) if sp.value == 0 => {
                return self.err(&sp.referenced, "max_runs must be at least 1")
            }
            Some(sp) => (sp.value, &sp.referenced),
            None => (DEFAULT_MAX_RUNS, &f.models.referenced),
        };
        if total > limit as u128 {
            return self.err(
                at,
                format!(
                    "the experiment expands to {total} runs, over the limit of {limit}; \
                     shrink the grid, split it, or raise the limit with max_runs:"
                ),
            );
        }
        Ok(())
    }
}

/// The swept settings, each a validated list; every combination is one run.
#[derive(Clone, Debug)]
struct Axes {
    mus: Vec<Real>,
    contacts: Vec<ContactSpec>,
    rules: Vec<RegionRule>,
    ratios: Vec<Real>,
    searches: Vec<SearchMethod>,
    scales: Vec<TorqueScale>,
    improves: Vec<usize>,
    objectives: Vec<Objective>,
    /// `None`: the ratio floor; `Some(q)`: an absolute floor.
    floors: Vec<Option<Real>>,
    seeds: Vec<u64>,
}

/// The settings every run shares.
#[derive(Clone, Debug)]
struct FixedSettings {
    max_iterations: usize,
    spacing: Option<Real>,
    verify: usize,
    candidates: Option<usize>,
    covered: CoveredPoints,
    finger_width: Option<Real>,
    geometry: Geometry,
    cone_edges: usize,
}

impl Axes {
    /// The axes' lengths after the joint grid, in run order (the last varying fastest).
    fn lens(&self) -> [usize; 10] {
        [
            self.mus.len(),
            self.contacts.len(),
            self.rules.len(),
            self.ratios.len(),
            self.searches.len(),
            self.scales.len(),
            self.improves.len(),
            self.objectives.len(),
            self.floors.len(),
            self.seeds.len(),
        ]
    }

    /// Runs per joint setting: every combination of the axes.
    fn per_joint_setting(&self) -> usize {
        self.lens().iter().product()
    }

    /// The `flat`-th run of one model: every joint setting × every combination of the axes, in
    /// the order joints, mu, contacts, rule, ratio, search, torque scale, improve, objective,
    /// floor, seed (the last varying fastest), which is the run order shards and resumes rely on.
    fn run(&self, m: &ModelRuns, fixed: &FixedSettings, flat: usize) -> RunSpec {
        // Mixed-radix digits of `flat`, the last axis fastest; what is left is the joint setting.
        let mut digit = [0usize; 10];
        let mut rest = flat;
        for (d, len) in digit.iter_mut().zip(self.lens()).rev() {
            *d = rest % len;
            rest /= len;
        }
        RunSpec {
            run: m.first + flat,
            model_path: m.path.clone(),
            model: m.model.clone(),
            joints: m.grid[rest].clone(),
            mu: self.mus[digit[0]],
            contacts: self.contacts[digit[1]].clone(),
            rule: self.rules[digit[2]],
            min_quality_ratio: self.ratios[digit[3]],
            search: self.searches[digit[4]],
            torque_scale: self.scales[digit[5]],
            improve: self.improves[digit[6]],
            objective: self.objectives[digit[7]],
            min_quality: self.floors[digit[8]],
            seed: self.seeds[digit[9]],
            candidates: fixed.candidates,
            covered: fixed.covered,
            finger_width: fixed.finger_width,
            geometry: fixed.geometry,
            cone_edges: fixed.cone_edges,
            max_iterations: fixed.max_iterations,
            spacing: fixed.spacing,
            verify: fixed.verify,
        }
    }
}

/// The runs of one model entry: a contiguous slice of the run list.
#[derive(Clone, Debug)]
struct ModelRuns {
    /// The model as written in the experiment file.
    model: String,
    /// The model file, resolved.
    path: PathBuf,
    /// Its joint settings.
    grid: Vec<BTreeMap<String, Real>>,
    /// The index of its first run.
    first: usize,
    /// How many runs it has.
    len: usize,
}

/// The run list of an experiment without the runs themselves: the grid they are the points of,
/// each run built when asked for by its index. A grid of any size takes the memory of its axes,
/// not of its runs; [`Experiment`] holds the same runs built.
#[derive(Clone, Debug)]
pub struct RunGrid {
    axes: Axes,
    fixed: FixedSettings,
    models: Vec<ModelRuns>,
    len: usize,
}

impl RunGrid {
    /// How many runs the experiment has.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether it has none (never, for a grid an experiment file expanded to).
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The run of index `run` (its [`RunSpec::run`]), or `None` past the end.
    pub fn get(&self, run: usize) -> Option<RunSpec> {
        // Model entries are few: a scan finds the one holding the run.
        let m = self
            .models
            .iter()
            .find(|m| (m.first..m.first + m.len).contains(&run))?;
        Some(self.axes.run(m, &self.fixed, run - m.first))
    }

    /// The runs in order, each built as it is reached.
    pub fn iter(&self) -> impl Iterator<Item = RunSpec> + '_ {
        self.models
            .iter()
            .flat_map(move |m| (0..m.len).map(move |flat| self.axes.run(m, &self.fixed, flat)))
    }

    /// Each model entry's file and the indices of its runs, in run order (a file named twice is
    /// listed twice).
    pub fn model_files(&self) -> impl Iterator<Item = (&Path, std::ops::Range<usize>)> + '_ {
        self.models
            .iter()
            .map(|m| (m.path.as_path(), m.first..m.first + m.len))
    }
}

impl Ctx<'_> {
    /// Each of `values` checked by the analysis settings' own validation (`set` applies one to
    /// the default settings), its refusal located at `at` and worded with the file's key.
    fn checked<T: Clone>(
        &self,
        values: Vec<T>,
        at: &serde_saphyr::Location,
        key: &str,
        set: impl Fn(AnalysisSettingsBuilder, T) -> AnalysisSettingsBuilder,
    ) -> Result<Vec<T>, ExperimentError> {
        for v in &values {
            match set(AnalysisSettings::builder(), v.clone()).build() {
                Ok(_) => {}
                Err(AnalysisError::Setting(SettingError { value, reason, .. })) => {
                    return self.err(at, format!("{key} {value} {reason}"))
                }
                Err(e) => return self.err(at, format!("{key}: {e}")),
            }
        }
        Ok(values)
    }

    /// A value or a list, or `default` when the key is absent; an empty list is an error.
    fn list<T: Clone>(
        &self,
        s: &Option<Spanned<OneOrMany<T>>>,
        default: T,
        what: &str,
    ) -> Result<Vec<T>, ExperimentError> {
        match s {
            None => Ok(vec![default]),
            Some(sp) => self.nonempty(sp.value.clone().into_vec(), what, &sp.referenced),
        }
    }

    fn mus(&self, s: &Option<Spanned<OneOrMany<Real>>>) -> Result<Vec<Real>, ExperimentError> {
        match s {
            None => Ok(vec![AnalysisSettings::default().mu()]),
            Some(sp) => {
                let mus = self.list(s, 0.0, "mu")?;
                self.checked(mus, &sp.referenced, "mu", |b, m| b.mu(m))
            }
        }
    }

    fn ratios(&self, s: &Option<Spanned<OneOrMany<Real>>>) -> Result<Vec<Real>, ExperimentError> {
        match s {
            None => Ok(vec![AnalysisSettings::default()
                .min_quality_ratio()
                .expect("the default floor is a ratio")]),
            Some(sp) => {
                let ratios = self.list(s, 0.0, "min_quality_ratio")?;
                self.checked(ratios, &sp.referenced, "min_quality_ratio", |b, r| {
                    b.min_quality_ratio(r)
                })
            }
        }
    }

    fn seeds(&self, s: &Option<Spanned<Seeds>>) -> Result<Vec<u64>, ExperimentError> {
        let Some(sp) = s else {
            return Ok(vec![AnalysisSettings::default().search().seed]);
        };
        match &sp.value {
            Seeds::Count(c) if c.count == 0 => {
                self.err(&sp.referenced, "seeds: count must be at least 1")
            }
            Seeds::Count(c) => match c.start.checked_add(c.count) {
                Some(end) => Ok((c.start..end).collect()),
                None => self.err(&sp.referenced, "seeds: start + count overflows"),
            },
            Seeds::Many(v) => self.nonempty(v.clone(), "seeds", &sp.referenced),
            Seeds::One(seed) => Ok(vec![*seed]),
        }
    }

    /// A key whose values are the labels of a setting enum (`rule`, `search`).
    fn labels<T>(
        &self,
        s: &Option<Spanned<OneOrMany<String>>>,
        default: T,
    ) -> Result<Vec<T>, ExperimentError>
    where
        T: std::str::FromStr<Err = crate::LabelError>,
    {
        let Some(sp) = s else {
            return Ok(vec![default]);
        };
        let words = self.nonempty(sp.value.clone().into_vec(), "list", &sp.referenced)?;
        words
            .iter()
            .map(|w| {
                w.parse()
                    .or_else(|e: crate::LabelError| self.err(&sp.referenced, e.to_string()))
            })
            .collect()
    }

    fn contacts(
        &self,
        s: &Option<Spanned<OneOrMany<NumOrText>>>,
    ) -> Result<Vec<ContactSpec>, ExperimentError> {
        let Some(sp) = s else {
            return Ok(vec![AnalysisSettings::default().contacts]);
        };
        let values = self.nonempty(sp.value.clone().into_vec(), "contacts", &sp.referenced)?;
        values
            .iter()
            .map(|v| {
                let text = match v {
                    NumOrText::Num(x) => x.to_string(),
                    NumOrText::Text(t) => t.clone(),
                };
                ContactSpec::parse(&text)
                    .or_else(|e| self.err(&sp.referenced, format!("contacts: {e}")))
            })
            .collect()
    }

    fn torque_scales(
        &self,
        s: &Option<Spanned<OneOrMany<NumOrText>>>,
    ) -> Result<Vec<TorqueScale>, ExperimentError> {
        let Some(sp) = s else {
            return Ok(vec![AnalysisSettings::default().torque_scale]);
        };
        let values = self.nonempty(sp.value.clone().into_vec(), "torque_scale", &sp.referenced)?;
        values
            .iter()
            .map(|v| {
                let scale = match v {
                    NumOrText::Num(x) => TorqueScale::Fixed(*x),
                    NumOrText::Text(t) => t.parse().or_else(|_| {
                        self.err(
                            &sp.referenced,
                            format!("torque_scale '{t}': expected auto or a positive number"),
                        )
                    })?,
                };
                self.checked(vec![scale], &sp.referenced, "torque_scale", |b, t| {
                    b.torque_scale(t)
                })
                .map(|_| scale)
            })
            .collect()
    }

    /// Absolute floors (`min_quality:`), which exclude `min_quality_ratio:`; `[None]` without.
    fn floors(
        &self,
        s: &Option<Spanned<OneOrMany<Real>>>,
        ratio: &Option<Spanned<OneOrMany<Real>>>,
    ) -> Result<Vec<Option<Real>>, ExperimentError> {
        let Some(sp) = s else {
            return Ok(vec![None]);
        };
        if ratio.is_some() {
            return self.err(
                &sp.referenced,
                "min_quality and min_quality_ratio exclude each other: give one floor",
            );
        }
        let floors = self.nonempty(sp.value.clone().into_vec(), "min_quality", &sp.referenced)?;
        let floors = floors.into_iter().map(Some).collect();
        self.checked(floors, &sp.referenced, "min_quality", |b, q| {
            b.min_quality(q)
        })
    }

    fn candidates(&self, s: &Option<Spanned<usize>>) -> Result<Option<usize>, ExperimentError> {
        match s {
            Some(sp) => self
                .checked(
                    vec![Some(sp.value)],
                    &sp.referenced,
                    "candidates",
                    |b, n| b.candidates(n),
                )
                .map(|_| Some(sp.value)),
            None => Ok(None),
        }
    }

    fn max_iterations(&self, s: &Option<Spanned<usize>>) -> Result<usize, ExperimentError> {
        match s {
            None => Ok(AnalysisSettings::default().search().max_iterations),
            Some(sp) => self
                .checked(vec![sp.value], &sp.referenced, "max_iterations", |b, n| {
                    b.max_iterations(n)
                })
                .map(|_| sp.value),
        }
    }

    fn spacing(&self, s: &Option<Spanned<Real>>) -> Result<Option<Real>, ExperimentError> {
        match s {
            None => Ok(None),
            Some(sp) => self
                .checked(vec![Some(sp.value)], &sp.referenced, "spacing", |b, v| {
                    b.spacing(v)
                })
                .map(|_| Some(sp.value)),
        }
    }

    fn finger_width(&self, s: &Option<Spanned<Real>>) -> Result<Option<Real>, ExperimentError> {
        match s {
            None => Ok(None),
            Some(sp) => self
                .checked(
                    vec![Some(sp.value)],
                    &sp.referenced,
                    "finger_width",
                    |b, v| b.finger_width(v),
                )
                .map(|_| Some(sp.value)),
        }
    }

    /// `cone_edges: M`, refused below 3 with the pyramid's own reason.
    fn cone_edges(&self, s: &Option<Spanned<usize>>) -> Result<usize, ExperimentError> {
        match s {
            None => Ok(DEFAULT_CONE_EDGES),
            Some(sp) => FrictionPyramid::new(0.0, sp.value)
                .map(|_| sp.value)
                .or_else(|e| self.err(&sp.referenced, e.to_string())),
        }
    }

    fn model_path(&self, entry: &ModelEntry, base: &Path) -> Result<PathBuf, ExperimentError> {
        let model_path = base.join(&entry.path.value);
        if model_path.is_file() {
            return Ok(model_path);
        }
        self.err(
            &entry.path.referenced,
            format!(
                "model '{}' not found (looked for {})",
                entry.path.value,
                model_path.display()
            ),
        )
    }

    /// One joint's values: a range `{from, to, steps}`, a list, or one value.
    fn joint_values(
        &self,
        name: &str,
        values: &Spanned<JointValues>,
    ) -> Result<Vec<Real>, ExperimentError> {
        let at = &values.referenced;
        let one = |x: &NumOrText| {
            angle(x).map_or_else(
                || self.err(at, format!("joint '{name}': {x:?} is not an angle")),
                Ok,
            )
        };
        match &values.value {
            JointValues::Range(r) => {
                let (Some(a), Some(b)) = (angle(&r.from), angle(&r.to)) else {
                    return self.err(
                        at,
                        format!("joint '{name}': from/to must be angles (radians or 'deg')"),
                    );
                };
                match r.steps {
                    0 => self.err(at, format!("joint '{name}': steps must be at least 1")),
                    1 => Ok(vec![a]),
                    n => Ok((0..n)
                        .map(|k| a + (b - a) * k as Real / (n - 1) as Real)
                        .collect()),
                }
            }
            JointValues::Many(v) => self
                .nonempty(v.clone(), &format!("joints.{name}"), at)?
                .iter()
                .map(one)
                .collect(),
            JointValues::One(x) => Ok(vec![one(x)?]),
        }
    }

    /// The joint grid of a model entry: every combination of the listed values, in joint-name
    /// order.
    fn joint_grid(
        &self,
        entry: &ModelEntry,
    ) -> Result<Vec<BTreeMap<String, Real>>, ExperimentError> {
        let mut grid: Vec<BTreeMap<String, Real>> = vec![BTreeMap::new()];
        for (name, values) in &entry.joints {
            let list = self.joint_values(name, values)?;
            grid = grid
                .into_iter()
                .flat_map(|g| {
                    list.iter().map(move |&v| {
                        let mut g = g.clone();
                        g.insert(name.clone(), v);
                        g
                    })
                })
                .collect();
        }
        Ok(grid)
    }
}

fn angle(v: &NumOrText) -> Option<Real> {
    match v {
        NumOrText::Num(x) => x.is_finite().then_some(*x),
        NumOrText::Text(t) => parse_angle(t),
    }
}

impl Experiment {
    /// Reads and expands an experiment file.
    pub fn load(path: &Path) -> Result<Experiment, ExperimentError> {
        ExperimentPlan::load(path).map(ExperimentPlan::expand)
    }

    /// Parses experiment YAML; `file` names it in messages and `base` anchors relative paths.
    /// Every value is validated here, once: a run list holds only settings that parse.
    pub fn from_yaml(text: &str, file: &Path, base: &Path) -> Result<Experiment, ExperimentError> {
        ExperimentPlan::from_yaml(text, file, base).map(ExperimentPlan::expand)
    }

    /// A fingerprint of the run list (FNV-1a over its JSON, excluding folders): shards and resumed
    /// runs must come from the same experiment.
    pub fn fingerprint(&self) -> String {
        fingerprint(&self.name, self.runs.iter().cloned())
    }
}

/// A parsed experiment whose runs are not built: [`Experiment`] with a [`RunGrid`] for its run
/// list, for running experiments of any size in the memory of one run at a time.
#[derive(Clone, Debug)]
pub struct ExperimentPlan {
    /// The experiment's name.
    pub name: String,
    /// The output folder (resolved against the experiment file's folder), if the file names one.
    pub output: Option<PathBuf>,
    /// Whether the final grasps' hull–LP comparison counts in the summary.
    pub crosscheck: bool,
    /// Write each run's JSON report.
    pub save_json: bool,
    /// Write each run's SVG picture.
    pub save_svg: bool,
    /// The runs, in order, built on demand.
    pub runs: RunGrid,
}

impl ExperimentPlan {
    /// Reads an experiment file, validated as [`Experiment::load`] does.
    pub fn load(path: &Path) -> Result<ExperimentPlan, ExperimentError> {
        let text = std::fs::read_to_string(path).map_err(|e| ExperimentError::Read {
            file: path.to_path_buf(),
            reason: e.to_string(),
        })?;
        let base = path.parent().unwrap_or(Path::new("."));
        ExperimentPlan::from_yaml(&text, path, base)
    }

    /// Parses experiment YAML as [`Experiment::from_yaml`] does, without building the runs.
    pub fn from_yaml(
        text: &str,
        file: &Path,
        base: &Path,
    ) -> Result<ExperimentPlan, ExperimentError> {
        let f: ExperimentFile =
            serde_saphyr::from_str(text).map_err(|e| yaml_error(text, file, &e))?;
        let cx = Ctx { file };
        cx.check_run_count(&f)?;
        let defaults = AnalysisSettings::default();
        let axes = Axes {
            mus: cx.mus(&f.mu)?,
            contacts: cx.contacts(&f.contacts)?,
            rules: cx.labels(&f.rule, defaults.rule())?,
            ratios: cx.ratios(&f.min_quality_ratio)?,
            searches: cx.labels(&f.search, defaults.search().method)?,
            scales: cx.torque_scales(&f.torque_scale)?,
            improves: cx.list(&f.improve, 0, "improve")?,
            objectives: cx.labels(&f.objective, defaults.objective())?,
            floors: cx.floors(&f.min_quality, &f.min_quality_ratio)?,
            seeds: cx.seeds(&f.seeds)?,
        };
        let fixed = FixedSettings {
            max_iterations: cx.max_iterations(&f.max_iterations)?,
            spacing: cx.spacing(&f.spacing)?,
            finger_width: cx.finger_width(&f.finger_width)?,
            cone_edges: cx.cone_edges(&f.cone_edges)?,
            verify: f.verify,
            candidates: cx.candidates(&f.candidates)?,
            covered: match &f.covered {
                None => defaults.covered(),
                Some(sp) => sp
                    .value
                    .parse()
                    .or_else(|e: crate::LabelError| cx.err(&sp.referenced, e.to_string()))?,
            },
            geometry: match &f.geometry {
                None => Geometry::Auto,
                Some(sp) => sp
                    .value
                    .parse()
                    .or_else(|e: crate::LabelError| cx.err(&sp.referenced, e.to_string()))?,
            },
        };
        let entries = cx.nonempty(f.models.value.clone(), "models", &f.models.referenced)?;
        let mut models = Vec::with_capacity(entries.len());
        let mut len = 0;
        for entry in &entries {
            let path = cx.model_path(entry, base)?;
            let grid = cx.joint_grid(entry)?;
            // The run count was checked against the limit above, so this does not overflow.
            let runs = grid.len() * axes.per_joint_setting();
            models.push(ModelRuns {
                model: entry.path.value.clone(),
                path,
                grid,
                first: len,
                len: runs,
            });
            len += runs;
        }
        Ok(ExperimentPlan {
            name: f.name,
            output: f.output.map(|o| base.join(o)),
            crosscheck: f.crosscheck,
            save_json: f.save.json,
            save_svg: f.save.svg,
            runs: RunGrid {
                axes,
                fixed,
                models,
                len,
            },
        })
    }

    /// The experiment's fingerprint, the same as [`Experiment::fingerprint`] of its expansion.
    pub fn fingerprint(&self) -> String {
        fingerprint(&self.name, self.runs.iter())
    }

    /// The experiment with its runs built.
    pub fn expand(self) -> Experiment {
        Experiment {
            runs: self.runs.iter().collect(),
            name: self.name,
            output: self.output,
            crosscheck: self.crosscheck,
            save_json: self.save_json,
            save_svg: self.save_svg,
        }
    }
}

/// FNV-1a over the name and the runs' JSON, each without its model's folder (the folder the
/// experiment was run from is not part of its identity).
fn fingerprint(name: &str, runs: impl Iterator<Item = RunSpec>) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut feed = |bytes: &[u8]| {
        for b in bytes {
            h ^= u64::from(*b);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
    };
    feed(name.as_bytes());
    for mut r in runs {
        r.model_path = PathBuf::new();
        feed(
            serde_json::to_string(&r)
                .expect("run specs serialize")
                .as_bytes(),
        );
    }
    format!("{h:016x}")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two models, a joint range, swept settings and listed seeds: every axis of the grid.
    const GRID: &str = "name: grid
models:
  - path: scissors.urdf
    joints:
      pivot: {from: -0.3, to: 0.5, steps: 3}
  - path: stapler.urdf
mu: [0.3, 0.5]
seeds: [4, 9, 2]
rule: [primitive, paper]
min_quality_ratio: [1.0, 0.5]
";

    fn models() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("models")
    }

    #[test]
    fn the_grid_builds_the_runs_the_expansion_holds() {
        let (file, base) = (Path::new("grid.yaml"), models());
        let plan = ExperimentPlan::from_yaml(GRID, file, &base).unwrap();
        let exp = Experiment::from_yaml(GRID, file, &base).unwrap();
        assert_eq!(plan.runs.len(), (3 + 1) * 2 * 3 * 2 * 2);
        assert_eq!(plan.runs.len(), exp.runs.len());
        let built: Vec<RunSpec> = (0..plan.runs.len())
            .map(|k| plan.runs.get(k).unwrap())
            .collect();
        assert_eq!(built, exp.runs);
        assert_eq!(plan.runs.iter().collect::<Vec<_>>(), exp.runs);
        assert!(plan.runs.get(plan.runs.len()).is_none());
        assert_eq!(plan.fingerprint(), exp.fingerprint());
        let files: Vec<(&Path, std::ops::Range<usize>)> = plan.runs.model_files().collect();
        assert_eq!(files.len(), 2);
        assert_eq!(files[0].1, 0..72);
        assert_eq!(files[1].1, 72..96);
        assert!(exp.runs[..72]
            .iter()
            .all(|r| r.model_path == files[0].0 && r.model == "scissors.urdf"));
        assert_eq!(plan.clone().expand().runs, exp.runs);
    }

    /// `cone_edges: M` reaches every run, keeps the fingerprint of files without it at the
    /// default, and is refused below 3 at its line.
    #[test]
    fn cone_edges_reach_every_run_and_are_checked() {
        let (file, base) = (Path::new("grid.yaml"), models());
        let at = |extra: &str| Experiment::from_yaml(&format!("{GRID}{extra}"), file, &base);
        let plain = at("").unwrap();
        assert!(plain
            .runs
            .iter()
            .all(|r| r.cone_edges == DEFAULT_CONE_EDGES));
        assert_eq!(
            at("cone_edges: 8\n").unwrap().fingerprint(),
            plain.fingerprint()
        );
        let fine = at("cone_edges: 12\n").unwrap();
        assert!(fine.runs.iter().all(|r| r.cone_edges == 12));
        assert_ne!(fine.fingerprint(), plain.fingerprint());
        let e = at("cone_edges: 2\n").unwrap_err().to_string();
        assert!(e.contains("grid.yaml:11"), "{e}");
        assert!(e.contains("2 is below 3"), "{e}");
    }
}
