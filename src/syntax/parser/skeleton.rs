//! Texts that differ only in their numbers share one parse.
//!
//! A class whose students each have their own numbers types the same shapes
//! of answer with other numbers (`A*exp((-13 - sqrt(161))*t) + …` and
//! `A*exp((-15 - sqrt(213))*t) + …`), and calculator decimals make nearly
//! every text distinct. The grammar never looks at which digit a number
//! holds (it has no digit literals: only the class `ASCII_DIGIT`), so two
//! texts whose number literals are in the same places, with the same parts
//! (digits before a point, a point, digits after it, an exponent), parse to
//! the same tree but for those literals. A text's *skeleton* writes each
//! literal in one canonical form (`1`, `1.1`, `.1`, `1.`, `1e-1`, …); the
//! tree of the first text of a skeleton is kept in skeleton coordinates, and
//! a later text of that skeleton gets it back with its own literals and its
//! spans moved to its own offsets, without running pest.
//!
//! What may depend on a digit's value is never kept: a tree is kept only
//! when the grammar's number tokens are exactly the literals found here (so
//! a digit inside a word, `x0`, `log10`, which the parser reads by its
//! value, is never a literal of a kept tree), when the text reads without
//! warnings (they quote the text), and only for plain ASCII text without
//! LaTeX commands, braces or a `/` before a `d` (Leibniz notation,
//! `d^2x/dt^2`, whose orders are read by their values and can decide
//! whether a text is Leibniz notation at all).
//! The tests below compare the two ways on every text of the fuzz corpus
//! and the answer files, and on random and built answers, each also with
//! other digits and shorter and longer numbers.

use std::borrow::Cow;
use std::collections::HashMap;
use std::sync::{Arc, Mutex, OnceLock};

use super::super::ast::{Node, NodeKind, Parsed};
use super::super::span::Span;

/// Skeletons longer than this are not kept (a typed answer is far shorter).
const LONGEST: usize = 2048;
/// How many skeletons are kept; past it, texts are parsed as they come.
const KEPT: usize = 16_384;
/// And the most memory their trees and skeletons may take.
const KEPT_BYTES: usize = 32 << 20;

/// The memory of a tree: its nodes (each a box or an element of a list) and
/// the text of its names and numbers.
fn tree_bytes(node: &Node<'_>) -> usize {
    let own = std::mem::size_of::<Node<'_>>() + 16;
    own + match &node.kind {
        NodeKind::Number(t) | NodeKind::Name(t) => t.len(),
        NodeKind::Derivative { name, .. } => name.len(),
        NodeKind::Applied { name, arg } => name.len() + arg.len(),
        NodeKind::BareFunction(_) => 0,
        NodeKind::Call { arg: n, .. }
        | NodeKind::Degrees(n)
        | NodeKind::Neg(n)
        | NodeKind::Group(n) => tree_bytes(n),
        NodeKind::Sum(terms) => terms.iter().map(|(_, n)| tree_bytes(n) + 8).sum(),
        NodeKind::Product(factors) => factors.iter().map(|(_, n)| tree_bytes(n) + 8).sum(),
        NodeKind::Power { base, exponent } => tree_bytes(base) + tree_bytes(exponent),
    }
}

/// A number literal of a text: where it is in the text and in the skeleton.
#[derive(Clone, Copy, Debug)]
struct Literal {
    text: Span,
    skeleton: Span,
}

/// A text's skeleton and its literals, in order; `None` for a text the
/// skeleton does not cover (not ASCII, LaTeX, braces, no numbers, too long).
fn skeleton(source: &str) -> Option<(String, Vec<Literal>)> {
    let bytes = source.as_bytes();
    if bytes.len() > LONGEST || !source.is_ascii() || source.contains(['\\', '{', '}']) {
        return None;
    }
    // Leibniz notation (`d^2x/dt^2`) is read by the value of its orders, and
    // whether a text is Leibniz notation at all can turn on them: a text with
    // `/` before a `d` is read as it comes.
    let mut slash = false;
    for &b in bytes {
        match b {
            b'/' => slash = true,
            b'd' | b'D' if slash => return None,
            b' ' | b'\t' => {}
            _ => slash = false,
        }
    }
    let mut out = String::with_capacity(bytes.len());
    let mut literals = Vec::new();
    let digits = |mut j: usize| {
        while j < bytes.len() && bytes[j].is_ascii_digit() {
            j += 1;
        }
        j
    };
    let mut i = 0;
    while i < bytes.len() {
        let b = bytes[i];
        if b.is_ascii_alphabetic() || b == b'_' {
            // A word with the digits in it (`x0`, `C1`, `log10`, `sin2t`).
            let mut j = i + 1;
            while j < bytes.len()
                && (bytes[j].is_ascii_alphanumeric() || matches!(bytes[j], b'_' | b'\'' | b'"'))
            {
                j += 1;
            }
            out.push_str(&source[i..j]);
            i = j;
            continue;
        }
        let starts_number =
            b.is_ascii_digit() || (b == b'.' && bytes.get(i + 1).is_some_and(u8::is_ascii_digit));
        if !starts_number {
            out.push(b as char);
            i += 1;
            continue;
        }
        // As the grammar's `number`: digits, then an optional point with
        // digits, then an optional exponent (which needs digits); or a point
        // and digits, then an optional exponent.
        let start = out.len();
        let mut j = i;
        if b.is_ascii_digit() {
            j = digits(j);
            out.push('1');
            if bytes.get(j) == Some(&b'.') {
                out.push('.');
                let after = digits(j + 1);
                if after > j + 1 {
                    out.push('1');
                }
                j = after;
            }
        } else {
            out.push_str(".1");
            j = digits(j + 1);
        }
        if matches!(bytes.get(j), Some(b'e' | b'E')) {
            let sign = usize::from(matches!(bytes.get(j + 1), Some(b'+' | b'-')));
            let exponent = digits(j + 1 + sign);
            if exponent > j + 1 + sign {
                out.push_str(&source[j..j + 1 + sign]);
                out.push('1');
                j = exponent;
            }
        }
        literals.push(Literal {
            text: Span::new(i, j),
            skeleton: Span::new(start, out.len()),
        });
        i = j;
    }
    (!literals.is_empty()).then_some((out, literals))
}

/// Moves offsets of one side of the literals to the other: an offset past a
/// literal's start moves by the difference of its two lengths.
fn mover(literals: &[Literal], to_text: bool) -> impl Fn(Span) -> Span + '_ {
    type Side = fn(&Literal) -> Span;
    let (from, to): (Side, Side) = if to_text {
        (|l| l.skeleton, |l| l.text)
    } else {
        (|l| l.text, |l| l.skeleton)
    };
    let at = move |p: usize| {
        // The literals starting before p (they are in order).
        let before = literals.partition_point(|l| from(l).start < p);
        match before.checked_sub(1).map(|k| &literals[k]) {
            Some(l) if p >= from(l).end => to(l).end + (p - from(l).end),
            // Inside a literal or at its start: a token boundary is never
            // inside one, so this is its start.
            Some(l) => to(l).start + (p - from(l).start).min(to(l).end - to(l).start),
            None => p,
        }
    };
    move |s: Span| Span::new(at(s.start), at(s.end))
}

/// The tree with its spans moved by `span` and each number's text from
/// `number` (given the number's moved span).
fn rewrite<'b>(
    node: &Node<'_>,
    span: &dyn Fn(Span) -> Span,
    number: &dyn Fn(Span) -> Cow<'b, str>,
) -> Node<'b> {
    let own = |c: &Cow<'_, str>| -> Cow<'b, str> { Cow::Owned(c.to_string()) };
    let boxed = |n: &Node<'_>| Box::new(rewrite(n, span, number));
    let moved = span(node.span);
    let kind = match &node.kind {
        NodeKind::Number(_) => NodeKind::Number(number(moved)),
        NodeKind::Name(n) => NodeKind::Name(own(n)),
        NodeKind::Derivative { name, order } => NodeKind::Derivative {
            name: own(name),
            order: *order,
        },
        NodeKind::Applied { name, arg } => NodeKind::Applied {
            name: own(name),
            arg: own(arg),
        },
        NodeKind::Call { function, arg } => NodeKind::Call {
            function,
            arg: boxed(arg),
        },
        NodeKind::BareFunction(f) => NodeKind::BareFunction(f),
        NodeKind::Degrees(n) => NodeKind::Degrees(boxed(n)),
        NodeKind::Neg(n) => NodeKind::Neg(boxed(n)),
        NodeKind::Sum(terms) => NodeKind::Sum(
            terms
                .iter()
                .map(|(minus, n)| (*minus, rewrite(n, span, number)))
                .collect(),
        ),
        NodeKind::Product(factors) => NodeKind::Product(
            factors
                .iter()
                .map(|(op, n)| (*op, rewrite(n, span, number)))
                .collect(),
        ),
        NodeKind::Power { base, exponent } => NodeKind::Power {
            base: boxed(base),
            exponent: boxed(exponent),
        },
        NodeKind::Group(n) => NodeKind::Group(boxed(n)),
    };
    Node { kind, span: moved }
}

/// The numbers of a tree, as spans in order, with whether each one's text
/// is the source's own at its span.
fn numbers(node: &Node<'_>, source: &str, out: &mut Vec<(Span, bool)>) {
    match &node.kind {
        NodeKind::Number(text) => out.push((node.span, node.span.text(source) == text.as_ref())),
        NodeKind::Name(_)
        | NodeKind::Derivative { .. }
        | NodeKind::Applied { .. }
        | NodeKind::BareFunction(_) => {}
        NodeKind::Call { arg: n, .. }
        | NodeKind::Degrees(n)
        | NodeKind::Neg(n)
        | NodeKind::Group(n) => numbers(n, source, out),
        NodeKind::Sum(terms) => terms.iter().for_each(|(_, n)| numbers(n, source, out)),
        NodeKind::Product(factors) => factors.iter().for_each(|(_, n)| numbers(n, source, out)),
        NodeKind::Power { base, exponent } => {
            numbers(base, source, out);
            numbers(exponent, source, out);
        }
    }
}

/// The kept trees by skeleton (`None`: that skeleton is not kept), and the
/// memory they are counted as.
#[derive(Default)]
struct Kept {
    trees: HashMap<String, Option<Arc<Parsed<'static>>>>,
    bytes: usize,
}

fn kept() -> &'static Mutex<Kept> {
    static KEPT_TREES: OnceLock<Mutex<Kept>> = OnceLock::new();
    KEPT_TREES.get_or_init(Default::default)
}

/// A text's skeleton and literals, found once for both the look-up of its
/// kept tree and, when it has none yet, keeping the text's own tree.
pub(super) struct Skeleton {
    text: String,
    literals: Vec<Literal>,
}

/// What the kept trees say of a skeleton.
pub(super) enum Looked<'s> {
    /// The text read through its skeleton's tree.
    Read(Parsed<'s>),
    /// A skeleton not kept, and not to be offered again: its first text's
    /// tree was not usable, or the kept trees are full.
    NotKept,
    /// A skeleton met for the first time: offer the text's tree to
    /// [`Skeleton::keep`].
    New(Skeleton),
}

/// `parsed` with its spans moved by `span` and each number's text from
/// `number` (given the number's moved span), warnings left out.
fn moved<'b>(
    parsed: &Parsed<'_>,
    span: &dyn Fn(Span) -> Span,
    number: &dyn Fn(Span) -> Cow<'b, str>,
) -> Parsed<'b> {
    Parsed {
        sides: parsed
            .sides
            .iter()
            .map(|n| rewrite(n, span, number))
            .collect(),
        equals: parsed.equals.iter().map(|&s| span(s)).collect(),
        warnings: Vec::new(),
    }
}

/// Looks `source` up by its skeleton; [`Looked::NotKept`] too for a text
/// the skeleton does not cover.
pub(super) fn look_up(source: &str) -> Looked<'_> {
    let Some((text, literals)) = skeleton(source) else {
        return Looked::NotKept;
    };
    let tree = {
        let Ok(kept) = kept().lock() else {
            return Looked::NotKept;
        };
        match kept.trees.get(&text) {
            Some(Some(tree)) => Arc::clone(tree),
            Some(None) => return Looked::NotKept,
            None if kept.trees.len() >= KEPT || kept.bytes >= KEPT_BYTES => return Looked::NotKept,
            None => return Looked::New(Skeleton { text, literals }),
        }
    };
    let number = |s: Span| Cow::Borrowed(s.text(source));
    let read = moved(&tree, &mover(&literals, true), &number);
    Looked::Read(read)
}

impl Skeleton {
    /// Keeps the tree `parsed` of `source` for this skeleton, when the
    /// tree's numbers are exactly the skeleton's literals and it has no
    /// warnings; otherwise remembers that the skeleton is not to be kept.
    pub(super) fn keep(self, source: &str, parsed: &Parsed<'_>) {
        let Skeleton { text, literals } = self;
        let mut found = Vec::with_capacity(literals.len());
        for side in &parsed.sides {
            numbers(side, source, &mut found);
        }
        found.sort_by_key(|(s, _)| s.start);
        let usable = parsed.warnings.is_empty()
            && found.len() == literals.len()
            && found
                .iter()
                .zip(&literals)
                .all(|(&(span, own), l)| own && span == l.text);
        let tree = usable.then(|| {
            let number = |s: Span| Cow::Owned(s.text(&text).to_string());
            Arc::new(moved(parsed, &mover(&literals, false), &number))
        });
        let size = 2 * text.len()
            + 64
            + tree
                .as_ref()
                .map_or(0, |t| t.sides.iter().map(tree_bytes).sum::<usize>());
        if let Ok(mut kept) = kept().lock() {
            let bytes = kept.bytes + size;
            if kept.trees.len() < KEPT && bytes <= KEPT_BYTES && !kept.trees.contains_key(&text) {
                kept.bytes = bytes;
                kept.trees.insert(text, tree);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::strategy::Strategy as _;

    #[test]
    fn literals_are_written_in_one_form_for_each_shape() {
        let (s, l) =
            skeleton("A*exp((-13.0000000647 - sqrt(161))*t) + 2e-3 + .5 + 3. + x0").unwrap();
        assert_eq!(s, "A*exp((-1.1 - sqrt(1))*t) + 1e-1 + .1 + 1. + x0");
        assert_eq!(l.len(), 5);
        // An `e` without digits after it is a name, not an exponent.
        assert_eq!(skeleton("2e^t + 2ex").unwrap().0, "1e^t + 1ex");
        // Digits in words stay.
        assert_eq!(
            skeleton("C1*cos(2t) + log10(3)").unwrap().0,
            "C1*cos(1t) + log10(1)"
        );
        for bare in [
            "t",
            "x_{0} + 1",
            "\\frac{1}{2}",
            "2θ",
            "",
            "d^2x/dt^2 + 1",
            "1/ d",
        ] {
            assert!(skeleton(bare).is_none(), "{bare}");
        }
    }

    #[test]
    fn offsets_move_between_the_text_and_its_skeleton() {
        let text = "12.5*t + 300";
        let (s, l) = skeleton(text).unwrap();
        assert_eq!(s, "1.1*t + 1");
        let to_text = mover(&l, true);
        let to_skeleton = mover(&l, false);
        for (skel, orig) in [
            ((0, 3), (0, 4)),
            ((4, 5), (5, 6)),
            ((8, 9), (9, 12)),
            ((0, 9), (0, 12)),
        ] {
            let (a, b) = (Span::new(skel.0, skel.1), Span::new(orig.0, orig.1));
            assert_eq!(to_text(a), b);
            assert_eq!(to_skeleton(b), a);
        }
    }

    /// Every text the suite reads (the fuzz corpus, the answer files, the
    /// hostile and mistaken answers) and each with other digits, shorter and
    /// longer numbers: read through the kept trees, each reads exactly as
    /// the grammar reads it.
    #[test]
    fn a_text_read_through_a_kept_tree_reads_as_the_grammar_reads_it() {
        let root = env!("CARGO_MANIFEST_DIR");
        let read = |path: &str| std::fs::read_to_string(format!("{root}/{path}")).unwrap();
        let mut texts: Vec<String> = Vec::new();
        for line in read("tests/data/fuzz_corpus.jsonl").lines() {
            let v: serde_json::Value = serde_json::from_str(line).unwrap();
            texts.push(v["input"].as_str().unwrap().to_string());
        }
        for file in ["examples", "p3", "p4", "problems"] {
            let text = read(&format!("tests/data/answers/{file}.csv"));
            let mut r = csv::Reader::from_reader(text.as_bytes());
            for record in r.records() {
                texts.push(record.unwrap()[3].to_string());
            }
        }
        for file in [
            "tests/data/hostile_answers.txt",
            "tests/data/bad_inputs.txt",
        ] {
            texts.extend(
                read(file)
                    .lines()
                    .filter(|l| !l.starts_with('#'))
                    .map(|l| l.trim_start_matches("eq: ").to_string()),
            );
        }
        texts.extend(
            [
                "A*exp((-13.0000000647 - sqrt(161.000000617))*t) + B*exp((-12.9999999150 + sqrt(160.999999261))*t)",
                "d^2x/dt^2 + 4x = 0",
                "dx/dt^2",
                "sin^2(t) + cos^2.5(t)",
                "1/2t + e^-2t",
                "x'' + 2.5e-3x' + 1E+4x = 0",
                "C1*exp(-2t) + C2*t*exp(-2t)",
                "-1/2 + (sqrt(7)/2)i, -1/2 - (sqrt(7)/2)i",
                "log10(100t) + ln2 + sin2t",
                "3.e5 + .5e-1 + 7.",
            ]
            .map(String::from),
        );
        let variants = |t: &str| -> Vec<String> {
            let shift: String = t
                .chars()
                .map(|c| match c.to_digit(10) {
                    Some(d) => char::from_digit((d + 3) % 10, 10).unwrap(),
                    None => c,
                })
                .collect();
            let zeros: String = t
                .chars()
                .map(|c| if c.is_ascii_digit() { '0' } else { c })
                .collect();
            let longer: String = t
                .chars()
                .flat_map(|c| {
                    if c.is_ascii_digit() {
                        vec![c, '7']
                    } else {
                        vec![c]
                    }
                })
                .collect();
            // Every second digit of a run of digits dropped.
            let mut shorter = String::new();
            let mut run = 0;
            for c in t.chars() {
                run = if c.is_ascii_digit() { run + 1 } else { 0 };
                if run % 2 == 1 || run == 0 {
                    shorter.push(c);
                }
            }
            vec![t.to_string(), longer, shift, zeros, shorter]
        };
        let mut through_kept = 0;
        for text in &texts {
            for v in variants(text) {
                let kept = matches!(look_up(&v), Looked::Read(_));
                through_kept += usize::from(kept);
                let fast = format!("{:?}", super::super::parse(&v));
                let afresh = format!("{:?}", super::super::parse_afresh(&v));
                assert_eq!(fast, afresh, "{v:?} (from {text:?})");
            }
        }
        // The comparison covers the kept path, not only the grammar's.
        assert!(
            through_kept > texts.len() / 4,
            "{through_kept} of {} texts",
            texts.len() * 4
        );
    }

    proptest::proptest! {
        #![proptest_config(proptest::test_runner::Config::with_cases(3000))]
        /// Random texts of digits, points, exponents, names, operators and
        /// brackets, and the same texts with other digits: read through the
        /// kept trees, each reads as the grammar reads it.
        #[test]
        fn random_texts_read_as_the_grammar_reads_them(
            text in "[0-9.eEdtxsinlogcp_'^*/+() -]{1,24}",
            digits in proptest::collection::vec(0u32..10, 24),
            longer in proptest::bool::ANY,
        ) {
            let mut k = 0;
            let other: String = text
                .chars()
                .flat_map(|c| {
                    if c.is_ascii_digit() {
                        k += 1;
                        let d = char::from_digit(digits[k % digits.len()], 10).unwrap();
                        if longer { vec![d, c] } else { vec![d] }
                    } else {
                        vec![c]
                    }
                })
                .collect();
            for t in [&text, &other] {
                let fast = format!("{:?}", super::super::parse(t));
                let afresh = format!("{:?}", super::super::parse_afresh(t));
                proptest::prop_assert_eq!(fast, afresh, "{:?} (with {:?})", t, text);
            }
        }

        /// Answers put together from numbers in every form, names, functions
        /// and operators, with other digits: the kept path is taken, and
        /// reads as the grammar does.
        #[test]
        fn built_answers_read_as_the_grammar_reads_them(
            tokens in proptest::collection::vec(
                proptest::prop_oneof![
                    "[0-9]{1,4}",
                    "[0-9]{1,3}\\.[0-9]{0,12}",
                    "\\.[0-9]{1,5}",
                    "[0-9]{1,2}[eE][+-]?[0-9]{1,2}",
                    proptest::sample::select(vec![
                        "t", "x", "e", "pi", "C1", "x0", "sin", "cos(", "exp(", "sqrt(", "log10(",
                        "sin^2", "(", ")", "+", "-", "*", "/", "^", " ", "x''", "i", "=", "^-",
                    ]).prop_map(String::from),
                ],
                1..16,
            ),
            digit in 0u32..10,
        ) {
            let text: String = tokens.concat();
            let other: String = text
                .chars()
                .map(|c| if c.is_ascii_digit() { char::from_digit((c.to_digit(10).unwrap() + digit) % 10, 10).unwrap() } else { c })
                .collect();
            for t in [&text, &other] {
                let fast = format!("{:?}", super::super::parse(t));
                let afresh = format!("{:?}", super::super::parse_afresh(t));
                proptest::prop_assert_eq!(fast, afresh, "{:?} (with {:?})", t, text);
            }
        }
    }
}
