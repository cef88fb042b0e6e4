//! `grade`'s reports as a real binary. Safe to write: `--out` never
//! overwrites an input, devices and FIFOs are written in place, a failed or
//! killed write leaves the previous report and no temporary file, a closed
//! pipe ends every command quietly. Safe to open: no cell starts like a
//! formula, control and bidirectional characters are escaped, echoes are
//! capped. Usable: only the exercises submitted (or `--assignment`) are
//! graded, `score`/`max_score` columns, the gradebook, and Gradescope's
//! results.json, also through the autograder script.

use serde_json::Value;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

const BIN: &str = env!("CARGO_BIN_EXE_oscillate");
const EXERCISES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/exercises");
const HOSTILE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/hostile");

fn run(args: &[&str]) -> Output {
    Command::new(BIN)
        .args(args)
        .output()
        .expect("the binary runs")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8(bytes.to_vec()).expect("UTF-8")
}

fn hostile(name: &str) -> String {
    format!("{HOSTILE}/{name}")
}

fn records(csv_text: &str) -> Vec<Vec<String>> {
    let mut reader = csv::ReaderBuilder::new()
        .flexible(true)
        .has_headers(false)
        .from_reader(csv_text.as_bytes());
    reader
        .records()
        .map(|r| r.expect("valid CSV").iter().map(str::to_string).collect())
        .collect()
}

/// A small class of two students, enough for a report of a few kilobytes.
const CLASS: &str =
    "student,exercise,part,answer\nann,p3,c0,10cos(t)\nann,p1,g,10.07\nbob,p3,c5,10*cos(t)\n";

fn names_in(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = fs::read_dir(dir)
        .expect("readable")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

fn grade_to(subs: &Path, out: &Path, extra: &[&str]) -> Output {
    let mut args = vec![
        "grade",
        "--exercises",
        EXERCISES,
        "--submissions",
        subs.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend(extra);
    run(&args)
}

#[test]
fn out_that_is_an_input_is_refused_and_the_input_untouched() {
    let dir = tempfile::tempdir().unwrap();
    let root = dir.path();
    let subs = root.join("class.csv");
    fs::write(&subs, CLASS).unwrap();
    fs::create_dir(root.join("ex")).unwrap();
    let exercise = root.join("ex/p3.toml");
    fs::copy(format!("{EXERCISES}/p3.toml"), &exercise).unwrap();
    fs::copy(format!("{EXERCISES}/p1.toml"), root.join("ex/p1.toml")).unwrap();
    std::os::unix::fs::symlink(&subs, root.join("link.csv")).unwrap();
    fs::hard_link(&subs, root.join("hard.csv")).unwrap();
    let before = names_in(root);
    let exercise_text = fs::read(&exercise).unwrap();
    let ex_dir = root.join("ex");
    let cases: Vec<(Vec<&str>, PathBuf)> = vec![
        (vec!["--exercises", ex_dir.to_str().unwrap()], subs.clone()),
        (
            vec!["--exercises", ex_dir.to_str().unwrap()],
            root.join("link.csv"),
        ),
        (
            vec!["--exercises", ex_dir.to_str().unwrap()],
            root.join("hard.csv"),
        ),
        (
            vec!["--exercises", ex_dir.to_str().unwrap()],
            root.join("ex/../class.csv"),
        ),
        // An exercise file inside a directory given, and one given itself.
        (
            vec!["--exercises", ex_dir.to_str().unwrap()],
            exercise.clone(),
        ),
        (
            vec!["--exercises", exercise.to_str().unwrap()],
            exercise.clone(),
        ),
    ];
    for (exercises, out) in cases {
        let mut args = vec!["grade"];
        args.extend(&exercises);
        args.extend([
            "--submissions",
            subs.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        let result = run(&args);
        assert_eq!(result.status.code(), Some(2), "{out:?}");
        let err = text(&result.stderr);
        assert!(
            err.contains("is the input file") && err.contains("nothing was written"),
            "{err}"
        );
        assert!(result.stdout.is_empty());
        assert_eq!(fs::read_to_string(&subs).unwrap(), CLASS, "{out:?}");
        assert_eq!(fs::read(&exercise).unwrap(), exercise_text);
        assert_eq!(names_in(root), before, "no temporary file");
    }
    // Relative to the working directory, too.
    let result = Command::new(BIN)
        .current_dir(root)
        .args([
            "grade",
            "--exercises",
            "ex",
            "--submissions",
            "class.csv",
            "--out",
            "./class.csv",
        ])
        .output()
        .unwrap();
    assert_eq!(result.status.code(), Some(2));
    assert_eq!(fs::read_to_string(&subs).unwrap(), CLASS);
}

#[test]
fn out_that_is_the_file_behind_standard_input_is_refused() {
    // `--submissions -` with the submissions file itself as standard input:
    // replacing it with the report would lose the class's answers.
    let dir = tempfile::tempdir().unwrap();
    let subs = dir.path().join("class.csv");
    fs::write(&subs, CLASS).unwrap();
    let result = Command::new(BIN)
        .args(["grade", "--submissions", "-", "--out"])
        .arg(&subs)
        .stdin(fs::File::open(&subs).unwrap())
        .output()
        .unwrap();
    assert_eq!(result.status.code(), Some(2));
    let err = text(&result.stderr);
    assert!(
        err.contains("is the input file standard input") && err.contains("nothing was written"),
        "{err}"
    );
    assert_eq!(fs::read_to_string(&subs).unwrap(), CLASS);
    // Another file as --out is written as usual.
    let report = dir.path().join("report.csv");
    let result = Command::new(BIN)
        .args(["grade", "--submissions", "-", "--out"])
        .arg(&report)
        .stdin(fs::File::open(&subs).unwrap())
        .output()
        .unwrap();
    assert_eq!(result.status.code(), Some(0), "{}", text(&result.stderr));
    assert!(fs::read_to_string(&report).unwrap().contains("TOTAL"));
}

#[test]
fn out_that_is_not_a_regular_file_is_written_in_place() {
    use std::os::unix::fs::FileTypeExt;
    let dir = tempfile::tempdir().unwrap();
    let subs = dir.path().join("class.csv");
    fs::write(&subs, CLASS).unwrap();
    // /dev/null stays a device (a rename would have replaced it, as root
    // for the whole system).
    let result = grade_to(&subs, Path::new("/dev/null"), &[]);
    assert_eq!(result.status.code(), Some(0), "{}", text(&result.stderr));
    assert!(fs::metadata("/dev/null")
        .unwrap()
        .file_type()
        .is_char_device());
    // A FIFO: the reader gets the report, and the FIFO is still a FIFO.
    let fifo = dir.path().join("report.fifo");
    let made = Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .expect("mkfifo runs");
    assert!(made.success());
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || fs::read_to_string(fifo).unwrap())
    };
    let result = grade_to(&subs, &fifo, &[]);
    assert_eq!(result.status.code(), Some(0), "{}", text(&result.stderr));
    let received = reader.join().unwrap();
    assert!(
        received.starts_with("student,exercise,part,score,max_score"),
        "{received}"
    );
    assert!(fs::symlink_metadata(&fifo).unwrap().file_type().is_fifo());
    // `-` and /dev/stdout are standard output.
    let dash = grade_to(&subs, Path::new("-"), &[]);
    assert_eq!(dash.status.code(), Some(0));
    assert_eq!(text(&dash.stdout), received);
    let dev = grade_to(&subs, Path::new("/dev/stdout"), &[]);
    assert_eq!(text(&dev.stdout), received);
    // /dev/stdout onto a file opened for appending: appended to, not
    // replaced.
    let log = dir.path().join("log.txt");
    fs::write(&log, "previous\n").unwrap();
    let file = fs::OpenOptions::new().append(true).open(&log).unwrap();
    let status = Command::new(BIN)
        .args([
            "grade",
            "--exercises",
            EXERCISES,
            "--submissions",
            subs.to_str().unwrap(),
        ])
        .args(["--out", "/dev/stdout"])
        .stdout(Stdio::from(file))
        .stderr(Stdio::null())
        .status()
        .unwrap();
    assert!(status.success());
    assert_eq!(
        fs::read_to_string(&log).unwrap(),
        format!("previous\n{received}")
    );
}

#[test]
fn a_failed_or_killed_write_leaves_the_previous_report_and_no_temporary_file() {
    use std::os::unix::process::ExitStatusExt;
    let dir = tempfile::tempdir().unwrap();
    let subs = dir.path().join("class.csv");
    fs::write(&subs, CLASS).unwrap();
    let report = dir.path().join("report.csv");
    fs::write(&report, "the previous report\n").unwrap();
    let before = names_in(dir.path());
    // The report is larger than the 2 KiB a file may grow to under
    // `ulimit -f 4` (512-byte blocks in sh), so the write fails midway:
    // killed by SIGXFSZ, or, with the signal ignored, told EFBIG.
    let script = |trap: &str| {
        format!(
            "{trap} ulimit -f 4; exec \"$0\" grade --exercises \"$1\" --submissions \"$2\" --out \"$3\""
        )
    };
    for trap in ["", "trap '' XFSZ;"] {
        let result = Command::new("sh")
            .args(["-c", &script(trap), BIN, EXERCISES])
            .arg(&subs)
            .arg(&report)
            .output()
            .unwrap();
        if trap.is_empty() {
            assert_eq!(
                result.status.signal(),
                Some(25),
                "killed by SIGXFSZ: {result:?}"
            );
        } else {
            assert_eq!(result.status.code(), Some(2), "{result:?}");
            let err = text(&result.stderr);
            assert!(err.contains("report.csv: cannot write"), "{err}");
        }
        assert_eq!(
            fs::read_to_string(&report).unwrap(),
            "the previous report\n"
        );
        assert_eq!(names_in(dir.path()), before, "no temporary file left");
    }
    // Without the limit the same command replaces the report.
    let result = grade_to(&subs, &report, &[]);
    assert!(result.status.success());
    assert!(fs::read_to_string(&report).unwrap().starts_with("student,"));
    assert_eq!(names_in(dir.path()), before);
}

#[test]
fn a_report_replaced_through_a_symlink_keeps_the_link_and_the_mode() {
    use std::os::unix::fs::PermissionsExt;
    let dir = tempfile::tempdir().unwrap();
    let subs = dir.path().join("class.csv");
    fs::write(&subs, CLASS).unwrap();
    let target = dir.path().join("2024.csv");
    fs::write(&target, "old\n").unwrap();
    fs::set_permissions(&target, fs::Permissions::from_mode(0o640)).unwrap();
    let link = dir.path().join("latest.csv");
    std::os::unix::fs::symlink(&target, &link).unwrap();
    let result = grade_to(&subs, &link, &[]);
    assert!(result.status.success(), "{}", text(&result.stderr));
    assert!(fs::symlink_metadata(&link)
        .unwrap()
        .file_type()
        .is_symlink());
    assert!(fs::read_to_string(&target).unwrap().starts_with("student,"));
    let mode = fs::metadata(&target).unwrap().permissions().mode() & 0o777;
    assert_eq!(mode, 0o640);
}

/// A pipe whose reading end is already closed: what `| head -1` becomes
/// once head has exited, without the race.
fn closed_pipe() -> Stdio {
    let (read, write) = rustix::pipe::pipe().expect("pipe");
    drop(read);
    Stdio::from(write)
}

fn commands() -> Vec<Vec<&'static str>> {
    vec![
        vec!["solve"],
        vec!["solve", "--format", "json"],
        vec!["eval", "2t e^(-t)", "--at", "t=1"],
        vec![
            "check", "x''+x=0", "--x0", "1", "--v0", "0", "--answer", "sin(t)",
        ],
        vec![
            "grade",
            "--submissions",
            concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/answers/p3.csv"),
        ],
        vec!["exercises", "list"],
        vec!["exercises", "key", "p3"],
        vec!["period", "--length", "1", "--amplitude", "0.1"],
        vec![
            "simulate", "x''=-x", "--x0", "1", "--v0", "0", "--until", "10",
        ],
        vec!["identities", "--cases", "3"],
        vec!["plot", "period", "--length", "1", "--out", "-"],
        vec!["solve", "--help"],
        vec!["--version"],
    ]
}

#[test]
fn every_command_ends_quietly_on_a_closed_pipe() {
    for args in commands() {
        let result = Command::new(BIN)
            .args(&args)
            .stdout(closed_pipe())
            .stderr(Stdio::piped())
            .output()
            .unwrap();
        assert_eq!(result.status.code(), Some(141), "{args:?}: {result:?}");
        let err = text(&result.stderr);
        // grade's summary and the like are not printed either: nothing
        // panics, nothing complains.
        assert!(
            !err.contains("panicked") && !err.contains("error"),
            "{args:?}: {err}"
        );
    }
}

/// Standard output closed before the command starts (`>&-`): Rust's
/// runtime would put /dev/null there and every write would succeed, so a
/// command that prints must say it could not and exit 2.
#[test]
fn every_command_that_prints_fails_on_a_closed_stdout() {
    for args in commands() {
        let result = Command::new("sh")
            .arg("-c")
            .arg(r#"exec "$0" "$@" >&-"#)
            .arg(BIN)
            .args(&args)
            .stderr(Stdio::piped())
            .output()
            .unwrap();
        assert_eq!(result.status.code(), Some(2), "{args:?}: {result:?}");
        let err = text(&result.stderr);
        assert_eq!(
            err.lines().last().unwrap_or_default(),
            "error: cannot write to standard output: it is closed",
            "{args:?}: {err}"
        );
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
    // A command whose output goes to a file does not need standard output.
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("period.svg");
    let result = Command::new("sh")
        .arg("-c")
        .arg(r#"exec "$0" "$@" >&-"#)
        .arg(BIN)
        .args(["plot", "period", "--length", "1", "--out"])
        .arg(&svg)
        .output()
        .unwrap();
    assert_eq!(result.status.code(), Some(0), "{result:?}");
    assert!(fs::read_to_string(&svg).unwrap().contains("<svg"));
}

/// Runs the binary with `args` from a shell that first applies
/// `redirect` (`2>&-`, `<&-`) to it, as a user's shell would.
fn run_redirected(redirect: &str, args: &[&str]) -> Output {
    Command::new("sh")
        .arg("-c")
        .arg(format!(r#"exec "$0" "$@" {redirect}"#))
        .arg(BIN)
        .args(args)
        .output()
        .unwrap()
}

/// Standard error closed (`2>&-`): the runtime reopens descriptor 2 on
/// /dev/null before `main`, so the report `--out` opens is not descriptor
/// 2 and no warning lands in it; the messages are lost, the exit status is
/// not.
#[test]
fn a_closed_stderr_keeps_warnings_out_of_the_report_and_the_status_honest() {
    let dir = tempfile::tempdir().unwrap();
    // A line that is not UTF-8 (José in Windows-1252) draws a warning.
    let subs = dir.path().join("class.csv");
    fs::write(
        &subs,
        b"student,exercise,part,answer\nann,p3,c0,10cos(t)\nJos\xe9,p3,c5,10*cos(t)\n",
    )
    .unwrap();
    let report = dir.path().join("report.csv");
    let args = [
        "grade",
        "--exercises",
        EXERCISES,
        "--submissions",
        subs.to_str().unwrap(),
        "--out",
        report.to_str().unwrap(),
    ];
    // With standard error open, the warning and the summary are there.
    let open = run(&args);
    assert!(open.status.success(), "{open:?}");
    assert!(text(&open.stderr).contains("warning: "), "{open:?}");
    let expected = fs::read_to_string(&report).unwrap();
    fs::remove_file(&report).unwrap();
    let closed = run_redirected("2>&-", &args);
    assert_eq!(closed.status.code(), Some(0), "{closed:?}");
    let written = fs::read_to_string(&report).unwrap();
    assert!(written.starts_with("student,exercise,part,"), "{written}");
    assert!(!written.contains("warning") && !written.contains("graded "));
    assert_eq!(written, expected);
    // A failure still fails, with nowhere to say why.
    let missing = dir.path().join("missing.csv");
    let failed = run_redirected(
        "2>&-",
        &[
            "grade",
            "--exercises",
            EXERCISES,
            "--submissions",
            missing.to_str().unwrap(),
            "--out",
            report.to_str().unwrap(),
        ],
    );
    assert_eq!(failed.status.code(), Some(2), "{failed:?}");
    assert_eq!(fs::read_to_string(&report).unwrap(), expected);
}

/// Standard input closed (`<&-`): a command told to read `-` says so
/// (exit 2) rather than read the runtime's /dev/null as an empty class;
/// one that reads no standard input does not notice.
#[test]
fn a_closed_stdin_is_an_error_where_a_command_reads_it() {
    let dir = tempfile::tempdir().unwrap();
    let sheets = dir.path().join("sheets");
    let readers: [Vec<&str>; 3] = [
        vec!["grade", "--exercises", EXERCISES, "--submissions", "-"],
        vec!["solve", "--batch", "-"],
        vec![
            "exercises",
            "--exercises",
            "@homework",
            "sheets",
            "--roster",
            "-",
            "--out",
            sheets.to_str().unwrap(),
        ],
    ];
    for args in &readers {
        let result = run_redirected("<&-", args);
        assert_eq!(result.status.code(), Some(2), "{args:?}: {result:?}");
        let err = text(&result.stderr);
        assert!(
            err.contains("error: -: cannot read: standard input is closed (the command was started with `<&-`); pipe the input in, or give its path"),
            "{args:?}: {err}"
        );
        assert!(result.stdout.is_empty(), "{args:?}: {result:?}");
    }
    assert!(!sheets.exists());
    // An empty standard input is an empty class, as before.
    let empty = Command::new(BIN)
        .args(&readers[0])
        .stdin(Stdio::null())
        .output()
        .unwrap();
    assert_eq!(empty.status.code(), Some(0), "{empty:?}");
    // A command that does not read standard input runs as usual.
    let solve = run_redirected("<&-", &["solve"]);
    assert_eq!(solve.status.code(), Some(0), "{solve:?}");
    assert!(!solve.stdout.is_empty());
}

#[test]
fn every_command_reports_a_full_disk_in_one_line() {
    for args in commands() {
        let full = fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap();
        let result = Command::new(BIN)
            .args(&args)
            .stdout(Stdio::from(full))
            .stderr(Stdio::piped())
            .output()
            .unwrap();
        assert_eq!(result.status.code(), Some(2), "{args:?}: {result:?}");
        let err = text(&result.stderr);
        let last = err.lines().last().unwrap_or_default();
        assert_eq!(
            last, "error: cannot write to standard output: No space left on device (os error 28)",
            "{args:?}: {err}"
        );
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
}

/// Characters that start a formula in a spreadsheet.
fn starts_like_a_formula(cell: &str) -> bool {
    cell.trim_start_matches(' ')
        .starts_with(['=', '+', '-', '@', '\t', '\r', '＝', '＋', '－', '＠'])
}

#[test]
fn no_csv_cell_starts_like_a_formula() {
    let subs = hostile("formula_injection.csv");
    for format in ["csv", "gradebook"] {
        let result = run(&["grade", "--submissions", &subs, "--format", format]);
        assert_eq!(result.status.code(), Some(0), "{}", text(&result.stderr));
        let report = text(&result.stdout);
        let rows = records(&report);
        assert!(rows.len() > 10, "{report}");
        for row in &rows {
            for cell in row {
                assert!(
                    !starts_like_a_formula(cell),
                    "{format}: {cell:?} in {row:?}"
                );
            }
        }
        // Shown as text, not dropped: the name with a leading quote.
        assert!(rows.iter().any(|r| r[0] == "'=1+1"), "{report}");
        assert!(rows.iter().any(|r| r[0] == "'@cmd"), "{report}");
        // A leading tab is kept (visibly) rather than trimmed into `=1+1`.
        assert!(rows.iter().any(|r| r[0] == "\\t=1+1"), "{report}");
    }
    // The JSON report keeps the names exactly.
    let result = run(&["grade", "--submissions", &subs, "--format", "json"]);
    let v: Value = serde_json::from_slice(&result.stdout).unwrap();
    let students: Vec<&str> = v["students"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["student"].as_str().unwrap())
        .collect();
    assert!(
        students.contains(&"=1+1") && students.contains(&"\t=1+1"),
        "{students:?}"
    );
}

fn raw_unsafe(text: &str) -> Vec<char> {
    text.chars()
        .filter(|&c| c != '\n' && oscillate::syntax::diagnostic::is_unsafe(c))
        .collect()
}

#[test]
fn control_and_bidirectional_characters_are_shown_escaped() {
    let subs = hostile("control_characters.csv");
    for format in ["csv", "json", "gradebook"] {
        let result = run(&["grade", "--submissions", &subs, "--format", format]);
        assert_eq!(result.status.code(), Some(0), "{}", text(&result.stderr));
        let (out, err) = (text(&result.stdout), text(&result.stderr));
        assert_eq!(raw_unsafe(&out), [], "{format}: {out}");
        assert_eq!(raw_unsafe(&err), [], "{format}: {err}");
        if format != "json" {
            assert!(
                out.contains("\\u{1b}[31mann\\u{1b}[0m") && out.contains("bob\\u{202e}"),
                "{out}"
            );
        }
    }
    // JSON escapes read back as the exact names.
    let result = run(&["grade", "--submissions", &subs, "--format", "json"]);
    assert!(text(&result.stdout).contains("\\u202e"));
    let v: Value = serde_json::from_slice(&result.stdout).unwrap();
    let names: Vec<&str> = v["students"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["student"].as_str().unwrap())
        .collect();
    assert!(
        names.contains(&"\u{1b}[31mann\u{1b}[0m") && names.contains(&"bob\u{202e}"),
        "{names:?}"
    );
    // Diagnostics and errors of the other commands.
    for args in [
        vec!["eval", "t\u{202e}+1"],
        vec!["eval", "\u{1b}[2Jt+", "--format", "json"],
        vec![
            "check",
            "x''+x=0",
            "--x0",
            "1",
            "--v0",
            "0",
            "--answer",
            "\u{1b}[31mcos(t",
        ],
        vec!["solve", "x''+\u{202e}x=0"],
        vec!["solve", "x''+x=0", "--param", "\u{1b}]0;pwned\u{7}"],
        vec!["period", "--length", "\u{2066}1", "--amplitude", "1"],
        vec!["grade", "--submissions", "/no/such/\u{1b}[2J.csv"],
    ] {
        let result = run(&args);
        let (out, err) = (text(&result.stdout), text(&result.stderr));
        assert!(!err.is_empty() || !out.is_empty(), "{args:?}");
        assert_eq!(raw_unsafe(&out), [], "{args:?}: {out}");
        assert_eq!(raw_unsafe(&err), [], "{args:?}: {err}");
    }
}

/// The format characters that show as nothing (a zero-width space, joiners,
/// the word joiner, a byte order mark, bidirectional isolates, tag
/// characters) are escaped wherever typed text is echoed, so an answer or a
/// name cannot hide text in them; visible non-ASCII text stays as typed.
#[test]
fn invisible_characters_are_shown_escaped() {
    let invisible = [
        '\u{200b}',
        '\u{200c}',
        '\u{200d}',
        '\u{2060}',
        '\u{feff}',
        '\u{202a}',
        '\u{2066}',
        '\u{2069}',
        '\u{e0041}',
    ];
    let dir = tempfile::tempdir().unwrap();
    let subs = dir.path().join("subs.csv");
    let mut class = String::from("student,exercise,part,answer\n");
    for (i, c) in invisible.iter().enumerate() {
        class.push_str(&format!("stu{c}dent{i},p3,c0,10cos{c}(t)\n"));
    }
    class.push_str("Zoé²√π,p3,c0,10cos(t\n");
    fs::write(&subs, &class).unwrap();
    let escaped = |c: char| format!("\\u{{{:x}}}", c as u32);
    for format in ["csv", "gradebook", "json"] {
        let result = run(&[
            "grade",
            "--exercises",
            EXERCISES,
            "--submissions",
            subs.to_str().unwrap(),
            "--format",
            format,
        ]);
        assert_eq!(result.status.code(), Some(0), "{}", text(&result.stderr));
        let out = text(&result.stdout);
        for c in invisible {
            assert!(!out.contains(c), "{format}: raw {:?} in {out}", c);
            if format == "csv" {
                // In the name's cell and in the caret diagnostic's echo.
                assert!(out.contains(&format!("stu{}dent", escaped(c))), "{out}");
                assert!(out.contains(&format!("10cos{}(t)", escaped(c))), "{out}");
            }
        }
        assert!(out.contains("Zoé²√π"), "{format}: {out}");
    }
    for c in invisible {
        let answer = format!("cos{c}(2t)");
        let result = run(&[
            "check",
            "x'' + 4x = 0",
            "--x0",
            "1",
            "--v0",
            "0",
            "--answer",
            &answer,
        ]);
        let out = text(&result.stdout);
        assert!(!out.contains(c), "raw {:?} in {out}", c);
        assert!(out.contains(&format!("cos{}(2t)", escaped(c))), "{out}");
    }
}

#[test]
fn echoes_are_capped_so_reports_stay_proportional() {
    // Two answers of 1e4000 multiplied 1,400 times (19.6 KB): each read as
    // a number of 5.6 million digits, and the report was 16.8 MB. Numbers
    // that far from 1 now print in scientific notation (`1e4000`), so the
    // reading is as long as the answer (9,799 characters), and the echo is
    // still capped.
    let subs = hostile("long_reading.csv");
    let size = fs::metadata(&subs).unwrap().len() as usize;
    for format in ["csv", "json"] {
        let result = run(&["grade", "--submissions", &subs, "--format", format]);
        assert_eq!(result.status.code(), Some(0));
        let out = text(&result.stdout);
        assert!(
            out.len() < 4 * size,
            "{format}: {} bytes from {size}",
            out.len()
        );
        assert!(out.contains("… (9799 characters in all)"), "{format}");
    }
    let answer = fs::read_to_string(&subs).unwrap().lines().nth(1).unwrap()[9..].to_string();
    for format in ["text", "json"] {
        let result = run(&[
            "check", "x''+x=0", "--x0", "1", "--v0", "0", "--answer", &answer, "--format", format,
        ]);
        assert_eq!(result.status.code(), Some(1));
        assert!(
            result.stdout.len() < 4 * answer.len(),
            "{format}: {}",
            result.stdout.len()
        );
        assert!(text(&result.stdout).contains("characters in all"));
    }
}

#[test]
fn every_line_of_a_hostile_file_gets_its_row() {
    for (file, students) in [
        ("stray_quotes.csv", 9),
        ("blank_fields.csv", 6),
        ("blank_student.jsonl", 5),
    ] {
        let result = run(&["grade", "--submissions", &hostile(file), "--format", "json"]);
        assert_eq!(result.status.code(), Some(0), "{file}");
        let v: Value = serde_json::from_slice(&result.stdout).unwrap();
        let submitted: Vec<u64> = v["rows"]
            .as_array()
            .unwrap()
            .iter()
            .filter_map(|r| r["line"].as_u64())
            .collect();
        assert_eq!(submitted.len(), students, "{file}: {submitted:?}");
        for r in v["rows"].as_array().unwrap() {
            if r["status"] == "error" {
                let reason = r["feedback"][0].as_str().unwrap();
                assert!(
                    !reason.is_empty() && !reason.contains("lacks ,"),
                    "{file}: {reason}"
                );
            }
        }
    }
    // The stray quote's row keeps its student, and no one else is lost.
    let result = run(&["grade", "--submissions", &hostile("stray_quotes.csv")]);
    let rows = records(&text(&result.stdout));
    for who in [
        "alice", "bob", "carol", "dan", "erin", "fay", "gus", "hal", "ivy",
    ] {
        assert!(rows.iter().any(|r| r[0] == who && r[2] == "c0"), "{who}");
    }
    let alice = rows
        .iter()
        .find(|r| r[0] == "alice" && r[2] == "c0")
        .unwrap();
    assert_eq!(alice[7], "error");
    assert!(alice[8].contains("line 2 is not valid CSV"), "{alice:?}");
    // `,,,` says what is missing.
    let result = run(&["grade", "--submissions", &hostile("blank_fields.csv")]);
    assert!(text(&result.stdout).contains(
        "line 2 names no student, exercise or part and gives no answer: it holds nothing but separators"
    ));
}

fn write(dir: &Path, name: &str, contents: &str) -> String {
    let path = dir.join(name);
    fs::write(&path, contents).unwrap();
    path.to_string_lossy().into_owned()
}

#[test]
fn only_the_exercises_submitted_or_assigned_are_graded() {
    let dir = tempfile::tempdir().unwrap();
    let subs = write(
        dir.path(),
        "p3.csv",
        "student,exercise,part,answer\nann,p3,c0,10cos(t)\nbob,p3,c20,10e^(-t)(1+t)\nbob,p1,g,10.07\n",
    );
    // The submitted exercises: p3 (12 parts, 18 points) and p1 (1 point).
    let out = text(&run(&["grade", "--submissions", &subs]).stdout);
    let rows = records(&out);
    let exercises: std::collections::BTreeSet<&str> = rows[1..]
        .iter()
        .map(|r| r[1].as_str())
        .filter(|e| !e.is_empty())
        .collect();
    assert_eq!(exercises, ["p1", "p3"].into());
    let ann = rows
        .iter()
        .find(|r| r[0] == "ann" && r[2] == "TOTAL")
        .unwrap();
    assert_eq!(ann[3..7], ["2", "19", "0.105263", ""]);
    assert_eq!(ann[8], "2 of 19 points");
    // The assigned set: p3 and p4; p1 is not graded and not counted.
    let out = text(&run(&["grade", "--submissions", &subs, "--assignment", "p3", "p4"]).stdout);
    let rows = records(&out);
    let p4_missing = rows
        .iter()
        .filter(|r| r[0] == "ann" && r[1] == "p4" && r[7] == "missing")
        .count();
    assert_eq!(p4_missing, 8, "every part of p4");
    let p1 = rows.iter().find(|r| r[0] == "bob" && r[1] == "p1").unwrap();
    assert_eq!(p1[3..8], ["0", "0", "0", "false", "error"]);
    assert!(p1[8].contains("not in the assignment (p3, p4)"), "{p1:?}");
    let bob = rows
        .iter()
        .find(|r| r[0] == "bob" && r[2] == "TOTAL")
        .unwrap();
    // p3's 18 points and p4's 12.
    assert_eq!(bob[3..5], ["2", "30"]);
    // An assignment that names no exercise is the command's error.
    let result = run(&["grade", "--submissions", &subs, "--assignment", "p9"]);
    assert_eq!(result.status.code(), Some(2));
    assert!(text(&result.stderr).contains("`p9`, which is not an exercise"));
}

#[test]
fn the_gradebook_has_a_row_per_student_and_a_column_per_exercise() {
    let dir = tempfile::tempdir().unwrap();
    let subs = write(
        dir.path(),
        "class.csv",
        "student,exercise,part,answer\nbob,p3,c0,10cos(t)\nann,p3,c0,10cos(t)\nann,p3,c0,1\nann,p1,g,10.07\nann,p9,x,1\n",
    );
    let result = run(&["grade", "--submissions", &subs, "--format", "gradebook"]);
    assert_eq!(result.status.code(), Some(0));
    let rows = records(&text(&result.stdout));
    assert_eq!(
        rows,
        [
            vec![
                "Student",
                "ID",
                "SIS User ID",
                "SIS Login ID",
                "Section",
                "p1",
                "p3",
                "Total"
            ],
            // The last of ann's two c0 answers counts; p9 is not an
            // exercise, so not a column.
            vec!["ann", "", "", "ann", "", "1", "0", "1"],
            vec!["bob", "", "", "bob", "", "0", "2", "2"],
        ]
    );
    // With --attempts best, the better one.
    let result = run(&[
        "grade",
        "--submissions",
        &subs,
        "--format",
        "gradebook",
        "--attempts",
        "best",
    ]);
    assert_eq!(result.status.code(), Some(0));
    let rows = records(&text(&result.stdout));
    assert_eq!(rows[1], ["ann", "", "", "ann", "", "1", "2", "3"]);
}

#[test]
fn gradescope_lists_every_part_for_blank_and_partial_submissions() {
    let dir = tempfile::tempdir().unwrap();
    let p3 = format!("{EXERCISES}/p3.toml");
    let partial = write(
        dir.path(),
        "answers.csv",
        "exercise,part,answer\np3,c0,10cos(t)\n",
    );
    let empty = write(dir.path(), "empty.csv", "");
    let missing = dir.path().join("none.csv").to_string_lossy().into_owned();
    for (subs, score) in [(&partial, 2.0), (&empty, 0.0), (&missing, 0.0)] {
        let result = run(&[
            "grade",
            "--exercises",
            &p3,
            "--submissions",
            subs,
            "--student",
            "ann",
            "--format",
            "gradescope",
        ]);
        assert_eq!(
            result.status.code(),
            Some(0),
            "{subs}: {}",
            text(&result.stderr)
        );
        let v: Value = serde_json::from_slice(&result.stdout).unwrap();
        assert_eq!(v["score"].as_f64(), Some(score), "{subs}");
        let tests = v["tests"].as_array().unwrap();
        assert_eq!(tests.len(), 12, "{subs}: every part of p3");
        let max: f64 = tests.iter().map(|t| t["max_score"].as_f64().unwrap()).sum();
        assert_eq!(max, 18.0);
        assert!(v["output"]
            .as_str()
            .unwrap()
            .ends_with(&format!("{score} of 18 points")));
    }
    let v: Value = serde_json::from_slice(
        &run(&[
            "grade",
            "--exercises",
            &p3,
            "--submissions",
            &missing,
            "--format",
            "gradescope",
        ])
        .stdout,
    )
    .unwrap();
    assert!(
        v["output"]
            .as_str()
            .unwrap()
            .starts_with("Your submission could not be read"),
        "{v}"
    );
}

/// A part answered on several rows is a test per row, but only the row that
/// counts carries the part's points: the tests' maxima add up to the
/// assignment, and their scores to the score.
#[test]
fn gradescope_lists_a_row_that_does_not_count_as_worth_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let p3 = format!("{EXERCISES}/p3.toml");
    let subs = write(
        dir.path(),
        "answers.csv",
        "exercise,part,answer\n\
         p3,c0,10sin(t)\n\
         p3,c0,10cos(t)\n\
         p3,c0,10cos(t) - (\n\
         p3,c0-motion,undamped\n",
    );
    let result = run(&[
        "grade",
        "--exercises",
        &p3,
        "--submissions",
        &subs,
        "--student",
        "ann",
        "--format",
        "gradescope",
    ]);
    assert_eq!(result.status.code(), Some(0), "{}", text(&result.stderr));
    let v: Value = serde_json::from_slice(&result.stdout).unwrap();
    assert_eq!(v["score"].as_f64(), Some(3.0), "{v}");
    let tests = v["tests"].as_array().unwrap();
    assert_eq!(tests.len(), 14, "every part of p3, c0 three times");
    let sum = |key: &str| -> f64 { tests.iter().map(|t| t[key].as_f64().unwrap()).sum() };
    assert_eq!(sum("max_score"), 18.0, "{v}");
    assert_eq!(sum("score"), 3.0, "{v}");
    let c0: Vec<&Value> = tests.iter().filter(|t| t["name"] == "p3 c0").collect();
    let points = |t: &Value| (t["score"].as_f64(), t["max_score"].as_f64());
    assert_eq!(points(c0[0]), (Some(0.0), Some(0.0)), "{}", c0[0]);
    assert!(
        c0[0]["output"]
            .as_str()
            .unwrap()
            .contains("not counted: your answer to this part on line 3 replaces this one"),
        "{}",
        c0[0]
    );
    assert_eq!(points(c0[1]), (Some(2.0), Some(2.0)), "{}", c0[1]);
    assert_eq!(c0[1]["status"], "passed");
    assert_eq!(points(c0[2]), (Some(0.0), Some(0.0)), "{}", c0[2]);
    assert!(
        c0[2]["output"]
            .as_str()
            .unwrap()
            .starts_with("not counted: an answer that cannot be read replaces nothing, so your answer to this part on line 3 counts\nyour answer could not be read"),
        "{}",
        c0[2]
    );
    // The CSV report of the same answers agrees: 3 of 18.
    let csv = run(&[
        "grade",
        "--exercises",
        &p3,
        "--submissions",
        &subs,
        "--student",
        "ann",
    ]);
    let rows = records(&text(&csv.stdout));
    let total = rows.iter().find(|r| r[2] == "TOTAL").unwrap();
    assert_eq!(
        (total[3].as_str(), total[4].as_str()),
        ("3", "18"),
        "{total:?}"
    );
}

/// With per-student numbers, the autograder grades each upload against the
/// numbers of the student Gradescope's metadata names (by email, or another
/// field), not one made-up student's.
#[test]
fn the_gradescope_autograder_grades_each_student_against_their_own_numbers() {
    let root = tempfile::tempdir().unwrap();
    let root = root.path();
    for sub in ["source/exercises", "submission"] {
        fs::create_dir_all(root.join(sub)).unwrap();
    }
    fs::copy(
        format!("{EXERCISES}/homework/hw-underdamped.toml"),
        root.join("source/exercises/hw-underdamped.toml"),
    )
    .unwrap();
    let script = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/exercises/gradescope/run_autograder"
    );
    let autograde = |field: Option<&str>| {
        let mut command = Command::new("bash");
        command
            .arg(script)
            .env("AUTOGRADER_ROOT", root)
            .env("OSCILLATE", BIN);
        if let Some(field) = field {
            command.env("STUDENT_FIELD", field);
        }
        let result = command.output().unwrap();
        assert!(result.status.success(), "{result:?}");
        let results = fs::read(root.join("results/results.json")).unwrap();
        serde_json::from_slice::<Value>(&results).unwrap()
    };
    // ann@example.edu's key: m = 8.5, c = 10, k = 14.
    fs::write(
        root.join("submission/answers.csv"),
        "exercise,part,answer\nhw-underdamped,roots,-10/17 ± (2*sqrt(94)/17)i\n",
    )
    .unwrap();
    let metadata = |email: &str, sid: serde_json::Value| {
        let v = serde_json::json!({
            "id": 1, "submission_method": "upload",
            "users": [{"email": email, "id": 77, "name": "A Student", "sid": sid}],
        });
        fs::write(root.join("submission_metadata.json"), v.to_string()).unwrap();
    };
    let roots = |v: &Value| {
        v["tests"]
            .as_array()
            .unwrap()
            .iter()
            .find(|t| t["name"] == "hw-underdamped roots")
            .map(|t| t["score"].as_f64().unwrap())
            .unwrap()
    };
    metadata("ann@example.edu", Value::Null);
    let v = autograde(None);
    assert_eq!(roots(&v), 1.0, "{v:#}");
    assert!(
        v["output"]
            .as_str()
            .unwrap()
            .contains("the version for ann@example.edu"),
        "{v:#}"
    );
    // Another student uploading ann's answers is checked against their own.
    metadata("bob@example.edu", Value::Null);
    assert_eq!(roots(&autograde(None)), 0.0);
    // By student id instead of email; a number is an id too.
    metadata("bob@example.edu", serde_json::json!("ann@example.edu"));
    assert_eq!(roots(&autograde(Some("sid"))), 1.0);
    // The field missing is the autograder's setup error, not a 0 for the student.
    metadata("bob@example.edu", Value::Null);
    let out = Command::new("bash")
        .arg(script)
        .env("AUTOGRADER_ROOT", root)
        .env("OSCILLATE", BIN)
        .env("STUDENT_FIELD", "sid")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("has no `sid`"));
}

#[test]
fn the_gradescope_autograder_script_writes_results_json() {
    let root = tempfile::tempdir().unwrap();
    let root = root.path();
    for sub in ["source/exercises", "submission"] {
        fs::create_dir_all(root.join(sub)).unwrap();
    }
    fs::copy(
        format!("{EXERCISES}/p3.toml"),
        root.join("source/exercises/p3.toml"),
    )
    .unwrap();
    let script = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/exercises/gradescope/run_autograder"
    );
    let autograde = || {
        let result = Command::new("bash")
            .arg(script)
            .env("AUTOGRADER_ROOT", root)
            .env("OSCILLATE", BIN)
            .output()
            .unwrap();
        assert!(result.status.success(), "{result:?}");
        let results = fs::read(root.join("results/results.json")).unwrap();
        serde_json::from_slice::<Value>(&results).unwrap()
    };
    // A student who renamed the file and answered two parts.
    fs::write(
        root.join("submission/my answers.csv"),
        "exercise,part,answer\np3,c0,10cos(t)\np3,c0-motion,undamped\n",
    )
    .unwrap();
    let v = autograde();
    assert_eq!(v["score"].as_f64(), Some(3.0));
    let tests = v["tests"].as_array().unwrap();
    assert_eq!(tests.len(), 12);
    assert_eq!(tests[0]["name"], "p3 c0");
    assert_eq!(tests[0]["status"], "passed");
    assert!(tests
        .iter()
        .all(|t| t["max_score"].is_number() && t["output"].is_string()));
    // A blank submission: still every part, all at 0.
    fs::remove_file(root.join("submission/my answers.csv")).unwrap();
    let v = autograde();
    assert_eq!(v["score"].as_f64(), Some(0.0));
    assert_eq!(v["tests"].as_array().unwrap().len(), 12);
}
