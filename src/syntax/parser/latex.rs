//! LaTeX structures as students paste them: `\frac{a}{b}`, `\sqrt{…}` and
//! `\sqrt[n]{…}`, `\dot{x}` and `\ddot{x}`. Each becomes the tree the plain
//! notation would give, so nothing after the parser knows LaTeX was typed.
//! (`\left|…\right|` and Leibniz fractions are read in the builder and in
//! [`super::words`].)

use crate::symbolic::Function;
use crate::syntax::ast::{Node, NodeKind, ProductOp};
use crate::syntax::error::{ParseError, ParseErrorKind};
use crate::syntax::span::Span;
use pest::iterators::Pair;

use super::builder::Builder;
use super::generated::Rule;

impl<'s> Builder<'s> {
    /// `\frac{a}{b}` is the bracketed quotient (a)/(b): one factor, so that
    /// `\frac{1}{2}t` is (1/2)·t with nothing ambiguous to warn about.
    pub(super) fn latex_frac(
        &mut self,
        pair: Pair<'s, Rule>,
        span: Span,
        depth: usize,
    ) -> Result<NodeKind<'s>, ParseError> {
        let mut command = "frac";
        let mut arguments = Vec::with_capacity(2);
        for child in pair.into_inner() {
            match child.as_rule() {
                Rule::frac_command => command = child.as_str().trim_start_matches('\\'),
                _ => arguments.push(self.primary(child, depth + 1)?),
            }
        }
        let mut arguments = arguments.into_iter();
        let (Some(numerator), Some(denominator)) = (arguments.next(), arguments.next()) else {
            return Err(ParseError::new(
                ParseErrorKind::LatexMissingArgument {
                    command: command.to_string(),
                    what: "a numerator and a denominator, each in braces".to_string(),
                    example: format!("\\{command}{{1}}{{2}}"),
                },
                span,
            ));
        };
        Ok(NodeKind::Group(Box::new(Node {
            kind: NodeKind::Product(vec![
                (ProductOp::Times, numerator),
                (ProductOp::Divide, denominator),
            ]),
            span,
        })))
    }

    /// `\sqrt{u}` is sqrt(u); `\sqrt[n]{u}` is u^(1/n).
    pub(super) fn latex_sqrt(
        &mut self,
        pair: Pair<'s, Rule>,
        span: Span,
        depth: usize,
    ) -> Result<NodeKind<'s>, ParseError> {
        let mut index = None;
        let mut argument = None;
        for child in pair.into_inner() {
            match child.as_rule() {
                Rule::sqrt_command => {}
                Rule::root_index => {
                    let index_span = Span::from(child.as_span());
                    index = Some(self.inner_expr(child, index_span, depth + 1)?);
                }
                _ => argument = Some(self.primary(child, depth + 1)?),
            }
        }
        let Some(argument) = argument else {
            return Err(ParseError::new(
                ParseErrorKind::LatexMissingArgument {
                    command: "sqrt".to_string(),
                    what: "its argument in braces".to_string(),
                    example: "\\sqrt{2}".to_string(),
                },
                span,
            ));
        };
        let Some(index) = index else {
            let arg = match argument.kind {
                NodeKind::Group(inner) => inner,
                kind => Box::new(Node {
                    kind,
                    span: argument.span,
                }),
            };
            return Ok(NodeKind::Call {
                function: Function::Sqrt.table_name(),
                arg,
            });
        };
        // The exponent 1/n, spanning the index as typed.
        let one = Node {
            kind: NodeKind::Number("1".into()),
            span: index.span,
        };
        let exponent = Node {
            kind: NodeKind::Group(Box::new(Node {
                kind: NodeKind::Product(vec![(ProductOp::Times, one), (ProductOp::Divide, index)]),
                span,
            })),
            span,
        };
        Ok(NodeKind::Power {
            base: Box::new(argument),
            exponent: Box::new(exponent),
        })
    }

    /// `\dot{x}` is x′, `\ddot{x}` is x″.
    pub(super) fn latex_dot(
        &mut self,
        pair: Pair<'s, Rule>,
        span: Span,
    ) -> Result<NodeKind<'s>, ParseError> {
        let mut order = 1;
        let mut command = "dot";
        let mut target = None;
        for child in pair.into_inner() {
            match child.as_rule() {
                Rule::dot_command => {
                    command = child.as_str();
                    order = if command == "ddot" { 2 } else { 1 };
                }
                Rule::dot_target => target = Some(self.dot_target(child.as_str(), span)?),
                _ => {}
            }
        }
        match target {
            Some(name) => Ok(NodeKind::Derivative { name, order }),
            None => Err(ParseError::new(
                ParseErrorKind::LatexMissingArgument {
                    command: command.to_string(),
                    what: "the function it differentiates".to_string(),
                    example: format!("\\{command}{{x}}"),
                },
                span,
            )),
        }
    }
}
