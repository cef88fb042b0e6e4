//! From pest pairs to the syntax tree: the flat list of an expression's
//! signs, operators and factors, folded by the Pratt table; factors with
//! their postfix powers; primaries. Words are taken apart in
//! [`super::words`], LaTeX structures in [`super::latex`].

use std::collections::VecDeque;

use std::borrow::Cow;

use crate::symbolic::{Func, Function};
use crate::syntax::ast::{Node, NodeKind, ProductOp};
use crate::syntax::error::{ParseError, ParseErrorKind, Warning};
use crate::syntax::limits::MAX_DEPTH;
use crate::syntax::span::Span;
use pest::iterators::{Pair, Pairs};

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

    /// One side of the input (the `expr` rule).
    pub(super) fn side(&mut self, pair: Pair<'s, Rule>) -> Result<Node<'s>, ParseError> {
        let span = Span::from(pair.as_span());
        self.terms(pair.into_inner(), span, 0)
    }

    /// The children of a `terms` (a side, a bracket, a root index, an
    /// absolute value): signs, operators and factors in the order typed,
    /// folded by the Pratt table.
    pub(super) fn terms(
        &mut self,
        children: Pairs<'s, Rule>,
        span: Span,
        depth: usize,
    ) -> Result<Node<'s>, ParseError> {
        if depth > MAX_DEPTH {
            return Err(too_deep(span));
        }
        let mut elements = VecDeque::with_capacity(16);
        for child in children {
            match child.as_rule() {
                Rule::prefix => signs(child.as_str(), child.as_span().start(), &mut elements),
                Rule::infix => {
                    let text = child.as_str();
                    let start = child.as_span().start();
                    let Some((op, len)) = operator(text) else {
                        return Err(ParseError::impossible(
                            "an operator the grammar does not make",
                            Span::from(child.as_span()),
                        ));
                    };
                    elements.push_back(Element::Op(op, Span::new(start, start + len)));
                    signs(&text[len..], start + len, &mut elements);
                }
                Rule::superscript | Rule::degree => self.postfix(child, &mut elements)?,
                // LaTeX's `\,` and the like are spaces.
                Rule::latex_space => {}
                _ => {
                    let node = self.primary(child, depth)?;
                    self.juxtapose(node, &mut elements)?;
                }
            }
        }
        Pratt::new(elements, self, span.end).fold(depth)
    }

    /// The expression inside a bracket, a root index or an absolute value
    /// (`pair`, spanning `span`).
    pub(super) fn inner_expr(
        &mut self,
        pair: Pair<'s, Rule>,
        span: Span,
        depth: usize,
    ) -> Result<Node<'s>, ParseError> {
        match pair.into_inner().find(|p| p.as_rule() == Rule::expr) {
            Some(expr) => self.terms(expr.into_inner(), span, depth),
            None => Err(ParseError::impossible("a bracket without its inside", span)),
        }
    }

    /// A superscript power or degree sign, applied to the factor right
    /// before it.
    fn postfix(
        &mut self,
        pair: Pair<'s, Rule>,
        out: &mut VecDeque<Element<'s>>,
    ) -> Result<(), ParseError> {
        match out.pop_back() {
            Some(Element::Atom(node)) => {
                out.push_back(Element::Atom(apply_postfix(node, &pair)));
                Ok(())
            }
            // After an operator or at the start: nothing to apply it to.
            _ => Err(ParseError::new(
                ParseErrorKind::UnexpectedChar {
                    found: pair.as_str().to_string(),
                    hint: "a superscript or `°` goes right after what it applies to, as in `t²` or `45°`"
                        .to_string(),
                },
                Span::from(pair.as_span()),
            )),
        }
    }

    /// The operand of `√`: a primary with the superscript and degree sign
    /// after it (`√t²` is √(t²)).
    fn root_operand(
        &mut self,
        mut children: Pairs<'s, Rule>,
        span: Span,
        depth: usize,
    ) -> Result<Node<'s>, ParseError> {
        let Some(primary) = children.next() else {
            return Err(ParseError::impossible(
                "a root sign without its operand",
                span,
            ));
        };
        // `√²` or `√°`: the grammar's `primary` also matches a lone postfix,
        // which is no operand for the root sign.
        if matches!(primary.as_rule(), Rule::superscript | Rule::degree) {
            return Err(ParseError::new(
                crate::syntax::ParseErrorKind::UnexpectedChar {
                    found: primary.as_str().to_string(),
                    hint: "a root sign needs a number, a name or a bracket after it, as in √2 or √(t+1)".to_string(),
                },
                Span::from(primary.as_span()),
            ));
        }
        let mut node = self.primary(primary, depth)?;
        for postfix in children {
            node = apply_postfix(node, &postfix);
        }
        Ok(node)
    }

    /// Adds a factor after what came before it in the operand: a call when
    /// a function name precedes a bracket, `x(t)` when a name precedes a
    /// bracketed name, otherwise an implicit product.
    fn juxtapose(
        &mut self,
        node: Node<'s>,
        out: &mut VecDeque<Element<'s>>,
    ) -> Result<(), ParseError> {
        let Some(Element::Atom(prev)) = out.back() else {
            out.push_back(Element::Atom(node));
            return Ok(());
        };
        // A known function right before a bracket is a call: `sin(t)`,
        // `sqrt (2)`, `\sin\left(t\right)`. (Any other name before a
        // bracket is a product, or `x(t)` below.)
        let node = match &prev.kind {
            NodeKind::BareFunction(function) => match call_of(function, prev.span, node) {
                Ok(call) => {
                    out.pop_back();
                    out.push_back(Element::Atom(call));
                    return Ok(());
                }
                Err(node) => node,
            },
            _ => node,
        };
        // `x(t)`: a name right before a bracket holding a lone name. Its
        // meaning is decided with the context. Only the name is replaced:
        // whatever precedes it (a sign, `+`, an implicit product) stays, so
        // `-x(t)` keeps its minus and `a + x(t)` its `+`.
        if let (NodeKind::Name(name), NodeKind::Group(inner)) = (&prev.kind, &node.kind) {
            if let NodeKind::Name(arg) = &inner.ungrouped().kind {
                let applied = Node {
                    kind: NodeKind::Applied {
                        name: name.clone(),
                        arg: arg.clone(),
                    },
                    span: prev.span.join(node.span),
                };
                out.pop_back();
                out.push_back(Element::Atom(applied));
                return Ok(());
            }
        }
        if let (NodeKind::Number(left), NodeKind::Number(right)) = (&prev.kind, &node.kind) {
            // `2.3.4`: a second decimal point, not two numbers.
            if right.starts_with('.') && prev.span.end == node.span.start {
                return Err(ParseError::new(
                    ParseErrorKind::UnexpectedChar {
                        found: ".".to_string(),
                        hint: "a number has at most one decimal point".to_string(),
                    },
                    Span::new(node.span.start, node.span.start + 1),
                ));
            }
            return Err(ParseError::new(
                ParseErrorKind::AdjacentNumbers {
                    left: left.to_string(),
                    right: right.to_string(),
                },
                prev.span.join(node.span),
            ));
        }
        out.push_back(Element::Op(
            Op::Implicit,
            Span::new(node.span.start, node.span.start),
        ));
        out.push_back(Element::Atom(node));
        Ok(())
    }

    pub(super) fn primary(
        &mut self,
        pair: Pair<'s, Rule>,
        depth: usize,
    ) -> Result<Node<'s>, ParseError> {
        let span = Span::from(pair.as_span());
        if depth > MAX_DEPTH {
            return Err(too_deep(span));
        }
        let kind = match pair.as_rule() {
            Rule::number => number(pair.as_str(), span),
            Rule::group => NodeKind::Group(Box::new(self.inner_expr(pair, span, depth + 1)?)),
            Rule::sqrt_sign => NodeKind::Call {
                function: Function::Sqrt.table_name(),
                arg: Box::new(self.root_operand(pair.into_inner(), span, depth + 1)?),
            },
            Rule::word | Rule::latex_word => self.word(pair.as_str(), span)?,
            Rule::latex_char => self.latex_char(pair.as_str(), span)?,
            Rule::leibniz | Rule::latex_leibniz => self.leibniz(pair, span)?,
            Rule::latex_frac => self.latex_frac(pair, span, depth)?,
            Rule::latex_sqrt => self.latex_sqrt(pair, span, depth)?,
            Rule::latex_dot => self.latex_dot(pair, span)?,
            Rule::latex_abs => NodeKind::Call {
                function: Function::Func(Func::Abs).table_name(),
                arg: Box::new(self.inner_expr(pair, span, depth + 1)?),
            },
            _ => {
                return Err(ParseError::impossible(
                    "a primary of an unexpected rule",
                    span,
                ))
            }
        };
        Ok(Node { kind, span })
    }
}

/// `function` applied to the bracket `node`, or `node` back when it is not a
/// bracket (or a bracket with a superscript: `ln(t)²` is (ln t)²).
fn call_of<'s>(
    function: &'static str,
    function_span: Span,
    node: Node<'s>,
) -> Result<Node<'s>, Node<'s>> {
    let span = function_span.join(node.span);
    match node.kind {
        NodeKind::Group(arg) => Ok(Node {
            kind: NodeKind::Call { function, arg },
            span,
        }),
        NodeKind::Power { base, exponent } => match *base {
            Node {
                kind: NodeKind::Group(arg),
                span: base_span,
            } => Ok(Node {
                kind: NodeKind::Power {
                    base: Box::new(Node {
                        kind: NodeKind::Call { function, arg },
                        span: function_span.join(base_span),
                    }),
                    exponent,
                },
                span,
            }),
            base => Err(Node {
                kind: NodeKind::Power {
                    base: Box::new(base),
                    exponent,
                },
                span: node.span,
            }),
        },
        kind => Err(Node {
            kind,
            span: node.span,
        }),
    }
}

/// The operator an `infix` token starts with, and its length in bytes
/// (`None` for a token the grammar does not make).
fn operator(text: &str) -> Option<(Op, usize)> {
    let (op, len) = match text.as_bytes() {
        [b'*', b'*', ..] => (Op::Pow, 2),
        [b'*', ..] => (Op::Mul, 1),
        [b'+', ..] => (Op::Add, 1),
        [b'-', ..] => (Op::Sub, 1),
        [b'/', ..] => (Op::Div, 1),
        [b'^', ..] => (Op::Pow, 1),
        _ if text.starts_with("\\cdot") => (Op::Mul, 5),
        _ if text.starts_with("\\times") => (Op::Mul, 6),
        _ if text.starts_with("\\div") => (Op::Div, 4),
        _ => {
            let c = text.chars().next()?;
            let op = match c {
                '\u{2212}' => Op::Sub,
                '\u{00F7}' | '\u{2044}' => Op::Div,
                '\u{00B7}' | '\u{00D7}' | '\u{22C5}' => Op::Mul,
                _ => return None,
            };
            (op, c.len_utf8())
        }
    };
    Some((op, len))
}

/// The signs of a `prefix` token, or the signs after an infix operator,
/// as prefix elements; `start` is where `text` begins in the input.
fn signs(text: &str, start: usize, out: &mut VecDeque<Element<'_>>) {
    for (at, c) in text.char_indices() {
        if matches!(c, '-' | '+' | '\u{2212}') {
            let at = start + at;
            out.push_back(Element::Prefix {
                negative: c != '+',
                span: Span::new(at, at + c.len_utf8()),
            });
        }
    }
}

/// A number token: a literal, or a fraction typed with U+2044 FRACTION
/// SLASH, which reads as one bracketed quotient (`9⁄4t` is (9/4)·t, with
/// nothing ambiguous to warn about).
fn number(text: &str, span: Span) -> NodeKind<'_> {
    let Some((numerator, denominator)) = text.split_once('\u{2044}') else {
        return NodeKind::Number(Cow::Borrowed(text));
    };
    let slash = span.start + numerator.len();
    let over = slash + '\u{2044}'.len_utf8();
    NodeKind::Group(Box::new(Node {
        kind: NodeKind::Product(vec![
            (
                ProductOp::Times,
                Node {
                    kind: NodeKind::Number(Cow::Borrowed(numerator)),
                    span: Span::new(span.start, slash),
                },
            ),
            (
                ProductOp::Divide,
                Node {
                    kind: NodeKind::Number(Cow::Borrowed(denominator)),
                    span: Span::new(over, span.end),
                },
            ),
        ]),
        span,
    }))
}

/// `node` with the superscript power or degree sign `postfix` applied.
fn apply_postfix<'s>(node: Node<'s>, postfix: &Pair<'s, Rule>) -> Node<'s> {
    let span = Span::from(postfix.as_span());
    match postfix.as_rule() {
        Rule::superscript => superscript_power(node, postfix.as_str(), span),
        _ => Node {
            span: node.span.join(span),
            kind: NodeKind::Degrees(Box::new(node)),
        },
    }
}

/// `node` to the power a superscript writes (`t²`, `t⁻¹`). A superscript
/// minus is a negation of the digits: a `Number` node holds digits only,
/// and "-1" would not read as a literal.
fn superscript_power<'s>(node: Node<'s>, text: &str, span: Span) -> Node<'s> {
    let negative = text.starts_with('\u{207B}');
    let digits: String = text
        .chars()
        .filter_map(|c| match c {
            '\u{2070}' => Some('0'),
            '\u{00B9}' => Some('1'),
            '\u{00B2}' => Some('2'),
            '\u{00B3}' => Some('3'),
            '\u{2074}'..='\u{2079}' => char::from_digit(u32::from(c) - 0x2070, 10),
            _ => None,
        })
        .collect();
    let mut exponent = Node {
        kind: NodeKind::Number(Cow::Owned(digits)),
        span,
    };
    if negative {
        exponent = Node {
            kind: NodeKind::Neg(Box::new(exponent)),
            span,
        };
    }
    Node {
        span: node.span.join(span),
        kind: NodeKind::Power {
            base: Box::new(node),
            exponent: Box::new(exponent),
        },
    }
}
