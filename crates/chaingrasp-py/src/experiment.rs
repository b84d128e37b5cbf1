//! `chaingrasp.run_experiment`: a YAML experiment, its runs on worker threads, its rows.

use crate::{work, Failure};
use chaingrasp::experiment::{load_models, rows_csv, rows_jsonl, run_one, Experiment, RunRow};
use pyo3::prelude::*;
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// Runs a YAML experiment (the format of `chaingrasp experiment`) and returns its rows in run
/// order: one dict per run with the columns of `results.csv` (None where the CSV cell is empty).
///
/// `out`: a folder to write `results.csv` and `results.jsonl` to, in the command line's format
/// (without it nothing is written; the file's `output:` is not used). `jobs`: worker threads
/// (default: all cores). The rows do not depend on `jobs`, timings apart. Runs that fail (a
/// model that does not load, a bad contact plan) are `error` rows, as on the command line.
/// Raises `ExperimentError` for a file that cannot be read or parsed.
#[pyfunction]
#[pyo3(signature = (path, out=None, jobs=None))]
pub fn run_experiment<'py>(
    py: Python<'py>,
    path: PathBuf,
    out: Option<PathBuf>,
    jobs: Option<i64>,
) -> PyResult<Vec<Bound<'py, PyAny>>> {
    let jobs = match jobs {
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
        Some(n) if n >= 1 => n as usize,
        Some(n) => {
            return Err(Failure::settings(format!("jobs = {n}: expected at least 1")).into())
        }
    };
    let rows = work(py, move || {
        let exp = Experiment::load(&path).map_err(|e| Failure::Experiment(e.to_string()))?;
        let models = load_models(&exp.runs);
        let next = AtomicUsize::new(0);
        let done: Mutex<Vec<RunRow>> = Mutex::new(Vec::with_capacity(exp.runs.len()));
        std::thread::scope(|s| {
            for _ in 0..jobs.min(exp.runs.len()).max(1) {
                s.spawn(|| loop {
                    let k = next.fetch_add(1, Ordering::Relaxed);
                    let Some(spec) = exp.runs.get(k) else { break };
                    let model = models[&spec.model_path].as_ref().map_err(|e| e.as_str());
                    let row =
                        run_one(spec, model, chaingrasp::experiment::RunOutputs::default()).row;
                    done.lock().expect("no worker panics holding it").push(row);
                });
            }
        });
        let mut rows = done.into_inner().expect("workers finished");
        rows.sort_by_key(|r| r.run);
        if let Some(dir) = &out {
            let write = |name: &str, text: String| {
                let p = dir.join(name);
                std::fs::write(&p, text)
                    .map_err(|e| Failure::Io(format!("{}: cannot write: {e}", p.display())))
            };
            std::fs::create_dir_all(dir)
                .map_err(|e| Failure::Io(format!("{}: cannot create: {e}", dir.display())))?;
            write("results.csv", rows_csv(&rows, true))?;
            write("results.jsonl", rows_jsonl(&rows))?;
        }
        Ok(rows)
    })?;
    rows.iter()
        .map(|r| pythonize::pythonize(py, r).map_err(PyErr::from))
        .collect()
}
