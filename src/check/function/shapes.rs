//! An answer's derivatives, compiled once per template.
//!
//! Reading an answer is cheap next to what follows: differentiating it twice,
//! simplifying both derivatives and compiling the three took ~80% of the
//! instructions of a calculator-decimal answer. Those steps depend only on
//! the answer's [template](crate::symbolic::template) (its shape with the
//! numbers as parameters), which a whole class shares, so a part keeps them
//! per template: [`Shapes::programs`] derives a template the first time it
//! is met and hands out the same compiled programs afterwards.
//!
//! The result is a function of the template alone (and of where the answer's
//! budget stands when it is derived, which is part of the key), never
//! of which answer came first or of what else is cached: the cache changes
//! how fast a verdict comes, not which.

use crate::symbolic::budget::{Budget, TooComplex};
use crate::symbolic::compile::Program;
use crate::symbolic::diff::differentiate_within;
use crate::symbolic::eval::EvalError;
use crate::symbolic::hash::FxHasher;
use crate::symbolic::template::slot_names;
use crate::symbolic::Expr;
use std::collections::HashMap;
use std::hash::{Hash, Hasher};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

/// An answer's value alone, and its value, velocity and acceleration as one
/// program (sharing their common parts), compiled for the variables `t`,
/// the part's symbols, then the template's slots.
#[derive(Debug)]
pub struct Programs {
    /// x(t): what a student's points compare.
    pub value: Program,
    /// x(t), x'(t), x''(t): what the equation's check evaluates.
    pub motion: Program,
    /// For each name asked for (a general solution's constants), the
    /// derivatives of x and of x' by it, in that order, as one program; empty
    /// when none was asked for.
    pub partials: Program,
    /// The work units deriving and compiling them took (charged to every
    /// answer of the template, as if it had done the work itself).
    pub work: u64,
}

/// Why a template could not be derived.
#[derive(Clone, Debug)]
pub enum Failure {
    /// The budget ran out.
    TooComplex(TooComplex),
    /// A symbol that is not a variable (cannot happen for a read answer,
    /// whose names are all known; kept as an error rather than a panic).
    Unbound(String),
}

type Derived = Result<Arc<Programs>, Failure>;

/// How many templates a part keeps. A class has a few hundred; a file of
/// hostile answers with a shape each is derived without being kept.
const LIMIT: usize = 4096;

/// The most bytes of compiled programs the templates of every part in the
/// process keep together. A class's templates take ~1–3 kB each (a few MB
/// for all its parts); a file of thousands of distinct 10,000-byte answers,
/// each compiling to a program of hundreds of kB, would otherwise make the
/// count limit alone worth gigabytes per part. Past it, templates are still
/// derived, only not kept, so verdicts are unchanged.
pub const KEPT_BYTES: usize = 64 << 20;

/// The bytes kept by every [`Shapes`] alive (each gives its share back when
/// it is dropped).
static KEPT: AtomicUsize = AtomicUsize::new(0);

/// Shards, so that threads reading different answers rarely wait for each
/// other.
const SHARDS: usize = 16;

/// Key: the template, and the budget's limit and work so far.
type Key = (Expr, (u64, u64));

/// One shard: templates by hash, each bucket holding the templates
/// themselves (so a collision costs a comparison, never a wrong program).
type Shard = HashMap<u64, Vec<(Key, Derived)>>;

/// The templates of one part's answers, with their compiled derivatives.
#[derive(Debug)]
pub struct Shapes {
    shards: Vec<Mutex<Shard>>,
    /// The bytes of programs this part keeps (counted in [`KEPT`] too).
    kept: AtomicUsize,
}

impl Default for Shapes {
    fn default() -> Self {
        Shapes {
            shards: (0..SHARDS).map(|_| Mutex::new(HashMap::new())).collect(),
            kept: AtomicUsize::new(0),
        }
    }
}

impl Drop for Shapes {
    fn drop(&mut self) {
        KEPT.fetch_sub(*self.kept.get_mut(), Ordering::Relaxed);
    }
}

/// The heap bytes an entry holds: its programs and its key's template.
fn entry_bytes(template: &Expr, derived: &Derived) -> usize {
    let programs = match derived {
        Ok(p) => p.value.heap_bytes() + p.motion.heap_bytes() + p.partials.heap_bytes(),
        Err(_) => 0,
    };
    programs + template.size() * std::mem::size_of::<Expr>()
}

/// Adds `bytes` to `kept` if the sum stays within `cap`; says whether it did.
fn reserve(kept: &AtomicUsize, bytes: usize, cap: usize) -> bool {
    kept.fetch_update(Ordering::Relaxed, Ordering::Relaxed, |k| {
        k.checked_add(bytes).filter(|sum| *sum <= cap)
    })
    .is_ok()
}

impl Shapes {
    /// The compiled programs of `template` (with `slots` slots), derived
    /// within `budget` (whose work so far is part of the key) the first time
    /// and shared afterwards. `variables` are `t` and the part's symbols (a
    /// general solution's constants); `partials` the names to differentiate
    /// by as well (see [`Programs::partials`]). A caller passes variables and
    /// partials that follow from the template itself (the part's symbols, or
    /// the constants the template has), so they need not be in the key.
    pub fn programs(
        &self,
        template: &Expr,
        slots: usize,
        variables: &[&str],
        partials: &[&str],
        budget: &Budget,
    ) -> Derived {
        // The budget's limit and work so far are part of the key: the
        // derivation starts where the answer's own budget stands, so it runs
        // out exactly where the answer would (and says so with its limit).
        let (limit, used) = (budget.limit(), budget.used());
        let left = (limit, used);
        let mut hasher = FxHasher::default();
        template.hash(&mut hasher);
        left.hash(&mut hasher);
        let hash = hasher.finish();
        let shard = &self.shards[(hash % SHARDS as u64) as usize];
        let found = |map: &Shard| {
            map.get(&hash).and_then(|bucket| {
                bucket
                    .iter()
                    .find(|((e, l), _)| *l == left && e == template)
                    .map(|(_, d)| d.clone())
            })
        };
        if let Some(derived) = shard.lock().ok().and_then(|m| found(&m)) {
            return derived;
        }
        // Derived outside the lock: another thread may derive the same
        // template meanwhile, with the same result; the first one kept wins.
        let derived = derive(template, slots, variables, partials, limit, used).map(Arc::new);
        if let Ok(mut map) = shard.lock() {
            if let Some(existing) = found(&map) {
                return existing;
            }
            let bytes = entry_bytes(template, &derived);
            if map.values().map(Vec::len).sum::<usize>() < LIMIT / SHARDS
                && reserve(&KEPT, bytes, KEPT_BYTES)
            {
                self.kept.fetch_add(bytes, Ordering::Relaxed);
                map.entry(hash)
                    .or_default()
                    .push(((template.clone(), left), derived.clone()));
            }
        }
        derived
    }
}

/// Differentiates `template` twice (and, with x', by each of `partials`) and
/// compiles them, within a budget of `limit` of which `used` is spent.
fn derive(
    template: &Expr,
    slots: usize,
    variables: &[&str],
    partials: &[&str],
    limit: u64,
    used: u64,
) -> Result<Programs, Failure> {
    let budget = Budget::new(limit);
    // Cannot fail: `used` was within the same limit.
    let _ = budget.charge(used);
    let velocity =
        differentiate_within(template, "t", "t", &budget).map_err(Failure::TooComplex)?;
    let acceleration =
        differentiate_within(&velocity, "t", "t", &budget).map_err(Failure::TooComplex)?;
    let names = slot_names(slots);
    let mut all: Vec<&str> = variables.to_vec();
    all.extend(names.iter().map(String::as_str));
    let compile = |xs: &[&Expr]| {
        Program::compile_all(xs, &all, &budget).map_err(|err| match err {
            EvalError::TooComplex { reason } => Failure::TooComplex(TooComplex { reason }),
            EvalError::Unbound { .. } => Failure::Unbound(err.to_string()),
        })
    };
    let value = compile(&[template])?;
    let motion = compile(&[template, &velocity, &acceleration])?;
    let mut by_name = Vec::with_capacity(2 * partials.len());
    for name in partials {
        by_name
            .push(differentiate_within(template, name, "t", &budget).map_err(Failure::TooComplex)?);
        by_name.push(
            differentiate_within(&velocity, name, "t", &budget).map_err(Failure::TooComplex)?,
        );
    }
    let partials = compile(&by_name.iter().collect::<Vec<_>>())?;
    Ok(Programs {
        value,
        motion,
        partials,
        work: budget.used().saturating_sub(used),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::symbolic::template::template;
    use crate::syntax::{read_answer, Context, Mode};

    #[test]
    fn reservations_stop_at_the_cap() {
        let kept = AtomicUsize::new(0);
        assert!(reserve(&kept, 100, 150));
        assert!(!reserve(&kept, 100, 150));
        assert!(reserve(&kept, 50, 150));
        assert_eq!(kept.load(Ordering::Relaxed), 150);
        assert!(
            !reserve(&kept, usize::MAX, usize::MAX),
            "an overflowing sum"
        );
        assert_eq!(kept.load(Ordering::Relaxed), 150);
    }

    /// What a part keeps is counted by the size of its programs, so that a
    /// large answer's template weighs what it costs in memory.
    #[test]
    fn kept_templates_are_counted_by_their_size() {
        let shapes = Shapes::default();
        let keep = |text: &str| {
            let e = read_answer(text, &Context::new(Mode::Answer, &[]))
                .expect("reads")
                .value;
            let shaped = template(&e);
            let before = shapes.kept.load(Ordering::Relaxed);
            let programs = shapes
                .programs(
                    &shaped.expr,
                    shaped.numbers.len(),
                    &["t"],
                    &[],
                    &Budget::answer(),
                )
                .expect("derives");
            let bytes = programs.value.heap_bytes() + programs.motion.heap_bytes();
            (shapes.kept.load(Ordering::Relaxed) - before, bytes)
        };
        let (small, small_programs) = keep("2.5*exp(-1.5*t)*cos(3.25*t)");
        assert!(
            small >= small_programs && small_programs > 0,
            "{small} {small_programs}"
        );
        assert!(small < 20_000, "a closed form keeps {small} bytes");
        let long: Vec<String> = (1..=300).map(|k| format!("{k}.5*t^{k}")).collect();
        let (large, _) = keep(&long.join(" + "));
        assert!(
            large > 20 * small,
            "300 terms keep {large} bytes, one closed form {small}"
        );
        // The same template again is found, not kept twice.
        let (again, _) = keep("7.25*exp(-0.5*t)*cos(1.75*t)");
        assert_eq!(again, 0);
        assert!(KEPT.load(Ordering::Relaxed) >= shapes.kept.load(Ordering::Relaxed));
    }
}
