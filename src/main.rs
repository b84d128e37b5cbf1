//! The `chaingrasp` command line: parses arguments into validated settings once, runs the
//! library, writes outputs atomically, and maps outcomes to exit codes
//! (0 done, 1 no force-closure grasp found, 2 bad input or usage).
#![forbid(unsafe_code)]

use anyhow::{anyhow, Context, Result};
use chaingrasp::analysis::{analyze, prepare, Analysis, AnalysisSettings, ContactSpec};
use chaingrasp::closure::{hull_analysis, lp_analysis, ClosureSettings};
use chaingrasp::model::{load_urdf, parse_angle, Configuration, LoadOptions, PlanarModel};
use chaingrasp::regions::{region_arc_length, RegionRule};
use chaingrasp::report;
use chaingrasp::synthesis::SearchMethod;
use chaingrasp::wrench::TorqueScale;
use clap::{Args, Parser, Subcommand, ValueEnum};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "chaingrasp",
    version,
    about = "Independent contact regions for planar articulated objects"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Show the model: bodies, joints, plane, outlines and boundary points.
    Inspect(InspectArgs),
    /// Decide force closure of a given grasp by hull and by LP, side by side.
    Check(CheckArgs),
    /// Find a force-closure grasp (Algorithm 1) and its independent contact regions (Algorithm 2).
    Analyze(AnalyzeArgs),
}

#[derive(Args)]
struct ModelArgs {
    /// The URDF file.
    model: PathBuf,
    /// A joint value, NAME=ANGLE (radians, or degrees with a `deg` suffix); repeatable.
    #[arg(long = "joint", value_name = "NAME=ANGLE")]
    joints: Vec<String>,
    /// Where `package://NAME/` URIs point, NAME=DIR; repeatable.
    #[arg(long = "package-path", value_name = "NAME=DIR")]
    package_paths: Vec<String>,
    /// Boundary spacing of Ω in model units [default: median body perimeter / 300].
    #[arg(long, allow_negative_numbers = true)]
    spacing: Option<f64>,
}

#[derive(Args)]
struct InspectArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// Write the report's `model` object as JSON here (`-` for stdout).
    #[arg(long, value_name = "PATH")]
    json: Option<PathBuf>,
}

#[derive(Args)]
struct WrenchArgs {
    /// Friction coefficient μ ≥ 0 (0: frictionless contacts).
    #[arg(long, default_value_t = 0.5, allow_negative_numbers = true)]
    mu: f64,
    /// Torque scale λ: `auto` (the model's characteristic length, unit-free quality) or a value (1: the paper's raw convention).
    #[arg(
        long,
        default_value = "auto",
        value_name = "auto|VALUE",
        allow_negative_numbers = true
    )]
    torque_scale: String,
}

#[derive(Args)]
struct CheckArgs {
    #[command(flatten)]
    model: ModelArgs,
    #[command(flatten)]
    wrench: WrenchArgs,
    /// A contact, BODY:INDEX (body name or number, index among its boundary points); repeatable.
    #[arg(long = "contact", value_name = "BODY:INDEX", required = true)]
    contacts: Vec<String>,
    /// Write the report as JSON here (`-` for stdout).
    #[arg(long, value_name = "PATH")]
    json: Option<PathBuf>,
}

#[derive(Clone, Copy, ValueEnum)]
enum RuleArg {
    /// Algorithm 2 as printed.
    Paper,
    /// Per primitive wrench; never smaller regions.
    Primitive,
}

#[derive(Clone, Copy, ValueEnum)]
enum SearchArg {
    /// Algorithm 1.
    Paper,
    /// Random restarts (baseline).
    Random,
}

#[derive(Args)]
struct AnalyzeArgs {
    #[command(flatten)]
    model: ModelArgs,
    #[command(flatten)]
    wrench: WrenchArgs,
    /// Contacts: `auto` (2 on each end body, 1 on each middle body), a total N, or BODY=K,...
    #[arg(long, default_value = "auto")]
    contacts: String,
    /// Seed of the (ChaCha8) random stream.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Bound on the grasps tried by the search.
    #[arg(long, default_value_t = 20_000)]
    max_iterations: usize,
    /// Region rule.
    #[arg(long, value_enum, default_value = "primitive")]
    rule: RuleArg,
    /// R in q_min = R·Q, 0 < R ≤ 1.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    min_quality_ratio: f64,
    /// Grasp search.
    #[arg(long, value_enum, default_value = "paper")]
    search: SearchArg,
    /// Sample this many grasps from the regions and check each (0: off).
    #[arg(long, default_value_t = 0)]
    verify: usize,
    /// Write the full report as JSON here (`-` for stdout).
    #[arg(long, value_name = "PATH")]
    json: Option<PathBuf>,
    /// Write the picture as SVG here.
    #[arg(long, value_name = "PATH")]
    svg: Option<PathBuf>,
    /// No text summary on stdout.
    #[arg(long)]
    quiet: bool,
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => {
            // --help and --version
            let _ = e.print();
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            // Usage errors as one line, like every other bad input.
            let text = e.to_string();
            let first = text
                .lines()
                .next()
                .unwrap_or("usage error")
                .trim_start_matches("error: ");
            eprintln!("chaingrasp: {first} (see chaingrasp --help)");
            return ExitCode::from(2);
        }
    };
    let result = match cli.command {
        Command::Inspect(a) => inspect(a),
        Command::Check(a) => check(a),
        Command::Analyze(a) => analyze_cmd(a),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("chaingrasp: {}", one_line(&format!("{e:#}")));
            ExitCode::from(2)
        }
    }
}

fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

fn load(args: &ModelArgs) -> Result<(PlanarModel, Configuration)> {
    let mut options = LoadOptions::default();
    for p in &args.package_paths {
        let (name, dir) = p
            .split_once('=')
            .ok_or_else(|| anyhow!("--package-path '{p}': expected NAME=DIR"))?;
        options
            .package_paths
            .insert(name.to_string(), PathBuf::from(dir));
    }
    let model = load_urdf(&args.model, &options)?;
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
    Ok((model, config))
}

fn torque_scale(text: &str) -> Result<TorqueScale> {
    if text == "auto" {
        return Ok(TorqueScale::Auto);
    }
    let v: f64 = text
        .parse()
        .map_err(|_| anyhow!("--torque-scale '{text}': expected 'auto' or a positive number"))?;
    Ok(TorqueScale::Fixed(v))
}

/// Writes `contents` to `path` through a temporary file in the same folder, so a failed run
/// never leaves a half-written file; `-` writes to stdout.
fn write_output(path: &Path, contents: &str) -> Result<()> {
    if path == Path::new("-") {
        std::io::stdout().write_all(contents.as_bytes())?;
        return Ok(());
    }
    let name = path
        .file_name()
        .ok_or_else(|| anyhow!("{}: not a file path", path.display()))?;
    let tmp = path.with_file_name(format!(
        ".{}.tmp{}",
        name.to_string_lossy(),
        std::process::id()
    ));
    std::fs::write(&tmp, contents).with_context(|| format!("{}: cannot write", path.display()))?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        anyhow!("{}: cannot write: {e}", path.display())
    })
}

fn json(value: &impl serde::Serialize) -> String {
    let mut s = serde_json::to_string_pretty(value).expect("reports serialize");
    s.push('\n');
    s
}

fn inspect(a: InspectArgs) -> Result<ExitCode> {
    let (model, config) = load(&a.model)?;
    let settings = AnalysisSettings::builder()
        .configuration(config)
        .spacing(a.model.spacing)
        .build()?;
    let (posed, boundary, space, _) = prepare(&model, &settings)?;
    let r = report::model_report(&posed, &boundary);
    let n = r.plane_normal;
    println!(
        "model {}: {} bodies, {} moving joints, wrench space dimension {}, plane normal ({}, {}, {})",
        r.name,
        r.bodies.len(),
        r.joints.len(),
        space.dim(),
        n[0],
        n[1],
        n[2]
    );
    println!(
        "boundary: {} points at spacing {:.4}",
        boundary.len(),
        boundary.spacing()
    );
    println!(
        "{:<16} {:<16} {:<16} {:>7} {:>7} {:>10}  reference",
        "body", "parent", "joint", "shapes", "points", "outline"
    );
    for b in &r.bodies {
        println!(
            "{:<16} {:<16} {:<16} {:>7} {:>7} {:>10.4}  ({:.4}, {:.4})",
            b.name,
            b.parent.as_deref().unwrap_or("-"),
            b.joint.as_deref().unwrap_or("-"),
            b.shapes,
            b.boundary_points,
            b.outline_length,
            b.reference[0],
            b.reference[1]
        );
    }
    for j in &r.joints {
        let limits = j
            .limits
            .map_or("none".to_string(), |[l, u]| format!("[{l}, {u}]"));
        println!(
            "joint {} ({}): {} -> {}, value {}, limits {}",
            j.name,
            j.kind,
            j.parent.as_deref().unwrap_or("world"),
            j.child,
            j.value,
            limits
        );
    }
    if let Some(path) = &a.json {
        write_output(path, &json(&r))?;
    }
    Ok(ExitCode::SUCCESS)
}

fn check(a: CheckArgs) -> Result<ExitCode> {
    let (model, config) = load(&a.model)?;
    let settings = AnalysisSettings::builder()
        .configuration(config)
        .spacing(a.model.spacing)
        .mu(a.wrench.mu)
        .torque_scale(torque_scale(&a.wrench.torque_scale)?)
        .build()?;
    let (posed, boundary, space, table) = prepare(&model, &settings)?;
    let mut grasp = Vec::new();
    for c in &a.contacts {
        let (body, index) = c
            .rsplit_once(':')
            .ok_or_else(|| anyhow!("--contact '{c}': expected BODY:INDEX"))?;
        let b = model
            .body_index(body)
            .or_else(|| {
                body.parse::<usize>()
                    .ok()
                    .filter(|&b| b < model.body_count())
            })
            .ok_or_else(|| anyhow!("--contact '{c}': no body '{body}'"))?;
        let k: usize = index
            .parse()
            .map_err(|_| anyhow!("--contact '{c}': index '{index}' is not a number"))?;
        let g = boundary.global_index(b, k).ok_or_else(|| {
            anyhow!(
                "--contact '{c}': body '{}' has {} boundary points (indices 0..{})",
                model.bodies()[b].name,
                boundary.body_range(b).len(),
                boundary.body_range(b).len()
            )
        })?;
        grasp.push(g);
    }
    let closure = ClosureSettings::default();
    let w = table.grasp_primitives(&grasp);
    let hull = hull_analysis(&w, table.dim(), &closure);
    let direction = hull.closest.map(|k| hull.facets[k].normal.clone());
    let lp = lp_analysis(&w, table.dim(), direction.as_deref(), &closure);
    let r = report::check_report(
        &posed,
        &boundary,
        &space,
        a.wrench.mu,
        &grasp,
        &hull,
        &lp,
        closure.tolerance(),
    );
    println!(
        "model {}: wrench space dimension {}, torque scale {:.6}, mu {}",
        model.name(),
        space.dim(),
        space.torque_scale(),
        a.wrench.mu
    );
    for c in &r.grasp.contacts {
        println!(
            "contact {}:{} at ({:.5}, {:.5}) normal ({:.4}, {:.4})",
            c.body, c.index, c.point[0], c.point[1], c.normal[0], c.normal[1]
        );
    }
    let fmt = |v: Option<f64>| v.map_or("-".to_string(), |x| format!("{x:.6}"));
    println!("{:<6} {:<10} {:>12}  detail", "method", "verdict", "value");
    println!(
        "{:<6} {:<10} {:>12}  distance to closest facet (Q when FC); {}; rank {}",
        "hull",
        r.grasp.hull.verdict,
        fmt(r.grasp.hull.quality),
        r.grasp.hull.detail,
        r.grasp.hull.rank
    );
    println!(
        "{:<6} {:<10} {:>12}  LP margin t* ({})",
        "lp",
        r.grasp.lp.verdict,
        fmt(r.grasp.lp.margin),
        r.grasp.lp.status
    );
    if let Some(q) = r.grasp.lp.ray_quality {
        println!(
            "{:<6} {:<10} {:>12}  LP ray quality along the closest facet's normal",
            "lp",
            "",
            format!("{q:.6}")
        );
    }
    if let Some(d) = r.grasp.lp.distance {
        println!(
            "{:<6} {:<10} {:>12}  QP distance of the wrench hull from the origin",
            "qp",
            "",
            format!("{d:.6}")
        );
    }
    println!(
        "hull and LP {}",
        if r.grasp.lp.agrees_with_hull {
            "agree"
        } else {
            "DISAGREE"
        }
    );
    if let Some(path) = &a.json {
        write_output(path, &json(&r))?;
    }
    Ok(ExitCode::SUCCESS)
}

fn analyze_cmd(a: AnalyzeArgs) -> Result<ExitCode> {
    let (model, config) = load(&a.model)?;
    let contacts = ContactSpec::parse(&a.contacts)?;
    let settings = AnalysisSettings::builder()
        .configuration(config)
        .spacing(a.model.spacing)
        .mu(a.wrench.mu)
        .torque_scale(torque_scale(&a.wrench.torque_scale)?)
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
        .build()?;
    let analysis = analyze(&model, &settings)?;
    let r = report::analysis_report(&analysis, &settings, true);
    if !a.quiet {
        print_summary(&model, &analysis, &settings, &r);
    }
    if let Some(path) = &a.json {
        write_output(path, &json(&r))?;
    }
    if let Some(path) = &a.svg {
        let picture = analysis.picture(settings.mu());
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
) {
    let ms = |d: std::time::Duration| d.as_secs_f64() * 1e3;
    println!(
        "model {}: {} bodies, {} moving joints, wrench space dimension {}, {} boundary points (spacing {:.4})",
        model.name(),
        model.body_count(),
        model.joints().len(),
        a.space.dim(),
        a.boundary.len(),
        a.boundary.spacing()
    );
    println!(
        "settings: mu {}, torque scale {:.6}, rule {}, q_min = {}·Q, search {}, seed {}, contacts {}",
        settings.mu(),
        a.space.torque_scale(),
        settings.rule().label(),
        settings.min_quality_ratio(),
        r.settings.search.unwrap_or("paper"),
        settings.search().seed,
        a.plan.total_contacts()
    );
    if !a.search.found {
        println!(
            "synthesis: no force-closure grasp within {} iterations ({:.1} ms)",
            a.search.iterations,
            ms(a.timings.synthesis)
        );
        return;
    }
    let q = a.search.hull.quality.unwrap_or(0.0);
    println!(
        "synthesis: force-closure after {} iterations in {:.2} ms; Q = {:.6} (hull, {} facets); LP {} (margin {:.3e}, ray quality {})",
        a.search.iterations,
        ms(a.timings.synthesis),
        q,
        a.search.hull.facets.len(),
        r.grasp.lp.verdict,
        a.lp.verdict.margin.unwrap_or(f64::NAN),
        a.lp.ray_quality.map_or("-".into(), |v| format!("{v:.6}"))
    );
    println!(
        "{:<8} {:<16} {:>6} {:>22} {:>8} {:>11}",
        "contact", "body", "index", "point", "region", "arc length"
    );
    for (k, (c, reg)) in r.grasp.contacts.iter().zip(&a.regions).enumerate() {
        println!(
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
        println!(
            "verify: {} sampled grasps, {} force-closure with quality >= q_min = {:.6}, {} violations (lowest sampled quality {:.6})",
            v.samples,
            v.samples - v.violations,
            a.min_quality.unwrap_or(0.0),
            v.violations,
            v.min_quality
        );
    }
    let t = &a.timings;
    println!(
        "times: load {:.2} ms, synthesis {:.2} ms, icr {:.2} ms, lp {:.2} ms, verify {:.2} ms",
        ms(t.setup),
        ms(t.synthesis),
        ms(t.icr),
        ms(t.lp),
        ms(t.verify)
    );
}
