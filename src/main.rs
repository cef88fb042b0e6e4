//! The `oscillate` command line and web server. All IO lives here, in
//! `src/cli/` and `src/server/`; the library only computes.

// As in the library: input errors carry spans and the text they point into,
// once per request on a cold path; boxing them would only make matching on
// them clumsier.
#![allow(clippy::result_large_err)]

mod cli;
mod server;

/// mimalloc rather than the system allocator: reading an answer builds and
/// drops a few small trees and strings, and grading a class of distinct
/// answers spent ~14% of its instructions in glibc's malloc and free.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() {
    std::process::exit(cli::run());
}
