#!/usr/bin/env bash
# Builds the web bundle into web/pkg and the engine alone into web/pkg-engine (release; wasm-opt is off, see TOOLCHAIN.md).
set -euo pipefail
cd "$(dirname "$0")/.."
wasm-pack --log-level warn build crates/app --target web --out-dir ../../web/pkg --release --no-pack
# The engine alone (Refinery.refine): its own small module, so a page that only meshes does
# not load the app's UI.
wasm-pack --log-level warn build crates/engine-wasm --target web --out-dir ../../web/pkg-engine \
  --release --no-pack
# The name section (function names, ~0.5 MB) is not shipped: a panic's stack names indices.
# KEEP_NAMES=1 keeps it (for profiles: bench/pan-profile.mjs).
if [ -z "${KEEP_NAMES:-}" ]; then
  python3 scripts/strip-wasm-names.py web/pkg/refinery_app_bg.wasm
  python3 scripts/strip-wasm-names.py web/pkg-engine/refinery_engine_wasm_bg.wasm
fi
