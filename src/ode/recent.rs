//! The last few solves, kept so that the parts of one exercise that read the same
//! equation with the same values (a regime part, a roots part and a general part of
//! one student's draw) solve it once between them.
//!
//! A solve is a pure function of its four texts, so a kept [`Solution`] is the
//! one a fresh [`solve_text`] would return: every verdict and report stays as it
//! was. The store is small and first-in first-out: its callers prepare the parts
//! that share a draw one after another, so a hit is always among the last few
//! entries, and a class of any size keeps at most `capacity` solutions.

use super::{solve_text, Solution, SolveError};
use std::collections::VecDeque;
use std::sync::{Arc, Mutex};

/// What a solve reads: the equation, x(0), x'(0) and the parameters, as typed.
type Key = (
    String,
    Option<String>,
    Option<String>,
    Vec<(String, String)>,
);

/// A kept solve: its texts and its result.
type Kept = (Key, Arc<Result<Solution, SolveError>>);

/// The last `capacity` solves and their results (errors included).
pub struct RecentSolves {
    capacity: usize,
    kept: Mutex<VecDeque<Kept>>,
}

impl RecentSolves {
    /// A store of the last `capacity` solves (0: none is kept, every call solves).
    pub fn new(capacity: usize) -> RecentSolves {
        RecentSolves {
            capacity,
            kept: Mutex::new(VecDeque::with_capacity(capacity)),
        }
    }

    /// A store that keeps nothing: every call solves.
    pub fn none() -> RecentSolves {
        RecentSolves::new(0)
    }

    /// [`solve_text`], answered from the store when the same texts were solved
    /// lately.
    pub fn solve_text(
        &self,
        equation: &str,
        x0: Option<&str>,
        v0: Option<&str>,
        params: &[(String, String)],
    ) -> Result<Solution, SolveError> {
        if self.capacity == 0 {
            return solve_text(equation, x0, v0, params);
        }
        let same = |k: &Key| {
            k.0 == equation && k.1.as_deref() == x0 && k.2.as_deref() == v0 && k.3 == params
        };
        // A poisoned lock only means another thread panicked mid-push; the
        // entries are whole either way.
        let found = {
            let kept = self.kept.lock().unwrap_or_else(|p| p.into_inner());
            kept.iter()
                .rev()
                .find(|(k, _)| same(k))
                .map(|(_, r)| r.clone())
        };
        if let Some(result) = found {
            return (*result).clone();
        }
        // Solved outside the lock: two threads may solve the same texts at once,
        // which costs time but gives the same result.
        let result = Arc::new(solve_text(equation, x0, v0, params));
        let key = (
            equation.to_string(),
            x0.map(str::to_string),
            v0.map(str::to_string),
            params.to_vec(),
        );
        let mut kept = self.kept.lock().unwrap_or_else(|p| p.into_inner());
        if kept.len() == self.capacity {
            kept.pop_front();
        }
        kept.push_back((key, result.clone()));
        drop(kept);
        (*result).clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_kept_solve_is_the_fresh_one_and_the_store_stays_small() {
        let recent = RecentSolves::new(2);
        let p = |c: &str| vec![("c".to_string(), c.to_string())];
        let eq = "x'' + c*x' + 4x = 0";
        let first = recent.solve_text(eq, None, None, &p("1")).unwrap();
        assert_eq!(first, solve_text(eq, None, None, &p("1")).unwrap());
        // Answered from the store: the same solution.
        assert_eq!(recent.solve_text(eq, None, None, &p("1")).unwrap(), first);
        // Other values, other initial values: other solutions.
        let other = recent.solve_text(eq, None, None, &p("5")).unwrap();
        assert_ne!(other.regime, first.regime);
        let with_iv = recent
            .solve_text(eq, Some("1"), Some("0"), &p("1"))
            .unwrap();
        assert!(with_iv.particular.is_some() && first.particular.is_none());
        assert_eq!(recent.kept.lock().unwrap().len(), 2);
        // Errors are kept and returned as they were.
        let bad = recent.solve_text("x'' + = 0", None, None, &[]);
        assert_eq!(bad, solve_text("x'' + = 0", None, None, &[]));
        assert!(bad.is_err());
        // A store of 0 keeps nothing.
        let none = RecentSolves::new(0);
        none.solve_text(eq, None, None, &p("1")).unwrap();
        assert!(none.kept.lock().unwrap().is_empty());
    }
}
