//! Load test of `oscillate serve` on loopback, bounded in time: many
//! clients solving, checking and reading at once, first alone, then
//! beside a client that sends hostile expressions, then beside a class
//! upload that takes longer than the phase to grade. Prints requests/s,
//! p50/p99/max latency and errors per phase, and the page weight of a first
//! visit; exits non-zero if any ordinary request failed or the hostile
//! client or the upload raised the others' p99 past the bound below.
//!
//! Each ordinary client connects from its own loopback address
//! (127.0.1.N), as students on their own machines would; the hostile one
//! from 127.0.0.66. `cargo test --test load` loads the test profile's binary
//! (`.ci/run` does); `OSCILLATE_SERVER=target/release/oscillate cargo test
//! --test load`, after `cargo build --release`, loads a release build (the
//! README's figures).

use std::net::{IpAddr, SocketAddr};
use std::process::{Child, Command, Stdio};
use std::sync::Arc;
use std::time::{Duration, Instant};
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio::net::{TcpSocket, TcpStream};

/// Ordinary clients, each with one keep-alive connection.
const CLIENTS: usize = 32;
/// How long each measured phase lasts.
const PHASE: Duration = Duration::from_secs(12);
/// Connections the hostile client keeps busy at once (it tries to take more
/// than its share of the compute slots).
const HOSTILE_CONNECTIONS: usize = 4;
/// The bound: with the hostile client running, the others' p99 may grow to
/// at most this many times its value without it, plus `SLACK` (one of the
/// two cores is the hostile client's while its computation runs; the
/// library cannot stop it yet).
const P99_FACTOR: f64 = 3.0;
const SLACK: Duration = Duration::from_millis(25);

fn enc(value: &str) -> String {
    let mut out = String::new();
    for b in value.bytes() {
        match b {
            b'A'..=b'Z' | b'a'..=b'z' | b'0'..=b'9' | b'-' | b'.' | b'_' | b'~' => {
                out.push(b as char)
            }
            _ => out.push_str(&format!("%{b:02X}")),
        }
    }
    out
}

/// What ordinary students ask: solves, checks (right and wrong), readings.
fn ordinary_paths() -> Vec<String> {
    let mut paths = Vec::new();
    for (eq, x0, v0) in [
        ("5x'' + 20x' + 10x = 0", "2", "0"),
        ("10x'' + 5x' + 10x = 0", "10", "0"),
        ("x'' + 2sqrt(2)x' + 2x = 0", "1", "0"),
        ("m*x'' + c*x' + k*x = 0", "x0", "0"),
    ] {
        paths.push(format!(
            "/api/solve?equation={}&x0={}&v0={}",
            enc(eq),
            enc(x0),
            enc(v0)
        ));
    }
    for answer in [
        "exp(-t/4)*(10*cos(sqrt(15)*t/4) + (10/sqrt(15))*sin(sqrt(15)*t/4))",
        "10cos(t)",
        "10 e^(-t/4) cos(sqrt(15)/4 t)",
    ] {
        paths.push(format!(
            "/api/check?exercise=p3&part=c5&answer={}",
            enc(answer)
        ));
    }
    paths.push(format!(
        "/api/check?equation={}&x0=2&v0=0&answer={}",
        enc("5x'' + 20x' + 10x = 0"),
        enc("(1-sqrt(2))e^(-(2+sqrt(2))t) + (1+sqrt(2))e^(-(2-sqrt(2))t)")
    ));
    paths.push(format!(
        "/fragment/reading?mode=equation&text={}",
        enc("5x'' + 20x' + 10x = 0")
    ));
    paths.push(format!(
        "/api/eval?expression={}&at=t%3D1",
        enc("2t e^(-t)")
    ));
    paths
}

/// What a hostile client sends: inputs at the limits, and answers whose
/// derivative explodes (seconds of work each until the library's work
/// budget lands).
fn hostile_paths() -> Vec<String> {
    let product: Vec<String> = (1..700).map(|i| format!("(t+{i})")).collect();
    let nested = format!("{}t{}", "(".repeat(64), ")".repeat(64));
    let long = vec!["t"; 4000].join("+");
    vec![
        format!(
            "/api/check?equation={}&x0=1&v0=0&answer={}",
            enc("x''+x=0"),
            enc(&product.join("*"))
        ),
        format!("/api/eval?expression={}", enc(&nested)),
        format!("/api/solve?equation={}", enc(&format!("x''+({long})x=0"))),
        format!("/fragment/reading?mode=answer&text={}", enc(&long)),
    ]
}

struct Server {
    child: Child,
    address: SocketAddr,
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn start() -> Server {
    use std::io::BufRead;
    let program = std::env::var("OSCILLATE_SERVER")
        .unwrap_or_else(|_| env!("CARGO_BIN_EXE_oscillate").to_string());
    println!("server: {program}");
    let mut child = Command::new(program)
        .args(["serve", "--port", "0"])
        .stdout(Stdio::piped())
        .spawn()
        .expect("the server starts");
    let mut line = String::new();
    std::io::BufReader::new(child.stdout.take().expect("stdout"))
        .read_line(&mut line)
        .expect("its URL");
    let address = line
        .trim()
        .trim_start_matches("oscillate serving on http://")
        .trim_end_matches('/')
        .parse()
        .expect("an address");
    Server { child, address }
}

async fn connect(from: IpAddr, to: SocketAddr) -> std::io::Result<TcpStream> {
    let socket = TcpSocket::new_v4()?;
    socket.bind(SocketAddr::new(from, 0))?;
    let stream = socket.connect(to).await?;
    stream.set_nodelay(true)?;
    Ok(stream)
}

/// One GET on a keep-alive connection: the status and the body's length.
async fn get(
    stream: &mut TcpStream,
    host: SocketAddr,
    path: &str,
) -> std::io::Result<(u16, usize)> {
    let request = format!("GET {path} HTTP/1.1\r\nhost: {host}\r\n\r\n");
    stream.write_all(request.as_bytes()).await?;
    let mut raw = Vec::new();
    let mut buffer = [0u8; 65536];
    loop {
        let n = stream.read(&mut buffer).await?;
        if n == 0 {
            return Err(std::io::ErrorKind::UnexpectedEof.into());
        }
        raw.extend_from_slice(&buffer[..n]);
        if let Some(end) = raw.windows(4).position(|w| w == b"\r\n\r\n") {
            let head = String::from_utf8_lossy(&raw[..end]).to_lowercase();
            let status = head
                .split(' ')
                .nth(1)
                .and_then(|s| s.parse().ok())
                .unwrap_or(0);
            let length: usize = head
                .lines()
                .find_map(|l| l.strip_prefix("content-length:"))
                .and_then(|v| v.trim().parse().ok())
                .unwrap_or(0);
            while raw.len() < end + 4 + length {
                let n = stream.read(&mut buffer).await?;
                if n == 0 {
                    return Err(std::io::ErrorKind::UnexpectedEof.into());
                }
                raw.extend_from_slice(&buffer[..n]);
            }
            return Ok((status, length));
        }
    }
}

#[derive(Default)]
struct Tally {
    latencies: Vec<Duration>,
    errors: usize,
}

async fn ordinary_client(
    index: usize,
    to: SocketAddr,
    until: Instant,
    paths: Arc<Vec<String>>,
) -> Tally {
    let from = IpAddr::from([127, 0, 1, (index + 1) as u8]);
    let mut tally = Tally::default();
    let mut stream = match connect(from, to).await {
        Ok(s) => s,
        Err(_) => {
            tally.errors += 1;
            return tally;
        }
    };
    let mut i = index;
    while Instant::now() < until {
        let path = &paths[i % paths.len()];
        i += 1;
        let started = Instant::now();
        match get(&mut stream, to, path).await {
            Ok((200, _)) => tally.latencies.push(started.elapsed()),
            _ => {
                tally.errors += 1;
                match connect(from, to).await {
                    Ok(s) => stream = s,
                    Err(_) => return tally,
                }
            }
        }
    }
    tally
}

/// A class upload that takes longer than a phase to grade: 40,000 distinct
/// answers, each read and compiled (about 2.5 MB, under the 4 MiB cap).
fn class_upload() -> String {
    let mut class = String::from("student,exercise,part,answer\n");
    for i in 0..40_000 {
        class.push_str(&format!(
            "s{i:05},p3,c5,{}*exp(-t/4)*cos(sqrt(15)*t/4) + {i}*sin(t)\n",
            i + 1
        ));
    }
    serde_json::json!({"submissions": {"name": "class.csv", "text": class}, "format": "csv"})
        .to_string()
}

/// The uploading client (its own address, 127.0.0.77): posts the class,
/// waits for the status of its report (or the end of the phase) and posts
/// it again, so that grading holds one of the compute slots for the whole
/// phase, beside the ordinary clients. Returns the statuses it got; at the
/// end of the phase it goes away, which stops the grading under way.
async fn uploading_client(to: SocketAddr, until: Instant) -> Vec<u16> {
    let from = IpAddr::from([127, 0, 0, 77]);
    let body = class_upload();
    let head = format!(
        "POST /api/grade HTTP/1.1\r\nhost: {to}\r\ncontent-type: application/json\r\ncontent-length: {}\r\n\r\n",
        body.len()
    );
    let mut statuses = Vec::new();
    while Instant::now() < until {
        let Ok(mut stream) = connect(from, to).await else {
            break;
        };
        if stream.write_all(head.as_bytes()).await.is_err()
            || stream.write_all(body.as_bytes()).await.is_err()
        {
            break;
        }
        let mut buffer = [0u8; 1024];
        let remaining = until.saturating_duration_since(Instant::now());
        match tokio::time::timeout(remaining, stream.read(&mut buffer)).await {
            Ok(Ok(n)) if n > 0 => statuses.extend(
                String::from_utf8_lossy(&buffer[..n])
                    .split(' ')
                    .nth(1)
                    .and_then(|s| s.parse::<u16>().ok()),
            ),
            _ => break,
        }
    }
    statuses
}

/// The hostile client: sends its inputs one after another, as fast as the
/// server answers (a refusal comes back at once; it tries again).
async fn hostile_client(to: SocketAddr, until: Instant, start: usize) -> (usize, usize) {
    let from = IpAddr::from([127, 0, 0, 66]);
    let paths = hostile_paths();
    let (mut refused, mut answered) = (0, 0);
    let mut i = start;
    while Instant::now() < until {
        let Ok(mut stream) = connect(from, to).await else {
            break;
        };
        let remaining = until.saturating_duration_since(Instant::now());
        let path = &paths[i % paths.len()];
        i += 1;
        match tokio::time::timeout(remaining, get(&mut stream, to, path)).await {
            Ok(Ok((503, _))) => refused += 1,
            Ok(Ok(_)) => answered += 1,
            _ => {}
        }
        // A refused client backing off a little, as the Retry-After asks
        // (and so as not to spin the client's own core).
        tokio::time::sleep(Duration::from_millis(5)).await;
    }
    (refused, answered)
}

struct Figures {
    requests: usize,
    per_second: f64,
    p50: Duration,
    p99: Duration,
    max: Duration,
    errors: usize,
}

/// Who runs beside the ordinary clients in a phase.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Beside {
    Nobody,
    Hostile,
    Upload,
}

async fn phase(to: SocketAddr, beside: Beside) -> (Figures, Option<(usize, usize)>) {
    let paths = Arc::new(ordinary_paths());
    let started = Instant::now();
    let until = started + PHASE;
    let hostile = beside == Beside::Hostile;
    let hostile: Vec<_> = (0..if hostile { HOSTILE_CONNECTIONS } else { 0 })
        .map(|i| tokio::spawn(hostile_client(to, until, i)))
        .collect();
    let upload = (beside == Beside::Upload).then(|| tokio::spawn(uploading_client(to, until)));
    let clients: Vec<_> = (0..CLIENTS)
        .map(|i| tokio::spawn(ordinary_client(i, to, until, Arc::clone(&paths))))
        .collect();
    let mut all = Tally::default();
    for c in clients {
        let t = c.await.expect("client task");
        all.latencies.extend(t.latencies);
        all.errors += t.errors;
    }
    let elapsed = started.elapsed();
    let mut hostile_counts = None;
    for h in hostile {
        let (refused, answered) = h.await.expect("hostile task");
        let (r, a) = hostile_counts.unwrap_or((0, 0));
        hostile_counts = Some((r + refused, a + answered));
    }
    let hostile = hostile_counts;
    if let Some(upload) = upload {
        let statuses = upload.await.expect("upload task");
        println!(
            "class upload (40,000 distinct answers, sent again as each is answered): answered {statuses:?} within the phase, one more grading when it ended"
        );
    }
    all.latencies.sort();
    let at = |q: f64| {
        all.latencies
            .get(
                ((all.latencies.len() as f64 * q) as usize)
                    .min(all.latencies.len().saturating_sub(1)),
            )
            .copied()
            .unwrap_or_default()
    };
    (
        Figures {
            requests: all.latencies.len(),
            per_second: all.latencies.len() as f64 / elapsed.as_secs_f64(),
            p50: at(0.50),
            p99: at(0.99),
            max: all.latencies.last().copied().unwrap_or_default(),
            errors: all.errors,
        },
        hostile,
    )
}

fn print(name: &str, f: &Figures) {
    println!(
        "{name:<28} {:>7} requests  {:>8.0} req/s  p50 {:>7.2} ms  p99 {:>7.2} ms  max {:>7.2} ms  errors {}",
        f.requests,
        f.per_second,
        f.p50.as_secs_f64() * 1e3,
        f.p99.as_secs_f64() * 1e3,
        f.max.as_secs_f64() * 1e3,
        f.errors
    );
}

async fn page_weight(to: SocketAddr) -> usize {
    let mut stream = connect(IpAddr::from([127, 0, 0, 1]), to)
        .await
        .expect("connect");
    let mut total = 0;
    for path in ["/", "/assets/app.css", "/assets/app.js", "/assets/icon.svg"] {
        let (status, length) = get(&mut stream, to, path).await.expect("a response");
        assert_eq!(status, 200, "{path}");
        total += length;
    }
    total
}

fn main() {
    // A harness of its own: it takes no options.
    let server = start();
    let to = server.address;
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()
        .expect("a runtime");
    runtime.block_on(async {
        let weight = page_weight(to).await;
        println!("first visit: {weight} bytes of bodies (page, style, script, icon), nothing from elsewhere");
        // Warm up (exercises are prepared at start; this fills caches).
        let _ = tokio::time::timeout(Duration::from_secs(1), phase(to, Beside::Nobody)).await;
        let (alone, _) = phase(to, Beside::Nobody).await;
        print(&format!("{CLIENTS} clients"), &alone);
        let (beside, hostile) = phase(to, Beside::Hostile).await;
        print(&format!("{CLIENTS} clients + 1 hostile"), &beside);
        let (uploading, _) = phase(to, Beside::Upload).await;
        print(&format!("{CLIENTS} clients + 1 class upload"), &uploading);
        let (refused, answered) = hostile.unwrap_or_default();
        println!(
            "hostile client ({HOSTILE_CONNECTIONS} connections): {refused} requests refused (503), {answered} answered"
        );
        let bound = alone.p99.mul_f64(P99_FACTOR) + SLACK;
        println!(
            "bound: p99 beside the hostile client <= {P99_FACTOR} x {:.2} ms + {} ms = {:.2} ms",
            alone.p99.as_secs_f64() * 1e3,
            SLACK.as_millis(),
            bound.as_secs_f64() * 1e3
        );
        let mut failed = false;
        if alone.errors + beside.errors + uploading.errors > 0 {
            println!("FAILED: ordinary requests failed");
            failed = true;
        }
        if beside.p99 > bound {
            println!("FAILED: the hostile client raised the others' p99 past the bound");
            failed = true;
        }
        if uploading.p99 > bound {
            println!("FAILED: grading a class upload raised the others' p99 past the bound");
            failed = true;
        }
        if failed {
            std::process::exit(1);
        }
        println!("ok: zero errors, p99 within the bound");
    });
}
