//! The drawing: a figure as SVG text, with plotters' SVG backend.

use super::figure::{short, x_axis, x_tick, y_axis, Axis, Figure, Panel, Ticked};
use super::PlotError;
use plotters::coord::Shift;
use plotters::prelude::*;
// The style traits by path only: in scope, their methods would clash with plotters' `Color`.
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters_backend::{BackendColor, BackendCoord, DrawingErrorKind};
use std::io::Write;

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
        None => x_tick(*v, p.x_joint),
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

/// The figure's size in pixels.
fn size(fig: &Figure) -> (u32, u32) {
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
    (width, height)
}

/// Draws the figure as SVG text.
pub(super) fn render(fig: &Figure) -> Result<String, PlotError> {
    let mut svg = String::new();
    draw_figure(SVGBackend::with_string(&mut svg, size(fig)), fig)?;
    Ok(svg)
}

/// Draws the figure as SVG text written to `out` element by element: the text of [`render`],
/// without holding it.
pub(super) fn render_to(fig: &Figure, out: &mut dyn Write) -> Result<(), PlotError> {
    let backend = StreamSvg::new(out, size(fig)).map_err(draw_err)?;
    draw_figure(backend, fig)
}

/// Draws the figure: title, panels in a grid, a legend on the right, the caption below.
fn draw_figure<DB: DrawingBackend>(backend: DB, fig: &Figure) -> Result<(), PlotError> {
    let columns = fig.columns.max(1);
    let rows = fig.panels.len().div_ceil(columns).max(1);
    let (width, _) = backend.get_size();
    {
        let root = backend.into_drawing_area();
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
    Ok(())
}

/// The closing tag [`SVGBackend`] ends its document with.
const SVG_END: &str = "</svg>\n";

/// plotters' SVG backend writing each element to `out` as it is drawn rather than keeping the
/// document in memory (the summary of 10^5 runs holds as many points): each element is drawn
/// by a fresh [`SVGBackend`] into a scratch buffer and its text, without the document's opening
/// and closing tags, copied out, so the document is the one [`SVGBackend`] writes.
struct StreamSvg<'w> {
    out: &'w mut dyn Write,
    size: (u32, u32),
    scratch: String,
    /// The length of the opening tag in `scratch` (it depends on the size alone).
    header: usize,
    presented: bool,
}

impl<'w> StreamSvg<'w> {
    fn new(out: &'w mut dyn Write, size: (u32, u32)) -> std::io::Result<StreamSvg<'w>> {
        let mut scratch = String::new();
        // Made and dropped at once, the backend writes the opening tag and the closing one.
        drop(SVGBackend::with_string(&mut scratch, size));
        let header = scratch
            .strip_suffix(SVG_END)
            .ok_or_else(|| std::io::Error::other("the SVG backend wrote an unexpected document"))?
            .len();
        out.write_all(&scratch.as_bytes()[..header])?;
        Ok(StreamSvg {
            out,
            size,
            scratch,
            header,
            presented: false,
        })
    }

    /// Draws with a fresh backend and writes out what it drew.
    fn element(
        &mut self,
        draw: impl FnOnce(&mut SVGBackend<'_>) -> Result<(), DrawingErrorKind<std::io::Error>>,
    ) -> Result<(), DrawingErrorKind<std::io::Error>> {
        self.scratch.clear();
        {
            let mut backend = SVGBackend::with_string(&mut self.scratch, self.size);
            draw(&mut backend)?;
        }
        let text = self
            .scratch
            .get(self.header..)
            .and_then(|t| t.strip_suffix(SVG_END))
            .ok_or_else(|| {
                DrawingErrorKind::DrawingError(std::io::Error::other(
                    "the SVG backend wrote an unexpected document",
                ))
            })?;
        self.out
            .write_all(text.as_bytes())
            .map_err(DrawingErrorKind::DrawingError)
    }
}

impl DrawingBackend for StreamSvg<'_> {
    type ErrorType = std::io::Error;

    fn get_size(&self) -> (u32, u32) {
        self.size
    }

    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<std::io::Error>> {
        Ok(())
    }

    fn present(&mut self) -> Result<(), DrawingErrorKind<std::io::Error>> {
        if !self.presented {
            self.out
                .write_all(SVG_END.as_bytes())
                .and_then(|()| self.out.flush())
                .map_err(DrawingErrorKind::DrawingError)?;
            self.presented = true;
        }
        Ok(())
    }

    fn draw_pixel(
        &mut self,
        point: BackendCoord,
        color: BackendColor,
    ) -> Result<(), DrawingErrorKind<std::io::Error>> {
        self.element(|b| b.draw_pixel(point, color))
    }

    fn draw_line<S: plotters_backend::BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), DrawingErrorKind<std::io::Error>> {
        self.element(|b| b.draw_line(from, to, style))
    }

    fn draw_rect<S: plotters_backend::BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<std::io::Error>> {
        self.element(|b| b.draw_rect(upper_left, bottom_right, style, fill))
    }

    fn draw_path<S: plotters_backend::BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<std::io::Error>> {
        self.element(|b| b.draw_path(path, style))
    }

    fn draw_circle<S: plotters_backend::BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<std::io::Error>> {
        self.element(|b| b.draw_circle(center, radius, style, fill))
    }

    fn fill_polygon<S: plotters_backend::BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<std::io::Error>> {
        self.element(|b| b.fill_polygon(vert, style))
    }

    fn draw_text<S: plotters_backend::BackendTextStyle>(
        &mut self,
        text: &str,
        style: &S,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<std::io::Error>> {
        self.element(|b| b.draw_text(text, style, pos))
    }
}
