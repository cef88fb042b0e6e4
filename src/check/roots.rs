//! Roots answers: the characteristic roots as a list in any order, as students write
//! them: `-2 ± √2`, `-1/2 + (√7/2)i, -1/2 - (√7/2)i`, `{-1, -2}`, `s = -3, -3` or a
//! double root once (`-3`), complex with `i` or `j`, exact or decimal.
//!
//! The list and `±` are split here, before the expression parser sees the items (the
//! grammar has neither commas nor `±`): an item with one `±` (also `+-`, `+/-`) stands for
//! two roots, with `+` and with `-` in its place, wherever in the item it is
//! (`(-4 ± sqrt(8))/2`). Each item is then an expression in which `i` and `j` are the
//! imaginary unit.

use super::feedback::{Check, CheckKind, Feedback, Finding, Secret};
use super::{read_as, Outcome, PrepareError};
use crate::ode::{RecentSolves, SolveError};
use crate::symbolic::eval::eval_complex;
use crate::symbolic::print::ascii;
use crate::symbolic::Expr;
use crate::syntax::{read_expression, Context, Mode, ParseError};
use num_complex::Complex64;
use std::collections::BTreeMap;

/// The default tolerance: each root within this fraction of its own size (see
/// [`PreparedRoots::check`]).
pub const DEFAULT_TOLERANCE: f64 = 1e-3;

/// A root this small against the largest root's size is measured against
/// this fraction of the largest root's size rather than its own (see
/// [`PreparedRoots::check`]): only a root at 0 needs it.
const ZERO_ROOT: f64 = 1e-9;

/// The most items a roots answer may list (more is not a list of roots,
/// and is reported as more than this many).
pub const MAX_ITEMS: usize = 16;

/// A roots part, ready to check answers against.
#[derive(Clone, Debug, PartialEq)]
pub struct PreparedRoots {
    /// The two roots (a double root twice).
    pub roots: [Complex64; 2],
    tolerance: f64,
}

/// One item of a roots list, read.
#[derive(Clone, Debug, PartialEq)]
pub struct Item {
    /// The item as read (ASCII, `i` for the imaginary unit).
    pub reading: String,
    /// Its value.
    pub value: Complex64,
}

/// Why a roots list does not read.
#[derive(Clone, Debug, PartialEq)]
pub enum ListError {
    /// An item does not parse.
    Parse {
        /// The item's text.
        item: String,
        /// The parser's error.
        error: ParseError,
    },
    /// An item is not a finite number.
    NotANumber {
        /// The item's text.
        item: String,
    },
    /// More items than a list of roots has.
    TooMany,
    /// An item with more than one `±`.
    PlusMinusTwice {
        /// The item's text.
        item: String,
    },
    /// An item past the shape limits every answer has
    /// ([`crate::symbolic::budget::ANSWER_LIMITS`]).
    TooComplex {
        /// Why.
        reason: crate::symbolic::budget::Complexity,
    },
}

impl PreparedRoots {
    /// The characteristic roots of `equation` with `params` substituted.
    pub fn from_equation(
        equation: &str,
        params: &[(String, String)],
        tolerance: f64,
    ) -> Result<PreparedRoots, PrepareError> {
        Self::from_equation_with(equation, params, tolerance, &RecentSolves::none())
    }

    /// [`PreparedRoots::from_equation`], solving through `solves`.
    pub fn from_equation_with(
        equation: &str,
        params: &[(String, String)],
        tolerance: f64,
        solves: &RecentSolves,
    ) -> Result<PreparedRoots, PrepareError> {
        let solution = solves
            .solve_text(equation, None, None, params)
            .map_err(|e| match e {
                SolveError::Parse { what, text, error } => {
                    PrepareError::Parse { what, text, error }
                }
                SolveError::Ode(e) => PrepareError::Solve(e.to_string()),
            })?;
        let values = solution
            .roots
            .as_ref()
            .and_then(|[a, b]| a.value.zip(b.value))
            .filter(|(a, b)| [a.re, a.im, b.re, b.im].iter().all(|v| v.is_finite()))
            .ok_or_else(|| {
                PrepareError::Invalid(format!(
                    "the roots of `{equation}` depend on symbols; give them values"
                ))
            })?;
        Ok(PreparedRoots::new([values.0, values.1], tolerance))
    }

    /// Roots written out (`-2 ± sqrt(2)`), read as answers are.
    pub fn from_answer(text: &str, tolerance: f64) -> Result<PreparedRoots, PrepareError> {
        let items = read_list(text).map_err(|e| match e {
            ListError::Parse { item, error } => PrepareError::Parse {
                what: "the reference roots".to_string(),
                text: item,
                error,
            },
            ListError::NotANumber { item } => {
                PrepareError::Invalid(format!("the root `{item}` is not a finite number"))
            }
            ListError::TooMany => {
                PrepareError::Invalid("a second-order equation has two roots".to_string())
            }
            ListError::PlusMinusTwice { item } => PrepareError::Invalid(format!(
                "the root `{item}` has more than one ±; a second-order equation has two roots"
            )),
            ListError::TooComplex { reason } => {
                PrepareError::Invalid(format!("the reference roots are too complex: {reason:?}"))
            }
        })?;
        let roots = match items.as_slice() {
            [a] => [a.value, a.value],
            [a, b] => [a.value, b.value],
            _ => {
                return Err(PrepareError::Invalid(format!(
                    "list the two roots (or a double root once); `{text}` has {}",
                    items.len()
                )))
            }
        };
        // The characteristic roots of m x'' + c x' + k x = 0 with real m, c,
        // k are two reals or a conjugate pair: `1 + i` alone, or `1 + i, 2 - i`,
        // is no such equation's, and no student could be right.
        // (Within the part's tolerance, as an instructor may type decimals.)
        let [a, b] = roots;
        let within = if tolerance > 0.0 {
            tolerance
        } else {
            DEFAULT_TOLERANCE
        } * a.norm().max(b.norm());
        let real = |z: Complex64| z.im.abs() <= within;
        let conjugates = (a - b.conj()).norm() <= within;
        if !(conjugates || real(a) && real(b)) {
            return Err(PrepareError::Invalid(format!(
                "the roots `{text}` are not those of a real equation: they are two real numbers or a conjugate pair p ± qi (give both, as `-1/2 ± (sqrt(7)/2)i`)"
            )));
        }
        Ok(PreparedRoots::new(roots, tolerance))
    }

    /// The roots given outright.
    pub fn new(roots: [Complex64; 2], tolerance: f64) -> PreparedRoots {
        PreparedRoots {
            roots,
            tolerance: if tolerance > 0.0 {
                tolerance
            } else {
                DEFAULT_TOLERANCE
            },
        }
    }

    fn scale(&self) -> f64 {
        self.roots
            .iter()
            .map(|z| z.norm())
            .fold(0.0, f64::max)
            .max(1e-12)
    }

    /// Whether `given` is the reference root `root`, within the tolerance of
    /// the root's own size. Relative to the largest root's size, as it was,
    /// a slow root far from the fast one was hardly checked: `-28.545, -0.43`
    /// passed for −28.5446 and −0.455428 (−0.43 is 5.6% off). A root at 0
    /// (x'' + 5x' = 0) has no size of its own; it is measured against
    /// [`ZERO_ROOT`] times the largest root's size. That floor is far below
    /// any root a spring has (the slow root of x'' + 1000x' + x = 0 is 1e-6 of
    /// the fast one and is still checked to its own size), so a root is
    /// judged at the floor only when it is, to a double's precision, 0.
    fn close(&self, given: Complex64, root: Complex64) -> bool {
        let size = root.norm().max(ZERO_ROOT * self.scale());
        (given - root).norm() <= self.tolerance * size
    }

    /// Whether `given` is the multiset of the roots (a double root may be given once).
    fn matches(&self, given: &[Complex64]) -> bool {
        let [r1, r2] = self.roots;
        match given {
            [z] => self.close(r1, r2) && self.close(*z, r1),
            [a, b] => {
                (self.close(*a, r1) && self.close(*b, r2))
                    || (self.close(*a, r2) && self.close(*b, r1))
            }
            _ => false,
        }
    }

    /// How many of `given` match distinct roots.
    fn matched(&self, given: &[Complex64]) -> usize {
        let mut free = [true, true];
        let mut count = 0;
        for z in given {
            if let Some(i) = (0..2).find(|&i| free[i] && self.close(*z, self.roots[i])) {
                free[i] = false;
                count += 1;
            }
        }
        count
    }

    fn expected(&self) -> Secret<Vec<(f64, f64)>> {
        Secret(self.roots.iter().map(|z| (z.re, z.im)).collect())
    }

    /// Checks a typed list of roots: right when each reference root is matched
    /// by one given root within the tolerance of that root's own size (a root
    /// at 0, or below 1e-9 of the largest root's size, within the tolerance
    /// of 1e-9 of the largest root's size).
    pub fn check(&self, answer: &str) -> Outcome {
        if answer.trim().is_empty() {
            return Outcome::empty();
        }
        let items = match read_list(answer) {
            Ok(items) => items,
            Err(ListError::Parse { item, error }) => return Outcome::unparsed(&item, &error),
            Err(ListError::NotANumber { item }) => {
                return wrong(None, vec![Feedback::RootNotANumber { item }], 0, 2)
            }
            Err(ListError::TooComplex { reason }) => return Outcome::too_complex(&reason),
            Err(ListError::PlusMinusTwice { item }) => {
                return wrong(None, vec![Feedback::RootsPlusMinusTwice { item }], 0, 2)
            }
            Err(ListError::TooMany) => {
                return wrong(
                    None,
                    vec![Feedback::RootsCount {
                        given: MAX_ITEMS + 1,
                    }],
                    0,
                    2,
                )
            }
        };
        let reading = items
            .iter()
            .map(|i| i.reading.clone())
            .collect::<Vec<_>>()
            .join(", ");
        let given: Vec<Complex64> = items.iter().map(|i| i.value).collect();
        if self.matches(&given) {
            let mut feedback = vec![Feedback::Correct];
            if given.len() == 1 {
                feedback.push(Feedback::DoubleRootOnce);
            }
            return Outcome::matched(
                true,
                reading,
                feedback,
                Finding::RootsMatched { matched: 2, of: 2 },
            );
        }
        let matched = self.matched(&given);
        let [r1, r2] = self.roots;
        let complex_pair = !self.close(r1, r2) && r1.im.abs() > self.tolerance * self.scale();
        let negated: Vec<Complex64> = given.iter().map(|z| -z).collect();
        let one_complex = |z: &Complex64| self.close(*z, r1) || self.close(*z, r2);
        let mut feedback = Vec::new();
        if complex_pair
            && ((given.len() == 1 && one_complex(&given[0]))
                || (given.len() == 2
                    && (given[0] - given[1]).norm() <= self.tolerance * self.scale()
                    && one_complex(&given[0])))
        {
            feedback.push(Feedback::MissingConjugate {
                given: (given[0].re, given[0].im),
            });
        } else if given.len() > 2 || given.is_empty() {
            feedback.push(Feedback::RootsCount { given: given.len() });
        } else if self.matches(&negated) {
            feedback.push(Feedback::RootsSignSlip);
        } else {
            // Which part of −b ± √(b² − a²) is off, when the roots are complex.
            if complex_pair && given.len() == 2 {
                let tol = self.tolerance * self.scale();
                let re_right = given.iter().all(|z| (z.re - r1.re).abs() <= tol);
                let ims = |a: f64, b: f64| {
                    ((a - r1.im).abs() <= tol && (b - r2.im).abs() <= tol)
                        || ((a - r2.im).abs() <= tol && (b - r1.im).abs() <= tol)
                };
                let im_right = ims(given[0].im, given[1].im);
                if re_right != im_right {
                    feedback.push(Feedback::RootsPartOff {
                        real_right: re_right,
                    });
                }
            }
            feedback.push(Feedback::RootsWrong {
                right: matched,
                expected: self.expected(),
            });
        }
        wrong(Some(reading), feedback, matched, 2)
    }
}

fn wrong(reading: Option<String>, feedback: Vec<Feedback>, matched: usize, of: usize) -> Outcome {
    let mut checks = Vec::new();
    if let Some(r) = &reading {
        checks.push(read_as(r));
    }
    checks.push(Check {
        kind: CheckKind::Matches,
        passed: false,
        finding: Finding::RootsMatched { matched, of },
    });
    Outcome {
        correct: false,
        score: 0.0,
        interpreted: reading,
        feedback,
        checks,
        too_complex: None,
    }
}

/// The context items are read in: `i` and `j` are known (the imaginary unit), `t` is not.
fn item_context() -> Context {
    let mut ctx = Context::new(Mode::Expression, &["i", "j"]);
    ctx.independent = String::new();
    ctx
}

/// Splits `text` at commas and semicolons outside brackets, at line breaks
/// between roots, before a root's own `name =` (`s1 = -1 s2 = -2`), and at
/// the words `and` and `or` between spaces (`-1 and -2`, `s = -1 or s = -2`,
/// as a list is said; no root reads a name, so the words stand for nothing
/// else).
///
/// Linear in the length of `text`, however long its runs of spaces: what
/// is before and after a space is known without scanning the run again (an
/// answer of one root, a run of 100,000 spaces and another took 26 s).
fn split_top(text: &str) -> Vec<&str> {
    let mut depth = 0i32;
    let mut start = 0;
    let mut out = Vec::new();
    let mut skip_to = 0;
    // Where the text's last character that is not a space ends.
    let content_end = text.trim_end().len();
    // Whether `text[start..i]` holds a character that is not a space.
    let mut content = false;
    // Whether a root's own name follows the run of spaces `i` is in: the same
    // for every space of the run, so looked for once a run.
    let mut names_next: Option<bool> = None;
    for (i, c) in text.char_indices() {
        if !c.is_whitespace() {
            names_next = None;
        }
        if i < skip_to {
            continue;
        }
        match c {
            '(' | '[' | '{' => depth += 1,
            ')' | ']' | '}' => depth -= 1,
            ',' | ';' if depth == 0 => {
                out.push(&text[start..i]);
                start = i + c.len_utf8();
                content = false;
                continue;
            }
            // A line break between two roots, as a list typed one per line
            // (`-1` then `-2` below it), or a space before the next root's
            // own name (`s=-1 s=-2`).
            c if depth == 0
                && c.is_whitespace()
                && content
                && i < content_end
                && (c == '\n' || *names_next.get_or_insert_with(|| names_a_root(&text[i..]))) =>
            {
                out.push(&text[start..i]);
                start = i + c.len_utf8();
                content = false;
                continue;
            }
            c if depth == 0 && c.is_whitespace() => {
                let rest = &text[i + c.len_utf8()..];
                let word = ["and", "or"].into_iter().find(|w| {
                    rest.get(..w.len())
                        .is_some_and(|r| r.eq_ignore_ascii_case(w))
                        && rest[w.len()..].starts_with(char::is_whitespace)
                });
                if let Some(w) = word {
                    out.push(&text[start..i]);
                    start = i + c.len_utf8() + w.len();
                    skip_to = start;
                    content = false;
                    continue;
                }
            }
            _ => {}
        }
        content |= !c.is_whitespace();
    }
    out.push(&text[start..]);
    out
}

/// Whether `rest` begins (after spaces) with a name and `=`, as the second
/// root of `s1 = -1 s2 = -2` does.
fn names_a_root(rest: &str) -> bool {
    let rest = rest.trim_start();
    let name = rest
        .find(|c: char| {
            !(c.is_alphanumeric() || c == '_' || ('\u{2080}'..='\u{2089}').contains(&c))
        })
        .unwrap_or(rest.len());
    name > 0 && rest.starts_with(char::is_alphabetic) && rest[name..].trim_start().starts_with('=')
}

/// `{-1, -2}` → `-1, -2`: a list wrapped whole in one pair of brackets.
fn unwrap_list(text: &str) -> &str {
    let t = text.trim();
    let pairs = [('{', '}'), ('[', ']'), ('(', ')')];
    for (open, close) in pairs {
        if t.starts_with(open) && t.ends_with(close) {
            let inner = &t[open.len_utf8()..t.len() - close.len_utf8()];
            // The brackets must match each other, not `(a), (b)`.
            let mut depth = 0i32;
            let balanced = inner.chars().all(|c| {
                match c {
                    '(' | '[' | '{' => depth += 1,
                    ')' | ']' | '}' => depth -= 1,
                    _ => {}
                }
                depth >= 0
            });
            if balanced && split_top(inner).len() > 1 {
                return inner;
            }
        }
    }
    t
}

/// `s = -2` → `-2`, `s1 = -2` → `-2`: a leading name and `=`.
fn strip_name(item: &str) -> &str {
    match item.split_once('=') {
        Some((name, rest))
            if !name.trim().is_empty()
                && name.trim().chars().all(|c| c.is_alphanumeric() || c == '_') =>
        {
            rest
        }
        _ => item,
    }
}

/// `-1 (double)` → (`-1`, true): a root marked as counted twice, in brackets
/// or after it (`(double root)`, `(repeated)`, `twice`, `(multiplicity 2)`,
/// `(x2)`), as a double root is often written.
fn without_multiplicity(item: &str) -> (&str, bool) {
    const MARKS: [&str; 9] = [
        "double",
        "double root",
        "repeated",
        "repeated root",
        "twice",
        "multiplicity 2",
        "x2",
        "×2",
        "2x",
    ];
    let is_mark = |text: &str| {
        let words: Vec<&str> = text.split_whitespace().collect();
        MARKS.contains(&words.join(" ").to_lowercase().as_str())
    };
    let t = item.trim_end();
    if let Some(inner) = t.strip_suffix(')') {
        if let Some(open) = inner.rfind('(') {
            if is_mark(&inner[open + 1..]) && !inner[..open].trim().is_empty() {
                return (inner[..open].trim_end(), true);
            }
        }
    }
    for mark in [
        "double root",
        "repeated root",
        "twice",
        "double",
        "repeated",
    ] {
        let cut = t
            .len()
            .checked_sub(mark.len())
            .filter(|&at| t.is_char_boundary(at));
        if let Some(at) = cut {
            let (head, tail) = t.split_at(at);
            if tail.eq_ignore_ascii_case(mark)
                && head.ends_with(char::is_whitespace)
                && !head.trim().is_empty()
            {
                return (head.trim_end(), true);
            }
        }
    }
    (item, false)
}

/// Reads a list of roots.
pub fn read_list(text: &str) -> Result<Vec<Item>, ListError> {
    let text = strip_name(text.trim());
    let mut sources: Vec<String> = Vec::new();
    for item in split_top(unwrap_list(text)) {
        let item = strip_name(item).trim();
        if item.is_empty() {
            continue;
        }
        let (item, twice) = without_multiplicity(item);
        let normal = item.replace("+/-", "±").replace("+-", "±");
        match normal.matches('±').count() {
            0 if twice => {
                sources.push(normal.clone());
                sources.push(normal);
            }
            0 => sources.push(normal),
            1 => {
                sources.push(normal.replacen('±', "+", 1));
                sources.push(normal.replacen('±', "-", 1));
            }
            _ => {
                return Err(ListError::PlusMinusTwice {
                    item: crate::syntax::diagnostic::abbreviate(item, 40).into_owned(),
                })
            }
        }
        if sources.len() > MAX_ITEMS {
            return Err(ListError::TooMany);
        }
    }
    let unit = BTreeMap::from([
        ("i".to_string(), Expr::sqrt(Expr::int(-1))),
        ("j".to_string(), Expr::sqrt(Expr::int(-1))),
    ]);
    let ctx = item_context();
    let mut items = Vec::with_capacity(sources.len());
    for source in sources {
        let read = read_expression(&source, &ctx).map_err(|error| ListError::Parse {
            item: source.clone(),
            error,
        })?;
        crate::symbolic::budget::gate(&read.value, &crate::symbolic::budget::ANSWER_LIMITS)
            .map_err(|refused| ListError::TooComplex {
                reason: refused.reason,
            })?;
        let value = eval_complex(&read.value.substitute(&unit), &Default::default())
            .ok()
            .filter(|z| z.re.is_finite() && z.im.is_finite())
            .ok_or_else(|| ListError::NotANumber {
                item: source.clone(),
            })?;
        // Rounding noise in a part that should be 0 (`sqrt(-1)^2`).
        let clean = |v: f64, other: f64| {
            if v.abs() <= 1e-14 * other.abs() {
                0.0
            } else {
                v
            }
        };
        items.push(Item {
            reading: ascii(&read.value).replace("sqrt(-1)", "i"),
            value: Complex64::new(clean(value.re, value.im), clean(value.im, value.re)),
        });
    }
    Ok(items)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn values(text: &str) -> Vec<(f64, f64)> {
        read_list(text)
            .unwrap()
            .iter()
            .map(|i| {
                (
                    (i.value.re * 1e6).round() / 1e6,
                    (i.value.im * 1e6).round() / 1e6,
                )
            })
            .collect()
    }

    #[test]
    fn lists_read_in_every_form() {
        let r2 = 2f64.sqrt();
        let round = |v: f64| (v * 1e6).round() / 1e6;
        assert_eq!(
            values("-2 ± √2"),
            vec![(round(-2.0 + r2), 0.0), (round(-2.0 - r2), 0.0)]
        );
        assert_eq!(values("{-1, -2}"), vec![(-1.0, 0.0), (-2.0, 0.0)]);
        assert_eq!(values("s = -1; -2"), vec![(-1.0, 0.0), (-2.0, 0.0)]);
        assert_eq!(values("s1 = -1, s2 = -2"), vec![(-1.0, 0.0), (-2.0, 0.0)]);
        let im = round(7f64.sqrt() / 2.0);
        assert_eq!(
            values("-1/2 + (√7/2)i, -1/2 - (√7/2)i"),
            vec![(-0.5, im), (-0.5, -im)]
        );
        assert_eq!(values("-1/2 +- j*sqrt(7)/2"), vec![(-0.5, im), (-0.5, -im)]);
        assert_eq!(
            values("(-4 ± sqrt(8))/2"),
            vec![(round(-2.0 + r2), 0.0), (round(-2.0 - r2), 0.0)]
        );
        assert!(matches!(
            read_list("1 ± 2 ± 3"),
            Err(ListError::PlusMinusTwice { .. })
        ));
        assert!(matches!(read_list("-1, k"), Err(ListError::Parse { .. })));
    }
}
