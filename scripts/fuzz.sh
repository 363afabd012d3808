#!/usr/bin/env bash
# Builds the cargo-fuzz targets of fuzz/ (nightly, libFuzzer) and runs each for $1 seconds
# (default 20), so they cannot rot outside the workspace. Fails on a crash or a build error.
set -euo pipefail
cd "$(dirname "$0")/../fuzz"
secs="${1:-20}"
cargo +nightly fuzz build
for t in parse_poly build_cdt refine timeline; do
  echo "fuzz: $t for ${secs} s"
  cargo +nightly fuzz run "$t" -- -max_total_time="$secs" -rss_limit_mb=4096 2>&1 | tail -n 4
done
