//! Plots of experiment results: the `summary.svg` of every experiment folder and the plot of two
//! columns of a results file, as SVG text. Medians with min–max bands, one series per model (or
//! per value of another column), drawn with plotters' SVG backend.
//!
//! Only the results CSV is read, not the library's row type: a results file of another version
//! plots as long as it has the columns asked for. Three steps: [`ResultsTable`] holds the file as
//! text cells (`table.rs`), or the rows are read again from the file for each step of the
//! summary without being kept (`scan.rs`, for experiments of any size); a figure model computes
//! the medians, axes and legend (`figure.rs`); and the drawing turns that into SVG, as one text
//! or written out element by element (`draw.rs`). Nothing here touches the file system: the
//! caller reads the CSV and writes the SVG.

mod draw;
mod figure;
mod scan;
mod table;

pub use table::ResultsTable;

use std::io::{Read, Seek, Write};

/// Why a plot was not drawn: a results file that cannot be parsed, a column it does not have or
/// that is not numeric, or the drawing itself. The message names the results file.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct PlotError(String);

impl PlotError {
    pub(crate) fn new(message: impl Into<String>) -> PlotError {
        PlotError(message.into())
    }
}

/// The `summary.svg` of an experiment titled `title` (its name) whose results are `table`: for
/// each swept setting, Q above the weakest region's size, one series per model.
pub fn summary_svg(table: &ResultsTable, title: &str) -> Result<String, PlotError> {
    let mut rows = table;
    draw::render(&figure::summary_figure(&mut rows, title)?)
}

/// [`summary_svg`] of the results CSV that `csv` reads (as [`ResultsTable::parse`] would parse
/// it; `source` names it), written to `out` as it is drawn: the same text, in memory that grows
/// with the distinct settings and the plotted values rather than with the file. `csv` is read
/// three times from its start; a failure to write to `out` is an error.
pub fn write_summary_svg<R: Read + Seek>(
    csv: R,
    source: &str,
    title: &str,
    out: &mut dyn Write,
) -> Result<(), PlotError> {
    let mut rows = scan::CsvRows::new(csv, source)?;
    draw::render_to(&figure::summary_figure(&mut rows, title)?, out)
}

/// The plot of column `y` against column `x` of `table`, one series per value of column
/// `group`; a joint name stands for that joint's value in `joints`. The caption names the table's
/// source.
pub fn columns_svg(
    table: &ResultsTable,
    x: &str,
    y: &str,
    group: &str,
) -> Result<String, PlotError> {
    draw::render(&figure::columns_figure(table, x, y, group)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    const HEADER: &str = "run,model,joints,mu,seed,contacts,rule,min_quality_ratio,status,quality,icr_min_fraction\n";

    /// The summary drawn from a table in memory and streamed from the text, which must agree.
    fn both(csv: &str) -> (String, String) {
        let table = ResultsTable::parse(csv.as_bytes(), "results.csv").unwrap();
        let held = summary_svg(&table, "t").unwrap();
        let mut streamed = Vec::new();
        write_summary_svg(
            std::io::Cursor::new(csv.as_bytes()),
            "results.csv",
            "t",
            &mut streamed,
        )
        .unwrap();
        (held, String::from_utf8(streamed).unwrap())
    }

    #[test]
    fn the_streamed_summary_is_the_summary() {
        let mut swept = String::from(HEADER);
        for k in 0..40 {
            let status = ["fc", "no_fc", "error", "fc"][k % 4];
            let rule = ["primitive", "contact"][k % 2];
            swept.push_str(&format!(
                "{k},{},a={};b=0.5,{},{},auto,{rule},1.0,{status},{},{}\n",
                ["m/one.urdf", "m/two.urdf"][k / 20],
                k % 3,
                [0.3, 0.5][k % 5 % 2],
                k % 7,
                0.01 * (k as f64 + 1.0) * (k % 6 + 1) as f64,
                0.02 * (k % 9) as f64
            ));
        }
        swept.push_str("40,m/one.urdf,a=1,0.3,1,auto\n");
        let mut seeds = String::from(HEADER);
        for k in 0..25 {
            seeds.push_str(&format!(
                "{k},m.urdf,,0.5,{k},auto,primitive,1.0,fc,{},\n",
                1.0 / (k as f64 + 2.0)
            ));
        }
        for csv in [swept.as_str(), seeds.as_str(), HEADER, ""] {
            let (held, streamed) = both(csv);
            assert_eq!(held, streamed, "{csv}");
        }
    }

    #[test]
    fn a_missing_column_is_the_same_error_either_way() {
        let csv = "run,model,status\n0,m,fc\n";
        let table = ResultsTable::parse(csv.as_bytes(), "r.csv").unwrap();
        let held = summary_svg(&table, "t").unwrap_err();
        let streamed = write_summary_svg(
            std::io::Cursor::new(csv.as_bytes()),
            "r.csv",
            "t",
            &mut Vec::new(),
        )
        .unwrap_err();
        assert_eq!(held, streamed);
    }
}
