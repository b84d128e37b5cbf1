//! `chaingrasp analyze`.

use crate::common::{count, json, load, write_output, ModelArgs, WrenchArgs};
use anyhow::Result;
use chaingrasp::analysis::{analyze_observed, Analysis, AnalysisSettings, ContactSpec, Progress};
use chaingrasp::model::PlanarModel;
use chaingrasp::regions::{region_arc_length, RegionRule};
use chaingrasp::report;
use chaingrasp::synthesis::SearchMethod;
use clap::{Args, ValueEnum};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Clone, Copy, ValueEnum)]
pub(crate) enum RuleArg {
    /// Algorithm 2 as printed.
    Paper,
    /// Per primitive wrench; never smaller regions.
    Primitive,
}

#[derive(Clone, Copy, ValueEnum)]
pub(crate) enum SearchArg {
    /// Algorithm 1.
    Paper,
    /// Random restarts (baseline).
    Random,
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
    #[arg(long, default_value_t = 20_000)]
    pub(crate) max_iterations: usize,
    /// Region rule.
    #[arg(long, value_enum, default_value = "primitive")]
    pub(crate) rule: RuleArg,
    /// R in q_min = R·Q, 0 < R ≤ 1.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub(crate) min_quality_ratio: f64,
    /// Grasp search.
    #[arg(long, value_enum, default_value = "paper")]
    pub(crate) search: SearchArg,
    /// Before Algorithm 2, try this many single-contact moves that raise Q, keeping each that does
    /// (0: off, the paper's pipeline). Larger Q leaves more room for the regions.
    #[arg(long, default_value_t = 0)]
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
    /// No text summary on stdout.
    #[arg(long)]
    pub(crate) quiet: bool,
}

pub(crate) fn run(a: AnalyzeArgs) -> Result<ExitCode> {
    let (model, config) = load(&a.model)?;
    let contacts = ContactSpec::parse(&a.contacts)?;
    let settings = a
        .wrench
        .settings(config, a.model.spacing)?
        .contacts(contacts)
        .seed(a.seed)
        .max_iterations(a.max_iterations)
        .rule(match a.rule {
            RuleArg::Paper => RegionRule::Paper,
            RuleArg::Primitive => RegionRule::Primitive,
        })
        .min_quality_ratio(a.min_quality_ratio)
        .search_method(match a.search {
            SearchArg::Paper => SearchMethod::Paper,
            SearchArg::Random => SearchMethod::Random,
        })
        .verify(a.verify)
        .improve(a.improve)
        .build()?;
    let mut bar = crate::common::LazyBar::new("grasps verified");
    let analysis = analyze_observed(&model, &settings, &mut |p| {
        if let Progress::Verify { done, total } = p {
            bar.update(done, total);
        }
    })?;
    let r = report::analysis_report(&analysis, &settings, true);
    if !a.quiet {
        print_summary(&model, &analysis, &settings, &r)?;
    }
    if let Some(path) = &a.json {
        write_output(path, &json(&r))?;
    }
    if let Some(path) = &a.svg {
        let picture = chaingrasp::render::analysis_picture(&analysis, settings.mu());
        write_output(path, &chaingrasp::render::render_svg(&picture))?;
    }
    if let Some(v) = &analysis.verification {
        if v.violations > 0 {
            eprintln!(
                "chaingrasp: {} of {} sampled grasps broke the region guarantee",
                v.violations, v.samples
            );
        }
    }
    Ok(if analysis.search.found {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

fn print_summary(
    model: &PlanarModel,
    a: &Analysis<'_>,
    settings: &AnalysisSettings,
    r: &report::Report,
) -> Result<()> {
    let ms = |d: std::time::Duration| d.as_secs_f64() * 1e3;
    say!(
        "model {}: {}, {}, wrench space dimension {}, {} boundary points (spacing {:.4})",
        model.name(),
        count(model.body_count(), "body", "bodies"),
        count(model.joints().len(), "moving joint", "moving joints"),
        a.space.dim(),
        a.boundary.len(),
        a.boundary.spacing()
    );
    say!(
        "settings: mu {}, torque scale {:.6}, rule {}, q_min = {}·Q, search {}, seed {}, contacts {}",
        settings.mu(),
        a.space.torque_scale(),
        settings.rule().label(),
        settings.min_quality_ratio(),
        r.settings.search.unwrap_or("paper"),
        settings.search().seed,
        a.plan.total_contacts()
    );
    let q0 = a.posed.reference(0);
    say!(
        "torques about each body's proximal joint (root: ({:.4}, {:.4})), divided by the torque scale",
        q0.x, q0.y
    );
    if !a.search.found {
        say!(
            "synthesis: no force-closure grasp within {} iterations ({:.1} ms)",
            a.search.iterations,
            ms(a.timings.synthesis)
        );
        return Ok(());
    }
    let q = a.search.hull.quality.unwrap_or(0.0);
    say!(
        "synthesis: force-closure after {} iterations in {:.2} ms; {}; LP {} (margin {:.3e}, ray quality {})",
        a.search.iterations,
        ms(a.timings.synthesis),
        quality_text(&a.search.hull, q),
        r.grasp.lp.verdict,
        a.lp.verdict.margin.unwrap_or(f64::NAN),
        a.lp.ray_quality.map_or("-".into(), |v| format!("{v:.6}"))
    );
    if let Some(im) = &a.improvement {
        say!(
            "improvement: Q {:.6} -> {:.6} ({} of {} moves kept)",
            im.quality_before,
            im.quality_after,
            im.accepted,
            im.tries
        );
    }
    say!(
        "{:<8} {:<16} {:>6} {:>22} {:>8} {:>11}",
        "contact",
        "body",
        "index",
        "point",
        "region",
        "arc length"
    );
    for (k, (c, reg)) in r.grasp.contacts.iter().zip(&a.regions).enumerate() {
        say!(
            "c{:<7} {:<16} {:>6} {:>22} {:>8} {:>11.5}",
            k + 1,
            c.body,
            c.index,
            format!("({:.4}, {:.4})", c.point[0], c.point[1]),
            reg.indices.len(),
            region_arc_length(&a.boundary, reg)
        );
    }
    if let Some(v) = &a.verification {
        say!(
            "verify: {} sampled grasps, {} force-closure with quality >= q_min = {:.6}, {} violations (lowest sampled quality {:.6})",
            v.samples,
            v.samples - v.violations - v.undecided,
            a.min_quality.unwrap_or(0.0),
            v.violations,
            v.min_quality
        );
        if v.undecided > 0 {
            say!(
                "verify: {} samples undecided: FC by LP, but the certified quality bound is below q_min (no hull to measure Q)",
                v.undecided
            );
        }
    }
    let t = &a.timings;
    say!(
        "times: load {:.2} ms, synthesis {:.2} ms, icr {:.2} ms, lp {:.2} ms, verify {:.2} ms",
        ms(t.setup),
        ms(t.synthesis),
        ms(t.icr),
        ms(t.lp),
        ms(t.verify)
    );
    Ok(())
}

/// `Q = …` with how it was measured.
fn quality_text(h: &chaingrasp::closure::HullAnalysis, q: f64) -> String {
    match h.method {
        chaingrasp::closure::HullMethod::Qhull => {
            format!("Q = {q:.6} (hull, {} facets)", h.facets.len())
        }
        _ => format!(
            "Q >= {q:.6} (no hull above dimension {}: LP verdict and certified lower bound)",
            chaingrasp::closure::ClosureSettings::default().max_hull_dim()
        ),
    }
}
