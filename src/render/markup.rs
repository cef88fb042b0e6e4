//! Markup: what the renderers write, as a sequence of typed fragments —
//! words, mathematics and citations of the section (numbat's `markup` is
//! the model). The English is composed once, in `render/prose/`, as
//! markup; each output format (`text.rs`, `latex.rs`, `markdown.rs`, and
//! MathML for the web page) is one function over these fragments, so a new
//! format is one new file.

use crate::ode::Citation;
use crate::symbolic::formula::Formula;
use crate::symbolic::Expr;

/// One piece of markup.
#[derive(Clone, Debug, PartialEq)]
pub enum Fragment {
    /// Words.
    Text(String),
    /// Inline mathematics.
    Math(Formula),
    /// A citation of the section: (8.5.31).
    Cite(Citation),
}

/// A sequence of fragments: a sentence or a paragraph.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Markup(pub Vec<Fragment>);

impl Markup {
    /// Empty markup.
    pub fn new() -> Markup {
        Markup(Vec::new())
    }

    /// Markup of words alone.
    pub fn words(text: impl Into<String>) -> Markup {
        Markup(vec![Fragment::Text(text.into())])
    }

    /// Appends words.
    pub fn text(mut self, text: impl Into<String>) -> Markup {
        self.push_text(text);
        self
    }

    /// Appends mathematics.
    pub fn math(mut self, formula: impl Into<Formula>) -> Markup {
        self.0.push(Fragment::Math(formula.into()));
        self
    }

    /// Appends an expression.
    pub fn expr(self, e: &Expr) -> Markup {
        self.math(Formula::Expr(e.clone()))
    }

    /// Appends a citation, with a space before it.
    pub fn cite(mut self, citation: Citation) -> Markup {
        self.push_text(" ");
        self.0.push(Fragment::Cite(citation));
        self
    }

    /// Appends every citation of `cites`, each with a space before it.
    pub fn cites(self, cites: &[Citation]) -> Markup {
        cites.iter().fold(self, |m, c| m.cite(*c))
    }

    /// Appends other markup.
    pub fn then(mut self, other: Markup) -> Markup {
        for f in other.0 {
            match f {
                Fragment::Text(t) => self.push_text(t),
                other => self.0.push(other),
            }
        }
        self
    }

    /// Appends words, merging with preceding words.
    pub fn push_text(&mut self, text: impl Into<String>) {
        let text = text.into();
        if text.is_empty() {
            return;
        }
        if let Some(Fragment::Text(last)) = self.0.last_mut() {
            last.push_str(&text);
        } else {
            self.0.push(Fragment::Text(text));
        }
    }

    /// Whether there is nothing to show.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

/// `(8.5.31)` or `(8.5.32–33)`, as every format writes a citation.
pub fn citation_text(c: &Citation) -> String {
    match c.last {
        Some(last) => format!("(8.5.{}–{last})", c.first),
        None => format!("(8.5.{})", c.first),
    }
}
