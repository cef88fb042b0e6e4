//! `oscillate grade`: a class's answers in, scores and feedback out.

use super::files::{load_exercises, read_lossy, write_atomically};
use oscillate::grade::batch::grade;
use oscillate::grade::prepare::prepare;
use oscillate::grade::report;
use oscillate::grade::submission::{detect_format, read_submissions};
use std::io::IsTerminal;
use std::path::PathBuf;

/// Report formats.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum ReportFormat {
    /// One row per graded row, then a TOTAL row per student.
    Csv,
    /// Rows, totals and a class summary.
    Json,
    /// Gradescope's results.json for one student's submission.
    Gradescope,
}

/// Arguments of `oscillate grade`.
#[derive(clap::Args, Debug)]
#[command(
    after_help = "Submissions: CSV with header student,exercise,part,answer (RFC 4180 quoting), or JSON Lines with those keys (chosen by the file name's extension, .csv or .jsonl, else by content).\n\nEvery submitted row gets a report row; an unreadable line, an unknown exercise or part, or an empty answer gets score 0 and its reason; every part a student left out gets a row too. The report is written atomically.\n\nExample:\n  oscillate grade --exercises exercises/ --submissions class.csv --out report.csv"
)]
pub struct GradeArgs {
    /// Exercise files or directories of them (default: the section's
    /// exercises built into the program).
    #[arg(long, num_args = 1.., value_name = "PATH")]
    exercises: Vec<PathBuf>,
    /// The submissions file (CSV or JSON Lines).
    #[arg(long, value_name = "FILE")]
    submissions: PathBuf,
    /// Where to write the report (default: standard output).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Report format.
    #[arg(long, value_enum, default_value_t = ReportFormat::Csv)]
    format: ReportFormat,
    /// The course seed for exercises with a `[draw]`, instead of the files'
    /// own `seed`: each student is graded against the numbers this seed
    /// gives them.
    #[arg(long, value_name = "SEED")]
    seed: Option<String>,
}

/// Runs `oscillate grade`.
pub fn run(args: GradeArgs) -> i32 {
    let mut exercises = match load_exercises(&args.exercises) {
        Ok(e) => e,
        Err(message) => {
            eprintln!("error: {message}");
            return 2;
        }
    };
    if let Some(seed) = &args.seed {
        for e in &mut exercises {
            e.seed = Some(seed.clone());
        }
    }
    let mut prepared = Vec::with_capacity(exercises.len());
    for e in &exercises {
        match prepare(e) {
            Ok(p) => prepared.push(p),
            Err(err) => {
                eprintln!("error: {err}");
                return 2;
            }
        }
    }
    let text = match read_lossy(&args.submissions) {
        Ok(t) => t,
        Err(message) => {
            eprintln!("error: {message}");
            return 2;
        }
    };
    let format = detect_format(&args.submissions.to_string_lossy(), &text);
    let rows = match read_submissions(&text, format) {
        Ok(r) => r,
        Err(message) => {
            eprintln!("error: {}: {message}", args.submissions.display());
            return 2;
        }
    };
    let bar = if std::io::stderr().is_terminal() && rows.len() >= 10_000 {
        let bar = indicatif::ProgressBar::new(rows.len() as u64);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "grading {bar:40} {pos}/{len} rows ({per_sec})",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        Some(bar)
    } else {
        None
    };
    let progress = |n: usize| {
        if let Some(b) = &bar {
            b.set_position(n as u64);
        }
    };
    let graded = grade(&prepared, &rows, &progress);
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    let output = match args.format {
        ReportFormat::Csv => report::csv(&graded, &prepared),
        ReportFormat::Json => {
            serde_json::to_string_pretty(&report::json(&graded, &prepared)).unwrap_or_default()
                + "\n"
        }
        ReportFormat::Gradescope => match report::gradescope(&graded, &prepared) {
            Ok(v) => serde_json::to_string_pretty(&v).unwrap_or_default() + "\n",
            Err(message) => {
                eprintln!("error: {message}");
                return 2;
            }
        },
    };
    let totals = report::totals(&graded, &prepared);
    let mean = if totals.is_empty() {
        0.0
    } else {
        totals.iter().map(|t| t.score).sum::<f64>() / totals.len() as f64
    };
    eprintln!(
        "graded {} rows ({} submitted) for {} students; mean score {:.1}%",
        graded.len(),
        rows.len(),
        totals.len(),
        mean * 100.0
    );
    match &args.out {
        Some(path) => match write_atomically(path, output.as_bytes()) {
            Ok(()) => 0,
            Err(message) => {
                eprintln!("error: {message}");
                2
            }
        },
        None => {
            print!("{output}");
            0
        }
    }
}
