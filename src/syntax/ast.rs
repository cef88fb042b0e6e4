//! The syntax tree: what was typed, with byte spans, before any meaning is
//! given to names. Sums and products are n-ary so that long chains such as
//! `1+1+…+1` make a flat node rather than a deep tree.

use super::span::Span;

/// A node of the syntax tree.
#[derive(Clone, Debug, PartialEq)]
pub struct Node {
    /// What it is.
    pub kind: NodeKind,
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
pub enum NodeKind {
    /// A numeric literal, as typed.
    Number(String),
    /// A name, as typed.
    Name(String),
    /// `x''`, `ẍ`, `d^2x/dt^2`: a derivative of an unknown function.
    Derivative {
        /// The function's name.
        name: String,
        /// How many times it is differentiated (0 for `x(t)`).
        order: u32,
    },
    /// A name applied to a lone name: `x(t)`. Whether it is a function
    /// value or a product is decided with the context.
    Applied {
        /// The name before the bracket.
        name: String,
        /// The name inside it.
        arg: String,
    },
    /// A known function applied to an argument (`sqrt` included).
    Call {
        /// The function name as typed (`arctan`, `log`, …).
        function: String,
        /// The argument.
        arg: Box<Node>,
    },
    /// A known function with no argument, such as `sin` alone.
    BareFunction(String),
    /// Negation.
    Neg(Box<Node>),
    /// A sum; `true` marks a subtracted term.
    Sum(Vec<(bool, Node)>),
    /// A product; the first factor's op is `Times`.
    Product(Vec<(ProductOp, Node)>),
    /// `base ^ exponent`.
    Power {
        /// The base.
        base: Box<Node>,
        /// The exponent.
        exponent: Box<Node>,
    },
    /// A bracketed subexpression (kept so that `x(t)` can be recognised and
    /// spans stay precise).
    Group(Box<Node>),
}

impl Node {
    /// The node with its brackets removed.
    pub fn ungrouped(&self) -> &Node {
        let mut n = self;
        while let NodeKind::Group(inner) = &n.kind {
            n = inner;
        }
        n
    }
}

/// A parsed input: one or more sides separated by `=`.
#[derive(Clone, Debug, PartialEq)]
pub struct Parsed {
    /// The sides, in order.
    pub sides: Vec<Node>,
    /// The spans of the `=` signs between them.
    pub equals: Vec<Span>,
    /// Readings that may not be what was meant.
    pub warnings: Vec<super::error::Warning>,
}
