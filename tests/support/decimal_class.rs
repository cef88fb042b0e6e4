//! A class that types calculator decimals, so that almost no two answers
//! are alike: shared by the `grade` bench (100,000 rows) and the test that
//! pins its report (tests/grade_decimals.rs, about a thousand rows).
//!
//! Each answer is an answer of the feedback corpus (tests/data/answers/*.csv:
//! right answers in several forms and the wrong answer of each diagnosed
//! mistake) with its numbers written as a calculator shows them: every
//! constant subexpression (`sqrt(15)/4`, `10/sqrt(15)`, `-1/4`) becomes one
//! decimal of 12 significant digits, and each such decimal is nudged by up
//! to 999 units of its last digit, as rounding at different steps and
//! constants copied to fewer places would. A relative change of at most
//! 1e-8 decides no verdict (the tolerance is 1e-3 of the motion), so each
//! answer keeps the corpus's verdict (a test checks), and most rows are
//! texts of their own. Integers stay integers (`10`, `t^2`); answers that
//! do not parse are kept as typed.
//!
//! The parts are those whose right answers have a decimal to type (p3's
//! c = 5, 10, 25, 30, p4's k = 2, 5, 15 and the five worked examples; not
//! `10*cos(t)` or `10*exp(-t)*(1 + t)`). Every student answers each of
//! them once, in corpus order, and right answers are drawn three times as
//! often as each wrong one.

use oscillate::grade::prepare::{PreparedExercise, Reference};
use oscillate::grade::submission::{read_submissions, SubmissionFormat};
use oscillate::symbolic::eval::eval_real;
use oscillate::symbolic::print::ascii;
use oscillate::symbolic::{Expr, Number};
use oscillate::syntax::{read_answer, Context, Mode};

/// SplitMix64, so the class is the same on every run.
pub struct Rng(pub u64);

impl Rng {
    pub fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    pub fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// One corpus answer of a function part.
#[derive(Clone, Debug)]
pub struct Template {
    pub exercise: String,
    pub part: String,
    /// The answer as the corpus types it.
    pub answer: String,
    /// The corpus's case (`right-textbook`, `damping-ignored`, …).
    pub case: String,
    /// The answer read, when it parses; the names it may use.
    reading: Option<Expr>,
}

impl Template {
    /// Whether the corpus files this answer as right.
    pub fn right(&self) -> bool {
        self.case.starts_with("right")
    }
}

/// The corpus answers of every function part, in corpus order
/// (file name, then line).
pub fn templates(exercises: &[PreparedExercise]) -> Vec<Template> {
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
            let Some(f) = exercises
                .iter()
                .filter(|e| e.id == s.exercise)
                .flat_map(|e| &e.parts)
                .find(|q| q.id == s.part)
                .and_then(|q| match &q.reference {
                    Reference::Function(f) => Some(f),
                    _ => None,
                })
            else {
                continue;
            };
            let names: Vec<&str> = f.symbols().iter().map(String::as_str).collect();
            let reading = read_answer(&s.answer, &Context::new(Mode::Answer, &names))
                .ok()
                .map(|r| r.value);
            out.push(Template {
                exercise: s.exercise,
                part: s.part,
                answer: s.answer,
                case: s.student,
                reading,
            });
        }
    }
    out
}

/// `v` with 12 significant digits, moved by 1 to 999 units of its last
/// digit either way, in positional notation.
pub fn decimal(v: f64, rng: &mut Rng) -> String {
    if v == 0.0 || !v.is_finite() {
        return "0".to_string();
    }
    let exponent = v.abs().log10().floor() as i32;
    // |v| = mantissa · 10^(exponent − 11), mantissa of 12 digits.
    let scale = 10f64.powi(exponent - 11);
    let nudge = 1 + rng.below(999) as i64;
    let nudge = if rng.below(2) == 0 { nudge } else { -nudge };
    let mantissa = ((v.abs() / scale).round() as i64 + nudge).max(1);
    let digits = mantissa.to_string();
    // The decimal point goes after `exponent + 1` digits (before, padded
    // with zeros, for |v| < 1).
    let point = exponent + 1 + (digits.len() as i32 - 12);
    let body = if point <= 0 {
        format!("0.{}{digits}", "0".repeat((-point) as usize))
    } else if point as usize >= digits.len() {
        format!("{digits}{}", "0".repeat(point as usize - digits.len()))
    } else {
        let (int, frac) = digits.split_at(point as usize);
        format!("{int}.{frac}")
    };
    if v < 0.0 {
        format!("-{body}")
    } else {
        body
    }
}

/// A number for the constant value `v`: an integer as itself, anything
/// else as a nudged 12-digit decimal.
fn number(v: f64, rng: &mut Rng) -> Expr {
    if v.fract() == 0.0 && v.abs() < 1e6 {
        return Expr::Num(Number::integer(v as i64));
    }
    let text = decimal(v, rng);
    let n = Number::parse_literal(text.trim_start_matches('-')).expect("a decimal literal");
    Expr::Num(if v < 0.0 { n.neg() } else { n })
}

fn constant(e: &Expr) -> Option<f64> {
    if !e.is_constant() {
        return None;
    }
    eval_real(e, &Default::default())
        .ok()
        .filter(|v| v.is_finite())
}

/// `e` with every constant subexpression folded into one decimal: the
/// constant terms of a sum and the constant factors of a product together,
/// as a calculator user writes them; integer exponents stay.
fn decimals(e: &Expr, rng: &mut Rng) -> Expr {
    if let Some(v) = constant(e) {
        return number(v, rng);
    }
    match e {
        Expr::Add(xs) | Expr::Mul(xs) => {
            let sum = matches!(e, Expr::Add(_));
            let (constants, varying): (Vec<&Expr>, Vec<&Expr>) =
                xs.iter().partition(|x| constant(x).is_some());
            let mut out: Vec<Expr> = Vec::new();
            if !constants.is_empty() {
                let folded = if sum {
                    Expr::add(constants.into_iter().cloned().collect())
                } else {
                    Expr::mul(constants.into_iter().cloned().collect())
                };
                match constant(&folded) {
                    // The neutral element (0 of a sum, 1 of a product) is
                    // dropped, as the corpus's answer does not write it.
                    Some(v) if v != if sum { 0.0 } else { 1.0 } => out.push(number(v, rng)),
                    Some(_) => {}
                    None => out.push(folded),
                }
            }
            out.extend(varying.into_iter().map(|x| decimals(x, rng)));
            if sum {
                Expr::add(out)
            } else {
                Expr::mul(out)
            }
        }
        Expr::Pow(b, x) => {
            // An integer or half-integer exponent is typed as it is (t^2,
            // sqrt(u), 1/u).
            let exponent = match constant(x) {
                Some(v) if (2.0 * v).fract() == 0.0 => (**x).clone(),
                _ => decimals(x, rng),
            };
            Expr::pow(decimals(b, rng), exponent)
        }
        Expr::Call(f, a) => Expr::call(*f, decimals(a, rng)),
        other => other.clone(),
    }
}

/// The answer a student types for `template`: its numbers as nudged
/// 12-digit decimals, or the corpus's text when it does not parse.
pub fn typed(template: &Template, rng: &mut Rng) -> String {
    match &template.reading {
        Some(e) => typed_decimals(e, rng),
        None => template.answer.clone(),
    }
}

/// `e` as a calculator user types it: every constant subexpression one
/// nudged 12-digit decimal (integers and integer exponents stay).
pub fn typed_decimals(e: &Expr, rng: &mut Rng) -> String {
    ascii(&decimals(e, rng))
}

fn quote(field: &str) -> String {
    if field.contains([',', '"', '\n']) {
        format!("\"{}\"", field.replace('"', "\"\""))
    } else {
        field.to_string()
    }
}

/// A class of about `rows` rows (a whole number of students, each
/// answering every function part once) as CSV, seeded by `seed`; and the
/// number of distinct (exercise, part, answer) texts in it.
pub fn class(exercises: &[PreparedExercise], rows: usize, seed: u64) -> (String, usize) {
    let templates = templates(exercises);
    let mut parts: Vec<(&str, &str)> = Vec::new();
    for t in &templates {
        let typed_with_decimals = typed(t, &mut Rng(0)).contains('.');
        if t.right() && typed_with_decimals && !parts.contains(&(&t.exercise, &t.part)) {
            parts.push((&t.exercise, &t.part));
        }
    }
    // Per part, the answers to draw from: right ones three times.
    let pools: Vec<Vec<&Template>> = parts
        .iter()
        .map(|&(e, p)| {
            templates
                .iter()
                .filter(|t| t.exercise == e && t.part == p)
                .flat_map(|t| std::iter::repeat_n(t, if t.right() { 3 } else { 1 }))
                .collect()
        })
        .collect();
    let mut rng = Rng(seed);
    let students = rows.div_ceil(parts.len());
    let mut csv = String::from("student,exercise,part,answer\n");
    let mut distinct = std::collections::HashSet::new();
    for s in 0..students {
        for (&(e, p), pool) in parts.iter().zip(&pools) {
            let answer = typed(pool[rng.below(pool.len())], &mut rng);
            csv.push_str(&format!("s{s:05},{e},{p},{}\n", quote(&answer)));
            distinct.insert((e, p, answer));
        }
    }
    (csv, distinct.len())
}
