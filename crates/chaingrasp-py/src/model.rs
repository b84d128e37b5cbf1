//! `chaingrasp.load` and `chaingrasp.Model`.

use crate::{work, Failure};
use chaingrasp::analysis::{prepare, AnalysisSettings, AnalysisSettingsBuilder};
use chaingrasp::boundary::Boundary;
use chaingrasp::model::{load_urdf, Configuration, LoadOptions, PlanarModel};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::Arc;

/// Two float64 arrays of shape (k, 2).
type Rows2<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<f64>>);

/// A planar articulated object loaded from URDF, posed at its joint values, with its sampled
/// boundary Ω. Made by `chaingrasp.load`; pass it to `analyze` and `check`.
#[pyclass(frozen, module = "chaingrasp", name = "Model")]
pub struct Model {
    pub(crate) model: Arc<PlanarModel>,
    pub(crate) configuration: Configuration,
    pub(crate) spacing: Option<f64>,
    boundary: Boundary,
    dimension: usize,
}

impl Model {
    /// Analysis settings with this model's joint values and spacing.
    pub(crate) fn settings(&self) -> AnalysisSettingsBuilder {
        AnalysisSettings::builder()
            .configuration(self.configuration.clone())
            .spacing(self.spacing)
    }

    fn body(&self, body: &Bound<'_, PyAny>) -> PyResult<usize> {
        if let Ok(name) = body.extract::<String>() {
            return self.model.body_index(&name).ok_or_else(|| {
                Failure::settings(format!(
                    "no body '{name}' (the model has: {})",
                    self.body_names().join(", ")
                ))
                .into()
            });
        }
        let k: i64 = body.extract()?;
        usize::try_from(k)
            .ok()
            .filter(|&k| k < self.model.body_count())
            .ok_or_else(|| {
                Failure::settings(format!(
                    "no body {k} (the model has {} bodies)",
                    self.model.body_count()
                ))
                .into()
            })
    }

    fn body_names(&self) -> Vec<String> {
        self.model.bodies().iter().map(|b| b.name.clone()).collect()
    }
}

#[pymethods]
impl Model {
    /// The `<robot name>`.
    #[getter]
    fn name(&self) -> &str {
        self.model.name()
    }

    /// The URDF file it was loaded from.
    #[getter]
    fn source(&self) -> Option<PathBuf> {
        self.model.source().map(PathBuf::from)
    }

    /// The outline file that replaced the URDF geometry of some links, if any.
    #[getter]
    fn outline_file(&self) -> Option<PathBuf> {
        self.model.outline_file().map(PathBuf::from)
    }

    /// Body names, parents first (a body is the links merged by fixed joints, named by its first
    /// link).
    #[getter]
    fn bodies(&self) -> Vec<String> {
        self.body_names()
    }

    /// Names of the moving joints (hinges and in-plane sliders), in body order.
    #[getter]
    fn joints(&self) -> Vec<String> {
        self.model.joints().iter().map(|j| j.name.clone()).collect()
    }

    /// The joint values the model is posed at: every moving joint, name → value (radians, or
    /// model units for a slider).
    #[getter]
    fn configuration(&self) -> BTreeMap<String, f64> {
        self.model
            .joints()
            .iter()
            .map(|j| (j.name.clone(), self.configuration.get(&j.name)))
            .collect()
    }

    /// The dimension of the generalized wrench space, n + 2 for n bodies.
    #[getter]
    fn dimension(&self) -> usize {
        self.dimension
    }

    /// The boundary spacing of Ω in model units (the default when `load` was given none).
    #[getter]
    fn spacing(&self) -> f64 {
        self.boundary.spacing()
    }

    /// Points of Ω in all (`len(model.boundary(b)[0])` summed over bodies).
    #[getter]
    fn boundary_points(&self) -> usize {
        self.boundary.len()
    }

    /// The sampled boundary of one body (name or number) at the model's configuration:
    /// `(points, normals)`, two float64 arrays of shape (k, 2) in plane coordinates; normals are
    /// inward unit normals. Row i is the point `BODY:i` of `check` and of the report.
    fn boundary<'py>(&self, py: Python<'py>, body: &Bound<'py, PyAny>) -> PyResult<Rows2<'py>> {
        let b = self.body(body)?;
        let pts = &self.boundary.points()[self.boundary.body_range(b)];
        let k = pts.len();
        let points: Vec<f64> = pts
            .iter()
            .flat_map(|p| [p.position.x, p.position.y])
            .collect();
        let normals: Vec<f64> = pts.iter().flat_map(|p| [p.normal.x, p.normal.y]).collect();
        let shape = |v: Vec<f64>| {
            Array2::from_shape_vec((k, 2), v)
                .expect("k rows of 2")
                .into_pyarray(py)
        };
        Ok((shape(points), shape(normals)))
    }

    fn __repr__(&self) -> String {
        format!(
            "<chaingrasp.Model {}: {} bodies, {} moving joints, dimension {}, {} boundary points>",
            self.model.name(),
            self.model.body_count(),
            self.model.joints().len(),
            self.dimension,
            self.boundary.len()
        )
    }
}

/// Loads a URDF file as a planar model.
///
/// `joints`: joint values, name → radians (model units for a slider); others are 0.
/// `package_paths`: where `package://NAME/` mesh URIs point, NAME → folder.
/// `outlines`: an outline file replacing the URDF geometry of the links it names (default:
/// NAME.outlines.yaml beside NAME.urdf, when it exists).
/// `spacing`: the boundary spacing of Ω in model units (default: median body perimeter / 300).
///
/// Raises `ModelError` for a file that cannot be loaded (the command line's message) and
/// `SettingsError` for a bad spacing or package folder.
#[pyfunction]
#[pyo3(signature = (path, joints=None, package_paths=None, outlines=None, spacing=None))]
pub fn load(
    py: Python<'_>,
    path: PathBuf,
    joints: Option<BTreeMap<String, f64>>,
    package_paths: Option<&Bound<'_, PyDict>>,
    outlines: Option<PathBuf>,
    spacing: Option<f64>,
) -> PyResult<Model> {
    let mut options = LoadOptions::default();
    if let Some(paths) = package_paths {
        for (name, dir) in paths.iter() {
            let name: String = name.extract()?;
            let dir: PathBuf = dir.extract()?;
            options
                .add_package_path(&name, dir)
                .map_err(|e| Failure::settings(format!("package_paths['{name}']: {e}")))?;
        }
    }
    options.outlines = outlines;
    let mut configuration = Configuration::new();
    for (name, value) in joints.unwrap_or_default() {
        configuration.set(name, value);
    }
    work(py, move || {
        let model = load_urdf(&path, &options)?;
        let settings = AnalysisSettings::builder()
            .configuration(configuration.clone())
            .spacing(spacing)
            .build()?;
        let chaingrasp::analysis::Prepared {
            boundary, space, ..
        } = prepare(&model, &settings)?;
        Ok(Model {
            dimension: space.dim(),
            model: Arc::new(model),
            configuration,
            spacing,
            boundary,
        })
    })
}
