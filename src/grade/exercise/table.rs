//! One TOML table being read, and the checks on ids, symbols and typos it applies.

/// The one "did you mean" of the program (see [`crate::suggest`]).
pub(super) use crate::suggest::did_you_mean as suggest;
use std::collections::BTreeMap;

use toml::Spanned;

use super::raw::{Ctx, Raw};
use super::validate::PART_COMMON_KEYS;
use super::{ExerciseError, Kind, Scope};

/// Symbol names and their sampling ranges `[lo, hi]`.
pub(super) type Ranges = BTreeMap<String, (f64, f64)>;

/// One TOML table being read: keys are taken out as they are used, and the line of each
/// taken key is remembered.
pub(super) struct Table<'a> {
    pub(super) ctx: &'a Ctx<'a>,
    pub(super) scope: Scope,
    pub(super) line: usize,
    pub(super) entries: Vec<(Spanned<String>, Spanned<Raw>)>,
    pub(super) lines: BTreeMap<String, usize>,
}

impl<'a> Table<'a> {
    pub(super) fn new(
        ctx: &'a Ctx<'a>,
        scope: Scope,
        line: usize,
        entries: Vec<(Spanned<String>, Spanned<Raw>)>,
    ) -> Self {
        Table {
            ctx,
            scope,
            line,
            entries,
            lines: BTreeMap::new(),
        }
    }

    pub(super) fn line_of(&self, key: &str) -> usize {
        self.lines.get(key).copied().unwrap_or(self.line)
    }

    /// Rejects, in document order, any key not in `allowed`: keys in `elsewhere` are known
    /// to other kinds of part and get [`ExerciseError::KeyNotForKind`]; the rest are
    /// unknown, with a suggestion drawn from the keys of `kind` when it is known.
    pub(super) fn check_keys(
        &self,
        allowed: &[&str],
        elsewhere: &[&str],
        kind: Option<Kind>,
    ) -> Result<(), ExerciseError> {
        for (key, _) in &self.entries {
            let name = key.get_ref().as_str();
            if allowed.contains(&name) {
                continue;
            }
            let line = self.ctx.line(key.span());
            if let (true, Some(kind)) = (elsewhere.contains(&name), kind) {
                return Err(ExerciseError::KeyNotForKind {
                    file: self.ctx.file.to_string(),
                    line,
                    scope: self.scope.clone(),
                    key: name.to_string(),
                    kind,
                });
            }
            let candidates: Vec<&str> = match kind {
                Some(kind) => PART_COMMON_KEYS
                    .iter()
                    .chain(kind.keys())
                    .copied()
                    .collect(),
                None => allowed.to_vec(),
            };
            let suggestion = suggest(name, &candidates)
                .or_else(|| suggest(name, allowed))
                .map(str::to_string);
            return Err(ExerciseError::UnknownKey {
                file: self.ctx.file.to_string(),
                line,
                scope: self.scope.clone(),
                key: name.to_string(),
                suggestion,
                known: candidates.iter().map(|s| s.to_string()).collect(),
            });
        }
        Ok(())
    }

    /// Removes `key` and returns the line of the key and its value.
    pub(super) fn take(&mut self, key: &str) -> Option<(usize, Spanned<Raw>)> {
        let position = self.entries.iter().position(|(k, _)| k.get_ref() == key)?;
        let (k, value) = self.entries.remove(position);
        let line = self.ctx.line(k.span());
        self.lines.insert(key.to_string(), line);
        Some((line, value))
    }

    pub(super) fn conflict(&self, key: &str, other: &str, why: &'static str) -> ExerciseError {
        ExerciseError::ConflictingKeys {
            file: self.ctx.file.to_string(),
            line: self.line_of(key),
            scope: self.scope.clone(),
            key: key.to_string(),
            other: other.to_string(),
            why,
        }
    }

    pub(super) fn string(&mut self, key: &str) -> Result<Option<(String, usize)>, ExerciseError> {
        let Some((_, node)) = self.take(key) else {
            return Ok(None);
        };
        let line = self.ctx.line(node.span());
        match node.into_inner() {
            Raw::Str(s) => Ok(Some((s, line))),
            other => Err(self
                .ctx
                .wrong_type(self.scope.clone(), line, key, "a string", &other)),
        }
    }

    pub(super) fn required_string(
        &mut self,
        key: &str,
        why: &'static str,
    ) -> Result<(String, usize), ExerciseError> {
        match self.string(key)? {
            None => Err(self.ctx.missing(self.scope.clone(), self.line, key, why)),
            Some((s, line)) if s.trim().is_empty() => {
                Err(self.ctx.empty(self.scope.clone(), line, key, why))
            }
            Some(found) => Ok(found),
        }
    }

    /// A string holding an expression: must not be blank.
    pub(super) fn expression(&mut self, key: &str) -> Result<Option<String>, ExerciseError> {
        let Some((_, node)) = self.take(key) else {
            return Ok(None);
        };
        let line = self.ctx.line(node.span());
        match node.into_inner() {
            Raw::Str(s) if s.trim().is_empty() => Err(self.ctx.empty(
                self.scope.clone(),
                line,
                key,
                "write an expression, e.g. \"10\" or \"exp(-t)*cos(2*t)\"",
            )),
            Raw::Str(s) => Ok(Some(s)),
            other => Err(self.ctx.wrong_type(
                self.scope.clone(),
                line,
                key,
                "a string holding an expression (quote it: \"10\")",
                &other,
            )),
        }
    }

    pub(super) fn required_expression(
        &mut self,
        key: &str,
        why: &'static str,
    ) -> Result<String, ExerciseError> {
        self.expression(key)?
            .ok_or_else(|| self.ctx.missing(self.scope.clone(), self.line, key, why))
    }

    pub(super) fn number(&mut self, key: &str) -> Result<Option<(f64, usize)>, ExerciseError> {
        let Some((_, node)) = self.take(key) else {
            return Ok(None);
        };
        let line = self.ctx.line(node.span());
        match node.get_ref().as_f64() {
            Some(x) => Ok(Some((x, line))),
            None => {
                Err(self
                    .ctx
                    .wrong_type(self.scope.clone(), line, key, "a number", node.get_ref()))
            }
        }
    }

    pub(super) fn boolean(&mut self, key: &str) -> Result<Option<bool>, ExerciseError> {
        let Some((_, node)) = self.take(key) else {
            return Ok(None);
        };
        let line = self.ctx.line(node.span());
        match node.get_ref() {
            Raw::Bool(b) => Ok(Some(*b)),
            other => Err(self.ctx.wrong_type(
                self.scope.clone(),
                line,
                key,
                "a boolean (true or false)",
                other,
            )),
        }
    }

    pub(super) fn until(&mut self) -> Result<Option<f64>, ExerciseError> {
        match self.number("until")? {
            Some((value, line)) if !value.is_finite() || value <= 0.0 => {
                Err(ExerciseError::BadUntil {
                    file: self.ctx.file.to_string(),
                    line,
                    scope: self.scope.clone(),
                    key: "until".to_string(),
                    value,
                })
            }
            other => Ok(other.map(|(value, _)| value)),
        }
    }

    pub(super) fn number_list(&mut self, key: &str) -> Result<Option<Vec<f64>>, ExerciseError> {
        let Some((_, node)) = self.take(key) else {
            return Ok(None);
        };
        let line = self.ctx.line(node.span());
        let Raw::Array(items) = node.get_ref() else {
            return Err(self.ctx.wrong_type(
                self.scope.clone(),
                line,
                key,
                "an array of numbers",
                node.get_ref(),
            ));
        };
        let mut values = Vec::with_capacity(items.len());
        for item in items {
            let item_line = self.ctx.line(item.span());
            let Some(value) = item.get_ref().as_f64() else {
                return Err(self.ctx.wrong_type(
                    self.scope.clone(),
                    item_line,
                    key,
                    "an array of numbers",
                    item.get_ref(),
                ));
            };
            if !value.is_finite() {
                return Err(ExerciseError::NonFiniteValue {
                    file: self.ctx.file.to_string(),
                    line: item_line,
                    scope: self.scope.clone(),
                    key: key.to_string(),
                    value,
                });
            }
            values.push(value);
        }
        Ok(Some(values))
    }

    /// A table whose entries each pass through `entry`, keyed by valid symbol names.
    pub(super) fn symbol_table<T>(
        &mut self,
        key: &str,
        reserved: &[&str],
        expected: &'static str,
        mut entry: impl FnMut(&Self, String, usize, &Raw) -> Result<T, ExerciseError>,
    ) -> Result<Option<BTreeMap<String, T>>, ExerciseError> {
        let Some((_, node)) = self.take(key) else {
            return Ok(None);
        };
        let line = self.ctx.line(node.span());
        let Raw::Table(entries) = node.get_ref() else {
            return Err(self.ctx.wrong_type(
                self.scope.clone(),
                line,
                key,
                expected,
                node.get_ref(),
            ));
        };
        let mut map = BTreeMap::new();
        for (name, value) in entries {
            let dotted = format!("{key}.{}", name.get_ref());
            let name_line = self.ctx.line(name.span());
            if let Some(why) = symbol_problem(name.get_ref(), reserved) {
                return Err(ExerciseError::BadName {
                    file: self.ctx.file.to_string(),
                    line: name_line,
                    scope: self.scope.clone(),
                    key: dotted,
                    name: name.get_ref().clone(),
                    why,
                });
            }
            let value_line = self.ctx.line(value.span());
            let item = entry(self, dotted, value_line, value.get_ref())?;
            map.insert(name.get_ref().clone(), item);
        }
        Ok(Some(map))
    }

    pub(super) fn expression_map(
        &mut self,
        key: &str,
        reserved: &[&str],
    ) -> Result<Option<BTreeMap<String, String>>, ExerciseError> {
        self.symbol_table(
            key,
            reserved,
            "a table of expressions, e.g. { m = \"5\", k = \"10\" }",
            |table, dotted, line, value| match value {
                Raw::Str(s) if s.trim().is_empty() => Err(table.ctx.empty(
                    table.scope.clone(),
                    line,
                    &dotted,
                    "give the symbol's value as an expression, e.g. \"5\"",
                )),
                Raw::Str(s) => Ok(s.clone()),
                other => Err(table.ctx.wrong_type(
                    table.scope.clone(),
                    line,
                    &dotted,
                    "a string holding an expression (quote it: \"5\")",
                    other,
                )),
            },
        )
    }

    pub(super) fn ranges(
        &mut self,
        key: &str,
        reserved: &[&str],
    ) -> Result<Option<Ranges>, ExerciseError> {
        self.symbol_table(
            key,
            reserved,
            "a table of ranges, e.g. { m = [1, 10] }",
            |table, dotted, line, value| {
                let ends = match value {
                    Raw::Array(items) if items.len() == 2 => {
                        items[0].get_ref().as_f64().zip(items[1].get_ref().as_f64())
                    }
                    _ => None,
                };
                let Some((lo, hi)) = ends else {
                    let found = match value {
                        Raw::Array(_) => "an array that is not two numbers",
                        other => other.type_name(),
                    };
                    return Err(ExerciseError::WrongType {
                        file: table.ctx.file.to_string(),
                        line,
                        scope: table.scope.clone(),
                        key: dotted,
                        expected: "a range [lo, hi] of two numbers",
                        found,
                    });
                };
                if !lo.is_finite() || !hi.is_finite() || lo > hi {
                    return Err(ExerciseError::BadRange {
                        file: table.ctx.file.to_string(),
                        line,
                        scope: table.scope.clone(),
                        key: dotted,
                        lo,
                        hi,
                    });
                }
                Ok((lo, hi))
            },
        )
    }

    /// The table's `id`: required, a non-empty run of letters, digits, `-`, `_`, `.`.
    pub(super) fn id(&mut self, table_line: usize) -> Result<(String, usize), ExerciseError> {
        let why = match self.scope {
            Scope::Exercise => "every exercise needs an `id`, which submissions name",
            _ => "every part needs an `id`, unique within the exercise",
        };
        let Some((id, _)) = self.string("id")? else {
            return Err(self.ctx.missing(self.scope.clone(), table_line, "id", why));
        };
        let line = self.line_of("id");
        if !is_id(&id) {
            return Err(ExerciseError::BadId {
                file: self.ctx.file.to_string(),
                line,
                scope: self.scope.clone(),
                key: "id".to_string(),
                id,
            });
        }
        Ok((id, line))
    }

    pub(super) fn kind(&mut self) -> Result<Kind, ExerciseError> {
        let Some((name, line)) = self.string("kind")? else {
            return Err(self.ctx.missing(
                self.scope.clone(),
                self.line,
                "kind",
                "every part needs a `kind`: function, formula, number, regime, general, roots or equation",
            ));
        };
        Kind::from_name(&name).ok_or_else(|| {
            let names = Kind::ALL.map(Kind::name);
            ExerciseError::UnknownKind {
                file: self.ctx.file.to_string(),
                line,
                scope: self.scope.clone(),
                key: "kind".to_string(),
                suggestion: suggest(&name, &names).map(str::to_string),
                kind: name,
            }
        })
    }
}

pub(super) fn is_id(s: &str) -> bool {
    let mut chars = s.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_alphanumeric())
        && chars.all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.'))
}

/// Why `name` cannot be a symbol, if it cannot: symbols are ASCII identifiers, and the
/// `reserved` ones already mean something.
pub(super) fn symbol_problem(name: &str, reserved: &[&str]) -> Option<&'static str> {
    let mut chars = name.chars();
    let identifier = matches!(chars.next(), Some(c) if c.is_ascii_alphabetic())
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_');
    if !identifier {
        Some("is not a name: use a letter followed by letters, digits or `_`")
    } else if reserved.contains(&name) {
        Some("is reserved here: `t` is time and `x` the unknown function")
    } else if matches!(name, "e" | "E" | "pi") {
        // A symbol of that name would silently replace the constant in every
        // answer and formula of the exercise (`e^(-t)` would read the symbol).
        Some("is a constant in answers (`e` is Euler's number, `pi` is π): choose another name")
    } else if matches!(name, "i" | "j") {
        Some("is the imaginary unit in answers (roots such as `-1 + 2i`): choose another name")
    } else if crate::symbolic::expr::Function::from_name(name).is_some() {
        Some("is the name of a function in answers: choose another name")
    } else {
        None
    }
}
