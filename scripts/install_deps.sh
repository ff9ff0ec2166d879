#!/usr/bin/env bash
# Installs the Debian packages fednav needs, only those that are missing.
# Usage: scripts/install_deps.sh [--with-peers]
#   --with-peers  also the libraries that benchmarks compare against (Open3D) and the plotting of
#                 their results (python3-matplotlib, for scripts/plot_registration.py).
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  clang libclang-rt-14-dev            # libFuzzer targets and the sanitizer build
  clang-format-14                     # the checked-in code style (.clang-format)
  libeigen3-dev libnanoflann-dev libyaml-cpp-dev libcli11-dev libfmt-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libembree-dev libtbb-dev libpng-dev
  libpcl-dev libopencv-dev libhdf5-dev
  # ROS 1 bags (optional in CMake): rosbag_storage with lz4/bz2, and the message headers
  librosbag-storage-dev libroslz4-dev libbz2-dev libroscpp-core-dev libstd-msgs-dev
  libsensor-msgs-dev libnav-msgs-dev libgeometry-msgs-dev libtf2-msgs-dev
  # the ROS 1 node (optional in CMake): roscpp, tf2_ros, diagnostics; roscore, rosbag play/record
  # and the Python message modules for its integration test (tests/ros/run_node_test.sh)
  libroscpp-dev libtf2-ros-dev libdiagnostic-msgs-dev ros-core python3-rosbag python3-rospy python3-sensor-msgs
  # the messages of the federation's three nodes (apps/ros/msg), generated at build time
  python3-gencpp python3-genmsg
)
if [[ "${1:-}" == "--with-peers" ]]; then
  packages+=(libopen3d-dev python3-matplotlib)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "deps: installing ${missing[*]}"
SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
