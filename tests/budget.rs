//! Work budgets (src/symbolic/budget.rs): the hostile corpus
//! (tests/data/hostile_answers.txt) refused or checked within the budget,
//! both sides of every limit, and no answer a student really writes refused.
//!
//! Timing is asserted only as a generous sanity bound, since the machine may
//! be loaded; what is asserted exactly is the kind of refusal and the work
//! counted, which are deterministic.

use oscillate::check::formula::PreparedFormula;
use oscillate::check::function::{FunctionSpec, PreparedFunction};
use oscillate::check::{AnswerError, Feedback, FeedbackPolicy};
use oscillate::render::prose::feedback::lines;
use oscillate::render::text::markup;
use oscillate::symbolic::budget::{measure, Budget, Complexity, Stage, ANSWER_LIMITS, ANSWER_WORK};
use oscillate::syntax::{read_answer, Context, Mode};
use std::collections::BTreeMap;
use std::time::{Duration, Instant};

/// Expands the corpus abbreviations: `<<TEXT * N>>` repeats TEXT N times,
/// `<<TEXT for i in A..=B>>` concatenates TEXT for each i with `{i}`
/// replaced. Innermost first, so they nest.
fn expand(template: &str) -> String {
    let mut text = template.to_string();
    while let Some(close) = text.find(">>") {
        let open = text[..close]
            .rfind("<<")
            .unwrap_or_else(|| panic!("unbalanced template {template:?}"));
        let body = &text[open + 2..close];
        let expanded = if let Some((inner, range)) = body.rsplit_once(" for i in ") {
            let (a, b) = range.split_once("..=").expect("a range A..=B");
            let (a, b): (u64, u64) = (a.trim().parse().unwrap(), b.trim().parse().unwrap());
            (a..=b)
                .map(|i| inner.replace("{i}", &i.to_string()))
                .collect()
        } else {
            let (inner, count) = body.rsplit_once(" * ").expect("TEXT * N");
            inner.repeat(count.trim().parse().unwrap())
        };
        text.replace_range(open..close + 2, &expanded);
    }
    text
}

/// How a corpus case must be taken.
#[derive(Clone, Debug, PartialEq)]
enum Expected {
    Refused(Complexity),
    OutOfWork,
    Checked,
    Unparsed,
}

struct Case {
    line: usize,
    expected: Expected,
    answer: String,
    why: String,
}

fn corpus() -> Vec<Case> {
    let text = include_str!("data/hostile_answers.txt");
    text.lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.starts_with('#'))
        .map(|(i, l)| {
            let fields: Vec<&str> = l.splitn(3, " | ").collect();
            let [expected, template, why] = fields[..] else {
                panic!("line {}: EXPECTED | TEMPLATE | why", i + 1)
            };
            let mut words = expected.split_whitespace();
            let kind = words.next().unwrap_or_default();
            let n = || -> usize { words.clone().next().unwrap().parse().unwrap() };
            let expected = match kind {
                "tower" => Expected::Refused(Complexity::PowerTower { height: n() }),
                "nesting" => Expected::Refused(Complexity::Nesting { depth: n() }),
                "product" => Expected::Refused(Complexity::Product { factors: n() }),
                "number" => Expected::Refused(Complexity::LargeNumber { digits: n() as u64 }),
                "work" => Expected::OutOfWork,
                "checked" => Expected::Checked,
                "unparsed" => Expected::Unparsed,
                other => panic!("line {}: unknown expectation {other:?}", i + 1),
            };
            Case {
                line: i + 1,
                expected,
                answer: expand(template),
                why: why.to_string(),
            }
        })
        .collect()
}

fn function_part() -> PreparedFunction {
    PreparedFunction::prepare(
        &FunctionSpec {
            equation: Some("x'' + x = 0".into()),
            x0: Some("1".into()),
            v0: Some("0".into()),
            ..FunctionSpec::default()
        },
        &["budget"],
    )
    .expect("the reference solves")
}

/// Runs `f` on a thread with a 2 MiB stack (the library must fit in it) and
/// returns its result and how long it took.
fn timed<T: Send + 'static>(f: impl FnOnce() -> T + Send + 'static) -> (T, Duration) {
    let started = Instant::now();
    let result = std::thread::Builder::new()
        .stack_size(2 << 20)
        .spawn(f)
        .expect("a thread can be spawned")
        .join()
        .expect("no panic");
    (result, started.elapsed())
}

/// A sanity bound for one answer in the test profile, with the other tests
/// running beside it on a loaded two-core machine: it catches a hang (these
/// answers took from 35 s to minutes each before the budget), not a slow
/// build. Release builds take at most ~0.1 s (README, "Work budgets"); what
/// is asserted exactly is the refusal and the work counted.
const SLOW: Duration = Duration::from_secs(15);

/// The outcome of reading `answer` within a fresh answer budget, and the
/// work it used.
fn read(part: &PreparedFunction, answer: &str) -> (Result<(), AnswerError>, u64) {
    let budget = Budget::answer();
    let result = part.read_within(answer, &budget).map(|_| ());
    (result, budget.used())
}

#[test]
fn the_corpus_expands() {
    assert_eq!(expand("t<<^t * 2>>"), "t^t^t");
    assert_eq!(expand("<<(t+{i}) for i in 1..=3>>"), "(t+1)(t+2)(t+3)");
    assert_eq!(expand("<<<<a * 2>>b * 2>>"), "aabaab");
    assert!(corpus().len() >= 40);
}

#[test]
fn hostile_answers_are_refused_or_checked_within_the_budget() {
    for case in corpus() {
        let answer = case.answer.clone();
        let ((result, used), elapsed) = timed(move || read(&function_part(), &answer));
        let label = format!(
            "line {} ({}, {} bytes)",
            case.line,
            case.why,
            case.answer.len()
        );
        match (&case.expected, &result) {
            (Expected::Refused(reason), Err(AnswerError::TooComplex { reason: got, .. })) => {
                assert_eq!(got, reason, "{label}")
            }
            (Expected::OutOfWork, Err(AnswerError::TooComplex { reason, .. })) => {
                assert!(
                    matches!(
                        reason,
                        Complexity::Work {
                            limit: ANSWER_WORK,
                            ..
                        }
                    ),
                    "{label}: {reason}"
                )
            }
            (Expected::Checked, Ok(())) => {}
            (Expected::Unparsed, Err(AnswerError::Parse(_))) => {}
            (expected, got) => panic!("{label}: expected {expected:?}, got {got:?}"),
        }
        // The work stops at the budget (the last charge may pass it by one
        // subtree or one big-number operation).
        assert!(
            used <= ANSWER_WORK + ANSWER_WORK / 10,
            "{label}: {used} units"
        );
        assert!(elapsed < SLOW, "{label}: {elapsed:?}");
    }
}

#[test]
fn hostile_formulas_are_refused_by_the_same_limits() {
    let variables = BTreeMap::from([("t".to_string(), (0.0, 1.0))]);
    let formula = PreparedFormula::prepare("cos(t)", &variables, None, 0.0, &["budget"])
        .expect("the reference formula prepares");
    for case in corpus() {
        let started = Instant::now();
        let outcome = formula.check(&case.answer);
        let elapsed = started.elapsed();
        let label = format!("line {} ({})", case.line, case.why);
        // A formula is not differentiated, so only the shape refusals carry
        // over; the answers that run out of work as functions are cheap here.
        if let Expected::Refused(reason) = &case.expected {
            assert_eq!(outcome.too_complex.as_ref(), Some(reason), "{label}");
            assert_eq!(outcome.score, 0.0);
        }
        assert!(elapsed < SLOW, "{label}: {elapsed:?}");
    }
}

#[test]
fn a_refusal_is_a_score_0_row_with_the_reason() {
    let exercises = super::feedback::prepared();
    let p3 = exercises.iter().find(|e| e.id == "p3").expect("p3");
    let part = p3.part("c0").expect("c0");
    let outcome = part.check("p3", "mallory", &expand("t<<^t * 59>>"));
    assert_eq!(
        outcome.too_complex,
        Some(Complexity::PowerTower { height: 60 })
    );
    assert_eq!((outcome.correct, outcome.score), (false, 0.0));
    let reason = Complexity::PowerTower { height: 60 };
    assert_eq!(outcome.feedback, [Feedback::TooComplex { reason }]);
    // Said under every policy, as an unreadable answer is.
    for policy in [
        FeedbackPolicy::Verdict,
        FeedbackPolicy::Hint,
        FeedbackPolicy::Full,
    ] {
        let said: Vec<String> = lines(&outcome.feedback, outcome.correct, policy)
            .iter()
            .map(markup)
            .collect();
        assert_eq!(
            said,
            ["your answer is too complex to check (a tower of 60 powers); write it in a simpler form"]
        );
    }
}

// ---- both sides of each limit --------------------------------------------

/// `answer` is checked, and `beyond` refused with `reason`.
#[track_caller]
fn limit(answer: &str, beyond: &str, reason: Complexity) {
    let part = function_part();
    let (accepted, used) = read(&part, answer);
    assert_eq!(accepted, Ok(()), "{answer}");
    // At a shape limit, a case of that shape alone uses under half the
    // work budget, so the shape limit, not the budget, is what refuses the
    // next one.
    assert!(used < ANSWER_WORK / 2, "{answer}: {used} units");
    match read(&part, beyond).0 {
        Err(AnswerError::TooComplex {
            reason: got,
            interpreted,
        }) => {
            assert_eq!(got, reason, "{beyond}");
            // Refused after reading, so how it was read is still shown.
            assert!(interpreted.is_some_and(|i| !i.is_empty()), "{beyond}");
        }
        other => panic!("{beyond}: {:?}", other),
    }
}

#[test]
fn towers_up_to_the_limit_are_checked() {
    let tower = |h: usize| vec!["t"; h].join("^");
    let h = ANSWER_LIMITS.tower;
    limit(
        &tower(h),
        &tower(h + 1),
        Complexity::PowerTower { height: h + 1 },
    );
}

#[test]
fn nesting_up_to_the_limit_is_checked() {
    let nest = |d: usize| "exp(t*".repeat(d) + "t" + &")".repeat(d);
    let d = ANSWER_LIMITS.nesting;
    limit(&nest(d), &nest(d + 1), Complexity::Nesting { depth: d + 1 });
}

#[test]
fn products_up_to_the_limit_are_checked() {
    let product = |n: usize| (1..=n).map(|i| format!("(t+{i})")).collect::<String>();
    let n = ANSWER_LIMITS.factors;
    limit(
        &product(n),
        &product(n + 1),
        Complexity::Product { factors: n + 1 },
    );
}

#[test]
fn numbers_up_to_the_limit_are_checked() {
    let number = |d: u64| format!("{}*cos(t)", "3".repeat(d as usize));
    let d = ANSWER_LIMITS.digits;
    limit(
        &number(d),
        &number(d + 1),
        Complexity::LargeNumber { digits: d + 1 },
    );
    // Digits below the point count as the denominator's.
    let decimal = |d: u64| format!("1e-{}*t + cos(t)", d - 1);
    limit(
        &decimal(d),
        &decimal(d + 1),
        Complexity::LargeNumber { digits: d + 1 },
    );
}

#[test]
fn the_work_budget_is_exact_and_deterministic() {
    // An answer needs the same work every time, is checked with exactly
    // that budget and refused with one unit less.
    let part = function_part();
    let answer =
        "(5 - 5*sqrt(5)/2)*exp((-1 - 2/sqrt(5))*t) + (5 + 5*sqrt(5)/2)*exp((-1 + 2/sqrt(5))*t)";
    let (first, used) = read(&part, answer);
    assert_eq!(first, Ok(()));
    assert_eq!(read(&part, answer).1, used);
    assert!(part.read_within(answer, &Budget::new(used)).is_ok());
    let refused = part.read_within(answer, &Budget::new(used - 1)).err();
    assert!(
        matches!(refused, Some(AnswerError::TooComplex { reason: Complexity::Work { limit, .. }, .. }) if limit == used - 1),
        "{refused:?}"
    );
}

#[test]
fn running_out_names_the_stage() {
    // Budgets from 0 to just short of what the answer needs run out in
    // every stage in turn, and each refusal says which.
    let part = function_part();
    let answer = "10*exp(-t/4)*(cos(sqrt(15)*t/4) + sin(sqrt(15)*t/4)/sqrt(15))";
    let (_, used) = read(&part, answer);
    let mut stages = Vec::new();
    for limit in (0..used).step_by(7) {
        match part.read_within(answer, &Budget::new(limit)) {
            Err(AnswerError::TooComplex {
                reason: Complexity::Work { stage, limit: l },
                ..
            }) if l == limit => {
                if !stages.contains(&stage) {
                    stages.push(stage);
                }
            }
            other => panic!("{limit}: {:?}", other.map(|_| ())),
        }
    }
    assert_eq!(
        stages,
        [
            Stage::Reading,
            Stage::Differentiating,
            Stage::Simplifying,
            Stage::Compiling,
            Stage::Evaluating
        ]
    );
}

// ---- nothing a student writes is refused ---------------------------------

#[test]
fn no_sample_answer_is_refused() {
    use oscillate::grade::submission::{read_submissions, SubmissionFormat};
    let exercises = super::feedback::prepared();
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/answers");
    let mut checked = 0;
    for entry in std::fs::read_dir(dir).expect("answers/") {
        let text = std::fs::read_to_string(entry.expect("entry").path()).expect("readable");
        for row in read_submissions(&text, SubmissionFormat::Csv).expect("header") {
            let Ok(s) = row.content else { continue };
            let Some(part) = exercises
                .iter()
                .find(|e| e.id == s.exercise)
                .and_then(|e| e.part(&s.part))
            else {
                continue;
            };
            let outcome = part.check(&s.exercise, &s.student, &s.answer);
            assert_eq!(outcome.too_complex, None, "{}", s.answer);
            checked += 1;
        }
    }
    assert!(checked > 50, "{checked}");
}

#[test]
fn the_section_closed_forms_use_a_sliver_of_the_budget() {
    use oscillate::grade::prepare::Reference;
    let mut most = 0;
    for exercise in super::feedback::prepared() {
        for part in &exercise.parts {
            if let Reference::Function(f) = &part.reference {
                let budget = Budget::answer();
                f.read_within(&f.reference_text(), &budget)
                    .unwrap_or_else(|e| panic!("{} {}: {e}", exercise.id, part.id));
                most = most.max(budget.used());
            }
        }
    }
    assert!(most < ANSWER_WORK / 100, "{most} units");
}

#[test]
fn long_answers_students_write_are_checked_and_right() {
    let part = function_part();
    let pi = "3.14159265358979323846264338327950288419716939937510582097494459230781640628620899862803482534211706798214808651328230664709384460955058223172535940812848111745028410270193852110555964462294895493038196";
    let nines = format!("0.{}", "9".repeat(600));
    let answers = [
        // Long decimal expansions.
        format!("{nines}*cos(1.{}1*t)", "0".repeat(300)),
        format!("cos(t) + {pi}e-220*sin({pi}*t)"),
        format!("cos(t)*{}", "1.".to_string() + &"0".repeat(990)),
        // 10,000-byte sums: a thousand equal parts, pairs that cancel.
        expand("<<cos(t)/700 + * 700>>0"),
        expand("cos(t)<< + sin({i}t) - sin({i}t) for i in 1..=420>>"),
        expand("cos(t)<< + 1e-12*exp(-{i}t)*cos({i}t) for i in 1..=340>>"),
        expand("cos(t)<< + 1e-15*cos(t/30)^{i} for i in 1..=420>>"),
    ];
    for answer in answers {
        assert!(answer.len() <= 10_000, "{} bytes", answer.len());
        let budget = Budget::answer();
        let prepared = part
            .read_within(&answer, &budget)
            .unwrap_or_else(|e| panic!("{e}: {}", &answer[..80]));
        assert!(
            budget.used() < ANSWER_WORK / 4,
            "{} units: {}",
            budget.used(),
            &answer[..80]
        );
        let outcome = part.check(&prepared, &["budget"]);
        assert!(outcome.correct, "{:?}: {}", outcome.feedback, &answer[..80]);
    }
}

#[test]
fn measure_sees_the_shape_of_what_was_read() {
    let e = read_answer(
        &expand("<<(t+{i}) for i in 1..=7>>"),
        &Context::new(Mode::Answer, &[]),
    )
    .unwrap()
    .value;
    let shape = measure(&e);
    assert_eq!((shape.factors, shape.tower, shape.nesting), (7, 0, 0));
}

// ---- equations ----------------------------------------------------------

#[test]
// The error is matched right here, once per equation.
#[allow(clippy::result_large_err)]
fn hostile_equations_are_refused_or_solved_quickly() {
    use oscillate::ode::{solve_text, OdeError, SolveError};
    let cases: [(&str, Option<Complexity>); 9] = [
        // Issue 9: 14 s before.
        (
            "1e4000x'' + 3e-4000x' + 7e4000x = 0",
            Some(Complexity::LargeNumber { digits: 4001 }),
        ),
        // Exact arithmetic on 300-digit coefficients (b = 10⁻⁶⁰⁰).
        ("1e300x'' + 1e-300x' + 1e300x = 0", None),
        ("1e300x'' + 3e300x' + 1e300x = 0", None),
        (
            "x'' + <<sin( * 21>>x<<) * 21>> = 0",
            Some(Complexity::Nesting { depth: 21 }),
        ),
        ("x'' + <<sin( * 20>>x<<) * 20>> = 0", None),
        (
            "x'' + t<<^t * 20>>*x = 0",
            Some(Complexity::PowerTower { height: 21 }),
        ),
        (
            "<<(m+{i}) for i in 1..=51>>x'' + x = 0",
            // 51 sums and x'' itself.
            Some(Complexity::Product { factors: 52 }),
        ),
        ("(1/3)^(1/3)^99 x'' + 2x' + x = 0", None),
        ("x'' + <<x + * 3000>>0 = 0", None),
    ];
    for (template, refused) in cases {
        let equation = expand(template);
        let label = equation.chars().take(60).collect::<String>();
        let (result, elapsed) =
            timed(move || solve_text(&equation, Some("1"), Some("1"), &[]).map(|s| s.regime));
        match (&refused, result) {
            (Some(reason), Err(SolveError::Ode(OdeError::TooComplex { reason: got }))) => {
                assert_eq!(&got, reason, "{label}")
            }
            (None, Ok(regime)) => assert!(regime.is_some(), "{label}"),
            (expected, got) => panic!("{label}: expected {expected:?}, got {got:?}"),
        }
        assert!(elapsed < SLOW, "{label}: {elapsed:?}");
    }
}

// ---- the command line ----------------------------------------------------

fn oscillate(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_oscillate"))
        .args(args)
        .output()
        .expect("the binary runs")
}

#[test]
fn the_commands_refuse_what_is_too_complex() {
    let tower = expand("t<<^t * 59>>");
    let started = Instant::now();
    let out = oscillate(&[
        "check",
        "x'' + x = 0",
        "--x0",
        "1",
        "--v0",
        "0",
        "--answer",
        &tower,
    ]);
    assert_eq!(out.status.code(), Some(1));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("too complex to check (a tower of 60 powers)"),
        "{stdout}"
    );
    let out = oscillate(&[
        "check",
        "x'' + x = 0",
        "--x0",
        "1",
        "--v0",
        "0",
        "--answer",
        &tower,
        "--format",
        "json",
    ]);
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    assert_eq!(
        json["too_complex"],
        serde_json::json!({"kind": "power_tower", "height": 60})
    );
    assert_eq!(json["score"], 0.0);
    // Without initial values, as a general solution.
    let out = oscillate(&["check", "x'' + x = 0", "--answer", &tower]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stdout).contains("a tower of 60 powers"));
    // eval shows an answer as the checker sees it: refused, exit 2.
    let out = oscillate(&["eval", &tower, "--at", "t=1"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("too complex to check: a tower of 60 powers")
    );
    // solve: issue 9's 14-second equation.
    let out = oscillate(&[
        "solve",
        "1e4000x'' + 3e-4000x' + 7e4000x = 0",
        "--x0",
        "1",
        "--v0",
        "1",
    ]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("too complex to solve: a number of 4,001 digits"),
        "{stderr}"
    );
    assert!(started.elapsed() < 4 * SLOW);
}

#[test]
fn grading_keeps_a_too_complex_answer_as_its_row() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let submissions = dir.path().join("class.csv");
    let report = dir.path().join("report.csv");
    let tower = expand("t<<^t * 59>>");
    std::fs::write(
        &submissions,
        format!("student,exercise,part,answer\nmallory,p3,c0,{tower}\nalice,p3,c0,10*cos(t)\n"),
    )
    .expect("writable");
    let out = oscillate(&[
        "grade",
        "--submissions",
        submissions.to_str().unwrap(),
        "--out",
        report.to_str().unwrap(),
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&report).expect("the report");
    let rows: Vec<&str> = text.lines().filter(|l| l.contains(",p3,c0,")).collect();
    assert_eq!(rows.len(), 2, "{text}");
    let mallory = rows
        .iter()
        .find(|r| r.starts_with("mallory"))
        .expect("mallory's row");
    assert!(
        mallory.contains("too complex to check (a tower of 60 powers)"),
        "{mallory}"
    );
    assert!(mallory.contains(",0,"), "{mallory}");
    let alice = rows
        .iter()
        .find(|r| r.starts_with("alice"))
        .expect("alice's row");
    assert!(alice.contains(",true,"), "{alice}");
}
