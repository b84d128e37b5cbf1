//! `chaingrasp.check` and `chaingrasp.check_many`: given grasps decided by hull and by LP
//! (`chaingrasp check`), on the stages the model prepared once.

use crate::analysis::{contacts as contact_list, Contact};
use crate::model::{model_arg, Model, PreparedCell, Stage, TableKey};
use crate::{options, panic_message, work, Failure};
use chaingrasp::analysis::ManyChecker;
use chaingrasp::closure::clearly_not_force_closure;
use chaingrasp::closure::{hull_analysis, lp_analysis, ClosureSettings, Wrenches};
use chaingrasp::report;
use chaingrasp::{AnalysisSettingsBuilder, HullAnalysis, Report};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::exceptions::PyDeprecationWarning;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString, PyTuple};
use std::borrow::Cow;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{mpsc, Arc, Mutex, OnceLock};

/// The verdicts on one given grasp: the hull test and the LP test side by side. The fields carry
/// the names of `chaingrasp check --json`'s report (`to_json()`). Force closure and `Q` are
/// decided at once: a grasp shown not force-closure without Qhull (a hyperplane through the
/// origin separates its wrenches, or the small hull puts the origin clearly outside:
/// `closure::clearly_not_force_closure`) gets no hull yet (Qhull's, when asked for, says so too);
/// every other grasp gets Qhull's hull. The rest (that hull, the LP, the report) is computed the
/// first time it is read.
#[pyclass(frozen, module = "chaingrasp", name = "Check")]
pub struct Check {
    stage: Arc<Stage>,
    grasp: Vec<usize>,
    mu: f64,
    closure: ClosureSettings,
    /// Shown not force-closure without Qhull: the hull waits until asked for.
    not_closure: bool,
    hull: OnceLock<HullAnalysis>,
    report: OnceLock<Report>,
    /// The model and the arguments, for pickling.
    model: Py<Model>,
    mu_arg: Option<Py<PyAny>>,
    torque_scale_arg: Option<Py<PyAny>>,
}

impl Check {
    fn hull(&self) -> &HullAnalysis {
        self.hull.get_or_init(|| {
            let table = &self.stage.cell.borrow_dependent().table;
            hull_analysis(
                Wrenches::new(&table.grasp_primitives(&self.grasp), table.dim()),
                &self.closure,
            )
        })
    }

    fn report(&self) -> &Report {
        self.report.get_or_init(|| {
            let p = self.stage.cell.borrow_dependent();
            let hull = self.hull();
            let direction = hull.closest.map(|k| hull.facets[k].normal.as_slice());
            let w = p.table.grasp_primitives(&self.grasp);
            let lp = lp_analysis(Wrenches::new(&w, p.table.dim()), direction, &self.closure);
            report::check_report(
                &p.posed,
                &p.boundary,
                &p.space,
                self.mu,
                &self.grasp,
                hull,
                &lp,
                self.closure.tolerance(),
            )
        })
    }
}

#[pymethods]
impl Check {
    /// Whether the hull test finds the grasp force-closure.
    #[getter]
    fn hull_force_closure(&self) -> bool {
        !self.not_closure && self.hull().verdict.is_force_closure()
    }
    /// Whether the LP test finds it force-closure.
    #[getter]
    fn lp_force_closure(&self) -> bool {
        self.report().grasp.lp.verdict == "fc"
    }
    /// Q when force-closure, else None.
    #[getter]
    fn quality(&self) -> Option<f64> {
        if self.not_closure {
            return None;
        }
        let hull = self.hull();
        hull.verdict
            .is_force_closure()
            .then_some(hull.quality)
            .flatten()
    }
    /// The signed distance from the origin to the closest facet of the wrench hull (Q when
    /// force-closure, <= 0 otherwise); None when the hull is flat.
    #[getter]
    fn hull_quality(&self) -> Option<f64> {
        self.hull().quality
    }
    /// The hull verdict: "fc", "not_fc" or "undecided".
    #[getter]
    fn hull_verdict(&self) -> &'static str {
        self.hull().verdict.label()
    }
    /// The LP verdict: "fc", "not_fc" or "undecided".
    #[getter]
    fn lp_verdict(&self) -> &'static str {
        self.report().grasp.lp.verdict
    }
    /// t* of the verdict LP (positive iff force-closure).
    #[getter]
    fn lp_margin(&self) -> Option<f64> {
        self.report().grasp.lp.margin
    }
    /// The LP ray quality along the closest facet's normal (equals Q when force-closure).
    #[getter]
    fn lp_ray_quality(&self) -> Option<f64> {
        self.report().grasp.lp.ray_quality
    }
    /// The QP distance of the wrench hull from the origin (grasps that are not force-closure;
    /// the `qp` row of `chaingrasp check`).
    #[getter]
    fn qp_distance(&self) -> Option<f64> {
        self.report().grasp.lp.distance
    }
    /// Deprecated name of `qp_distance`, kept for one release.
    #[getter]
    fn lp_distance(&self, py: Python<'_>) -> PyResult<Option<f64>> {
        PyErr::warn(
            py,
            &py.get_type::<PyDeprecationWarning>(),
            c"Check.lp_distance is deprecated: use Check.qp_distance",
            1,
        )?;
        Ok(self.qp_distance())
    }
    /// Whether the hull and LP verdicts agree.
    #[getter]
    fn agree(&self) -> bool {
        self.report().grasp.lp.agrees_with_hull
    }
    /// The linear rank of the primitive wrenches.
    #[getter]
    fn rank(&self) -> usize {
        self.hull().rank
    }
    /// The grasp's contacts.
    #[getter]
    fn contacts(&self) -> Vec<Contact> {
        let p = self.stage.cell.borrow_dependent();
        contact_list(&report::contacts_report(&p.posed, &p.boundary, &self.grasp))
    }
    /// The primitive wrenches of the grasp, the points whose convex hull decides: a float64 array
    /// of shape (m, dimension), two rows per contact (one per edge of its friction cone, one with
    /// mu = 0), torques divided by the torque scale.
    #[getter]
    fn wrenches<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let table = &self.stage.cell.borrow_dependent().table;
        let w = table.grasp_primitives(&self.grasp);
        Array2::from_shape_vec((w.len() / table.dim(), table.dim()), w)
            .expect("rows of the dimension")
            .into_pyarray(py)
    }
    /// The JSON report `chaingrasp check --json` writes for the same grasp.
    fn to_json(&self) -> String {
        report::to_json(self.report())
    }
    /// Pickles as the same `check` call on the (pickled) model.
    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let f = py.import("chaingrasp._chaingrasp")?.getattr("check")?;
        let p = self.stage.cell.borrow_dependent();
        let texts: Vec<String> = self
            .grasp
            .iter()
            .map(|&i| {
                let b = &p.boundary.points()[i];
                format!("{}:{}", p.posed.model().bodies()[b.body].name, b.local)
            })
            .collect();
        let args = (
            self.model.clone_ref(py),
            texts,
            self.mu_arg.as_ref().map(|v| v.clone_ref(py)),
            self.torque_scale_arg.as_ref().map(|v| v.clone_ref(py)),
        )
            .into_pyobject(py)?;
        Ok((f, args))
    }
    fn __repr__(&self) -> String {
        match self.quality() {
            Some(q) => format!("<chaingrasp.Check force-closure, Q = {q:.6}>"),
            None => "<chaingrasp.Check not force-closure>".to_string(),
        }
    }
}

/// One contact as `BODY:INDEX` text: from that text (borrowed, not copied), a `(body, index)`
/// pair (body name or number) or a `Contact`. `name` says where the contact sits in the
/// arguments; it is formatted only for a message, since `check_many` converts 10^4 grasps at a
/// time and formatting every contact's name showed in its profile.
fn contact_text<'a>(
    item: &'a Bound<'_, PyAny>,
    name: &dyn Fn() -> String,
) -> Result<Cow<'a, str>, Failure> {
    if let Ok(s) = item.cast::<PyString>() {
        // The UTF-8 text Python caches in the object; text that is not valid UTF-8 (lone
        // surrogates) still gets the lossy copy, and the message that names no such body.
        return Ok(s
            .to_str()
            .map(Cow::Borrowed)
            .unwrap_or_else(|_| Cow::Owned(s.to_string())));
    }
    if let Ok(c) = item.cast::<Contact>() {
        let c = c.get();
        return Ok(Cow::Owned(format!("{}:{}", c.body_name(), c.local_index())));
    }
    if let Ok(t) = item.cast::<PyTuple>() {
        if t.len() == 2 {
            let (body, index) = (t.get_item(0)?, t.get_item(1)?);
            let body = match body.cast::<PyString>() {
                Ok(s) => s.to_string(),
                Err(_) => options::integer(&body, &format!("{} body", name()))?.to_string(),
            };
            let index = options::integer(&index, &format!("{} index", name()))?;
            return Ok(Cow::Owned(format!("{body}:{index}")));
        }
    }
    Err(Failure::settings_type(format!(
        "{}: expected 'BODY:INDEX', (body, index) or a Contact, got {}",
        name(),
        options::described(item)
    )))
}

/// A grasp's contacts as Python objects, checked to be a non-empty list that is not a string.
fn grasp_items<'py>(
    value: &Bound<'py, PyAny>,
    name: &dyn Fn() -> String,
) -> Result<Vec<Bound<'py, PyAny>>, Failure> {
    let what = "a list of contacts ('BODY:INDEX', (body, index) or Contact)";
    if value.is_instance_of::<PyString>() {
        return Err(Failure::settings_type(format!(
            "{}: expected {what}, got {}; wrap one contact in a list",
            name(),
            options::described(value)
        )));
    }
    // A list or a tuple is read directly: a general iterator asks Python for its length hint
    // (`operator.length_hint`, a call), which showed in `check_many`'s profile.
    let items: Vec<Bound<'py, PyAny>> = if let Ok(l) = value.cast::<PyList>() {
        l.iter().collect()
    } else if let Ok(t) = value.cast::<PyTuple>() {
        t.iter().collect()
    } else {
        match value.try_iter() {
            Ok(it) => it.collect::<PyResult<_>>()?,
            Err(_) => {
                return Err(Failure::settings_type(format!(
                    "{}: expected {what}, got {}",
                    name(),
                    options::described(value)
                )))
            }
        }
    };
    if items.is_empty() {
        return Err(Failure::settings(format!(
            "{}: an empty grasp: give at least one contact",
            name()
        )));
    }
    Ok(items)
}

/// The texts of a grasp's contacts, each checked for its form; empty or not a list raises.
fn item_texts<'a>(
    items: &'a [Bound<'_, PyAny>],
    name: &dyn Fn() -> String,
) -> Result<Vec<Cow<'a, str>>, Failure> {
    items
        .iter()
        .enumerate()
        .map(|(k, item)| contact_text(item, &|| format!("{}[{k}]", name())))
        .collect()
}

/// A grasp's contacts as owned text, each checked for its form; empty or not a list raises.
fn grasp_texts(value: &Bound<'_, PyAny>, name: &str) -> Result<Vec<String>, Failure> {
    let name = || name.to_string();
    let items = grasp_items(value, &name)?;
    Ok(item_texts(&items, &name)?
        .into_iter()
        .map(Cow::into_owned)
        .collect())
}

/// The global indices of a grasp written as text, with the command line's messages.
fn parse_grasp<S: AsRef<str>>(cell: &PreparedCell, texts: &[S]) -> Result<Vec<usize>, Failure> {
    let p = cell.borrow_dependent();
    chaingrasp::analysis::parse_grasp(p.posed.model(), &p.boundary, texts)
        .map_err(|e| Failure::settings(format!("contact {e}")))
}

/// The key and settings change of `mu` and `torque_scale` (None: the library's defaults).
type Adjust = Box<dyn FnOnce(AnalysisSettingsBuilder) -> AnalysisSettingsBuilder + Send>;

fn table_options(
    mu: Option<&Bound<'_, PyAny>>,
    torque_scale: Option<&Bound<'_, PyAny>>,
) -> Result<(TableKey, Adjust), Failure> {
    let mu = mu.map(|v| options::number(v, "mu")).transpose()?;
    let torque = torque_scale.map(options::torque_scale).transpose()?;
    let key = TableKey::new(mu, torque.as_ref());
    let adjust: Adjust = Box::new(move |mut b| {
        if let Some(mu) = mu {
            b = b.mu(mu);
        }
        if let Some(t) = torque {
            b = b.torque_scale(t);
        }
        b
    });
    Ok((key, adjust))
}

fn none_is_absent(v: Option<Bound<'_, PyAny>>) -> Option<Bound<'_, PyAny>> {
    v.filter(|v| !v.is_none())
}

/// Decides a given grasp by the convex hull and by linear programming, side by side
/// (`chaingrasp check`).
///
/// `contacts`: a list of contacts, each `"BODY:INDEX"` (body name or number, index among its
/// boundary points), a `(body, index)` pair or a `Contact`. `mu`: friction coefficient.
/// `torque_scale`: "auto" or a positive number (None: the library's defaults). The model keeps
/// Ω and the wrench table per μ and torque scale, so repeated calls build them once. Raises
/// `SettingsError` for an empty list or a contact that names no boundary point.
///
/// On a `SpatialModel` it returns a `SpatialCheck` (contacts `"BODY:INDEX"` or `(body, index)`,
/// index among the body's surface samples), decided by the hull within its facet budget and by
/// the LP.
#[pyfunction]
#[pyo3(signature = (model, contacts, mu=None, torque_scale=None))]
pub fn check<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyAny>,
    contacts: &Bound<'py, PyAny>,
    mu: Option<Bound<'py, PyAny>>,
    torque_scale: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let (mu, torque_scale) = (none_is_absent(mu), none_is_absent(torque_scale));
    if let Ok(spatial) = model.cast::<crate::spatial::SpatialModel>() {
        let texts = grasp_texts(contacts, "contacts")?;
        let c = crate::spatial::check(py, spatial, texts, mu, torque_scale)?;
        return Ok(Bound::new(py, c)?.into_any());
    }
    let model = model_arg(model)?;
    let m = model.get();
    let texts = grasp_texts(contacts, "contacts")?;
    let (key, adjust) = table_options(mu.as_ref(), torque_scale.as_ref())?;
    let (stage, grasp, not_closure, hull) = work(py, || {
        let stage = m.stage(key, adjust)?;
        let grasp = parse_grasp(&stage.cell, &texts)?;
        let table = &stage.cell.borrow_dependent().table;
        let closure = stage.settings.search().closure();
        let w = table.grasp_primitives(&grasp);
        let not_closure = clearly_not_force_closure(Wrenches::new(&w, table.dim()), closure);
        let hull = OnceLock::new();
        if !not_closure {
            let _ = hull.set(hull_analysis(Wrenches::new(&w, table.dim()), closure));
        }
        Ok((stage, grasp, not_closure, hull))
    })?;
    let c = Check {
        mu: stage.settings.mu(),
        closure: stage.settings.search().closure().clone(),
        stage,
        grasp,
        not_closure,
        hull,
        report: OnceLock::new(),
        model: model.clone().unbind(),
        mu_arg: mu.map(Bound::unbind),
        torque_scale_arg: torque_scale.map(Bound::unbind),
    };
    Ok(Bound::new(py, c)?.into_any())
}

/// Decides many grasps by the convex hull at once (for learning pipelines that score thousands):
/// the hull test of `check` on each, on worker threads, with the interpreter released.
///
/// `grasps`: a list of grasps, each a list of contacts as `check` takes them (`"BODY:INDEX"`,
/// `(body, index)` or `Contact`). Returns a dict of two numpy arrays, one entry per grasp:
/// `force_closure` (bool) and `quality` (float64, Q when force-closure, NaN otherwise), what
/// `check(model, grasps[i])` gives as `hull_force_closure` and `quality` (`check` has the rest:
/// the hull's facets and rank, and the LP side). A grasp shown not force-closure without a hull
/// gets none: a coordinate of its wrenches with one sign, or a direction with every wrench below
/// the hull test's threshold along it (one that refuted an earlier grasp, or one the simplex
/// method finds), which proves Qhull's verdict "not force-closure" too. A force-closure grasp the
/// small hull serves (2 to 12 dimensions, at most 64 wrenches, in general position) gets its Q,
/// which is Qhull's to a relative 1e-9 (`check` keeps Qhull's, bit for bit). The answers do not
/// depend on `jobs`.
/// `mu` and `torque_scale` as for `check` (one wrench table serves every grasp). `jobs`: worker
/// threads (default: all cores).
#[pyfunction]
#[pyo3(signature = (model, grasps, mu=None, torque_scale=None, jobs=None))]
pub fn check_many<'py>(
    py: Python<'py>,
    model: &Bound<'py, Model>,
    grasps: &Bound<'py, PyAny>,
    mu: Option<Bound<'py, PyAny>>,
    torque_scale: Option<Bound<'py, PyAny>>,
    jobs: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let (mu, torque_scale) = (none_is_absent(mu), none_is_absent(torque_scale));
    let m = model.get();
    let jobs = match none_is_absent(jobs) {
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
        Some(j) => match options::count(&j, "jobs")? {
            0 => return Err(Failure::settings("jobs = 0: expected at least 1").into()),
            n => n,
        },
    };
    let list: Vec<Bound<'py, PyAny>> = if grasps.is_instance_of::<PyString>() {
        return Err(Failure::settings(format!(
            "grasps: expected a list of grasps, got {}",
            options::described(grasps)
        ))
        .into());
    } else if let Ok(l) = grasps.cast::<PyList>() {
        l.iter().collect()
    } else {
        match grasps.try_iter() {
            Ok(it) => it.collect::<PyResult<_>>()?,
            Err(_) => {
                return Err(Failure::settings(format!(
                    "grasps: expected a list of grasps, got {}",
                    options::described(grasps)
                ))
                .into())
            }
        }
    };
    let (key, adjust) = table_options(mu.as_ref(), torque_scale.as_ref())?;
    let stage = work(py, || m.stage(key, adjust))?;
    let qualities = convert_and_decide(py, &stage, &list, jobs)?;
    let fc: Vec<bool> = qualities.iter().map(Option::is_some).collect();
    let quality: Vec<f64> = qualities.iter().map(|q| q.unwrap_or(f64::NAN)).collect();
    let d = PyDict::new(py);
    d.set_item("force_closure", PyArray1::from_vec(py, fc))?;
    d.set_item("quality", PyArray1::from_vec(py, quality))?;
    Ok(d)
}

/// Grasps converted and parsed before they go to a deciding thread.
const CHUNK: usize = 256;

/// `Q` of every force-closure grasp (None for the others), decided as the library's
/// `check_many` decides them (refutations without a hull, the small hull's answer where it
/// serves, Qhull's elsewhere), on `jobs` threads.
///
/// This thread converts and parses the grasps, with the interpreter held, a chunk at a time,
/// while `jobs - 1` threads decide the chunks already parsed; then it releases the interpreter
/// and decides what is left beside them. The conversion is about a third of the call on 4-D
/// models, so it runs beside the hulls instead of before them. A grasp's `Q` does not depend on
/// which thread decided it, nor on the grasps that thread decided before.
fn convert_and_decide(
    py: Python<'_>,
    stage: &Stage,
    list: &[Bound<'_, PyAny>],
    jobs: usize,
) -> PyResult<Vec<Option<f64>>> {
    let p = stage.cell.borrow_dependent();
    let (table, closure) = (&p.table, stage.settings.search().closure());
    let helpers = (jobs - 1).min(list.len().div_ceil(CHUNK).saturating_sub(1));
    let (send, receive) = mpsc::channel::<(usize, Vec<Vec<usize>>)>();
    let receive = Mutex::new(receive);
    let failed = AtomicBool::new(false);
    let decide = || {
        let mut checker = ManyChecker::new(table, closure);
        let mut out = Vec::new();
        loop {
            // The lock is let go before the chunk is decided (a guard in a `while let`
            // scrutinee would live through the loop's body and serialize the threads).
            let next = receive.lock().unwrap_or_else(|e| e.into_inner()).recv();
            let Ok((start, chunk)) = next else { break };
            if failed.load(Ordering::Relaxed) {
                break;
            }
            let q: Vec<Option<f64>> = chunk.iter().map(|g| checker.check(g).quality).collect();
            out.push((start, q));
        }
        out
    };
    let (converted, parts) = std::thread::scope(|s| {
        let workers: Vec<_> = (0..helpers).map(|_| s.spawn(decide)).collect();
        let converted = send_parsed(list, &stage.cell, &send);
        drop(send);
        if converted.is_err() {
            failed.store(true, Ordering::Relaxed);
        }
        let mut parts = work(py, || Ok(decide()));
        for w in workers {
            match (w.join(), &mut parts) {
                (Ok(part), Ok(all)) => all.extend(part),
                (Err(panic), _) => parts = Err(Failure::Internal(panic_message(&*panic)).into()),
                (Ok(_), Err(_)) => {}
            }
        }
        (converted, parts)
    });
    converted?;
    let mut qualities = vec![None; list.len()];
    for (start, q) in parts? {
        qualities[start..start + q.len()].copy_from_slice(&q);
    }
    Ok(qualities)
}

/// Parses the grasps in order and sends them in chunks of [`CHUNK`], each with the index of its
/// first grasp; stops at the first grasp in error, with its message.
fn send_parsed(
    list: &[Bound<'_, PyAny>],
    cell: &PreparedCell,
    send: &mpsc::Sender<(usize, Vec<Vec<usize>>)>,
) -> Result<(), Failure> {
    let mut start = 0;
    let mut chunk = Vec::with_capacity(CHUNK);
    for (k, g) in list.iter().enumerate() {
        chunk.push(parse_listed(g, cell).map_or_else(|| parse_named(g, cell, k), Ok)?);
        if chunk.len() == CHUNK {
            // A receiver gone means every thread stopped early: nothing to send to.
            let _ = send.send((
                start,
                std::mem::replace(&mut chunk, Vec::with_capacity(CHUNK)),
            ));
            start = k + 1;
        }
    }
    if !chunk.is_empty() {
        let _ = send.send((start, chunk));
    }
    Ok(())
}

/// The common case without a message: a list of `"BODY:INDEX"` strings that all parse, no point
/// twice. Anything else (`None`) goes to [`parse_named`], which gives the message.
fn parse_listed(g: &Bound<'_, PyAny>, cell: &PreparedCell) -> Option<Vec<usize>> {
    let l = g.cast::<PyList>().ok()?;
    let p = cell.borrow_dependent();
    let mut grasp = Vec::with_capacity(l.len());
    for item in l.iter() {
        let text = item.cast::<PyString>().ok()?.to_str().ok()?;
        let i = chaingrasp::analysis::parse_contact(p.posed.model(), &p.boundary, text).ok()?;
        if grasp.contains(&i) {
            return None;
        }
        grasp.push(i);
    }
    (!grasp.is_empty()).then_some(grasp)
}

/// Grasp `k` converted and parsed with `check`'s forms and messages, each naming `grasps[k]`.
fn parse_named(g: &Bound<'_, PyAny>, cell: &PreparedCell, k: usize) -> Result<Vec<usize>, Failure> {
    let name = || format!("grasps[{k}]");
    let items = grasp_items(g, &name)?;
    let texts = item_texts(&items, &name)?;
    parse_grasp(cell, &texts).map_err(|e| match e {
        Failure::Settings(s) => Failure::Settings(format!("{}: {s}", name())),
        e => e,
    })
}
