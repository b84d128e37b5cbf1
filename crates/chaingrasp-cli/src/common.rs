//! What every command shares: model loading, wrench options, output writing.

/// `println!` that returns an error instead of panicking when stdout is closed (a pipe into
/// `head`); `main` ends quietly on a broken pipe.
macro_rules! say {
    ($($arg:tt)*) => {
        crate::common::say_line(format_args!($($arg)*))?
    };
}

use anyhow::{anyhow, bail, Context, Result};
use chaingrasp::planar::model::{parse_angle, Configuration, LoadOptions, PlanarModel};
use chaingrasp::planar::wrench::TorqueScale;
use chaingrasp::spatial::{
    load_in_geometry, Geometry, GeometryChoice, LoadedModel, SpatialSettings, DEFAULT_CONE_EDGES,
};
use chaingrasp::{AnalysisSettings, ContactSpec, Objective, RegionRule, SearchMethod};
use clap::Args;
use std::io::Write;
use std::path::{Path, PathBuf};

#[derive(Args)]
pub(crate) struct ModelArgs {
    /// The URDF file.
    pub(crate) model: PathBuf,
    /// A joint value, NAME=ANGLE: radians, or degrees with a `deg` suffix (a slider: its offset in model units); repeatable.
    #[arg(long = "joint", value_name = "NAME=ANGLE")]
    pub(crate) joints: Vec<String>,
    /// Where `package://NAME/` URIs of mesh files point, NAME=DIR; repeatable.
    #[arg(long = "package-path", value_name = "NAME=DIR")]
    pub(crate) package_paths: Vec<String>,
    /// An outline file whose outlines replace the URDF geometry of the links it names
    /// [default: MODEL's NAME.outlines.yaml beside NAME.urdf, when it exists].
    #[arg(long, value_name = "PATH")]
    pub(crate) outlines: Option<PathBuf>,
    /// Boundary spacing of Ω in model units [default: median body perimeter / 300].
    #[arg(long, allow_negative_numbers = true)]
    pub(crate) spacing: Option<f64>,
    /// Print no warnings about the model on stderr (`analyze`: and no text summary on stdout).
    #[arg(long)]
    pub(crate) quiet: bool,
    /// The geometry: `planar` (in the motion plane), `spatial` (in space, as the file is) or
    /// `auto` (planar when every moving axis fits one plane, else spatial).
    #[arg(long, default_value = "auto", value_name = "planar|spatial|auto", value_parser = geometry_label)]
    pub(crate) geometry: Geometry,
    /// Spatial models: the edges of the pyramid inscribed in each friction cone (at least 3).
    #[arg(long, value_name = "M", default_value_t = DEFAULT_CONE_EDGES, value_parser = cone_edges, allow_negative_numbers = true)]
    pub(crate) cone_edges: usize,
}

fn geometry_label(text: &str) -> Result<Geometry, String> {
    text.parse()
        .map_err(|e: chaingrasp::LabelError| e.to_string())
}

/// `--cone-edges`, refused below 3 here, once, with the library's reason.
fn cone_edges(text: &str) -> Result<usize, String> {
    let n: usize = text
        .trim()
        .parse()
        .map_err(|_| format!("'{text}' is not a whole number of edges (at least 3)"))?;
    chaingrasp::spatial::FrictionPyramid::new(0.0, n)
        .map(|_| n)
        .map_err(|e| e.to_string())
}

#[derive(Args)]
pub(crate) struct WrenchArgs {
    /// Friction coefficient μ ≥ 0 (0: frictionless contacts).
    #[arg(long, default_value_t = 0.5, allow_negative_numbers = true)]
    pub(crate) mu: f64,
    /// Torque scale λ: `auto` (the model's characteristic length, unit-free quality) or a value (1: the paper's raw convention).
    #[arg(
        long,
        default_value = "auto",
        value_name = "auto|VALUE",
        allow_negative_numbers = true
    )]
    pub(crate) torque_scale: String,
    /// Boundary points inside another body's outline at the configuration: `exclude` (no finger
    /// reaches them: neither contacts nor region points) or `allow` (kept, the paper as printed).
    #[arg(long, default_value = "exclude", value_parser = label::<chaingrasp::CoveredPoints>)]
    pub(crate) covered: chaingrasp::CoveredPoints,
    /// Finger width in model units: contacts stand at least this far apart, and so do the points
    /// of different regions; 0: no limit (the paper) [default: the model's characteristic
    /// length / 8, printed in the settings line].
    #[arg(long, value_name = "W", allow_negative_numbers = true)]
    pub(crate) finger_width: Option<f64>,
}

/// The options of one analysis: the model, the wrench options and the settings, without the
/// files `analyze` writes; `analyze` runs them, and `view` parses its queries into them.
#[derive(Args)]
pub(crate) struct AnalysisArgs {
    #[command(flatten)]
    pub(crate) model: ModelArgs,
    #[command(flatten)]
    pub(crate) wrench: WrenchArgs,
    /// Contacts: `auto` (2 on each end body, 1 on each middle body), a total N, or BODY=K,...
    #[arg(long, default_value = "auto")]
    pub(crate) contacts: String,
    /// Seed of the (ChaCha8) random stream.
    #[arg(long, default_value_t = 1)]
    pub(crate) seed: u64,
    /// Bound on the grasps tried by the search.
    #[arg(long, default_value_t = chaingrasp::synthesis::DEFAULT_MAX_ITERATIONS)]
    pub(crate) max_iterations: usize,
    /// Region rule: `primitive` (per primitive wrench; never smaller regions) or `paper`
    /// (Algorithm 2 as printed).
    #[arg(long, default_value = "primitive", value_parser = label::<RegionRule>)]
    pub(crate) rule: RegionRule,
    /// R in q_min = R·Q₀, 0 < R ≤ 1 [default: 1]. Q₀: for `--objective regions`, the median Q
    /// of Algorithm 1's grasps from seeds 1–10, whatever --seed; for `first` and `quality`, Q of
    /// Algorithm 1's grasp at --seed (the paper's).
    #[arg(long, allow_negative_numbers = true, conflicts_with = "min_quality")]
    pub(crate) min_quality_ratio: Option<f64>,
    /// An absolute quality floor q_min > 0 (unit-free under the default torque scale): every
    /// choice of one point per region is force-closure with quality at least this.
    #[arg(long, allow_negative_numbers = true)]
    pub(crate) min_quality: Option<f64>,
    /// Grasp search: `paper` (Algorithm 1) or `random` (random restarts, the baseline).
    #[arg(long, default_value = "paper", value_parser = label::<SearchMethod>)]
    pub(crate) search: SearchMethod,
    /// What the grasp is chosen for: `regions` (a search for the largest weakest region at the
    /// floor), `first` (the paper: Algorithm 1's first force-closure grasp) or `quality` (then a
    /// hill climb on Q).
    #[arg(long, default_value = "regions", value_parser = label::<Objective>)]
    pub(crate) objective: Objective,
    /// Candidate grasps the objective evaluates [default: 300 for quality; for regions 6000 up to dimension 6, 2000 above; on spatial models with m-edge pyramids 6000 or 2000 up to 8-D and 600 above, divided by m/2]: a
    /// count, so one seed gives one result on every machine.
    #[arg(long)]
    pub(crate) candidates: Option<usize>,
    /// Also stop the objective's search after this many milliseconds (the result then depends on
    /// the machine).
    #[arg(long)]
    pub(crate) budget_ms: Option<u64>,
    /// The same as `--objective quality --candidates N` (0: off).
    #[arg(long, default_value_t = 0, conflicts_with_all = ["objective", "candidates"])]
    pub(crate) improve: usize,
    /// Sample this many grasps from the regions and check each (0: off).
    #[arg(long, default_value_t = 0)]
    pub(crate) verify: usize,
    /// Threads the analysis may use (the region search's lattice, the floor's runs of Algorithm 1,
    /// the candidates decided ahead) [default: every core]; the result does not depend on it.
    #[arg(long, value_name = "N")]
    pub(crate) threads: Option<usize>,
}

impl AnalysisArgs {
    /// The validated settings of these arguments at the joint values `config` (what `analyze`
    /// runs; `view` answers with the same).
    pub(crate) fn settings(&self, config: Configuration) -> Result<AnalysisSettings> {
        if self.threads == Some(0) {
            bail!("--threads 0: expected at least 1");
        }
        let contacts = ContactSpec::parse(&self.contacts)?;
        let settings = self
            .wrench
            .settings(config, self.model.spacing)?
            .contacts(contacts)
            .seed(self.seed)
            .max_iterations(self.max_iterations)
            .rule(self.rule)
            .min_quality(self.min_quality)
            .search_method(self.search)
            .objective(self.objective)
            .candidates(self.candidates)
            .budget(self.budget_ms.map(std::time::Duration::from_millis))
            .verify(self.verify)
            .threads(self.threads.unwrap_or(0));
        // `--improve N` is `--objective quality --candidates N` (clap refuses it beside either).
        let settings = match self.improve {
            0 => settings,
            n => settings.objective(Objective::Quality).candidates(Some(n)),
        };
        Ok(match self.min_quality_ratio {
            Some(r) => settings.min_quality_ratio(r),
            None => settings,
        }
        .build()?)
    }
}

/// A setting enum from its label (one text form per enum, kept by the library).
fn label<T: std::str::FromStr<Err = chaingrasp::LabelError>>(text: &str) -> Result<T, String> {
    text.parse()
        .map_err(|e: chaingrasp::LabelError| e.to_string())
}

/// A usage error of clap as the one line the command line prints after `chaingrasp: `.
///
/// Clap's message is a paragraph whose first line can end in a colon and leave what it names
/// to the indented lines below (`the following required arguments were not provided:` then
/// `--contact <BODY:INDEX>`), so the whole first paragraph is kept, not its first line.
pub(crate) fn usage_line(e: &clap::Error) -> String {
    let text = e.to_string();
    let paragraph: Vec<&str> = text
        .lines()
        .take_while(|l| !l.trim().is_empty() && !l.starts_with("Usage:"))
        .collect();
    let first = one_line(&paragraph.join(" "));
    let first = first.trim_start_matches("error: ");
    let first = if first.is_empty() {
        "usage error"
    } else {
        first
    };
    format!("{first} (see chaingrasp --help)")
}

pub(crate) fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// A planar model and its joint values; a model that goes spatial is refused in one line (only
/// `inspect` and `check` take spatial models so far, through [`load_any`]).
pub(crate) fn load(args: &ModelArgs) -> Result<(PlanarModel, Configuration)> {
    let model = load_model(args)?;
    Ok((model, configuration(args)?))
}

/// The planar model alone (its warnings kept for [`print_warnings`] unless `--quiet`); a model
/// that goes spatial is refused in one line.
pub(crate) fn load_model(args: &ModelArgs) -> Result<PlanarModel> {
    let choice = load_any(args)?;
    match choice.model {
        LoadedModel::Planar(m) => Ok(m),
        _ => Err(anyhow!(
            "{}: a spatial model ({}): this command does not analyse spatial models yet (inspect, check and analyze do)",
            args.model.display(),
            choice.reason
        )),
    }
}

/// The model in the geometry `--geometry` chooses, with why (its warnings kept for
/// [`print_warnings`] unless `--quiet`).
pub(crate) fn load_any(args: &ModelArgs) -> Result<GeometryChoice> {
    let mut options = LoadOptions::default();
    for p in &args.package_paths {
        let (name, dir) = p
            .split_once('=')
            .ok_or_else(|| anyhow!("--package-path '{p}': expected NAME=DIR"))?;
        let (name, dir) = (name.trim(), dir.trim());
        if name.is_empty() || dir.is_empty() {
            return Err(anyhow!("--package-path '{p}': expected NAME=DIR"));
        }
        options
            .add_package_path(name, dir)
            .map_err(|e| anyhow!("--package-path '{p}': {e}"))?;
    }
    options.outlines = args.outlines.clone();
    let choice = load_in_geometry(&args.model, &options, args.geometry)?;
    let warnings = match &choice.model {
        LoadedModel::Planar(m) => m.warnings().to_vec(),
        LoadedModel::Spatial(m) => {
            if let Some(o) = &args.outlines {
                return Err(anyhow!(
                    "--outlines {}: outline files replace planar outlines, but {} is analysed in space ({}); leave --outlines out, or give --geometry planar",
                    o.display(),
                    args.model.display(),
                    choice.reason
                ));
            }
            m.warnings.clone()
        }
        _ => vec![],
    };
    if !args.quiet {
        note_warnings(warnings);
    }
    Ok(choice)
}

/// The settings of a spatial check or inspection: the joint values and spacing of `model`, the
/// friction and torque scale of `wrench` (the defaults without it).
pub(crate) fn spatial_settings(
    args: &ModelArgs,
    wrench: Option<&WrenchArgs>,
) -> Result<SpatialSettings> {
    let mut b = SpatialSettings::builder()
        .joints(configuration(args)?)
        .spacing(args.spacing)
        .cone_edges(args.cone_edges);
    if let Some(w) = wrench {
        b = b
            .mu(w.mu)
            .torque_scale(match torque_scale(&w.torque_scale)? {
                TorqueScale::Fixed(v) => Some(v),
                _ => None,
            });
    }
    Ok(b.build()?)
}

/// The joint values of `--joint` (a later value of the same joint wins).
pub(crate) fn configuration(args: &ModelArgs) -> Result<Configuration> {
    let mut config = Configuration::new();
    for j in &args.joints {
        let (name, value) = j
            .split_once('=')
            .ok_or_else(|| anyhow!("--joint '{j}': expected NAME=ANGLE"))?;
        let v = parse_angle(value).ok_or_else(|| {
            anyhow!(
                "--joint '{j}': '{value}' is not a finite angle (radians, or degrees with 'deg')"
            )
        })?;
        config.set(name.trim(), v);
    }
    Ok(config)
}

/// The model warnings of this run, printed by [`print_warnings`] once the command has succeeded,
/// so that a run that fails prints only its error line.
static WARNINGS: std::sync::Mutex<Vec<String>> = std::sync::Mutex::new(Vec::new());

/// Keeps model warnings for [`print_warnings`].
pub(crate) fn note_warnings(warnings: impl IntoIterator<Item = String>) {
    WARNINGS
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .extend(warnings);
}

/// Prints the collected model warnings on stderr, one `warning: ...` line each.
pub(crate) fn print_warnings() {
    let warnings = std::mem::take(&mut *WARNINGS.lock().unwrap_or_else(|e| e.into_inner()));
    let mut err = std::io::stderr().lock();
    for w in warnings {
        let _ = writeln!(err, "warning: {}", one_line(&w));
    }
}

pub(crate) fn torque_scale(text: &str) -> Result<TorqueScale> {
    text.parse()
        .map_err(|e: chaingrasp::planar::wrench::TorqueScaleError| {
            anyhow!(
                "--torque-scale '{}': expected 'auto' or a positive number",
                e.text
            )
        })
}

/// Writes `contents` to `path` through a temporary file in the same folder, so a failed run
/// never leaves a half-written file; `-` writes to stdout.
pub(crate) fn write_output(path: &Path, contents: &str) -> Result<()> {
    if path == Path::new("-") {
        std::io::stdout().write_all(contents.as_bytes())?;
        return Ok(());
    }
    write_output_with(path, |w| {
        w.write_all(contents.as_bytes())
            .with_context(|| format!("{}: cannot write", path.display()))
    })
}

/// Writes `path` as [`write_output`] does (a temporary file beside it, renamed into place, so a
/// failure never leaves it half-written), with the text written by `write` as it is made.
///
/// A path that is not a regular file or a symbolic link to one (`/dev/null`, a named pipe) is
/// written in place: renaming onto it would replace the device or pipe with a regular file, which
/// as root destroys `/dev/null` for every other program. A symbolic link is followed, and the
/// file it names is replaced, so that the link stays.
pub(crate) fn write_output_with(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> Result<()>,
) -> Result<()> {
    if let Ok(meta) = std::fs::metadata(path) {
        if meta.is_dir() {
            return Err(anyhow!("{}: cannot write: is a directory", path.display()));
        }
        if !meta.is_file() {
            let f = std::fs::OpenOptions::new()
                .write(true)
                .open(path)
                .with_context(|| format!("{}: cannot write", path.display()))?;
            let mut w = std::io::BufWriter::new(f);
            write(&mut w)?;
            return w
                .flush()
                .with_context(|| format!("{}: cannot write", path.display()));
        }
    }
    let resolved;
    let path = if std::fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_symlink()) {
        resolved = std::fs::canonicalize(path)
            .with_context(|| format!("{}: cannot write", path.display()))?;
        resolved.as_path()
    } else {
        path
    };
    let name = path
        .file_name()
        .ok_or_else(|| anyhow!("{}: not a file path", path.display()))?;
    let tmp = path.with_file_name(format!(
        ".{}.tmp{}",
        name.to_string_lossy(),
        std::process::id()
    ));
    let written = std::fs::File::create(&tmp)
        .with_context(|| format!("{}: cannot write", path.display()))
        .and_then(|f| {
            let mut w = std::io::BufWriter::new(f);
            write(&mut w)?;
            w.flush()
                .with_context(|| format!("{}: cannot write", path.display()))
        });
    let renamed = written.and_then(|()| {
        std::fs::rename(&tmp, path).map_err(|e| anyhow!("{}: cannot write: {e}", path.display()))
    });
    if renamed.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    renamed
}

pub(crate) use chaingrasp::to_json as json;

/// `1 body`, `2 bodies`.
pub(crate) fn count(n: usize, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

/// Set when stdout carries a document (`--json -`, `--svg -`, `--html -`): the text summary then
/// goes to stderr.
static TEXT_TO_STDERR: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Gives stdout to the one output written to `-` (the text summary then goes to stderr), so that
/// stdout is that document alone; `outputs` are each output option's name and path. Two
/// documents on stdout could not be told apart, so that is refused before any work is done.
pub(crate) fn claim_stdout(outputs: &[(&str, Option<&Path>)]) -> Result<()> {
    let on_stdout: Vec<&str> = outputs
        .iter()
        .filter(|(_, path)| *path == Some(Path::new("-")))
        .map(|(name, _)| *name)
        .collect();
    match on_stdout.as_slice() {
        [] => Ok(()),
        [_] => {
            TEXT_TO_STDERR.store(true, std::sync::atomic::Ordering::Relaxed);
            Ok(())
        }
        names => Err(anyhow!(
            "{} -: only one output can be written to stdout ('-'); give the others a file",
            names.join(" - and ")
        )),
    }
}

/// Writes one line of the text summary: to stdout, or to stderr when stdout carries a document.
pub(crate) fn say_line(args: std::fmt::Arguments<'_>) -> std::io::Result<()> {
    if TEXT_TO_STDERR.load(std::sync::atomic::Ordering::Relaxed) {
        let mut err = std::io::stderr().lock();
        err.write_fmt(args)?;
        return err.write_all(b"\n");
    }
    let mut out = std::io::stdout().lock();
    out.write_fmt(args)?;
    out.write_all(b"\n")
}

/// Whether an error is stdout closing under us (a broken pipe).
pub(crate) fn is_broken_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.downcast_ref::<std::io::Error>()
            .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
    })
}

impl WrenchArgs {
    /// Analysis settings with this friction, torque scale, configuration and spacing.
    pub(crate) fn settings(
        &self,
        config: Configuration,
        spacing: Option<f64>,
    ) -> Result<chaingrasp::AnalysisSettingsBuilder> {
        Ok(chaingrasp::AnalysisSettings::builder()
            .configuration(config)
            .spacing(spacing)
            .covered(self.covered)
            .finger_width(self.finger_width)
            .mu(self.mu)
            .torque_scale(torque_scale(&self.torque_scale)?))
    }
}

/// A progress bar on stderr that appears only once a stage has run for a second, so quick runs
/// print nothing extra. When stderr is not a terminal (a log file, a pipe), where indicatif
/// would draw nothing, it writes a plain line instead, at most once a second, so that a long
/// run is not silent; `--quiet` silences both.
pub(crate) struct LazyBar {
    /// When the stage reported first (bars are made before the stages run).
    started: Option<std::time::Instant>,
    bar: Option<indicatif::ProgressBar>,
    what: &'static str,
    /// Plain lines rather than a bar, and when the last one was written.
    plain: bool,
    last_line: Option<std::time::Instant>,
    quiet: bool,
}

/// The shortest time between two progress reports, and before the first: a second, or
/// `CHAINGRASP_PROGRESS_MS` milliseconds when that variable is set (a log that wants more or fewer
/// lines; the tests set 0 so that the lines do not depend on the machine's speed).
fn progress_every() -> std::time::Duration {
    static EVERY: std::sync::OnceLock<std::time::Duration> = std::sync::OnceLock::new();
    *EVERY.get_or_init(|| {
        std::env::var("CHAINGRASP_PROGRESS_MS")
            .ok()
            .and_then(|v| v.trim().parse::<u64>().ok())
            .map_or(
                std::time::Duration::from_secs(1),
                std::time::Duration::from_millis,
            )
    })
}

impl LazyBar {
    /// A bar counting `what` (for instance "grasps verified"); nothing at all when `quiet`.
    pub(crate) fn new(what: &'static str, quiet: bool) -> LazyBar {
        use std::io::IsTerminal;
        LazyBar {
            started: None,
            bar: None,
            what,
            plain: !std::io::stderr().is_terminal(),
            last_line: None,
            quiet,
        }
    }

    /// Whether a plain progress line is due: a second after the start and after the last line,
    /// and not for the last item (the stage's own summary follows).
    fn line_due(&mut self, done: usize, total: usize) -> bool {
        done < total
            && self.running() >= progress_every()
            && self
                .last_line
                .is_none_or(|t| t.elapsed() >= progress_every())
    }

    /// How long the stage has run, from its first report.
    fn running(&mut self) -> std::time::Duration {
        self.started
            .get_or_insert_with(std::time::Instant::now)
            .elapsed()
    }

    /// `done` of `total` finished, with a note beside the count (the best result so far).
    pub(crate) fn update_with(&mut self, done: usize, total: usize, note: impl FnOnce() -> String) {
        if self.quiet {
            return;
        }
        if self.plain {
            if self.line_due(done, total) {
                let note = note();
                let sep = if note.is_empty() { "" } else { ", " };
                eprintln!("chaingrasp: {done}/{total} {}{sep}{note}", self.what);
                self.last_line = Some(std::time::Instant::now());
            }
            return;
        }
        self.update(done, total);
        if let Some(bar) = &self.bar {
            bar.set_message(note());
        }
    }

    /// `done` of `total` finished.
    pub(crate) fn update(&mut self, done: usize, total: usize) {
        if self.quiet {
            return;
        }
        if self.plain {
            return self.update_with(done, total, String::new);
        }
        if self.bar.is_none() && self.running() >= progress_every() {
            let bar = indicatif::ProgressBar::new(total as u64);
            let template = format!(
                "{{bar:40}} {{pos}}/{{len}} {}  {{msg}}  {{eta}} left",
                self.what
            );
            bar.set_style(
                indicatif::ProgressStyle::with_template(&template)
                    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
            self.bar = Some(bar);
        }
        if let Some(bar) = &self.bar {
            bar.set_position(done as u64);
            if done >= total {
                bar.finish_and_clear();
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use clap::Parser;

    /// `check`'s arguments as `view`'s `/api/check` parses them.
    #[derive(Parser)]
    #[command(name = "chaingrasp")]
    struct Check {
        #[command(flatten)]
        args: crate::check::CheckArgs,
    }

    #[test]
    fn a_missing_required_argument_keeps_its_name_in_the_one_line() {
        let e = match Check::try_parse_from(["chaingrasp", "model.urdf"]) {
            Err(e) => e,
            Ok(_) => panic!("no --contact was accepted"),
        };
        let line = super::usage_line(&e);
        assert!(line.contains("--contact <BODY:INDEX>"), "{line}");
        assert!(!line.contains('\n'), "{line}");
    }
}
