//! The syntax tree: what was typed, with byte spans, before any meaning is
//! given to names. Sums and products are n-ary so that long chains such as
//! `1+1+…+1` make a flat node rather than a deep tree. Names and numbers
//! borrow the typed text where they can (`'s` is the input's lifetime), and
//! function names are the table's own (`Function::NAMES`), so that building
//! the tree allocates little.

use std::borrow::Cow;

use super::span::Span;

/// A node of the syntax tree.
#[derive(Clone, Debug, PartialEq)]
pub struct Node<'s> {
    /// What it is.
    pub kind: NodeKind<'s>,
    /// Where it was typed.
    pub span: Span,
}

/// How a factor joins the product it is in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ProductOp {
    /// `*`, `·`, `×` (and the first factor).
    Times,
    /// Juxtaposition: `2t`, `3 t`.
    Implicit,
    /// `/`, `÷`.
    Divide,
}

/// The kinds of node.
#[derive(Clone, Debug, PartialEq)]
pub enum NodeKind<'s> {
    /// A numeric literal: digits, a decimal point and an exponent as typed
    /// (superscript digits read as plain ones).
    Number(Cow<'s, str>),
    /// A name, as typed (`x_{0}` as `x_0`, `\\omega` as `ω`).
    Name(Cow<'s, str>),
    /// `x''`, `ẍ`, `d^2x/dt^2`: a derivative of an unknown function.
    Derivative {
        /// The function's name.
        name: Cow<'s, str>,
        /// How many times it is differentiated (0 for `x(t)`).
        order: u32,
    },
    /// A name applied to a lone name: `x(t)`. Whether it is a function
    /// value or a product is decided with the context.
    Applied {
        /// The name before the bracket.
        name: Cow<'s, str>,
        /// The name inside it.
        arg: Cow<'s, str>,
    },
    /// A known function applied to an argument (`sqrt` included).
    Call {
        /// The function name as [`crate::symbolic::Function::NAMES`] spells
        /// it (`arctan`, `log`, …; `Cos` typed is `cos` here).
        function: &'static str,
        /// The argument.
        arg: Box<Node<'s>>,
    },
    /// A known function with no argument, such as `sin` alone (named as in
    /// `Call`).
    BareFunction(&'static str),
    /// An angle in degrees, `45°`: the factor times π/180.
    Degrees(Box<Node<'s>>),
    /// Negation.
    Neg(Box<Node<'s>>),
    /// A sum; `true` marks a subtracted term.
    Sum(Vec<(bool, Node<'s>)>),
    /// A product; the first factor's op is `Times`.
    Product(Vec<(ProductOp, Node<'s>)>),
    /// `base ^ exponent`.
    Power {
        /// The base.
        base: Box<Node<'s>>,
        /// The exponent.
        exponent: Box<Node<'s>>,
    },
    /// A bracketed subexpression (kept so that `x(t)` can be recognised and
    /// spans stay precise).
    Group(Box<Node<'s>>),
}

impl<'s> Node<'s> {
    /// The node with its brackets removed.
    pub fn ungrouped(&self) -> &Node<'s> {
        let mut n = self;
        while let NodeKind::Group(inner) = &n.kind {
            n = inner;
        }
        n
    }
}

/// A parsed input: one or more sides separated by `=`.
#[derive(Clone, Debug, PartialEq)]
pub struct Parsed<'s> {
    /// The sides, in order.
    pub sides: Vec<Node<'s>>,
    /// The spans of the `=` signs between them.
    pub equals: Vec<Span>,
    /// Readings that may not be what was meant.
    pub warnings: Vec<super::error::Warning>,
}
