//! The `chaingrasp` command line: parses arguments into validated settings once, runs the
//! library, writes outputs atomically, and maps outcomes to exit codes
//! (0 done, 1 no force-closure grasp found, 2 bad input or usage).
#![forbid(unsafe_code)]

#[macro_use]
mod common;
mod analyze;
mod check;
mod crosscheck;
mod experiment;
mod generate;
mod inspect;
mod page;
mod page3d;
mod plot;
mod view;

use clap::{Parser, Subcommand};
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
    Inspect(inspect::InspectArgs),
    /// Decide force closure of a given grasp by hull and by LP, side by side.
    Check(check::CheckArgs),
    /// Find a force-closure grasp (Algorithm 1) and its independent contact regions (Algorithm 2).
    Analyze(analyze::AnalyzeArgs),
    /// Run a YAML experiment: the cartesian product of models, joint grids and settings.
    Experiment(experiment::ExperimentArgs),
    /// Join the output folders of experiment shards into one.
    Merge(experiment::MergeArgs),
    /// Plot two columns of an experiment's results.csv, one series per model (or --group).
    Plot(plot::PlotArgs),
    /// Decide random grasps by hull and by LP and compare the verdicts.
    Crosscheck(crosscheck::CrosscheckArgs),
    /// Write a generated model (the peer's box chain) as URDF.
    Generate(generate::GenerateArgs),
    /// Serve a live page of the model in the browser: joints, settings, picture and regions.
    View(view::ViewArgs),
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
            eprintln!("chaingrasp: {}", common::usage_line(&e));
            return ExitCode::from(2);
        }
    };
    let result = match cli.command {
        Command::Inspect(a) => inspect::inspect(a),
        Command::Check(a) => check::check(a),
        Command::Analyze(a) => analyze::run(a),
        Command::Experiment(a) => experiment::run(a),
        Command::Merge(a) => experiment::merge(a),
        Command::Plot(a) => plot::run(a),
        Command::Crosscheck(a) => crosscheck::run(a),
        Command::Generate(a) => generate::run(a),
        Command::View(a) => view::run(a),
    };
    match result {
        Ok(code) => {
            common::print_warnings();
            code
        }
        Err(e) if common::is_broken_pipe(&e) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("chaingrasp: {}", common::one_line(&format!("{e:#}")));
            ExitCode::from(2)
        }
    }
}
