#!/usr/bin/env bash
# `make test`: installs what the tests need, then runs every suite and ends with one line
# "total: N passed, M failed" (N and M count individual tests; a lint suite counts as one).
set -uo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh test || { echo "total: 0 passed, 1 failed"; exit 1; }

LOGS=tests/artifacts/logs
mkdir -p "$LOGS"
export CARGO_TERM_COLOR=never
# Debug info makes the test wasm huge (137 MB); it is not needed (TOOLCHAIN.md).
export CARGO_PROFILE_DEV_DEBUG=false
passed=0
failed=0
failed_suites=()

# Adds the counts a test runner printed in log $1 (cargo/wasm-bindgen "test result" lines,
# node's "# pass"/"# fail" lines); prints "P F".
count() {
  awk '
    /^test result:/ { for (i = 1; i <= NF; i++) { if ($(i+1) ~ /^passed/) p += $i; if ($(i+1) ~ /^failed/) f += $i } }
    /^# pass / { p += $3 }
    /^# fail / { f += $3 }
    / (passed|failed)[ ,].* in [0-9.]+s/ || / passed in [0-9.]+s/ {
      for (i = 1; i < NF; i++) { if ($(i+1) ~ /^passed/) p += $i; if ($(i+1) ~ /^failed/) f += $i }
    }
    END { print p + 0, f + 0 }' "$1"
}

# Tests skipped, ignored or left todo without a reason in log $1 (cargo prints
# "... ignored" alone when #[ignore] has no reason; node prints "# SKIP" / "# TODO" with the
# reason after it): prints their lines. A skip with a reason is reported, not failed.
unexplained_skips() {
  grep -E '^test .* \.\.\. ignored$|# (SKIP|TODO)[[:space:]]*$' "$1" || true
}

# suite NAME KIND MIN COMMAND...   KIND is "lint" (counts as one) or "tests" (counts its
# tests; fewer than MIN passing, or any unexplained skip, fails the suite)
suite() {
  local name="$1" kind="$2" min="$3"; shift 3
  local log="$LOGS/$name.log" start=$SECONDS
  echo "==> $name: $*"
  "$@" >"$log" 2>&1
  local rc=$?
  local p f
  if [ "$kind" = lint ]; then
    if [ $rc -eq 0 ]; then p=1; f=0; else p=0; f=1; fi
  else
    read -r p f < <(count "$log")
    if [ $rc -ne 0 ] && [ "$f" -eq 0 ]; then f=1; fi   # a build failure counts as a failure
    local skips; skips="$(unexplained_skips "$log")"
    if [ -n "$skips" ]; then
      echo "    skipped or ignored without a reason:"; echo "$skips" | sed 's/^/    | /'
      f=$((f + $(echo "$skips" | wc -l))); rc=1
    fi
    if [ "$p" -lt "$min" ]; then
      echo "    only $p tests passed, at least $min expected (a suite that runs nothing fails)"
      f=$((f + 1)); rc=1
    fi
  fi
  passed=$((passed + p)); failed=$((failed + f))
  if [ $rc -ne 0 ]; then
    failed_suites+=("$name")
    echo "    FAILED ($p passed, $f failed, $((SECONDS - start)) s); last lines of $log:"
    tail -n 40 "$log" | sed 's/^/    | /'
  else
    echo "    ok ($p passed, $((SECONDS - start)) s)"
  fi
}

suite fmt lint 0 cargo fmt --all -- --check
suite clippy-native lint 0 cargo clippy --workspace --all-targets -- -D warnings
suite clippy-wasm lint 0 cargo clippy --target wasm32-unknown-unknown -p refinery-engine -p refinery-formats -p refinery-engine-wasm -p refinery-app -- -D warnings
suite native tests 100 cargo test --workspace --no-fail-fast
suite crate lint 0 scripts/crate-check.sh
suite fuzz lint 0 scripts/fuzz.sh 20
suite web-bundle lint 0 scripts/build-web.sh
suite wasm tests 3 wasm-pack --log-level warn test --headless --chrome crates/app
suite browser tests 76 node --test tests/e2e/
# The npm tarball and the wheel, installed into a fresh project and virtualenv (the npm
# package from the web bundle's engine module, built above).
suite packages tests 20 tests/packages/run.sh --prebuilt

echo
if [ ${#failed_suites[@]} -gt 0 ]; then
  echo "failed suites: ${failed_suites[*]}"
fi
echo "total: $passed passed, $failed failed"
[ "$failed" -eq 0 ] && [ ${#failed_suites[@]} -eq 0 ]
