//! The homework commands as a real binary: `exercises show|key --student`, `exercises
//! sheets` (snapshotted, Markdown and LaTeX), `--seed`, and `grade` echoing each
//! student's draw.

use serde_json::Value;
use std::path::Path;
use std::process::{Command, Output};

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_oscillate"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8(bytes.to_vec()).expect("UTF-8")
}

const HOMEWORK: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/exercises/homework");

#[test]
fn show_and_key_a_students_version() {
    let show = |student: &str| {
        run(&[
            "exercises",
            "--exercises",
            "@homework",
            "show",
            "hw-underdamped",
            "--student",
            student,
        ])
    };
    let a = show("s001");
    assert_eq!(a.status.code(), Some(0), "{}", text(&a.stderr));
    let a = text(&a.stdout);
    assert_eq!(
        a,
        text(&show("s001").stdout),
        "the same student sees the same numbers"
    );
    assert_ne!(a, text(&show("s002").stdout));
    assert!(a.contains("m = ") && !a.contains("{m}"), "{a}");
    // The embedded set and the folder are the same files.
    let from_dir = run(&[
        "exercises",
        "--exercises",
        HOMEWORK,
        "show",
        "hw-underdamped",
        "--student",
        "s001",
    ]);
    assert_eq!(a, text(&from_dir.stdout));
    // Without a student, the template and how to see a version.
    let plain = text(
        &run(&[
            "exercises",
            "--exercises",
            "@homework",
            "show",
            "hw-underdamped",
        ])
        .stdout,
    );
    assert!(
        plain.contains("{m}") && plain.contains("--student"),
        "{plain}"
    );
    // The key: the student's numbers and solve's steps with them.
    let key = run(&[
        "exercises",
        "--exercises",
        "@homework",
        "key",
        "hw-underdamped",
        "--student",
        "s001",
    ]);
    assert_eq!(key.status.code(), Some(0), "{}", text(&key.stderr));
    let key = text(&key.stdout);
    assert!(key.contains("for s001: m = "), "{key}");
    assert!(
        key.contains("(8.5.31)") && key.contains("underdamped"),
        "{key}"
    );
    // A key of a drawn exercise needs the student.
    let out = run(&[
        "exercises",
        "--exercises",
        "@homework",
        "key",
        "hw-underdamped",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("--student"));
    // --seed changes every student's numbers.
    let seeded = run(&[
        "exercises",
        "--exercises",
        "@homework",
        "--seed",
        "spring-2028",
        "show",
        "hw-underdamped",
        "--student",
        "s001",
    ]);
    assert_ne!(a, text(&seeded.stdout));
    // An unknown built-in set.
    let out = run(&["exercises", "--exercises", "@nothing", "list"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("@section and @homework"));
}

fn sheets(dir: &Path, roster: &str, format: &str) -> Output {
    let roster_path = dir.join("roster.csv");
    std::fs::write(&roster_path, roster).unwrap();
    run(&[
        "exercises",
        "--exercises",
        &format!("{HOMEWORK}/hw-underdamped.toml"),
        "--exercises",
        &format!("{HOMEWORK}/hw-p6.toml"),
        "sheets",
        "--roster",
        roster_path.to_str().unwrap(),
        "--out",
        dir.join("out").to_str().unwrap(),
        "--format",
        format,
    ])
}

#[test]
fn sheets_for_a_roster() {
    let dir = tempfile::tempdir().unwrap();
    let roster = "name,student,email\nAda,s001,a@x\nBo,s002,b@x\n,,\n";
    let out = sheets(dir.path(), roster, "markdown");
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let read = |name: &str| std::fs::read_to_string(dir.path().join("out").join(name)).unwrap();
    insta::assert_snapshot!("sheet_markdown_s001", read("s001.md"));
    insta::assert_snapshot!("sheet_markdown_s002", read("s002.md"));
    let out = sheets(dir.path(), roster, "latex");
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let tex = read("s001.tex");
    insta::assert_snapshot!("sheet_latex_s001", tex);
    assert!(tex.is_ascii(), "LaTeX sheets are plain ASCII");
    // The same roster gives the same bytes.
    let again = sheets(dir.path(), roster, "latex");
    assert_eq!(again.status.code(), Some(0));
    assert_eq!(tex, read("s001.tex"));
    // Roster errors: no student column, a student twice, ids that collide as files.
    for (bad, why) in [
        ("name\nAda\n", "`student` column"),
        ("student\ns1\ns1\n", "listed twice"),
        ("student\na/b\na_b\n", "would both be written"),
        ("student\n", "names no student"),
    ] {
        let out = sheets(dir.path(), bad, "markdown");
        assert_eq!(out.status.code(), Some(2), "{bad}");
        assert!(
            text(&out.stderr).contains(why),
            "{bad}: {}",
            text(&out.stderr)
        );
    }
}

#[test]
fn grade_checks_each_student_against_their_draw() {
    let dir = tempfile::tempdir().unwrap();
    let file = format!("{HOMEWORK}/hw-p6.toml");
    // The key for s001 with the default seed, from the key command.
    let key = text(
        &run(&[
            "exercises",
            "--exercises",
            &file,
            "key",
            "hw-p6",
            "--student",
            "s001",
        ])
        .stdout,
    );
    let trip_line = key
        .lines()
        .skip_while(|l| !l.starts_with("== trip"))
        .nth(1)
        .unwrap()
        .to_string();
    // `2*pi*sqrt(Rm/g)/60 ≈ 95.1234 min`: the value after ≈, in minutes.
    let minutes: f64 = trip_line
        .split('≈')
        .nth(1)
        .unwrap()
        .split_whitespace()
        .next()
        .unwrap()
        .parse()
        .unwrap();
    let seconds = format!("{:.1} s", minutes * 60.0);
    let submissions = dir.path().join("class.csv");
    std::fs::write(
        &submissions,
        format!(
            "student,exercise,part,answer\ns001,hw-p6,trip,{seconds}\ns002,hw-p6,trip,{seconds}\n"
        ),
    )
    .unwrap();
    let grade = |extra: &[&str]| {
        let mut args = vec![
            "grade",
            "--exercises",
            &file,
            "--submissions",
            submissions.to_str().unwrap(),
            "--format",
            "json",
        ];
        args.extend(extra);
        let out = run(&args);
        assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
        serde_json::from_slice::<Value>(&out.stdout).unwrap()
    };
    let report = grade(&[]);
    let row = |report: &Value, student: &str| {
        report["rows"]
            .as_array()
            .unwrap()
            .iter()
            .find(|r| r["student"] == student && r["part"] == "trip")
            .cloned()
            .unwrap()
    };
    let own = row(&report, "s001");
    assert_eq!(own["correct"], true, "{own:#}");
    assert!(
        own["draw"]["R"].is_string() && own["draw"]["g"].is_string(),
        "{own:#}"
    );
    // s002 typed s001's number: wrong for their own planet.
    assert_eq!(row(&report, "s002")["correct"], false);
    // Another seed, other planets: s001's answer is wrong there.
    let reseeded = grade(&["--seed", "another-course"]);
    assert_eq!(row(&reseeded, "s001")["correct"], false);
    assert_ne!(row(&reseeded, "s001")["draw"], own["draw"]);
    // Under the default `hint` policy the feedback does not repeat them.
    assert!(!own["feedback"].to_string().contains("your numbers"));
}
