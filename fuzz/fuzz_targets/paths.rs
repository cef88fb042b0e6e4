//! libFuzzer on the grader's and the solver's paths: the first byte picks
//! the path (modulo `PATHS`, the number of paths in
//! tests/support/fuzz_paths.rs), the rest is the input as UTF-8.
#![no_main]

use libfuzzer_sys::fuzz_target;

include!("../../tests/support/fuzz_paths.rs");

fuzz_target!(|data: &[u8]| {
    let Some((&path, rest)) = data.split_first() else {
        return;
    };
    if let Ok(text) = std::str::from_utf8(rest) {
        replay(u64::from(path) % PATHS, text);
    }
});
