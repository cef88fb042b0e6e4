//! The `oscillate` command line. All IO lives here and in `src/cli/`; the
//! library only computes.

// As in the library: input errors carry spans and the text they point into,
// once per request on a cold path; boxing them would only make matching on
// them clumsier.
#![allow(clippy::result_large_err)]

mod cli;

fn main() {
    std::process::exit(cli::run());
}
