//! The `chaingrasp` Python package's extension module, `chaingrasp._chaingrasp`: thin wrappers of
//! the library's functions (`load`, `analyze`, `check`, `run_experiment`) that take Python values,
//! run the work with the interpreter released, and hand back results with numpy arrays.
//!
//! Every piece of work runs in `work`: outside the GIL (so Python threads analyse in parallel)
//! and inside `catch_unwind` (so a Rust panic becomes `chaingrasp.InternalError`, never a
//! `PanicException`).
#![forbid(unsafe_code)]

mod analysis;
mod check;
mod experiment;
mod model;
mod options;
mod spatial;

use pyo3::create_exception;
use pyo3::exceptions::{PyFileNotFoundError, PyOSError, PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyTuple, PyType};
use std::panic::AssertUnwindSafe;

create_exception!(
    chaingrasp,
    ModelError,
    PyValueError,
    "A model file that cannot be loaded, configured or sampled; the message is the command \
     line's one line, naming the file and the element."
);
create_exception!(
    chaingrasp,
    SettingsError,
    PyValueError,
    "An option out of range or of the wrong form (what the command line refuses); a value of \
     the wrong type raises SettingsTypeError, a SettingsError that is also a TypeError."
);
create_exception!(
    chaingrasp,
    ExperimentError,
    PyValueError,
    "An experiment file that cannot be read: FILE:LINE:COLUMN: what is wrong."
);
create_exception!(
    chaingrasp,
    InternalError,
    PyRuntimeError,
    "A bug in chaingrasp (a Rust panic), with its message; please report it."
);

/// `ModelFileNotFoundError`: a subclass of both `ModelError` and `FileNotFoundError`, made at
/// import (a class with two bases, which `create_exception!` cannot declare).
static MODEL_FILE_NOT_FOUND: PyOnceLock<Py<PyType>> = PyOnceLock::new();

fn model_file_not_found(py: Python<'_>) -> PyResult<&Bound<'_, PyType>> {
    MODEL_FILE_NOT_FOUND
        .get_or_try_init(py, || {
            two_based_class(
                py,
                "ModelFileNotFoundError",
                [
                    py.get_type::<ModelError>().into_any(),
                    py.get_type::<PyFileNotFoundError>().into_any(),
                ],
                "A model file that does not exist: a ModelError and a FileNotFoundError, with the \
                 command line's one line.",
            )
        })
        .map(|t| t.bind(py))
}

/// `SettingsTypeError`: a subclass of both `SettingsError` and `TypeError`, so a value of the
/// wrong type is caught as Python's own functions make users expect, and by `except
/// SettingsError` as before.
static SETTINGS_TYPE_ERROR: PyOnceLock<Py<PyType>> = PyOnceLock::new();

fn settings_type_error(py: Python<'_>) -> PyResult<&Bound<'_, PyType>> {
    SETTINGS_TYPE_ERROR
        .get_or_try_init(py, || {
            two_based_class(
                py,
                "SettingsTypeError",
                [
                    py.get_type::<SettingsError>().into_any(),
                    py.get_type::<PyTypeError>().into_any(),
                ],
                "An option of the wrong type (a str where a number belongs, ...): a SettingsError \
                 and a TypeError, its message naming the parameter.",
            )
        })
        .map(|t| t.bind(py))
}

/// A class named `name` in module `chaingrasp` with two bases (which `create_exception!` cannot
/// declare).
fn two_based_class<'py>(
    py: Python<'py>,
    name: &str,
    bases: [Bound<'py, PyAny>; 2],
    doc: &str,
) -> PyResult<Py<PyType>> {
    let bases = PyTuple::new(py, bases)?;
    let namespace = PyDict::new(py);
    namespace.set_item("__module__", "chaingrasp")?;
    namespace.set_item("__doc__", doc)?;
    let class = py
        .import("builtins")?
        .getattr("type")?
        .call1((name, bases, namespace))?;
    Ok(class.cast_into::<PyType>()?.unbind())
}

/// Why a call failed, before it becomes a Python exception.
#[derive(Debug)]
pub(crate) enum Failure {
    /// `ModelError`.
    Model(String),
    /// `ModelFileNotFoundError`.
    ModelNotFound(String),
    /// `SettingsError`.
    Settings(String),
    /// `SettingsTypeError` (a `SettingsError` and a `TypeError`): a value of the wrong type.
    SettingsType(String),
    /// `ExperimentError`.
    Experiment(String),
    /// `OSError` (writing results).
    Io(String),
    /// `InternalError`.
    Internal(String),
    /// An exception raised by Python code the call ran (an iterator, a `__float__`).
    Python(PyErr),
}

impl From<PyErr> for Failure {
    fn from(e: PyErr) -> Failure {
        Failure::Python(e)
    }
}

/// Whitespace runs as one space: the command line's one-line messages.
pub(crate) fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

impl Failure {
    pub(crate) fn settings(message: impl Into<String>) -> Failure {
        Failure::Settings(message.into())
    }
    pub(crate) fn settings_type(message: impl Into<String>) -> Failure {
        Failure::SettingsType(message.into())
    }
}

impl Failure {
    /// A model that did not load: `ModelFileNotFoundError` when the file is not there.
    pub(crate) fn load(e: chaingrasp::ModelError) -> Failure {
        match &e {
            chaingrasp::ModelError::Read { file, .. } if !file.exists() => {
                Failure::ModelNotFound(one_line(&e.to_string()))
            }
            _ => Failure::from(e),
        }
    }
}

impl From<chaingrasp::ModelError> for Failure {
    fn from(e: chaingrasp::ModelError) -> Failure {
        Failure::Model(one_line(&e.to_string()))
    }
}

impl From<chaingrasp::AnalysisError> for Failure {
    fn from(e: chaingrasp::AnalysisError) -> Failure {
        use chaingrasp::AnalysisError;
        let text = one_line(&e.to_string());
        match e {
            AnalysisError::Model(_) => Failure::Model(text),
            AnalysisError::Spatial(e) => crate::spatial::failure(e),
            AnalysisError::TwoFloors => Failure::Settings(
                "min_quality and min_quality_ratio: give one of the two floors, not both".into(),
            ),
            _ => Failure::Settings(text),
        }
    }
}

impl From<Failure> for PyErr {
    fn from(f: Failure) -> PyErr {
        match f {
            Failure::Model(m) => ModelError::new_err(m),
            Failure::ModelNotFound(m) => Python::attach(|py| match model_file_not_found(py) {
                Ok(class) => PyErr::from_type(class.clone(), m),
                Err(e) => e,
            }),
            Failure::Settings(m) => SettingsError::new_err(m),
            Failure::SettingsType(m) => Python::attach(|py| match settings_type_error(py) {
                Ok(class) => PyErr::from_type(class.clone(), m),
                Err(e) => e,
            }),
            Failure::Experiment(m) => ExperimentError::new_err(m),
            Failure::Io(m) => PyOSError::new_err(m),
            Failure::Internal(m) => InternalError::new_err(m),
            Failure::Python(e) => e,
        }
    }
}

/// Runs `f` with the interpreter released and panics caught.
pub(crate) fn work<T: Send>(
    py: Python<'_>,
    f: impl FnOnce() -> Result<T, Failure> + Send,
) -> PyResult<T> {
    py.detach(|| {
        std::panic::catch_unwind(AssertUnwindSafe(f))
            .unwrap_or_else(|payload| Err(Failure::Internal(panic_message(&*payload))))
    })
    .map_err(PyErr::from)
}

/// The message of an `InternalError` raised for a Rust panic with this payload.
pub(crate) fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    let what = payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into());
    format!("internal error (a bug): {what}")
}

/// Panics inside the guarded work with `message`: lets the tests see that a Rust panic reaches
/// Python as `InternalError`.
#[pyfunction]
fn _panic_for_tests(py: Python<'_>, message: String) -> PyResult<()> {
    work(py, move || -> Result<(), Failure> { panic!("{message}") })
}

/// Independent contact regions for planar articulated objects (the Rust core of `chaingrasp`).
#[pymodule]
fn _chaingrasp(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("ModelError", py.get_type::<ModelError>())?;
    m.add("SettingsError", py.get_type::<SettingsError>())?;
    m.add("ExperimentError", py.get_type::<ExperimentError>())?;
    m.add("InternalError", py.get_type::<InternalError>())?;
    m.add("ModelFileNotFoundError", model_file_not_found(py)?)?;
    m.add("SettingsTypeError", settings_type_error(py)?)?;
    m.add_class::<model::Model>()?;
    m.add_class::<analysis::Analysis>()?;
    m.add_class::<analysis::Contact>()?;
    m.add_class::<analysis::Region>()?;
    m.add_class::<analysis::Verification>()?;
    m.add_class::<check::Check>()?;
    m.add_class::<spatial::SpatialModel>()?;
    m.add_class::<spatial::SpatialCheck>()?;
    m.add_class::<spatial::SpatialAnalysis>()?;
    m.add_function(wrap_pyfunction!(spatial::_spatial_model_from, m)?)?;
    m.add_function(wrap_pyfunction!(model::load, m)?)?;
    m.add_function(wrap_pyfunction!(analysis::analyze, m)?)?;
    m.add_function(wrap_pyfunction!(check::check, m)?)?;
    m.add_function(wrap_pyfunction!(check::check_many, m)?)?;
    m.add_function(wrap_pyfunction!(analysis::_analysis_from, m)?)?;
    m.add_function(wrap_pyfunction!(model::_model_from, m)?)?;
    m.add_class::<experiment::ExperimentResult>()?;
    m.add_function(wrap_pyfunction!(experiment::run_experiment, m)?)?;
    m.add_function(wrap_pyfunction!(_panic_for_tests, m)?)?;
    Ok(())
}
