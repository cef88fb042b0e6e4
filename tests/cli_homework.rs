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
    // A number part's formula, then the same with the student's numbers written
    // in (exactly: a root or π left as they are), then its value.
    let period = key
        .lines()
        .skip_while(|l| !l.starts_with("== T:"))
        .nth(1)
        .expect("the period's key line");
    let (formula, rest) = period.split_once(" = ").expect(period);
    assert_eq!(formula, "2*pi/sqrt(k/m - c^2/(4*m^2))", "{period}");
    assert!(
        rest.contains('π') && rest.contains(" ≈ ") && rest.ends_with(" s"),
        "{period}"
    );
    assert!(!rest.contains('m') && !rest.contains('k'), "{period}");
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
fn sheets_for_ids_too_long_for_a_file_name() {
    // 300 bytes is more than a file name may hold: the sheet's name keeps the
    // start and a hash of the whole id, so ids that start alike stay apart.
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = ("é".repeat(150), format!("{}x", "é".repeat(150)));
    let out = sheets(
        dir.path(),
        &format!("student\n{a}\n{b}\nshort\n"),
        "markdown",
    );
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let mut names: Vec<String> = std::fs::read_dir(dir.path().join("out"))
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    assert_eq!(names.len(), 3, "{names:?}");
    assert!(names.contains(&"short.md".to_string()));
    for name in names.iter().filter(|n| n.starts_with('é')) {
        assert!(name.len() <= 140, "{} bytes: {name}", name.len());
        let sheet = std::fs::read_to_string(dir.path().join("out").join(name)).unwrap();
        assert!(sheet.contains(&a), "the sheet names its student in full");
    }
}

#[test]
fn sheets_never_replace_the_roster_or_an_exercise_file() {
    // A roster kept in the output directory under a student's name: a sheet
    // for that student would replace it. Refused before any sheet is written.
    let dir = tempfile::tempdir().unwrap();
    let out_dir = dir.path().join("out");
    std::fs::create_dir(&out_dir).unwrap();
    let roster = out_dir.join("alice.md");
    let roster_text = "student\nbob\nalice\n";
    std::fs::write(&roster, roster_text).unwrap();
    let out = run(&[
        "exercises",
        "--exercises",
        "@homework",
        "sheets",
        "--roster",
        roster.to_str().unwrap(),
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = text(&out.stderr);
    assert!(
        err.contains("alice.md is the input file") && err.contains("nothing was written"),
        "{err}"
    );
    assert_eq!(std::fs::read_to_string(&roster).unwrap(), roster_text);
    assert!(!out_dir.join("bob.md").exists(), "no sheet was written");
    // An exercise file named like a sheet, in LaTeX: refused too.
    let exercise = out_dir.join("bob.tex");
    std::fs::copy(format!("{HOMEWORK}/hw-p6.toml"), &exercise).unwrap();
    let roster = dir.path().join("roster.csv");
    std::fs::write(&roster, "student\nbob\n").unwrap();
    let out = run(&[
        "exercises",
        "--exercises",
        exercise.to_str().unwrap(),
        "sheets",
        "--roster",
        roster.to_str().unwrap(),
        "--out",
        out_dir.to_str().unwrap(),
        "--format",
        "latex",
    ]);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out.stderr));
    assert!(text(&out.stderr).contains("bob.tex is the input file"));
    assert_eq!(
        std::fs::read(&exercise).unwrap(),
        std::fs::read(format!("{HOMEWORK}/hw-p6.toml")).unwrap()
    );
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

/// Writes `files` (name, text) into `dir` and returns `dir/out` for sheets.
fn write_files(dir: &Path, files: &[(&str, &str)]) {
    for (name, body) in files {
        std::fs::write(dir.join(name), body).unwrap();
    }
}

#[test]
fn exercises_refuse_the_files_grade_refuses() {
    // Each file loads (its TOML and keys are right) but a reference cannot be
    // prepared: `grade` refuses it with file:line, and so must show, key and sheets.
    let cases = [
        (
            "eq.toml",
            "id = \"eq\"\ntitle = \"T\"\n\n[[part]]\nid = \"x\"\nkind = \"function\"\nequation = \"m*x'' + c*x' + k*x = \"\nx0 = \"1\"\nv0 = \"0\"\n",
            "eq.toml:7:",
        ),
        (
            "name.toml",
            "id = \"name\"\ntitle = \"T\"\n\n[[part]]\nid = \"x\"\nkind = \"function\"\nequation = \"x'' + x = 0\"\nx0 = \"q0\"\nv0 = \"0\"\n",
            // The unknown name is blamed on x0's line.
            "name.toml:8:",
        ),
        (
            "inf.toml",
            "id = \"inf\"\ntitle = \"T\"\n\n[[part]]\nid = \"n\"\nkind = \"number\"\nanswer = \"1/0\"\n",
            "inf.toml:7:",
        ),
    ];
    for (name, body, place) in cases {
        let dir = tempfile::tempdir().unwrap();
        write_files(
            dir.path(),
            &[
                (name, body),
                ("class.csv", "student,exercise,part,answer\nann,x,x,1\n"),
                ("roster.csv", "student\nann\n"),
            ],
        );
        let file = dir.path().join(name);
        let file = file.to_str().unwrap();
        let id = name.trim_end_matches(".toml");
        let path = |n: &str| dir.path().join(n).to_str().unwrap().to_string();
        let grade = run(&[
            "grade",
            "--exercises",
            file,
            "--submissions",
            &path("class.csv"),
        ]);
        assert_eq!(grade.status.code(), Some(2), "{name}: grade");
        let refusal = text(&grade.stderr);
        assert!(refusal.contains(place), "{name}: {refusal}");
        for args in [
            vec!["show", id],
            vec!["show", id, "--student", "ann"],
            vec!["key", id],
            vec!["key", id, "--student", "ann"],
            vec!["list"],
            vec![
                "sheets",
                "--roster",
                &path("roster.csv"),
                "--out",
                &path("out"),
            ],
        ] {
            let mut all = vec!["exercises", "--exercises", file];
            all.extend(&args);
            let out = run(&all);
            assert_eq!(out.status.code(), Some(2), "{name}: {args:?}");
            assert_eq!(text(&out.stderr), refusal, "{name}: {args:?}");
            assert!(out.stdout.is_empty(), "{name}: {args:?}");
        }
        assert!(!dir.path().join("out").exists(), "{name}: no sheets");
    }
}

#[test]
fn roster_lines_never_merge_or_vanish() {
    let dir = tempfile::tempdir().unwrap();
    // An unterminated quote: an error at its line, and no sheet at all.
    for (roster, place) in [
        ("student\n\"unterminated\nbob\n", "roster.csv: line 2 "),
        ("student,name\n\"s1,Ann\ns2,Bo\n", "roster.csv: line 2 "),
        // A quoted id over two lines reads as one record, but an id is one line.
        ("student\n\"ann\nbob\"\n", "roster.csv: line 2:"),
        // An empty or blank student on a line that holds something else.
        ("student,name\ns1,Ann\n,Nobody\n", "roster.csv: line 3:"),
        ("student,name\ns1,Ann\n   ,Nobody\n", "roster.csv: line 3:"),
        // A line without the student column at all.
        ("name,student\nAnn\n", "roster.csv: line 2:"),
    ] {
        let out = sheets(dir.path(), roster, "markdown");
        let err = text(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{roster:?}: {err}");
        assert!(err.contains(place), "{roster:?}: {err}");
        assert!(
            !dir.path().join("out").exists(),
            "{roster:?}: nothing written"
        );
    }
    // Lines of nothing but separators are skipped, each named in a warning.
    let out = sheets(
        dir.path(),
        "student,name\ns1,Ann\n,\n , \ns2,Bo\n",
        "markdown",
    );
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{err}");
    assert!(err.contains("lines 3 and 4"), "{err}");
    assert!(err.contains("wrote 2 sheets"), "{err}");
}

#[test]
fn student_ids_are_trimmed_alike_everywhere() {
    let cmd = |action: &str, student: &str| {
        let out = run(&[
            "exercises",
            "--exercises",
            "@homework",
            action,
            "hw-underdamped",
            "--student",
            student,
        ]);
        assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
        text(&out.stdout)
    };
    assert_eq!(cmd("show", " s001 "), cmd("show", "s001"));
    assert_eq!(cmd("key", " s001 "), cmd("key", "s001"));
    // A roster with spaces around the id gives the same sheet as show.
    let dir = tempfile::tempdir().unwrap();
    let out = sheets(dir.path(), "student\n  s001 \n", "markdown");
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let sheet = std::fs::read_to_string(dir.path().join("out/s001.md")).unwrap();
    assert!(sheet.starts_with("# Homework for s001\n"), "{sheet}");
    // ... and `grade --student " s001 "` grades s001 against the same draw.
    let key = cmd("key", "s001");
    let t = key
        .lines()
        .skip_while(|l| !l.starts_with("== T:"))
        .nth(1)
        .unwrap()
        .split('≈')
        .nth(1)
        .unwrap()
        .trim()
        .to_string();
    let submissions = dir.path().join("one.csv");
    std::fs::write(
        &submissions,
        format!("exercise,part,answer\nhw-underdamped,T,{t}\n"),
    )
    .unwrap();
    let out = run(&[
        "grade",
        "--exercises",
        "@homework",
        "--submissions",
        submissions.to_str().unwrap(),
        "--student",
        " s001 ",
        "--assignment",
        "hw-underdamped",
        "--format",
        "json",
    ]);
    let report: Value = serde_json::from_slice(&out.stdout).unwrap();
    let row = report["rows"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["part"] == "T")
        .cloned()
        .unwrap();
    assert_eq!(row["student"], "s001", "{row:#}");
    assert_eq!(row["correct"], true, "{row:#}");
}

/// A one-exercise file whose statement and prompts hold Markdown and LaTeX
/// specials and non-ASCII text.
const SPECIALS: &str = r#"id = "specials"
title = "Stars *and* _bars_ — José's pendulum"
source = "Section 8.5 [draft]"
statement = """
The pendulum: m*x'' = -k*x, so (g/l)*x = 0 (l in metres), with x(0) = 5*pi/180.
# not a heading, <b>not bold</b>, a\\b, `tick`, x_1 and x_2, [link](x).
> not a quote; c^2 > 4mk and c^2 < 4mk; ± 2 mm; 3·2; τ and ω; é à ü ß.
- not a list
1. not a list either

    m*x'' + c*x' + k*x = 0
"""

[[part]]
id = "a"
prompt = "Is c^2 > 4*m*k? Write *yes* or _no_ (± nothing), for José"
kind = "regime"
equation = "x'' + x = 0"
"#;

fn specials_sheet(format: &str, roster: &str) -> (Output, tempfile::TempDir) {
    let dir = tempfile::tempdir().unwrap();
    write_files(
        dir.path(),
        &[("specials.toml", SPECIALS), ("roster.csv", roster)],
    );
    let path = |n: &str| dir.path().join(n).to_str().unwrap().to_string();
    let out = run(&[
        "exercises",
        "--exercises",
        &path("specials.toml"),
        "sheets",
        "--roster",
        &path("roster.csv"),
        "--out",
        &path("out"),
        "--format",
        format,
    ]);
    (out, dir)
}

#[test]
fn markdown_sheets_escape_what_markdown_would_read() {
    let (out, dir) = specials_sheet("markdown", "student\n*ann*\n");
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(text(&out.stderr).contains("wrote 1 sheet (1 exercise each)"));
    let md = std::fs::read_to_string(dir.path().join("out/_ann_.md")).unwrap();
    insta::assert_snapshot!("sheet_markdown_specials", md);
    for escaped in [
        "# Homework for \\*ann\\*",
        "Stars \\*and\\* \\_bars\\_",
        "m\\*x'' = -k\\*x, so (g/l)\\*x = 0 (l in metres), with x(0) = 5\\*pi/180.",
        "\\# not a heading, \\<b>not bold\\</b>, a\\\\b, \\`tick\\`, x\\_1 and x\\_2, \\[link\\](x).",
        "\\> not a quote; c^2 > 4mk and c^2 < 4mk;",
        "\\- not a list",
        "1\\. not a list either",
        "Write \\*yes\\* or \\_no\\_",
        "*Section 8.5 \\[draft\\]*",
    ] {
        assert!(md.contains(escaped), "{escaped}\n{md}");
    }
    // The indented line is a code block, shown as typed.
    assert!(md.contains("\n\n    m*x'' + c*x' + k*x = 0"), "{md}");
}

#[test]
fn latex_sheets_print_every_character_with_pdflatex() {
    let (out, dir) = specials_sheet("latex", "student\nJosé\n");
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let tex = std::fs::read_to_string(dir.path().join("out/José.tex")).unwrap();
    insta::assert_snapshot!("sheet_latex_specials", tex);
    assert!(tex.contains("\\usepackage[T1]{fontenc}"), "{tex}");
    assert!(tex.contains("\\usepackage[utf8]{inputenc}"), "{tex}");
    assert!(!tex.contains("\\symbol"), "{tex}");
    assert!(tex.is_ascii(), "{tex}");
    for written in [
        "c\\^{}2 \\textgreater{} 4mk and c\\^{}2 \\textless{} 4mk",
        "$\\pm$ 2 mm; 3$\\cdot$2; $\\tau$ and $\\omega$; \\'{e} \\`{a} \\\"{u} \\ss{}.",
        "Homework for Jos\\'{e}}",
        "\\item{} Is c\\^{}2 \\textgreater{} 4*m*k?",
    ] {
        assert!(tex.contains(written), "{written}\n{tex}");
    }
}

#[test]
fn sheet_file_names_keep_letters_and_clash_case_insensitively() {
    let dir = tempfile::tempdir().unwrap();
    let out = sheets(dir.path(), "student\nJosé\nJosè\nZoë\n", "markdown");
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    for name in ["José.md", "Josè.md", "Zoë.md"] {
        assert!(dir.path().join("out").join(name).exists(), "{name}");
    }
    for (roster, both) in [
        ("student\nAlice\nalice\n", "`Alice` and `alice`"),
        ("student\nÉmile\némile\n", "`Émile` and `émile`"),
        ("student\na/b\nA_B\n", "`a/b` and `A_B`"),
    ] {
        let dir = tempfile::tempdir().unwrap();
        let out = sheets(dir.path(), roster, "markdown");
        let err = text(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{roster}: {err}");
        assert!(
            err.contains(both) && err.contains("would both be written"),
            "{roster}: {err}"
        );
        assert!(!dir.path().join("out").exists());
    }
}

#[test]
fn a_student_id_in_either_unicode_form_is_one_student() {
    // `José` with a precomposed é (NFC) and with e and a combining accent
    // (NFD, as macOS writes it): one student, one draw, one sheet name.
    let (nfc, nfd) = ("Jos\u{e9}", "Jose\u{301}");
    let show = |student: &str| {
        let out = run(&[
            "exercises",
            "--exercises",
            "@homework",
            "show",
            "hw-p6",
            "--student",
            student,
        ]);
        assert_eq!(out.status.code(), Some(0));
        text(&out.stdout)
    };
    assert_eq!(show(nfc), show(nfd));
    let dir = tempfile::tempdir().unwrap();
    let out = sheets(dir.path(), &format!("student\n{nfd}\n"), "markdown");
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(dir.path().join("out").join(format!("{nfc}.md")).exists());
    // Rows in both forms are one student's, graded against one draw.
    let subs = dir.path().join("subs.csv");
    std::fs::write(
        &subs,
        format!("student,exercise,part,answer\n{nfc},hw-p6,a,1\n{nfd},hw-p6,b,2\n"),
    )
    .unwrap();
    let out = run(&[
        "grade",
        "--exercises",
        &format!("{HOMEWORK}/hw-p6.toml"),
        "--submissions",
        subs.to_str().unwrap(),
        "--format",
        "json",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let v: Value = serde_json::from_str(&text(&out.stdout)).unwrap();
    let students = v["students"].as_array().unwrap();
    assert_eq!(students.len(), 1, "{students:?}");
    assert_eq!(students[0]["student"], nfc);
}

/// A drawn reference that is not a real number for some students' numbers
/// (√(c² − 4mk) for an underdamped draw) passes the loader's check of the
/// specimen draw, but `sheets` prepares every roster student's version as
/// `grade` does and refuses the roster, naming the student and the part, so
/// no sheet that cannot be graded is handed out; and `grade`'s row for such a
/// student names neither the file nor the reference's formula, which a
/// student reading it must not see, only the command that shows the reason.
#[test]
fn a_version_that_cannot_be_graded_is_never_handed_out() {
    let dir = tempfile::tempdir().unwrap();
    let exercise = r#"id = "door"
title = "A door closer"
seed = "probe"
statement = "m = {m}, c = {c}, k = {k}"
[draw]
m = { range = [1, 4] }
k = { range = [1, 6] }
c = { range = [2, 14], step = 2 }
[[part]]
id = "gap"
prompt = "sqrt(c^2 - 4mk)"
kind = "number"
answer = "sqrt(c^2 - 4*m*k)"
"#;
    let file = dir.path().join("door.toml");
    std::fs::write(&file, exercise).unwrap();
    let file = file.to_str().unwrap();
    // Who draws an underdamped version, and who does not: the key of one that
    // cannot be graded is an error naming the student, the part and the reason.
    let overdamped = |student: &str| {
        let key = run(&[
            "exercises",
            "--exercises",
            file,
            "key",
            "door",
            "--student",
            student,
        ]);
        if key.status.success() {
            return true;
        }
        assert_eq!(key.status.code(), Some(2), "{key:?}");
        assert!(key.stdout.is_empty(), "{key:?}");
        let said = text(&key.stderr);
        assert!(
            said.starts_with(&format!(
                "error: student `{student}`'s version of exercise `door` part `gap` cannot be graded: "
            )) && said.contains("not a finite real number"),
            "{said}"
        );
        false
    };
    let students: Vec<String> = (0..40).map(|i| format!("s{i}")).collect();
    let bad = students
        .iter()
        .find(|s| !overdamped(s))
        .expect("an underdamped draw");
    let good = students
        .iter()
        .find(|s| overdamped(s))
        .expect("an overdamped draw");
    // `show` hands out no version that cannot be graded either.
    let show = |student: &str| {
        run(&[
            "exercises",
            "--exercises",
            file,
            "show",
            "door",
            "--student",
            student,
        ])
    };
    let refused = show(bad);
    assert_eq!(refused.status.code(), Some(2), "{refused:?}");
    assert!(refused.stdout.is_empty(), "{refused:?}");
    assert!(text(&refused.stderr).starts_with(&format!(
        "error: student `{bad}`'s version of exercise `door` part `gap` cannot be graded: "
    )));
    assert_eq!(show(good).status.code(), Some(0));
    let roster = dir.path().join("roster.csv");
    std::fs::write(&roster, format!("student\n{good}\n{bad}\n")).unwrap();
    let out_dir = dir.path().join("sheets");
    let out = run(&[
        "exercises",
        "--exercises",
        file,
        "sheets",
        "--roster",
        roster.to_str().unwrap(),
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let said = text(&out.stderr);
    assert!(
        said.contains(&format!("student `{bad}`, door part `gap`"))
            && said.contains("no sheets were written"),
        "{said}"
    );
    assert!(!out_dir.exists() || std::fs::read_dir(&out_dir).unwrap().next().is_none());

    let submissions = dir.path().join("answers.csv");
    std::fs::write(&submissions, "exercise,part,answer\ndoor,gap,1\n").unwrap();
    for policy in ["verdict", "hint", "full"] {
        let out = run(&[
            "grade",
            "--exercises",
            file,
            "--submissions",
            submissions.to_str().unwrap(),
            "--student",
            bad,
            "--feedback",
            policy,
        ]);
        let report = text(&out.stdout);
        assert!(report.contains("cannot be graded"), "{report}");
        assert!(
            report.contains(&format!("oscillate exercises key door --student '{bad}'")),
            "{report}"
        );
        assert!(
            !report.contains("sqrt(c^2") && !report.contains("door.toml"),
            "{policy}: {report}"
        );
    }
}

/// An exercise of the built-in homework set asked for without `--exercises
/// @homework` is an error (show) or error rows (grade) that say where it is,
/// and how to load it beside the default set the other rows answer.
#[test]
fn an_exercise_of_a_set_not_loaded_is_pointed_to() {
    let show = run(&["exercises", "show", "hw-p3", "--student", "s001"]);
    assert_eq!(show.status.code(), Some(2));
    let err = text(&show.stderr);
    assert!(
        err.contains("no exercise `hw-p3`")
            && err
                .contains("`hw-p3` is in the built-in set @homework: add `--exercises @homework`"),
        "{err}"
    );
    // And the other way round: a section exercise with only the homework set.
    let show = run(&["exercises", "--exercises", "@homework", "show", "p3"]);
    assert!(
        text(&show.stderr).contains("`p3` is in the built-in set @section"),
        "{}",
        text(&show.stderr)
    );
    // A name in no set gets no pointer.
    let show = run(&["exercises", "show", "hw-nothing"]);
    assert!(!text(&show.stderr).contains("built-in set"));

    let dir = tempfile::tempdir().expect("temp dir");
    let mixed = dir.path().join("mixed.csv");
    std::fs::write(
        &mixed,
        "student,exercise,part,answer\ns001,hw-p3,c0-motion,underdamped\ns001,p1,g,9.9\ns002,hw-p6,T,84 min\n",
    )
    .expect("writes");
    let graded = run(&["grade", "--submissions", mixed.to_str().unwrap()]);
    let err = text(&graded.stderr);
    assert!(
        err.contains("rows name `hw-p3`, `hw-p6` of the built-in set @homework, which was not loaded, so they are error rows: grade with --exercises @section --exercises @homework"),
        "{err}"
    );
    let report = text(&graded.stdout);
    assert!(
        report.contains("s001,hw-p3,c0-motion,0,0,0,false,error,\"unknown exercise `hw-p3`;"),
        "{report}"
    );
    // Only homework rows: loading the homework set alone is enough.
    let only = dir.path().join("only.csv");
    std::fs::write(
        &only,
        "student,exercise,part,answer\ns001,hw-p3,c0-motion,underdamped\n",
    )
    .expect("writes");
    let err = text(&run(&["grade", "--submissions", only.to_str().unwrap()]).stderr);
    assert!(err.contains("grade with --exercises @homework"), "{err}");
    assert!(!err.contains("--exercises @section"), "{err}");
}

/// A student whose draw of a grid too large to check whole makes a placeholder
/// undefined (`tests/exercise_format.rs`, [`crate::exercise_format::SAMPLED`]) is
/// named with the exercise and the placeholder by `show`, `key` and `sheets`
/// (exit 2, nothing written), and gets an error row in `grade`; others are
/// unaffected.
#[test]
fn a_students_draw_without_a_value_is_an_error_naming_them() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("sampled.toml");
    std::fs::write(&file, crate::exercise_format::SAMPLED).unwrap();
    let file = file.to_str().unwrap();
    let bad = crate::exercise_format::sampled_bad_student();
    let expected = format!(
        "error: student `{bad}`'s version of exercise `sampled` cannot be filled in: {file}:4: `statement`: the placeholder `{{1/((m - 7)^2 + (k - 11)^2)}}` has no value"
    );
    for action in ["show", "key"] {
        let out = run(&[
            "exercises",
            "--exercises",
            file,
            action,
            "sampled",
            "--student",
            &bad,
        ]);
        assert_eq!(out.status.code(), Some(2), "{action}: {out:?}");
        assert!(out.stdout.is_empty(), "{action}: {out:?}");
        let said = text(&out.stderr);
        assert!(said.starts_with(&expected), "{action}: {said}");
        let good = run(&[
            "exercises",
            "--exercises",
            file,
            action,
            "sampled",
            "--student",
            "s0",
        ]);
        assert_eq!(good.status.code(), Some(0), "{action}: {good:?}");
        let shown = text(&good.stdout);
        assert!(!shown.contains("inf") && !shown.contains("NaN"), "{shown}");
    }
    let roster = dir.path().join("roster.csv");
    std::fs::write(&roster, format!("student\ns0\n{bad}\n")).unwrap();
    let out_dir = dir.path().join("sheets");
    let out = run(&[
        "exercises",
        "--exercises",
        file,
        "sheets",
        "--roster",
        roster.to_str().unwrap(),
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2), "{out:?}");
    let said = text(&out.stderr);
    assert!(
        said.contains(&format!("student `{bad}`, sampled part `T`"))
            && said.contains("placeholder `{1/((m - 7)^2 + (k - 11)^2)}` has no value")
            && said.contains("no sheets were written"),
        "{said}"
    );
    assert!(!out_dir.exists() || std::fs::read_dir(&out_dir).unwrap().next().is_none());
    let submissions = dir.path().join("answers.csv");
    std::fs::write(&submissions, "exercise,part,answer\nsampled,T,1\n").unwrap();
    let out = run(&[
        "grade",
        "--exercises",
        file,
        "--submissions",
        submissions.to_str().unwrap(),
        "--student",
        &bad,
        "--format",
        "json",
    ]);
    let report: Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let rows = report["rows"].as_array().expect("rows");
    assert_eq!(rows.len(), 1, "{report}");
    assert_eq!(rows[0]["student"], bad.as_str());
    assert_eq!(rows[0]["status"], "error", "{report}");
    assert_eq!(
        rows[0]["feedback"][0],
        format!("this student's version of the exercise cannot be graded: the statement's placeholder `{{1/((m - 7)^2 + (k - 11)^2)}}` has no value for their numbers (see: oscillate exercises show sampled --student '{bad}')").as_str(),
        "{report}"
    );
}
