//! `chaingrasp.run_experiment`: a YAML experiment, its runs on worker threads, its rows, summary
//! and output files.

use crate::{options, work, Failure};
use chaingrasp::experiment::{load_models, rows_csv, rows_jsonl};
use chaingrasp::spatial::{GeometryChoice, LoadedModel};
use chaingrasp::{
    run_one, summarize, summary_svg, to_json, Experiment, ResultsTable, RunOutputs, RunRow, Summary,
};
use pyo3::exceptions::PyRuntimeWarning;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// What `run_experiment` returns: the rows (one dict per run, in run order), the summary and
/// the counts that make the command line exit 1. Iterating, `len()` and indexing go over the
/// rows.
#[pyclass(frozen, module = "chaingrasp", name = "ExperimentResult")]
pub struct ExperimentResult {
    rows: Py<PyList>,
    summary: Py<PyAny>,
    violations: usize,
    disagreements: usize,
    crosscheck: bool,
    columns: Vec<String>,
}

#[pymethods]
impl ExperimentResult {
    /// The rows, one dict per run in run order: the columns of `results.csv`, except that
    /// `model` is the model's `<robot name>` (None when it did not load) beside `model_path`
    /// (the file as the experiment names it), each joint's value is a numeric column named after
    /// the joint (None where a run's model has no such joint) instead of the `joints` text, and
    /// absent values are None (`error` too, for runs without one).
    #[getter]
    fn rows(&self, py: Python<'_>) -> Py<PyList> {
        self.rows.clone_ref(py)
    }
    /// The summary (`summary.json`): runs, force-closure, errors, disagreements, violations and
    /// one line per model and rule with medians.
    #[getter]
    fn summary(&self, py: Python<'_>) -> Py<PyAny> {
        self.summary.clone_ref(py)
    }
    /// Sampled grasps that broke the region guarantee, over all runs (must be 0).
    #[getter]
    fn violations(&self) -> usize {
        self.violations
    }
    /// Runs whose hull and LP verdicts disagree.
    #[getter]
    fn disagreements(&self) -> usize {
        self.disagreements
    }
    /// Whether the command line would exit 1 on this result: a violation, or a disagreement
    /// when the experiment asks for the crosscheck.
    #[getter]
    fn failed(&self) -> bool {
        self.violations > 0 || (self.crosscheck && self.disagreements > 0)
    }
    /// The column names of the rows, in order.
    #[getter]
    fn columns(&self) -> Vec<String> {
        self.columns.clone()
    }
    /// The rows as a pandas DataFrame (pandas is not a dependency of chaingrasp: install it to
    /// use this).
    fn to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let pandas = py.import("pandas").map_err(|_| {
            pyo3::exceptions::PyImportError::new_err(
                "ExperimentResult.to_pandas needs pandas: pip install pandas",
            )
        })?;
        let kwargs = PyDict::new(py);
        kwargs.set_item("columns", self.columns.clone())?;
        pandas
            .getattr("DataFrame")?
            .call((self.rows.bind(py),), Some(&kwargs))
    }
    fn __len__(&self, py: Python<'_>) -> usize {
        self.rows.bind(py).len()
    }
    fn __getitem__<'py>(
        &self,
        py: Python<'py>,
        k: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.rows.bind(py).as_any().get_item(k)
    }
    fn __iter__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        Ok(self.rows.bind(py).as_any().try_iter()?.into_any())
    }
    fn __repr__(&self, py: Python<'_>) -> String {
        format!(
            "<chaingrasp.ExperimentResult {}, {}, {}>",
            options::count_noun(self.rows.bind(py).len(), "run", "runs"),
            options::count_noun(self.violations, "violation", "violations"),
            options::count_noun(self.disagreements, "disagreement", "disagreements")
        )
    }
}

/// `experiment.json`: the command line's manifest of an output folder (one whole run, no shard).
fn manifest(exp: &Experiment) -> String {
    #[derive(serde::Serialize)]
    struct Manifest<'a> {
        schema: &'a str,
        name: &'a str,
        fingerprint: String,
        runs_total: usize,
        shard: Option<String>,
    }
    to_json(&Manifest {
        schema: "chaingrasp/experiment-v1",
        name: &exp.name,
        fingerprint: exp.fingerprint(),
        runs_total: exp.runs.len(),
        shard: None,
    })
}

/// Writes `text` to `dir/name` through a temporary file and a rename.
fn write_file(dir: &Path, name: &str, text: &str) -> Result<(), Failure> {
    let p = dir.join(name);
    let file = p.file_name().unwrap_or_default().to_string_lossy();
    let tmp = p.with_file_name(format!(".{file}.tmp{}", std::process::id()));
    std::fs::write(&tmp, text)
        .and_then(|_| std::fs::rename(&tmp, &p))
        .map_err(|e| {
            let _ = std::fs::remove_file(&tmp);
            Failure::Io(format!("{}: cannot write: {e}", p.display()))
        })
}

/// Writes the command line's files of a finished experiment into `dir` (its runs' reports and
/// pictures are written as they finish, by [`run_all`]). A `summary.svg` that cannot be drawn is
/// not written, as on the command line: its message comes back, for a warning.
fn write_outputs(
    dir: &Path,
    exp: &Experiment,
    rows: &[RunRow],
    s: &Summary,
) -> Result<Option<String>, Failure> {
    std::fs::create_dir_all(dir)
        .map_err(|e| Failure::Io(format!("{}: cannot create: {e}", dir.display())))?;
    let csv = rows_csv(rows, true);
    write_file(dir, "experiment.json", &manifest(exp))?;
    write_file(dir, "results.jsonl", &rows_jsonl(rows))?;
    write_file(dir, "results.csv", &csv)?;
    write_file(dir, "summary.json", &to_json(s))?;
    let source = dir.join("results.csv").display().to_string();
    let svg = ResultsTable::parse(csv.as_bytes(), &source).and_then(|t| summary_svg(&t, &exp.name));
    match svg {
        Ok(svg) => write_file(dir, "summary.svg", &svg).map(|_| None),
        Err(e) => Ok(Some(format!("summary.svg not written: {e}"))),
    }
}

/// The rows as Python dicts, with model names, joint columns and None for absent values.
fn python_rows<'py>(
    py: Python<'py>,
    exp: &Experiment,
    names: &BTreeMap<PathBuf, Option<String>>,
    rows: &[RunRow],
) -> PyResult<(Bound<'py, PyList>, Vec<String>)> {
    let joint_names: BTreeSet<&String> = exp.runs.iter().flat_map(|r| r.joints.keys()).collect();
    let list = PyList::empty(py);
    let mut columns = Vec::new();
    for row in rows {
        let spec = &exp.runs[row.run];
        let plain = pythonize::pythonize(py, row)?.cast_into::<PyDict>()?;
        let d = PyDict::new(py);
        for (k, v) in plain.iter() {
            let key: String = k.extract()?;
            match key.as_str() {
                "model" => {
                    d.set_item("model", names.get(&spec.model_path).cloned().flatten())?;
                    d.set_item("model_path", &spec.model)?;
                }
                "joints" => {
                    for j in &joint_names {
                        let column = if plain.contains(j.as_str())? {
                            format!("joint_{j}")
                        } else {
                            j.to_string()
                        };
                        d.set_item(column, spec.joints.get(*j))?;
                    }
                }
                "error" if row.error.is_empty() => d.set_item("error", py.None())?,
                _ => d.set_item(k, v)?,
            }
        }
        if columns.is_empty() {
            columns = d
                .keys()
                .iter()
                .map(|k| k.extract())
                .collect::<PyResult<_>>()?;
        }
        list.append(d)?;
    }
    Ok((list, columns))
}

/// Runs a YAML experiment (the format of `chaingrasp experiment`) and returns an
/// `ExperimentResult`: its rows in run order, the summary and the violation count.
///
/// `out`: a folder to write the command line's files to, in its format (`experiment.json`,
/// `results.csv`, `results.jsonl`, `summary.json`, `summary.svg`, and `runs/` with each run's
/// report and picture when the file's `save:` asks for them); without it nothing is written and
/// the file's `output:` is not used. `jobs`: worker threads (default: all cores). The rows do not depend on
/// `jobs`, timings apart. Runs that fail (a model that does not load, a bad contact plan) are
/// `error` rows, as on the command line. Raises `ExperimentError` for a file that cannot be read
/// or parsed.
#[pyfunction]
#[pyo3(signature = (path, out=None, jobs=None))]
pub fn run_experiment(
    py: Python<'_>,
    path: &Bound<'_, PyAny>,
    out: Option<&Bound<'_, PyAny>>,
    jobs: Option<&Bound<'_, PyAny>>,
) -> PyResult<ExperimentResult> {
    let path = options::path(path, "path")?;
    let out = out
        .filter(|o| !o.is_none())
        .map(|o| options::path(o, "out"))
        .transpose()?;
    let jobs = match jobs.filter(|j| !j.is_none()) {
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
        Some(j) => match options::integer(j, "jobs")? {
            n if n >= 1 => n as usize,
            n => return Err(Failure::settings(format!("jobs = {n}: expected at least 1")).into()),
        },
    };
    let (exp, names, rows, summary, warning) = work(py, move || {
        let exp = Experiment::load(&path).map_err(|e| Failure::Experiment(e.to_string()))?;
        let models = load_models(&exp.runs);
        let rows = run_all(&exp, &models, jobs, out.as_deref())?;
        let summary = summarize(&rows);
        let warning = match &out {
            Some(dir) => write_outputs(dir, &exp, &rows, &summary)?,
            None => None,
        };
        let names: BTreeMap<PathBuf, Option<String>> = models
            .iter()
            .map(|(p, m)| (p.clone(), m.as_ref().ok().map(model_name)))
            .collect();
        Ok((exp, names, rows, summary, warning))
    })?;
    if let Some(w) = warning {
        let w = std::ffi::CString::new(w).unwrap_or_default();
        PyErr::warn(py, &py.get_type::<PyRuntimeWarning>(), &w, 1)?;
    }
    let (list, columns) = python_rows(py, &exp, &names, &rows)?;
    Ok(ExperimentResult {
        rows: list.unbind(),
        summary: pythonize::pythonize(py, &summary)?.unbind(),
        violations: summary.violations,
        disagreements: summary.disagreements,
        crosscheck: exp.crosscheck,
        columns,
    })
}

/// The model's name, as its report gives it.
fn model_name(choice: &GeometryChoice) -> String {
    match &choice.model {
        LoadedModel::Planar(m) => m.name().to_string(),
        LoadedModel::Spatial(m) => m.name.clone(),
        _ => String::new(),
    }
}

/// Every run of the experiment on `jobs` threads; the rows in run order. With `out`, each run's
/// report and picture are written to `out/runs/` as it finishes, when the experiment saves them.
fn run_all(
    exp: &Experiment,
    models: &BTreeMap<PathBuf, Result<GeometryChoice, String>>,
    jobs: usize,
    out: Option<&Path>,
) -> Result<Vec<RunRow>, Failure> {
    // One thread a run: `jobs` is the experiment's threads, and its runs already share them.
    let outputs = RunOutputs {
        report: out.is_some() && exp.save_json,
        svg: out.is_some() && exp.save_svg,
        threads: 1,
    };
    let runs_dir = out.map(|d| d.join("runs"));
    if let (Some(dir), true) = (&runs_dir, outputs.report || outputs.svg) {
        std::fs::create_dir_all(dir)
            .map_err(|e| Failure::Io(format!("{}: cannot create: {e}", dir.display())))?;
    }
    let next = AtomicUsize::new(0);
    let done: Mutex<Vec<RunRow>> = Mutex::new(Vec::with_capacity(exp.runs.len()));
    let io_error: Mutex<Option<Failure>> = Mutex::new(None);
    std::thread::scope(|s| {
        for _ in 0..jobs.min(exp.runs.len()).max(1) {
            s.spawn(|| loop {
                let k = next.fetch_add(1, Ordering::Relaxed);
                let Some(spec) = exp.runs.get(k) else { break };
                let model = models[&spec.model_path].as_ref().map_err(|e| e.as_str());
                let outcome = run_one(spec, model, outputs);
                if let Some(dir) = &runs_dir {
                    let files = [("json", &outcome.report), ("svg", &outcome.svg)];
                    for (ext, text) in files {
                        let Some(text) = text else { continue };
                        let name = format!("run-{:06}.{ext}", outcome.row.run);
                        if let Err(e) = write_file(dir, &name, text) {
                            let mut first = io_error.lock().expect("no worker panics holding it");
                            first.get_or_insert(e);
                        }
                    }
                }
                done.lock()
                    .expect("no worker panics holding it")
                    .push(outcome.row);
            });
        }
    });
    if let Some(e) = io_error.into_inner().expect("workers finished") {
        return Err(e);
    }
    let mut rows = done.into_inner().expect("workers finished");
    rows.sort_by_key(|r| r.run);
    Ok(rows)
}
