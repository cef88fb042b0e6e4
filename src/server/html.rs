//! Building HTML by hand, with one rule: every piece of text that did not
//! come from a literal in this crate goes through [`esc`]. MathML comes
//! from [`oscillate::render::mathml`], which escapes its own text.

pub use oscillate::render::mathml::escape as esc;

/// A labelled text input. `value` is escaped into the attribute.
pub fn input(id: &str, label: &str, value: &str, extra: &str) -> String {
    format!(
        "<div class=\"field\"><label for=\"{id}\">{}</label><input id=\"{id}\" name=\"{id}\" value=\"{}\" autocomplete=\"off\" autocapitalize=\"off\" spellcheck=\"false\" {extra}></div>",
        esc(label),
        esc(value)
    )
}
