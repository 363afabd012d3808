#!/usr/bin/env bash
# `make run`: install what is missing, build the web app, serve it on 127.0.0.1.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh run
scripts/build-web.sh
PORT="${PORT:-8765}"
echo
echo "Refinery is served at http://127.0.0.1:${PORT}/index.html  (Ctrl+C to stop)"
exec python3 -m http.server "$PORT" --bind 127.0.0.1 --directory .
