//! `oscillate serve` as a real process on loopback: the API's bodies are the
//! CLI's JSON byte for byte, errors and limits, escaping of hostile input,
//! the no-script form, and the headers every response carries.

#[path = "support/server.rs"]
mod support;

use serde_json::Value as Json;
use std::process::Command;
use support::{enc, Server};

/// The CLI's stdout for `args`.
fn cli(args: &[&str]) -> String {
    let o = Command::new(env!("CARGO_BIN_EXE_oscillate"))
        .args(args)
        .output()
        .expect("the binary runs");
    String::from_utf8_lossy(&o.stdout).into_owned()
}

#[track_caller]
fn same_as_cli(server: &Server, path: &str, args: &[&str]) {
    let r = server.get(path);
    assert_eq!(r.header("content-type"), Some("application/json"), "{path}");
    assert_eq!(r.body, cli(args), "{path} against oscillate {args:?}");
}

#[test]
fn api_bodies_are_the_cli_json() {
    let s = Server::start(&[]);
    let eq = "10x'' + 5x' + 10x = 0";
    same_as_cli(&s, "/api/solve", &["solve", "--format", "json"]);
    same_as_cli(
        &s,
        &format!("/api/solve?equation={}&x0=10&v0=0", enc(eq)),
        &["solve", eq, "--x0", "10", "--v0", "0", "--format", "json"],
    );
    same_as_cli(
        &s,
        &format!(
            "/api/solve?equation={}&param=m%3D5&param=k%3D10",
            enc("m*x'' + c*x' + k*x = 0")
        ),
        &[
            "solve",
            "m*x'' + c*x' + k*x = 0",
            "--param",
            "m=5",
            "--param",
            "k=10",
            "--format",
            "json",
        ],
    );
    same_as_cli(
        &s,
        "/api/eval?expression=2t%20e%5E(-t)&at=t%3D1",
        &["eval", "2t e^(-t)", "--at", "t=1", "--format", "json"],
    );
    same_as_cli(
        &s,
        "/api/eval?expression=-t%5E2",
        &["eval", "-t^2", "--format", "json"],
    );
    same_as_cli(
        &s,
        &format!("/api/check?equation={}&x0=10&v0=0&answer=10cos(t)", enc(eq)),
        &[
            "check", eq, "--x0", "10", "--v0", "0", "--answer", "10cos(t)", "--format", "json",
        ],
    );
    same_as_cli(
        &s,
        "/api/period?length=0.5&amplitude=pi%2F4%2C%20pi%2F6",
        &[
            "period",
            "--length",
            "0.5",
            "--amplitude",
            "pi/4, pi/6",
            "--format",
            "json",
        ],
    );
}

#[test]
fn bad_input_is_a_400_with_the_cli_error() {
    let s = Server::start(&[]);
    let r = s.get("/api/eval?expression=2*sin(3t");
    assert_eq!(r.status, 400);
    assert_eq!(r.body, cli(&["eval", "2*sin(3t", "--format", "json"]));
    let v: Json = serde_json::from_str(&r.body).expect("JSON");
    assert_eq!(v["error"]["start"], 5);
    let r = s.get("/api/solve?equation=x%27%27%2Bx%5E2%3D0");
    assert_eq!(r.status, 400);
    assert!(r.body.contains("nonlinear"), "{}", r.body);
    let r = s.get("/api/check?exercise=p3&part=nope&answer=1");
    assert_eq!(r.status, 404);
    assert!(r.body.contains("its parts are c0"), "{}", r.body);
    let r = s.get("/api/plot?kind=spiral");
    assert_eq!(r.status, 400);
    assert_eq!(s.get("/no/such/page").status, 404);
}

#[test]
fn plots_are_the_cli_svg() {
    let s = Server::start(&[]);
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("p3.svg");
    let eq = "10x'' + c*x' + 10x = 0";
    Command::new(env!("CARGO_BIN_EXE_oscillate"))
        .args([
            "plot", eq, "--x0", "10", "--v0", "0", "--vary", "c=0,5,20", "--out",
        ])
        .arg(&out)
        .output()
        .expect("plot runs");
    let expected = std::fs::read_to_string(&out).expect("the SVG");
    let r = s.get(&format!(
        "/api/plot?equation={}&x0=10&v0=0&vary=c%3D0%2C5%2C20",
        enc(eq)
    ));
    assert_eq!(r.status, 200);
    assert_eq!(r.header("content-type"), Some("image/svg+xml"));
    assert_eq!(
        r.header("content-security-policy"),
        Some("default-src 'none'; style-src 'unsafe-inline'")
    );
    assert_eq!(r.body, expected);
    assert!(s
        .get("/api/plot?kind=period&length=0.5")
        .body
        .starts_with("<svg"));
    assert!(s
        .get("/api/plot?kind=pendulum&length=1&amplitude=2.5")
        .body
        .starts_with("<svg"));
}

#[test]
fn grade_reports_are_the_cli_reports() {
    let s = Server::start(&[]);
    let class = std::fs::read_to_string("tests/data/answers/p3.csv").expect("class");
    let body = |format: &str| {
        serde_json::json!({"submissions": {"name": "p3.csv", "text": class}, "format": format})
            .to_string()
    };
    for format in ["csv", "json", "gradebook"] {
        let r = s.post_json("/api/grade", &body(format));
        assert_eq!(r.status, 200, "{}", r.body);
        let expected = cli(&[
            "grade",
            "--submissions",
            "tests/data/answers/p3.csv",
            "--format",
            format,
        ]);
        assert_eq!(r.body, expected, "format {format}");
    }
    // A policy for the run, as `grade --feedback`.
    let verdict = serde_json::json!({"submissions": {"name": "p3.csv", "text": class}, "format": "csv", "feedback": "verdict"});
    let r = s.post_json("/api/grade", &verdict.to_string());
    assert_eq!(
        r.body,
        cli(&[
            "grade",
            "--submissions",
            "tests/data/answers/p3.csv",
            "--format",
            "csv",
            "--feedback",
            "verdict"
        ])
    );
    // Uploaded exercise files are used instead of the built-in ones.
    let p3 = std::fs::read_to_string("exercises/p3.toml").expect("p3");
    let upload = serde_json::json!({
        "exercises": [{"name": "p3.toml", "text": p3}],
        "submissions": {"name": "p3.csv", "text": class},
    });
    let r = s.post_json("/fragment/grade", &upload.to_string());
    assert_eq!(r.status, 200);
    assert!(
        r.body.contains("<table class=\"report sortable\""),
        "{}",
        r.body
    );
    assert!(r.body.contains("data-download=\"csv\""));
    // A broken exercise file is a 400-style error in the fragment, not a crash.
    let bad = serde_json::json!({
        "exercises": [{"name": "bad.toml", "text": "id = \"x\"\ntitel = 1\n"}],
        "submissions": {"name": "p3.csv", "text": class},
    });
    let r = s.post_json("/fragment/grade", &bad.to_string());
    assert!(r.body.contains("unknown key `titel`"), "{}", r.body);
    // Not JSON, and too large.
    assert_eq!(s.post_json("/api/grade", "{").status, 400);
    let huge = "x".repeat(5 << 20);
    let r = s.post_json("/api/grade", &huge);
    assert_eq!(r.status, 413);
    assert!(
        r.body.contains("larger than the 4 MiB this server accepts; grade a class this large with the command (oscillate grade"),
        "{}",
        r.body
    );
}

#[test]
fn a_class_that_outlives_the_grade_time_is_stopped_with_a_413_that_says_what_to_do() {
    let s = Server::start(&["--grade-seconds", "1"]);
    // 40,000 distinct answers, each read and compiled: many seconds of one
    // thread, far past the second this server gives an upload.
    let mut class = String::from("student,exercise,part,answer\n");
    for i in 0..40_000 {
        class.push_str(&format!(
            "s{i:05},p3,c5,{}*exp(-t/4)*cos(sqrt(15)*t/4) + {i}*sin(t)\n",
            i + 1
        ));
    }
    let body =
        serde_json::json!({"submissions": {"name": "big.csv", "text": class}, "format": "csv"});
    let started = std::time::Instant::now();
    let r = s.post_json("/api/grade", &body.to_string());
    assert_eq!(r.status, 413, "{}", r.body);
    assert_eq!(r.header("retry-after"), None);
    let v: Json = serde_json::from_str(&r.body).expect("JSON");
    assert_eq!(
        v["error"]["message"],
        "grading this class takes longer than the 1 s this server gives one upload, so it was stopped; grade a class this large with the command, which has no time limit (oscillate grade --exercises DIR --submissions FILE), or upload it in smaller parts"
    );
    assert!(started.elapsed() < std::time::Duration::from_secs(8));
    // Grading stopped and gave its slot back: the same client is served
    // again within moments, a small class included. Left running, the class
    // would hold the client's one slot for the half minute it takes to grade,
    // and these would be refused (503) all along. (A loaded machine may take
    // a moment to end the answers being read, hence the few tries.)
    let stopped = std::time::Instant::now();
    let r = loop {
        let r = s.get("/api/eval?expression=2t%20e%5E(-t)&at=t%3D1");
        if r.status != 503 || stopped.elapsed() > std::time::Duration::from_secs(10) {
            break r;
        }
    };
    assert_eq!(r.status, 200, "{}", r.body);
    let small = std::fs::read_to_string("tests/data/answers/p3.csv").expect("class");
    let body =
        serde_json::json!({"submissions": {"name": "p3.csv", "text": small}, "format": "csv"});
    let r = s.post_json("/api/grade", &body.to_string());
    assert_eq!(r.status, 200, "{}", r.body);
}

#[test]
fn the_exercise_list_shows_no_references() {
    let s = Server::start(&[]);
    let r = s.get("/api/exercises");
    let v: Json = serde_json::from_str(&r.body).expect("JSON");
    let p3 = v
        .as_array()
        .and_then(|a| a.iter().find(|e| e["id"] == "p3"))
        .expect("p3");
    assert_eq!(p3["parts"][0]["prompt"], "x(t) for c = 0");
    // No equations, initial values or answers: only statements and prompts.
    for key in ["equation", "x0", "answer", "params", "tolerance"] {
        assert!(!r.body.contains(&format!("\"{key}\"")), "{key} leaked");
    }
}

#[test]
fn every_response_carries_the_security_headers() {
    let s = Server::start(&[]);
    for path in [
        "/",
        "/practice",
        "/pendulum",
        "/grade",
        "/api/solve",
        "/assets/app.js",
        "/nope",
    ] {
        let r = s.get(path);
        let csp = r.header("content-security-policy").unwrap_or("");
        assert!(
            csp.contains("default-src 'none'") && csp.contains("script-src 'self'"),
            "{path}: {csp}"
        );
        assert!(!csp.contains("unsafe-inline"), "{path}");
        assert_eq!(
            r.header("x-content-type-options"),
            Some("nosniff"),
            "{path}"
        );
        assert_eq!(r.header("x-frame-options"), Some("DENY"), "{path}");
    }
    let long = format!("/api/eval?expression={}", "t".repeat(60_000));
    assert_eq!(s.get(&long).status, 414);
}

/// The page holds no inline script or style and fetches nothing from
/// elsewhere, so it works offline under its policy.
#[test]
fn the_page_is_self_contained() {
    let s = Server::start(&[]);
    for path in [
        "/",
        "/practice",
        "/pendulum",
        "/grade",
        "/?equation=x%27%27%2Bx%3D0&x0=1&v0=0",
    ] {
        let page = s.get(path).body;
        assert!(!page.contains("<script>"), "{path}");
        assert!(!page.contains(" style=\""), "{path}");
        assert!(
            !page.contains("http://") && !page.contains("https://"),
            "{path}"
        );
        assert!(page.contains(&format!(
            "<script src=\"/assets/app.js?v={}\" defer></script>",
            env!("CARGO_PKG_VERSION")
        )));
    }
}

#[test]
fn the_solve_form_works_without_script() {
    let s = Server::start(&[]);
    let page = s
        .get("/?equation=5x%27%27+%2B+20x%27+%2B+10x+%3D+0&x0=2&v0=0")
        .body;
    assert!(page.contains("<span class=\"regime overdamped\" id=\"regime\">overdamped</span>"));
    assert!(
        page.contains("<msqrt><mn>2</mn></msqrt>"),
        "roots as MathML"
    );
    assert!(page.contains("<ol class=\"steps\" id=\"steps\">"));
    assert!(page.contains("<img id=\"plot\" src=\"/api/plot?equation="));
    // The state is in the URL: the link reproduces the result.
    assert!(page
        .contains("<a href=\"/?equation=5x%27%27+%2B+20x%27+%2B+10x+%3D+0&amp;x0=2&amp;v0=0\">"));
    // Practice and Pendulum too.
    let page = s.get("/practice?exercise=p3&part=c5&answer=10cos(t)").body;
    assert!(page.contains("class=\"verdict wrong\""));
    assert!(
        page.contains("the damping term c·x&#39; was ignored"),
        "{page}"
    );
    let page = s.get("/pendulum?length=0.5&amplitude=pi%2F4").body;
    assert!(page.contains("<table class=\"periods\""));
}

const PROBES: [&str; 4] = [
    "<script>alert(1)</script>",
    "\"onmouseover=alert(1) x=\"",
    "javascript:alert(1)",
    "<svg onload=alert(1)>",
];

/// What a probe must never become in HTML: a tag or an attribute.
#[track_caller]
fn inert(html: &str, context: &str) {
    for bad in [
        "<script>alert",
        "\"onmouseover=",
        "<svg onload",
        "href=\"javascript:",
        "src=\"javascript:",
    ] {
        assert!(!html.contains(bad), "{context}: `{bad}` in {html}");
    }
}

#[test]
fn hostile_input_stays_text() {
    let s = Server::start(&[]);
    for probe in PROBES {
        let e = enc(probe);
        for path in [
            format!("/?equation={e}&x0={e}&v0={e}&param={e}&vary={e}&until={e}"),
            format!("/?equation=x%27%27%2Bx%3D0&x0=1&v0=0&param=c%3D{e}"),
            format!("/fragment/solve?equation={e}"),
            format!("/fragment/reading?mode=equation&text={e}"),
            format!("/fragment/reading?mode=answer&text={e}"),
            format!("/practice?exercise=p3&part=c5&answer={e}&student={e}"),
            format!("/practice?exercise={e}&part={e}"),
            format!("/fragment/practice?exercise=p3&part=c5&answer={e}"),
            format!("/pendulum?length={e}&amplitude={e}&g={e}"),
        ] {
            let r = s.get(&path);
            inert(&r.body, &path);
        }
        // Errors in JSON carry the text as JSON strings, never markup that
        // a browser would run: the type is JSON and sniffing is off.
        let r = s.get(&format!("/api/eval?expression={e}"));
        assert_eq!(r.header("content-type"), Some("application/json"));
        // SVG labels: a probe cannot reach the plot (names are checked), and
        // what does reach it is escaped.
        let r = s.get(&format!(
            "/api/plot?equation=x%27%27%2Bx%3D0&x0=1&v0=0&vary={e}"
        ));
        if r.status == 200 {
            assert!(
                !r.body.contains("<script") && !r.body.contains("onload"),
                "{}",
                r.body
            );
        } else {
            assert_eq!(r.header("content-type"), Some("application/json"));
        }
    }
    // A grade upload whose student names and answers are probes.
    let class = format!(
        "student,exercise,part,answer\n\"{}\",p3,c5,\"{}\"\n",
        PROBES[0],
        PROBES[1].replace('"', "\"\"")
    );
    let body = serde_json::json!({"submissions": {"name": "c.csv", "text": class}}).to_string();
    let r = s.post_json("/fragment/grade", &body);
    assert!(
        r.body.contains("&lt;script&gt;alert(1)&lt;/script&gt;"),
        "{}",
        r.body
    );
    inert(&r.body, "grade");
}

/// Initial values typed after the equation reach the API as they reach the CLI:
/// `/api/solve` gives the CLI's JSON for the flags, `/api/check` its verdict, and
/// `/api/plot` the figure the fields give.
#[test]
fn initial_values_typed_after_the_equation_through_the_api() {
    let s = Server::start(&[]);
    let typed = enc("10x'' + 5x' + 10x = 0, x(0) = 10, x'(0) = 0");
    same_as_cli(
        &s,
        &format!("/api/solve?equation={typed}"),
        &[
            "solve",
            "10x'' + 5x' + 10x = 0",
            "--x0",
            "10",
            "--v0",
            "0",
            "--format",
            "json",
        ],
    );
    let plain = enc("10x'' + 5x' + 10x = 0");
    let by_text = s.get(&format!("/api/plot?equation={typed}"));
    let by_fields = s.get(&format!("/api/plot?equation={plain}&x0=10&v0=0"));
    assert_eq!(by_text.status, 200, "{}", by_text.body);
    assert_eq!(by_text.body, by_fields.body);
    let r = s.get(&format!("/api/plot?equation={plain}"));
    assert_eq!(r.status, 400, "{}", r.body);
    assert!(r.body.contains("give both initial values"), "{}", r.body);
    let r = s.get(&format!(
        "/api/check?equation={}&answer={}",
        enc("x'' + x = 0, x(0) = 1, x'(0) = 0"),
        enc("cos(t)")
    ));
    assert_eq!(r.status, 200, "{}", r.body);
    let v: Json = serde_json::from_str(&r.body).unwrap();
    assert_eq!(v["correct"], true, "{}", r.body);
}

#[test]
fn the_api_grades_one_student_as_the_command_does_in_either_unicode_form() {
    // `grade --student` puts the id in NFC; the API must too, or José typed
    // with a combining accent is graded against other numbers than the
    // command (and the sheet) give him.
    let s = Server::start(&["--exercises", "exercises/homework"]);
    let (nfc, nfd) = ("Jos\u{e9}", "Jose\u{301}");
    let class = "exercise,part,answer\nhw-p6,a,1\n";
    let body = |student: &str| {
        serde_json::json!({
            "submissions": {"name": "answers.csv", "text": class},
            "format": "json",
            "student": student,
        })
        .to_string()
    };
    let a = s.post_json("/api/grade", &body(nfc));
    let b = s.post_json("/api/grade", &body(nfd));
    assert_eq!(a.status, 200, "{}", a.body);
    assert_eq!(a.body, b.body);
    assert!(a.body.contains(nfc));
}
