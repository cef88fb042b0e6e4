//! Grading a class: exercise files ([`exercise`]), each student's own
//! version of an exercise with a `[draw]` ([`variant`]), references
//! prepared once per part ([`prepare`]), submissions ([`submission`]), the
//! parallel batch ([`batch`]) and reports ([`report`]).
//!
//! Depends on `check` (each answer), `ode` (regimes), `symbolic` and
//! `syntax`, and on `render` for the reports' feedback (written under each
//! part's policy by `render::prose::feedback`).

pub mod batch;
pub mod exercise;
pub mod prepare;
pub mod report;
pub mod submission;
pub mod variant;
