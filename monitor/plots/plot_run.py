#!/usr/bin/python3
"""Plots of a murmur run folder: traffic.png and entropy.png (the one place for plotting).

Usage: /usr/bin/python3 monitor/plots/plot_run.py RUN_DIR
Reads traffic.csv, wire.csv (if any), robots.csv and entropy.csv written by the monitor (docs/monitor.md).
Exit status: 0 plots written, 2 bad usage or unreadable input, 3 matplotlib missing
(Debian package python3-matplotlib).
"""
import csv
import os
import sys


MAP_PARTS = ("components", "supports")


def read_csv(path):
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def plot_traffic(plt, run_dir):
    rows = read_csv(os.path.join(run_dir, "traffic.csv"))
    robots = read_csv(os.path.join(run_dir, "robots.csv"))
    fig, (ax_rate, ax_cum) = plt.subplots(2, 1, figsize=(10, 8), sharex=True)
    streams = {}
    for r in rows:
        if r["topic"] in ("statistics", "protocol"):  # wire-only rows (docs/monitor.md)
            continue
        streams.setdefault((int(r["robot"]), r["topic"]), []).append(
            (float(r["sim_s"]), float(r["payload_bytes_per_s"]) / 1000.0, float(r["payload_bytes"])))
    # A MapDelta is components + supports (docs/monitor.md): stacked as its two parts, counted once.
    split = {robot for (robot, topic) in streams if topic in MAP_PARTS}
    stacked = {k: v for k, v in streams.items() if not (k[1] == "map_delta" and k[0] in split)}
    if streams:
        times = sorted({t for pts in streams.values() for t, _, _ in pts})
        labels, stacks = [], []
        for (robot, topic), pts in sorted(stacked.items()):
            by_time = {t: v for t, v, _ in pts}
            labels.append("r%d %s" % (robot, topic))
            stacks.append([by_time.get(t, 0.0) for t in times])
        ax_rate.stackplot(times, stacks, labels=labels, alpha=0.8)
        ax_rate.legend(loc="upper left", fontsize=7, ncol=3)
        team = {}
        for (robot, topic), pts in streams.items():
            if topic in MAP_PARTS:  # already in map_delta
                continue
            for t, _, cum in pts:
                team.setdefault(t, {})[(robot, topic)] = cum
        running, cum_team = {}, []
        for t in times:
            running.update(team.get(t, {}))
            cum_team.append(sum(running.values()))
        ax_cum.plot(times, cum_team, label="team payload (overheard)", linewidth=2)
    wire = read_csv(os.path.join(run_dir, "wire.csv"))
    if wire:
        latest, times, totals = {}, [], []
        for r in wire:
            latest[int(r["robot"])] = float(r["wire_bytes"])
            if times and times[-1] == float(r["sim_s"]):
                totals[-1] = sum(latest.values())
            else:
                times.append(float(r["sim_s"]))
                totals.append(sum(latest.values()))
        ax_cum.plot(times, totals, label="team wire (RTPS datagrams)", linewidth=2)
    per_robot = {}
    for r in robots:
        per_robot.setdefault(int(r["robot"]), []).append(
            (float(r["sim_s"]), float(r["novel_points_bytes"]), float(r["raw_depth_bytes"])))
    if per_robot:
        times = sorted({t for pts in per_robot.values() for t, _, _ in pts})
        latest, novel, raw = {}, [], []
        by_time = {}
        for robot, pts in per_robot.items():
            for t, n, d in pts:
                by_time.setdefault(t, {})[robot] = (n, d)
        for t in times:
            latest.update(by_time.get(t, {}))
            novel.append(sum(v[0] for v in latest.values()))
            raw.append(sum(v[1] for v in latest.values()))
        ax_cum.plot(times, novel, label="counterfactual: novel points", linestyle="--")
        ax_cum.plot(times, raw, label="counterfactual: raw depth", linestyle=":")
    ax_rate.set_ylabel("payload kB/s (per simulated s)")
    ax_rate.set_title("Team traffic per robot and kind")
    ax_cum.set_ylabel("cumulative bytes")
    ax_cum.set_xlabel("simulated time (s)")
    if ax_cum.lines:
        ax_cum.set_yscale("log")
        ax_cum.legend(loc="upper left", fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(run_dir, "traffic.png"), dpi=100)
    plt.close(fig)


def plot_entropy(plt, run_dir):
    rows = read_csv(os.path.join(run_dir, "entropy.csv"))
    fig, ax = plt.subplots(figsize=(10, 5))
    if rows:
        t = [float(r["sim_s"]) for r in rows]
        ax.plot(t, [float(r["entropy_reduction_bits"]) for r in rows], label="entropy reduction (bits)", linewidth=2)
        ax2 = ax.twinx()
        ax2.plot(t, [100.0 * float(r["fraction"]) for r in rows], color="tab:orange", alpha=0.6, label="% of reference")
        ax2.set_ylabel("% of the reference reduction")
        ax2.set_ylim(0, 105)
    else:
        ax.text(0.5, 0.5, "no evaluation in this run", ha="center", transform=ax.transAxes)
    ax.set_xlabel("simulated time (s)")
    ax.set_ylabel("bits")
    ax.set_title("Entropy reduction of the independent evaluation grid")
    fig.tight_layout()
    fig.savefig(os.path.join(run_dir, "entropy.png"), dpi=100)
    plt.close(fig)


def main():
    if len(sys.argv) != 2 or not os.path.isdir(sys.argv[1]):
        print("usage: plot_run.py RUN_DIR", file=sys.stderr)
        return 2
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("plot_run.py: matplotlib is missing (apt-get install python3-matplotlib)", file=sys.stderr)
        return 3
    try:
        plot_traffic(plt, sys.argv[1])
        plot_entropy(plt, sys.argv[1])
    except (OSError, KeyError, ValueError) as e:
        print("plot_run.py: cannot plot %s: %s" % (sys.argv[1], e), file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
