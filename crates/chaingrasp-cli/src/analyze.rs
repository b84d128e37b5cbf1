//! `chaingrasp analyze`.

use crate::common::{count, json, load, write_output, ModelArgs, WrenchArgs};
use anyhow::Result;
use chaingrasp::analysis::{
    analyze_observed, Analysis, AnalysisSettings, ContactSpec, Objective, Progress, QualityFloor,
};
use chaingrasp::model::{Configuration, PlanarModel};
use chaingrasp::regions::{region_arc_length, RegionRule};
use chaingrasp::report;
use chaingrasp::synthesis::SearchMethod;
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
    #[arg(long, default_value_t = 20_000)]
    pub(crate) max_iterations: usize,
    /// Region rule: `primitive` (per primitive wrench; never smaller regions) or `paper`
    /// (Algorithm 2 as printed).
    #[arg(long, default_value = "primitive", value_parser = label::<RegionRule>)]
    pub(crate) rule: RegionRule,
    /// R in q_min = R·Q, 0 < R ≤ 1 [default: 1].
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
        .verify(a.verify)
        .improve(a.improve);
    Ok(match a.min_quality_ratio {
        Some(r) => settings.min_quality_ratio(r),
        None => settings,
    }
    .build()?)
}

pub(crate) fn run(a: AnalyzeArgs) -> Result<ExitCode> {
    crate::common::json_on_stdout(a.json.as_deref());
    let (model, config) = load(&a.model)?;
    let settings = settings(&a, config)?;
    let mut verify_bar = crate::common::LazyBar::new("grasps verified");
    let mut search_bar = crate::common::LazyBar::new("candidate grasps");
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
        print_summary(&model, &analysis, &settings, &r)?;
    }
    if let Some(path) = &a.json {
        write_output(path, &json(&r))?;
    }
    if let Some(path) = &a.svg {
        let picture = chaingrasp::render::analysis_picture(&analysis);
        write_output(path, &chaingrasp::render::render_svg(&picture))?;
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
    let lost: Vec<String> = (0..model.body_count())
        .filter(|&b| a.boundary.covered_count(b) > 0)
        .map(|b| format!("{} {}", model.bodies()[b].name, a.boundary.covered_count(b)))
        .collect();
    if !lost.is_empty() {
        say!(
            "covered: boundary points inside another body's outline ({}): {}",
            lost.join(", "),
            match settings.covered() {
                chaingrasp::CoveredPoints::Allow => "kept (--covered allow)",
                _ => "no finger reaches them, so they are neither contacts nor region points",
            }
        );
    }
    say!(
        "settings: mu {}, torque scale {:.6}, rule {}, {}, search {}, objective {}, seed {}, contacts {}",
        settings.mu(),
        a.space.torque_scale(),
        settings.rule(),
        match settings.floor() {
            QualityFloor::Ratio(r) => format!("q_min = {r}·Q"),
            QualityFloor::Absolute(q) => format!("q_min = {q}"),
        },
        settings.search().method(),
        settings.objective(),
        settings.search().seed(),
        a.plan.total_contacts()
    );
    let q0 = a.posed.reference(0);
    say!(
        "torques about each body's proximal joint (root: ({:.4}, {:.4})), divided by the torque scale",
        q0.x, q0.y
    );
    if !a.search.found {
        say!(
            "synthesis: no force-closure grasp within {} ({:.1} ms)",
            count(a.search.iterations, "iteration", "iterations"),
            ms(a.timings.synthesis)
        );
        return Ok(());
    }
    let q = a.search.hull.quality.unwrap_or(0.0);
    say!(
        "synthesis: force-closure after {} in {:.2} ms; {}; LP {} (margin {:.3e}, ray quality {})",
        count(a.search.iterations, "iteration", "iterations"),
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
    print_floor(a, settings)?;
    if let Some(e) = r.objective.as_ref().and_then(|o| o.search.as_ref()) {
        print_search(e)?;
    }
    if let Some(q) = a.below_floor() {
        say!(
            "regions: none: the grasp's Q = {q:.6} is below the floor q_min = {:.6}, so no region can carry the guarantee; try --objective regions or --objective quality",
            a.min_quality.unwrap_or(f64::NAN)
        );
        return Ok(());
    }
    print_regions(a, r)?;
    print_verification(a)?;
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

/// The floor every region keeps, and where it came from.
fn print_floor(a: &Analysis<'_>, settings: &AnalysisSettings) -> Result<()> {
    let (Some(floor), Some(q1)) = (a.min_quality, a.algorithm1_quality) else {
        return Ok(());
    };
    match settings.floor() {
        QualityFloor::Ratio(r) => say!(
            "floor: q_min = {floor:.6} = {r}·Q of Algorithm 1's grasp (Q = {q1:.6}); set it with --min-quality-ratio or --min-quality"
        ),
        QualityFloor::Absolute(_) => say!(
            "floor: q_min = {floor:.6}, from --min-quality (Algorithm 1's grasp has Q = {q1:.6})"
        ),
    }
    Ok(())
}

/// What the region search did, and how close to the optimum it got.
fn print_search(e: &report::SearchEvidenceReport) -> Result<()> {
    let pct = |x: f64| format!("{:.2}%", 100.0 * x);
    say!(
        "objective regions: {} of {} candidate grasps{} ({} refused without a hull, {} hulls, {} regions computed); weakest region {}, the best start grasp's {}",
        e.candidates,
        e.budget,
        if e.stopped_by_time { ", stopped by --budget-ms" } else { "" },
        e.refused_without_hull,
        e.hulls,
        e.scored,
        pct(e.weakest_fraction),
        pct(e.start_weakest_fraction)
    );
    if let Some(l) = &e.lattice {
        let sizes: Vec<String> = l
            .bodies
            .iter()
            .map(|(name, b)| {
                format!(
                    "{name} {} (every {})",
                    b.points,
                    count(b.gap, "point", "points")
                )
            })
            .collect();
        say!(
            "lattice: {} grasps on {} lattice points a body, {} below the floor, {} scored; {} {}",
            l.grasps,
            sizes.join(", "),
            l.refuted,
            l.scored,
            if l.exhaustive {
                "lattice optimum"
            } else {
                "best lattice grasp (not proven optimal)"
            },
            l.optimum_weakest_fraction.map_or("none".into(), pct)
        );
    }
    if let (Some(b), Some(of)) = (e.bound_fraction, e.of_bound) {
        say!(
            "bound: no ICR set of this contact plan at this floor has a weakest region above {}; this one reaches {} of that bound",
            pct(b),
            format!("{:.0}%", 100.0 * of)
        );
    }
    if e.still_improving {
        say!(
            "the search was still improving when its {} candidates ran out: --candidates {} may find larger regions",
            e.budget,
            3 * e.budget
        );
    }
    Ok(())
}

/// The sampling check of the guarantee, when it ran.
fn print_verification(a: &Analysis<'_>) -> Result<()> {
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
    Ok(())
}

/// The contact table with each region's size, then the weakest region and what would help.
fn print_regions(a: &Analysis<'_>, r: &report::Report) -> Result<()> {
    say!(
        "{:<8} {:<16} {:>6} {:>22} {:>8} {:>11} {:>8}",
        "contact",
        "body",
        "index",
        "point",
        "region",
        "arc length",
        "share"
    );
    let shares = a.region_fractions();
    for (k, (c, reg)) in r.grasp.contacts.iter().zip(&a.regions).enumerate() {
        say!(
            "c{:<7} {:<16} {:>6} {:>22} {:>8} {:>11.5} {:>7.2}%",
            k + 1,
            c.body,
            c.index,
            format!("({:.4}, {:.4})", c.point[0], c.point[1]),
            reg.indices.len(),
            region_arc_length(&a.boundary, reg),
            100.0 * shares[k]
        );
    }
    let Some(w) = a.weakest_region() else {
        return Ok(());
    };
    let reg = &a.regions[w];
    say!(
        "weakest region: c{} on {}, {}, arc length {:.5} ({:.2}% of its body's boundary)",
        w + 1,
        r.grasp.contacts[w].body,
        count(reg.indices.len(), "point", "points"),
        region_arc_length(&a.boundary, reg),
        100.0 * shares[w]
    );
    if reg.indices.len() == 1 {
        say!(
            "the region of c{} is the contact point alone: a finger must land exactly there. Larger regions: {}a lower floor (--min-quality-ratio below 1 or --min-quality), or a finer --spacing",
            w + 1,
            if a.region_search.is_none() { "--objective regions, " } else { "more --candidates, " }
        );
    } else if shares[w] < SMALL_SHARE {
        say!(
            "regions are small: the weakest, c{}, allows a finger to land only {:.5} along the boundary (under {:.0}% of its body's boundary). Larger regions: {}a lower floor (--min-quality-ratio below 1 or --min-quality)",
            w + 1,
            region_arc_length(&a.boundary, reg),
            100.0 * SMALL_SHARE,
            if a.region_search.is_none() { "--objective regions, " } else { "more --candidates, " }
        );
    }
    Ok(())
}

/// A weakest region below this share of its body's boundary is called small in the summary.
const SMALL_SHARE: f64 = 0.02;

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
