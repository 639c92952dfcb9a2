#!/usr/bin/python3
"""Aggregation of an experiment folder (deploy/experiments/run_matrix.py writes it):

    EXP/<config>/trial_<k>/   one murmur run folder each (entropy.csv, traffic.csv, robots.csv,
                              summary.json, world_sim.json; docs/monitor.md)

Writes into EXP: results.json (every number below), results.md (the tables), fig6_entropy.png,
fig7_traffic.png (when python3-matplotlib is installed).

* Fig. 6 analogue: mean entropy reduction over simulated time per configuration, with
  standard-error bands (trials resampled on a common 1 s grid, each held at its last value).
* Table I analogue: time for the mean reduction to reach 10/30/60/90 % of the largest mean
  final reduction over the configurations (linear interpolation), or the final percentage.
* Fig. 7 analogue: team data rate per robot over time: map deltas (components + supports),
  view deltas, point deltas (measured payload, from traffic.csv) and the raw-depth and
  novel-point counterfactuals (robots.csv), mean over trials.
* Run table: collisions, real-time factor, wall time, robot CPU seconds per simulated second
  (mean over the robot processes, from the launcher's summary), components and views per
  configuration.

Usage: /usr/bin/python3 deploy/experiments/aggregate.py EXP [--levels 0.1,0.3,0.6,0.9] [--step 1.0]
Pure functions (no matplotlib) are tested by tests/experiments/test_aggregate.py.
"""
import argparse
import csv
import json
import math
import os
import sys

from experiment_report import fmt, markdown, plot  # noqa: F401 (fmt and markdown are this module's API too)

LEVELS = (0.1, 0.3, 0.6, 0.9)
TOPICS = ("map_delta", "view_delta", "point_delta", "telemetry")


def read_csv(path):
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def read_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return {}


def mean_se(values):
    """Mean and standard error (sample standard deviation / sqrt(n); 0 for n < 2)."""
    n = len(values)
    if n == 0:
        return None, None
    m = sum(values) / n
    if n < 2:
        return m, 0.0
    var = sum((v - m) ** 2 for v in values) / (n - 1)
    return m, math.sqrt(var / n)


def hold_resample(times, values, grid):
    """Value of a step series (times ascending) at each grid time: the last sample at or before
    it (0 before the first sample)."""
    out, i, last = [], 0, 0.0
    for t in grid:
        while i < len(times) and times[i] <= t + 1e-9:
            last = values[i]
            i += 1
        out.append(last)
    return out


def time_grid(end_s, step_s):
    n = int(math.floor(end_s / step_s + 1e-9))
    return [k * step_s for k in range(n + 1)]


def entropy_series(run_dir):
    """(sim_s, entropy_reduction_bits) of a run's entropy.csv."""
    rows = read_csv(os.path.join(run_dir, "entropy.csv"))
    return [float(r["sim_s"]) for r in rows], [float(r["entropy_reduction_bits"]) for r in rows]


def mean_curves(series_list, grid):
    """Per grid time: (mean, standard error) over the series, each hold-resampled."""
    resampled = [hold_resample(t, v, grid) for t, v in series_list]
    means, ses = [], []
    for k in range(len(grid)):
        m, se = mean_se([r[k] for r in resampled])
        means.append(m if m is not None else 0.0)
        ses.append(se if se is not None else 0.0)
    return means, ses


def time_to_level(grid, curve, target):
    """First time the curve reaches target, linearly interpolated; None if never."""
    for k, v in enumerate(curve):
        if v >= target:
            if k == 0:
                return grid[0]
            v0, t0, t1 = curve[k - 1], grid[k - 1], grid[k]
            return t0 + (target - v0) / (v - v0) * (t1 - t0) if v != v0 else t1
    return None


def table_one(curves, grid, levels=LEVELS):
    """Table I analogue. curves: {config: mean curve}. Reference = largest final mean."""
    reference = max((c[-1] for c in curves.values() if c), default=0.0)
    table = {}
    for config, curve in curves.items():
        final = curve[-1] if curve else 0.0
        row = {"final_reduction_bits": final, "final_percent": 100.0 * final / reference if reference > 0 else 0.0,
               "levels": {}}
        for level in levels:
            t = time_to_level(grid, curve, level * reference) if reference > 0 else None
            row["levels"][str(level)] = t
        table[config] = row
    return reference, table


def cumulative_topic_bytes(run_dir):
    """{(robot, topic): ([sim_s], [cumulative payload bytes])} from traffic.csv."""
    out = {}
    for r in read_csv(os.path.join(run_dir, "traffic.csv")):
        key = (int(r["robot"]), r["topic"])
        t, v = out.setdefault(key, ([], []))
        t.append(float(r["sim_s"]))
        v.append(float(r["payload_bytes"]))
    return out


def cumulative_counterfactuals(run_dir):
    """{(robot, column): ([sim_s], [cumulative bytes])} for raw depth and novel points (robots.csv)."""
    out = {}
    for r in read_csv(os.path.join(run_dir, "robots.csv")):
        for column in ("raw_depth_bytes", "novel_points_bytes"):
            if column not in r or r[column] in ("", None):
                continue
            t, v = out.setdefault((int(r["robot"]), column), ([], []))
            t.append(float(r["sim_s"]))
            v.append(float(r[column]))
    return out


def rate_per_robot(cumulative, stream, robots, grid, window_s, end_s=None):
    """Team bytes per simulated second per robot of one stream over time: the sum over robots of
    the cumulative bytes, differenced over window_s (trailing), divided by the team size. The
    whole-run mean divides the bytes by the run's own end (end_s, default the grid's end): a run
    that ended when its robots were done does not count the grid's time after it."""
    total = [0.0] * len(grid)
    for (robot, name), (t, v) in cumulative.items():
        if name != stream:
            continue
        for k, x in enumerate(hold_resample(t, v, grid)):
            total[k] += x
    rates = []
    step = grid[1] - grid[0] if len(grid) > 1 else 1.0
    lag = max(1, int(round(window_s / step)))
    for k in range(len(grid)):
        j = max(0, k - lag)
        dt = grid[k] - grid[j]
        rates.append((total[k] - total[j]) / dt / robots if dt > 0 and robots > 0 else 0.0)
    end = grid[-1] if end_s is None or end_s <= 0 or not grid else min(end_s, grid[-1])
    at_end = hold_resample(grid, total, [end])[0] if grid else 0.0
    return rates, (at_end / end / robots if end > 0 and robots > 0 else 0.0)


def run_end_s(run_dir):
    """Simulated end of a run: world_sim's simulated_s, else the last entropy sample."""
    w = read_json(os.path.join(run_dir, "world_sim.json"))
    if isinstance(w.get("simulated_s"), (int, float)) and w["simulated_s"] > 0:
        return float(w["simulated_s"])
    t, _ = entropy_series(run_dir)
    return t[-1] if t else None


def collision_events(run_dir):
    """world_sim's collision events of a run, one per contact (docs/worlds.md):
    [(robot, time_s, [x, y, z], ticks, nearest_triangle_m)] in time order (ticks and distance
    None when the file predates them)."""
    w = read_json(os.path.join(run_dir, "world_sim.json"))
    out = []
    for e in w.get("events") or []:
        if isinstance(e, dict) and e.get("event") == "collision":
            out.append((e.get("robot"), e.get("time_s"), e.get("position"), e.get("ticks"), e.get("nearest_triangle_m")))
    return sorted(out, key=lambda e: (e[1] if isinstance(e[1], (int, float)) else 0.0))


def collision_spots(events, radius_m=0.5):
    """Collision events grouped per robot and spot (within radius_m of the group's first event):
    [{robot, count, first_s, last_s, position, ticks}] in order of the first event; ticks is the
    sum of the contacts' ticks (None if any is unknown)."""
    groups = []
    for robot, t, pos, ticks, _ in events:
        if not isinstance(pos, list) or len(pos) != 3:
            continue
        for g in groups:
            if g["robot"] == robot and math.dist(g["position"], pos) <= radius_m:
                g["count"] += 1
                g["last_s"] = t
                g["ticks"] = g["ticks"] + ticks if isinstance(g["ticks"], int) and isinstance(ticks, int) else None
                break
        else:
            groups.append({"robot": robot, "count": 1, "first_s": t, "last_s": t, "position": list(pos),
                           "ticks": ticks if isinstance(ticks, int) else None})
    return groups


def robot_cpu_per_sim_s(summary, simulated_s):
    """Mean over the robot processes of their CPU seconds (the launcher's wait4) per simulated
    second; None without CPU times or simulated time."""
    cpu = [p.get("cpu_s") for p in summary.get("processes") or []
           if isinstance(p, dict) and p.get("role") == "robot" and isinstance(p.get("cpu_s"), (int, float))]
    if not cpu or not isinstance(simulated_s, (int, float)) or simulated_s <= 0:
        return None
    return sum(cpu) / len(cpu) / simulated_s


def run_facts(run_dir):
    """Collisions, real-time factor, wall time, components, views and outcome of one run."""
    s = read_json(os.path.join(run_dir, "summary.json"))
    w = read_json(os.path.join(run_dir, "world_sim.json"))
    mon = read_json(os.path.join(run_dir, "monitor.json")).get("summary", {})
    pick = lambda key: s.get(key, mon.get(key))  # noqa: E731
    comps = pick("components") or {}
    per_robot = comps.get("per_robot") or {}
    globals_ = [v.get("global") for v in per_robot.values() if isinstance(v, dict) and v.get("global") is not None]
    views_robot = [v.get("views") for v in per_robot.values() if isinstance(v, dict) and v.get("views") is not None]
    views = pick("views") or {}
    collisions = s.get("collisions", w.get("collisions"))
    if isinstance(collisions, dict):
        collisions = collisions.get("total")
    return {
        "collisions": collisions,
        "real_time_factor": w.get("real_time_factor", pick("real_time_factor")),
        "wall_s": s.get("wall_s", w.get("wall_s")),
        "simulated_s": pick("simulated_s") or w.get("simulated_s"),
        "components_per_robot": sum(globals_) / len(globals_) if globals_ else None,
        "views_known": views.get("known") if isinstance(views, dict) else None,
        "views_per_robot": sum(views_robot) / len(views_robot) if views_robot else None,
        "outcome": s.get("outcome", w.get("outcome")),
        "status": s.get("status"),
        "end_s": run_end_s(run_dir),
        "robot_cpu_s_per_sim_s": robot_cpu_per_sim_s(s, run_end_s(run_dir)),
    }


def trial_dirs(exp_dir, config, only=None, include_interrupted=False):
    """Finished trial folders of a configuration (holding summary.json whose outcome is not
    "interrupted": an interrupted run's monitor writes one too), ascending trial; `only`: a set
    of trial numbers to keep (None = all); include_interrupted keeps those too (a run cut short
    on purpose: its curves end where it stopped)."""
    d = os.path.join(exp_dir, config)
    if not os.path.isdir(d):
        return []
    names = sorted((n for n in os.listdir(d) if n.startswith("trial_") and n[6:].isdigit()
                    and os.path.isdir(os.path.join(d, n))), key=lambda n: int(n[6:]))
    if only is not None:
        names = [n for n in names if int(n[6:]) in only]
    return [os.path.join(d, n) for n in names if os.path.exists(os.path.join(d, n, "summary.json"))
            and (include_interrupted or read_json(os.path.join(d, n, "summary.json")).get("outcome") != "interrupted")]


def configs_in(exp_dir):
    manifest = read_json(os.path.join(exp_dir, "experiment.json"))
    if manifest.get("configs"):
        return list(manifest["configs"])
    return sorted(n for n in os.listdir(exp_dir) if os.path.isdir(os.path.join(exp_dir, n)) and trial_dirs(exp_dir, n))


def aggregate(exp_dir, levels=LEVELS, step_s=1.0, window_s=5.0, only=None, include_interrupted=False):
    manifest = read_json(os.path.join(exp_dir, "experiment.json"))
    robots = int(manifest.get("robots", 0)) or None
    runs_of = lambda c: trial_dirs(exp_dir, c, only, include_interrupted)  # noqa: E731
    configs = [c for c in configs_in(exp_dir) if runs_of(c)]
    end_s = 0.0
    series = {}
    for c in configs:
        series[c] = [entropy_series(d) for d in runs_of(c)]
        for t, _ in series[c]:
            if t:
                end_s = max(end_s, t[-1])
    if manifest.get("duration_s"):
        end_s = max(end_s, float(manifest["duration_s"]))
    grid = time_grid(end_s, step_s) if end_s > 0 else [0.0]
    curves, bands = {}, {}
    for c in configs:
        curves[c], bands[c] = mean_curves(series[c], grid)
    reference, table = table_one(curves, grid, levels)
    traffic, facts = {}, {}
    for c in configs:
        dirs = runs_of(c)
        streams = {}
        finals = {}
        totals = {}
        for d in dirs:
            team = robots or read_json(os.path.join(d, "summary.json")).get("robots") or 1
            end = run_end_s(d)
            cum = cumulative_topic_bytes(d)
            cum.update(cumulative_counterfactuals(d))
            for stream in TOPICS + ("raw_depth_bytes", "novel_points_bytes"):
                rates, final = rate_per_robot(cum, stream, int(team), grid, window_s, end)
                streams.setdefault(stream, []).append(rates)
                finals.setdefault(stream, []).append(final)
                totals.setdefault(stream, []).append(final * (min(end, grid[-1]) if end else grid[-1]))
        traffic[c] = {
            "rate_per_robot": {s: [mean_se([r[k] for r in v])[0] for k in range(len(grid))] for s, v in streams.items()},
            "mean_bytes_per_s_per_robot": {s: mean_se(v)[0] for s, v in finals.items()},
            "bytes_per_robot": {s: mean_se(v)[0] for s, v in totals.items()},
        }
        per_run = [run_facts(d) for d in dirs]
        summary = {}
        for key in ("collisions", "real_time_factor", "wall_s", "components_per_robot", "views_known", "views_per_robot",
                    "end_s", "robot_cpu_s_per_sim_s"):
            vals = [r[key] for r in per_run if isinstance(r.get(key), (int, float))]
            m, se = mean_se(vals)
            summary[key] = {"mean": m, "se": se, "n": len(vals)}
        summary["collisions_total"] = sum(r["collisions"] for r in per_run if isinstance(r.get("collisions"), (int, float)))
        summary["outcomes"] = [r.get("outcome") for r in per_run]
        summary["trials"] = len(dirs)
        summary["collision_spots"] = {os.path.basename(d): collision_spots(collision_events(d)) for d in dirs}
        facts[c] = summary
    return {
        "experiment": manifest,
        "configs": configs,
        "grid_s": grid,
        "reference_reduction_bits": reference,
        "entropy": {c: {"mean": curves[c], "se": bands[c], "trials": len(series[c])} for c in configs},
        "table_one": table,
        "traffic": traffic,
        "runs": facts,
        "levels": list(levels),
    }


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("exp_dir")
    p.add_argument("--levels", default="0.1,0.3,0.6,0.9")
    p.add_argument("--step", type=float, default=1.0, help="resampling step, simulated seconds")
    p.add_argument("--trials", default=None, help="comma-separated trial numbers to include (default: all)")
    p.add_argument("--tag", default="", help="suffix of the output files (results_<tag>.json, ...)")
    p.add_argument("--include-interrupted", action="store_true",
                   help="also aggregate runs stopped before their end (outcome interrupted)")
    args = p.parse_args(argv)
    if not os.path.isdir(args.exp_dir):
        print("aggregate: no such folder: %s" % args.exp_dir, file=sys.stderr)
        return 2
    try:
        levels = tuple(float(x) for x in args.levels.split(","))
    except ValueError:
        print("aggregate: --levels must be comma-separated numbers", file=sys.stderr)
        return 2
    try:
        only = {int(x) for x in args.trials.split(",")} if args.trials else None
    except ValueError:
        print("aggregate: --trials must be comma-separated integers", file=sys.stderr)
        return 2
    result = aggregate(args.exp_dir, levels, args.step, only=only, include_interrupted=args.include_interrupted)
    if not result["configs"]:
        print("aggregate: no finished runs in %s" % args.exp_dir, file=sys.stderr)
        return 3
    suffix = "_" + args.tag if args.tag else ""
    with open(os.path.join(args.exp_dir, "results%s.json" % suffix), "w") as f:
        json.dump(result, f, indent=1)
    with open(os.path.join(args.exp_dir, "results%s.md" % suffix), "w") as f:
        f.write(markdown(result))
    plotted = plot(result, args.exp_dir, suffix)
    print(markdown(result))
    print("written: results%s.json, results%s.md%s" % (suffix, suffix, (", fig6_entropy%s.png, fig7_traffic%s.png" % (
        suffix, suffix)) if plotted else " (no plots: python3-matplotlib missing)"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
