#!/usr/bin/env bash
# Integration test of fednav_node (docs/ros.md, "Integration test"): a private roscore, a simulated
# bag (fednav simulate --format rosbag) played at real time into the node, its odometry recorded
# and compared with `fednav run` on the same bag; counts, drops and the LiDAR latency checked.
# Usage: tests/ros/run_node_test.sh BUILD_DIR [SECONDS]   (SECONDS of simulation, default 10)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=$(cd "$1" && pwd)
seconds=${2:-10}
work="$build/test_scratch/ros_node"
rm -rf "$work" && mkdir -p "$work"
python=/usr/bin/python3  # the ROS 1 Python modules are Debian's

# Everything ROS of this test is private: its own master port, log folder and home.
port=$((20000 + RANDOM % 20000))
export ROS_MASTER_URI="http://127.0.0.1:$port" ROS_HOSTNAME=127.0.0.1 ROS_HOME="$work/ros_home" ROS_LOG_DIR="$work/log"
pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill -INT "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
}
trap cleanup EXIT
stamp() { echo "ros test: $1 ($(date +%s.%N | cut -c1-14))"; }

"$build/fednav" simulate --world office --path zigzag --seed 1 --duration "$seconds" --format rosbag \
  --out "$work/sim.bag" 2>"$work/simulate.log"
"$build/fednav" run --dataset "$work/sim.bag" --out "$work/run" --methods federated 2>"$work/run.log"
stamp "simulated ${seconds} s and ran fednav run"

roscore -p "$port" >"$work/roscore.log" 2>&1 &
pids+=($!)
for _ in $(seq 100); do rosparam list >/dev/null 2>&1 && break; sleep 0.2; done
rosparam set /use_sim_time true

# The known start: the ground truth's pose at the alignment's end, as fednav run takes it.
"$build/fednav_node" __name:=fednav_node _sensors:="$work/sim.sensors.yaml" _start_topic:=/ground_truth/odom \
  _stats_file:="$work/node_stats.json" >"$work/node.log" 2>&1 &
node=$!
pids+=($node)
/usr/lib/rosbag/record -O "$work/node.bag" /fednav_node/odom /diagnostics __name:=fednav_recorder >"$work/record.log" 2>&1 &
recorder=$!
pids+=($recorder)
# Wait until the node subscribes to the IMU and the recorder to the node's odometry.
ready=0
for _ in $(seq 150); do
  imu_info=$(rostopic info /imu/data 2>/dev/null || true)
  odom_info=$(rostopic info /fednav_node/odom 2>/dev/null || true)
  if [[ "$imu_info" == *fednav_node* && "$odom_info" == *fednav_recorder* ]]; then ready=1 && break; fi
  sleep 0.2
done
[[ $ready == 1 ]] || { echo "ros test: FAILED: node or recorder did not come up (see $work/*.log)"; exit 1; }
stamp "node and recorder up; playing"
/usr/lib/rosbag/play --clock -q -d 1 "$work/sim.bag" >"$work/play.log" 2>&1
stamp "played"
# The node processes what its latency window holds once the topics are idle for 1 s (idle_flush)
# and then writes its counters; wait for them to cover the whole bag (a slow node catches up).
imu_count=$("$python" -c "import rosbag,sys; print(rosbag.Bag(sys.argv[1]).get_message_count(['/imu/data']))" "$work/sim.bag")
for _ in $(seq 300); do
  [[ -f "$work/node_stats.json" ]] && grep -q "\"imu\": $imu_count," "$work/node_stats.json" && break
  sleep 0.2
done
sleep 0.5  # the last odometry messages reach the recorder
kill -INT "$recorder" && wait "$recorder" || true
kill -INT "$node" && wait "$node" || true
pids=("${pids[@]:0:1}")
"$python" "$here/compare_node_output.py" "$work/node.bag" "$work/run/trajectories.bag" "$work/sim.bag" \
  "$work/node_stats.json"
