//! The Pratt table (see the parser's module docs) and the elements it folds.

use std::collections::VecDeque;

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

/// One piece of a flat operand list, in the order typed.
pub(super) enum Element<'s> {
    Prefix { negative: bool, span: Span },
    Atom(Node<'s>),
    Op(Op, Span),
}

pub(super) const PREFIX_BP: u8 = 30;
pub(super) const FUNCTION_ARGUMENT_BP: u8 = 21;

/// Folds a list of elements into one tree. Elements are taken from the
/// front as they are folded, so each atom is moved into the tree exactly
/// once and nothing stands in for it.
pub(super) struct Pratt<'b, 's> {
    elements: VecDeque<Element<'s>>,
    builder: &'b mut Builder<'s>,
    /// Where the folded text ends (for errors at the end).
    end: usize,
}

impl<'b, 's> Pratt<'b, 's> {
    pub(super) fn new(
        elements: VecDeque<Element<'s>>,
        builder: &'b mut Builder<'s>,
        end: usize,
    ) -> Self {
        Pratt {
            elements,
            builder,
            end,
        }
    }

    /// Folds every element; elements left over mean a part without an
    /// operator between it and the rest.
    pub(super) fn fold(mut self, depth: usize) -> Result<Node<'s>, ParseError> {
        let node = self.parse(0, false, depth)?;
        match self.elements.front() {
            None => Ok(node),
            Some(element) => {
                let span = match element {
                    Element::Op(_, s) | Element::Prefix { span: s, .. } => *s,
                    Element::Atom(n) => n.span,
                };
                Err(ParseError::new(
                    ParseErrorKind::UnexpectedChar {
                        found: self.builder.text(span).to_string(),
                        hint: "expected an operator between the two parts".to_string(),
                    },
                    span,
                ))
            }
        }
    }

    /// The binding powers of `op`, the operator at the front.
    fn binding(&self, op: Op, function_argument: bool) -> (u8, u8) {
        match op {
            Op::Add | Op::Sub => (10, 11),
            Op::Mul | Op::Div => (20, 21),
            Op::Implicit => {
                // Inside the argument of a bracket-less function, juxtaposed
                // factors bind tighter than `*` so that `sin 2t` is sin(2t),
                // but another function ends the argument: `sin x cos x`.
                // (`sin²x` begins a function too: `sin x sin²x`.)
                let next_is_function = match self.elements.get(1) {
                    Some(Element::Atom(node)) => match &node.kind {
                        NodeKind::BareFunction(_) => true,
                        NodeKind::Power { base, .. } => {
                            matches!(base.kind, NodeKind::BareFunction(_))
                        }
                        _ => false,
                    },
                    _ => false,
                };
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
    ) -> Result<Node<'s>, ParseError> {
        if depth > MAX_DEPTH {
            return Err(too_deep(Span::new(self.end, self.end)));
        }
        let mut lhs = self.nud(function_argument, depth)?;
        while let Some(&Element::Op(op, op_span)) = self.elements.front() {
            let (l_bp, r_bp) = self.binding(op, function_argument);
            if l_bp < min_bp || l_bp == 0 {
                break;
            }
            self.elements.pop_front();
            if self.elements.is_empty() {
                return Err(self.missing_operand(op_span));
            }
            let rhs = self.parse(r_bp, function_argument, depth + 1)?;
            if op == Op::Pow {
                // `x^{\prime\prime}`, as LaTeX writes x'': a power made
                // only of primes.
                lhs = match primed(lhs, &rhs) {
                    Ok(derivative) => {
                        lhs = derivative;
                        continue;
                    }
                    Err(lhs) => lhs,
                };
            }
            if op == Op::Implicit {
                self.warn_ambiguous_division(&lhs, &rhs);
            }
            if matches!(op, Op::Implicit | Op::Mul | Op::Div) {
                self.warn_ambiguous_exponent(&lhs, op, &rhs);
            }
            lhs = combine(lhs, op, rhs);
        }
        Ok(lhs)
    }

    /// The operator at `span` has nothing after it to apply to.
    fn missing_operand(&self, span: Span) -> ParseError {
        ParseError::new(
            ParseErrorKind::MissingOperand {
                operator: self.builder.text(span).to_string(),
            },
            span,
        )
    }

    fn nud(&mut self, function_argument: bool, depth: usize) -> Result<Node<'s>, ParseError> {
        match self.elements.pop_front() {
            None => Err(ParseError::new(
                ParseErrorKind::UnexpectedEnd {
                    expected: "a number, a name or `(`".to_string(),
                },
                Span::new(self.end, self.end),
            )),
            Some(Element::Prefix { negative, span }) => {
                // Fold a run of signs into one: `--t` is t.
                let (mut negative, mut span) = (negative, span);
                while let Some(&Element::Prefix {
                    negative: n,
                    span: s,
                }) = self.elements.front()
                {
                    negative ^= n;
                    span = span.join(s);
                    self.elements.pop_front();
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
            Some(Element::Op(_, span)) => Err(self.missing_operand(span)),
            Some(Element::Atom(node)) => {
                let function = match &node.kind {
                    NodeKind::BareFunction(function) => *function,
                    // `sin²t`: the superscript has made the power already.
                    NodeKind::Power { base, .. }
                        if matches!(base.kind, NodeKind::BareFunction(_)) =>
                    {
                        return self.power_of_call(node);
                    }
                    _ => return Ok(node),
                };
                match self.elements.front() {
                    // `sin^2(t)`: the power is read here, with its argument,
                    // so that the whole is one factor wherever a call may
                    // stand (`2sin^2(t)`, `-sin^2(t)`, `1 - 2sin^2(t/2)`);
                    // the Pratt loop would see only `sin^2` as a factor and
                    // its argument as the next one. A power that takes no
                    // argument is left as it is, so that lowering can say
                    // how to write the power of a function.
                    Some(&Element::Op(Op::Pow, op_span)) => {
                        self.elements.pop_front();
                        if self.elements.is_empty() {
                            return Err(self.missing_operand(op_span));
                        }
                        let (_, r_bp) = self.binding(Op::Pow, function_argument);
                        let exponent = self.parse(r_bp, function_argument, depth + 1)?;
                        self.power_of_call(combine(node, Op::Pow, exponent))
                    }
                    // The argument is the juxtaposed run that follows.
                    Some(Element::Op(Op::Implicit, _)) => {
                        self.elements.pop_front();
                        let arg = self.parse(FUNCTION_ARGUMENT_BP, true, depth + 1)?;
                        let span = node.span.join(arg.span);
                        Ok(Node {
                            kind: NodeKind::Call {
                                function,
                                arg: Box::new(arg),
                            },
                            span,
                        })
                    }
                    _ => Err(ParseError::new(
                        ParseErrorKind::MissingArgument {
                            function: function.to_string(),
                        },
                        node.span,
                    )),
                }
            }
        }
    }

    /// `f^n` or `fⁿ` (`power`, a bare function to a natural power) followed
    /// by its argument (a bracket or a name, itself to no power) is
    /// f(argument)^n, with a warning: `sin^2(t)` and `sin²t` are sin(t)², as
    /// textbooks write them. The argument is taken from the front of the
    /// elements. Negative powers are left alone: `sin^-1` means arcsin to
    /// some, 1/sin to others, and lowering says how to write either. Gives
    /// `power` back when it is not such a power (or nothing follows it that
    /// can be its argument), for lowering to refuse.
    fn power_of_call(&mut self, power: Node<'s>) -> Result<Node<'s>, ParseError> {
        let NodeKind::Power { base, exponent } = &power.kind else {
            return Ok(power);
        };
        let NodeKind::BareFunction(function) = base.kind else {
            return Ok(power);
        };
        let digits = match &exponent.ungrouped().kind {
            NodeKind::Number(n) if n.bytes().all(|b| b.is_ascii_digit()) => n.to_string(),
            _ => return Ok(power),
        };
        let takes_argument = matches!(self.elements.front(), Some(Element::Op(Op::Implicit, _)))
            && matches!(
                self.elements.get(1),
                Some(Element::Atom(Node {
                    kind: NodeKind::Group(_) | NodeKind::Name(_),
                    ..
                }))
            )
            // `sin^2(t)^3` says nothing clear: lowering refuses it.
            && !matches!(self.elements.get(2), Some(Element::Op(Op::Pow, _)));
        if !takes_argument {
            return Ok(power);
        }
        self.elements.pop_front();
        let Some(Element::Atom(rhs)) = self.elements.pop_front() else {
            return Err(ParseError::impossible(
                "the argument of a function's power is gone",
                power.span,
            ));
        };
        let NodeKind::Power { base, exponent } = power.kind else {
            return Err(ParseError::impossible("a power that is none", power.span));
        };
        let source = self.builder.source;
        let span = power.span.join(rhs.span);
        self.builder.warnings.push(Warning {
            kind: WarningKind::PowerOfCall {
                text: span.text(source).to_string(),
                // The digits, not the text typed: `sin²t` is read as
                // sin(t)^2, not sin(t)^².
                read: format!(
                    "{function}({})^{digits}",
                    rhs.span
                        .text(source)
                        .trim_start_matches(['(', '[', '{'])
                        .trim_end_matches([')', ']', '}']),
                ),
            },
            span,
        });
        let call_span = base.span.join(rhs.span);
        let arg = match rhs.kind {
            NodeKind::Group(inner) => *inner,
            kind => Node {
                kind,
                span: rhs.span,
            },
        };
        let call = Node {
            kind: NodeKind::Call {
                function,
                arg: Box::new(arg),
            },
            span: call_span,
        };
        Ok(Node {
            kind: NodeKind::Power {
                base: Box::new(call),
                exponent,
            },
            span,
        })
    }

    /// Warns about `1/2t`, `1/2pi` and `sqrt(4km-c^2)/2m`: a division by a
    /// number or name followed by a juxtaposed factor reads as (1/2)·t by
    /// the precedence rules, but often means 1/(2t).
    fn warn_ambiguous_division(&mut self, lhs: &Node<'s>, rhs: &Node<'s>) {
        let NodeKind::Product(factors) = &lhs.kind else {
            return;
        };
        let Some((ProductOp::Divide, divisor)) = factors.last() else {
            return;
        };
        if !matches!(divisor.kind, NodeKind::Number(_) | NodeKind::Name(_)) {
            return;
        }
        let source = self.builder.source;
        let text = |s: Span| s.text(source).to_string();
        let before = text(Span::new(lhs.span.start, divisor.span.start));
        let span = lhs.span.join(rhs.span);
        self.builder.warnings.push(Warning {
            kind: WarningKind::AmbiguousDivision {
                text: text(span),
                read: format!("({})·{}", text(lhs.span), text(rhs.span)),
                alternative: format!("{before}({}{})", text(divisor.span), text(rhs.span)),
            },
            span,
        });
    }

    /// Warns about `e^-2t`, `3e^-2t`, `e^-t/2` and `e^-t*2`: an exponent
    /// that starts with a sign ends at the next `*`, `/` or juxtaposed
    /// factor (prefix minus binds tighter than those), so `e^-t/2` is
    /// e^(−t)/2, which is often not what was meant.
    fn warn_ambiguous_exponent(&mut self, lhs: &Node<'s>, op: Op, rhs: &Node<'s>) {
        // The power is the left side itself or the last factor of it.
        let power = match &lhs.kind {
            NodeKind::Product(factors) => match factors.last() {
                Some((_, last)) => last,
                None => return,
            },
            _ => lhs,
        };
        let NodeKind::Power { base, exponent } = &power.kind else {
            return;
        };
        if !matches!(exponent.kind, NodeKind::Neg(_)) {
            return;
        }
        let source = self.builder.source;
        let text = |s: Span| s.text(source).to_string();
        let (shown, joined) = match op {
            Op::Div => ("/", "/"),
            Op::Mul => ("·", "*"),
            _ => ("·", ""),
        };
        let span = power.span.join(rhs.span);
        let (base, exponent, rhs) = (text(base.span), text(exponent.span), text(rhs.span));
        self.builder.warnings.push(Warning {
            kind: WarningKind::AmbiguousExponent {
                text: text(span),
                read: format!("{base}^({exponent}){shown}{rhs}"),
                alternative: format!("{base}^({exponent}{joined}{rhs})"),
            },
            span,
        });
    }
}

/// `lhs` differentiated once for each prime `rhs` is made of (`x^{\prime}`,
/// `x^{\prime\prime}`), or `lhs` back when `rhs` is not only primes or
/// `lhs` is not a name.
fn primed<'s>(lhs: Node<'s>, rhs: &Node<'s>) -> Result<Node<'s>, Node<'s>> {
    let is_prime = |n: &Node<'_>| matches!(&n.kind, NodeKind::Name(p) if p == PRIME);
    let primes = match &rhs.ungrouped().kind {
        NodeKind::Name(p) if p == PRIME => 1,
        NodeKind::Product(factors) if factors.iter().all(|(_, f)| is_prime(f)) => factors.len(),
        _ => return Err(lhs),
    };
    let span = lhs.span.join(rhs.span);
    let kind = match lhs.kind {
        NodeKind::Name(name) => NodeKind::Derivative {
            name,
            order: primes as u32,
        },
        NodeKind::Derivative { name, order } => NodeKind::Derivative {
            name,
            order: order + primes as u32,
        },
        kind => {
            return Err(Node {
                kind,
                span: lhs.span,
            })
        }
    };
    Ok(Node { kind, span })
}

/// The name LaTeX's `\prime` reads as: the prime sign, which no name can
/// contain, so that only [`primed`] gives it a meaning.
pub(super) const PRIME: &str = "\u{2032}";

pub(super) fn combine<'s>(lhs: Node<'s>, op: Op, rhs: Node<'s>) -> Node<'s> {
    let span = lhs.span.join(rhs.span);
    match op {
        Op::Add | Op::Sub => {
            let negative = op == Op::Sub;
            let kind = match lhs.kind {
                NodeKind::Sum(mut terms) => {
                    terms.push((negative, rhs));
                    NodeKind::Sum(terms)
                }
                other => {
                    // Room for a few more terms: chains are common.
                    let mut terms = Vec::with_capacity(4);
                    terms.push((
                        false,
                        Node {
                            kind: other,
                            span: lhs.span,
                        },
                    ));
                    terms.push((negative, rhs));
                    NodeKind::Sum(terms)
                }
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
                other => {
                    let mut factors = Vec::with_capacity(4);
                    factors.push((
                        ProductOp::Times,
                        Node {
                            kind: other,
                            span: lhs.span,
                        },
                    ));
                    factors.push((product_op, rhs));
                    NodeKind::Product(factors)
                }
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
