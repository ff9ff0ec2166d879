#!/usr/bin/env bash
# Runs every benchmark program in BUILD_DIR/bench and prints its figures.
set -euo pipefail
build_dir=${1:?build dir}
shopt -s nullglob
for b in "$build_dir"/bench/bench_*; do
  [[ -x "$b" ]] || continue
  echo "== $(basename "$b")"
  "$b"
done
