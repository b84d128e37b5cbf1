//! Spatial models in Python (docs/spatial.md): `chaingrasp.SpatialModel`, which `load` returns
//! for a model analysed in space, and `chaingrasp.SpatialCheck`, which `check` returns for one.
//! Points, normals and tangents are numpy arrays of shape (n, 3) in the world frame at the
//! model's configuration.

use crate::{options, work, Failure};
use chaingrasp::planar::model::{Configuration, LoadOptions};
use chaingrasp::planar::wrench::TorqueScale;
use chaingrasp::spatial::{
    check_spatial, inspect_report, load_in_geometry_str, model_picture, prepare_spatial,
    render_spatial_svg, Geometry, LoadedModel, PreparedSpatial, PrimitiveTable,
    SpatialCheck as LibCheck, SpatialError, SpatialModel as LibModel, SpatialSettings, WrenchMap,
};
use numpy::ndarray::{Array1, Array2};
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::Arc;

self_cell::self_cell!(
    /// A spatial model prepared at its settings (posed, `Ω`, reachability, the wrench table at
    /// the default friction), together with the model it borrows.
    pub(crate) struct SpatialCell {
        owner: Arc<LibModel>,
        #[covariant]
        dependent: PreparedSpatial,
    }
);

/// Two float64 arrays of shape (k, 3).
type Rows3<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<f64>>);

/// What a `SpatialModel` pickles as, tagged so a pickle of another version is refused.
const PICKLE_FORMAT: &str = "chaingrasp.SpatialModel/1";

/// Why the spatial library refused, as the exception Python raises: a model that does not load
/// is a `ModelError` (`ModelFileNotFoundError` for a missing file), a value out of range a
/// `SettingsError`.
pub(crate) fn failure(e: SpatialError) -> Failure {
    match e {
        SpatialError::Model { source } => Failure::load(source),
        SpatialError::ConeEdges { .. }
        | SpatialError::Setting { .. }
        | SpatialError::Contact { .. }
        | SpatialError::TooManyContacts { .. } => {
            Failure::settings(crate::one_line(&e.to_string()))
        }
        e => Failure::Model(crate::one_line(&e.to_string())),
    }
}

/// Where the model came from, for pickles: the URDF text and the paths to find meshes again.
#[derive(Clone, Debug)]
pub(crate) struct SpatialSource {
    pub(crate) urdf: Arc<str>,
    pub(crate) path: PathBuf,
    pub(crate) absolute: PathBuf,
    pub(crate) package_paths: Vec<(String, PathBuf)>,
}

/// A spatial articulated object loaded from URDF (docs/spatial.md): bodies in space, joints with
/// any axes, each body's surface sampled evenly by area. Made by `load` for a model whose moving
/// axes do not fit one plane (or with `geometry="spatial"`); pass it to `check`. Immutable:
/// `with_joints` returns the model at other joint values. Pickles with its URDF text.
#[pyclass(frozen, module = "chaingrasp", name = "SpatialModel")]
pub struct SpatialModel {
    pub(crate) cell: SpatialCell,
    reason: String,
    joints: Configuration,
    spacing: Option<f64>,
    cone_edges: usize,
    source: SpatialSource,
}

/// The settings of a model at these joint values, spacing and edges, with friction and torque
/// scale `mu` and `torque_scale` (the defaults when `None`).
fn settings(
    joints: &Configuration,
    spacing: Option<f64>,
    cone_edges: usize,
    mu: Option<f64>,
    torque_scale: Option<&TorqueScale>,
) -> Result<SpatialSettings, Failure> {
    let mut b = SpatialSettings::builder()
        .joints(joints.clone())
        .spacing(spacing)
        .cone_edges(cone_edges);
    if let Some(mu) = mu {
        b = b.mu(mu);
    }
    if let Some(TorqueScale::Fixed(v)) = torque_scale {
        b = b.torque_scale(Some(*v));
    }
    b.build().map_err(failure)
}

/// The model prepared at its settings.
pub(crate) fn prepared(
    model: Arc<LibModel>,
    reason: String,
    joints: Configuration,
    spacing: Option<f64>,
    cone_edges: usize,
    source: SpatialSource,
) -> Result<SpatialModel, Failure> {
    let s = settings(&joints, spacing, cone_edges, None, None)?;
    let cell = SpatialCell::try_new(model, |m| prepare_spatial(m, &s)).map_err(failure)?;
    Ok(SpatialModel {
        cell,
        reason,
        joints,
        spacing,
        cone_edges,
        source,
    })
}

fn rows3<'py>(py: Python<'py>, v: &[[f64; 3]]) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_vec((v.len(), 3), v.iter().flatten().copied().collect())
        .expect("rows of 3")
        .into_pyarray(py)
}

impl SpatialModel {
    fn model(&self) -> &LibModel {
        self.cell.borrow_owner()
    }

    fn p(&self) -> &PreparedSpatial<'_> {
        self.cell.borrow_dependent()
    }

    fn body(&self, body: &Bound<'_, PyAny>) -> PyResult<usize> {
        let bodies = &self.model().bodies;
        if let Ok(name) = body.extract::<String>() {
            return bodies.iter().position(|b| b.name == name).ok_or_else(|| {
                let names: Vec<&str> = bodies.iter().map(|b| b.name.as_str()).collect();
                Failure::settings(format!(
                    "no body '{name}' (the model has: {})",
                    names.join(", ")
                ))
                .into()
            });
        }
        let k = options::integer(body, "body")?;
        usize::try_from(k)
            .ok()
            .filter(|&k| k < bodies.len())
            .ok_or_else(|| {
                Failure::settings(format!(
                    "no body {k} (the model has {})",
                    options::count_noun(bodies.len(), "body", "bodies")
                ))
                .into()
            })
    }

    fn joint_values(&self) -> BTreeMap<String, f64> {
        self.model()
            .joints
            .iter()
            .zip(&self.p().posed.configuration.values)
            .map(|(j, v)| (j.name.clone(), *v))
            .collect()
    }

    fn reposed(&self, py: Python<'_>, changes: Configuration) -> PyResult<SpatialModel> {
        let mut joints = self.joints.clone();
        for (name, value) in changes.iter() {
            joints.set(name, value);
        }
        let model = Arc::clone(self.cell.borrow_owner());
        let (reason, spacing, edges, source) = (
            self.reason.clone(),
            self.spacing,
            self.cone_edges,
            self.source.clone(),
        );
        work(py, move || {
            prepared(model, reason, joints, spacing, edges, source)
        })
    }

    /// Decides `texts` (contacts as `BODY:INDEX`) at friction `mu` and torque scale
    /// `torque_scale` (the model's defaults when `None`).
    pub(crate) fn check(
        &self,
        texts: &[String],
        mu: Option<f64>,
        torque_scale: Option<&TorqueScale>,
    ) -> Result<(LibCheck, Vec<f64>, usize), Failure> {
        let s = settings(
            &self.joints,
            self.spacing,
            self.cone_edges,
            mu,
            torque_scale,
        )?;
        let base = self.p();
        let grasp = base.parse_contacts(texts).map_err(|e| match e {
            SpatialError::Contact { .. } => Failure::settings(format!("contact {e}")),
            e => failure(e),
        })?;
        // The samples and reachability do not depend on the friction or the torque scale: only
        // the wrench table is made again for others than the defaults.
        let rebuilt;
        let p = if mu.is_none() && !matches!(torque_scale, Some(TorqueScale::Fixed(_))) {
            base
        } else {
            let mut p = base.clone();
            let map = WrenchMap::new(&p.posed, s.torque_scale()).map_err(failure)?;
            p.table = PrimitiveTable::new(&map, &p.samples, s.pyramid());
            p.torque_scale = map.torque_scale;
            rebuilt = p;
            &rebuilt
        };
        let c = check_spatial(p, &s, &grasp, &self.reason).map_err(failure)?;
        Ok((c, p.table.grasp_rows(&grasp), p.table.dim))
    }
}

#[pymethods]
impl SpatialModel {
    /// The `<robot name>`.
    #[getter]
    fn name(&self) -> &str {
        &self.model().name
    }

    /// The URDF file it was loaded from.
    #[getter]
    fn source(&self) -> PathBuf {
        self.model().source.clone()
    }

    /// Always "spatial" (a planar model is a `Model`).
    #[getter]
    fn geometry(&self) -> &'static str {
        "spatial"
    }

    /// Why the model is analysed in space: "asked for", or what `geometry="auto"` saw.
    #[getter]
    fn geometry_reason(&self) -> &str {
        &self.reason
    }

    /// Body names, the root first (a body is the links merged by fixed joints, named by its
    /// topmost link).
    #[getter]
    fn bodies(&self) -> Vec<String> {
        self.model().bodies.iter().map(|b| b.name.clone()).collect()
    }

    /// Names of the moving joints, in wrench-component order.
    #[getter]
    fn joints(&self) -> Vec<String> {
        self.model().joints.iter().map(|j| j.name.clone()).collect()
    }

    /// The joint values the model is posed at, name → value: a read-only mapping.
    #[getter]
    fn configuration<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let proxy = py.import("types")?.getattr("MappingProxyType")?;
        proxy.call1((self.joint_values().into_pyobject(py)?,))
    }

    /// Joint ranges, name → `(lower, upper)`, or None for a joint without limits.
    #[getter]
    fn limits(&self) -> BTreeMap<String, Option<(f64, f64)>> {
        self.model()
            .joints
            .iter()
            .map(|j| (j.name.clone(), j.limits.map(|[a, b]| (a, b))))
            .collect()
    }

    /// Each body's parent body, name → name (None for the root).
    #[getter]
    fn parents(&self) -> BTreeMap<String, Option<String>> {
        let m = self.model();
        m.bodies
            .iter()
            .map(|b| {
                (
                    b.name.clone(),
                    b.joint.map(|j| m.bodies[m.joints[j].parent].name.clone()),
                )
            })
            .collect()
    }

    /// The dimension of the generalized wrench space, 6 + the moving joints.
    #[getter]
    fn dimension(&self) -> usize {
        self.model().wrench_dim()
    }

    /// The spacing of Ω in model units (the default when `load` was given none).
    #[getter]
    fn spacing(&self) -> f64 {
        self.p().samples.spacing
    }

    /// The edges of the pyramid inscribed in each friction cone.
    #[getter]
    fn cone_edges(&self) -> usize {
        self.cone_edges
    }

    /// Samples of Ω in all.
    #[getter]
    fn samples(&self) -> usize {
        self.p().samples.len()
    }

    /// The joints' unit axes and anchors in the world at the configuration: two float64 arrays
    /// of shape (k, 3), row j the joint `joints[j]`.
    #[getter]
    fn axes<'py>(&self, py: Python<'py>) -> Rows3<'py> {
        let posed = &self.p().posed;
        let a: Vec<[f64; 3]> = posed.axes.iter().map(|v| [v.x, v.y, v.z]).collect();
        let q: Vec<[f64; 3]> = posed.anchors.iter().map(|p| [p.x, p.y, p.z]).collect();
        (rows3(py, &a), rows3(py, &q))
    }

    /// The sampled surface of one body (name or number) at the model's configuration:
    /// `(points, normals)`, two float64 arrays of shape (k, 3) in the world frame; normals are
    /// inward unit normals. Row i is the sample `BODY:i` of `check` and of the report.
    fn surface<'py>(&self, py: Python<'py>, body: &Bound<'py, PyAny>) -> PyResult<Rows3<'py>> {
        let b = self.body(body)?;
        let p = self.p();
        let r = p.samples.ranges[b].clone();
        let pts: Vec<[f64; 3]> = p.table.points[r.clone()]
            .iter()
            .map(|q| [q.x, q.y, q.z])
            .collect();
        let nrm: Vec<[f64; 3]> = p.table.normals[r].iter().map(|n| [n.x, n.y, n.z]).collect();
        Ok((rows3(py, &pts), rows3(py, &nrm)))
    }

    /// Which samples of one body (name or number) a finger reaches at the configuration: a bool
    /// array of shape (k,), row i the sample `BODY:i` (docs/spatial.md §7).
    fn reachable<'py>(
        &self,
        py: Python<'py>,
        body: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<bool>>> {
        let b = self.body(body)?;
        let p = self.p();
        Ok(Array1::from_vec(p.reachable[p.samples.ranges[b].clone()].to_vec()).into_pyarray(py))
    }

    /// What `chaingrasp inspect --json` writes for this model (report-v2 without a grasp), as a
    /// dict: bodies (frames, areas, samples), joints (world axes and anchors), settings and the
    /// wrench space.
    fn inspect<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let s = settings(&self.joints, self.spacing, self.cone_edges, None, None)?;
        let r = inspect_report(self.p(), &s, &self.reason);
        py.import("json")?
            .call_method1("loads", (chaingrasp::report::to_json(&r),))
    }

    /// The same model at other joint values, given as keywords; joints not named keep theirs.
    #[pyo3(signature = (**joints))]
    fn with_joints(
        &self,
        py: Python<'_>,
        joints: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<SpatialModel> {
        let changes = match joints {
            Some(j) => options::joints(j.as_any(), "joints")?,
            None => Configuration::new(),
        };
        self.reposed(py, changes)
    }

    /// The same model at the joint values of a mapping; joints not named keep theirs.
    fn posed(&self, py: Python<'_>, joints: &Bound<'_, PyAny>) -> PyResult<SpatialModel> {
        let changes = options::joints(joints, "joints")?;
        self.reposed(py, changes)
    }

    /// The posed model as SVG: three orthographic views and an isometric one.
    fn to_svg(&self, py: Python<'_>) -> PyResult<String> {
        let p = self.p();
        let title = format!(
            "{}: {}, {}",
            self.model().name,
            options::count_noun(self.model().bodies.len(), "body", "bodies"),
            options::count_noun(self.model().joints.len(), "moving joint", "moving joints")
        );
        work(py, || {
            Ok(render_spatial_svg(&model_picture(&p.posed, &title)))
        })
    }

    /// Jupyter's inline picture.
    fn _repr_svg_(&self, py: Python<'_>) -> PyResult<String> {
        self.to_svg(py)
    }

    /// Pickles with the URDF text, its joint values, spacing and edges.
    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let from = py
            .import("chaingrasp._chaingrasp")?
            .getattr("_spatial_model_from")?;
        let s = &self.source;
        let state = PyDict::new(py);
        state.set_item("format", PICKLE_FORMAT)?;
        state.set_item("urdf", &*s.urdf)?;
        state.set_item("path", &s.path)?;
        state.set_item("absolute", &s.absolute)?;
        let paths = PyDict::new(py);
        for (name, dir) in &s.package_paths {
            paths.set_item(name, dir)?;
        }
        state.set_item("package_paths", paths)?;
        state.set_item("reason", &self.reason)?;
        state.set_item("joints", self.joint_values())?;
        state.set_item("spacing", self.spacing)?;
        state.set_item("cone_edges", self.cone_edges)?;
        Ok((from, (state,).into_pyobject(py)?))
    }

    fn __repr__(&self) -> String {
        let m = self.model();
        format!(
            "<chaingrasp.SpatialModel {}: {}, {}, dimension {}, {}>",
            m.name,
            options::count_noun(m.bodies.len(), "body", "bodies"),
            options::count_noun(m.joints.len(), "moving joint", "moving joints"),
            m.wrench_dim(),
            options::count_noun(self.p().samples.len(), "surface sample", "surface samples")
        )
    }
}

/// An unpickled `SpatialModel`: loaded again from the URDF text its pickle carries.
#[pyfunction]
pub fn _spatial_model_from(py: Python<'_>, state: &Bound<'_, PyDict>) -> PyResult<SpatialModel> {
    let item = |k: &str| -> PyResult<Bound<'_, PyAny>> {
        state.get_item(k)?.ok_or_else(|| {
            pyo3::exceptions::PyValueError::new_err(format!(
                "not a pickle of this chaingrasp's SpatialModel (no '{k}'); pickle it again with \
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
    let urdf: String = item("urdf")?.extract()?;
    let path: PathBuf = item("path")?.extract()?;
    let absolute: PathBuf = item("absolute")?.extract()?;
    let package_paths: Vec<(String, PathBuf)> = item("package_paths")?
        .cast::<PyDict>()?
        .iter()
        .map(|(k, v)| Ok((k.extract()?, v.extract()?)))
        .collect::<PyResult<_>>()?;
    let reason: String = item("reason")?.extract()?;
    let joints = options::joints(&item("joints")?, "joints")?;
    let spacing: Option<f64> = item("spacing")?.extract()?;
    let cone_edges: usize = item("cone_edges")?.extract()?;
    let mut load = LoadOptions::default();
    for (name, dir) in &package_paths {
        load.package_paths.insert(name.clone(), dir.clone());
    }
    work(py, move || {
        // Mesh file names are relative to the URDF's folder: the absolute path finds them.
        let choice = load_in_geometry_str(&urdf, Some(&absolute), &load, Geometry::Spatial)
            .map_err(failure)?;
        let LoadedModel::Spatial(mut model) = choice.model else {
            return Err(Failure::Internal(
                "a spatial load gave a planar model".into(),
            ));
        };
        model.source = path.clone();
        let source = SpatialSource {
            urdf: urdf.into(),
            path,
            absolute,
            package_paths,
        };
        prepared(Arc::new(model), reason, joints, spacing, cone_edges, source)
    })
}

/// A given grasp on a spatial model decided by the hull (or, past its facet budget, the LP) and
/// by the LP (`chaingrasp check` on a spatial model). The fields carry the names of its report
/// (`to_json()`, schema report-v2); `str(check)` is the command line's text.
#[pyclass(frozen, module = "chaingrasp", name = "SpatialCheck")]
pub struct SpatialCheck {
    check: LibCheck,
    rows: Vec<f64>,
    dim: usize,
    texts: Vec<String>,
    model: Py<SpatialModel>,
    mu_arg: Option<Py<PyAny>>,
    torque_scale_arg: Option<Py<PyAny>>,
}

impl SpatialCheck {
    fn grasp(&self) -> &chaingrasp::spatial::SpatialGraspReport {
        self.check
            .report
            .grasp
            .as_ref()
            .expect("a check report has its grasp")
    }

    fn column(
        &self,
        f: impl Fn(&chaingrasp::spatial::SpatialContactReport) -> [f64; 3],
    ) -> Vec<[f64; 3]> {
        self.grasp().contacts.iter().map(f).collect()
    }
}

#[pymethods]
impl SpatialCheck {
    /// Whether the grasp is force-closure, by the method that decided (`method`).
    #[getter]
    fn force_closure(&self) -> bool {
        self.grasp().force_closure
    }
    /// Q when force-closure (exact with "qhull", a certified lower bound with "lp-bound"), else
    /// None.
    #[getter]
    fn quality(&self) -> Option<f64> {
        self.grasp().quality
    }
    /// Which test gave the verdict and Q: "qhull" or "lp-bound" (the hull past its facet budget).
    #[getter]
    fn method(&self) -> &'static str {
        self.grasp().hull.method
    }
    /// The hull (or LP-bound) verdict: "fc", "not_fc" or "undecided".
    #[getter]
    fn hull_verdict(&self) -> &'static str {
        self.grasp().hull.verdict
    }
    /// The LP verdict: "fc", "not_fc" or "undecided".
    #[getter]
    fn lp_verdict(&self) -> &'static str {
        self.grasp().lp.verdict
    }
    /// t* of the verdict LP (positive iff force-closure).
    #[getter]
    fn lp_margin(&self) -> Option<f64> {
        self.grasp().lp.margin
    }
    /// Whether the two verdicts agree.
    #[getter]
    fn agree(&self) -> bool {
        self.grasp().lp.agrees_with_hull
    }
    /// The linear rank of the primitive wrenches.
    #[getter]
    fn rank(&self) -> usize {
        self.grasp().hull.rank
    }
    /// The wrench space's dimension, 6 + the moving joints.
    #[getter]
    fn dimension(&self) -> usize {
        self.dim
    }
    /// The contacts as `BODY:INDEX`, in order.
    #[getter]
    fn contacts(&self) -> Vec<String> {
        self.grasp()
            .contacts
            .iter()
            .map(|c| format!("{}:{}", c.body, c.index))
            .collect()
    }
    /// The contact points: a float64 array of shape (n, 3), world frame.
    #[getter]
    fn points<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        rows3(py, &self.column(|c| c.point))
    }
    /// The inward unit normals: a float64 array of shape (n, 3).
    #[getter]
    fn normals<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        rows3(py, &self.column(|c| c.normal))
    }
    /// Each pyramid's first tangent t1 (docs/spatial.md §3): a float64 array of shape (n, 3).
    #[getter]
    fn tangents<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        rows3(py, &self.column(|c| c.tangent))
    }
    /// The primitive wrenches, the points whose convex hull decides: a float64 array of shape
    /// (m, dimension), `cone_edges` rows per contact (one with mu = 0), torques divided by the
    /// torque scale.
    #[getter]
    fn wrenches<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        Array2::from_shape_vec((self.rows.len() / self.dim, self.dim), self.rows.clone())
            .expect("rows of the dimension")
            .into_pyarray(py)
    }
    /// The JSON report `chaingrasp check --json` writes (schema report-v2).
    fn to_json(&self) -> String {
        chaingrasp::report::to_json(&self.check.report)
    }
    /// The picture `chaingrasp check --svg` writes.
    fn to_svg(&self, py: Python<'_>) -> PyResult<String> {
        let picture = &self.check.picture;
        work(py, || Ok(render_spatial_svg(picture)))
    }
    /// Jupyter's inline picture.
    fn _repr_svg_(&self, py: Python<'_>) -> PyResult<String> {
        self.to_svg(py)
    }
    /// Pickles as the same `check` call on the (pickled) model.
    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let f = py.import("chaingrasp._chaingrasp")?.getattr("check")?;
        let args = (
            self.model.clone_ref(py),
            self.texts.clone(),
            self.mu_arg.as_ref().map(|v| v.clone_ref(py)),
            self.torque_scale_arg.as_ref().map(|v| v.clone_ref(py)),
        )
            .into_pyobject(py)?;
        Ok((f, args))
    }
    fn __str__(&self) -> String {
        self.check.text.trim_end().to_string()
    }
    fn __repr__(&self) -> String {
        match self.quality() {
            Some(q) => format!(
                "<chaingrasp.SpatialCheck force-closure, Q = {q:.6} ({})>",
                self.method()
            ),
            None => "<chaingrasp.SpatialCheck not force-closure>".to_string(),
        }
    }
}

/// `check` on a spatial model: the contacts `texts`, `mu` and `torque_scale` as given.
pub(crate) fn check(
    py: Python<'_>,
    model: &Bound<'_, SpatialModel>,
    texts: Vec<String>,
    mu: Option<Bound<'_, PyAny>>,
    torque_scale: Option<Bound<'_, PyAny>>,
) -> PyResult<SpatialCheck> {
    let mu_value = mu.as_ref().map(|v| options::number(v, "mu")).transpose()?;
    let torque = torque_scale
        .as_ref()
        .map(options::torque_scale)
        .transpose()?;
    let m = model.get();
    let (check, rows, dim) = work(py, || m.check(&texts, mu_value, torque.as_ref()))?;
    Ok(SpatialCheck {
        check,
        rows,
        dim,
        texts,
        model: model.clone().unbind(),
        mu_arg: mu.map(Bound::unbind),
        torque_scale_arg: torque_scale.map(Bound::unbind),
    })
}

/// What `analyze` found on a spatial model (docs/spatial.md §15): the grasp, its verdicts, the
/// floor and one patch a contact, as `chaingrasp analyze --json` reports them (report-v2).
/// Points, normals and tangents are float64 arrays of shape (n, 3) in the world frame.
#[pyclass(frozen, module = "chaingrasp", name = "SpatialAnalysis")]
pub struct SpatialAnalysis {
    report: chaingrasp::spatial::SpatialReport,
    text: String,
    picture: chaingrasp::spatial::SpatialPicture,
}

impl SpatialAnalysis {
    fn grasp(&self) -> &chaingrasp::spatial::SpatialGraspReport {
        self.report
            .grasp
            .as_ref()
            .expect("an analysis report has its grasp")
    }
    fn patches(&self) -> &[chaingrasp::spatial::SpatialPatchReport] {
        self.report.icrs.as_deref().unwrap_or_default()
    }
}

#[pymethods]
impl SpatialAnalysis {
    /// Whether a force-closure grasp was found.
    #[getter]
    fn found(&self) -> bool {
        self.report
            .objective
            .as_ref()
            .is_some_and(|o| o.algorithm1_quality.is_some())
            && self.grasp().force_closure
    }
    /// Whether the grasp is force-closure, by the method that decided (`method`).
    #[getter]
    fn force_closure(&self) -> bool {
        self.grasp().force_closure
    }
    /// Q of the grasp when force-closure (exact with "qhull", a certified lower bound with
    /// "lp-bound"), else None.
    #[getter]
    fn quality(&self) -> Option<f64> {
        self.grasp().quality
    }
    /// Which test gave the verdict and Q: "qhull" or "lp-bound".
    #[getter]
    fn method(&self) -> &'static str {
        self.grasp().hull.method
    }
    /// Whether the hull and the LP agree.
    #[getter]
    fn agree(&self) -> bool {
        self.grasp().lp.agrees_with_hull
    }
    /// q_min, the floor every grasp of one sample a patch keeps (None without a grasp).
    #[getter]
    fn floor(&self) -> Option<f64> {
        self.report.objective.as_ref().and_then(|o| o.floor)
    }
    /// The wrench space's dimension, 6 + the moving joints.
    #[getter]
    fn dimension(&self) -> usize {
        self.report.wrench_space.dimension
    }
    /// The contacts as `BODY:INDEX`, in order (`check` takes them back).
    #[getter]
    fn contacts(&self) -> Vec<String> {
        self.grasp()
            .contacts
            .iter()
            .map(|c| format!("{}:{}", c.body, c.index))
            .collect()
    }
    /// The contact points: a float64 array of shape (n, 3).
    #[getter]
    fn points<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let v: Vec<[f64; 3]> = self.grasp().contacts.iter().map(|c| c.point).collect();
        rows3(py, &v)
    }
    /// The inward unit normals at the contacts: a float64 array of shape (n, 3).
    #[getter]
    fn normals<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let v: Vec<[f64; 3]> = self.grasp().contacts.iter().map(|c| c.normal).collect();
        rows3(py, &v)
    }
    /// One patch a contact, as dicts: `contact`, `body`, `indices` (int64 array of the body's
    /// sample indices, the contact's first), `points`, `normals`, `tangents` ((k, 3) arrays),
    /// `areas` ((k,) array), `area`, `area_fraction`, `geodesic_radius`, `weakest`, and the
    /// guarantee between samples (docs/spatial.md §14): `certified` (int64 array of the body's
    /// sample indices that keep it with their margin), `margins` (their margins, (c,) array) and
    /// `certified_area_fraction`; where to aim (`aim`, the body's sample index with the largest
    /// geodesic radius in the patch, and `aim_radius`); and what limits the patch (docs/spatial.md §14): `radius_limit`
    /// (the distance no sound patch's radius may exceed, or None) and `share_limit` (for a patch
    /// under 1 % of its body, the share no sound patch of the grasp around the contact may
    /// exceed, or None).
    #[getter]
    fn regions<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        self.patches()
            .iter()
            .map(|p| {
                let d = PyDict::new(py);
                d.set_item("contact", p.contact)?;
                d.set_item("body", &p.body)?;
                let idx: Vec<i64> = p.indices.iter().map(|&i| i as i64).collect();
                d.set_item("indices", Array1::from(idx).into_pyarray(py))?;
                d.set_item("points", rows3(py, &p.points))?;
                d.set_item("normals", rows3(py, &p.normals))?;
                d.set_item("tangents", rows3(py, &p.tangents))?;
                d.set_item("areas", Array1::from(p.areas.clone()).into_pyarray(py))?;
                d.set_item("area", p.area)?;
                d.set_item("area_fraction", p.area_fraction)?;
                d.set_item("geodesic_radius", p.geodesic_radius)?;
                d.set_item("weakest", p.weakest)?;
                let certified: Vec<i64> = p.certified.iter().map(|&i| i as i64).collect();
                d.set_item("certified", Array1::from(certified).into_pyarray(py))?;
                d.set_item("margins", Array1::from(p.margins.clone()).into_pyarray(py))?;
                d.set_item("certified_area_fraction", p.certified_area_fraction)?;
                d.set_item("aim", p.aim.index)?;
                d.set_item("aim_radius", p.aim.radius)?;
                d.set_item("radius_limit", p.radius_limit.as_ref().map(|l| l.distance))?;
                d.set_item(
                    "share_limit",
                    p.share_limit.as_ref().map(|l| l.area_fraction),
                )?;
                Ok(d)
            })
            .collect()
    }
    /// The index of the weakest patch (the smallest share of its body's area), or None.
    #[getter]
    fn weakest(&self) -> Option<usize> {
        self.patches().iter().position(|p| p.weakest)
    }
    /// The weakest patch's share of its body's surface area (0 without patches).
    #[getter]
    fn weakest_fraction(&self) -> f64 {
        self.patches()
            .iter()
            .find(|p| p.weakest)
            .map_or(0.0, |p| p.area_fraction)
    }
    /// The check between samples (`verify_surface=N`, docs/spatial.md §14): a dict of `samples`,
    /// `violations`, `min_sampled_quality`, `undecided`, `method` and `empty_patches`, or None.
    #[getter]
    fn surface_verification<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        self.report
            .surface_verification
            .as_ref()
            .map(|v| {
                let d = PyDict::new(py);
                d.set_item("samples", v.samples)?;
                d.set_item("violations", v.violations)?;
                d.set_item("min_sampled_quality", v.min_sampled_quality)?;
                d.set_item("undecided", v.undecided)?;
                d.set_item("method", v.method)?;
                d.set_item("empty_patches", v.empty_patches.clone())?;
                Ok(d)
            })
            .transpose()
    }

    /// The sampling check (`verify=N`): a dict of `samples`, `violations`,
    /// `min_sampled_quality`, `undecided`, or None.
    #[getter]
    fn verification<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        self.report
            .verification
            .as_ref()
            .map(|v| {
                let d = PyDict::new(py);
                d.set_item("samples", v.samples)?;
                d.set_item("violations", v.violations)?;
                d.set_item("min_sampled_quality", v.min_sampled_quality)?;
                d.set_item("undecided", v.undecided)?;
                Ok(d)
            })
            .transpose()
    }
    /// The text `chaingrasp analyze` prints.
    fn summary(&self) -> String {
        self.text.clone()
    }
    /// The JSON report `chaingrasp analyze --json` writes (schema report-v2), timings included.
    fn to_json(&self) -> String {
        chaingrasp::report::to_json(&self.report)
    }
    /// The picture `chaingrasp analyze --svg` writes.
    fn to_svg(&self, py: Python<'_>) -> PyResult<String> {
        let picture = &self.picture;
        work(py, || Ok(render_spatial_svg(picture)))
    }
    /// Jupyter's inline picture.
    fn _repr_svg_(&self, py: Python<'_>) -> PyResult<String> {
        self.to_svg(py)
    }
    fn __str__(&self) -> String {
        self.text.trim_end().to_string()
    }
    fn __repr__(&self) -> String {
        match (self.quality(), self.weakest()) {
            (Some(q), Some(_)) => format!(
                "<chaingrasp.SpatialAnalysis force-closure, Q = {q:.6} ({}), weakest patch {:.2}%>",
                self.method(),
                100.0 * self.weakest_fraction()
            ),
            (Some(q), None) => format!(
                "<chaingrasp.SpatialAnalysis force-closure, Q = {q:.6} ({}), no patches>",
                self.method()
            ),
            _ => "<chaingrasp.SpatialAnalysis no force-closure grasp>".to_string(),
        }
    }
}

/// `analyze` on a spatial model with the analysis settings `b` (the keyword options already
/// applied), the contact model's `mu` and `torque_scale` as given, and `verify_surface` grasps
/// of surface points checked between samples (0: none; docs/spatial.md §14).
pub(crate) fn analyze(
    py: Python<'_>,
    model: &Bound<'_, SpatialModel>,
    b: chaingrasp::AnalysisSettingsBuilder,
    (mu, torque_scale): (Option<Bound<'_, PyAny>>, Option<Bound<'_, PyAny>>),
    verify_surface: usize,
) -> PyResult<SpatialAnalysis> {
    let mu = mu.as_ref().map(|v| options::number(v, "mu")).transpose()?;
    let torque = torque_scale
        .as_ref()
        .map(options::torque_scale)
        .transpose()?;
    let m = model.get();
    let spatial = settings(&m.joints, m.spacing, m.cone_edges, mu, torque.as_ref())?;
    let owner = m.cell.borrow_owner().clone();
    let reason = m.reason.clone();
    work(py, move || {
        let analysis_settings = b.build().map_err(Failure::from)?;
        let a = chaingrasp::analysis::analyze_spatial(&owner, &spatial, &analysis_settings)
            .map_err(Failure::from)?;
        let mut report = chaingrasp::spatial::analysis_report(&a, &spatial, &reason, true);
        let seed = analysis_settings.search().seed();
        report.surface_verification = (verify_surface > 0)
            .then(|| a.verify_surface_seeded(verify_surface, seed, &mut |_| {}))
            .flatten()
            .as_ref()
            .map(chaingrasp::spatial::SurfaceVerificationReport::from);
        let text = chaingrasp::spatial::analysis_summary(&report);
        let picture =
            chaingrasp::spatial::analysis_picture(&a.prepared, &a.outcome.search.grasp, &report);
        Ok(SpatialAnalysis {
            report,
            text,
            picture,
        })
    })
}
