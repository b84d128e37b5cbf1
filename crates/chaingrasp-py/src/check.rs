//! `chaingrasp.check`: a given grasp decided by hull and by LP (`chaingrasp check`).

use crate::analysis::{contacts as contact_list, Contact};
use crate::model::Model;
use crate::{options, work, Failure};
use chaingrasp::analysis::{check_grasp, parse_contact, prepare};
use chaingrasp::report::{self, Report};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2};
use pyo3::prelude::*;

/// The verdicts on one given grasp: the hull test and the LP test side by side. The fields carry
/// the names of `chaingrasp check --json`'s report (`to_json()`).
#[pyclass(frozen, module = "chaingrasp", name = "Check")]
pub struct Check {
    report: Report,
    wrenches: Vec<f64>,
    dim: usize,
}

#[pymethods]
impl Check {
    /// Whether the hull test finds the grasp force-closure.
    #[getter]
    fn hull_force_closure(&self) -> bool {
        self.report.grasp.force_closure
    }
    /// Whether the LP test finds it force-closure.
    #[getter]
    fn lp_force_closure(&self) -> bool {
        self.report.grasp.lp.verdict == "fc"
    }
    /// Q when force-closure, else None.
    #[getter]
    fn quality(&self) -> Option<f64> {
        self.report.grasp.quality
    }
    /// The signed distance from the origin to the closest facet of the wrench hull (Q when
    /// force-closure, <= 0 otherwise); None when the hull is flat.
    #[getter]
    fn hull_quality(&self) -> Option<f64> {
        self.report.grasp.hull.quality
    }
    /// The hull verdict: "fc", "not_fc" or "undecided".
    #[getter]
    fn hull_verdict(&self) -> &'static str {
        self.report.grasp.hull.verdict
    }
    /// The LP verdict: "fc", "not_fc" or "undecided".
    #[getter]
    fn lp_verdict(&self) -> &'static str {
        self.report.grasp.lp.verdict
    }
    /// t* of the verdict LP (positive iff force-closure).
    #[getter]
    fn lp_margin(&self) -> Option<f64> {
        self.report.grasp.lp.margin
    }
    /// The LP ray quality along the closest facet's normal (equals Q when force-closure).
    #[getter]
    fn lp_ray_quality(&self) -> Option<f64> {
        self.report.grasp.lp.ray_quality
    }
    /// The QP distance of the wrench hull from the origin (grasps that are not force-closure).
    #[getter]
    fn lp_distance(&self) -> Option<f64> {
        self.report.grasp.lp.distance
    }
    /// Whether the hull and LP verdicts agree.
    #[getter]
    fn agree(&self) -> bool {
        self.report.grasp.lp.agrees_with_hull
    }
    /// The linear rank of the primitive wrenches.
    #[getter]
    fn rank(&self) -> usize {
        self.report.grasp.hull.rank
    }
    /// The grasp's contacts.
    #[getter]
    fn contacts(&self) -> Vec<Contact> {
        contact_list(&self.report.grasp.contacts)
    }
    /// The primitive wrenches of the grasp, the points whose convex hull decides: a float64 array
    /// of shape (m, dimension), two rows per contact (one per edge of its friction cone, one with
    /// mu = 0), torques divided by the torque scale.
    #[getter]
    fn wrenches<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        Array2::from_shape_vec(
            (self.wrenches.len() / self.dim, self.dim),
            self.wrenches.clone(),
        )
        .expect("rows of the dimension")
        .into_pyarray(py)
    }
    /// The JSON report `chaingrasp check --json` writes for the same grasp.
    fn to_json(&self) -> String {
        report::to_json(&self.report)
    }
    fn __repr__(&self) -> String {
        format!(
            "<chaingrasp.Check hull {}, LP {}, quality {}>",
            self.report.grasp.hull.verdict,
            self.report.grasp.lp.verdict,
            self.report
                .grasp
                .hull
                .quality
                .map_or("-".into(), |q| format!("{q:.6}"))
        )
    }
}

/// One contact: `"BODY:INDEX"` text, or a `Contact` of an analysis.
#[derive(FromPyObject)]
pub enum ContactArg {
    Text(String),
    Contact(Py<Contact>),
}

/// Decides a given grasp by the convex hull and by linear programming, side by side
/// (`chaingrasp check`).
///
/// `contacts`: a list of `"BODY:INDEX"` (body name or number, index among its boundary points)
/// or `Contact` objects. `mu`: friction coefficient. `torque_scale`: "auto" or a positive number.
/// Raises `SettingsError` for a contact that names no boundary point.
#[pyfunction]
#[pyo3(signature = (model, contacts, mu=0.5, torque_scale=None),
       text_signature = "(model, contacts, mu=0.5, torque_scale='auto')")]
pub fn check(
    py: Python<'_>,
    model: &Bound<'_, Model>,
    contacts: Vec<ContactArg>,
    mu: f64,
    torque_scale: Option<&Bound<'_, PyAny>>,
) -> PyResult<Check> {
    let m = model.get();
    let mut b = m.settings().mu(mu);
    if let Some(t) = torque_scale {
        b = b.torque_scale(options::torque_scale(t)?);
    }
    let texts: Vec<String> = contacts
        .into_iter()
        .map(|c| match c {
            ContactArg::Text(t) => t,
            ContactArg::Contact(c) => {
                let c = c.get();
                format!("{}:{}", c.body_name(), c.local_index())
            }
        })
        .collect();
    let model = &m.model;
    work(py, move || {
        let settings = b.build()?;
        let closure = settings.search().closure();
        let chaingrasp::analysis::Prepared {
            posed,
            boundary,
            space,
            table,
        } = prepare(model, &settings)?;
        let grasp = texts
            .iter()
            .map(|t| {
                parse_contact(model, &boundary, t)
                    .map_err(|e| Failure::settings(format!("contact {e}")))
            })
            .collect::<Result<Vec<_>, _>>()?;
        let c = check_grasp(&table, &grasp, closure);
        Ok(Check {
            wrenches: table.grasp_primitives(&grasp),
            dim: table.dim(),
            report: report::check_report(
                &posed,
                &boundary,
                &space,
                settings.mu(),
                &grasp,
                &c.hull,
                &c.lp,
                closure.tolerance(),
            ),
        })
    })
}
