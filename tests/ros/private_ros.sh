# Sourced by the ROS integration tests: a private ROS 1 world for one test. After
#   source private_ros.sh NAME BUILD_DIR
# $build, $work (an empty build/test_scratch/NAME), $python (Debian's, with the ROS 1 modules) and
# the master's environment (a random port, logs and home in $work) are set; `stamp TEXT` prints a
# timed line; `pids` lists the processes to stop at exit (roscore first, from start_roscore).
# Without fednav_node (ROS 1 not installed) the test is reported skipped and the script exits 0.
test_name=$1
build=$(cd "$2" && pwd)
if [[ ! -x "$build/fednav_node" ]]; then
  echo "$test_name: SKIPPED: $build/fednav_node was not built (ROS 1 not installed: make deps installs it)"
  exit 0
fi
work="$build/test_scratch/${test_name// /_}"
rm -rf "$work" && mkdir -p "$work"
python=/usr/bin/python3  # the ROS 1 Python modules are Debian's
port=$((20000 + RANDOM % 20000))
export ROS_MASTER_URI="http://127.0.0.1:$port" ROS_HOSTNAME=127.0.0.1 ROS_HOME="$work/ros_home" ROS_LOG_DIR="$work/log"
pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill -INT "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
}
trap cleanup EXIT
stamp() { echo "$test_name: $1 ($(date +%s.%N | cut -c1-14))"; }

# The master, with simulated time: the bags are played with their clock.
start_roscore() {
  roscore -p "$port" >"$work/roscore.log" 2>&1 &
  pids+=($!)
  for _ in $(seq 100); do rosparam list >/dev/null 2>&1 && break; sleep 0.2; done
  rosparam set /use_sim_time true
}
