#!/usr/bin/env bash
# Integration test of the federation over three nodes (docs/ros.md, "The federation over three
# nodes"): a private roscore, fednav_node as the main filter and as the LiDAR's and the camera's
# sub-filters, a simulated bag played into them, the main filter's odometry recorded; the camera's
# node is killed for 10 s of the bag and started again. compare_federation_output.py then checks the
# fused error against `fednav run` on the same bag (before the kill) and on the same bag with the
# camera blind for those 10 s (the whole run), the output through the kill, and the re-admission.
# Usage: tests/ros/run_federation_test.sh BUILD_DIR [SECONDS]   (default 45 s of simulation)
# Environment: FEDNAV_ROS_PLAY_RATE (default 0.5: half real time, as run_node_test.sh);
# FEDNAV_ROS_MAX_LATENCY (the nodes' max_latency, default 0.2 s, as run_node_test.sh);
# FEDNAV_ROS_PATH (the office path, default zigzag; circle lasts 66.8 s).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
source "$here/private_ros.sh" "federation test" "$1"
seconds=${2:-45}
max_latency=${FEDNAV_ROS_MAX_LATENCY:-0.2}
rate=${FEDNAV_ROS_PLAY_RATE:-0.5}
kill_at=$("$python" -c "print(round(0.6 * $seconds))")  # s of bag time
outage=10

# A global shutter and exact calibrations: the test compares the distributed filter with the one
# process on the same data, and a VO that restarts quickly after its node is killed keeps the
# comparison to the federation's plumbing.
simulate() {  # OUT [FAULTS]
  "$build/fednav" simulate --world office --path "${FEDNAV_ROS_PATH:-zigzag}" --seed 1 --duration "$seconds" --format rosbag \
    --global-shutter --exact-calibration \
    --out "$1" ${2:+--faults "$2"} 2>"$1.log"
}
simulate "$work/sim.bag"
simulate "$work/blind.bag" "camera-blackout:$kill_at:$outage"
"$build/fednav" run --dataset "$work/sim.bag" --out "$work/run" --methods federated 2>"$work/run.log"
"$build/fednav" run --dataset "$work/blind.bag" --out "$work/run_blind" --methods federated 2>"$work/run_blind.log"
stamp "simulated ${seconds} s twice (the second with the camera blind from ${kill_at} s for ${outage} s) and ran fednav run"

start_roscore

common=(_sensors:="$work/sim.sensors.yaml" _max_latency:="$max_latency" _max_age:=3 _idle_flush:=6)
start_node() {  # NAME ROLE LOG [ARGS...]
  local name=$1 role=$2 log=$3
  shift 3
  "$build/fednav_node" __name:="$name" _role:="$role" "${common[@]}" _stats_file:="$work/$name.json" "$@" \
    >>"$log" 2>&1 &
  pids+=($!)
}
start_node fednav_main main "$work/main.log" _start_topic:=/ground_truth/odom
main=${pids[-1]}
start_node fednav_lidar lidar "$work/lidar.log"
start_node fednav_camera camera "$work/camera.log"
camera=${pids[-1]}
/usr/lib/rosbag/record -O "$work/main.bag" /fednav_main/odom __name:=fednav_recorder >"$work/record.log" 2>&1 &
recorder=$!
pids+=($recorder)
ready=0
for _ in $(seq 150); do
  imu_info=$(rostopic info /imu/data 2>/dev/null || true)
  solutions=$(rostopic info /fednav/local_solutions 2>/dev/null || true)
  odom_info=$(rostopic info /fednav_main/odom 2>/dev/null || true)
  if [[ "$imu_info" == *fednav_main* && "$imu_info" == *fednav_lidar* && "$imu_info" == *fednav_camera* &&
        "$solutions" == *fednav_lidar* && "$solutions" == *fednav_camera* && "$odom_info" == *fednav_recorder* ]]; then
    ready=1 && break
  fi
  sleep 0.2
done
[[ $ready == 1 ]] || { echo "federation test: FAILED: the nodes or the recorder did not come up (see $work/*.log)"; exit 1; }
bag_start=$("$python" -c "import rosbag,sys; print(rosbag.Bag(sys.argv[1]).get_start_time())" "$work/sim.bag")
stamp "three nodes and the recorder up; playing at rate $rate"
/usr/lib/rosbag/play --clock -q -d 1 -r "$rate" "$work/sim.bag" >"$work/play.log" 2>&1 &
player=$!
pids+=($player)
# The player's clock, the bag time the nodes see, reaching a time from the bag's start.
wait_for_clock() { "$python" "$here/wait_for_clock.py" "$("$python" -c "print($bag_start + $1)")"; }
killed=$(wait_for_clock "$kill_at")
kill -KILL "$camera"
stamp "camera sub-filter killed at bag time $killed s"
restarted=$(wait_for_clock $((kill_at + outage)))
start_node fednav_camera camera "$work/camera.log"
stamp "camera sub-filter started again at bag time $restarted s"
wait "$player"
stamp "played"
imu_count=$("$python" -c "import rosbag,sys; print(rosbag.Bag(sys.argv[1]).get_message_count(['/imu/data']))" "$work/sim.bag")
for _ in $(seq 300); do
  [[ -f "$work/fednav_main.json" ]] && grep -q "\"imu\": $imu_count," "$work/fednav_main.json" && break
  sleep 0.2
done
sleep 0.5
kill -INT "$recorder" && wait "$recorder" || true
status=0
"$python" "$here/compare_federation_output.py" "$work/main.bag" "$work/run/trajectories.bag" \
  "$work/run_blind/trajectories.bag" "$work/sim.bag" "$work/fednav_main.json" "$kill_at" "$outage" || status=1
[[ $status == 0 ]] && echo "federation test: passed"
exit $status
