//! `chaingrasp plot` and the `summary.svg` of every experiment folder: medians with min–max bands
//! of results-file columns, one series per model (or per value of another column), drawn with
//! plotters' SVG backend.
//!
//! Only the results CSV is read (with the csv crate), not the library's row type: a results file
//! of another version plots as long as it has the columns asked for, and this module does not
//! depend on library internals.

use crate::common::{count, write_output};
use anyhow::{anyhow, bail, Result};
use clap::Args;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::collections::BTreeSet;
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

/// A results file as text cells.
struct Table {
    path: PathBuf,
    headers: Vec<String>,
    rows: Vec<Vec<String>>,
    /// Joint names in the `joints` column (`name=value;...`), in order of first appearance.
    joints: Vec<String>,
}

/// A column of the table, or one joint's value inside `joints`.
#[derive(Clone, Debug, PartialEq)]
enum Column {
    Plain(usize, String),
    Joint(String),
}

impl Column {
    fn name(&self) -> &str {
        match self {
            Column::Plain(_, n) | Column::Joint(n) => n,
        }
    }
}

impl Table {
    fn read(path: &Path) -> Result<Table> {
        let bad = |e: csv::Error| anyhow!("{}: cannot read: {e}", path.display());
        let mut reader = csv::ReaderBuilder::new()
            .flexible(true)
            .from_path(path)
            .map_err(bad)?;
        let headers: Vec<String> = reader
            .headers()
            .map_err(bad)?
            .iter()
            .map(str::to_string)
            .collect();
        // An empty file (a shard with no runs) has no header; a plot of it says "no runs".
        let headers = if headers.iter().all(String::is_empty) {
            vec![]
        } else {
            headers
        };
        let mut rows = Vec::new();
        for record in reader.records() {
            let record = record.map_err(bad)?;
            // A short row is the torn last line of an experiment still writing.
            if record.len() == headers.len() {
                rows.push(record.iter().map(str::to_string).collect());
            }
        }
        let mut table = Table {
            path: path.to_path_buf(),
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

    fn index(&self, name: &str) -> Option<usize> {
        self.headers.iter().position(|h| h == name)
    }

    /// The column called `name`: a header, else a joint name.
    fn column(&self, name: &str) -> Result<Column> {
        if let Some(i) = self.index(name) {
            return Ok(Column::Plain(i, name.to_string()));
        }
        if self.joints.iter().any(|j| j == name) {
            return Ok(Column::Joint(name.to_string()));
        }
        let joints = if self.joints.is_empty() {
            String::new()
        } else {
            format!("; joints: {}", self.joints.join(", "))
        };
        bail!(
            "{}: no column '{name}' (columns: {}{joints})",
            self.path.display(),
            self.headers.join(", ")
        )
    }

    /// The cell of `row` in `col`; `None` when empty.
    fn cell<'a>(&'a self, row: &'a [String], col: &Column) -> Option<&'a str> {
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

    fn number(&self, row: &[String], col: &Column) -> Option<f64> {
        let v: f64 = self.cell(row, col)?.parse().ok()?;
        v.is_finite().then(|| v * scale(col.name()))
    }

    /// The rows that are not failed runs (`status` `error`).
    fn usable(&self) -> Vec<&[String]> {
        let status = self.index("status");
        self.rows
            .iter()
            .filter(|r| status.is_none_or(|s| r[s] != "error"))
            .map(Vec::as_slice)
            .collect()
    }

    /// The distinct non-empty values of `col` in `rows`, in order of first appearance.
    fn distinct(&self, rows: &[&[String]], col: &Column) -> Vec<String> {
        let mut seen = BTreeSet::new();
        rows.iter()
            .filter_map(|r| self.cell(r, col))
            .filter(|v| seen.insert(v.to_string()))
            .map(str::to_string)
            .collect()
    }
}

/// `name=value` pairs of a `joints` cell (`;`-separated).
fn joint_values(cell: &str) -> impl Iterator<Item = (&str, &str)> {
    cell.split(';')
        .filter_map(|p| p.split_once('='))
        .map(|(n, v)| (n.trim(), v.trim()))
}

/// Shares of a whole (`*_fraction` columns) are drawn in percent.
fn scale(column: &str) -> f64 {
    if column.ends_with("_fraction") {
        100.0
    } else {
        1.0
    }
}

/// The axis label of a column, with its unit.
fn label(col: &Column) -> String {
    let name = match col {
        Column::Joint(n) => return format!("joint {n} (rad, or m for a slider)"),
        Column::Plain(_, n) => n.as_str(),
    };
    match name {
        "quality" => "Q (unit-free)".into(),
        "mu" => "μ (friction coefficient)".into(),
        "min_quality_ratio" => "R = q_min / Q".into(),
        "icr_min_fraction" => "weakest region (% of its body's boundary)".into(),
        "icr_min_points" => "weakest region (boundary points)".into(),
        "icr_points" => "all regions (boundary points)".into(),
        "iterations" => "grasps tried".into(),
        "synthesis_ms" => "Algorithm 1 time (ms)".into(),
        "icr_ms" => "Algorithm 2 time (ms)".into(),
        "improve" => "improvement tries".into(),
        n if n.ends_with("_ms") => format!("{n} (ms)"),
        n if n.ends_with("_fraction") => format!("{n} (%)"),
        n => n.into(),
    }
}

/// Model paths as written in the experiment shortened to their file stems when those are unique.
fn display_names(models: &[String]) -> Vec<String> {
    let stems: Vec<String> = models
        .iter()
        .map(|m| {
            Path::new(m)
                .file_stem()
                .map_or_else(|| m.clone(), |s| s.to_string_lossy().into_owned())
        })
        .collect();
    if stems.iter().collect::<BTreeSet<_>>().len() == stems.len() {
        stems
    } else {
        models.to_vec()
    }
}

/// Legend labels; a group with nothing drawn says so, rather than showing a colour found nowhere.
fn legend(names: Vec<String>, panels: &[Panel], note: &str) -> Vec<String> {
    let drawn: BTreeSet<usize> = panels
        .iter()
        .flat_map(|p| p.series.iter().map(|s| s.key))
        .collect();
    names
        .into_iter()
        .enumerate()
        .map(|(k, n)| {
            if drawn.contains(&k) {
                n
            } else {
                format!("{n} ({note})")
            }
        })
        .collect()
}

/// Numbers, or categories drawn at 0, 1, 2, ...
#[derive(Clone, Debug)]
enum Axis {
    Numbers,
    Categories(Vec<String>),
}

/// The median and the extremes of the values at one x.
#[derive(Clone, Copy, Debug)]
struct Point {
    x: f64,
    median: f64,
    min: f64,
    max: f64,
}

struct Series {
    /// Index into the legend (and the palette).
    key: usize,
    points: Vec<Point>,
}

struct Panel {
    x_label: String,
    y_label: String,
    axis: Axis,
    /// The x values that occur, sorted (the ticks when they are few).
    xs: Vec<f64>,
    series: Vec<Series>,
}

struct Figure {
    title: String,
    panels: Vec<Panel>,
    columns: usize,
    legend_title: String,
    legend: Vec<String>,
    caption: Vec<String>,
}

fn median(sorted: &[f64]) -> f64 {
    let n = sorted.len();
    if n % 2 == 1 {
        sorted[n / 2]
    } else {
        0.5 * (sorted[n / 2 - 1] + sorted[n / 2])
    }
}

/// One panel: for each group, the median, minimum and maximum of `y` at each `x`; rows with a
/// missing or non-numeric value are skipped.
fn panel(
    t: &Table,
    rows: &[&[String]],
    x: &Column,
    y: &Column,
    group_of: &dyn Fn(&[String]) -> Option<usize>,
    groups: usize,
) -> Panel {
    let values = t.distinct(rows, x);
    let numeric = values
        .iter()
        .all(|v| v.parse::<f64>().is_ok_and(f64::is_finite));
    let axis = if numeric {
        Axis::Numbers
    } else {
        Axis::Categories(values.clone())
    };
    let x_of = |r: &[String]| -> Option<f64> {
        match &axis {
            Axis::Numbers => t.number(r, x),
            Axis::Categories(c) => {
                let v = t.cell(r, x)?;
                c.iter().position(|c| c == v).map(|i| i as f64)
            }
        }
    };
    let mut triples: Vec<(usize, f64, f64)> = rows
        .iter()
        .filter_map(|r| Some((group_of(r)?, x_of(r)?, t.number(r, y)?)))
        .collect();
    triples.sort_by(|a, b| {
        a.0.cmp(&b.0)
            .then(a.1.total_cmp(&b.1))
            .then(a.2.total_cmp(&b.2))
    });
    let mut series: Vec<Series> = Vec::new();
    let mut k = 0;
    while k < triples.len() {
        let (g, xv, _) = triples[k];
        let end = k + triples[k..]
            .iter()
            .take_while(|&&(g2, x2, _)| g2 == g && x2 == xv)
            .count();
        let ys: Vec<f64> = triples[k..end].iter().map(|t| t.2).collect();
        let point = Point {
            x: xv,
            median: median(&ys),
            min: ys[0],
            max: ys[ys.len() - 1],
        };
        match series.last_mut() {
            Some(s) if s.key == g => s.points.push(point),
            _ => series.push(Series {
                key: g,
                points: vec![point],
            }),
        }
        k = end;
    }
    // Series side by side at each category, so that they do not hide one another.
    if let Axis::Categories(_) = axis {
        let width = (0.5 / groups.max(1) as f64).min(0.08);
        for s in &mut series {
            let offset = (s.key as f64 - (groups as f64 - 1.0) / 2.0) * width;
            for p in &mut s.points {
                p.x += offset;
            }
        }
    }
    let mut xs: Vec<f64> = match &axis {
        Axis::Numbers => values
            .iter()
            .filter_map(|v| v.parse::<f64>().ok())
            .map(|v| v * scale(x.name()))
            .collect(),
        Axis::Categories(c) => (0..c.len()).map(|i| i as f64).collect(),
    };
    xs.sort_by(f64::total_cmp);
    xs.dedup();
    Panel {
        x_label: label(x),
        y_label: label(y),
        axis,
        xs,
        series,
    }
}

/// About five round ticks covering `lo..hi`.
fn nice_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let raw = (hi - lo) / 5.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

/// A tick value with at most six significant digits and no trailing zeros.
fn short(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return "0".into();
    }
    let digits = (5 - v.abs().log10().floor() as i32).clamp(0, 10) as usize;
    let s = format!("{v:.digits$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        &s
    };
    if s == "-0" {
        "0".into()
    } else {
        s.to_string()
    }
}

/// The x axis: categories at their indices; numbers padded, with the values themselves as ticks
/// when they are few and not crowded.
fn x_axis(p: &Panel) -> Ticked {
    let linear = |lo: f64, hi: f64, ticks: Vec<f64>| Ticked {
        lo,
        hi,
        ticks,
        log: false,
    };
    match &p.axis {
        Axis::Categories(c) => linear(-0.5, c.len() as f64 - 0.5, p.xs.clone()),
        Axis::Numbers => {
            let (lo, hi) = match (p.xs.first(), p.xs.last()) {
                (Some(&lo), Some(&hi)) => (lo, hi),
                _ => (0.0, 1.0),
            };
            let span = hi - lo;
            let pad = if span > 0.0 {
                0.06 * span
            } else {
                (0.1 * lo.abs()).max(0.5)
            };
            let crowded = p.xs.windows(2).any(|w| w[1] - w[0] < span / 12.0);
            let ticks = if !p.xs.is_empty() && p.xs.len() <= 8 && !crowded {
                p.xs.clone()
            } else {
                nice_ticks(lo - pad, hi + pad)
            };
            linear(lo - pad, hi + pad, ticks)
        }
    }
}

/// The y axis: from zero when nothing is negative, and logarithmic when the values span more
/// than a factor of 50 (Q of different models differs by orders of magnitude; on a linear axis
/// the small ones would lie flat on zero).
fn y_axis(p: &Panel) -> Ticked {
    let all = p.series.iter().flat_map(|s| &s.points);
    let (lo, hi) = all.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), q| {
        (lo.min(q.min), hi.max(q.max))
    });
    let (lo, hi) = if lo.is_finite() { (lo, hi) } else { (0.0, 1.0) };
    if lo > 0.0 && hi / lo > 50.0 {
        let (lo, hi) = (lo / 1.25, hi * 1.25);
        return Ticked {
            lo,
            hi,
            ticks: log_ticks(lo, hi),
            log: true,
        };
    }
    let span = if hi > lo { hi - lo } else { hi.abs().max(1.0) };
    let lo = if lo >= 0.0 { 0.0 } else { lo - 0.05 * span };
    let hi = hi + 0.08 * span;
    Ticked {
        lo,
        hi,
        ticks: nice_ticks(lo, hi),
        log: false,
    }
}

/// Powers of ten in `lo..=hi`, and 2 and 5 times them when there would be fewer than three.
fn log_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let (first, last) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
    let ticks = |steps: &[f64]| -> Vec<f64> {
        (first..=last)
            .flat_map(|e| steps.iter().map(move |m| m * 10f64.powi(e)))
            .filter(|v| (lo..=hi).contains(v))
            .collect()
    };
    let powers = ticks(&[1.0]);
    if powers.len() >= 3 {
        powers
    } else {
        ticks(&[1.0, 2.0, 5.0])
    }
}

/// Okabe–Ito colours (safe for colour-blind readers) without black, which the axes use.
const PALETTE: [RGBColor; 7] = [
    RGBColor(0x00, 0x72, 0xB2),
    RGBColor(0xD5, 0x5E, 0x00),
    RGBColor(0x00, 0x9E, 0x73),
    RGBColor(0xCC, 0x79, 0xA7),
    RGBColor(0xE6, 0x9F, 0x00),
    RGBColor(0x56, 0xB4, 0xE9),
    RGBColor(0x88, 0x22, 0x55),
];

fn color(key: usize) -> RGBColor {
    PALETTE[key % PALETTE.len()]
}

const FONT: &str = "sans-serif";
const PANEL_W: u32 = 420;
const PANEL_H: u32 = 310;
const TITLE_H: u32 = 44;
const CAPTION_LINE_H: u32 = 20;

/// A linear axis whose ticks are given: plotters' own key points cannot be the swept values.
struct Ticked {
    lo: f64,
    hi: f64,
    ticks: Vec<f64>,
    log: bool,
}

impl Ranged for Ticked {
    type FormatOption = plotters::coord::ranged1d::DefaultFormatting;
    type ValueType = f64;

    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        let r = if self.log {
            (v.ln() - self.lo.ln()) / (self.hi.ln() - self.lo.ln())
        } else {
            (v - self.lo) / (self.hi - self.lo)
        };
        limit.0 + (r * f64::from(limit.1 - limit.0)).round() as i32
    }

    fn key_points<H: plotters::coord::ranged1d::KeyPointHint>(&self, hint: H) -> Vec<f64> {
        // Bold grid lines only: the light ones would repeat them.
        if hint.weight().allow_light_points() {
            vec![]
        } else {
            self.ticks.clone()
        }
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.lo..self.hi
    }
}

fn draw_err(e: impl std::fmt::Display) -> anyhow::Error {
    anyhow!("cannot draw the plot: {e}")
}

fn draw_panel<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, p: &Panel) -> Result<()> {
    let (x, y) = (x_axis(p), y_axis(p));
    let (x0, x1) = (x.lo, x.hi);
    let (y0, y1) = (y.lo, y.hi);
    let y_label = if y.log {
        format!("{}, log scale", p.y_label)
    } else {
        p.y_label.clone()
    };
    let mut chart = ChartBuilder::on(area)
        .margin(14)
        .margin_right(22)
        .x_label_area_size(46)
        .y_label_area_size(70)
        .build_cartesian_2d(x, y)
        .map_err(draw_err)?;
    let categories = match &p.axis {
        Axis::Categories(c) => Some(c.clone()),
        Axis::Numbers => None,
    };
    let x_format = |v: &f64| match &categories {
        Some(c) => c
            .get(v.round().max(0.0) as usize)
            .cloned()
            .unwrap_or_default(),
        None => short(*v),
    };
    chart
        .configure_mesh()
        .x_desc(p.x_label.as_str())
        .y_desc(y_label.as_str())
        .x_label_formatter(&x_format)
        .y_label_formatter(&|v| short(*v))
        .bold_line_style(BLACK.mix(0.1))
        .light_line_style(TRANSPARENT)
        .axis_desc_style((FONT, 17))
        .label_style((FONT, 15))
        .draw()
        .map_err(draw_err)?;
    for s in &p.series {
        let c = color(s.key);
        let pts = &s.points;
        if matches!(p.axis, Axis::Categories(_)) || pts.len() == 1 {
            // Categories have no order to draw a band along, and one value has no band: a
            // whisker from minimum to maximum at each point.
            chart
                .draw_series(pts.iter().map(|q| {
                    PathElement::new(vec![(q.x, q.min), (q.x, q.max)], c.mix(0.6).stroke_width(2))
                }))
                .map_err(draw_err)?;
        } else {
            let band: Vec<(f64, f64)> = pts
                .iter()
                .map(|q| (q.x, q.max))
                .chain(pts.iter().rev().map(|q| (q.x, q.min)))
                .collect();
            chart
                .draw_series(std::iter::once(Polygon::new(band, c.mix(0.16).filled())))
                .map_err(draw_err)?;
            chart
                .draw_series(std::iter::once(PathElement::new(
                    pts.iter().map(|q| (q.x, q.median)).collect::<Vec<_>>(),
                    c.stroke_width(2),
                )))
                .map_err(draw_err)?;
        }
        chart
            .draw_series(
                pts.iter()
                    .map(|q| Circle::new((q.x, q.median), 3, c.filled())),
            )
            .map_err(draw_err)?;
    }
    if p.series.is_empty() {
        let grey = BLACK.mix(0.6);
        let style = TextStyle::from((FONT, 16).into_font())
            .color(&grey)
            .pos(Pos::new(HPos::Center, VPos::Center));
        chart
            .plotting_area()
            .draw(&Text::new(
                "no values to plot",
                (0.5 * (x0 + x1), 0.5 * (y0 + y1)),
                style,
            ))
            .map_err(draw_err)?;
    }
    Ok(())
}

/// Draws the figure: title, panels in a grid, a legend on the right, the caption below.
fn render(fig: &Figure) -> Result<String> {
    let columns = fig.columns.max(1);
    let rows = fig.panels.len().div_ceil(columns).max(1);
    let longest = fig
        .legend
        .iter()
        .chain(std::iter::once(&fig.legend_title))
        .map(|l| l.chars().count())
        .max()
        .unwrap_or(0);
    let legend_w = (60 + 8 * longest as u32).clamp(140, 360);
    let caption_h = CAPTION_LINE_H * fig.caption.len() as u32 + 12;
    // Room for the caption too (about 7 px a character at its size).
    let caption_w = fig
        .caption
        .iter()
        .map(|l| 32 + 7 * l.chars().count() as u32)
        .max()
        .unwrap_or(0);
    let width = (columns as u32 * PANEL_W + legend_w).max(caption_w);
    let height = TITLE_H + rows as u32 * PANEL_H + caption_h;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        let (top, rest) = root.split_vertically(TITLE_H);
        let (middle, bottom) = rest.split_vertically(rows as u32 * PANEL_H);
        let (grid, legend) = middle.split_horizontally(columns as u32 * PANEL_W);
        top.draw(&Text::new(
            fig.title.clone(),
            (width as i32 / 2, TITLE_H as i32 / 2 + 4),
            TextStyle::from((FONT, 22).into_font()).pos(Pos::new(HPos::Center, VPos::Center)),
        ))
        .map_err(draw_err)?;
        for (area, p) in grid.split_evenly((rows, columns)).iter().zip(&fig.panels) {
            draw_panel(area, p)?;
        }
        legend
            .draw(&Text::new(
                fig.legend_title.clone(),
                (12, 28),
                TextStyle::from((FONT, 18).into_font().style(FontStyle::Bold))
                    .pos(Pos::new(HPos::Left, VPos::Center)),
            ))
            .map_err(draw_err)?;
        for (k, name) in fig.legend.iter().enumerate() {
            let y = 56 + 26 * k as i32;
            let c = color(k);
            legend
                .draw(&Rectangle::new(
                    [(12, y - 7), (40, y + 7)],
                    c.mix(0.16).filled(),
                ))
                .map_err(draw_err)?;
            legend
                .draw(&PathElement::new(vec![(12, y), (40, y)], c.stroke_width(2)))
                .map_err(draw_err)?;
            legend
                .draw(&Circle::new((26, y), 3, c.filled()))
                .map_err(draw_err)?;
            legend
                .draw(&Text::new(
                    name.clone(),
                    (48, y),
                    TextStyle::from((FONT, 16).into_font()).pos(Pos::new(HPos::Left, VPos::Center)),
                ))
                .map_err(draw_err)?;
        }
        let grey = BLACK.mix(0.7);
        for (k, line) in fig.caption.iter().enumerate() {
            bottom
                .draw(&Text::new(
                    line.clone(),
                    (16, (CAPTION_LINE_H * k as u32) as i32 + 14),
                    TextStyle::from((FONT, 15).into_font())
                        .color(&grey)
                        .pos(Pos::new(HPos::Left, VPos::Center)),
                ))
                .map_err(draw_err)?;
        }
        root.present().map_err(draw_err)?;
    }
    Ok(svg)
}

/// The settings an experiment swept, as columns: each joint of `joints`, then the setting
/// columns (those before `status`, as a results file orders them) that take more than one value.
/// Seeds are what the medians run over; when nothing else varies, the seed is the x axis.
fn swept(t: &Table, rows: &[&[String]]) -> Vec<Column> {
    let end = t.index("status").unwrap_or(t.headers.len());
    let mut candidates: Vec<Column> = t.joints.iter().cloned().map(Column::Joint).collect();
    candidates.extend(
        t.headers[..end]
            .iter()
            .enumerate()
            .filter(|(_, h)| !matches!(h.as_str(), "run" | "model" | "joints" | "seed"))
            .map(|(i, h)| Column::Plain(i, h.clone())),
    );
    let varying: Vec<Column> = candidates
        .into_iter()
        .filter(|c| t.distinct(rows, c).len() > 1)
        .collect();
    if varying.is_empty() {
        t.index("seed")
            .map(|i| vec![Column::Plain(i, "seed".into())])
            .unwrap_or_default()
    } else {
        varying
    }
}

/// The figure of `summary.svg`: for each swept setting, Q above the weakest region's size, one
/// series per model.
fn summary_figure(t: &Table, title: &str) -> Result<Figure> {
    if t.headers.is_empty() {
        let empty = |y: &str| Panel {
            x_label: String::new(),
            y_label: y.into(),
            axis: Axis::Numbers,
            xs: vec![],
            series: vec![],
        };
        return Ok(Figure {
            title: format!("{title}: no runs"),
            panels: vec![empty("Q (unit-free)"), empty("weakest region")],
            columns: 1,
            legend_title: "model".into(),
            legend: vec![],
            caption: vec![],
        });
    }
    let rows = t.usable();
    let model = t.column("model")?;
    let models = t.distinct(&rows, &model);
    let group_of = |r: &[String]| -> Option<usize> {
        let m = t.cell(r, &model)?;
        models.iter().position(|x| x == m)
    };
    // Force-closure runs only: a run without a grasp has neither Q nor regions.
    let status = t.index("status");
    let fc: Vec<&[String]> = rows
        .iter()
        .copied()
        .filter(|r| status.is_none_or(|s| r[s] == "fc"))
        .collect();
    let quality = t.column("quality")?;
    let region = t
        .column("icr_min_fraction")
        .or_else(|_| t.column("icr_min_points"))?;
    let variables = swept(t, &rows);
    let mut panels = Vec::new();
    for y in [&quality, &region] {
        for x in &variables {
            panels.push(panel(t, &fc, x, y, &group_of, models.len()));
        }
    }
    let errors = t.rows.len() - rows.len();
    let region_note = if region.name() == "icr_min_fraction" {
        "weakest region: the smallest region's share of its body's boundary"
    } else {
        "weakest region: boundary points in the smallest region"
    };
    Ok(Figure {
        title: format!(
            "{title}: {}, {} force-closure, {}",
            count(t.rows.len(), "run", "runs"),
            fc.len(),
            count(errors, "error", "errors")
        ),
        columns: variables.len().max(1),
        legend: legend(display_names(&models), &panels, "no force-closure run"),
        panels,
        legend_title: "model".into(),
        caption: vec![
            "Dots and lines: medians over seeds and the other swept settings; bands: minimum to maximum. Force-closure runs only.".into(),
            format!("Q is unit-free with the default torque scale (auto); {region_note}."),
        ],
    })
}

/// Writes `summary.svg` beside `results.csv` in an experiment output folder.
pub(crate) fn write_summary(dir: &Path, title: &str) -> Result<()> {
    let t = Table::read(&dir.join("results.csv"))?;
    let svg = render(&summary_figure(&t, title)?)?;
    write_output(&dir.join("summary.svg"), &svg)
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
    let t = Table::read(&a.csv)?;
    if t.headers.is_empty() {
        bail!("{}: empty: not a results file", a.csv.display());
    }
    let (x, y, g) = (t.column(&a.x)?, t.column(&a.y)?, t.column(&a.group)?);
    let rows = t.usable();
    if let Some(v) = rows
        .iter()
        .filter_map(|r| t.cell(r, &y))
        .find(|v| !v.parse::<f64>().is_ok_and(f64::is_finite))
    {
        bail!(
            "{}: column '{}' is not numeric ('{v}'); --y takes a column of numbers",
            a.csv.display(),
            a.y
        );
    }
    let mut groups = t.distinct(&rows, &g);
    if groups.iter().all(|v| v.parse::<f64>().is_ok()) {
        groups.sort_by(|p, q| {
            let (p, q): (f64, f64) = (p.parse().unwrap_or(0.0), q.parse().unwrap_or(0.0));
            p.total_cmp(&q)
        });
    }
    let group_of = |r: &[String]| -> Option<usize> {
        let v = t.cell(r, &g)?;
        groups.iter().position(|x| x == v)
    };
    let p = panel(&t, &rows, &x, &y, &group_of, groups.len());
    let names = if g.name() == "model" {
        display_names(&groups)
    } else {
        groups.clone()
    };
    let legend = legend(names, std::slice::from_ref(&p), "no values");
    let fig = Figure {
        title: format!("{} against {}", a.y, a.x),
        panels: vec![p],
        columns: 1,
        legend_title: g.name().to_string(),
        legend,
        caption: vec![
            format!(
                "Dots and lines: medians at each value of {}; bands: minimum to maximum.",
                a.x
            ),
            format!(
                "From {}, failed runs and empty cells left out.",
                a.csv.display()
            ),
        ],
    };
    let svg = render(&fig)?;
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
