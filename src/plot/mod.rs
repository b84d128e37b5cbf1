//! Plots of experiment results: the `summary.svg` of every experiment folder and the plot of two
//! columns of a results file, as SVG text. Medians with min–max bands, one series per model (or
//! per value of another column), drawn with plotters' SVG backend.
//!
//! Only the results CSV is read, not the library's row type: a results file of another version
//! plots as long as it has the columns asked for. Three steps, one file each: [`ResultsTable`]
//! holds the file as text cells (`table.rs`), a figure model computes the medians, axes and
//! legend (`figure.rs`), and the drawing turns that into SVG (`draw.rs`). Nothing here touches the
//! file system: the caller reads the CSV and writes the SVG.

mod draw;
mod figure;
mod table;

pub use table::ResultsTable;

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
    draw::render(&figure::summary_figure(table, title)?)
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
