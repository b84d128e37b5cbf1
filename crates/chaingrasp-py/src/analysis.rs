//! `chaingrasp.analyze` and what it returns: `Analysis`, `Contact`, `Region`, `Verification`.

use crate::model::Model;
use crate::options::count_noun;
use crate::{options, work, Failure};
use chaingrasp::stages::analysis::{AnalysisSettings, QualityFloor};
use chaingrasp::stages::model::PlanarModel;
use chaingrasp::stages::report::{self, ContactReport, RegionReport, Report};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use std::collections::hash_map::DefaultHasher;
use std::collections::BTreeMap;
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

type LibAnalysis<'m> = chaingrasp::stages::analysis::Analysis<'m>;

/// One contact of a grasp.
#[pyclass(frozen, module = "chaingrasp", name = "Contact")]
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
    r: RegionReport,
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
    /// Indices among the body's boundary points (int64 array), the contact's own first.
    #[getter]
    fn indices<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        let v: Vec<i64> = self.r.indices.iter().map(|&i| i as i64).collect();
        v.into_pyarray(py)
    }
    /// Positions, float64 array of shape (k, 2).
    #[getter]
    fn points<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        rows(py, &self.r.points)
    }
    /// Inward unit normals, float64 array of shape (k, 2).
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
    v: report::VerificationReport,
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
    held: Held,
    settings: AnalysisSettings,
    report: OnceLock<Report>,
    /// The model and the keyword arguments `analyze` was given: what pickling runs again.
    model: Py<Model>,
    kwargs: Py<PyDict>,
    /// `min_quality_ratio`, `min_quality` or `default`: where the floor came from.
    floor_source: &'static str,
}

impl Analysis {
    fn report(&self) -> &Report {
        self.report.get_or_init(|| {
            report::analysis_report(self.held.borrow_dependent(), &self.settings, true)
        })
    }
}

#[pymethods]
impl Analysis {
    /// Whether the final grasp is force-closure (hull test).
    #[getter]
    fn force_closure(&self) -> bool {
        self.report().grasp.force_closure
    }
    /// Q of the final grasp (distance from the origin to the closest facet of its wrench hull),
    /// or None without a force-closure grasp. Above dimension 10 a certified lower bound.
    #[getter]
    fn quality(&self) -> Option<f64> {
        self.report().grasp.quality
    }
    /// Grasps tried by the search.
    #[getter]
    fn iterations(&self) -> Option<usize> {
        self.report().grasp.iterations
    }
    /// The final grasp's contacts (a list of `Contact`).
    #[getter]
    fn contacts(&self) -> Vec<Contact> {
        contacts(&self.report().grasp.contacts)
    }
    /// The search's first grasp.
    #[getter]
    fn initial_contacts(&self) -> Vec<Contact> {
        contacts(
            self.report()
                .grasp
                .initial_contacts
                .as_deref()
                .unwrap_or(&[]),
        )
    }
    /// The independent contact regions, one `Region` per contact (empty without a grasp).
    #[getter]
    fn regions(&self) -> Vec<Region> {
        self.report()
            .icrs
            .iter()
            .flatten()
            .map(|r| Region { r: r.clone() })
            .collect()
    }
    /// The weakest region (the smallest share of its body's boundary), or None without regions:
    /// the summary's "weakest region" line.
    #[getter]
    fn weakest(&self) -> Option<Region> {
        self.report()
            .icrs
            .iter()
            .flatten()
            .find(|r| r.weakest)
            .map(|r| Region { r: r.clone() })
    }
    /// q_min, the quality every choice of one point per region keeps (None without a grasp).
    #[getter]
    fn min_quality(&self) -> Option<f64> {
        self.report().settings.min_quality
    }
    /// The sampling check (`verify=N`), or None.
    #[getter]
    fn verification(&self) -> Option<Verification> {
        self.report()
            .verification
            .clone()
            .map(|v| Verification { v })
    }
    /// The quality improvement (`objective="quality"`): tries, accepted, quality_before,
    /// quality_after; or None.
    #[getter]
    fn improvement(&self) -> Option<BTreeMap<&'static str, f64>> {
        self.report().grasp.improvement.clone()
    }
    /// What the grasp search did, as a dict: `iterations` (Algorithm 1's grasps tried),
    /// `region_basis` (which facets the regions came from: full_hull, sub_polytope, balls or
    /// none), and under `objective="regions"` the region search's statistics: `candidates`
    /// (grasps scored), `accepted` (moves kept), `stopped_by_time`, `start_weakest_fraction`
    /// (the best start grasp's weakest share, the evidence the search improved on it),
    /// `weakest_fraction` (the final grasp's) and `candidates_per_second`.
    #[getter]
    fn search<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let r = self.report();
        let a = self.held.borrow_dependent();
        let d = PyDict::new(py);
        d.set_item("iterations", r.grasp.iterations)?;
        d.set_item(
            "region_basis",
            r.grasp.region_basis.as_ref().map(|b| b.kind),
        )?;
        if let (Some(rs), Some(lib)) = (&r.grasp.region_search, &a.region_search) {
            d.set_item("candidates", rs.candidates)?;
            d.set_item("accepted", rs.accepted)?;
            d.set_item("stopped_by_time", rs.stopped_by_time)?;
            d.set_item("start_weakest_fraction", rs.start_weakest_fraction)?;
            let weakest = r
                .icrs
                .iter()
                .flatten()
                .find(|i| i.weakest)
                .map(|i| i.boundary_fraction);
            d.set_item("weakest_fraction", weakest)?;
            d.set_item("candidates_per_second", lib.rate)?;
        }
        Ok(d)
    }
    /// The settings the analysis ran with, as a dict: the report's `settings` (mu, torque_scale,
    /// rule, min_quality, min_quality_ratio, objective, candidates, seed, contacts, search,
    /// max_iterations, closure_tolerance) and `floor`: `{"kind": "ratio" or "absolute",
    /// "value": R or q_min, "source": "min_quality_ratio", "min_quality" or "default"}`.
    #[getter]
    fn settings<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let d = pythonize::pythonize(py, &self.report().settings)?;
        let floor = PyDict::new(py);
        let (kind, value) = match self.settings.floor() {
            QualityFloor::Ratio(r) => ("ratio", r),
            QualityFloor::Absolute(q) => ("absolute", q),
        };
        floor.set_item("kind", kind)?;
        floor.set_item("value", value)?;
        floor.set_item("source", self.floor_source)?;
        d.set_item("floor", floor)?;
        d.set_item("verify", self.settings.verify())?;
        Ok(d)
    }
    /// Whether the LP test also finds the final grasp force-closure.
    #[getter]
    fn lp_force_closure(&self) -> bool {
        self.report().grasp.lp.verdict == "fc"
    }
    /// t* of the LP verdict.
    #[getter]
    fn lp_margin(&self) -> Option<f64> {
        self.report().grasp.lp.margin
    }
    /// The LP ray quality along the closest facet's normal (equals Q when force-closure).
    #[getter]
    fn lp_ray_quality(&self) -> Option<f64> {
        self.report().grasp.lp.ray_quality
    }
    /// Stage times in milliseconds: load (pose, sample, tabulate), synthesis, icr, lp, verify,
    /// total (the report's `timings_ms`).
    #[getter]
    fn timings(&self) -> BTreeMap<&'static str, f64> {
        self.report().timings_ms.clone().unwrap_or_default()
    }
    /// The model it analysed.
    #[getter]
    fn model(&self, py: Python<'_>) -> Py<Model> {
        self.model.clone_ref(py)
    }
    /// The JSON report, schema `chaingrasp/report-v1`: the text `chaingrasp analyze --json`
    /// writes for the same model and options (timings apart).
    fn to_json(&self) -> String {
        report::to_json(self.report())
    }
    /// The SVG picture `chaingrasp analyze --svg` draws: the initial grasp beside the final
    /// grasp and its regions.
    fn to_svg(&self, py: Python<'_>) -> PyResult<String> {
        let held = &self.held;
        work(py, || {
            Ok(chaingrasp::stages::render::render_svg(
                &chaingrasp::stages::render::analysis_picture(held.borrow_dependent()),
            ))
        })
    }
    /// The picture (Jupyter shows it inline).
    fn _repr_svg_(&self, py: Python<'_>) -> PyResult<String> {
        self.to_svg(py)
    }
    /// The picture with the contact table: each region's size, arc length and share, the
    /// weakest marked (Jupyter's rich display).
    fn _repr_html_(&self, py: Python<'_>) -> PyResult<String> {
        let svg = self.to_svg(py)?;
        let r = self.report();
        let headline = match r.grasp.quality {
            Some(q) if r.grasp.force_closure => format!(
                "force-closure, Q = {q:.6}, q_min = {:.6}",
                r.settings.min_quality.unwrap_or(f64::NAN)
            ),
            _ => "no force-closure grasp".to_string(),
        };
        let mut html = format!(
            "<div><p><b>{}</b>: {headline}</p>{svg}<table><tr><th>contact</th><th>body</th>\
             <th>index</th><th>point</th><th>region points</th><th>arc length</th>\
             <th>share</th></tr>",
            crate::model::escape(&r.model.name)
        );
        for (k, reg) in r.icrs.iter().flatten().enumerate() {
            let c = &r.grasp.contacts[reg.contact];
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
    /// The text summary `chaingrasp analyze` prints (without `--quiet`).
    fn __str__(&self) -> String {
        chaingrasp::stages::summary::analysis_summary(
            self.held.borrow_dependent(),
            &self.settings,
            self.report(),
        )
    }
    /// Pickles as the same `analyze` call on the (pickled) model: the same seed gives the same
    /// grasp and regions (timings apart; `budget_ms` makes a search depend on the machine).
    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let f = py
            .import("chaingrasp._chaingrasp")?
            .getattr("_analysis_from")?;
        let args = (self.model.clone_ref(py), self.kwargs.clone_ref(py)).into_pyobject(py)?;
        Ok((f, args))
    }
    fn __repr__(&self) -> String {
        let r = self.report();
        let points: usize = r.icrs.iter().flatten().map(|i| i.indices.len()).sum();
        match r.grasp.quality {
            Some(q) if r.grasp.force_closure => format!(
                "<chaingrasp.Analysis {}: force-closure, Q = {q:.6}, {}, {}>",
                r.model.name,
                count_noun(r.grasp.contacts.len(), "contact", "contacts"),
                count_noun(points, "region point", "region points")
            ),
            _ => format!(
                "<chaingrasp.Analysis {}: no force-closure grasp in {}>",
                r.model.name,
                count_noun(r.grasp.iterations.unwrap_or(0), "iteration", "iterations")
            ),
        }
    }
}

/// `analyze(model, **kwargs)`: what an unpickled `Analysis` runs.
#[pyfunction]
pub fn _analysis_from(
    py: Python<'_>,
    model: &Bound<'_, Model>,
    kwargs: &Bound<'_, PyDict>,
) -> PyResult<Analysis> {
    let get = |k: &str| kwargs.get_item(k).ok().flatten().filter(|v| !v.is_none());
    run(py, model, |k| get(k), kwargs.copy()?)
}

/// The keyword arguments of `analyze`, in its order.
pub(crate) const ANALYZE_OPTIONS: [&str; 15] = [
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
];

/// The settings of `analyze` from its keyword values (`get(name)`: the value given, None for the
/// library's default), and where the floor came from.
fn analysis_settings<'py>(
    model: &Model,
    get: impl Fn(&str) -> Option<Bound<'py, PyAny>>,
) -> Result<
    (
        chaingrasp::stages::analysis::AnalysisSettingsBuilder,
        &'static str,
    ),
    Failure,
> {
    let mut b = model.settings();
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
    Ok((b, source))
}

fn run<'py>(
    py: Python<'py>,
    model: &Bound<'py, Model>,
    get: impl Fn(&str) -> Option<Bound<'py, PyAny>>,
    kwargs: Bound<'py, PyDict>,
) -> PyResult<Analysis> {
    let m = model.get();
    let (b, floor_source) = analysis_settings(m, get)?;
    let owner = m.model.clone();
    let (held, settings) = work(py, move || {
        let settings = b.build()?;
        let held = Held::try_new(owner, |model| {
            chaingrasp::stages::analysis::analyze(model, &settings)
        })?;
        Ok((held, settings))
    })?;
    Ok(Analysis {
        held,
        settings,
        report: OnceLock::new(),
        model: model.clone().unbind(),
        kwargs: kwargs.unbind(),
        floor_source,
    })
}

/// Finds a force-closure grasp (Algorithm 1) and its independent contact regions (Algorithm 2),
/// with the command line's options (`chaingrasp analyze`). An option left None takes the
/// library's default, which is the command line's.
///
/// `mu`: friction coefficient. `seed`: the random stream's seed. `contacts`: "auto", a total N,
/// "BODY=K,..." or a dict body -> count. `rule`: "primitive" or "paper". `min_quality_ratio`: R
/// in q_min = R·Q, 0 < R <= 1. `min_quality`: an absolute q_min, whatever grasp is chosen
/// (excludes `min_quality_ratio`). `objective`: "first" (the paper's pipeline), "quality" (a
/// seeded hill climb that raises Q before the regions) or "regions" (a search for the grasp whose
/// weakest region is largest at the floor). `search`: "paper" or "random". `verify`: grasps to
/// sample from the regions and check. `torque_scale`: "auto" or a positive number.
/// `max_iterations`: the bound on Algorithm 1's grasps. `candidates`: the objective's candidate
/// count. `budget_ms`: a wall-time cap on the objective's search. `improve`: the command line's
/// `--improve N`, the same as objective="quality", candidates=N. `covered`: "exclude" (no contact
/// or region point inside another body's outline) or "allow".
///
/// No grasp within `max_iterations` is an answer (`force_closure` False), not an error. Bad
/// options raise `SettingsError` naming the option. The interpreter is released while it runs.
#[pyfunction]
#[pyo3(signature = (
    model, mu=None, seed=None, contacts=None, rule=None, min_quality_ratio=None,
    min_quality=None, objective=None, search=None, verify=None, torque_scale=None,
    max_iterations=None, candidates=None, budget_ms=None, improve=None, covered=None
))]
#[allow(clippy::too_many_arguments)]
pub fn analyze<'py>(
    py: Python<'py>,
    model: &Bound<'py, Model>,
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
) -> PyResult<Analysis> {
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
    ];
    let kwargs = PyDict::new(py);
    for (name, v) in ANALYZE_OPTIONS.iter().zip(&values) {
        if let Some(v) = v {
            kwargs.set_item(name, v)?;
        }
    }
    let get = |k: &str| {
        ANALYZE_OPTIONS
            .iter()
            .position(|n| *n == k)
            .and_then(|i| values[i].clone())
    };
    run(py, model, get, kwargs)
}
