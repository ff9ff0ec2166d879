#!/usr/bin/env bash
# Runs every libFuzzer target in BUILD_DIR/fuzz for SECONDS each, from its seed corpus in fuzz/corpus/<name>.
# A crash, leak or sanitizer report makes the script fail. The seed is fixed so that a CI run
# explores the same inputs as the run that was checked before submitting.
set -euo pipefail
build_dir=${1:?build dir}
seconds=${2:-45}
root=$(cd "$(dirname "$0")/.." && pwd)
shopt -s nullglob
targets=("$build_dir"/fuzz/fuzz_*)
if [[ ${#targets[@]} -eq 0 ]]; then
  echo "fuzz: no targets found in $build_dir/fuzz" >&2
  exit 1
fi
for target in "${targets[@]}"; do
  name=$(basename "$target")
  seeds="$root/fuzz/corpus/${name#fuzz_}"
  work=$(mktemp -d)
  [[ -d "$seeds" ]] && cp -r "$seeds"/. "$work"/
  echo "fuzz: $name for ${seconds}s"
  "$target" -seed=1 -max_total_time="$seconds" -max_len=4096 -rss_limit_mb=2048 -print_final_stats=0 "$work" \
    >"$work.log" 2>&1 || { tail -40 "$work.log"; echo "fuzz: $name FAILED" >&2; exit 1; }
  grep -E "^#[0-9]+.*DONE" "$work.log" | tail -1 || true
  rm -rf "$work" "$work.log"
done
