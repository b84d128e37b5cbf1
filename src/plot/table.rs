//! A results file as text cells, and its columns.

use super::PlotError;
use std::collections::BTreeSet;

/// A results file (`results.csv` of an experiment or of a merge) as text cells.
#[derive(Clone, Debug)]
pub struct ResultsTable {
    /// Where the text came from (a path), for messages and captions.
    pub(super) source: String,
    pub(super) headers: Vec<String>,
    pub(super) rows: Vec<Vec<String>>,
    /// Joint names in the `joints` column (`name=value;...`), in order of first appearance.
    pub(super) joints: Vec<String>,
}

/// A column of the table, or one joint's value inside `joints`.
#[derive(Clone, Debug, PartialEq)]
pub(super) enum Column {
    Plain(usize, String),
    Joint(String),
}

impl Column {
    pub(super) fn name(&self) -> &str {
        match self {
            Column::Plain(_, n) | Column::Joint(n) => n,
        }
    }
}

impl ResultsTable {
    /// Parses the text of a results CSV; `source` names it in messages (a path). A short row is
    /// the torn last line of an experiment still writing and is left out; an empty text (a shard
    /// with no runs) is a table with no columns.
    pub fn parse(csv_text: &[u8], source: &str) -> Result<ResultsTable, PlotError> {
        let bad = |e: csv::Error| PlotError::new(format!("{source}: cannot read: {e}"));
        let mut reader = csv::ReaderBuilder::new()
            .flexible(true)
            .from_reader(csv_text);
        let headers = header_names(reader.headers().map_err(bad)?);
        let mut rows = Vec::new();
        for record in reader.records() {
            let record = record.map_err(bad)?;
            if record.len() == headers.len() {
                rows.push(record.iter().map(str::to_string).collect());
            }
        }
        let mut table = ResultsTable {
            source: source.to_string(),
            headers,
            rows,
            joints: vec![],
        };
        if let Some(j) = table.index("joints") {
            let mut seen = BTreeSet::new();
            for r in &table.rows {
                for (name, _) in joint_values(&r[j]) {
                    if seen.insert(name.to_string()) {
                        table.joints.push(name.to_string());
                    }
                }
            }
        }
        Ok(table)
    }

    /// Whether the table has no columns (an empty file).
    pub fn is_empty(&self) -> bool {
        self.headers.is_empty()
    }

    pub(super) fn index(&self, name: &str) -> Option<usize> {
        self.headers.iter().position(|h| h == name)
    }

    /// The column called `name`: a header, else a joint name.
    pub(super) fn column(&self, name: &str) -> Result<Column, PlotError> {
        column(&self.source, &self.headers, &self.joints, name)
    }

    /// The cell of `row` in `col`; `None` when empty.
    pub(super) fn cell<'a>(&'a self, row: &'a [String], col: &Column) -> Option<&'a str> {
        let text = match col {
            Column::Plain(i, _) => row[*i].as_str(),
            Column::Joint(name) => {
                let j = self.index("joints")?;
                joint_values(&row[j]).find(|(n, _)| n == name)?.1
            }
        };
        let text = text.trim();
        (!text.is_empty()).then_some(text)
    }

    pub(super) fn number(&self, row: &[String], col: &Column) -> Option<f64> {
        let v: f64 = self.cell(row, col)?.parse().ok()?;
        v.is_finite().then(|| v * scale(col.name()))
    }

    /// The rows that are not failed runs (`status` `error`).
    pub(super) fn usable(&self) -> Vec<&[String]> {
        let status = self.index("status");
        self.rows
            .iter()
            .filter(|r| status.is_none_or(|s| r[s] != "error"))
            .map(Vec::as_slice)
            .collect()
    }

    /// The distinct non-empty values of `col` in `rows`, in order of first appearance.
    pub(super) fn distinct(&self, rows: &[&[String]], col: &Column) -> Vec<String> {
        let mut seen = BTreeSet::new();
        rows.iter()
            .filter_map(|r| self.cell(r, col))
            .filter(|v| seen.insert(v.to_string()))
            .map(str::to_string)
            .collect()
    }
}

/// The column called `name` of a results file from `source` with these headers and joint names:
/// a header, else a joint name.
pub(super) fn column(
    source: &str,
    headers: &[String],
    joints: &[String],
    name: &str,
) -> Result<Column, PlotError> {
    if let Some(i) = headers.iter().position(|h| h == name) {
        return Ok(Column::Plain(i, name.to_string()));
    }
    if joints.iter().any(|j| j == name) {
        return Ok(Column::Joint(name.to_string()));
    }
    let joints = if joints.is_empty() {
        String::new()
    } else {
        format!("; joints: {}", joints.join(", "))
    };
    Err(PlotError::new(format!(
        "{source}: no column '{name}' (columns: {}{joints})",
        headers.join(", ")
    )))
}

/// `name=value` pairs of a `joints` cell (`;`-separated).
/// A CSV header line's column names; none for an empty line (csv reads it as one empty name).
pub(super) fn header_names(record: &csv::StringRecord) -> Vec<String> {
    let names: Vec<String> = record.iter().map(str::to_string).collect();
    if names.iter().all(String::is_empty) {
        vec![]
    } else {
        names
    }
}

pub(super) fn joint_values(cell: &str) -> impl Iterator<Item = (&str, &str)> {
    cell.split(';')
        .filter_map(|p| p.split_once('='))
        .map(|(n, v)| (n.trim(), v.trim()))
}

/// Shares of a whole (`*_fraction` columns) are drawn in percent.
pub(super) fn scale(column: &str) -> f64 {
    if column.ends_with("_fraction") {
        100.0
    } else {
        1.0
    }
}
