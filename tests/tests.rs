//! The one integration-test binary; each module has a one-line purpose.

/// The answer kinds beyond x(t): roots lists, equations up to a factor, general solutions, numbers with units and names, regime near-misses.
mod answer_kinds;
/// Work budgets.
mod budget;
/// `oscillate::check` table tests: right answers in every form, each diagnosed mistake, NaN, parse errors, partial credit, numbers, formulas, regimes.
mod check;
/// `check` without initial values (general solutions with C1, C2), and formulas off by a constant factor.
mod check_general;
/// Every equation number a derivation cites, against the section's numbering.
mod citations;
/// `oscillate eval` run as a real binary: arguments, JSON shape, exit codes.
mod cli_eval;
/// `oscillate check`, `grade` and `exercises` run as a real binary: exit codes, JSON shapes, every bad row kept, summary, Gradescope, atomic deterministic reports.
mod cli_grade;
/// Every command has `--help`; unknown options exit 2.
mod cli_help;
/// `exercises show|key --student`, `exercises sheets` (snapshotted) and `grade` with each student's own draw, as a real binary.
mod cli_homework;
/// `period`, `simulate` and `identities`: reference periods, closed forms, one exact period, Problem 5 as a property.
mod cli_numeric;
/// `oscillate plot` as a real binary: curves, legend, axes, determinism, errors.
mod cli_plot;
/// `grade`'s reports: safe to write (inputs refused, devices in place, atomic, closed pipes), safe to open (formulas, escapes, caps), assignments, gradebook, Gradescope and its autograder script.
mod cli_reports;
/// `oscillate solve` run as a real binary: defaults, negative values, JSON keys, LaTeX, Markdown, exit codes.
mod cli_solve;
/// Rendered diagnostics of the bad-input corpus (tests/data/bad_inputs.txt), snapshotted.
mod diagnostics;
/// Reading the project's exercise files (shared by the modules below).
#[path = "support/exercise_files.rs"]
mod exercise_files;
/// Exercise files: every file in exercises/ parses; bad files give file:line:key errors.
mod exercise_format;
/// Feedback snapshots for the sample-answer corpus in tests/data/answers/*.csv.
mod feedback;
/// What `solve` says is true: the section's notation, the derived closed form, undefined coefficients, non-oscillators, the boundary rule, CLI inputs.
mod fidelity;
/// The README's figure (exercises/figures/p3.svg) matches what the program draws now.
mod figures;
/// The corpus libFuzzer grew on the grader and the solver, replayed: no panic, no slow input.
mod fuzz_corpus;
/// A class of distinct calculator-decimal answers: its CSV and JSON reports pinned by snapshots taken before the fast paths.
mod grade_decimals;
/// Per-student variants: the `[draw]` format and its errors, deterministic draws across runs and thread counts, a 1,000-student distribution, `require`, the homework set graded per student.
mod homework;
/// Hostile input: arbitrary strings and token soups never panic, overflow the stack or hang.
mod hostile;
/// The MathML printer: each construct, escaping, well-formed output.
mod mathml;
/// Numerics: periods against a 50-digit table, integration against closed forms, root finding.
mod numeric;
/// SVG figures: structure, legend, determinism, hostile data.
mod plot_svg;
/// Every exercise graded against its own references: solver solutions, closed forms in comments, numbers, formulas, regimes.
mod reference_answers;
/// `oscillate serve` on loopback: API bodies equal the CLI's JSON, errors, limits, escaping, headers, the no-script form.
mod serve;
/// ODE solving: every spelling, errors by variant, linearisation, exact roots vs the companion matrix, regimes, accuracy, proptest.
mod solve;
/// Letters whose sign matters: growth, coming to rest, divergence, negation by −1, refusals of unknown signs, the section's letters kept apart from the equation's, and every case solving its equation (proptest).
mod solve_signs;
/// Snapshots of the derivation steps, text and LaTeX for the section's worked examples.
mod solve_snapshots;
/// Submissions files: stray quotes, multi-line fields, blank fields and JSON Lines keys; every line gets its row (unit and property tests).
mod submissions;
/// Symbolic core: derivatives vs finite differences, sound simplification, robust evaluation, round-trips.
mod symbolic;
/// Grammar table tests: every rule accepted and rejected, precedence, implicit products, Unicode.
mod syntax;

/// Templates: an answer's derivatives through its template agree with its own to rounding (property test).
mod template;
