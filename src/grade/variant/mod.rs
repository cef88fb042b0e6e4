//! A version of an exercise per student: the `[draw]` table's names drawn for each
//! student, deterministically, and the statement and prompts filled in with them.
//!
//! A student's draw depends on three names only: the course seed (`seed` in the file, or
//! `--seed`), the exercise id and the student id. They seed the project's own generator
//! ([`crate::numeric::random`]: SplitMix64 over an FNV-1a hash of the names), so the same
//! student gets the same numbers on every run, platform and thread count, and another
//! student other numbers. No global generator is involved.
//!
//! Values are exact: a range's values are `lo + i·step` in rationals (written as decimals
//! when the file wrote decimals), a `choose` list's values are as written, and computed
//! values (`value = "c/(2*m)"`) are simplified exactly.
//!
//! `require` conditions are kept by drawing again, with a bound: when the grid of all
//! combinations is small (at most [`ENUMERATE`] combinations) every combination is tried
//! once when the file loads, and students draw uniformly from those that satisfy it (so an
//! impossible condition is found for certain, and a rare one costs nothing); otherwise a
//! student draws up to [`ATTEMPTS`] times, and the loader has already checked, by
//! [`PROBES`] draws, that the condition can be met at all. A student whose attempts all
//! fail (unlikely unless the condition is rare) gets one of the satisfying combinations
//! the loader found. Either way a draw always ends.

mod class;
mod template;

pub use class::{Draws, Variants};
pub use template::{placeholder_without_value, value_text, Format, Template, TemplateError};

use super::exercise::{DrawSource, Exercise, ExerciseError, Part, PartSpec, Scope};
use crate::numeric::random::{seed_of, Rng};
use crate::symbolic::budget::Budget;
use crate::symbolic::compile::{Program, Scratch};
use crate::symbolic::eval::eval_real;
use crate::symbolic::print::ascii;
use crate::symbolic::simplify::{simplify, Assumptions};
use crate::symbolic::Expr;
use crate::syntax::{read_equation, read_expression, Context, Mode};
use std::borrow::Cow;
use std::cell::RefCell;
use std::cmp::Ordering;
use std::collections::{BTreeMap, BTreeSet, HashMap};

/// Grids of at most this many combinations are searched whole for `require`.
pub const ENUMERATE: u128 = 100_000;
/// Draws a student makes, on a larger grid, before taking a fallback.
pub const ATTEMPTS: usize = 10_000;
/// Draws the loader makes, on a larger grid, to show that `require` can be met.
pub const PROBES: usize = 20_000;
/// A larger grid whose `require` the probes found rarely met (fewer than
/// 64 times, the fallbacks kept) is searched whole when it has at most this many
/// combinations, so that students draw evenly from all that meet it.
pub const ENUMERATE_RARE: u128 = 2_000_000;
/// Draws of a grid too large to search whole whose templates the loader checks
/// (students' own draws are checked again where they are used).
pub const TEMPLATE_SAMPLES: usize = 4_096;
/// Placeholder values the loader decides exactly, over all of an exercise's
/// templates, where double precision is not finite or is ill-conditioned: each
/// is a simplification (tens of microseconds). Past it the rest are left to be
/// checked where each student's draw is used.
pub const EXACT_TEMPLATE_CHECKS: usize = 2_000;
/// Satisfying combinations the loader keeps as fallbacks.
const FALLBACKS: usize = 64;
/// The work (in [`Budget`] units) the loader may spend deciding `require` exactly,
/// for the combinations on its boundary in floating point, over the whole search:
/// about 0.1 s. A condition that is always on its boundary (`m = m + 10^-30`) made
/// each of up to [`ENUMERATE_RARE`] combinations a simplification (seconds); the
/// section's conditions sit on it only where they hold exactly (`c^2 = 4*m*k`), a few
/// hundred units each.
pub const SEARCH_WORK: u64 = crate::symbolic::budget::ANSWER_WORK;
/// The least work one exact decision is charged.
const EXACT_DECISION: u64 = 200;
/// The same for one student's draw, over its [`ATTEMPTS`]; past it the student takes
/// a fallback, as when the attempts run out.
pub const DRAW_WORK: u64 = SEARCH_WORK / 10;

/// One student's values: every name of the `[draw]` table, in file order.
#[derive(Clone, Debug, PartialEq)]
pub struct Variant {
    /// (name, exact value), in file order.
    pub values: Vec<(String, Expr)>,
}

impl Variant {
    /// The values by name.
    pub fn map(&self) -> BTreeMap<String, Expr> {
        self.values.iter().cloned().collect()
    }

    /// The values as exact text (`m = 2.5`, `c = 2*sqrt(10)`), re-readable as expressions.
    pub fn texts(&self) -> Vec<(String, String)> {
        self.values
            .iter()
            .map(|(n, v)| (n.clone(), ascii(v)))
            .collect()
    }
}

/// A condition `lhs op rhs` on the drawn names.
struct Condition {
    lhs: Expr,
    op: &'static str,
    rhs: Expr,
    /// lhs − rhs over the drawn names (computed values substituted), compiled.
    program: Program,
    scale: Program,
    /// The positions, among the drawn names, of those it reads (directly or through
    /// computed values): its exact decision depends on their values alone.
    reads: Vec<usize>,
}

impl Condition {
    /// Whether the condition holds where lhs − rhs has `sign`.
    fn op_holds(&self, sign: Ordering) -> bool {
        match self.op {
            "<" => sign == Ordering::Less,
            "<=" => sign != Ordering::Greater,
            ">" => sign == Ordering::Greater,
            ">=" => sign != Ordering::Less,
            "!=" => sign != Ordering::Equal,
            _ => sign == Ordering::Equal,
        }
    }
}

/// What becomes of one combination of the drawn values.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Verdict {
    /// Every computed value is finite and every condition holds.
    Accepted,
    /// A condition is false (or its exact decision ran out of work).
    Unmet,
    /// The `n`-th computed value (in file order) is not finite in double precision,
    /// and no condition refuses the combination anyway.
    NotFinite(usize),
    /// The `n`-th condition has no sign there: its sides are not finite, even
    /// exactly (an overflow past the exact limit, the root of a negative number).
    Undefined(usize),
}

/// The largest share of the combinations tried that may be refused for a reason other
/// than a false `require` (a computed value or a condition that is not a finite
/// number there) before the loader says so: such draws are dropped without a word, so
/// the students' numbers would come from a narrower range than the file says.
pub const UNTOLD_REFUSALS: f64 = 0.1;

/// Why the combinations tried were refused, other than by a false condition.
#[derive(Default)]
struct Refusals {
    tried: u64,
    /// Per computed value (file order): how many, and the first combination.
    not_finite: Vec<(u64, Option<Vec<u64>>)>,
    /// Per condition.
    undefined: Vec<(u64, Option<Vec<u64>>)>,
}

impl Refusals {
    fn new(computed: usize, conditions: usize) -> Refusals {
        Refusals {
            tried: 0,
            not_finite: vec![(0, None); computed],
            undefined: vec![(0, None); conditions],
        }
    }

    fn count(&mut self, verdict: Verdict, index: &[u64]) {
        self.tried += 1;
        let slot = match verdict {
            Verdict::NotFinite(j) => self.not_finite.get_mut(j),
            Verdict::Undefined(n) => self.undefined.get_mut(n),
            Verdict::Accepted | Verdict::Unmet => None,
        };
        if let Some((count, first)) = slot {
            *count += 1;
            first.get_or_insert_with(|| index.to_vec());
        }
    }
}

/// The exact decisions of `require` that one search or one student's draw may make:
/// a work budget, and the decisions made, by condition and the grid indexes of the
/// drawn names it reads, so that `c = 12` on a large grid is decided once per value
/// of c rather than once per combination on its boundary.
struct Exact {
    budget: Budget,
    decided: RefCell<HashMap<Decision, Option<Ordering>>>,
}

/// A condition's index and the grid indexes of the drawn names it reads.
type Decision = (usize, Vec<u64>);

impl Exact {
    fn new(limit: u64) -> Exact {
        Exact {
            budget: Budget::new(limit),
            decided: RefCell::new(HashMap::new()),
        }
    }

    /// Whether the budget has run out.
    fn exhausted(&self) -> bool {
        self.budget.check().is_err()
    }
}

/// The values of some of the drawn names already met, for checking a placeholder
/// once per distinct value of the names it reads: a bit per combination of them
/// when there are few enough (a grid searched whole has at most
/// [`ENUMERATE_RARE`]), else a set.
enum Seen<'r> {
    Bits {
        reads: &'r [usize],
        radix: Vec<u64>,
        bits: Vec<bool>,
    },
    Set {
        reads: &'r [usize],
        set: BTreeSet<Vec<u64>>,
    },
}

impl<'r> Seen<'r> {
    fn new(reads: &'r [usize], counts: &[u64]) -> Seen<'r> {
        let size = reads
            .iter()
            .fold(1u128, |acc, &k| acc.saturating_mul(u128::from(counts[k])));
        if size <= ENUMERATE_RARE {
            Seen::Bits {
                reads,
                radix: reads.iter().map(|&k| counts[k]).collect(),
                bits: vec![false; size as usize],
            }
        } else {
            Seen::Set {
                reads,
                set: BTreeSet::new(),
            }
        }
    }

    /// Whether `index` gives the names values not met before (and remembers them).
    fn first(&mut self, index: &[u64]) -> bool {
        match self {
            Seen::Bits { reads, radix, bits } => {
                let at = reads
                    .iter()
                    .zip(radix.iter())
                    .fold(0u64, |acc, (&k, &n)| acc * n + index[k])
                    as usize;
                !std::mem::replace(&mut bits[at], true)
            }
            Seen::Set { reads, set } => set.insert(reads.iter().map(|&k| index[k]).collect()),
        }
    }
}

/// The `[draw]` table of one exercise, read and checked: ready to draw for any student.
pub struct Drawer {
    exercise: String,
    seed: String,
    /// Every name in file order, with where it comes from.
    sources: Vec<(String, DrawSource)>,
    /// The drawn (not computed) names' indexes into `sources`.
    drawn: Vec<usize>,
    /// The computed values, read, by index into `sources`.
    computed: BTreeMap<usize, Expr>,
    /// The computed values in terms of the drawn names, compiled (to test quickly
    /// that a draw gives finite values).
    computed_programs: Vec<Program>,
    conditions: Vec<Condition>,
    /// All satisfying combinations (grid indexes of the drawn names), for small grids.
    feasible: Option<Vec<Vec<u64>>>,
    /// Some satisfying combinations, for large grids.
    fallbacks: Vec<Vec<u64>>,
    /// The templates: the statement and each part's prompt.
    statement: Option<Template>,
    prompts: Vec<Option<Template>>,
    /// Whether the loader found every placeholder finite for every combination
    /// a student can draw (see [`Drawer::templates_checked`]).
    templates_checked: bool,
}

fn draw_error(exercise: &Exercise, line: usize, key: &str, message: String) -> ExerciseError {
    ExerciseError::BadExpression {
        file: exercise.file.clone(),
        line,
        scope: Scope::Draw,
        key: key.to_string(),
        message,
    }
}

/// The largest a computed value may be, in nodes, with the computed values it
/// uses written in (the form its condition programs are compiled from).
pub const LARGEST_COMPUTED: usize = 10_000;

/// The number of nodes of `e` with every name of `inline` replaced by its
/// expression, counted without building it (saturating).
fn substituted_size(e: &Expr, inline: &BTreeMap<String, Expr>) -> usize {
    match e {
        Expr::Sym(name) => inline.get(name.as_str()).map_or(1, Expr::size),
        Expr::Add(xs) | Expr::Mul(xs) => xs
            .iter()
            .fold(1usize, |n, x| n.saturating_add(substituted_size(x, inline))),
        Expr::Pow(b, x) => 1usize
            .saturating_add(substituted_size(b, inline))
            .saturating_add(substituted_size(x, inline)),
        Expr::Call(_, a) => 1usize.saturating_add(substituted_size(a, inline)),
        Expr::Num(_) | Expr::Const(_) | Expr::Deriv(..) => 1,
    }
}

/// Splits `c^2 < 4*m*k` at its relation.
fn relation(text: &str) -> Option<(&str, &'static str, &str)> {
    for op in ["<=", ">=", "!=", "==", "<", ">", "="] {
        if let Some((l, r)) = text.split_once(op) {
            let op = match op {
                "==" => "=",
                other => other,
            };
            return Some((l, op, r));
        }
    }
    None
}

impl Drawer {
    /// Reads the exercise's `[draw]` table, its templates and conditions, and checks that
    /// the conditions can be met. An exercise without a draw gets a drawer with no names.
    pub fn new(exercise: &Exercise) -> Result<Drawer, ExerciseError> {
        let spec = exercise.draw.as_ref();
        let sources: Vec<(String, DrawSource)> = spec
            .map(|s| {
                s.entries
                    .iter()
                    .map(|e| (e.name.clone(), e.source.clone()))
                    .collect()
            })
            .unwrap_or_default();
        let drawn: Vec<usize> = (0..sources.len())
            .filter(|&i| sources[i].1.count().is_some())
            .collect();
        let drawn_names: Vec<&str> = drawn.iter().map(|&i| sources[i].0.as_str()).collect();
        split_in_equations(exercise, &sources)?;
        // Computed values, in file order: each may use the names before it.
        let mut computed = BTreeMap::new();
        let mut inline: BTreeMap<String, Expr> = BTreeMap::new();
        for (i, (name, source)) in sources.iter().enumerate() {
            let DrawSource::Value { expression } = source else {
                continue;
            };
            let before: Vec<&str> = sources[..i].iter().map(|(n, _)| n.as_str()).collect();
            let line = spec
                .and_then(|s| s.entries.get(i))
                .map_or(exercise.line, |e| e.line);
            let key = format!("draw.{name}.value");
            let mut ctx = Context::new(Mode::Expression, &before);
            ctx.independent = String::new();
            let e = read_expression(expression, &ctx)
                .map_err(|err| {
                    draw_error(
                        exercise,
                        line,
                        &key,
                        format!("`{expression}` does not read: {err} (a computed value may use the names above it)"),
                    )
                })?
                .value;
            // In terms of drawn names only, for compiling conditions. A chain of
            // values that each use the one before twice (`v1 = v0*v0`, `v2 =
            // v1*v1`, …) doubles with every link: measured before it is built.
            let flat_size = substituted_size(&e, &inline);
            if flat_size > LARGEST_COMPUTED {
                return Err(draw_error(
                    exercise,
                    line,
                    &key,
                    format!(
                        "`{}` is too large once the values it uses are written in ({} nodes; at most {LARGEST_COMPUTED}): compute it in fewer steps",
                        crate::syntax::diagnostic::abbreviate(expression, 60),
                        if flat_size == usize::MAX { "too many".to_string() } else { flat_size.to_string() }
                    ),
                ));
            }
            let flat = e.substitute(&inline);
            inline.insert(name.clone(), flat.clone());
            computed.insert(i, e);
        }
        let mut computed_programs = Vec::new();
        for (i, (name, _)) in sources.iter().enumerate() {
            if let Some(flat) = computed.contains_key(&i).then(|| &inline[name]) {
                let program = Program::compile(flat, &drawn_names).map_err(|err| {
                    draw_error(
                        exercise,
                        exercise.line,
                        &format!("draw.{name}.value"),
                        err.to_string(),
                    )
                })?;
                computed_programs.push(program);
            }
        }
        let all_names: Vec<&str> = sources.iter().map(|(n, _)| n.as_str()).collect();
        let mut conditions = Vec::new();
        for (text, line) in spec.map(|s| s.require.as_slice()).unwrap_or(&[]) {
            let Some((l, op, r)) = relation(text) else {
                return Err(draw_error(
                    exercise,
                    *line,
                    "require",
                    format!("`{text}` is not a condition; write one with <, <=, >, >=, = or !=, e.g. \"c^2 < 4*m*k\""),
                ));
            };
            let mut ctx = Context::new(Mode::Expression, &all_names);
            ctx.independent = String::new();
            let side = |s: &str| {
                read_expression(s, &ctx).map(|r| r.value).map_err(|err| {
                    draw_error(
                        exercise,
                        *line,
                        "require",
                        format!("`{text}` does not read: {err}"),
                    )
                })
            };
            let (lhs, rhs) = (side(l)?, side(r)?);
            let compile = |e: &Expr| {
                Program::compile(&e.substitute(&inline), &drawn_names).map_err(|err| {
                    draw_error(exercise, *line, "require", format!("`{text}`: {err}"))
                })
            };
            let difference = Expr::minus(lhs.clone(), rhs.clone());
            let size = Expr::plus(
                Expr::call(crate::symbolic::Func::Abs, lhs.clone()),
                Expr::call(crate::symbolic::Func::Abs, rhs.clone()),
            );
            let read = difference.substitute(&inline).symbols();
            let reads = (0..drawn_names.len())
                .filter(|&k| read.contains(drawn_names[k]))
                .collect();
            conditions.push(Condition {
                program: compile(&difference)?,
                scale: compile(&size)?,
                lhs,
                op,
                rhs,
                reads,
            });
        }
        let template = |text: &Option<String>, line: usize, key: &str, scope: Scope| match text {
            Some(t) if spec.is_some() => {
                Template::parse(t, &all_names)
                    .map(Some)
                    .map_err(|e| ExerciseError::BadTemplate {
                        file: exercise.file.clone(),
                        line,
                        scope,
                        key: key.to_string(),
                        placeholder: e.placeholder,
                        why: e.why,
                    })
            }
            _ => Ok(None),
        };
        let statement = template(
            &exercise.statement,
            exercise.line_of("statement"),
            "statement",
            Scope::Exercise,
        )?;
        let mut prompts = Vec::with_capacity(exercise.parts.len());
        for (i, part) in exercise.parts.iter().enumerate() {
            prompts.push(template(
                &part.prompt,
                part.line_of("prompt"),
                "prompt",
                Scope::Part {
                    index: i + 1,
                    id: Some(part.id.clone()),
                },
            )?);
        }
        let mut drawer = Drawer {
            exercise: exercise.id.clone(),
            seed: exercise.seed.clone().unwrap_or_default(),
            sources,
            drawn,
            computed,
            computed_programs,
            conditions,
            feasible: None,
            fallbacks: Vec::new(),
            statement,
            prompts,
            templates_checked: false,
        };
        drawer.search(exercise)?;
        drawer.check_templates(exercise)?;
        Ok(drawer)
    }

    /// Whether the exercise draws anything.
    pub fn draws(&self) -> bool {
        !self.sources.is_empty()
    }

    /// The names, in file order.
    pub fn names(&self) -> Vec<&str> {
        self.sources.iter().map(|(n, _)| n.as_str()).collect()
    }

    /// The course seed in force.
    pub fn seed(&self) -> &str {
        &self.seed
    }

    fn counts(&self) -> Vec<u64> {
        self.drawn
            .iter()
            .map(|&i| self.sources[i].1.count().unwrap_or(1))
            .collect()
    }

    /// Finds the satisfying combinations (small grids) or some of them (large grids), so
    /// that an infeasible `require` is an error now.
    fn search(&mut self, exercise: &Exercise) -> Result<(), ExerciseError> {
        let needs_search = !self.conditions.is_empty() || !self.computed.is_empty();
        if !needs_search {
            return Ok(());
        }
        let counts = self.counts();
        let total: u128 = counts
            .iter()
            .fold(1u128, |acc, &n| acc.saturating_mul(u128::from(n)));
        let line = exercise
            .draw
            .as_ref()
            .and_then(|d| d.require.first().map(|(_, l)| *l).or(Some(d.line)))
            .unwrap_or(exercise.line);
        let infeasible = |tried: String, finite: bool| {
            let why = if self.conditions.is_empty() || !finite {
                // Every combination failed before `require` was asked.
                let names: Vec<String> = self
                    .computed
                    .keys()
                    .map(|&i| format!("`{}`", self.sources[i].0))
                    .collect();
                format!(
                    "no combination of the drawn values gives the computed value{} {} a finite value ({tried}); check them for a division by zero or an overflow",
                    if names.len() == 1 { "" } else { "s" },
                    names.join(", ")
                )
            } else if tried.starts_with("none of") {
                // Sampled, not searched: a satisfying combination may exist,
                // but too rarely for students' draws to find it.
                format!("`require` held for none of the combinations tried ({tried}); it is met too rarely, if at all, for students to be drawn from it: loosen the condition or narrow the ranges to where it holds")
            } else {
                format!("no combination of the drawn values satisfies `require` ({tried}); loosen the condition or widen the ranges")
            };
            ExerciseError::InfeasibleDraw {
                file: exercise.file.clone(),
                line,
                scope: Scope::Draw,
                key: if self.conditions.is_empty() {
                    "value".to_string()
                } else {
                    "require".to_string()
                },
                why,
            }
        };
        let exact = Exact::new(SEARCH_WORK);
        // The exact decisions have run out after `tried` combinations.
        let undecided = |tried: u128| ExerciseError::InfeasibleDraw {
            file: exercise.file.clone(),
            line,
            scope: Scope::Draw,
            key: "require".to_string(),
            why: format!(
                "`require` is on its boundary, where floating point cannot tell its sides \
                 apart, for too many combinations to decide each exactly ({tried} of the \
                 {total} tried); write it so that its sides differ clearly where it fails"
            ),
        };
        if total > ENUMERATE {
            let mut rng = Rng::new(seed_of(&["draw-check", &self.exercise]));
            let mut finite = false;
            let mut refusals = Refusals::new(self.computed.len(), self.conditions.len());
            for probe in 0..PROBES {
                let index = self.random_index(&mut rng, &counts);
                let verdict = self.verdict(&index, &exact);
                if exact.exhausted() {
                    return Err(undecided(probe as u128 + 1));
                }
                refusals.count(verdict, &index);
                if verdict == Verdict::Accepted {
                    if !self.fallbacks.contains(&index) {
                        self.fallbacks.push(index);
                    }
                    if self.fallbacks.len() >= FALLBACKS {
                        return self.told(exercise, &refusals);
                    }
                } else if !finite {
                    finite = self.computed_finite(&index);
                }
            }
            // Rarely satisfied: the random draws of students would mostly fall back
            // on these few, so a grid small enough is searched whole instead, and
            // every student draws from all it satisfies.
            if total > ENUMERATE_RARE {
                if self.fallbacks.is_empty() {
                    return Err(infeasible(
                        format!("none of {PROBES} random draws from the {total} combinations"),
                        finite,
                    ));
                }
                return self.told(exercise, &refusals);
            }
            self.fallbacks.clear();
        }
        // Each drawn name's values as doubles, converted once from the exact
        // values (as `accepts` converts them) rather than once per combination.
        let tables: Vec<Vec<f64>> = self
            .drawn
            .iter()
            .zip(&counts)
            .map(|(&i, &n)| (0..n).map(|k| self.float_value(i, k)).collect())
            .collect();
        let mut feasible = Vec::new();
        let mut finite = false;
        let mut index = vec![0u64; counts.len()];
        let mut floats = vec![0.0; counts.len()];
        let mut scratch = Scratch::default();
        let mut refusals = Refusals::new(self.computed.len(), self.conditions.len());
        for tried in 0..total {
            for ((f, table), &k) in floats.iter_mut().zip(&tables).zip(&index) {
                *f = table[k as usize];
            }
            let verdict = self.verdict_at(&index, &floats, &mut scratch, &exact);
            if exact.exhausted() {
                return Err(undecided(tried + 1));
            }
            refusals.count(verdict, &index);
            if verdict == Verdict::Accepted {
                feasible.push(index.clone());
            } else if !finite {
                finite = self.computed_finite_at(&floats, &mut scratch);
            }
            // The next combination, in mixed radix.
            for (digit, &n) in index.iter_mut().zip(&counts).rev() {
                *digit += 1;
                if *digit < n {
                    break;
                }
                *digit = 0;
            }
        }
        if feasible.is_empty() {
            return Err(infeasible(format!("all {total} were tried"), finite));
        }
        self.feasible = Some(feasible);
        self.told(exercise, &refusals)
    }

    /// An error when more than [`UNTOLD_REFUSALS`] of the combinations tried were
    /// refused because a computed value or a condition is not a finite number there
    /// (it overflows double precision, say, for part of the range): the file would
    /// otherwise draw from a narrower range than it says, without a word. It names
    /// the expression, how many and the first such combination.
    fn told(&self, exercise: &Exercise, refusals: &Refusals) -> Result<(), ExerciseError> {
        let tried = refusals.tried.max(1);
        let too_many = |count: u64| count as f64 > UNTOLD_REFUSALS * tried as f64;
        let at = |index: &Option<Vec<u64>>| {
            index
                .as_deref()
                .map(|index| {
                    self.drawn_values(index)
                        .iter()
                        .map(|(i, e)| format!("{} = {}", self.sources[*i].0, ascii(e)))
                        .collect::<Vec<_>>()
                        .join(", ")
                })
                .unwrap_or_default()
        };
        let share = |count: u64, first: &Option<Vec<u64>>| {
            format!(
                "{count} of the {} combinations tried ({:.0}%; the first is {})",
                refusals.tried,
                100.0 * count as f64 / tried as f64,
                at(first)
            )
        };
        let spec = exercise.draw.as_ref();
        for ((count, first), &i) in refusals.not_finite.iter().zip(self.computed.keys()) {
            if !too_many(*count) {
                continue;
            }
            let (name, source) = &self.sources[i];
            let DrawSource::Value { expression } = source else {
                continue;
            };
            let line = spec
                .and_then(|s| s.entries.get(i))
                .map_or(exercise.line, |e| e.line);
            return Err(ExerciseError::NarrowedDraw {
                file: exercise.file.clone(),
                line,
                scope: Scope::Draw,
                key: format!("draw.{name}.value"),
                why: format!(
                    "`{name} = {}` is not a finite number in double precision for {}, and such draws are refused: keep its value within about ±1.8e308 over the ranges (narrow them), or exclude those combinations with a `require` on the drawn names",
                    crate::syntax::diagnostic::abbreviate(expression, 60),
                    share(*count, first),
                ),
            });
        }
        let requires = spec.map(|s| s.require.as_slice()).unwrap_or(&[]);
        for ((count, first), (text, line)) in refusals.undefined.iter().zip(requires) {
            if !too_many(*count) {
                continue;
            }
            return Err(ExerciseError::NarrowedDraw {
                file: exercise.file.clone(),
                line: *line,
                scope: Scope::Draw,
                key: "require".to_string(),
                why: format!(
                    "`{}` cannot be decided for {}: its sides are not finite numbers there (an overflow, a division by zero, the square root of a negative number), and such draws are refused; write it so that both sides are finite over the ranges, or narrow the ranges",
                    crate::syntax::diagnostic::abbreviate(text, 60),
                    share(*count, first),
                ),
            });
        }
        Ok(())
    }

    /// Whether every placeholder of the statement and the prompts was found, when
    /// the file loaded, to have a finite value for every combination a student can
    /// draw: then no student's sheet needs checking again. It is false when the grid
    /// was too large to search whole (more than [`ENUMERATE`] combinations, or more
    /// than [`ENUMERATE_RARE`] with a rare `require`) and only [`TEMPLATE_SAMPLES`]
    /// draws of it were checked, or when more than [`EXACT_TEMPLATE_CHECKS`]
    /// placeholder values needed an exact decision; each student's draw is then
    /// checked where it is used ([`Drawer::template_problem`]).
    pub fn templates_checked(&self) -> bool {
        self.templates_checked
    }

    /// The combinations students draw from, for the template check, and whether
    /// they are all of them: the satisfying ones the search found, the whole grid
    /// when nothing refuses a combination and it is small, else a sample (the
    /// specimen draw, the fallbacks and up to [`TEMPLATE_SAMPLES`] random draws
    /// that are accepted, from at most [`PROBES`] tries).
    fn template_combinations(&self) -> (Cow<'_, [Vec<u64>]>, bool) {
        if let Some(list) = &self.feasible {
            return (Cow::Borrowed(list), true);
        }
        let counts = self.counts();
        let total: u128 = counts
            .iter()
            .fold(1u128, |acc, &n| acc.saturating_mul(u128::from(n)));
        let refuses = !self.conditions.is_empty() || !self.computed.is_empty();
        if !refuses && total <= ENUMERATE {
            let mut all = Vec::with_capacity(total as usize);
            let mut index = vec![0u64; counts.len()];
            for _ in 0..total {
                all.push(index.clone());
                for (digit, &n) in index.iter_mut().zip(&counts).rev() {
                    *digit += 1;
                    if *digit < n {
                        break;
                    }
                    *digit = 0;
                }
            }
            return (Cow::Owned(all), true);
        }
        let mut sample = self.fallbacks.clone();
        let mut rng = Rng::new(seed_of(&["template-check", &self.exercise]));
        let exact = Exact::new(SEARCH_WORK);
        for _ in 0..PROBES {
            if sample.len() >= TEMPLATE_SAMPLES || exact.exhausted() {
                break;
            }
            let index = self.random_index(&mut rng, &counts);
            if !refuses || self.accepts(&index, &exact) {
                sample.push(index);
            }
        }
        (Cow::Owned(sample), false)
    }

    /// Every placeholder of the statement and the prompts has a finite real value
    /// for every combination students draw from (a sample of a large grid; see
    /// [`Drawer::templates_checked`]): `{1/(m-5)}` with m = 5 among the values, or
    /// `{sqrt(c^2 - 4*m*k)}` where c² < 4mk, is an error with its line, not a sheet
    /// that says `1/0`. Each placeholder is evaluated once per distinct value of
    /// the names it reads, in double precision, and decided exactly (the values are
    /// exact rationals, so a division by zero is exact) where that is not finite or
    /// is ill-conditioned (a nudge of the values in the 9th digit moves it in the
    /// 4th, as next to a pole that rounding has moved off zero).
    fn check_templates(&mut self, exercise: &Exercise) -> Result<(), ExerciseError> {
        if self.statement.is_none() && self.prompts.iter().all(Option::is_none) {
            self.templates_checked = true;
            return Ok(());
        }
        let (combinations, exhaustive) = self.template_combinations();
        // The specimen draw (the empty id), which the key without a student shows.
        let specimen = [self.draw_index("")];
        let drawn_names: Vec<&str> = self
            .drawn
            .iter()
            .map(|&i| self.sources[i].0.as_str())
            .collect();
        let mut inline: BTreeMap<String, Expr> = BTreeMap::new();
        for (&i, e) in &self.computed {
            let flat = e.substitute(&inline);
            inline.insert(self.sources[i].0.clone(), flat);
        }
        let counts = self.counts();
        let tables: Vec<Vec<f64>> = self
            .drawn
            .iter()
            .zip(counts.iter().copied())
            .map(|(&i, n)| (0..n).map(|k| self.float_value(i, k)).collect())
            .collect();
        let mut floats = vec![0.0; drawn_names.len()];
        let mut nudged = vec![0.0; drawn_names.len()];
        let mut scratch = Scratch::default();
        let mut exact_checks = 0usize;
        let mut undecided = false;
        let templates = std::iter::once((
            self.statement.as_ref(),
            exercise.line_of("statement"),
            "statement",
            Scope::Exercise,
        ))
        .chain(self.prompts.iter().enumerate().map(|(i, t)| {
            let part = &exercise.parts[i];
            (
                t.as_ref(),
                part.line_of("prompt"),
                "prompt",
                Scope::Part {
                    index: i + 1,
                    id: Some(part.id.clone()),
                },
            )
        }));
        for (template, line, key, scope) in templates {
            let Some(template) = template else { continue };
            for expr in template.placeholders() {
                // A drawn name alone is an exact rational: it has a value.
                if matches!(expr, Expr::Sym(n) if drawn_names.contains(&n.as_str())) {
                    continue;
                }
                let flat = expr.substitute(&inline);
                let read = flat.symbols();
                let reads: Vec<usize> = (0..drawn_names.len())
                    .filter(|&k| read.contains(drawn_names[k]))
                    .collect();
                let program = Program::compile(&flat, &drawn_names).ok();
                let mut seen = Seen::new(&reads, &counts);
                for index in specimen.iter().chain(combinations.iter()) {
                    if !seen.first(index) {
                        continue;
                    }
                    if let Some(program) = &program {
                        for (k, ((f, g), table)) in
                            floats.iter_mut().zip(&mut nudged).zip(&tables).enumerate()
                        {
                            *f = table[index[k] as usize];
                            // A different nudge for each name, so that a
                            // difference of two of them moves too.
                            *g = *f * (1.0 + 1e-9 * (1.0 + 0.618_033_988_7 * k as f64));
                        }
                        let v = program.eval_with(&floats, &mut scratch);
                        let w = program.eval_with(&nudged, &mut scratch);
                        if v.is_finite()
                            && w.is_finite()
                            && (v - w).abs() <= 1e-4 * v.abs().max(w.abs())
                        {
                            continue;
                        }
                    }
                    if exact_checks >= EXACT_TEMPLATE_CHECKS {
                        undecided = true;
                        continue;
                    }
                    exact_checks += 1;
                    let variant = self.variant_at(index);
                    if let Some(problem) = placeholder_without_value(expr, &variant.map()) {
                        return Err(ExerciseError::BadTemplate {
                            file: exercise.file.clone(),
                            line,
                            scope,
                            key: key.to_string(),
                            placeholder: problem.placeholder,
                            why: format!("{} (with {})", problem.why, shown_values(&variant)),
                        });
                    }
                }
            }
        }
        self.templates_checked = exhaustive && !undecided;
        Ok(())
    }

    /// The first placeholder of the statement, or of the statement and part
    /// `part`'s prompt (every prompt when `part` is `None`), that has no finite
    /// value in `variant`, as the loader's error for it. Always `None` when the
    /// loader checked every combination ([`Drawer::templates_checked`]).
    pub fn template_problem(
        &self,
        exercise: &Exercise,
        variant: &Variant,
        part: Option<usize>,
    ) -> Option<ExerciseError> {
        if self.templates_checked {
            return None;
        }
        let values = variant.map();
        let statement = std::iter::once((
            self.statement.as_ref(),
            exercise.line_of("statement"),
            "statement",
            Scope::Exercise,
        ));
        let prompts = self
            .prompts
            .iter()
            .enumerate()
            .filter(|(i, _)| part.is_none_or(|p| p == *i))
            .map(|(i, t)| {
                let part = &exercise.parts[i];
                (
                    t.as_ref(),
                    part.line_of("prompt"),
                    "prompt",
                    Scope::Part {
                        index: i + 1,
                        id: Some(part.id.clone()),
                    },
                )
            });
        statement
            .chain(prompts)
            .find_map(|(template, line, key, scope)| {
                let problem = template?.first_without_value(&values)?;
                Some(ExerciseError::BadTemplate {
                    file: exercise.file.clone(),
                    line,
                    scope,
                    key: key.to_string(),
                    placeholder: problem.placeholder,
                    why: format!("{} (with {})", problem.why, shown_values(variant)),
                })
            })
    }

    /// Whether every computed value is finite at `index`.
    fn computed_finite(&self, index: &[u64]) -> bool {
        self.computed_finite_at(&self.floats_at(index), &mut Scratch::default())
    }

    /// The drawn values at grid `index` as doubles, in the order of `drawn`.
    fn floats_at(&self, index: &[u64]) -> Vec<f64> {
        self.drawn
            .iter()
            .zip(index)
            .map(|(&i, &k)| self.float_value(i, k))
            .collect()
    }

    /// [`Drawer::computed_finite`] with the drawn values as doubles.
    fn computed_finite_at(&self, floats: &[f64], scratch: &mut Scratch) -> bool {
        self.computed_programs
            .iter()
            .all(|p| p.eval_with(floats, scratch).is_finite())
    }

    fn random_index(&self, rng: &mut Rng, counts: &[u64]) -> Vec<u64> {
        counts.iter().map(|&n| below(rng, n)).collect()
    }

    /// The drawn names' exact values at grid `index`.
    fn drawn_values(&self, index: &[u64]) -> Vec<(usize, Expr)> {
        self.drawn
            .iter()
            .zip(index)
            .map(|(&i, &k)| {
                let value = self.sources[i]
                    .1
                    .value(k)
                    .unwrap_or_else(crate::symbolic::Number::zero);
                (i, Expr::Num(value))
            })
            .collect()
    }

    /// The value of source `i` at grid index `k` as a double: its exact value,
    /// rounded once.
    fn float_value(&self, i: usize, k: u64) -> f64 {
        self.sources[i]
            .1
            .value(k)
            .unwrap_or_else(crate::symbolic::Number::zero)
            .to_f64()
    }

    /// Whether the combination at `index` satisfies every condition and gives finite
    /// computed values.
    fn accepts(&self, index: &[u64], exact: &Exact) -> bool {
        self.verdict(index, exact) == Verdict::Accepted
    }

    /// What becomes of the combination at `index`.
    fn verdict(&self, index: &[u64], exact: &Exact) -> Verdict {
        self.verdict_at(
            index,
            &self.floats_at(index),
            &mut Scratch::default(),
            exact,
        )
    }

    /// Whether some condition that floating point decides clearly at `floats` fails
    /// there: such a combination is refused by `require` whatever else it gives.
    fn clearly_unmet(&self, floats: &[f64], scratch: &mut Scratch) -> bool {
        self.conditions.iter().any(|c| {
            let d = c.program.eval_with(floats, scratch);
            let size = c.scale.eval_with(floats, scratch);
            if !(d.is_finite() && d.abs() > 1e-9 * size) {
                return false;
            }
            d.partial_cmp(&0.0).is_some_and(|sign| !c.op_holds(sign))
        })
    }

    /// [`Drawer::verdict`] with the drawn values at `index` given as doubles
    /// (`floats`), and registers to evaluate in. A condition on its boundary is decided
    /// exactly, within `exact`'s budget; once it has run out, such a combination is
    /// refused.
    fn verdict_at(
        &self,
        index: &[u64],
        floats: &[f64],
        scratch: &mut Scratch,
        exact: &Exact,
    ) -> Verdict {
        if let Some(j) = self
            .computed_programs
            .iter()
            .position(|p| !p.eval_with(floats, scratch).is_finite())
        {
            // A combination that `require` refuses anyway is not narrowed by the
            // value (a condition on the drawn names is how a file excludes them).
            return if self.clearly_unmet(floats, scratch) {
                Verdict::Unmet
            } else {
                Verdict::NotFinite(j)
            };
        }
        // The exact values, built only when a condition sits on its boundary.
        let mut values: Option<BTreeMap<String, Expr>> = None;
        let mut exact_values = || -> BTreeMap<String, Expr> {
            values
                .get_or_insert_with(|| {
                    let mut map: BTreeMap<String, Expr> = self
                        .drawn_values(index)
                        .iter()
                        .map(|(i, e)| (self.sources[*i].0.clone(), e.clone()))
                        .collect();
                    for (i, e) in &self.computed {
                        let v = crate::symbolic::simplify::run(
                            &e.substitute(&map),
                            &Assumptions::default(),
                            &exact.budget,
                        )
                        .expr;
                        map.insert(self.sources[*i].0.clone(), v);
                    }
                    map
                })
                .clone()
        };
        for (n, c) in self.conditions.iter().enumerate() {
            let d = c.program.eval_with(floats, scratch);
            let size = c.scale.eval_with(floats, scratch);
            let sign = if d.is_finite() && d.abs() > 1e-9 * size {
                d.partial_cmp(&0.0)
            } else {
                // On the boundary in floating point: decide exactly, once for
                // each value of what the condition reads.
                let key = (n, c.reads.iter().map(|&k| index[k]).collect::<Vec<_>>());
                let known = exact.decided.borrow().get(&key).copied();
                if let Some(sign) = known {
                    sign
                } else {
                    let values = exact_values();
                    let sign = exact_sign(
                        &Expr::minus(c.lhs.substitute(&values), c.rhs.substitute(&values)),
                        &exact.budget,
                    );
                    // A decision the budget cut short is not one.
                    if !exact.exhausted() {
                        exact.decided.borrow_mut().insert(key, sign);
                    }
                    sign
                }
            };
            match sign {
                // Undecided because the budget ran out: the search says so itself.
                None if exact.exhausted() => return Verdict::Unmet,
                None => return Verdict::Undefined(n),
                Some(sign) if !c.op_holds(sign) => return Verdict::Unmet,
                Some(_) => {}
            }
        }
        Verdict::Accepted
    }

    /// The draw of `student`.
    pub fn draw(&self, student: &str) -> Variant {
        if !self.draws() {
            return Variant { values: Vec::new() };
        }
        self.variant_at(&self.draw_index(student))
    }

    /// The grid indexes of `student`'s draw.
    fn draw_index(&self, student: &str) -> Vec<u64> {
        let mut rng = Rng::new(seed_of(&["draw", &self.seed, &self.exercise, student]));
        let counts = self.counts();
        let exact = Exact::new(DRAW_WORK);
        let index = match &self.feasible {
            Some(list) => list[below(&mut rng, list.len() as u64) as usize].clone(),
            None if self.conditions.is_empty() && self.computed.is_empty() => {
                self.random_index(&mut rng, &counts)
            }
            None => {
                let mut found = None;
                for _ in 0..ATTEMPTS {
                    let index = self.random_index(&mut rng, &counts);
                    if self.accepts(&index, &exact) {
                        found = Some(index);
                        break;
                    }
                    if exact.exhausted() {
                        break;
                    }
                }
                found.unwrap_or_else(|| {
                    let k = below(&mut rng, self.fallbacks.len().max(1) as u64) as usize;
                    self.fallbacks
                        .get(k)
                        .cloned()
                        .unwrap_or_else(|| vec![0; counts.len()])
                })
            }
        };
        index
    }

    fn variant_at(&self, index: &[u64]) -> Variant {
        let mut map: BTreeMap<String, Expr> = BTreeMap::new();
        for (i, e) in self.drawn_values(index) {
            map.insert(self.sources[i].0.clone(), e);
        }
        let mut values = Vec::with_capacity(self.sources.len());
        for (i, (name, _)) in self.sources.iter().enumerate() {
            let value = match self.computed.get(&i) {
                Some(e) => {
                    let v = simplify(&e.substitute(&map));
                    map.insert(name.clone(), v.clone());
                    v
                }
                None => map.get(name).cloned().unwrap_or_else(|| Expr::int(0)),
            };
            values.push((name.clone(), value));
        }
        Variant { values }
    }

    /// The statement with `variant`'s values filled in (the file's text when the
    /// exercise draws nothing).
    pub fn statement(&self, exercise: &Exercise, variant: &Variant) -> Option<String> {
        match &self.statement {
            Some(t) => Some(t.render(&variant.map())),
            None => exercise.statement.clone(),
        }
    }

    /// Part `index`'s prompt with `variant`'s values filled in.
    pub fn prompt(&self, exercise: &Exercise, index: usize, variant: &Variant) -> Option<String> {
        match self.prompts.get(index).and_then(Option::as_ref) {
            Some(t) => Some(t.render(&variant.map())),
            None => exercise.parts.get(index).and_then(|p| p.prompt.clone()),
        }
    }

    /// The names of the draw that part `part` reads (directly, or through a computed
    /// value it reads), in file order: two students whose values of these agree share
    /// the part's reference and every answer read against it.
    pub fn relevant(&self, part: &Part) -> Vec<usize> {
        let used = symbols_of(part);
        let mut needed: BTreeSet<usize> = BTreeSet::new();
        let position = |name: &str| self.sources.iter().position(|(n, _)| n == name);
        let mut stack: Vec<usize> = match &used {
            Some(used) => used.iter().filter_map(|n| position(n)).collect(),
            // A part whose expressions do not read is prepared per whole draw.
            None => (0..self.sources.len()).collect(),
        };
        while let Some(i) = stack.pop() {
            if needed.insert(i) {
                if let Some(e) = self.computed.get(&i) {
                    stack.extend(e.symbols().iter().filter_map(|n| position(n)));
                }
            }
        }
        needed.into_iter().collect()
    }
}

/// Equations read a run of letters as a product of known letters (`Rm` is R·m), so a
/// drawn name of several letters cannot appear in one; the loader says so rather than
/// leave a stray symbol for the grader to find.
fn split_in_equations(
    exercise: &Exercise,
    sources: &[(String, DrawSource)],
) -> Result<(), ExerciseError> {
    let words = |text: &str| -> BTreeSet<String> {
        text.split(|c: char| !(c.is_alphanumeric() || c == '_'))
            .filter(|w| !w.is_empty())
            .map(str::to_string)
            .collect()
    };
    for part in &exercise.parts {
        let equation = match &part.spec {
            PartSpec::Function { equation, .. }
            | PartSpec::Regime { equation, .. }
            | PartSpec::Roots { equation, .. } => equation.clone(),
            PartSpec::General { equation, .. } => Some(equation.clone()),
            PartSpec::Equation { answer } => Some(answer.clone()),
            _ => None,
        };
        let Some(equation) = equation else { continue };
        let used = words(&equation);
        for (i, (name, _)) in sources.iter().enumerate() {
            let letters_only = name.chars().count() > 1 && name.chars().all(char::is_alphabetic);
            if letters_only && used.contains(name) {
                let line = exercise
                    .draw
                    .as_ref()
                    .and_then(|d| d.entries.get(i))
                    .map_or(exercise.line, |e| e.line);
                return Err(ExerciseError::BadName {
                    file: exercise.file.clone(),
                    line,
                    scope: Scope::Draw,
                    key: format!("draw.{name}"),
                    name: name.clone(),
                    why: "is used in an equation, where a run of letters reads as a product (`Rm` is R·m); name it with one letter, or add a digit or `_` (`R_m`, `x0`)",
                });
            }
        }
    }
    Ok(())
}

/// The symbols a part's expressions name, or `None` when one does not read.
fn symbols_of(part: &Part) -> Option<BTreeSet<String>> {
    let mut out = BTreeSet::new();
    let expression = |text: &str, out: &mut BTreeSet<String>| -> Option<()> {
        let e = read_expression(text, &Context::open(Mode::Expression)).ok()?;
        out.extend(e.value.symbols());
        Some(())
    };
    let equation = |text: &str, out: &mut BTreeSet<String>| -> Option<()> {
        let e = read_equation(text, &Context::open(Mode::Equation)).ok()?;
        out.extend(e.value.lhs.symbols());
        out.extend(e.value.rhs.symbols());
        Some(())
    };
    let answer = |text: &str, out: &mut BTreeSet<String>| -> Option<()> {
        let e = crate::syntax::read_answer(text, &Context::open(Mode::Answer)).ok()?;
        out.extend(e.value.symbols());
        Some(())
    };
    let params = |p: &BTreeMap<String, String>, out: &mut BTreeSet<String>| -> Option<()> {
        for v in p.values() {
            expression(v, out)?;
        }
        Some(())
    };
    match &part.spec {
        PartSpec::Function {
            equation: eq,
            x0,
            v0,
            answer: a,
            params: p,
            ..
        } => {
            if let Some(eq) = eq {
                equation(eq, &mut out)?;
            }
            for text in [x0, v0].into_iter().flatten() {
                expression(text, &mut out)?;
            }
            if let Some(a) = a {
                answer(a, &mut out)?;
            }
            params(p, &mut out)?;
        }
        PartSpec::Formula {
            answer: a, require, ..
        } => {
            expression(a, &mut out)?;
            if let Some(r) = require {
                for side in r.split(['<', '>', '=']) {
                    if !side.trim().is_empty() {
                        expression(side, &mut out)?;
                    }
                }
            }
        }
        PartSpec::Number { answer: a, .. } => expression(a, &mut out)?,
        PartSpec::Regime {
            equation: eq,
            params: p,
            ..
        } => {
            if let Some(eq) = eq {
                equation(eq, &mut out)?;
            }
            params(p, &mut out)?;
        }
        PartSpec::General {
            equation: eq,
            params: p,
        } => {
            equation(eq, &mut out)?;
            params(p, &mut out)?;
        }
        PartSpec::Roots {
            equation: eq,
            params: p,
            answer: a,
        } => {
            if let Some(eq) = eq {
                equation(eq, &mut out)?;
            }
            if let Some(a) = a {
                for item in a.split([',', ';', '±']) {
                    let item = item.trim().trim_matches(['{', '}']);
                    if !item.is_empty() {
                        let _ = expression(item, &mut out);
                    }
                }
            }
            params(p, &mut out)?;
        }
        PartSpec::Equation { answer: a } => equation(a, &mut out)?,
    }
    Some(out)
}

/// The exact sign of a constant expression, when it can be decided within `budget`:
/// exactly for rationals, else in floating point.
fn exact_sign(e: &Expr, budget: &Budget) -> Option<Ordering> {
    // Every decision costs at least the size of what it decides and the exact values
    // built for it, which the simplifier does not count (about 5 µs for `m = m + 1`).
    budget.charge(EXACT_DECISION + e.size() as u64).ok()?;
    let done = crate::symbolic::simplify::run(e, &Assumptions::default(), budget);
    if done.stop == crate::symbolic::simplify::StopReason::OutOfWork {
        return None;
    }
    let s = done.expr;
    if let Expr::Num(n) = &s {
        return Some(n.cmp(&crate::symbolic::Number::zero()));
    }
    let v = eval_real(&s, &Default::default()).ok()?;
    if !v.is_finite() {
        return None;
    }
    if v.abs() <= 1e-12 {
        return Some(Ordering::Equal);
    }
    v.partial_cmp(&0.0)
}

/// A uniform integer below `n` (Lemire's multiply-shift: the same on every platform).
fn below(rng: &mut Rng, n: u64) -> u64 {
    if n <= 1 {
        return 0;
    }
    ((u128::from(rng.next_u64()) * u128::from(n)) >> 64) as u64
}

/// What a student is handed: an exercise with their numbers filled in.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Sheet {
    /// The exercise id.
    pub id: String,
    /// Its title.
    pub title: String,
    /// Where it comes from.
    pub source: Option<String>,
    /// The statement, filled in.
    pub statement: Option<String>,
    /// The student's values, (name, exact text), in file order (empty without a draw).
    pub values: Vec<(String, String)>,
    /// The parts.
    pub parts: Vec<SheetPart>,
}

/// One part of a [`Sheet`].
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct SheetPart {
    /// The part id (what submissions name).
    pub id: String,
    /// Its kind.
    pub kind: super::exercise::Kind,
    /// Its points.
    pub points: f64,
    /// The prompt, filled in.
    pub prompt: Option<String>,
    /// The unit the answer is asked in, for number parts.
    pub unit: Option<String>,
}

/// `exercise` as `student` sees it (as the file gives it when it draws nothing).
///
/// # Errors
///
/// The exercise's error when its `[draw]` does not load, and the message of
/// [`sheet_with`] when a placeholder has no value for the student's numbers.
pub fn sheet(exercise: &Exercise, student: &str) -> Result<Sheet, String> {
    sheet_with(
        exercise,
        &Drawer::new(exercise).map_err(|e| e.to_string())?,
        student,
    )
}

/// [`sheet`] with the exercise's drawer at hand (for a whole roster: reading the
/// `[draw]` table, and searching it for `require`, is done once).
///
/// # Errors
///
/// A placeholder of the statement or a prompt that has no finite value for
/// the student's numbers (possible only where the loader could not check every
/// combination, [`Drawer::templates_checked`]): the message names the student,
/// the exercise and the placeholder, and no sheet is made.
pub fn sheet_with(exercise: &Exercise, drawer: &Drawer, student: &str) -> Result<Sheet, String> {
    let variant = drawer.draw(student);
    if let Some(problem) = drawer.template_problem(exercise, &variant, None) {
        return Err(format!(
            "student `{student}`'s version of exercise `{}` cannot be filled in: {problem}",
            exercise.id
        ));
    }
    Ok(Sheet {
        id: exercise.id.clone(),
        title: exercise.title.clone(),
        source: exercise.source.clone(),
        statement: drawer.statement(exercise, &variant),
        values: variant.texts(),
        parts: exercise
            .parts
            .iter()
            .enumerate()
            .map(|(i, p)| SheetPart {
                id: p.id.clone(),
                kind: p.kind(),
                points: p.points,
                prompt: drawer.prompt(exercise, i, &variant),
                unit: match &p.spec {
                    PartSpec::Number { unit, .. } => unit.clone(),
                    _ => None,
                },
            })
            .collect(),
    })
}

/// `m = 5, k = 10`: a draw's values, for messages.
fn shown_values(variant: &Variant) -> String {
    variant
        .texts()
        .iter()
        .map(|(n, v)| format!("{n} = {v}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// `params` with the drawn `values` added (exact text), for the solver: what a part's
/// equation is solved with for one student.
pub fn params_with(
    params: &BTreeMap<String, String>,
    values: &BTreeMap<String, Expr>,
) -> Vec<(String, String)> {
    let mut all = params.clone();
    for (name, value) in values {
        all.entry(name.clone()).or_insert_with(|| ascii(value));
    }
    all.into_iter().collect()
}
