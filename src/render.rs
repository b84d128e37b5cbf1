//! SVG pictures of a grasp and its regions (the paper's Figs. 6–9).
//!
//! A [`Picture`] is a title and one or more [`Panel`]s drawn side by side, typically the initial
//! grasp (not force closure) and the final grasp with its independent contact regions. Each panel
//! shows the bodies (light grey, thin dark outline), the joints (small white circles), every
//! contact as a dot with its friction cone drawn outside the object, and every region as a thick
//! stroke along the boundary in the contact's colour. A legend of the contacts closes the picture.
//!
//! Model coordinates are metres with `y` up; each panel is scaled to a fixed width, so every size
//! (stroke widths, dots, cones) is a fixed fraction of the panel's model size and a 2 cm object
//! looks like a 30 m one. [`render_svg`] never panics: non-finite items are skipped.

use crate::math::{perp, Point2, Real, Vector2};
use crate::model::Shape;
use svg::node::element::path::Data;
use svg::node::element::{Circle, Group, Line, Path, Polyline, Rectangle, Text, Title};
use svg::Document;

/// A whole picture: a title over panels drawn side by side, and a legend.
#[derive(Clone, Debug, Default)]
pub struct Picture {
    /// Title shown at the top (model name, Q, etc.).
    pub title: String,
    /// The panels side by side: typically [initial grasp, final grasp + ICRs], or just one.
    pub panels: Vec<Panel>,
}

/// One panel: a posed object, its contacts and (optionally) their regions.
#[derive(Clone, Debug, Default)]
pub struct Panel {
    /// Caption shown under the panel, e.g. "a) initial grasp (not FC)".
    pub caption: String,
    /// The bodies, each the union of its shapes, in plane coordinates.
    pub bodies: Vec<PictureBody>,
    /// The joint positions.
    pub joints: Vec<Point2>,
    /// The contacts; contact `k` is drawn in palette colour `k % 10`.
    pub contacts: Vec<PictureContact>,
    /// One entry per contact (same order as contacts, may be empty): the region as runs of
    /// consecutive boundary points (each run a polyline to stroke; a run of one point is drawn as
    /// a dot).
    pub regions: Vec<Vec<Vec<Point2>>>,
}

/// A body to draw: its name and outline shapes.
#[derive(Clone, Debug, Default)]
pub struct PictureBody {
    /// The body's name (shown as a tooltip).
    pub name: String,
    /// The shapes whose union is the body's outline.
    pub shapes: Vec<Shape>,
}

/// A contact to draw: a dot with its friction cone and a legend label.
#[derive(Clone, Debug)]
pub struct PictureContact {
    /// The contact point.
    pub point: Point2,
    /// inward unit normal
    pub normal: Vector2,
    /// friction coefficient: the cone's half-angle is atan(mu); mu = 0 draws just the normal
    pub mu: Real,
    /// Label for the legend, e.g. "c1 (blade)"; its first word is also written by the cone.
    pub label: String,
}

/// The qualitative palette (Tableau 10): contact `k` and its region use colour `k % 10`.
const PALETTE: [&str; 10] = [
    "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
    "#bcbd22", "#17becf",
];

/// Width of every panel, in pixels.
const PANEL_WIDTH: Real = 480.0;
/// Bounds of a panel's height, in pixels.
const PANEL_MIN_HEIGHT: Real = 240.0;
const PANEL_MAX_HEIGHT: Real = 640.0;
/// Outer padding and gap between panels, in pixels.
const PAD: Real = 16.0;
const GAP: Real = 24.0;
/// Margin around a panel's geometry, as a fraction of its extent.
const MARGIN: Real = 0.08;
/// Sizes as fractions of the panel's model size.
const CONE_LENGTH: Real = 0.06;
const DOT_RADIUS: Real = 0.01;
const REGION_WIDTH: Real = 0.015;
const JOINT_RADIUS: Real = 0.009;
const OUTLINE_WIDTH: Real = 0.0025;
const THIN_WIDTH: Real = 0.002;
/// Fonts, in pixels.
const TITLE_FONT: Real = 18.0;
const CAPTION_FONT: Real = 14.0;
const LEGEND_FONT: Real = 13.0;
const TAG_FONT: Real = 11.0;
/// Coordinates beyond this magnitude are treated as non-finite.
const HUGE: Real = 1e150;

/// Renders the picture as a complete SVG document (a String). Never panics on any input
/// (empty panels, zero-size models, NaN coordinates must not panic: skip non-finite items).
pub fn render_svg(picture: &Picture) -> String {
    let n = picture.panels.len();
    let title = clean_text(&picture.title);
    let title_h = if title.trim().is_empty() {
        0.0
    } else {
        TITLE_FONT + 14.0
    };

    let views: Vec<View> = picture.panels.iter().map(View::of_panel).collect();
    let row_h = views.iter().map(|v| v.height).fold(0.0, Real::max);
    let caption_h = if picture.panels.iter().any(|p| !p.caption.trim().is_empty()) {
        CAPTION_FONT + 12.0
    } else {
        0.0
    };

    let width = 2.0 * PAD + n.max(1) as Real * PANEL_WIDTH + n.saturating_sub(1) as Real * GAP;
    let panels_top = PAD + title_h;

    // Legend layout: one entry per distinct (colour, label) among the drawn contacts, in rows.
    let mut entries: Vec<(usize, String)> = Vec::new();
    for panel in &picture.panels {
        for (k, c) in panel.contacts.iter().enumerate() {
            if !finite_point(&c.point) {
                continue;
            }
            let entry = (k % PALETTE.len(), contact_label(c, k));
            if !entries.contains(&entry) {
                entries.push(entry);
            }
        }
    }
    let row_step = LEGEND_FONT + 10.0;
    let legend_top = panels_top + row_h + caption_h + 8.0;
    let mut placed: Vec<(Real, Real, usize, String)> = Vec::new();
    let (mut x, mut row) = (PAD, 0usize);
    for (j, label) in entries {
        let entry_w = 34.0 + text_width(&label, LEGEND_FONT) + 18.0;
        if x > PAD && x + entry_w > width - PAD {
            x = PAD;
            row += 1;
        }
        placed.push((x, legend_top + (row as Real + 0.5) * row_step, j, label));
        x += entry_w;
    }
    let legend_h = if placed.is_empty() {
        0.0
    } else {
        (row + 1) as Real * row_step + 8.0
    };
    let height = panels_top + row_h + caption_h + legend_h + PAD;

    let mut doc = Document::new()
        .set("width", px(width))
        .set("height", px(height))
        .set("viewBox", (0, 0, px(width), px(height)))
        .set("font-family", "DejaVu Sans, Helvetica, Arial, sans-serif")
        .add(
            Rectangle::new()
                .set("x", 0)
                .set("y", 0)
                .set("width", px(width))
                .set("height", px(height))
                .set("fill", "#ffffff"),
        );

    // Title.
    if title_h > 0.0 {
        doc = doc.add(
            text(&title, width / 2.0, PAD + TITLE_FONT, TITLE_FONT, "middle")
                .set("font-weight", "bold"),
        );
    }

    // Panels and captions.
    for (i, (panel, view)) in picture.panels.iter().zip(&views).enumerate() {
        let left = PAD + i as Real * (PANEL_WIDTH + GAP);
        // Panels of different heights share their bottom line, right over the captions.
        let top = panels_top + row_h - view.height;
        doc = doc.add(draw_panel(panel, view, left, top));
        let caption = clean_text(&panel.caption);
        if !caption.trim().is_empty() {
            doc = doc.add(text(
                &caption,
                left + PANEL_WIDTH / 2.0,
                panels_top + row_h + CAPTION_FONT + 6.0,
                CAPTION_FONT,
                "middle",
            ));
        }
    }

    // Legend: the region stroke with the contact dot on it, then the label.
    let mut legend = Group::new().set("class", "legend");
    for (x, y, j, label) in &placed {
        let colour = PALETTE[*j];
        legend = legend
            .add(
                Line::new()
                    .set("x1", px(x + 2.0))
                    .set("y1", px(*y))
                    .set("x2", px(x + 26.0))
                    .set("y2", px(*y))
                    .set("stroke", colour)
                    .set("stroke-width", 6)
                    .set("stroke-linecap", "round")
                    .set("stroke-opacity", 0.85),
            )
            .add(
                Circle::new()
                    .set("cx", px(x + 14.0))
                    .set("cy", px(*y))
                    .set("r", 4.5)
                    .set("fill", colour)
                    .set("stroke", "#000000")
                    .set("stroke-width", 1),
            )
            .add(
                text(
                    label,
                    x + 34.0,
                    y + LEGEND_FONT * 0.35,
                    LEGEND_FONT,
                    "start",
                )
                .set("fill", "#222222"),
            );
    }
    doc.add(legend).to_string()
}

/// The mapping of one panel from model coordinates (y up) to pixels (y down), and its sizes.
#[derive(Clone, Debug)]
struct View {
    /// Centre of the model box.
    cx: Real,
    cy: Real,
    /// Pixels per metre.
    scale: Real,
    /// Model size in metres (the largest side of the geometry's box).
    size: Real,
    /// Panel height in pixels.
    height: Real,
    /// Whether the panel has no finite geometry at all.
    empty: bool,
}

impl View {
    /// Fits the panel's geometry (with cones, tags and a margin) into a panel.
    fn of_panel(panel: &Panel) -> View {
        let mut bb = BBox::default();
        for body in &panel.bodies {
            for shape in &body.shapes {
                if let Some(s) = CleanShape::of(shape) {
                    s.extend(&mut bb);
                }
            }
        }
        for j in &panel.joints {
            bb.add(j);
        }
        for c in &panel.contacts {
            bb.add(&c.point);
        }
        for run in panel.regions.iter().flatten() {
            for p in run {
                bb.add(p);
            }
        }
        let empty = bb.is_empty();
        let (w0, h0) = bb.size();
        let mut size = w0.max(h0);
        if bb.is_empty() || !(size > 1e-100 && size.is_finite()) {
            // Nothing, or a single point: an arbitrary 1 × 0.5 box around it (a low panel).
            size = 1.0;
            let (cx, cy) = bb.center();
            bb = BBox::default();
            bb.add(&Point2::new(cx - 0.5, cy - 0.25));
            bb.add(&Point2::new(cx + 0.5, cy + 0.25));
        }
        // Cones and their tags.
        let view_size = size;
        for c in &panel.contacts {
            if let Some(cone) = Cone::of(c, view_size) {
                for p in cone.extent() {
                    bb.add(&p);
                }
            }
        }
        let (w, h) = bb.size();
        let m = MARGIN * w.max(h);
        let (w, h) = (w + 2.0 * m, h + 2.0 * m);
        let (cx, cy) = bb.center();
        let height = (PANEL_WIDTH * h / w).clamp(PANEL_MIN_HEIGHT, PANEL_MAX_HEIGHT);
        let scale = (PANEL_WIDTH / w).min(height / h);
        let height = if height.is_finite() {
            height
        } else {
            PANEL_MIN_HEIGHT
        };
        View {
            cx,
            cy,
            scale: if scale.is_finite() && scale > 0.0 {
                scale
            } else {
                1.0
            },
            size,
            height,
            empty,
        }
    }

    /// A length given as a fraction of the model size, in pixels.
    fn frac(&self, f: Real) -> Real {
        f * self.size * self.scale
    }
}

/// Draws one panel with its top-left corner at (`left`, `top`).
fn draw_panel(panel: &Panel, view: &View, left: Real, top: Real) -> Group {
    let ox = left + PANEL_WIDTH / 2.0;
    let oy = top + view.height / 2.0;
    let map = |p: &Point2| -> Option<(f32, f32)> {
        if !finite_point(p) {
            return None;
        }
        let x = ox + (p.x - view.cx) * view.scale;
        let y = oy - (p.y - view.cy) * view.scale;
        if x.is_finite() && y.is_finite() && x.abs() < 1e7 && y.abs() < 1e7 {
            Some((px(x), px(y)))
        } else {
            None
        }
    };
    let len = |l: Real| -> Option<f32> {
        let v = l * view.scale;
        (v.is_finite() && (0.0..1e7).contains(&v)).then(|| px(v))
    };

    let mut g = Group::new().set("class", "panel").add(
        Rectangle::new()
            .set("x", px(left))
            .set("y", px(top))
            .set("width", px(PANEL_WIDTH))
            .set("height", px(view.height))
            .set("fill", "#ffffff")
            .set("stroke", "#d0d0d0")
            .set("stroke-width", 1),
    );

    // Bodies: per body, first a double-width outline of every shape, then every fill on top, so
    // only the outline of the union remains (overlaps between shapes of one body show no lines).
    let outline = px(view.frac(OUTLINE_WIDTH).max(0.5));
    let mut bodies = Group::new().set("class", "bodies");
    for body in &panel.bodies {
        let shapes: Vec<CleanShape> = body.shapes.iter().filter_map(CleanShape::of).collect();
        if shapes.is_empty() {
            continue;
        }
        let mut bg = Group::new().set("class", "body");
        let name = clean_text(&body.name);
        if !name.is_empty() {
            bg = bg.add(Title::new(name));
        }
        for (pass, style) in [(0, "stroke"), (1, "fill")] {
            for s in &shapes {
                let node = match s.node(&map, &len) {
                    Some(n) => n,
                    None => continue,
                };
                let node = if pass == 0 {
                    node.set("fill", "#555555")
                        .set("stroke", "#555555")
                        .set("stroke-width", 2.0 * outline)
                        .set("stroke-linejoin", "round")
                } else {
                    node.set("fill", "#e8e8e8").set("stroke", "none")
                };
                bg = bg.add(node.set("class", style));
            }
        }
        bodies = bodies.add(bg);
    }
    g = g.add(bodies);

    // Joints.
    let joint_r = px(view.frac(JOINT_RADIUS));
    let mut joints = Group::new().set("class", "joints");
    for j in &panel.joints {
        if let Some((x, y)) = map(j) {
            joints = joints.add(
                Circle::new()
                    .set("cx", x)
                    .set("cy", y)
                    .set("r", joint_r)
                    .set("fill", "#ffffff")
                    .set("stroke", "#000000")
                    .set("stroke-width", px(view.frac(THIN_WIDTH).max(0.5))),
            );
        }
    }

    // Friction cones (outside the object, along −normal) and the normals.
    let thin = px(view.frac(THIN_WIDTH).max(0.5));
    let mut cones = Group::new().set("class", "cones");
    for (k, c) in panel.contacts.iter().enumerate() {
        let colour = PALETTE[k % PALETTE.len()];
        let cone = match Cone::of(c, view.size) {
            Some(cone) => cone,
            None => continue,
        };
        if cone.half_angle > 1e-9 {
            if let (Some(a), Some(e1), Some(e2), Some(r)) = (
                map(&c.point),
                map(&cone.e1),
                map(&cone.e2),
                len(cone.length),
            ) {
                let large = if cone.half_angle > std::f64::consts::FRAC_PI_2 {
                    1
                } else {
                    0
                };
                let data = Data::new()
                    .move_to(a)
                    .line_to(e1)
                    .elliptical_arc_to((r, r, 0, large, 1, e2.0, e2.1))
                    .close();
                cones = cones.add(
                    Path::new()
                        .set("d", data)
                        .set("fill", colour)
                        .set("fill-opacity", 0.22)
                        .set("stroke", colour)
                        .set("stroke-opacity", 0.8)
                        .set("stroke-width", thin)
                        .set("stroke-linejoin", "round"),
                );
            }
        }
        if let (Some(a), Some(b)) = (map(&c.point), map(&cone.tip)) {
            cones = cones.add(
                Line::new()
                    .set("x1", b.0)
                    .set("y1", b.1)
                    .set("x2", a.0)
                    .set("y2", a.1)
                    .set("stroke", colour)
                    .set("stroke-width", thin)
                    .set(
                        "stroke-dasharray",
                        (px(3.0 * thin as Real), px(2.0 * thin as Real)),
                    ),
            );
        }
    }

    // Regions: thick strokes along the boundary, over the bodies, under the dots.
    let stroke = px(view.frac(REGION_WIDTH));
    let mut regions = Group::new()
        .set("class", "regions")
        .set("fill", "none")
        .set("stroke-linecap", "round")
        .set("stroke-linejoin", "round")
        .set("stroke-width", stroke);
    for (k, region) in panel.regions.iter().enumerate() {
        let colour = PALETTE[k % PALETTE.len()];
        for run in region {
            // Split each run at non-finite points.
            let mut pieces: Vec<Vec<(f32, f32)>> = vec![Vec::new()];
            for p in run {
                match (map(p), pieces.last_mut()) {
                    (Some(q), Some(last)) => last.push(q),
                    _ => pieces.push(Vec::new()),
                }
            }
            for piece in pieces {
                match piece.len() {
                    0 => {}
                    1 => {
                        regions = regions.add(
                            Circle::new()
                                .set("cx", piece[0].0)
                                .set("cy", piece[0].1)
                                .set("r", px(stroke as Real * 0.75))
                                .set("fill", colour)
                                .set("stroke", "none")
                                .set("fill-opacity", 0.85),
                        );
                    }
                    _ => {
                        regions = regions.add(
                            Polyline::new()
                                .set("points", piece)
                                .set("stroke", colour)
                                .set("stroke-opacity", 0.85),
                        );
                    }
                }
            }
        }
    }

    // Contact dots and their tags.
    let dot = px(view.frac(DOT_RADIUS));
    let mut dots = Group::new().set("class", "contacts");
    let mut tags = Group::new().set("class", "tags");
    for (k, c) in panel.contacts.iter().enumerate() {
        let colour = PALETTE[k % PALETTE.len()];
        let Some((x, y)) = map(&c.point) else {
            continue;
        };
        dots = dots.add(
            Circle::new()
                .set("cx", x)
                .set("cy", y)
                .set("r", dot)
                .set("fill", colour)
                .set("stroke", "#000000")
                .set("stroke-width", px(view.frac(THIN_WIDTH).max(0.5))),
        );
        let tag = contact_label(c, k)
            .split_whitespace()
            .next()
            .unwrap_or("")
            .to_string();
        if let Some(cone) = Cone::of(c, view.size) {
            if let Some((tx, ty)) = map(&cone.tag) {
                tags = tags.add(
                    text(
                        &tag,
                        tx as Real,
                        ty as Real + 0.35 * TAG_FONT,
                        TAG_FONT,
                        "middle",
                    )
                    .set("fill", colour)
                    .set("font-weight", "bold"),
                );
            }
        }
    }

    g = g.add(cones).add(regions).add(joints).add(dots).add(tags);
    if view.empty {
        g = g.add(
            text(
                "(nothing to draw)",
                ox,
                oy + 0.35 * CAPTION_FONT,
                CAPTION_FONT,
                "middle",
            )
            .set("fill", "#999999"),
        );
    }
    g
}

/// A friction cone in model coordinates: apex at the contact, opening along −normal.
struct Cone {
    /// The two edge ends.
    e1: Point2,
    e2: Point2,
    /// The end of the (outward) normal line.
    tip: Point2,
    /// Where the contact's tag is written.
    tag: Point2,
    /// Half-angle, radians.
    half_angle: Real,
    /// Edge length, metres.
    length: Real,
}

impl Cone {
    /// The cone of a contact for a panel of model size `size`; `None` for a non-finite point or
    /// a zero or non-finite normal.
    fn of(c: &PictureContact, size: Real) -> Option<Cone> {
        if !(finite_point(&c.point) && c.normal.x.is_finite() && c.normal.y.is_finite()) {
            return None;
        }
        let norm = c.normal.norm();
        if !(norm > 0.0 && norm.is_finite()) {
            return None;
        }
        let out = -c.normal / norm;
        let side = perp(&out);
        let mu = if c.mu.is_nan() { 0.0 } else { c.mu.abs() };
        let half_angle = mu.atan();
        let length = CONE_LENGTH * size;
        let (s, co) = half_angle.sin_cos();
        let p = c.point;
        Some(Cone {
            e1: p + length * (co * out + s * side),
            e2: p + length * (co * out - s * side),
            tip: p + length * out,
            tag: p + 1.45 * length * out,
            half_angle,
            length,
        })
    }

    /// Points whose box holds the cone and its tag.
    fn extent(&self) -> [Point2; 4] {
        [self.e1, self.e2, self.tip, self.tag]
    }
}

/// A shape with finite, non-negative sizes.
enum CleanShape {
    Polygon(Vec<Point2>),
    Circle(Point2, Real),
    Stadium(Point2, Point2, Real),
}

impl CleanShape {
    /// The drawable version of a shape, or `None` if it has non-finite parts.
    fn of(shape: &Shape) -> Option<CleanShape> {
        let radius_ok = |r: &Real| r.is_finite() && *r >= 0.0 && *r < HUGE;
        match shape {
            Shape::Polygon { vertices } => (vertices.len() >= 2
                && vertices.iter().all(finite_point))
            .then(|| CleanShape::Polygon(vertices.clone())),
            Shape::Circle { center, radius } => (finite_point(center) && radius_ok(radius))
                .then_some(CleanShape::Circle(*center, *radius)),
            Shape::Stadium { a, b, radius } => {
                (finite_point(a) && finite_point(b) && radius_ok(radius))
                    .then_some(CleanShape::Stadium(*a, *b, *radius))
            }
            #[allow(unreachable_patterns)]
            _ => None,
        }
    }

    /// Grows a box to hold the shape.
    fn extend(&self, bb: &mut BBox) {
        match self {
            CleanShape::Polygon(v) => v.iter().for_each(|p| bb.add(p)),
            CleanShape::Circle(c, r) => {
                bb.add(&Point2::new(c.x - r, c.y - r));
                bb.add(&Point2::new(c.x + r, c.y + r));
            }
            CleanShape::Stadium(a, b, r) => {
                for c in [a, b] {
                    bb.add(&Point2::new(c.x - r, c.y - r));
                    bb.add(&Point2::new(c.x + r, c.y + r));
                }
            }
        }
    }

    /// The SVG element of the shape (a `<circle>` or a `<path>`), without style.
    fn node(
        &self,
        map: &dyn Fn(&Point2) -> Option<(f32, f32)>,
        len: &dyn Fn(Real) -> Option<f32>,
    ) -> Option<ShapeNode> {
        match self {
            CleanShape::Polygon(v) => {
                let pts: Option<Vec<(f32, f32)>> = v.iter().map(map).collect();
                let pts = pts?;
                let mut data = Data::new().move_to(pts[0]);
                for p in &pts[1..] {
                    data = data.line_to(*p);
                }
                Some(ShapeNode::Path(Path::new().set("d", data.close())))
            }
            CleanShape::Circle(c, r) => {
                let (x, y) = map(c)?;
                let r = len(*r)?;
                Some(ShapeNode::Circle(
                    Circle::new().set("cx", x).set("cy", y).set("r", r),
                ))
            }
            CleanShape::Stadium(a, b, r) => {
                let d = b - a;
                let l = d.norm();
                let u = if l > 0.0 && l.is_finite() {
                    d / l
                } else {
                    Vector2::x()
                };
                let w = perp(&u) * *r;
                // Counter-clockwise in the model: the flip of y keeps the visual turn but makes screen
                // angles decrease, hence sweep flag 0 (and 1 for the cone's clockwise arc).
                let p1 = map(&(a - w))?;
                let p2 = map(&(b - w))?;
                let p3 = map(&(b + w))?;
                let p4 = map(&(a + w))?;
                let rp = len(*r)?;
                let data = Data::new()
                    .move_to(p1)
                    .line_to(p2)
                    .elliptical_arc_to((rp, rp, 0, 0, 0, p3.0, p3.1))
                    .line_to(p4)
                    .elliptical_arc_to((rp, rp, 0, 0, 0, p1.0, p1.1))
                    .close();
                Some(ShapeNode::Path(Path::new().set("d", data)))
            }
        }
    }
}

/// A shape's element: either kind accepts the same styling.
enum ShapeNode {
    Path(Path),
    Circle(Circle),
}

impl ShapeNode {
    fn set(self, name: &str, value: impl Into<svg::node::Value>) -> ShapeNode {
        match self {
            ShapeNode::Path(p) => ShapeNode::Path(p.set(name, value)),
            ShapeNode::Circle(c) => ShapeNode::Circle(c.set(name, value)),
        }
    }
}

impl From<ShapeNode> for Box<dyn svg::Node> {
    fn from(n: ShapeNode) -> Self {
        match n {
            ShapeNode::Path(p) => Box::new(p),
            ShapeNode::Circle(c) => Box::new(c),
        }
    }
}

/// An axis-aligned box of finite points.
#[derive(Clone, Copy, Debug)]
struct BBox {
    min: Point2,
    max: Point2,
}

impl Default for BBox {
    fn default() -> Self {
        BBox {
            min: Point2::new(Real::INFINITY, Real::INFINITY),
            max: Point2::new(Real::NEG_INFINITY, Real::NEG_INFINITY),
        }
    }
}

impl BBox {
    fn add(&mut self, p: &Point2) {
        if finite_point(p) {
            self.min = Point2::new(self.min.x.min(p.x), self.min.y.min(p.y));
            self.max = Point2::new(self.max.x.max(p.x), self.max.y.max(p.y));
        }
    }
    fn is_empty(&self) -> bool {
        !(self.min.x <= self.max.x && self.min.y <= self.max.y)
    }
    fn size(&self) -> (Real, Real) {
        if self.is_empty() {
            (0.0, 0.0)
        } else {
            (self.max.x - self.min.x, self.max.y - self.min.y)
        }
    }
    fn center(&self) -> (Real, Real) {
        if self.is_empty() {
            (0.0, 0.0)
        } else {
            (
                0.5 * self.min.x + 0.5 * self.max.x,
                0.5 * self.min.y + 0.5 * self.max.y,
            )
        }
    }
}

/// Whether a point is finite and not absurdly far (so that differences stay finite).
fn finite_point(p: &Point2) -> bool {
    p.x.is_finite() && p.y.is_finite() && p.x.abs() < HUGE && p.y.abs() < HUGE
}

/// A pixel value rounded to 0.01 px (short, stable output).
fn px(v: Real) -> f32 {
    if v.is_finite() {
        ((v * 100.0).round() / 100.0) as f32
    } else {
        0.0
    }
}

/// The contact's legend label, or a default one.
fn contact_label(c: &PictureContact, k: usize) -> String {
    let l = clean_text(&c.label);
    if l.trim().is_empty() {
        format!("c{}", k + 1)
    } else {
        l.trim().to_string()
    }
}

/// Text without characters XML forbids (control characters become spaces).
fn clean_text(s: &str) -> String {
    s.chars()
        .map(|c| if c.is_control() { ' ' } else { c })
        .filter(|c| !matches!(c, '\u{FFFE}' | '\u{FFFF}'))
        .collect()
}

/// A rough width of a text line, in pixels.
fn text_width(s: &str, font: Real) -> Real {
    0.6 * font * s.chars().count() as Real
}

/// A `<text>` element.
fn text(content: &str, x: Real, y: Real, font: Real, anchor: &str) -> Text {
    Text::new(content)
        .set("x", px(x))
        .set("y", px(y))
        .set("font-size", font)
        .set("text-anchor", anchor)
        .set("fill", "#000000")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rect(x0: Real, y0: Real, x1: Real, y1: Real) -> Shape {
        Shape::polygon(vec![
            Point2::new(x0, y0),
            Point2::new(x1, y0),
            Point2::new(x1, y1),
            Point2::new(x0, y1),
        ])
    }

    fn contact(x: Real, y: Real, nx: Real, ny: Real, mu: Real, label: &str) -> PictureContact {
        PictureContact {
            point: Point2::new(x, y),
            normal: Vector2::new(nx, ny),
            mu,
            label: label.to_string(),
        }
    }

    /// Two rectangles hinged at (0.4, 0), the second rotated by 30°, with four contacts and
    /// regions: the initial grasp and the final one with its ICRs.
    pub(super) fn hinged_picture(scale: Real) -> Picture {
        let s = scale;
        let (c, sn) = (30f64.to_radians().cos(), 30f64.to_radians().sin());
        let rot = |x: Real, y: Real| Point2::new(s * (0.4 + c * x - sn * y), s * (sn * x + c * y));
        let link2 = Shape::polygon(vec![
            rot(-0.05, -0.05),
            rot(0.35, -0.05),
            rot(0.35, 0.05),
            rot(-0.05, 0.05),
        ]);
        let bodies = vec![
            PictureBody {
                name: "base".into(),
                shapes: vec![rect(0.0, -0.05 * s, 0.45 * s, 0.05 * s)],
            },
            PictureBody {
                name: "blade".into(),
                shapes: vec![
                    link2,
                    Shape::Circle {
                        center: rot(0.35, 0.0),
                        radius: 0.05 * s,
                    },
                ],
            },
        ];
        let n2 = Vector2::new(sn, -c); // inward normal of link 2's top side
        let final_contacts = vec![
            contact(0.1 * s, 0.05 * s, 0.0, -1.0, 0.3, "c1 (base)"),
            contact(0.2 * s, -0.05 * s, 0.0, 1.0, 0.3, "c2 (base)"),
            PictureContact {
                point: rot(0.2, 0.05),
                normal: n2,
                mu: 0.3,
                label: "c3 (blade)".into(),
            },
            PictureContact {
                point: rot(0.4, 0.0),
                normal: Vector2::new(-c, -sn),
                mu: 0.0,
                label: "c4 (blade tip)".into(),
            },
        ];
        let mut initial_contacts = final_contacts.clone();
        initial_contacts[0].point = Point2::new(0.3 * s, 0.05 * s);
        initial_contacts[1].point = Point2::new(0.35 * s, -0.05 * s);
        let run = |a: Point2, b: Point2, n: usize| -> Vec<Point2> {
            (0..=n)
                .map(|i| a + (b - a) * (i as Real / n as Real))
                .collect()
        };
        let regions = vec![
            vec![run(
                Point2::new(0.05 * s, 0.05 * s),
                Point2::new(0.15 * s, 0.05 * s),
                5,
            )],
            vec![
                run(
                    Point2::new(0.12 * s, -0.05 * s),
                    Point2::new(0.22 * s, -0.05 * s),
                    5,
                ),
                vec![Point2::new(0.3 * s, -0.05 * s)],
            ],
            vec![run(rot(0.1, 0.05), rot(0.3, 0.05), 8)],
            vec![(0..=6)
                .map(|i| {
                    let phi = (i as Real - 3.0) * 0.2;
                    rot(0.35 + 0.05 * phi.cos(), 0.05 * phi.sin())
                })
                .collect()],
        ];
        Picture {
            title: "two hinged links, Q = 0.123".into(),
            panels: vec![
                Panel {
                    caption: "a) initial grasp (not FC)".into(),
                    bodies: bodies.clone(),
                    joints: vec![Point2::new(0.4 * s, 0.0)],
                    contacts: initial_contacts,
                    regions: vec![],
                },
                Panel {
                    caption: "b) final grasp and ICRs".into(),
                    bodies,
                    joints: vec![Point2::new(0.4 * s, 0.0)],
                    contacts: final_contacts,
                    regions,
                },
            ],
        }
    }

    /// The trimmed contents of the `<text>` elements.
    fn texts(svg: &str) -> Vec<String> {
        let doc = roxmltree::Document::parse(svg).expect("valid XML");
        doc.descendants()
            .filter(|n| n.has_tag_name("text"))
            .map(|n| n.text().unwrap_or("").trim().to_string())
            .collect()
    }

    fn parses(svg: &str) {
        assert!(svg.starts_with("<svg"), "{}", &svg[..svg.len().min(80)]);
        roxmltree::Document::parse(svg).expect("valid XML");
        assert!(
            !svg.contains("NaN") && !svg.contains("inf"),
            "non-finite number in output"
        );
    }

    #[test]
    fn known_picture_has_the_expected_circles() {
        let svg = render_svg(&hinged_picture(1.0));
        parses(&svg);
        // Per panel: the blade's disc twice (outline and fill passes), 1 joint, 4 dots;
        // panel b adds one single-point region; legend: 4 distinct contact labels.
        let expected = 2 * (2 + 1 + 4) + 1 + 4;
        assert_eq!(svg.matches("<circle").count(), expected);
        assert_eq!(svg.matches("<polyline").count(), 4);
        let texts = texts(&svg);
        assert!(texts.iter().any(|t| t == "c4 (blade tip)"));
        assert!(texts.iter().any(|t| t == "a) initial grasp (not FC)"));
        assert!(texts.iter().any(|t| t == "two hinged links, Q = 0.123"));
    }

    #[test]
    fn scale_invariant() {
        // A 2 cm object and the same object 1024 times larger draw identically.
        let small = render_svg(&hinged_picture(0.04));
        let large = render_svg(&hinged_picture(0.04 * 1024.0));
        assert_eq!(small, large);
    }

    #[test]
    fn cone_opens_outside() {
        // A contact on the top side of a box, inward normal −y: the cone must be above the dot,
        // i.e. at smaller SVG y.
        let panel = Panel {
            bodies: vec![PictureBody {
                name: "b".into(),
                shapes: vec![rect(0.0, 0.0, 1.0, 1.0)],
            }],
            contacts: vec![contact(0.5, 1.0, 0.0, -1.0, 0.5, "c1")],
            ..Panel::default()
        };
        let view = View::of_panel(&panel);
        let cone = Cone::of(&panel.contacts[0], view.size).unwrap();
        assert!(cone.tip.y > 1.0 && cone.e1.y > 1.0 && cone.e2.y > 1.0);
        let svg = render_svg(&Picture {
            title: String::new(),
            panels: vec![panel],
        });
        parses(&svg);
    }

    #[test]
    fn nan_does_not_panic() {
        let nan = Real::NAN;
        let mut pic = hinged_picture(1.0);
        let p = &mut pic.panels[1];
        p.bodies.push(PictureBody {
            name: "bad".into(),
            shapes: vec![
                Shape::Polygon {
                    vertices: vec![Point2::new(nan, 0.0), Point2::new(1.0, 1.0)],
                },
                Shape::Circle {
                    center: Point2::new(0.0, 0.0),
                    radius: nan,
                },
                Shape::Stadium {
                    a: Point2::origin(),
                    b: Point2::new(Real::INFINITY, 0.0),
                    radius: 1.0,
                },
                Shape::Polygon { vertices: vec![] },
            ],
        });
        p.joints.push(Point2::new(nan, nan));
        p.contacts.push(contact(nan, 0.0, 0.0, 1.0, 0.2, "bad"));
        p.contacts
            .push(contact(0.0, 0.0, nan, 1.0, nan, "bad normal"));
        p.contacts
            .push(contact(0.0, 0.0, 0.0, 0.0, Real::INFINITY, "zero normal"));
        p.regions.push(vec![vec![
            Point2::new(nan, 1.0),
            Point2::new(0.0, 0.0),
            Point2::new(1e300, 0.0),
        ]]);
        parses(&render_svg(&pic));

        let all_nan = Picture {
            title: "nan\u{0}title".into(),
            panels: vec![Panel {
                caption: "<&\"'>".into(),
                joints: vec![Point2::new(nan, nan)],
                contacts: vec![contact(nan, nan, nan, nan, nan, "x")],
                regions: vec![vec![vec![Point2::new(nan, nan)]]],
                ..Panel::default()
            }],
        };
        parses(&render_svg(&all_nan));
    }

    #[test]
    fn empty_and_degenerate_pictures_render() {
        parses(&render_svg(&Picture::default()));
        parses(&render_svg(&Picture {
            title: "t".into(),
            panels: vec![Panel::default(); 3],
        }));
        // A single point, and a zero-size body.
        let point = Panel {
            contacts: vec![contact(5.0, 5.0, 1.0, 0.0, 0.4, "")],
            bodies: vec![PictureBody {
                name: String::new(),
                shapes: vec![
                    Shape::Circle {
                        center: Point2::new(5.0, 5.0),
                        radius: 0.0,
                    },
                    Shape::Stadium {
                        a: Point2::new(5.0, 5.0),
                        b: Point2::new(5.0, 5.0),
                        radius: 0.0,
                    },
                ],
            }],
            ..Panel::default()
        };
        let svg = render_svg(&Picture {
            title: String::new(),
            panels: vec![point],
        });
        parses(&svg);
        assert!(texts(&svg).iter().any(|t| t == "c1"));
        // Extreme coordinates.
        let far = Panel {
            joints: vec![Point2::new(-1e149, 0.0), Point2::new(1e149, 1e-300)],
            contacts: vec![contact(1e-320, 0.0, 0.0, 1.0, 1e300, "c")],
            ..Panel::default()
        };
        parses(&render_svg(&Picture {
            title: String::new(),
            panels: vec![far],
        }));
    }
}
