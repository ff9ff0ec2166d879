#!/usr/bin/env bash
# Runs every libFuzzer target in BUILD_DIR/fuzz for SECONDS each, from its seed corpus in
# fuzz/corpus/<name>, JOBS targets at a time (default: the number of CPUs).
# A crash, leak or sanitizer report makes the script fail. The seed is fixed so that a CI run
# explores the same inputs as the run that was checked before submitting.
set -euo pipefail
build_dir=${1:?build dir}
seconds=${2:-45}
jobs=${3:-$(nproc)}
root=$(cd "$(dirname "$0")/.." && pwd)
shopt -s nullglob
targets=("$build_dir"/fuzz/fuzz_*)
if [[ ${#targets[@]} -eq 0 ]]; then
  echo "fuzz: no targets found in $build_dir/fuzz" >&2
  exit 1
fi
work_root=$(mktemp -d)
trap 'rm -rf "$work_root"' EXIT

# fuzz_one TARGET: runs it in its own folder; its log is $work_root/NAME.log.
fuzz_one() {
  local target=$1 name seeds work
  name=$(basename "$target")
  seeds="$root/fuzz/corpus/${name#fuzz_}"
  work="$work_root/$name"
  mkdir -p "$work"
  [[ -d "$seeds" ]] && cp -r "$seeds"/. "$work"/
  "$target" -seed=1 -max_total_time="$seconds" -max_len=4096 -rss_limit_mb=2048 -print_final_stats=0 "$work" \
    >"$work.log" 2>&1
}

# reap_one: waits for one running target to end and reports it; fails the script on a finding.
declare -A target_of=()
reap_one() {
  local finished status=0 name
  wait -n -p finished "${!target_of[@]}" || status=$?
  name=$(basename "${target_of[$finished]}")
  unset "target_of[$finished]"
  if [[ $status -ne 0 ]]; then
    tail -40 "$work_root/$name.log"
    echo "fuzz: $name FAILED" >&2
    exit 1
  fi
  echo "fuzz: $name ran ${seconds}s: $(grep -E "^#[0-9]+.*DONE" "$work_root/$name.log" | tail -1 || true)"
}

for target in "${targets[@]}"; do
  ((${#target_of[@]} < jobs)) || reap_one
  fuzz_one "$target" &
  target_of[$!]=$target
done
while ((${#target_of[@]} > 0)); do
  reap_one
done
