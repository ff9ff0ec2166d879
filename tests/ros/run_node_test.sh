#!/usr/bin/env bash
# Integration test of fednav_node (docs/ros.md, "Integration test"): a private roscore, a simulated
# bag (fednav simulate --format rosbag) played at real time into the node, its odometry recorded
# and compared with `fednav run` on the same bag; counts, drops and the LiDAR latency checked.
# Usage: tests/ros/run_node_test.sh BUILD_DIR [SECONDS]   (SECONDS of simulation, default 10)
# Environment: FEDNAV_ROS_PLAY_RATE (default 0.5: half real time, which keeps the node lossless on
# a machine shared with builds; 1 plays at real time); FEDNAV_ROS_MAX_LATENCY (the node's
# max_latency, default 0.2 s: on a busy machine a cloud can reach the node 100 ms after IMU samples
# published after it, and the node's default 0.06 s would refuse it); FEDNAV_ROS_LATENCY_P99_MS (the
# latency bound, default (max_latency - 0.05 s) / rate + 100 ms: the scan is taken at mid-sweep and
# processed max_latency of data time after that, which the player stretches by 1 / rate, plus the
# processing); FEDNAV_ROS_SENSORS_IN_ORDER (the node's sensors_in_order, default true).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
source "$here/private_ros.sh" "ros test" "$1"
seconds=${2:-10}
max_latency=${FEDNAV_ROS_MAX_LATENCY:-0.2}
rate=${FEDNAV_ROS_PLAY_RATE:-0.5}
export FEDNAV_ROS_LATENCY_P99_MS=${FEDNAV_ROS_LATENCY_P99_MS:-$("$python" -c "print(1e3 * ($max_latency - 0.05) / $rate + 100)")}

"$build/fednav" simulate --world office --path zigzag --seed 1 --duration "$seconds" --format rosbag \
  --out "$work/sim.bag" 2>"$work/simulate.log"
"$build/fednav" run --dataset "$work/sim.bag" --out "$work/run" --methods federated 2>"$work/run.log"
stamp "simulated ${seconds} s and ran fednav run"

start_roscore

# The known start: the ground truth's pose at the alignment's end, as fednav run takes it.
"$build/fednav_node" __name:=fednav_node _sensors:="$work/sim.sensors.yaml" _start_topic:=/ground_truth/odom \
  _imu_frame:=imu_link _lidar_frame:=velodyne _camera_frame:=camera _max_latency:="$max_latency" _max_age:=3 _idle_flush:=6 \
  _sensors_in_order:="${FEDNAV_ROS_SENSORS_IN_ORDER:-true}" \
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
/usr/lib/rosbag/play --clock -q -d 1 -r "$rate" "$work/sim.bag" >"$work/play.log" 2>&1
stamp "played"
# The node processes what its latency window holds once the topics are idle for 6 s (idle_flush: a
# busy player stalls for seconds)
# and then writes its counters; wait for them to cover the whole bag (a slow node catches up).
imu_count=$("$python" -c "import rosbag,sys; print(rosbag.Bag(sys.argv[1]).get_message_count(['/imu/data']))" "$work/sim.bag")
for _ in $(seq 300); do
  [[ -f "$work/node_stats.json" ]] && grep -q "\"imu\": $imu_count," "$work/node_stats.json" && break
  sleep 0.2
done
sleep 0.5  # the last odometry messages reach the recorder
kill -INT "$recorder" && wait "$recorder" || true
status=0
"$python" "$here/compare_node_output.py" "$work/node.bag" "$work/run/trajectories.bag" "$work/sim.bag" \
  "$work/node_stats.json" || status=1

# Bad input: each kind dropped with its reason logged, and the node keeps running.
mv "$work/node_stats.json" "$work/node_stats_replay.json"
"$python" "$here/publish_bad_messages.py" "$seconds" >"$work/bad_input.log" 2>&1 ||
  { echo "ros test: FAILED: could not publish the bad messages (see $work/bad_input.log)" && status=1; }
for _ in $(seq 100); do [[ -f "$work/node_stats.json" ]] && break; sleep 0.2; done
if ! kill -0 "$node" 2>/dev/null; then
  echo "ros test: FAILED: the node exited on bad input (see $work/node.log)" && status=1
fi
"$python" - "$work/node_stats_replay.json" "$work/node_stats.json" "$work/node.log" <<'PY' || status=1
import json, sys
before, after = (json.load(open(f))["dropped"] for f in sys.argv[1:3])
log = open(sys.argv[3]).read()
dropped = {k: after[k] - before[k] for k in after}
print(f"ros test: bad input: dropped imu {dropped['imu']}, lidar {dropped['lidar']}, camera {dropped['camera']}")
want = ["non-finite field", "wrong frame", "stamp in the future", "stamp in the past", "undecodable",
        "refused by the navigator"]
missing = [w for w in want if f"({w})" not in log]
if dropped != {"imu": 5, "lidar": 1, "camera": 1} or missing:
    sys.exit(f"ros test: FAILED: bad input: expected 5 IMU, 1 cloud, 1 image dropped; reasons not logged: {missing}")
PY
kill -INT "$node" && wait "$node" || true
pids=("${pids[@]:0:1}")
[[ $status == 0 ]] && echo "ros test: passed"
exit $status
