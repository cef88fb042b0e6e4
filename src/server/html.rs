//! Building HTML by hand, with one rule: every piece of text that did not
//! come from a literal in this crate goes through [`esc`]. MathML comes
//! from [`oscillate::render::mathml`], which escapes its own text.

pub use oscillate::render::mathml::escape as esc;

/// A labelled text input. `value` is escaped into the attribute.
pub fn input(id: &str, label: &str, value: &str, extra: &str) -> String {
    input_with(id, label, value, extra, "")
}

/// A labelled text input followed, inside its field, by `after` (trusted
/// markup built here, such as a live-reading area).
pub fn input_with(id: &str, label: &str, value: &str, extra: &str, after: &str) -> String {
    format!(
        "<div class=\"field\"><label for=\"{id}\">{}</label><input id=\"{id}\" name=\"{id}\" value=\"{}\" autocomplete=\"off\" autocapitalize=\"off\" spellcheck=\"false\" {extra}>{after}</div>",
        esc(label),
        esc(value)
    )
}

/// A rendered diagnostic (`error: …`, then `  | line` and `  |   ^^`): the
/// message lines as a paragraph that wraps on a phone, the source line and
/// its carets as preformatted text so that the caret stays under its
/// column. `class` is `err` or `warn`; `attrs` are extra attributes.
pub fn diagnostic(rendered: &str, class: &str, attrs: &str) -> String {
    let (message, source): (Vec<&str>, Vec<&str>) =
        rendered.lines().partition(|l| !l.starts_with("  |"));
    let space = if attrs.is_empty() { "" } else { " " };
    let mut out = format!("<div class=\"diag {class}\"{space}{attrs}>");
    if !message.is_empty() {
        out.push_str(&format!("<p>{}</p>", esc(&message.join(" "))));
    }
    if !source.is_empty() {
        out.push_str(&format!("<pre>{}</pre>", esc(&source.join("\n"))));
    }
    out.push_str("</div>");
    out
}
