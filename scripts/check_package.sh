#!/usr/bin/env bash
# Installs a built tree into a temporary prefix, builds examples/external against the installed
# CMake package (find_package(fednav)) and runs it on a short simulated dataset.
# Usage: scripts/check_package.sh [BUILD_DIR]   (default build/, built by `make build`)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

cmake --install "$build" --prefix "$work/prefix" >/dev/null
cmake -S examples/external -B "$work/example" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null 2>&1
cmake --build "$work/example" >/dev/null
"$work/prefix/bin/fednav" simulate --world office --path zigzag --seed 1 --duration 12 --out "$work/data" >/dev/null 2>&1
"$work/example/navigate" "$work/data" >"$work/poses.txt"
# The robot stands still for the first seconds (static alignment), then drives: the run must end with
# every sensor healthy.
lines=$(grep -c '^t ' "$work/poses.txt" || true)
if [[ "$lines" -lt 2 ]] || ! tail -1 "$work/poses.txt" | grep -q 'imu healthy lidar healthy camera healthy'; then
  echo "package: the example built against the installed package printed $lines poses, ending:" >&2
  cat "$work/poses.txt" >&2
  exit 1
fi
echo "package: installed, examples/external built against it, $lines poses printed"
