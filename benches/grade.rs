//! Generated 100,000-row classes graded end to end: submission parsing
//! (CSV, line by line as the command reads a file), grading against every
//! exercise in exercises/, and the CSV report, streamed as `grade` writes it.
//!
//! Two classes:
//!
//! - `distinct_decimals`: calculator answers, almost no two alike
//!   (tests/support/decimal_class.rs: the corpus's answers to the function
//!   parts with every constant written as a nudged 12-digit decimal); every
//!   answer is read, differentiated and compiled. The headline figure.
//! - `duplicate_heavy`: answers drawn from the feedback corpus
//!   (tests/data/answers/*.csv: right answers in several forms, each
//!   diagnosed mistake, malformed text) plus typos made from them, so it
//!   has a few hundred distinct texts, each read once and checked for many
//!   students.
//!
//! A third figure times the whole process on the first class: `oscillate
//! grade --submissions FILE --out FILE`, as an instructor runs it.
//!
//! Run with
//! `cargo bench --bench grade -- --warm-up-time 1 --measurement-time 5 --sample-size 10`;
//! it also prints one run's parse/grade/report split per class, and with
//! `GRADE_PROFILE=1` the single-threaded cost of one check per function part.
//!
//! `GRADE_WRITE_CLASS=FILE GRADE_CLASS_BYTES=N` instead writes a
//! duplicate-heavy class of about N bytes (the 200 MB class whose peak
//! memory the README quotes) and exits; with `GRADE_CLASS=decimals` it
//! writes the 100,000-row decimal class (for timing `oscillate grade` as a
//! whole process).

#[path = "../tests/support/exercise_files.rs"]
mod exercise_files;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use oscillate::grade::batch::{Assignment, Class};
use oscillate::grade::prepare::{prepare, PreparedExercise};
use oscillate::grade::report::{Format, GradescopeStyle, ReportWriter};
use oscillate::grade::submission::{read_submissions, rows, ReadOptions, SubmissionFormat};
use std::hint::black_box;
use std::ops::ControlFlow;

#[path = "../tests/support/decimal_class.rs"]
mod decimal_class;

/// The allocator `oscillate` itself uses (src/main.rs), so that the bench
/// times what the command does.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

const ROWS: usize = 100_000;

fn exercises() -> Vec<PreparedExercise> {
    exercise_files::parse_dir("exercises")
        .iter()
        .map(|e| prepare(e).expect("prepares"))
        .collect()
}

/// (exercise, part, answer, right?) from the corpus.
fn corpus() -> Vec<(String, String, String, bool)> {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/answers");
    let mut paths: Vec<_> = std::fs::read_dir(dir)
        .expect("tests/data/answers/")
        .map(|e| e.expect("entry").path())
        .collect();
    paths.sort();
    let mut out = Vec::new();
    for p in paths {
        let text = std::fs::read_to_string(&p).expect("readable");
        for row in read_submissions(&text, SubmissionFormat::Csv).expect("corpus") {
            let s = row.content.expect("corpus rows are well formed");
            let right = s.student.starts_with("right");
            out.push((s.exercise, s.part, s.answer, right));
        }
    }
    out
}

use decimal_class::Rng;

fn quote(field: &str) -> String {
    if field.contains([',', '"', '\n']) {
        format!("\"{}\"", field.replace('"', "\"\""))
    } else {
        field.to_string()
    }
}

/// The duplicate-heavy class as a CSV file: 2,500 students answering 40
/// parts each.
fn class() -> (String, usize) {
    class_of(ROWS / 40)
}

/// A class of `students` students answering 40 parts each.
fn class_of(students: usize) -> (String, usize) {
    let corpus = corpus();
    let mut rng = Rng(2024);
    // A few hundred typos: a character of a right answer dropped or doubled.
    let mut pool: Vec<(String, String, String)> = Vec::new();
    for (e, p, a, right) in &corpus {
        // Right answers are typed by most of the class: weight them.
        let weight = if *right { 6 } else { 1 };
        for _ in 0..weight {
            pool.push((e.clone(), p.clone(), a.clone()));
        }
        if *right && a.len() > 3 {
            for _ in 0..2 {
                let chars: Vec<char> = a.chars().collect();
                let at = rng.below(chars.len());
                let mut typo: String = chars[..at].iter().collect();
                if rng.below(2) == 0 {
                    typo.push(chars[at]);
                }
                typo.extend(&chars[at + 1..]);
                typo.push_str(if rng.below(2) == 0 { "" } else { " " });
                pool.push((e.clone(), p.clone(), typo));
            }
        }
    }
    let mut csv = String::from("student,exercise,part,answer\n");
    let mut distinct = std::collections::BTreeSet::new();
    for s in 0..students {
        for _ in 0..40 {
            let (e, p, a) = &pool[rng.below(pool.len())];
            distinct.insert((e.as_str(), p.as_str(), a.as_str()));
            csv.push_str(&format!("s{s:05},{e},{p},{}\n", quote(a)));
        }
    }
    (csv, distinct.len())
}

/// Reads the class (line by line, as from a file) into a plan.
fn read<'e>(exercises: &'e [PreparedExercise], csv: &str) -> oscillate::grade::batch::Plan<'e> {
    let mut class = Class::new(exercises);
    let lines = csv.lines().map(str::to_string);
    for row in rows(lines, SubmissionFormat::Csv, &ReadOptions::default()).expect("header") {
        class.push(row);
    }
    class.plan(&Assignment::Appearing).expect("plan")
}

/// Grades a plan into the CSV report; returns the report and its row count.
fn report(plan: &oscillate::grade::batch::Plan) -> (String, usize) {
    let mut writer =
        ReportWriter::new(Format::Csv, plan, GradescopeStyle::default()).expect("writer");
    let mut out = writer.start();
    let mut n = 0;
    plan.grade(&|_| {}, &mut |rows| {
        n += rows.len();
        out.push_str(&writer.rows(rows));
        ControlFlow::Continue(())
    });
    out.push_str(&writer.finish().0);
    (out, n)
}

fn bench(c: &mut Criterion) {
    let exercises = exercises();
    if let Some(path) = std::env::var_os("GRADE_WRITE_CLASS") {
        if std::env::var("GRADE_CLASS").is_ok_and(|c| c == "decimals") {
            let (csv, distinct) = decimal_class::class(&exercises, ROWS, 2024);
            std::fs::write(&path, &csv).expect("write the class");
            eprintln!(
                "wrote {} bytes, {} rows, {distinct} distinct (exercise, part, answer)",
                csv.len(),
                csv.lines().count() - 1
            );
            return;
        }
        let bytes: usize = std::env::var("GRADE_CLASS_BYTES")
            .ok()
            .and_then(|b| b.parse().ok())
            .unwrap_or(200_000_000);
        // About 47.5 bytes a row in this class.
        let (csv, distinct) = class_of(bytes * 2 / 95 / 40 + 1);
        std::fs::write(&path, &csv).expect("write the class");
        eprintln!(
            "wrote {} bytes, {} rows, {distinct} distinct (exercise, part, answer)",
            csv.len(),
            csv.lines().count() - 1
        );
        return;
    }
    let classes = [
        (
            "distinct_decimals",
            decimal_class::class(&exercises, ROWS, 2024),
        ),
        ("duplicate_heavy", class()),
    ];
    if std::env::var_os("GRADE_PROFILE").is_some() {
        profile(&exercises);
    }
    let mut group = c.benchmark_group("grade");
    for (name, (csv, distinct)) in &classes {
        let rows = csv.lines().count() - 1;
        eprintln!("{name}: {rows} rows, {distinct} distinct (exercise, part, answer)");
        // A timing breakdown of one run, for profiling without perf.
        let start = std::time::Instant::now();
        let plan = read(&exercises, csv);
        let parsed = start.elapsed();
        let (report_text, report_rows) = report(&plan);
        let reported = start.elapsed();
        eprintln!(
            "one run: parse {:?}, grade and report {:?} ({} report rows, {} bytes)",
            parsed,
            reported - parsed,
            report_rows,
            report_text.len()
        );
        group.throughput(Throughput::Elements(rows as u64));
        group.bench_function(format!("class_100k_{name}"), |b| {
            b.iter(|| {
                let plan = read(&exercises, black_box(csv));
                black_box(report(&plan).0.len())
            })
        });
    }
    // The whole process, as an instructor runs it: `oscillate grade` on the
    // distinct-decimal class written to a file, the CSV report written to a
    // file (start-up, reading the file and writing the report included).
    let dir = std::env::temp_dir().join(format!("oscillate-grade-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary directory");
    let (submissions, out) = (dir.join("class.csv"), dir.join("report.csv"));
    std::fs::write(&submissions, &classes[0].1 .0).expect("write the class");
    let rows = classes[0].1 .0.lines().count() - 1;
    group.throughput(Throughput::Elements(rows as u64));
    group.bench_function("oscillate_grade_process_distinct_decimals", |b| {
        b.iter(|| {
            let status = std::process::Command::new(env!("CARGO_BIN_EXE_oscillate"))
                .arg("grade")
                .arg("--submissions")
                .arg(&submissions)
                .arg("--out")
                .arg(&out)
                .stderr(std::process::Stdio::null())
                .status()
                .expect("run oscillate");
            assert!(status.success());
        })
    });
    group.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

/// Single-threaded cost of one check per part, at one student's points.
fn profile(exercises: &[PreparedExercise]) {
    use oscillate::grade::prepare::Reference;
    for e in exercises {
        for p in &e.parts {
            if let Reference::Function(f) = &p.reference {
                let answer = f.read(&f.reference_text()).expect("reference reads");
                let n = 2000;
                let start = std::time::Instant::now();
                for i in 0..n {
                    black_box(f.check(&answer, &[&e.id, &p.id, &format!("s{i}")]));
                }
                eprintln!("{} {}: {:?} per check", e.id, p.id, start.elapsed() / n);
            }
        }
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
