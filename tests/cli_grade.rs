//! `oscillate check`, `grade` and `exercises` as a real binary: exit codes,
//! the JSON shapes, CSV and JSON Lines submissions with every kind of bad
//! row kept, the class summary, Gradescope's results.json, atomic and
//! deterministic reports, exercise-file errors and the exercise listings.

use approx::assert_relative_eq;
use serde_json::Value;
use std::path::Path;
use std::process::{Command, Output};

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_oscillate"))
        .args(args)
        .output()
        .expect("the binary runs")
}

#[track_caller]
fn code(out: &Output) -> i32 {
    out.status.code().expect("exit code")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8(bytes.to_vec()).expect("UTF-8")
}

const UNDER: &str = "10x'' + 5x' + 10x = 0";

fn check(answer: &str, extra: &[&str]) -> Output {
    let mut args = vec![
        "check", UNDER, "--x0", "10", "--v0", "0", "--answer", answer,
    ];
    args.extend(extra);
    run(&args)
}

#[test]
fn check_exit_codes() {
    let right = "exp(-t/4)*(10*cos(sqrt(15)*t/4) + (10/sqrt(15))*sin(sqrt(15)*t/4))";
    let out = check(right, &[]);
    assert_eq!(code(&out), 0, "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    assert!(stdout.contains("read as:  exp(-t/4)"), "{stdout}");
    assert!(stdout.contains("verdict:  correct (score 1)"), "{stdout}");
    // Wrong, and unreadable, answers exit 1.
    let out = check("10*cos(t)", &[]);
    assert_eq!(code(&out), 1);
    assert!(text(&out.stdout).contains("the damping term c·x' was ignored"));
    let out = check("10 cos(t", &[]);
    assert_eq!(code(&out), 1);
    let stdout = text(&out.stdout);
    assert!(
        stdout.contains("missing `)`") && stdout.contains('^'),
        "{stdout}"
    );
    // The command's own input is bad: exit 2 with a message on stderr.
    for args in [
        vec![
            "check",
            "10x'' + 5x' + = 0",
            "--x0",
            "10",
            "--v0",
            "0",
            "--answer",
            "t",
        ],
        vec!["check", UNDER, "--x0", "10", "--answer", "t"],
        vec![
            "check",
            UNDER,
            "--x0",
            "10",
            "--v0",
            "0",
            "--answer",
            "t",
            "--tolerance",
            "-1",
        ],
        vec![
            "check", UNDER, "--x0", "10", "--v0", "0", "--answer", "t", "--param", "oops",
        ],
        vec!["check", UNDER, "--x0", "10", "--v0", "0"],
    ] {
        let out = run(&args);
        assert_eq!(code(&out), 2, "{args:?}: {}", text(&out.stdout));
        assert!(!out.stderr.is_empty(), "{args:?}");
    }
    // The stiff right answer is right here.
    let out = run(&[
        "check",
        "x'' + 10000x' + x = 0",
        "--x0",
        "1",
        "--v0",
        "0",
        "--answer",
        "(5000*sqrt(24999999)*sinh(sqrt(24999999)*t)/24999999 + cosh(sqrt(24999999)*t))*exp(-5000*t)",
    ]);
    assert_eq!(code(&out), 0, "{}", text(&out.stdout));
    // A symbolic x0.
    let out = run(&[
        "check",
        "x'' + 4x = 0",
        "--x0",
        "x0",
        "--v0",
        "0",
        "--answer",
        "x0*cos(2t)",
    ]);
    assert_eq!(code(&out), 0, "{}", text(&out.stdout));
    let out = run(&[
        "check",
        "m*x'' + k*x = 0",
        "--x0",
        "1",
        "--v0",
        "0",
        "--param",
        "m=2",
        "--param",
        "k=8",
        "--answer",
        "cos(2t)",
    ]);
    assert_eq!(code(&out), 0, "{}", text(&out.stdout));
}

#[test]
fn check_reads_a_power_of_a_function_after_a_coefficient() {
    // cos t = 1 − 2sin²(t/2): the textbook's `sin^2` after a coefficient is
    // read as sin(t/2)², and the answer is right.
    let out = run(&[
        "check",
        "x'' + x = 0",
        "--x0",
        "10",
        "--v0",
        "0",
        "--answer",
        "10(1 - 2sin^2(t/2))",
    ]);
    let stdout = text(&out.stdout);
    assert_eq!(code(&out), 0, "{stdout}{}", text(&out.stderr));
    assert!(stdout.contains("verdict:  correct (score 1)"), "{stdout}");
}

#[test]
fn check_says_a_nonlinear_equation_was_linearised() {
    // The pendulum's reference is its small-angle linearisation (8.5.12): the
    // verdict is about that model, and the feedback says so, and that a large
    // release angle takes it far from the motion.
    let out = run(&[
        "check",
        "x'' + sin(x) = 0",
        "--x0",
        "3",
        "--v0",
        "0",
        "--answer",
        "3 cos(t)",
    ]);
    let stdout = text(&out.stdout);
    assert!(
        stdout.contains("checked against its linearisation near 0")
            && stdout.contains("x(0) = 3 is not small"),
        "{stdout}"
    );
    // The ode check line says which equation its residual is of.
    assert!(
        stdout.contains("] ode (linearised near 0): m·x'' + c·x' + k·x ≈ 0"),
        "{stdout}"
    );
    let out = run(&[
        "check",
        "x'' + 9.8 sin(x) = 0",
        "--x0",
        "0.1",
        "--v0",
        "0",
        "--answer",
        "0.1 cos(sqrt(9.8) t)",
        "--format",
        "json",
    ]);
    assert_eq!(code(&out), 0);
    let v: Value = serde_json::from_str(&text(&out.stdout)).unwrap();
    let feedback = v["feedback"].to_string();
    assert!(
        feedback.contains("linearisation") && !feedback.contains("not small"),
        "{feedback}"
    );
    let names: Vec<&str> = v["checks"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["name"].as_str().unwrap())
        .collect();
    assert_eq!(
        names,
        [
            "parses",
            "x(0)",
            "x'(0)",
            "ode (linearised near 0)",
            "matches"
        ]
    );
    // A linear equation has no such note, and its line is plain `ode`.
    let out = check("10*cos(t)", &[]);
    assert!(!text(&out.stdout).contains("linearis"));
    assert!(
        text(&out.stdout).contains("] ode: "),
        "{}",
        text(&out.stdout)
    );
}

#[test]
fn check_says_i_is_not_the_imaginary_unit_in_x_of_t() {
    let out = run(&[
        "check",
        "x'' + x = 0",
        "--x0",
        "1",
        "--v0",
        "0",
        "--answer",
        "(e^(i t)+e^(-i t))/2",
    ]);
    assert_eq!(code(&out), 1);
    let stdout = text(&out.stdout);
    assert!(
        stdout.contains("`i` is not the imaginary unit here")
            && stdout.contains("e^(i·t) + e^(−i·t) is 2·cos(t)"),
        "{stdout}"
    );
    // A longer unknown name is still an unknown name.
    let out = check("ij", &[]);
    assert!(text(&out.stdout).contains("unknown name `ij`"));
}

#[test]
fn check_names_an_answer_right_only_up_to_sign() {
    // |x(t)| solves the equation between the zeros of x, where the checks
    // look, but is not the solution: no "rounded too far" for it.
    for (equation, v0, answer) in [
        ("x'' + 4x = 0", "0", "sqrt(cos(2t)^2)"),
        ("x'' + 2x' + 5x = 0", "1", "abs(e^(-t)(cos 2t + sin 2t))"),
    ] {
        let out = run(&[
            "check", equation, "--x0", "1", "--v0", v0, "--answer", answer,
        ]);
        assert_eq!(code(&out), 1);
        let stdout = text(&out.stdout);
        assert!(
            stdout.contains("the opposite sign on some stretches"),
            "{stdout}"
        );
        assert!(!stdout.contains("rounded too far"), "{stdout}");
    }
    // −|x| too, whichever sign it flips.
    let out = run(&[
        "check",
        "x'' + x = 0",
        "--x0",
        "-1",
        "--v0",
        "0",
        "--answer",
        "-abs(cos(t))",
    ]);
    assert!(text(&out.stdout).contains("the opposite sign on some stretches"));
    // The wrong sign everywhere is its own mistake.
    let out = run(&[
        "check",
        "x'' + 4x = 0",
        "--x0",
        "1",
        "--v0",
        "0",
        "--answer",
        "-cos(2t)",
    ]);
    assert!(!text(&out.stdout).contains("opposite sign on some"));
}

#[test]
fn check_json_shape() {
    let out = check("10*exp(-t/4)*cos(sqrt(15)*t/4)", &["--format", "json"]);
    assert_eq!(code(&out), 1);
    let v: Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let keys: Vec<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
    assert_eq!(
        keys,
        [
            "checks",
            "correct",
            "feedback",
            "feedback_policy",
            "interpreted",
            "mistakes",
            "score"
        ]
    );
    assert_eq!(v["correct"], false);
    assert_eq!(v["mistakes"][0], "sine_missing");
    assert_eq!(v["feedback_policy"], "hint");
    assert_relative_eq!(v["score"].as_f64().unwrap(), 0.0);
    assert_eq!(v["interpreted"], "10*exp(-t/4)*cos(sqrt(15)*t/4)");
    assert!(v["feedback"][0]
        .as_str()
        .unwrap()
        .contains("the sine term is missing"));
    let checks = v["checks"].as_array().unwrap();
    let names: Vec<&str> = checks.iter().map(|c| c["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["parses", "x(0)", "x'(0)", "ode", "matches"]);
    for c in checks {
        let keys: Vec<&str> = c.as_object().unwrap().keys().map(String::as_str).collect();
        assert_eq!(keys, ["detail", "name", "passed"]);
        assert!(c["passed"].is_boolean() && c["detail"].is_string());
    }
    // An unreadable answer: interpreted is null, one failed check.
    let out = check("10 cos(t", &["--format", "json"]);
    let v: Value = serde_json::from_slice(&out.stdout).expect("JSON");
    assert_eq!(v["interpreted"], Value::Null);
    assert_eq!(v["checks"][0]["name"], "parses");
    assert_eq!(v["checks"][0]["passed"], false);
}

fn write(dir: &Path, name: &str, contents: &str) -> String {
    let path = dir.join(name);
    std::fs::write(&path, contents).expect("write");
    path.to_string_lossy().to_string()
}

const EXERCISES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/exercises");

/// A class CSV with every kind of row the grader must keep.
const CLASS: &str = r#"student,exercise,part,answer
ann,p3,c5,"exp(-t/4)*(10*cos(sqrt(15)*t/4) + (10/sqrt(15))*sin(sqrt(15)*t/4))"
ann,p3,c5-motion,underdamped
ann,p1,g,10.07 m/s^2
bob,p3,c5,10*cos(t)
bob,p3,c5-motion,"Under-damped"
bob,p3,c20,"10e^(-t)(1 + t)"
bob,p9,a,1
bob,p3,zz,1
bob,p1,g,
"cy, jr",p3,c0,"10 cos(t"
cy,p3,c0,"x(t) = 10 ""cos""(t)"
dee,p3,c0,10cos(t),extra
dee,p1
"#;

#[track_caller]
fn grade(args: &[&str]) -> (i32, String, String) {
    let mut all = vec!["grade"];
    all.extend(args);
    let out = run(&all);
    (code(&out), text(&out.stdout), text(&out.stderr))
}

fn records(csv_text: &str) -> Vec<Vec<String>> {
    let mut reader = csv::ReaderBuilder::new()
        .flexible(true)
        .from_reader(csv_text.as_bytes());
    reader
        .records()
        .map(|r| {
            r.expect("report is valid CSV")
                .iter()
                .map(str::to_string)
                .collect()
        })
        .collect()
}

#[test]
fn grade_csv_keeps_every_row() {
    let dir = tempfile::tempdir().expect("temp dir");
    let subs = write(dir.path(), "class.csv", CLASS);
    let (status, out, err) = grade(&["--exercises", EXERCISES, "--submissions", &subs]);
    assert_eq!(status, 0, "{err}");
    assert!(
        out.starts_with("student,exercise,part,score,max_score,fraction,correct,status,feedback\n"),
        "{out}"
    );
    let rows = records(&out);
    let find = |student: &str, exercise: &str, part: &str| -> Vec<&Vec<String>> {
        rows.iter()
            .filter(|r| r[0] == student && r[1] == exercise && r[2] == part)
            .collect()
    };
    let one = |student: &str, exercise: &str, part: &str| -> &Vec<String> {
        let found = find(student, exercise, part);
        assert_eq!(found.len(), 1, "{student} {exercise} {part}: {rows:#?}");
        found[0]
    };
    // Right answers: points earned, points possible, fraction, verdict,
    // status (c5 is worth 2).
    assert_eq!(
        one("ann", "p3", "c5")[3..8],
        ["2", "2", "1", "true", "graded"]
    );
    assert_eq!(one("ann", "p1", "g")[6], "true");
    assert_eq!(one("bob", "p3", "c5-motion")[6], "true");
    assert_eq!(one("bob", "p3", "c20")[6], "true");
    // A diagnosed mistake.
    assert!(one("bob", "p3", "c5")[8].contains("the damping term c·x' was ignored"));
    // Unknown exercise and part, empty answer: score 0 and the reason.
    let r = one("bob", "p9", "a");
    assert_eq!(r[3..8], ["0", "0", "0", "false", "error"]);
    assert!(r[8].contains("unknown exercise `p9`"), "{r:?}");
    assert!(one("bob", "p3", "zz")[8].contains("unknown part `zz` of exercise `p3`"));
    assert!(one("bob", "p1", "g")[8].contains("no answer was given"));
    // RFC 4180: a quoted comma in a name, doubled quotes in an answer.
    assert!(one("cy, jr", "p3", "c0")[8].contains("could not be read"));
    assert!(
        one("cy", "p3", "c0")[8].contains("could not be read"),
        "quotes kept"
    );
    // A line with too many fields, and one with too few: rows with reasons.
    let r = one("dee", "p3", "c0");
    assert_eq!(r[3], "0");
    assert!(r[8].contains("fields"), "{r:?}");
    assert!(rows
        .iter()
        .any(|r| r[0] == "dee" && r[1] == "p1" && r[8].contains("fields")));
    // Parts left out: a row each, score 0.
    let r = one("ann", "p3", "c30");
    assert_eq!(r[3..8], ["0", "2", "0", "false", "missing"]);
    assert!(r[8].contains("no answer was submitted"));
    // Nothing dropped: every submitted line and every missing part of the
    // exercises the class submitted (p3's 12 parts and p1's one; p9 is not
    // an exercise).
    let submitted = CLASS.lines().count() - 1;
    let parts = 13;
    let students = ["ann", "bob", "cy, jr", "cy", "dee"];
    let part_rows = rows.iter().filter(|r| r[2] != "TOTAL").count();
    // Each student has a row for every part, plus their extra rows (unknown
    // exercises and parts, the second line of dee that names p1 without a
    // part).
    let extra = 3;
    assert_eq!(
        part_rows,
        students.len() * parts + extra,
        "{submitted} submitted"
    );
    // Totals: one per student.
    let totals: Vec<&Vec<String>> = rows.iter().filter(|r| r[2] == "TOTAL").collect();
    assert_eq!(totals.len(), students.len());
    // ann: c5 (2 points), c5-motion and g (1 each) of p3's 18 and p1's 1.
    let ann = totals.iter().find(|r| r[0] == "ann").unwrap();
    assert_eq!(
        ann[3..],
        ["4", "19", "0.210526", "", "total", "4 of 19 points"]
    );
    // The short line's reason is not about commas.
    let short = rows
        .iter()
        .find(|r| r[0] == "dee" && r[1] == "p1" && r[2].is_empty())
        .unwrap();
    assert!(
        short[8].contains("has 2 fields") && !short[8].contains("comma"),
        "{short:?}"
    );
    let long = one("dee", "p3", "c0");
    assert!(
        long[8].contains("quote answers that contain commas"),
        "{long:?}"
    );
    // The summary on stderr.
    assert!(err.contains("for 5 students"), "{err}");
}

#[test]
fn grade_json_lines_and_summary() {
    let dir = tempfile::tempdir().expect("temp dir");
    let lines = [
        r#"{"student": "ann", "exercise": "p3", "part": "c20", "answer": "10*exp(-t)*(1 + t)"}"#,
        r#"{"student": "bob", "exercise": "p3", "part": "c20", "answer": "10*cos(t)"}"#,
        r#"{"student": "cy", "exercise": "p3", "part": "c20", "answer": "10cos(t)"}"#,
        r#"{"student": "dee", "exercise": "p3", "part": "c20", "answer": "10*exp(-2*t)*(1 + t)"}"#,
        r#"{"student": "ed", "exercise": "p3", "part": "c20"}"#,
        r#"{"student": "fay", "exercise": "p3", "part": "c20", "answer": "#,
        r#"[1, 2]"#,
    ];
    let subs = write(dir.path(), "class.jsonl", &(lines.join("\n") + "\n"));
    let (status, out, err) = grade(&[
        "--exercises",
        &format!("{EXERCISES}/p3.toml"),
        "--submissions",
        &subs,
        "--format",
        "json",
    ]);
    assert_eq!(status, 0, "{err}");
    let v: Value = serde_json::from_str(&out).expect("JSON report");
    let rows = v["rows"].as_array().unwrap();
    // 7 lines, 5 named students with 12 parts each, the anonymous bad
    // lines kept as their own rows.
    let named = rows.iter().filter(|r| r["student"] != "").count();
    assert_eq!(named, 5 * 12);
    assert_eq!(rows.len(), 5 * 12 + 2);
    let ed = rows
        .iter()
        .find(|r| r["student"] == "ed" && r["part"] == "c20")
        .unwrap();
    assert_eq!(ed["status"], "error");
    assert!(ed["feedback"][0].as_str().unwrap().contains("lacks answer"));
    assert!(rows.iter().any(|r| r["feedback"][0]
        .as_str()
        .unwrap()
        .contains("not valid JSON")));
    assert!(rows.iter().any(|r| r["feedback"][0]
        .as_str()
        .unwrap()
        .contains("not a JSON object")));
    // The class summary.
    let summary = &v["summary"];
    assert_eq!(summary["students"], 5);
    let mean = summary["mean"].as_f64().unwrap();
    // ann's c20 is 2 of p3's 18 points; the others score nothing.
    assert_relative_eq!(mean, 2.0 / 18.0 / 5.0, epsilon = 1e-12);
    let c20 = summary["parts"]
        .as_array()
        .unwrap()
        .iter()
        .find(|p| p["part"] == "c20")
        .unwrap();
    assert_eq!(c20["submitted"], 4);
    assert_eq!(c20["correct"], 1);
    assert_relative_eq!(c20["success_rate"].as_f64().unwrap(), 0.25);
    // The most common wrong answer: 10*cos(t), typed two ways.
    let common = c20["common_wrong_answers"].as_array().unwrap();
    assert_eq!(common[0]["answer"], "10*cos(t)");
    assert_eq!(common[0]["count"], 2);
    assert_eq!(common[1]["count"], 1);
    // Mistakes by kind: bob and cy ignored the damping, dee doubled the
    // exponent; each row names its own.
    assert_eq!(c20["mistakes"]["damping_ignored"], 2, "{c20}");
    assert_eq!(c20["mistakes"]["full_rate_exponent"], 1, "{c20}");
    let bob = rows
        .iter()
        .find(|r| r["student"] == "bob" && r["part"] == "c20")
        .unwrap();
    assert_eq!(bob["mistakes"], serde_json::json!(["damping_ignored"]));
    assert_eq!(v["students"].as_array().unwrap().len(), 5);
}

#[test]
fn grade_gradescope_results_json() {
    let dir = tempfile::tempdir().expect("temp dir");
    let subs = write(
        dir.path(),
        "one.csv",
        "student,exercise,part,answer\nann,p1,g,10.07\n",
    );
    let (status, out, err) = grade(&[
        "--exercises",
        &format!("{EXERCISES}/p1.toml"),
        &format!("{EXERCISES}/ex-undamped.toml"),
        "--submissions",
        &subs,
        "--format",
        "gradescope",
    ]);
    assert_eq!(status, 0, "{err}");
    let v: Value = serde_json::from_str(&out).expect("results.json");
    assert_relative_eq!(v["score"].as_f64().unwrap(), 1.0);
    let tests = v["tests"].as_array().unwrap();
    assert_eq!(
        tests.len(),
        1 + 4,
        "p1's g and ex-undamped's four missing parts"
    );
    for t in tests {
        assert!(t["name"].is_string() && t["output"].is_string());
        assert!(t["score"].is_number() && t["max_score"].is_number());
    }
    assert_eq!(tests[0]["name"], "p1 g");
    assert_relative_eq!(tests[0]["score"].as_f64().unwrap(), 1.0);
    assert_relative_eq!(tests[0]["max_score"].as_f64().unwrap(), 1.0);
    // How the answer was read comes first, then the verdict.
    let output = tests[0]["output"].as_str().unwrap();
    assert!(output.starts_with("read as 10.07\ncorrect"), "{output}");
    // More than one student is an error of the command.
    let two = write(
        dir.path(),
        "two.csv",
        "student,exercise,part,answer\nann,p1,g,10.07\nbob,p1,g,10\n",
    );
    let (status, _, err) = grade(&[
        "--exercises",
        &format!("{EXERCISES}/p1.toml"),
        "--submissions",
        &two,
        "--format",
        "gradescope",
    ]);
    assert_eq!(status, 2);
    assert!(err.contains("one student"), "{err}");
}

#[test]
fn grade_counts_the_last_answer_to_a_part() {
    // Every regime name for the overdamped c25, then for c0 a right answer
    // followed by a wrong one: by default the last row of each part counts,
    // so listing every guess earns what the last guess earns.
    let dir = tempfile::tempdir().expect("temp dir");
    let subs = write(
        dir.path(),
        "guesses.csv",
        "student,exercise,part,answer\n\
         ann,p3,c25-motion,overdamped\n\
         ann,p3,c25-motion,undamped\n\
         ann,p3,c25-motion,underdamped\n\
         ann,p3,c25-motion,critically damped\n\
         ann,p3,c0-motion,undamped\n\
         ann,p3,c0,10cos(t)\n\
         ann,p3,c0,10sin(t)\n",
    );
    let p3 = format!("{EXERCISES}/p3.toml");
    let (status, out, err) = grade(&["--exercises", &p3, "--submissions", &subs]);
    assert_eq!(status, 0, "{err}");
    let rows = records(&out);
    let of = |part: &str| -> Vec<&Vec<String>> { rows.iter().filter(|r| r[2] == part).collect() };
    let c25 = of("c25-motion");
    assert_eq!(c25.len(), 4, "every row is reported");
    // The first three are replaced (score 0, with the line that counts), the
    // verdict still shown; the last, wrong, is the one graded.
    for row in &c25[..3] {
        assert_eq!((row[3].as_str(), row[7].as_str()), ("0", "replaced"));
        assert!(
            row[8].contains("not counted: your answer to this part on line 5 replaces this one"),
            "{row:?}"
        );
    }
    assert_eq!(
        c25[0][6], "true",
        "the replaced right answer is still judged right"
    );
    assert_eq!((c25[3][3].as_str(), c25[3][7].as_str()), ("0", "graded"));
    let c0 = of("c0");
    assert_eq!(
        (c0[0][7].as_str(), c0[1][7].as_str()),
        ("replaced", "graded")
    );
    assert_eq!(c0[1][3], "0", "10sin(t) is wrong, and it is the last");
    let total = rows.iter().find(|r| r[2] == "TOTAL").unwrap();
    assert_eq!(
        total[3], "1",
        "only c0-motion's one answer earns: {total:?}"
    );
    // The line named is the one that counts, and a later row that is empty
    // or cannot be read replaces nothing.
    let subs2 = write(
        dir.path(),
        "later.csv",
        "student,exercise,part,answer\n\
         bo,p3,c25-motion,undamped\n\
         bo,p3,c25-motion,underdamped\n\
         bo,p3,c25-motion,overdamped\n\
         bo,p3,c0-motion,undamped\n\
         bo,p3,c0-motion,\n",
    );
    let (status, out, err) = grade(&["--exercises", &p3, "--submissions", &subs2]);
    assert_eq!(status, 0, "{err}");
    let rows = records(&out);
    let bo = |part: &str| -> Vec<&Vec<String>> { rows.iter().filter(|r| r[2] == part).collect() };
    for row in &bo("c25-motion")[..2] {
        assert!(row[8].contains("on line 4 replaces this one"), "{row:?}");
    }
    let c0 = bo("c0-motion");
    assert_eq!(
        (c0[0][7].as_str(), c0[0][3].as_str()),
        ("graded", "1"),
        "{c0:?}"
    );
    let total = rows.iter().find(|r| r[2] == "TOTAL").unwrap();
    assert_eq!(total[3], "2", "{total:?}");
    let jsonl = write(
        dir.path(),
        "later.jsonl",
        "{\"student\":\"cy\",\"exercise\":\"p3\",\"part\":\"c0-motion\",\"answer\":\"undamped\"}\n\
         {\"student\":\"cy\",\"exercise\":\"p3\",\"part\":\"c0-motion\",\"answer\":\"a\",\"answer\":\"b\"}\n",
    );
    let (_, out, _) = grade(&["--exercises", &p3, "--submissions", &jsonl]);
    let total = records(&out).into_iter().find(|r| r[2] == "TOTAL").unwrap();
    assert_eq!(
        total[3], "1",
        "the unreadable line replaces nothing: {total:?}"
    );
    // --attempts best counts the best of each part's rows: the guesses pay.
    let (status, out, err) = grade(&[
        "--exercises",
        &p3,
        "--submissions",
        &subs,
        "--attempts",
        "best",
    ]);
    assert_eq!(status, 0, "{err}");
    let rows = records(&out);
    assert!(rows.iter().all(|r| r[7] != "replaced"));
    let total = rows.iter().find(|r| r[2] == "TOTAL").unwrap();
    assert_eq!(total[3], "4", "c25-motion 1, c0-motion 1, c0 2: {total:?}");
    // Under the verdict policy a replaced row says so and still gives its verdict.
    let (_, out, _) = grade(&[
        "--exercises",
        &p3,
        "--submissions",
        &subs,
        "--feedback",
        "verdict",
    ]);
    let rows = records(&out);
    let first = rows.iter().find(|r| r[2] == "c25-motion").unwrap();
    assert!(
        first[8].ends_with(
            "not counted: your answer to this part on line 5 replaces this one | correct"
        ),
        "{first:?}"
    );
}

/// An answer that cannot be read as mathematics is no attempt (STACK's
/// invalid answer): a later one replaces nothing, and the earlier answer
/// keeps its score, in CSV and JSON alike. A later answer that is read, even
/// wrong, still replaces.
#[test]
fn grade_a_later_answer_that_cannot_be_read_replaces_nothing() {
    let dir = tempfile::tempdir().expect("temp dir");
    let subs = write(
        dir.path(),
        "unread.csv",
        "student,exercise,part,answer\n\
         ann,p3,c0,10sin(t)\n\
         ann,p3,c0,10cos(t)\n\
         ann,p3,c0,10cos(t) - (\n\
         ann,p3,c0-motion,undamped\n\
         ann,p3,c0-motion,maybe\n\
         bo,p3,c0,10cos(t)\n\
         bo,p3,c0,10cos(t) - (\n\
         bo,p3,c0,10sin(t)\n",
    );
    let p3 = format!("{EXERCISES}/p3.toml");
    let (status, out, err) = grade(&["--exercises", &p3, "--submissions", &subs]);
    assert_eq!(status, 0, "{err}");
    let rows = records(&out);
    let of = |student: &str, part: &str| -> Vec<&Vec<String>> {
        rows.iter()
            .filter(|r| r[0] == student && r[2] == part)
            .collect()
    };
    // ann: the wrong answer is replaced by the right one, which counts; the
    // unreadable one after it is reported, not counted, and says so.
    let c0 = of("ann", "c0");
    assert_eq!(c0.len(), 3, "every row is reported: {c0:?}");
    let cells = |r: &Vec<String>| (r[3].clone(), r[7].clone());
    assert_eq!(cells(c0[0]), ("0".into(), "replaced".into()));
    assert!(c0[0][8].contains("on line 3 replaces this one"), "{c0:?}");
    assert_eq!(cells(c0[1]), ("2".into(), "graded".into()), "{c0:?}");
    assert_eq!(cells(c0[2]), ("0".into(), "not_counted".into()), "{c0:?}");
    assert!(
        c0[2][8].starts_with(
            "not counted: an answer that cannot be read replaces nothing, so your answer to this part on line 3 counts | your answer could not be read"
        ),
        "{c0:?}"
    );
    // A regime answer that names no regime is not read either.
    let motion = of("ann", "c0-motion");
    assert_eq!(
        cells(motion[0]),
        ("1".into(), "graded".into()),
        "{motion:?}"
    );
    assert_eq!(cells(motion[1]), ("0".into(), "not_counted".into()));
    assert!(motion[1][8].contains("on line 5 counts"), "{motion:?}");
    // bo: a wrong answer that was read is an attempt, and replaces both.
    let c0 = of("bo", "c0");
    assert_eq!(cells(c0[0]), ("0".into(), "replaced".into()));
    assert_eq!(cells(c0[1]), ("0".into(), "replaced".into()));
    assert!(c0[1][8].contains("on line 9 replaces this one"), "{c0:?}");
    assert_eq!(cells(c0[2]), ("0".into(), "graded".into()));
    let total = |student: &str| {
        rows.iter()
            .find(|r| r[0] == student && r[2] == "TOTAL")
            .map(|r| r[3].clone())
    };
    assert_eq!(total("ann").as_deref(), Some("3"));
    assert_eq!(total("bo").as_deref(), Some("0"));
    // The JSON report agrees, row by row and in its totals.
    let (status, out, err) = grade(&[
        "--exercises",
        &p3,
        "--submissions",
        &subs,
        "--format",
        "json",
    ]);
    assert_eq!(status, 0, "{err}");
    let v: Value = serde_json::from_str(&out).expect("JSON");
    let unread = v["rows"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["line"] == 4)
        .unwrap();
    assert_eq!(unread["status"], "not_counted", "{unread}");
    assert_eq!(unread["score"].as_f64(), Some(0.0));
    let counted = v["rows"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["line"] == 3)
        .unwrap();
    assert_eq!(counted["status"], "graded", "{counted}");
    assert_eq!(counted["score"].as_f64(), Some(2.0));
    let scores: Vec<(String, f64)> = v["students"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| {
            (
                s["student"].as_str().unwrap().to_string(),
                s["score"].as_f64().unwrap(),
            )
        })
        .collect();
    assert_eq!(scores, [("ann".to_string(), 3.0), ("bo".to_string(), 0.0)]);
    // Each student counts once for c0 in the summary (ann right, bo wrong).
    let c0 = v["summary"]["parts"]
        .as_array()
        .unwrap()
        .iter()
        .find(|p| p["part"] == "c0")
        .unwrap();
    assert_eq!(
        (c0["submitted"].as_u64(), c0["correct"].as_u64()),
        (Some(2), Some(1))
    );
    // --attempts best is unchanged: every row is graded, the best counts.
    let (_, out, _) = grade(&[
        "--exercises",
        &p3,
        "--submissions",
        &subs,
        "--attempts",
        "best",
    ]);
    let rows = records(&out);
    assert!(rows
        .iter()
        .all(|r| r[7] == "graded" || r[7] == "missing" || r[7] == "total"));
    assert_eq!(
        rows.iter()
            .filter(|r| r[2] == "TOTAL")
            .map(|r| r[3].as_str())
            .collect::<Vec<_>>(),
        ["3", "2"]
    );
}

#[test]
fn grade_refuses_what_cannot_be_told_apart() {
    let dir = tempfile::tempdir().expect("temp dir");
    // A JSON line with a key twice: serde keeps the last value, which may
    // not be the one meant. An error row at its part, nothing lost.
    let subs = write(
        dir.path(),
        "twice.jsonl",
        "{\"student\":\"a\",\"exercise\":\"p1\",\"part\":\"g\",\"answer\":\"10.07\",\"answer\":\"0\"}\n",
    );
    let (status, out, err) = grade(&["--submissions", &subs]);
    assert_eq!(status, 0, "{err}");
    let rows = records(&out);
    assert_eq!(rows.len(), 2, "{rows:?}");
    assert_eq!(rows[0][..3], ["a", "p1", "g"]);
    assert_eq!(rows[0][7], "error");
    assert!(
        rows[0][8].contains("gives the key `answer` twice, with different values"),
        "{rows:?}"
    );
    // Another key twice, or the answer twice alike, is harmless.
    let subs = write(
        dir.path(),
        "harmless.jsonl",
        "{\"student\":\"a\",\"exercise\":\"p1\",\"part\":\"g\",\"answer\":\"10.07\",\"note\":\"x\",\"note\":\"y\"}\n\
         {\"student\":\"b\",\"exercise\":\"p1\",\"part\":\"g\",\"answer\":\"10.07\",\"answer\":\"10.07\"}\n",
    );
    let (_, out, _) = grade(&["--submissions", &subs]);
    let rows = records(&out);
    assert!(
        rows.iter()
            .filter(|r| r[2] == "g")
            .all(|r| r[7] == "graded" && r[3] == "1"),
        "{rows:?}"
    );
    // A CSV header with a column named twice is the command's error.
    let subs = write(
        dir.path(),
        "twice.csv",
        "student,exercise,part,answer,Student\na,p1,g,10.07,b\n",
    );
    let (status, out, err) = grade(&["--submissions", &subs]);
    assert_eq!(status, 2);
    assert!(out.is_empty());
    assert!(
        err.contains("names `student` twice (columns 1 and 5)"),
        "{err}"
    );
    // A figure that cannot be written fails `key --plots` before the key is
    // printed, not after.
    let out = run(&["exercises", "key", "p3", "--plots", "/proc/nope"]);
    assert_eq!(code(&out), 2);
    assert!(out.stdout.is_empty(), "{}", text(&out.stdout));
    assert!(text(&out.stderr).contains("cannot create"));
    // An empty --student for a student's version.
    let out = run(&[
        "exercises",
        "--exercises",
        "@homework",
        "key",
        "hw-p6",
        "--student",
        " ",
    ]);
    assert_eq!(code(&out), 2);
    assert!(text(&out.stderr).contains("--student is empty"));
}

#[test]
fn grade_feedback_policy_for_a_run() {
    // bob ignored the damping in p3 c5: `hint` (the default) names the
    // mistake without α ≈ 0.968246, `full` gives it, `verdict` only says
    // the answer is wrong; the exercise file's own policy is overridden.
    let dir = tempfile::tempdir().expect("temp dir");
    let subs = write(
        dir.path(),
        "bob.csv",
        "student,exercise,part,answer\nbob,p3,c5,10*cos(t)\n",
    );
    let feedback = |policy: Option<&str>| {
        let mut args = vec!["--exercises", EXERCISES, "--submissions", &subs];
        if let Some(p) = policy {
            args.extend(["--feedback", p]);
        }
        let (status, out, err) = grade(&args);
        assert_eq!(status, 0, "{err}");
        records(&out)
            .into_iter()
            .find(|r| r[0] == "bob" && r[2] == "c5")
            .map(|r| r[8].clone())
            .expect("bob's c5 row")
    };
    let hint = feedback(None);
    assert!(hint.contains("the damping term c·x' was ignored"), "{hint}");
    assert!(!hint.contains("0.968246"), "{hint}");
    assert_eq!(feedback(Some("hint")), hint);
    let full = feedback(Some("full"));
    assert!(full.contains("≈ 0.968246"), "{full}");
    let verdict = feedback(Some("verdict"));
    assert_eq!(verdict, "read as 10*cos(t) | not correct");
    let (status, _, err) = grade(&["--submissions", &subs, "--feedback", "loud"]);
    assert_eq!(status, 2);
    assert!(err.contains("not a feedback policy"), "{err}");
    // Gradescope: plain text, and a test whose feedback shows the reference's
    // values waits for the due date.
    let gradescope = |policy: &str| {
        let (status, out, err) = grade(&[
            "--exercises",
            &format!("{EXERCISES}/p3.toml"),
            "--submissions",
            &subs,
            "--format",
            "gradescope",
            "--feedback",
            policy,
        ]);
        assert_eq!(status, 0, "{err}");
        serde_json::from_str::<Value>(&out).expect("results.json")
    };
    for (policy, visibility) in [
        ("verdict", "visible"),
        ("hint", "visible"),
        ("full", "after_due_date"),
    ] {
        let v = gradescope(policy);
        assert_eq!(v["output_format"], "text");
        for t in v["tests"].as_array().unwrap() {
            assert_eq!(t["visibility"], visibility, "{policy}: {t}");
        }
    }
}

#[test]
fn grade_out_is_atomic_and_deterministic() {
    let dir = tempfile::tempdir().expect("temp dir");
    let subs = write(dir.path(), "class.csv", CLASS);
    let out1 = dir.path().join("report.csv");
    let out2 = dir.path().join("again.csv");
    for out in [&out1, &out2] {
        let (status, stdout, err) = grade(&[
            "--exercises",
            EXERCISES,
            "--submissions",
            &subs,
            "--out",
            &out.to_string_lossy(),
        ]);
        assert_eq!(status, 0, "{err}");
        assert!(stdout.is_empty(), "the report goes to the file");
    }
    let a = std::fs::read(&out1).unwrap();
    assert!(!a.is_empty());
    assert_eq!(a, std::fs::read(&out2).unwrap(), "same input, same bytes");
    // No temporary file left behind.
    let mut names: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .collect();
    names.sort();
    assert_eq!(names, ["again.csv", "class.csv", "report.csv"]);
    // Standard output gives the same bytes as the file.
    let (_, stdout, _) = grade(&["--exercises", EXERCISES, "--submissions", &subs]);
    assert_eq!(stdout.as_bytes(), a);
    // An unwritable destination is exit 2 and leaves nothing behind.
    let (status, _, err) = grade(&[
        "--exercises",
        EXERCISES,
        "--submissions",
        &subs,
        "--out",
        &dir.path().join("no/such/dir/r.csv").to_string_lossy(),
    ]);
    assert_eq!(status, 2);
    assert!(err.contains("cannot write"), "{err}");
}

#[test]
fn grade_input_errors() {
    let dir = tempfile::tempdir().expect("temp dir");
    let subs = write(
        dir.path(),
        "class.csv",
        "student,exercise,part,answer\nann,p1,g,10\n",
    );
    // A bad exercise file: the error names the file, the line and the key.
    let bad = write(
        dir.path(),
        "bad.toml",
        "id = \"bad\"\ntitle = \"Bad\"\n\n[[part]]\nid = \"x\"\nkind = \"function\"\nequaton = \"x'' + x = 0\"\n",
    );
    let (status, _, err) = grade(&["--exercises", &bad, "--submissions", &subs]);
    assert_eq!(status, 2);
    assert!(err.contains("bad.toml:7:"), "{err}");
    assert!(
        err.contains("`equaton`") && err.contains("did you mean `equation`"),
        "{err}"
    );
    // A reference that does not parse: named at its key's line.
    let broken = write(
        dir.path(),
        "broken.toml",
        "id = \"broken\"\ntitle = \"Broken\"\n\n[[part]]\nid = \"g\"\nkind = \"number\"\nanswer = \"4*pi^2*(0.5/1.4^2\"\n",
    );
    let (status, _, err) = grade(&["--exercises", &broken, "--submissions", &subs]);
    assert_eq!(status, 2);
    assert!(
        err.contains("broken.toml:7:") && err.contains("answer"),
        "{err}"
    );
    // A missing submissions file, and a CSV without the needed columns.
    let (status, _, err) = grade(&["--exercises", EXERCISES, "--submissions", "/no/such.csv"]);
    assert_eq!(status, 2);
    assert!(err.contains("/no/such.csv"), "{err}");
    // (`name` would stand for `student`, as exports name it: `exercise` is
    // missing.)
    let headless = write(dir.path(), "h.csv", "name,answer\nann,1\n");
    let (status, _, err) = grade(&["--exercises", EXERCISES, "--submissions", &headless]);
    assert_eq!(status, 2);
    assert!(err.contains("`exercise` is missing"), "{err}");
    let headless = write(dir.path(), "h2.csv", "who,answer\nann,1\n");
    let (status, _, err) = grade(&["--exercises", EXERCISES, "--submissions", &headless]);
    assert_eq!(status, 2);
    assert!(err.contains("`student` is missing"), "{err}");
    // The built-in exercises when --exercises is left out.
    let (status, out, err) = grade(&["--submissions", &subs]);
    assert_eq!(status, 0, "{err}");
    assert!(
        out.contains(
            "ann,p1,g,0,1,0,false,graded,read as 10 | 10 is not within 0.5% of the answer"
        ),
        "{out}"
    );
}

#[test]
fn exercises_list_show_key() {
    let out = run(&["exercises", "list"]);
    assert_eq!(code(&out), 0);
    let list = text(&out.stdout);
    for id in [
        "p1",
        "p2",
        "p3",
        "p4",
        "p5",
        "p6",
        "ex-pendulum",
        "ex-undamped",
        "ex-underdamped",
        "ex-critical",
        "ex-overdamped",
    ] {
        assert!(
            list.lines().any(|l| l.starts_with(&format!("{id} "))),
            "{id}: {list}"
        );
    }
    assert_eq!(list.lines().count(), 11);
    assert!(list.contains("1 part "), "singular: {list}");
    // The default action is the list.
    assert_eq!(text(&run(&["exercises"]).stdout), list);

    let out = run(&["exercises", "show", "p3"]);
    assert_eq!(code(&out), 0);
    let show = text(&out.stdout);
    assert!(show.starts_with("p3 — Damping sweep"), "{show}");
    assert!(
        show.contains("c5 [function, 2 points]: x(t) for c = 5"),
        "{show}"
    );
    assert!(show.contains("c5-motion [regime, 1 point]"), "{show}");

    let out = run(&["exercises", "key", "p3"]);
    assert_eq!(code(&out), 0);
    let key = text(&out.stdout);
    assert!(key.contains("== c5: x(t) for c = 5"));
    assert!(key.contains("Characteristic equation"), "solve's steps");
    assert!(
        key.contains("Solution:  x(t) = e^(−t/4)·(10·cos(√15·t/4)"),
        "{key}"
    );
    assert!(
        key.contains("critically damped: here c² = 400 and 4mk = 400"),
        "{key}"
    );
    let key = text(&run(&["exercises", "key", "p1"]).stdout);
    assert!(key.contains("4*pi^2*0.5/1.4^2 ≈ 10.07"), "{key}");

    let out = run(&["exercises", "show", "p7"]);
    assert_eq!(code(&out), 2);
    assert!(text(&out.stderr).contains("no exercise `p7`"));
    // From a directory given explicitly.
    let out = run(&["exercises", "--exercises", EXERCISES, "list"]);
    assert_eq!(text(&out.stdout), list);
}

/// The peak resident memory of a child, polled from /proc while it runs
/// (VmHWM is a high-water mark, so the last reading before it exits is at
/// most the growth of one polling interval short).
fn peak_kib(child: &mut std::process::Child) -> (std::process::ExitStatus, u64) {
    let status_file = format!("/proc/{}/status", child.id());
    let mut peak = 0;
    loop {
        if let Ok(status) = std::fs::read_to_string(&status_file) {
            if let Some(kib) = status
                .lines()
                .find_map(|l| l.strip_prefix("VmHWM:"))
                .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<u64>().ok())
            {
                peak = peak.max(kib);
            }
        }
        if let Some(status) = child.try_wait().expect("waits") {
            return (status, peak);
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
}

/// Thousands of distinct long answers (3 kB each, a 300-term polynomial
/// with its own coefficients, so no two share a template) compile to
/// programs of ~250 kB each: kept by count alone they took 856 MB for
/// 3,000 of them. The caches are bounded by bytes too, and a chunk of rows
/// by the bytes of its answers, so the peak stays far below that, and every
/// row is graded.
#[test]
fn distinct_huge_answers_grade_in_bounded_memory() {
    let dir = tempfile::tempdir().expect("temp dir");
    let submissions = dir.path().join("huge.csv");
    let mut csv = String::from("student,exercise,part,answer\n");
    let mut state: u64 = 0x5eed;
    let mut next = |n: u64| {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 33) % n
    };
    let students = 3000;
    for s in 0..students {
        let terms: Vec<String> = (1..=300)
            .map(|k| format!("{}.{:02}*t^{k}", 1 + next(9), 10 + next(90)))
            .collect();
        csv.push_str(&format!("s{s},ex-overdamped,x,{}\n", terms.join(" + ")));
    }
    std::fs::write(&submissions, &csv).expect("write");
    let report = dir.path().join("report.csv");
    let mut child = Command::new(env!("CARGO_BIN_EXE_oscillate"))
        .args(["grade", "--submissions"])
        .arg(&submissions)
        .arg("--out")
        .arg(&report)
        .spawn()
        .expect("the binary runs");
    let (status, peak) = peak_kib(&mut child);
    assert_eq!(status.code(), Some(0));
    let report = std::fs::read_to_string(&report).expect("a report");
    let graded = report
        .lines()
        .filter(|l| l.contains(",ex-overdamped,x,"))
        .count();
    assert_eq!(graded, students, "every row is graded");
    assert!(
        peak < 450 * 1024,
        "peak {} MB for {} MB of answers",
        peak / 1024,
        csv.len() >> 20
    );
}

/// `--submissions -` reads the class from standard input (a pipe), CSV or
/// JSON Lines told apart as for a file, with the report a file's would be.
#[test]
fn grade_reads_a_class_piped_in() {
    use std::io::Write;
    use std::process::Stdio;
    let dir = tempfile::tempdir().expect("temp dir");
    let piped = |input: &str| -> (i32, String, String) {
        let mut child = Command::new(env!("CARGO_BIN_EXE_oscillate"))
            .args(["grade", "--exercises", EXERCISES, "--submissions", "-"])
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("runs");
        child
            .stdin
            .take()
            .expect("stdin")
            .write_all(input.as_bytes())
            .expect("writes");
        let out = child.wait_with_output().expect("waits");
        (code(&out), text(&out.stdout), text(&out.stderr))
    };
    let subs = write(dir.path(), "class.csv", CLASS);
    let (status, from_file, err) = grade(&["--exercises", EXERCISES, "--submissions", &subs]);
    assert_eq!(status, 0, "{err}");
    let (status, from_pipe, err) = piped(CLASS);
    assert_eq!(status, 0, "{err}");
    assert_eq!(from_pipe, from_file);
    let (status, out, err) = piped(
        "{\"student\": \"ann\", \"exercise\": \"p1\", \"part\": \"g\", \"answer\": \"10.07\"}\n",
    );
    assert_eq!(status, 0, "{err}");
    assert!(out.contains("ann,p1,g,1,1,1,true,graded"), "{out}");
}

/// A class saved by Excel as "CSV (Comma delimited)" (Windows-1252) or as
/// "Unicode Text" (UTF-16, tab-separated) is graded as its UTF-8 version:
/// `José` and `Josè` stay two students, `±` stays `±`, and the lines read
/// as Windows-1252 are named in a warning. A roster saved the same way gives
/// the same ids.
#[test]
fn grade_reads_the_encodings_spreadsheets_save() {
    let dir = tempfile::tempdir().expect("temp dir");
    let utf8 = "student,exercise,part,answer\r\nJosé,p3,c25-motion,overdamped\r\nJosè,p3,c25-motion,underdamped\r\nann,p3,c0,10cos(t)\r\n";
    let report = |path: &Path| {
        let out = run(&[
            "grade",
            "--exercises",
            EXERCISES,
            "--submissions",
            path.to_str().unwrap(),
            "--assignment",
            "p3",
        ]);
        assert_eq!(code(&out), 0, "{}", text(&out.stderr));
        (text(&out.stdout), text(&out.stderr))
    };
    let plain = dir.path().join("utf8.csv");
    std::fs::write(&plain, utf8).unwrap();
    let (expected, said) = report(&plain);
    assert!(!said.contains("warning"), "{said}");
    let rows = records(&expected);
    let score = |student: &str| {
        rows.iter()
            .find(|r| r[0] == student && r[2] == "c25-motion")
            .map(|r| r[3].clone())
    };
    assert_eq!(score("José").as_deref(), Some("1"), "{expected}");
    assert_eq!(score("Josè").as_deref(), Some("0"), "{expected}");

    let cp1252: Vec<u8> = utf8
        .chars()
        .map(|c| match c {
            'é' => 0xE9,
            'è' => 0xE8,
            c => c as u8,
        })
        .collect();
    let legacy = dir.path().join("cp1252.csv");
    std::fs::write(&legacy, &cp1252).unwrap();
    let (got, said) = report(&legacy);
    assert_eq!(got, expected);
    assert!(
        said.contains("lines are not UTF-8") && said.contains("(lines 2, 3)"),
        "{said}"
    );
    assert!(said.contains("CSV UTF-8"), "{said}");

    // UTF-16 with its byte-order mark, in either byte order, tab-separated.
    let tabs = utf8.replace(',', "\t");
    for big in [false, true] {
        let mut bytes: Vec<u8> = if big {
            vec![0xFE, 0xFF]
        } else {
            vec![0xFF, 0xFE]
        };
        for unit in tabs.encode_utf16() {
            bytes.extend(if big {
                unit.to_be_bytes()
            } else {
                unit.to_le_bytes()
            });
        }
        let path = dir.path().join(format!("utf16-{big}.txt"));
        std::fs::write(&path, &bytes).unwrap();
        let (got, said) = report(&path);
        assert_eq!(got, expected, "big-endian: {big}");
        assert!(!said.contains("warning"), "{said}");
    }

    // Lines ended by CR alone, as old Mac exports end them.
    let cr = dir.path().join("cr.csv");
    std::fs::write(&cr, utf8.replace("\r\n", "\r")).unwrap();
    let (got, _) = report(&cr);
    assert_eq!(got, expected);

    // A roster saved as Windows-1252 names the same students.
    let roster = dir.path().join("roster.csv");
    std::fs::write(&roster, b"student\r\nJos\xe9\r\nJos\xe8\r\n").unwrap();
    let sheets = dir.path().join("sheets");
    let out = run(&[
        "exercises",
        "--exercises",
        &format!("{EXERCISES}/homework"),
        "sheets",
        "--roster",
        roster.to_str().unwrap(),
        "--out",
        sheets.to_str().unwrap(),
    ]);
    assert_eq!(code(&out), 0, "{}", text(&out.stderr));
    assert!(text(&out.stderr).contains("read as Windows-1252"));
    assert!(sheets.join("José.md").exists() && sheets.join("Josè.md").exists());
}

/// A line longer than any record (a file without line breaks, a pasted
/// blob) is an error row at its line, kept under the names its first bytes
/// give, and is never held in memory whole: a 60 MB line peaks at a few MB,
/// where it used to take 8× its size. A header that long is refused with a
/// short message, and an exercise "file" without end is refused too.
#[test]
fn lines_longer_than_any_record_are_error_rows_in_bounded_memory() {
    let dir = tempfile::tempdir().expect("temp dir");
    let long = "t".repeat(60 << 20);
    let csv = format!("student,exercise,part,answer\nbob,p3,c0,{long}\nann,p3,c0,10cos(t)\n");
    let jsonl = format!(
        "{{\"student\":\"bob\",\"exercise\":\"p3\",\"part\":\"c0\",\"answer\":\"{long}\"}}\n{{\"student\":\"ann\",\"exercise\":\"p3\",\"part\":\"c0\",\"answer\":\"10cos(t)\"}}\n"
    );
    for (name, contents) in [("long.csv", csv), ("long.jsonl", jsonl)] {
        let submissions = dir.path().join(name);
        std::fs::write(&submissions, contents).expect("write");
        let report = dir.path().join("report.csv");
        let mut child = Command::new(env!("CARGO_BIN_EXE_oscillate"))
            .args(["grade", "--exercises", EXERCISES, "--submissions"])
            .arg(&submissions)
            .arg("--out")
            .arg(&report)
            .spawn()
            .expect("the binary runs");
        let (status, peak) = peak_kib(&mut child);
        assert_eq!(status.code(), Some(0), "{name}");
        assert!(peak < 60 * 1024, "{name}: peak {} MB", peak / 1024);
        let rows = records(&std::fs::read_to_string(&report).unwrap());
        let row = |student: &str| {
            rows.iter()
                .find(|r| r[0] == student && r[2] == "c0")
                .unwrap_or_else(|| panic!("{name}: no row for {student}: {rows:?}"))
        };
        assert_eq!(row("ann")[3], "2", "{name}");
        if name.ends_with(".csv") {
            // Its first bytes say whose line it is.
            assert_eq!(row("bob")[7], "error");
            assert!(row("bob")[8].contains("line 2 is longer than 100000 bytes"));
        } else {
            assert!(rows
                .iter()
                .any(|r| r[7] == "error" && r[8].contains("line 1 is longer than 100000 bytes")));
        }
    }
    // A first line too long for a header.
    let blob = dir.path().join("blob.csv");
    std::fs::write(&blob, vec![b'x'; 3 << 20]).unwrap();
    let (code, _, stderr) = grade(&["--submissions", blob.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(
        stderr.contains("no CSV header") && stderr.len() < 1000,
        "{stderr}"
    );
    // An exercise file has an end.
    let (code, _, stderr) = grade(&[
        "--exercises",
        "/dev/zero",
        "--submissions",
        blob.to_str().unwrap(),
    ]);
    assert_eq!(code, 2);
    assert!(stderr.contains("longer than 4 MiB"), "{stderr}");
    // A FIFO named like an exercise file in a directory is passed over, not
    // waited on.
    let exercises = dir.path().join("exercises");
    std::fs::create_dir(&exercises).unwrap();
    std::fs::copy(format!("{EXERCISES}/p3.toml"), exercises.join("p3.toml")).unwrap();
    let fifo = exercises.join("fifo.toml");
    assert!(Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success());
    let class = write(
        dir.path(),
        "class.csv",
        "student,exercise,part,answer\nann,p3,c0,10cos(t)\n",
    );
    let (code, stdout, stderr) = grade(&[
        "--exercises",
        exercises.to_str().unwrap(),
        "--submissions",
        &class,
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("ann,p3,c0,2,2"), "{stdout}");
}

/// Student ids that differ only in case, spaces or invisible characters are
/// graded as the different students they are, with a warning that names
/// them; ids that merely share letters are not named.
#[test]
fn grade_warns_of_student_ids_that_look_alike() {
    let dir = tempfile::tempdir().expect("temp dir");
    let class = write(
        dir.path(),
        "class.csv",
        "student,exercise,part,answer\nalice,p3,c0,10cos(t)\nAlice,p3,c0,10cos(t)\nbob,p3,c0,1\nbo\u{200b}b,p3,c0,1\nbobby,p3,c0,1\n",
    );
    let (code, stdout, stderr) = grade(&["--submissions", &class]);
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stderr
            .contains("warning: `Alice` and `alice`; `bob` and `bo\\u{200b}b` differ only in case"),
        "{stderr}"
    );
    assert!(!stderr.contains("bobby"), "{stderr}");
    // Still five students, each with a TOTAL row.
    assert_eq!(
        records(&stdout).iter().filter(|r| r[2] == "TOTAL").count(),
        5
    );
    let plain = write(
        dir.path(),
        "plain.csv",
        "student,exercise,part,answer\nalice,p3,c0,1\nbob,p3,c0,1\n",
    );
    let (_, _, stderr) = grade(&["--submissions", &plain]);
    assert!(!stderr.contains("warning"), "{stderr}");
    // The wrong --exercises: no row names an exercise that was loaded.
    let other = write(
        dir.path(),
        "other.csv",
        "student,exercise,part,answer\nann,spring,tau,1\n",
    );
    let (code, stdout, stderr) = grade(&["--submissions", &other]);
    assert_eq!(code, 0);
    assert!(
        stderr.contains("no row names an exercise that was loaded") && stderr.contains("p3"),
        "{stderr}"
    );
    assert!(
        stdout.contains("ann,spring,tau,0,0,0,false,error"),
        "{stdout}"
    );
}

/// `--student NAME` grades one student's file. A class file (a student
/// column naming several students) is refused rather than graded with
/// everyone's answers under NAME; a column naming one other student is
/// graded as NAME's, with a warning; the student's own name is silent.
#[test]
fn grade_student_refuses_a_class_file() {
    let dir = tempfile::tempdir().expect("temp dir");
    let subs = write(dir.path(), "class.csv", CLASS);
    let (status, out, err) = grade(&[
        "--exercises",
        EXERCISES,
        "--submissions",
        &subs,
        "--student",
        "ann",
    ]);
    assert_eq!(status, 2, "{out}");
    assert!(out.is_empty(), "{out}");
    assert!(
        err.contains("its student column names")
            && err.contains("`ann`, `bob`")
            && err.contains("to grade the class, leave out --student"),
        "{err}"
    );
    // The same class as JSON Lines.
    let jsonl = write(
        dir.path(),
        "class.jsonl",
        concat!(
            r#"{"student": "ann", "exercise": "p1", "part": "g", "answer": "10.07"}"#,
            "\n",
            r#"{"student": "bob", "exercise": "p1", "part": "g", "answer": "9"}"#,
            "\n",
        ),
    );
    let (status, _, err) = grade(&[
        "--exercises",
        EXERCISES,
        "--submissions",
        &jsonl,
        "--student",
        "ann",
    ]);
    assert_eq!(status, 2);
    assert!(err.contains("names 2 students (`ann`, `bob`)"), "{err}");
    // One student's own file: graded, silently when the names agree.
    let own = write(
        dir.path(),
        "own.csv",
        "student,exercise,part,answer\n ann ,p1,g,10.07\n",
    );
    let (status, out, err) = grade(&[
        "--exercises",
        EXERCISES,
        "--submissions",
        &own,
        "--student",
        "ann",
    ]);
    assert_eq!(status, 0, "{err}");
    assert!(!err.contains("warning"), "{err}");
    assert!(out.contains("ann,p1,g,"), "{out}");
    let (status, out, err) = grade(&[
        "--exercises",
        EXERCISES,
        "--submissions",
        &own,
        "--student",
        "ann@example.edu",
    ]);
    assert_eq!(status, 0, "{err}");
    assert!(
        err.contains("warning: ")
            && err.contains(
                "names `ann`, but the file is graded as one student's, `ann@example.edu`'s"
            ),
        "{err}"
    );
    assert!(out.contains("ann@example.edu,p1,g,"), "{out}");
}

/// What results.json's tests add up to: (sum of score, sum of max_score),
/// and the overall score.
fn gradescope_sums(v: &Value) -> (f64, f64, f64) {
    let tests = v["tests"].as_array().expect("tests");
    let sum = |key: &str| -> f64 { tests.iter().map(|t| t[key].as_f64().unwrap()).sum() };
    (sum("score"), sum("max_score"), v["score"].as_f64().unwrap())
}

#[test]
fn gradescope_maxima_add_up_to_the_assignment_in_every_mode() {
    let p3 = format!("{EXERCISES}/p3.toml");
    // What the assignment is worth, from the exercise file itself.
    let exercise = oscillate::grade::exercise::parse_exercise(
        "p3.toml",
        &std::fs::read_to_string(&p3).expect("p3.toml"),
    )
    .expect("p3 loads");
    let total: f64 = exercise.parts.iter().map(|p| p.points).sum();
    let dir = tempfile::tempdir().expect("temp dir");
    let deep = format!("{}{}", "[".repeat(200), "]".repeat(200));
    let cases = [
        (
            // Several attempts of one part, a right one first and a wrong one last.
            "attempts.csv",
            "student,exercise,part,answer\n\
             ann,p3,c0,10cos(t)\n\
             ann,p3,c0,5cos(t)\n\
             ann,p3,c0,\n\
             ann,p3,c0-motion,undamped\n\
             ann,p3,c0-motion,overdamped\n"
                .to_string(),
        ),
        (
            // A malformed line (a quote not closed) beside an answer to its part,
            // and one alone at another part.
            "malformed.csv",
            "student,exercise,part,answer\n\
             ann,p3,c0,10cos(t)\n\
             ann,p3,c0,\"10cos(t)\n\
             ann,p3,c5,\"exp(-t/4)\n\
             ann,p3,c5-motion,underdamped\n\
             ann,p3,c5-motion,\"under\n\
             ann,p3,c5-motion,overdamped\n"
                .to_string(),
        ),
        (
            // JSON Lines: a line nested too deeply, kept under its part, beside
            // an answer, and a line that names no one.
            "deep.jsonl",
            format!(
                "{{\"student\":\"ann\",\"exercise\":\"p3\",\"part\":\"c0\",\"answer\":\"10cos(t)\"}}\n\
                 {{\"student\":\"ann\",\"exercise\":\"p3\",\"part\":\"c0\",\"answer\":{deep}}}\n\
                 {{\"student\":\"ann\",\"exercise\":\"p3\",\"part\":\"c5\",\"answer\":{deep}}}\n\
                 {{\"exercise\":\"p3\",\"part\":\"c10\",\"answer\":\"1\"}}\n"
            ),
        ),
    ];
    for (name, contents) in &cases {
        let subs = write(dir.path(), name, contents);
        for attempts in ["last", "best"] {
            for student in [&["--student", "ann"][..], &[][..]] {
                let mut args = vec![
                    "--exercises",
                    &p3,
                    "--submissions",
                    &subs,
                    "--format",
                    "gradescope",
                    "--attempts",
                    attempts,
                ];
                args.extend(student);
                let (status, out, err) = grade(&args);
                assert_eq!(status, 0, "{name} {attempts}: {err}");
                let v: Value = serde_json::from_str(&out).expect("results.json");
                let (scores, maxima, score) = gradescope_sums(&v);
                let label = format!("{name}, --attempts {attempts} {student:?}");
                assert_relative_eq!(maxima, total, epsilon = 1e-9);
                assert_relative_eq!(scores, score, epsilon = 1e-9);
                // No test earns more than it is worth.
                for t in v["tests"].as_array().unwrap() {
                    assert!(
                        t["score"].as_f64().unwrap() <= t["max_score"].as_f64().unwrap(),
                        "{label}: {t}"
                    );
                }
                if *name == "attempts.csv" {
                    // The right answer on line 2 counts under best; the wrong one
                    // on line 3 under last.
                    let c0: Vec<&Value> = v["tests"]
                        .as_array()
                        .unwrap()
                        .iter()
                        .filter(|t| t["name"] == "p3 c0")
                        .collect();
                    assert_eq!(c0.len(), 3, "{label}");
                    let counted: Vec<f64> = c0
                        .iter()
                        .map(|t| t["max_score"].as_f64().unwrap())
                        .collect();
                    let expected = if attempts == "best" {
                        [2.0, 0.0, 0.0]
                    } else {
                        [0.0, 2.0, 0.0]
                    };
                    assert_eq!(counted, expected, "{label}");
                    if attempts == "best" {
                        let output = c0[1]["output"].as_str().unwrap();
                        assert!(
                            output.starts_with(
                                "read as 5*cos(t)\nnot counted: your answer to this part on line 2 scores best, and counts\n"
                            ),
                            "{output}"
                        );
                    }
                }
                if *name == "malformed.csv" {
                    let error = v["tests"]
                        .as_array()
                        .unwrap()
                        .iter()
                        .find(|t| t["name"] == "p3 c0" && t["max_score"] == 0.0)
                        .unwrap_or_else(|| panic!("{label}: the error row beside line 2"));
                    let output = error["output"].as_str().unwrap();
                    assert!(
                        output.starts_with(
                            "not counted: your answer to this part on line 2 counts\nline 3 "
                        ),
                        "{output}"
                    );
                }
            }
        }
    }
}

#[test]
fn grade_refuses_a_csv_saved_as_json_lines() {
    let dir = tempfile::tempdir().expect("temp dir");
    let subs = write(
        dir.path(),
        "class.jsonl",
        "student,exercise,part,answer\nann,p3,c0,10cos(t)\n",
    );
    let (status, out, err) = grade(&["--submissions", &subs]);
    assert_eq!(status, 2, "{out}");
    assert!(out.is_empty(), "{out}");
    assert_eq!(
        err.trim_end(),
        format!("error: {subs}: the file is read as JSON Lines (by its name: .jsonl, .ndjson or .json), but its first line `student,exercise,part,answer` is a CSV header, not a JSON object; is it a CSV file saved with the wrong extension? Rename it to .csv and grade it again")
    );
}

/// A Google Forms export: a timestamp, the respondent's email, one column
/// per part titled with its ids and the question, and the form's score.
const FORM: &str = "Timestamp,Email Address,Name,p3.c5: The motion for c = 5,P3/C5-MOTION (regime),p3 c20 — x(t) for c = 20,Score
2026-12-01 10:00:00,ann@x.edu,Ann Lee,\"exp(-t/4)*(10*cos(sqrt(15)*t/4) + (10/sqrt(15))*sin(sqrt(15)*t/4))\",underdamped,10e^(-t)(1 + t),3
2026-12-01 10:05:00,bob@x.edu,\"Bob, Jr.\",10*cos(t),,\"10e^(-t), or
(1 + t)10e^(-t), I think\",1
2026-12-01 10:09:00,cy@x.edu,Cy,,Under-damped,,0
";

/// The same answers, a row per answer.
const FORM_LONG: &str = "student,exercise,part,answer
ann@x.edu,p3,c5,\"exp(-t/4)*(10*cos(sqrt(15)*t/4) + (10/sqrt(15))*sin(sqrt(15)*t/4))\"
ann@x.edu,p3,c5-motion,underdamped
ann@x.edu,p3,c20,10e^(-t)(1 + t)
bob@x.edu,p3,c5,10*cos(t)
bob@x.edu,p3,c5-motion,
bob@x.edu,p3,c20,\"10e^(-t), or
(1 + t)10e^(-t), I think\"
cy@x.edu,p3,c5,
cy@x.edu,p3,c5-motion,Under-damped
cy@x.edu,p3,c20,
";

#[test]
fn grade_reads_a_form_export_as_its_long_rows() {
    let dir = tempfile::tempdir().expect("temp dir");
    let wide = write(dir.path(), "form.csv", FORM);
    let long = write(dir.path(), "long.csv", FORM_LONG);
    for format in ["csv", "json", "gradebook"] {
        let (status, from_wide, err) = grade(&[
            "--exercises",
            EXERCISES,
            "--submissions",
            &wide,
            "--format",
            format,
        ]);
        assert_eq!(status, 0, "{err}");
        // The columns that name no part are listed once, and only they.
        let warning = "form.csv: read with a row per student; these columns name no part of a loaded exercise and are not read: `Timestamp`, `Name`, `Score`\n";
        assert!(err.contains(warning), "{err}");
        assert_eq!(err.matches("name no part").count(), 1, "{err}");
        let (status, from_long, err) = grade(&[
            "--exercises",
            EXERCISES,
            "--submissions",
            &long,
            "--format",
            format,
        ]);
        assert_eq!(status, 0, "{err}");
        assert!(!err.contains("name no part"), "{err}");
        if format != "json" {
            assert_eq!(from_wide, from_long, "--format {format}");
            continue;
        }
        // Alike but for the lines: a wide record's rows all carry its line.
        let lines_dropped = |report: &str| -> (Value, Vec<(String, String, Value)>) {
            let mut v: Value = serde_json::from_str(report).expect("JSON");
            let mut lines = Vec::new();
            for row in v["rows"].as_array_mut().expect("rows") {
                let line = row["line"].take();
                if !line.is_null() {
                    let who = row["student"].as_str().unwrap_or_default().to_string();
                    let part = row["part"].as_str().unwrap_or_default().to_string();
                    lines.push((who, part, line));
                }
            }
            (v, lines)
        };
        let (mut wide_report, wide_lines) = lines_dropped(&from_wide);
        let (long_report, _) = lines_dropped(&from_long);
        // The JSON report carries the warning too, and only the wide one has it.
        let warnings = wide_report
            .as_object_mut()
            .and_then(|o| o.remove("warnings"))
            .expect("the wide report's warnings");
        assert_eq!(warnings.as_array().map(Vec::len), Some(1));
        assert!(
            warnings[0]
                .as_str()
                .is_some_and(|w| w.ends_with(warning.trim_end())),
            "{warnings}"
        );
        assert!(long_report.get("warnings").is_none());
        assert_eq!(wide_report, long_report);
        let line_of = |who: &str, part: &str| {
            wide_lines
                .iter()
                .find(|(w, p, _)| w == who && p == part)
                .map(|(.., line)| line.clone())
        };
        assert_eq!(line_of("bob@x.edu", "c5"), Some(Value::from(3)));
        assert_eq!(line_of("bob@x.edu", "c20"), Some(Value::from(3)));
        assert_eq!(line_of("cy@x.edu", "c5-motion"), Some(Value::from(5)));
    }
    // What the shared report holds: the right answer, the empty cells as
    // answers not given, and the quoted cell with its comma and line break.
    let (_, out, _) = grade(&["--exercises", EXERCISES, "--submissions", &wide]);
    let rows = records(&out);
    let row = |student: &str, part: &str| -> &Vec<String> {
        let found: Vec<&Vec<String>> = rows
            .iter()
            .filter(|r| r[0] == student && r[1] == "p3" && r[2] == part)
            .collect();
        assert_eq!(found.len(), 1, "{student} {part}: {rows:#?}");
        found[0]
    };
    assert_eq!(row("ann@x.edu", "c5")[6], "true");
    assert_eq!(row("ann@x.edu", "c5-motion")[6], "true");
    assert_eq!(row("ann@x.edu", "c20")[6], "true");
    assert_eq!(row("bob@x.edu", "c5-motion")[8], "no answer was given");
    assert!(
        row("bob@x.edu", "c20")[8].contains("10e^(-t), or\n"),
        "{rows:#?}"
    );
    assert_eq!(row("cy@x.edu", "c5")[8], "no answer was given");
    assert_eq!(row("cy@x.edu", "c5-motion")[6], "true");
    // A part no column names is left out, as a part without a row is.
    assert_eq!(row("ann@x.edu", "c0")[7], "missing");
}

#[test]
fn grade_wide_rows_keep_their_line_and_attempts() {
    let dir = tempfile::tempdir().expect("temp dir");
    // Bob sent the form twice; the line between is short of a column.
    let form =
        "Email,p3.c5-motion,p3.c0\nbob,overdamped,10cos(t)\nann,underdamped\nbob,underdamped,\n";
    let wide = write(dir.path(), "form.csv", form);
    let (status, out, err) = grade(&[
        "--exercises",
        EXERCISES,
        "--submissions",
        &wide,
        "--format",
        "json",
    ]);
    assert_eq!(status, 0, "{err}");
    let report: Value = serde_json::from_str(&out).expect("JSON");
    let rows = report["rows"].as_array().expect("rows");
    let of = |student: &str, part: &str| -> Vec<&Value> {
        rows.iter()
            .filter(|r| r["student"] == student && r["part"] == part)
            .collect()
    };
    let ann: Vec<&Value> = rows.iter().filter(|r| r["student"] == "ann").collect();
    assert!(
        ann.iter().any(|r| r["status"] == "error"
            && r["line"] == 3
            && r["feedback"][0]
                .as_str()
                .is_some_and(|f| f == "line 3 has 2 fields where the header has 3; each line needs the student and a cell for every column of the header (which may be empty)")),
        "{ann:#?}"
    );
    // The later submission counts; its empty cell replaces nothing.
    let motion = of("bob", "c5-motion");
    let statuses: Vec<&str> = motion.iter().filter_map(|r| r["status"].as_str()).collect();
    assert_eq!(statuses, ["replaced", "graded"], "{motion:#?}");
    let c0 = of("bob", "c0");
    let statuses: Vec<&str> = c0.iter().filter_map(|r| r["status"].as_str()).collect();
    assert_eq!(statuses, ["graded", "not_counted"], "{c0:#?}");
}

#[test]
fn grade_refuses_wide_headers_that_cannot_be_read() {
    let dir = tempfile::tempdir().expect("temp dir");
    let cases = [
        (
            "Timestamp,Email Address,p3.c5: motion,p3.z: what\n",
            "the CSV header's column 4 `p3.z: what` names exercise `p3` but none of its parts, which are c0, c0-motion, c5, c5-motion, c10, c10-motion, c20, c20-motion, c25, c25-motion, c30, c30-motion; name the column `p3.PART`",
        ),
        (
            "Email Address,p3.c5: motion,P3 C5 (again)\n",
            "the CSV header names part `c5` of exercise `p3` twice (columns 2 `p3.c5: motion` and 3 `P3 C5 (again)`); which one is meant cannot be known: rename or delete one",
        ),
        (
            "Timestamp,Email Address,Question 1\n",
            "the CSV header must name the columns student,exercise,part,answer (or, for one row per student, a column per part named by the exercise and part ids, as `p3.c0` or `p3 c0: question`; none names a loaded exercise's part); `exercise` is missing",
        ),
    ];
    for (header, message) in cases {
        let file = write(dir.path(), "form.csv", &format!("{header}ann,1,2,3\n"));
        let (status, out, err) = grade(&["--exercises", EXERCISES, "--submissions", &file]);
        assert_eq!(status, 2, "{header}: {out}");
        assert!(err.contains(message), "{header}: {err}");
    }
}
