//! Readings kept for texts read again and again on one thread.
//!
//! Preparing a homework set's references reads the same few texts (a part's
//! equation, a number part's formula) once per student's draw, with other
//! values substituted after reading; reading them again each time was a sixth
//! of that work. A reading depends on its text (and the names it may use)
//! alone, so a kept reading is the reading itself. Only short texts are kept,
//! and only a few per store, so a store stays small whatever it is fed.

use std::collections::VecDeque;

/// How many readings a store keeps.
const KEPT: usize = 8;
/// The longest key kept (bytes).
const LONGEST: usize = 512;

/// The last few readings of one kind, by key (the text, and whatever else the
/// reading depends on). Meant for a `thread_local!`, so that threads never wait
/// on each other for it.
#[derive(Debug)]
pub struct RecentReadings<T> {
    kept: VecDeque<(String, T)>,
}

impl<T: Clone> RecentReadings<T> {
    /// An empty store.
    pub const fn new() -> RecentReadings<T> {
        RecentReadings {
            kept: VecDeque::new(),
        }
    }

    /// The reading kept for `key`, or `read()`'s, kept when it is `Ok`.
    pub fn read_or<E>(&mut self, key: &str, read: impl FnOnce() -> Result<T, E>) -> Result<T, E> {
        if let Some((_, reading)) = self.kept.iter().find(|(k, _)| k == key) {
            return Ok(reading.clone());
        }
        let reading = read()?;
        if key.len() <= LONGEST {
            if self.kept.len() == KEPT {
                self.kept.pop_front();
            }
            self.kept.push_back((key.to_string(), reading.clone()));
        }
        Ok(reading)
    }
}

impl<T: Clone> Default for RecentReadings<T> {
    fn default() -> Self {
        RecentReadings::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_kept_reading_is_not_read_again_and_errors_are_not_kept() {
        let mut store = RecentReadings::new();
        let mut reads = 0;
        for _ in 0..3 {
            let got: Result<u32, ()> = store.read_or("x", || {
                reads += 1;
                Ok(7)
            });
            assert_eq!(got, Ok(7));
        }
        assert_eq!(reads, 1);
        let mut failures = 0;
        for _ in 0..2 {
            let got: Result<u32, &str> = store.read_or("bad", || {
                failures += 1;
                Err("no")
            });
            assert_eq!(got, Err("no"));
        }
        assert_eq!(failures, 2);
    }

    #[test]
    fn the_store_keeps_only_the_last_few_and_only_short_keys() {
        let mut store = RecentReadings::new();
        for i in 0..(KEPT as u32 + 4) {
            let _: Result<u32, ()> = store.read_or(&i.to_string(), || Ok(i));
        }
        assert_eq!(store.kept.len(), KEPT);
        // The first ones were dropped: reading "0" again reads.
        let mut read = false;
        let _: Result<u32, ()> = store.read_or("0", || {
            read = true;
            Ok(0)
        });
        assert!(read);
        let long = "x".repeat(LONGEST + 1);
        let before = store.kept.len();
        let _: Result<u32, ()> = store.read_or(&long, || Ok(1));
        assert_eq!(store.kept.len(), before);
        assert!(store.kept.iter().all(|(k, _)| k.len() <= LONGEST));
    }
}
