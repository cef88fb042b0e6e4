//! Grading: exercise files, class batches, reports.

pub mod exercise;
