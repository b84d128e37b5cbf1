//! The YAML experiment file and the run list it expands to.

use crate::math::Real;
use crate::model::parse_angle;
use serde::{Deserialize, Serialize};
use serde_saphyr::Spanned;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Why an experiment file was refused; every message names the file, and line and column where
/// the value sits.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ExperimentError {
    /// The file could not be read.
    #[error("{file}: cannot read: {reason}")]
    Read {
        /// The file.
        file: PathBuf,
        /// What the operating system said.
        reason: String,
    },
    /// Syntax, unknown keys, wrong types, or a value that parses but cannot be used.
    #[error("{file}:{line}:{column}: {reason}")]
    Value {
        /// The file.
        file: PathBuf,
        /// 1-based line.
        line: u64,
        /// 1-based column.
        column: u64,
        /// What is wrong.
        reason: String,
    },
}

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
}

/// The most runs an experiment may expand to unless its file raises the bound with `max_runs:`.
/// Each run is a few hundred bytes before it runs, so this refuses a grid written by mistake
/// (a million steps times a million seeds) before it takes the machine's memory.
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
    /// Contact plan text (`auto`, `N`, `BODY=K,...`).
    pub contacts: String,
    /// `primitive` or `paper`.
    pub rule: String,
    /// `R`.
    pub min_quality_ratio: Real,
    /// `paper` or `random`.
    pub search: String,
    /// `auto` or a number.
    pub torque_scale: String,
    /// Iteration bound.
    pub max_iterations: usize,
    /// Boundary spacing, if set.
    pub spacing: Option<Real>,
    /// Grasps sampled from the regions (0: off).
    pub verify: usize,
    /// Tries of the quality improvement before Algorithm 2 (0: off).
    #[serde(default)]
    pub improve: usize,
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

fn angle(v: &NumOrText) -> Option<Real> {
    match v {
        NumOrText::Num(x) => x.is_finite().then_some(*x),
        NumOrText::Text(t) => parse_angle(t),
    }
}

impl Experiment {
    /// Reads and expands an experiment file.
    pub fn load(path: &Path) -> Result<Experiment, ExperimentError> {
        let text = std::fs::read_to_string(path).map_err(|e| ExperimentError::Read {
            file: path.to_path_buf(),
            reason: e.to_string(),
        })?;
        let base = path.parent().unwrap_or(Path::new("."));
        Experiment::from_yaml(&text, path, base)
    }

    /// Parses experiment YAML; `file` names it in messages and `base` anchors relative paths.
    pub fn from_yaml(text: &str, file: &Path, base: &Path) -> Result<Experiment, ExperimentError> {
        let f: ExperimentFile = serde_saphyr::from_str(text)
            .map_err(|e| super::yaml_error::yaml_error(text, file, &e))?;
        let cx = Ctx { file };
        cx.check_run_count(&f)?;
        let top = |s: &Option<Spanned<OneOrMany<Real>>>,
                   default: Real,
                   what: &str|
         -> Result<Vec<Real>, ExperimentError> {
            match s {
                None => Ok(vec![default]),
                Some(sp) => cx.nonempty(sp.value.clone().into_vec(), what, &sp.referenced),
            }
        };
        let mus = top(&f.mu, 0.5, "mu")?;
        if let Some(sp) = &f.mu {
            if let Some(m) = mus.iter().find(|m| !(m.is_finite() && **m >= 0.0)) {
                return cx.err(&sp.referenced, format!("mu {m} must be finite and >= 0"));
            }
        }
        let ratios = top(&f.min_quality_ratio, 1.0, "min_quality_ratio")?;
        if let Some(sp) = &f.min_quality_ratio {
            if let Some(r) = ratios.iter().find(|r| !(**r > 0.0 && **r <= 1.0)) {
                return cx.err(
                    &sp.referenced,
                    format!("min_quality_ratio {r} must lie in (0, 1]"),
                );
            }
        }
        let seeds: Vec<u64> = match &f.seeds {
            None => vec![1],
            Some(sp) => match &sp.value {
                Seeds::Count(c) if c.count == 0 => {
                    return cx.err(&sp.referenced, "seeds: count must be at least 1")
                }
                Seeds::Count(c) => match c.start.checked_add(c.count) {
                    Some(end) => (c.start..end).collect(),
                    None => return cx.err(&sp.referenced, "seeds: start + count overflows"),
                },
                Seeds::Many(v) => cx.nonempty(v.clone(), "seeds", &sp.referenced)?,
                Seeds::One(s) => vec![*s],
            },
        };
        let words = |s: &Option<Spanned<OneOrMany<String>>>,
                     default: &str,
                     allowed: &[&str],
                     what: &str|
         -> Result<Vec<String>, ExperimentError> {
            match s {
                None => Ok(vec![default.to_string()]),
                Some(sp) => {
                    let v = cx.nonempty(sp.value.clone().into_vec(), what, &sp.referenced)?;
                    for w in &v {
                        if !allowed.contains(&w.as_str()) {
                            return cx.err(
                                &sp.referenced,
                                format!("{what} '{w}': expected one of {}", allowed.join(", ")),
                            );
                        }
                    }
                    Ok(v)
                }
            }
        };
        let rules = words(&f.rule, "primitive", &["primitive", "paper"], "rule")?;
        let searches = words(&f.search, "paper", &["paper", "random"], "search")?;
        let texts = |s: &Option<Spanned<OneOrMany<NumOrText>>>,
                     default: &str,
                     what: &str|
         -> Result<Vec<String>, ExperimentError> {
            match s {
                None => Ok(vec![default.to_string()]),
                Some(sp) => Ok(cx
                    .nonempty(sp.value.clone().into_vec(), what, &sp.referenced)?
                    .into_iter()
                    .map(|v| match v {
                        NumOrText::Num(x) => x.to_string(),
                        NumOrText::Text(t) => t,
                    })
                    .collect()),
            }
        };
        let contacts = texts(&f.contacts, "auto", "contacts")?;
        let scales = texts(&f.torque_scale, "auto", "torque_scale")?;
        if let Some(sp) = &f.torque_scale {
            let ok = |s: &String| {
                s == "auto" || s.parse::<Real>().is_ok_and(|v| v.is_finite() && v > 0.0)
            };
            if let Some(s) = scales.iter().find(|s| !ok(s)) {
                return cx.err(
                    &sp.referenced,
                    format!("torque_scale '{s}': expected auto or a positive number"),
                );
            }
        }
        let max_iterations = match &f.max_iterations {
            None => 20_000,
            Some(sp) if sp.value == 0 => {
                return cx.err(&sp.referenced, "max_iterations must be at least 1")
            }
            Some(sp) => sp.value,
        };
        let spacing = match &f.spacing {
            None => None,
            Some(sp) if !(sp.value.is_finite() && sp.value > 0.0) => {
                return cx.err(
                    &sp.referenced,
                    format!("spacing {} must be positive and finite", sp.value),
                )
            }
            Some(sp) => Some(sp.value),
        };
        let improves: Vec<usize> = match &f.improve {
            None => vec![0],
            Some(sp) => cx.nonempty(sp.value.clone().into_vec(), "improve", &sp.referenced)?,
        };
        let models = cx.nonempty(f.models.value.clone(), "models", &f.models.referenced)?;
        let mut runs = Vec::new();
        for entry in &models {
            let model_path = base.join(&entry.path.value);
            if !model_path.is_file() {
                return cx.err(
                    &entry.path.referenced,
                    format!(
                        "model '{}' not found (looked for {})",
                        entry.path.value,
                        model_path.display()
                    ),
                );
            }
            // The joint grid: every combination of the listed values, in joint-name order.
            let mut grid: Vec<BTreeMap<String, Real>> = vec![BTreeMap::new()];
            for (name, values) in &entry.joints {
                let at = &values.referenced;
                let list: Vec<Real> = match &values.value {
                    JointValues::Range(r) => {
                        let (Some(a), Some(b)) = (angle(&r.from), angle(&r.to)) else {
                            return cx.err(
                                at,
                                format!(
                                    "joint '{name}': from/to must be angles (radians or 'deg')"
                                ),
                            );
                        };
                        match r.steps {
                            0 => {
                                return cx
                                    .err(at, format!("joint '{name}': steps must be at least 1"))
                            }
                            1 => vec![a],
                            n => (0..n)
                                .map(|k| a + (b - a) * k as Real / (n - 1) as Real)
                                .collect(),
                        }
                    }
                    JointValues::Many(v) => {
                        let v = cx.nonempty(v.clone(), &format!("joints.{name}"), at)?;
                        let mut out = Vec::new();
                        for x in &v {
                            match angle(x) {
                                Some(a) => out.push(a),
                                None => {
                                    return cx
                                        .err(at, format!("joint '{name}': {x:?} is not an angle"))
                                }
                            }
                        }
                        out
                    }
                    JointValues::One(x) => match angle(x) {
                        Some(a) => vec![a],
                        None => {
                            return cx.err(at, format!("joint '{name}': {x:?} is not an angle"))
                        }
                    },
                };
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
            for joints in &grid {
                for &mu in &mus {
                    for contacts in &contacts {
                        for rule in &rules {
                            for &ratio in &ratios {
                                for search in &searches {
                                    for scale in &scales {
                                        for &improve in &improves {
                                            for &seed in &seeds {
                                                runs.push(RunSpec {
                                                    run: runs.len(),
                                                    model_path: model_path.clone(),
                                                    model: entry.path.value.clone(),
                                                    joints: joints.clone(),
                                                    mu,
                                                    seed,
                                                    contacts: contacts.clone(),
                                                    rule: rule.clone(),
                                                    min_quality_ratio: ratio,
                                                    search: search.clone(),
                                                    torque_scale: scale.clone(),
                                                    max_iterations,
                                                    spacing,
                                                    verify: f.verify,
                                                    improve,
                                                });
                                            }
                                        }
                                    }
                                }
                            }
                        }
                    }
                }
            }
        }
        Ok(Experiment {
            name: f.name,
            output: f.output.map(|o| base.join(o)),
            crosscheck: f.crosscheck,
            save_json: f.save.json,
            save_svg: f.save.svg,
            runs,
        })
    }

    /// A fingerprint of the run list (FNV-1a over its JSON, excluding folders): shards and resumed
    /// runs must come from the same experiment.
    pub fn fingerprint(&self) -> String {
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        let mut feed = |bytes: &[u8]| {
            for b in bytes {
                h ^= u64::from(*b);
                h = h.wrapping_mul(0x0100_0000_01b3);
            }
        };
        feed(self.name.as_bytes());
        for r in &self.runs {
            let mut r = r.clone();
            // The folder the experiment was run from is not part of its identity.
            r.model_path = PathBuf::new();
            feed(
                serde_json::to_string(&r)
                    .expect("run specs serialize")
                    .as_bytes(),
            );
        }
        format!("{h:016x}")
    }
}
