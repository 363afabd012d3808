#!/usr/bin/env bash
# The packages as users get them (make test's "packages" suite): the npm tarball and the
# wheel from scripts/pack.sh, each installed into a fresh project or virtualenv outside the
# workspace, and tested there — Node's test runner on the installed package, tsc on a
# consumer of its declarations, the browser entry in headless Chromium, pytest on the wheel
# (against the triangle package). Prints the runners' own counts ("# pass N", "N passed").
#   tests/packages/run.sh [--prebuilt]   --prebuilt: the npm package from web/pkg-engine
set -uo pipefail
ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
cd "$ROOT"
export REFINERY_ROOT="$ROOT" REFINERY_SHARED="$ROOT/../shared"
export REFINERY_CLI="${REFINERY_CLI:-$ROOT/target/debug/refinery}"
# The CLI the packages are compared with, as the tree is now (cargo skips it when up to date).
[ -n "${REFINERY_CLI_GIVEN:-}" ] || cargo build -q -p refinery-cli
status=0
scripts/pack.sh npm ${1:-} || { echo "# fail 1 (npm pack)"; exit 1; }
scripts/pack.sh wheel || { echo "# fail 1 (the wheel)"; exit 1; }
tmp="$(mktemp -d -t refinery-packages-XXXXXX)"
trap 'rm -rf "$tmp"' EXIT

echo "== npm: a fresh project, the tarball installed"
mkdir "$tmp/app"
(cd "$tmp/app" && npm init -y >/dev/null && npm install --no-audit --no-fund --silent \
  "$ROOT"/dist/pack/refinery-mesh-*.tgz) || { echo "# fail 1 (npm install)"; exit 1; }
cp tests/packages/npm/refine.test.mjs tests/packages/npm/consumer.ts tests/packages/npm/tsconfig.json "$tmp/app/"
(cd "$tmp/app" && node --test refine.test.mjs) || status=1
echo "== tsc --noEmit on a consumer of the declarations"
if (cd "$tmp/app" && "$ROOT/node_modules/.bin/tsc" -p tsconfig.json); then
  echo "# pass 1"
else
  echo "# fail 1"; status=1
fi
echo "== the browser entry in headless Chromium"
PKG_PROJECT="$tmp/app" node --test tests/packages/browser.test.mjs || status=1

echo "== the wheel in a fresh virtualenv"
python3 -m venv --system-site-packages "$tmp/venv"
"$tmp/venv/bin/pip" install --quiet --no-index --no-deps "$ROOT"/dist/pack/refinery_mesh-*.whl \
  || { echo "# fail 1 (pip install)"; exit 1; }
(cd "$tmp" && "$tmp/venv/bin/python" -m pytest -q -p no:cacheprovider \
  "$ROOT/tests/packages/python/test_wheel.py") || status=1
exit $status
