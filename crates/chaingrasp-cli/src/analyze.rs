//! `chaingrasp analyze`.

use crate::common::{json, load, write_output, AnalysisArgs};
use anyhow::Result;
use chaingrasp::analysis::{analyze_observed, Progress};
use chaingrasp::report;
use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Args)]
pub(crate) struct AnalyzeArgs {
    #[command(flatten)]
    pub(crate) analysis: AnalysisArgs,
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

pub(crate) fn run(a: AnalyzeArgs) -> Result<ExitCode> {
    crate::common::claim_stdout(&[
        ("--json", a.json.as_deref()),
        ("--svg", a.svg.as_deref()),
        ("--html", a.html.as_deref()),
    ])?;
    let (model, config) = load(&a.analysis.model)?;
    let settings = a.analysis.settings(config)?;
    let quiet = a.analysis.model.quiet;
    let mut verify_bar = crate::common::LazyBar::new("grasps verified", quiet);
    let mut search_bar = crate::common::LazyBar::new("candidate grasps", quiet);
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
    if !quiet {
        for line in chaingrasp::analysis_summary(&analysis, &settings, &r).lines() {
            say!("{line}");
        }
    }
    if let Some(path) = &a.json {
        write_output(path, &json(&r))?;
    }
    if let Some(path) = &a.svg {
        let picture = chaingrasp::analysis_picture(&analysis);
        write_output(path, &chaingrasp::render_svg(&picture))?;
    }
    if let Some(path) = &a.html {
        write_output(path, &crate::page::html_page(&analysis, &r))?;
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
