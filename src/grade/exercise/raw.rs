//! Reading TOML with spans, and the file context that turns spans into lines.

use std::fmt;
use std::ops::Range;

use serde::de::{Deserialize, Deserializer, MapAccess, SeqAccess, Visitor};
use toml::Spanned;

use super::{ExerciseError, Scope};

// ---------------------------------------------------------------------------------------
// Reading TOML with spans.

/// The keys of a table with their values, in file order, with spans.
pub(super) type Entries = Vec<(Spanned<String>, Spanned<Raw>)>;

/// A TOML value with the span of every key and value, so that errors can name lines.
/// toml 0.8 fills `Spanned<T>` at any depth, keys included, which a plain `toml::Table`
/// cannot do.
#[derive(Debug)]
pub(super) enum Raw {
    Str(String),
    Int(i64),
    Float(f64),
    Bool(bool),
    Array(Vec<Spanned<Raw>>),
    Table(Entries),
}

impl Raw {
    pub(super) fn type_name(&self) -> &'static str {
        match self {
            Raw::Str(_) => "a string",
            Raw::Int(_) => "an integer",
            Raw::Float(_) => "a float",
            Raw::Bool(_) => "a boolean",
            Raw::Array(_) => "an array",
            Raw::Table(_) => "a table",
        }
    }

    pub(super) fn as_f64(&self) -> Option<f64> {
        match self {
            // Integers in exercise files are small; the conversion is exact below 2^53.
            Raw::Int(i) => Some(*i as f64),
            Raw::Float(x) => Some(*x),
            _ => None,
        }
    }
}

impl<'de> Deserialize<'de> for Raw {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct RawVisitor;

        impl<'de> Visitor<'de> for RawVisitor {
            type Value = Raw;

            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a TOML value")
            }

            fn visit_bool<E>(self, v: bool) -> Result<Raw, E> {
                Ok(Raw::Bool(v))
            }

            fn visit_i64<E>(self, v: i64) -> Result<Raw, E> {
                Ok(Raw::Int(v))
            }

            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<Raw, E> {
                i64::try_from(v)
                    .map(Raw::Int)
                    .map_err(|_| E::custom("integer out of range"))
            }

            fn visit_f64<E>(self, v: f64) -> Result<Raw, E> {
                Ok(Raw::Float(v))
            }

            fn visit_str<E>(self, v: &str) -> Result<Raw, E> {
                Ok(Raw::Str(v.to_string()))
            }

            fn visit_string<E>(self, v: String) -> Result<Raw, E> {
                Ok(Raw::Str(v))
            }

            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Raw, A::Error> {
                let mut items = Vec::new();
                while let Some(item) = seq.next_element()? {
                    items.push(item);
                }
                Ok(Raw::Array(items))
            }

            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Raw, A::Error> {
                let mut entries = Vec::new();
                while let Some(key) = map.next_key::<Spanned<String>>()? {
                    let value = map.next_value()?;
                    entries.push((key, value));
                }
                Ok(Raw::Table(entries))
            }
        }

        deserializer.deserialize_any(RawVisitor)
    }
}

/// The file being parsed: its name for messages and its text for line numbers.
pub(super) struct Ctx<'a> {
    pub(super) file: &'a str,
    pub(super) text: &'a str,
    /// The byte offset of every `\n`, in order, so that a line number is a
    /// binary search. (Counting the newlines before each key made loading
    /// quadratic: 3.8 s for 5,000 parts, 8.6 s for a 100,000-value figure.)
    newlines: Vec<usize>,
}

impl<'a> Ctx<'a> {
    /// The context of the file `file` with contents `text`.
    pub(super) fn new(file: &'a str, text: &'a str) -> Ctx<'a> {
        let newlines = text
            .bytes()
            .enumerate()
            .filter(|&(_, b)| b == b'\n')
            .map(|(i, _)| i)
            .collect();
        Ctx {
            file,
            text,
            newlines,
        }
    }

    /// The 1-based line holding byte `span.start`: one more than the number
    /// of newlines before it.
    pub(super) fn line(&self, span: Range<usize>) -> usize {
        let end = span.start.min(self.text.len());
        self.newlines.partition_point(|&at| at < end) + 1
    }

    pub(super) fn toml_error(&self, error: &toml::de::Error) -> ExerciseError {
        let span = error.span().unwrap_or(0..0);
        let line = self.line(span.clone());
        // toml 0.8 presents a date-time to serde as a map with a private marker key, which
        // `Spanned<String>` keys reject; recognise that and say what is actually wrong.
        if error.message().contains("$__toml_private_datetime") {
            return ExerciseError::Datetime {
                file: self.file.to_string(),
                line,
                key: self.key_before(span.start),
            };
        }
        ExerciseError::Toml {
            file: self.file.to_string(),
            line,
            // Some toml messages span lines; keep ours to one line, like every other error.
            message: error
                .message()
                .trim()
                .lines()
                .map(str::trim)
                .collect::<Vec<_>>()
                .join("; "),
        }
    }

    /// Best effort: the bare key written before the `=` that precedes byte `offset`.
    pub(super) fn key_before(&self, offset: usize) -> String {
        let before = self.text.get(..offset).unwrap_or("");
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        let head = before[line_start..].trim_end();
        let Some(head) = head.strip_suffix('=') else {
            return String::new();
        };
        let head = head.trim_end();
        let start = head
            .rfind(|c: char| !(c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.')))
            .map_or(0, |i| i + 1);
        head[start..].to_string()
    }

    pub(super) fn missing(
        &self,
        scope: Scope,
        line: usize,
        key: &str,
        why: &'static str,
    ) -> ExerciseError {
        ExerciseError::MissingKey {
            file: self.file.to_string(),
            line,
            scope,
            key: key.to_string(),
            why,
        }
    }

    pub(super) fn empty(
        &self,
        scope: Scope,
        line: usize,
        key: &str,
        why: &'static str,
    ) -> ExerciseError {
        ExerciseError::EmptyValue {
            file: self.file.to_string(),
            line,
            scope,
            key: key.to_string(),
            why,
        }
    }

    /// The entries of a node that must be a table (`[[part]]`, `figure`),
    /// or the wrong-type error for the top-level `key` at `line`.
    pub(super) fn table_entries(
        &self,
        node: Spanned<Raw>,
        line: usize,
        key: &str,
        expected: &'static str,
    ) -> Result<Entries, ExerciseError> {
        match node.into_inner() {
            Raw::Table(entries) => Ok(entries),
            other => Err(self.wrong_type(Scope::Exercise, line, key, expected, &other)),
        }
    }

    pub(super) fn wrong_type(
        &self,
        scope: Scope,
        line: usize,
        key: &str,
        expected: &'static str,
        found: &Raw,
    ) -> ExerciseError {
        ExerciseError::WrongType {
            file: self.file.to_string(),
            line,
            scope,
            key: key.to_string(),
            expected,
            found: found.type_name(),
        }
    }
}
