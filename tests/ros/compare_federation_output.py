"""Checks the federation's fused odometry (the main filter's) against `fednav run`.

Usage: compare_federation_output.py MAIN.bag RUN/trajectories.bag BLIND_RUN/trajectories.bag SIM.bag
                                    MAIN_STATS.json KILL_AT OUTAGE
KILL_AT and OUTAGE are seconds from the bag's start: the camera's sub-filter node was killed at
KILL_AT and started again OUTAGE later. Passes (exit 0) when:
- before the kill, the fused mean horizontal error is within 5 % + 3 mm of `fednav run`'s on the same
  bag (at fednav run's pose stamps, against the bag's ground truth);
- over the whole bag it is within 5 % + 3 mm of `fednav run`'s on the same recording with the camera
  blind for the same 10 s (the in-process blackout), and its worst error within 10 % + 5 mm.
The millimetres allow for what differs between processes that is not the fusion: the three nodes
run at the pace of the player and of a shared machine, so the camera's sub-filter does not track
exactly the frames the one process tracks (its direct VO's keyframes and window differ), which moves
errors of about a centimetre by a few millimetres from run to run;
- the main filter published a pose at every IMU sample from its start on, through the kill;
- the camera's solutions stopped for the outage and came back: its largest gap is the outage, it
  sent solutions again within 5 s of its restart, and the main filter takes it as healthy at the end.
"""
import bisect
import json
import math
import sys

import rosbag


def poses(path, topic):
    out = []
    with rosbag.Bag(path) as bag:
        for _, msg, _ in bag.read_messages(topics=[topic]):
            p = msg.pose.pose.position
            out.append((msg.header.stamp.to_sec(), (p.x, p.y)))
    return out


def at(series, t):
    """The position of a time-ordered series at t, interpolated; None outside it."""
    times = [s for s, _ in series]
    i = bisect.bisect_left(times, t)
    if i == 0 or i == len(series):
        return series[i][1] if i < len(series) and times[i] == t else None
    (t0, a), (t1, b) = series[i - 1], series[i]
    w = (t - t0) / (t1 - t0)
    return (a[0] + w * (b[0] - a[0]), a[1] + w * (b[1] - a[1]))


def errors(series, truth, stamps):
    out = {}
    for t in stamps:
        p, g = at(series, t), at(truth, t)
        if p is not None and g is not None:
            out[t] = math.dist(p, g)
    return out


def mean(values):
    values = list(values)
    return sum(values) / len(values) if values else float("nan")


def main(main_bag, run_bag, blind_bag, sim_bag, stats_file, kill_at, outage):
    failures = []
    fused = poses(main_bag, "/fednav_main/odom")
    run, blind = poses(run_bag, "/fednav/federated/odom"), poses(blind_bag, "/fednav/federated/odom")
    truth = poses(sim_bag, "/ground_truth/odom")
    with rosbag.Bag(sim_bag) as bag:
        start = bag.get_start_time()
    if not fused or not run or not blind:
        sys.exit(f"no odometry: main filter {len(fused)} poses, fednav run {len(run)}, blind run {len(blind)}")
    kill, back = start + kill_at, start + kill_at + outage
    stamps = [t for t, _ in run if t >= fused[0][0]]
    e_fused, e_run = errors(fused, truth, stamps), errors(run, truth, stamps)
    e_blind = errors(blind, truth, [t for t, _ in blind if t >= fused[0][0]])
    before = [t for t in e_run if t < kill and t in e_fused]
    f_before, r_before = mean(e_fused[t] for t in before), mean(e_run[t] for t in before)
    worst_difference = max((math.dist(at(fused, t), at(run, t)) for t in before), default=float("nan"))
    print(f"federation test: before the kill ({len(before)} poses): mean error {f_before * 1e3:.2f} mm, "
          f"fednav run {r_before * 1e3:.2f} mm; largest distance between them {worst_difference * 1e3:.2f} mm")
    if not f_before <= 1.05 * r_before + 0.003:
        failures.append(f"before the kill the mean error {f_before * 1e3:.2f} mm exceeds 1.05 x fednav run's + 3 mm")
    f_all, b_all = mean(e_fused.values()), mean(e_blind.values())
    f_worst, b_worst = max(e_fused.values()), max(e_blind.values())
    print(f"federation test: whole bag: mean error {f_all * 1e3:.2f} mm, worst {f_worst * 1e3:.2f} mm; in-process "
          f"with the camera blind for the same {outage:.0f} s: {b_all * 1e3:.2f} mm, worst {b_worst * 1e3:.2f} mm")
    if not f_all <= 1.05 * b_all + 0.003:
        failures.append(f"whole bag: mean error {f_all * 1e3:.2f} mm exceeds 1.05 x the in-process blackout's + 3 mm")
    if not f_worst <= 1.10 * b_worst + 0.005:
        failures.append(f"whole bag: worst error {f_worst * 1e3:.2f} mm exceeds 1.10 x the in-process blackout's + 5 mm")
    # The node's own count: rosbag record's subscriber queue (100 messages) loses some of the burst
    # in which the main filter works off its start's backlog.
    main_stats = json.load(open(stats_file))
    with rosbag.Bag(sim_bag) as bag:
        imu = [m.header.stamp.to_sec() for _, m, _ in bag.read_messages(topics=["/imu/data"])]
    expected = sum(1 for t in imu if t >= fused[0][0] - 1e-6)
    published = main_stats["odometry_published"]
    print(f"federation test: the main filter published {published} poses from {fused[0][0] - start:.3f} s "
          f"({expected} IMU samples there; {len(fused)} recorded)")
    if published != expected:
        failures.append(f"the main filter published {published} poses, not one per IMU sample ({expected})")
    stats = main_stats["sub_filters"]
    camera, lidar = stats["camera"], stats["lidar"]
    print(f"federation test: solutions: lidar {lidar['solutions']} (largest gap {lidar['largest_gap_s']:.2f} s), "
          f"camera {camera['solutions']} (largest gap {camera['largest_gap_s']:.2f} s, last at "
          f"{(camera['last_s'] or 0) - start:.2f} s, {camera['state']})")
    if not outage - 0.5 <= camera["largest_gap_s"] <= outage + 5.0:
        failures.append(f"the camera's largest gap between solutions is {camera['largest_gap_s']:.2f} s, "
                        f"not the {outage:.0f} s it was down (and up to 5 s to start again)")
    if camera["last_s"] is None or camera["last_s"] < back + 5.0 or camera["state"] != "healthy":
        failures.append("the camera's sub-filter did not take part again after its restart")
    if lidar["largest_gap_s"] > 1.0 or lidar["state"] != "healthy":
        failures.append("the LiDAR's sub-filter did not send solutions throughout")
    for f in failures:
        print(f"federation test: FAILED: {f}")
    return 1 if failures else 0


if __name__ == "__main__":
    a = sys.argv[1:]
    sys.exit(main(a[0], a[1], a[2], a[3], a[4], float(a[5]), float(a[6])))
