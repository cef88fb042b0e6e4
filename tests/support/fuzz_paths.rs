// The paths the fuzzer drives and tests/fuzz_corpus.rs replays, shared by
// both (`fuzz/fuzz_targets/paths.rs` includes this file):
//
// 0. an x(t) answer to the overdamped example, checked and its feedback
//    rendered;
// 1. a general solution of the same equation;
// 2. an equation, solved with x(0) = 1, x'(0) = 0 and rendered in every
//    format;
// 3. a CSV submissions file; 4. a JSON Lines one;
// 5. a number with a unit, against 1.57 s;
// 6. a roots answer, checked against the overdamped example's roots
//    (-2 ± √2) and an underdamped pair (-1/2 ± (√7/2)i);
// 7. an equation answer, checked against the characteristic equation
//    s^2 + 4s + 2 = 0 and the ODE 5x'' + 20x' + 10x = 0 up to a factor;
// 8. a regime name, against overdamped (c², 4mk shown) and against a
//    decimal boundary that accepts critically damped or underdamped;
// 9. a whole exercise file (TOML), read and prepared as `grade --exercises`
//    loads it; when it loads, one student's sheet (`exercises show ID
//    --student S`, in every format) and that student's worked key
//    (`exercises key ID --student S`, the same library calls).
//
// Every outcome's feedback is rendered under every policy. The numbers are
// kept: the committed corpus names its paths by them.

use oscillate::check::equation::PreparedEquation;
use oscillate::check::function::{FunctionSpec, PreparedFunction};
use oscillate::check::roots::PreparedRoots;
use oscillate::check::FeedbackPolicy;
use oscillate::grade::exercise::parse_exercise;
use oscillate::grade::prepare::prepare;
use oscillate::grade::submission::{read_submissions, SubmissionFormat};
use oscillate::grade::variant::sheet;
use oscillate::ode::Regime;
use oscillate::render;
use std::collections::BTreeMap;
use std::sync::OnceLock;

/// How many paths [`replay`] has (the fuzz target picks one by the first
/// byte, modulo this).
pub const PATHS: u64 = 10;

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

/// The roots parts of path 6, prepared once: two real roots from the
/// equation, a complex pair from its written answer.
pub fn roots() -> &'static [PreparedRoots; 2] {
    static PARTS: OnceLock<[PreparedRoots; 2]> = OnceLock::new();
    PARTS.get_or_init(|| {
        [
            PreparedRoots::from_equation("5x'' + 20x' + 10x = 0", &[], 1e-3)
                .expect("the overdamped roots prepare"),
            PreparedRoots::from_answer("-1/2 ± (√7/2)i", 1e-3)
                .expect("the underdamped roots prepare"),
        ]
    })
}

/// The equation parts of path 7, prepared once.
pub fn equations() -> &'static [PreparedEquation; 2] {
    static PARTS: OnceLock<[PreparedEquation; 2]> = OnceLock::new();
    PARTS.get_or_init(|| {
        let prepared = |text: &str| {
            PreparedEquation::prepare(text, &BTreeMap::new(), 1e-3, &["fuzz", "equation"])
                .expect("the reference equation prepares")
        };
        [
            prepared("s^2 + 4*s + 2 = 0"),
            prepared("5x'' + 20x' + 10x = 0"),
        ]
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

/// The student whose version path 9 shows and keys.
const STUDENT: &str = "s042";

/// An exercise as `exercises show ID --student S` and `exercises sheets`
/// hand it out, and its key as `exercises key ID --student S` writes it
/// (`render::key::key`, which the command prints).
fn exercise(text: &str) {
    let Ok(e) = parse_exercise("fuzz.toml", text) else {
        return;
    };
    // The commands refuse a file that `grade` cannot prepare.
    if prepare(&e).is_err() {
        return;
    }
    if let Ok(s) = sheet(&e, STUDENT) {
        let _ = render::sheet::text(&s);
        let _ = render::sheet::markdown(STUDENT, std::slice::from_ref(&s));
        let _ = render::sheet::latex(STUDENT, std::slice::from_ref(&s));
    }
    let _ = render::key::key(&e, Some(STUDENT));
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
        5 => shown(&oscillate::check::number::check_number(
            text,
            1.57,
            0.01,
            Some("s"),
        )),
        6 => {
            for part in roots() {
                shown(&part.check(text));
            }
        }
        7 => {
            for part in equations() {
                shown(&part.check(text));
            }
        }
        8 => {
            let sides = Some(("400".to_string(), "200".to_string()));
            shown(&oscillate::check::regime::check_regime(
                text,
                &[Regime::Overdamped],
                sides,
            ));
            shown(&oscillate::check::regime::check_regime(
                text,
                &[Regime::CriticallyDamped, Regime::Underdamped],
                None,
            ));
        }
        _ => exercise(text),
    }
}
