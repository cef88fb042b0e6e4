//! Units of measurement for number answers: a small table of the units a course on
//! pendulums and springs uses, and a reader for products and quotients of them
//! (`m/s^2`, `N/m`, `km/h`, `kg·m/s²`, `rad/s`, `1/s`, `miles per hour`).
//!
//! Why a table of our own rather than a crate: the well-kept Rust unit crates (`uom`,
//! `dimensioned`) check dimensions at compile time, on types, and do not read a unit
//! typed at run time; the ones that do read text are either GPL and bind a C library
//! (`gnu-units`), carry a whole units database and its language (`rink-core`, several
//! megabytes, more than we want a student's `5,059 s` to pass through), or are young and
//! little used. The units here are about forty, each factor is the exact definition (1 ft
//! = 0.3048 m, 1 mi = 1609.344 m, 1° = π/180 rad), and the table is tested unit by unit.
//!
//! Angles are a dimension of their own here (SI calls the radian dimensionless), so that
//! an angular frequency in rad/s is not silently taken for a frequency in Hz: a student
//! who gives ω when f is asked is told so. Hz is 1/s (cycles per second).

use std::fmt;

/// Exponents of length, mass, time and angle.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default, serde::Serialize)]
pub struct Dimension {
    /// Length (m).
    pub length: i8,
    /// Mass (kg).
    pub mass: i8,
    /// Time (s).
    pub time: i8,
    /// Angle (rad).
    pub angle: i8,
}

const fn dim(length: i8, mass: i8, time: i8, angle: i8) -> Dimension {
    Dimension {
        length,
        mass,
        time,
        angle,
    }
}

impl Dimension {
    /// A pure number.
    pub const NONE: Dimension = dim(0, 0, 0, 0);

    fn times(self, other: Dimension, power: i8) -> Dimension {
        Dimension {
            length: self
                .length
                .saturating_add(other.length.saturating_mul(power)),
            mass: self.mass.saturating_add(other.mass.saturating_mul(power)),
            time: self.time.saturating_add(other.time.saturating_mul(power)),
            angle: self.angle.saturating_add(other.angle.saturating_mul(power)),
        }
    }

    /// What a quantity of this dimension is called, for feedback ("a time", "a speed"),
    /// when it has a common name.
    pub fn name(self) -> Option<&'static str> {
        Some(match (self.length, self.mass, self.time, self.angle) {
            (0, 0, 0, 0) => "a pure number",
            (0, 0, 1, 0) => "a time",
            (1, 0, 0, 0) => "a length",
            (0, 1, 0, 0) => "a mass",
            (1, 0, -1, 0) => "a speed",
            (1, 0, -2, 0) => "an acceleration",
            (1, 1, -2, 0) => "a force",
            (0, 1, -2, 0) => "a spring constant (force per length)",
            (0, 1, -1, 0) => "a damping coefficient (force per speed)",
            (0, 0, -1, 0) => "a frequency",
            (0, 0, -1, 1) => "an angular frequency",
            (0, 0, 0, 1) => "an angle",
            (2, 1, -2, 0) => "an energy",
            _ => return None,
        })
    }
}

/// A unit: its size in SI units (radians for angles) and its dimension.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Unit {
    /// How many SI units one of it is (1 min = 60 s).
    pub factor: f64,
    /// Its dimension.
    pub dimension: Dimension,
}

/// Why a unit does not read.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum UnitError {
    /// Nothing to read.
    Empty,
    /// A word that is not a unit.
    Unknown {
        /// The word.
        word: String,
        /// A known unit it may be a typo of.
        suggestion: Option<&'static str>,
    },
    /// A sign or character that has no place in a unit.
    Unexpected {
        /// The character.
        found: char,
    },
}

impl fmt::Display for UnitError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            UnitError::Empty => f.write_str("no unit was given"),
            UnitError::Unknown { word, suggestion } => {
                write!(f, "`{word}` is not a known unit")?;
                if let Some(s) = suggestion {
                    write!(f, " (did you mean `{s}`?)")?;
                }
                write!(f, "; the units are {}", known_units())
            }
            UnitError::Unexpected { found } => write!(
                f,
                "`{found}` has no place in a unit; write units like m/s^2, N/m, km/h or rad/s"
            ),
        }
    }
}

/// The units by name: (names, factor to SI, dimension). Factors are exact definitions.
const UNITS: &[(&[&str], f64, Dimension)] = &[
    // Time.
    (
        &["s", "sec", "secs", "second", "seconds"],
        1.0,
        dim(0, 0, 1, 0),
    ),
    (
        &["ms", "millisecond", "milliseconds"],
        1e-3,
        dim(0, 0, 1, 0),
    ),
    (&["min", "mins", "minute", "minutes"], 60.0, dim(0, 0, 1, 0)),
    (
        &["h", "hr", "hrs", "hour", "hours"],
        3600.0,
        dim(0, 0, 1, 0),
    ),
    (&["day", "days"], 86400.0, dim(0, 0, 1, 0)),
    // Length.
    (
        &["m", "meter", "meters", "metre", "metres"],
        1.0,
        dim(1, 0, 0, 0),
    ),
    (
        &[
            "cm",
            "centimeter",
            "centimeters",
            "centimetre",
            "centimetres",
        ],
        0.01,
        dim(1, 0, 0, 0),
    ),
    (
        &[
            "mm",
            "millimeter",
            "millimeters",
            "millimetre",
            "millimetres",
        ],
        1e-3,
        dim(1, 0, 0, 0),
    ),
    (
        &["km", "kilometer", "kilometers", "kilometre", "kilometres"],
        1e3,
        dim(1, 0, 0, 0),
    ),
    (&["ft", "foot", "feet"], 0.3048, dim(1, 0, 0, 0)),
    (&["in", "inch", "inches"], 0.0254, dim(1, 0, 0, 0)),
    (&["mi", "mile", "miles"], 1609.344, dim(1, 0, 0, 0)),
    // Mass.
    (&["kg", "kilogram", "kilograms"], 1.0, dim(0, 1, 0, 0)),
    (&["g", "gram", "grams"], 1e-3, dim(0, 1, 0, 0)),
    // Force.
    (&["N", "newton", "newtons"], 1.0, dim(1, 1, -2, 0)),
    // Frequency: cycles per second.
    (&["Hz", "hz", "hertz"], 1.0, dim(0, 0, -1, 0)),
    // Speed, as one word.
    (&["mph"], 1609.344 / 3600.0, dim(1, 0, -1, 0)),
    (&["kph"], 1e3 / 3600.0, dim(1, 0, -1, 0)),
    // Angle.
    (&["rad", "rads", "radian", "radians"], 1.0, dim(0, 0, 0, 1)),
    (
        &["deg", "degs", "degree", "degrees", "°"],
        std::f64::consts::PI / 180.0,
        dim(0, 0, 0, 1),
    ),
    (
        &[
            "rev",
            "revs",
            "revolution",
            "revolutions",
            "cycle",
            "cycles",
        ],
        std::f64::consts::TAU,
        dim(0, 0, 0, 1),
    ),
];

fn lookup(word: &str) -> Option<Unit> {
    UNITS
        .iter()
        .find(|(names, _, _)| names.contains(&word))
        .map(|&(_, factor, dimension)| Unit { factor, dimension })
        .or_else(|| {
            // Words may be capitalised (`Seconds`); symbols keep their case (N, Hz).
            let lower = word.to_lowercase();
            UNITS
                .iter()
                .find(|(names, _, _)| names.len() > 1 && names[1..].contains(&lower.as_str()))
                .map(|&(_, factor, dimension)| Unit { factor, dimension })
        })
}

/// The units' main names, for messages.
pub fn known_units() -> String {
    UNITS
        .iter()
        .map(|(names, _, _)| names[0])
        .collect::<Vec<_>>()
        .join(", ")
}

fn suggestion(word: &str) -> Option<&'static str> {
    let lower = word.to_lowercase();
    let mut best: Option<(usize, &'static str)> = None;
    for (names, _, _) in UNITS {
        for name in names.iter() {
            let d = distance(&lower, name);
            let limit = if name.chars().count() <= 3 { 1 } else { 2 };
            if d <= limit && best.is_none_or(|(b, _)| d < b) {
                best = Some((d, names[0]));
            }
        }
    }
    best.map(|(_, n)| n)
}

/// Levenshtein distance (units are short; a table of our own keeps this module free of
/// the parser's internals).
fn distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    if a.len() > 32 || b.len() > 32 {
        return usize::MAX;
    }
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.iter().enumerate() {
        let mut previous = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let substitution = previous + usize::from(ca != cb);
            previous = row[j + 1];
            row[j + 1] = substitution.min(row[j] + 1).min(previous + 1);
        }
    }
    row[b.len()]
}

impl Unit {
    /// Reads a unit: names from the table joined by `*`, `·`, `⋅` or a space, divided by
    /// `/` or the word `per`, each with an optional power (`^2`, `^-1`, `²`, `⁻¹`); `1/s`
    /// is a frequency.
    pub fn parse(text: &str) -> Result<Unit, UnitError> {
        let mut unit = Unit {
            factor: 1.0,
            dimension: Dimension::NONE,
        };
        let mut chars = text.trim().chars().peekable();
        let mut dividing = false;
        let mut any = false;
        while let Some(&c) = chars.peek() {
            if c.is_whitespace() || matches!(c, '*' | '·' | '⋅' | '×') {
                chars.next();
                continue;
            }
            if c == '/' {
                chars.next();
                dividing = true;
                continue;
            }
            // A factor: a word (letters or °), or the number 1 (as in 1/s).
            let mut word = String::new();
            if c == '°' {
                word.push(c);
                chars.next();
            } else if c == '1' {
                chars.next();
                any = true;
                continue;
            } else if c.is_alphabetic() {
                while let Some(&d) = chars.peek() {
                    if d.is_alphabetic() {
                        word.push(d);
                        chars.next();
                    } else {
                        break;
                    }
                }
            } else {
                return Err(UnitError::Unexpected { found: c });
            }
            if word == "per" {
                dividing = true;
                continue;
            }
            let atom = lookup(&word).ok_or_else(|| UnitError::Unknown {
                suggestion: suggestion(&word),
                word: word.clone(),
            })?;
            let power = power(&mut chars)?;
            let power = if dividing { -power } else { power };
            unit.factor *= atom.factor.powi(i32::from(power));
            unit.dimension = unit.dimension.times(atom.dimension, power);
            any = true;
        }
        if !any {
            return Err(UnitError::Empty);
        }
        Ok(unit)
    }

    /// `value` of this unit in `other`, when the dimensions agree.
    pub fn convert(&self, value: f64, other: &Unit) -> Option<f64> {
        (self.dimension == other.dimension).then(|| value * self.factor / other.factor)
    }
}

/// An optional power after a unit name: `^2`, `^-1`, `^(-1)`, `**2`, `²`, `⁻¹`.
fn power(chars: &mut std::iter::Peekable<std::str::Chars<'_>>) -> Result<i8, UnitError> {
    let mut text = String::new();
    match chars.peek() {
        Some('^') => {
            chars.next();
        }
        Some('*') => {
            // `**2` is a power; a single `*` is a product, left for the caller.
            let mut ahead = chars.clone();
            ahead.next();
            if ahead.peek() != Some(&'*') {
                return Ok(1);
            }
            chars.next();
            chars.next();
        }
        Some(c) if superscript(*c).is_some() => {
            while let Some(&c) = chars.peek() {
                match superscript(c) {
                    Some(d) => {
                        text.push(d);
                        chars.next();
                    }
                    None => break,
                }
            }
            return text
                .parse()
                .map_err(|_| UnitError::Unexpected { found: '^' });
        }
        _ => return Ok(1),
    }
    let bracket = chars.peek() == Some(&'(');
    if bracket {
        chars.next();
    }
    if matches!(chars.peek(), Some('-' | '−')) {
        chars.next();
        text.push('-');
    }
    while let Some(&c) = chars.peek() {
        if c.is_ascii_digit() {
            text.push(c);
            chars.next();
        } else {
            break;
        }
    }
    if bracket && chars.next() != Some(')') {
        return Err(UnitError::Unexpected { found: '(' });
    }
    text.parse()
        .ok()
        .filter(|p: &i8| p.abs() <= 4)
        .ok_or(UnitError::Unexpected { found: '^' })
}

fn superscript(c: char) -> Option<char> {
    Some(match c {
        '⁰' => '0',
        '¹' => '1',
        '²' => '2',
        '³' => '3',
        '⁴' => '4',
        '⁻' => '-',
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[track_caller]
    fn close(a: f64, b: f64) {
        assert!((a - b).abs() <= 1e-12 * b.abs().max(1.0), "{a} vs {b}");
    }

    #[test]
    fn units_convert() {
        let min = Unit::parse("min").unwrap();
        close(
            Unit::parse("s").unwrap().convert(5059.0, &min).unwrap(),
            5059.0 / 60.0,
        );
        let mph = Unit::parse("mi/h").unwrap();
        close(
            Unit::parse("m/s").unwrap().convert(1.0, &mph).unwrap(),
            3600.0 / 1609.344,
        );
        close(Unit::parse("mph").unwrap().convert(1.0, &mph).unwrap(), 1.0);
        close(Unit::parse("miles per hour").unwrap().factor, mph.factor);
        let g = Unit::parse("m/s^2").unwrap();
        close(
            Unit::parse("ft/s²").unwrap().convert(32.0, &g).unwrap(),
            9.7536,
        );
        close(Unit::parse("ft s^-2").unwrap().factor, 0.3048);
        assert_eq!(
            Unit::parse("N/m").unwrap().dimension.name(),
            Some("a spring constant (force per length)")
        );
        assert_eq!(
            Unit::parse("kg/s^2").unwrap().dimension,
            Unit::parse("N/m").unwrap().dimension
        );
        assert_eq!(
            Unit::parse("1/s").unwrap().dimension,
            Unit::parse("Hz").unwrap().dimension
        );
        assert_ne!(
            Unit::parse("rad/s").unwrap().dimension,
            Unit::parse("Hz").unwrap().dimension
        );
        close(
            Unit::parse("°")
                .unwrap()
                .convert(180.0, &Unit::parse("rad").unwrap())
                .unwrap(),
            std::f64::consts::PI,
        );
        close(Unit::parse("Seconds").unwrap().factor, 1.0);
        assert!(matches!(
            Unit::parse("parsec"),
            Err(UnitError::Unknown { .. })
        ));
        assert!(matches!(
            Unit::parse("secnds"),
            Err(UnitError::Unknown {
                suggestion: Some("s"),
                ..
            })
        ));
        assert!(matches!(Unit::parse(""), Err(UnitError::Empty)));
        assert!(matches!(
            Unit::parse("m/s^"),
            Err(UnitError::Unexpected { .. })
        ));
        assert!(matches!(
            Unit::parse("m$"),
            Err(UnitError::Unexpected { found: '$' })
        ));
    }
}
