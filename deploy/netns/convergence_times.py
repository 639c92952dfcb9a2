#!/usr/bin/env python3
"""Convergence times of one run from the robots' digest traces (robot.digest_trace=true writes
<run>/state/robot_K.digests.csv; docs/network.md, "Convergence times").

Per robot:
  equal_s       wall seconds from the reference instant until the robot's store digest took the
                value every robot ended with (and kept it to the end);
  components_s  wall seconds from the reference until the robot held as many components as the
                team had created at that moment (the sum of every robot's own components).
Reference: --since quiescence (default: the last component created by any robot; the end of
mapping, the last robot's final tick, is given as well), --since unix:T (a heal), or
--since start:K (robot K's start: a late joiner).

Usage: convergence_times.py RUN_DIR [--since quiescence|unix:T|start:K] [--json OUT]
"""
import argparse
import csv
import glob
import json
import os
import re
import sys


def read_traces(run_dir):
    traces = {}
    for path in sorted(glob.glob(os.path.join(run_dir, "state", "robot_*.digests.csv"))):
        robot = int(re.search(r"robot_(\d+)\.digests\.csv$", path).group(1))
        with open(path) as f:
            rows = [r for r in csv.DictReader(f)]
        for r in rows:
            r["t"] = float(r["wall_unix_s"])
            r["components"] = int(r["components"])
            r["own_components"] = int(r["own_components"])
        traces[robot] = rows
    return traces


def value_at(rows, t, key):
    """The robot's `key` as of wall time t (its last line at or before t; 0 before its first)."""
    v = 0
    for r in rows:
        if r["t"] > t:
            break
        v = r[key]
    return v


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("run_dir")
    ap.add_argument("--since", default="quiescence")
    ap.add_argument("--json")
    args = ap.parse_args()
    traces = read_traces(args.run_dir)
    if not traces:
        sys.exit(f"no state/robot_*.digests.csv in {args.run_dir} (run with --set robot.digest_trace=true)")
    finals = {k: rows[-1]["digest"] for k, rows in traces.items()}
    final = finals[min(finals)]
    agreed = len(set(finals.values())) == 1
    # Reference instants.
    created = {}
    for k, rows in traces.items():
        own_final = rows[-1]["own_components"]
        created[k] = next(r["t"] for r in rows if r["own_components"] == own_final)
    last_created = max(created.values())
    final_ticks = [r["t"] for rows in traces.values() for r in rows if r["event"] == "final_tick"]
    end_of_mapping = max(final_ticks) if final_ticks else None
    if args.since == "quiescence":
        ref = last_created
    elif args.since.startswith("unix:"):
        ref = float(args.since[5:])
    elif args.since.startswith("start:"):
        robot = int(args.since[6:])
        starts = [r["t"] for r in traces[robot] if r["event"] == "start"]
        ref = starts[-1]
    else:
        sys.exit("--since: quiescence, unix:T or start:K")
    times = sorted({r["t"] for rows in traces.values() for r in rows})
    out = {"run_dir": args.run_dir, "since": args.since, "reference_unix_s": ref, "agreed": agreed, "final_digest": final,
           "last_component_created_unix_s": last_created, "end_of_mapping_unix_s": end_of_mapping, "robots": {}}
    for k, rows in traces.items():
        # The start of the robot's final stretch with the final digest.
        t_equal = None
        for r in rows:
            if r["digest"] == final:
                if t_equal is None:
                    t_equal = r["t"]
            else:
                t_equal = None
        # The first instant after the reference at which it held the team's union.
        t_comp = None
        for t in [x for x in times if x >= ref]:
            union = sum(value_at(rows_r, t, "own_components") for rows_r in traces.values())
            if value_at(rows, t, "components") >= union:
                t_comp = t
                break
        out["robots"][k] = {
            "final_digest": finals[k],
            "equal_s": None if t_equal is None else round(t_equal - ref, 3),
            "equal_after_end_of_mapping_s": None if t_equal is None or end_of_mapping is None else round(t_equal - end_of_mapping, 3),
            "components_s": None if t_comp is None else round(t_comp - ref, 3),
        }
    print(f"{args.run_dir}: digests {'all equal' if agreed else 'DIFFER'}; reference {args.since}")
    for k, r in out["robots"].items():
        print(f"  robot {k}: digest equal to the final one {r['equal_s']} s after the reference "
              f"({r['equal_after_end_of_mapping_s']} s after the end of mapping); all components {r['components_s']} s")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(out, f, indent=2)
    return 0 if agreed else 1


if __name__ == "__main__":
    sys.exit(main())
