//! `chaingrasp plot` and the `summary.svg` of every experiment folder: the library's plots
//! ([`chaingrasp::plot`]) of a results file read here, written where asked.

use crate::common::{write_output, write_output_with};
use anyhow::{anyhow, Result};
use chaingrasp::plot::{columns_svg, write_summary_svg};
use chaingrasp::ResultsTable;
use clap::Args;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Args)]
pub(crate) struct PlotArgs {
    /// A results file: `results.csv` of an experiment or of a merge.
    csv: PathBuf,
    /// The column along x; a joint name stands for that joint's value in `joints`.
    #[arg(long, value_name = "COLUMN")]
    x: String,
    /// The column along y (numbers).
    #[arg(long, value_name = "COLUMN")]
    y: String,
    /// One series per value of this column.
    #[arg(long, value_name = "COLUMN", default_value = "model")]
    group: String,
    /// Where to write the SVG (`-`: stdout) [default: plot-Y-vs-X.svg beside the CSV].
    #[arg(short = 'o', long = "output", value_name = "FILE.svg")]
    output: Option<PathBuf>,
}

/// The results file at `path`, parsed.
fn read_table(path: &Path) -> Result<ResultsTable> {
    let text = std::fs::read(path).map_err(|e| anyhow!("{}: cannot read: {e}", path.display()))?;
    Ok(ResultsTable::parse(&text, &path.display().to_string())?)
}

/// Writes `summary.svg` beside `results.csv` in an experiment output folder, reading the rows
/// from the file and writing the picture as it is drawn: neither is held in memory.
pub(crate) fn write_summary(dir: &Path, title: &str) -> Result<()> {
    let csv = dir.join("results.csv");
    let f =
        std::fs::File::open(&csv).map_err(|e| anyhow!("{}: cannot read: {e}", csv.display()))?;
    let source = csv.display().to_string();
    write_output_with(&dir.join("summary.svg"), |out| {
        Ok(write_summary_svg(
            std::io::BufReader::new(f),
            &source,
            title,
            out,
        )?)
    })
}

/// A file-name-safe version of a column name.
fn file_part(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

pub(crate) fn run(a: PlotArgs) -> Result<ExitCode> {
    let t = read_table(&a.csv)?;
    let svg = columns_svg(&t, &a.x, &a.y, &a.group)?;
    let path = a.output.unwrap_or_else(|| {
        a.csv.parent().unwrap_or(Path::new("")).join(format!(
            "plot-{}-vs-{}.svg",
            file_part(&a.y),
            file_part(&a.x)
        ))
    });
    write_output(&path, &svg)?;
    if path != Path::new("-") {
        say!("plot: {}", path.display());
    }
    Ok(ExitCode::SUCCESS)
}
