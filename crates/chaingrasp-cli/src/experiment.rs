//! `chaingrasp experiment` and `chaingrasp merge`: run the cartesian product of a YAML experiment
//! in parallel, append each row as it finishes, resume, shard, and merge shards.

use crate::common::write_output;
use anyhow::{anyhow, bail, Context, Result};
use chaingrasp::experiment::{
    load_model, run_one_cached, ExperimentPlan, PreparedCache, SummaryBuilder,
};
use chaingrasp::spatial::{GeometryChoice, LoadedModel};
use chaingrasp::{RunOutcome, RunOutputs, RunRow, Summary};
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::{BTreeMap, BTreeSet};
use std::io::{BufRead, BufReader, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Args)]
pub(crate) struct ExperimentArgs {
    /// The experiment file (YAML).
    experiment: PathBuf,
    /// Output folder [default: the file's `output`].
    #[arg(long)]
    out: Option<PathBuf>,
    /// Worker threads, each running one run at a time on one thread [default: all cores].
    #[arg(long)]
    jobs: Option<usize>,
    /// Run only the K-th of N disjoint slices of the run list (runs with index ≡ K−1 mod N).
    #[arg(long, value_name = "K/N")]
    shard: Option<String>,
    /// Skip runs already recorded in the output folder.
    #[arg(long)]
    resume: bool,
    /// Print no warnings about the models on stderr.
    #[arg(long)]
    quiet: bool,
}

#[derive(Args)]
pub(crate) struct MergeArgs {
    /// Output folders of the shards.
    #[arg(required = true)]
    dirs: Vec<PathBuf>,
    /// Where to write the merged results.
    #[arg(long)]
    out: PathBuf,
}

/// `experiment.json` in every output folder: which experiment and which slice of it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct Manifest {
    schema: String,
    name: String,
    fingerprint: String,
    runs_total: usize,
    shard: Option<String>,
}

const MANIFEST_SCHEMA: &str = "chaingrasp/experiment-v1";

fn parse_shard(text: &str) -> Result<(usize, usize)> {
    let bad = || anyhow!("--shard '{text}': expected K/N with 1 <= K <= N");
    let (k, n) = text.split_once('/').ok_or_else(bad)?;
    let (k, n): (usize, usize) = (
        k.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    if k == 0 || n == 0 || k > n {
        return Err(bad());
    }
    Ok((k, n))
}

fn read_manifest(dir: &Path) -> Result<Manifest> {
    let path = dir.join("experiment.json");
    let text = std::fs::read_to_string(&path)
        .with_context(|| format!("{}: cannot read", path.display()))?;
    serde_json::from_str(&text)
        .map_err(|e| anyhow!("{}: not an experiment manifest: {e}", path.display()))
}

/// Where one row lies in a results file.
#[derive(Clone, Copy, Debug)]
struct RowAt {
    run: usize,
    /// Which of the files read.
    file: usize,
    offset: u64,
    len: usize,
}

/// Where the rows of `path` (a `results.jsonl`) lie, in file order; none when it does not exist.
/// A torn last line (an interrupted write) is dropped.
fn scan_rows(path: &Path, file: usize) -> Result<Vec<RowAt>> {
    let f = match std::fs::File::open(path) {
        Ok(f) => f,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(vec![]),
        Err(e) => bail!("{}: cannot read: {e}", path.display()),
    };
    let mut reader = BufReader::new(f);
    let (mut rows, mut offset, mut line) = (Vec::new(), 0u64, Vec::new());
    let mut torn: Option<(usize, serde_json::Error)> = None;
    for number in 1.. {
        line.clear();
        let len = reader
            .read_until(b'\n', &mut line)
            .with_context(|| format!("{}: cannot read", path.display()))?;
        if len == 0 {
            break;
        }
        let at = offset;
        offset += len as u64;
        if line.iter().all(u8::is_ascii_whitespace) {
            continue;
        }
        if let Some((k, e)) = torn.take() {
            bail!("{}:{k}: not a result row: {e}", path.display());
        }
        match serde_json::from_slice::<RunRow>(&line) {
            Ok(r) => rows.push(RowAt {
                run: r.run,
                file,
                offset: at,
                len,
            }),
            Err(e) => torn = Some((number, e)),
        }
    }
    Ok(rows)
}

/// A file written through a temporary file beside it and renamed into place on
/// [`Staged::commit`], so that a failed run never leaves it half-written.
struct Staged {
    path: PathBuf,
    tmp: PathBuf,
    w: BufWriter<std::fs::File>,
}

impl Staged {
    fn create(path: PathBuf) -> Result<Staged> {
        let name = path.file_name().unwrap_or_default().to_string_lossy();
        let tmp = path.with_file_name(format!(".{name}.tmp{}", std::process::id()));
        let f = std::fs::File::create(&tmp)
            .with_context(|| format!("{}: cannot write", path.display()))?;
        Ok(Staged {
            path,
            tmp,
            w: BufWriter::new(f),
        })
    }

    fn commit(mut self) -> Result<()> {
        self.w
            .flush()
            .with_context(|| format!("{}: cannot write", self.path.display()))?;
        std::fs::rename(&self.tmp, &self.path).map_err(|e| {
            let _ = std::fs::remove_file(&self.tmp);
            anyhow!("{}: cannot write: {e}", self.path.display())
        })
    }
}

/// What [`write_ordered`] wrote: the runs, in order, and their summary.
struct Ordered {
    runs: Vec<usize>,
    summary: Summary,
}

/// Writes `dir`'s `results.jsonl` and `results.csv` with the rows of the files `sources`, in run
/// order, each run once (the first row read for it), atomically. Works from disk: a merge by run
/// index over where the rows lie, reading one row at a time, so its memory does not grow with the
/// rows' size (one small index entry per row).
fn write_ordered(dir: &Path, sources: &[PathBuf]) -> Result<Ordered> {
    let mut index = Vec::new();
    for (k, path) in sources.iter().enumerate() {
        index.extend(scan_rows(path, k)?);
    }
    // Stable: of two rows of one run, the first read stays first and is kept.
    index.sort_by_key(|r| r.run);
    index.dedup_by_key(|r| r.run);
    // Only files with rows are opened (a fresh folder has no results file yet).
    let mut readers = Vec::with_capacity(sources.len());
    for (k, p) in sources.iter().enumerate() {
        let reader = match index.iter().any(|r| r.file == k) {
            true => Some(BufReader::new(
                std::fs::File::open(p).with_context(|| format!("{}: cannot read", p.display()))?,
            )),
            false => None,
        };
        readers.push((reader, 0u64));
    }
    let mut jsonl = Staged::create(dir.join("results.jsonl"))?;
    let mut csv = Staged::create(dir.join("results.csv"))?;
    let mut summary = SummaryBuilder::new();
    let mut line = Vec::new();
    for (k, at) in index.iter().enumerate() {
        let (Some(reader), pos) = &mut readers[at.file] else {
            bail!("{}: not open", sources[at.file].display());
        };
        // Rows finish nearly in run order, so this is mostly a step within the buffer.
        reader.seek_relative(at.offset as i64 - *pos as i64)?;
        line.resize(at.len, 0);
        std::io::Read::read_exact(reader, &mut line)?;
        *pos = at.offset + at.len as u64;
        let row: RunRow = serde_json::from_slice(&line)
            .with_context(|| format!("{}: changed while read", sources[at.file].display()))?;
        jsonl
            .w
            .write_all(jsonl_text(std::slice::from_ref(&row)).as_bytes())?;
        csv.w
            .write_all(csv_text(std::slice::from_ref(&row), k == 0)?.as_bytes())?;
        summary.add(&row);
    }
    jsonl.commit()?;
    csv.commit()?;
    Ok(Ordered {
        runs: index.iter().map(|r| r.run).collect(),
        summary: summary.finish(),
    })
}

fn csv_text(rows: &[RunRow], header: bool) -> Result<String> {
    Ok(chaingrasp::experiment::rows_csv(rows, header))
}

fn jsonl_text(rows: &[RunRow]) -> String {
    chaingrasp::experiment::rows_jsonl(rows)
}

fn fmt(v: Option<f64>, digits: usize) -> String {
    v.map_or("-".into(), |x| format!("{x:.digits$}"))
}

/// Each model path as the fewest trailing components that tell it from the other paths (the file
/// name, unless two models share it), so that the table's model column stays narrow whatever
/// folder the experiment file named its models from.
fn short_names<'a>(paths: &[&'a str]) -> Vec<String> {
    let parts = |p: &'a str| -> Vec<&'a str> {
        Path::new(p)
            .components()
            .map(|c| c.as_os_str().to_str().unwrap_or(""))
            .collect()
    };
    let suffix = |p: &'a str, k: usize| -> String {
        let c = parts(p);
        c[c.len().saturating_sub(k)..].join("/")
    };
    paths
        .iter()
        .map(|&p| {
            let most = parts(p).len().max(1);
            (1..=most)
                .map(|k| suffix(p, k))
                .find(|name| {
                    paths
                        .iter()
                        .all(|&q| q == p || suffix(q, name.matches('/').count() + 1) != *name)
                })
                .unwrap_or_else(|| p.to_string())
        })
        .collect()
}

fn print_summary(s: &Summary) -> Result<()> {
    let rate = if s.runs > 0 {
        100.0 * s.fc as f64 / s.runs as f64
    } else {
        0.0
    };
    say!(
        "runs {}, force-closure {} ({rate:.1}%), errors {}, hull/LP disagreements {}, guarantee violations {}",
        s.runs, s.fc, s.errors, s.disagreements, s.violations
    );
    let paths: Vec<&str> = s.lines.iter().map(|l| l.model.as_str()).collect();
    let names = short_names(&paths);
    let w = names.iter().map(|n| n.chars().count()).fold(5, usize::max);
    say!(
        "{:<w$} {:<10} {:>5} {:>5} {:>6} {:>10} {:>12} {:>9} {:>10} {:>11}",
        "model",
        "rule",
        "runs",
        "fc",
        "errors",
        "iterations",
        "synthesis ms",
        "icr ms",
        "quality",
        "icr points"
    );
    for (l, name) in s.lines.iter().zip(&names) {
        say!(
            "{:<w$} {:<10} {:>5} {:>5} {:>6} {:>10} {:>12} {:>9} {:>10} {:>11}",
            name,
            l.rule,
            l.runs,
            l.fc,
            l.errors,
            fmt(l.median_iterations, 1),
            fmt(l.median_synthesis_ms, 2),
            fmt(l.median_icr_ms, 2),
            fmt(l.median_quality, 5),
            fmt(l.median_icr_points, 1)
        );
    }
    say!("(medians over force-closure runs)");
    Ok(())
}

fn finish(dir: &Path, name: &str, s: Summary) -> Result<Summary> {
    let mut text = serde_json::to_string_pretty(&s)?;
    text.push('\n');
    write_output(&dir.join("summary.json"), &text)?;
    // The picture is a convenience: the results are written, so a failure to draw is a warning.
    if let Err(e) = crate::plot::write_summary(dir, name) {
        eprintln!("chaingrasp: summary.svg not written: {e:#}");
    }
    print_summary(&s)?;
    Ok(s)
}

pub(crate) fn run(a: ExperimentArgs) -> Result<ExitCode> {
    let exp = ExperimentPlan::load(&a.experiment)?;
    if a.jobs == Some(0) {
        bail!("--jobs 0: expected at least 1");
    }
    let (out, (k, n), done) = open_output(&a, &exp)?;
    // The runs of this shard not yet recorded, by index: each run is built by the worker that
    // runs it, so that the run list is never held in memory.
    let pending = |run: &usize| run % n == k - 1 && !done.contains(run);
    let models = load_models(&exp, &pending, a.quiet);
    if exp.save_json || exp.save_svg {
        std::fs::create_dir_all(out.join("runs"))?;
    }
    run_pending(&exp, &pending, &models, &out, !done.is_empty(), a.jobs)?;
    let ordered = write_ordered(&out, &[out.join("results.jsonl")])?;
    let s = finish(&out, &exp.name, ordered.summary)?;
    say!("results: {}", out.join("results.csv").display());
    Ok(
        if s.violations > 0 || (exp.crosscheck && s.disagreements > 0) {
            ExitCode::from(1)
        } else {
            ExitCode::SUCCESS
        },
    )
}

/// The output folder, checked against what it already holds: the shard `(K, N)` and the runs
/// kept from an earlier run (only with `--resume`), with the manifest written and the results
/// files rewritten so that a torn last line is gone before appending.
fn open_output(
    a: &ExperimentArgs,
    exp: &ExperimentPlan,
) -> Result<(PathBuf, (usize, usize), BTreeSet<usize>)> {
    let out = a
        .out
        .clone()
        .or_else(|| exp.output.clone())
        .ok_or_else(|| {
            anyhow!(
                "{}: no output folder: set `output:` or give --out",
                a.experiment.display()
            )
        })?;
    let (k, n) = match &a.shard {
        Some(s) => parse_shard(s)?,
        None => (1, 1),
    };
    std::fs::create_dir_all(&out).with_context(|| format!("{}: cannot create", out.display()))?;
    let manifest = Manifest {
        schema: MANIFEST_SCHEMA.into(),
        name: exp.name.clone(),
        fingerprint: exp.fingerprint(),
        runs_total: exp.runs.len(),
        shard: a.shard.as_ref().map(|_| format!("{k}/{n}")),
    };
    let results = out.join("results.jsonl");
    if out.join("experiment.json").exists() {
        let old = read_manifest(&out)?;
        if old != manifest {
            bail!(
                "{}: holds results of another experiment or shard ('{}', fingerprint {}, shard {:?}); use another --out",
                out.display(),
                old.name,
                old.fingerprint,
                old.shard
            );
        }
        let done_rows = scan_rows(&results, 0)?.len();
        if !a.resume && done_rows > 0 {
            bail!("{}: already holds {} result rows; add --resume to complete them, or use another --out", out.display(), done_rows);
        }
    }
    write_output(
        &out.join("experiment.json"),
        &(serde_json::to_string_pretty(&manifest)? + "\n"),
    )?;
    let done = write_ordered(&out, &[results])?.runs.into_iter().collect();
    Ok((out, (k, n), done))
}

/// Each model file with pending runs once, in the experiment's geometry; a model that fails to
/// load makes error rows, not an exit. Its warnings are kept for stderr unless `quiet`.
fn load_models(
    exp: &ExperimentPlan,
    pending: &(dyn Fn(&usize) -> bool + Sync),
    quiet: bool,
) -> BTreeMap<PathBuf, Result<GeometryChoice, String>> {
    let mut models: BTreeMap<PathBuf, Result<GeometryChoice, String>> = BTreeMap::new();
    for (path, runs) in exp.runs.model_files() {
        if models.contains_key(path) {
            continue;
        }
        if let Some(spec) = runs.filter(|r| pending(r)).find_map(|r| exp.runs.get(r)) {
            models.insert(path.to_path_buf(), load_model(&spec));
        }
    }
    if !quiet {
        for (path, model) in &models {
            let file = path.display();
            let warnings = match model {
                Ok(GeometryChoice {
                    model: LoadedModel::Planar(m),
                    ..
                }) => m.warnings(),
                Ok(GeometryChoice {
                    model: LoadedModel::Spatial(m),
                    ..
                }) => m.warnings.as_slice(),
                _ => &[],
            };
            crate::common::note_warnings(warnings.iter().map(|w| format!("{file}: {w}")));
        }
    }
    models
}

/// Runs the pending runs in parallel, appending and flushing each row (and its report and
/// picture, when asked) as it finishes, so an interrupted experiment keeps what it finished.
fn run_pending(
    exp: &ExperimentPlan,
    pending: &(dyn Fn(&usize) -> bool + Sync),
    models: &BTreeMap<PathBuf, Result<GeometryChoice, String>>,
    out: &Path,
    header_written: bool,
    jobs: Option<usize>,
) -> Result<()> {
    let bar = ProgressBar::new((0..exp.runs.len()).filter(pending).count() as u64);
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} runs  {elapsed} elapsed, {eta} left")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let mut sink = RowSink::open(out, header_written)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.unwrap_or(0))
        .build()
        .map_err(|e| anyhow!("cannot start worker threads: {e}"))?;
    // Bounded: when the writer falls behind (a loaded machine), workers wait rather than queue
    // every finished row in memory.
    let (tx, rx) = std::sync::mpsc::sync_channel(256);
    let cache = PreparedCache::new();
    let mut io_error: Option<anyhow::Error> = None;
    std::thread::scope(|scope| {
        scope.spawn(move || {
            pool.install(|| {
                let runs = (0..exp.runs.len()).into_par_iter().filter(pending);
                runs.for_each_with(tx, |tx, run| {
                    let Some(spec) = exp.runs.get(run) else {
                        return;
                    };
                    let Some(model) = models.get(&spec.model_path) else {
                        return;
                    };
                    let model = model.as_ref().map_err(|e| e.as_str());
                    // One thread a run: `--jobs` is the experiment's threads, and its runs
                    // already share them.
                    let outputs = RunOutputs {
                        report: exp.save_json,
                        svg: exp.save_svg,
                        threads: 1,
                    };
                    let outcome = run_one_cached(&spec, model, &cache, outputs);
                    let _ = tx.send(outcome);
                });
            });
        });
        for outcome in rx {
            if let Err(e) = sink.write(&outcome) {
                io_error.get_or_insert(e);
            }
            bar.inc(1);
        }
    });
    bar.finish_and_clear();
    match io_error {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

/// The appended results files of a running experiment.
struct RowSink {
    out: PathBuf,
    jsonl: std::fs::File,
    csv: std::fs::File,
    header_written: bool,
}

impl RowSink {
    fn open(out: &Path, header_written: bool) -> Result<RowSink> {
        let append = |name: &str| {
            std::fs::OpenOptions::new()
                .append(true)
                .create(true)
                .open(out.join(name))
        };
        Ok(RowSink {
            out: out.to_path_buf(),
            jsonl: append("results.jsonl")?,
            csv: append("results.csv")?,
            header_written,
        })
    }

    fn write(&mut self, outcome: &RunOutcome) -> Result<()> {
        let row = &outcome.row;
        self.jsonl
            .write_all(jsonl_text(std::slice::from_ref(row)).as_bytes())?;
        self.jsonl.flush()?;
        self.csv
            .write_all(csv_text(std::slice::from_ref(row), !self.header_written)?.as_bytes())?;
        self.csv.flush()?;
        self.header_written = true;
        let runs = self.out.join("runs");
        if let Some(r) = &outcome.report {
            write_output(&runs.join(format!("run-{:06}.json", row.run)), r)?;
        }
        if let Some(s) = &outcome.svg {
            write_output(&runs.join(format!("run-{:06}.svg", row.run)), s)?;
        }
        Ok(())
    }
}

pub(crate) fn merge(a: MergeArgs) -> Result<ExitCode> {
    let mut first: Option<(PathBuf, Manifest)> = None;
    for dir in &a.dirs {
        let m = read_manifest(dir)?;
        if let Some((d0, m0)) = &first {
            if (&m0.name, &m0.fingerprint) != (&m.name, &m.fingerprint) {
                bail!(
                    "{}: experiment '{}' ({}) is not the experiment of {} ('{}', {})",
                    dir.display(),
                    m.name,
                    m.fingerprint,
                    d0.display(),
                    m0.name,
                    m0.fingerprint
                );
            }
        } else {
            first = Some((dir.clone(), m.clone()));
        }
    }
    let (_, m0) = first.ok_or_else(|| anyhow!("merge: no folders given"))?;
    std::fs::create_dir_all(&a.out)
        .with_context(|| format!("{}: cannot create", a.out.display()))?;
    let manifest = Manifest { shard: None, ..m0 };
    write_output(
        &a.out.join("experiment.json"),
        &(serde_json::to_string_pretty(&manifest)? + "\n"),
    )?;
    let sources: Vec<PathBuf> = a.dirs.iter().map(|d| d.join("results.jsonl")).collect();
    let ordered = write_ordered(&a.out, &sources)?;
    let missing = manifest.runs_total.saturating_sub(ordered.runs.len());
    finish(&a.out, &manifest.name, ordered.summary)?;
    if missing > 0 {
        say!(
            "{missing} of {} runs are missing (a shard not run or not finished)",
            manifest.runs_total
        );
    }
    say!("results: {}", a.out.join("results.csv").display());
    Ok(ExitCode::SUCCESS)
}
