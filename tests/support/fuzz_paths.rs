// The paths the fuzzer drives and tests/fuzz_corpus.rs replays, shared by
// both (`fuzz/fuzz_targets/paths.rs` includes this file):
//
// 0. an x(t) answer to the overdamped example, checked and its feedback
//    rendered;
// 1. a general solution of the same equation;
// 2. an equation, solved with x(0) = 1, x'(0) = 0 and rendered in every
//    format;
// 3. a CSV submissions file; 4. a JSON Lines one;
// 5. a number with a unit, against 1.57 s.

use oscillate::check::function::{FunctionSpec, PreparedFunction};
use oscillate::check::FeedbackPolicy;
use oscillate::grade::submission::{read_submissions, SubmissionFormat};
use oscillate::render;
use std::sync::OnceLock;

/// The overdamped example's x(t) part, prepared once.
pub fn overdamped() -> &'static PreparedFunction {
    static PART: OnceLock<PreparedFunction> = OnceLock::new();
    PART.get_or_init(|| {
        let spec = FunctionSpec {
            equation: Some("5x'' + 20x' + 10x = 0".into()),
            x0: Some("2".into()),
            v0: Some("0".into()),
            tolerance: 1e-6,
            partial_credit: true,
            ..FunctionSpec::default()
        };
        PreparedFunction::prepare(&spec, &["fuzz"]).expect("the overdamped example prepares")
    })
}

fn shown(o: &oscillate::check::Outcome) {
    for policy in [
        FeedbackPolicy::Verdict,
        FeedbackPolicy::Hint,
        FeedbackPolicy::Full,
    ] {
        let _ = render::json::outcome(o, policy);
    }
}

/// Sends `text` down path `path` (see the list above).
pub fn replay(path: u64, text: &str) {
    match path {
        0 => {
            let part = overdamped();
            let outcome = match part.read(text) {
                Ok(answer) => part.check(&answer, &["student"]),
                Err(e) => e.outcome(text),
            };
            shown(&outcome);
        }
        1 => {
            if let Ok(o) = oscillate::check::general::check_general(
                "5x'' + 20x' + 10x = 0",
                &[],
                text,
                1e-6,
                &["general"],
            ) {
                shown(&o);
            }
        }
        2 => {
            if let Ok(s) = oscillate::ode::solve_text(text, Some("1"), Some("0"), &[]) {
                let _ = render::json::solution(&s);
                let _ = render::latex::solution(&s, true);
                let _ = render::markdown::solution(&s);
                let _ = render::text::solution(&s);
            }
        }
        3 => {
            let _ = read_submissions(text, SubmissionFormat::Csv);
        }
        4 => {
            let _ = read_submissions(text, SubmissionFormat::JsonLines);
        }
        _ => shown(&oscillate::check::number::check_number(
            text,
            1.57,
            0.01,
            Some("s"),
        )),
    }
}
