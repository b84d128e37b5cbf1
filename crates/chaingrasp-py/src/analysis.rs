//! `chaingrasp.analyze` and what it returns: `Analysis`, `Contact`, `Region`, `Verification`.

use crate::model::Model;
use crate::{options, work};
use chaingrasp::analysis::AnalysisSettings;
use chaingrasp::model::PlanarModel;
use chaingrasp::report::{self, ContactReport, RegionReport, Report};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;
use std::collections::BTreeMap;
use std::sync::{Arc, OnceLock};

self_cell::self_cell!(
    /// An analysis together with the model it borrows.
    struct Held {
        owner: Arc<PlanarModel>,
        #[covariant]
        dependent: LibAnalysis,
    }
);

type LibAnalysis<'m> = chaingrasp::analysis::Analysis<'m>;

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
    fn __len__(&self) -> usize {
        self.r.indices.len()
    }
    fn __repr__(&self) -> String {
        format!(
            "<chaingrasp.Region of contact {} on {}: {} points, arc length {:.5}>",
            self.r.contact,
            self.r.body,
            self.r.indices.len(),
            self.r.arc_length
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
/// The fields carry the names of the JSON report (`to_json()`), schema `chaingrasp/report-v1`.
#[pyclass(frozen, module = "chaingrasp", name = "Analysis")]
pub struct Analysis {
    held: Held,
    settings: AnalysisSettings,
    report: OnceLock<Report>,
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
            Ok(chaingrasp::render::render_svg(
                &chaingrasp::render::analysis_picture(held.borrow_dependent()),
            ))
        })
    }
    fn __repr__(&self) -> String {
        let r = self.report();
        let points: usize = r.icrs.iter().flatten().map(|i| i.indices.len()).sum();
        match r.grasp.quality {
            Some(q) if r.grasp.force_closure => format!(
                "<chaingrasp.Analysis {}: force-closure, Q = {q:.6}, {} contacts, {points} region points>",
                r.model.name,
                r.grasp.contacts.len()
            ),
            _ => format!(
                "<chaingrasp.Analysis {}: no force-closure grasp in {} iterations>",
                r.model.name,
                r.grasp.iterations.unwrap_or(0)
            ),
        }
    }
}

/// Finds a force-closure grasp (Algorithm 1) and its independent contact regions (Algorithm 2),
/// with the command line's options and defaults (`chaingrasp analyze`).
///
/// `contacts`: "auto", a total N, "BODY=K,..." or a dict body -> count. `rule`: "primitive" or
/// "paper". `min_quality_ratio`: R in q_min = R·Q, 0 < R <= 1 (default 1). `min_quality`: an
/// absolute q_min, whatever grasp is chosen (excludes `min_quality_ratio`). `objective`: "first"
/// (the paper's pipeline), "quality" (a seeded hill climb that raises Q before the regions, the
/// command line's `--improve 300`) or "regions" (a search for the grasp whose weakest region is
/// largest at the floor, `--objective regions`). `search`: "paper" or "random". `verify`: grasps to sample
/// from the regions and check. `torque_scale`: "auto" or a positive number. `candidates`: the
/// objective's candidate count (`--candidates`: 300 moves for "quality", 600 grasps for
/// "regions"). `budget_ms`: a wall-time cap on the region search (`--budget-ms`).
///
/// No grasp within `max_iterations` is an answer (`force_closure` False), not an error. Bad
/// options raise `SettingsError`. The interpreter is released while it runs.
#[pyfunction]
#[pyo3(signature = (
    model, mu=0.5, seed=None, contacts=None, rule="primitive", min_quality_ratio=None,
    min_quality=None, objective="first", search="paper", verify=None, torque_scale=None,
    max_iterations=None, candidates=None, budget_ms=None
), text_signature = "(model, mu=0.5, seed=1, contacts='auto', rule='primitive', \
    min_quality_ratio=None, min_quality=None, objective='first', search='paper', verify=0, \
    torque_scale='auto', max_iterations=20000, candidates=None, budget_ms=None)")]
#[allow(clippy::too_many_arguments)]
pub fn analyze(
    py: Python<'_>,
    model: &Bound<'_, Model>,
    mu: f64,
    seed: Option<&Bound<'_, PyAny>>,
    contacts: Option<&Bound<'_, PyAny>>,
    rule: &str,
    min_quality_ratio: Option<f64>,
    min_quality: Option<f64>,
    objective: &str,
    search: &str,
    verify: Option<&Bound<'_, PyAny>>,
    torque_scale: Option<&Bound<'_, PyAny>>,
    max_iterations: Option<&Bound<'_, PyAny>>,
    candidates: Option<&Bound<'_, PyAny>>,
    budget_ms: Option<&Bound<'_, PyAny>>,
) -> PyResult<Analysis> {
    let m = model.get();
    let mut b = m
        .settings()
        .mu(mu)
        .rule(options::rule(rule)?)
        .search_method(options::search(search)?);
    if let Some(s) = seed {
        b = b.seed(options::seed(s)?);
    }
    if let Some(c) = contacts {
        b = b.contacts(options::contacts(c)?);
    }
    if let Some(v) = verify {
        b = b.verify(options::count(v, "verify")?);
    }
    if let Some(t) = torque_scale {
        b = b.torque_scale(options::torque_scale(t)?);
    }
    if let Some(n) = max_iterations {
        b = b.max_iterations(options::count(n, "max_iterations")?);
    }
    let mut b = options::objective(b, objective, min_quality_ratio, min_quality)?;
    if let Some(n) = candidates {
        b = b.candidates(Some(options::count(n, "candidates")?));
    }
    if let Some(ms) = budget_ms {
        let ms = options::count(ms, "budget_ms")?;
        b = b.budget(Some(std::time::Duration::from_millis(ms as u64)));
    }
    let owner = m.model.clone();
    work(py, move || {
        let settings = b.build()?;
        let held = Held::try_new(owner, |model| {
            chaingrasp::analysis::analyze(model, &settings)
        })?;
        Ok(Analysis {
            held,
            settings,
            report: OnceLock::new(),
        })
    })
}
