//! A class's draws ([`Draws`]): every student's values, and each part's references prepared once per
//! distinct draw of the names that part reads.
//!
//! The grading cache is keyed by (exercise, part, slot, answer), where a slot is one
//! distinct set of values of the names the part reads ([`super::Drawer::relevant`]):
//! students whose draws agree on those names share the part's prepared reference and
//! every answer read, differentiated and compiled against it, as students of an
//! exercise without a draw all do.

use super::{Drawer, Variant};
use crate::check::letters::SolvedInLetters;
use crate::grade::exercise::PartSpec;
use crate::grade::exercise::{Exercise, ExerciseError};
use crate::grade::prepare::{
    prepare_part, prepare_part_drawn, PreparedExercise, PreparedPart, TemplatePool, RECENT_SOLVES,
};
use crate::ode::RecentSolves;
use crate::symbolic::Expr;
use rayon::prelude::*;
use std::collections::{BTreeMap, HashMap};
use std::sync::OnceLock;

/// The per-student versions of one exercise: its file and its drawer.
pub struct Variants {
    exercise: Exercise,
    drawer: Drawer,
    relevant: Vec<Vec<usize>>,
    /// Each function part's equation solved once in the drawn letters (when
    /// first a student's reference is prepared), which every student's draw
    /// binds to its numbers instead of solving them.
    letters: Vec<OnceLock<Option<SolvedInLetters>>>,
}

impl Variants {
    /// The versions of `exercise`, drawn by `drawer`.
    pub fn new(exercise: Exercise, drawer: Drawer) -> Variants {
        let relevant = exercise.parts.iter().map(|p| drawer.relevant(p)).collect();
        let letters = exercise.parts.iter().map(|_| OnceLock::new()).collect();
        Variants {
            exercise,
            drawer,
            relevant,
            letters,
        }
    }

    /// Part `part`'s equation solved in the drawn letters (see
    /// [`SolvedInLetters`]), for a part that grades against an equation: a
    /// function part with initial values, a regime, roots or general part.
    fn letters(&self, part: usize) -> Option<&SolvedInLetters> {
        self.letters
            .get(part)?
            .get_or_init(|| {
                let names = self.drawer.names();
                match &self.exercise.parts.get(part)?.spec {
                    PartSpec::Function {
                        equation: Some(equation),
                        x0: Some(x0),
                        v0: Some(v0),
                        answer: None,
                        params,
                        variables,
                        ..
                    } if variables.is_empty() => {
                        SolvedInLetters::new(equation, Some((x0, v0)), params, &names)
                    }
                    PartSpec::Regime {
                        equation: Some(equation),
                        params,
                        answer: None,
                    }
                    | PartSpec::Roots {
                        equation: Some(equation),
                        params,
                        ..
                    }
                    | PartSpec::General { equation, params } => {
                        SolvedInLetters::new(equation, None, params, &names)
                    }
                    _ => None,
                }
            })
            .as_ref()
    }

    /// The exercise as the file gives it.
    pub fn exercise(&self) -> &Exercise {
        &self.exercise
    }

    /// The drawer.
    pub fn drawer(&self) -> &Drawer {
        &self.drawer
    }

    /// `student`'s draw.
    pub fn draw(&self, student: &str) -> Variant {
        self.drawer.draw(student)
    }

    /// What part `part`'s reference depends on in a draw whose values are
    /// `texts` ([`Variant::texts`]): the exact values of the names it reads.
    pub fn key<'t>(&self, part: usize, texts: &'t [(String, String)]) -> Vec<&'t str> {
        self.relevant
            .get(part)
            .map(|names| {
                names
                    .iter()
                    .filter_map(|&i| texts.get(i))
                    .map(|(_, v)| v.as_str())
                    .collect()
            })
            .unwrap_or_default()
    }

    /// Part `part` prepared for `variant`.
    pub fn prepare_part(
        &self,
        part: usize,
        variant: &Variant,
    ) -> Result<PreparedPart, ExerciseError> {
        prepare_part(&self.exercise, part, &variant.map())
    }

    /// [`Variants::prepare_part`] for a draw's values by name
    /// ([`Variant::map`], made once for all of its parts), solving through
    /// `solves`.
    pub fn prepare_part_with(
        &self,
        part: usize,
        values: &BTreeMap<String, Expr>,
        solves: &RecentSolves,
    ) -> Result<PreparedPart, ExerciseError> {
        prepare_part_drawn(&self.exercise, part, values, solves, self.letters(part))
    }
}

/// One student's draw of one exercise.
struct StudentDraw {
    values: Vec<(String, String)>,
    slots: Vec<usize>,
    /// Per part, the placeholder of the statement or the part's prompt that has
    /// no value for this draw (only where the loader could not check them all).
    templates: Vec<Option<String>>,
}

/// One exercise's draws for a class.
struct ExerciseDraws {
    students: HashMap<String, StudentDraw>,
    /// `[part][slot]`: the prepared references, or why one could not be prepared.
    slots: Vec<Vec<Result<PreparedPart, String>>>,
}

/// The references of a class: for each exercise with a draw, every student's values
/// and the parts prepared once per slot.
pub struct Draws<'a> {
    exercises: &'a [PreparedExercise],
    draws: Vec<Option<ExerciseDraws>>,
}

impl<'a> Draws<'a> {
    /// Draws for every student of `students` and prepares the references (in
    /// parallel), for the exercises `graded` marks (all, when it is shorter).
    /// Exercises without a draw are left as they are.
    pub fn new(exercises: &'a [PreparedExercise], students: &[&str], graded: &[bool]) -> Draws<'a> {
        let mut draws = exercises
            .iter()
            .enumerate()
            .map(|(i, e)| {
                let wanted = graded.get(i).copied().unwrap_or(true);
                e.variants
                    .as_ref()
                    .filter(|_| wanted)
                    .map(|v| Self::draw_all(v, e, students))
            })
            .collect::<Vec<Option<ExerciseDraws>>>();
        // Every reference shares the answer templates of the first that may
        // (the same symbols): the same shape typed with another student's
        // numbers, or in another part or exercise, is not derived again.
        let mut pool = TemplatePool::default();
        for exercise in draws.iter_mut().flatten() {
            for slot in exercise.slots.iter_mut().flatten().flatten() {
                slot.share_templates(&mut pool);
            }
        }
        Draws { exercises, draws }
    }

    fn draw_all(
        variants: &Variants,
        prepared: &PreparedExercise,
        students: &[&str],
    ) -> ExerciseDraws {
        let parts = variants.exercise.parts.len();
        // Each value is printed once, for the student's echo and for the keys.
        type Drawn<'s> = (
            &'s str,
            Vec<(String, String)>,
            BTreeMap<String, Expr>,
            Vec<Option<String>>,
        );
        let drawer = &variants.drawer;
        let exercise = &variants.exercise;
        let drawn: Vec<Drawn> = students
            .par_iter()
            .map(|&s| {
                let v = variants.draw(s);
                // A placeholder without a value: the student's sheet could not
                // have been made, so the part is not graded either.
                let templates = if drawer.templates_checked() {
                    Vec::new()
                } else {
                    (0..parts)
                        .map(|p| {
                            let problem = drawer.template_problem(exercise, &v, Some(p))?;
                            let ExerciseError::BadTemplate {
                                key, placeholder, ..
                            } = problem
                            else {
                                return None;
                            };
                            Some(format!(
                                "this student's version of the exercise cannot be graded: the {} placeholder `{{{placeholder}}}` has no value for their numbers (see: oscillate exercises show {} --student '{s}')",
                                if key == "statement" { "statement's" } else { "part's prompt's" },
                                exercise.id
                            ))
                        })
                        .collect()
                };
                (s, v.texts(), v.map(), templates)
            })
            .collect();
        // Slots in the order of first appearance (students are sorted), so the same
        // class gives the same slots.
        let mut index: Vec<BTreeMap<Vec<&str>, usize>> = vec![BTreeMap::new(); parts];
        let mut representatives: Vec<Vec<&BTreeMap<String, Expr>>> = vec![Vec::new(); parts];
        let mut students_map = HashMap::with_capacity(drawn.len());
        for (student, texts, values, templates) in &drawn {
            let mut slots = Vec::with_capacity(parts);
            for (p, index) in index.iter_mut().enumerate() {
                let next = index.len();
                let slot = *index.entry(variants.key(p, texts)).or_insert(next);
                if slot == next {
                    representatives[p].push(values);
                }
                slots.push(slot);
            }
            students_map.insert(
                student.to_string(),
                StudentDraw {
                    values: texts.clone(),
                    slots,
                    templates: templates.clone(),
                },
            );
        }
        // Slot-major: the parts of one draw are prepared one after another on one
        // thread, so those that read the same equation with the same values (a
        // regime, a roots and a general part) find it solved in `solves`. Within a
        // part, slots keep their order.
        let most = representatives.iter().map(Vec::len).max().unwrap_or(0);
        let jobs: Vec<(usize, &BTreeMap<String, Expr>)> = (0..most)
            .flat_map(|s| {
                representatives
                    .iter()
                    .enumerate()
                    .filter_map(move |(p, vs)| vs.get(s).map(|v| (p, *v)))
            })
            .collect();
        let solves = RecentSolves::new(RECENT_SOLVES);
        // Each student's part keeps the policy of the class's part, which a run
        // may have set (`grade --feedback`).
        let policy = |p: usize| prepared.parts.get(p).map(|part| part.policy);
        let references: Vec<Result<PreparedPart, String>> = jobs
            .par_iter()
            .map(|(p, v)| {
                let mut part = variants
                    .prepare_part_with(*p, v, &solves)
                    .map_err(|e| e.to_string())?;
                if let Some(policy) = policy(*p) {
                    part.policy = policy;
                }
                Ok(part)
            })
            .collect();
        let mut slots: Vec<Vec<Result<PreparedPart, String>>> =
            (0..parts).map(|_| Vec::new()).collect();
        for ((p, _), result) in jobs.iter().zip(references) {
            slots[*p].push(result);
        }
        ExerciseDraws {
            students: students_map,
            slots,
        }
    }

    /// Part `p` of exercise `e` as `student` is graded on it, with its slot (0 for an
    /// exercise without a draw).
    pub fn part(
        &self,
        e: usize,
        p: usize,
        student: &str,
    ) -> Result<(&PreparedPart, usize), String> {
        let Some(Some(draws)) = self.draws.get(e) else {
            return self.exercises[e]
                .parts
                .get(p)
                .map(|part| (part, 0))
                .ok_or_else(|| "no such part".to_string());
        };
        let Some(own) = draws.students.get(student) else {
            return Err(format!(
                "no draw was made for student `{student}` of exercise `{}`",
                self.exercises[e].id
            ));
        };
        if let Some(Some(problem)) = own.templates.get(p) {
            return Err(problem.clone());
        }
        let slot = own.slots.get(p).copied().unwrap_or(0);
        match draws.slots.get(p).and_then(|s| s.get(slot)) {
            Some(Ok(part)) => Ok((part, slot)),
            // The reason names the exercise file and the reference's formula,
            // which a student who reads this row must not see; the command it
            // names shows it to the instructor (and `exercises sheets`
            // refuses such a roster before any sheet is handed out).
            Some(Err(_)) => Err(format!(
                "this student's version of the part cannot be graded: the exercise has an error for these numbers (for the reason: oscillate exercises key {} --student '{student}')",
                self.exercises[e].id
            )),
            None => Err("no such part".to_string()),
        }
    }

    /// Why part `p` of exercise `e` cannot be graded for `student`, in full (the
    /// reference's error, with the file and the formula, for the instructor:
    /// `exercises key` and `show`), or `None` when it can.
    pub fn reason(&self, e: usize, p: usize, student: &str) -> Option<String> {
        let draws = self.draws.get(e)?.as_ref()?;
        let own = draws.students.get(student)?;
        if let Some(Some(problem)) = own.templates.get(p) {
            return Some(problem.clone());
        }
        let slot = own.slots.get(p).copied().unwrap_or(0);
        draws.slots.get(p)?.get(slot)?.as_ref().err().cloned()
    }

    /// The reference prepared for `slot` of part `p` of exercise `e`.
    pub fn slot(&self, e: usize, p: usize, slot: usize) -> Option<&PreparedPart> {
        match self.draws.get(e)? {
            Some(d) => d.slots.get(p)?.get(slot)?.as_ref().ok(),
            None => self.exercises.get(e)?.parts.get(p),
        }
    }

    /// `student`'s values of exercise `e`, when it has a draw.
    pub fn drawn(&self, e: usize, student: &str) -> Option<&[(String, String)]> {
        self.draws
            .get(e)?
            .as_ref()?
            .students
            .get(student)
            .map(|d| d.values.as_slice())
    }

    /// How many references were prepared for part `p` of exercise `e` (1 without a
    /// draw): the number of distinct draws of the names it reads.
    pub fn slots(&self, e: usize, p: usize) -> usize {
        match self.draws.get(e) {
            Some(Some(d)) => d.slots.get(p).map_or(0, Vec::len),
            _ => 1,
        }
    }
}
