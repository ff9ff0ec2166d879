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

# report PID STATUS: the result of the target that process ran; fails the script on a finding.
declare -A target_of
report() {
  local name
  name=$(basename "${target_of[$1]}")
  if [[ $2 -ne 0 ]]; then
    tail -40 "$work_root/$name.log"
    echo "fuzz: $name FAILED" >&2
    exit 1
  fi
  echo "fuzz: $name ran ${seconds}s: $(grep -E "^#[0-9]+.*DONE" "$work_root/$name.log" | tail -1 || true)"
}

running=0
for target in "${targets[@]}"; do
  if ((running >= jobs)); then
    status=0
    wait -n -p finished "${!target_of[@]}" || status=$?
    report "$finished" "$status"
    unset "target_of[$finished]"
    running=$((running - 1))
  fi
  fuzz_one "$target" &
  target_of[$!]=$target
  running=$((running + 1))
done
while ((running > 0)); do
  status=0
  wait -n -p finished "${!target_of[@]}" || status=$?
  report "$finished" "$status"
  unset "target_of[$finished]"
  running=$((running - 1))
done
