//! From text to syntax tree: limits and bracket matching first, then the pest
//! grammar (`grammar/expr.pest`) for tokens and shape, then one Pratt table
//! for precedence.
//!
//! The Pratt table, lowest to highest (left/right binding powers):
//!
//! | operators | binding | associativity |
//! | --- | --- | --- |
//! | `+` `-` | 10/11 | left |
//! | `*` `/` and implicit multiplication | 20/21 | left |
//! | prefix `-` `+` | operand at 30 | — |
//! | `^` `**` | 40/39 | right |
//!
//! Prefix minus sits *below* `^`, so `-2^2` is −4 and `-t^2` is −(t²), and
//! an exponent may start with a sign: `2^-1` is 1/2. (pest's own calculator
//! example puts prefix minus above `^`, which reads `-2^2` as 4.)

use super::ast::{Node, NodeKind, Parsed, ProductOp};
use super::error::{ParseError, ParseErrorKind, Warning, WarningKind};
use super::limits::{MAX_BRACKET_DEPTH, MAX_DEPTH, MAX_INPUT_BYTES};
use super::span::{column, floor_boundary, Span};
use pest::iterators::Pair;
use pest::Parser as _;

/// The generated pest parser; its rule names are documented in the grammar.
mod generated {
    #![allow(missing_docs)]
    #[derive(pest_derive::Parser)]
    #[grammar = "../grammar/expr.pest"]
    pub struct Grammar;
}
use generated::{Grammar, Rule};

/// Parses `source` into sides separated by `=`, without giving names any
/// meaning yet.
pub fn parse(source: &str) -> Result<Parsed, ParseError> {
    if source.trim().is_empty() {
        return Err(ParseError::new(
            ParseErrorKind::Empty,
            Span::new(0, source.len()),
        ));
    }
    if source.len() > MAX_INPUT_BYTES {
        return Err(ParseError::new(
            ParseErrorKind::TooLong {
                len: source.len(),
                max: MAX_INPUT_BYTES,
            },
            Span::new(MAX_INPUT_BYTES, source.len()),
        ));
    }
    check_brackets(source)?;
    let mut pairs =
        Grammar::parse(Rule::input, source).map_err(|e| convert_pest_error(source, &e))?;
    let input = pairs
        .next()
        .ok_or_else(|| ParseError::new(ParseErrorKind::Empty, Span::new(0, source.len())))?;
    let mut builder = Builder {
        source,
        warnings: Vec::new(),
    };
    let mut sides = Vec::new();
    let mut equals = Vec::new();
    for pair in input.into_inner() {
        match pair.as_rule() {
            Rule::expr => sides.push(builder.expr(pair, 0)?),
            Rule::equals => equals.push(Span::from(pair.as_span())),
            _ => {}
        }
    }
    Ok(Parsed {
        sides,
        equals,
        warnings: builder.warnings,
    })
}

/// Matches brackets before pest runs, so that the error names the bracket
/// (pest would only say what it expected at the end of the input), and caps
/// nesting so that no recursion below can run deep.
fn check_brackets(source: &str) -> Result<(), ParseError> {
    let mut open: Vec<(char, usize)> = Vec::new();
    let mut roots = 0usize;
    for (at, c) in source.char_indices() {
        match c {
            '(' | '[' => {
                open.push((c, at));
                if open.len() > MAX_BRACKET_DEPTH {
                    return Err(ParseError::new(
                        ParseErrorKind::TooDeep {
                            max: MAX_BRACKET_DEPTH,
                        },
                        Span::new(at, at + 1),
                    ));
                }
            }
            ')' | ']' => {
                let expected_open = if c == ')' { '(' } else { '[' };
                match open.pop() {
                    None => {
                        return Err(ParseError::new(
                            ParseErrorKind::UnmatchedClosingParen {
                                close: c,
                                open: expected_open,
                            },
                            Span::new(at, at + 1),
                        ))
                    }
                    Some((o, o_at)) if o != expected_open => {
                        return Err(ParseError::new(
                            ParseErrorKind::MismatchedBracket {
                                found: c,
                                expected: closing(o),
                                open: o,
                                column: column(source, o_at),
                            },
                            Span::new(at, at + 1),
                        ))
                    }
                    Some(_) => {}
                }
            }
            // A root sign nests its operand like a bracket does.
            '\u{221A}' => {
                roots += 1;
                if roots > MAX_BRACKET_DEPTH {
                    return Err(ParseError::new(
                        ParseErrorKind::TooDeep {
                            max: MAX_BRACKET_DEPTH,
                        },
                        Span::new(at, at + c.len_utf8()),
                    ));
                }
            }
            _ => {}
        }
    }
    if let Some((o, at)) = open.pop() {
        return Err(ParseError::new(
            ParseErrorKind::MissingClosingParen {
                open: o,
                close: closing(o),
                column: column(source, at),
            },
            Span::new(at, at + 1),
        ));
    }
    Ok(())
}

fn closing(open: char) -> char {
    if open == '[' {
        ']'
    } else {
        ')'
    }
}

fn convert_pest_error(source: &str, e: &pest::error::Error<Rule>) -> ParseError {
    let at = match e.location {
        pest::error::InputLocation::Pos(p) => p,
        pest::error::InputLocation::Span((a, _)) => a,
    };
    let at = floor_boundary(source, at);
    let rest = &source[at..];
    let Some(c) = rest.chars().next() else {
        // The end of input: the last thing typed wants an operand.
        let last = source.trim_end();
        let operator = last
            .chars()
            .last()
            .map(|c| c.to_string())
            .unwrap_or_default();
        let span = Span::new(
            floor_boundary(source, last.len().saturating_sub(operator.len())),
            last.len(),
        );
        if is_operator_char(&operator) {
            return ParseError::new(ParseErrorKind::MissingOperand { operator }, span);
        }
        return ParseError::new(
            ParseErrorKind::UnexpectedEnd {
                expected: "a number, a name or `(`".to_string(),
            },
            Span::new(source.len(), source.len()),
        );
    };
    let span = Span::new(at, at + c.len_utf8());
    let found = c.to_string();
    if rest.starts_with("**") {
        return ParseError::new(
            ParseErrorKind::MissingOperand {
                operator: "**".to_string(),
            },
            Span::new(at, at + 2),
        );
    }
    if is_operator_char(&found) {
        return ParseError::new(ParseErrorKind::MissingOperand { operator: found }, span);
    }
    if c == ')' || c == ']' {
        // Empty brackets: `sin()` lacks its argument, `2()` its content.
        let before = source[..at].trim_end();
        if let Some(open_text) = before.strip_suffix(['(', '[']) {
            let open_at = open_text.len();
            let name_text = open_text.trim_end();
            let function = [
                "arcsin", "arccos", "arctan", "asin", "acos", "atan", "sinh", "cosh", "tanh",
                "sqrt", "sin", "cos", "tan", "exp", "abs", "ln", "log",
            ]
            .into_iter()
            .find(|f| name_text.ends_with(f));
            return match function {
                Some(function) => ParseError::new(
                    ParseErrorKind::MissingArgument {
                        function: function.to_string(),
                    },
                    Span::new(name_text.len() - function.len(), at + 1),
                ),
                None => ParseError::new(
                    ParseErrorKind::UnexpectedChar {
                        found: source[open_at..at + 1].to_string(),
                        hint: "put an expression inside the brackets".to_string(),
                    },
                    Span::new(open_at, at + 1),
                ),
            };
        }
    }
    let hint = match c {
        ',' => "functions here take one argument, and decimals use `.`".to_string(),
        '|' => "write `abs(u)` for |u|".to_string(),
        '!' => "factorials are not supported".to_string(),
        '=' => "an equation has one `=` between two sides".to_string(),
        '\'' | '\u{2032}' | '\u{2019}' => "primes go right after a name, as in `x''`".to_string(),
        _ => "expected an operator, a number, a name or a bracket".to_string(),
    };
    ParseError::new(ParseErrorKind::UnexpectedChar { found, hint }, span)
}

fn is_operator_char(s: &str) -> bool {
    matches!(
        s,
        "+" | "-"
            | "*"
            | "/"
            | "^"
            | "\u{2212}"
            | "\u{00B7}"
            | "\u{00D7}"
            | "\u{00F7}"
            | "\u{22C5}"
    )
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Op {
    Add,
    Sub,
    Mul,
    Div,
    Pow,
    Implicit,
}

enum Element {
    Prefix { negative: bool, span: Span },
    Atom(Node),
    Op(Op, Span),
}

const PREFIX_BP: u8 = 30;
const FUNCTION_ARGUMENT_BP: u8 = 21;

struct Builder<'s> {
    source: &'s str,
    warnings: Vec<Warning>,
}

fn too_deep(span: Span) -> ParseError {
    ParseError::new(ParseErrorKind::TooDeep { max: MAX_DEPTH }, span)
}

impl<'s> Builder<'s> {
    fn text(&self, span: Span) -> &'s str {
        span.text(self.source)
    }

    fn expr(&mut self, pair: Pair<'_, Rule>, depth: usize) -> Result<Node, ParseError> {
        let span = Span::from(pair.as_span());
        if depth > MAX_DEPTH {
            return Err(too_deep(span));
        }
        let mut elements: Vec<Element> = Vec::new();
        for child in pair.into_inner() {
            match child.as_rule() {
                Rule::operand => self.operand(child, depth, &mut elements)?,
                Rule::infix => {
                    let op = match child.as_str() {
                        "+" => Op::Add,
                        "-" | "\u{2212}" => Op::Sub,
                        "/" | "\u{00F7}" => Op::Div,
                        "^" | "**" => Op::Pow,
                        _ => Op::Mul,
                    };
                    elements.push(Element::Op(op, child.as_span().into()));
                }
                _ => {}
            }
        }
        let mut pratt = Pratt {
            elements,
            pos: 0,
            builder: self,
            end: span.end,
        };
        let node = pratt.parse(0, false, depth)?;
        if pratt.pos < pratt.elements.len() {
            // Elements left over mean an operator without a right operand.
            let span = match &pratt.elements[pratt.pos] {
                Element::Op(_, s) | Element::Prefix { span: s, .. } => *s,
                Element::Atom(n) => n.span,
            };
            return Err(ParseError::new(
                ParseErrorKind::UnexpectedChar {
                    found: self.text(span).to_string(),
                    hint: "expected an operator between the two parts".to_string(),
                },
                span,
            ));
        }
        Ok(node)
    }

    fn operand(
        &mut self,
        pair: Pair<'_, Rule>,
        depth: usize,
        out: &mut Vec<Element>,
    ) -> Result<(), ParseError> {
        let mut first_factor = true;
        for child in pair.into_inner() {
            match child.as_rule() {
                Rule::prefix => {
                    let negative = child.as_str() != "+";
                    out.push(Element::Prefix {
                        negative,
                        span: child.as_span().into(),
                    });
                }
                Rule::factor => {
                    let node = self.factor(child, depth)?;
                    // A known function right before a bracket is a call:
                    // `sin(t)`, `sqrt (2)`. (Any other name before a bracket
                    // is a product, or `x(t)` below.)
                    if let (Some(Element::Atom(prev)), NodeKind::Group(_)) =
                        (out.last(), &node.kind)
                    {
                        if let NodeKind::BareFunction(function) = &prev.kind {
                            let function = function.clone();
                            let span = prev.span.join(node.span);
                            let NodeKind::Group(inner) = node.kind else {
                                continue;
                            };
                            out.pop();
                            out.push(Element::Atom(Node {
                                kind: NodeKind::Call {
                                    function,
                                    arg: inner,
                                },
                                span,
                            }));
                            continue;
                        }
                    }
                    // `ln(t)²` is (ln t)²: the superscript belongs to the call.
                    if let (Some(Element::Atom(prev)), NodeKind::Power { base, .. }) =
                        (out.last(), &node.kind)
                    {
                        if let (NodeKind::BareFunction(function), NodeKind::Group(_)) =
                            (&prev.kind, &base.kind)
                        {
                            let function = function.clone();
                            let call_span = prev.span.join(base.span);
                            let span = prev.span.join(node.span);
                            let NodeKind::Power { base, exponent } = node.kind else {
                                continue;
                            };
                            let NodeKind::Group(inner) = base.kind else {
                                continue;
                            };
                            out.pop();
                            out.push(Element::Atom(Node {
                                kind: NodeKind::Power {
                                    base: Box::new(Node {
                                        kind: NodeKind::Call {
                                            function,
                                            arg: inner,
                                        },
                                        span: call_span,
                                    }),
                                    exponent,
                                },
                                span,
                            }));
                            continue;
                        }
                    }
                    if !first_factor {
                        // `x(t)`: a name right before a bracket holding a
                        // lone name. Its meaning is decided with the context.
                        if let (Some(Element::Atom(prev)), NodeKind::Group(inner)) =
                            (out.last(), &node.kind)
                        {
                            if let (NodeKind::Name(name), NodeKind::Name(arg)) =
                                (&prev.kind, &inner.ungrouped().kind)
                            {
                                let applied = Node {
                                    kind: NodeKind::Applied {
                                        name: name.clone(),
                                        arg: arg.clone(),
                                    },
                                    span: prev.span.join(node.span),
                                };
                                // Replace only the name: whatever precedes it
                                // (a sign, `+`, an implicit product) stays, so
                                // `-x(t)` keeps its minus and `a + x(t)` its `+`.
                                out.pop();
                                out.push(Element::Atom(applied));
                                continue;
                            }
                        }
                        if let (Some(Element::Atom(prev)), NodeKind::Number(right)) =
                            (out.last(), &node.kind)
                        {
                            if let NodeKind::Number(left) = &prev.kind {
                                // `2.3.4`: a second decimal point, not two numbers.
                                if right.starts_with('.') && prev.span.end == node.span.start {
                                    let dot = Span::new(node.span.start, node.span.start + 1);
                                    return Err(ParseError::new(
                                        ParseErrorKind::UnexpectedChar {
                                            found: ".".to_string(),
                                            hint: "a number has at most one decimal point"
                                                .to_string(),
                                        },
                                        dot,
                                    ));
                                }
                                return Err(ParseError::new(
                                    ParseErrorKind::AdjacentNumbers {
                                        left: left.clone(),
                                        right: right.clone(),
                                    },
                                    prev.span.join(node.span),
                                ));
                            }
                        }
                        out.push(Element::Op(
                            Op::Implicit,
                            Span::new(node.span.start, node.span.start),
                        ));
                    }
                    out.push(Element::Atom(node));
                    first_factor = false;
                }
                _ => {}
            }
        }
        Ok(())
    }

    fn factor(&mut self, pair: Pair<'_, Rule>, depth: usize) -> Result<Node, ParseError> {
        let span = Span::from(pair.as_span());
        let mut inner = pair.into_inner();
        let primary = inner
            .next()
            .ok_or_else(|| ParseError::new(ParseErrorKind::Empty, span))?;
        let mut node = self.primary(primary, depth)?;
        if let Some(sup) = inner.next() {
            let exponent = superscript_value(sup.as_str());
            let sup_span = Span::from(sup.as_span());
            // A superscript minus (`t⁻¹`) is a negation of the digits: a
            // `Number` node holds digits only, and "-1" would not read as a
            // literal (it was reported as "too large to read exactly").
            let (negative, digits) = match exponent.strip_prefix('-') {
                Some(digits) => (true, digits.to_string()),
                None => (false, exponent),
            };
            let mut exponent = Node {
                kind: NodeKind::Number(digits),
                span: sup_span,
            };
            if negative {
                exponent = Node {
                    kind: NodeKind::Neg(Box::new(exponent)),
                    span: sup_span,
                };
            }
            node = Node {
                span: node.span.join(sup_span),
                kind: NodeKind::Power {
                    base: Box::new(node),
                    exponent: Box::new(exponent),
                },
            };
        }
        Ok(node)
    }

    fn primary(&mut self, pair: Pair<'_, Rule>, depth: usize) -> Result<Node, ParseError> {
        let span = Span::from(pair.as_span());
        if depth > MAX_DEPTH {
            return Err(too_deep(span));
        }
        let text = pair.as_str();
        let kind = match pair.as_rule() {
            Rule::number => NodeKind::Number(text.to_string()),
            Rule::group => {
                let inner = first_child(pair, span)?;
                NodeKind::Group(Box::new(self.expr(inner, depth + 1)?))
            }
            Rule::sqrt_sign => {
                let operand = first_child(pair, span)?;
                NodeKind::Call {
                    function: "sqrt".to_string(),
                    arg: Box::new(self.factor(operand, depth + 1)?),
                }
            }
            Rule::word => word(pair),
            Rule::leibniz => self.leibniz(pair, span)?,
            _ => {
                return Err(ParseError::new(
                    ParseErrorKind::UnexpectedChar {
                        found: text.to_string(),
                        hint: "expected a number, a name or a bracket".to_string(),
                    },
                    span,
                ))
            }
        };
        Ok(Node { kind, span })
    }

    fn leibniz(&mut self, pair: Pair<'_, Rule>, span: Span) -> Result<NodeKind, ParseError> {
        let text = pair.as_str().to_string();
        let mut orders: Vec<u32> = Vec::new();
        let mut name = String::new();
        let mut var = String::new();
        let mut seen_var = false;
        let mut top_order = 1;
        let mut bottom_order = 1;
        for child in pair.into_inner() {
            match child.as_rule() {
                Rule::leibniz_order => {
                    let digit = child
                        .as_str()
                        .chars()
                        .filter_map(|c| {
                            if c == '\u{00B2}' {
                                Some(2)
                            } else {
                                c.to_digit(10)
                            }
                        })
                        .next_back()
                        .unwrap_or(1);
                    orders.push(digit);
                    if seen_var {
                        bottom_order = digit;
                    } else {
                        top_order = digit;
                    }
                }
                Rule::name => name = child.as_str().to_string(),
                Rule::leibniz_var => {
                    var = child.as_str().to_string();
                    seen_var = true;
                }
                _ => {}
            }
        }
        if top_order != bottom_order {
            return Err(ParseError::new(
                ParseErrorKind::MismatchedLeibniz { text },
                span,
            ));
        }
        if var != "t" {
            return Err(ParseError::new(
                ParseErrorKind::WrongIndependentVariable {
                    text,
                    found: var,
                    expected: "t".to_string(),
                },
                span,
            ));
        }
        Ok(NodeKind::Derivative {
            name,
            order: top_order,
        })
    }
}

fn first_child<'i>(pair: Pair<'i, Rule>, span: Span) -> Result<Pair<'i, Rule>, ParseError> {
    pair.into_inner()
        .next()
        .ok_or_else(|| ParseError::new(ParseErrorKind::Empty, span))
}

/// A `word`: a name, a function name, or a derivative (`x''`, `ẍ`, `θ̇`).
fn word(pair: Pair<'_, Rule>) -> NodeKind {
    let mut name = String::new();
    let mut order = 0u32;
    for child in pair.into_inner() {
        match child.as_rule() {
            Rule::name => name = child.as_str().to_string(),
            Rule::dotted_letter => {
                let (n, k) = decode_dotted(child.as_str());
                name = n;
                order = k;
            }
            Rule::dots => order = if child.as_str() == "\u{0308}" { 2 } else { 1 },
            Rule::primes => {
                order = child
                    .as_str()
                    .chars()
                    .map(|c| if c == '\u{2033}' { 2 } else { 1 })
                    .sum()
            }
            _ => {}
        }
    }
    if order > 0 {
        return NodeKind::Derivative { name, order };
    }
    if crate::symbolic::Func::from_name(&name).is_some() || name == "sqrt" {
        NodeKind::BareFunction(name)
    } else {
        NodeKind::Name(name)
    }
}

fn superscript_value(text: &str) -> String {
    text.chars()
        .map(|c| match c {
            '\u{207B}' => '-',
            '\u{2070}' => '0',
            '\u{00B9}' => '1',
            '\u{00B2}' => '2',
            '\u{00B3}' => '3',
            '\u{2074}'..='\u{2079}' => char::from_digit(c as u32 - 0x2070, 10).unwrap_or('0'),
            other => other,
        })
        .collect()
}

fn decode_dotted(text: &str) -> (String, u32) {
    match text {
        "\u{1E8B}" => ("x".to_string(), 1),
        "\u{1E8D}" => ("x".to_string(), 2),
        "\u{1E8F}" => ("y".to_string(), 1),
        "\u{00FF}" => ("y".to_string(), 2),
        _ => {
            let order = if text.ends_with('\u{0308}') { 2 } else { 1 };
            let name: String = text
                .chars()
                .filter(|c| !matches!(c, '\u{0307}' | '\u{0308}'))
                .collect();
            (name, order)
        }
    }
}

struct Pratt<'b, 's> {
    elements: Vec<Element>,
    pos: usize,
    builder: &'b mut Builder<'s>,
    end: usize,
}

impl Pratt<'_, '_> {
    fn binding(&self, op: Op, function_argument: bool) -> (u8, u8) {
        match op {
            Op::Add | Op::Sub => (10, 11),
            Op::Mul | Op::Div => (20, 21),
            Op::Implicit => {
                // Inside the argument of a bracket-less function, juxtaposed
                // factors bind tighter than `*` so that `sin 2t` is sin(2t),
                // but another function ends the argument: `sin x cos x`.
                let next_is_function = matches!(
                    self.elements.get(self.pos + 1),
                    Some(Element::Atom(Node {
                        kind: NodeKind::BareFunction(_),
                        ..
                    }))
                );
                if function_argument && !next_is_function {
                    (25, 26)
                } else if function_argument {
                    (0, 0)
                } else {
                    (20, 21)
                }
            }
            Op::Pow => (40, 39),
        }
    }

    fn parse(
        &mut self,
        min_bp: u8,
        function_argument: bool,
        depth: usize,
    ) -> Result<Node, ParseError> {
        if depth > MAX_DEPTH {
            return Err(too_deep(Span::new(self.end, self.end)));
        }
        let mut lhs = self.nud(function_argument, depth)?;
        while let Some(Element::Op(op, op_span)) = self.elements.get(self.pos) {
            let (op, op_span) = (*op, *op_span);
            let (l_bp, r_bp) = self.binding(op, function_argument);
            if l_bp < min_bp || l_bp == 0 {
                break;
            }
            self.pos += 1;
            if self.pos >= self.elements.len() {
                return Err(ParseError::new(
                    ParseErrorKind::MissingOperand {
                        operator: self.builder.text(op_span).to_string(),
                    },
                    op_span,
                ));
            }
            let rhs = self.parse(r_bp, function_argument, depth + 1)?;
            if op == Op::Implicit {
                self.warn_ambiguous(&lhs, &rhs);
            }
            lhs = combine(lhs, op, rhs);
        }
        Ok(lhs)
    }

    fn nud(&mut self, function_argument: bool, depth: usize) -> Result<Node, ParseError> {
        match self.elements.get(self.pos) {
            None => Err(ParseError::new(
                ParseErrorKind::UnexpectedEnd {
                    expected: "a number, a name or `(`".to_string(),
                },
                Span::new(self.end, self.end),
            )),
            Some(Element::Prefix { .. }) => {
                // Fold a run of signs into one: `--t` is t.
                let mut negative = false;
                let mut span = Span::new(self.end, self.end);
                let mut first = true;
                while let Some(Element::Prefix {
                    negative: n,
                    span: s,
                }) = self.elements.get(self.pos)
                {
                    negative ^= *n;
                    span = if first { *s } else { span.join(*s) };
                    first = false;
                    self.pos += 1;
                }
                let operand = self.parse(PREFIX_BP, function_argument, depth + 1)?;
                let span = span.join(operand.span);
                Ok(if negative {
                    Node {
                        kind: NodeKind::Neg(Box::new(operand)),
                        span,
                    }
                } else {
                    operand
                })
            }
            Some(Element::Op(_, span)) => {
                let span = *span;
                Err(ParseError::new(
                    ParseErrorKind::MissingOperand {
                        operator: self.builder.text(span).to_string(),
                    },
                    span,
                ))
            }
            Some(Element::Atom(_)) => {
                let node = match std::mem::replace(
                    &mut self.elements[self.pos],
                    Element::Op(Op::Implicit, Span::default()),
                ) {
                    Element::Atom(n) => n,
                    _ => unreachable_element(),
                };
                self.pos += 1;
                if let NodeKind::BareFunction(function) = &node.kind {
                    // `sin^2(t)`: left bare, so that lowering can say how to
                    // write the power of a function.
                    if matches!(self.elements.get(self.pos), Some(Element::Op(Op::Pow, _))) {
                        return Ok(node);
                    }
                    // The argument is the juxtaposed run that follows.
                    if !matches!(
                        self.elements.get(self.pos),
                        Some(Element::Op(Op::Implicit, _))
                    ) {
                        return Err(ParseError::new(
                            ParseErrorKind::MissingArgument {
                                function: function.clone(),
                            },
                            node.span,
                        ));
                    }
                    self.pos += 1;
                    let arg = self.parse(FUNCTION_ARGUMENT_BP, true, depth + 1)?;
                    let span = node.span.join(arg.span);
                    return Ok(Node {
                        kind: NodeKind::Call {
                            function: function.clone(),
                            arg: Box::new(arg),
                        },
                        span,
                    });
                }
                Ok(node)
            }
        }
    }

    /// Warns about `1/2t` and `e^-2t`, whose reading follows the precedence
    /// rules but often not the intent.
    fn warn_ambiguous(&mut self, lhs: &Node, rhs: &Node) {
        let source = self.builder.source;
        let text = |s: Span| s.text(source).to_string();
        if let NodeKind::Product(factors) = &lhs.kind {
            if let Some((ProductOp::Divide, divisor)) = factors.last() {
                if matches!(divisor.kind, NodeKind::Number(_) | NodeKind::Name(_)) {
                    let before = text(Span::new(lhs.span.start, divisor.span.start));
                    let warning = WarningKind::AmbiguousDivision {
                        text: text(lhs.span.join(rhs.span)),
                        read: format!("({})·{}", text(lhs.span), text(rhs.span)),
                        alternative: format!("{before}({}{})", text(divisor.span), text(rhs.span)),
                    };
                    self.builder.warnings.push(Warning {
                        kind: warning,
                        span: lhs.span.join(rhs.span),
                    });
                }
            }
        }
        if let NodeKind::Power { base, exponent } = &lhs.kind {
            if matches!(exponent.kind, NodeKind::Neg(_)) {
                let warning = WarningKind::AmbiguousExponent {
                    text: text(lhs.span.join(rhs.span)),
                    read: format!(
                        "{}^({})·{}",
                        text(base.span),
                        text(exponent.span),
                        text(rhs.span)
                    ),
                    alternative: format!(
                        "{}^({}{})",
                        text(base.span),
                        text(exponent.span),
                        text(rhs.span)
                    ),
                };
                self.builder.warnings.push(Warning {
                    kind: warning,
                    span: lhs.span.join(rhs.span),
                });
            }
        }
    }
}

/// Elements at `pos` are atoms by the match above; this names the
/// impossible branch instead of panicking.
fn unreachable_element() -> Node {
    Node {
        kind: NodeKind::Number("0".to_string()),
        span: Span::default(),
    }
}

fn combine(lhs: Node, op: Op, rhs: Node) -> Node {
    let span = lhs.span.join(rhs.span);
    match op {
        Op::Add | Op::Sub => {
            let negative = op == Op::Sub;
            let kind = match lhs.kind {
                NodeKind::Sum(mut terms) => {
                    terms.push((negative, rhs));
                    NodeKind::Sum(terms)
                }
                other => NodeKind::Sum(vec![
                    (
                        false,
                        Node {
                            kind: other,
                            span: lhs.span,
                        },
                    ),
                    (negative, rhs),
                ]),
            };
            Node { kind, span }
        }
        Op::Mul | Op::Div | Op::Implicit => {
            let product_op = match op {
                Op::Mul => ProductOp::Times,
                Op::Div => ProductOp::Divide,
                _ => ProductOp::Implicit,
            };
            let kind = match lhs.kind {
                NodeKind::Product(mut factors) => {
                    factors.push((product_op, rhs));
                    NodeKind::Product(factors)
                }
                other => NodeKind::Product(vec![
                    (
                        ProductOp::Times,
                        Node {
                            kind: other,
                            span: lhs.span,
                        },
                    ),
                    (product_op, rhs),
                ]),
            };
            Node { kind, span }
        }
        Op::Pow => Node {
            kind: NodeKind::Power {
                base: Box::new(lhs),
                exponent: Box::new(rhs),
            },
            span,
        },
    }
}
