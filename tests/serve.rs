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

/// One student's grading checks the file as `grade --student` does: a file
/// naming several students is a class's and is refused (400, the command's
/// message, not everyone's answers under one name); one other name is a
/// warning in the report; the student's own name, or none, grades quietly.
#[test]
fn one_students_grading_refuses_a_classs_file_as_the_command_does() {
    let s = Server::start(&["--exercises", "exercises/homework"]);
    let body = |class: &str| {
        serde_json::json!({
            "submissions": {"name": "answers.csv", "text": class},
            "format": "json",
            "student": "s001",
        })
        .to_string()
    };
    let class = "student,exercise,part,answer\ns001,hw-p6,a,1\ns002,hw-p6,a,1\ns003,hw-p6,a,2\n";
    let r = s.post_json("/api/grade", &body(class));
    assert_eq!(r.status, 400, "{}", r.body);
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("answers.csv");
    std::fs::write(&file, class).unwrap();
    let command = std::process::Command::new(env!("CARGO_BIN_EXE_oscillate"))
        .args([
            "grade",
            "--exercises",
            "exercises/homework",
            "--student",
            "s001",
        ])
        .arg("--submissions")
        .arg(&file)
        .output()
        .unwrap();
    assert_eq!(command.status.code(), Some(2));
    let message = String::from_utf8(command.stderr).unwrap();
    let message = message.trim_start_matches("error: ").trim_end();
    let message = message.replace(&file.display().to_string(), "answers.csv");
    assert!(
        message.contains("names 3 students (`s001`, `s002`, `s003`)"),
        "{message}"
    );
    let v: Json = serde_json::from_str(&r.body).unwrap();
    assert_eq!(v["error"]["message"], message.as_str(), "{}", r.body);

    let other = s.post_json(
        "/api/grade",
        &body("student,exercise,part,answer\nSam,hw-p6,a,1\n"),
    );
    assert_eq!(other.status, 200, "{}", other.body);
    let v: Json = serde_json::from_str(&other.body).unwrap();
    assert!(
        v["warnings"][0].as_str().is_some_and(
            |w| w.contains("names `Sam`, but the file is graded as one student's, `s001`'s")
        ),
        "{}",
        other.body
    );
    let own = s.post_json(
        "/api/grade",
        &body("student,exercise,part,answer\ns001,hw-p6,a,1\n"),
    );
    assert_eq!(own.status, 200, "{}", own.body);
    assert!(serde_json::from_str::<Json>(&own.body)
        .unwrap()
        .get("warnings")
        .is_none());
}

/// `model` is `solve --model` through the API and the page: the CLI's JSON
/// for the same name, its refusals as 400s, and an unknown name a 400 that
/// lists the models; the page's Model field keeps the choice in the link.
#[test]
fn the_model_reaches_the_api_and_the_page_as_solve_model() {
    let s = Server::start(&[]);
    let eq = "x'' + 9.8*x = 0";
    for model in ["pendulum", "spring"] {
        same_as_cli(
            &s,
            &format!("/api/solve?equation={}&x0=0.1&v0=0&model={model}", enc(eq)),
            &[
                "solve", eq, "--x0", "0.1", "--v0", "0", "--model", model, "--format", "json",
            ],
        );
    }
    let pendulum = s.get(&format!("/api/solve?equation={}&model=pendulum", enc(eq)));
    assert_ne!(
        pendulum.body,
        s.get(&format!("/api/solve?equation={}", enc(eq))).body
    );
    let damped = "x'' + x' + 9.8*x = 0";
    let r = s.get(&format!(
        "/api/solve?equation={}&model=pendulum",
        enc(damped)
    ));
    assert_eq!(r.status, 400);
    assert_eq!(
        r.body,
        cli(&["solve", damped, "--model", "pendulum", "--format", "json"])
    );
    let r = s.get(&format!("/api/solve?equation={}&model=pendulm", enc(eq)));
    assert_eq!(r.status, 400);
    let v: Json = serde_json::from_str(&r.body).expect("JSON");
    assert_eq!(
        v["error"]["message"],
        "unknown model `pendulm`: use spring or pendulum"
    );
    // The page: the field offers both names, the query's is selected, the
    // derivation is the pendulum's and the links keep the model.
    let page = s
        .get(&format!(
            "/?equation={}&x0=0.1&v0=0&model=pendulum",
            enc(eq)
        ))
        .body;
    assert!(
        page.contains("<select id=\"model\" name=\"model\""),
        "{page}"
    );
    assert!(page.contains("<option value=\"spring\">"), "{page}");
    assert!(
        page.contains("<option value=\"pendulum\" selected>"),
        "{page}"
    );
    assert!(
        page.contains("(8.5.18)"),
        "the pendulum's solution is cited"
    );
    assert!(!page.contains("(8.5.24)"), "not the spring's equation");
    assert!(
        page.contains("&amp;model=pendulum\">/api/solve</a>"),
        "{page}"
    );
    assert!(page.contains("<a href=\"/?equation="), "{page}");
    let fragment = s
        .get(&format!(
            "/fragment/solve?equation={}&model=pendulm",
            enc(eq)
        ))
        .body;
    assert!(
        fragment.contains("unknown model `pendulm`: use spring or pendulum"),
        "{fragment}"
    );
    let page = s.get(&format!("/?equation={}", enc(eq))).body;
    assert!(
        page.contains("<option value=\"spring\">"),
        "none selected: the default"
    );
    assert!(
        page.contains("(8.5.24)"),
        "a spring's derivation by default"
    );
}

/// A row-per-student file's columns that are not read are a warning, as on
/// the command's standard error: the API's JSON report has it in `warnings`
/// (and is otherwise the command's report), the page shows it above the
/// summary; a file without such columns has no `warnings`.
#[test]
fn a_form_exports_unread_columns_are_a_warning_in_the_api_and_on_the_page() {
    let s = Server::start(&[]);
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("form.csv");
    let form = "Timestamp,Email Address,p3.c5: x(t) for c = 5,p3.c5-motion: The regime,Score\n\
2026-12-01 10:00:00,ann@x.edu,10*cos(t),underdamped,2\n";
    std::fs::write(&path, form).expect("write");
    let command = Command::new(env!("CARGO_BIN_EXE_oscillate"))
        .args(["grade", "--format", "json", "--submissions"])
        .arg(&path)
        .output()
        .expect("grade runs");
    let stderr = String::from_utf8_lossy(&command.stderr);
    let warning = format!(
        "{}: read with a row per student; these columns name no part of a loaded exercise and are not read: `Timestamp`, `Score`",
        path.display()
    );
    assert!(stderr.contains(&format!("warning: {warning}")), "{stderr}");
    let body = |format: &str| {
        serde_json::json!({"submissions": {"name": path.display().to_string(), "text": form}, "format": format})
            .to_string()
    };
    let r = s.post_json("/api/grade", &body("json"));
    assert_eq!(r.status, 200, "{}", r.body);
    let report: Json = serde_json::from_str(&r.body).expect("JSON");
    assert_eq!(report["warnings"], serde_json::json!([warning]));
    // The command's JSON report carries the same warnings.
    let expected: Json = serde_json::from_slice(&command.stdout).expect("the command's JSON");
    assert_eq!(report, expected);
    // The CSV report has no place for it and stays the command's.
    let r = s.post_json("/api/grade", &body("csv"));
    let csv = Command::new(env!("CARGO_BIN_EXE_oscillate"))
        .args(["grade", "--format", "csv", "--submissions"])
        .arg(&path)
        .output()
        .expect("grade runs");
    assert_eq!(r.body, String::from_utf8_lossy(&csv.stdout));
    // The page: the warning, escaped, before the class summary.
    let r = s.post_json("/fragment/grade", &body("json"));
    let shown = r
        .body
        .find("id=\"grade-warnings\"")
        .expect("the warnings are shown");
    assert!(shown < r.body.find("id=\"class-summary\"").expect("the summary"));
    assert!(
        r.body.contains("these columns name no part of a loaded exercise and are not read: `Timestamp`, `Score`"),
        "{}",
        r.body
    );
    assert!(r.body.contains("class=\"diag warn\""), "{}", r.body);
    // A column's header is the uploader's text, and stays text.
    for probe in PROBES {
        let hostile = format!(
            "Email Address,p3.c5,\"{}\"\nann@x.edu,10*cos(t),1\n",
            probe.replace('"', "\"\"")
        );
        let upload = serde_json::json!({"submissions": {"name": "form.csv", "text": hostile}});
        let r = s.post_json("/fragment/grade", &upload.to_string());
        assert!(
            r.body.contains("id=\"grade-warnings\""),
            "{probe}: {}",
            r.body
        );
        inert(&r.body, probe);
    }
    // A long file has no columns left unread, and no `warnings`.
    let class = std::fs::read_to_string("tests/data/answers/p3.csv").expect("class");
    let long = serde_json::json!({"submissions": {"name": "p3.csv", "text": class}});
    let r = s.post_json("/api/grade", &long.to_string());
    let report: Json = serde_json::from_str(&r.body).expect("JSON");
    assert!(report.get("warnings").is_none(), "{}", r.body);
    let r = s.post_json("/fragment/grade", &long.to_string());
    assert!(!r.body.contains("grade-warnings"));
}

/// An upload that holds one of the server's upload places: its headers are
/// sent, with `Expect: 100-continue`, and its body is not. The server says
/// `100 Continue` only once the handler has its place and starts reading the
/// body, so `Ok` means the place is held; a refusal is the whole response.
fn held_upload(address: &str, body: &str) -> Result<std::net::TcpStream, support::Response> {
    use std::io::{Read, Write};
    let mut stream = std::net::TcpStream::connect(address).expect("connect");
    stream
        .set_read_timeout(Some(std::time::Duration::from_secs(10)))
        .expect("timeout");
    let head = format!(
        "POST /api/grade HTTP/1.1\r\nhost: {address}\r\nconnection: close\r\ncontent-type: application/json\r\ncontent-length: {}\r\nexpect: 100-continue\r\n\r\n",
        body.len()
    );
    stream.write_all(head.as_bytes()).expect("write");
    let mut raw = Vec::new();
    let mut buffer = [0u8; 4096];
    while !raw.windows(4).any(|w| w == b"\r\n\r\n") {
        let n = stream.read(&mut buffer).expect("an answer within 10 s");
        assert!(n > 0, "closed without an answer");
        raw.extend_from_slice(&buffer[..n]);
    }
    if raw.starts_with(b"HTTP/1.1 100") {
        return Ok(stream);
    }
    // `connection: close`: the refusal ends with the connection.
    let _ = stream.read_to_end(&mut raw);
    Err(support::Response::parse(&raw))
}

/// The rest of a held upload: its body, then the whole response.
fn finish_upload(mut stream: std::net::TcpStream, body: &str) -> support::Response {
    use std::io::{Read, Write};
    stream.write_all(body.as_bytes()).expect("write");
    let mut raw = Vec::new();
    stream.read_to_end(&mut raw).expect("the response");
    // (The 100 Continue was read by `held_upload`.)
    support::Response::parse(&raw)
}

/// At most 8 uploads are held in memory at once: with 8 bodies still
/// arriving, a 9th is refused at once with the busy 503 (and `Retry-After`);
/// a finished upload frees its place for the next, and so does one whose
/// client went away.
#[test]
fn at_most_eight_uploads_are_held_at_once_and_their_places_come_back() {
    let s = Server::start(&[]);
    let body = serde_json::json!({
        "submissions": {"name": "a.csv", "text": "student,exercise,part,answer\nann,p3,c0,1\n"},
        "format": "csv",
    })
    .to_string();
    let mut held: Vec<_> = (0..8)
        .map(|i| {
            held_upload(&s.address, &body)
                .unwrap_or_else(|r| panic!("upload {i} refused: {} {}", r.status, r.body))
        })
        .collect();
    let ninth = s.post_json("/api/grade", &body);
    assert_eq!(ninth.status, 503, "{}", ninth.body);
    assert_eq!(ninth.header("retry-after"), Some("1"));
    let v: Json = serde_json::from_str(&ninth.body).expect("JSON");
    assert_eq!(
        v["error"]["message"],
        "the server is busy; try again in a moment"
    );
    // Other requests are not uploads and are served meanwhile.
    assert_eq!(s.get("/api/solve").status, 200);
    // One upload ends (graded): the next upload takes its place beside the
    // 7 still held, so the limit is 8, not fewer.
    let first = finish_upload(held.remove(0), &body);
    assert_eq!(first.status, 200, "{}", first.body);
    let next = s.post_json("/api/grade", &body);
    assert_eq!(next.status, 200, "{}", next.body);
    // The other 7 clients go away mid-body: their places come back too
    // (once the server has seen the connections close), so 8 new uploads
    // are held at once again.
    drop(held);
    let started = std::time::Instant::now();
    let again = loop {
        let tries: Vec<_> = (0..8).map(|_| held_upload(&s.address, &body)).collect();
        if tries.iter().all(Result::is_ok) {
            break tries;
        }
        assert!(
            started.elapsed() < std::time::Duration::from_secs(5),
            "the places of uploads whose clients went away were not freed"
        );
        drop(tries);
        std::thread::sleep(std::time::Duration::from_millis(50));
    };
    let refused = s.post_json("/api/grade", &body);
    assert_eq!(refused.status, 503, "{}", refused.body);
    drop(again);
}
