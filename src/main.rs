//! The `oscillate` command line and web server. All IO lives here, in
//! `src/cli/` and `src/server/`; the library only computes.

// As in the library: input errors carry spans and the text they point into,
// once per request on a cold path; boxing them would only make matching on
// them clumsier.
#![allow(clippy::result_large_err)]

mod cli;
mod server;

fn main() {
    std::process::exit(cli::run());
}
