//! The drawing: a figure as SVG text, with plotters' SVG backend.

use super::figure::{short, x_axis, y_axis, Axis, Figure, Panel, Ticked};
use super::PlotError;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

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

/// The axis with the figure's own ticks.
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

fn draw_err(e: impl std::fmt::Display) -> PlotError {
    PlotError::new(format!("cannot draw the plot: {e}"))
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &Panel,
) -> Result<(), PlotError> {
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
pub(super) fn render(fig: &Figure) -> Result<String, PlotError> {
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
