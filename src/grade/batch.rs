//! Grading a class, streaming: rows go into a [`Class`] one at a time and
//! are kept in a compact form (names and answers interned, about 32 bytes a
//! row besides the distinct texts); [`Class::plan`] fixes the report's order
//! and which exercises are graded; [`Plan::grade`] then checks the rows a
//! chunk at a time, in report order, and hands each chunk of [`Graded`] rows
//! to the caller, which writes it out and drops it. Memory is therefore
//! about the size of the submissions, not of the report.
//!
//! Every submitted row gets a graded row (an unreadable line, an unknown
//! exercise or part, an empty answer included, each with its reason and
//! score 0), and every part of a graded exercise that a student left out
//! gets a row too. The exercises graded are those that appear in the
//! submissions, or the assignment named with [`Assignment::Exercises`].
//!
//! Work is parallel (rayon); identical answers to the same part are read and
//! compiled once (a bounded cache, [`CACHE_LIMIT`]). The order of the rows
//! is fixed (student, then exercise and part in file order, then line), so
//! the same input gives the same report.
//!
//! A student who answers one part on several rows is counted once for it
//! ([`Attempts`]): by default at the last answer in the file that could be
//! read, the earlier ones reported with status [`Status::Replaced`] and
//! the later unreadable ones with [`Status::NotCounted`]. Counting the best
//! one instead would pay for listing every guess (all four regime names).

use super::prepare::{PreparedExercise, PreparedPart, Reference};
use super::submission::{Problem, Row};
use super::variant::Draws;
use crate::check::function::PreparedAnswer;
use crate::check::{AnswerError, Feedback, FeedbackPolicy, Outcome};
use crate::syntax::diagnostic::{abbreviate, ECHO_LIMIT};
use rayon::prelude::*;
use std::collections::HashMap;
use std::ops::ControlFlow;
use std::sync::atomic::{AtomicBool, Ordering as AtomicOrdering};
use std::sync::Arc;

/// What happened to a row.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// The answer was checked.
    Graded,
    /// The student submitted nothing for this part.
    Missing,
    /// The row could not be graded (unreadable, unknown exercise or part,
    /// an exercise outside the assignment).
    Error,
    /// The answer was checked, but the student answered the same part again
    /// on a later line, which counts instead ([`Attempts::Last`]): score 0,
    /// the checked answer's verdict and feedback kept. (A later line that
    /// cannot be read, or an empty answer, replaces nothing.)
    Replaced,
    /// The answer was checked and could not be read (it does not parse, it
    /// is empty, it names no regime), so it is no attempt
    /// ([`Attempts::Last`]): an earlier answer to the same part counts
    /// instead. Score 0, the reason it could not be read kept.
    NotCounted,
}

/// Which of several answers a student gave to one part counts.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Attempts {
    /// The last, by line, that could be read: a resubmission replaces what
    /// came before, and the earlier rows are [`Status::Replaced`]. An answer
    /// that cannot be read ([`Outcome::was_read`]) is no attempt (STACK's
    /// convention for an invalid answer): it replaces nothing, and is
    /// [`Status::NotCounted`] when an earlier answer counts. An answer
    /// refused as too complex was read, and is an attempt.
    #[default]
    Last,
    /// The best scored: a resubmission never lowers a grade, but a student
    /// may list guesses and keep whichever is right.
    Best,
}

impl Status {
    /// The name used in reports.
    pub fn name(self) -> &'static str {
        match self {
            Status::Graded => "graded",
            Status::Missing => "missing",
            Status::Error => "error",
            Status::Replaced => "replaced",
            Status::NotCounted => "not_counted",
        }
    }
}

/// One row of the report. Not serialized as it is: its feedback holds the
/// reference's values, which only the report's renderers may show, under
/// the row's policy.
#[derive(Clone, Debug, PartialEq)]
pub struct Graded {
    /// The row's exercise and part as indices into the exercises (file
    /// order), when they are known.
    pub position: Option<(usize, usize)>,
    /// The submissions line, for submitted rows.
    pub line: Option<usize>,
    /// Who.
    pub student: String,
    /// Which exercise.
    pub exercise: String,
    /// Which part.
    pub part: String,
    /// The answer as submitted.
    pub answer: Option<String>,
    /// What happened.
    pub status: Status,
    /// Points earned.
    pub score: f64,
    /// Points possible: what the part is worth (0 when the row names no
    /// graded part).
    pub max_score: f64,
    /// `score / max_score`, 0 to 1 (0 when `max_score` is 0).
    pub fraction: f64,
    /// Whether the answer is right.
    pub correct: bool,
    /// How the answer was read, cut to [`ECHO_LIMIT`] characters.
    pub interpreted: Option<String>,
    /// Feedback, most important first, as typed values (the report writes
    /// them under `policy`).
    pub feedback: Vec<Feedback>,
    /// How much of the feedback the student sees.
    pub policy: FeedbackPolicy,
    /// The student's own values, for an exercise with a `[draw]`: (name,
    /// exact value) in the file's order.
    pub draw: Option<Vec<(String, String)>>,
}

/// Which exercises are graded.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Assignment {
    /// Those some row of the submissions names (by a known exercise id).
    Appearing,
    /// These, by id. Rows for other exercises are error rows (not counted);
    /// parts of these that a student left out get "no answer" rows.
    Exercises(Vec<String>),
}

/// The most prepared answers kept at once. A class has a few hundred
/// distinct answers per part, which all fit; a file of millions of distinct
/// answers is read again chunk by chunk instead of held.
pub const CACHE_LIMIT: usize = 20_000;

/// The most heap bytes the prepared answers kept at once may hold
/// ([`PreparedAnswer::heap_bytes`]). A class's readings are a few kB each
/// (20,000 of them ~50 MB); thousands of distinct answers of 10,000 bytes,
/// which compile to programs of hundreds of kB each, would otherwise be
/// gigabytes under the count limit alone.
pub const CACHE_BYTES: usize = 128 << 20;

/// How many report rows are checked together (in parallel) before they are
/// handed on.
const CHUNK: usize = 8192;

/// A chunk also closes once its answers' text passes this many bytes, so
/// that the readings of one chunk stay within memory however long the
/// answers are (a class's ~70-byte answers fill 8,192 rows with ~0.6 MB).
const CHUNK_TEXT: usize = 1 << 20;

const NONE: u32 = u32::MAX;

/// Distinct strings, numbered in order of first appearance.
#[derive(Default)]
struct Interner {
    map: HashMap<Box<str>, u32>,
}

impl Interner {
    fn intern(&mut self, s: &str) -> u32 {
        if let Some(&id) = self.map.get(s) {
            return id;
        }
        // Ids are u32: more than four billion distinct names cannot come
        // from a file this program can read in memory anyway.
        let id = u32::try_from(self.map.len()).unwrap_or(NONE - 1);
        self.map.insert(s.into(), id);
        id
    }

    fn into_vec(self) -> Vec<Box<str>> {
        let mut v: Vec<(u32, Box<str>)> = self.map.into_iter().map(|(s, i)| (i, s)).collect();
        v.sort_unstable_by_key(|(i, _)| *i);
        v.into_iter().map(|(_, s)| s).collect()
    }
}

#[derive(Clone, Copy, Debug)]
struct Entry {
    line: usize,
    /// Student id, or [`NONE`] for a row whose student could not be read.
    student: u32,
    what: What,
}

#[derive(Clone, Copy, Debug)]
enum What {
    /// A readable row for a known part: exercise and part indices, the
    /// answer's text id.
    Answer { e: u32, p: u32, answer: u32 },
    /// A readable row whose exercise or part is unknown (text ids).
    Unknown {
        exercise: u32,
        part: u32,
        answer: u32,
    },
    /// An unreadable row: an index into [`Class::bad`].
    Bad { index: u32 },
}

/// What is kept of an unreadable row.
struct BadEntry {
    problem: Problem,
    /// Text ids, or [`NONE`].
    exercise: u32,
    part: u32,
    /// The part, when the exercise and part it names are known.
    located: Option<(u32, u32)>,
}

/// A student id as a person reads it: in lower case, without whitespace and
/// without the characters that show nothing (zero-width spaces and joiners,
/// the word joiner, a byte-order mark, soft hyphens).
fn look_alike_key(name: &str) -> String {
    name.chars()
        .filter(|c| {
            !c.is_whitespace()
                && !matches!(c, '\u{200B}'..='\u{200F}' | '\u{2060}'..='\u{2064}' | '\u{FEFF}' | '\u{AD}')
        })
        .flat_map(char::to_lowercase)
        .collect()
}

/// A class being read: add rows with [`Class::push`], then [`Class::plan`].
pub struct Class<'e> {
    exercises: &'e [PreparedExercise],
    index: HashMap<&'e str, usize>,
    students: Interner,
    texts: Interner,
    entries: Vec<Entry>,
    bad: Vec<BadEntry>,
    appears: Vec<bool>,
}

impl<'e> Class<'e> {
    /// An empty class to be graded against `exercises`.
    pub fn new(exercises: &'e [PreparedExercise]) -> Class<'e> {
        Class {
            exercises,
            index: exercises
                .iter()
                .enumerate()
                .map(|(i, e)| (e.id.as_str(), i))
                .collect(),
            students: Interner::default(),
            texts: Interner::default(),
            entries: Vec::new(),
            bad: Vec::new(),
            appears: vec![false; exercises.len()],
        }
    }

    /// Makes `name` a student of the class even without rows: a blank
    /// submission still gets a row for every part.
    pub fn add_student(&mut self, name: &str) {
        if !name.is_empty() {
            self.students.intern(name);
        }
    }

    /// The exercises the class is graded against.
    pub fn exercises(&self) -> &'e [PreparedExercise] {
        self.exercises
    }

    /// The number of named students so far.
    pub fn students(&self) -> usize {
        self.students.map.len()
    }

    /// Groups of distinct student ids that look alike: equal but for case,
    /// spaces and invisible characters (`alice`, `Alice`, `alice` with a
    /// zero-width space). They are different students, with different
    /// numbers, which is seldom what a class meant; the command warns. Each
    /// group is sorted, and the groups are sorted by their first id.
    pub fn look_alike_students(&self) -> Vec<Vec<String>> {
        let mut groups: HashMap<String, Vec<String>> = HashMap::new();
        for name in self.students.map.keys() {
            groups
                .entry(look_alike_key(name))
                .or_default()
                .push(name.to_string());
        }
        let mut alike: Vec<Vec<String>> = groups
            .into_values()
            .filter(|group| group.len() > 1)
            .map(|mut group| {
                group.sort();
                group
            })
            .collect();
        alike.sort();
        alike
    }

    /// The number of rows pushed.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// Whether no row was pushed.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// Whether rows were read and none of them names an exercise that was
    /// loaded (the wrong `--exercises`, most likely): every row is then an
    /// error row, which the command should not report as a graded class.
    pub fn names_no_loaded_exercise(&self) -> bool {
        let read_rows = !self.entries.is_empty() || !self.bad.is_empty();
        read_rows && !self.appears.contains(&true)
    }

    /// The exercise ids rows name that were not loaded, each once, in the
    /// order of their first row: for a front end to say where they may be
    /// (an exercise of a built-in set the command was not given).
    pub fn unknown_exercises(&self) -> Vec<&str> {
        // Text id → order of first appearance (a hostile file may name many).
        let mut order: HashMap<u32, usize> = HashMap::new();
        for entry in &self.entries {
            if let What::Unknown { exercise, .. } = entry.what {
                let next = order.len();
                order.entry(exercise).or_insert(next);
            }
        }
        if order.is_empty() {
            return Vec::new();
        }
        let mut names: Vec<(usize, &str)> = self
            .texts
            .map
            .iter()
            .filter_map(|(text, id)| Some((*order.get(id)?, &**text)))
            .filter(|(_, name)| !self.index.contains_key(name))
            .collect();
        names.sort_unstable();
        names.into_iter().map(|(_, name)| name).collect()
    }

    fn locate(&mut self, exercise: &str, part: &str) -> Option<(u32, u32)> {
        let &e = self.index.get(exercise)?;
        self.appears[e] = true;
        let p = self.exercises[e].parts.iter().position(|x| x.id == part)?;
        Some((e as u32, p as u32))
    }

    fn student(&mut self, name: &str) -> u32 {
        if name.is_empty() {
            NONE
        } else {
            self.students.intern(name)
        }
    }

    /// Adds one row of the submissions.
    pub fn push(&mut self, row: Row) {
        let what = match &row.content {
            Ok(s) => {
                let student = self.student(&s.student);
                let answer = self.texts.intern(&s.answer);
                let what = match self.locate(&s.exercise, &s.part) {
                    Some((e, p)) => What::Answer { e, p, answer },
                    None => What::Unknown {
                        exercise: self.texts.intern(&s.exercise),
                        part: self.texts.intern(&s.part),
                        answer,
                    },
                };
                (student, what)
            }
            Err(bad) => {
                let student = self.student(bad.student.as_deref().unwrap_or(""));
                let exercise = bad.exercise.as_deref().unwrap_or("");
                let part = bad.part.as_deref().unwrap_or("");
                let located = self.locate(exercise, part);
                let text = |texts: &mut Interner, s: &str| {
                    if s.is_empty() {
                        NONE
                    } else {
                        texts.intern(s)
                    }
                };
                let entry = BadEntry {
                    problem: bad.problem.clone(),
                    exercise: text(&mut self.texts, exercise),
                    part: text(&mut self.texts, part),
                    located,
                };
                let index = u32::try_from(self.bad.len()).unwrap_or(NONE);
                self.bad.push(entry);
                (student, What::Bad { index })
            }
        };
        self.entries.push(Entry {
            line: row.line,
            student: what.0,
            what: what.1,
        });
    }

    /// Fixes the exercises graded and the report's order. Fails when the
    /// assignment names an exercise that is not loaded.
    pub fn plan(self, assignment: &Assignment) -> Result<Plan<'e>, String> {
        let graded = match assignment {
            Assignment::Appearing => self.appears.clone(),
            Assignment::Exercises(ids) => {
                let mut graded = vec![false; self.exercises.len()];
                for id in ids {
                    match self.index.get(id.as_str()) {
                        Some(&e) => graded[e] = true,
                        None => {
                            return Err(format!(
                                "--assignment names `{id}`, which is not an exercise; the exercises are {}",
                                known(self.exercises)
                            ))
                        }
                    }
                }
                graded
            }
        };
        let names = self.students.into_vec();
        // Ranks by name, so the report is in student order.
        let mut order: Vec<u32> = (0..names.len() as u32).collect();
        order.sort_unstable_by(|&a, &b| names[a as usize].cmp(&names[b as usize]));
        let mut rank = vec![0u32; names.len()];
        for (r, &id) in order.iter().enumerate() {
            rank[id as usize] = r as u32;
        }
        let mut entries = self.entries;
        let bad = self.bad;
        // Lines are unique, so this order is total and the sort need not be
        // stable (a stable sort would allocate a copy of every entry).
        entries.par_sort_unstable_by_key(|entry| {
            let student = match entry.student {
                NONE => u32::MAX,
                id => rank[id as usize],
            };
            (student, position(entry, &bad), entry.line)
        });
        // From here a student's id is their rank.
        for entry in &mut entries {
            if entry.student != NONE {
                entry.student = rank[entry.student as usize];
            }
        }
        let mut names: Vec<Option<Box<str>>> = names.into_iter().map(Some).collect();
        let students: Vec<Box<str>> = order
            .iter()
            .map(|&id| names[id as usize].take().unwrap_or_default())
            .collect();
        // Every student's own draw of the graded exercises that have one, with
        // the references prepared once per distinct draw of what each part
        // reads.
        let named: Vec<&str> = students.iter().map(|s| &**s).collect();
        let draws = Draws::new(self.exercises, &named, &graded);
        Ok(Plan {
            attempts: Attempts::default(),
            stop: None,
            exercises: self.exercises,
            index: self.index,
            graded,
            draws,
            students,
            texts: self.texts.into_vec(),
            entries,
            bad,
        })
    }
}

fn known(exercises: &[PreparedExercise]) -> String {
    exercises
        .iter()
        .map(|e| e.id.as_str())
        .collect::<Vec<_>>()
        .join(", ")
}

/// The part an entry is sorted under: its exercise and part when known.
fn position(entry: &Entry, bad: &[BadEntry]) -> (u32, u32) {
    match entry.what {
        What::Answer { e, p, .. } => (e, p),
        What::Bad { index } => bad
            .get(index as usize)
            .and_then(|b| b.located)
            .unwrap_or((NONE, NONE)),
        What::Unknown { .. } => (NONE, NONE),
    }
}

/// A class ready to grade, in report order.
pub struct Plan<'e> {
    attempts: Attempts,
    /// Set by another thread to stop grading ([`Plan::stopping_when`]).
    stop: Option<Arc<AtomicBool>>,
    exercises: &'e [PreparedExercise],
    index: HashMap<&'e str, usize>,
    graded: Vec<bool>,
    /// The students' draws of exercises with a `[draw]`.
    draws: Draws<'e>,
    /// Names in report order (a student's id is their rank).
    students: Vec<Box<str>>,
    texts: Vec<Box<str>>,
    entries: Vec<Entry>,
    bad: Vec<BadEntry>,
}

enum Work {
    Entry(usize),
    Missing { student: u32, e: usize, p: usize },
}

enum Cached {
    Function(Result<PreparedAnswer, AnswerError>),
    Done(Outcome),
}

impl Cached {
    /// Roughly the heap bytes held (exactly for a reading's programs, which
    /// are what can be large).
    fn heap_bytes(&self) -> usize {
        /// An outcome's feedback and echoes, or an error's message.
        const SMALL: usize = 512;
        match self {
            Cached::Function(Ok(answer)) => answer.heap_bytes(),
            Cached::Function(Err(_)) | Cached::Done(_) => SMALL,
        }
    }
}

/// Exercise, part, draw slot (the student's draw of the names the part
/// reads; 0 without a draw) and answer text: what a cached reading depends
/// on.
type Key = (u32, u32, u32, u32);

impl<'e> Plan<'e> {
    /// Counts `attempts` of several answers to one part (default
    /// [`Attempts::Last`]).
    pub fn counting(mut self, attempts: Attempts) -> Plan<'e> {
        self.attempts = attempts;
        self
    }

    /// Stops [`Plan::grade`] once `stop` is set (by a server whose time for
    /// the upload is up): no further answer is read, and the chunk being
    /// checked is not handed on, so grading ends within the work budget of
    /// the answers being read at that moment.
    pub fn stopping_when(mut self, stop: Arc<AtomicBool>) -> Plan<'e> {
        self.stop = Some(stop);
        self
    }

    fn stopped(&self) -> bool {
        self.stop
            .as_ref()
            .is_some_and(|stop| stop.load(AtomicOrdering::Relaxed))
    }

    /// The exercises loaded.
    pub fn exercises(&self) -> &'e [PreparedExercise] {
        self.exercises
    }

    /// Whether exercise `e` (an index into [`Plan::exercises`]) is graded.
    pub fn is_graded(&self, e: usize) -> bool {
        self.graded.get(e).copied().unwrap_or(false)
    }

    /// The graded exercises, in file order.
    pub fn graded_exercises(&self) -> impl Iterator<Item = (usize, &'e PreparedExercise)> + '_ {
        self.exercises
            .iter()
            .enumerate()
            .filter(|(e, _)| self.graded[*e])
    }

    /// The points a student can earn: the sum over the graded exercises.
    pub fn possible(&self) -> f64 {
        self.graded_exercises()
            .flat_map(|(_, e)| e.parts.iter())
            .map(|p| p.points)
            .sum()
    }

    /// The number of named students.
    pub fn students(&self) -> usize {
        self.students.len()
    }

    /// The number of rows submitted (records read, bad ones included).
    pub fn submitted(&self) -> usize {
        self.entries.len()
    }

    /// Grades every row and hands them to `sink` a chunk at a time, in
    /// report order, with each student's rows together; `sink` returns
    /// `ControlFlow::Break` to stop early (the output was closed).
    /// `progress` is told how many submitted rows are done.
    pub fn grade(
        &self,
        progress: &(dyn Fn(usize) + Sync),
        sink: &mut dyn FnMut(Vec<Graded>) -> ControlFlow<()>,
    ) {
        let graded_parts: Vec<(u32, u32)> = self
            .graded_exercises()
            .flat_map(|(e, ex)| (0..ex.parts.len()).map(move |p| (e as u32, p as u32)))
            .collect();
        let mut cache: HashMap<Key, Cached> = HashMap::new();
        let mut cache_bytes = 0;
        let mut work: Vec<Work> = Vec::with_capacity(CHUNK + graded_parts.len());
        let mut work_text = 0;
        let mut next = 0;
        let mut done = 0;
        let groups = self.students.len() + 1;
        // The chunk checked last, not yet handed on: the caller writes it
        // while the next one is checked (writing is serial; checking would
        // otherwise wait for it).
        let mut pending: Option<Vec<Graded>> = None;
        for student in 0..groups as u32 {
            let start = next;
            let named = (student as usize) < self.students.len();
            let id = if named { student } else { NONE };
            while next < self.entries.len() && self.entries[next].student == id {
                next += 1;
            }
            if named {
                self.merge_missing(student, start..next, &graded_parts, &mut work);
            } else {
                work.extend((start..next).map(Work::Entry));
            }
            work_text += self.entries[start..next]
                .iter()
                .map(|entry| match entry.what {
                    What::Answer { answer, .. } => self.text(answer).len(),
                    _ => 0,
                })
                .sum::<usize>();
            let last = student as usize + 1 == groups;
            let full = work.len() >= CHUNK || work_text >= CHUNK_TEXT;
            if full || (last && !work.is_empty()) {
                let (rows, flow) = std::thread::scope(|scope| {
                    let checking = scope.spawn(|| self.check(&work, &mut cache, &mut cache_bytes));
                    let flow = pending.take().map(&mut *sink);
                    let rows = checking
                        .join()
                        .unwrap_or_else(|panic| std::panic::resume_unwind(panic));
                    (rows, flow)
                });
                if flow.is_some_and(|f| f.is_break()) || self.stopped() {
                    return;
                }
                done += work.iter().filter(|w| matches!(w, Work::Entry(_))).count();
                work.clear();
                work_text = 0;
                progress(done);
                pending = Some(rows);
                if cache.len() > CACHE_LIMIT || cache_bytes > CACHE_BYTES {
                    cache.clear();
                    cache_bytes = 0;
                }
            }
        }
        if let Some(rows) = pending.filter(|_| !self.stopped()) {
            let _ = sink(rows);
        }
    }

    /// A student's entries with a "missing" item for each graded part they
    /// did not submit, in part order.
    fn merge_missing(
        &self,
        student: u32,
        range: std::ops::Range<usize>,
        graded_parts: &[(u32, u32)],
        work: &mut Vec<Work>,
    ) {
        let mut k = range.start;
        let at = |k: usize| position(&self.entries[k], &self.bad);
        for &(e, p) in graded_parts {
            while k < range.end && at(k) < (e, p) {
                work.push(Work::Entry(k));
                k += 1;
            }
            if k < range.end && at(k) == (e, p) {
                while k < range.end && at(k) == (e, p) {
                    work.push(Work::Entry(k));
                    k += 1;
                }
            } else {
                work.push(Work::Missing {
                    student,
                    e: e as usize,
                    p: p as usize,
                });
            }
        }
        work.extend((k..range.end).map(Work::Entry));
    }

    fn text(&self, id: u32) -> &str {
        self.texts.get(id as usize).map(|s| &**s).unwrap_or("")
    }

    fn name(&self, student: u32) -> &str {
        self.students
            .get(student as usize)
            .map(|s| &**s)
            .unwrap_or("")
    }

    /// Checks a chunk: distinct answers not yet cached are read (in
    /// parallel), then every row is checked (in parallel).
    fn check(
        &self,
        work: &[Work],
        cache: &mut HashMap<Key, Cached>,
        cache_bytes: &mut usize,
    ) -> Vec<Graded> {
        let mut keys: Vec<Key> = work
            .iter()
            .filter_map(|w| match w {
                Work::Entry(k) => match self.entries[*k].what {
                    What::Answer { e, p, answer } if self.graded[e as usize] => {
                        let student = self.name(self.entries[*k].student);
                        let (_, slot) = self.draws.part(e as usize, p as usize, student).ok()?;
                        Some((e, p, slot as u32, answer))
                    }
                    _ => None,
                },
                Work::Missing { .. } => None,
            })
            .filter(|key| !cache.contains_key(key))
            .collect();
        // Equal answers of one part next to each other (whoever's draw they
        // are checked against), so that the first reading of a text is kept
        // before the next one needs it, rather than two threads reading it at
        // once (see `syntax::kept`).
        keys.sort_unstable_by_key(|&(e, p, slot, answer)| (e, p, answer, slot));
        keys.dedup();
        let prepared: Vec<(Key, Cached)> = keys
            .into_par_iter()
            .filter_map(|key| {
                if self.stopped() {
                    return None;
                }
                let (e, p, slot, answer) = key;
                let exercise = &self.exercises[e as usize];
                let part = self.draws.slot(e as usize, p as usize, slot as usize)?;
                let answer = self.text(answer);
                let cached = match &part.reference {
                    Reference::Function(f) if !answer.trim().is_empty() => {
                        Cached::Function(f.read(answer))
                    }
                    // The other kinds' verdicts do not depend on the
                    // student: checked once, whole.
                    _ => Cached::Done(part.check(&exercise.id, "", answer)),
                };
                Some((key, cached))
            })
            .collect();
        if self.stopped() {
            // Rows whose answers were not read would each be read again.
            return Vec::new();
        }
        *cache_bytes += prepared.iter().map(|(_, c)| c.heap_bytes()).sum::<usize>();
        cache.extend(prepared);
        let cache = &*cache;
        let rows: Vec<(Graded, bool)> = work.par_iter().map(|w| self.row(w, cache)).collect();
        self.count_attempts(rows)
    }

    /// Decides, for each student's part answered on several rows, which row
    /// counts ([`Attempts::Last`]): the last whose answer was read, or, when
    /// none was, the last that is not empty (or else the last). The graded
    /// rows before it are [`Status::Replaced`], those after it (which could
    /// not be read) [`Status::NotCounted`], each saying which line counts.
    /// `rows` are in report order, each with whether its answer was read; a
    /// student's rows for a part are consecutive and all in one chunk (a
    /// chunk closes only between students), so this needs no other chunk.
    fn count_attempts(&self, rows: Vec<(Graded, bool)>) -> Vec<Graded> {
        let (mut rows, read): (Vec<Graded>, Vec<bool>) = rows.into_iter().unzip();
        if self.attempts != Attempts::Last {
            return rows;
        }
        let same = |a: &Graded, b: &Graded| {
            a.position.is_some() && a.position == b.position && a.student == b.student
        };
        let mut start = 0;
        while start < rows.len() {
            let mut end = start + 1;
            while end < rows.len() && same(&rows[start], &rows[end]) {
                end += 1;
            }
            if end - start > 1 && !rows[start].student.is_empty() {
                // Only checked answers take part; error rows replace nothing
                // and are not replaced.
                let attempts: Vec<usize> = (start..end)
                    .filter(|&i| rows[i].status == Status::Graded && rows[i].line.is_some())
                    .collect();
                let given = |i: &&usize| {
                    rows[**i]
                        .answer
                        .as_deref()
                        .is_some_and(|a| !a.trim().is_empty())
                };
                let counts = attempts
                    .iter()
                    .rfind(|i| read[**i] && given(i))
                    .or_else(|| attempts.iter().rfind(given))
                    .or(attempts.last())
                    .copied();
                if let Some(c) = counts {
                    let line = rows[c].line.unwrap_or_default();
                    for &i in &attempts {
                        let (status, note) = match i.cmp(&c) {
                            std::cmp::Ordering::Less => {
                                (Status::Replaced, Feedback::Replaced { line })
                            }
                            std::cmp::Ordering::Greater => {
                                (Status::NotCounted, Feedback::NotCounted { line })
                            }
                            std::cmp::Ordering::Equal => continue,
                        };
                        let row = &mut rows[i];
                        row.status = status;
                        row.score = 0.0;
                        row.fraction = 0.0;
                        row.feedback.insert(0, note);
                    }
                }
            }
            start = end;
        }
        rows
    }

    /// A report row for `work`, and whether its answer was read (false for
    /// a row that holds no checked answer).
    fn row(&self, work: &Work, cache: &HashMap<Key, Cached>) -> (Graded, bool) {
        let (k, e, p) = match *work {
            Work::Missing { student, e, p } => {
                let exercise = &self.exercises[e];
                let part = &exercise.parts[p];
                let name = self.name(student);
                let missing = Graded {
                    position: Some((e, p)),
                    line: None,
                    student: name.to_string(),
                    exercise: exercise.id.clone(),
                    part: part.id.clone(),
                    answer: None,
                    status: Status::Missing,
                    score: 0.0,
                    max_score: part.points,
                    fraction: 0.0,
                    correct: false,
                    interpreted: None,
                    feedback: vec![Feedback::NotSubmitted],
                    policy: part.policy,
                    draw: self.draws.drawn(e, name).map(<[_]>::to_vec),
                };
                return (missing, false);
            }
            Work::Entry(k) => match self.entries[k].what {
                What::Answer { e, p, .. } => (k, e as usize, p as usize),
                _ => return (self.error_row(&self.entries[k]), false),
            },
        };
        let entry = &self.entries[k];
        let What::Answer { answer: id, .. } = entry.what else {
            return (self.error_row(entry), false);
        };
        let exercise = &self.exercises[e];
        let student = self.name(entry.student);
        let answer = self.text(id);
        // The student's own version of the part (the part itself without a
        // draw), and the slot its cached readings are under.
        let own: Result<(&PreparedPart, usize), String> = if self.graded[e] {
            self.draws.part(e, p, student)
        } else {
            Ok((&exercise.parts[p], 0))
        };
        let (part, slot, unprepared) = match own {
            Ok((part, slot)) => (part, slot, None),
            Err(reason) => (&exercise.parts[p], 0, Some(reason)),
        };
        let drawn = self.draws.drawn(e, student);
        let base = |status, max_score, feedback, policy| Graded {
            position: Some((e, p)),
            line: Some(entry.line),
            student: student.to_string(),
            exercise: exercise.id.clone(),
            part: part.id.clone(),
            answer: Some(answer.to_string()),
            status,
            score: 0.0,
            max_score,
            fraction: 0.0,
            correct: false,
            interpreted: None,
            feedback,
            policy,
            draw: drawn.map(<[_]>::to_vec),
        };
        if !self.graded[e] {
            let assigned: Vec<&str> = self
                .graded_exercises()
                .map(|(_, x)| x.id.as_str())
                .collect();
            let reason = format!(
                "exercise `{}` is not in the assignment ({}); this row is not graded",
                exercise.id,
                assigned.join(", ")
            );
            let row = base(
                Status::Error,
                0.0,
                vec![Feedback::RowError { reason }],
                FeedbackPolicy::default(),
            );
            return (row, false);
        }
        // A student whose draw makes the reference fail: an error row that
        // says why (not possible for a file whose draws all prepare).
        if let Some(reason) = unprepared {
            let row = base(
                Status::Error,
                part.points,
                vec![Feedback::RowError { reason }],
                part.policy,
            );
            return (row, false);
        }
        let outcome = match cache.get(&(e as u32, p as u32, slot as u32, id)) {
            Some(Cached::Function(Ok(prepared))) => match &part.reference {
                Reference::Function(f) => f.check(prepared, &[&exercise.id, &part.id, student]),
                _ => part.check(&exercise.id, student, answer),
            },
            Some(Cached::Function(Err(error))) => error.outcome(answer),
            Some(Cached::Done(outcome)) => outcome.clone(),
            // Every key of a chunk is prepared before its rows are checked;
            // checking afresh keeps the verdict right all the same.
            None => part.check(&exercise.id, student, answer),
        };
        let read = outcome.was_read();
        let mut feedback = outcome.feedback;
        if let Some(values) = drawn {
            feedback.push(Feedback::DrawnValues {
                values: values.to_vec(),
            });
        }
        // Whether another row counts instead is decided once the student's
        // rows for the part are all checked (`count_attempts`).
        let mut row = base(Status::Graded, part.points, feedback, part.policy);
        row.score = outcome.score * part.points;
        row.fraction = outcome.score;
        row.correct = outcome.correct;
        row.interpreted = outcome
            .interpreted
            .map(|i| abbreviate(&i, ECHO_LIMIT).into_owned());
        (row, read)
    }

    fn error_row(&self, entry: &Entry) -> Graded {
        let student = self.name(entry.student).to_string();
        let (exercise, part, answer, located, reason) = match entry.what {
            What::Unknown {
                exercise,
                part,
                answer,
            } => {
                let (x, y) = (self.text(exercise), self.text(part));
                let reason = match self.index.get(x) {
                    Some(&e) => {
                        let parts: Vec<&str> = self.exercises[e]
                            .parts
                            .iter()
                            .map(|p| p.id.as_str())
                            .collect();
                        format!(
                            "unknown part `{y}` of exercise `{x}`; its parts are {}",
                            parts.join(", ")
                        )
                    }
                    None => format!(
                        "unknown exercise `{x}`; the exercises are {}",
                        known(self.exercises)
                    ),
                };
                (x, y, Some(self.text(answer)), None, reason)
            }
            What::Bad { index } => match self.bad.get(index as usize) {
                Some(b) => (
                    if b.exercise == NONE {
                        ""
                    } else {
                        self.text(b.exercise)
                    },
                    if b.part == NONE {
                        ""
                    } else {
                        self.text(b.part)
                    },
                    None,
                    b.located.map(|(e, p)| (e as usize, p as usize)),
                    format!("line {} {}", entry.line, b.problem),
                ),
                None => (
                    "",
                    "",
                    None,
                    None,
                    format!("line {} cannot be read", entry.line),
                ),
            },
            What::Answer { .. } => ("", "", None, None, String::new()),
        };
        // A bad row at a graded part still says what the part is worth.
        let max_score = located
            .filter(|&(e, _)| self.graded[e])
            .map(|(e, p)| self.exercises[e].parts[p].points)
            .unwrap_or(0.0);
        Graded {
            position: located,
            line: Some(entry.line),
            student,
            exercise: exercise.to_string(),
            part: part.to_string(),
            answer: answer.map(str::to_string),
            status: Status::Error,
            score: 0.0,
            max_score,
            fraction: 0.0,
            correct: false,
            interpreted: None,
            feedback: vec![Feedback::RowError { reason }],
            policy: FeedbackPolicy::default(),
            draw: None,
        }
    }
}

/// Grades `rows` against `exercises` (the exercises that appear in them)
/// and returns every report row, in report order: a convenience over
/// [`Class`] and [`Plan`] for small classes and tests.
pub fn grade(
    exercises: &[PreparedExercise],
    rows: &[Row],
    progress: &(dyn Fn(usize) + Sync),
) -> Vec<Graded> {
    let mut class = Class::new(exercises);
    for row in rows {
        class.push(row.clone());
    }
    let mut all = Vec::new();
    if let Ok(plan) = class.plan(&Assignment::Appearing) {
        plan.grade(progress, &mut |chunk| {
            all.extend(chunk);
            ControlFlow::Continue(())
        });
    }
    all
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_row_is_kept_in_32_bytes() {
        // The memory promise of the module: a class is held as its distinct
        // texts plus one entry a row.
        assert!(
            std::mem::size_of::<Entry>() <= 32,
            "{}",
            std::mem::size_of::<Entry>()
        );
    }
}
