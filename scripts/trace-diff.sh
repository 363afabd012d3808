#!/usr/bin/env bash
# Compares the CLI's --trace output of two builds on every case of ../shared/cases and every
# algorithm variant the CLI offers (the "no behaviour change" check of a refactor).
#
#   scripts/trace-diff.sh record DIR [BINARY]   write DIR/<case>.<variant>.sha (trace + outputs)
#   scripts/trace-diff.sh compare DIR [BINARY]  the same into a temp dir, then diff against DIR
#
# BINARY defaults to target/release/refinery (build it first: cargo build --release -p refinery-cli).
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
mode="$1"; out="$2"; bin="${3:-$here/target/release/refinery}"
cases="$here/../shared/cases"
variants=(
  "default:-pq30"
  "default33:-pq33"
  "ruppert:-pq25 --ruppert"
  "ruppert-lens:-pq25 --ruppert --lens"
  "ruppert-boundlens:-pq30 --ruppert --bound-lens"
  "chew:-pq25 --ruppert --chew"
  "shells:-pq25 --ruppert --shells"
  "term:-pq33 --ruppert --terminator"
  "term-lens:-pq33 --ruppert --terminator --lens"
  "term-ace-edge:-pq30 --ruppert --terminator=ACE+edge --lens"
  "range:-pq30 --ruppert --terminator --range-restricted --offcenter"
  "segfree:-pq25 --ruppert --interior-bound=segfree"
  "radius:-pq25 --ruppert --interior-bound=radius"
  "lop:-pq20.7 --ruppert --corner-lop"
  "mpw:-pq30 --mpw"
  "heap:-pq30 --ruppert --queue=heap"
  "fifo:-pq30 --ruppert --queue=fifo"
  "area:-pq30 -a0.01"
)
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
dest="$out"; [ "$mode" = compare ] && dest="$work/now"
mkdir -p "$dest"
for f in "$cases"/*.poly; do
  name="$(basename "$f" .poly)"
  for v in "${variants[@]}"; do
    key="${v%%:*}"; sw="${v#*:}"
    cp "$f" "$work/in.poly"
    # shellcheck disable=SC2086
    "$bin" $sw -Q --trace="$work/trace.jsonl" "$work/in.poly" >/dev/null 2>"$work/err" || true
    cat "$work/trace.jsonl" "$work"/in.1.* "$work/err" 2>/dev/null | sha256sum | cut -c1-16 > "$dest/$name.$key.sha"
    rm -f "$work"/in.1.* "$work/trace.jsonl"
  done
done
n="$(ls "$dest" | wc -l)"
if [ "$mode" = compare ]; then
  if diff -r "$out" "$dest" >"$work/diff"; then echo "trace-diff: $n runs identical"; else
    echo "trace-diff: differences:"; cat "$work/diff"; exit 1; fi
else echo "trace-diff: recorded $n runs in $out"; fi
