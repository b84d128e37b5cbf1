//! The routes of `chaingrasp view`: the page's assets and the JSON API over the library.
//!
//! A query is turned into the argument list of the command it stands for (`mu=0.3` becomes
//! `--mu=0.3`, `joint=hinge=0.2` becomes `--joint=hinge=0.2`; the `=` form keeps a value that
//! starts with `-` a value) and parsed by that command's own clap arguments, so a good query gets
//! the command line's report. A bad one gets the command line's reason in the page's words: the
//! query key (`mu`) where the command line names its option (`--mu <MU>`), and no pointer to
//! `--help`, which a page user has no use for.

use crate::check::CheckArgs;
use crate::common::{configuration, json, one_line, AnalysisArgs, ModelArgs};
use crate::page::PICTURE_JS;
use anyhow::{anyhow, Result};
use chaingrasp::analysis::prepare;
use chaingrasp::{
    analysis_picture, render_svg, report, AnalysisSettings, ContactSpec, PlanarModel,
};
use clap::Parser;
use std::collections::VecDeque;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{mpsc, Arc, Mutex};
use std::time::Duration;

/// The longest query string accepted, in bytes.
pub(super) const MAX_QUERY: usize = 2048;
/// Caps on the work one request may ask for.
pub(super) const MAX_VERIFY: usize = 5000;
pub(super) const MAX_CANDIDATES: usize = 2000;
pub(super) const MAX_BUDGET_MS: u64 = 10_000;
pub(super) const MAX_ITERATIONS: usize = 20_000;
pub(super) const MAX_CONTACTS: usize = 32;
/// How long a request waits for its answer; the computation then goes on alone, counted
/// against [`MAX_RUNNING`] until it ends.
const TIME_CAP: Duration = Duration::from_secs(30);
/// Computations under way at once; past that, requests are turned away until one ends.
const MAX_RUNNING: usize = 6;
/// Analyses kept, so that the page's report and picture of one setting cost one analysis.
const CACHED: usize = 16;

/// Query keys of `/api/analyze` and `/api/svg`: `analyze`'s options, without the ones that name
/// files or change the model.
const ANALYZE_KEYS: &[&str] = &[
    "mu",
    "seed",
    "objective",
    "rule",
    "min_quality_ratio",
    "min_quality",
    "contacts",
    "candidates",
    "verify",
    "torque_scale",
    "joint",
    "search",
    "budget_ms",
    "improve",
    "max_iterations",
    "covered",
    "finger_width",
];
/// Query keys of `/api/check`.
const CHECK_KEYS: &[&str] = &[
    "contact",
    "mu",
    "torque_scale",
    "joint",
    "covered",
    "finger_width",
];
/// Query keys of `/api/model` and `/api/boundary`.
const MODEL_KEYS: &[&str] = &["joint"];

const INDEX_HTML: &str = include_str!("assets/index.html");
const VIEW_CSS: &str = include_str!("assets/view.css");
const VIEW_JS: &str = include_str!("assets/view.js");
/// The tab's icon: a grasped link in the picture's colours, small enough to inline. Browsers ask
/// for `/favicon.ico` on their own; an answer keeps a 404 out of their console.
const FAVICON_SVG: &str = r##"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 16 16"><rect x="2" y="6" width="12" height="4" rx="1" fill="#9db4d4" stroke="#333"/><circle cx="4" cy="6" r="1.6" fill="#1f77b4"/><circle cx="12" cy="10" r="1.6" fill="#ff7f0e"/></svg>"##;

/// What every request shares: the model, loaded once, and the analyses lately answered.
pub(super) struct State {
    model: PlanarModel,
    /// The model's arguments as given to `view` (file, joints, spacing), first in every
    /// argument list, so that the command line with the same query keys names the same problem.
    base: Vec<String>,
    cache: Mutex<VecDeque<(Vec<String>, Arc<Analyzed>)>>,
    running: AtomicUsize,
}

/// One analysis as the command line writes it.
struct Analyzed {
    report: String,
    svg: String,
}

impl State {
    /// The state for `model`, loaded from `args`.
    pub(super) fn new(model: PlanarModel, args: &ModelArgs) -> Result<State> {
        let path = args
            .model
            .to_str()
            .ok_or_else(|| anyhow!("{}: not a UTF-8 path", args.model.display()))?;
        let mut base = vec![path.to_string()];
        base.extend(args.joints.iter().map(|j| format!("--joint={j}")));
        base.extend(args.spacing.map(|s| format!("--spacing={s}")));
        Ok(State {
            model,
            base,
            cache: Mutex::new(VecDeque::new()),
            running: AtomicUsize::new(0),
        })
    }
}

/// A response: status, content type and body.
pub(super) struct Reply {
    status: u16,
    content_type: &'static str,
    body: Vec<u8>,
}

impl Reply {
    /// `{"error": message}` with this status.
    pub(super) fn error(status: u16, message: &str) -> Reply {
        Reply {
            status,
            content_type: "application/json",
            body: json(&serde_json::json!({ "error": message })).into_bytes(),
        }
    }

    fn ok(content_type: &'static str, body: impl Into<Vec<u8>>) -> Reply {
        Reply {
            status: 200,
            content_type,
            body: body.into(),
        }
    }

    /// The response, with headers that keep the browser from caching, sniffing or framing it.
    pub(super) fn into_response(self) -> tiny_http::Response<std::io::Cursor<Vec<u8>>> {
        let header = |name: &str, value: &str| {
            tiny_http::Header::from_bytes(name.as_bytes(), value.as_bytes()).expect("static header")
        };
        // The whole body with its length, never chunked: every answer is in memory already, and
        // a client that reads to the end gets exactly the JSON or SVG.
        tiny_http::Response::from_data(self.body)
            .with_chunked_threshold(usize::MAX)
            .with_status_code(self.status)
            .with_header(header("Content-Type", self.content_type))
            .with_header(header("Cache-Control", "no-store"))
            .with_header(header("X-Content-Type-Options", "nosniff"))
            .with_header(header("Referrer-Policy", "no-referrer"))
            .with_header(header(
                "Content-Security-Policy",
                "default-src 'self'; img-src 'self' data: blob:; frame-ancestors 'none'",
            ))
    }
}

/// The answer to a GET of `url` (path and query).
pub(super) fn route(state: &Arc<State>, url: &str) -> Reply {
    let (path, query) = url.split_once('?').unwrap_or((url, ""));
    if query.len() > MAX_QUERY {
        return Reply::error(
            414,
            &format!("the query is longer than this server's cap of {MAX_QUERY} bytes"),
        );
    }
    let answer = match path {
        "/" | "/index.html" => Ok(Reply::ok("text/html; charset=utf-8", INDEX_HTML)),
        "/view.css" => Ok(Reply::ok("text/css; charset=utf-8", VIEW_CSS)),
        "/view.js" => Ok(Reply::ok("text/javascript; charset=utf-8", VIEW_JS)),
        "/picture.js" => Ok(Reply::ok("text/javascript; charset=utf-8", PICTURE_JS)),
        "/favicon.ico" | "/favicon.svg" => Ok(Reply::ok("image/svg+xml", FAVICON_SVG)),
        "/api/analyze" | "/api/svg" => analysis_reply(state, query, path == "/api/svg"),
        "/api/check" => check_reply(state, query),
        "/api/model" => model_reply(state, query),
        "/api/boundary" => boundary_reply(state, query),
        _ => Err(Reply::error(404, "no such page")),
    };
    answer.unwrap_or_else(|e| e)
}

/// The argument list of `command` for a query whose keys must be among `keys`.
fn arguments(
    state: &State,
    command: &str,
    query: &str,
    keys: &[&str],
) -> Result<Vec<String>, Reply> {
    let mut args = vec![command.to_string()];
    args.extend(state.base.iter().cloned());
    for (key, value) in form_urlencoded::parse(query.as_bytes()) {
        if !keys.contains(&key.as_ref()) {
            let key: String = key.chars().take(40).collect();
            return Err(Reply::error(
                400,
                &format!(
                    "unknown query key '{key}' (expected one of: {})",
                    keys.join(", ")
                ),
            ));
        }
        args.push(format!("--{}={value}", key.replace('_', "-")));
    }
    Ok(args)
}

/// Parses an argument list with a command's clap arguments, as the command line does.
fn parse<T: Parser>(args: &[String]) -> Result<T, Reply> {
    T::try_parse_from(args).map_err(|e| Reply::error(400, &page_words(&e)))
}

/// The query key of a command line option as clap names it (`--min-quality <MIN_QUALITY>`:
/// `min_quality`); `None` for a positional argument, which no query sets.
fn query_key(arg: &str) -> Option<String> {
    let name = arg.strip_prefix("--")?;
    let name = name.split([' ', '=']).next().unwrap_or(name);
    Some(name.replace('-', "_"))
}

/// A parser error in the page's words: clap's first line with each option it names (`'--mu
/// <MU>'`) turned into its query key (`'mu'`), and a missing argument named with the form its
/// key takes, since clap's first line leaves the name to the lines after it.
fn page_words(e: &clap::Error) -> String {
    use clap::error::{ContextKind, ContextValue, ErrorKind};
    let named = |kind: ContextKind| -> Vec<String> {
        match e.get(kind) {
            Some(ContextValue::String(s)) => vec![s.clone()],
            Some(ContextValue::Strings(v)) => v.clone(),
            _ => Vec::new(),
        }
    };
    if e.kind() == ErrorKind::MissingRequiredArgument {
        let missing: Vec<String> = named(ContextKind::InvalidArg)
            .iter()
            .filter_map(|arg| {
                let key = query_key(arg)?;
                let value = arg.split_once(' ').map_or("VALUE", |(_, v)| v);
                let value = value.trim_start_matches('<').trim_end_matches('>');
                Some(format!("'{key}' ({key}={value})"))
            })
            .collect();
        if !missing.is_empty() {
            return format!("the query needs the key {}", missing.join(" and "));
        }
    }
    let text = e.to_string();
    let mut line = text
        .lines()
        .next()
        .unwrap_or("bad query")
        .trim_start_matches("error: ")
        .to_string();
    for arg in named(ContextKind::InvalidArg)
        .into_iter()
        .chain(named(ContextKind::PriorArg))
    {
        if let Some(key) = query_key(&arg) {
            line = line
                .replace(
                    &format!("the argument '{arg}'"),
                    &format!("the query key '{key}'"),
                )
                .replace(&format!("'{arg}'"), &format!("'{key}'"));
        }
    }
    one_line(&line)
}

#[derive(Parser)]
#[command(name = "chaingrasp")]
struct Analyze {
    #[command(flatten)]
    args: AnalysisArgs,
}

#[derive(Parser)]
#[command(name = "chaingrasp")]
struct Check {
    #[command(flatten)]
    args: CheckArgs,
}

#[derive(Parser)]
#[command(name = "chaingrasp")]
struct Model {
    #[command(flatten)]
    args: ModelArgs,
}

/// An error of the library or of the arguments, in the command line's one line, save that a
/// reason the command line gives under its option's name (`--joint 'hinge=fast': ...`) is given
/// under the query key (`joint 'hinge=fast': ...`).
fn bad_input(e: &anyhow::Error) -> Reply {
    let line = one_line(&format!("{e:#}"));
    let line = match line.strip_prefix("--") {
        Some(rest) => {
            let (option, tail) = rest.split_at(
                rest.find(|c: char| !(c.is_ascii_alphanumeric() || c == '-'))
                    .unwrap_or(rest.len()),
            );
            format!("{}{tail}", option.replace('-', "_"))
        }
        None => line,
    };
    Reply::error(400, &line)
}

/// The first setting over this server's cap, in words (`None` when all are within).
pub(super) fn over_cap(a: &AnalysisArgs) -> Option<String> {
    let contacts = match ContactSpec::parse(&a.contacts) {
        Ok(ContactSpec::Total(n)) => n,
        Ok(ContactSpec::PerBody(counts)) => counts.iter().map(|c| c.1).sum(),
        _ => 0,
    };
    let caps = [
        ("verify", a.verify as u64, MAX_VERIFY as u64),
        (
            "candidates",
            a.candidates.unwrap_or(0) as u64,
            MAX_CANDIDATES as u64,
        ),
        ("improve", a.improve as u64, MAX_CANDIDATES as u64),
        ("budget_ms", a.budget_ms.unwrap_or(0), MAX_BUDGET_MS),
        (
            "max_iterations",
            a.max_iterations as u64,
            MAX_ITERATIONS as u64,
        ),
        ("contacts", contacts as u64, MAX_CONTACTS as u64),
    ];
    caps.iter()
        .find(|(_, v, cap)| v > cap)
        .map(|(name, v, cap)| format!("{name}={v} is over this server's cap of {cap}"))
}

/// `/api/analyze` (the report) and `/api/svg` (the picture) of one analysis.
fn analysis_reply(state: &Arc<State>, query: &str, svg: bool) -> Result<Reply, Reply> {
    let args = arguments(state, "analyze", query, ANALYZE_KEYS)?;
    let a = parse::<Analyze>(&args)?.args;
    if let Some(message) = over_cap(&a) {
        return Err(Reply::error(400, &message));
    }
    let cached = {
        let cache = state.cache.lock().unwrap_or_else(|e| e.into_inner());
        cache
            .iter()
            .find(|(k, _)| *k == args)
            .map(|(_, v)| Arc::clone(v))
    };
    let answer = match cached {
        Some(answer) => answer,
        None => {
            let answer = Arc::new(capped(state, move |s| {
                // Beside other computations, one thread: they already share the cores, and
                // the answer does not depend on it (as an experiment's runs).
                let mut a = a;
                if s.running.load(Ordering::SeqCst) > 1 {
                    a.threads = Some(1);
                }
                analyzed(s, &a)
            })?);
            let mut cache = state.cache.lock().unwrap_or_else(|e| e.into_inner());
            if cache.len() >= CACHED {
                cache.pop_front();
            }
            cache.push_back((args, Arc::clone(&answer)));
            answer
        }
    };
    Ok(if svg {
        Reply::ok("image/svg+xml", answer.svg.as_str())
    } else {
        Reply::ok("application/json", answer.report.as_str())
    })
}

/// What `analyze --json` and `--svg` write for these arguments.
fn analyzed(state: &State, a: &AnalysisArgs) -> Result<Analyzed> {
    let settings = a.settings(configuration(&a.model)?)?;
    let analysis = chaingrasp::analyze(&state.model, &settings)?;
    let r = report::analysis_report(&analysis, &settings, true);
    Ok(Analyzed {
        report: json(&r),
        svg: render_svg(&analysis_picture(&analysis)),
    })
}

/// `/api/check`: what `check --json` writes.
fn check_reply(state: &Arc<State>, query: &str) -> Result<Reply, Reply> {
    let args = arguments(state, "check", query, CHECK_KEYS)?;
    let a = parse::<Check>(&args)?.args;
    if a.contacts.len() > MAX_CONTACTS {
        return Err(Reply::error(
            400,
            &format!(
                "{} contacts is over this server's cap of {MAX_CONTACTS}",
                a.contacts.len()
            ),
        ));
    }
    let body = capped(state, move |s| {
        let r = crate::check::check_report(&s.model, configuration(&a.model)?, &a)?;
        Ok(json(&r))
    })?;
    Ok(Reply::ok("application/json", body))
}

/// `/api/model`: what `inspect --json` writes.
fn model_reply(state: &Arc<State>, query: &str) -> Result<Reply, Reply> {
    let args = arguments(state, "inspect", query, MODEL_KEYS)?;
    let a = parse::<Model>(&args)?.args;
    let body = capped(state, move |s| {
        let (r, _) = crate::inspect::model_report(&s.model, configuration(&a)?, a.spacing)?;
        Ok(json(&r))
    })?;
    Ok(Reply::ok("application/json", body))
}

/// `/api/boundary`: every point of `Ω` at the configuration, by body, for the page to find the
/// point nearest a click and the contact nearest it along the outline: `{"bodies": [{"name":
/// ..., "points": [[x, y], ...], "loop": [k, ...], "arc": [s, ...], "loop_lengths": [L, ...]},
/// ...]}`, where point `i` lies on the body's closed loop `loop[i]`, at arc length `arc[i]`
/// from that loop's first point.
fn boundary_reply(state: &Arc<State>, query: &str) -> Result<Reply, Reply> {
    let args = arguments(state, "inspect", query, MODEL_KEYS)?;
    let a = parse::<Model>(&args)?.args;
    let body = capped(state, move |s| {
        let settings = AnalysisSettings::builder()
            .configuration(configuration(&a)?)
            .spacing(a.spacing)
            .build()?;
        let p = prepare(&s.model, &settings)?;
        let bodies: Vec<_> = s
            .model
            .bodies()
            .iter()
            .enumerate()
            .map(|(b, body)| {
                let range = p.boundary.body_range(b);
                let all = p.boundary.points();
                let points: Vec<[f64; 2]> = all[range.clone()]
                    .iter()
                    .map(|q| [q.position.x, q.position.y])
                    .collect();
                let (loops, arc, lengths) = outline_arcs(all, range);
                serde_json::json!({
                    "name": body.name,
                    "points": points,
                    "loop": loops,
                    "arc": arc,
                    "loop_lengths": lengths,
                })
            })
            .collect();
        Ok(serde_json::to_string(
            &serde_json::json!({ "bodies": bodies }),
        )?)
    })?;
    Ok(Reply::ok("application/json", body))
}

/// For the points of one body (global indices `range`): the loop each lies on, its arc length
/// from its loop's first point, walking the boundary's `next` neighbours, and each loop's length.
fn outline_arcs(
    all: &[chaingrasp::planar::boundary::BoundaryPoint],
    range: std::ops::Range<usize>,
) -> (Vec<usize>, Vec<f64>, Vec<f64>) {
    let n = range.len();
    let mut loops = vec![usize::MAX; n];
    let mut arc = vec![0.0; n];
    let mut lengths = Vec::new();
    for start in 0..n {
        if loops[start] != usize::MAX {
            continue;
        }
        let k = lengths.len();
        let (mut i, mut s) = (start, 0.0);
        loops[i] = k;
        let length = loop {
            let here = all[range.start + i].position;
            match all[range.start + i].neighbors[1] {
                Some(next) if range.contains(&next) => {
                    s += (all[next].position - here).norm();
                    let j = next - range.start;
                    if loops[j] != usize::MAX {
                        break s;
                    }
                    loops[j] = k;
                    arc[j] = s;
                    i = j;
                }
                _ => break s,
            }
        };
        lengths.push(length);
    }
    (loops, arc, lengths)
}

/// Runs `work` on a thread of its own and waits for it at most [`TIME_CAP`], so that a slow
/// request never holds a worker for long; at most [`MAX_RUNNING`] run at once.
fn capped<T: Send + 'static>(
    state: &Arc<State>,
    work: impl FnOnce(&State) -> Result<T> + Send + 'static,
) -> Result<T, Reply> {
    /// Counts a computation as running until it ends, a panic included.
    struct Running(Arc<State>);
    impl Drop for Running {
        fn drop(&mut self) {
            self.0.running.fetch_sub(1, Ordering::SeqCst);
        }
    }
    if state.running.fetch_add(1, Ordering::SeqCst) >= MAX_RUNNING {
        state.running.fetch_sub(1, Ordering::SeqCst);
        return Err(Reply::error(
            503,
            "busy: too many analyses under way; try again shortly",
        ));
    }
    let running = Running(Arc::clone(state));
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let result = work(&running.0);
        drop(running);
        let _ = tx.send(result);
    });
    match rx.recv_timeout(TIME_CAP) {
        Ok(result) => result.map_err(|e| bad_input(&e)),
        Err(mpsc::RecvTimeoutError::Timeout) => Err(Reply::error(
            503,
            &format!(
                "the analysis took longer than this server's cap of {} s; ask for less work (candidates, verify, budget_ms)",
                TIME_CAP.as_secs()
            ),
        )),
        Err(mpsc::RecvTimeoutError::Disconnected) => {
            Err(Reply::error(500, "the analysis failed unexpectedly"))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn analyze_args(query: &str) -> Result<AnalysisArgs, Reply> {
        let state = State {
            model: chaingrasp::load_urdf_str(
                r#"<robot name="r"><link name="a"><collision><geometry><box size="0.2 0.05 0.05"/></geometry></collision></link></robot>"#,
                None,
                &Default::default(),
            )
            .expect("model"),
            base: vec!["m.urdf".into()],
            cache: Mutex::new(VecDeque::new()),
            running: AtomicUsize::new(0),
        };
        let args = arguments(&state, "analyze", query, ANALYZE_KEYS)?;
        Ok(parse::<Analyze>(&args)?.args)
    }

    fn error_of(r: Reply) -> (u16, String) {
        let v: serde_json::Value = serde_json::from_slice(&r.body).expect("json");
        (r.status, v["error"].as_str().unwrap_or("").to_string())
    }

    #[test]
    fn query_keys_become_the_command_line_options() {
        let a = analyze_args("mu=0.3&seed=7&joint=hinge%3D0.2&joint=b=30deg&min_quality_ratio=0.5")
            .ok()
            .expect("parses");
        assert_eq!(a.wrench.mu, 0.3);
        assert_eq!(a.seed, 7);
        assert_eq!(a.min_quality_ratio, Some(0.5));
        assert_eq!(a.model.joints, ["hinge=0.2", "b=30deg"]);
    }

    #[test]
    fn a_value_that_looks_like_an_option_stays_a_value() {
        let a = analyze_args("mu=-1").ok().expect("parses");
        assert_eq!(a.wrench.mu, -1.0);
        let (status, message) = error_of(analyze_args("seed=--json").err().expect("bad seed"));
        assert_eq!(status, 400);
        assert!(
            message.contains("invalid value '--json' for 'seed'"),
            "{message}"
        );
    }

    #[test]
    fn unknown_and_file_naming_keys_are_refused() {
        for query in [
            "json=out.json",
            "svg=x.svg",
            "outlines=/etc/passwd",
            "foo=1",
            "=1",
        ] {
            let (status, message) = error_of(analyze_args(query).err().expect(query));
            assert_eq!(status, 400, "{query}");
            assert!(
                message.starts_with("unknown query key"),
                "{query}: {message}"
            );
        }
    }

    #[test]
    fn work_is_capped() {
        for (query, name) in [
            ("verify=5001", "verify"),
            ("candidates=100000", "candidates"),
            ("budget_ms=60000", "budget_ms"),
            ("max_iterations=1000000", "max_iterations"),
            ("contacts=1000", "contacts"),
            ("contacts=a=20,b=20", "contacts"),
        ] {
            let a = analyze_args(query).ok().expect(query);
            let message = over_cap(&a).expect(query);
            assert!(message.starts_with(&format!("{name}=")), "{message}");
        }
        let a = analyze_args("verify=5000&candidates=2000")
            .ok()
            .expect("parses");
        assert_eq!(over_cap(&a), None);
    }
}
