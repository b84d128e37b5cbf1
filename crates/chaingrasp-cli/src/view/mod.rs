//! `chaingrasp view`: a small local web server with one page over the library.
//!
//! The server answers with what the command line writes: its query keys are the command line's
//! options, each turned into the argument list of `analyze`, `check` or `inspect` and parsed by
//! the same clap arguments, so one setting means one thing in both and gives the same report
//! (timings apart). It serves its own assets and the one model it was started with; no request
//! names a file. A fixed pool of workers takes the requests, each analysis runs on a thread of
//! its own with a time cap, and requests are capped in size and in work.

mod api;

use crate::common::{load_model, ModelArgs};
use anyhow::{anyhow, Result};
use api::{Reply, State};
use clap::Args;
use std::io::Write;
use std::net::SocketAddr;
use std::process::ExitCode;
use std::sync::Arc;

/// Threads that take requests off the listening socket.
const WORKERS: usize = 4;

#[derive(Args)]
pub(crate) struct ViewArgs {
    #[command(flatten)]
    pub(crate) model: ModelArgs,
    /// The port to listen on (0: a free port the system picks; the URL printed names it).
    #[arg(long, default_value_t = 8765)]
    pub(crate) port: u16,
    /// The address to listen on; anything but the loopback default makes the page reachable
    /// from other machines.
    #[arg(long, default_value = "127.0.0.1")]
    pub(crate) host: String,
    /// Open the page in the default browser.
    #[arg(long)]
    pub(crate) open: bool,
}

pub(crate) fn run(a: ViewArgs) -> Result<ExitCode> {
    let model = load_model(&a.model)?;
    crate::common::print_warnings();
    let state = Arc::new(State::new(model, &a.model)?);
    let server = tiny_http::Server::http((a.host.as_str(), a.port))
        .map_err(|e| anyhow!("--host {} --port {}: cannot listen: {e}", a.host, a.port))?;
    let addr = server
        .server_addr()
        .to_ip()
        .ok_or_else(|| anyhow!("--host {}: not an IP address", a.host))?;
    let url = format!("http://{addr}/");
    {
        let mut out = std::io::stdout().lock();
        writeln!(out, "{url}")?;
        out.flush()?;
    }
    eprintln!(
        "chaingrasp view: serving {} at {url} (Ctrl-C stops)",
        a.model.model.display()
    );
    if a.open {
        open_browser(&url);
    }
    let loopback = addr.ip().is_loopback();
    let server = Arc::new(server);
    let workers: Vec<_> = (0..WORKERS)
        .map(|_| {
            let (server, state) = (Arc::clone(&server), Arc::clone(&state));
            std::thread::spawn(move || {
                while let Ok(request) = server.recv() {
                    serve(&state, request, addr, loopback);
                }
            })
        })
        .collect();
    for w in workers {
        let _ = w.join();
    }
    Ok(ExitCode::SUCCESS)
}

/// Answers one request; a client that went away is no error of the server's.
fn serve(state: &Arc<State>, request: tiny_http::Request, addr: SocketAddr, loopback: bool) {
    let reply = if loopback && !host_is_local(&request, addr.port()) {
        // A page elsewhere could reach a loopback server through a name it controls (DNS
        // rebinding); such a request names that host, not this one.
        Reply::error(
            403,
            "this server answers requests for its loopback address only",
        )
    } else if *request.method() != tiny_http::Method::Get {
        Reply::error(405, "only GET requests")
    } else {
        api::route(state, request.url())
    };
    let _ = request.respond(reply.into_response());
}

/// Whether the request's `Host` header names this loopback server (or is absent, as from a
/// plain HTTP/1.0 client).
fn host_is_local(request: &tiny_http::Request, port: u16) -> bool {
    let Some(host) = request
        .headers()
        .iter()
        .find(|h| h.field.equiv("Host"))
        .map(|h| h.value.as_str().to_ascii_lowercase())
    else {
        return true;
    };
    let name = match host.rsplit_once(':') {
        Some((name, p)) if p.parse::<u16>() == Ok(port) => name,
        _ => host.as_str(),
    };
    matches!(name, "127.0.0.1" | "localhost" | "[::1]") || name.starts_with("127.")
}

/// Asks the desktop to open `url`; a failure is a warning, the server goes on.
fn open_browser(url: &str) {
    let mut command = if cfg!(target_os = "macos") {
        std::process::Command::new("open")
    } else if cfg!(windows) {
        let mut c = std::process::Command::new("cmd");
        c.args(["/C", "start", ""]);
        c
    } else {
        std::process::Command::new("xdg-open")
    };
    if let Err(e) = command.arg(url).spawn() {
        eprintln!("warning: --open: cannot start a browser ({e}); open {url} by hand");
    }
}
