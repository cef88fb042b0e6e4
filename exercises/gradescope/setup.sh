#!/usr/bin/env bash
# Gradescope runs this once, when it builds the autograder's image (Ubuntu).
# The zip holds a Linux build of `oscillate` (see README.md in this folder);
# if that binary cannot run on the image (a different C library), this
# builds the program from the source in the zip instead.
set -euo pipefail
cd /autograder/source
chmod +x run_autograder
if [ -x ./oscillate ] && ./oscillate --version >/dev/null 2>&1; then
    exit 0
fi
if [ ! -f oscillate-src/Cargo.toml ]; then
    echo "setup.sh: ./oscillate does not run here and there is no oscillate-src/ to build it from" >&2
    exit 1
fi
apt-get update
apt-get install -y --no-install-recommends curl ca-certificates build-essential
curl --proto '=https' --tlsv1.2 -sSf https://sh.rustup.rs | sh -s -- -y --profile minimal
# shellcheck disable=SC1091
. "$HOME/.cargo/env"
cargo build --release --locked --manifest-path oscillate-src/Cargo.toml
cp oscillate-src/target/release/oscillate ./oscillate
