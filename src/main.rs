//! The `oscillate` command line. All IO lives here and in `src/cli/`; the
//! library only computes.

mod cli;

fn main() {
    std::process::exit(cli::run());
}
