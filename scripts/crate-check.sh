#!/usr/bin/env bash
# The engine crate as crates.io would take it: its documentation builds without a warning
# (broken links included), its examples in the docs compile and pass, and `cargo publish
# --dry-run` packages and builds it alone (its metadata, readme and licence files).
set -euo pipefail
cd "$(dirname "$0")/.."
RUSTDOCFLAGS="-D warnings" cargo doc -q -p refinery-engine --no-deps
cargo test -q -p refinery-engine --doc
cargo publish -q --dry-run -p refinery-engine --allow-dirty
