#!/usr/bin/env bash
# `make dist`: one folder an author can upload to any static host or a course platform's file
# area, under a path of their choosing — dist/web/ (and dist/refinery-web.zip): the app
# (index.html), the widget loader (embed.js), the iframe page (embed.html, frame.js), both
# wasm modules (pkg/, pkg-engine/), the example pages (course.html, paper.html), an example
# lesson (lessons/) and a README for authors. Every path inside is relative.
#   scripts/dist.sh             builds the web bundle first (cargo skips what is up to date)
#   scripts/dist.sh --prebuilt  uses web/pkg and web/pkg-engine as they are
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${1:-}" != "--prebuilt" ]; then
  scripts/setup.sh run
  scripts/build-web.sh
fi
for f in web/pkg/refinery_app.js web/pkg/refinery_app_bg.wasm \
         web/pkg-engine/refinery_engine_wasm.js web/pkg-engine/refinery_engine_wasm_bg.wasm; do
  [ -f "$f" ] || { echo "dist: $f is missing (run make web)" >&2; exit 1; }
done
out=dist/web
rm -rf "$out" dist/refinery-web.zip
mkdir -p "$out/pkg" "$out/pkg-engine" "$out/lessons"
cp web/embed.js web/embed.html web/frame.js web/course.html web/paper.html "$out/"
cp web/lessons/*.json "$out/lessons/"
cp web/pkg/refinery_app.js web/pkg/refinery_app_bg.wasm "$out/pkg/"
cp web/pkg-engine/refinery_engine_wasm.js web/pkg-engine/refinery_engine_wasm_bg.wasm "$out/pkg-engine/"
cp web/AUTHORS.md "$out/README.md"
# The app's page, with the widget's files beside it rather than in web/.
python3 - "$out/index.html" <<'PY'
import sys
src = open("index.html", encoding="utf-8").read()
out = src.replace('"./web/pkg/refinery_app.js"', '"./pkg/refinery_app.js"')
out = out.replace('<meta name="refinery-embed-dir" content="web/">',
                  '<meta name="refinery-embed-dir" content="">')
assert out.count('"./pkg/refinery_app.js"') == 1 and 'content=""' in out, "index.html changed shape"
open(sys.argv[1], "w", encoding="utf-8").write(out)
PY
python3 - <<'PY'
import os, zipfile
with zipfile.ZipFile("dist/refinery-web.zip", "w", zipfile.ZIP_DEFLATED) as z:
    for root, _, files in os.walk("dist/web"):
        for f in sorted(files):
            p = os.path.join(root, f)
            z.write(p, os.path.join("refinery-web", os.path.relpath(p, "dist/web")))
PY
echo "dist: $(du -sh "$out" | cut -f1) in $out, $(du -h dist/refinery-web.zip | cut -f1) zipped (dist/refinery-web.zip)"
