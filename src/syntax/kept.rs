//! Readings kept for texts read again and again, shared by every thread.
//!
//! The same text is read many times over: a class with per-student numbers
//! has answers that several students typed (`-1, -2`, `exp(-t)*(C1 + C2*t)`,
//! the same wrong answer) checked once per student's draw, and a homework
//! set's references read their equations and formulas once per draw. A
//! reading depends only on its text and on the [`Context`] (what is read and
//! which names are known), both in the key, so a kept reading is the reading
//! itself: verdicts do not depend on what was kept. Errors are not kept, nor
//! texts over 256 bytes, and all kept readings together stay under 32 MB;
//! past that, texts are still read, only not kept. (Until 2026-12-21 each
//! caller kept the last 8 readings of its own texts on its thread.)
//!
//! The keys are a class's texts, so the tables hash them with std's keyed
//! hash, which no chosen text can pile into one bucket.

use super::error::{ParseError, Warning};
use super::lower::{Context, Equation, Mode, Reading};
use crate::symbolic::Expr;
use std::collections::HashMap;
use std::hash::BuildHasher;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{LazyLock, Mutex};

/// What a reading depends on besides its text, and the text, as one key for
/// the readings kept; `None` for a text too long to keep. `mode` is the
/// reader's (each reader reads in its own mode, whatever `ctx.mode` says).
fn reading_key(mode: Mode, ctx: &Context, source: &str) -> Option<String> {
    if source.len() > KEPT_TEXT {
        return None;
    }
    let mut key = String::with_capacity(source.len() + 32);
    key.push(match mode {
        Mode::Expression => 'e',
        Mode::Answer => 'a',
        Mode::Equation => 'q',
    });
    key.push(if ctx.open_names { '*' } else { '.' });
    for name in std::iter::once(&ctx.independent)
        .chain(std::iter::once(&ctx.dependent))
        .chain(&ctx.known)
    {
        key.push_str(name);
        key.push('\u{1}');
    }
    key.push('\u{0}');
    key.push_str(source);
    Some(key)
}

/// The longest text whose reading is kept (bytes; answers are a few dozen).
const KEPT_TEXT: usize = 256;

/// The most bytes the kept readings take together (keys and trees); past
/// it, texts are still read, only not kept.
const KEPT_BYTES: usize = 32 << 20;

/// A kept reading of one of the three kinds (the key's first letter says
/// which).
#[derive(Clone)]
pub(super) enum KeptReading {
    /// An expression or an answer.
    Expr(Reading<Expr>),
    /// An equation.
    Equation(Reading<Equation>),
}

impl KeptReading {
    /// The heap it holds, counted generously: each node of a tree at twice
    /// its size (a symbol's name, a number's digits and the vectors' spare
    /// room live beside the nodes), each warning at twice its size and its
    /// texts.
    fn bytes(&self) -> usize {
        let node = 2 * std::mem::size_of::<Expr>();
        let warning = 2 * std::mem::size_of::<Warning>();
        match self {
            KeptReading::Expr(r) => r.value.size() * node + r.warnings.len() * warning,
            KeptReading::Equation(r) => {
                (r.value.lhs.size() + r.value.rhs.size()) * node + r.warnings.len() * warning
            }
        }
    }
}

/// The kept readings, in shards so that threads rarely wait for each other.
struct KeptReadings {
    shards: Vec<Mutex<HashMap<String, KeptReading>>>,
    choose: std::collections::hash_map::RandomState,
    bytes: AtomicUsize,
    /// The most bytes kept ([`KEPT_BYTES`] for the process's store).
    cap: usize,
}

const SHARDS: usize = 16;

static KEPT: LazyLock<KeptReadings> = LazyLock::new(|| KeptReadings::new(KEPT_BYTES));

impl KeptReadings {
    fn new(cap: usize) -> KeptReadings {
        KeptReadings {
            shards: (0..SHARDS).map(|_| Mutex::new(HashMap::new())).collect(),
            choose: Default::default(),
            bytes: AtomicUsize::new(0),
            cap,
        }
    }

    /// The reading kept under `key`, or `read`'s, kept while there is room.
    fn read_or<T: Keep>(
        &self,
        key: String,
        read: impl FnOnce() -> Result<Reading<T>, ParseError>,
    ) -> Result<Reading<T>, ParseError> {
        let shard = &self.shards[(self.choose.hash_one(&key) % SHARDS as u64) as usize];
        let found = shard
            .lock()
            .ok()
            .and_then(|map| map.get(&key).cloned())
            .and_then(T::unwrap);
        if let Some(reading) = found {
            return Ok(reading);
        }
        let reading = read()?;
        let entry = T::wrap(reading.clone());
        let bytes = key.len() + entry.bytes();
        let room = self
            .bytes
            .fetch_update(Ordering::Relaxed, Ordering::Relaxed, |b| {
                b.checked_add(bytes).filter(|sum| *sum <= self.cap)
            })
            .is_ok();
        if room {
            if let Ok(mut map) = shard.lock() {
                if map.insert(key, entry).is_some() {
                    // Another thread kept it meanwhile (the same reading).
                    self.bytes.fetch_sub(bytes, Ordering::Relaxed);
                }
            }
        }
        Ok(reading)
    }

    /// How many readings are kept.
    #[cfg(test)]
    fn len(&self) -> usize {
        self.shards
            .iter()
            .map(|s| s.lock().map_or(0, |m| m.len()))
            .sum()
    }
}

/// `read` of `source` in `ctx` by the reader of `mode`, or the reading kept
/// for them.
pub(super) fn kept<T: Keep>(
    mode: Mode,
    source: &str,
    ctx: &Context,
    read: impl FnOnce() -> Result<Reading<T>, ParseError>,
) -> Result<Reading<T>, ParseError> {
    match reading_key(mode, ctx, source) {
        Some(key) => KEPT.read_or(key, read),
        None => read(),
    }
}

/// What a reader reads (an expression or an equation), kept as a
/// [`KeptReading`] of its kind.
pub(super) trait Keep: Sized + Clone {
    fn wrap(reading: Reading<Self>) -> KeptReading;
    fn unwrap(kept: KeptReading) -> Option<Reading<Self>>;
}

impl Keep for Expr {
    fn wrap(reading: Reading<Expr>) -> KeptReading {
        KeptReading::Expr(reading)
    }
    fn unwrap(kept: KeptReading) -> Option<Reading<Expr>> {
        match kept {
            KeptReading::Expr(r) => Some(r),
            KeptReading::Equation(_) => None,
        }
    }
}

impl Keep for Equation {
    fn wrap(reading: Reading<Equation>) -> KeptReading {
        KeptReading::Equation(reading)
    }
    fn unwrap(kept: KeptReading) -> Option<Reading<Equation>> {
        match kept {
            KeptReading::Equation(r) => Some(r),
            KeptReading::Expr(_) => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{reading_key, KeptReadings};
    use crate::symbolic::print::ascii;
    use crate::syntax::{read_answer, read_equation, read_expression, Context, Mode};

    /// A kept reading is the reading: the same text read again, in another
    /// reader or with other names known, gives what reading it afresh gives.
    #[test]
    fn kept_readings_depend_on_the_reader_and_the_names() {
        let answer = Context::new(Mode::Answer, &["k"]);
        let first = read_answer("x(t) = k*t", &answer).expect("reads");
        let again = read_answer("x(t) = k*t", &answer).expect("reads again");
        assert_eq!(first, again);
        assert_eq!(ascii(&again.value), "k*t");
        // The same text in the expression reader, with the answer's context:
        // `=` is not allowed there, whatever the answer reader kept.
        assert!(read_expression("x(t) = k*t", &answer).is_err());
        // Another set of known names: `k` is unknown now.
        let bare = Context::new(Mode::Answer, &[]);
        assert!(read_answer("x(t) = k*t", &bare).is_err());
        assert!(read_answer("x(t) = k*t", &answer).is_ok());
        // An equation in an open context and in a closed one.
        let open = Context::open(Mode::Equation);
        let closed = Context::new(Mode::Equation, &[]);
        for _ in 0..2 {
            assert!(read_equation("m*x'' + x = 0", &open).is_ok());
            assert!(read_equation("m*x'' + x = 0", &closed).is_err());
        }
        // Warnings are kept with the reading.
        let warned = read_answer("Sin(t)", &bare).expect("reads");
        assert!(!warned.warnings.is_empty());
        assert_eq!(read_answer("Sin(t)", &bare).expect("reads"), warned);
    }

    /// The store keeps readings up to its cap and no further, and a text
    /// past it is still read, as if nothing were kept.
    #[test]
    fn the_store_stops_keeping_at_its_cap() {
        let store = KeptReadings::new(4_000);
        let ctx = Context::new(Mode::Expression, &["k"]);
        for n in 0..200 {
            let text = format!("{n}*k*exp(-t) + sin(k*t)");
            let key = reading_key(Mode::Expression, &ctx, &text).expect("short");
            let read = store
                .read_or(key, || read_expression(&text, &ctx))
                .expect("reads");
            assert_eq!(read, read_expression(&text, &ctx).expect("reads"));
        }
        let bytes = store.bytes.load(std::sync::atomic::Ordering::Relaxed);
        assert!(bytes <= 4_000, "{bytes} bytes kept");
        let kept = store.len();
        assert!(kept > 3 && kept < 200, "{kept} readings kept");
        // Texts over the longest kept get no key at all.
        assert!(reading_key(Mode::Expression, &ctx, &"t+".repeat(200)).is_none());
    }
}
