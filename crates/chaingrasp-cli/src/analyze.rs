//! `chaingrasp analyze`.

use crate::common::{json, load, write_output, ModelArgs, WrenchArgs};
use anyhow::Result;
use chaingrasp::stages::analysis::{
    analyze_observed, AnalysisSettings, ContactSpec, Objective, Progress,
};
use chaingrasp::stages::model::Configuration;
use chaingrasp::stages::regions::RegionRule;
use chaingrasp::stages::report;
use chaingrasp::stages::synthesis::SearchMethod;
use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;

/// A setting enum from its label (one text form per enum, kept by the library).
fn label<T: std::str::FromStr<Err = chaingrasp::LabelError>>(text: &str) -> Result<T, String> {
    text.parse()
        .map_err(|e: chaingrasp::LabelError| e.to_string())
}

#[derive(Args)]
pub(crate) struct AnalyzeArgs {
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
    #[arg(long, default_value_t = chaingrasp::stages::synthesis::DEFAULT_MAX_ITERATIONS)]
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
    /// Candidate grasps the objective evaluates [default: 300 for quality; for regions 6000 up to dimension 6, 2000 at 7–8, 600 above]: a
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
    /// Write the full report as JSON here (`-` for stdout).
    #[arg(long, value_name = "PATH")]
    pub(crate) json: Option<PathBuf>,
    /// Write the picture as SVG here.
    #[arg(long, value_name = "PATH")]
    pub(crate) svg: Option<PathBuf>,
    /// Write one self-contained HTML page here: the picture and the contact table, each region
    /// showing its contact, arc length and share under the pointer.
    #[arg(long, value_name = "PATH")]
    pub(crate) html: Option<PathBuf>,
}

/// The validated settings of these arguments at the joint values `config` (what `analyze`
/// runs; `view` answers with the same).
pub(crate) fn settings(a: &AnalyzeArgs, config: Configuration) -> Result<AnalysisSettings> {
    let contacts = ContactSpec::parse(&a.contacts)?;
    let settings = a
        .wrench
        .settings(config, a.model.spacing)?
        .contacts(contacts)
        .seed(a.seed)
        .max_iterations(a.max_iterations)
        .rule(a.rule)
        .min_quality(a.min_quality)
        .search_method(a.search)
        .objective(a.objective)
        .candidates(a.candidates)
        .budget(a.budget_ms.map(std::time::Duration::from_millis))
        .verify(a.verify);
    // `--improve N` is `--objective quality --candidates N` (clap refuses it beside either).
    let settings = match a.improve {
        0 => settings,
        n => settings.objective(Objective::Quality).candidates(Some(n)),
    };
    Ok(match a.min_quality_ratio {
        Some(r) => settings.min_quality_ratio(r),
        None => settings,
    }
    .build()?)
}

pub(crate) fn run(a: AnalyzeArgs) -> Result<ExitCode> {
    crate::common::claim_stdout(&[
        ("--json", a.json.as_deref()),
        ("--svg", a.svg.as_deref()),
        ("--html", a.html.as_deref()),
    ])?;
    let (model, config) = load(&a.model)?;
    let settings = settings(&a, config)?;
    let mut verify_bar = crate::common::LazyBar::new("grasps verified", a.model.quiet);
    let mut search_bar = crate::common::LazyBar::new("candidate grasps", a.model.quiet);
    let analysis = analyze_observed(&model, &settings, &mut |p| match p {
        Progress::Verify { done, total } => verify_bar.update(done, total),
        Progress::RegionSearch {
            done,
            total,
            best_weakest,
        } => search_bar.update_with(done, total, || match best_weakest {
            Some(w) => format!("best weakest region {:.2}%", 100.0 * w),
            None => String::new(),
        }),
        _ => {}
    })?;
    let r = report::analysis_report(&analysis, &settings, true);
    if !a.model.quiet {
        for line in chaingrasp::stages::summary::analysis_summary(&analysis, &settings, &r).lines()
        {
            say!("{line}");
        }
    }
    if let Some(path) = &a.json {
        write_output(path, &json(&r))?;
    }
    if let Some(path) = &a.svg {
        let picture = chaingrasp::stages::render::analysis_picture(&analysis);
        write_output(path, &chaingrasp::stages::render::render_svg(&picture))?;
    }
    if let Some(path) = &a.html {
        write_output(path, &crate::view::html_page(&analysis, &r))?;
    }
    if let Some(v) = &analysis.verification {
        if v.violations > 0 {
            eprintln!(
                "chaingrasp: {} of {} sampled grasps broke the region guarantee",
                v.violations, v.samples
            );
        }
    }
    // A grasp below an absolute floor carries no regions: like "no grasp found", an answer.
    Ok(
        if analysis.search.found && analysis.below_floor().is_none() {
            ExitCode::SUCCESS
        } else {
            ExitCode::from(1)
        },
    )
}
