//! The Pratt table (see the parser's module docs) and the elements it folds.

use crate::syntax::ast::{Node, NodeKind, ProductOp};
use crate::syntax::error::{ParseError, ParseErrorKind, Warning, WarningKind};
use crate::syntax::limits::MAX_DEPTH;
use crate::syntax::span::Span;

use super::builder::{too_deep, Builder};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Op {
    Add,
    Sub,
    Mul,
    Div,
    Pow,
    Implicit,
}

pub(super) enum Element {
    Prefix { negative: bool, span: Span },
    Atom(Node),
    Op(Op, Span),
}

pub(super) const PREFIX_BP: u8 = 30;
pub(super) const FUNCTION_ARGUMENT_BP: u8 = 21;

pub(super) struct Pratt<'b, 's> {
    pub(super) elements: Vec<Element>,
    pub(super) pos: usize,
    pub(super) builder: &'b mut Builder<'s>,
    pub(super) end: usize,
}

impl Pratt<'_, '_> {
    pub(super) fn binding(&self, op: Op, function_argument: bool) -> (u8, u8) {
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

    pub(super) fn parse(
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
                // `sin^2(t)` and `sin^2 t`, as written in textbooks: sin(t)².
                if let Some(power) = self.power_of_call(&lhs, &rhs) {
                    lhs = power;
                    continue;
                }
                self.warn_ambiguous(&lhs, &rhs);
            }
            lhs = combine(lhs, op, rhs);
        }
        Ok(lhs)
    }

    pub(super) fn nud(
        &mut self,
        function_argument: bool,
        depth: usize,
    ) -> Result<Node, ParseError> {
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

    /// `f^n` (a bare function to a natural power) followed by its argument
    /// (a bracket or a name) is f(argument)^n, with a warning. Negative
    /// powers are left alone: `sin^-1` means arcsin to some, 1/sin to others,
    /// and lowering says how to write either.
    fn power_of_call(&mut self, lhs: &Node, rhs: &Node) -> Option<Node> {
        let NodeKind::Power { base, exponent } = &lhs.kind else {
            return None;
        };
        let NodeKind::BareFunction(function) = &base.kind else {
            return None;
        };
        let power = match &exponent.kind {
            NodeKind::Number(n) if n.bytes().all(|b| b.is_ascii_digit()) => n.clone(),
            _ => return None,
        };
        let arg = match &rhs.kind {
            NodeKind::Group(inner) => (**inner).clone(),
            NodeKind::Name(_) => rhs.clone(),
            _ => return None,
        };
        let source = self.builder.source;
        let span = lhs.span.join(rhs.span);
        let call = Node {
            kind: NodeKind::Call {
                function: function.clone(),
                arg: Box::new(arg),
            },
            span: base.span.join(rhs.span),
        };
        self.builder.warnings.push(Warning {
            kind: WarningKind::PowerOfCall {
                text: span.text(source).to_string(),
                read: format!(
                    "{function}({})^{power}",
                    rhs.span
                        .text(source)
                        .trim_start_matches('(')
                        .trim_end_matches(')'),
                ),
            },
            span,
        });
        Some(Node {
            kind: NodeKind::Power {
                base: Box::new(call),
                exponent: exponent.clone(),
            },
            span,
        })
    }

    /// Warns about `1/2t` and `e^-2t`, whose reading follows the precedence
    /// rules but often not the intent.
    pub(super) fn warn_ambiguous(&mut self, lhs: &Node, rhs: &Node) {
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
pub(super) fn unreachable_element() -> Node {
    Node {
        kind: NodeKind::Number("0".to_string()),
        span: Span::default(),
    }
}

pub(super) fn combine(lhs: Node, op: Op, rhs: Node) -> Node {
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
