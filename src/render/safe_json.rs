//! JSON text that is safe to show: every string is written with the
//! characters [`is_unsafe`] names (controls, bidirectional overrides, line
//! separators) as `\uXXXX` escapes. serde_json escapes the C0 controls
//! already; DEL, the C1 controls and U+202E it writes raw, which is valid
//! JSON but reorders or hijacks a terminal that shows it. The escapes are
//! standard JSON, so a parser reads back exactly the same strings.

use crate::syntax::diagnostic::is_unsafe;
use serde::Serialize;
use serde_json::ser::{CompactFormatter, Formatter, PrettyFormatter};
use std::io;

/// `value` as indented JSON (two spaces), strings escaped as above.
pub fn pretty<T: Serialize + ?Sized>(value: &T) -> String {
    write(value, Escaping(PrettyFormatter::new()))
}

/// `value` as JSON on one line, strings escaped as above.
pub fn compact<T: Serialize + ?Sized>(value: &T) -> String {
    write(value, Escaping(CompactFormatter))
}

fn write<T: Serialize + ?Sized, F: Formatter>(value: &T, formatter: F) -> String {
    let mut bytes = Vec::new();
    let mut serializer = serde_json::Serializer::with_formatter(&mut bytes, formatter);
    // Serializing plain data into memory cannot fail except for maps with
    // non-string keys, which no type of this crate has; `null` then keeps
    // the output valid JSON rather than empty.
    if value.serialize(&mut serializer).is_err() {
        return "null".to_string();
    }
    // The formatter writes only `str` fragments and ASCII escapes.
    String::from_utf8(bytes).unwrap_or_else(|_| "null".to_string())
}

/// A formatter that delegates layout to `F` and escapes unsafe characters.
struct Escaping<F>(F);

impl<F: Formatter> Formatter for Escaping<F> {
    fn write_string_fragment<W: ?Sized + io::Write>(
        &mut self,
        writer: &mut W,
        fragment: &str,
    ) -> io::Result<()> {
        let mut rest = fragment;
        while let Some((at, c)) = rest.char_indices().find(|&(_, c)| is_unsafe(c)) {
            writer.write_all(&rest.as_bytes()[..at])?;
            // JSON escapes UTF-16 units: a tag character (U+E0000–U+E007F)
            // is two, a surrogate pair; the others one.
            for unit in c.encode_utf16(&mut [0; 2]) {
                write!(writer, "\\u{:04x}", unit)?;
            }
            rest = &rest[at + c.len_utf8()..];
        }
        writer.write_all(rest.as_bytes())
    }

    fn begin_array<W: ?Sized + io::Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.0.begin_array(w)
    }
    fn end_array<W: ?Sized + io::Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.0.end_array(w)
    }
    fn begin_array_value<W: ?Sized + io::Write>(
        &mut self,
        w: &mut W,
        first: bool,
    ) -> io::Result<()> {
        self.0.begin_array_value(w, first)
    }
    fn end_array_value<W: ?Sized + io::Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.0.end_array_value(w)
    }
    fn begin_object<W: ?Sized + io::Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.0.begin_object(w)
    }
    fn end_object<W: ?Sized + io::Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.0.end_object(w)
    }
    fn begin_object_key<W: ?Sized + io::Write>(
        &mut self,
        w: &mut W,
        first: bool,
    ) -> io::Result<()> {
        self.0.begin_object_key(w, first)
    }
    fn begin_object_value<W: ?Sized + io::Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.0.begin_object_value(w)
    }
    fn end_object_value<W: ?Sized + io::Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.0.end_object_value(w)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unsafe_characters_become_escapes_that_read_back() {
        let value = serde_json::json!({"name": "a\u{202e}b\u{1b}[2J\u{85}\u{7f}é\u{200b}\u{e0041}", "n": [1, 2]});
        for text in [pretty(&value), compact(&value)] {
            assert!(!text.chars().any(is_unsafe_but_newline), "{text:?}");
            assert!(text.contains("\\u202e") && text.contains("é"), "{text}");
            let back: serde_json::Value = serde_json::from_str(&text).unwrap();
            assert_eq!(back, value);
        }
        assert_eq!(
            pretty(&value),
            serde_json::to_string_pretty(&value)
                .unwrap()
                .replace('\u{202e}', "\\u202e")
                .replace('\u{85}', "\\u0085")
                .replace('\u{7f}', "\\u007f")
                .replace('\u{200b}', "\\u200b")
                .replace('\u{e0041}', "\\udb40\\udc41"),
            "the layout is serde_json's own"
        );
    }

    fn is_unsafe_but_newline(c: char) -> bool {
        is_unsafe(c) && c != '\n'
    }
}
