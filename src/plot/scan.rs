//! Results read row by row, as many times as a figure needs, without keeping them: a results
//! file of any length is summarized in the memory of its distinct values and plotted numbers.

use super::table::{header_names, joint_values, scale, Column, ResultsTable};
use super::PlotError;
use std::io::{Read, Seek, SeekFrom};

/// Rows of a results file that can be read again from the start.
pub(super) trait Rows {
    /// Where the rows come from (a path), for messages and captions.
    fn source(&self) -> &str;
    /// The column names; none for an empty file.
    fn headers(&self) -> &[String];
    /// Calls `f` with the cells of each row that has one cell per column, in file order.
    fn scan(&mut self, f: &mut dyn FnMut(&[&str])) -> Result<(), PlotError>;
}

impl Rows for &ResultsTable {
    fn source(&self) -> &str {
        &self.source
    }

    fn headers(&self) -> &[String] {
        &self.headers
    }

    fn scan(&mut self, f: &mut dyn FnMut(&[&str])) -> Result<(), PlotError> {
        let mut cells: Vec<&str> = Vec::new();
        for r in &self.rows {
            cells.clear();
            cells.extend(r.iter().map(String::as_str));
            f(&cells);
        }
        Ok(())
    }
}

/// A results CSV read from `R`, rewound for each scan; it reads as [`ResultsTable::parse`] does
/// (short rows left out, an empty text a table without columns).
pub(super) struct CsvRows<R> {
    source: String,
    headers: Vec<String>,
    reader: R,
}

fn bad(source: &str) -> impl Fn(csv::Error) -> PlotError + '_ {
    move |e| PlotError::new(format!("{source}: cannot read: {e}"))
}

impl<R: Read + Seek> CsvRows<R> {
    /// Reads the header line of `reader`; `source` names it in messages.
    pub(super) fn new(mut reader: R, source: &str) -> Result<CsvRows<R>, PlotError> {
        let headers = header_names(csv_reader(&mut reader).headers().map_err(bad(source))?);
        Ok(CsvRows {
            source: source.to_string(),
            headers,
            reader,
        })
    }
}

fn csv_reader<R: Read>(reader: R) -> csv::Reader<R> {
    csv::ReaderBuilder::new().flexible(true).from_reader(reader)
}

impl<R: Read + Seek> Rows for CsvRows<R> {
    fn source(&self) -> &str {
        &self.source
    }

    fn headers(&self) -> &[String] {
        &self.headers
    }

    fn scan(&mut self, f: &mut dyn FnMut(&[&str])) -> Result<(), PlotError> {
        self.reader
            .seek(SeekFrom::Start(0))
            .map_err(|e| PlotError::new(format!("{}: cannot read: {e}", self.source)))?;
        let mut reader = csv_reader(&mut self.reader);
        let mut record = csv::StringRecord::new();
        while reader.read_record(&mut record).map_err(bad(&self.source))? {
            if record.len() == self.headers.len() {
                let cells: Vec<&str> = record.iter().collect();
                f(&cells);
            }
        }
        Ok(())
    }
}

/// Where the cells of a row are found: the column of `joints`, for the joint columns.
#[derive(Clone, Copy, Debug)]
pub(super) struct Cells {
    pub(super) joints: Option<usize>,
}

impl Cells {
    /// The cell of `row` in `col`; `None` when empty (as [`ResultsTable`]'s cells).
    pub(super) fn cell<'a>(&self, row: &[&'a str], col: &Column) -> Option<&'a str> {
        let text = match col {
            Column::Plain(i, _) => row[*i],
            Column::Joint(name) => joint_values(row[self.joints?]).find(|(n, _)| n == name)?.1,
        };
        let text = text.trim();
        (!text.is_empty()).then_some(text)
    }

    /// The cell as a finite number, in the column's plotted unit.
    pub(super) fn number(&self, row: &[&str], col: &Column) -> Option<f64> {
        let v: f64 = self.cell(row, col)?.parse().ok()?;
        v.is_finite().then(|| v * scale(col.name()))
    }
}
