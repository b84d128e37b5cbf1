//! The figure model: panels of medians with min–max bands, their axes, the legend and caption.

use super::scan::{Cells, Rows};
use super::table::{column, joint_values, scale, Column, ResultsTable};
use super::PlotError;
use crate::labels::count;
use std::collections::{BTreeSet, HashMap};
use std::path::Path;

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
pub(super) enum Axis {
    Numbers,
    Categories(Vec<String>),
}

/// The median and the extremes of the values at one x.
#[derive(Clone, Copy, Debug)]
pub(super) struct Point {
    pub(super) x: f64,
    pub(super) median: f64,
    pub(super) min: f64,
    pub(super) max: f64,
}

pub(super) struct Series {
    /// Index into the legend (and the palette).
    pub(super) key: usize,
    pub(super) points: Vec<Point>,
}

pub(super) struct Panel {
    pub(super) x_label: String,
    pub(super) y_label: String,
    pub(super) axis: Axis,
    /// The x values that occur, sorted (the ticks when they are few).
    pub(super) xs: Vec<f64>,
    /// Whether x is a joint's value, which an experiment file may have written in degrees.
    pub(super) x_joint: bool,
    pub(super) series: Vec<Series>,
}

pub(super) struct Figure {
    pub(super) title: String,
    pub(super) panels: Vec<Panel>,
    pub(super) columns: usize,
    pub(super) legend_title: String,
    pub(super) legend: Vec<String>,
    pub(super) caption: Vec<String>,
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
pub(super) fn panel(
    t: &ResultsTable,
    rows: &[&[String]],
    x: &Column,
    y: &Column,
    group_of: &dyn Fn(&[String]) -> Option<usize>,
    groups: usize,
) -> Panel {
    let values = t.distinct(rows, x);
    let axis = axis_of(&values);
    let x_of = |r: &[String]| -> Option<f64> {
        match &axis {
            Axis::Numbers => t.number(r, x),
            Axis::Categories(c) => {
                let v = t.cell(r, x)?;
                c.iter().position(|c| c == v).map(|i| i as f64)
            }
        }
    };
    let triples: Vec<(usize, f64, f64)> = rows
        .iter()
        .filter_map(|r| Some((group_of(r)?, x_of(r)?, t.number(r, y)?)))
        .collect();
    finish_panel(axis, &values, x, y, triples, groups)
}

/// Numbers when every value of `values` (the distinct x values) is a finite number, categories
/// in their order otherwise.
pub(super) fn axis_of(values: &[String]) -> Axis {
    let numeric = values
        .iter()
        .all(|v| v.parse::<f64>().is_ok_and(f64::is_finite));
    if numeric {
        Axis::Numbers
    } else {
        Axis::Categories(values.to_vec())
    }
}

/// The panel of the `(group, x, y)` triples of the rows: medians and extremes per group and x;
/// `values` are the distinct x values, from which `axis` was chosen.
pub(super) fn finish_panel(
    axis: Axis,
    values: &[String],
    x: &Column,
    y: &Column,
    mut triples: Vec<(usize, f64, f64)>,
    groups: usize,
) -> Panel {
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
        x_joint: matches!(x, Column::Joint(_)),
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
pub(super) fn short(v: f64) -> String {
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

/// The text of an x tick at `v`: for a joint, a value that is a whole (or tenth of a) number of
/// degrees to the last bits of a double reads as the `deg` the experiment file wrote it in
/// (`10deg`, not `0.174533`); a value written in radians is that close to such a number only
/// when written with all its digits.
pub(super) fn x_tick(v: f64, joint: bool) -> String {
    let deg = v.to_degrees();
    let tenths = (deg * 10.0).round() / 10.0;
    let exact = (tenths.to_radians() - v).abs() <= 4.0 * f64::EPSILON * v.abs();
    if joint && v != 0.0 && exact && short(v).len() > 4 {
        format!("{}deg", short(tenths))
    } else {
        short(v)
    }
}

/// Width of a panel's plotting area in pixels, and of one character of a tick label (15 px type):
/// enough to tell when two tick labels would overlap.
const PLOT_WIDTH_PX: f64 = 310.0;
const TICK_CHAR_PX: f64 = 9.0;

/// The x axis: categories at their indices; numbers padded, with the values themselves as ticks
/// when they are few and their labels do not overlap.
pub(super) fn x_axis(p: &Panel) -> Ticked {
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
            // Ticks at the values are crowded when two neighbouring labels would touch.
            let px = PLOT_WIDTH_PX / (span + 2.0 * pad);
            let crowded = p.xs.windows(2).any(|w| {
                let chars = x_tick(w[0], p.x_joint).len() + x_tick(w[1], p.x_joint).len();
                (w[1] - w[0]) * px < 0.5 * chars as f64 * TICK_CHAR_PX + 10.0
            });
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
pub(super) fn y_axis(p: &Panel) -> Ticked {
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

/// An axis from `lo` to `hi` with the given ticks (plotters' own key points cannot be the swept
/// values), linear or logarithmic.
pub(super) struct Ticked {
    pub(super) lo: f64,
    pub(super) hi: f64,
    pub(super) ticks: Vec<f64>,
    pub(super) log: bool,
}

/// The distinct non-empty values of a column in first-appearance order, each with its index.
#[derive(Default)]
struct FirstSeen {
    index: HashMap<String, u32>,
    values: Vec<String>,
}

impl FirstSeen {
    fn id(&mut self, v: &str) -> u32 {
        if let Some(&k) = self.index.get(v) {
            return k;
        }
        let k = self.values.len() as u32;
        self.index.insert(v.to_string(), k);
        self.values.push(v.to_string());
        k
    }
}

/// Whether a column takes more than one non-empty value.
#[derive(Default)]
struct Varies {
    first: Option<String>,
    varies: bool,
}

impl Varies {
    fn see(&mut self, v: Option<&str>) {
        match (&self.first, v) {
            (_, None) => {}
            (None, Some(v)) => self.first = Some(v.to_string()),
            (Some(f), Some(v)) => self.varies |= f != v,
        }
    }
}

/// Whether a row is not a failed run (`status` `error`).
fn usable(status: Option<usize>, r: &[&str]) -> bool {
    status.is_none_or(|s| r[s] != "error")
}

/// Whether a usable row is plotted: force-closure runs only (a run without a grasp has neither
/// Q nor regions).
fn plotted(status: Option<usize>, r: &[&str]) -> bool {
    status.is_none_or(|s| r[s] == "fc")
}

/// What the first reading of the rows finds: the joint names in order of first appearance, and
/// the rows, usable rows and force-closure rows counted.
struct Counts {
    joints: Vec<String>,
    all: usize,
    usable: usize,
    fc: usize,
}

fn count_rows(t: &mut dyn Rows, cells: Cells, status: Option<usize>) -> Result<Counts, PlotError> {
    let mut c = Counts {
        joints: Vec::new(),
        all: 0,
        usable: 0,
        fc: 0,
    };
    let mut seen = BTreeSet::new();
    t.scan(&mut |r| {
        if let Some(j) = cells.joints {
            for (name, _) in joint_values(r[j]) {
                if seen.insert(name.to_string()) {
                    c.joints.push(name.to_string());
                }
            }
        }
        c.all += 1;
        if usable(status, r) {
            c.usable += 1;
            c.fc += usize::from(plotted(status, r));
        }
    })?;
    Ok(c)
}

/// The second reading: the models, and the settings an experiment swept, as columns: each joint
/// of `joints`, then the setting columns (those before `status`, as a results file orders them)
/// that take more than one value, over the usable rows. Seeds are what the medians run over;
/// when nothing else varies, the seed is the x axis.
fn swept(
    t: &mut dyn Rows,
    cells: Cells,
    status: Option<usize>,
    joints: &[String],
    model: &Column,
) -> Result<(FirstSeen, Vec<Column>), PlotError> {
    let headers = t.headers().to_vec();
    let end = status.unwrap_or(headers.len());
    let mut candidates: Vec<Column> = joints.iter().cloned().map(Column::Joint).collect();
    candidates.extend(
        headers[..end]
            .iter()
            .enumerate()
            .filter(|(_, h)| !matches!(h.as_str(), "run" | "model" | "joints" | "seed"))
            .map(|(i, h)| Column::Plain(i, h.clone())),
    );
    let mut models = FirstSeen::default();
    let mut varies: Vec<Varies> = candidates.iter().map(|_| Varies::default()).collect();
    t.scan(&mut |r| {
        if usable(status, r) {
            if let Some(m) = cells.cell(r, model) {
                models.id(m);
            }
            for (c, v) in candidates.iter().zip(&mut varies) {
                v.see(cells.cell(r, c));
            }
        }
    })?;
    let mut variables: Vec<Column> = candidates
        .into_iter()
        .zip(&varies)
        .filter(|(_, v)| v.varies)
        .map(|(c, _)| c)
        .collect();
    if variables.is_empty() {
        let seed = headers.iter().position(|h| h == "seed");
        variables.extend(seed.map(|i| Column::Plain(i, "seed".into())));
    }
    Ok((models, variables))
}

/// The third reading: a panel per `(x, y)` of `plots` over the force-closure rows, one series per
/// model of `models`. Each panel keeps its x values in order of first appearance and
/// `(model, x value, y)` of the rows with all three, not the rows.
fn summary_panels(
    t: &mut dyn Rows,
    cells: Cells,
    status: Option<usize>,
    model: &Column,
    models: &FirstSeen,
    plots: &[(&Column, &Column)],
) -> Result<Vec<Panel>, PlotError> {
    let mut xs: Vec<FirstSeen> = plots.iter().map(|_| FirstSeen::default()).collect();
    let mut points: Vec<Vec<(u32, u32, f64)>> = plots.iter().map(|_| Vec::new()).collect();
    t.scan(&mut |r| {
        if !(usable(status, r) && plotted(status, r)) {
            return;
        }
        let group = cells
            .cell(r, model)
            .and_then(|m| models.index.get(m).copied());
        for (((x, y), seen), out) in plots.iter().zip(&mut xs).zip(&mut points) {
            let Some(xv) = cells.cell(r, x) else {
                continue;
            };
            let xk = seen.id(xv);
            if let (Some(g), Some(yv)) = (group, cells.number(r, y)) {
                out.push((g, xk, yv));
            }
        }
    })?;
    let mut panels = Vec::new();
    for (((x, y), seen), triples) in plots.iter().zip(xs).zip(points) {
        let axis = axis_of(&seen.values);
        // On a numeric axis each x is its value; on categories, its index, which is its position
        // among the values in order of first appearance.
        let at: Vec<f64> = match &axis {
            Axis::Numbers => seen
                .values
                .iter()
                .map(|v| v.parse::<f64>().map_or(f64::NAN, |v| v * scale(x.name())))
                .collect(),
            Axis::Categories(_) => (0..seen.values.len()).map(|i| i as f64).collect(),
        };
        let triples = triples
            .into_iter()
            .map(|(g, k, yv)| (g as usize, at[k as usize], yv))
            .collect();
        panels.push(finish_panel(
            axis,
            &seen.values,
            x,
            y,
            triples,
            models.values.len(),
        ));
    }
    Ok(panels)
}

/// The figure of `summary.svg`: for each swept setting, Q above the weakest region's size, one
/// series per model. Reads the rows three times (the columns, the settings that vary, the
/// plotted values) and keeps none of them.
pub(super) fn summary_figure(t: &mut dyn Rows, title: &str) -> Result<Figure, PlotError> {
    if t.headers().is_empty() {
        let empty = |y: &str| Panel {
            x_label: String::new(),
            y_label: y.into(),
            axis: Axis::Numbers,
            xs: vec![],
            series: vec![],
            x_joint: false,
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
    let (source, headers) = (t.source().to_string(), t.headers().to_vec());
    let index = |name: &str| headers.iter().position(|h| h == name);
    let (status, cells) = (
        index("status"),
        Cells {
            joints: index("joints"),
        },
    );
    let counts = count_rows(t, cells, status)?;
    let column = |name: &str| column(&source, &headers, &counts.joints, name);
    let model = column("model")?;
    let quality = column("quality")?;
    let region = column("icr_min_fraction").or_else(|_| column("icr_min_points"))?;
    let (models, variables) = swept(t, cells, status, &counts.joints, &model)?;
    let plots: Vec<(&Column, &Column)> = [&quality, &region]
        .into_iter()
        .flat_map(|y| variables.iter().map(move |x| (x, y)))
        .collect();
    let panels = summary_panels(t, cells, status, &model, &models, &plots)?;
    let errors = counts.all - counts.usable;
    let region_note = if region.name() == "icr_min_fraction" {
        "weakest region: the smallest region's share of its body's boundary"
    } else {
        "weakest region: boundary points in the smallest region"
    };
    Ok(Figure {
        title: format!(
            "{title}: {}, {} force-closure, {}",
            count(counts.all, "run", "runs"),
            counts.fc,
            count(errors, "error", "errors")
        ),
        columns: variables.len().max(1),
        legend: legend(display_names(&models.values), &panels, "no force-closure run"),
        panels,
        legend_title: "model".into(),
        caption: vec![
            "Dots and lines: medians over seeds and the other swept settings; bands: minimum to maximum. Force-closure runs only.".into(),
            format!("Q is unit-free with the default torque scale (auto); {region_note}."),
        ],
    })
}

/// The figure of `chaingrasp plot`: column `y` against column `x`, one series per value of
/// column `group` (numeric groups in increasing order).
pub(super) fn columns_figure(
    t: &ResultsTable,
    x_name: &str,
    y_name: &str,
    group: &str,
) -> Result<Figure, PlotError> {
    if t.is_empty() {
        return Err(PlotError::new(format!(
            "{}: empty: not a results file",
            t.source
        )));
    }
    let (x, y, g) = (t.column(x_name)?, t.column(y_name)?, t.column(group)?);
    let rows = t.usable();
    if let Some(v) = rows
        .iter()
        .filter_map(|r| t.cell(r, &y))
        .find(|v| !v.parse::<f64>().is_ok_and(f64::is_finite))
    {
        return Err(PlotError::new(format!(
            "{}: column '{y_name}' is not numeric ('{v}'); --y takes a column of numbers",
            t.source
        )));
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
    let p = panel(t, &rows, &x, &y, &group_of, groups.len());
    let names = if g.name() == "model" {
        display_names(&groups)
    } else {
        groups.clone()
    };
    let legend = legend(names, std::slice::from_ref(&p), "no values");
    Ok(Figure {
        title: format!("{y_name} against {x_name}"),
        panels: vec![p],
        columns: 1,
        legend_title: g.name().to_string(),
        legend,
        caption: vec![
            format!(
                "Dots and lines: medians at each value of {x_name}; bands: minimum to maximum."
            ),
            format!("From {}, failed runs and empty cells left out.", t.source),
        ],
    })
}
