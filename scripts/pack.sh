#!/usr/bin/env bash
# `make pack`: the packages, into dist/pack/ — the npm package refinery-mesh (its `npm pack`
# tarball, built from crates/engine-wasm with its folder crates/engine-wasm/npm) and the
# Python wheel refinery_mesh (maturin, abi3, from crates/python).
#   scripts/pack.sh           both
#   scripts/pack.sh npm       the npm tarball only
#   scripts/pack.sh wheel     the wheel only
#   --prebuilt                (npm) use web/pkg-engine as built by scripts/build-web.sh
set -euo pipefail
cd "$(dirname "$0")/.."
what=${1:-all}
prebuilt=""
for a in "$@"; do [ "$a" = "--prebuilt" ] && prebuilt=1; done
mkdir -p dist/pack
if [ "$what" = all ] || [ "$what" = npm ]; then
  stage=dist/pack/stage-npm
  rm -rf "$stage" dist/pack/refinery-mesh-*.tgz
  mkdir -p "$stage/wasm"
  if [ -n "$prebuilt" ] && [ -f web/pkg-engine/refinery_engine_wasm_bg.wasm ]; then
    cp web/pkg-engine/refinery_engine_wasm.js web/pkg-engine/refinery_engine_wasm_bg.wasm "$stage/wasm/"
  else
    # The same module as the page's Refinery.refine (web/pkg-engine): one build, two homes.
    wasm-pack --log-level warn build crates/engine-wasm --target web --out-dir "../../$stage/wasm" \
      --release --no-pack
    python3 scripts/strip-wasm-names.py "$stage/wasm/refinery_engine_wasm_bg.wasm"
    rm -f "$stage/wasm/.gitignore" "$stage/wasm/"*.d.ts
  fi
  cp crates/engine-wasm/npm/{package.json,README.md,index.js,node.js,core.js,worker.js,index.d.ts} "$stage/"
  cp LICENSE-MIT LICENSE-APACHE "$stage/"
  (cd "$stage" && npm pack --silent --pack-destination .. >/dev/null)
  rm -rf "$stage"
  ls dist/pack/refinery-mesh-*.tgz
fi
if [ "$what" = all ] || [ "$what" = wheel ]; then
  rm -f dist/pack/refinery_mesh-*.whl
  python3 -m maturin build --release --quiet -m crates/python/Cargo.toml --out dist/pack >/dev/null
  ls dist/pack/refinery_mesh-*.whl
fi
