#!/usr/bin/env bash
# Runs `fednav run` on every real recording in ../shared/data that it can open and prints, per
# recording, the methods that ran, their ATE, CPU seconds and real-time factor, and the methods
# skipped with the reason; docs/io.md, "Real recordings through `fednav run`", is its output.
# Usage: scripts/run_real_recordings.sh FEDNAV_BINARY OUT_DIR
# The data folder is ../shared/data beside the repository (FEDNAV_SHARED_DATA overrides it); when
# it is absent the script says so and exits 0. Needs jq for the summaries.
set -euo pipefail
fednav=${1:?usage: run_real_recordings.sh FEDNAV_BINARY OUT_DIR}
out=${2:?usage: run_real_recordings.sh FEDNAV_BINARY OUT_DIR}
repo=$(cd "$(dirname "$0")/.." && pwd)
data=${FEDNAV_SHARED_DATA:-$repo/../shared/data}
if [[ ! -d "$data" ]]; then
  echo "run_real_recordings: $data is absent: no real recordings to run (skipped)"
  exit 0
fi
data=$(cd "$data" && pwd)
command -v jq >/dev/null || { echo "run_real_recordings: jq not found (apt-get install jq)" >&2; exit 1; }
mkdir -p "$out"
out=$(cd "$out" && pwd)

# summary NAME: one line per method of OUT/NAME/metrics.json
summary() {
  jq -r '.duration as $d | "  duration \($d | . * 10 | round / 10) s",
    (.methods | to_entries[] | .value as $m | if $m.ran then
      "  \(.key): ATE " + (if $m.ate then "\($m.ate.rmse | . * 1000 | round / 1000) m (\($m.ate_alignment))"
                           elif ($m.note | test("no error figures: ")) then
                             "none (" + ($m.note | sub(".*no error figures: "; "")) + ")"
                           else "none" end)
      + ", CPU \($m.seconds | . * 100 | round / 100) s, real-time factor "
      + "\($m.realtime_factor | . * 10 | round / 10), \($m.poses) poses"
      + (if $m.final_position then ", final position \($m.final_position | map(. * 100 | round / 100))"
         else "" end)
    else "  \(.key): \($m.note)" end)' "$out/$1/metrics.json"
}

# run NAME DATASET [fednav run options]: runs every method (the default) on DATASET
run() {
  local name=$1 dataset=$2
  shift 2
  echo "== $name: $dataset"
  if [[ ! -e "$dataset" ]]; then
    echo "  absent: skipped"
    return
  fi
  local t0 t1
  t0=$(date +%s.%N)
  "$fednav" run --dataset "$dataset" --out "$out/$name" "$@" > "$out/$name.log" 2>&1 ||
    { echo "  fednav run failed:"; tail -n 3 "$out/$name.log"; return; }
  t1=$(date +%s.%N)
  printf '  wall %.2f s (log: %s)\n' "$(echo "$t1 - $t0" | bc)" "$out/$name.log"
  grep '  note: ' "$out/$name.log" || true
  summary "$name"
}

# evaluate NAME METHOD GROUND_TRUTH FORMAT ALIGN: fednav eval of a written trajectory
evaluate() {
  local est="$out/$1/$2.tum"
  if [[ ! -f "$est" ]]; then
    echo "  eval $2: no trajectory written (no poses)"
    return
  fi
  "$fednav" eval --gt "$3" --est "$est" --format "$4" --align "$5" --json 2>/dev/null |
    jq -r --arg m "$2" '"  eval \($m): ATE \(.ate.rmse | . * 1000 | round / 1000) m" +
      " (\(.alignment.method)), \(.matched) matched"' ||
    echo "  eval $2: fednav eval failed"
}

# A EuRoC MAV layout (symbolic links) for the IMU logs shipped as flat files.
euroc_layout() {
  local dir=$1 imu=$2 yaml=$3 gt=$4
  mkdir -p "$dir/mav0/imu0" "$dir/mav0/state_groundtruth_estimate0"
  ln -sfn "$imu" "$dir/mav0/imu0/data.csv"
  ln -sfn "$yaml" "$dir/mav0/imu0/sensor.yaml"
  ln -sfn "$gt" "$dir/mav0/state_groundtruth_estimate0/data.csv"
}

layouts="$out/layouts"

# ROS 1 bag: IMU + wheel odometry + GPS, no ground truth; the mounting comes from configs/.
husky=$data/fusion/husky_imu_wheelodom_gps_rl_test1/test1.bag
run husky_test1 "$husky" --sensors "$repo/configs/husky_rl_test1.sensors.yaml"
if [[ -f "$out/husky_test1/metrics.json" ]]; then
  echo "  distance of the final position from robot_localization's EKF end (-40.0454, -76.9988, -2.6974):"
  jq -r '.methods | to_entries[] | select(.value.final_position) | .value.final_position as $p |
    "    \(.key): \((($p[0] + 40.0454) * ($p[0] + 40.0454) + ($p[1] + 76.9988) * ($p[1] + 76.9988)
       + ($p[2] + 2.6974) * ($p[2] + 2.6974)) | sqrt | . * 100 | round / 100) m"' \
    "$out/husky_test1/metrics.json"
fi

# PCD folder: Ouster keyframes with SC-PGO poses (the reference, approximate).
run mulran_riverside02 "$data/lidar/mulran_riverside02_keyframes"

# ROS 1 bag (lz4): 5 Luminar clouds; its Stage ground truth is 7 s after the clouds.
run embag_lz4 "$data/ros/embag_lz4_pointcloud2/test.bag"

# TUM RGB-D: 200 colour frames with motion-capture ground truth.
run tum_fr3_teddy "$data/vision/tum_fr3_teddy_first200"

# EuRoC cam0 only (10 of 95 frames, standing still); its ground truth is beside, not in the layout.
micro=$data/vision/euroc_V1_01_easy_micro
run euroc_V1_01_micro "$micro"
if [[ -d "$out/euroc_V1_01_micro" ]]; then
  for m in visual visual-orb; do
    evaluate euroc_V1_01_micro "$m" "$micro/groundtruth_V1_01_easy_vicon2gt.csv" euroc sim3
  done
fi

# EuRoC IMU logs shipped as flat files: run through a EuRoC layout of links to them. The V1_02
# snippet has no IMU sensor.yaml; it is the same ADIS16448, so V1_01's is used.
imu=$data/imu
if [[ -d "$imu/euroc_V1_01_easy" ]]; then
  euroc_layout "$layouts/euroc_V1_01_easy" "$imu/euroc_V1_01_easy/imu0_data.csv" \
    "$imu/euroc_V1_01_easy/imu0_sensor.yaml" "$imu/euroc_V1_01_easy/groundtruth_V1_01_easy_vicon2gt_20hz.csv"
  run euroc_V1_01_imu "$layouts/euroc_V1_01_easy"
fi
if [[ -d "$imu/euroc_V1_02_medium_snippet" && -d "$imu/euroc_V1_01_easy" ]]; then
  euroc_layout "$layouts/euroc_V1_02_medium_snippet" "$imu/euroc_V1_02_medium_snippet/imu0_data.csv" \
    "$imu/euroc_V1_01_easy/imu0_sensor.yaml" "$imu/euroc_V1_02_medium_snippet/gt0_data.csv"
  run euroc_V1_02_imu "$layouts/euroc_V1_02_medium_snippet"
fi

# 22 consecutive KITTI HDL-64E scans as PCD without times: a PCD folder of links with times.txt
# at the nominal 10 Hz.
kitti=$data/lidar/kitti_raw_udacity_data_1
if [[ -d "$kitti" ]]; then
  mkdir -p "$layouts/kitti_raw_udacity_data_1/scans"
  n=0
  for f in "$kitti"/*.pcd; do
    ln -sfn "$f" "$layouts/kitti_raw_udacity_data_1/scans/$(basename "$f")"
    n=$((n + 1))
  done
  awk -v n="$n" 'BEGIN { for (i = 0; i < n; ++i) printf "%.1f\n", i * 0.1 }' \
    > "$layouts/kitti_raw_udacity_data_1/times.txt"
  run kitti_raw_udacity "$layouts/kitti_raw_udacity_data_1"
fi

cat <<'EOF'
== not run (not recordings `fednav run` reads):
  fusion/radish_aces_2dlaser_odom_relations: CARMEN log (2D laser + odometry), no reader
  imu/broad: BROAD HDF5 trials, IMU orientation benchmark (docs/ins.md), not a Dataset layout
  imu/allan_variance_imu_utils: Allan-variance noise figures, no samples
  lidar/pcl_room_scan_pair, lidar/sad_16line_ring: single scans and scan pairs (fednav register,
    fednav features)
  trajectories/: reference and estimated trajectories for fednav eval (docs/eval.md), no sensors
EOF
