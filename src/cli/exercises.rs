//! `oscillate exercises`: list, show and key (worked solutions of) the
//! exercises.

use super::files::load_exercises;
use super::output::{ExitCode, Output};
use oscillate::grade::exercise::{Exercise, PartSpec};
use oscillate::grade::prepare::{number_value, regime_of};
use oscillate::ode::solve_text;
use oscillate::render;
use std::path::PathBuf;

/// Arguments of `oscillate exercises`.
#[derive(clap::Args, Debug)]
pub struct ExercisesArgs {
    /// Exercise files or directories (default: the section's exercises
    /// built into the program); repeat the flag for several.
    // One value per flag: with `num_args = 1..` the subcommand after it
    // (`--exercises dir list`) was swallowed as a second path.
    #[arg(long, value_name = "PATH", global = true)]
    exercises: Vec<PathBuf>,
    #[command(subcommand)]
    action: Option<Action>,
}

#[derive(clap::Subcommand, Debug)]
enum Action {
    /// List the exercises (the default).
    List,
    /// Show an exercise's statement and parts.
    Show {
        /// The exercise id (`p3`).
        id: String,
    },
    /// The worked solution of every part (solve's steps for x(t) parts).
    Key {
        /// The exercise id (`p3`).
        id: String,
        /// Also write the exercise's figures (SVG) into this directory.
        #[arg(long, value_name = "DIR")]
        plots: Option<PathBuf>,
    },
}

fn find<'a>(exercises: &'a [Exercise], id: &str) -> Result<&'a Exercise, String> {
    exercises.iter().find(|e| e.id == id).ok_or_else(|| {
        let ids: Vec<&str> = exercises.iter().map(|e| e.id.as_str()).collect();
        format!("no exercise `{id}`; the exercises are {}", ids.join(", "))
    })
}

/// Runs `oscillate exercises`.
pub fn run(args: ExercisesArgs, out: &mut Output) -> ExitCode {
    let exercises = match load_exercises(&args.exercises) {
        Ok(e) => e,
        Err(message) => {
            out.error(&message);
            return ExitCode::BadInput;
        }
    };
    let result = match args.action.unwrap_or(Action::List) {
        Action::List => {
            let mut text = String::new();
            for e in &exercises {
                let n = e.parts.len();
                let parts = if n == 1 { "part " } else { "parts" };
                text.push_str(&format!("{:<16} {n:>2} {parts}  {}\n", e.id, e.title));
            }
            out.print_text(&text);
            Ok(())
        }
        Action::Show { id } => find(&exercises, &id).map(|e| out.print_text(&show(e))),
        Action::Key { id, plots } => find(&exercises, &id).and_then(|e| {
            out.print_text(&key(e));
            match plots {
                Some(dir) => super::plot::exercise_figures(e, &dir, out),
                None => Ok(()),
            }
        }),
    };
    match result {
        Ok(()) => ExitCode::Success,
        Err(message) => {
            out.error(&message);
            ExitCode::BadInput
        }
    }
}

fn show(e: &Exercise) -> String {
    let mut out = format!("{} — {}\n", e.id, e.title);
    if let Some(s) = &e.source {
        out.push_str(&format!("({s})\n"));
    }
    if let Some(s) = &e.statement {
        out.push_str(&format!("\n{}\n", s.trim()));
    }
    out.push('\n');
    for p in &e.parts {
        out.push_str(&format!(
            "  {} [{}, {} point{}]: {}\n",
            p.id,
            p.kind(),
            p.points,
            if p.points == 1.0 { "" } else { "s" },
            p.prompt.as_deref().unwrap_or("")
        ));
    }
    out
}

fn key(e: &Exercise) -> String {
    let mut out = format!("Key to {} — {}\n", e.id, e.title);
    for p in &e.parts {
        out.push_str(&format!(
            "\n== {}: {}\n",
            p.id,
            p.prompt.as_deref().unwrap_or("")
        ));
        let text = match &p.spec {
            PartSpec::Function {
                equation: Some(eq),
                x0,
                v0,
                params,
                ..
            } => {
                let params: Vec<(String, String)> =
                    params.iter().map(|(k, v)| (k.clone(), v.clone())).collect();
                match solve_text(eq, x0.as_deref(), v0.as_deref(), &params) {
                    Ok(s) => render::text::solution(&s),
                    Err(err) => format!("(the reference cannot be solved: {err})\n"),
                }
            }
            PartSpec::Function {
                answer: Some(a), ..
            } => format!("x(t) = {a}\n"),
            PartSpec::Function { .. } => "(no reference)\n".to_string(),
            PartSpec::Formula {
                answer, require, ..
            } => {
                let condition = require
                    .as_ref()
                    .map(|r| format!(" (for {r})"))
                    .unwrap_or_default();
                format!("{answer}{condition}\n")
            }
            PartSpec::Number { answer, unit } => match number_value(answer) {
                Ok(v) => format!(
                    "{answer} ≈ {}{}\n",
                    render::text::significant(v),
                    unit.as_ref().map(|u| format!(" {u}")).unwrap_or_default()
                ),
                Err(err) => format!("{answer} ({err})\n"),
            },
            PartSpec::Regime {
                answer: Some(a), ..
            } => format!("{a}\n"),
            PartSpec::Regime {
                equation: Some(eq),
                params,
                ..
            } => match regime_of(eq, params) {
                Ok((accepted, (c2, mk))) => {
                    let names: Vec<&str> = accepted.iter().map(|r| r.words()).collect();
                    format!("{}: here c² = {c2} and 4mk = {mk}\n", names.join(" or "))
                }
                Err(err) => format!("({err})\n"),
            },
            PartSpec::Regime { .. } => "(no reference)\n".to_string(),
        };
        out.push_str(&text);
    }
    out
}
