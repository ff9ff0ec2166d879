#!/usr/bin/env python3
"""Plots of the registration sweep (the paper's Figs. 7-9) from bench_registration_sweep's CSV.

Usage: scripts/plot_registration.py CSV OUT_DIR
Also prints a Markdown summary table (per data set and method) on stdout.
Writes OUT_DIR/registration_error_vs_yaw.png, registration_time_vs_yaw.png (wall clock) and
registration_cpu_vs_yaw.png (process CPU time, all threads): one panel
per scan, one line per method; failures (rotation error >= 0.5 deg or translation error >= 5 cm)
are drawn as hollow markers. Needs python3-matplotlib (Debian).
"""
import csv
import math
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STYLE = {
    "ours": ("tab:red", "o", 2.4),
    "ours-icp": ("tab:orange", "s", 1.2),
    "ours-icp-plane": ("tab:brown", "D", 1.2),
    "pcl-icp": ("tab:blue", "v", 1.2),
    "pcl-gicp": ("tab:cyan", "^", 1.2),
    "pcl-ndt": ("tab:purple", "<", 1.2),
    "pcl-fpfh": ("tab:green", ">", 1.2),
    "o3d-fpfh": ("tab:olive", "P", 1.2),
    "o3d-icp-plane": ("tab:gray", "X", 1.2),
}


def load(path):
    data = defaultdict(lambda: defaultdict(list))  # dataset -> method -> rows
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            if row["kind"] != "sweep":
                continue
            data[row["dataset"]][row["method"]].append(row)
    return data


def finite(x, cap):
    v = float(x)
    return cap if not math.isfinite(v) else min(v, cap)


def plot(data, key, ylabel, out, cap, log=True, threshold=None):
    names = list(data)
    fig, axes = plt.subplots(len(names), 1, figsize=(9, 3.2 * len(names)), squeeze=False)
    for ax, name in zip(axes[:, 0], names):
        for method, rows in data[name].items():
            color, marker, width = STYLE.get(method, ("black", ".", 1.0))
            yaw = [float(r["angle_deg"]) for r in rows]
            y = [finite(r[key], cap) for r in rows]
            ok = [r["success"] == "1" for r in rows]
            ax.plot(yaw, y, color=color, linewidth=width, label=method)
            ax.scatter([a for a, s in zip(yaw, ok) if s], [b for b, s in zip(y, ok) if s], color=color, marker=marker, s=18)
            ax.scatter([a for a, s in zip(yaw, ok) if not s], [b for b, s in zip(y, ok) if not s], facecolors="none",
                       edgecolors=color, marker=marker, s=18)
        if threshold is not None:
            ax.axhline(threshold, color="black", linestyle=":", linewidth=1)
        if log:
            ax.set_yscale("log")
        ax.set_title(name)
        ax.set_xlabel("yaw of the target copy (deg), translation 1 m x, 1 m y, 1 cm noise")
        ax.set_ylabel(ylabel)
        ax.set_xlim(-2, 182)
        ax.grid(True, which="both", alpha=0.3)
    axes[0, 0].legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
    print(out)


def median(v):
    v = sorted(v)
    n = len(v)
    if n == 0:
        return float("nan")
    return v[n // 2] if n % 2 else 0.5 * (v[n // 2 - 1] + v[n // 2])


def summary(path):
    """Markdown table per data set and method: successes, largest yaw reached without a failure
    from 0 deg, median wall and CPU time, and those times relative to ours."""
    rows = defaultdict(list)
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            rows[(row["dataset"], row["kind"])].append(row)
    lines = ["| data set | method | success | max yaw reached | median wall ms | median CPU ms | "
             "wall / ours | CPU / ours | median rot err deg | median trans err m |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for (dataset, kind), rs in rows.items():
        methods = list(dict.fromkeys(r["method"] for r in rs))
        stats = {}
        for m in methods:
            mr = [r for r in rs if r["method"] == m]
            reached, broken = None, False
            for r in sorted(mr, key=lambda r: float(r["angle_deg"])):
                if r["success"] == "1" and not broken:
                    reached = float(r["angle_deg"])
                elif r["success"] != "1":
                    broken = True
            stats[m] = (sum(r["success"] == "1" for r in mr), len(mr), reached,
                        median([float(r["seconds"]) for r in mr]), median([float(r["cpu_seconds"]) for r in mr]),
                        median([float(r["rot_err_deg"]) for r in mr]), median([float(r["trans_err_m"]) for r in mr]))
        ours = stats.get("ours")
        for m, (ok, n, reached, wall, cpu, rot, trans) in stats.items():
            rel_w = f"{wall / ours[3]:.1f}" if ours else "-"
            rel_c = f"{cpu / ours[4]:.1f}" if ours else "-"
            reach = "-" if kind != "sweep" or reached is None else f"{reached:.0f}"
            lines.append(f"| {dataset} | {m} | {ok}/{n} | {reach} | {wall * 1e3:.0f} | {cpu * 1e3:.0f} | {rel_w} | "
                         f"{rel_c} | {rot:.3g} | {trans:.3g} |")
    return "\n".join(lines)


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    print(summary(sys.argv[1]))
    data = load(sys.argv[1])
    if not data:
        sys.exit(f"{sys.argv[1]}: no sweep rows")
    out = sys.argv[2].rstrip("/")
    os.makedirs(out, exist_ok=True)
    plot(data, "rot_err_deg", "rotation error (deg, capped at 180)", f"{out}/registration_error_vs_yaw.png", 180.0,
         threshold=0.5)
    plot(data, "seconds", "wall time per registration (s)", f"{out}/registration_time_vs_yaw.png", 1e3)
    plot(data, "cpu_seconds", "CPU time per registration (s, all threads)", f"{out}/registration_cpu_vs_yaw.png", 1e3)


if __name__ == "__main__":
    main()
