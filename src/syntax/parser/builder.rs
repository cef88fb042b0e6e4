//! From pest pairs to the syntax tree: operands, factors, primaries and words.

use crate::syntax::ast::{Node, NodeKind};
use crate::syntax::error::{ParseError, ParseErrorKind, Warning};
use crate::syntax::limits::MAX_DEPTH;
use crate::syntax::span::Span;
use pest::iterators::Pair;

use super::generated::Rule;
use super::pratt::{Element, Op, Pratt};

pub(super) struct Builder<'s> {
    pub(super) source: &'s str,
    pub(super) warnings: Vec<Warning>,
}

pub(super) fn too_deep(span: Span) -> ParseError {
    ParseError::new(ParseErrorKind::TooDeep { max: MAX_DEPTH }, span)
}

impl<'s> Builder<'s> {
    pub(super) fn text(&self, span: Span) -> &'s str {
        span.text(self.source)
    }

    pub(super) fn expr(&mut self, pair: Pair<'_, Rule>, depth: usize) -> Result<Node, ParseError> {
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

    pub(super) fn operand(
        &mut self,
        pair: Pair<'_, Rule>,
        depth: usize,
        out: &mut Vec<Element>,
    ) -> Result<(), ParseError> {
        let mut first_factor = true;
        let mut children = pair.into_inner().peekable();
        while let Some(child) = children.next() {
            match child.as_rule() {
                Rule::prefix => {
                    let negative = child.as_str() != "+";
                    out.push(Element::Prefix {
                        negative,
                        span: child.as_span().into(),
                    });
                }
                // A superscript is taken with the primary before it.
                Rule::superscript => {}
                _ => {
                    let sup = match children.peek().map(|p| p.as_rule()) {
                        Some(Rule::superscript) => children.next(),
                        _ => None,
                    };
                    let node = self.factor(child, sup, depth)?;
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
            }
        }
        Ok(())
    }

    /// A primary with its optional superscript power (`factor` is a silent
    /// rule, so the two arrive side by side).
    pub(super) fn factor(
        &mut self,
        primary: Pair<'_, Rule>,
        superscript: Option<Pair<'_, Rule>>,
        depth: usize,
    ) -> Result<Node, ParseError> {
        let mut node = self.primary(primary, depth)?;
        if let Some(sup) = superscript {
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

    pub(super) fn primary(
        &mut self,
        pair: Pair<'_, Rule>,
        depth: usize,
    ) -> Result<Node, ParseError> {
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
                let mut inner = pair.into_inner();
                let operand = inner
                    .next()
                    .ok_or_else(|| ParseError::new(ParseErrorKind::Empty, span))?;
                NodeKind::Call {
                    function: "sqrt".to_string(),
                    arg: Box::new(self.factor(operand, inner.next(), depth + 1)?),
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

    pub(super) fn leibniz(
        &mut self,
        pair: Pair<'_, Rule>,
        span: Span,
    ) -> Result<NodeKind, ParseError> {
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

pub(super) fn first_child<'i>(
    pair: Pair<'i, Rule>,
    span: Span,
) -> Result<Pair<'i, Rule>, ParseError> {
    pair.into_inner()
        .next()
        .ok_or_else(|| ParseError::new(ParseErrorKind::Empty, span))
}

/// A `word`: a name, a function name, or a derivative (`x''`, `ẍ`, `θ̇`).
pub(super) fn word(pair: Pair<'_, Rule>) -> NodeKind {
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

pub(super) fn superscript_value(text: &str) -> String {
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

pub(super) fn decode_dotted(text: &str) -> (String, u32) {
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
