#!/usr/bin/env bash
# Builds the web bundle into web/pkg (release; wasm-opt is off, see TOOLCHAIN.md).
set -euo pipefail
cd "$(dirname "$0")/.."
wasm-pack --log-level warn build crates/app --target web --out-dir ../../web/pkg --release --no-pack
# The name section (function names, ~0.5 MB) is not shipped: a panic's stack names indices.
# KEEP_NAMES=1 keeps it (for profiles: bench/pan-profile.mjs).
if [ -z "${KEEP_NAMES:-}" ]; then
  python3 scripts/strip-wasm-names.py web/pkg/refinery_app_bg.wasm
fi
