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
//!
//! Cycles are counted. A unit that names them (`rev/s`, `cycles/s`, `cps`, `rpm`,
//! `oscillations per second`) is a frequency, 1 cycle/s = 1 Hz; and because it says what
//! it counts, it also converts to an angular frequency, 1 rev/s = 2π rad/s
//! ([`Unit::convert`]). Hz and rad/s do not convert into each other: SI's Hz is 1/s and
//! leaves the cycle unsaid, which is exactly the f-for-ω slip the feedback names. A
//! number of cycles alone (`0.5 rev`) is an angle, 2π rad each.
//!
//! The degree sign is the degree unit in every spelling students type: `°` (U+00B0),
//! the ordinal `º` (U+00BA, next to it on Spanish and Portuguese keyboards) and the ring
//! `˚` (U+02DA) ([`is_degree_sign`]).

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
    /// The power of the named cycles (rev, cycle, oscillation) its angle is made of: 1
    /// for `rev/s` and `rpm`, 0 for `rad/s` and `Hz`. A unit with cycles also reads
    /// with each cycle counted as the number 1 ([`Unit::counted`]).
    pub cycles: i8,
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

/// The units by name: (names, factor to SI, dimension, named cycles). Factors are exact
/// definitions. The first name is the one messages list.
const UNITS: &[(&[&str], f64, Dimension, i8)] = &[
    // Time.
    (
        &["s", "sec", "secs", "second", "seconds"],
        1.0,
        dim(0, 0, 1, 0),
        0,
    ),
    (
        &["ms", "millisecond", "milliseconds"],
        1e-3,
        dim(0, 0, 1, 0),
        0,
    ),
    // The micro sign (U+00B5), the Greek mu (U+03BC) and the ASCII stand-in `u`.
    (
        &["µs", "μs", "us", "microsecond", "microseconds"],
        1e-6,
        dim(0, 0, 1, 0),
        0,
    ),
    (
        &["min", "mins", "minute", "minutes"],
        60.0,
        dim(0, 0, 1, 0),
        0,
    ),
    (
        &["h", "hr", "hrs", "hour", "hours"],
        3600.0,
        dim(0, 0, 1, 0),
        0,
    ),
    (&["day", "days"], 86400.0, dim(0, 0, 1, 0), 0),
    // Length.
    (
        &["m", "meter", "meters", "metre", "metres"],
        1.0,
        dim(1, 0, 0, 0),
        0,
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
        0,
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
        0,
    ),
    (
        &["km", "kilometer", "kilometers", "kilometre", "kilometres"],
        1e3,
        dim(1, 0, 0, 0),
        0,
    ),
    (&["ft", "foot", "feet"], 0.3048, dim(1, 0, 0, 0), 0),
    (&["in", "inch", "inches"], 0.0254, dim(1, 0, 0, 0), 0),
    (&["mi", "mile", "miles"], 1609.344, dim(1, 0, 0, 0), 0),
    // Mass.
    (&["kg", "kilogram", "kilograms"], 1.0, dim(0, 1, 0, 0), 0),
    (&["g", "gram", "grams"], 1e-3, dim(0, 1, 0, 0), 0),
    // Force.
    (&["N", "newton", "newtons"], 1.0, dim(1, 1, -2, 0), 0),
    // Frequency: cycles per second. Hz is 1/s; the units below it name their cycles
    // (an angle of 2π each), which makes them frequencies and angular frequencies both.
    (&["Hz", "hz", "hertz"], 1.0, dim(0, 0, -1, 0), 0),
    (
        &["rpm", "RPM"],
        std::f64::consts::TAU / 60.0,
        dim(0, 0, -1, 1),
        1,
    ),
    (&["rps", "RPS"], std::f64::consts::TAU, dim(0, 0, -1, 1), 1),
    (&["cps", "CPS"], std::f64::consts::TAU, dim(0, 0, -1, 1), 1),
    // Speed, as one word.
    (&["mph"], 1609.344 / 3600.0, dim(1, 0, -1, 0), 0),
    (&["kph"], 1e3 / 3600.0, dim(1, 0, -1, 0), 0),
    // Angle.
    (
        &["rad", "rads", "radian", "radians"],
        1.0,
        dim(0, 0, 0, 1),
        0,
    ),
    (
        &["deg", "degs", "degree", "degrees", "°", "º", "˚"],
        std::f64::consts::PI / 180.0,
        dim(0, 0, 0, 1),
        0,
    ),
    (
        &[
            "rev",
            "revs",
            "revolution",
            "revolutions",
            "cycle",
            "cycles",
            "oscillation",
            "oscillations",
        ],
        std::f64::consts::TAU,
        dim(0, 0, 0, 1),
        1,
    ),
];

/// Whether `c` is a degree sign as students type it: `°`, or its look-alikes `º` (the
/// masculine ordinal) and `˚` (the ring above).
pub fn is_degree_sign(c: char) -> bool {
    matches!(c, '°' | 'º' | '˚')
}

/// A number with its unit as written: `5 s`, `5 rad/s`, and `5°` (a degree sign goes
/// right after the number, as it is typed).
pub fn with_unit(number: &str, unit: &str) -> String {
    if unit.starts_with(is_degree_sign) {
        format!("{number}{unit}")
    } else {
        format!("{number} {unit}")
    }
}

fn lookup(word: &str) -> Option<Unit> {
    let unit = |&(_, factor, dimension, cycles): &(&[&str], f64, Dimension, i8)| Unit {
        factor,
        dimension,
        cycles,
    };
    UNITS
        .iter()
        .find(|(names, _, _, _)| names.contains(&word))
        .map(unit)
        .or_else(|| {
            // Words may be capitalised (`Seconds`); symbols keep their case (N, Hz).
            let lower = word.to_lowercase();
            UNITS
                .iter()
                .find(|(names, _, _, _)| names.len() > 1 && names[1..].contains(&lower.as_str()))
                .map(unit)
        })
}

/// The units' main names, for messages.
pub fn known_units() -> String {
    UNITS
        .iter()
        .map(|(names, _, _, _)| names[0])
        .collect::<Vec<_>>()
        .join(", ")
}

/// The main names of the table's units of `dimension` (as [`Unit::shown_dimension`]
/// names it: `rpm` is a frequency), for feedback on an unknown unit: `s, ms, µs, min,
/// h, day` for a time. Empty for a dimension the table has no single unit of (an
/// acceleration: its units are quotients such as m/s^2).
pub fn units_of(dimension: Dimension) -> Vec<&'static str> {
    UNITS
        .iter()
        .filter(|&&(names, factor, dim, cycles)| {
            let atom = Unit {
                factor,
                dimension: dim,
                cycles,
            };
            !names.is_empty() && atom.shown_dimension() == dimension
        })
        .map(|(names, _, _, _)| names[0])
        .collect()
}

fn suggestion(word: &str) -> Option<&'static str> {
    let lower = word.to_lowercase();
    let mut best: Option<(usize, &'static str)> = None;
    for (names, _, _, _) in UNITS {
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
    /// No unit: the pure number 1.
    pub const ONE: Unit = Unit {
        factor: 1.0,
        dimension: Dimension::NONE,
        cycles: 0,
    };

    /// Reads a unit: names from the table joined by `*`, `·`, `⋅` or a space, divided by
    /// `/` or the word `per`, each with an optional power (`^2`, `^-1`, `²`, `⁻¹`); `1/s`
    /// is a frequency. A degree sign ([`is_degree_sign`]) is the degree.
    pub fn parse(text: &str) -> Result<Unit, UnitError> {
        let mut unit = Unit::ONE;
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
            // A factor: a word (letters or a degree sign), or the number 1 (as in 1/s).
            let mut word = String::new();
            if is_degree_sign(c) {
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
            unit.cycles = unit
                .cycles
                .saturating_add(atom.cycles.saturating_mul(power));
            any = true;
        }
        if !any {
            return Err(UnitError::Empty);
        }
        Ok(unit)
    }

    /// `value` of this unit in `other`, when the dimensions agree, or agree with the
    /// named cycles counted ([`Unit::counted`]): rev/s converts to rad/s (×2π) and to Hz
    /// (×1), while rad/s and Hz, neither of which names a cycle, do not convert into each
    /// other.
    pub fn convert(&self, value: f64, other: &Unit) -> Option<f64> {
        if self.dimension == other.dimension {
            return Some(value * self.factor / other.factor);
        }
        let (from, to) = (self.counted(), other.counted());
        (from.dimension == to.dimension).then(|| value * from.factor / to.factor)
    }

    /// This unit with each named cycle counted as the number 1 instead of an angle of 2π:
    /// rev/s is then 1 Hz, rpm 1/60 Hz, and `rev` the number 1. A unit without cycles is
    /// itself.
    pub fn counted(&self) -> Unit {
        if self.cycles == 0 {
            return *self;
        }
        Unit {
            factor: self.factor / std::f64::consts::TAU.powi(i32::from(self.cycles)),
            dimension: Dimension {
                angle: self.dimension.angle.saturating_sub(self.cycles),
                ..self.dimension
            },
            cycles: 0,
        }
    }

    /// The dimension feedback names this unit by: a unit with named cycles per time is a
    /// frequency (`rev/s`, `rpm`), a number of cycles alone is still an angle (`rev`).
    pub fn shown_dimension(&self) -> Dimension {
        let counted = self.counted().dimension;
        if counted == Dimension::NONE {
            self.dimension
        } else {
            counted
        }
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
        // Degree signs, micro seconds, cycles counted.
        let rad = Unit::parse("rad").unwrap();
        for degrees in ["°", "º", "˚", " º "] {
            close(
                Unit::parse(degrees).unwrap().convert(180.0, &rad).unwrap(),
                std::f64::consts::PI,
            );
        }
        let s = Unit::parse("s").unwrap();
        for micro in ["µs", "μs", "us", "microseconds"] {
            close(Unit::parse(micro).unwrap().convert(1e6, &s).unwrap(), 1.0);
        }
        let hz = Unit::parse("Hz").unwrap();
        let rad_s = Unit::parse("rad/s").unwrap();
        for (unit, in_hz) in [
            ("rev/s", 1.0),
            ("cycles per second", 1.0),
            ("cps", 1.0),
            ("rps", 1.0),
            ("oscillations/min", 1.0 / 60.0),
            ("rpm", 1.0 / 60.0),
            ("rev/min", 1.0 / 60.0),
        ] {
            let u = Unit::parse(unit).unwrap();
            close(u.convert(1.0, &hz).unwrap(), in_hz);
            close(
                u.convert(1.0, &rad_s).unwrap(),
                in_hz * std::f64::consts::TAU,
            );
            assert_eq!(u.shown_dimension(), hz.dimension, "{unit}");
        }
        assert_eq!(rad_s.convert(1.0, &hz), None);
        assert_eq!(hz.convert(1.0, &rad_s), None);
        assert_eq!(Unit::parse("rev").unwrap().shown_dimension(), rad.dimension);
        assert_eq!(units_of(s.dimension), ["s", "ms", "µs", "min", "h", "day"]);
        assert_eq!(units_of(hz.dimension), ["Hz", "rpm", "rps", "cps"]);
        assert!(units_of(Unit::parse("m/s^2").unwrap().dimension).is_empty());
        assert!(matches!(Unit::parse("Ms"), Err(UnitError::Unknown { .. })));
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
