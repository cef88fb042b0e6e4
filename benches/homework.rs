//! Grading a 1,000-student class on the homework set (exercises/homework/, 9 exercises,
//! 50 parts: 50,000 answers), with and without per-student variants.
//!
//! - `with_variants`: every student answers for their own draw.
//! - `without_variants`: the same files with every drawn name fixed to one value (the
//!   specimen draw), so the whole class has the same numbers, as an exercise without a
//!   `[draw]` does.
//!
//! Both classes answer the same way: for each part, the right answer in one of two forms
//! (70%), a wrong answer (20%: the neighbouring part's right answer, or the right one
//! with a sign slipped) or a typo of the right one (10%), typed for the student's own
//! numbers, in one of three typings (see `Typing`): as the reference prints them, in
//! calculator decimals of the student's own, and (the controlled pair) with every number
//! a nudged decimal, so that with and without variants nearly every answer is a text of
//! its own and the two differ only by what variants themselves cost. Run with
//! `cargo bench --bench homework -- --warm-up-time 1 --measurement-time 10 --sample-size 10`;
//! it also prints how many distinct (part, draw, answer) keys each class has and one
//! run's split (with `HOMEWORK_SPLIT=1`, only that; with `HOMEWORK_PROFILE=1` also the
//! single-threaded cost of one student's reference for each part; with
//! `HOMEWORK_WRITE=DIR` each class is also written to `DIR/NAME.csv`; with
//! `HOMEWORK_REFERENCES=1` it only prepares the class's references, once, to count
//! their instructions with callgrind). Each class's grading in instructions, both
//! threads' work: `HOMEWORK_SPLIT=1 valgrind --tool=callgrind
//! --dump-before=homework::run --dump-after=homework::run BENCH_BINARY --bench`; the
//! even-numbered dumps are the six classes' `run`s, in the order below (`HOMEWORK_CLASSES=
//! NAME,NAME` runs only those).

#[allow(dead_code)]
#[path = "../tests/support/decimal_class.rs"]
mod decimal_class;
#[path = "../tests/support/exercise_files.rs"]
mod exercise_files;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use oscillate::grade::batch::{Assignment, Class};
use oscillate::grade::exercise::{DrawSource, Exercise, PartSpec};
use oscillate::grade::prepare::{number_value_with, prepare, PreparedExercise};
use oscillate::grade::report::{Format, GradescopeStyle, ReportWriter};
use oscillate::grade::submission::{read_submissions, SubmissionFormat};
use oscillate::grade::variant::{params_with, Drawer};
use oscillate::ode::solve_text;
use oscillate::symbolic::print::ascii;
use oscillate::symbolic::Expr;
use std::collections::{BTreeMap, BTreeSet};
use std::hint::black_box;
use std::ops::ControlFlow;

/// The allocator `oscillate` itself uses (src/main.rs), so that the bench
/// times what the command does.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

const STUDENTS: usize = 1000;

fn homework() -> Vec<Exercise> {
    exercise_files::parse_dir("exercises/homework")
}

/// The exercise with every drawn name fixed to the specimen draw's value: one version
/// for the whole class.
fn fixed(e: &Exercise) -> Exercise {
    let mut e = e.clone();
    let specimen = Drawer::new(&e).expect("draws").draw("");
    if let Some(draw) = &mut e.draw {
        for (entry, (_, value)) in draw.entries.iter_mut().zip(&specimen.values) {
            if let (DrawSource::Range { .. } | DrawSource::Choose { .. }, Expr::Num(n)) =
                (&entry.source, value)
            {
                entry.source = DrawSource::Choose {
                    values: vec![n.clone()],
                };
            }
        }
    }
    e
}

/// The right answer to part `i` for these values, in form `form` (0 or 1).
fn right(e: &Exercise, i: usize, values: &BTreeMap<String, Expr>, form: usize) -> String {
    let p = &e.parts[i];
    match &p.spec {
        PartSpec::Function {
            equation: Some(eq),
            x0,
            v0,
            params,
            ..
        } => {
            let s = solve_text(
                eq,
                x0.as_deref(),
                v0.as_deref(),
                &params_with(params, values),
            )
            .expect("solves");
            match (form, &s.amplitude_phase) {
                (1, Some(a)) => ascii(&a.form),
                _ => ascii(&s.particular.expect("particular")),
            }
        }
        PartSpec::Regime {
            equation: Some(eq),
            params,
            ..
        } => {
            let s = solve_text(eq, None, None, &params_with(params, values)).expect("solves");
            let words = s.damping_regime().expect("regime").words();
            if form == 1 {
                words.to_uppercase()
            } else {
                words.to_string()
            }
        }
        PartSpec::General { equation, params } => {
            let s = solve_text(equation, None, None, &params_with(params, values)).expect("solves");
            let g = ascii(&s.general);
            if form == 1 {
                g.replace("C1", "A").replace("C2", "B")
            } else {
                g
            }
        }
        PartSpec::Roots {
            equation: Some(eq),
            params,
            ..
        } => {
            let s = solve_text(eq, None, None, &params_with(params, values)).expect("solves");
            let [a, b] = s.roots.expect("roots");
            let (a, b) = (a.value.unwrap(), b.value.unwrap());
            if form == 1 {
                format!("{{{:.6} + {:.6}i, {:.6} + {:.6}i}}", b.re, b.im, a.re, a.im)
            } else {
                format!("{:.6} + {:.6}i, {:.6} + {:.6}i", a.re, a.im, b.re, b.im)
            }
        }
        PartSpec::Number { answer, unit, .. } => {
            let v = number_value_with(answer, values).expect("number");
            match (unit, form) {
                (Some(u), 0) => format!("{v:.6} {u}"),
                _ => format!("{v:.6}"),
            }
        }
        PartSpec::Equation { answer } => {
            let read = oscillate::syntax::read_equation(
                answer,
                &oscillate::syntax::Context::open(oscillate::syntax::Mode::Equation),
            )
            .expect("equation");
            let (l, r) = (
                read.value.lhs.substitute(values),
                read.value.rhs.substitute(values),
            );
            if form == 1 {
                format!("2*({}) = 2*({})", ascii(&l), ascii(&r))
            } else {
                format!("{} = {}", ascii(&l), ascii(&r))
            }
        }
        _ => "0".to_string(),
    }
}

/// SplitMix64, so the class is the same on every run.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

fn quote(field: &str) -> String {
    if field.contains([',', '"', '\n']) {
        format!("\"{}\"", field.replace('"', "\"\""))
    } else {
        field.to_string()
    }
}

/// How a class types its answers.
#[derive(Clone, Copy, PartialEq)]
enum Typing {
    /// As the reference prints them (exact fractions and roots).
    Exact,
    /// x(t) and the general solution with every constant a calculator decimal
    /// of the student's own (tests/support/decimal_class.rs: 12 digits, nudged
    /// by up to 999 units of the last), and roots and numbers each rounded to
    /// 5 to 9 significant digits of the student's choosing, as a class does
    /// that works its numbers out by hand.
    Decimals,
    /// Every decimal in every answer (x(t), general solutions, roots,
    /// numbers) one nudged 12-digit calculator decimal of the student's own,
    /// so that nearly every answer is a text of its own with or without
    /// variants. Not how a class types: the controlled case, in which the
    /// two classes differ only in their numbers, and grading them differs
    /// only by what variants themselves cost (each student's draw and
    /// references), not by how many distinct answers there are.
    OwnDecimals,
}

/// `text` with each number literal in it (a run of digits and points) as
/// `retype` gives it: it gets the literal, its value and the character before
/// it, and `None` keeps the literal as typed.
fn retyped(
    text: &str,
    mut retype: impl FnMut(&str, f64, Option<char>) -> Option<String>,
) -> String {
    let mut out = String::with_capacity(text.len() + 16);
    let mut rest = text;
    while let Some(start) = rest.find(|c: char| c.is_ascii_digit()) {
        out.push_str(&rest[..start]);
        let number = &rest[start..];
        let end = number
            .find(|c: char| !(c.is_ascii_digit() || c == '.'))
            .unwrap_or(number.len());
        let (literal, after) = number.split_at(end);
        let before = out.chars().next_back();
        match literal
            .parse::<f64>()
            .ok()
            .and_then(|v| retype(literal, v, before))
        {
            Some(typed) => out.push_str(&typed),
            None => out.push_str(literal),
        }
        rest = after;
    }
    out.push_str(rest);
    out
}

/// `text` with every decimal in it rounded to 5 to 9 significant digits (one
/// choice per decimal): well inside the default tolerance, and a text of the
/// student's own.
fn own_rounding(text: &str, rng: &mut decimal_class::Rng) -> String {
    retyped(text, |literal, v, _| {
        (literal.contains('.') && v != 0.0).then(|| {
            let digits = 5 + rng.below(5) as i32;
            let decimals = (digits - 1 - v.abs().log10().floor() as i32).max(0) as usize;
            format!("{v:.decimals$}")
        })
    })
}

/// `text` with every number in it a nudged 12-digit decimal
/// (tests/support/decimal_class.rs's calculator decimals), integers too,
/// but for 0, the digits of a name (`C1`) and a power's exponent (`s^2`),
/// which stay as typed.
fn own_decimals(text: &str, rng: &mut decimal_class::Rng) -> String {
    retyped(text, |_, v, before| {
        let kept = before.is_some_and(|c| c == '^' || c == '_' || c.is_alphanumeric());
        (v != 0.0 && !kept).then(|| decimal_class::decimal(v, rng))
    })
}

/// The class as CSV, and its number of distinct (exercise, part, values, answer) keys.
fn class(exercises: &[Exercise], typing: Typing) -> (String, usize) {
    let mut rng = Rng(2027);
    let mut calculator = decimal_class::Rng(2028);
    let drawers: Vec<Drawer> = exercises.iter().map(|e| Drawer::new(e).unwrap()).collect();
    let mut csv = String::from("student,exercise,part,answer\n");
    let mut distinct = BTreeSet::new();
    // Right answers per (exercise, part, values), computed once.
    let mut keys: BTreeMap<(usize, usize, Vec<String>, usize), String> = BTreeMap::new();
    for s in 0..STUDENTS {
        let student = format!("s{s:04}");
        for (k, e) in exercises.iter().enumerate() {
            let variant = drawers[k].draw(&student);
            let values = variant.map();
            let texts: Vec<String> = variant.texts().into_iter().map(|(_, v)| v).collect();
            for i in 0..e.parts.len() {
                let mut key = |i: usize, form: usize| {
                    keys.entry((k, i, texts.clone(), form))
                        .or_insert_with(|| right(e, i, &values, form))
                        .clone()
                };
                let roll = rng.below(10);
                let answer = match roll {
                    0..=6 => key(i, rng.below(2)),
                    7 => key((i + 1) % e.parts.len(), 0),
                    8 => key(i, 0).replacen('-', "+", 1),
                    _ => {
                        let a: Vec<char> = key(i, 0).chars().collect();
                        let at = rng.below(a.len().max(1));
                        a.iter()
                            .enumerate()
                            .filter(|(j, _)| *j != at)
                            .map(|(_, c)| c)
                            .collect()
                    }
                };
                let answer = match (&e.parts[i].spec, typing) {
                    (PartSpec::Function { .. } | PartSpec::General { .. }, Typing::Decimals) => {
                        let ctx = oscillate::syntax::Context::open(oscillate::syntax::Mode::Answer);
                        match oscillate::syntax::read_answer(&answer, &ctx) {
                            Ok(read) => decimal_class::typed_decimals(&read.value, &mut calculator),
                            Err(_) => answer,
                        }
                    }
                    (PartSpec::Roots { .. } | PartSpec::Number { .. }, Typing::Decimals) => {
                        own_rounding(&answer, &mut calculator)
                    }
                    (PartSpec::Regime { .. }, Typing::OwnDecimals) => answer,
                    (_, Typing::OwnDecimals) => own_decimals(&answer, &mut calculator),
                    _ => answer,
                };
                distinct.insert((k, i, texts.clone(), answer.clone()));
                csv.push_str(&format!(
                    "{student},{},{},{}\n",
                    e.id,
                    e.parts[i].id,
                    quote(&answer)
                ));
            }
        }
    }
    (csv, distinct.len())
}

/// Reads the class, plans it (drawing every student's numbers and preparing their
/// references), grades it and writes the CSV report; returns the report's length.
fn run(exercises: &[PreparedExercise], csv: &str) -> usize {
    let mut class = Class::new(exercises);
    for row in read_submissions(csv, SubmissionFormat::Csv).expect("header") {
        class.push(row);
    }
    let plan = class.plan(&Assignment::Appearing).expect("plan");
    let mut writer =
        ReportWriter::new(Format::Csv, &plan, GradescopeStyle::default()).expect("writer");
    let mut out = writer.start();
    plan.grade(&|_| {}, &mut |rows| {
        out.push_str(&writer.rows(rows));
        ControlFlow::Continue(())
    });
    out.push_str(&writer.finish().0);
    out.len()
}

fn bench(c: &mut Criterion) {
    let drawn = homework();
    // HOMEWORK_REFERENCES=1 only draws the 1,000 students' numbers and prepares
    // their references, once, and stops: the work variants add, to count with
    // callgrind.
    if std::env::var_os("HOMEWORK_REFERENCES").is_some() {
        let prepared: Vec<PreparedExercise> = drawn
            .iter()
            .map(|e| prepare(e).expect("prepares"))
            .collect();
        let students: Vec<String> = (0..STUDENTS).map(|s| format!("s{s:04}")).collect();
        let names: Vec<&str> = students.iter().map(String::as_str).collect();
        let class = oscillate::grade::variant::Draws::new(&prepared, &names, &[]);
        black_box(&class);
        return;
    }
    let same: Vec<Exercise> = drawn.iter().map(fixed).collect();
    let mut group = c.benchmark_group("homework");
    for (name, files, typing) in [
        ("with_variants", &drawn, Typing::Exact),
        ("without_variants", &same, Typing::Exact),
        ("with_variants_decimals", &drawn, Typing::Decimals),
        ("without_variants_decimals", &same, Typing::Decimals),
        ("with_variants_own_decimals", &drawn, Typing::OwnDecimals),
        ("without_variants_own_decimals", &same, Typing::OwnDecimals),
    ] {
        // HOMEWORK_CLASSES=NAME,NAME runs only those classes (to profile them).
        if let Ok(only) = std::env::var("HOMEWORK_CLASSES") {
            if !only.split(',').any(|n| n == name) {
                continue;
            }
        }
        let (csv, distinct) = class(files, typing);
        let rows = csv.lines().count() - 1;
        // HOMEWORK_WRITE=DIR writes each class to DIR/NAME.csv, to time or profile
        // `oscillate grade` on it.
        if let Some(dir) = std::env::var_os("HOMEWORK_WRITE") {
            let path = std::path::Path::new(&dir).join(format!("{name}.csv"));
            std::fs::write(&path, &csv).expect("writes the class");
        }
        eprintln!(
            "{name}: {STUDENTS} students, {rows} answers, {distinct} distinct (part, draw, answer)"
        );
        // One run's split: preparing the files, the class's draws and references
        // (part of `grade`, timed here on its own too), and the whole grade.
        let start = std::time::Instant::now();
        let prepared: Vec<PreparedExercise> = files
            .iter()
            .map(|e| prepare(e).expect("prepares"))
            .collect();
        let prepared_at = start.elapsed();
        let students: Vec<String> = (0..STUDENTS).map(|s| format!("s{s:04}")).collect();
        let names: Vec<&str> = students.iter().map(String::as_str).collect();
        let class = oscillate::grade::variant::Draws::new(&prepared, &names, &[]);
        let slots: usize = prepared
            .iter()
            .enumerate()
            .map(|(e, x)| (0..x.parts.len()).map(|p| class.slots(e, p)).sum::<usize>())
            .sum();
        let drawn_at = start.elapsed();
        drop(class);
        black_box(run(&prepared, &csv));
        let graded_at = start.elapsed();
        eprintln!(
            "  one run: prepare {:?}, draws and {slots} references {:?}, grade and report {:?}",
            prepared_at,
            drawn_at - prepared_at,
            graded_at - drawn_at
        );
        if std::env::var_os("HOMEWORK_PROFILE").is_some() && name == "with_variants" {
            profile(&prepared);
        }
        if std::env::var_os("HOMEWORK_SPLIT").is_some() {
            continue;
        }
        group.throughput(Throughput::Elements(rows as u64));
        group.bench_function(name, |b| {
            b.iter(|| {
                // Preparing is part of grading a class: with variants it is done per
                // distinct draw of each part.
                let prepared: Vec<PreparedExercise> = files
                    .iter()
                    .map(|e| prepare(e).expect("prepares"))
                    .collect();
                black_box(run(&prepared, black_box(&csv)))
            })
        });
    }
    group.finish();
}

/// Single-threaded cost of preparing one student's reference, per part.
fn profile(prepared: &[PreparedExercise]) {
    for e in prepared {
        let Some(v) = &e.variants else { continue };
        let variants: Vec<_> = (0..100).map(|s| v.draw(&format!("p{s}"))).collect();
        for (i, part) in v.exercise().parts.iter().enumerate() {
            let start = std::time::Instant::now();
            for variant in &variants {
                black_box(v.prepare_part(i, variant).expect("prepares"));
            }
            eprintln!(
                "  {} {} ({}): {:?} per reference",
                e.id,
                part.id,
                part.kind(),
                start.elapsed() / variants.len() as u32
            );
        }
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
