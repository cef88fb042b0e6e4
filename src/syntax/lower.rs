//! Giving the syntax tree its meaning: names become symbols, constants or
//! unknown functions according to a [`Context`]; the result is a
//! [`crate::symbolic::Expr`] (or an equation of two of them).

use super::ast::{Node, NodeKind, Parsed, ProductOp};
use super::error::{ParseError, ParseErrorKind, Warning, WarningKind};
use super::kept::{kept, Keep};
use super::span::Span;
use crate::suggest::did_you_mean;
use crate::symbolic::{Constant, Expr, Func, Function, Number};
use std::collections::BTreeSet;

/// What is being read decides what `=`, derivatives and names may do.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// A plain expression (`eval`, a number answer, a formula).
    Expression,
    /// An answer for x(t): may start with `x(t) =` or `x =`.
    Answer,
    /// A differential equation: exactly one `=`, derivatives allowed.
    Equation,
}

/// What names mean while reading. Every field but `mode` is part of the key
/// of the readings kept (`syntax/kept.rs`): a field added here must be added
/// there.
#[derive(Clone, Debug)]
pub struct Context {
    /// What is being read.
    pub mode: Mode,
    /// The independent variable (`t`).
    pub independent: String,
    /// The dependent variable of an answer (`x`), used to recognise an
    /// `x(t) =` prefix.
    pub dependent: String,
    /// Names that are symbols here (parameters, `x0`, …). The independent
    /// variable is always known.
    pub known: BTreeSet<String>,
    /// Whether any name may be a symbol (equations with symbolic
    /// coefficients). When false, an unknown name is an error.
    pub open_names: bool,
}

impl Context {
    /// A context for `mode` in which only `known` (and `t`) are symbols.
    pub fn new(mode: Mode, known: &[&str]) -> Context {
        Context {
            mode,
            independent: "t".to_string(),
            dependent: "x".to_string(),
            known: known.iter().map(|s| s.to_string()).collect(),
            open_names: false,
        }
    }

    /// A context in which every name is a symbol.
    pub fn open(mode: Mode) -> Context {
        Context {
            open_names: true,
            ..Context::new(mode, &[])
        }
    }

    fn is_known(&self, name: &str) -> bool {
        name == self.independent || self.known.contains(name)
    }

    /// The one known name that equals `name` once underscores are removed
    /// from both, if `name` itself is not known.
    fn known_up_to_underscores(&self, name: &str) -> Option<&str> {
        fn bare(s: &str) -> impl Iterator<Item = char> + '_ {
            s.chars().filter(|&c| c != '_')
        }
        let mut matches = self
            .known
            .iter()
            .filter(|k| k.contains('_') || name.contains('_'))
            .filter(|k| bare(k).eq(bare(name)));
        match (matches.next(), matches.next()) {
            (Some(k), None) => Some(k),
            _ => None,
        }
    }
}

/// A reading of an expression, with the warnings it produced.
#[derive(Clone, Debug, PartialEq)]
pub struct Reading<T> {
    /// The meaning.
    pub value: T,
    /// Readings that may not be what was meant.
    pub warnings: Vec<Warning>,
}

/// A differential equation `lhs = rhs` as read.
#[derive(Clone, Debug, PartialEq)]
pub struct Equation {
    /// Left side.
    pub lhs: Expr,
    /// Right side.
    pub rhs: Expr,
    /// The unknown function's name (`x`, `θ`, `q`), if one appears.
    pub dependent: Option<String>,
}

/// The Greek names a person may spell out; kept whole rather than split.
const GREEK_WORDS: &[&str] = &[
    "alpha", "beta", "gamma", "delta", "epsilon", "zeta", "eta", "theta", "iota", "kappa",
    "lambda", "mu", "nu", "xi", "omicron", "rho", "sigma", "tau", "upsilon", "phi", "chi", "psi",
    "omega",
];

/// The length of the longest of [`GREEK_WORDS`] (`epsilon`, 7).
const LONGEST_GREEK_WORD: usize = {
    let mut longest = 0;
    let mut i = 0;
    while i < GREEK_WORDS.len() {
        if GREEK_WORDS[i].len() > longest {
            longest = GREEK_WORDS[i].len();
        }
        i += 1;
    }
    longest
};

/// Conventional stand-ins, to suggest when a spelled-out name is not known
/// but its usual letter is (`omega` → `w`).
const STAND_INS: &[(&str, &[&str])] = &[
    ("omega", &["ω", "w"]),
    ("theta", &["θ", "th"]),
    ("alpha", &["α", "a"]),
    ("beta", &["β", "b"]),
    ("gamma", &["γ", "g"]),
    ("lambda", &["λ", "l"]),
    ("ω", &["omega", "w"]),
    ("θ", &["theta"]),
    ("α", &["alpha", "a"]),
    ("β", &["beta", "b"]),
    ("γ", &["gamma"]),
];

struct Lowerer<'c> {
    ctx: &'c Context,
    source: &'c str,
    warnings: Vec<Warning>,
    /// Names used as unknown functions (equation mode).
    functions: BTreeSet<String>,
    /// Where the parser's warning no longer holds: a capitalised function
    /// name read as a constant times a function instead (`Acos(2t)`).
    withdrawn: Vec<Span>,
}

/// `$x^2$`, `$$…$$`, `\(…\)`, `\[…\]` around the whole text (mathematics pasted
/// from LaTeX, Markdown or a learning system's math editor) blanked to spaces,
/// so that every span still points into the text as typed.
fn without_math_delimiters(source: &str) -> std::borrow::Cow<'_, str> {
    let start = source.len() - source.trim_start().len();
    let end = source.trim_end().len();
    // (All blank: start is past end.)
    let Some(inner) = source.get(start..end) else {
        return std::borrow::Cow::Borrowed(source);
    };
    for (open, close) in [("$$", "$$"), ("\\[", "\\]"), ("\\(", "\\)"), ("$", "$")] {
        if inner.len() >= open.len() + close.len()
            && inner.starts_with(open)
            && inner.ends_with(close)
            && !inner[open.len()..inner.len() - close.len()].contains(['$'])
        {
            let mut blanked = String::with_capacity(source.len());
            blanked.push_str(&source[..start]);
            blanked.push_str(&" ".repeat(open.len()));
            blanked.push_str(&inner[open.len()..inner.len() - close.len()]);
            blanked.push_str(&" ".repeat(close.len()));
            blanked.push_str(&source[end..]);
            return std::borrow::Cow::Owned(blanked);
        }
    }
    std::borrow::Cow::Borrowed(source)
}

/// `afresh`'s reading of `source` (its math delimiters blanked), or the one
/// kept for the reader of `mode` (see `syntax/kept.rs`).
fn read_kept<T: Keep>(
    mode: Mode,
    source: &str,
    ctx: &Context,
    afresh: fn(&str, &Context) -> Result<Reading<T>, ParseError>,
) -> Result<Reading<T>, ParseError> {
    kept(mode, source, ctx, || {
        afresh(&without_math_delimiters(source), ctx)
    })
}

/// Reads `source` as a plain expression.
pub fn read_expression(source: &str, ctx: &Context) -> Result<Reading<Expr>, ParseError> {
    if let Some(n) = plain_number(source) {
        return Ok(Reading {
            value: Expr::Num(n),
            warnings: Vec::new(),
        });
    }
    read_kept(Mode::Expression, source, ctx, read_expression_afresh)
}

fn read_expression_afresh(source: &str, ctx: &Context) -> Result<Reading<Expr>, ParseError> {
    let parsed = super::parser::parse(source)?;
    let mut ctx = ctx.clone();
    ctx.mode = Mode::Expression;
    if let Some(eq) = parsed.equals.first() {
        return Err(ParseError::new(ParseErrorKind::EqualsInExpression, *eq));
    }
    lower_single(&parsed, source, &ctx)
}

/// A value as a program writes it (`6.5`, `-3`, `13/2`: a drawn value or a
/// parameter printed for reading back), read without the grammar, which costs
/// a hundred times as much for these few characters. Only digits with an
/// optional `-`, one `.` between digits or one `/` between integers, at most
/// 24 characters: a reading that the grammar gives as exactly this number
/// (the same value and decimal flag; `tests/syntax.rs` compares the
/// two), with no warning. Anything else is left to the grammar.
fn plain_number(source: &str) -> Option<Number> {
    if source.len() > 24 {
        return None;
    }
    let (negative, rest) = match source.strip_prefix('-') {
        Some(rest) => (true, rest),
        None => (false, source),
    };
    let digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
    let n = match rest.split_once(['.', '/']) {
        None if digits(rest) => Number::parse_literal(rest)?,
        Some((a, b)) if digits(a) && digits(b) => {
            if rest.as_bytes()[a.len()] == b'.' {
                Number::parse_literal(rest)?
            } else {
                Number::parse_literal(a)?.div(&Number::parse_literal(b)?)?
            }
        }
        _ => return None,
    };
    Some(if negative { n.neg() } else { n })
}

/// Reads `source` as an answer x(t), allowing an `x(t) =` or `x =` prefix.
pub fn read_answer(source: &str, ctx: &Context) -> Result<Reading<Expr>, ParseError> {
    read_kept(Mode::Answer, source, ctx, read_answer_afresh)
}

fn read_answer_afresh(source: &str, ctx: &Context) -> Result<Reading<Expr>, ParseError> {
    let parsed = super::parser::parse(source)?;
    let mut ctx = ctx.clone();
    ctx.mode = Mode::Answer;
    match parsed.sides.len() {
        1 => lower_single(&parsed, source, &ctx),
        2 if is_answer_prefix(&parsed.sides[0], &ctx) => {
            let mut lowerer = Lowerer::new(&ctx, source);
            let value = lowerer.lower(&parsed.sides[1])?;
            let warnings = lowerer.warnings_with(&parsed);
            Ok(Reading { value, warnings })
        }
        // Two sides without an answer prefix: the first `=` is the wrong
        // one; more sides: the second is.
        n => match parsed.equals.get(if n == 2 { 0 } else { 1 }) {
            Some(&at) => Err(ParseError::new(ParseErrorKind::EqualsInAnswer, at)),
            None => Err(ParseError::impossible(
                "sides without an `=` between them",
                Span::new(0, source.len()),
            )),
        },
    }
}

/// Reads `source` as a differential equation with exactly one `=`.
pub fn read_equation(source: &str, ctx: &Context) -> Result<Reading<Equation>, ParseError> {
    read_kept(Mode::Equation, source, ctx, read_equation_afresh)
}

fn read_equation_afresh(source: &str, ctx: &Context) -> Result<Reading<Equation>, ParseError> {
    let parsed = super::parser::parse(source)?;
    let mut ctx = ctx.clone();
    ctx.mode = Mode::Equation;
    match parsed.equals.len() {
        0 => {
            return Err(ParseError::new(
                ParseErrorKind::MissingEquals,
                Span::new(source.len(), source.len()),
            ))
        }
        1 => {}
        n => {
            return Err(ParseError::new(
                ParseErrorKind::TooManyEquals { count: n },
                parsed.equals[1],
            ))
        }
    }
    let mut lowerer = Lowerer::new(&ctx, source);
    for side in &parsed.sides {
        collect_functions(side, &mut lowerer.functions);
    }
    let lhs = lowerer.lower(&parsed.sides[0])?;
    let rhs = lowerer.lower(&parsed.sides[1])?;
    let dependent = lowerer.functions.iter().next().cloned();
    let warnings = lowerer.warnings_with(&parsed);
    Ok(Reading {
        value: Equation {
            lhs,
            rhs,
            dependent,
        },
        warnings,
    })
}

fn lower_single(parsed: &Parsed, source: &str, ctx: &Context) -> Result<Reading<Expr>, ParseError> {
    let mut lowerer = Lowerer::new(ctx, source);
    let value = lowerer.lower(&parsed.sides[0])?;
    let warnings = lowerer.warnings_with(parsed);
    Ok(Reading { value, warnings })
}

/// `x`, `x(t)` (or another dependent name) on the left of an answer.
fn is_answer_prefix(node: &Node, ctx: &Context) -> bool {
    match &node.ungrouped().kind {
        NodeKind::Name(n) => n == &ctx.dependent || !ctx.is_known(n) && n.chars().count() <= 5,
        NodeKind::Applied { arg, .. } => arg == &ctx.independent,
        _ => false,
    }
}

/// Names used with derivative notation, or as `x(t)`, are unknown
/// functions of the independent variable.
fn collect_functions(node: &Node, out: &mut BTreeSet<String>) {
    match &node.kind {
        NodeKind::Derivative { name, .. } => {
            let function = split_derivative_name(name).map_or(name.as_ref(), |(_, f)| f);
            out.insert(function.to_string());
        }
        NodeKind::Applied { name, arg } if arg == "t" => {
            out.insert(name.to_string());
        }
        NodeKind::Call { arg, .. } | NodeKind::Neg(arg) | NodeKind::Group(arg) => {
            collect_functions(arg, out)
        }
        NodeKind::Sum(terms) => terms.iter().for_each(|(_, n)| collect_functions(n, out)),
        NodeKind::Product(factors) => factors.iter().for_each(|(_, n)| collect_functions(n, out)),
        NodeKind::Power { base, exponent } => {
            collect_functions(base, out);
            collect_functions(exponent, out);
        }
        _ => {}
    }
}

impl<'c> Lowerer<'c> {
    fn new(ctx: &'c Context, source: &'c str) -> Self {
        Lowerer {
            ctx,
            source,
            warnings: Vec::new(),
            functions: BTreeSet::new(),
            withdrawn: Vec::new(),
        }
    }

    /// The parser's warnings that still hold, then the lowering's own.
    fn warnings_with(self, parsed: &Parsed) -> Vec<Warning> {
        let mut warnings: Vec<Warning> = parsed
            .warnings
            .iter()
            .filter(|w| !self.withdrawn.contains(&w.span))
            .cloned()
            .collect();
        warnings.extend(self.warnings);
        warnings
    }

    fn lower(&mut self, node: &Node) -> Result<Expr, ParseError> {
        Ok(match &node.kind {
            NodeKind::Number(text) => Expr::Num(Number::parse_literal(text).ok_or_else(|| {
                ParseError::new(
                    ParseErrorKind::NumberTooLarge {
                        text: text.to_string(),
                    },
                    node.span,
                )
            })?),
            // LaTeX's `\prime` outside a power of primes (see the parser).
            NodeKind::Name(name) if name == "\u{2032}" => {
                return Err(ParseError::new(
                    ParseErrorKind::UnknownLatexCommand {
                        command: "prime".to_string(),
                        hint: "primes go after a name, as in `x'` or `x^{\\prime}`".to_string(),
                    },
                    node.span,
                ))
            }
            NodeKind::Name(name) => self.name(name, node.span)?,
            NodeKind::Derivative { name, order } => self.derivative(name, *order, node.span)?,
            NodeKind::Applied { name, arg } => self.applied(name, arg, node.span)?,
            NodeKind::Call { function, arg } => {
                // The parser makes calls only of names in the table.
                let Some(function) = Function::from_name(function) else {
                    return Err(ParseError::impossible(
                        "a call of a name that is not a function",
                        node.span,
                    ));
                };
                let argument = self.lower(arg)?;
                match self.constant_times_function(function, node.span) {
                    Some((constant, function)) => {
                        Expr::mul(vec![constant, function.apply(argument)])
                    }
                    None => function.apply(argument),
                }
            }
            NodeKind::Degrees(angle) => self.degrees(angle, node.span)?,
            NodeKind::BareFunction(function) => {
                return Err(ParseError::new(
                    ParseErrorKind::MissingArgument {
                        function: function.to_string(),
                    },
                    node.span,
                ))
            }
            NodeKind::Neg(inner) => Expr::neg(self.lower(inner)?),
            NodeKind::Group(inner) => self.lower(inner)?,
            NodeKind::Sum(terms) => {
                let mut out = Vec::with_capacity(terms.len());
                for (negative, term) in terms {
                    let e = self.lower(term)?;
                    out.push(if *negative { Expr::neg(e) } else { e });
                }
                Expr::add(out)
            }
            NodeKind::Product(factors) => self.product(factors)?,
            NodeKind::Power { base, exponent } => self.power(base, exponent, node.span)?,
        })
    }

    /// `x''` (only in equations); `mx''` is m·x'', as in `mx'' + cx' + kx = 0`.
    fn derivative(&mut self, name: &str, order: u32, span: Span) -> Result<Expr, ParseError> {
        if self.ctx.mode != Mode::Equation {
            return Err(ParseError::new(
                ParseErrorKind::DerivativeNotAllowed {
                    text: span.text(self.source).to_string(),
                },
                span,
            ));
        }
        let Some((prefix, function)) = split_derivative_name(name) else {
            return Ok(Expr::Deriv(name.to_string(), order));
        };
        let prefix_span = Span::new(span.start, span.start + prefix.len());
        let coefficient = self.name(prefix, prefix_span)?;
        let typed = span.text(self.source);
        self.warnings.push(Warning {
            kind: WarningKind::SplitName {
                name: typed.to_string(),
                parts: format!("{prefix}·{}", typed.get(prefix.len()..).unwrap_or(typed)),
            },
            span,
        });
        Ok(Expr::mul(vec![
            coefficient,
            Expr::Deriv(function.to_string(), order),
        ]))
    }

    /// `x(t)`: the unknown function in an equation that uses it, otherwise
    /// the product: `c(t)` is c·t.
    fn applied(&mut self, name: &str, arg: &str, span: Span) -> Result<Expr, ParseError> {
        if self.ctx.mode == Mode::Equation
            && self.functions.contains(name)
            && arg == self.ctx.independent
        {
            return Ok(Expr::Deriv(name.to_string(), 0));
        }
        // From the text as typed, where the name may be longer than `name`
        // (`x_{0}`, `x₀` for x_0, x0) and the bracket may hold spaces.
        let typed = span.text(self.source);
        let open = typed.rfind('(').unwrap_or(typed.len());
        let name_span = Span::new(span.start, span.start + typed[..open].trim_end().len());
        let inside = &typed[open..];
        let arg_offset = inside
            .find(|c: char| c != '(' && !c.is_whitespace())
            .unwrap_or(0);
        let arg_start = span.start + open + arg_offset;
        let arg_span = Span::new(arg_start, arg_start + arg.len());
        // `C2sin(t)`: C2·sin(t), as in a product (see `product`).
        if let Some((coefficient, function)) = self.coefficient_and_function(name, name_span) {
            let argument = self.name(arg, arg_span)?;
            return Ok(Expr::mul(vec![coefficient, function.apply(argument)]));
        }
        let left = self.name(name, name_span)?;
        let right = self.name(arg, arg_span)?;
        Ok(Expr::mul(vec![left, right]))
    }

    /// `45°`: the angle times π/180, with a warning. A number of degrees is
    /// one exact coefficient of π: `45°` reads as π/4.
    fn degrees(&mut self, angle: &Node, span: Span) -> Result<Expr, ParseError> {
        let value = self.lower(angle)?;
        self.warnings.push(Warning {
            kind: WarningKind::Degrees {
                text: span.text(self.source).to_string(),
                read: format!("{}·π/180", angle.span.text(self.source)),
            },
            span,
        });
        let degree = Number::fraction(1, 180).map(Expr::Num);
        Ok(match (value, degree) {
            (Expr::Num(n), Some(Expr::Num(d))) => Expr::mul(vec![Expr::Num(n.mul(&d)), Expr::pi()]),
            (value, _) => Expr::mul(vec![value, Expr::pi(), Expr::frac(1, 180)]),
        })
    }

    fn product(&mut self, factors: &[(ProductOp, Node)]) -> Result<Expr, ParseError> {
        let mut out: Vec<Expr> = Vec::with_capacity(factors.len());
        let mut rest = factors.iter().peekable();
        while let Some((op, factor)) = rest.next() {
            // `C2sin(3t)`, `Aexp(-t)`: a name run into a function, then its
            // bracket, is the name times the function of the bracket.
            let call = match (&factor.kind, rest.peek()) {
                (NodeKind::Name(name), Some((ProductOp::Implicit, _))) => self
                    .coefficient_and_function(name, factor.span)
                    .map(|call| (call, factor.span)),
                _ => None,
            };
            let e = match call {
                Some(((coefficient, function), _)) => {
                    let Some((_, first)) = rest.next() else {
                        return Err(ParseError::impossible(
                            "a call without its argument",
                            factor.span,
                        ));
                    };
                    // A bracket just after is the function's argument
                    // (`C2sin(3t)`); otherwise the juxtaposed run that
                    // follows, as of a function without brackets (`C2sin
                    // 3t` is C2·sin(3t), `sin 2t` being sin(2t)), up to an
                    // operator or another function.
                    let mut argument = vec![self.lower(first)?];
                    if !matches!(first.kind, NodeKind::Group(_)) {
                        while let Some((ProductOp::Implicit, next)) = rest.peek() {
                            if self.starts_a_function(next) {
                                break;
                            }
                            argument.push(self.lower(next)?);
                            rest.next();
                        }
                    }
                    Expr::mul(vec![coefficient, function.apply(Expr::mul(argument))])
                }
                None => self.lower(factor)?,
            };
            match op {
                ProductOp::Divide => {
                    // A literal fraction stays one number: `1/2` is the
                    // rational 1/2, so `1/2t` prints as `t/2`.
                    if let (Some(Expr::Num(p)), Expr::Num(q)) = (out.last_mut(), &e) {
                        if let Some(r) = p.div(q) {
                            *p = r;
                            continue;
                        }
                    }
                    out.push(Expr::recip(e));
                }
                ProductOp::Times | ProductOp::Implicit => out.push(e),
            }
        }
        Ok(Expr::mul(out))
    }

    /// Whether `node` begins a function of its own, which ends a bracket-less
    /// argument (`C1cos 2t C2sin 2t`, as `sin x cos x`).
    fn starts_a_function(&self, node: &Node) -> bool {
        match &node.kind {
            NodeKind::BareFunction(_) | NodeKind::Call { .. } => true,
            NodeKind::Name(name) => {
                Function::prefix_of(name).is_some() || function_at_end(name).is_some()
            }
            _ => false,
        }
    }

    /// `C2sin` before a bracket or an argument as C2 times sin of it: the
    /// coefficient and the function, with a warning, when names are open, the
    /// name is not one name but ends with a function's and what comes before
    /// it means something; `None` otherwise.
    fn coefficient_and_function(&mut self, name: &str, span: Span) -> Option<(Expr, Function)> {
        // Only where any name may be a constant (a general solution's `C2`):
        // with known names, `tsin(t)` stays an unknown name that suggests
        // `t*sin`, as the section's answers are read.
        if !self.ctx.open_names || self.single_name(name).is_some() {
            return None;
        }
        let (prefix, function) = function_at_end(name)?;
        let coefficient = self
            .single_name(prefix)
            .or_else(|| self.name(prefix, span).ok())?;
        self.warnings.push(Warning {
            kind: WarningKind::SplitName {
                name: name.to_string(),
                parts: format!("{prefix}·{}", &name[prefix.len()..]),
            },
            span,
        });
        Some((coefficient, function))
    }

    /// `Acos(2t)`, `Asin t`, `Atan(t)` where any name may be a constant (a
    /// general solution's `Acos(2t) + Bsin(2t)`): the constant A times cos,
    /// sin or tan, with a warning, instead of the inverse function its
    /// letters spell in other case (which the parser read, warning that the
    /// case differs). The inverse functions are written `acos` or `arccos`;
    /// a capital A before a function name is how students type A·cos. With
    /// known names `Acos(2t)` stays arccos (A is no name there).
    fn constant_times_function(
        &mut self,
        function: Function,
        call: Span,
    ) -> Option<(Expr, Function)> {
        if !self.ctx.open_names {
            return None;
        }
        // (The call of `√` starts with a character of three bytes.)
        let rest = self.source.get(call.start..)?.strip_prefix('A')?.get(..3)?;
        let inner = Function::from_name(rest)?;
        if Function::from_name(&format!("a{rest}")) != Some(function) {
            return None;
        }
        let word = &self.source[call.start..call.start + 4];
        let span = Span::new(call.start, call.start + word.len());
        self.withdrawn.push(span);
        self.warnings.push(Warning {
            kind: WarningKind::SplitName {
                name: word.to_string(),
                parts: format!("A·{rest}"),
            },
            span,
        });
        Some((Expr::sym("A"), inner))
    }

    fn power(&mut self, base: &Node, exponent: &Node, span: Span) -> Result<Expr, ParseError> {
        if let NodeKind::BareFunction(name) = &base.kind {
            // `sin^-1(t)`, `sin⁻¹(t)`, `sin^2 2t`: a power of a function the
            // parser did not read as one (see `power_of_call` there); say how
            // to write it.
            return Err(ParseError::new(
                ParseErrorKind::PowerOfFunction {
                    function: name.to_string(),
                    power: self.power_text(exponent),
                },
                span,
            ));
        }
        // A name split into a product binds like implicit multiplication:
        // `ct^2` is c·t², not (c·t)², and `x0e^(-t)` is x0·e^(−t). (A
        // function name is never a `Name`: the parser makes it a
        // `BareFunction`, handled above.)
        if let NodeKind::Name(name) = &base.kind {
            if self.single_name(name).is_none() {
                if let Expr::Mul(mut parts) = self.name(name, base.span)? {
                    let exponent = self.lower(exponent)?;
                    let Some(last) = parts.pop() else {
                        return Err(ParseError::impossible(
                            "a split name without parts",
                            base.span,
                        ));
                    };
                    parts.push(power_of(last, exponent));
                    return Ok(Expr::mul(parts));
                }
            }
        }
        let base = self.lower(base)?;
        let exponent = self.lower(exponent)?;
        Ok(power_of(base, exponent))
    }

    /// A power as a message writes it after `^`: superscripts as the digits
    /// they are (`⁻¹` as `-1`, so that the message says `sin(…)^-1`, not
    /// `sin(…)^⁻¹`), anything else as typed.
    fn power_text(&self, exponent: &Node) -> String {
        match &exponent.kind {
            NodeKind::Number(n) => n.to_string(),
            NodeKind::Neg(inner) => match &inner.kind {
                NodeKind::Number(n) => format!("-{n}"),
                _ => exponent.span.text(self.source).to_string(),
            },
            _ => exponent.span.text(self.source).to_string(),
        }
    }

    fn name(&mut self, name: &str, span: Span) -> Result<Expr, ParseError> {
        if let Some(e) = self.single_name(name) {
            return Ok(e);
        }
        if Function::from_name(name).is_some() {
            return Err(ParseError::new(
                ParseErrorKind::MissingArgument {
                    function: name.to_string(),
                },
                span,
            ));
        }
        // A function name run into its argument, as students type `sin2t`,
        // `cos3t` or `sint`: the function of the rest.
        if let Some(call) = self.implicit_call(name, span) {
            return Ok(call);
        }
        // And after a constant, where any name may be one: `Bsin2t`, `Acost`.
        if let Some(product) = self.constant_times_implicit_call(name, span) {
            return Ok(product);
        }
        // An unknown run of letters may be a product of known names, as
        // students type `ct` for c·t or `kx` for k·x.
        if let Some(parts) = self.split(name) {
            let exprs: Vec<Expr> = parts.iter().filter_map(|p| self.single_name(p)).collect();
            // Splitting only `π` off a name (`2πt`, `πx0`) is not worth a
            // warning: nobody names a quantity `πt`.
            let quiet = parts.iter().filter(|p| p.as_str() != "π").count() <= 1;
            if exprs.len() == parts.len() && quiet {
                return Ok(Expr::mul(exprs));
            }
            if exprs.len() == parts.len() {
                self.warnings.push(Warning {
                    kind: WarningKind::SplitName {
                        name: name.to_string(),
                        parts: parts.join("·"),
                    },
                    span,
                });
                return Ok(Expr::mul(exprs));
            }
        }
        // A context without an independent variable (a drawn value, a root) has
        // an empty one, which is no name to list.
        let known: Vec<String> = std::iter::once(self.ctx.independent.clone())
            .filter(|independent| !independent.is_empty())
            .chain(self.ctx.known.iter().cloned())
            .collect();
        let suggestion = suggest(name, &known).or_else(|| self.function_suffix(name));
        // `2it`, `e^(jt)`: the imaginary unit run into names that mean
        // something here, where only real quantities are read (were `i` a
        // name here, the split above would have read i·t).
        let unit_run_in = name.strip_prefix(['i', 'j']).is_some_and(|rest| {
            self.single_name(rest).is_some()
                || self
                    .split(rest)
                    .is_some_and(|parts| parts.iter().all(|p| self.single_name(p).is_some()))
        });
        if unit_run_in {
            return Err(ParseError::new(
                ParseErrorKind::ImaginaryUnit {
                    name: name[..1].to_string(),
                },
                Span {
                    start: span.start,
                    end: span.start + 1,
                },
            ));
        }
        if matches!(name, "i" | "j") && suggestion.is_none() {
            return Err(ParseError::new(
                ParseErrorKind::ImaginaryUnit {
                    name: name.to_string(),
                },
                span,
            ));
        }
        Err(ParseError::new(
            ParseErrorKind::UnknownName {
                name: name.to_string(),
                suggestion,
                known,
            },
            span,
        ))
    }

    /// `sin2t` → sin(2·t), `cost` → cos(t): a known function name followed
    /// by digits and/or a name that means something here. `None` when the
    /// name does not start with a function or the rest means nothing.
    fn implicit_call(&mut self, name: &str, span: Span) -> Option<Expr> {
        let (function_name, function) = Function::prefix_of(name)?;
        let rest = &name[function_name.len()..];
        if rest.is_empty() {
            return None;
        }
        let digits = rest.len() - rest.trim_start_matches(|c: char| c.is_ascii_digit()).len();
        let (number, word) = rest.split_at(digits);
        let mut factors = Vec::new();
        if !number.is_empty() {
            factors.push(Expr::Num(Number::parse_literal(number)?));
        }
        if !word.is_empty() {
            let known = self.single_name(word).or_else(|| {
                let parts = self.split(word)?;
                let exprs: Vec<Expr> = parts.iter().filter_map(|p| self.single_name(p)).collect();
                (exprs.len() == parts.len()).then(|| Expr::mul(exprs))
            })?;
            factors.push(known);
        }
        let call = function.apply(Expr::mul(factors));
        self.warnings.push(Warning {
            kind: WarningKind::ImplicitCall {
                name: name.to_string(),
                read: crate::symbolic::print::unicode(&call),
            },
            span,
        });
        Some(call)
    }

    /// `Bsin2t` → B·sin(2·t), `Acost` → A·cos(t), where any name may be a
    /// constant: one name (a letter or Greek name with its subscript) run
    /// into a function name run into its argument ([`Self::implicit_call`]),
    /// with a warning. Otherwise the run of letters would be split into
    /// single letters, B·s·i·n·2·t, which no student means.
    fn constant_times_implicit_call(&mut self, name: &str, span: Span) -> Option<Expr> {
        if !self.ctx.open_names {
            return None;
        }
        let (at, _) = name
            .char_indices()
            .skip(1)
            .find(|&(i, _)| Function::prefix_of(&name[i..]).is_some() && is_word(&name[..i]))?;
        let (constant, call) = name.split_at(at);
        let call = self.implicit_call(call, span)?;
        self.warnings.push(Warning {
            kind: WarningKind::SplitName {
                name: name.to_string(),
                parts: format!("{constant}·{}", &name[at..]),
            },
            span,
        });
        Some(Expr::mul(vec![Expr::sym(constant), call]))
    }

    /// `tsin` as typed in `tsin(t)`: known names run into a function name.
    /// Suggests the product with an explicit `*` (`t*sin`).
    fn function_suffix(&self, name: &str) -> Option<String> {
        Function::NAMES.iter().find_map(|(f, _)| {
            let prefix = name.strip_suffix(f).filter(|p| !p.is_empty())?;
            let means_something =
                self.single_name(prefix).is_some() || self.split(prefix).is_some();
            means_something.then(|| format!("{prefix}*{f}"))
        })
    }

    /// The meaning of a whole name, if it has one here.
    fn single_name(&self, name: &str) -> Option<Expr> {
        if self.ctx.mode == Mode::Equation && self.functions.contains(name) {
            return Some(Expr::Deriv(name.to_string(), 0));
        }
        if self.ctx.is_known(name) {
            return Some(Expr::sym(name));
        }
        // `x_0` (as LaTeX writes it, `x_{0}`) is the known `x0`, and `v0`
        // the known `v_0`: the underscore is only how a subscript is typed.
        if let Some(known) = self.ctx.known_up_to_underscores(name) {
            return Some(Expr::sym(known));
        }
        match name {
            "pi" | "π" => return Some(Expr::pi()),
            // `E` as some CAS write Euler's number, unless it is declared.
            "e" | "E" => return Some(Expr::Const(crate::symbolic::Constant::E)),
            _ => {}
        }
        if self.ctx.open_names && is_word(name) {
            return Some(Expr::sym(name));
        }
        None
    }

    /// Splits `name` into pieces that each mean something, preferring
    /// longer pieces; `None` when no split works.
    fn split(&self, name: &str) -> Option<Vec<String>> {
        let chars: Vec<char> = name.chars().collect();
        if chars.len() < 2 || chars.len() > 12 {
            return None;
        }
        // Dynamic programming over prefixes: best[i] = a split of chars[..i].
        let mut best: Vec<Option<Vec<String>>> = vec![None; chars.len() + 1];
        best[0] = Some(Vec::new());
        for end in 1..=chars.len() {
            for start in (0..end).rev() {
                let Some(prefix) = best[start].clone() else {
                    continue;
                };
                let piece: String = chars[start..end].iter().collect();
                if piece == name {
                    continue;
                }
                // With open names every word is a symbol, so only a letter,
                // a known name, pi or a subscripted word (`C1` of `C1e`) is a
                // piece; otherwise `tan` would split into names.
                let means_something = self.single_name(&piece).is_some()
                    && (piece.chars().count() == 1
                        || !self.ctx.open_names
                        || self.ctx.is_known(&piece)
                        || piece == "pi"
                        || piece.contains(|c: char| c.is_ascii_digit() || c == '_'));
                if means_something {
                    let mut candidate = prefix;
                    candidate.push(piece);
                    let better = match &best[end] {
                        None => true,
                        Some(existing) => candidate.len() < existing.len(),
                    };
                    if better {
                        best[end] = Some(candidate);
                    }
                }
            }
        }
        best[chars.len()].clone()
    }
}

/// `base^exponent`; Euler's e to a power is the exponential function, which
/// the evaluator handles without overflow.
fn power_of(base: Expr, exponent: Expr) -> Expr {
    if base == Expr::Const(Constant::E) {
        Expr::call(Func::Exp, exponent)
    } else {
        Expr::pow(base, exponent)
    }
}

/// `mx''` as typed in `mx'' + cx' + kx = 0`: a derivative whose name is not
/// one quantity (see [`is_word`]) is a coefficient times the derivative of
/// the longest word at its end: `("m", "x")`. Without this, `mx` and `cx`
/// were read as two different unknown functions.
fn split_derivative_name(name: &str) -> Option<(&str, &str)> {
    if is_word(name) {
        return None;
    }
    name.char_indices()
        .skip(1)
        .map(|(i, _)| name.split_at(i))
        .find(|(_, suffix)| is_word(suffix) && suffix.starts_with(|c: char| c.is_alphabetic()))
}

/// `C2sin` → (`C2`, sin): the longest function name that ends `name`, and
/// the non-empty rest before it.
fn function_at_end(name: &str) -> Option<(&str, Function)> {
    name.char_indices()
        .skip(1)
        .find_map(|(i, _)| Function::from_name(&name[i..]).map(|f| (&name[..i], f)))
}

/// A name that stands for one quantity: one letter or a spelled-out Greek
/// letter, with an optional subscript (`x0`, `C1`, `v_0`, `v_max`; see
/// [`is_subscript`]).
fn is_word(name: &str) -> bool {
    // (Counted no further than one past the longest Greek name: a longer run
    // is no word, and callers try every prefix of a long name.)
    let letters = name
        .chars()
        .take_while(|c| c.is_alphabetic())
        .take(LONGEST_GREEK_WORD + 1)
        .count();
    let head = name
        .char_indices()
        .nth(letters)
        .map(|(i, _)| i)
        .unwrap_or(name.len());
    (letters <= 1 || GREEK_WORDS.contains(&&name[..head])) && is_subscript(&name[head..])
}

/// What may follow a word's letter (or Greek name) and keep it one name: a
/// subscript of digits (`C1`, `x0`, `omega0`), or an underscore and digits or
/// letters (`c_1`, `v_max`). Digits run into letters are not (`C1e`, `c_1e`,
/// `C2te`, as students type C₁·e^(−t) and C₂·t·e^(−t)): such a name is split.
fn is_subscript(rest: &str) -> bool {
    let (body, underscored) = match rest.strip_prefix('_') {
        Some(body) => (body, true),
        None => (rest, false),
    };
    let digits = body.chars().all(|c| c.is_ascii_digit());
    let letters = body.chars().all(char::is_alphabetic);
    body.is_empty() || digits || (underscored && letters)
}

/// The closest known name: a conventional stand-in (`omega` for `w`), or
/// the program's one "did you mean" (see [`crate::suggest`]).
fn suggest(name: &str, known: &[String]) -> Option<String> {
    for (word, alternatives) in STAND_INS {
        if *word == name {
            if let Some(a) = alternatives.iter().find(|a| known.iter().any(|k| k == *a)) {
                return Some(a.to_string());
            }
        }
    }
    let known: Vec<&str> = known.iter().map(String::as_str).collect();
    did_you_mean(name, &known).map(str::to_string)
}
