#!/usr/bin/python3
"""The worlds matrix's results: coverage of the reachable volume per world and trial.

    /usr/bin/python3 deploy/experiments/worlds_table.py --data docs/results/data/worlds \\
        [--collect EXP_ROOT] [--doc docs/results.md]

EXP_ROOT holds one run_matrix.py folder per world (EXP_ROOT/<world>/E1/trial_<k>/, murmur run
folders). --collect reads each trial's summary.json (coverage, entropy, collision events,
outcome) and coverage.csv (the curve) into DATA/<world>.json, small enough to commit; the table
and the curves are then made from DATA alone, so they regenerate without the run folders.
--doc rewrites the part of that file between "<!-- BEGIN worlds -->" and "<!-- END worlds -->".
Pure functions (no matplotlib) are tested by tests/experiments/test_worlds_table.py.
"""
import argparse
import csv
import json
import math
import os
import sys

WORLDS = (
    # (name, scenario, duration_s, the bar the table checks: (reachable fraction, by this time))
    ("office", "deploy/scenarios/office.yaml", 900.0, (0.90, 900.0)),
    ("tunnels", "deploy/scenarios/tunnels.yaml", 1800.0, (0.50, 1800.0)),
    ("cpr_office", "deploy/scenarios/cpr_office.yaml", 600.0, (0.90, 600.0)),
)
BEGIN, END = "<!-- BEGIN worlds -->", "<!-- END worlds -->"
CURVE_STEP_S = 10.0


def read_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def coverage_curve(path, step_s=CURVE_STEP_S):
    """(time_s, reachable_fraction) every step_s from coverage.csv, each held at its last value."""
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        rows = [(float(r["time_s"]), float(r["reachable_fraction"])) for r in csv.DictReader(f)]
    out, i, last = [], 0, 0.0
    t = 0.0
    end = rows[-1][0] if rows else 0.0
    while t <= end + 1e-9:
        while i < len(rows) and rows[i][0] <= t + 1e-9:
            last = rows[i][1]
            i += 1
        out.append([round(t, 3), round(last, 5)])
        t += step_s
    return out


def trial_record(run_dir, trial, seed_base=100):
    """What the table needs of one run folder, or None without a summary."""
    s = read_json(os.path.join(run_dir, "summary.json"))
    if not s:
        return None
    cov = s.get("coverage") or {}
    ent = s.get("entropy") or {}
    events = s.get("collision_events") or []
    return {
        "trial": trial,
        "start_seed": seed_base + trial,  # run_matrix.py: trial k runs sim.start_seed = seed_base + k
        "duration_s": (s.get("monitor") or {}).get("exploration", {}).get("duration_s"),
        "outcome": s.get("outcome"),
        "build": (s.get("build") or {}).get("commit"),
        "reachable_m3": cov.get("reachable_m3"),
        "reachable_fraction": cov.get("reachable_fraction"),
        "time_to_reachable_fraction_s": cov.get("time_to_reachable_fraction_s") or {},
        "entropy_time_to_fraction_s": ent.get("time_to_fraction_s") or {},
        "collisions": s.get("collisions"),
        "collision_events": [{k: e.get(k) for k in ("robot", "time_s", "position", "nearest_triangle_m")} for e in events],
        "curve": coverage_curve(os.path.join(run_dir, "coverage.csv")),
    }


def collect(exp_root, world):
    trials = []
    base = os.path.join(exp_root, world, "E1")
    if not os.path.isdir(base):
        return trials
    for name in sorted(os.listdir(base), key=lambda n: (len(n), n)):
        if not name.startswith("trial_") or not os.path.isdir(os.path.join(base, name)):
            continue
        rec = trial_record(os.path.join(base, name), int(name.split("_")[1]))
        if rec:
            trials.append(rec)
    return trials


def fraction_at(curve, t_s):
    """The curve's value at t_s (held), None for an empty curve."""
    value = None
    for t, v in curve:
        if t <= t_s + 1e-9:
            value = v
    return value


def median(values):
    v = sorted(x for x in values if x is not None)
    if not v:
        return None
    n = len(v)
    return v[n // 2] if n % 2 else 0.5 * (v[n // 2 - 1] + v[n // 2])


def fmt(v, digits=2, unit=""):
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "-"
    return ("%." + str(digits) + "f%s") % (v, unit)


def world_rows(world, trials, bar):
    """Markdown rows: one per trial, then the median; and whether each trial meets the bar."""
    level, by_s = bar
    rows = []
    met = 0
    for t in trials:
        at_bar = fraction_at(t["curve"], by_s)
        ok = at_bar is not None and at_bar >= level and (t["collisions"] or 0) == 0
        met += ok
        tt = t["time_to_reachable_fraction_s"]
        rows.append("| %s | %s | %s | %s | %s | %s | %s | %s |" % (
            world, t.get("start_seed") or t["trial"], fmt(at_bar), fmt(tt.get("0.5"), 0, " s"), fmt(tt.get("0.9"), 0, " s"),
            fmt(t["reachable_fraction"]), t["collisions"], t["outcome"] or "-"))
    rows.append("| %s | median | %s | %s | %s | %s | %d | %d of %d meet the bar |" % (
        world, fmt(median([fraction_at(t["curve"], by_s) for t in trials])),
        fmt(median([t["time_to_reachable_fraction_s"].get("0.5") for t in trials]), 0, " s"),
        fmt(median([t["time_to_reachable_fraction_s"].get("0.9") for t in trials]), 0, " s"),
        fmt(median([t["reachable_fraction"] for t in trials])), sum((t["collisions"] or 0) for t in trials), met, len(trials)))
    return rows


def markdown(data_dir):
    lines = [BEGIN, "",
             "| world | start seed | fraction at the bar's time | to 0.5 | to 0.9 | final fraction | collisions | outcome |",
             "|---|---|---|---|---|---|---|---|"]
    bars = []
    builds = set()
    for world, scenario, duration_s, bar in WORLDS:
        data = read_json(os.path.join(data_dir, world + ".json"))
        if not data or not data.get("trials"):
            continue
        lines += world_rows(world, data["trials"], bar)
        builds.update(t.get("build") or "unknown" for t in data["trials"])
        bars.append("%s: %.2f of the reachable volume by %.0f s (%s, %.0f s runs)" % (world, bar[0], bar[1], scenario, duration_s))
    lines += ["", "The bar a trial must meet, with no collision: " + "; ".join(bars) + ".",
              "Binaries of commit %s (`--version`, summary.json's `build`)." % ", ".join(sorted(builds)), "",
              "![Coverage of the reachable volume](results/worlds_coverage.png)", "", END]
    return "\n".join(lines) + "\n"


def replace_section(text, section):
    if BEGIN in text and END in text:
        head, rest = text.split(BEGIN, 1)
        return head + section.rstrip("\n") + rest.split(END, 1)[1]
    return text.rstrip("\n") + "\n\n" + section


def plot(data_dir, out_png):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return False
    fig, axes = plt.subplots(1, len(WORLDS), figsize=(5 * len(WORLDS), 3.6))
    for ax, (world, _, duration_s, bar) in zip(axes, WORLDS):
        data = read_json(os.path.join(data_dir, world + ".json")) or {}
        for t in data.get("trials", []):
            c = t["curve"]
            ax.plot([p[0] for p in c], [p[1] for p in c], lw=1, label="seed %s" % (t.get("start_seed") or t["trial"]))
        ax.axhline(bar[0], color="k", lw=0.6, ls="--")
        ax.axvline(bar[1], color="k", lw=0.6, ls=":")
        ax.set_title(world)
        ax.set_xlabel("simulated s")
        ax.set_xlim(0, duration_s)
        ax.set_ylim(0, 1)
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("reachable fraction observed")
    axes[-1].legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    fig.savefig(out_png, dpi=90)
    return True


def main(argv):
    p = argparse.ArgumentParser(description="the worlds matrix's table and curves")
    p.add_argument("--data", required=True, help="folder of <world>.json (committed)")
    p.add_argument("--collect", help="experiment root with <world>/E1/trial_<k>/ run folders to read first")
    p.add_argument("--doc", help="markdown file whose worlds section is rewritten")
    p.add_argument("--figure", help="PNG of the coverage curves (default: beside --doc in results/)")
    args = p.parse_args(argv)
    os.makedirs(args.data, exist_ok=True)
    if args.collect:
        for world, scenario, duration_s, bar in WORLDS:
            trials = collect(args.collect, world)
            if not trials:
                continue
            with open(os.path.join(args.data, world + ".json"), "w") as f:
                json.dump({"world": world, "scenario": scenario, "duration_s": duration_s,
                           "bar": {"reachable_fraction": bar[0], "by_s": bar[1]}, "trials": trials}, f, indent=1)
                f.write("\n")
    section = markdown(args.data)
    if args.doc:
        with open(args.doc) as f:
            text = f.read()
        with open(args.doc, "w") as f:
            f.write(replace_section(text, section))
        figure = args.figure or os.path.join(os.path.dirname(os.path.abspath(args.doc)), "results", "worlds_coverage.png")
        os.makedirs(os.path.dirname(figure), exist_ok=True)
        plot(args.data, figure)
    else:
        sys.stdout.write(section)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
