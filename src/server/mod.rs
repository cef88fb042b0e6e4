//! `oscillate serve`: the toolkit as a web page and a JSON API, a second
//! front end beside `src/cli/`. Like the CLI it parses requests, calls the
//! library (through the same request functions the CLI uses) and picks a
//! renderer; it holds no mathematics, grading rules or prose of its own.
//! What it adds is what a network needs: limits ([`limits`]), timeouts,
//! escaping ([`html`]) and headers.
//!
//! Stack: axum on tokio (HTTP/1 only), with hyper's connection builder used
//! directly so that slow clients are cut off after [`limits::HEADER_TIMEOUT`]
//! and open connections are capped. The page and its assets are compiled
//! into the binary; nothing is fetched from anywhere else.

mod api;
mod html;
mod limits;
mod pages;
mod query;

use axum::extract::Request;
use axum::http::{header, HeaderValue, StatusCode};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use axum::Router;
use hyper_util::rt::{TokioIo, TokioTimer};
use oscillate::grade::exercise::Exercise;
use oscillate::grade::prepare::{prepare, PreparedExercise};
use std::net::{IpAddr, SocketAddr};
use std::sync::Arc;
use tower::ServiceExt;

use crate::cli::output::{ExitCode, Output};

/// What every handler shares: the exercises the server was started with
/// (as written, for their statements, and prepared, for checking) and the
/// compute slots.
pub struct AppState {
    exercises: Vec<Exercise>,
    prepared: Vec<PreparedExercise>,
    compute: Arc<limits::Compute>,
    /// Grading runs its rows on this pool, one thread per client share, so
    /// a class upload uses the slot it holds and not every core.
    grade_pool: rayon::ThreadPool,
    /// The time one class upload may take to grade (`serve --grade-seconds`).
    grade_time: std::time::Duration,
    /// Uploads held in memory at once (read, waiting or grading), at most
    /// [`limits::MAX_UPLOADS`].
    uploads: Arc<tokio::sync::Semaphore>,
}

type Shared = Arc<AppState>;

/// The client's address, put on every request by the accept loop.
#[derive(Clone, Copy, Debug)]
pub struct Peer(pub IpAddr);

/// The page's strict policy: nothing but this server's own script, style
/// and images; no inline script or style, no framing, forms only to here.
pub const CSP: &str = "default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self'; connect-src 'self'; form-action 'self'; base-uri 'none'; frame-ancestors 'none'";

/// The default of `serve --grade-seconds`: [`limits::GRADE_TIMEOUT`].
pub const DEFAULT_GRADE_SECONDS: u64 = limits::GRADE_TIMEOUT.as_secs();

/// What `serve` was asked for.
pub struct Config {
    /// The address to bind (loopback unless told otherwise).
    pub host: IpAddr,
    /// The port (0 picks a free one, as tests do).
    pub port: u16,
    /// The exercises to offer, loaded by the CLI.
    pub exercises: Vec<Exercise>,
    /// The time one class upload may take to grade.
    pub grade_time: std::time::Duration,
}

/// The application: every route, with the headers every response carries.
pub fn router(state: Shared) -> Router {
    Router::new()
        .route("/", get(pages::solve))
        .route("/practice", get(pages::practice))
        .route("/pendulum", get(pages::pendulum))
        .route("/grade", get(pages::grade))
        .route("/fragment/reading", get(pages::reading_fragment))
        .route("/fragment/solve", get(pages::solve_fragment))
        .route("/fragment/practice", get(pages::practice_fragment))
        .route("/fragment/pendulum", get(pages::pendulum_fragment))
        .route("/fragment/grade", post(pages::grade_fragment))
        .route("/api/eval", get(api::eval))
        .route("/api/solve", get(api::solve))
        .route("/api/check", get(api::check))
        .route("/api/period", get(api::period))
        .route("/api/plot", get(api::plot))
        .route("/api/exercises", get(api::exercises))
        .route("/api/grade", post(api::grade))
        .route("/assets/app.css", get(pages::css))
        .route("/assets/app.js", get(pages::js))
        .route("/assets/icon.svg", get(pages::icon))
        .fallback(not_found)
        .layer(axum::middleware::from_fn(headers))
        .with_state(state)
}

async fn not_found() -> Response {
    api::error(StatusCode::NOT_FOUND, "no such page")
}

/// Refuses overlong query strings, and adds the security headers to every
/// response (a response that set its own policy, the SVG, keeps it).
async fn headers(request: Request, next: Next) -> Response {
    if request
        .uri()
        .query()
        .is_some_and(|q| q.len() > limits::MAX_QUERY)
    {
        return api::error(StatusCode::URI_TOO_LONG, "the query string is too long");
    }
    let mut response = next.run(request).await;
    let h = response.headers_mut();
    h.entry(header::CONTENT_SECURITY_POLICY)
        .or_insert(HeaderValue::from_static(CSP));
    h.insert(
        header::X_CONTENT_TYPE_OPTIONS,
        HeaderValue::from_static("nosniff"),
    );
    h.insert(
        header::REFERRER_POLICY,
        HeaderValue::from_static("no-referrer"),
    );
    h.insert(header::X_FRAME_OPTIONS, HeaderValue::from_static("DENY"));
    h.entry(header::CACHE_CONTROL)
        .or_insert(HeaderValue::from_static("no-store"));
    response
}

/// Prepares the exercises, binds, prints the URL (through the CLI's one
/// writer) and serves until the process is stopped. Returns
/// [`ExitCode::BadInput`] when it cannot start.
pub fn run(config: Config, out: &mut Output) -> ExitCode {
    let mut prepared = Vec::with_capacity(config.exercises.len());
    for e in &config.exercises {
        match prepare(e) {
            Ok(p) => prepared.push(p),
            Err(err) => {
                out.error(&err.to_string());
                return ExitCode::BadInput;
            }
        }
    }
    let cores = std::thread::available_parallelism().map_or(2, |n| n.get());
    let compute = limits::Compute::new(cores);
    let grade_pool = match rayon::ThreadPoolBuilder::new()
        .num_threads(compute.per_client)
        .build()
    {
        Ok(p) => p,
        Err(e) => {
            out.error(&format!("cannot start the grading threads: {e}"));
            return ExitCode::BadInput;
        }
    };
    let state = Arc::new(AppState {
        exercises: config.exercises,
        prepared,
        compute,
        grade_pool,
        grade_time: config.grade_time,
        uploads: Arc::new(tokio::sync::Semaphore::new(limits::MAX_UPLOADS)),
    });
    let runtime = match tokio::runtime::Builder::new_multi_thread()
        .worker_threads(cores.clamp(1, 4))
        // Computations are bounded by the compute slots; this bounds the
        // threads that may linger on computations that outlived their
        // request.
        .max_blocking_threads(64)
        .enable_all()
        .build()
    {
        Ok(r) => r,
        Err(e) => {
            out.error(&format!("cannot start the server runtime: {e}"));
            return ExitCode::BadInput;
        }
    };
    let address = SocketAddr::new(config.host, config.port);
    let listener = match runtime.block_on(tokio::net::TcpListener::bind(address)) {
        Ok(l) => l,
        Err(e) => {
            out.error(&format!("cannot listen on {address}: {e}"));
            return ExitCode::BadInput;
        }
    };
    let local = listener.local_addr().unwrap_or(address);
    let shown = match local.ip() {
        IpAddr::V6(ip) => format!("[{ip}]"),
        IpAddr::V4(ip) => ip.to_string(),
    };
    // Tests read this line to find the port, so it is flushed at once.
    out.print(&format!(
        "oscillate serving on http://{shown}:{}/\n",
        local.port()
    ));
    let _ = std::io::Write::flush(out);
    if !local.ip().is_loopback() {
        out.note(&format!(
            "note: listening on {shown}, reachable from other machines; there is no login"
        ));
    }
    runtime.block_on(serve(state, listener))
}

/// Accepts connections until the process is stopped.
async fn serve(state: Shared, listener: tokio::net::TcpListener) -> ExitCode {
    let app = router(state);
    let connections = Arc::new(tokio::sync::Semaphore::new(limits::MAX_CONNECTIONS));
    loop {
        let (stream, peer) = match listener.accept().await {
            Ok(c) => c,
            // Out of file descriptors and the like: wait, then go on.
            Err(_) => {
                tokio::time::sleep(std::time::Duration::from_millis(50)).await;
                continue;
            }
        };
        let Ok(slot) = Arc::clone(&connections).try_acquire_owned() else {
            // A fresh socket's send buffer is empty, so one non-blocking
            // write sends this whole; then the connection is dropped.
            let _ = stream.try_write(
                b"HTTP/1.1 503 Service Unavailable\r\ncontent-length: 0\r\nconnection: close\r\nretry-after: 1\r\n\r\n",
            );
            continue;
        };
        let _ = stream.set_nodelay(true);
        let app = app.clone();
        tokio::spawn(async move {
            let _slot = slot;
            let client = Peer(peer.ip());
            let service =
                hyper::service::service_fn(move |mut request: Request<hyper::body::Incoming>| {
                    request.extensions_mut().insert(client);
                    app.clone().oneshot(request.map(axum::body::Body::new))
                });
            let _ = hyper::server::conn::http1::Builder::new()
                .timer(TokioTimer::new())
                .header_read_timeout(limits::HEADER_TIMEOUT)
                .serve_connection(TokioIo::new(stream), service)
                .await;
        });
    }
}

/// A response with a content type and a body.
fn typed(content_type: &'static str, body: impl Into<axum::body::Body>) -> Response {
    ([(header::CONTENT_TYPE, content_type)], body.into()).into_response()
}
