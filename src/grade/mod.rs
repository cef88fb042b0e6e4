//! Grading a class: exercise files ([`exercise`]), references prepared
//! once per part ([`prepare`]), submissions ([`submission`]), the parallel
//! batch ([`batch`]) and reports ([`report`]).

pub mod batch;
pub mod exercise;
pub mod prepare;
pub mod report;
pub mod submission;
