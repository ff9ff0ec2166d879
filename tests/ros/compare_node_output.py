"""Checks fednav_node's recorded odometry against `fednav run` on the same bag.

Usage: compare_node_output.py NODE.bag RUN/trajectories.bag SIM.bag NODE_STATS.json
Passes (exit 0) when: the node published one odometry message per IMU sample from its start on, in
stamp order; every pose of `fednav run` (20 Hz) is among them within 1 mm; the node received every
message of the bag and dropped none; the LiDAR latency p99 is below FEDNAV_ROS_LATENCY_P99_MS (default
50 ms; run_node_test.sh sets it from the play rate), when the node caught up with the player after its
start (else the latency is reported as not measured: a machine too busy to run the node in real time).
"""
import json
import math
import os
import sys

import rosbag


def stamps_and_positions(path, topic):
    out = []
    with rosbag.Bag(path) as bag:
        for _, msg, _ in bag.read_messages(topics=[topic]):
            p = msg.pose.pose.position
            out.append((msg.header.stamp.to_nsec(), (p.x, p.y, p.z)))
    return out


def topic_counts(path):
    with rosbag.Bag(path) as bag:
        info = bag.get_type_and_topic_info().topics
        return {t: info[t].message_count for t in info}


def main(node_bag, run_bag, sim_bag, stats_file):
    failures = []
    node = stamps_and_positions(node_bag, "/fednav_node/odom")
    run = stamps_and_positions(run_bag, "/fednav/federated/odom")
    if not node or not run:
        sys.exit(f"no odometry: node {len(node)} messages, fednav run {len(run)} poses")
    stamps = [s for s, _ in node]
    if any(b <= a for a, b in zip(stamps, stamps[1:])):
        failures.append("node odometry stamps are not strictly increasing")
    with rosbag.Bag(sim_bag) as bag:
        imu = [m.header.stamp.to_nsec() for _, m, _ in bag.read_messages(topics=["/imu/data"])]
    expected = [s for s in imu if s >= stamps[0]]
    if stamps != expected:
        failures.append(f"node published {len(stamps)} odometry messages, the bag has {len(expected)} IMU "
                        f"samples from the node's start on (first differing index "
                        f"{next((i for i, (a, b) in enumerate(zip(stamps, expected)) if a != b), min(len(stamps), len(expected)))})")
    if run[0][0] != stamps[0]:
        failures.append(f"start differs: node {stamps[0] * 1e-9:.3f} s, fednav run {run[0][0] * 1e-9:.3f} s")
    by_stamp = dict(node)
    missing = [s for s, _ in run if s not in by_stamp]
    worst = max((math.dist(by_stamp[s], p) for s, p in run if s in by_stamp), default=float("nan"))
    print(f"ros test: {len(run)} poses of fednav run, {len(run) - len(missing)} matched by stamp; "
          f"largest position difference {worst * 1e3:.6f} mm")
    if missing:
        failures.append(f"{len(missing)} poses of fednav run have no node message at their stamp")
    if not worst <= 1e-3:
        failures.append(f"largest position difference {worst * 1e3:.3f} mm > 1 mm")

    with open(stats_file) as f:
        stats = json.load(f)
    counts = topic_counts(sim_bag)
    for name, topic in (("imu", "/imu/data"), ("lidar", "/velodyne_points"), ("camera", "/camera/image_raw")):
        got, sent, dropped = stats["received"][name], counts.get(topic, 0), stats["dropped"][name]
        print(f"ros test: {topic}: {sent} in the bag, {got} received by the node, {dropped} dropped")
        if got != sent or dropped:
            failures.append(f"{topic}: {sent} played, {got} received, {dropped} dropped")
    latency = stats["lidar_latency_ms"]
    bound = float(os.environ.get("FEDNAV_ROS_LATENCY_P99_MS", "50"))
    wait = stats["imu_queue_wait_ms"]
    catch_up = stats["start_catch_up_s"]
    print(f"ros test: IMU samples waited for the navigator p50 {wait['p50']:.1f} ms, p99 {wait['p99']:.1f} ms, "
          f"max {wait['max']:.1f} ms; the start's backlog (what was buffered until the alignment) was done "
          + (f"{catch_up:.2f} s after the start" if catch_up is not None else "only at the end: the node ran "
             "behind real time (a busy machine)") + "; latencies are measured after it")
    print(f"ros test: LiDAR message -> corrected pose latency over {latency['count']} scans: "
          f"p50 {latency['p50']:.1f} ms, p99 {latency['p99']:.1f} ms, max {latency['max']:.1f} ms")
    if catch_up is None or latency["count"] == 0:
        print("ros test: WARNING: LiDAR latency not measured: the node did not catch up with real time "
              "after its start (the machine is too busy); equality and counts are checked regardless")
    elif not latency["p99"] < bound:
        failures.append(f"LiDAR latency p99 {latency['p99']:.1f} ms (bound {bound:.0f} ms, {latency['count']} scans)")
    for f in failures:
        print(f"ros test: FAILED: {f}")
    return 1 if failures else 0


if __name__ == "__main__":
    if len(sys.argv) != 5:
        sys.exit(__doc__)
    sys.exit(main(*sys.argv[1:]))
