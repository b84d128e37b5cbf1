//! The SVG picture of a posed spatial object (docs/spatial.md §12): three orthographic views and
//! an isometric one, the triangles painter-sorted and flat shaded by their normals, each body in
//! its own tint; the joint axes as dash-dotted lines; every contact as a dot with its inward
//! normal as an arrow (the finger's push) and its label; each contact's patch (its independent
//! contact region on the surface) as small dots in the contact's colour, the weakest named; a
//! legend and a scale bar.
//!
//! The bytes are stable for tests: every number is written with a fixed number of decimals, the
//! sort is total (ties keep the input order) and nothing depends on a hash order. Meshes of many
//! triangles are decimated for drawing ([`MAX_DRAWN_TRIANGLES`]) by vertex clustering, so a
//! dataset object's picture stays a few megabytes. Non-finite items are skipped, never a panic.

use super::kinematics::PosedSpatial;
use super::model::SpatialJointKind;
use super::prepare::PreparedSpatial;
use super::report::SpatialReport;
use super::shapes::{normal_of, transformed, Triangle};
use crate::math::{Point3, Real, Vector3};
use std::collections::HashMap;
use std::fmt::Write;
use svg::node::element::{Circle, Group, Line, Path, Polygon, Rectangle, Style, Text};
use svg::Document;

/// Triangles a picture draws at most, over every body (each view draws them all).
pub const MAX_DRAWN_TRIANGLES: usize = 4000;

/// The contact palette (Tableau 10, as the planar pictures): contact `k` is colour `k % 10`.
const PALETTE: [&str; 10] = [
    "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
    "#bcbd22", "#17becf",
];
/// Body tints, light and muted so the contacts' saturated colours stand out on them.
const TINTS: [[u8; 3]; 8] = [
    [176, 190, 208],
    [222, 196, 160],
    [178, 206, 170],
    [214, 180, 206],
    [222, 216, 150],
    [160, 206, 204],
    [206, 170, 160],
    [190, 190, 190],
];

/// A view's square side, in pixels.
const VIEW: Real = 360.0;
/// Outer padding and the gap between views, in pixels.
const PAD: Real = 16.0;
const TITLE_FONT: Real = 16.0;
const CAPTION_FONT: Real = 12.0;
const LEGEND_FONT: Real = 12.0;
/// The legend's row height, in pixels.
const ROW: Real = 18.0;
/// A contact arrow's length, as a share of the drawing's model size.
const ARROW: Real = 0.14;
/// A joint axis is drawn this share of the model size to each side of its anchor.
const AXIS_HALF: Real = 0.12;
/// Coordinates beyond this magnitude are treated as non-finite.
const HUGE: Real = 1e150;

/// A body to draw: its name and its triangles in the world frame.
#[derive(Clone, Debug, Default)]
pub struct PictureMesh {
    /// The body's name (the legend's).
    pub name: String,
    /// Its triangles, posed (decimated for drawing when the object has many).
    pub triangles: Vec<Triangle>,
}

/// A contact to draw.
#[derive(Clone, Debug)]
pub struct PictureContact3 {
    /// The contact point.
    pub point: Point3,
    /// The inward unit normal (the arrow points along it, into the surface).
    pub normal: Vector3,
    /// The legend's label, such as `c1 lid:12`; its first word is written by the arrow.
    pub label: String,
}

/// A joint axis to draw: the line through `anchor` along `axis`.
#[derive(Clone, Debug)]
pub struct PictureAxis {
    /// The joint's anchor `Q_j`.
    pub anchor: Point3,
    /// The unit axis `a_j`.
    pub axis: Vector3,
    /// Whether it is a slider (drawn with an arrow head) rather than a hinge.
    pub prismatic: bool,
}

/// A contact's patch to draw: the surface samples of its independent contact region.
#[derive(Clone, Debug)]
pub struct PicturePatch {
    /// The contact it belongs to (an index into [`SpatialPicture::contacts`]); it is drawn in
    /// that contact's colour.
    pub contact: usize,
    /// The samples' positions in the world frame.
    pub points: Vec<Point3>,
    /// The samples' inward unit normals, as the contacts' (one a point; the page lifts each dot
    /// off the surface against its normal, so that the surface does not hide it).
    pub normals: Vec<Vector3>,
    /// The share of its body's surface area the patch covers, from 0 to 1.
    pub share: Real,
    /// Where to aim the finger (an index into `points`: the sample with the largest geodesic
    /// radius inside the patch, docs/spatial.md §14), drawn as a ring; `None` draws none.
    pub aim: Option<usize>,
    /// How far a finger aimed there may slip and stay in the patch (model units); the page draws
    /// a circle that wide round the aim.
    pub aim_radius: Real,
}

/// A whole picture: a title, the bodies, the joint axes, the contacts and their patches.
#[derive(Clone, Debug, Default)]
pub struct SpatialPicture {
    /// Shown at the top.
    pub title: String,
    /// The bodies, each in tint `k % 8`.
    pub bodies: Vec<PictureMesh>,
    /// The joint axes.
    pub axes: Vec<PictureAxis>,
    /// The contacts; contact `k` is drawn in palette colour `k % 10`.
    pub contacts: Vec<PictureContact3>,
    /// The cell of the vertex clustering that decimated the bodies (0: drawn as they are).
    pub decimation_cell: Real,
    /// The contacts' patches, drawn under the contacts (none for a grasp without regions).
    pub patches: Vec<PicturePatch>,
    /// Which of [`SpatialPicture::patches`] is the weakest (the smallest share), named in the
    /// legend; an index past the patches names none.
    pub weakest: Option<usize>,
}

impl SpatialPicture {
    /// The picture with `patches` drawn under its contacts and `weakest` (an index into
    /// `patches`) named in the legend as `weakest: contact k, x % of its body's area`.
    pub fn with_patches(mut self, patches: Vec<PicturePatch>, weakest: Option<usize>) -> Self {
        self.patches = patches;
        self.weakest = weakest;
        self
    }

    /// The weakest patch, when [`SpatialPicture::weakest`] names one.
    pub fn weakest_patch(&self) -> Option<&PicturePatch> {
        self.weakest.and_then(|w| self.patches.get(w))
    }

    /// The legend's line on the weakest patch, `weakest: contact k, x % of its body's area`
    /// (`k` from 1, as the contacts' labels), so that every picture of it says the same.
    pub fn weakest_line(&self) -> Option<String> {
        self.weakest_patch().map(weakest_text)
    }
}

/// The bodies of `posed` as the picture draws them: posed, and decimated together to at most
/// `budget` triangles. Returns them with the clustering cell (0 when nothing was decimated).
fn drawn_bodies(posed: &PosedSpatial<'_>, budget: usize) -> (Vec<PictureMesh>, Real) {
    let m = posed.model;
    let bodies: Vec<PictureMesh> = m
        .bodies
        .iter()
        .zip(&posed.body_poses)
        .map(|(b, pose)| PictureMesh {
            name: b.name.clone(),
            triangles: b.triangles.iter().map(|t| transformed(pose, t)).collect(),
        })
        .collect();
    let total: usize = bodies.iter().map(|b| b.triangles.len()).sum();
    if total <= budget {
        return (bodies, 0.0);
    }
    let (lo, hi) = bounds(bodies.iter().flat_map(|b| b.triangles.iter().flatten()));
    let mut cell = (hi - lo).norm() / 400.0;
    loop {
        let decimated: Vec<PictureMesh> = bodies
            .iter()
            .map(|b| PictureMesh {
                name: b.name.clone(),
                triangles: cluster(&b.triangles, cell),
            })
            .collect();
        if decimated.iter().map(|b| b.triangles.len()).sum::<usize>() <= budget
            || cell.is_nan()
            || cell <= 0.0
        {
            return (decimated, cell);
        }
        cell *= 1.25;
    }
}

/// The smallest and largest coordinates of finite points.
fn bounds<'a>(points: impl Iterator<Item = &'a Point3>) -> (Point3, Point3) {
    let mut lo = Point3::new(Real::INFINITY, Real::INFINITY, Real::INFINITY);
    let mut hi = -lo;
    for p in points.filter(|p| finite(p)) {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    if lo.x > hi.x {
        (Point3::origin(), Point3::origin())
    } else {
        (lo, hi)
    }
}

fn finite(p: &Point3) -> bool {
    p.iter().all(|c| c.is_finite() && c.abs() < HUGE)
}

/// Vertex clustering: every corner moves to the mean of the corners in its cubic cell of side
/// `cell`; triangles whose corners fall in fewer than three cells, or repeat an earlier
/// triangle's cells, are dropped. Deterministic: cells are numbered in first-seen order.
fn cluster(triangles: &[Triangle], cell: Real) -> Vec<Triangle> {
    let key = |p: &Point3| {
        let c = p.coords / cell;
        (c.x.floor() as i64, c.y.floor() as i64, c.z.floor() as i64)
    };
    let mut ids: HashMap<(i64, i64, i64), usize> = HashMap::new();
    let mut sums: Vec<(Vector3, usize)> = vec![];
    let mut corners: Vec<[usize; 3]> = Vec::with_capacity(triangles.len());
    for t in triangles {
        if !t.iter().all(finite) {
            continue;
        }
        let c = t.map(|p| {
            let next = ids.len();
            let id = *ids.entry(key(&p)).or_insert(next);
            if id == sums.len() {
                sums.push((Vector3::zeros(), 0));
            }
            sums[id].0 += p.coords;
            sums[id].1 += 1;
            id
        });
        corners.push(c);
    }
    let mean: Vec<Point3> = sums
        .iter()
        .map(|(s, n)| Point3::from(s / *n as Real))
        .collect();
    let mut seen = std::collections::HashSet::new();
    corners
        .into_iter()
        .filter(|c| c[0] != c[1] && c[1] != c[2] && c[0] != c[2])
        .filter(|c| {
            let mut k = *c;
            k.sort_unstable();
            seen.insert(k)
        })
        .map(|c| c.map(|i| mean[i]))
        .collect()
}

/// The joint axes of `posed`.
fn axes_of(posed: &PosedSpatial<'_>) -> Vec<PictureAxis> {
    posed
        .model
        .joints
        .iter()
        .enumerate()
        .map(|(j, joint)| PictureAxis {
            anchor: posed.anchors[j],
            axis: posed.axes[j],
            prismatic: joint.kind == SpatialJointKind::Prismatic,
        })
        .collect()
}

/// The picture of `posed` with no contacts, titled `title`.
pub fn model_picture(posed: &PosedSpatial<'_>, title: &str) -> SpatialPicture {
    let (bodies, decimation_cell) = drawn_bodies(posed, MAX_DRAWN_TRIANGLES);
    SpatialPicture {
        title: title.to_string(),
        bodies,
        axes: axes_of(posed),
        contacts: vec![],
        decimation_cell,
        patches: vec![],
        weakest: None,
    }
}

/// The picture of a spatial analysis from its report (`analysis_report`): the grasp as
/// [`grasp_picture`] draws it, with each patch's samples in its contact's colour and the weakest
/// named.
pub fn analysis_picture(
    prepared: &PreparedSpatial<'_>,
    grasp: &[usize],
    report: &SpatialReport,
) -> SpatialPicture {
    let icrs = report.icrs.as_deref().unwrap_or_default();
    let point = |p: &[Real; 3]| Point3::new(p[0], p[1], p[2]);
    let vector = |v: &[Real; 3]| Vector3::new(v[0], v[1], v[2]);
    let patches = icrs
        .iter()
        .map(|p| PicturePatch {
            contact: p.contact,
            points: p.points.iter().map(point).collect(),
            normals: p.normals.iter().map(vector).collect(),
            share: p.area_fraction,
            aim: p.indices.iter().position(|&i| i == p.aim.index),
            aim_radius: p.aim.radius,
        })
        .collect();
    grasp_picture(prepared, grasp, report)
        .with_patches(patches, icrs.iter().position(|p| p.weakest))
}

/// The picture of a checked grasp: the posed object, the contacts of `grasp` (global sample
/// indices) labelled `c1 BODY:INDEX, ...`, and a title with the verdict from `report`.
pub fn grasp_picture(
    prepared: &PreparedSpatial<'_>,
    grasp: &[usize],
    report: &SpatialReport,
) -> SpatialPicture {
    let verdict = match &report.grasp {
        Some(g) => match g.quality {
            Some(q) if g.hull.method == "lp-bound" => {
                format!("force closure, Q >= {q:.4} (lp-bound)")
            }
            Some(q) => format!("force closure, Q = {q:.4}"),
            None => "not force closure".to_string(),
        },
        None => String::new(),
    };
    let title = format!(
        "{}: {verdict}, mu = {}, {}-edge pyramids",
        report.model.name, report.settings.mu, report.settings.cone_edges
    );
    let mut picture = model_picture(&prepared.posed, &title);
    let m = prepared.posed.model;
    picture.contacts = grasp
        .iter()
        .enumerate()
        .map(|(k, &i)| {
            let (b, index) = prepared.local(i);
            PictureContact3 {
                point: prepared.table.points[i],
                normal: prepared.table.normals[i],
                label: format!("c{} {}:{index}", k + 1, m.bodies[b].name),
            }
        })
        .collect();
    picture
}

/// An orthographic view: the screen's right and up directions and the direction toward the
/// viewer, all unit and orthogonal, in the world frame.
struct View {
    caption: &'static str,
    right: Vector3,
    up: Vector3,
    toward: Vector3,
}

impl View {
    /// The view from direction `toward` (from the object to the viewer), `z` up on screen
    /// (the top view, looking down, has `y` up).
    fn new(caption: &'static str, toward: Vector3) -> View {
        let toward = toward.normalize();
        let right = Vector3::z().cross(&toward);
        let right = if right.norm() < 1e-9 {
            Vector3::x()
        } else {
            right.normalize()
        };
        View {
            caption,
            right,
            up: toward.cross(&right),
            toward,
        }
    }

    /// Screen coordinates (right, up) and depth (larger is nearer the viewer).
    fn project(&self, p: &Point3) -> (Real, Real, Real) {
        (
            p.coords.dot(&self.right),
            p.coords.dot(&self.up),
            p.coords.dot(&self.toward),
        )
    }
}

/// The four views: front (from −y), side (from +x), top (from +z) and isometric (from
/// `(1, −1, 1)`), URDF's `z` up.
fn views() -> [View; 4] {
    [
        View::new("front (from -y)", -Vector3::y()),
        View::new("side (from +x)", Vector3::x()),
        View::new("top (from +z)", Vector3::z()),
        View::new("isometric (from +x, -y, +z)", Vector3::new(1.0, -1.0, 1.0)),
    ]
}

/// A pixel value with two decimals, `-0.00` as `0.00`.
fn num(v: Real) -> String {
    let s = format!("{:.2}", if v.is_finite() { v } else { 0.0 });
    if s == "-0.00" {
        "0.00".into()
    } else {
        s
    }
}

/// The colour contact `k` (from 0) and its patch are drawn in, `#rrggbb`: every picture of a
/// grasp, the SVG and the page, colours it alike.
pub fn contact_colour(k: usize) -> &'static str {
    PALETTE[k % PALETTE.len()]
}

/// Body `b`'s tint as the SVG's legend shows it, `#rrggbb` (its faces are this tint shaded).
pub fn body_colour(b: usize) -> String {
    shade(b, 0.8)
}

/// `#rrggbb` of the body tint `k` lit at `light` (0 to 1).
fn shade(k: usize, light: Real) -> String {
    let t = TINTS[k % TINTS.len()];
    let f = 0.55 + 0.45 * light.clamp(0.0, 1.0);
    let c = t.map(|v| ((v as Real * f).round().clamp(0.0, 255.0)) as u8);
    format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2])
}

/// A view's placement on the page: model (right, up) to pixels.
struct Frame {
    left: Real,
    top: Real,
    scale: Real,
    centre: (Real, Real),
}

impl Frame {
    fn map(&self, x: Real, y: Real) -> (Real, Real) {
        (
            self.left + VIEW / 2.0 + (x - self.centre.0) * self.scale,
            self.top + VIEW / 2.0 - (y - self.centre.1) * self.scale,
        )
    }
}

/// Everything a view draws besides its triangles, in model units: the size the arrows and axes
/// are made from.
fn model_size(p: &SpatialPicture) -> Real {
    let (lo, hi) = bounds(
        p.bodies
            .iter()
            .flat_map(|b| b.triangles.iter().flatten())
            .chain(p.contacts.iter().map(|c| &c.point)),
    );
    let s = (hi - lo).norm();
    if s > 0.0 && s.is_finite() {
        s
    } else {
        1.0
    }
}

/// The points a view must hold: every corner, contact, arrow tail and axis end.
fn extent_points(p: &SpatialPicture, size: Real) -> Vec<Point3> {
    let mut pts: Vec<Point3> = p
        .bodies
        .iter()
        .flat_map(|b| b.triangles.iter().flatten().copied())
        .collect();
    for c in &p.contacts {
        pts.push(c.point);
        pts.push(c.point - c.normal * ARROW * size);
    }
    for a in &p.axes {
        pts.push(a.anchor + a.axis * AXIS_HALF * size);
        pts.push(a.anchor - a.axis * AXIS_HALF * size);
    }
    pts.extend(
        p.patches
            .iter()
            .flat_map(|patch| patch.points.iter().copied()),
    );
    pts.retain(finite);
    pts
}

/// Renders the picture as a complete SVG document: a 2 × 2 grid of views under the title, the
/// legend below. Never panics: non-finite items are skipped.
pub fn render_spatial_svg(p: &SpatialPicture) -> String {
    let views = views();
    let size = model_size(p);
    let pts = extent_points(p, size);
    // One scale for every view, so the scale bar reads the same in each.
    let spans: Vec<((Real, Real), (Real, Real))> = views
        .iter()
        .map(|v| {
            let (mut x0, mut x1, mut y0, mut y1) = (
                Real::INFINITY,
                -Real::INFINITY,
                Real::INFINITY,
                -Real::INFINITY,
            );
            for q in &pts {
                let (x, y, _) = v.project(q);
                (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
            }
            if x0 > x1 {
                ((0.0, 0.0), (0.0, 0.0))
            } else {
                ((x0, x1), (y0, y1))
            }
        })
        .collect();
    let widest = spans
        .iter()
        .map(|((x0, x1), (y0, y1))| (x1 - x0).max(y1 - y0))
        .fold(0.0, Real::max);
    let scale = if widest > 0.0 {
        (VIEW - 40.0) / widest
    } else {
        1.0
    };
    let (legend, legend_rows) = legend_rows(p);
    let pieces = drawn_pieces(p, size);
    let width = 2.0 * VIEW + 3.0 * PAD;
    let title_h = TITLE_FONT + PAD;
    let grid_top = PAD + title_h;
    let height =
        grid_top + 2.0 * (VIEW + CAPTION_FONT + 8.0) + PAD + legend_rows as Real * ROW + PAD;
    let mut doc = Document::new()
        .set("width", num(width))
        .set("height", num(height))
        .set("viewBox", format!("0 0 {} {}", num(width), num(height)))
        .set("font-family", "DejaVu Sans, Helvetica, Arial, sans-serif")
        .add(Style::new(
            ".e{fill:none;stroke:#303030;stroke-opacity:0.55;stroke-width:0.7;stroke-linecap:round}",
        ))
        .add(
            Rectangle::new()
                .set("x", 0)
                .set("y", 0)
                .set("width", num(width))
                .set("height", num(height))
                .set("fill", "#ffffff"),
        )
        .add(
            text(
                &fit(&clean(&p.title), width - 2.0 * PAD, TITLE_FONT),
                width / 2.0,
                PAD + TITLE_FONT,
                TITLE_FONT,
                "middle",
            )
            .set("font-weight", "bold"),
        );
    for (k, (view, ((x0, x1), (y0, y1)))) in views.iter().zip(&spans).enumerate() {
        let left = PAD + (k % 2) as Real * (VIEW + PAD);
        let top = grid_top + (k / 2) as Real * (VIEW + CAPTION_FONT + 8.0);
        let frame = Frame {
            left,
            top,
            scale,
            centre: ((x0 + x1) / 2.0, (y0 + y1) / 2.0),
        };
        doc = doc.add(draw_view(p, view, &frame, size, &pieces));
        doc = doc.add(
            text(
                view.caption,
                left + VIEW / 2.0,
                top + VIEW + CAPTION_FONT + 2.0,
                CAPTION_FONT,
                "middle",
            )
            .set("fill", "#333333"),
        );
    }
    let legend_top = grid_top + 2.0 * (VIEW + CAPTION_FONT + 8.0) + PAD;
    doc = doc.add(draw_legend(&legend, legend_top));
    doc.to_string()
}

/// `s` shortened to fit `width` pixels at `font` (0.65 em a character: bold titles run a little
/// wider than body text): a title `NAME: rest` loses the middle of its name to an ellipsis first
/// (a dataset's `partnet_<hash>` names are long, the verdict after them matters), then the end
/// of the rest.
fn fit(s: &str, width: Real, font: Real) -> String {
    let max = (width / (0.65 * font)).floor().max(1.0) as usize;
    let chars: Vec<char> = s.chars().collect();
    let n = chars.len();
    if n <= max {
        return s.to_string();
    }
    if let Some(colon) = s.find(": ").map(|b| s[..b].chars().count()) {
        let rest = n - colon;
        if rest + 9 <= max {
            let keep = max - rest - 1;
            let head = keep.div_ceil(2);
            let tail = keep - head;
            let mut out: String = chars[..head].iter().collect();
            out.push('…');
            out.extend(&chars[colon - tail..]);
            return out;
        }
    }
    let mut out: String = chars[..max - 1].iter().collect();
    out.push('…');
    out
}

/// Text without characters XML forbids.
fn clean(s: &str) -> String {
    s.chars()
        .map(|c| if c.is_control() { ' ' } else { c })
        .filter(|c| !matches!(c, '\u{FFFE}' | '\u{FFFF}'))
        .collect()
}

fn text(content: &str, x: Real, y: Real, font: Real, anchor: &str) -> Text {
    Text::new(content)
        .set("x", num(x))
        .set("y", num(y))
        .set("font-size", num(font))
        .set("text-anchor", anchor)
        .set("fill", "#000000")
}

fn line(a: (Real, Real), b: (Real, Real), colour: &str, width: Real) -> Line {
    Line::new()
        .set("x1", num(a.0))
        .set("y1", num(a.1))
        .set("x2", num(b.0))
        .set("y2", num(b.1))
        .set("stroke", colour)
        .set("stroke-width", num(width))
}

/// One drawn triangle of a view: its pixels, depth, body and light.
struct Flat {
    corners: [(Real, Real); 3],
    screen: [(Real, Real); 3],
    depth: [Real; 3],
    body: usize,
    light: Real,
    /// Which of its edges (corner `k` to `k + 1`) are drawn as lines: creases and borders.
    creases: [bool; 3],
    /// Its corners in the world, which name its edges.
    world: Triangle,
}

/// The cosine of the smallest angle between two faces' normals that makes their common edge a
/// crease drawn as a line (40°); an edge of one face (a border of an open mesh), or of more
/// than two, is drawn too.
const CREASE_COS: Real = 0.766;

/// Which edges of each triangle are creases or borders: edges are matched by their corners'
/// positions (rounded to `weld`), so a triangle soup's duplicated corners join too. Normals are
/// compared up to sign, since soups wind some triangles the other way.
fn creases(triangles: &[Triangle], weld: Real) -> (Vec<[bool; 3]>, bool) {
    let key = |p: &Point3| self_key(p, weld);
    let normals: Vec<Vector3> = triangles
        .iter()
        .map(|t| {
            normal_of(t)
                .try_normalize(0.0)
                .unwrap_or_else(Vector3::zeros)
        })
        .collect();
    let mut edges: HashMap<(CornerKey, CornerKey), Vec<(usize, usize)>> = HashMap::new();
    for (i, t) in triangles.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (key(&t[k]), key(&t[(k + 1) % 3]));
            edges
                .entry(if a < b { (a, b) } else { (b, a) })
                .or_default()
                .push((i, k));
        }
    }
    // Wound outward and closed: every edge is run as often one way as the other (so a closed
    // surface, its neighbours wound alike) and the enclosed volume is positive. The faces of such
    // a body turned away from the viewer are hidden by its others, and are not drawn.
    let mut balanced = 0usize;
    for (key, sides) in &edges {
        let forward = sides
            .iter()
            .filter(|&&(i, k)| key.0 == self_key(&triangles[i][k], weld))
            .count();
        if 2 * forward == sides.len() {
            balanced += 1;
        }
    }
    let volume: Real = triangles
        .iter()
        .map(|t| t[0].coords.dot(&t[1].coords.cross(&t[2].coords)))
        .sum();
    let closed =
        !edges.is_empty() && balanced as Real >= CLOSED_SHARE * edges.len() as Real && volume > 0.0;
    let mut out = vec![[false; 3]; triangles.len()];
    for sides in edges.values() {
        let crease = match sides.as_slice() {
            [(i, _), (j, _)] => normals[*i].dot(&normals[*j]).abs() < CREASE_COS,
            _ => true,
        };
        if crease {
            for &(i, k) in sides {
                out[i][k] = true;
            }
        }
    }
    (out, closed)
}

/// The share of a body's edges that must be balanced ([`creases`]) for its back faces to be
/// left out.
const CLOSED_SHARE: Real = 0.9;

/// A corner's position rounded to a grid, which names it among the triangles.
type CornerKey = (i64, i64, i64);

/// A corner's key for [`creases`], rounded to `weld`.
fn self_key(p: &Point3, weld: Real) -> CornerKey {
    let c = p.coords / weld;
    (c.x.round() as i64, c.y.round() as i64, c.z.round() as i64)
}

/// A drawn piece of a triangle and which of its edges are drawn as lines.
type Piece = (Triangle, [bool; 3]);

/// Splits `t` (with its edges' crease flags) by longest-edge bisection until no edge is longer
/// than `max_edge`: the painter's sort is by centroid, which fails where a large triangle and a
/// small one overlap (a cabinet's top over the drawer inside it); pieces of one size sort right.
/// The halves of a split edge keep its flag; the new inner edge is never a crease.
fn refine(t: &Triangle, flags: [bool; 3], max_edge: Real, out: &mut Vec<Piece>) {
    let mut stack = vec![(*t, flags)];
    while let Some((t, f)) = stack.pop() {
        let e = [0, 1, 2].map(|k| (t[(k + 1) % 3] - t[k]).norm());
        let k = (0..3)
            .max_by(|&a, &b| e[a].total_cmp(&e[b]))
            .expect("three edges");
        if e[k].is_nan() || e[k] <= max_edge {
            out.push((t, f));
            continue;
        }
        let (a, b, c) = (t[k], t[(k + 1) % 3], t[(k + 2) % 3]);
        let m = nalgebra::center(&a, &b);
        let (fab, fbc, fca) = (f[k], f[(k + 1) % 3], f[(k + 2) % 3]);
        stack.push(([m, b, c], [fab, fbc, false]));
        stack.push(([a, m, c], [fab, false, fca]));
    }
}

/// Objects of at most this many triangles are [`refine`]d for drawing.
const REFINED_UP_TO: usize = MAX_DRAWN_TRIANGLES / 4;

/// Every body's triangles as drawn: crease flags from the whole body ([`creases`]), and whether
/// its back faces are left out; for an object of at most [`REFINED_UP_TO`] triangles,
/// [`refine`]d to an eighth of the object's size, coarser when that would give more than one
/// and a half times [`MAX_DRAWN_TRIANGLES`] pieces.
fn drawn_pieces(p: &SpatialPicture, size: Real) -> (Vec<Vec<Piece>>, Vec<bool>) {
    let (flags, closed): (Vec<Vec<[bool; 3]>>, Vec<bool>) = p
        .bodies
        .iter()
        .map(|b| creases(&b.triangles, 1e-7 * size))
        .unzip();
    // Objects of few large triangles (built from primitives) are split; dataset meshes are
    // finely cut already, and splitting their large outer faces lets the inner faces just behind
    // them win the sort.
    let total: usize = p.bodies.iter().map(|b| b.triangles.len()).sum();
    let mut max_edge = if total <= REFINED_UP_TO {
        size / 8.0
    } else {
        Real::INFINITY
    };
    loop {
        let pieces: Vec<Vec<Piece>> = p
            .bodies
            .iter()
            .zip(&flags)
            .map(|(b, f)| {
                let mut out = vec![];
                for (t, f) in b.triangles.iter().zip(f) {
                    if t.iter().all(finite) {
                        refine(t, *f, max_edge, &mut out);
                    }
                }
                out
            })
            .collect();
        if pieces.iter().map(Vec::len).sum::<usize>() <= 3 * MAX_DRAWN_TRIANGLES / 2
            || max_edge >= size
        {
            return (pieces, closed);
        }
        max_edge *= 1.5;
    }
}

/// The pieces of `p` as `view` sees them, far first.
fn flats(view: &View, frame: &Frame, (pieces, closed): &(Vec<Vec<Piece>>, Vec<bool>)) -> Vec<Flat> {
    // Light from the viewer's upper left, in view coordinates (right, up, toward).
    let light = Vector3::new(-0.35, 0.45, 0.82).normalize();
    let mut out: Vec<(Real, Flat)> = vec![];
    for (b, body) in pieces.iter().enumerate() {
        for (t, flags) in body {
            if !t.iter().all(finite) {
                continue;
            }
            let n = normal_of(t);
            let len = n.norm();
            if !(len > 0.0 && len.is_finite()) {
                continue;
            }
            let n = n / len;
            let nv = Vector3::new(n.dot(&view.right), n.dot(&view.up), n.dot(&view.toward));
            if closed[b] && nv.z < 0.0 {
                continue;
            }
            let pr = t.map(|q| view.project(&q));
            let screen = pr.map(|(x, y, _)| (x, y));
            let corners = screen.map(|(x, y)| frame.map(x, y));
            // Edge-on triangles cover no pixels.
            let area = (corners[1].0 - corners[0].0) * (corners[2].1 - corners[0].1)
                - (corners[2].0 - corners[0].0) * (corners[1].1 - corners[0].1);
            if area.abs() < 1e-4 {
                continue;
            }
            let depth = pr.map(|(_, _, d)| d);
            let mean = (depth[0] + depth[1] + depth[2]) / 3.0;
            out.push((
                mean,
                Flat {
                    corners,
                    screen,
                    depth,
                    body: b,
                    // Soups wind some triangles inward: light either side alike.
                    light: nv.dot(&light).abs(),
                    creases: *flags,
                    world: *t,
                },
            ));
        }
    }
    // Stable: equal depths keep the bodies' and triangles' order.
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out.into_iter().map(|(_, f)| f).collect()
}

/// Whether some triangle covers the screen point `(x, y)` nearer the viewer than `depth + eps`.
fn hidden(flats: &[Flat], x: Real, y: Real, depth: Real, eps: Real) -> bool {
    flats.iter().any(|f| {
        let [a, b, c] = f.screen;
        let det = (b.0 - a.0) * (c.1 - a.1) - (c.0 - a.0) * (b.1 - a.1);
        if det.abs() < 1e-300 {
            return false;
        }
        let u = ((x - a.0) * (c.1 - a.1) - (c.0 - a.0) * (y - a.1)) / det;
        let v = ((b.0 - a.0) * (y - a.1) - (x - a.0) * (b.1 - a.1)) / det;
        if u < 0.0 || v < 0.0 || u + v > 1.0 {
            return false;
        }
        let d = f.depth[0] + u * (f.depth[1] - f.depth[0]) + v * (f.depth[2] - f.depth[0]);
        d > depth + eps
    })
}

fn draw_view(
    p: &SpatialPicture,
    view: &View,
    frame: &Frame,
    size: Real,
    pieces: &(Vec<Vec<Piece>>, Vec<bool>),
) -> Group {
    let mut g = Group::new().add(
        Rectangle::new()
            .set("x", num(frame.left))
            .set("y", num(frame.top))
            .set("width", num(VIEW))
            .set("height", num(VIEW))
            .set("fill", "#fbfbfb")
            .set("stroke", "#dddddd")
            .set("stroke-width", 1),
    );
    let flats = flats(view, frame, pieces);
    g = g.add(draw_mesh(&flats, size));
    g = g.add(draw_axes(p, view, frame, size));
    g = g.add(draw_patches(p, view, frame, size, &flats));
    g = g.add(draw_contacts(p, view, frame, size, &flats));
    if let Some(bar) = scale_bar(frame) {
        g = g.add(bar);
    }
    g
}

/// A view's triangles and crease lines, painter-sorted.
fn draw_mesh(flats: &[Flat], size: Real) -> Group {
    // Each triangle is stroked in its own fill colour, so that anti-aliased seams between
    // neighbours do not show the background through the surface.
    let mut mesh = Group::new()
        .set("class", "mesh")
        .set("stroke-width", "0.6")
        .set("stroke-linejoin", "round");
    // The triangles and their crease lines, far first. A line sorts by its midpoint's depth
    // brought a little toward the viewer, so that it is drawn over the faces it bounds (and
    // coplanar pieces beside it) but under any surface truly in front of it.
    let bias = 0.005 * size;
    let mut items: Vec<(Real, usize, Option<usize>)> = vec![];
    for (i, f) in flats.iter().enumerate() {
        let mean = (f.depth[0] + f.depth[1] + f.depth[2]) / 3.0;
        items.push((mean, i, None));
        for k in (0..3).filter(|&k| f.creases[k]) {
            let mid = (f.depth[k] + f.depth[(k + 1) % 3]) / 2.0;
            items.push((mid + bias, i, Some(k)));
        }
    }
    items.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut seen = std::collections::HashSet::new();
    let mut d = String::new();
    for (_, i, edge) in items {
        let f = &flats[i];
        if let Some(k) = edge {
            // An edge two triangles share is drawn once, where it is first met: both sides
            // sort alike, by the edge's own depth.
            let weld = |p: &Point3| {
                let c = p.coords / (1e-7 * size);
                (c.x.round() as i64, c.y.round() as i64, c.z.round() as i64)
            };
            let (wa, wb) = (weld(&f.world[k]), weld(&f.world[(k + 1) % 3]));
            if seen.insert(if wa < wb { (wa, wb) } else { (wb, wa) }) {
                let (a, b) = (f.corners[k], f.corners[(k + 1) % 3]);
                let _ = write!(
                    d,
                    "M{} {}L{} {}",
                    num1(a.0),
                    num1(a.1),
                    num1(b.0),
                    num1(b.1)
                );
            }
            continue;
        }
        if !d.is_empty() {
            mesh = mesh.add(
                Path::new()
                    .set("d", std::mem::take(&mut d))
                    .set("class", "e"),
            );
        }
        let colour = shade(f.body, f.light);
        let mut pts = String::new();
        for (k, (x, y)) in f.corners.iter().enumerate() {
            let _ = write!(
                pts,
                "{}{},{}",
                if k > 0 { " " } else { "" },
                num1(*x),
                num1(*y)
            );
        }
        mesh = mesh.add(
            Polygon::new()
                .set("points", pts)
                .set("fill", colour.clone())
                .set("stroke", colour),
        );
    }
    if !d.is_empty() {
        mesh = mesh.add(Path::new().set("d", d).set("class", "e"));
    }
    mesh
}

/// A view's joint axes: dash-dotted lines through the anchors.
fn draw_axes(p: &SpatialPicture, view: &View, frame: &Frame, size: Real) -> Group {
    let mut axes = Group::new().set("class", "axes");
    for a in &p.axes {
        if !(finite(&a.anchor) && a.axis.iter().all(|c| c.is_finite())) {
            continue;
        }
        let end = |s: Real| {
            let q = a.anchor + a.axis * s * AXIS_HALF * size;
            let (x, y, _) = view.project(&q);
            frame.map(x, y)
        };
        let (from, to) = (end(-1.0), end(1.0));
        axes = axes.add(line(from, to, "#222222", 1.2).set("stroke-dasharray", "6 2 1.5 2"));
        let (ax, ay, _) = view.project(&a.anchor);
        let (cx, cy) = frame.map(ax, ay);
        axes = axes.add(
            Circle::new()
                .set("cx", num(cx))
                .set("cy", num(cy))
                .set("r", "2.50")
                .set("fill", "#ffffff")
                .set("stroke", "#222222")
                .set("stroke-width", "1.00"),
        );
        if a.prismatic {
            axes = axes.add(arrow_head(from, to, "#222222", 6.0));
        }
    }
    axes
}

/// A view's patches: one dot a sample in its contact's colour, faint where a drawn triangle is in
/// front (by the contacts' margin). The dots of a patch are one path of zero-length round-capped
/// strokes, a tenth of the bytes of as many circles (a dataset object's patch has thousands).
fn draw_patches(
    p: &SpatialPicture,
    view: &View,
    frame: &Frame,
    size: Real,
    flats: &[Flat],
) -> Group {
    let eps = 0.01 * size + 2.0 * p.decimation_cell;
    let mut g = Group::new()
        .set("class", "patches")
        .set("fill", "none")
        .set("stroke-linecap", "round");
    for patch in &p.patches {
        let colour = PALETTE[patch.contact % PALETTE.len()];
        let (mut front, mut back) = (String::new(), String::new());
        for q in patch.points.iter().filter(|q| finite(q)) {
            let (x, y, d) = view.project(q);
            let (px, py) = frame.map(x, y);
            let d_ = if hidden(flats, x, y, d, eps) {
                &mut back
            } else {
                &mut front
            };
            let _ = write!(d_, "M{} {}h0", num1(px), num1(py));
        }
        if !back.is_empty() {
            g = g.add(
                Path::new()
                    .set("d", back)
                    .set("stroke", colour)
                    .set("stroke-opacity", "0.30")
                    .set("stroke-width", "2.40"),
            );
        }
        if !front.is_empty() {
            g = g.add(
                Path::new()
                    .set("d", front)
                    .set("stroke", colour)
                    .set("stroke-width", "3.20"),
            );
        }
        // The aim: a ring round the sample a finger should aim at, faint where hidden.
        if let Some(q) = patch
            .aim
            .and_then(|a| patch.points.get(a))
            .filter(|q| finite(q))
        {
            let (x, y, d) = view.project(q);
            let (px, py) = frame.map(x, y);
            let mut ring = Circle::new()
                .set("class", "aim")
                .set("cx", num1(px))
                .set("cy", num1(py))
                .set("r", "5.0")
                .set("stroke", colour)
                .set("stroke-width", "1.60");
            if hidden(flats, x, y, d, eps) {
                ring = ring.set("stroke-opacity", "0.30");
            }
            g = g.add(ring);
        }
    }
    g
}

/// A view's contacts: dots, push arrows and labels, hollow and dashed where a drawn triangle is
/// in front.
fn draw_contacts(
    p: &SpatialPicture,
    view: &View,
    frame: &Frame,
    size: Real,
    flats: &[Flat],
) -> Group {
    let eps = 0.01 * size + 2.0 * p.decimation_cell;
    let mut contacts = Group::new().set("class", "contacts");
    for (k, c) in p.contacts.iter().enumerate() {
        if !(finite(&c.point) && c.normal.iter().all(|v| v.is_finite())) {
            continue;
        }
        let colour = PALETTE[k % PALETTE.len()];
        let (x, y, d) = view.project(&c.point);
        let behind = hidden(flats, x, y, d, eps);
        let tip = frame.map(x, y);
        let tail3 = c.point - c.normal * ARROW * size;
        let (tx, ty, _) = view.project(&tail3);
        let tail = frame.map(tx, ty);
        let mut shaft = line(tail, tip, colour, 2.0);
        if behind {
            shaft = shaft.set("stroke-dasharray", "4 3");
        }
        contacts = contacts.add(shaft);
        contacts = contacts.add(arrow_head(tail, tip, colour, 7.0));
        contacts = contacts.add(
            Circle::new()
                .set("cx", num(tip.0))
                .set("cy", num(tip.1))
                .set("r", "3.50")
                .set("fill", if behind { "#ffffff" } else { colour })
                .set("stroke", colour)
                .set("stroke-width", "1.50"),
        );
        let name = c.label.split_whitespace().next().unwrap_or("");
        let name = if name.is_empty() {
            format!("c{}", k + 1)
        } else {
            clean(name)
        };
        // The label beyond the arrow's tail, away from the surface; an arrow seen end-on has
        // no direction, so its label goes round the dot by the contact's number (labels of
        // contacts at one spot do not cover each other).
        let (dx, dy) = (tail.0 - tip.0, tail.1 - tip.1);
        let len = (dx * dx + dy * dy).sqrt();
        let (ux, uy) = if len > 6.0 {
            (dx / len, dy / len)
        } else {
            let a = -std::f64::consts::FRAC_PI_4 + k as Real * 2.0 * std::f64::consts::PI / 5.0;
            (a.cos(), a.sin())
        };
        contacts = contacts.add(
            text(
                &name,
                tail.0 + 9.0 * ux,
                tail.1 + 9.0 * uy + 4.0,
                11.0,
                "middle",
            )
            .set("fill", colour)
            .set("font-weight", "bold"),
        );
    }
    contacts
}

/// Pixels with one decimal (the triangles: a tenth of a pixel is below what any viewer shows,
/// and halves the bytes of a dataset object's picture).
fn num1(v: Real) -> String {
    let s = format!("{:.1}", if v.is_finite() { v } else { 0.0 });
    if s == "-0.0" {
        "0.0".into()
    } else {
        s
    }
}

/// A filled arrow head at `to`, pointing away from `from`.
fn arrow_head(from: (Real, Real), to: (Real, Real), colour: &str, size: Real) -> Polygon {
    let (dx, dy) = (to.0 - from.0, to.1 - from.1);
    let len = (dx * dx + dy * dy).sqrt();
    let (ux, uy) = if len > 1e-9 {
        (dx / len, dy / len)
    } else {
        (0.0, 1.0)
    };
    let base = (to.0 - ux * size, to.1 - uy * size);
    let (px_, py_) = (-uy * size * 0.45, ux * size * 0.45);
    let pts = format!(
        "{},{} {},{} {},{}",
        num(to.0),
        num(to.1),
        num(base.0 + px_),
        num(base.1 + py_),
        num(base.0 - px_),
        num(base.1 - py_)
    );
    Polygon::new().set("points", pts).set("fill", colour)
}

/// A scale bar in the view's lower left: a round length (1, 2 or 5 times a power of ten metres,
/// URDF's unit) about a fifth of the view wide, labelled in mm, cm or m.
fn scale_bar(frame: &Frame) -> Option<Group> {
    if !(frame.scale > 0.0 && frame.scale.is_finite()) {
        return None;
    }
    let target = 0.2 * VIEW / frame.scale;
    let step = 10f64.powf(target.log10().floor());
    let length = [5.0, 2.0, 1.0]
        .iter()
        .map(|m| m * step)
        .find(|&l| l <= target)
        .unwrap_or(step);
    let label = if length < 0.01 {
        format!("{} mm", round_label(length * 1e3))
    } else if length < 1.0 {
        format!("{} cm", round_label(length * 1e2))
    } else {
        format!("{} m", round_label(length))
    };
    let (x0, y) = (frame.left + 10.0, frame.top + VIEW - 10.0);
    let x1 = x0 + length * frame.scale;
    Some(
        Group::new()
            .set("class", "scale")
            .add(line((x0, y), (x1, y), "#444444", 1.5))
            .add(line((x0, y - 4.0), (x0, y + 1.0), "#444444", 1.5))
            .add(line((x1, y - 4.0), (x1, y + 1.0), "#444444", 1.5))
            .add(text(&label, (x0 + x1) / 2.0, y - 5.0, 10.0, "middle").set("fill", "#444444")),
    )
}

/// A scale bar's number: whole where it is whole, else with the digits it needs.
fn round_label(x: Real) -> String {
    let r = (x * 1e6).round() / 1e6;
    if (r - r.round()).abs() < 1e-9 {
        format!("{}", r.round())
    } else {
        format!("{r}")
    }
}

/// One legend row: a swatch (a contact's dot, a body's tint, or none) and its text.
enum Swatch {
    Contact(usize),
    /// A patch's dots, in its contact's colour.
    Patch(usize),
    Body(usize),
    None,
}

/// Legend columns for the contacts and bodies.
const LEGEND_COLUMNS: usize = 3;

/// One legend entry at its column and row.
struct LegendItem {
    column: usize,
    row: usize,
    swatch: Swatch,
    text: String,
}

/// The legend: the contacts, then the bodies, each in [`LEGEND_COLUMNS`] columns from a new row,
/// then the key in full-width lines. Returns the items and the number of rows.
fn legend_rows(p: &SpatialPicture) -> (Vec<LegendItem>, usize) {
    let column_chars = ((2.0 * VIEW + PAD) / LEGEND_COLUMNS as Real - 24.0) / (0.6 * LEGEND_FONT);
    let fit = |t: String| {
        let max = column_chars.floor() as usize;
        if t.chars().count() <= max {
            t
        } else {
            let mut s: String = t.chars().take(max.saturating_sub(1)).collect();
            s.push('…');
            s
        }
    };
    let mut items = vec![];
    let mut row = 0;
    let groups: [Vec<(Swatch, String)>; 3] = [
        p.contacts
            .iter()
            .enumerate()
            .map(|(k, c)| (Swatch::Contact(k), clean(&c.label)))
            .collect(),
        p.patches
            .iter()
            .map(|patch| {
                (
                    Swatch::Patch(patch.contact),
                    format!(
                        "patch c{}: {} % of its body",
                        patch.contact + 1,
                        percent(patch.share)
                    ),
                )
            })
            .collect(),
        p.bodies
            .iter()
            .enumerate()
            .map(|(b, body)| (Swatch::Body(b), format!("body {}", clean(&body.name))))
            .collect(),
    ];
    for group in groups {
        let n = group.len();
        for (k, (swatch, text)) in group.into_iter().enumerate() {
            items.push(LegendItem {
                column: k % LEGEND_COLUMNS,
                row: row + k / LEGEND_COLUMNS,
                swatch,
                text: fit(text),
            });
        }
        row += n.div_ceil(LEGEND_COLUMNS);
    }
    if let Some(w) = p.weakest_patch() {
        items.push(LegendItem {
            column: 0,
            row,
            swatch: Swatch::Patch(w.contact),
            text: weakest_text(w),
        });
        row += 1;
    }
    let mut key = String::from(
        "Views in the URDF frame, z up. Dash-dotted lines: the joint axes (a slider's with an arrow head).",
    );
    if !p.contacts.is_empty() {
        key.push_str(" Arrows: each finger's push along the inward normal; a hollow dot and a dashed arrow: the contact is behind the surface in that view.");
    }
    if !p.patches.is_empty() {
        key.push_str(" Small dots: each contact's patch, the surface samples where its finger may land while every choice of one per patch stays force closure; faint where the surface hides them in that view.");
        if p.patches.iter().any(|q| q.aim.is_some()) {
            key.push_str(
                " Rings: where to aim each finger, the patch's sample farthest inside it.",
            );
        }
    }
    if p.decimation_cell > 0.0 {
        key.push_str(&format!(
            " Meshes simplified for drawing (corners merged within {} model units).",
            round_label(p.decimation_cell)
        ));
    }
    for line in wrap(&key, 2.0 * VIEW + PAD - 8.0, LEGEND_FONT) {
        items.push(LegendItem {
            column: 0,
            row,
            swatch: Swatch::None,
            text: line,
        });
        row += 1;
    }
    (items, row)
}

/// A share (0 to 1) as a percentage with two decimals.
fn percent(share: Real) -> String {
    num(100.0 * share)
}

/// The legend's line on a weakest patch.
fn weakest_text(w: &PicturePatch) -> String {
    format!(
        "weakest: contact {}, {} % of its body's area",
        w.contact + 1,
        percent(w.share)
    )
}

/// `s` in lines of at most `width` pixels at `font` (a rough width: 0.6 em a character),
/// broken at spaces.
fn wrap(s: &str, width: Real, font: Real) -> Vec<String> {
    let max = ((width / (0.6 * font)).floor() as usize).max(10);
    let mut lines = vec![];
    let mut current = String::new();
    for word in s.split_whitespace() {
        if !current.is_empty() && current.chars().count() + 1 + word.chars().count() > max {
            lines.push(std::mem::take(&mut current));
        }
        if !current.is_empty() {
            current.push(' ');
        }
        current.push_str(word);
    }
    if !current.is_empty() {
        lines.push(current);
    }
    lines
}

fn draw_legend(items: &[LegendItem], top: Real) -> Group {
    let mut g = Group::new().set("class", "legend");
    let column_width = (2.0 * VIEW + PAD) / LEGEND_COLUMNS as Real;
    for item in items {
        let y = top + item.row as Real * ROW;
        let x = PAD + 4.0 + item.column as Real * column_width;
        match item.swatch {
            Swatch::Contact(k) => {
                g = g.add(
                    Circle::new()
                        .set("cx", num(x + 5.0))
                        .set("cy", num(y - 4.0))
                        .set("r", "4.50")
                        .set("fill", PALETTE[k % PALETTE.len()]),
                );
            }
            Swatch::Patch(k) => {
                let colour = PALETTE[k % PALETTE.len()];
                for (dx, dy) in [(1.5, -7.0), (7.5, -7.0), (4.5, -1.5)] {
                    g = g.add(
                        Circle::new()
                            .set("cx", num(x + dx))
                            .set("cy", num(y + dy))
                            .set("r", "1.60")
                            .set("fill", colour),
                    );
                }
            }
            Swatch::Body(b) => {
                g = g.add(
                    Rectangle::new()
                        .set("x", num(x))
                        .set("y", num(y - 10.0))
                        .set("width", "11.00")
                        .set("height", "11.00")
                        .set("fill", shade(b, 0.8))
                        .set("stroke", "#666666")
                        .set("stroke-width", "0.60"),
                );
            }
            Swatch::None => {}
        }
        let indent = if matches!(item.swatch, Swatch::None) {
            0.0
        } else {
            18.0
        };
        g = g.add(text(&item.text, x + indent, y, LEGEND_FONT, "start"));
    }
    g
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square_picture() -> SpatialPicture {
        let a = Point3::new(0.0, 0.0, 0.0);
        let b = Point3::new(0.1, 0.0, 0.0);
        let c = Point3::new(0.1, 0.0, 0.1);
        let d = Point3::new(0.0, 0.0, 0.1);
        SpatialPicture {
            title: "square".into(),
            bodies: vec![PictureMesh {
                name: "plate".into(),
                triangles: vec![[a, b, c], [a, c, d]],
            }],
            axes: vec![],
            contacts: vec![
                PictureContact3 {
                    point: Point3::new(0.05, 0.0, 0.05),
                    normal: Vector3::y(),
                    label: "c1 plate:0".into(),
                },
                PictureContact3 {
                    point: Point3::new(0.05, 0.001, 0.05),
                    normal: -Vector3::y(),
                    label: "c2 plate:1".into(),
                },
            ],
            decimation_cell: 0.0,
            patches: vec![],
            weakest: None,
        }
    }

    #[test]
    fn the_same_picture_gives_the_same_bytes_and_bad_numbers_do_not_panic() {
        let p = square_picture();
        let svg = render_spatial_svg(&p);
        assert_eq!(svg, render_spatial_svg(&p));
        assert!(svg.contains("c1 plate:0") && svg.contains("front (from -y)"));
        let mut bad = p.clone();
        bad.bodies[0].triangles[0][1] = Point3::new(Real::NAN, 0.0, 0.0);
        bad.contacts[0].point = Point3::new(Real::INFINITY, 0.0, 0.0);
        let svg = render_spatial_svg(&bad);
        assert!(!svg.contains("NaN") && !svg.contains("inf"));
        assert!(render_spatial_svg(&SpatialPicture::default()).starts_with("<svg"));
    }

    #[test]
    fn a_contact_behind_the_plate_is_drawn_hollow_in_the_front_view() {
        // Seen from −y the plate (at y = 0) hides c2 (at y = 0.001, behind it); c1 is on it.
        let p = square_picture();
        let view = &views()[0];
        let frame = Frame {
            left: 0.0,
            top: 0.0,
            scale: 1000.0,
            centre: (0.05, 0.05),
        };
        let flats = flats(view, &frame, &drawn_pieces(&p, 0.1));
        let eps = 1e-4;
        let depth = |c: &PictureContact3| view.project(&c.point);
        let (x, y, d) = depth(&p.contacts[0]);
        assert!(!hidden(&flats, x, y, d, eps));
        let (x, y, d) = depth(&p.contacts[1]);
        assert!(hidden(&flats, x, y, d, eps));
    }

    #[test]
    fn a_long_title_loses_the_middle_of_its_name() {
        let t = "partnet_34d5ae6e2a4ab7f63321831d2245cf06: force closure, Q = 0.0558, mu = 0.5";
        let f = fit(t, 0.65 * 16.0 * 50.0 + 1.0, 16.0);
        assert_eq!(f.chars().count(), 50, "{f}");
        assert!(f.starts_with("partne") && f.contains('…'), "{f}");
        assert!(f.ends_with(": force closure, Q = 0.0558, mu = 0.5"), "{f}");
        assert_eq!(fit("short", 500.0, 16.0), "short");
    }

    /// `square_picture` with a patch of three samples on the plate's front round c1 and one of
    /// two behind it round c2, the second the weakest.
    fn patched_picture() -> SpatialPicture {
        let on = |x: Real, y: Real, z: Real| Point3::new(x, y, z);
        square_picture().with_patches(
            vec![
                PicturePatch {
                    contact: 0,
                    points: vec![
                        on(0.04, 0.0, 0.05),
                        on(0.05, 0.0, 0.05),
                        on(0.06, 0.0, 0.05),
                    ],
                    normals: vec![Vector3::y(); 3],
                    share: 0.0321,
                    aim: Some(1),
                    aim_radius: 0.01,
                },
                PicturePatch {
                    contact: 1,
                    points: vec![on(0.05, 0.005, 0.04), on(0.05, 0.005, 0.06)],
                    normals: vec![-Vector3::y(); 2],
                    share: 0.015,
                    aim: None,
                    aim_radius: 0.0,
                },
            ],
            Some(1),
        )
    }

    /// The `d` of each patch path of each view, with its colour and whether it is faint.
    fn patch_paths(svg: &str) -> Vec<Vec<(String, bool, usize)>> {
        let doc = roxmltree::Document::parse(svg).expect("well-formed");
        doc.descendants()
            .filter(|n| n.attribute("class") == Some("patches"))
            .map(|g| {
                g.children()
                    .filter(|n| n.is_element() && n.tag_name().name() == "path")
                    .map(|n| {
                        (
                            n.attribute("stroke").unwrap_or("").to_string(),
                            n.attribute("stroke-opacity").is_some(),
                            n.attribute("d").unwrap_or("").matches("h0").count(),
                        )
                    })
                    .collect()
            })
            .collect()
    }

    #[test]
    fn each_patch_with_an_aim_gets_one_ring_a_view_at_its_aim_sample() {
        let p = patched_picture();
        let svg = render_spatial_svg(&p);
        let doc = roxmltree::Document::parse(&svg).expect("well-formed");
        let rings: Vec<_> = doc
            .descendants()
            .filter(|n| n.attribute("class") == Some("aim"))
            .collect();
        // Patch c1 names its middle sample; c2's names none.
        assert_eq!(rings.len(), 4, "one ring a view");
        for r in &rings {
            assert_eq!(r.attribute("stroke"), Some(PALETTE[0]));
            assert_eq!(r.tag_name().name(), "circle");
        }
        assert!(svg.contains("Rings: where to aim each finger"));
        let mut none = patched_picture();
        none.patches[0].aim = None;
        let svg = render_spatial_svg(&none);
        assert!(!svg.contains("class=\"aim\"") && !svg.contains("Rings:"));
    }

    #[test]
    fn patches_are_dots_in_their_contacts_colours_in_every_view_and_the_weakest_is_named() {
        let p = patched_picture();
        let svg = render_spatial_svg(&p);
        assert_eq!(svg, render_spatial_svg(&p), "the bytes are stable");
        let views = patch_paths(&svg);
        assert_eq!(views.len(), 4, "a patch group in each view");
        for (v, paths) in views.iter().enumerate() {
            let dots = |colour: &str| -> usize {
                paths
                    .iter()
                    .filter(|(c, _, _)| c == colour)
                    .map(|(_, _, n)| n)
                    .sum()
            };
            assert_eq!(dots(PALETTE[0]), 3, "view {v}: {paths:?}");
            assert_eq!(dots(PALETTE[1]), 2, "view {v}: {paths:?}");
        }
        // From the front (−y) the plate hides c2's patch, behind it, and not c1's, on it.
        assert_eq!(
            views[0],
            vec![
                (PALETTE[0].to_string(), false, 3),
                (PALETTE[1].to_string(), true, 2)
            ]
        );
        // The patches are drawn under the contacts: their group comes first in each view.
        let (dots, marker) = (
            svg.find("class=\"patches\"").unwrap(),
            svg.find("class=\"contacts\"").unwrap(),
        );
        assert!(dots < marker);
        let doc = roxmltree::Document::parse(&svg).unwrap();
        let legend: Vec<&str> = doc
            .descendants()
            .filter(|n| n.attribute("class") == Some("legend"))
            .flat_map(|g| g.descendants().filter_map(|n| n.text()))
            .map(str::trim)
            .collect();
        assert!(
            legend.contains(&"weakest: contact 2, 1.50 % of its body's area"),
            "{legend:?}"
        );
        assert!(
            legend.contains(&"patch c1: 3.21 % of its body"),
            "{legend:?}"
        );
        assert_eq!(
            p.weakest_line().as_deref(),
            Some("weakest: contact 2, 1.50 % of its body's area")
        );
        // Without patches nothing of them is drawn or said.
        let plain = render_spatial_svg(&square_picture());
        assert!(!plain.contains("weakest") && !plain.contains("h0"));
    }

    #[test]
    fn bad_patches_do_not_panic_and_a_weakest_past_the_patches_names_none() {
        let mut p = patched_picture();
        p.patches[0].points[1] = Point3::new(Real::NAN, 0.0, 0.0);
        p.patches[1].contact = 17;
        p.weakest = Some(5);
        let svg = render_spatial_svg(&p);
        assert!(!svg.contains("NaN") && !svg.contains("weakest"));
        let views = patch_paths(&svg);
        assert_eq!(views[1].iter().map(|(_, _, n)| n).sum::<usize>(), 4);
        assert!(views[1].iter().any(|(c, _, _)| c == PALETTE[7]));
    }

    #[test]
    fn clustering_merges_close_corners_and_keeps_big_triangles() {
        let big = [
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(1.0, 0.0, 0.0),
            Point3::new(0.0, 1.0, 0.0),
        ];
        let tiny = [
            Point3::new(5.0, 5.0, 5.0),
            Point3::new(5.001, 5.0, 5.0),
            Point3::new(5.0, 5.001, 5.0),
        ];
        let out = cluster(&[big, tiny, big], 0.1);
        assert_eq!(
            out.len(),
            1,
            "the tiny one collapses, the repeat is dropped"
        );
        assert!((out[0][1] - big[1]).norm() < 1e-12);
    }
}
