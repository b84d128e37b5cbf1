//! `chaingrasp.analyze` and what it returns: `Analysis`, `Contact`, `Region`, `Verification`.

use crate::model::Model;
use crate::options::count_noun;
use crate::{options, work, Failure};
use chaingrasp::report::{self, ContactReport};
use chaingrasp::{AnalysisSettings, Boundary, PlanarModel, QualityFloor, Report};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use serde::{Deserialize, Serialize};
use std::collections::hash_map::DefaultHasher;
use std::collections::{BTreeMap, BTreeSet};
use std::hash::{Hash, Hasher};
use std::sync::{Arc, OnceLock};

self_cell::self_cell!(
    /// An analysis together with the model it borrows.
    struct Held {
        owner: Arc<PlanarModel>,
        #[covariant]
        dependent: LibAnalysis,
    }
);

type LibAnalysis<'m> = chaingrasp::Analysis<'m>;

/// One contact of a grasp.
#[pyclass(frozen, module = "chaingrasp", name = "Contact")]
#[derive(Clone, Debug, Deserialize, Serialize)]
pub struct Contact {
    body: String,
    index: usize,
    point: [f64; 2],
    normal: [f64; 2],
}

impl From<&ContactReport> for Contact {
    fn from(c: &ContactReport) -> Contact {
        Contact {
            body: c.body.clone(),
            index: c.index,
            point: c.point,
            normal: c.normal,
        }
    }
}

impl Contact {
    pub(crate) fn body_name(&self) -> &str {
        &self.body
    }
    pub(crate) fn local_index(&self) -> usize {
        self.index
    }
}

pub(crate) fn contacts(list: &[ContactReport]) -> Vec<Contact> {
    list.iter().map(Contact::from).collect()
}

#[pymethods]
impl Contact {
    /// A contact at `BODY:INDEX` with its point and inward normal (what pickling rebuilds; the
    /// contacts of an analysis or a check come with their model's values).
    #[new]
    fn new(body: String, index: usize, point: [f64; 2], normal: [f64; 2]) -> Contact {
        Contact {
            body,
            index,
            point,
            normal,
        }
    }
    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let c = slf.get();
        let args = (c.body.clone(), c.index, c.point, c.normal).into_pyobject(slf.py())?;
        Ok((slf.get_type().into_any(), args))
    }
    /// Equal contacts: the same body, index, point and normal.
    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other.cast::<Contact>().is_ok_and(|o| {
            let o = o.get();
            self.body == o.body
                && self.index == o.index
                && self.point == o.point
                && self.normal == o.normal
        })
    }
    fn __hash__(&self) -> u64 {
        hash_of(&(&self.body, self.index))
    }
    /// The body's name.
    #[getter]
    fn body(&self) -> &str {
        &self.body
    }
    /// Index among the body's boundary points: the INDEX of `BODY:INDEX`.
    #[getter]
    fn index(&self) -> usize {
        self.index
    }
    /// Position, float64 array of shape (2,), plane coordinates.
    #[getter]
    fn point<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.point)
    }
    /// Inward unit normal, float64 array of shape (2,).
    #[getter]
    fn normal<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.normal)
    }
    /// `"BODY:INDEX"`, as `check` takes it.
    fn __str__(&self) -> String {
        format!("{}:{}", self.body, self.index)
    }
    fn __repr__(&self) -> String {
        format!(
            "<chaingrasp.Contact {}:{} at ({:.5}, {:.5})>",
            self.body, self.index, self.point[0], self.point[1]
        )
    }
}

/// One independent contact region: any choice of one point in every region is force-closure
/// with quality at least `min_quality`.
#[pyclass(frozen, module = "chaingrasp", name = "Region")]
pub struct Region {
    r: RegionData,
}

/// A region as the report writes it (`icrs[k]`), its points put in boundary order.
#[derive(Clone, Debug, Deserialize, Serialize)]
struct RegionData {
    contact: usize,
    body: String,
    indices: Vec<usize>,
    points: Vec<[f64; 2]>,
    normals: Vec<[f64; 2]>,
    arc_length: f64,
    boundary_fraction: f64,
    weakest: bool,
    /// The row of the contact's own point (the report's first, outward order).
    #[serde(default)]
    contact_row: usize,
}

impl RegionData {
    /// Puts the points in boundary order (the report lists them outward from the contact, which
    /// zigzags when drawn as a line): from one end of the stretch to the other along the body's
    /// outline, found by walking the boundary's neighbours from the contact. A region that is not
    /// one stretch (never made by the library) falls back to index order.
    fn in_boundary_order(mut self, boundary: &Boundary, body: usize) -> RegionData {
        let Some(&contact) = self.indices.first() else {
            return self;
        };
        let start = boundary.body_range(body).start;
        let set: BTreeSet<usize> = self.indices.iter().copied().collect();
        let local = |g: usize| g.checked_sub(start).filter(|l| set.contains(l));
        let step = |g: usize, side: usize| boundary.points()[g].neighbors[side];
        // Back to the stretch's first point, then forward over it.
        let mut first = start + contact;
        for _ in 0..set.len() {
            match step(first, 0).filter(|&p| local(p).is_some() && p != start + contact) {
                Some(p) => first = p,
                None => break,
            }
        }
        let mut order = vec![first - start];
        let mut at = first;
        while order.len() < set.len() {
            match step(at, 1).and_then(|n| local(n).map(|l| (n, l))) {
                Some((n, l)) if n != first => {
                    order.push(l);
                    at = n;
                }
                _ => break,
            }
        }
        if order.len() != set.len() {
            order = set.iter().copied().collect();
        }
        let row_of: BTreeMap<usize, usize> = self
            .indices
            .iter()
            .enumerate()
            .map(|(row, &i)| (i, row))
            .collect();
        let rows: Vec<usize> = order.iter().map(|i| row_of[i]).collect();
        self.points = rows.iter().map(|&r| self.points[r]).collect();
        self.normals = rows.iter().map(|&r| self.normals[r]).collect();
        self.contact_row = order.iter().position(|&i| i == contact).unwrap_or(0);
        self.indices = order;
        self
    }
}

fn hash_of(value: &impl Hash) -> u64 {
    let mut h = DefaultHasher::new();
    value.hash(&mut h);
    h.finish()
}

fn rows<'py>(py: Python<'py>, v: &[[f64; 2]]) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_vec((v.len(), 2), v.iter().flatten().copied().collect())
        .expect("rows of 2")
        .into_pyarray(py)
}

#[pymethods]
impl Region {
    /// The contact it belongs to (index into `Analysis.contacts`).
    #[getter]
    fn contact(&self) -> usize {
        self.r.contact
    }
    /// The body's name.
    #[getter]
    fn body(&self) -> &str {
        &self.r.body
    }
    /// Indices among the body's boundary points (int64 array) in boundary order: from one end
    /// of the stretch to the other along the outline, so `points` draws as a line. The contact's
    /// own point is row `contact_row` (the JSON report lists it first and the rest outward).
    #[getter]
    fn indices<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        let v: Vec<i64> = self.r.indices.iter().map(|&i| i as i64).collect();
        v.into_pyarray(py)
    }
    /// The row of `indices`, `points` and `normals` that is the contact's own point:
    /// `points[contact_row]` is `Analysis.contacts[contact].point`.
    #[getter]
    fn contact_row(&self) -> usize {
        self.r.contact_row
    }
    /// Positions in boundary order (rows as `indices`), float64 array of shape (k, 2).
    #[getter]
    fn points<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        rows(py, &self.r.points)
    }
    /// Inward unit normals (rows as `indices`), float64 array of shape (k, 2).
    #[getter]
    fn normals<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        rows(py, &self.r.normals)
    }
    /// Arc length along the boundary, model units.
    #[getter]
    fn arc_length(&self) -> f64 {
        self.r.arc_length
    }
    /// The region's share of its body's boundary length (`arc_length / model.perimeter(body)`;
    /// 0 for the contact point alone): the "share" column of the command line's table.
    #[getter]
    fn boundary_fraction(&self) -> f64 {
        self.r.boundary_fraction
    }
    /// Whether this is the weakest region (the smallest share): it sets the grasp's tolerance.
    #[getter]
    fn weakest(&self) -> bool {
        self.r.weakest
    }
    fn __len__(&self) -> usize {
        self.r.indices.len()
    }
    /// Equal regions: the same contact, body, points and sizes.
    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other.cast::<Region>().is_ok_and(|o| {
            let (a, b) = (&self.r, &o.get().r);
            a.contact == b.contact
                && a.body == b.body
                && a.indices == b.indices
                && a.points == b.points
                && a.normals == b.normals
                && a.arc_length == b.arc_length
                && a.boundary_fraction == b.boundary_fraction
                && a.weakest == b.weakest
        })
    }
    fn __hash__(&self) -> u64 {
        hash_of(&(self.r.contact, &self.r.body, &self.r.indices))
    }
    fn __repr__(&self) -> String {
        format!(
            "<chaingrasp.Region of contact {} on {}: {}, arc length {:.5}, {:.2}% of the body's boundary{}>",
            self.r.contact,
            self.r.body,
            count_noun(self.r.indices.len(), "point", "points"),
            self.r.arc_length,
            100.0 * self.r.boundary_fraction,
            if self.r.weakest { ", the weakest" } else { "" }
        )
    }
}

/// The sampling check of the regions (`verify=N`).
#[pyclass(frozen, module = "chaingrasp", name = "Verification")]
pub struct Verification {
    v: VerificationData,
}

/// The report's `verification`.
#[derive(Clone, Debug, Deserialize, Serialize)]
struct VerificationData {
    samples: usize,
    violations: usize,
    undecided: usize,
    min_sampled_quality: f64,
}

#[pymethods]
impl Verification {
    /// Grasps sampled, one point from every region.
    #[getter]
    fn samples(&self) -> usize {
        self.v.samples
    }
    /// Sampled grasps that were not force-closure with quality >= min_quality (must be 0).
    #[getter]
    fn violations(&self) -> usize {
        self.v.violations
    }
    /// Samples the hull-free test (9 or more bodies) could neither confirm nor refute.
    #[getter]
    fn undecided(&self) -> usize {
        self.v.undecided
    }
    /// The lowest quality seen over the samples.
    #[getter]
    fn min_sampled_quality(&self) -> f64 {
        self.v.min_sampled_quality
    }
    fn __repr__(&self) -> String {
        format!(
            "<chaingrasp.Verification {} samples, {} violations, {} undecided, lowest quality {:.6}>",
            self.v.samples, self.v.violations, self.v.undecided, self.v.min_sampled_quality
        )
    }
}

/// What `analyze` found: the grasp, its quality, its regions, the check and the timings.
/// The fields carry the names of the JSON report (`to_json()`), schema `chaingrasp/report-v1`;
/// `str(analysis)` is the command line's text summary.
#[pyclass(frozen, module = "chaingrasp", name = "Analysis")]
pub struct Analysis {
    run: Run,
    /// What the getters read beyond the report.
    extra: Extra,
    model: Py<Model>,
}

/// Where an analysis's results come from.
enum Run {
    /// Computed in this process: the library's analysis, which draws the picture and writes the
    /// summary, and its report, made when first asked for.
    Live(Box<Live>),
    /// Unpickled: what the live analysis gave, so nothing is computed again.
    Stored {
        json: String,
        summary: String,
        svg: String,
        facts: Box<Facts>,
    },
}

/// An analysis computed in this process.
struct Live {
    held: Held,
    settings: AnalysisSettings,
    report: OnceLock<Report>,
    /// What the getters read: the report's fields, regions in boundary order.
    facts: OnceLock<Facts>,
}

impl Live {
    /// The report, made once.
    fn report(&self) -> &Report {
        self.report.get_or_init(|| {
            report::analysis_report(self.held.borrow_dependent(), &self.settings, true)
        })
    }
}

/// The report's fields the getters read (names as in the JSON report).
#[derive(Clone, Debug, Deserialize, Serialize)]
struct Facts {
    model: ModelName,
    settings: serde_json::Value,
    grasp: GraspData,
    #[serde(default)]
    icrs: Option<Vec<RegionData>>,
    #[serde(default)]
    verification: Option<VerificationData>,
    #[serde(default)]
    timings_ms: Option<BTreeMap<String, f64>>,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
struct ModelName {
    name: String,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
struct GraspData {
    force_closure: bool,
    quality: Option<f64>,
    #[serde(default)]
    iterations: Option<usize>,
    contacts: Vec<Contact>,
    #[serde(default)]
    initial_contacts: Option<Vec<Contact>>,
    #[serde(default)]
    improvement: Option<BTreeMap<String, f64>>,
    #[serde(default)]
    region_basis: Option<serde_json::Value>,
    #[serde(default)]
    region_search: Option<serde_json::Value>,
    lp: LpData,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
struct LpData {
    verdict: String,
    margin: Option<f64>,
    ray_quality: Option<f64>,
}

/// What the getters read from the settings and the library's analysis beyond the report.
#[derive(Clone, Debug, Deserialize, Serialize)]
struct Extra {
    /// The region search's candidates per second.
    rate: Option<f64>,
    floor_kind: String,
    floor_value: f64,
    /// `min_quality_ratio`, `min_quality` or `default`: where the floor came from.
    floor_source: String,
    verify: usize,
}

/// What an `Analysis` pickles as (besides its model), tagged so a pickle of another version is
/// refused in one line rather than misread.
const PICKLE_FORMAT: &str = "chaingrasp.Analysis/1";

impl Analysis {
    fn facts(&self) -> &Facts {
        match &self.run {
            Run::Live(live) => live.facts.get_or_init(|| {
                let a = live.held.borrow_dependent();
                let mut facts: Facts = serde_json::to_value(live.report())
                    .and_then(serde_json::from_value)
                    .expect("a report reads back as its own fields");
                for region in facts.icrs.iter_mut().flatten() {
                    let body = a.posed.model().body_index(&region.body).unwrap_or(0);
                    *region = region.clone().in_boundary_order(&a.boundary, body);
                }
                facts
            }),
            Run::Stored { facts, .. } => facts,
        }
    }

    fn json(&self) -> String {
        match &self.run {
            Run::Live(live) => report::to_json(live.report()),
            Run::Stored { json, .. } => json.clone(),
        }
    }

    fn summary(&self) -> String {
        match &self.run {
            Run::Live(live) => python_terms(&chaingrasp::analysis_summary(
                live.held.borrow_dependent(),
                &live.settings,
                live.report(),
            )),
            Run::Stored { summary, .. } => summary.clone(),
        }
    }

    fn regions_data(&self) -> impl Iterator<Item = &RegionData> {
        self.facts().icrs.iter().flatten()
    }
}

/// The summary's advice in Python's terms: a command-line option (`--candidates 600`,
/// `--objective regions`, `--min-quality`) becomes the keyword argument of `analyze` or `load`
/// (`candidates=600`, `objective='regions'`, `min_quality=`).
pub(crate) fn python_terms(text: &str) -> String {
    const LABELS: [&str; 10] = [
        "first",
        "quality",
        "regions",
        "exclude",
        "allow",
        "primitive",
        "paper",
        "random",
        "auto",
        "none",
    ];
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(at) = rest.find("--") {
        let after = &rest[at + 2..];
        let name_len = after
            .find(|c: char| !(c.is_ascii_lowercase() || c == '-'))
            .unwrap_or(after.len());
        let name = after[..name_len].trim_end_matches('-');
        let starts_word = rest[..at]
            .chars()
            .next_back()
            .is_none_or(|c| c.is_whitespace() || c == '(');
        if name.is_empty() || !starts_word {
            out.push_str(&rest[..at + 2]);
            rest = after;
            continue;
        }
        out.push_str(&rest[..at]);
        let keyword = name.replace('-', "_");
        let tail = &after[name.len()..];
        let value = tail.strip_prefix(' ').map(|t| {
            let end = t
                .find(|c: char| c.is_whitespace() || matches!(c, ',' | ')' | ';' | ':'))
                .unwrap_or(t.len());
            &t[..end]
        });
        match value {
            Some(v) if v.starts_with(|c: char| c.is_ascii_digit()) && v.parse::<f64>().is_ok() => {
                out.push_str(&format!("{keyword}={v}"));
                rest = &tail[1 + v.len()..];
            }
            Some(v) if LABELS.contains(&v) => {
                out.push_str(&format!("{keyword}='{v}'"));
                rest = &tail[1 + v.len()..];
            }
            _ => {
                out.push_str(&format!("{keyword}="));
                rest = tail;
            }
        }
    }
    out.push_str(rest);
    out
}

#[pymethods]
impl Analysis {
    /// Whether the final grasp is force-closure (hull test).
    #[getter]
    fn force_closure(&self) -> bool {
        self.facts().grasp.force_closure
    }
    /// Q of the final grasp (distance from the origin to the closest facet of its wrench hull),
    /// or None without a force-closure grasp. Above dimension 10 a certified lower bound.
    #[getter]
    fn quality(&self) -> Option<f64> {
        self.facts().grasp.quality
    }
    /// Grasps tried by the search.
    #[getter]
    fn iterations(&self) -> Option<usize> {
        self.facts().grasp.iterations
    }
    /// The final grasp's contacts (a list of `Contact`).
    #[getter]
    fn contacts(&self) -> Vec<Contact> {
        self.facts().grasp.contacts.clone()
    }
    /// The search's first grasp.
    #[getter]
    fn initial_contacts(&self) -> Vec<Contact> {
        self.facts()
            .grasp
            .initial_contacts
            .clone()
            .unwrap_or_default()
    }
    /// The independent contact regions, one `Region` per contact (empty without a grasp), each
    /// in boundary order.
    #[getter]
    fn regions(&self) -> Vec<Region> {
        self.regions_data()
            .map(|r| Region { r: r.clone() })
            .collect()
    }
    /// The weakest region (the smallest share of its body's boundary), or None without regions:
    /// the summary's "weakest region" line.
    #[getter]
    fn weakest(&self) -> Option<Region> {
        self.regions_data()
            .find(|r| r.weakest)
            .map(|r| Region { r: r.clone() })
    }
    /// q_min, the quality every choice of one point per region keeps (None without a grasp).
    #[getter]
    fn min_quality(&self) -> Option<f64> {
        self.facts()
            .settings
            .get("min_quality")
            .and_then(|v| v.as_f64())
    }
    /// The sampling check (`verify=N`), or None.
    #[getter]
    fn verification(&self) -> Option<Verification> {
        self.facts()
            .verification
            .clone()
            .map(|v| Verification { v })
    }
    /// The quality improvement (`objective="quality"`): tries, accepted, quality_before,
    /// quality_after; or None.
    #[getter]
    fn improvement(&self) -> Option<BTreeMap<String, f64>> {
        self.facts().grasp.improvement.clone()
    }
    /// What the grasp search did, as a dict: `iterations` (Algorithm 1's grasps tried),
    /// `region_basis` (which facets the regions came from: full_hull, sub_polytope, balls or
    /// none), and under `objective="regions"` the region search's statistics: `candidates`
    /// (grasps scored), `accepted` (moves kept), `stopped_by_time`, `start_weakest_fraction`
    /// (the best start grasp's weakest share, the evidence the search improved on it),
    /// `weakest_fraction` (the final grasp's) and `candidates_per_second`.
    #[getter]
    fn search<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let f = self.facts();
        let d = PyDict::new(py);
        d.set_item("iterations", f.grasp.iterations)?;
        let kind = f
            .grasp
            .region_basis
            .as_ref()
            .and_then(|b| b.get("kind"))
            .and_then(|k| k.as_str());
        d.set_item("region_basis", kind)?;
        if let (Some(rs), Some(rate)) = (&f.grasp.region_search, self.extra.rate) {
            for key in [
                "candidates",
                "accepted",
                "stopped_by_time",
                "start_weakest_fraction",
            ] {
                let v = rs.get(key).unwrap_or(&serde_json::Value::Null);
                d.set_item(key, pythonize::pythonize(py, v)?)?;
            }
            let weakest = self
                .regions_data()
                .find(|i| i.weakest)
                .map(|i| i.boundary_fraction);
            d.set_item("weakest_fraction", weakest)?;
            d.set_item("candidates_per_second", rate)?;
        }
        Ok(d)
    }
    /// The settings the analysis ran with, as a dict: the report's `settings` (mu, torque_scale,
    /// rule, min_quality, min_quality_ratio, objective, candidates, seed, contacts, search,
    /// max_iterations, closure_tolerance) and `floor`: `{"kind": "ratio" or "absolute",
    /// "value": R or q_min, "source": "min_quality_ratio", "min_quality" or "default"}`.
    #[getter]
    fn settings<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let d = pythonize::pythonize(py, &self.facts().settings)?;
        let floor = PyDict::new(py);
        floor.set_item("kind", &self.extra.floor_kind)?;
        floor.set_item("value", self.extra.floor_value)?;
        floor.set_item("source", &self.extra.floor_source)?;
        d.set_item("floor", floor)?;
        d.set_item("verify", self.extra.verify)?;
        Ok(d)
    }
    /// Whether the LP test also finds the final grasp force-closure.
    #[getter]
    fn lp_force_closure(&self) -> bool {
        self.facts().grasp.lp.verdict == "fc"
    }
    /// t* of the LP verdict.
    #[getter]
    fn lp_margin(&self) -> Option<f64> {
        self.facts().grasp.lp.margin
    }
    /// The LP ray quality along the closest facet's normal (equals Q when force-closure).
    #[getter]
    fn lp_ray_quality(&self) -> Option<f64> {
        self.facts().grasp.lp.ray_quality
    }
    /// Stage times in milliseconds: load (pose, sample, tabulate), synthesis (Algorithm 1),
    /// objective (the climb on Q or the region search), icr (Algorithm 2), lp, verify, total (the report's `timings_ms`; an unpickled analysis keeps the original's).
    #[getter]
    fn timings(&self) -> BTreeMap<String, f64> {
        self.facts().timings_ms.clone().unwrap_or_default()
    }
    /// The model it analysed.
    #[getter]
    fn model(&self, py: Python<'_>) -> Py<Model> {
        self.model.clone_ref(py)
    }
    /// The JSON report, schema `chaingrasp/report-v1`: the text `chaingrasp analyze --json`
    /// writes for the same model and options (timings apart).
    fn to_json(&self) -> String {
        self.json()
    }
    /// The SVG picture `chaingrasp analyze --svg` draws: the initial grasp beside the final
    /// grasp and its regions.
    fn to_svg(&self, py: Python<'_>) -> PyResult<String> {
        match &self.run {
            Run::Live(live) => work(py, || {
                Ok(chaingrasp::render_svg(&chaingrasp::analysis_picture(
                    live.held.borrow_dependent(),
                )))
            }),
            Run::Stored { svg, .. } => Ok(svg.clone()),
        }
    }
    /// The picture (Jupyter shows it inline).
    fn _repr_svg_(&self, py: Python<'_>) -> PyResult<String> {
        self.to_svg(py)
    }
    /// The picture with the contact table: each region's size, arc length and share, the
    /// weakest marked (Jupyter's rich display).
    fn _repr_html_(&self, py: Python<'_>) -> PyResult<String> {
        let svg = self.to_svg(py)?;
        let f = self.facts();
        let headline = match f.grasp.quality {
            Some(q) if f.grasp.force_closure => format!(
                "force-closure, Q = {q:.6}, q_min = {:.6}",
                self.min_quality().unwrap_or(f64::NAN)
            ),
            _ => "no force-closure grasp".to_string(),
        };
        let mut html = format!(
            "<div><p><b>{}</b>: {headline}</p>{svg}<table><tr><th>contact</th><th>body</th>\
             <th>index</th><th>point</th><th>region points</th><th>arc length</th>\
             <th>share</th></tr>",
            crate::model::escape(&f.model.name)
        );
        for (k, reg) in self.regions_data().enumerate() {
            let c = &f.grasp.contacts[reg.contact];
            let cell = |s: String| {
                if reg.weakest {
                    format!("<b>{s}</b>")
                } else {
                    s
                }
            };
            html.push_str(&format!(
                "<tr><td>{}</td><td>{}</td><td>{}</td><td>({:.4}, {:.4})</td><td>{}</td>\
                 <td>{:.5}</td><td>{}</td></tr>",
                cell(format!("c{}", k + 1)),
                crate::model::escape(&c.body),
                c.index,
                c.point[0],
                c.point[1],
                reg.indices.len(),
                reg.arc_length,
                cell(format!("{:.2}%", 100.0 * reg.boundary_fraction))
            ));
        }
        html.push_str("</table></div>");
        Ok(html)
    }
    /// The text summary `chaingrasp analyze` prints (without `--quiet`), its advice in Python's
    /// terms (`candidates=600` where the command line says `--candidates 600`).
    fn __str__(&self) -> String {
        self.summary()
    }
    /// Pickles with its model (the model's file contents, see `Model`) and its results: the
    /// report, the summary and the picture, so unpickling, anywhere, computes nothing and gives
    /// the same `to_json()`, `str()` and `to_svg()`, timings included.
    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let f = py
            .import("chaingrasp._chaingrasp")?
            .getattr("_analysis_from")?;
        let state = PyDict::new(py);
        state.set_item("format", PICKLE_FORMAT)?;
        state.set_item("json", self.json())?;
        state.set_item("summary", self.summary())?;
        state.set_item("svg", self.to_svg(py)?)?;
        state.set_item("facts", pythonize::pythonize(py, self.facts())?)?;
        state.set_item("extra", pythonize::pythonize(py, &self.extra)?)?;
        let args = (self.model.clone_ref(py), state).into_pyobject(py)?;
        Ok((f, args))
    }
    fn __repr__(&self) -> String {
        let f = self.facts();
        let points: usize = self.regions_data().map(|i| i.indices.len()).sum();
        match f.grasp.quality {
            Some(q) if f.grasp.force_closure => format!(
                "<chaingrasp.Analysis {}: force-closure, Q = {q:.6}, {}, {}>",
                f.model.name,
                count_noun(f.grasp.contacts.len(), "contact", "contacts"),
                count_noun(points, "region point", "region points")
            ),
            _ => format!(
                "<chaingrasp.Analysis {}: no force-closure grasp in {}>",
                f.model.name,
                count_noun(f.grasp.iterations.unwrap_or(0), "iteration", "iterations")
            ),
        }
    }
}

/// An unpickled `Analysis`: the model and the results its pickle carries.
#[pyfunction]
pub fn _analysis_from(model: &Bound<'_, Model>, state: &Bound<'_, PyDict>) -> PyResult<Analysis> {
    let item = |k: &str| -> PyResult<Bound<'_, PyAny>> {
        state.get_item(k)?.ok_or_else(|| {
            pyo3::exceptions::PyValueError::new_err(format!(
                "not a pickle of this chaingrasp's Analysis (no '{k}'); pickle it again with \
                 this version"
            ))
        })
    };
    let format: String = item("format")?.extract()?;
    if format != PICKLE_FORMAT {
        return Err(pyo3::exceptions::PyValueError::new_err(format!(
            "a pickle of format '{format}', this chaingrasp reads '{PICKLE_FORMAT}'"
        )));
    }
    let facts: Facts = pythonize::depythonize(&item("facts")?)?;
    let extra: Extra = pythonize::depythonize(&item("extra")?)?;
    Ok(Analysis {
        run: Run::Stored {
            json: item("json")?.extract()?,
            summary: item("summary")?.extract()?,
            svg: item("svg")?.extract()?,
            facts: Box::new(facts),
        },
        extra,
        model: model.clone().unbind(),
    })
}

/// The keyword arguments of `analyze`, in its order.
pub(crate) const ANALYZE_OPTIONS: [&str; 18] = [
    "mu",
    "seed",
    "contacts",
    "rule",
    "min_quality_ratio",
    "min_quality",
    "objective",
    "search",
    "verify",
    "torque_scale",
    "max_iterations",
    "candidates",
    "budget_ms",
    "improve",
    "covered",
    "finger_width",
    "verify_surface",
    "threads",
];

/// The settings of `analyze` from its keyword values (`get(name)`: the value given, None for the
/// library's default), and where the floor came from.
fn analysis_settings<'py>(
    model: &Model,
    get: impl Fn(&str) -> Option<Bound<'py, PyAny>>,
) -> Result<(chaingrasp::AnalysisSettingsBuilder, &'static str), Failure> {
    options_into(model.settings(), get)
}

/// The keyword options of `analyze` applied to `b`, with where the floor came from.
pub(crate) fn options_into<'py>(
    mut b: chaingrasp::AnalysisSettingsBuilder,
    get: impl Fn(&str) -> Option<Bound<'py, PyAny>>,
) -> Result<(chaingrasp::AnalysisSettingsBuilder, &'static str), Failure> {
    if let Some(v) = get("mu") {
        b = b.mu(options::number(&v, "mu")?);
    }
    if let Some(v) = get("seed") {
        b = b.seed(options::seed(&v)?);
    }
    if let Some(v) = get("contacts") {
        b = b.contacts(options::contacts(&v)?);
    }
    if let Some(v) = get("rule") {
        b = b.rule(options::rule(&v)?);
    }
    if let Some(v) = get("search") {
        b = b.search_method(options::search(&v)?);
    }
    if let Some(v) = get("covered") {
        b = b.covered(options::covered(&v)?);
    }
    if let Some(v) = get("finger_width") {
        b = b.finger_width(Some(options::number(&v, "finger_width")?));
    }
    if let Some(v) = get("verify") {
        b = b.verify(options::count(&v, "verify")?);
    }
    if let Some(v) = get("torque_scale") {
        b = b.torque_scale(options::torque_scale(&v)?);
    }
    if let Some(v) = get("max_iterations") {
        b = b.max_iterations(options::count(&v, "max_iterations")?);
    }
    let ratio = get("min_quality_ratio")
        .map(|v| options::number(&v, "min_quality_ratio"))
        .transpose()?;
    let absolute = get("min_quality")
        .map(|v| options::number(&v, "min_quality"))
        .transpose()?;
    let source = match (ratio, absolute) {
        (_, Some(_)) => "min_quality",
        (Some(_), None) => "min_quality_ratio",
        (None, None) => "default",
    };
    b = options::floor(b, ratio, absolute);
    if let Some(n) = get("improve") {
        if get("objective").is_some() || get("candidates").is_some() {
            return Err(Failure::settings(
                "improve: excludes objective and candidates (improve=N is \
                 objective='quality', candidates=N)",
            ));
        }
        b = match options::count(&n, "improve")? {
            0 => b,
            n => b
                .objective(chaingrasp::Objective::Quality)
                .candidates(Some(n)),
        };
    }
    if let Some(v) = get("objective") {
        b = b.objective(options::objective(&v)?);
    }
    if let Some(n) = get("candidates") {
        b = b.candidates(Some(options::count(&n, "candidates")?));
    }
    if let Some(ms) = get("budget_ms") {
        let ms = options::count(&ms, "budget_ms")?;
        b = b.budget(Some(std::time::Duration::from_millis(ms as u64)));
    }
    if let Some(v) = get("threads") {
        b = match options::count(&v, "threads")? {
            0 => return Err(Failure::settings("threads = 0: must be ≥ 1")),
            n => b.threads(n),
        };
    }
    Ok((b, source))
}

fn run<'py>(
    py: Python<'py>,
    model: &Bound<'py, Model>,
    get: impl Fn(&str) -> Option<Bound<'py, PyAny>>,
) -> PyResult<Analysis> {
    let m = model.get();
    let (b, floor_source) = analysis_settings(m, get)?;
    let owner = m.model.clone();
    let (held, settings) = work(py, move || {
        let settings = b.build()?;
        let held = Held::try_new(owner, |model| chaingrasp::analyze(model, &settings))?;
        Ok((held, settings))
    })?;
    let (floor_kind, floor_value) = match settings.floor() {
        QualityFloor::Ratio(r) => ("ratio", r),
        QualityFloor::Absolute(q) => ("absolute", q),
    };
    let extra = Extra {
        rate: held
            .borrow_dependent()
            .region_search
            .as_ref()
            .map(|r| r.rate),
        floor_kind: floor_kind.into(),
        floor_value,
        floor_source: floor_source.into(),
        verify: settings.verify(),
    };
    Ok(Analysis {
        run: Run::Live(Box::new(Live {
            held,
            settings,
            report: OnceLock::new(),
            facts: OnceLock::new(),
        })),
        extra,
        model: model.clone().unbind(),
    })
}

/// Finds a force-closure grasp (Algorithm 1) and its independent contact regions (Algorithm 2),
/// with the command line's options (`chaingrasp analyze`). An option left None takes the
/// library's default, which is the command line's.
///
/// `mu`: friction coefficient. `seed`: the random stream's seed. `contacts`: "auto", a total N,
/// "BODY=K,..." or a dict body -> count. `rule`: "primitive" or "paper". `min_quality_ratio`: R
/// in q_min = R·Q0, 0 < R <= 1 (Q0: for objective "regions" the median Q of Algorithm 1's grasps
/// from seeds 1-10, whatever `seed`; otherwise Q of Algorithm 1's grasp at `seed`).
/// `min_quality`: an absolute q_min, whatever grasp is chosen
/// (excludes `min_quality_ratio`). `objective`: "first" (the paper's pipeline), "quality" (a
/// seeded hill climb that raises Q before the regions) or "regions" (a search for the grasp whose
/// weakest region is largest at the floor). `search`: "paper" or "random". `verify`: grasps to
/// sample from the regions and check. `torque_scale`: "auto" or a positive number.
/// `max_iterations`: the bound on Algorithm 1's grasps. `candidates`: the objective's candidate
/// count. `budget_ms`: a wall-time cap on the objective's search. `improve`: the command line's
/// `--improve N`, the same as objective="quality", candidates=N. `covered`: "exclude" (no contact
/// or region point inside another body's outline) or "allow". `finger_width`: contacts, and the
/// points of different regions, stand at least this far apart (model units; 0: no limit, the
/// paper's behaviour; default: the model's characteristic length / 8, docs/conventions.md §9).
/// `verify_surface`: on a spatial model, grasps of random surface points on the patches'
/// certified pieces, each checked with its transported pyramid (`--verify-surface N`,
/// docs/spatial.md §14; `SpatialAnalysis.surface_verification`); refused on a planar model.
/// `threads`: the threads one analysis may use (default: every core; 1 inside a pool of
/// processes or threads that runs analyses side by side); the result does not depend on it.
///
/// No grasp within `max_iterations` is an answer (`force_closure` False), not an error. Bad
/// options raise `SettingsError` naming the option (`SettingsTypeError`, also a `TypeError`, for a
/// value of the wrong type). The interpreter is released while it runs.
#[pyfunction]
#[pyo3(signature = (
    model, mu=None, seed=None, contacts=None, rule=None, min_quality_ratio=None,
    min_quality=None, objective=None, search=None, verify=None, torque_scale=None,
    max_iterations=None, candidates=None, budget_ms=None, improve=None, covered=None,
    finger_width=None, verify_surface=None, threads=None
))]
#[allow(clippy::too_many_arguments)]
pub fn analyze<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyAny>,
    mu: Option<Bound<'py, PyAny>>,
    seed: Option<Bound<'py, PyAny>>,
    contacts: Option<Bound<'py, PyAny>>,
    rule: Option<Bound<'py, PyAny>>,
    min_quality_ratio: Option<Bound<'py, PyAny>>,
    min_quality: Option<Bound<'py, PyAny>>,
    objective: Option<Bound<'py, PyAny>>,
    search: Option<Bound<'py, PyAny>>,
    verify: Option<Bound<'py, PyAny>>,
    torque_scale: Option<Bound<'py, PyAny>>,
    max_iterations: Option<Bound<'py, PyAny>>,
    candidates: Option<Bound<'py, PyAny>>,
    budget_ms: Option<Bound<'py, PyAny>>,
    improve: Option<Bound<'py, PyAny>>,
    covered: Option<Bound<'py, PyAny>>,
    finger_width: Option<Bound<'py, PyAny>>,
    verify_surface: Option<Bound<'py, PyAny>>,
    threads: Option<Bound<'py, PyAny>>,
) -> PyResult<Py<PyAny>> {
    let values = [
        mu,
        seed,
        contacts,
        rule,
        min_quality_ratio,
        min_quality,
        objective,
        search,
        verify,
        torque_scale,
        max_iterations,
        candidates,
        budget_ms,
        improve,
        covered,
        finger_width,
        verify_surface,
        threads,
    ];
    let get = |k: &str| {
        ANALYZE_OPTIONS
            .iter()
            .position(|n| *n == k)
            .and_then(|i| values[i].clone())
    };
    if let Ok(spatial) = model.cast::<crate::spatial::SpatialModel>() {
        let (b, _) = options_into(chaingrasp::AnalysisSettings::builder(), get)?;
        let surface = get("verify_surface")
            .map(|v| options::count(&v, "verify_surface"))
            .transpose()?
            .unwrap_or(0);
        let contact_model = (get("mu"), get("torque_scale"));
        return crate::spatial::analyze(py, spatial, b, contact_model, surface).map(|a| {
            a.into_pyobject(py)
                .expect("a new object")
                .into_any()
                .unbind()
        });
    }
    if get("verify_surface").is_some() {
        return Err(Failure::settings(
            "verify_surface: checks grasps of surface points between samples, which a planar \
             model has none of; analyze the model in space (load(path, geometry=\"spatial\"))",
        )
        .into());
    }
    run(py, crate::model::model_arg(model)?, get).map(|a| {
        a.into_pyobject(py)
            .expect("a new object")
            .into_any()
            .unbind()
    })
}
