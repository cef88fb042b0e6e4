//! End-to-end tests of the page in headless Chromium, driven through
//! WebDriver (chromedriver) against `oscillate serve` on loopback.
//!
//! A separate test target with `test = false`: plain `cargo test` (the
//! README's command, on a machine with only Rust) does not build or run it;
//! `.ci/run` installs Debian's `chromium` and `chromium-driver` and runs
//! `cargo test --test browser`. Here a missing browser is a failure, never
//! a skip. The WebDriver client is a few JSON calls over the std HTTP client
//! of `support/server.rs`, so the target needs no crates beyond the
//! project's own.
//!
//! Screenshots (desktop and phone widths) are written to
//! `target/screenshots/`; the README shows copies of two of them, committed
//! in `tests/screenshots/`.

#[path = "support/server.rs"]
mod support;

use serde_json::{json, Value};
use std::net::TcpListener;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};
use support::{http, Server};

const CHROMIUM: &str = "/usr/bin/chromium";
const CHROMEDRIVER: &str = "/usr/bin/chromedriver";
/// How long a condition on the page may take to become true.
const WAIT: Duration = Duration::from_secs(15);

fn free_port() -> u16 {
    TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .map(|a| a.port())
        .expect("a free port")
}

/// chromedriver and one browser session; both end when dropped.
struct Browser {
    driver: Child,
    address: String,
    session: String,
    _profile: tempfile::TempDir,
}

impl Browser {
    fn start() -> Browser {
        for program in [CHROMIUM, CHROMEDRIVER] {
            assert!(
                Path::new(program).exists(),
                "{program} is missing: install Debian's chromium and chromium-driver (.ci/run does)"
            );
        }
        let port = free_port();
        let driver = Command::new(CHROMEDRIVER)
            .arg(format!("--port={port}"))
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("chromedriver starts");
        let address = format!("127.0.0.1:{port}");
        let started = Instant::now();
        while std::net::TcpStream::connect(&address).is_err() {
            assert!(started.elapsed() < WAIT, "chromedriver did not start");
            std::thread::sleep(Duration::from_millis(50));
        }
        let profile = tempfile::tempdir().expect("a profile directory");
        // As root, Chromium needs --no-sandbox; the network flags stop it
        // from reaching for Google's hosts, which this machine refuses.
        let args = vec![
            "--headless".to_string(),
            "--no-sandbox".to_string(),
            "--disable-gpu".to_string(),
            "--disable-background-networking".to_string(),
            "--disable-component-update".to_string(),
            "--disable-sync".to_string(),
            "--no-first-run".to_string(),
            "--disable-quic".to_string(),
            "--disable-dev-shm-usage".to_string(),
            format!("--user-data-dir={}", profile.path().display()),
        ];
        let capabilities = json!({"capabilities": {"alwaysMatch": {
            "browserName": "chrome",
            "goog:chromeOptions": {"binary": CHROMIUM, "args": args},
        }}});
        let mut browser = Browser {
            driver,
            address,
            session: String::new(),
            _profile: profile,
        };
        let created = browser.call("POST", "/session", Some(capabilities));
        browser.session = created["sessionId"]
            .as_str()
            .unwrap_or_else(|| panic!("no session: {created}"))
            .to_string();
        browser
    }

    /// One WebDriver command; returns its `value`.
    fn call(&self, method: &str, path: &str, body: Option<Value>) -> Value {
        let body = body.map(|b| b.to_string()).unwrap_or_default();
        let content_type = (method == "POST").then_some("application/json");
        let r = http(&self.address, method, path, content_type, &body);
        let v: Value = serde_json::from_str(&r.body)
            .unwrap_or_else(|e| panic!("{method} {path}: not JSON ({e}): {}", r.body));
        if r.status != 200 {
            panic!("{method} {path} failed ({}): {}", r.status, v["value"]);
        }
        v["value"].clone()
    }

    fn session_call(&self, method: &str, path: &str, body: Option<Value>) -> Value {
        self.call(method, &format!("/session/{}{path}", self.session), body)
    }

    fn goto(&self, url: &str) {
        self.session_call("POST", "/url", Some(json!({ "url": url })));
    }

    fn size(&self, width: u32, height: u32) {
        self.session_call(
            "POST",
            "/window/rect",
            Some(json!({"width": width, "height": height})),
        );
    }

    fn element(&self, css: &str) -> String {
        let v = self.session_call(
            "POST",
            "/element",
            Some(json!({"using": "css selector", "value": css})),
        );
        v.as_object()
            .and_then(|o| o.values().next())
            .and_then(Value::as_str)
            .unwrap_or_else(|| panic!("no element {css}"))
            .to_string()
    }

    fn clear(&self, css: &str) {
        let e = self.element(css);
        self.session_call("POST", &format!("/element/{e}/clear"), Some(json!({})));
    }

    fn type_into(&self, css: &str, text: &str) {
        let e = self.element(css);
        self.session_call(
            "POST",
            &format!("/element/{e}/value"),
            Some(json!({ "text": text })),
        );
    }

    fn click(&self, css: &str) {
        let e = self.element(css);
        self.session_call("POST", &format!("/element/{e}/click"), Some(json!({})));
    }

    /// Clicks `css` once it has stayed in one place for half a second.
    /// WebDriver clicks at the point where the element was when the command
    /// arrived; live readings arriving just then push a form's button down and
    /// the click lands beside it (three times in CI, the page showing the
    /// filled form and no result). A person clicks what they see settled.
    #[track_caller]
    fn click_when_still(&self, css: &str) {
        let script = format!(
            "const r = document.querySelector({})?.getBoundingClientRect(); \
             return r ? [r.x, r.y, r.width, r.height].join(',') : null;",
            json!(css)
        );
        let started = Instant::now();
        let mut last = Value::Null;
        let mut same = 0;
        while same < 5 {
            let now = self.run(&script);
            same = if !now.is_null() && now == last {
                same + 1
            } else {
                0
            };
            last = now;
            assert!(
                started.elapsed() < WAIT,
                "{css} did not stop moving (last at {last})"
            );
            std::thread::sleep(Duration::from_millis(100));
        }
        self.click(css);
    }

    fn run(&self, script: &str) -> Value {
        self.session_call(
            "POST",
            "/execute/sync",
            Some(json!({"script": script, "args": []})),
        )
    }

    fn run_async(&self, script: &str) -> Value {
        self.session_call(
            "POST",
            "/execute/async",
            Some(json!({"script": script, "args": []})),
        )
    }

    /// Waits until `script` (an expression) is truthy; returns its value.
    #[track_caller]
    fn wait_for(&self, what: &str, script: &str) -> Value {
        let started = Instant::now();
        loop {
            let v = self.run(&format!("return ({script}) || null;"));
            if !v.is_null() && v != json!(false) {
                return v;
            }
            if started.elapsed() >= WAIT {
                // What the page showed instead, so that a failure in CI says
                // more than that something did not appear.
                let page = self
                    .run("return location.href + '\\n' + document.body.innerText.slice(0, 1500);");
                panic!(
                    "timed out waiting for {what}; the page:\n{}",
                    page.as_str().unwrap_or_default()
                );
            }
            std::thread::sleep(Duration::from_millis(100));
        }
    }

    fn text(&self, css: &str) -> String {
        self.run(&format!(
            "const e = document.querySelector({}); return e ? e.textContent : null;",
            json!(css)
        ))
        .as_str()
        .unwrap_or_default()
        .to_string()
    }

    /// A screenshot of the viewport into `target/screenshots/NAME.png`.
    fn screenshot(&self, name: &str) -> PathBuf {
        let data = self.session_call("GET", "/screenshot", None);
        let png = base64_decode(data.as_str().expect("base64"));
        assert!(png.starts_with(b"\x89PNG"), "not a PNG");
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/screenshots");
        std::fs::create_dir_all(&dir).expect("screenshot directory");
        let path = dir.join(format!("{name}.png"));
        std::fs::write(&path, png).expect("screenshot written");
        path
    }
}

impl Drop for Browser {
    fn drop(&mut self) {
        if !self.session.is_empty() {
            let _ = http(
                &self.address,
                "DELETE",
                &format!("/session/{}", self.session),
                None,
                "",
            );
        }
        let _ = self.driver.kill();
        let _ = self.driver.wait();
    }
}

fn base64_decode(text: &str) -> Vec<u8> {
    let value = |c: u8| -> Option<u32> {
        Some(match c {
            b'A'..=b'Z' => c - b'A',
            b'a'..=b'z' => c - b'a' + 26,
            b'0'..=b'9' => c - b'0' + 52,
            b'+' => 62,
            b'/' => 63,
            _ => return None,
        } as u32)
    };
    let mut out = Vec::with_capacity(text.len() * 3 / 4);
    let mut buffer = 0u32;
    let mut bits = 0;
    for c in text.bytes().filter_map(value) {
        buffer = (buffer << 6) | c;
        bits += 6;
        if bits >= 8 {
            bits -= 8;
            out.push((buffer >> bits) as u8);
        }
    }
    out
}

/// Everything in one session (starting Chromium is the slow part): each
/// block is one behaviour the issue names.
#[test]
fn the_page_in_a_browser() {
    let server = Server::start(&[]);
    let base = server.base();
    let b = Browser::start();
    b.size(1280, 2400);

    // Typing an equation shows the live reading, as MathML.
    b.goto(&format!("{base}/"));
    b.clear("#equation");
    b.type_into("#equation", "x'' + 4x' + 2x = 0");
    b.wait_for(
        "the live reading",
        "document.querySelector('#equation-reading math')",
    );
    let reading = b.text("#equation-reading");
    assert!(reading.contains("Read as"), "{reading}");
    // A malformed equation marks the input and shows the caret under the
    // unclosed bracket.
    b.clear("#equation");
    b.type_into("#equation", "x'' + 4(x' + 2x = 0");
    let caret = b.wait_for(
        "the caret",
        "document.querySelector('#equation-reading .diag.err')?.textContent",
    );
    let caret = caret.as_str().unwrap_or_default();
    assert!(caret.contains("missing `)`"), "{caret}");
    assert!(caret.contains("\n  |        ^"), "{caret}");
    assert_eq!(
        b.run("return document.querySelector('#equation').getAttribute('aria-invalid');"),
        json!("true")
    );

    // The section's overdamped example: roots, regime and steps as MathML,
    // and the plot.
    b.clear("#equation");
    b.type_into("#equation", "5x'' + 20x' + 10x = 0");
    b.clear("#x0");
    b.type_into("#x0", "2");
    b.clear("#v0");
    b.type_into("#v0", "0");
    // The live readings of the three fields arrive after their debounce and
    // push the button down; click once the last has, as a person does after
    // seeing it (a click during that shift was lost twice in CI, the page
    // showing the filled form and no result).
    b.wait_for(
        "the reading of x'(0)",
        "document.querySelector('#v0-reading math')",
    );
    b.click_when_still("#solve-form button[type=submit]");
    b.wait_for("the regime", "document.querySelector('#regime')");
    assert_eq!(b.text("#regime"), "overdamped");
    let roots = b.run("return document.querySelectorAll('ul.roots li math').length;");
    assert_eq!(roots, json!(2));
    assert_eq!(
        b.run("return document.querySelector('ul.roots li math msqrt')?.textContent;"),
        json!("2")
    );
    let steps = b.run("return document.querySelectorAll('#steps li').length;");
    assert!(steps.as_u64().unwrap_or(0) >= 6, "{steps}");
    assert!(b
        .run("return document.querySelector('dd.closed math') !== null;")
        .as_bool()
        .unwrap_or(false));
    b.wait_for(
        "the plot to load",
        "document.querySelector('#plot')?.complete && document.querySelector('#plot').naturalWidth > 0",
    );
    // MathML is laid out as mathematics (Chromium's MathML Core), not as
    // inline text: a fraction is taller than a line of text.
    let tall = b.run("const f = document.querySelector('dd.closed math'); return f.getBoundingClientRect().height;");
    assert!(tall.as_f64().unwrap_or(0.0) > 10.0, "{tall}");
    // The state is in the URL.
    let url = b.run("return location.search;");
    assert!(url.as_str().unwrap_or("").contains("equation=5x"), "{url}");
    b.screenshot("solve-desktop");
    b.size(390, 2400);
    b.screenshot("solve-phone");
    // On a phone the page does not scroll sideways.
    let overflow = b.run("return document.documentElement.scrollWidth <= window.innerWidth + 1;");
    assert_eq!(overflow, json!(true));
    b.size(1280, 2400);

    // The Model field goes with the form when the script sends it: the
    // linearised pendulum's derivation replaces the spring's in place, and
    // the URL keeps the choice.
    b.clear("#equation");
    b.type_into("#equation", "x'' + 9.8*x = 0");
    b.wait_for(
        "the new equation's reading",
        "document.querySelector('#equation-reading')?.textContent.includes('9.8')",
    );
    b.run("const m = document.querySelector('#model'); m.value = 'pendulum'; m.dispatchEvent(new Event('change')); return m.value;");
    b.click_when_still("#solve-form button[type=submit]");
    let steps = b.wait_for(
        "the pendulum's steps",
        "(document.querySelector('#steps')?.textContent || '').includes('(8.5.18)') && document.querySelector('#steps').textContent",
    );
    assert!(
        !steps.as_str().unwrap_or("").contains("(8.5.24)"),
        "{steps}"
    );
    let url = b.run("return location.search;");
    assert!(
        url.as_str().unwrap_or("").contains("model=pendulum"),
        "{url}"
    );

    // Practice: a wrong answer to a Problem 3 part gets the damping-ignored
    // feedback; a malformed one shows the caret.
    b.goto(&format!("{base}/practice?exercise=p3&part=c5"));
    b.type_into("#answer", "10cos(t)");
    b.wait_for(
        "the answer's reading",
        "document.querySelector('#answer-reading math')",
    );
    b.click_when_still("#practice-form button[type=submit]");
    b.wait_for("the verdict", "document.querySelector('#verdict')");
    assert!(b.text("#verdict").contains("wrong"));
    let feedback = b.text("#feedback");
    assert!(
        feedback.contains("damping term c·x' was ignored"),
        "{feedback}"
    );
    b.screenshot("practice-desktop");
    b.clear("#answer");
    b.type_into("#answer", "10cos(t");
    let caret = b.wait_for(
        "the answer's caret",
        "document.querySelector('#answer-reading .diag.err')?.textContent",
    );
    assert!(caret.as_str().unwrap_or("").contains('^'), "{caret}");
    b.size(390, 1600);
    b.screenshot("practice-phone");
    b.size(1280, 2400);

    // An XSS probe stays text: in the equation, in a practice answer, and
    // in the URL the page is loaded from.
    let probe =
        "<img src=x onerror=\"document.title='pwned'\"><script>document.title='pwned'</script>";
    b.goto(&format!("{base}/"));
    b.clear("#equation");
    b.type_into("#equation", probe);
    b.wait_for(
        "the probe's diagnostic",
        "document.querySelector('#equation-reading .diag')",
    );
    b.click_when_still("#solve-form button[type=submit]");
    b.wait_for(
        "the probe's error",
        "document.querySelector('#result .error')",
    );
    b.goto(&format!(
        "{base}/?equation={}&x0={}&v0=0",
        support::enc(probe),
        support::enc("\"onmouseover=\"document.title='pwned'")
    ));
    std::thread::sleep(Duration::from_millis(300));
    assert_ne!(b.run("return document.title;"), json!("pwned"));
    assert_eq!(
        b.run("return document.querySelectorAll('img[src=x], main script').length;"),
        json!(0)
    );
    // The error names whichever input it read first, the probe shown as
    // the characters typed.
    let shown = b.text("#result");
    assert!(
        shown.contains("<img src=x") || shown.contains("\"onmouseover=\"document.title"),
        "the probe is shown as text: {shown}"
    );

    // Pendulum: the table and both plots.
    b.goto(&format!("{base}/pendulum"));
    b.click_when_still("#pendulum-form button[type=submit]");
    b.wait_for("the periods", "document.querySelector('#periods')");
    assert_eq!(
        b.run("return document.querySelectorAll('#periods tbody tr').length;"),
        json!(4)
    );
    b.wait_for(
        "both pendulum plots",
        "['#period-plot', '#pendulum-plot'].every(s => document.querySelector(s)?.naturalWidth > 0)",
    );
    b.screenshot("pendulum-desktop");

    // Grade: upload a class, see the table, sort it, and download.
    let class = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/answers/p3.csv");
    let p3 = Path::new(env!("CARGO_MANIFEST_DIR")).join("exercises/p3.toml");
    b.goto(&format!("{base}/grade"));
    b.type_into("#exercise-files", &p3.display().to_string());
    b.type_into("#submissions-file", &class.display().to_string());
    b.click_when_still("#grade-form button[type=submit]");
    b.wait_for("the report", "document.querySelector('#report tbody tr')");
    let summary = b.text("#class-summary");
    assert!(summary.contains("students"), "{summary}");
    b.click("#report th:nth-child(4) button");
    assert_eq!(
        b.run(
            "return document.querySelector('#report th:nth-child(4)').getAttribute('aria-sort');"
        ),
        json!("ascending")
    );
    let first = b.run(
        "return Number(document.querySelector('#report tbody tr td:nth-child(4)').textContent);",
    );
    assert_eq!(first, json!(0));
    assert_eq!(
        b.run("return document.querySelectorAll('#downloads button').length;"),
        json!(3)
    );
    let csv = b.run_async(
        "const done = arguments[arguments.length - 1];\
         fetch('/api/grade', {method: 'POST', headers: {'content-type': 'application/json'},\
           body: JSON.stringify({...gradeRequest, format: 'csv'})}).then(r => r.text()).then(done);",
    );
    assert!(
        csv.as_str()
            .unwrap_or("")
            .starts_with("student,exercise,part,score"),
        "{csv}"
    );
    let gradebook = b.run_async(
        "const done = arguments[arguments.length - 1];\
         fetch('/api/grade', {method: 'POST', headers: {'content-type': 'application/json'},\
           body: JSON.stringify({...gradeRequest, format: 'gradebook'})}).then(r => r.text()).then(done);",
    );
    assert!(
        gradebook
            .as_str()
            .unwrap_or("")
            .starts_with("Student,ID,SIS User ID"),
        "{gradebook}"
    );
    b.click("#downloads button[data-download=csv]");
    b.screenshot("grade-desktop");
    b.size(390, 1600);
    b.screenshot("grade-phone");
}
