//! Python values of the options, checked and turned into the library's settings. Names and
//! accepted values are the command line's; what it refuses raises `SettingsError`.

use crate::Failure;
use chaingrasp::analysis::{AnalysisSettingsBuilder, ContactSpec};
use chaingrasp::regions::RegionRule;
use chaingrasp::synthesis::SearchMethod;
use chaingrasp::wrench::TorqueScale;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};

/// `torque_scale`: `"auto"` or a positive number.
pub(crate) fn torque_scale(value: &Bound<'_, PyAny>) -> Result<TorqueScale, Failure> {
    if let Ok(s) = value.cast::<PyString>() {
        let s = s.to_string();
        return match s.trim() {
            "auto" => Ok(TorqueScale::Auto),
            t => t.parse::<f64>().map(TorqueScale::Fixed).map_err(|_| {
                Failure::settings(format!(
                    "torque_scale '{s}': expected 'auto' or a positive number"
                ))
            }),
        };
    }
    value.extract::<f64>().map(TorqueScale::Fixed).map_err(|_| {
        Failure::settings(format!(
            "torque_scale {}: expected 'auto' or a positive number",
            repr(value)
        ))
    })
}

/// `contacts`: `"auto"`, a total (int or text), `"BODY=K,BODY=K"`, or a dict body → count.
pub(crate) fn contacts(value: &Bound<'_, PyAny>) -> Result<ContactSpec, Failure> {
    if let Ok(s) = value.cast::<PyString>() {
        return ContactSpec::parse(&s.to_string()).map_err(|e| Failure::settings(e.to_string()));
    }
    if let Ok(d) = value.cast::<PyDict>() {
        let mut counts = Vec::new();
        for (k, v) in d.iter() {
            let name: String = k.extract().map_err(|_| bad_contacts(value))?;
            let n = count(&v, "contacts count")?;
            counts.push((name, n));
        }
        return Ok(ContactSpec::PerBody(counts));
    }
    if value.extract::<i64>().is_ok() {
        return Ok(ContactSpec::Total(count(value, "contacts")?));
    }
    Err(bad_contacts(value))
}

fn bad_contacts(value: &Bound<'_, PyAny>) -> Failure {
    Failure::settings(format!(
        "contacts {}: expected 'auto', a total N, 'BODY=K,...' or a dict body -> count",
        repr(value)
    ))
}

/// A count ≥ 0 (`verify`, `max_iterations`, ...); a negative one or a non-integer is refused.
pub(crate) fn count(value: &Bound<'_, PyAny>, name: &str) -> Result<usize, Failure> {
    let n: i64 = value
        .extract()
        .map_err(|_| Failure::settings(format!("{name} {}: expected an integer", repr(value))))?;
    usize::try_from(n).map_err(|_| Failure::settings(format!("{name} = {n}: must be ≥ 0")))
}

/// `seed`: an integer in 0..2^64.
pub(crate) fn seed(value: &Bound<'_, PyAny>) -> Result<u64, Failure> {
    value.extract::<u64>().map_err(|_| {
        Failure::settings(format!(
            "seed {}: expected an integer from 0 to 2**64 - 1",
            repr(value)
        ))
    })
}

/// A setting enum from its label, with the library's (and so the command line's) words.
fn label<T: std::str::FromStr<Err = chaingrasp::LabelError>>(text: &str) -> Result<T, Failure> {
    text.parse()
        .map_err(|e: chaingrasp::LabelError| Failure::settings(e.to_string()))
}

/// `rule`: `primitive` or `paper`.
pub(crate) fn rule(text: &str) -> Result<RegionRule, Failure> {
    label(text)
}

/// `search`: `paper` or `random`.
pub(crate) fn search(text: &str) -> Result<SearchMethod, Failure> {
    label(text)
}

/// What to optimise and how strict the regions are: `objective` and `q_min`, the one place that
/// maps them onto the library's settings.
///
/// * `objective="first"`: the paper's pipeline (the first force-closure grasp).
/// * `objective="quality"`: the hill climb that raises `Q` before Algorithm 2.
/// * `objective="regions"`: the search for the grasp with the largest weakest region.
///
/// The library validates the floor (`min_quality` and `min_quality_ratio` exclude each other);
/// the labels are the library's own, so the words match the command line's.
pub(crate) fn objective(
    builder: AnalysisSettingsBuilder,
    objective: &str,
    min_quality_ratio: Option<f64>,
    min_quality: Option<f64>,
) -> Result<AnalysisSettingsBuilder, Failure> {
    let objective: chaingrasp::Objective = label(objective)?;
    let builder = builder.objective(objective).min_quality(min_quality);
    Ok(match min_quality_ratio {
        Some(r) => builder.min_quality_ratio(r),
        None => builder,
    })
}

fn repr(value: &Bound<'_, PyAny>) -> String {
    value
        .repr()
        .map(|r| r.to_string())
        .unwrap_or_else(|_| "?".into())
}
